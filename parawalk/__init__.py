"""parawalk: closed-chain dynamics, optimal control and RL for walkers with parallel actuation.

The package follows the data flow of the project:

``robots`` (one description, read by Pinocchio and MuJoCo) -> ``dynamics`` (constrained dynamics of
closed kinematic chains and their analytical derivatives) -> ``ocp`` (walking optimal control with
Crocoddyl) -> ``gaits`` (reference gait files) -> ``envs`` (Gymnasium/MuJoCo environment) ->
``policies`` and ``training`` (PPO, warm-started from the OCP).
"""

import ctypes.util
import os

__version__ = "0.3.0"


def _headless_gl() -> None:
    """Without a display, let MuJoCo render off-screen: it picks its OpenGL back-end when it is
    first imported, from ``MUJOCO_GL``. A user's own choice is kept; else EGL, else OSMesa,
    whichever library this machine has."""
    if os.environ.get("DISPLAY") or os.environ.get("MUJOCO_GL"):
        return
    for backend, library in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if ctypes.util.find_library(library):
            os.environ["MUJOCO_GL"] = backend
            return


_headless_gl()

from parawalk.envs import register_envs  # noqa: E402  (registers parawalk/Walk-v0 with Gymnasium)

register_envs()
