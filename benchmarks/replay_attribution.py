"""Zero-residual replay of a task's references on both robot models: how long the reference's
own feed-forward and PD keep each robot up, with no policy.

Run: ``python benchmarks/replay_attribution.py [--task Walk] [--episodes 32] [--ablations]
[--json out.json]``

Three replays of the task's default references, each from ``--episodes`` random reference times
(seeds 0..; the task's reset distribution), action 0:

- ``simplified``: the simplified reference on the simplified robot;
- ``complete``: the complete reference on the complete robot;
- ``simplified_on_complete``: the simplified reference converted by closed-loop inverse
  kinematics (``parawalk.gaits``' conversion, as a serial policy is deployed) on the complete
  robot.

With ``--ablations``, the simplified robot is replayed again with its serial actuators edited
(a temporary copy of its file), to attribute what its impedance rule changes:

- ``simplified_motor_gains``: the motors' own PD gains on the serial joints (150/4 at the knee,
  60/2 at the ankle), instead of the motors' stiffness and damping reflected through the
  linkages at the nominal pose; the back-EMF kept;
- ``simplified_no_back_emf``: the reflected gains without the back-EMF (no torque-speed
  envelope: its excess is then not zero);
- ``simplified_reflected_armature``: the motors' armature reflected through the linkages at
  the nominal pose added to the serial joints (the knee and ankle have none in the serial
  model, the OCP's as MuJoCo's);
- ``simplified_motor_gains_no_back_emf``: both (the previous version's serial actuators but for
  the knee's damping, 4.4 here against its servo gain of 4.0 then).

Per replay it prints the mean time up with a 95 % interval (Student t over the episodes), the
episodes that fall, the largest loop opening at any physics substep and the largest excess of a
motor over its torque-speed envelope at any substep (``info["envelope_excess"]``, N m).
``--json`` writes the rows with how they were made (task, commit, versions).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

import parawalk  # noqa: F401  (registers the environments)
from parawalk.envs import TASKS, env_id
from parawalk.gaits.conversion import complete_gait_path
from parawalk.robots import ROBOTS, load
from parawalk.utils.io import write_record
from parawalk.utils.stats import interval

#: the ablations of the simplified robot's actuators: (the motors' gains, the back-EMF, the
#: motors' reflected armature)
ABLATIONS = {
    "simplified_motor_gains": (True, True, False),
    "simplified_no_back_emf": (False, False, False),
    "simplified_motor_gains_no_back_emf": (True, False, False),
    "simplified_reflected_armature": (False, True, True),
}


def replay(env: gym.Env, episodes: int) -> dict:
    """Zero-action episodes from random reset times (seeds 0..): times up, falls, the largest
    loop opening and envelope excess at any substep."""
    durations, falls, opening, excess = [], 0, 0.0, 0.0
    for seed in range(episodes):
        env.reset(seed=seed)
        steps, done = 0, False
        while not done:
            _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
            steps, done = steps + 1, terminated or truncated
            opening = max(opening, float(info["closure_pos"]))
            excess = max(excess, float(info["envelope_excess"]))
        durations.append(steps * env.unwrapped.dt)
        falls += int(terminated)
    mean, low, high = interval(durations)
    return {
        "episodes": episodes,
        "duration_s": mean,
        "duration_ci95_s": [low, high],
        "falls": falls,
        "closure_pos_max_m": opening,
        "envelope_excess_max_nm": excess,
    }


def format_table(task: str, rows: dict[str, dict]) -> str:
    """The replays in Markdown."""
    lines = [
        f"| replay ({task}) | time up s (95 % interval) | falls | loop opening mm "
        "| envelope excess N m |",
        "|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        low, high = r["duration_ci95_s"]
        lines.append(
            f"| {name} | {r['duration_s']:.2f} ({low:.2f} to {high:.2f}) "
            f"| {r['falls']}/{r['episodes']} | {1e3 * r['closure_pos_max_m']:.2f} "
            f"| {r['envelope_excess_max_nm']:.1e} |"
        )
    return "\n".join(lines)


def edited_simplified(
    robot: str, motor_gains: bool, back_emf: bool, armature: bool, out: Path
) -> Path:
    """A copy of ``robot``'s simplified file in ``out`` whose serial actuators have the gains of
    the motors that drive them (``motor_gains``; else their own, reflected), the back-EMF
    damping or none (``back_emf``), and the motors' armature reflected through the linkages
    at the nominal pose beyond the joint's own (``armature``)."""
    full = load(robot, "complete")
    complete = full.mj_model
    cfg = ROBOTS[robot].ROBOT_CFG
    serial = load(robot, "simplified")
    T_inv = np.linalg.inv(full.transmission_jacobian(full.q0))

    def armatures(model: mujoco.MjModel, joints: list[str]) -> np.ndarray:
        return np.array([model.dof_armature[model.jnt_dofadr[model.joint(j).id]] for j in joints])

    reflected = np.diag(T_inv.T @ np.diag(armatures(complete, full.motor_joints)) @ T_inv)
    own = armatures(serial.mj_model, serial.serial_joints)
    spec = mujoco.MjSpec.from_file(str(ROBOTS[robot].VARIANT_FILES["simplified"]))
    for act in spec.actuators:
        if armature:
            i = serial.serial_joints.index(act.name)
            act.armature = max(float(reflected[i] - own[i]), 0.0)
        kp, kd = act.gainprm[0], act.damping[0] - act.biasprm[2]
        if motor_gains:
            leg, joint = act.name.split("_", 1)
            motor = joint if joint in cfg.motors else cfg.linkage_of(joint).motors[0]
            m = complete.actuator(f"{leg}_{motor}")
            kp, kd = m.gainprm[0], complete.actuator_damping[m.id] - m.biasprm[2]
        damping = act.damping[0] if back_emf else 0.0
        # the servo's own velocity gain, as the robot files write it (Actuator.servo_kd)
        act.gainprm[0], act.biasprm[1], act.biasprm[2] = kp, -kp, -max(kd - damping, 0.0)
        act.damping[0] = damping
    path = out / f"{robot}_simplified_{int(motor_gains)}{int(back_emf)}{int(armature)}.xml"
    path.write_text(spec.to_xml())
    return path


