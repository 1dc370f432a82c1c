"""Summarise the 5-seed re-runs of tutorials 05 and 07: curiosity vs its constant control, hac-reg vs HAC.

Reads the sweep folders made by

    hrl-edu sweep data/curiosity/spec.yaml --out data/curiosity/runs --workers 1
    hrl-edu sweep data/hess/spec_hac_reg.yaml --out data/hess/hac-reg --workers 1
    hrl-edu sweep data/hess/spec_hac.yaml --out data/hess/hac --workers 1
    hrl-edu sweep data/hess/spec_hac_reg_nostab.yaml --out data/hess/hac-reg-nostab --workers 1

and writes, per folder, ``summary.csv`` (per arm: AUC per seed, mean, std with ddof=1, final success, the
instruments), ``differences.csv`` (Welch's t 95% interval of the difference of mean AUCs and its verdict, which is
"inconclusive" when the interval spans 0 or an arm has fewer than 5 seeds) and ``README.md`` (the commands, the
commits from the sweeps' manifests, the tables). ``--tidy`` first deletes ``resume.pt`` (replay buffers) and keeps
``checkpoint.pt`` for seed 0 only.

    python benchmarks/fidelity_summary.py --tidy
"""

from __future__ import annotations

import argparse
import csv
import json
import shlex
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

#: folder -> (title, {arm: (sweep dir, run-name prefix, spec)}, [(a, b)] differences)
STUDIES = {
    "curiosity": ("Curiosity: CHAC's surprise (window normalisation) against the constant control",
                  {"chac (window)": ("runs", "curiosity.signal=surprise_s", "spec.yaml"),
                   "chac-const": ("runs", "curiosity.signal=constant_s", "spec.yaml")},
                  [("chac (window)", "chac-const")]),
    "hess": ("The learned subgoal space: hac-reg (HESS's representation) against HAC, with and without stability",
             {"hac": ("hac", "default_s", "spec_hac.yaml"), "hac-reg": ("hac-reg", "default_s", "spec_hac_reg.yaml"),
              "hac-reg, stable_coeff=0": ("hac-reg-nostab", "default_s", "spec_hac_reg_nostab.yaml")},
             [("hac-reg", "hac"), ("hac-reg", "hac-reg, stable_coeff=0"), ("hac-reg, stable_coeff=0", "hac")]),
}
#: logged instruments averaged over the last evaluation window, when a run has them
INSTRUMENTS = ("l1_subgoal_success", "phi_drift", "phi_slowness_loss", "l0_curiosity_p10", "l0_curiosity_p90")


def runs_of(study: Path, sub: str, prefix: str) -> list[Path]:
    """The finished run directories of one sweep folder whose name starts with ``prefix``, in seed order."""
    folder = study / sub
    if not (folder / "manifest.json").exists():
        return []
    manifest = json.loads((folder / "manifest.json").read_text())
    return [folder / r["name"] for r in manifest["runs"] if r["status"] == "done" and r["name"].startswith(prefix)]


def read(run: Path) -> list[dict]:
    with (run / "metrics.csv").open() as fh:
        return [{k: float(v) if v not in ("", None) else float("nan") for k, v in r.items()} for r in csv.DictReader(fh)]


def auc(rows: list[dict]) -> float:
    """The mean greedy success over a run's evaluations (as benchmarks/rchac_experiment.py computes it)."""
    return float(np.mean([r["eval_success_rate"] for r in rows]))


def last(rows: list[dict], key: str) -> float:
    vals = [r[key] for r in rows if key in r and np.isfinite(r[key])]
    return float(vals[-1]) if vals else float("nan")


def tidy(run: Path) -> None:
    (run / "resume.pt").unlink(missing_ok=True)
    if not run.name.endswith("_s0") and run.name != "s0":
        (run / "checkpoint.pt").unlink(missing_ok=True)


