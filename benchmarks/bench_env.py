"""Throughput of the walking environments beside raw MuJoCo, and loop closures under random
actions.

Run: ``python benchmarks/bench_env.py [--steps 1000] [--repeat 3] [--worlds 8 32]
[--threads 1 2] [--closure-steps 10000] [--open-loop-episodes 32] [--warp 0] [--json out.json]``

For each actuation it reports, in the same process and on the same model (throughputs: best of
``--repeat`` interleaved runs, against the load of a shared machine):

- one ``gym.make`` environment with random actions: env steps/s;
- raw ``mj_step`` on the same trajectory (same controls and resets, one
  ``mj_step(model, data, nstep=frame_skip)`` per policy step) and the environment's overhead:
  its step time over raw ``mj_step``'s;
- the batched environment (``gym.make_vec``'s vector entry point) at ``--worlds`` worlds and
  ``--threads`` physics threads: env steps/s of all worlds together, and over the single
  ``gym.make`` environment's; with one thread, its time per world-step over raw ``mj_step``'s
  (the overhead per world once the numpy work is shared by the worlds);
- two ``gym.make`` environments in an ``AsyncVectorEnv`` (one process each): env steps/s;
- (a model with loop closures) the largest weld opening over ``--closure-steps`` random-action
  steps, at every physics substep (``info["closure_pos"]``);
- the reference's open loop: mean return and duration of ``--open-loop-episodes`` episodes of
  zero residual action from random reset times (the baseline of ``parawalk bench rl``'s
  threshold), and its falls per 3000 steps;
- with ``--warp N``: the batched environment on MuJoCo Warp with ``N`` worlds (its first call
  compiles the kernels; the ``warp`` extra, and a GPU to be fast).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

import parawalk  # noqa: F401  (registers the environments)
from parawalk.envs import ENV_ID
from parawalk.envs.vector import make_vector_env
from parawalk.robots import VARIANTS


def env_steps(env: gym.Env, steps: int, seed: int = 0) -> dict:
    """Env steps/s of ``env`` (a ``gym.make`` environment) with random actions, the largest
    closure opening (m, rad), the number of non-finite steps, and what the physics did (controls,
    states after resets) for a replay."""
    walk = env.unwrapped
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    start_state = (walk.data.qpos.copy(), walk.data.qvel.copy(), walk.data.ctrl.copy())
    ctrls, resets = [], {}
    worst_pos = worst_rot = 0.0
    bad = 0
    start = time.perf_counter()
    for i, action in enumerate(actions):
        obs, _, terminated, truncated, info = env.step(action)
        ctrls.append(walk.task.ctrl[0].copy())  # the controls of the step (no latency here)
        worst_pos = max(worst_pos, info["closure_pos"])
        worst_rot = max(worst_rot, info["closure_rot"])
        bad += int(not np.all(np.isfinite(obs)) or info["unstable"])
        if terminated or truncated:
            env.reset()
            resets[i] = (walk.data.qpos.copy(), walk.data.qvel.copy())
    elapsed = time.perf_counter() - start
    return {
        "rate": steps / elapsed,
        "closure_pos": worst_pos,
        "closure_rot": worst_rot,
        "bad": bad,
        "replay": (start_state, ctrls, resets),
    }


def raw_mj_step(model: mujoco.MjModel, frame_skip: int, replay: tuple) -> float:
    """Physics steps/s of ``mj_step`` alone on the trajectory of :func:`env_steps` (same
    controls, same resets), one ``mj_step(model, data, nstep=frame_skip)`` per policy step."""
    (qpos, qvel, ctrl), ctrls, resets = replay
    d = mujoco.MjData(model)
    d.qpos[:], d.qvel[:], d.ctrl[:] = qpos, qvel, ctrl
    mujoco.mj_forward(model, d)
    start = time.perf_counter()
    for i, c in enumerate(ctrls):
        d.ctrl[:] = c
        mujoco.mj_step(model, d, nstep=frame_skip)
        if i in resets:
            mujoco.mj_resetData(model, d)
            d.qpos[:], d.qvel[:] = resets[i]
            mujoco.mj_forward(model, d)
    return len(ctrls) * frame_skip / (time.perf_counter() - start)


def batched_steps(envs: gym.vector.VectorEnv, steps: int) -> float:
    """Env steps/s (all worlds together) of a vector env with random actions, ``steps`` per
    world."""
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, *envs.action_space.shape))
    envs.reset(seed=0)
    envs.step(actions[0])
    start = time.perf_counter()
    for a in actions:
        envs.step(a)
    return steps * envs.num_envs / (time.perf_counter() - start)


def open_loop(env: gym.Env, episodes: int) -> tuple[float, float, float]:
    """Mean return, mean duration (s) and falls per 3000 steps of zero-action episodes from
    random reset times (seeds 0..)."""
    returns, durations, falls, total_steps = [], [], 0, 0
    for seed in range(episodes):
        env.reset(seed=seed)
        total, steps, done = 0.0, 0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape))
            total, steps, done = total + reward, steps + 1, terminated or truncated
        returns.append(total)
        durations.append(steps * env.unwrapped.dt)
        falls += int(terminated)
        total_steps += steps
    return float(np.mean(returns)), float(np.mean(durations)), 3000.0 * falls / total_steps


def main() -> None:
    """Measure each actuation and print (and optionally write) the numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000, help="env steps per throughput run")
    parser.add_argument(
        "--repeat", type=int, default=3, help="throughput runs; the best of each is kept"
    )
    parser.add_argument("--worlds", type=int, nargs="+", default=[8, 32])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--closure-steps", type=int, default=10_000)
    parser.add_argument("--open-loop-episodes", type=int, default=32)
    parser.add_argument("--warp", type=int, default=0, help="MuJoCo Warp worlds (0: skip)")
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args()

    results = {}
    for actuation in VARIANTS:
        env = gym.make(ENV_ID, actuation=actuation)
        walk = env.unwrapped
        batched = {
            (n, t): gym.make_vec(ENV_ID, num_envs=n, actuation=actuation, num_threads=t)
            for n in args.worlds
            for t in args.threads
        }
        rate = raw = vec = 0.0
        rates = dict.fromkeys(batched, 0.0)
        for _ in range(args.repeat):  # interleaved, so all see the same machine load
            run = env_steps(env, args.steps)
            rate = max(rate, run["rate"])
            raw = max(raw, raw_mj_step(walk.model, walk.frame_skip, run["replay"]))
            for key, envs in batched.items():
                rates[key] = max(rates[key], batched_steps(envs, max(1, args.steps // key[0])))
            async_envs = make_vector_env(2, asynchronous=True, seed=0, actuation=actuation)
            try:
                vec = max(vec, batched_steps(async_envs, args.steps // 2))
            finally:
                async_envs.close()
        row = {
            "timestep_s": walk.model.opt.timestep,
            "frame_skip": walk.frame_skip,
            "raw_mj_step_per_s": raw,
            "env_steps_per_s": rate,
            "env_overhead_ratio": raw / (rate * walk.frame_skip),
            "async_2_env_steps_per_s": vec,
        }
        for (n, t), value in rates.items():
            row[f"batched_{n}w_{t}t_steps_per_s"] = value
            row[f"batched_{n}w_{t}t_over_single"] = value / rate
            if t == 1:  # one thread: the time per world-step over raw mj_step's
                row[f"batched_{n}w_1t_overhead_ratio"] = raw / (value * walk.frame_skip)
        if args.warp:
            warp = gym.make_vec(ENV_ID, num_envs=args.warp, actuation=actuation, backend="warp")
            batched_steps(warp, 1)  # compiles the kernels
            row[f"warp_{args.warp}w_steps_per_s"] = batched_steps(warp, 10)
        if walk.robot.closures:
            run = env_steps(env, args.closure_steps, seed=1)
            row.update(
                closure_steps=args.closure_steps,
                closure_pos_max_m=run["closure_pos"],
                closure_rot_max_rad=run["closure_rot"],
                non_finite_steps=run["bad"],
            )
        (
            row["open_loop_return"],
            row["open_loop_duration_s"],
            row["open_loop_falls_per_3000_steps"],
        ) = open_loop(env, args.open_loop_episodes)
        results[actuation] = row
        print(f"{actuation}:")
        for key, value in row.items():
            print(
                f"  {key:<32} {value:.4g}" if isinstance(value, float) else f"  {key:<32} {value}"
            )
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
