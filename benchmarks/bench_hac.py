"""HAC on PointFourRooms over seeds: 2 levels, 3 levels, 2 levels without subgoal testing, flat SAC+HER.

Reads the reference runs in ``data/`` (``tools/make_data.py`` entries ``hac2_FourRooms``,
``hac3_FourRooms``, ``hac2-notest_FourRooms``, ``sac-her_FourRooms``: one env-step budget for all,
greedy evaluation every 5000 steps on 20 fixed goals), or with ``--train`` trains fresh runs with
the same settings (``--jobs`` at a time, at most 2) into ``--runs-dir``. Prints:

* success rate (greedy, 20 goals) mean +- std and min/max over seeds at every ``--every`` env steps;
* per run: final success, the env steps (and wall seconds) at which it first reached
  ``--threshold`` (0.9), and its wall time (``wall_s`` of the last metrics.csv row: it includes the
  evaluations, and was measured under whatever load the machine had);
* HAC's training-loop speed: fresh 2-level runs of ``--speed-steps`` env steps with the papers'
  schedule (40 updates per level per episode, batch 1024), no evaluation, with the load average: the
  fast update (``ddpg.fast_update``, the default) and the readable one side by side (alternating, each
  in a fresh process), their ratio, the updates' share of the time and each run's peak RSS.

An evaluation happens at the first episode end at or past each multiple of eval_every, so runs of a
group evaluate at slightly different env steps (HAC episodes end early on success); the tables and
the curves put each evaluation on its scheduled step (``floor(env_steps / eval_every) * eval_every``).

Writes ``benchmarks/results/bench_hac_<stamp>.csv`` (the budget table), ``..._runs.csv`` (per run),
``..._curves.png`` (``hrl_edu.plots.learning_curves``) and ``....json`` (command, commit, date, load,
speed).

    python benchmarks/bench_hac.py                          # tables from data/ + a 20k-step speed run
    python benchmarks/bench_hac.py --speed-steps 0          # tables only (seconds)
    python benchmarks/bench_hac.py --train --jobs 2         # fresh runs (tens of minutes)
"""

from __future__ import annotations

import argparse
import csv
import datetime
import importlib.util
import json
import multiprocessing
import os
import shlex
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
ENV = "PointFourRooms-v0"
#: label -> make_data entry
GROUPS = {
    "HAC 2 levels": "hac2_FourRooms",
    "HAC 3 levels": "hac3_FourRooms",
    "HAC 2 levels, no subgoal test": "hac2-notest_FourRooms",
    "flat SAC+HER": "sac-her_FourRooms",
}
#: the papers' schedule (Levy num_updates, CHAC n_train_batches; batch 1024), HAC's defaults
PAPER_SCHEDULE = {"levels": "2", "updates_per_episode": "40", "batch_size": "1024"}


