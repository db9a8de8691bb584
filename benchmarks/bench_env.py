"""Throughput of the walking environments beside raw MuJoCo, and loop closures under random
actions.

Run: ``python benchmarks/bench_env.py [--steps 1000] [--repeat 3] [--worlds 8 32]
[--threads 1 2] [--closure-steps 10000] [--open-loop-episodes 32] [--warp 0]
[--out docs/bench/env/throughput.json]``

For each actuation it reports, in the same process and on the same model (throughputs: best of
``--repeat`` interleaved runs, against the load of a shared machine):

- one ``gym.make`` environment with random actions: env steps/s;
- raw ``mj_step`` on the same trajectory (same controls and resets, one
  ``mj_step(model, data, nstep=frame_skip)`` per policy step) and the environment's overhead:
  its step time over raw ``mj_step``'s;
- where that overhead goes, on the same trajectory: the environment's own physics
  (:class:`~parawalk.envs.physics.WorldPhysics`: the sensors recorded after every substep, then
  the position and velocity stages at the new state; beside it one world of the batched env's
  :class:`~parawalk.envs.physics.BatchPhysics`, the same results through the batch's calls),
  the resets (per step, at the run's rate of falls), and the rest, the task's numpy (reference,
  targets, observation and reward terms, measures, ends, info); the table gives them in µs a
  step too, with what :data:`SINGLE_ENV_BUDGET` leaves to the task once the physics and the
  resets are paid;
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

``--out`` writes the record (with the machine, the commit and the versions) and its table
beside it (``.md``); ``docs/env.md``'s measurements are generated from the committed one.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

import parawalk  # noqa: F401  (registers the environments)
from parawalk.envs import ENV_ID
from parawalk.envs.physics import BatchPhysics, WorldPhysics
from parawalk.envs.vector import make_vector_env
from parawalk.robots import VARIANTS
from parawalk.utils.io import write_record


def env_steps(env: gym.Env, steps: int, seed: int = 0) -> dict:
    """Env steps/s of ``env`` (a ``gym.make`` environment) with random actions, the time its
    resets took (s) and their number, the largest closure opening (m, rad), the number of
    non-finite steps, and what the physics did (controls, states after resets) for a replay."""
    walk = env.unwrapped
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    start_state = (walk.data.qpos.copy(), walk.data.qvel.copy(), walk.data.ctrl.copy())
    ctrls, resets = [], {}
    worst_pos = worst_rot = reset_time = 0.0
    bad = 0
    start = time.perf_counter()
    for i, action in enumerate(actions):
        obs, _, terminated, truncated, info = env.step(action)
        ctrls.append(walk.task.ctrl[0].copy())  # the controls of the step (no latency here)
        worst_pos = max(worst_pos, info["closure_pos"])
        worst_rot = max(worst_rot, info["closure_rot"])
        bad += int(not np.all(np.isfinite(obs)) or info["unstable"])
        if terminated or truncated:
            reset_start = time.perf_counter()
            env.reset()
            reset_time += time.perf_counter() - reset_start
            resets[i] = (walk.data.qpos.copy(), walk.data.qvel.copy())
    elapsed = time.perf_counter() - start
    return {
        "rate": steps / elapsed,
        "reset_time": reset_time,
        "resets": len(resets),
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


def physics_replay(physics: BatchPhysics | WorldPhysics, frame_skip: int, replay: tuple) -> float:
    """Seconds per policy step of ``physics`` (of one world) alone on the trajectory of
    :func:`env_steps`, its resets as :func:`raw_mj_step`'s."""
    (qpos, qvel, ctrl), ctrls, resets = replay
    world = np.zeros(1, dtype=int)
    physics.set_state(world, qpos[None], qvel[None], ctrl[None])
    controls = [np.broadcast_to(c, (1, frame_skip, len(c))) for c in ctrls]
    start = time.perf_counter()
    for i, c in enumerate(controls):
        physics.step(c)
        if i in resets:
            physics.set_state(world, resets[i][0][None], resets[i][1][None], c[:, 0])
    return (time.perf_counter() - start) / len(ctrls)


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


#: the time a step of one ``gym.make`` env is meant to stay within, over raw ``mj_step``'s
SINGLE_ENV_BUDGET = 1.25

