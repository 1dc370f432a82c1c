"""Speed of the HAC-paper envs side by side with gymnasium's own Ant-v5, plus a random-policy video each.

    python benchmarks/bench_seed_envs.py [--steps 3000] [--rounds 3] [--frames 100] [--video-dir runs/videos]

For every env in ENV_IDS (and the reference ``Ant-v5``):

* ``env.step`` rate under random actions (best of ``--rounds`` interleaved rounds, so that a
  busy shared machine hurts every env alike), its cost relative to one ``Ant-v5`` step, and the
  simulated seconds per wall-clock second (an Ant task's action lasts 0.3 s, Ant-v5's 0.05 s);
* render rate at 320x240 with the cheap settings (no shadows or reflections);
* a random-policy mp4 in ``--video-dir`` (``--video-steps`` actions, ``--video-fps`` frames/s).

Target: an Ant task's step within 2x of Ant-v5's step cost.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import hrl_edu
from hrl_edu import render, video

#: the envs to measure; add more ids here
ENV_IDS = [
    "hrl_edu/AntReacher-v0",
    "hrl_edu/AntFourRooms-v0",
    "hrl_edu/UR5Reacher-v0",
    "hrl_edu/CausalDependency-v0",
    "hrl_edu/CausalDependency2-v0",
    "hrl_edu/CausalDependency3-v0",
    "hrl_edu/ArmReach7DoF-v0",
    "hrl_edu/ArmPush7DoF-v0",
    "hrl_edu/GoalPendulum-v0",
]
#: the yardstick
REFERENCE = "Ant-v5"


def _actions(env, n: int) -> np.ndarray:
    space = env.action_space
    rng = np.random.default_rng(0)
    return rng.uniform(space.low, space.high, (n,) + space.shape).astype(space.dtype)


def step_rate(env, acts: np.ndarray) -> float:
    env.reset(seed=0)
    t = time.perf_counter()
    for a in acts:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return len(acts) / (time.perf_counter() - t)


def sim_seconds_per_step(env) -> float:
    u = env.unwrapped
    return float(u.model.opt.timestep * u.frame_skip)


def frame_rate(env_id: str, frames: int, size=(320, 240)) -> float:
    env = gym.make(env_id, render_mode="rgb_array", width=size[0], height=size[1])
    env.reset(seed=0)
    env.render()  # the first frame builds the GL context
    zero = np.zeros(env.action_space.shape, env.action_space.dtype)
    t = time.perf_counter()
    for _ in range(frames):
        env.step(zero)
        env.render()
    rate = frames / (time.perf_counter() - t)
    env.close()
    return rate


def write_video(env_id: str, out_dir: Path, steps: int, fps: int) -> tuple[Path, float]:
    """A random-policy mp4; returns its path and its speed relative to real time."""
    env = gym.make(env_id, render_mode="rgb_array")
    env.action_space.seed(0)
    frames, _ = video.record_episode(env, lambda obs: env.action_space.sample(), max_steps=steps, seed=0)
    speed = fps * sim_seconds_per_step(env)
    env.close()
    return video.write_mp4(frames, out_dir / f"{env_id.split('/')[-1]}_random.mp4", fps=fps), speed


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--steps", type=int, default=3000, help="env steps per env and round")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds; the best is reported")
    p.add_argument("--frames", type=int, default=100, help="frames rendered per env")
    p.add_argument("--video-dir", default="runs/videos")
    p.add_argument("--video-steps", type=int, default=100)
    p.add_argument("--video-fps", type=int, default=10)
    p.add_argument("--no-video", action="store_true")
    a = p.parse_args(argv)

    print(f"hrl-edu {hrl_edu.__version__}, GL backend {render.backend_choice().backend}")
    ids = [REFERENCE] + ENV_IDS
    envs = {i: gym.make(i) for i in ids}
    acts = {i: _actions(envs[i], a.steps) for i in ids}
    best = dict.fromkeys(ids, 0.0)
    for _ in range(a.rounds):
        for i in ids:
            best[i] = max(best[i], step_rate(envs[i], acts[i]))
    ref_cost = 1.0 / best[REFERENCE]

    print(
        f"{'env':<26} {'steps/s':>8} {'us/step':>8} {'cost vs ' + REFERENCE:>14} {'sim s/s':>8} {'fps 320x240':>12}"
    )
    for i in ids:
        cost = 1.0 / best[i]
        fps = frame_rate(i, a.frames) if i != REFERENCE else float("nan")
        sim = best[i] * sim_seconds_per_step(envs[i])
        print(
            f"{i:<26} {best[i]:>8.0f} {cost * 1e6:>8.0f} {cost / ref_cost:>13.2f}x {sim:>8.0f} {fps:>12.0f}"
        )
    for e in envs.values():
        e.close()

    if not a.no_video:
        out = Path(a.video_dir)
        out.mkdir(parents=True, exist_ok=True)
        for i in ENV_IDS:
            path, speed = write_video(i, out, a.video_steps, a.video_fps)
            print(
                f"video {path} ({a.video_steps} random actions at {a.video_fps} fps = {speed:.2g}x real time)"
            )


if __name__ == "__main__":
    main()
