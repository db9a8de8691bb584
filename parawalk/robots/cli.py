"""``parawalk model``: print a robot summary and plot its linkages' reduction ratios."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "model", help="summary of a robot variant; --plot writes the reduction-ratio figure"
    )
    p.add_argument("--robot", default="battobot")
    p.add_argument("--variant", default="complete")
    p.add_argument(
        "--plot", type=Path, metavar="PNG", help="write the knee and ankle reduction ratios here"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from parawalk.robots import load

    robot = load(args.robot, args.variant)
    print(robot.summary())
    if args.plot is not None:
        if args.variant != "complete":
            robot = load(args.robot, "complete")
        plot_reduction_ratios(robot, args.plot)
        print(f"reduction-ratio figure: {args.plot}")
    return 0


def plot_reduction_ratios(robot, path: Path) -> None:
    """The paper's Fig. 3 (knee ratio against knee angle) beside the ankle's ratios."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from parawalk.utils.io import atomic_write_bytes

    lo, hi = (robot.model.lowerPositionLimit, robot.model.upperPositionLimit)
    nominal = {
        j: robot.q0[robot.q_index([f"left_{j}"])][0] for j in ("knee", "ankle_pitch", "ankle_roll")
    }
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, joint in zip(axes, ("knee", "ankle_pitch", "ankle_roll"), strict=True):
        iq = robot.q_index([f"left_{joint}"])[0]
        angles = np.linspace(lo[iq], hi[iq], 91)
        ratios, motors = robot.reduction_ratios(joint, angles)
        for k, m in enumerate(motors):
            ax.plot(angles, ratios[:, k], label=m.removeprefix("left_"))
        ax.axvline(nominal[joint], color="k", ls=":", lw=1, label="nominal")
        ax.axhline(0.0, color="0.7", lw=0.5)
        ax.set_xlabel(f"{joint} angle (rad)")
        ax.set_ylabel(f"dq_motor / dq_{joint}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_title("knee four-bar (knee extends toward the left)")
    axes[1].set_title("ankle rods, pitch sweep")
    axes[2].set_title("ankle rods, roll sweep")
    fig.suptitle(f"{robot.name}: reduction ratios of the parallel linkages (left leg)")
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(Path(path), buf.getvalue())
