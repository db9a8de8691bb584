"""Rendering helpers: headless OpenGL selection, MP4 writing and a real-time viewer loop.

Offscreen frames come from :meth:`parawalk.envs.walk_env.WalkEnv.render` (``rgb_array``). On a
machine without a display MuJoCo needs ``MUJOCO_GL=egl`` or ``MUJOCO_GL=osmesa`` (Debian's
``libosmesa6``, see ``make render-deps``) set in the environment before MuJoCo is imported, e.g.
``MUJOCO_GL=egl parawalk play -o walk.mp4``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from parawalk.envs.walk_env import WalkEnv


def write_mp4(frames: Sequence[np.ndarray], path: str | Path, fps: float) -> Path:
    """Encode RGB frames (H x W x 3, uint8) into an H.264 MP4 with imageio-ffmpeg, at ``fps``
    frames per second (the environment's ``metadata["render_fps"]`` plays in real time).

    The video is encoded into a hidden file beside ``path`` and renamed over it, so a reader never
    sees a half-written video.
    """
    import imageio.v2 as imageio

    if not frames:
        raise ValueError("no frames to write")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp.mp4")
    with imageio.get_writer(tmp, fps=fps, codec="libx264", macro_block_size=8) as writer:
        for frame in frames:
            writer.append_data(np.asarray(frame, dtype=np.uint8))
    tmp.replace(path)
    return path


def view(env: WalkEnv, policy: Callable[[np.ndarray], np.ndarray] | None = None) -> None:
    """Run ``env`` (``render_mode="human"``) in real time from the start of its reference until
    the episode ends, with ``policy`` or a zero action."""
    obs, _ = env.reset(seed=0, options={"time": 0.0})
    done = False
    while not done:
        start = time.perf_counter()
        action = np.zeros(env.action_space.shape) if policy is None else policy(obs)
        obs, _, terminated, truncated, _ = env.step(action)
        done = terminated or truncated
        time.sleep(max(0.0, env.dt - (time.perf_counter() - start)))
