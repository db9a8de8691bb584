"""Shared fixtures: the default robot's variants (loaded once per session) and a short walk."""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import pytest

from parawalk.gaits import Gait
from parawalk.robots import DEFAULT_ROBOT, Robot, load


@cache
def _load(variant: str) -> Robot:
    return load(DEFAULT_ROBOT, variant)


@pytest.fixture(scope="session")
def robots() -> Callable[[str], Robot]:
    """``robots(variant)``: that variant of the default robot, loaded once per session."""
    return _load


@pytest.fixture(scope="session")
def tiny_gait() -> Gait:
    """A short walk (2 steps, 32 nodes) that keeps the OCP tests fast."""
    return Gait(
        n_steps=2, single_support_nodes=10, double_support_nodes=1, initial_nodes=5, final_nodes=5
    )
