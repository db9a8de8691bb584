"""The checks a configuration makes of its fields in ``__post_init__``: each raises a
``ValueError`` that names the field (``section.name``) and the value it refused, so that a bad
option is refused where it is given, before anything is built."""

from __future__ import annotations

import math


def check_choice(name: str, value: object, choices: object) -> None:
    """Raise ``ValueError`` unless ``value`` is one of ``choices`` (a tuple or a ``Literal``)."""
    options = getattr(choices, "__args__", choices)
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(str, options))}, not {value!r}")


def check_positive(section: str, **values: float | None) -> None:
    """Raise ``ValueError`` naming the first of ``values`` that is not a finite positive
    number (``None`` passes: the field's "off")."""
    for name, value in values.items():
        if value is not None and not 0 < value < math.inf:
            raise ValueError(f"{section}.{name} must be positive and finite, not {value!r}")


def _entries(value: float | tuple[float, ...]) -> tuple[float, ...]:
    """A field's numbers: the value itself, or each entry of a tuple field."""
    return tuple(value) if isinstance(value, tuple | list) else (value,)


def check_finite(section: str, **values: float | tuple[float, ...]) -> None:
    """Raise ``ValueError`` naming the first of ``values`` that is not a finite number (of a
    tuple field, one entry that is not)."""
    for name, value in values.items():
        if not all(math.isfinite(x) for x in _entries(value)):
            raise ValueError(f"{section}.{name} must be finite, not {value!r}")


def check_nonnegative(section: str, **values: float | tuple[float, ...]) -> None:
    """Raise ``ValueError`` naming the first of ``values`` that is not a finite number >= 0 (of
    a tuple field, one entry that is not)."""
    for name, value in values.items():
        if not all(0 <= x < math.inf for x in _entries(value)):
            raise ValueError(f"{section}.{name} must be finite and >= 0, not {value!r}")


def check_range(section: str, name: str, value: float, low: float, high: float) -> None:
    """Raise ``ValueError`` unless ``low <= value <= high`` (NaN is refused)."""
    if not low <= value <= high:
        raise ValueError(f"{section}.{name} must be in [{low:g}, {high:g}], not {value!r}")


def check_interval(
    section: str, name: str, interval: tuple[float, float], low: float, high: float
) -> None:
    """Raise ``ValueError`` unless ``interval`` is ``(a, b)`` with ``low <= a <= b <= high``."""
    a, b = interval
    if not low <= a <= b <= high:
        raise ValueError(
            f"{section}.{name} must be (low, high) with {low:g} <= low <= high <= {high:g}, "
            f"not {tuple(interval)!r}"
        )