#: the rows of the table, in order: (record or :func:`derived` key, what it is, format)
ROWS = (
    ("raw_mj_step_per_s", "raw `mj_step`, same trajectory (physics steps/s)", "{:,.0f}"),
    ("env_steps_per_s", "one `gym.make` env (env steps/s)", "{:,.0f}"),
    ("env_overhead_ratio", "one env: step time over raw `mj_step`'s", "**{:.2f}**"),
    ("physics_ratio", "of which the env's physics (records, new state's stages)", "{:.2f}"),
    ("batch_physics_ratio", "(the same physics as one world of the batch)", "{:.2f}"),
    ("reset_ratio", "of which the resets", "{:.2f}"),
    ("task_ratio", "of which the task's numpy (the rest)", "{:.2f}"),
    ("resets_per_1000_steps", "resets per 1000 random-action steps", "{:.0f}"),
    ("reset_ms", "one reset (ms)", "{:.2f}"),
    ("raw_step_us", "raw `mj_step`, one env step's substeps (µs)", "{:.0f}"),
    ("task_us", "the task's numpy a step (µs)", "{:.0f}"),
    (
        "task_budget_us",
        f"left to the task within {SINGLE_ENV_BUDGET}x raw `mj_step`, once the physics and the "
        "resets are paid (µs)",
        "{:.0f}",
    ),
)


def derived(row: dict) -> dict:
    """The times in µs a step that the ratios of an actuation's ``row`` stand for: raw
    ``mj_step``'s (``frame_skip`` substeps), the task's numpy, and what
    :data:`SINGLE_ENV_BUDGET` leaves to the task once the env's physics and resets are paid
    (negative: they alone exceed it)."""
    raw_step_us = 1e6 * row["frame_skip"] / row["raw_mj_step_per_s"]
    budget = SINGLE_ENV_BUDGET - row["physics_ratio"] - row["reset_ratio"]
    return {
        "raw_step_us": raw_step_us,
        "task_us": row["task_ratio"] * raw_step_us,
        "task_budget_us": budget * raw_step_us,
    }


def table(results: dict) -> str:
    """The record's measurements as a markdown table, one column per actuation."""
    actuations = list(results["actuations"])
    rows = [f"| | {' | '.join(actuations)} |", "|---|" + "---|" * len(actuations)]
    # the batched rows by worlds, then threads
    keys = sorted(
        {k for a in actuations for k in results["actuations"][a] if k.startswith("batched_")},
        key=lambda k: (int(k.split("_")[1][:-1]), int(k.split("_")[2][:-1]), k),
    )
    for key, label, fmt in ROWS:
        rows.append(_row(results, actuations, key, label, fmt))
    for key in keys:
        if key.startswith("batched_") and key.endswith("_steps_per_s"):
            n, t = key.split("_")[1:3]
            ratio = key.replace("steps_per_s", "over_single")
            cells = [
                f"{results['actuations'][a][key]:,.0f} ({results['actuations'][a][ratio]:.2f}x)"
                for a in actuations
            ]
            rows.append(
                f"| batched env, {n[:-1]} worlds, {t[:-1]} thread{'s' * (t != '1t')} "
                f"(env steps/s; over one env) | {' | '.join(cells)} |"
            )
    for key in keys:
        if key.endswith("w_1t_overhead_ratio"):
            n = key.split("_")[1][:-1]
            label = f"batched, {n} worlds, 1 thread: world-step time over raw `mj_step`'s"
            rows.append(_row(results, actuations, key, label, "{:.2f}"))
    rows.append(
        _row(
            results,
            actuations,
            "async_2_env_steps_per_s",
            "`AsyncVectorEnv`, 2 envs (env steps/s)",
            "{:,.0f}",
        )
    )
    closure = [
        f"{r['closure_pos_max_m'] * 1e3:.2f} mm, {r['closure_rot_max_rad'] * 1e3:.1f} mrad"
        if "closure_pos_max_m" in r
        else "(no loops)"
        for r in (results["actuations"][a] for a in actuations)
    ]
    steps = next(
        (r["closure_steps"] for r in results["actuations"].values() if "closure_steps" in r), 0
    )
    rows.append(
        f"| largest loop opening at any substep, {steps:,} random-action steps | "
        f"{' | '.join(closure)} |"
    )
    loop = [
        f"{r['open_loop_duration_s']:.2f} s, {r['open_loop_return']:.0f}, "
        f"{r['open_loop_falls_per_3000_steps']:.0f}"
        for r in (results["actuations"][a] for a in actuations)
    ]
    rows.append(
        f"| zero-residual replay, {results['open_loop_episodes']} episodes from random times: "
        f"duration, return, falls per 3000 steps | {' | '.join(loop)} |"
    )
    return "\n".join(rows)


