"""Speed of the environments: env.step per second and render frames per second, side by side.

    python benchmarks/bench_env.py [--steps 20000] [--frames 200]

Targets: point mass >= 10,000 steps/s in one process; >= 100 frames/s at 320x240 in software GL.
"""

import argparse
import time

import gymnasium as gym
import numpy as np

import hrl_edu
from hrl_edu import envs, render


def step_rate(env_id: str, steps: int) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    acts = np.random.default_rng(0).uniform(-1, 1, (steps,) + env.action_space.shape).astype(np.float32)
    t = time.perf_counter()
    for a in acts:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    rate = steps / (time.perf_counter() - t)
    env.close()
    return rate


def frame_rate(env_id: str, frames: int, pretty: bool, size=(320, 240)) -> float:
    env = gym.make(env_id, render_mode="rgb_array", width=size[0], height=size[1], pretty=pretty)
    env.reset(seed=0)
    env.render()
    t = time.perf_counter()
    for _ in range(frames):
        env.step(np.zeros(env.action_space.shape, np.float32))
        env.render()
    rate = frames / (time.perf_counter() - t)
    env.close()
    return rate


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--frames", type=int, default=200)
    a = p.parse_args()
    print(f"hrl-edu {hrl_edu.__version__}, GL backend {render.backend_choice().backend}")
    print(f"{'env':<28} {'steps/s':>9} {'fps cheap':>10} {'fps pretty':>11} {'cheap/pretty':>13}")
    for env_id in envs.env_ids():
        s = step_rate(env_id, a.steps)
        fc = frame_rate(env_id, a.frames, pretty=False)
        fp = frame_rate(env_id, a.frames // 2, pretty=True)
        print(f"{env_id:<28} {s:>9.0f} {fc:>10.0f} {fp:>11.0f} {fc / fp:>12.1f}x")


if __name__ == "__main__":
    main()
