"""The ant pipeline's speed, today's code path against the faster ones, interleaved in one run.

The set-up is the chosen AntReacher one (``experiments/ant_reacher/attribution.yaml``, arm c_hac_time_scales):
2-level HAC, ``body=heavy subgoal=xy``, ``ddpg.normalise_inputs=true l0_goal_horizon=100 time_scales=25,20
subgoal_radius=2.0 l0_updates_per_episode=200``, one torch thread. Each arm is its own agent and env, built
from the same seed and warmed up the same way; then every repeat plays ``--episodes`` training episodes per arm
(the order rotated each repeat). Speed is env steps per second of this thread's CPU time (``time.thread_time``;
one torch thread runs in it), so other processes on a shared machine do not enter it; wall-clock rates are
printed beside it. The headline ratio is an arm's total env steps per CPU second over all repeats against
today's: each update round is per episode, so an arm whose episodes end sooner pays more updates per env step,
and single-repeat ratios carry that noise (their median and range are printed too).

Arms (``ARMS``): today's path (``ddpg.fast_act=false``, the published physics), then one change at a time on
top of the previous arm. Arms marked "same results" are bit-identical to today's (tested); the others change
what is learned and are switches, default off. Also printed: what 2 torch threads give on the level updates
(``HAC.update()`` rounds, 1 and 2 threads alternating), and the fast physics' effect on the ant's dynamics
under the same random torques, against HAC's RK4 and against RK4 at half the step (an estimate of RK4's own
integration error).

    python benchmarks/bench_ant_speed.py                 # 5 repeats x 3 episodes: about 20 min of a core
    python benchmarks/bench_ant_speed.py --quick         # smoke check
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import torch

import hrl_edu  # noqa: F401  (registers the envs)
from hrl_edu import train
from hrl_edu.envs.ant import INITIAL_QPOS

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_ant_cost import _Timer  # noqa: E402  (the same per-call timer as the cost profile)

ROOT = Path(__file__).resolve().parent.parent

#: the chosen set-up (attribution.yaml, arm c_hac_time_scales)
ENV_KWARGS = {"body": "heavy", "subgoal": "xy"}
OVERRIDES = {"ddpg.normalise_inputs": "true", "l0_goal_horizon": "100", "time_scales": "25,20",
             "subgoal_radius": "2.0", "l0_updates_per_episode": "200"}

#: name -> (extra env kwargs, extra overrides, same results as today's?); each adds to the previous arm
ARMS = {
    "today (fast_act=false, physics=hac)": ({}, {"ddpg.fast_act": "false"}, True),
    "+ fast_act (the new default)": ({}, {}, True),
    "+ physics=fast (Euler)": ({"physics": "fast"}, {}, False),
    "+ batch_size=256": ({"physics": "fast"}, {"batch_size": "256"}, False),
    "+ batch_size=128": ({"physics": "fast"}, {"batch_size": "128"}, False),
}




def build(env_kwargs: dict, overrides: dict, seed: int = 0):
    env = train.make_env("hrl_edu/AntReacher-v0", **{**ENV_KWARGS, **env_kwargs})
    spec = train._algo("hac")
    sections = spec.defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(algo="hac"), {**OVERRIDES, **overrides})
    torch.manual_seed(seed)
    agent = spec.build(env, sections, seed)
    agent.config.learning_starts_episodes = 1
    timers = {k: _Timer() for k in ("env.step", "acting", "updates")}
    env.step = timers["env.step"].wrap(env.step)
    for lvl in agent.levels:
        lvl.learner.act = timers["acting"].wrap(lvl.learner.act)
        lvl.learner.update = timers["updates"].wrap(lvl.learner.update)
    # warm-up: the first episode fills the buffers, the second updates once (caches, allocations)
    agent.run_episode(env, train=True, seed=seed)
    agent.run_episode(env, train=True)
    return {"env": env, "agent": agent, "timers": timers}


def speed_section(repeats: int, save=None, episodes: int = 3) -> dict:
    torch.set_num_threads(1)
    arms = {}
    for name, (kw, over, _same) in ARMS.items():
        arms[name] = build(kw, over)
    names = list(ARMS)
    rows = {n: [] for n in names}
    wall = {n: [] for n in names}
    ep_steps = {n: [] for n in names}
    cpu_total = {n: 0.0 for n in names}
    parts = {n: {k: 0.0 for k in ("env.step", "acting", "updates", "total")} for n in names}
    steps_total = {n: 0 for n in names}
    for r in range(repeats):
        order = names[r % len(names):] + names[: r % len(names)]
        for n in order:
            a = arms[n]
            before = {k: t.s for k, t in a["timers"].items()}
            s0 = a["agent"].env_steps
            # CPU time of this thread (one torch thread runs in it): another process's load does not enter it
            t0, c0 = time.perf_counter(), time.thread_time()
            for _ in range(episodes):
                a["agent"].run_episode(a["env"], train=True)
            took, cpu = time.perf_counter() - t0, time.thread_time() - c0
            steps = a["agent"].env_steps - s0
            rows[n].append(steps / cpu)
            wall[n].append(steps / took)
            ep_steps[n].append(steps)
            steps_total[n] += steps
            cpu_total[n] += cpu
            parts[n]["total"] += took
            for k, t in a["timers"].items():
                parts[n][k] += t.s - before[k]
        print(f"repeat {r + 1}/{repeats}, env steps per CPU second: " + ", ".join(f"{rows[n][-1]:.2f}" for n in names)
              + "; x today: " + ", ".join(f"{rows[n][-1] / rows[names[0]][-1]:.2f}" for n in names[1:])
              + "; env steps: " + ", ".join(str(ep_steps[n][-1]) for n in names), flush=True)
        if save is not None:
            save({"speed_partial": {"repeats_done": r + 1, "steps_per_cpu_s": rows, "env_steps": ep_steps}})
    base = np.array(rows[names[0]])
    base_all = steps_total[names[0]] / cpu_total[names[0]]
    out = {}
    # Each update round is per episode, so an arm whose episodes end sooner pays more updates per env step: the
    # per-repeat ratios carry that noise; the ratio of the totals weighs every env step alike.
    print(f"\n{'arm':<40}{'same results':>13}{'env steps per CPU s':>21}{'x today: all repeats':>22}"
          f"{'per repeat, median [min, max]':>32}{'wall env steps/s':>18}")
    for n in names:
        ratio = np.array(rows[n]) / base
        overall = steps_total[n] / cpu_total[n]
        k = steps_total[n] / 1000
        share = {p: parts[n][p] / k for p in parts[n]}
        out[n] = {"same_results": ARMS[n][2], "env_kwargs": {**ENV_KWARGS, **ARMS[n][0]},
                  "overrides": {**OVERRIDES, **ARMS[n][1]}, "steps_per_cpu_s": rows[n], "steps_per_wall_s": wall[n],
                  "env_steps": ep_steps[n], "ratio": ratio.tolist(), "ratio_median": float(np.median(ratio)),
                  "ratio_all": float(overall / base_all), "s_per_1000_steps": share}
        print(f"{n:<40}{'yes' if ARMS[n][2] else 'no':>13}{overall:>21.0f}{overall / base_all:>21.2f}x"
              f"{np.median(ratio):>19.2f}x [{ratio.min():.2f}, {ratio.max():.2f}]{np.median(wall[n]):>18.0f}")
    print("\nwall seconds per 1000 env steps (sum over the repeats; share of the arm's total)")
    print(f"{'arm':<40}" + "".join(f"{p:>16}" for p in ("env.step", "acting", "updates", "total")))
    for n in names:
        s = out[n]["s_per_1000_steps"]
        print(f"{n:<40}" + "".join(f"{s[p]:>9.2f} ({s[p] / s['total']:>3.0%})" for p in ("env.step", "acting", "updates"))
              + f"{s['total']:>16.2f}")
    for a in arms.values():
        a["env"].close()
    return out


def threads_section(rounds: int) -> dict:
    """HAC.update() rounds (all levels' updates of one episode) at 1 and 2 torch threads, alternating."""
    a = build({}, {})
    agent = a["agent"]
    times = {1: [], 2: []}
    for r in range(rounds):
        for n in ((1, 2) if r % 2 == 0 else (2, 1)):
            torch.set_num_threads(n)
            t0 = time.perf_counter()
            agent.update()
            times[n].append(time.perf_counter() - t0)
    torch.set_num_threads(1)
    ratio = np.array(times[1]) / np.array(times[2])
    print(f"\nlevel updates (one HAC.update() round = 200 + 40 updates of 1024): 1 thread {np.median(times[1]):.2f} s, "
          f"2 threads {np.median(times[2]):.2f} s; 1-thread time / 2-thread time, median {np.median(ratio):.2f}x "
          f"[{ratio.min():.2f}, {ratio.max():.2f}] over {rounds} rounds (cores: {_cores()}, load {os.getloadavg()[0]:.1f})")
    a["env"].close()
    return {"s_1_thread": times[1], "s_2_threads": times[2], "ratio": ratio.tolist()}


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _rollouts(model, nstep: int, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Torso xyz after every action and the final upright value, per episode; and the seconds taken."""
    data = mujoco.MjData(model)
    xyz = np.zeros(actions.shape[:2] + (3,))
    up = np.zeros(actions.shape[0])
    t0 = time.perf_counter()
    for e, seq in enumerate(actions):
        mujoco.mj_resetData(model, data)
        data.qpos[:] = INITIAL_QPOS
        mujoco.mj_forward(model, data)
        for t, a in enumerate(seq):
            data.ctrl[:] = a
            mujoco.mj_step(model, data, nstep=nstep)
            xyz[e, t] = data.qpos[:3]
        _, x, y, _ = data.qpos[3:7]
        up[e] = 1.0 - 2.0 * (x * x + y * y)
    return xyz, up, time.perf_counter() - t0


def dynamics_section(episodes: int, actions_per_episode: int) -> dict:
    """The ant under the same uniform random torques with each physics (0.3 s per action in all)."""
    import gymnasium as gym

    hac = gym.make("hrl_edu/AntReacher-v0", body="heavy").unwrapped
    fast = gym.make("hrl_edu/AntReacher-v0", body="heavy", physics="fast").unwrapped
    fine = copy.deepcopy(hac.model)
    fine.opt.timestep = hac.model.opt.timestep / 2
    actions = np.random.default_rng(0).uniform(-1, 1, size=(episodes, actions_per_episode, 8))
    runs = {"hac (RK4, 0.02 s x 15)": _rollouts(hac.model, hac.frame_skip, actions),
            "RK4, 0.01 s x 30 (finer reference)": _rollouts(fine, 2 * hac.frame_skip, actions),
            "fast (Euler, 0.02 s x 15)": _rollouts(fast.model, fast.frame_skip, actions)}
    ref = runs["hac (RK4, 0.02 s x 15)"][0]
    out = {}
    marks = [t for t in (10, 30, 100, actions_per_episode) if t <= actions_per_episode]
    print(f"\nthe heavy ant under the same random torques ({episodes} episodes x {actions_per_episode} actions)")
    print(f"{'physics':<36}{'physics s':>10}" + "".join(f"{'xy gap @' + str(t):>13}" for t in marks)
          + f"{'flipped':>9}{'speed m/s':>11}{'p95 3 s':>9}{'torso z':>9}")
    for name, (xyz, up, secs) in runs.items():
        gap = np.linalg.norm(xyz[..., :2] - ref[..., :2], axis=-1).mean(0)
        step = np.linalg.norm(np.diff(xyz[..., :2], axis=1), axis=-1)
        window = np.linalg.norm(xyz[:, 10:, :2] - xyz[:, :-10, :2], axis=-1) / 3.0  # 10 actions = 3 s
        row = {"seconds": secs, "xy_gap_to_hac": {t: float(gap[t - 1]) for t in marks},
               "flipped": int((up < 0).sum()), "mean_speed": float(step.mean() / 0.3),
               "speed_p95_3s": float(np.percentile(window, 95)), "torso_z": float(xyz[..., 2].mean())}
        out[name] = row
        print(f"{name:<36}{secs:>10.2f}" + "".join(f"{row['xy_gap_to_hac'][t]:>13.3f}" for t in marks)
              + f"{row['flipped']:>6}/{episodes:<2}{row['mean_speed']:>11.3f}{row['speed_p95_3s']:>9.3f}"
              + f"{row['torso_z']:>9.3f}")
    print("(xy gap: mean distance in metres between the torso and HAC's physics' torso after t actions)")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="2 repeats, 2 thread rounds, short rollouts")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--episodes", type=int, default=3, help="training episodes per arm in each repeat")
    p.add_argument("--thread-rounds", type=int, default=4)
    p.add_argument("--skip", default="", help="comma list of sections to skip: speed, threads, dynamics")
    p.add_argument("--out", default=str(ROOT / "data" / "benchmarks"))
    args = p.parse_args(argv)
    skip = set(filter(None, args.skip.split(",")))
    bad = skip - {"speed", "threads", "dynamics"}
    if bad:
        raise SystemExit(f"--skip {sorted(bad)} unknown; allowed: speed, threads, dynamics")
    load0 = os.getloadavg()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"ant_speed_{time.strftime('%Y%m%d-%H%M%S')}_{os.getpid()}.json"  # two sections may start together
    with _Tee(path.with_suffix(".txt")):   # the printed tables are the record tutorial 09 reads
        return _main(args, skip, load0, path, argv)


def _main(args, skip: set, load0: tuple, path: Path, argv) -> int:
    """The sections, printed inside the record's tee."""
    print("python benchmarks/bench_ant_speed.py " + " ".join(argv if argv is not None else sys.argv[1:]))
    print(f"commit {train.git_commit()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
          f"load average {load0[0]:.1f}, {_cores()} cores", flush=True)
    result = {}

    def save(extra=None):
        path.write_text(json.dumps({
            "command": "python benchmarks/bench_ant_speed.py " + " ".join(argv if argv is not None else sys.argv[1:]),
            "commit": train.git_commit(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "load_before": load0, "load_after": os.getloadavg(), "cores": _cores(), "mujoco": mujoco.__version__,
            "torch": torch.__version__, **result, **(extra or {})}, indent=2, default=str))

    if "speed" not in skip:
        result["speed"] = speed_section(2 if args.quick else args.repeats, save, 1 if args.quick else args.episodes)
    if "threads" not in skip:
        result["threads"] = threads_section(2 if args.quick else args.thread_rounds)
    if "dynamics" not in skip:
        result["dynamics"] = dynamics_section(4, 30) if args.quick else dynamics_section(10, 200)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    save()
    shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path.name   # no machine path in the record
    print(f"wrote {shown} and {path.with_suffix('.txt').name}")
    return 0


class _Tee:
    """While open, print to the terminal and into the record's text file (closed, and stdout restored, on exit)."""

    def __init__(self, path: Path):
        self.path = path

    def __enter__(self):
        self.stream, self.file = sys.stdout, open(self.path, "w")
        sys.stdout = self
        return self

    def __exit__(self, *exc):
        sys.stdout = self.stream
        self.file.close()

    def write(self, text):
        self.stream.write(text)
        self.file.write(text)
        self.file.flush()

    def flush(self):
        self.stream.flush()


if __name__ == "__main__":
    raise SystemExit(main())
