"""The learners' update, readable against fast (``fast_update``), side by side in one process.

For each set-up, two copies of the same agent (one with ``fast_update=False``, one with ``True``)
are warmed up on the same episodes; then rounds alternate between them (readable, fast, readable,
...), so both share the machine's load. A round is what the training loop does between env steps:

* ``sac-her PointReach`` / ``sac-her FetchReach dims``: ``FlatAgent.update()`` (one HER batch of
  256 and one SAC update), hidden 64,64 as in ``bench_sac_her_vs_sb3.py``; and ``SAC defaults``
  (3x256), the package's own default width;
* ``hac PointFourRooms``: ``HAC.update()`` with the papers' schedule (40 updates of 1024 per level);
* ``hac AntReacher``: ``HAC.update()`` with ``seed_tasks/ant_reacher.yaml``'s settings (200 level-0 and
  40 level-1 updates of 1024, input normalisation, target networks);
* ``discrete SAC``: one :class:`hrl_edu.sac.DiscreteSAC` update on a fixed batch (2x256, 4 options).

Prints milliseconds per round (median over rounds, and the minimum) and the ratio readable / fast
per set-up, and writes ``data/benchmarks/bench_update_<stamp>.json`` with the command and commit.
``--profile`` adds a ``torch.profiler`` table of the fast path's top operators per set-up; ``--ablate`` instead
times the fast path against itself with one piece put back the readable way (fused Adam called directly,
foreach Polyak, in-place ReLU), rounds interleaved, to show what each piece gives.

    python benchmarks/bench_update.py              # all set-ups, about 3 minutes
    python benchmarks/bench_update.py --quick      # smoke check
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import torch

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hrl_edu import fast_update, train  # noqa: E402
from hrl_edu.sac import DiscreteSAC, DiscreteSACConfig  # noqa: E402

RESULTS = ROOT / "data" / "benchmarks"
ANT = ({"ddpg.normalise_inputs": "true", "time_scales": "50,10", "l0_goal_horizon": "100",
        "l0_updates_per_episode": "200", "subgoal_radius": "2.0"}, {"body": "heavy", "subgoal": "xy"})


def learners(agent):
    return [lvl.learner for lvl in agent.levels] if hasattr(agent, "levels") else [agent.learner]


def set_fast(agent, fast: bool) -> None:
    for lrn in learners(agent):
        lrn.config.fast_update = fast


def build(algo: str, env_id: str, overrides: dict, env_kwargs: dict | None, warm_episodes: int):
    env = train.make_env(env_id, **(env_kwargs or {}))
    spec = train._algo(algo)
    sections = spec.defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(algo=algo), overrides)
    agent = spec.build(env, sections, 0)
    if hasattr(agent, "levels"):
        agent.config.learning_starts_episodes = 10**9  # warm-up episodes fill the buffers, no updates
    for ep in range(warm_episodes):
        agent.run_episode(env, train=True, seed=ep)
    env.close()
    return agent


class OneBatch:
    """A discrete SAC learner and one fixed batch: ``update()`` is one learner update."""

    def __init__(self):
        rng = np.random.default_rng(0)
        B, o = 256, 10
        self.batch = {"obs": rng.normal(size=(B, o)).astype(np.float32),
                      "action": rng.integers(0, 4, B).astype(np.float32), "reward": -rng.random(B).astype(np.float32),
                      "next_obs": rng.normal(size=(B, o)).astype(np.float32), "terminated": np.zeros(B, np.float32)}
        self.learner = DiscreteSAC(o, 4, DiscreteSACConfig())

    def update(self):
        return self.learner.update(self.batch)


def setups(quick: bool) -> dict:
    """name -> (agent factory, rounds). An agent's ``update()`` is one round."""
    def flat(env_id, hidden):
        over = {"learning_starts": "1000"} | ({"hidden": hidden} if hidden else {})
        return lambda: build("sac-her", env_id, over, None, 20)

    def hac(env_id, overrides, env_kwargs, episodes):
        return lambda: build("hac", env_id, overrides, env_kwargs, episodes)

    r = 3 if quick else 1
    return {
        "sac-her PointReach (64,64)": (flat("PointReach-v0", "64,64"), 400 // r),
        "sac-her FetchReach-v4 (64,64)": (flat("FetchReach-v4", "64,64"), 400 // r),
        "sac-her PointReach, SAC defaults (3x256)": (flat("PointReach-v0", None), 150 // r),
        "discrete SAC (2x256, 4 options)": (OneBatch, 300 // r),
        "hac PointFourRooms (40 x 1024 per level)": (hac("PointFourRooms-v0", {}, None, 6), 12 // r),
        "hac AntReacher, ant_reacher.yaml (200 + 40 x 1024)": (hac("AntReacher-v0", *ANT, 3), 3 if quick else 6),
    }


def measure(make, rounds: int, profile: bool) -> dict:
    agent = make()
    pair = {}
    for fast in (False, True):
        pair[fast] = copy.deepcopy(agent)
        set_fast(pair[fast], fast)
        pair[fast].update()  # the first update builds the fast path's cache: not timed
    times = {False: [], True: []}
    for _ in range(rounds):
        for fast in (False, True):
            t = time.perf_counter()
            pair[fast].update()
            times[fast].append(time.perf_counter() - t)
    out = {
        "rounds": rounds,
        "readable_ms": 1e3 * statistics.median(times[False]), "fast_ms": 1e3 * statistics.median(times[True]),
        "readable_min_ms": 1e3 * min(times[False]), "fast_min_ms": 1e3 * min(times[True]),
    }
    out["ratio"] = out["readable_ms"] / out["fast_ms"]
    if profile:
        from torch.profiler import ProfilerActivity
        from torch.profiler import profile as tprofile

        tables = {}
        for fast in (False, True):
            with tprofile(activities=[ProfilerActivity.CPU]) as prof:
                for _ in range(max(1, rounds // 10)):
                    pair[fast].update()
            tables["fast" if fast else "readable"] = prof.key_averages().table(sort_by="self_cpu_time_total",
                                                                                row_limit=12)
        out["profile"] = tables
    return out


def _per_tensor_polyak(self, tau):
    with torch.no_grad():
        for pt, p in zip(self.t_params, self.s_params, strict=True):
            pt.lerp_(p, tau)
        for bt, b in zip(self.t_bufs, self.s_bufs, strict=True):
            bt.copy_(b)


def _relu_out_of_place(layers, x):
    last = len(layers) - 1
    for i, (w, b) in enumerate(layers):
        x = torch.nn.functional.linear(x, w, b)
        if i < last:
            x = torch.relu(x)
    return x


#: --ablate: one piece of the fast path put back to the readable way, (object, attribute, replacement)
ABLATIONS = {
    "Adam.step() instead of the direct fused call": (fast_update.FusedAdamStep, "__call__", lambda self: self.opt.step()),
    "one lerp_ per tensor instead of foreach": (fast_update.Polyak, "__call__", _per_tensor_polyak),
    "out-of-place ReLU": (fast_update, "mlp_forward", _relu_out_of_place),
}


def ablate(make, rounds: int) -> dict:
    """Fast path against the fast path with one piece reverted, rounds interleaved; ratio > 1: the piece pays."""
    agent = make()
    a, b = copy.deepcopy(agent), copy.deepcopy(agent)
    set_fast(a, True)
    set_fast(b, True)
    a.update()
    b.update()
    out = {}
    for name, (obj, attr, repl) in ABLATIONS.items():
        orig = getattr(obj, attr)
        times = {"fast": [], "reverted": []}
        for _ in range(rounds):
            t = time.perf_counter()
            a.update()
            times["fast"].append(time.perf_counter() - t)
            setattr(obj, attr, repl)
            try:
                t = time.perf_counter()
                b.update()
                times["reverted"].append(time.perf_counter() - t)
            finally:
                setattr(obj, attr, orig)
        f, r = statistics.median(times["fast"]), statistics.median(times["reverted"])
        out[name] = {"fast_ms": 1e3 * f, "reverted_ms": 1e3 * r, "ratio": r / f}
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="fewer rounds (smoke check)")
    p.add_argument("--only", nargs="*", default=None, help="substrings of the set-up names to run")
    p.add_argument("--profile", action="store_true", help="add torch.profiler tables (fast and readable)")
    p.add_argument("--ablate", action="store_true",
                   help="instead: the fast path against itself with one piece put back (what each piece gives)")
    p.add_argument("--out", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    load0 = os.getloadavg()
    results = {}
    if args.ablate:
        for name, (make, rounds) in setups(args.quick).items():
            if args.only and not any(s in name for s in args.only):
                continue
            r = results[name] = ablate(make, rounds)
            print(name)
            for piece, v in r.items():
                print(f"  {piece:<48}{v['reverted_ms']:>9.2f} ms reverted, {v['fast_ms']:>9.2f} ms fast: "
                      f"{v['ratio']:.3f}x", flush=True)
    if not args.ablate:
        print(f"{'set-up':<52}{'readable ms':>12}{'fast ms':>9}{'ratio':>7}   (min readable / fast ms)")
    for name, (make, rounds) in setups(args.quick).items():
        if args.ablate or (args.only and not any(s in name for s in args.only)):
            continue
        r = results[name] = measure(make, rounds, args.profile)
        print(f"{name:<52}{r['readable_ms']:>12.2f}{r['fast_ms']:>9.2f}{r['ratio']:>6.2f}x"
              f"   ({r['readable_min_ms']:.2f} / {r['fast_min_ms']:.2f})", flush=True)
        for label, table in r.get("profile", {}).items():
            print(f"\n{label} path, torch.profiler:\n{table}")
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / f"bench_update_{time.strftime('%Y%m%d-%H%M%S')}.json"
    cmd = "python benchmarks/bench_update.py" + "".join(f" {a}" for a in (argv if argv is not None else sys.argv[1:]))
    path.write_text(json.dumps({
        "command": cmd, "commit": train.git_commit(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "load_before": load0, "load_after": os.getloadavg(), "torch": torch.__version__, "results": results,
    }, indent=2))
    print(f"load average {load0[0]:.2f} -> {os.getloadavg()[0]:.2f}; wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
