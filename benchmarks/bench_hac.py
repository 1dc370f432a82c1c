"""HAC's training-loop speed on PointFourRooms: the fast update against the readable one.

Fresh 2-level runs of ``--speed-steps`` env steps with the papers' schedule (40 updates per level per episode,
batch 1024), no evaluation, with the load average: the fast update (``ddpg.fast_update``, the default) and the
readable one side by side (alternating, each in a fresh process), their ratio, the updates' share of the time and
each run's peak RSS. Writes ``data/benchmarks/bench_hac_<stamp>.json`` (command, commit, date, load, every run).

What the same set-up learns (2 and 3 levels, no subgoal testing, flat SAC+HER) is experiment ``hac_four_rooms``:
``hrl-edu report --compare hac_four_rooms``.

    python benchmarks/bench_hac.py                          # one pair of 20k-step runs
    python benchmarks/bench_hac.py --speed-pairs 2          # two pairs, the order alternating
"""

from __future__ import annotations

import argparse
import datetime
import json
import multiprocessing
import os
import shlex
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "data" / "benchmarks"
ENV = "PointFourRooms-v0"
#: the papers' schedule (Levy num_updates, CHAC n_train_batches; batch 1024), HAC's defaults
PAPER_SCHEDULE = {"levels": "2", "updates_per_episode": "40", "batch_size": "1024"}


