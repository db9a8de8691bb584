"""File form of the configuration tree: nested dataclasses to plain JSON data and back.

Every configuration of the package (``RobotCfg``, ``TaskCfg``, ``OcpCfg``, ``TrainCfg`` and the
trees that hold them) is a dataclass of numbers, strings, booleans, tuples, ``None`` and other
such dataclasses. :func:`to_dict` writes one as plain data; :func:`from_dict` rebuilds it from
the field types, so ``from_dict(type(cfg), to_dict(cfg)) == cfg`` for every configuration, and a
key that no field has is an error that names it (a typo never passes silently). A field that
holds code rather than data (a reward term's function, marked :data:`CODE`) is left out of the
file form and read back from the default it was written with. A configuration that renamed a
field lists the old names in a ``RENAMED`` class attribute (old -> new), so that the files
written before still read.
"""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

T = TypeVar("T")

#: the metadata of a field that holds code, not data: ``field(metadata=CODE)``
CODE = {"file": False}


def to_dict(cfg: Any) -> dict[str, Any]:
    """Plain data of a configuration dataclass (tuples become lists in JSON), without its
    :data:`CODE` fields."""
    if not dataclasses.is_dataclass(cfg) or isinstance(cfg, type):
        raise TypeError(f"not a configuration dataclass: {cfg!r}")
    return _plain(cfg)


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {
            f.name: _plain(getattr(value, f.name))
            for f in dataclasses.fields(value)
            if f.metadata.get("file", True)
        }
    if isinstance(value, list | tuple):
        return type(value)(_plain(v) for v in value)
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _default(f: dataclasses.Field) -> Any:
    """A field's default value (``None`` when it has none)."""
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return None


def from_dict(cls: type[T], data: dict[str, Any], where: str = "", base: Any = None) -> T:
    """Rebuild a ``cls`` from :func:`to_dict`'s data. Fields left out keep their defaults: those
    of ``base`` when given, else the field's default, so that a nested configuration left out
    in part keeps the rest of its parent's default (a reward term given only its weight keeps
    its function, kernel and scale).

    Raises:
        ValueError: a key that is not a field of ``cls`` (the message gives its path), or a
            value of the wrong kind.
    """
    if not isinstance(data, dict):
        raise ValueError(f"{where or cls.__name__}: expected a mapping, not {type(data).__name__}")
    renamed = getattr(cls, "RENAMED", {})
    both = sorted(
        f"{where}{old} and {where}{new}"
        for old, new in renamed.items()
        if old in data and new in data
    )
    if both:
        raise ValueError(f"{cls.__name__}: {', '.join(both)} name one option; give only the second")
    data = {renamed.get(k, k): v for k, v in data.items()}
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(
            f"unknown option(s) {', '.join(f'{where}{k}' for k in unknown)} of {cls.__name__}; "
            f"its options: {', '.join(fields)}"
        )
    kwargs = {
        k: _value(
            hints[k],
            v,
            f"{where}{k}",
            getattr(base, k) if base is not None else _default(fields[k]),
        )
        for k, v in data.items()
    }
    return dataclasses.replace(base, **kwargs) if base is not None else cls(**kwargs)


def _value(hint: Any, value: Any, where: str, default: Any = None) -> Any:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        errors = []
        for arg in args:
            if arg is type(None):
                continue
            try:
                return _value(arg, value, where, default)
            except (TypeError, ValueError) as exc:
                errors.append(str(exc))
        raise ValueError(f"{where}: {value!r} fits none of {hint} ({'; '.join(errors)})")
    if dataclasses.is_dataclass(hint):
        if isinstance(value, hint):
            return value
        base = default if isinstance(default, hint) else None
        return from_dict(hint, value, f"{where}.", base)
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ValueError(f"{where}: expected a sequence, not {value!r}")
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_value(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        if len(args) != len(value):
            raise ValueError(f"{where}: expected {len(args)} values, not {len(value)}")
        return tuple(
            _value(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value, strict=True))
        )
    if origin is typing.Literal:
        if value not in typing.get_args(hint):
            raise ValueError(f"{where}: {value!r} is not one of {typing.get_args(hint)}")
        return value
    if hint is float:
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise ValueError(f"{where}: expected a number, not {value!r}")
        return float(value)
    if hint in (int, str, bool) and not isinstance(value, hint):
        raise ValueError(f"{where}: expected {hint.__name__}, not {value!r}")
    if hint is int and isinstance(value, bool):
        raise ValueError(f"{where}: expected int, not {value!r}")
    return value


def save(cfg: Any, path: str | Path) -> Path:
    """Write a configuration as JSON, atomically."""
    from parawalk.utils.io import write_json

    write_json(path, to_dict(cfg))
    return Path(path)


def load(cls: type[T], path: str | Path) -> T:
    """Read a configuration written by :func:`save` (errors name the file)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"cannot read the configuration {path}: {exc}") from exc
    except UnicodeDecodeError:
        raise ValueError(f"cannot read the configuration {path}: not a text (JSON) file") from None
    try:
        return from_dict(cls, data)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from exc


def to_flags(cfg: Any, default: Any, prefix: str = "") -> list[str]:
    """Command-line options (the generated CLI's, ``--gait.speed 0.7``) that turn ``default``
    into ``cfg``: the fields that differ, by their path in the tree, so that a result file can
    record the command that reproduces it."""
    flags: list[str] = []
    for f in dataclasses.fields(cfg):
        value, base = getattr(cfg, f.name), getattr(default, f.name)
        name = f"{prefix}{f.name.replace('_', '-')}"
        if value == base:
            continue
        if dataclasses.is_dataclass(value) and type(value) is type(base):
            flags += to_flags(value, base, f"{name}.")
        elif isinstance(value, bool):
            head, _, leaf = name.rpartition(".")
            flags.append(f"--{name}" if value else f"--{head + '.' if head else ''}no-{leaf}")
        elif isinstance(value, tuple):
            flags += [f"--{name}", *(repr(v) if isinstance(v, float) else str(v) for v in value)]
        else:
            flags += [f"--{name}", repr(value) if isinstance(value, float) else str(value)]
    return flags