def summarise(name: str, tidy_runs: bool) -> None:
    from hrl_edu import report

    study = ROOT / "data" / name
    title, arms, pairs = STUDIES[name]
    per_arm, summary, commits, commands = {}, [], {}, []
    for arm, (sub, prefix, spec) in arms.items():
        runs = runs_of(study, sub, prefix)
        if tidy_runs:
            for r in runs:
                tidy(r)
        if (study / sub / "manifest.json").exists():
            commits[sub] = json.loads((study / sub / "manifest.json").read_text())["commit"]
            cmd = f"hrl-edu sweep data/{name}/{spec} --out data/{name}/{sub} --workers 1"
            if cmd not in commands:
                commands.append(cmd)
        rows = {r.name: read(r) for r in runs}
        per_arm[arm] = [auc(v) for v in rows.values()]
        if not rows:
            continue
        x = np.array(per_arm[arm])
        row = {"arm": arm, "n": len(x), "auc_per_seed": " ".join(f"{v:.3f}" for v in x), "auc_mean": float(x.mean()),
               "auc_std": float(x.std(ddof=1)) if len(x) > 1 else float("nan"),
               "final_success_mean": float(np.mean([v[-1]["eval_success_rate"] for v in rows.values()]))}
        for key in INSTRUMENTS:
            vals = [last(v, key) for v in rows.values()]
            if np.isfinite(vals).any():
                row[f"{key}_last_mean"] = float(np.nanmean(vals))
        summary.append(row)
    diffs = []
    for a, b in pairs:
        xa, xb = per_arm.get(a, []), per_arm.get(b, [])
        if len(xa) < 2 or len(xb) < 2:
            continue
        lo, hi = report.welch_diff_ci(xa, xb)
        n = min(len(xa), len(xb))
        diffs.append({"a": a, "b": b, "n_a": len(xa), "n_b": len(xb), "auc_diff": float(np.mean(xa) - np.mean(xb)),
                      "ci_low": lo, "ci_high": hi,
                      "verdict": report.verdict((lo, hi), n=n)})
    for fname, rows_ in (("summary.csv", summary), ("differences.csv", diffs)):
        cols: list[str] = []
        for r in rows_:
            cols += [k for k in r if k not in cols]
        with (study / fname).open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows_)
    me = " ".join(shlex.quote(a) for a in ["python", "benchmarks/fidelity_summary.py", *sys.argv[1:]])
    lines = [f"# {title}", "", "Made by these commands (run one at a time on 2 cores), then summarised by "
             f"`{me}`:", ""] + [f"    {c}" for c in commands] + [
        "", "Commits the sweeps ran at (each run's own config.json records its command and commit): "
        + ", ".join(f"`{k}`: `{v}`" for k, v in commits.items()) + ".", "",
        "AUC = mean greedy success over a run's evaluations (20 fixed goals every 2500 env steps); std with ddof=1. "
        "The instruments are the last logged value, averaged over seeds: `l1_subgoal_success` = share of the top "
        "level's subgoals level 0 reached, `phi_drift` = mean distance phi moved in its last update round (raw latent "
        "units), `l0_curiosity_p10/p90` = quantiles of level 0's curiosity reward.", "",
        "| arm | n | AUC per seed | AUC mean ± std | final success (mean) |", "|---|---|---|---|---|"]
    lines += [f"| {r['arm']} | {r['n']} | {r['auc_per_seed']} | {r['auc_mean']:.3f} ± {r['auc_std']:.3f} | "
              f"{r['final_success_mean']:.2f} |" for r in summary]
    inst = [k for k in INSTRUMENTS if any(f"{k}_last_mean" in r for r in summary)]
    if inst:
        lines += ["", "| arm | " + " | ".join(inst) + " |", "|---|" + "---|" * len(inst)]
        lines += [f"| {r['arm']} | " + " | ".join(f"{r.get(f'{k}_last_mean', float('nan')):.3f}" for k in inst) + " |"
                  for r in summary]
    lines += ["", f"Differences of mean AUC, Welch's t 95% interval (`hrl_edu.report.welch_diff_ci`); the verdict is "
              f"`inconclusive` when the interval spans 0 or an arm has fewer than {report.MIN_SEEDS} seeds.", "",
              "| a - b | n | difference | interval | verdict |", "|---|---|---|---|---|"]
    lines += [f"| {d['a']} - {d['b']} | {d['n_a']} vs {d['n_b']} | {d['auc_diff']:+.3f} | "
              f"[{d['ci_low']:+.3f}, {d['ci_high']:+.3f}] | {d['verdict']} |" for d in diffs]
    lines += ["", "Run directories keep config.json and metrics.csv, and checkpoint.pt for seed 0 only.", ""]
    (study / "README.md").write_text("\n".join(lines))
    print("\n".join(lines))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--only", nargs="+", choices=list(STUDIES), default=list(STUDIES))
    p.add_argument("--tidy", action="store_true", help="delete resume.pt and the checkpoints of seeds other than 0")
    args = p.parse_args(argv)
    for name in args.only:
        summarise(name, args.tidy)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