def summary(results: dict) -> str:
    """The record in one sentence, for the README's results table."""
    complete = results["actuations"]["complete"]
    best = max(
        (k for k in complete if k.startswith("batched_") and k.endswith("_over_single")),
        key=lambda k: complete[k],
    )
    n, t = best.split("_")[1:3]
    return (
        f"loop openings <= {complete['closure_pos_max_m'] * 1e3:.2f} mm at every physics "
        f"substep over {complete['closure_steps']:,} random-action steps "
        f"({1.0 / complete['timestep_s']:.0f} Hz); one `gym.make` env takes "
        f"{complete['env_overhead_ratio']:.2f} times raw `mj_step`'s time a step, its physics "
        f"alone {complete['physics_ratio']:.2f}; a batched env of {n[:-1]} worlds on "
        f"{t[:-1]} thread{'s' * (t != '1t')} steps {complete[best]:.2f} times one env "
        f"(complete robot, {results['machine']})"
    )


def _row(results: dict, actuations: list[str], key: str, label: str, fmt: str) -> str:
    rows = (results["actuations"][a] for a in actuations)
    cells = [fmt.format({**row, **derived(row)}[key]) for row in rows]
    return f"| {label} | {' | '.join(cells)} |"


def machine() -> str:
    """The processor and core count of this machine."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores"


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
    parser.add_argument("--out", type=Path, help="write the record here (and its table, .md)")
    args = parser.parse_args()

    results = {
        "machine": machine(),
        "load_average_at_start": os.getloadavg()[0],
        "steps": args.steps,
        "repeat": args.repeat,
        "open_loop_episodes": args.open_loop_episodes,
        "actuations": {},
    }
    for actuation in VARIANTS:
        env = gym.make(ENV_ID, actuation=actuation)
        walk = env.unwrapped
        batched = {
            (n, t): gym.make_vec(ENV_ID, num_envs=n, actuation=actuation, num_threads=t)
            for n in args.worlds
            for t in args.threads
        }
        step = raw = physics = batch_physics = reset = np.inf
        vec, resets = 0.0, 0
        rates = dict.fromkeys(batched, 0.0)
        for _ in range(args.repeat):  # interleaved, so all see the same machine load
            run = env_steps(env, args.steps)
            # the best of each part; the resets of the run whose step time is the best
            if 1.0 / run["rate"] < step:
                step, resets = 1.0 / run["rate"], run["resets"]
                reset = run["reset_time"] / max(run["resets"], 1)
            rate = raw_mj_step(walk.model, walk.frame_skip, run["replay"])
            raw = min(raw, walk.frame_skip / rate)
            world, one_batch = WorldPhysics(walk.model), BatchPhysics(walk.model, 1)
            physics = min(physics, physics_replay(world, walk.frame_skip, run["replay"]))
            batch_physics = min(
                batch_physics, physics_replay(one_batch, walk.frame_skip, run["replay"])
            )
            for key, envs in batched.items():
                rates[key] = max(rates[key], batched_steps(envs, max(1, args.steps // key[0])))
            async_envs = make_vector_env(2, asynchronous=True, seed=0, actuation=actuation)
            try:
                vec = max(vec, batched_steps(async_envs, args.steps // 2))
            finally:
                async_envs.close()
        reset_per_step = reset * resets / args.steps
        row = {
            "timestep_s": walk.model.opt.timestep,
            "frame_skip": walk.frame_skip,
            "raw_mj_step_per_s": walk.frame_skip / raw,
            "env_steps_per_s": 1.0 / step,
            "env_overhead_ratio": step / raw,
            "physics_ratio": physics / raw,
            "batch_physics_ratio": batch_physics / raw,
            "reset_ratio": reset_per_step / raw,
            "task_ratio": (step - physics - reset_per_step) / raw,
            "resets_per_1000_steps": 1000.0 * resets / args.steps,
            "reset_ms": 1e3 * reset,
            "async_2_env_steps_per_s": vec,
        }
        for (n, t), value in rates.items():
            row[f"batched_{n}w_{t}t_steps_per_s"] = value
            row[f"batched_{n}w_{t}t_over_single"] = value * step
            if t == 1:  # one thread: the time per world-step over raw mj_step's
                row[f"batched_{n}w_1t_overhead_ratio"] = 1.0 / (value * raw)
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
        results["actuations"][actuation] = row
        print(f"{actuation}:")
        for key, value in row.items():
            print(
                f"  {key:<32} {value:.4g}" if isinstance(value, float) else f"  {key:<32} {value}"
            )
    print(table(results))
    if args.out:
        write_record(args.out, results, table(results))


if __name__ == "__main__":
    main()
