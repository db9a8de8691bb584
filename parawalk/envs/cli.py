"""``parawalk replay`` and ``parawalk play``: reference gaits and policies in MuJoCo.

- ``parawalk replay GAIT.npz``: play the gait with feed-forward torque and PD tracking (zero
  residual) and report how long the robot stays up, tracking errors, closure violation and peak
  actuator torques; ``--video`` also writes an MP4.
- ``parawalk play [--gait FILE] [--policy PATH] -o out.mp4``: render the reference (zero
  residual) or a policy rollout to MP4, or to MuJoCo's viewer with ``--human``.

Without a display, set ``MUJOCO_GL=egl`` (or ``osmesa``) for the MP4s.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from parawalk.envs.config import TaskCfg
from parawalk.robots import VARIANTS


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``replay`` and ``play`` subcommands."""
    p = subparsers.add_parser(
        "replay",
        help="replay a reference gait in MuJoCo and report tracking, closures and torques",
        description="Play a reference gait in the simulator (feed-forward torque + PD tracking, "
        "zero residual action) and report how long the robot stays up.",
    )
    p.add_argument("gait", type=Path, help="gait file (.npz, see parawalk.gaits.reference_gait)")
    p.add_argument(
        "--actuation",
        choices=VARIANTS,
        help="model to simulate (default: the gait's variant)",
    )
    p.add_argument("--no-feedforward", action="store_true", help="PD only, no OCP torques")
    p.add_argument("--video", type=Path, help="also write an MP4 of the replay")
    p.set_defaults(func=_replay)

    p = subparsers.add_parser(
        "play",
        help="render a reference gait or a policy rollout to MP4 (or the viewer)",
        description="Roll out a policy (or the zero residual: the reference itself) from the "
        "start of the reference gait and render it.",
    )
    p.add_argument("--gait", type=Path, help="gait file (default: the shipped walk)")
    p.add_argument(
        "--policy",
        type=Path,
        help="policy: a run directory, policy.pt or .onnx (parawalk.policies.load_policy)",
    )
    p.add_argument("--actuation", choices=VARIANTS, help="model to simulate")
    p.add_argument("-o", "--output", type=Path, default=Path("play.mp4"), help="MP4 to write")
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=480)
    p.add_argument("--human", action="store_true", help="MuJoCo's viewer instead of a file")
    p.set_defaults(func=_play)


def _gait_variant(path: Path | None) -> str | None:
    """The variant a gait file was computed for (``None`` without a file or a variant)."""
    if path is None:
        return None
    from parawalk.gaits.reference_gait import ReferenceGait

    if not path.is_file():
        raise FileNotFoundError(f"gait file not found: {path}")
    return ReferenceGait.load(path).variant or None


def _replay(args: argparse.Namespace) -> int:
    from parawalk.envs.rendering import write_mp4
    from parawalk.envs.replay import replay_gait

    actuation = args.actuation or _gait_variant(args.gait) or TaskCfg().actuation
    report = replay_gait(
        args.gait,
        actuation,
        config=TaskCfg(feedforward=not args.no_feedforward),
        render=args.video is not None,
    )
    print(report.summary())
    if args.video:
        print(f"wrote {write_mp4(report.frames, args.video, fps=report.fps)}")
    return 0


def _play(args: argparse.Namespace) -> int:
    policy = None
    actuation = args.actuation
    if args.policy is not None:
        from parawalk.policies import load_policy

        policy = load_policy(args.policy)
        actuation = actuation or policy.metadata.get("actuation")
    actuation = actuation or _gait_variant(args.gait) or TaskCfg().actuation
    if args.human:
        from parawalk.envs.rendering import view
        from parawalk.envs.walk_env import WalkEnv

        env = WalkEnv(actuation=actuation, gait=args.gait, render_mode="human")
        try:
            view(env, policy)
        finally:
            env.close()
        return 0
    from parawalk.envs.rendering import write_mp4
    from parawalk.envs.replay import replay_gait

    report = replay_gait(
        args.gait, actuation, policy=policy, render=True, width=args.width, height=args.height
    )
    print(report.summary())
    print(f"wrote {write_mp4(report.frames, args.output, fps=report.fps)}")
    return 0
