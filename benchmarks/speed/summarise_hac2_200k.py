"""Per seed of the 200k-step 2-level HAC sweep on PointFourRooms: first evaluation >= 0.9, last evaluation, wall time.

    python benchmarks/speed/summarise_hac2_200k.py RUNS_DIR [--out benchmarks/results/hac2_four_rooms_200k]

RUNS_DIR holds the run directories (``default_s<seed>``, as ``hrl-edu sweep`` names them). Copies each run's
metrics.csv and config.json (no checkpoints) to ``--out`` and writes ``summary.json`` there: the target (0.9 greedy
success within 200k env steps in at least 4 of 5 seeds), per seed the first env step at >= 0.9, the last
evaluation's step and success, and the command and commit each run recorded.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
THRESHOLD, BUDGET, NEEDED = 0.9, 200_000, 4


def summarise(runs_dir: Path, out: Path) -> dict:
    dirs = sorted(d for d in runs_dir.glob("default_s*") if (d / "metrics.csv").exists())
    if not dirs:
        raise SystemExit(f"{runs_dir}: no run directories (default_s<seed>/metrics.csv)")
    seeds = []
    for d in dirs:
        rows = list(csv.DictReader((d / "metrics.csv").open()))
        cfg = json.loads((d / "config.json").read_text())
        succ = [float(r["eval_success_rate"]) for r in rows]
        steps = [int(r["env_steps"]) for r in rows]
        first = next((n for n, s in zip(steps, succ, strict=True) if s >= THRESHOLD and n <= BUDGET), None)
        seeds.append({"run": d.name, "seed": cfg["train"]["seed"], "first_step_at_0.9": first,
                      "last_eval_step": steps[-1], "last_eval_success": succ[-1], "max_success": max(succ),
                      "reached_budget": steps[-1] >= BUDGET, "wall_s_at_last_eval": float(rows[-1]["wall_s"]),
                      "success_per_eval": dict(zip(steps, succ, strict=True)),
                      "command": cfg["command"], "commit": cfg["commit"]})
        (out / d.name).mkdir(parents=True, exist_ok=True)
        for name in ("metrics.csv", "config.json"):
            shutil.copy2(d / name, out / d.name / name)
    met = sum(s["first_step_at_0.9"] is not None for s in seeds)
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    # the sweep directory is a scratch place: named by its role, not its path
    return {"command": "python benchmarks/speed/summarise_hac2_200k.py SWEEP_DIR", "commit": commit, "date": datetime.date.today().isoformat(),
            "target": f"greedy success >= {THRESHOLD} within {BUDGET} env steps in >= {NEEDED} of 5 seeds",
            "seeds_meeting": met, "n_seeds": len(seeds), "target_met": met >= NEEDED, "runs": seeds}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs_dir", type=Path)
    p.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "hac2_four_rooms_200k")
    a = p.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    summary = summarise(a.runs_dir, a.out)
    (a.out / "summary.json").write_text(json.dumps(summary, indent=2))
    for s in summary["runs"]:
        print(f"{s['run']}: first >= {THRESHOLD} at {s['first_step_at_0.9']}, last eval {s['last_eval_step']} "
              f"success {s['last_eval_success']:.2f}")
    print(f"{summary['seeds_meeting']} of {summary['n_seeds']} seeds meet the target")
    return 0


if __name__ == "__main__":
    sys.exit(main())
