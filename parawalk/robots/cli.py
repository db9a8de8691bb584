"""``parawalk model``: print a robot summary and plot its linkages' reduction ratios."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from parawalk.robots import DEFAULT_ROBOT, Robot, Variant


@dataclass
class Model:
    """Summary of a robot variant; --plot writes its linkages' reduction ratios (PNG)."""

    robot: str = DEFAULT_ROBOT
    """robot name (``parawalk.robots.ROBOTS``)"""
    variant: Variant = "complete"
    """model to summarise"""
    plot: Path | None = None
    """write the reduction-ratio figure (complete model) to this PNG"""

    def run(self) -> int:
        """Print the summary and write the figure."""
        from parawalk.robots import load
        from parawalk.utils.io import check_output_path

        if self.plot is not None:
            check_output_path(self.plot, ".png", "figure", "a PNG")
        robot = load(self.robot, self.variant)
        print(robot.summary())
        if self.plot is not None:
            if self.variant != "complete":
                robot = load(self.robot, "complete")
            plot_reduction_ratios(robot, self.plot)
            print(f"reduction-ratio figure: {self.plot}")
        return 0


COMMANDS = {"model": Model}


def plot_reduction_ratios(robot: Robot, path: Path) -> None:
    """The paper's Fig. 3 for every linkage of the robot: each motor's reduction ratio against
    each joint it drives (first leg), over the joint's range, with the nominal pose and the
    linkage's dead centres."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from parawalk.utils.io import atomic_write_bytes

    leg = robot.cfg.legs[0]
    lo, hi = (robot.model.lowerPositionLimit, robot.model.upperPositionLimit)
    sweeps = [(link, joint) for link in robot.cfg.linkages for joint in link.joints]
    fig, axes = plt.subplots(1, len(sweeps), figsize=(4.3 * len(sweeps), 3.8), squeeze=False)
    for ax, (link, joint) in zip(axes[0], sweeps, strict=True):
        iq = robot.q_index([f"{leg}_{joint}"])[0]
        angles = np.linspace(lo[iq], hi[iq], 91)
        ratios, motors = robot.reduction_ratios(joint, angles, leg=leg)
        for k, m in enumerate(motors):
            ax.plot(angles, ratios[:, k], label=m.removeprefix(f"{leg}_"))
        ax.axvline(robot.q0[iq], color="k", ls=":", lw=1, label="nominal")
        if joint == link.joints[0]:
            for x in link.dead_centres:
                ax.axvline(x, color="tab:red", ls="--", lw=0.8)
        ax.axhline(0.0, color="0.7", lw=0.5)
        ax.set_xlabel(f"{joint} angle (rad)")
        ax.set_ylabel(f"dq_motor / dq_{joint}")
        ax.set_title(f"{link.name} linkage, {joint} sweep")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{robot.name}: reduction ratios of the parallel linkages ({leg} leg)")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(Path(path), buf.getvalue())