def speed(steps: int, seed: int = 0, fast_update: bool = True) -> dict:
    """Env steps/s of HAC's training loop alone (no evaluation), the papers' schedule; one fresh process per call
    (so the peak RSS is this run's). ``fast_update=False`` runs the learners' readable update."""
    import resource

    import torch

    from hrl_edu import train

    spec = train._algo("hac")
    env = train.make_env(ENV)
    cfg = train.TrainConfig(algo="hac", env_id=ENV, seed=seed, **spec.train_defaults)
    sections = spec.defaults(env, None)
    train.apply_overrides(sections, cfg, {**PAPER_SCHEDULE, "ddpg.fast_update": str(fast_update).lower()})
    torch.set_num_threads(cfg.torch_threads)
    torch.manual_seed(seed)
    agent = spec.build(env, sections, seed)
    clocks = {"env.step": 0.0, "acting": 0.0, "updates": 0.0}

    def timed(name, fn):
        def inner(*a, **k):
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                clocks[name] += time.perf_counter() - t
        return inner

    agent.update = timed("updates", agent.update)
    env.step = timed("env.step", env.step)
    for lvl in agent.levels:
        lvl.learner.act = timed("acting", lvl.learner.act)
    load0 = os.getloadavg()
    n, marks, first = 0, [], seed
    t0 = time.perf_counter()
    while n < steps:
        n += agent.run_episode(env, train=True, seed=first)["steps"]
        first = None
        marks.append((n, time.perf_counter() - t0, dict(clocks)))
    total = marks[-1][1]
    half = next(m for m in marks if m[0] >= n / 2)
    env.close()
    return {
        "fast_update": fast_update,
        "env_steps": n,
        "seconds": round(total, 2),
        "steps_per_s": round(n / total, 1),
        "steps_per_s_second_half": round((n - half[0]) / (total - half[1]), 1),
        "update_share_second_half": round((marks[-1][2]["updates"] - half[2]["updates"]) / (total - half[1]), 3),
        # where the time of the second half goes, microseconds per env step
        "us_per_step_second_half": {
            **{k: round((marks[-1][2][k] - half[2][k]) / (n - half[0]) * 1e6, 1) for k in clocks},
            "rest": round(((total - half[1]) - sum(marks[-1][2][k] - half[2][k] for k in clocks)) / (n - half[0]) * 1e6,
                          1),
            "total": round((total - half[1]) / (n - half[0]) * 1e6, 1),
        },
        "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "updates_per_episode": int(sections["hac"].updates_per_episode),
        "batch_size": int(sections["hac"].batch_size),
        "use_target_networks": bool(getattr(sections.get("ddpg"), "use_target_networks", False)),
        "loadavg_before": [round(x, 2) for x in load0],
        "loadavg_after": [round(x, 2) for x in os.getloadavg()],
        "cpus": os.cpu_count(),
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--speed-steps", type=int, default=20_000, help="env steps of each fresh HAC run")
    p.add_argument("--speed-pairs", type=int, default=1, help="runs per update path (fast and readable alternate)")
    p.add_argument("--out", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    if args.speed_steps < 1 or args.speed_pairs < 1:
        raise SystemExit("--speed-steps and --speed-pairs must be >= 1")

    from hrl_edu import train

    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    meta = {
        "command": " ".join(["python benchmarks/bench_hac.py",
                             *map(shlex.quote, argv if argv is not None else sys.argv[1:])]),
        "commit": train.git_commit(),
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "loadavg_start": [round(x, 2) for x in os.getloadavg()],
        "cpus": os.cpu_count(),
        "env": ENV,
    }
    print(f"\nHAC training-loop speed: fresh 2-level runs, {args.speed_steps} env steps, 40 updates per level "
          "per episode at batch 1024, no evaluation; fast_update (the default) and the readable update, "
          f"alternating, {args.speed_pairs} pair(s), each in a fresh process ...", flush=True)
    ctx = multiprocessing.get_context("spawn")
    runs_speed = []
    for i in range(args.speed_pairs):
        for fast in ((True, False) if i % 2 == 0 else (False, True)):
            with ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
                runs_speed.append(pool.submit(speed, args.speed_steps, 0, fast).result())
            s = runs_speed[-1]
            print(f"  {'fast    ' if fast else 'readable'}: {s['steps_per_s']} env steps/s overall "
                  f"({s['env_steps']} steps in {s['seconds']} s), {s['steps_per_s_second_half']} over the second "
                  f"half (updates {s['update_share_second_half']:.0%} of it), peak RSS {s['peak_rss_mb']:.0f} MB; "
                  f"load {s['loadavg_before'][0]:.2f} -> {s['loadavg_after'][0]:.2f}", flush=True)
    by = {f: [r for r in runs_speed if r["fast_update"] is f] for f in (True, False)}
    ratio = [a["steps_per_s_second_half"] / b["steps_per_s_second_half"] for a, b in zip(by[True], by[False],
                                                                                         strict=True)]
    meta["speed"] = {"runs": runs_speed, "ratio_fast_readable_second_half": ratio}
    print("\n| update path | env steps/s overall | env steps/s second half | updates' share | peak RSS MB |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for f, lab in ((True, "fast_update (default)"), (False, "readable (ddpg.fast_update=false)")):
        rs = by[f]
        print(f"| {lab} | {np.mean([r['steps_per_s'] for r in rs]):.0f} | "
              f"{np.mean([r['steps_per_s_second_half'] for r in rs]):.0f} | "
              f"{np.mean([r['update_share_second_half'] for r in rs]):.0%} | "
              f"{np.mean([r['peak_rss_mb'] for r in rs]):.0f} |")
    print(f"| ratio fast / readable (second half, per pair) | | {' '.join(f'{x:.2f}x' for x in ratio)} | | |")
    print("\nWhere a step's time goes (second half, microseconds per env step):\n")
    parts = list(runs_speed[0]["us_per_step_second_half"])
    print("| update path | " + " | ".join(parts) + " |")
    print("| --- |" + " ---: |" * len(parts))
    for f, lab in ((True, "fast_update"), (False, "readable")):
        print(f"| {lab} | " + " | ".join(f"{np.mean([r['us_per_step_second_half'][k] for r in by[f]]):.0f}"
                                         for k in parts) + " |")
    meta["loadavg_end"] = [round(x, 2) for x in os.getloadavg()]
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / f"bench_hac_{stamp}.json"
    path.write_text(json.dumps(meta, indent=2) + "\n")
    print(f"\nwrote {path.resolve().relative_to(ROOT) if path.resolve().is_relative_to(ROOT) else path}")
    print(f"command: {meta['command']}\ncommit: {meta['commit']}\ndate: {meta['date']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
