"""The RCHAC report's research question, measured: does HESS's regularised subgoal representation improve Curious HAC?

Four variants on the same tasks, budgets and seeds, plus a control and the report's ablations:

===============  =====================================================================================
``hac``          HAC, the env's hand-designed subgoal space
``chac``         HAC + CHAC's per-level curiosity (eta = 0.5)
``hac-reg``      HAC in HESS's learned subgoal space phi (no project_to_subgoal)
``rchac``        hac-reg + curiosity, anchored states ranked by the critic (the report's RCHAC)
``chac-const``   control: CHAC with r_c = -1 always (``curiosity.signal=constant``): the rescaling
                 eta r_e - (1 - eta) without any surprise (PointFourRooms only)
``rchac-eta*``   ablation: RCHAC with eta 0.25 / 0.75 (the main runs give 0.5), PointFourRooms
``rchac-H*``     ablation: RCHAC with time scales 10 / 50 at both levels, CausalDependency
===============  =====================================================================================

Per run: greedy success of ``eval_episodes`` fixed goals every ``eval_every`` env steps; the area under that
curve (``auc``, the mean over the evaluations) and the final success. Per (task, variant): mean, std over
seeds; the differences RCHAC - CHAC and HAC+reg - HAC with Welch's t interval and its verdict
(:func:`hrl_edu.report.welch_diff_ci`, :func:`hrl_edu.report.verdict`: "inconclusive" when it spans 0).

Writes into ``--out`` (default ``data/rchac``): ``runs/<task>_<variant>_s<seed>/`` (config.json with command and
commit, metrics.csv; checkpoint.pt only for seed 0 of the Point main variants; never resume.pt),
``results.csv``, ``summary.csv``, ``differences.csv``, ``curves_main.png``, ``curves_ablation.png``, ``meta.json``.
Finished runs are reused, so an interrupted experiment continues where it stopped (unfinished runs resume from
their resume.pt).

    python benchmarks/rchac_experiment.py                        # everything (about an hour on 2 cores)
    python benchmarks/rchac_experiment.py --only main            # the 4 variants x 3 tasks x 3 seeds
    python benchmarks/rchac_experiment.py --smoke --out /tmp/r   # seconds: checks the script only
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import shlex
import shutil
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

def tuned(task: str) -> dict[str, str]:
    """HAC's ``--preset tuned`` values for ``task`` (hrl_edu.hac), as the ``--set`` pairs every variant shares."""
    from hrl_edu import hac

    values = {**hac.PRESETS["tuned"]["hac"], **hac.task_preset(task, "tuned")}
    values.pop("levels")  # 2, HAC's default
    fmt = {"time_scales": lambda v: ",".join(map(str, v))}
    return {("hac.batch_size" if k == "batch_size" else k): fmt.get(k, str)(v) for k, v in values.items()}


#: task -> (env id, env steps, eval_every, overrides shared by every variant on it)
TASKS = {
    # HAC's point-mass defaults (hrl_edu.hac); I = 20 episodes so phi is learned 4 times in 80 episodes
    "Point": ("PointFourRooms-v0", 40_000, 5_000, {"regularisation.interval": "20"}),
    # the learnability setting of UR5 (tutorial 04): time scales 25,25, noise 0.1, 300 updates of 256
    "UR5": ("UR5Reacher-v0", 50_000, 5_000, {**tuned("UR5Reacher-v0"), "regularisation.interval": "20"}),
    # 50-step episodes: I = 100 (the report's default) gives 6 updates of phi in 600 episodes; H 10,5, 20 updates of 256
    "Causal": ("CausalDependency-v0", 30_000, 2_500, tuned("CausalDependency-v0")),
}
#: variant -> (algorithm, overrides)
VARIANTS = {"hac": ("hac", {}), "chac": ("chac", {}), "hac-reg": ("hac-reg", {}), "rchac": ("rchac", {})}
CONTROL = {"chac-const": ("chac", {"curiosity.signal": "constant"})}
ABLATIONS = {
    "Point": {f"rchac-eta{e}": ("rchac", {"eta": e}) for e in ("0.25", "0.75")},
    # the report's 10 vs 50 (its claim: 50 better); 27 left out to fit one session on 2 cores
    "Causal": {f"rchac-H{h}": ("rchac", {"time_scales": f"{h},{h}"}) for h in (10, 50)},
}
#: config sections beyond HAC's, per algorithm (a shared override for another section is dropped)
SECTIONS = {"chac": ("curiosity",), "hac-reg": ("regularisation", "hac_reg"),
            "rchac": ("regularisation", "hac_reg", "curiosity")}
