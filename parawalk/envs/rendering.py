"""Rendering helpers: an offscreen renderer and a camera following a body, MP4 writing and a
real-time viewer loop.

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

import mujoco
import numpy as np

from parawalk.utils.io import check_output_path

if TYPE_CHECKING:
    import gymnasium as gym


def offscreen_renderer(model: mujoco.MjModel, height: int, width: int) -> mujoco.Renderer:
    """A MuJoCo renderer of ``model``, or a ``RuntimeError`` that says how to render without a
    display."""
    try:
        return mujoco.Renderer(model, height, width)
    except mujoco.FatalError as exc:
        raise RuntimeError(
            f"cannot render offscreen ({exc}); without a display set MUJOCO_GL=egl "
            "or MUJOCO_GL=osmesa before MuJoCo is imported"
        ) from exc


def tracking_frame(renderer: mujoco.Renderer, data: mujoco.MjData, body: int) -> np.ndarray:
    """An RGB frame from a camera following ``body`` (2 m away, from the front left, slightly
    above)."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = body
    cam.distance, cam.azimuth, cam.elevation = 2.0, 120.0, -15.0
    renderer.update_scene(data, camera=cam)
    return renderer.render()


def check_video_path(path: str | Path) -> Path:
    """``path`` if an MP4 can be written there, checked before any frame is rendered
    (:func:`check_output_path`).

    Raises:
        ValueError: naming ``path`` and what is wrong.
    """
    return check_output_path(path, ".mp4", "video", "an MP4")


def check_frames_path(path: str | Path) -> Path:
    """``path`` if a strip of frames (PNG) can be written there, checked before any frame is
    rendered (:func:`check_output_path`).

    Raises:
        ValueError: naming ``path`` and what is wrong.
    """
    return check_output_path(path, ".png", "strip of frames", "a PNG")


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


def write_frame_strip(frames: Sequence[np.ndarray], path: str | Path, count: int = 6) -> Path:
    """``count`` frames evenly spaced from the first to the last, side by side, as a PNG (the
    README's picture of a walk), written atomically."""
    import imageio.v3 as iio

    from parawalk.utils.io import atomic_write_bytes

    if not frames:
        raise ValueError("no frames to write")
    picks = np.linspace(0, len(frames) - 1, min(count, len(frames))).round().astype(int)
    strip = np.concatenate([np.asarray(frames[i], dtype=np.uint8) for i in picks], axis=1)
    path = Path(path)
    atomic_write_bytes(path, iio.imwrite("<bytes>", strip, extension=".png"))
    return path


def view(env: gym.Env, policy: Callable[[np.ndarray], np.ndarray] | None = None) -> None:
    """Run ``env`` (a :class:`~parawalk.envs.walk_env.WalkEnv` with ``render_mode="human"``, or
    a wrapper of one) in real time from the start of its reference until the episode ends, with
    ``policy`` or a zero action."""
    dt = env.unwrapped.dt
    obs, _ = env.reset(seed=0, options={"time": 0.0})
    done = False
    while not done:
        start = time.perf_counter()
        action = np.zeros(env.action_space.shape) if policy is None else policy(obs)
        obs, _, terminated, truncated, _ = env.step(action)
        done = terminated or truncated
        time.sleep(max(0.0, dt - (time.perf_counter() - start)))
