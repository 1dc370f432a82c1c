"""What an ant step costs, and where HAC's training time goes on the ant tasks.

    python benchmarks/bench_ant_cost.py                 # about 2 minutes
    python benchmarks/bench_ant_cost.py --quick         # a few seconds, smaller counts

1. Env steps/s under uniform random actions, in one process, for AntReacher-v0, AntFourRooms-v0 (both
   bodies) and gymnasium's Ant-v5 side by side, with the physics steps each env step makes
   (frame_skip) and the cost of one physics step (mj_step). The ratios are printed in the same run.
2. A 2-level HAC training profile on AntReacher-v0 (HAC's schedule, and the settings of
   experiments/seed_tasks/ant_reacher.yaml), with the fast update (``ddpg.fast_update``, the default) and
   the readable one side by side:
   seconds in env.step, in acting (the levels' forward passes), in the updates, and the rest (storing,
   relabelling, Python), per 1000 env steps.

Writes data/benchmarks/ant_cost_<date>.json with the command, the commit and the load averages.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import gymnasium as gym
import mujoco
import torch

import hrl_edu  # noqa: F401  (registers the envs)
from hrl_edu import train


def env_rate(env_id: str, steps: int, **kwargs) -> dict:
    env = gym.make(env_id, **kwargs)
    env.action_space.seed(0)
    env.reset(seed=0)
    actions = [env.action_space.sample() for _ in range(steps)]
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    took = time.perf_counter() - start
    u = env.unwrapped
    model, data = u.model, u.data
    n = 2000
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(model, data)
    mj_us = (time.perf_counter() - t0) / n * 1e6
    skip = getattr(u, "frame_skip", 1)
    env.close()
    return {"env": env_id, "kwargs": kwargs, "steps_per_s": steps / took, "frame_skip": skip,
            "timestep": float(model.opt.timestep), "integrator": int(model.opt.integrator), "mj_step_us": mj_us}


class _Timer:
    def __init__(self):
        self.s = 0.0

    def wrap(self, fn):
        def inner(*a, **k):
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                self.s += time.perf_counter() - t
        return inner


#: the settings of experiments/seed_tasks/ant_reacher.yaml
SEED_TASK = ({"ddpg.normalise_inputs": "true", "time_scales": "50,10", "l0_goal_horizon": "100",
              "l0_updates_per_episode": "200", "subgoal_radius": "2.0"}, {"body": "heavy", "subgoal": "xy"})


def hac_profile(episodes: int, overrides=None, env_kwargs=None, fast_update: bool = True) -> dict:
    env = train.make_env("hrl_edu/AntReacher-v0", **(env_kwargs or {}))
    spec = train._algo("hac")
    sections = spec.defaults(env, None)
    overrides = {**(overrides or {"ddpg.normalise_inputs": "true"}), "ddpg.fast_update": str(fast_update).lower()}
    train.apply_overrides(sections, train.TrainConfig(algo="hac"), overrides)
    torch.set_num_threads(1)
    agent = spec.build(env, sections, 0)
    t_env, t_act, t_upd = _Timer(), _Timer(), _Timer()
    env.step = t_env.wrap(env.step)
    for lvl in agent.levels:
        lvl.learner.act = t_act.wrap(lvl.learner.act)
        lvl.learner.update = t_upd.wrap(lvl.learner.update)
    agent.config.learning_starts_episodes = 1
    agent.run_episode(env, train=True, seed=0)  # warm-up: fills the buffers past min_buffer_size
    t_env.s = t_act.s = t_upd.s = 0.0
    steps0 = agent.env_steps
    start = time.perf_counter()
    for _ in range(episodes):
        agent.run_episode(env, train=True)
    total = time.perf_counter() - start
    k = (agent.env_steps - steps0) / 1000
    return {"fast_update": fast_update, "episodes": episodes, "env_steps": agent.env_steps - steps0,
            "steps_per_s": k * 1000 / total,
            "per_1000_steps_s": {"env.step": t_env.s / k, "acting": t_act.s / k, "updates": t_upd.s / k,
                                 "rest": (total - t_env.s - t_act.s - t_upd.s) / k, "total": total / k}}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--hac-only", action="store_true", help="only the HAC profiles (skip the env rates)")
    p.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "data" / "benchmarks"))
    args = p.parse_args(argv)
    steps = 500 if args.quick else 5000
    load0 = os.getloadavg()
    rates = [] if args.hac_only else [
        env_rate("hrl_edu/AntReacher-v0", steps),
        env_rate("hrl_edu/AntReacher-v0", steps, body="heavy"),
        env_rate("hrl_edu/AntFourRooms-v0", steps),
        env_rate("Ant-v5", steps),
    ]
    if rates:
        ref = rates[-1]["steps_per_s"]
        print(f"{'env':<26}{'steps/s':>9}{'x Ant-v5':>9}{'physics steps':>15}{'mj_step us':>12}")
        for r in rates:
            name = r["env"].split("/")[-1] + (f" ({r['kwargs']['body']})" if r["kwargs"] else "")
            print(f"{name:<26}{r['steps_per_s']:>9.0f}{r['steps_per_s'] / ref:>9.2f}"
                  f"{r['frame_skip']:>15}{r['mj_step_us']:>12.1f}")
    profiles = {}
    setups = {"HAC's schedule (40 updates of 1024 per level per episode)": (None, None),
              "experiments/seed_tasks/ant_reacher.yaml (200 level-0 updates)": SEED_TASK}
    for i, (name, (over, kw)) in enumerate(setups.items()):
        # the fast update (the default) and the readable one (ddpg.fast_update=false), order alternating by set-up
        for fast in ((True, False) if i % 2 == 0 else (False, True)):
            label = f"{name}, {'fast_update' if fast else 'readable update'}"
            prof = profiles[label] = hac_profile(2 if args.quick else 8, over, kw, fast)
            print(f"\n2-level HAC on AntReacher-v0, {label}: {prof['steps_per_s']:.0f} env steps/s")
            for k, v in prof["per_1000_steps_s"].items():
                print(f"  {k:<10}{v:>7.2f} s per 1000 env steps  ({v / prof['per_1000_steps_s']['total']:.0%})")
        f, r = (profiles[f"{name}, {x}"]["per_1000_steps_s"] for x in ("fast_update", "readable update"))
        print(f"  -> fast / readable: updates {r['updates'] / f['updates']:.2f}x faster, "
              f"whole loop {r['total'] / f['total']:.2f}x faster")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"ant_cost_{time.strftime('%Y%m%d-%H%M%S')}.json"
    path.write_text(json.dumps({
        "command": "python benchmarks/bench_ant_cost.py" + (" --quick" if args.quick else "")
                   + (" --hac-only" if args.hac_only else ""),
        "commit": train.git_commit(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "load_before": load0, "load_after": os.getloadavg(), "python": sys.version.split()[0],
        "mujoco": mujoco.__version__, "torch": torch.__version__, "env_rates": rates, "hac_profiles": profiles,
    }, indent=2))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