def main() -> None:
    """Replay each model and print (and optionally write) the rows and their table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="Walk", choices=sorted(TASKS))
    parser.add_argument("--episodes", type=int, default=32)
    parser.add_argument("--ablations", action="store_true", help="also the simplified ablations")
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args()

    task = TASKS[args.task].config
    with tempfile.TemporaryDirectory() as work:
        converted = str(
            complete_gait_path(task.gait_files("simplified")[0], Path(work), task.robot)
        )
        setups = {
            "simplified": dataclasses.replace(task, actuation="simplified"),
            "complete": dataclasses.replace(task, actuation="complete"),
            "simplified_on_complete": dataclasses.replace(
                task, actuation="complete", gait=converted
            ),
        }
        files = {name: None for name in setups}
        if args.ablations:
            for name, flags in ABLATIONS.items():
                files[name] = edited_simplified(task.robot, *flags, Path(work))
                setups[name] = setups["simplified"]
        rows = {}
        variant_files = ROBOTS[task.robot].VARIANT_FILES
        shipped = dict(variant_files)
        for name, cfg in setups.items():
            # the robot loader reads the variant's file from the robot's table
            variant_files["simplified"] = files[name] or shipped["simplified"]
            env = gym.make(env_id(args.task), config=cfg, max_episode_steps=cfg.max_episode_steps)
            rows[name] = replay(env, args.episodes)
            env.close()
        variant_files.update(shipped)
    table = format_table(args.task, rows)
    print(table)
    if args.json:
        write_record(args.json, {"task": args.task, "rows": rows}, table)


if __name__ == "__main__":
    main()
