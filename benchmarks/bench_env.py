"""Throughput of the walking environment beside raw MuJoCo, and closure violation under random
actions.

Run: ``python benchmarks/bench_env.py [--steps 2000] [--closure-steps 10000] [--json out.json]``

For each actuation it reports, in the same process and on the same model:

- raw ``mj_step`` throughput (physics steps/s, ``mj_step(model, data, nstep)`` in C);
- one environment with random actions: env steps/s and physics steps/s;
- the Python overhead: wall time per physics step in the env over raw ``mj_step``'s;
- two environments in an ``AsyncVectorEnv`` (one process each, two cores): env steps/s;
- (complete model) the largest weld violation over ``--closure-steps`` random-action steps.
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


def raw_mj_step(env: WalkEnv, steps: int) -> float:
    """Physics steps/s of ``mj_step`` alone, holding the reset controls."""
    env.reset(seed=0)
    start = time.perf_counter()
    mujoco.mj_step(env.model, env.data, nstep=steps)
    return steps / (time.perf_counter() - start)


def env_steps(env: WalkEnv, steps: int, seed: int = 0) -> tuple[float, float, float, int]:
    """Env steps/s with random actions; largest closure violation (m, rad); NaN count."""
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    worst_pos = worst_rot = 0.0
    bad = 0
    start = time.perf_counter()
    for action in actions:
        obs, _, terminated, truncated, info = env.step(action)
        worst_pos = max(worst_pos, info["closure_pos"])
        worst_rot = max(worst_rot, info["closure_rot"])
        bad += int(not np.all(np.isfinite(obs)) or info["unstable"])
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start), worst_pos, worst_rot, bad


def vector_steps(actuation: str, steps: int, num_envs: int = 2) -> float:
    """Env steps/s (all envs together) of an ``AsyncVectorEnv`` with random actions."""
    envs = make_vector_env(num_envs, asynchronous=True, seed=0, actuation=actuation)
    try:
        rng = np.random.default_rng(0)
        actions = rng.uniform(-1, 1, (steps, num_envs, 12))
        envs.step(actions[0])
        start = time.perf_counter()
        for a in actions:
            envs.step(a)
        return steps * num_envs / (time.perf_counter() - start)
    finally:
        envs.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="env steps per throughput run")
    parser.add_argument("--closure-steps", type=int, default=10_000)
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args()

    results = {}
    for actuation in ("complete", "simplified"):
        env = WalkEnv(actuation=actuation)
        raw = raw_mj_step(env, args.steps * env.frame_skip)
        rate, *_ = env_steps(env, args.steps)
        vec = vector_steps(actuation, args.steps // 2)
        row = {
            "timestep_s": env.model.opt.timestep,
            "frame_skip": env.frame_skip,
            "raw_mj_step_per_s": raw,
            "env_steps_per_s": rate,
            "env_physics_steps_per_s": rate * env.frame_skip,
            "python_overhead_ratio": raw / (rate * env.frame_skip),
            "async_2_env_steps_per_s": vec,
        }
        if actuation == "complete":
            _, pos, rot, bad = env_steps(env, args.closure_steps, seed=1)
            row.update(
                closure_steps=args.closure_steps,
                closure_pos_max_m=pos,
                closure_rot_max_rad=rot,
                non_finite_steps=bad,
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
