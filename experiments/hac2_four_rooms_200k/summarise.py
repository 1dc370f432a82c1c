"""Per seed of the 200k-step 2-level HAC sweep on PointFourRooms: first evaluation >= 0.9, last evaluation, wall time.

    python experiments/hac2_four_rooms_200k/summarise.py data/hac2_four_rooms_200k

RUNS_DIR holds the run directories (``default_s<seed>``, as ``hrl-edu sweep`` names them). Copies each run's
metrics.csv and config.json (no checkpoints) to ``--out`` (default: RUNS_DIR) and writes ``summary.json`` there:
a first-passage instrument beside the experiment's protocol, not a verdict (the target (0.9 greedy
success within 200k env steps in at least 4 of 5 seeds), per seed the first env step at >= 0.9, the last
evaluation's step and success, and the command and commit each run recorded).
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
        if (out / d.name).resolve() != d.resolve():  # summarising in place copies nothing
            (out / d.name).mkdir(parents=True, exist_ok=True)
            for name in ("metrics.csv", "config.json"):
                shutil.copy2(d / name, out / d.name / name)
    met = sum(s["first_step_at_0.9"] is not None for s in seeds)
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    # the sweep directory is a scratch place: named by its role, not its path
    return {"command": "python experiments/hac2_four_rooms_200k/summarise.py SWEEP_DIR", "commit": commit, "date": datetime.date.today().isoformat(),
            "target": f"first passage: greedy success >= {THRESHOLD} at some evaluation within {BUDGET} env steps in >= "
                      f"{NEEDED} of 5 seeds (the experiment judges the sustained score instead)",
            "seeds_meeting": met, "n_seeds": len(seeds), "target_met": met >= NEEDED, "runs": seeds}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs_dir", type=Path)
    p.add_argument("--out", type=Path, default=None, help="where summary.json goes (default: RUNS_DIR)")
    a = p.parse_args(argv)
    a.out = a.out or a.runs_dir
    a.out.mkdir(parents=True, exist_ok=True)
    summary = summarise(a.runs_dir, a.out)
    (a.out / "summary.json").write_text(json.dumps(summary, indent=2))
    for s in summary["runs"]:
        print(f"{s['run']}: first >= {THRESHOLD} at {s['first_step_at_0.9']}, last eval {s['last_eval_step']} "
              f"success {s['last_eval_success']:.2f}")
    print(f"{summary['seeds_meeting']} of {summary['n_seeds']} seeds pass {THRESHOLD} at some evaluation (first passage; "
          "the protocol's verdict: hrl-edu report --compare hac2_four_rooms_200k)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
