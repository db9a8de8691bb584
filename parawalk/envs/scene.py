"""The MuJoCo scene of a walking task: the robot's MJCF plus a floor and a light.

The robot file stays the one description shared with Pinocchio; :func:`build_model` adds what
the simulation needs around it and applies the physics settings of a
:class:`~parawalk.envs.config.SimCfg`.
"""

from __future__ import annotations

import mujoco

from parawalk.envs.config import SimCfg
from parawalk.robots import Robot

#: name of the floor geom (domain randomisation and contact forces look it up)
FLOOR = "floor"


def build_model(robot: Robot, sim: SimCfg) -> mujoco.MjModel:
    """The robot's MJCF plus a floor and a light, with the physics settings of ``sim``.

    The loop-closure welds get the stiffness of ``sim`` (their weld points come from the robot
    file, the same closures as Pinocchio's). Actuator control ranges are lifted (the joint ranges
    still apply) so that a feed-forward torque can be sent as a target offset; the force range
    stays the motors' torque limits.
    """
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    spec.option.timestep = sim.timestep
    spec.worldbody.add_geom(
        name=FLOOR,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        material="grid" if any(m.name == "grid" for m in spec.materials) else "",
        contype=1,
        conaffinity=1,
        condim=3,
        friction=[sim.floor_friction, 0.005, 0.0001],
    )
    spec.worldbody.add_light(
        pos=[0, 0, 3],
        dir=[0, 0, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.7, 0.7, 0.7],
    )
    for act in spec.actuators:
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    for eq in spec.equalities:
        if eq.type != mujoco.mjtEq.mjEQ_WELD:
            continue
        eq.solref = list(sim.closure_solref)
        eq.solimp = [*sim.closure_solimp, 0.5, 2.0]
    return spec.compile()
