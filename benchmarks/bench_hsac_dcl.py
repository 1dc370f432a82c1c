"""HSAC-DCL against its baselines, over seeds: the paper's claims measured at a budget that runs here.

Variants (``--variants``, default all):

================================  ============================================================
``sac``, ``sac-her``              flat SAC without / with HER (``hrl_edu.train``)
``sac-her-ng``                    flat SAC+HER with the sub-controllers' Ng shaping: the control that
                                  separates the decomposition from the shaping
``hsac-ng``, ``hsac-paper``       hierarchy, options practised uniformly, Ng / paper shaping
``dcl-<variant>-<shaping>``       hierarchy + dynamic curriculum; variant in paper | reverse |
                                  lp (learning_progress); shaping in ng | paper
================================  ============================================================

Metrics per run (greedy evaluations every ``--eval-every`` steps, ``--eval-episodes`` fixed goals):

* ``avg_return``: mean of the evaluation returns over the whole run (the paper's "average reward",
  an area under the curve); ``avg_return01`` the same on the paper's +1/0 reward scale
  (``return + episode length``: steps spent at the goal), on which "% higher" is meaningful;
* ``final_success``: greedy success rate at the end; ``final_return``;
* ``steps_to_threshold``: first evaluation with success >= ``--threshold`` (empty if never).

Writes into ``--out`` (default ``data/hsac_dcl``): ``runs/<variant>_<env>_s<seed>/`` (run dirs),
``results.csv`` (one row per run; run dirs keep config.json and metrics.csv, checkpoint.pt only for the first seed
by default, never resume.pt), ``summary.csv`` (per variant: mean, std over seeds), ``curves.png``,
and ``meta.json`` (command, commit, date, settings). Runs already complete in ``runs/`` are reused,
so an interrupted benchmark continues where it stopped (a run cut off midway starts again). ``--workers N`` trains
N runs at a time, each in its own process.

    python benchmarks/bench_hsac_dcl.py                         # ArmReach, 10000 steps, seeds 0 1 2
    python benchmarks/bench_hsac_dcl.py --env ArmPush7DoF-v0 --steps 10000 --variants sac-her hsac-ng dcl-paper-ng
    python benchmarks/bench_hsac_dcl.py --steps 100000 --seeds 0 1 2 3 4 --workers 2   # two runs at a time
    python benchmarks/bench_hsac_dcl.py --smoke                 # seconds: checks the script only
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import math
import shlex
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CURRICULA = {"paper": "paper", "reverse": "reverse", "lp": "learning_progress"}


def variants() -> dict[str, tuple[str, dict]]:
    """name -> (algorithm, overrides)."""
    # sac-her-ng: the flat control with the sub-controllers' Ng shaping (same potential and scale)
    out = {"sac-her": ("sac-her", {}), "sac": ("sac", {}), "sac-her-ng": ("sac-her", {"shaping": "ng"})}
    for shaping in ("ng", "paper"):  # Ng shaping first: the most informative runs finish first
        out[f"hsac-{shaping}"] = ("hsac", {"shaping": shaping})
        for short, variant in CURRICULA.items():
            out[f"dcl-{short}-{shaping}"] = ("hsac-dcl", {"shaping": shaping, "curriculum.variant": variant})
    return out


def train_one(algo, env, steps, seed, run_dir, overrides, keep_resume, keep_checkpoint) -> float:
    """Train one run from scratch (a worker process may call this); returns its wall seconds."""
    import torch

    from hrl_edu import train

    torch.set_num_threads(1)
    run_dir = Path(run_dir)
    t = time.perf_counter()
    train.train(algo, env, steps=steps, seed=seed, out=run_dir, overrides=overrides, progress=False, overwrite=True)
    if not keep_resume:  # replay buffers: megabytes each, not needed to load or plot a run
        (run_dir / "resume.pt").unlink(missing_ok=True)
    if not keep_checkpoint:
        (run_dir / "checkpoint.pt").unlink(missing_ok=True)  # curves need metrics.csv only
    return time.perf_counter() - t


def run_metrics(run_dir: Path, threshold: float, ep_len: int) -> dict:
    from hrl_edu import train

    rows = train.read_metrics(run_dir)
    rets = np.array([r["eval_return"] for r in rows], dtype=float)
    succ = np.array([r["eval_success_rate"] for r in rows], dtype=float)
    hit = [r["env_steps"] for r in rows if r["eval_success_rate"] >= threshold]
    return {
        "avg_return": float(rets.mean()),
        "avg_return01": float(rets.mean() + ep_len),
        "final_return": float(rets[-1]),
        "final_success": float(succ[-1]),
        "max_success": float(succ.max()),
        "steps_to_threshold": hit[0] if hit else "",
        "env_steps": int(rows[-1]["env_steps"]),
        "wall_s": float(rows[-1]["wall_s"]),
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--env", default="ArmReach7DoF-v0")
    p.add_argument("--steps", type=int, default=10000)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--variants", nargs="+", default=["all"], help=f"'all' or some of: {' '.join(variants())}")
    p.add_argument("--eval-every", type=int, default=1000)
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--threshold", type=float, default=0.5, help="success rate for steps_to_threshold")
    p.add_argument("--hidden", default="64,64", help="hidden widths of every SAC net (flat and sub-controllers)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="extra override for hsac runs")
    p.add_argument("--out", default=str(ROOT / "data" / "hsac_dcl"))
    p.add_argument("--keep-resume", action="store_true", help="keep resume.pt (replay buffers) in the run dirs")
    p.add_argument("--checkpoints", choices=("all", "first-seed", "none"), default="first-seed",
                   help="which runs keep checkpoint.pt (data/ stays small; videos need one trained agent)")
    p.add_argument("--workers", type=int, default=1, help="runs trained at a time, each in its own process")
    p.add_argument("--smoke", action="store_true", help="tiny sizes: check that everything runs")
    args = p.parse_args(argv)
    if args.workers < 1:
        p.error(f"--workers {args.workers}: must be >= 1")

    import torch

    from hrl_edu import plots, train

    torch.set_num_threads(1)
    table = variants()
    chosen = list(table) if args.variants == ["all"] else args.variants
    unknown = [v for v in chosen if v not in table]
    if unknown:
        p.error(f"unknown variants {unknown}; allowed: {' '.join(table)}")
    if args.smoke:
        args.steps, args.eval_every, args.eval_episodes, args.seeds = 300, 150, 2, args.seeds[:1]
    out = Path(args.out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    env = train.make_env(args.env if "/" in args.env else f"hrl_edu/{args.env}")
    ep_len = env.spec.max_episode_steps
    env.close()
    extra = dict(kv.split("=", 1) for kv in args.set)

    # seeds outermost: an interrupted benchmark has every variant at the same number of seeds (complete runs are
    # reused when it is started again); with --workers N the runs still start in that order
    jobs = []
    for seed in args.seeds:
        for name in chosen:
            algo, ov = table[name]
            run_dir = out / "runs" / f"{name}_{args.env.split('-')[0]}_s{seed}"
            overrides = {"eval_every": str(args.eval_every), "eval_episodes": str(args.eval_episodes), **ov}
            overrides["hidden" if algo in ("sac", "sac-her") else "sac.hidden"] = args.hidden
            if algo.startswith("hsac"):
                overrides["meta.hidden"] = args.hidden
                overrides.update(extra)
            if args.smoke:
                overrides.update(learning_starts="100", batch_size="32")
                if algo.startswith("hsac"):
                    overrides["meta_batch_size"] = "8"
            done = (run_dir / "metrics.csv").exists() and train.read_metrics(run_dir)[-1]["env_steps"] >= args.steps
            keep_ckpt = args.checkpoints == "all" or (args.checkpoints == "first-seed" and seed == args.seeds[0])
            jobs.append((name, algo, seed, run_dir, overrides, done, keep_ckpt))
    todo = [(algo, args.env, args.steps, seed, str(run_dir), overrides, args.keep_resume, keep_ckpt)
            for name, algo, seed, run_dir, overrides, done, keep_ckpt in jobs if not done]
    if todo:
        print(f"{len(todo)} of {len(jobs)} runs to train, {args.workers} at a time", flush=True)
    if args.workers == 1:
        for job in todo:
            print(f"{Path(job[4]).name}: {train_one(*job):6.1f} s", flush=True)
    elif todo:
        import concurrent.futures as cf
        import multiprocessing as mp

        with cf.ProcessPoolExecutor(args.workers, mp_context=mp.get_context("spawn")) as pool:
            futures = {pool.submit(train_one, *job): Path(job[4]).name for job in todo}
            for fut in cf.as_completed(futures):
                print(f"{futures[fut]}: {fut.result():6.1f} s", flush=True)  # a failed run raises here
    results = []
    for name, algo, seed, run_dir, _, _, _ in jobs:
        row = {"variant": name, "algo": algo, "seed": seed, **run_metrics(run_dir, args.threshold, ep_len),
               "run": str(run_dir.relative_to(out))}
        results.append(row)
        print(f"{name:<18} seed {seed}:", {k: row[k] for k in ("avg_return", "final_success", "steps_to_threshold")},
              flush=True)

    with (out / "results.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(results[0]))
        w.writeheader()
        w.writerows(results)

    summary = []
    for name in chosen:
        rs = [r for r in results if r["variant"] == name]
        row = {"variant": name, "n_seeds": len(rs)}
        for key in ("avg_return", "avg_return01", "final_success", "final_return"):
            v = np.array([r[key] for r in rs], dtype=float)
            sd = float(v.std(ddof=1)) if len(v) > 1 else float("nan")
            row[f"{key}_mean"], row[f"{key}_std"] = round(float(v.mean()), 3), round(sd, 3)
        hits = [r["steps_to_threshold"] for r in rs if r["steps_to_threshold"] != ""]
        row["reached_threshold"] = f"{len(hits)}/{len(rs)}"
        row["steps_to_threshold_mean"] = round(float(np.mean(hits)), 1) if hits else ""
        summary.append(row)
    with (out / "summary.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(summary[0]))
        w.writeheader()
        w.writerows(summary)

    # the three questions, each a pair that differs in one thing: Welch's 95% interval of the difference of mean
    # avg_return01 and final success; "inconclusive" when it spans 0 or an arm has fewer than 5 seeds
    from hrl_edu import report

    diffs = []
    for a, b, question in (("sac-her-ng", "sac-her", "shaping, flat"), ("hsac-ng", "sac-her-ng", "the decomposition"),
                           ("dcl-paper-ng", "hsac-ng", "the curriculum"), ("dcl-reverse-ng", "hsac-ng", "the reversed curriculum")):
        ra = [r for r in results if r["variant"] == a]
        rb = [r for r in results if r["variant"] == b]
        if len(ra) < 2 or len(rb) < 2:
            continue
        for key in ("avg_return01", "final_success"):
            xa, xb = [r[key] for r in ra], [r[key] for r in rb]
            lo, hi = report.welch_diff_ci(xa, xb)
            v = report.verdict((lo, hi), n=min(len(xa), len(xb)))
            diffs.append({"question": question, "a": a, "b": b, "metric": key, "n_a": len(xa), "n_b": len(xb),
                          "difference": round(float(np.mean(xa) - np.mean(xb)), 3), "lo": round(lo, 3),
                          "hi": round(hi, 3), "verdict": v})
            print(f"{question:>24}: {a} - {b}, {key}: {diffs[-1]['difference']:+.3f} [{lo:+.3f}, {hi:+.3f}] "
                  f"({len(xa)} vs {len(xb)} seeds) -> {v}")
    if diffs:
        with (out / "differences.csv").open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(diffs[0]))
            w.writeheader()
            w.writerows(diffs)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(13, 4))
    groups = {name: [out / r["run"] for r in results if r["variant"] == name] for name in chosen}
    plots.learning_curves(groups, "eval_success_rate", ax=axes[0], title=f"{args.env}: greedy success")
    plots.learning_curves(groups, "eval_return", ax=axes[1], title=f"{args.env}: greedy return")
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=110)

    meta = {
        "command": " ".join(shlex.quote(a) for a in ["python", *sys.argv]),
        "commit": train.git_commit(),
        "date": datetime.date.today().isoformat(),
        "env": args.env, "steps": args.steps, "seeds": args.seeds, "variants": chosen, "hidden": args.hidden,
        "eval_every": args.eval_every, "eval_episodes": args.eval_episodes, "threshold": args.threshold,
        "extra_overrides": extra, "smoke": args.smoke,
    }
    (out / "meta.json").write_text(json.dumps(meta, indent=2))
    for row in summary:
        print(row)
    if not all(math.isfinite(r["avg_return"]) for r in results):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
