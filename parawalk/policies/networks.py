"""The deployable actor: observation normalisation, an MLP and the action bounds in one module.

Both learners (Stable-Baselines3 and rsl-rl) train on normalised observations; when a run
checkpoints, the mean of its actor is copied into a :class:`PolicyNet` together with the frozen
normalisation statistics, so the saved policy maps *raw* environment observations to actions and
needs neither learning library to run. The same module is exported to ONNX.

A saved policy is two files: ``policy.pt`` (a ``state_dict``: tensors only, read with
``weights_only=True``) and ``policy.json`` (the architecture and where the policy comes from).
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import torch
from torch import nn

from parawalk.utils.io import atomic_open, read_json, write_json

ACTIVATIONS: dict[str, type[nn.Module]] = {"elu": nn.ELU, "tanh": nn.Tanh}
OBS_CLIP = 10.0
"""Normalised observations are clipped to +-OBS_CLIP, in training and in deployment alike."""


def mlp(in_dim: int, hidden: tuple[int, ...], out_dim: int, activation: str) -> nn.Sequential:
    """Linear layers with ``activation`` between them (none after the output layer)."""
    layers: list[nn.Module] = []
    dims = (in_dim, *hidden)
    for a, b in zip(dims[:-1], dims[1:], strict=True):
        layers += [nn.Linear(a, b), ACTIVATIONS[activation]()]
    layers.append(nn.Linear(dims[-1], out_dim))
    return nn.Sequential(*layers)


def linear_layers(module: nn.Module) -> list[nn.Linear]:
    """The ``nn.Linear`` layers of a module, in registration (forward) order."""
    return [m for m in module.modules() if isinstance(m, nn.Linear)]


@torch.no_grad()
def copy_linear_weights(src: list[nn.Linear], dst: list[nn.Linear]) -> None:
    """Copy weights between two MLPs of the same shapes (e.g. a clone into a learner's actor)."""
    if len(src) != len(dst):
        raise ValueError(f"cannot copy {len(src)} linear layers into {len(dst)}")
    for a, b in zip(src, dst, strict=True):
        if a.weight.shape != b.weight.shape:
            raise ValueError(
                f"layer shapes differ: {tuple(a.weight.shape)} vs {tuple(b.weight.shape)}"
            )
        b.weight.copy_(a.weight)
        b.bias.copy_(a.bias)


class PolicyNet(nn.Module):
    """Deterministic actor on raw observations.

    ``action = clip(mlp(clip((obs - mean) / std, +-OBS_CLIP)), low, high)``.
    """

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        hidden: tuple[int, ...],
        activation: str = "elu",
    ) -> None:
        super().__init__()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        self.hidden, self.activation = tuple(hidden), activation
        self.register_buffer("obs_mean", torch.zeros(obs_dim))
        self.register_buffer("obs_std", torch.ones(obs_dim))
        self.register_buffer("action_low", -torch.ones(act_dim))
        self.register_buffer("action_high", torch.ones(act_dim))
        self.mlp = mlp(obs_dim, self.hidden, act_dim, activation)

    def normalize(self, obs: torch.Tensor) -> torch.Tensor:
        """The observation as the MLP was trained on it: frozen affine map, then clipped."""
        return torch.clamp((obs - self.obs_mean) / self.obs_std, -OBS_CLIP, OBS_CLIP)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Actions for a batch of raw observations, within the action bounds."""
        out = self.mlp(self.normalize(obs))
        return torch.maximum(torch.minimum(out, self.action_high), self.action_low)

    def architecture(self) -> dict[str, Any]:
        """What :func:`load_policy_net` needs to rebuild the module (written to policy.json)."""
        return {
            "obs_dim": self.obs_dim,
            "act_dim": self.act_dim,
            "hidden": list(self.hidden),
            "activation": self.activation,
        }


def save_policy(path: str | Path, net: PolicyNet, metadata: dict[str, Any]) -> Path:
    """Atomically write ``policy.pt`` and ``policy.json`` into the directory ``path``."""
    path = Path(path)
    with atomic_open(path / "policy.pt", "wb") as f:
        torch.save(net.state_dict(), f)
    write_json(path / "policy.json", {**metadata, "architecture": net.architecture()})
    return path / "policy.pt"


def load_tensors(path: str | Path, what: str, device: str = "cpu") -> Any:
    """The tensors, numbers and strings of a file written with ``torch.save`` (a policy, a
    checkpoint), read without unpickling code (``weights_only=True``).

    Raises:
        FileNotFoundError: no file at ``path``.
        ValueError: an empty, truncated or damaged file, or one that is not ``what`` (the
            message names the file: torch's own would not).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no {what} at {path}")
    if path.stat().st_size == 0:
        raise ValueError(f"{path}: empty file, not a {what}")
    try:
        return torch.load(path, map_location=device, weights_only=True)
    except (EOFError, RuntimeError, KeyError, OSError, pickle.UnpicklingError) as exc:
        reason = " ".join(str(exc).split(". ")[0].split()) or type(exc).__name__
        raise ValueError(f"{path}: truncated or damaged {what} ({reason})") from exc


def policy_files(path: str | Path) -> tuple[Path, Path]:
    """``(policy.pt, policy.json)`` of a run directory, a policy directory or either file."""
    given = Path(path)
    if not given.exists() and given.suffix not in (".pt", ".json"):
        raise FileNotFoundError(f"no policy at {given}: no such run, folder or file")
    path = given / "policy.pt" if given.is_dir() else given
    weights, meta = path.with_suffix(".pt"), path.with_suffix(".json")
    for p in (weights, meta):
        if not p.is_file():
            raise FileNotFoundError(f"no policy at {given}: {p} is missing")
    return weights, meta


def load_policy_net(path: str | Path) -> tuple[PolicyNet, dict[str, Any]]:
    """The :class:`PolicyNet` saved at ``path`` (see :func:`policy_files`) and its metadata.

    Raises:
        FileNotFoundError: no ``policy.pt`` or ``policy.json`` there.
        ValueError: either file is empty, damaged, or they do not fit each other (the message
            names the file).
    """
    weights, meta_path = policy_files(path)
    meta = read_json(meta_path, "policy description")
    try:
        arch = meta["architecture"]
        net = PolicyNet(arch["obs_dim"], arch["act_dim"], tuple(arch["hidden"]), arch["activation"])
    except (KeyError, TypeError, ValueError) as exc:
        raise ValueError(f"{meta_path}: no valid 'architecture' ({exc!r})") from exc
    state = load_tensors(weights, "policy")
    try:
        net.load_state_dict(state)
    except (RuntimeError, TypeError, AttributeError) as exc:
        reason = " ".join(str(exc).split())
        raise ValueError(
            f"{weights}: does not fit the architecture in {meta_path} ({reason})"
        ) from exc
    return net.eval(), meta