KEEP_CHECKPOINTS = {("Point", v) for v in ("hac", "hac-reg", "rchac")}  # seed 0 only: tutorial 07 re-evaluates them
PARTS = ("main", "control", "ablation")


def jobs(parts, seeds, ablation_seeds, smoke: bool) -> list[dict]:
    """Every run of the chosen parts, main runs first (the most informative finish first)."""
    out = []

    def add(part, task, variant, algo, extra, seed_list):
        env, steps, every, shared = TASKS[task]
        overrides = {**shared, **extra, "eval_every": str(every), "eval_episodes": "20"}
        if smoke:
            steps, overrides["eval_every"], overrides["eval_episodes"] = 1_200, "600", "2"
            overrides["learning_starts_episodes"] = "1"
            overrides["regularisation.first_update"] = "1"
            overrides["regularisation.interval"] = "1"
            overrides["regularisation.steps_per_update"] = "5"
            overrides["updates_per_episode"] = "2"
        sections = SECTIONS.get(algo, ())
        overrides = {k: v for k, v in overrides.items() if "." not in k or k.split(".")[0] in ("hac", *sections)}
        out.extend({"part": part, "task": task, "variant": variant, "algo": algo, "env": env, "steps": steps,
                    "seed": seed, "overrides": dict(overrides)} for seed in seed_list)

    groups = []
    if "main" in parts:
        for task in TASKS:
            for v, (algo, extra) in VARIANTS.items():
                groups.append(("main", task, v, algo, extra, seeds))
    if "control" in parts:
        for v, (algo, extra) in CONTROL.items():
            groups.append(("control", "Point", v, algo, extra, seeds))
    if "ablation" in parts:
        for task, table in ABLATIONS.items():
            for v, (algo, extra) in table.items():
                groups.append(("ablation", task, v, algo, extra, ablation_seeds))
    for g in groups:
        add(*g)
    # seed-major order: every variant's seed 0 before any seed 1, so a partial run still compares variants
    out.sort(key=lambda j: (PARTS.index(j["part"]), j["seed"]))
    return out


def run_dir(root: Path, job: dict) -> Path:
    return root / "runs" / f"{job['task']}_{job['variant']}_s{job['seed']}"


def finished(d: Path, steps: int) -> bool:
    from hrl_edu import train

    try:
        rows = train.read_metrics(d)
    except (FileNotFoundError, ValueError):
        return False
    return bool(rows) and int(rows[-1]["env_steps"]) >= steps


def _run(job: dict) -> dict:
    """One run in a worker: fresh, or resumed from its resume.pt (via the sweep's job runner)."""
    from hrl_edu import sweep

    d = Path(job["out"])
    mode = "resume" if (d / "resume.pt").exists() and (d / "config.json").exists() else (
        "restart" if d.exists() else "fresh")
    return sweep.run_job({"out": str(d), "algo": job["algo"], "env": job["env"], "steps": job["steps"],
                          "seed": job["seed"], "overrides": job["overrides"], "preset": None, "env_kwargs": {},
                          "mode": mode})


def tidy(d: Path, keep_checkpoint: bool) -> None:
    """Keep data/ small: no replay buffers, no TensorBoard files, checkpoints only where asked."""
    (d / "resume.pt").unlink(missing_ok=True)
    shutil.rmtree(d / "tb", ignore_errors=True)
    if not keep_checkpoint:
        (d / "checkpoint.pt").unlink(missing_ok=True)


def run_metrics(d: Path) -> dict:
    from hrl_edu import train

    rows = train.read_metrics(d)
    succ = np.array([r["eval_success_rate"] for r in rows], dtype=float)
    return {"auc": float(succ.mean()), "final_success": float(succ[-1]), "max_success": float(succ.max()),
            "env_steps": int(rows[-1]["env_steps"]), "wall_s": float(rows[-1]["wall_s"])}


