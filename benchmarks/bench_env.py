"""Throughput of the walking environment beside raw MuJoCo, and closure violation under random
actions.

Run: ``python benchmarks/bench_env.py [--steps 1000] [--repeat 3] [--closure-steps 10000]
[--open-loop-episodes 32] [--json out.json]``

For each actuation it reports, in the same process and on the same model (throughputs: best of
``--repeat`` interleaved runs, against the load of a shared machine):

- one environment with random actions: env steps/s and physics steps/s;
- raw ``mj_step`` throughput on the same trajectory (same controls and resets, one
  ``mj_step(model, data, nstep=frame_skip)`` call per policy step);
- the Python overhead: env wall time over raw ``mj_step`` wall time on that trajectory;
- two environments in an ``AsyncVectorEnv`` (one process each, two cores): env steps/s;
- (a model with loop closures) the largest weld violation over ``--closure-steps``
  random-action steps;
- the reference's open loop: mean return and duration of ``--open-loop-episodes`` episodes of
  zero residual action from random reset times (the baseline of ``parawalk bench rl``'s
  threshold).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import mujoco
import numpy as np

from parawalk.envs.vector import make_vector_env
from parawalk.envs.walk_env import WalkEnv
from parawalk.robots import VARIANTS


def env_steps(env: WalkEnv, steps: int, seed: int = 0) -> dict:
    """Env steps/s with random actions, the largest closure violation (m, rad), the number of
    non-finite steps, and what the physics did (controls, states after resets) for a replay."""
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    start_state = (env.data.qpos.copy(), env.data.qvel.copy(), env.data.ctrl.copy())
    ctrls, resets = [], {}
    worst_pos = worst_rot = 0.0
    bad = 0
    start = time.perf_counter()
    for i, action in enumerate(actions):
        obs, _, terminated, truncated, info = env.step(action)
        ctrls.append(env.data.ctrl.copy())
        worst_pos = max(worst_pos, info["closure_pos"])
        worst_rot = max(worst_rot, info["closure_rot"])
        bad += int(not np.all(np.isfinite(obs)) or info["unstable"])
        if terminated or truncated:
            env.reset()
            resets[i] = (env.data.qpos.copy(), env.data.qvel.copy())
    elapsed = time.perf_counter() - start
    return {
        "rate": steps / elapsed,
        "closure_pos": worst_pos,
        "closure_rot": worst_rot,
        "bad": bad,
        "replay": (start_state, ctrls, resets),
    }


def raw_mj_step(env: WalkEnv, replay: tuple) -> float:
    """Physics steps/s of ``mj_step`` alone on the same trajectory as :func:`env_steps` (same
    controls, same resets), one ``mj_step(model, data, nstep=frame_skip)`` per policy step."""
    (qpos, qvel, ctrl), ctrls, resets = replay
    m, d = env.model, env.data
    mujoco.mj_resetData(m, d)
    d.qpos[:], d.qvel[:], d.ctrl[:] = qpos, qvel, ctrl
    mujoco.mj_forward(m, d)
    start = time.perf_counter()
    for i, c in enumerate(ctrls):
        d.ctrl[:] = c
        mujoco.mj_step(m, d, nstep=env.frame_skip)
        if i in resets:
            mujoco.mj_resetData(m, d)
            d.qpos[:], d.qvel[:] = resets[i]
            mujoco.mj_forward(m, d)
    return len(ctrls) * env.frame_skip / (time.perf_counter() - start)


def vector_steps(actuation: str, steps: int, num_envs: int = 2) -> float:
    """Env steps/s (all envs together) of an ``AsyncVectorEnv`` with random actions."""
    envs = make_vector_env(num_envs, asynchronous=True, seed=0, actuation=actuation)
    try:
        rng = np.random.default_rng(0)
        actions = rng.uniform(-1, 1, (steps, *envs.action_space.shape))
        envs.step(actions[0])
        start = time.perf_counter()
        for a in actions:
            envs.step(a)
        return steps * num_envs / (time.perf_counter() - start)
    finally:
        envs.close()


def open_loop(env: WalkEnv, episodes: int) -> tuple[float, float]:
    """Mean return and duration (s) of zero-action episodes from random reset times (seeds 0..)."""
    returns, durations = [], []
    for seed in range(episodes):
        env.reset(seed=seed)
        total, steps, done = 0.0, 0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape))
            total, steps, done = total + reward, steps + 1, terminated or truncated
        returns.append(total)
        durations.append(steps * env.dt)
    return float(np.mean(returns)), float(np.mean(durations))


def main() -> None:
    """Measure each actuation and print (and optionally write) the numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000, help="env steps per throughput run")
    parser.add_argument(
        "--repeat", type=int, default=3, help="throughput runs; the best of each is kept"
    )
    parser.add_argument("--closure-steps", type=int, default=10_000)
    parser.add_argument("--open-loop-episodes", type=int, default=32)
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args()

    results = {}
    for actuation in VARIANTS:
        env = WalkEnv(actuation=actuation)
        rate = raw = vec = 0.0
        for _ in range(args.repeat):  # interleaved, so both see the same machine load
            run = env_steps(env, args.steps)
            rate = max(rate, run["rate"])
            raw = max(raw, raw_mj_step(env, run["replay"]))
            vec = max(vec, vector_steps(actuation, args.steps // 2))
        row = {
            "timestep_s": env.model.opt.timestep,
            "frame_skip": env.frame_skip,
            "raw_mj_step_per_s": raw,
            "env_steps_per_s": rate,
            "env_physics_steps_per_s": rate * env.frame_skip,
            "python_overhead_ratio": raw / (rate * env.frame_skip),
            "async_2_env_steps_per_s": vec,
        }
        if env.robot.closures:
            run = env_steps(env, args.closure_steps, seed=1)
            row.update(
                closure_steps=args.closure_steps,
                closure_pos_max_m=run["closure_pos"],
                closure_rot_max_rad=run["closure_rot"],
                non_finite_steps=run["bad"],
            )
        row["open_loop_return"], row["open_loop_duration_s"] = open_loop(
            env, args.open_loop_episodes
        )
        results[actuation] = row
        print(f"{actuation}:")
        for key, value in row.items():
            print(
                f"  {key:<26} {value:.4g}" if isinstance(value, float) else f"  {key:<26} {value}"
            )
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
