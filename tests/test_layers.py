"""The package's layers: no module imports a layer above its own.

From the bottom: ``utils``; ``robots``; ``dynamics``; ``gaits``; ``ocp`` and ``envs`` side by
side (neither imports the other); ``policies`` (on ``utils`` alone: a deployed policy needs
neither the simulator nor the optimal control) and ``mpc`` (on both ``ocp`` and ``envs``) side
by side; ``experiments``; ``training``. A package's own
``cli`` module is in its package's layer. On top, the command line that assembles them
(``parawalk.cli``, ``parawalk.demo``, every ``__main__``) and the root package, which may import
anything.

Imports are read from the source (AST) at any depth, inside functions included, so a lazy
import counts as much as one at the top of a module. Besides the package's own layers, the
third-party learning libraries are kept where they belong: nothing below ``policies`` imports
torch, and only ``training`` imports rsl-rl, Stable-Baselines3 or TensorDict.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "parawalk"

#: layer of each sub-package, from the bottom; equal ranks are side by side and may not import
#: each other
LAYERS = {
    "utils": 0,
    "robots": 1,
    "dynamics": 2,
    "gaits": 3,
    "ocp": 4,
    "envs": 4,
    "policies": 5,
    "mpc": 5,
    "experiments": 6,
    "training": 7,
}
#: sub-packages ``policies`` may import (the rest of its rank's rule would allow every layer
#: below)
POLICIES_IMPORT = {"utils", "policies"}
TORCH = {"torch"}
LEARNING = {"rsl_rl", "stable_baselines3", "tensordict"}


def modules() -> list[tuple[str, Path]]:
    """Dotted name and path of every module of the package."""
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out.append((".".join(parts), path))
    return out


def is_module(name: str) -> bool:
    """Whether the dotted ``name`` is a module or package of parawalk."""
    rel = Path(*name.split("."))
    return (PACKAGE.parent / rel).with_suffix(".py").is_file() or (
        PACKAGE.parent / rel / "__init__.py"
    ).is_file()


def imported(module: str, path: Path) -> set[str]:
    """Modules imported anywhere in ``path`` (relative imports resolved, ``from a import b``
    counted as ``a.b`` when that is a module)."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, *([base] if base else [])])
            for alias in node.names:
                full = f"{base}.{alias.name}"
                names.add(full if is_module(full) else base)
    return names


def layer(module: str) -> str | None:
    """The layer a parawalk module belongs to (``None``: the top, which may import anything)."""
    parts = module.split(".")
    if len(parts) < 2 or parts[1] not in LAYERS or parts[-1] == "__main__":
        return None
    return parts[1]


def violations(module: str, path: Path) -> list[str]:
    """What ``module`` imports against the layering."""
    own = layer(module)
    if own is None:
        return []
    found = []
    for name in sorted(imported(module, path)):
        top, _, rest = name.partition(".")
        if top in TORCH and LAYERS[own] < LAYERS["policies"]:
            found.append(f"{module} imports {name}: torch is for policies and training only")
        if top in LEARNING and own != "training":
            found.append(f"{module} imports {name}: the learning libraries are training's")
        if top != "parawalk" or not rest:
            continue  # a third-party module, or the root package (its __version__)
        target = layer(name)
        if target is None:
            found.append(f"{module} imports {name}, a command line")
        elif target == own:
            continue
        elif own == "policies" and target not in POLICIES_IMPORT:
            found.append(f"{module} imports {name}: policies build on utils alone")
        elif LAYERS[target] >= LAYERS[own]:
            found.append(f"{module} ({own}) imports {name} ({target}), not a layer below")
    return found


def test_layering() -> None:
    found = [v for module, path in modules() for v in violations(module, path)]
    assert not found, "\n".join(found)


@pytest.mark.parametrize(
    ("module", "source", "expected"),
    [
        ("parawalk.envs.walk_env", "def f():\n    import torch\n", "torch"),
        ("parawalk.envs.walk_env", "from parawalk.training import run\n", "not a layer below"),
        ("parawalk.ocp.solve", "from parawalk.envs import walk_env\n", "not a layer below"),
        ("parawalk.policies.networks", "from parawalk.robots import load\n", "utils alone"),
        ("parawalk.utils.io", "from ..robots import spec\n", "not a layer below"),
        ("parawalk.training.run", "from parawalk import cli\n", "a command line"),
        ("parawalk.envs.cli", "from parawalk.policies import load_policy\n", "not a layer below"),
        ("parawalk.gaits.extend", "import rsl_rl\n", "training's"),
    ],
)
def test_a_violation_is_found(module: str, source: str, expected: str, tmp_path: Path) -> None:
    """The check sees imports inside functions, relative imports and each kind of breach."""
    path = tmp_path / "module.py"
    path.write_text(source)
    assert any(expected in v for v in violations(module, path))
    assert not violations("parawalk.cli", path)  # the top command line may import anything


def test_every_sub_package_has_a_layer() -> None:
    """A sub-package outside :data:`LAYERS` would be read as the top and go unchecked."""
    packages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert packages == set(LAYERS)


def test_the_readme_layout_names_every_part_of_the_package() -> None:
    """The README's layout table has a row for every folder of the package and every module
    at its root."""
    readme = (PACKAGE.parent / "README.md").read_text()
    table = readme.split("## Layout", 1)[1].split("\n## ", 1)[0]
    folders = {p.name for p in PACKAGE.iterdir() if p.is_dir() and p.name != "__pycache__"}
    modules_ = {p.name for p in PACKAGE.glob("*.py") if not p.name.startswith("__")}
    missing = [f"parawalk/{f}/" for f in sorted(folders) if f"`parawalk/{f}/`" not in table]
    missing += [f"parawalk/{m}" for m in sorted(modules_) if f"`parawalk/{m}`" not in table]
    assert not missing, f"the README's layout table misses {missing}"
