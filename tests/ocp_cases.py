"""Shared fixtures of the OCP tests: the robot variants (loaded once) and a short walk."""

from __future__ import annotations

from functools import cache

from parawalk.robots import Robot, load

# A short walk (2 steps, 32 nodes) that keeps the tests fast.
TINY = {
    "n_steps": 2,
    "single_support_nodes": 10,
    "double_support_nodes": 1,
    "initial_nodes": 5,
    "final_nodes": 5,
}


@cache
def load_variant(variant: str) -> Robot:
    """The battobot variant, loaded once per test session."""
    return load("battobot", variant=variant)
