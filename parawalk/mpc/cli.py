"""``parawalk mpc``: whole-body MPC walking the complete robot in MuJoCo.

    parawalk mpc --task Walk --duration 10                 # the 0.5 m/s walk
    parawalk mpc --task Walk --push.force 0 60 0 --push.start 1 -o mpc.json
    parawalk mpc --task WalkFast --mpc.horizon 34 --mpc.max-iter 3

Progress shows the simulated time, the base's forward position and each tick's solve time;
``-o`` writes the scores (with how they were made: the configuration, versions and commit) as
JSON; the output paths are checked before the episode runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import tyro

from parawalk.mpc.run import MpcRunCfg


@dataclass
class Mpc:
    """Walk a task's reference with receding-horizon FDDP on the complete model, in MuJoCo."""

    cfg: Annotated[MpcRunCfg, tyro.conf.arg(name="")] = field(default_factory=MpcRunCfg)
    """the episode: task, duration, horizon, push"""
    output: Annotated[Path | None, tyro.conf.arg(aliases=("-o",))] = None
    """also write the scores to this JSON file"""
    video: Path | None = None
    """also write an MP4 of the episode (offscreen: MUJOCO_GL=egl or osmesa)"""

    def run(self) -> int:
        """Run the episode with a progress bar, print its scores."""
        from tqdm import tqdm

        from parawalk.envs.rendering import check_video_path, write_mp4
        from parawalk.mpc.run import run_mpc
        from parawalk.utils.config import to_dict
        from parawalk.utils.io import check_output_path, source_commit, versions, write_json

        if self.video is not None:
            check_video_path(self.video)
        if self.output is not None:  # before the episode, which can take minutes
            check_output_path(self.output, ".json", "record", "a JSON file")
        with tqdm(total=round(self.cfg.duration, 3), unit="s", desc="mpc") as bar:

            def progress(t: float, scores: dict[str, float]) -> None:
                bar.set_postfix(
                    x=f"{scores['x']:.2f} m", solve=f"{scores['solve_ms']:.0f} ms", refresh=False
                )
                bar.update(round(min(t, self.cfg.duration), 3) - bar.n)  # tqdm throttles

            result = run_mpc(self.cfg, progress, None if self.video is None else (360, 480))
        summary = result.summary()
        for key, value in summary.items():
            print(f"  {key:<22}{value:.4g}" if isinstance(value, float) else f"  {key:<22}{value}")
        if self.output is not None:
            record = {
                "config": to_dict(self.cfg),
                "result": summary,
                "versions": versions(),
                "commit": source_commit(),
            }
            write_json(self.output, record)
            print(f"wrote {self.output}")
        if self.video is not None:
            print(f"wrote {write_mp4(result.frames, self.video, fps=result.fps)}")
        return 0


COMMANDS = {"mpc": Mpc}