def make_data_module():
    spec = importlib.util.spec_from_file_location("make_data", ROOT / "tools" / "make_data.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _train_one(algo, env, steps, seed, out, overrides):
    from hrl_edu import train

    train.train(algo, env, steps=steps, seed=seed, out=out, overrides=overrides, progress=False, overwrite=True)
    (Path(out) / "resume.pt").unlink(missing_ok=True)
    print(f"  trained {Path(out).name}", flush=True)
    return str(out)


def fresh_runs(runs_dir: Path, jobs: int, steps: int | None, seeds: list[int] | None) -> tuple[dict, int]:
    """Train every group with make_data's settings (``steps``/``seeds`` replace them when given)."""
    md = make_data_module()
    tasks, groups = [], {}
    for label, name in GROUPS.items():
        algo, env, st, sd, overrides = md.ENTRIES[name]
        st = steps or st
        groups[label] = []
        for seed in seeds if seeds is not None else sd:
            out = runs_dir / f"{name}_s{seed}"
            groups[label].append(out)
            tasks.append((algo, env, st, seed, out, dict(overrides)))
    tasks.sort(key=lambda t: t[0] == "hac")  # the slow flat learner first
    if jobs > 1:
        with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            list(pool.map(_train_one, *zip(*tasks, strict=True)))
    else:
        for t in tasks:
            _train_one(*t)
    return groups, steps or md.FOURROOMS_STEPS


def data_runs(data: Path) -> tuple[dict, int]:
    manifest = {e["name"]: e for e in json.loads((data / "manifest.json").read_text())["entries"]}
    missing = [n for n in GROUPS.values() if n not in manifest]
    if missing:
        raise SystemExit(f"{data}/manifest.json has no entries {missing}: run tools/make_data.py --only {' '.join(missing)}"
                         " (or pass --train)")
    budgets = {manifest[n]["env_steps"] for n in GROUPS.values()}
    if len(budgets) != 1:
        print(f"warning: the entries have different env-step budgets {sorted(budgets)}", file=sys.stderr)
    return {label: [data / r for r in manifest[n]["runs"]] for label, n in GROUPS.items()}, max(budgets)


def scheduled_rows(run_dir: Path) -> tuple[list[dict], int]:
    """metrics.csv rows with ``budget``: the scheduled evaluation step of each row."""
    from hrl_edu import train

    every = json.loads((run_dir / "config.json").read_text())["train"]["eval_every"]
    rows = train.read_metrics(run_dir)
    for r in rows:
        r["budget"] = int(r["env_steps"]) // every * every
    return rows, every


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
    p.add_argument("--data", type=Path, default=ROOT / "data", help="where the manifest and runs are")
    p.add_argument("--train", action="store_true", help="train fresh runs (make_data's settings) instead of reading data/")
    p.add_argument("--runs-dir", type=Path, default=ROOT / "runs" / "bench_hac", help="where --train writes its runs")
    p.add_argument("--jobs", type=int, default=2, help="--train: runs at once (1 or 2)")
    p.add_argument("--steps", type=int, default=None, help="--train: env steps per run (default: make_data's)")
    p.add_argument("--seeds", type=int, nargs="*", default=None, help="--train: seeds (default: make_data's)")
    p.add_argument("--every", type=int, default=10_000, help="budget rows every this many env steps")
    p.add_argument("--threshold", type=float, default=0.9)
    p.add_argument("--speed-steps", type=int, default=20_000, help="fresh HAC speed runs (0: skip)")
    p.add_argument("--speed-pairs", type=int, default=1, help="speed runs per update path (fast and readable alternate)")
    p.add_argument("--out", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    if not 1 <= args.jobs <= 2:
        raise SystemExit("--jobs must be 1 or 2 (2 shared cores)")

    from hrl_edu import plots, train

    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    meta = {
        "command": " ".join(["python benchmarks/bench_hac.py",
                             *map(shlex.quote, argv if argv is not None else sys.argv[1:])]),
        "commit": train.git_commit(),
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "loadavg_start": [round(x, 2) for x in os.getloadavg()],
        "cpus": os.cpu_count(),
        "env": ENV,
        "threshold": args.threshold,
    }
    if args.train:
        groups, budget = fresh_runs(args.runs_dir, args.jobs, args.steps, args.seeds)
        meta["source"] = str(args.runs_dir)
    else:
        groups, budget = data_runs(args.data)
        meta["source"] = str(args.data.resolve().relative_to(ROOT)) if args.data.resolve().is_relative_to(ROOT) else args.data.name
    meta["env_steps_per_run"] = budget

    # ---- per run
    runs, per_group_rows = [], {}
    for label, dirs in groups.items():
        per_group_rows[label] = []
        for d in dirs:
            rows, every = scheduled_rows(d)
            per_group_rows[label].append(rows)
            hit = next((r for r in rows if r["eval_success_rate"] >= args.threshold), None)
            runs.append({
                "group": label, "run": d.name, "final_env_steps": int(rows[-1]["env_steps"]),
                "final_success": rows[-1]["eval_success_rate"], "max_success": max(r["eval_success_rate"] for r in rows),
                f"first_env_steps_ge_{args.threshold}": int(hit["env_steps"]) if hit else "",
                f"wall_s_at_ge_{args.threshold}": hit["wall_s"] if hit else "",
                "wall_s": rows[-1]["wall_s"], "steps_per_s_incl_eval": round(rows[-1]["env_steps"] / rows[-1]["wall_s"], 1),
            })

    # ---- budget table: the evaluation scheduled at each budget (the final one for the last budget)
    budgets = list(range(args.every, budget + 1, args.every))
    if not budgets or budgets[-1] != budget:
        budgets.append(budget)
    table = []
    for label, seeds_rows in per_group_rows.items():
        for b in budgets:
            vals = []
            for rows in seeds_rows:
                at = [r for r in rows if r["budget"] <= b]
                vals.append(at[-1]["eval_success_rate"] if at else float("nan"))
            v = np.array(vals, dtype=float)
            table.append({"group": label, "budget": b, "n": len(v), "mean": round(float(v.mean()), 3),
                          "std": round(float(v.std(ddof=1)) if len(v) > 1 else float("nan"), 3), "min": float(v.min()), "max": float(v.max()),
                          f"seeds_ge_{args.threshold}": int((v >= args.threshold).sum())})

    # ---- print
    labels = list(groups)
    print(f"\n{ENV}: greedy success (20 fixed goals), mean ± std [min, max] over seeds, at env-step budgets")
    head = f"{'env steps':>9} | " + " | ".join(f"{lab} (n={len(groups[lab])})".ljust(30) for lab in labels)
    print(head)
    print("-" * len(head))
    for b in budgets:
        cells = []
        for lab in labels:
            r = next(t for t in table if t["group"] == lab and t["budget"] == b)
            cells.append(f"{r['mean']:.2f} ± {r['std']:.2f} [{r['min']:.2f}, {r['max']:.2f}]".ljust(30))
        print(f"{b:>9} | " + " | ".join(cells))
    print(f"\nper run: first evaluation with success >= {args.threshold}, and wall time (includes evaluations; "
          "2 runs at once on 2 shared cores)")
    print(f"{'run':<28} {'final':>6} {'max':>5} {'steps to ' + str(args.threshold):>14} {'wall s then':>11} "
          f"{'wall s':>8} {'steps/s':>8}")
    for r in runs:
        k = f"first_env_steps_ge_{args.threshold}"
        w = f"wall_s_at_ge_{args.threshold}"
        print(f"{r['run']:<28} {r['final_success']:>6.2f} {r['max_success']:>5.2f} {str(r[k] or 'never'):>14} "
              f"{str(r[w] or '-'):>11} {r['wall_s']:>8.0f} {r['steps_per_s_incl_eval']:>8.0f}")
    for lab in labels:
        rs = [r for r in runs if r["group"] == lab]
        n_hit = sum(1 for r in rs if r[f"first_env_steps_ge_{args.threshold}"] != "")
        print(f"  {lab}: {n_hit}/{len(rs)} seeds reached >= {args.threshold} within {budget} env steps; "
              f"wall time {min(r['wall_s'] for r in rs):.0f}-{max(r['wall_s'] for r in rs):.0f} s per run")

    if args.speed_steps:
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

    # ---- write
    args.out.mkdir(parents=True, exist_ok=True)
    base = args.out / f"bench_hac_{stamp}"
    for path, rows in ((base.with_suffix(".csv"), table), (Path(f"{base}_runs.csv"), runs)):
        with path.open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    meta["table"], meta["runs"] = table, runs
    Path(f"{base}.json").write_text(json.dumps(meta, indent=2) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with tempfile.TemporaryDirectory() as tmp:  # runs put on their scheduled steps, so seeds align
        snapped = {}
        for lab, dirs in groups.items():
            snapped[lab] = []
            for i, (d, rows) in enumerate(zip(dirs, per_group_rows[lab], strict=True)):
                sd = Path(tmp) / lab.replace(" ", "_").replace(",", "") / f"{i}_{d.name}"
                sd.mkdir(parents=True)
                with (sd / "metrics.csv").open("w", newline="") as fh:
                    w = csv.DictWriter(fh, fieldnames=["env_steps", "eval_success_rate"])
                    w.writeheader()
                    seen = {}
                    for r in rows:
                        seen[r["budget"]] = r["eval_success_rate"]  # the last row wins on a shared step
                    w.writerows({"env_steps": b, "eval_success_rate": v} for b, v in seen.items())
                snapped[lab].append(sd)
        fig, ax = plt.subplots(figsize=(7, 4))
        plots.learning_curves(snapped, ax=ax, title=f"{ENV}: greedy success, mean ± std over seeds")
        ax.axhline(args.threshold, color="0.5", ls=":", lw=1)
        fig.text(0.01, 0.005, f"{meta['command']}  |  {meta['commit'][:12]}  |  {meta['date']}", fontsize=6, color="0.4")
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        fig.savefig(f"{base}_curves.png", dpi=120)
    print(f"\nwrote {base}.csv, {base}_runs.csv, {base}_curves.png, {base}.json")
    print(f"command: {meta['command']}\ncommit: {meta['commit']}\ndate: {meta['date']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