def summarise(root: Path, all_jobs: list[dict]) -> tuple[list[dict], list[dict], list[dict]]:
    """results (one row per finished run), summary (per task x variant) and the differences of interest."""
    from hrl_edu import report

    results = []
    for j in all_jobs:
        d = run_dir(root, j)
        if finished(d, j["steps"]):
            results.append({"part": j["part"], "task": j["task"], "variant": j["variant"], "seed": j["seed"],
                            **run_metrics(d), "run": str(d.relative_to(root))})
    summary = []
    keys = sorted({(r["part"], r["task"], r["variant"]) for r in results},
                  key=lambda k: (PARTS.index(k[0]), list(TASKS).index(k[1]), k[2]))
    for part, task, variant in keys:
        rows = [r for r in results if (r["task"], r["variant"]) == (task, variant)]
        row = {"part": part, "task": task, "variant": variant, "n": len(rows)}
        for m in ("auc", "final_success", "wall_s"):
            x = np.array([r[m] for r in rows])
            row[f"{m}_mean"], row[f"{m}_std"] = float(x.mean()), float(x.std(ddof=1)) if len(x) > 1 else float("nan")
        row["auc_per_seed"] = " ".join(f"{r['auc']:.2f}" for r in sorted(rows, key=lambda r: r["seed"]))
        summary.append(row)
    diffs = []
    pairs = [("rchac", "chac"), ("hac-reg", "hac"), ("chac", "hac"), ("rchac", "hac"), ("chac", "chac-const"),
             ("chac-const", "hac")]
    for task in TASKS:
        for a, b in pairs:
            xa = [r["auc"] for r in results if (r["task"], r["variant"]) == (task, a)]
            xb = [r["auc"] for r in results if (r["task"], r["variant"]) == (task, b)]
            if len(xa) >= 2 and len(xb) >= 2:
                lo, hi = report.welch_diff_ci(xa, xb)
                diffs.append({"task": task, "a": a, "b": b, "auc_diff": float(np.mean(xa) - np.mean(xb)),
                              "ci_low": lo, "ci_high": hi, "n_a": len(xa), "n_b": len(xb),
                              "verdict": report.verdict((lo, hi), n=min(len(xa), len(xb)))})
    return results, summary, diffs


def write_csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        return
    cols = list(rows[0])
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)


def plot(root: Path, results: list[dict]) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hrl_edu import plots

    made = []
    for part, name in (("main", "curves_main.png"), ("ablation", "curves_ablation.png")):
        shown = (part, "control") if part == "main" else (part,)
        tasks = [t for t in TASKS if any(r["task"] == t and r["part"] in shown for r in results)]
        if not tasks:
            continue
        fig, axes = plt.subplots(1, len(tasks), figsize=(5 * len(tasks), 3.6), squeeze=False)
        for ax, task in zip(axes[0], tasks, strict=True):
            groups: dict[str, list[Path]] = {}
            for r in results:
                if r["task"] == task and r["part"] in shown:
                    groups.setdefault(r["variant"], []).append(root / r["run"])
            if part == "ablation" and task == "Point":  # eta = 0.5 is the main rchac run
                groups = {"rchac-eta0.5": [root / r["run"] for r in results
                                           if r["task"] == task and r["variant"] == "rchac"], **groups}
            plots.learning_curves(groups, ax=ax, title=f"{task} ({TASKS[task][0]})")
        fig.tight_layout()
        fig.savefig(root / name, dpi=110)
        plt.close(fig)
        made.append(root / name)
    return made


