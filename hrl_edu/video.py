"""Frames to mp4 and to inline notebook video, with goals and subgoals drawn in.

Markers are added to the rendered scene (``env.set_markers``), never to the physics model:
gold = the desired goal, then one colour per hierarchy level (``render.level_rgba``).

ffmpeg: the system's when on PATH, else the one shipped by the pip package
``imageio-ffmpeg`` (<0.8: its 0.8 series bundles an ffmpeg that breaks ``mediapy.read_video``).
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from hrl_edu.envs.contract import contract

_FFMPEG: str | None = None


def ffmpeg_path() -> str | None:
    """Path of the ffmpeg binary mediapy will use (system first, then imageio-ffmpeg), or None."""
    global _FFMPEG
    if _FFMPEG is None:
        found = shutil.which("ffmpeg")
        if found is None:
            try:
                import imageio_ffmpeg

                found = imageio_ffmpeg.get_ffmpeg_exe()
            except Exception:  # not installed, or no binary for this platform
                found = None
        _FFMPEG = found
    return _FFMPEG


def _mediapy():
    import mediapy

    exe = ffmpeg_path()
    if exe is None:
        raise RuntimeError(
            "no ffmpeg found for writing videos: install the system package (Debian/Ubuntu: "
            "sudo apt-get install ffmpeg; macOS: brew install ffmpeg) or pip install 'imageio-ffmpeg<0.8'"
        )
    mediapy.set_ffmpeg(exe)
    return mediapy


def _check_frames(frames) -> np.ndarray:
    arr = np.asarray(frames)
    if arr.ndim != 4 or arr.shape[-1] != 3 or len(arr) == 0:
        raise ValueError(f"frames must be a non-empty (T, H, W, 3) array of RGB images; got shape {arr.shape}")
    return arr


def write_mp4(frames, path: str | Path, fps: int = 20) -> Path:
    """Write RGB frames (T, H, W, 3) uint8 to an H.264 mp4 and return its path."""
    arr = _check_frames(frames)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _mediapy().write_video(str(path), arr, fps=fps)
    return path


def show(frames, fps: int = 20, title: str | None = None, width: int | None = None):
    """Show frames as an inline video in a notebook (mediapy)."""
    arr = _check_frames(frames)
    return _mediapy().show_video(arr, fps=fps, title=title, width=width)


def record_episode(
    env,
    policy: Callable[[dict], np.ndarray],
    max_steps: int | None = None,
    markers: Callable[[], Sequence] | None = None,
    seed: int | None = None,
) -> tuple[list[np.ndarray], dict]:
    """Roll out ``policy(obs) -> action`` once and return (frames, summary).

    ``markers()`` is called before each frame and returns (goal-space point, rgba) pairs:
    the way a hierarchy shows each level's current subgoal. ``env`` must be made with
    ``render_mode="rgb_array"``. The summary holds ``steps``, ``return`` and ``is_success``.
    """
    base = contract(env)  # set_markers may live in a wrapper (hrl_edu.envs.GoalEnvAdapter)
    obs, info = env.reset(seed=seed)
    frames, total, steps = [], 0.0, 0
    done = False
    while not done and (max_steps is None or steps < max_steps):
        if markers is not None:
            base.set_markers(markers())
        frames.append(env.render())
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += float(reward)
        steps += 1
        done = terminated or truncated
    if markers is not None:
        base.set_markers(markers())
    frames.append(env.render())
    return frames, {"steps": steps, "return": total, "is_success": float(info.get("is_success", 0.0))}