def write_readme(root: Path, summary: list[dict], diffs: list[dict], meta: dict) -> None:
    """data/rchac/README.md: what ran and the tables, generated from the results (no number typed by hand)."""
    lines = ["# RCHAC experiment: results", "",
             f"Trained by `{meta['command']}` at commit `{meta['commit']}` on {meta['date']}; "
             f"these tables made by `{meta['report_command']}` at commit `{meta['report_commit']}` on "
             f"{meta['report_date']} ({meta['runs_finished']} of {meta['runs_planned']} planned runs finished). "
             "Regenerate with `python benchmarks/rchac_experiment.py`; read it in `tutorials/07_rchac_research_question.ipynb`.",
             "", "Tasks (env, env steps, eval every, shared overrides):", ""]
    lines += [f"- {k}: `{v[0]}`, {v[1]} steps, eval every {v[2]}, `{v[3]}`" for k, v in meta["tasks"].items()]
    lines += ["", "AUC = mean greedy success over the evaluations (20 fixed goals each); final = the last evaluation.", "",
              "| part | task | variant | n | AUC per seed | AUC mean ± std | final mean ± std | wall s (mean) |",
              "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['part']} | {r['task']} | {r['variant']} | {r['n']} | {r['auc_per_seed']} | "
              f"{r['auc_mean']:.2f} ± {r['auc_std']:.2f} | {r['final_success_mean']:.2f} ± {r['final_success_std']:.2f} | "
              f"{r['wall_s_mean']:.0f} |" for r in summary]
    lines += ["", "Differences of mean AUC with Welch's t 95% interval (`hrl_edu.report.welch_diff_ci`; its coverage "
              "is tested in `tests/test_stats_coverage.py`). A verdict needs the interval to exclude 0 *and* at least 5 "
              "seeds per group; with fewer the row reads `inconclusive (n < 5)` whatever the interval.", "",
              "| task | a - b | n | difference | interval | verdict |", "|---|---|---|---|---|---|"]
    lines += [f"| {d['task']} | {d['a']} - {d['b']} | {d['n_a']} vs {d['n_b']} | {d['auc_diff']:+.2f} | "
              f"[{d['ci_low']:+.2f}, {d['ci_high']:+.2f}] | "
              f"{d['verdict']}{' (n < 5)' if min(d['n_a'], d['n_b']) < 5 else ''} |" for d in diffs]
    lines += ["", "Run directories in `runs/` keep config.json (every config field, the command, the commit) and "
              "metrics.csv; checkpoint.pt only for seed 0 of the Point variants that tutorial 07 re-evaluates.", ""]
    (root / "README.md").write_text("\n".join(lines))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", default=str(ROOT / "data" / "rchac"))
    p.add_argument("--only", nargs="+", choices=PARTS, default=list(PARTS))
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--ablation-seeds", type=int, nargs="+", default=[0, 1])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--smoke", action="store_true", help="tiny runs: checks the script, measures nothing")
    p.add_argument("--report-only", action="store_true", help="summarise what is there, train nothing")
    args = p.parse_args(argv)

    import concurrent.futures as cf
    import multiprocessing

    from hrl_edu import sweep, train

    root = Path(args.out)
    (root / "runs").mkdir(parents=True, exist_ok=True)
    all_jobs = jobs(args.only, args.seeds, args.ablation_seeds, args.smoke)
    for j in all_jobs:
        j["out"] = str(run_dir(root, j))
    todo = [j for j in all_jobs if not finished(Path(j["out"]), j["steps"])]
    print(f"{len(all_jobs)} runs, {len(todo)} to train, {args.workers} workers", flush=True)
    start = time.perf_counter()
    if todo and not args.report_only:
        from tqdm.auto import tqdm

        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(args.workers, mp_context=ctx, initializer=sweep._worker_init) as pool:
            futs = {pool.submit(_run, j): j for j in todo}
            with tqdm(total=len(futs), desc="rchac experiment", unit="run") as bar:
                for fut in cf.as_completed(futs):
                    j, res = futs[fut], fut.result()
                    d = Path(j["out"])
                    if res["status"] != "done":
                        bar.write(f"FAILED {d.name}:\n{res['error']}")
                    else:
                        keep = (j["task"], j["variant"]) in KEEP_CHECKPOINTS and j["seed"] == 0 and j["part"] == "main"
                        tidy(d, keep)
                        bar.write(f"{d.name}: auc {run_metrics(d)['auc']:.2f}, {res['wall_s']:.0f} s")
                    bar.update()
    results, summary, diffs = summarise(root, all_jobs)
    write_csv(root / "results.csv", results)
    write_csv(root / "summary.csv", summary)
    write_csv(root / "differences.csv", diffs)
    plot(root, results)
    given = sys.argv[1:] if argv is None else list(argv)
    command = " ".join(shlex.quote(a) for a in ["python", "benchmarks/rchac_experiment.py", *given])
    now = {"commit": train.git_commit(), "date": datetime.date.today().isoformat()}
    meta = {"command": command, **now, "seeds": args.seeds, "ablation_seeds": args.ablation_seeds,
            "parts": args.only, "smoke": args.smoke, "tasks": {k: list(v) for k, v in TASKS.items()},
            "wall_s_this_call": round(time.perf_counter() - start, 1), "runs_finished": len(results),
            "runs_planned": len(all_jobs)}
    old_meta = root / "meta.json"
    if args.report_only and old_meta.exists():  # nothing trained now: the training's command and commit stay
        prev = json.loads(old_meta.read_text())
        meta.update({k: prev[k] for k in ("command", "commit", "date", "seeds", "ablation_seeds", "parts") if k in prev})
    meta.update({"report_command": command, "report_commit": now["commit"], "report_date": now["date"]})
    (root / "meta.json").write_text(json.dumps(meta, indent=2))
    write_readme(root, summary, diffs, meta)
    for row in diffs:
        print(f"{row['task']:7s} {row['a']:>10s} - {row['b']:<10s} AUC {row['auc_diff']:+.2f} "
              f"[{row['ci_low']:+.2f}, {row['ci_high']:+.2f}]")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
