"""Ship the seed-task runs: prune finished runs' checkpoints to the shipped ones and write their data/manifest.json entries.

    python tools/ship_runs.py          # after the sweeps of experiments/seed_tasks/*.yaml into data/seed_tasks

data/ stays small: of the finished runs in data/seed_tasks only SHIP's keep a checkpoint, made evaluation-only
(`hrl-edu slim`); every entry of SHIP gets a data/manifest.json entry (tests/test_data.py re-evaluates each one).
Unfinished runs keep their checkpoints, so that `hrl-edu sweep` can continue them in a clone.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data" / "seed_tasks"


#: runs whose checkpoint ships (data/manifest.json entry name -> sweep, config filter, seeds or None for all). Finished runs of other
#: configs keep only config.json and metrics.csv (data/ stays small); unfinished runs keep their checkpoint, so
#: that `hrl-edu sweep` can continue them in a clone (a warm restart: replay buffers are never shipped).
SHIP = {
    "learn_causal": ("causal", {"ddpg.normalise_inputs": "true"}, None),
    "seed_ant_reacher": ("ant_reacher", {}, None),
    # one seed only (seed 1, the first by number that met the target): the others' checkpoints were pruned when a
    # push checkpoint with Adam's moments and target networks was 4.5 MB; evaluation-only it is 1.1 MB
    "seed_push": ("push", {}, [1]),
}


def ship() -> None:
    """Prune finished runs' checkpoints to SHIP's, make the finished ones evaluation-only (`hrl-edu slim`: no
    optimisers or target networks, a quarter of the size; unfinished runs keep theirs, to continue), and write SHIP's
    data/manifest.json entries.

    Replay buffers (resume.pt) and TensorBoard files are left alone: .gitignore keeps them out of git."""
    from hrl_edu.train import read_metrics, slim_checkpoint

    keep, kept_dirs = {}, set()
    for name, (sweep, config, seeds) in SHIP.items():
        path = DATA / sweep / "manifest.json"
        if not path.exists():
            continue
        runs = [r for r in json.loads(path.read_text())["runs"]
                if all(str(r["config"].get(k, "")).lower() == v for k, v in config.items())
                and (seeds is None or r["seed"] in seeds)
                and (DATA / sweep / r["name"] / "checkpoint.pt").exists() and (DATA / sweep / r["name"] / "metrics.csv").exists()]
        if runs:
            keep[name] = (sweep, runs)
            kept_dirs |= {DATA / sweep / r["name"] for r in runs}
    for mpath in DATA.glob("*/manifest.json"):
        for r in json.loads(mpath.read_text())["runs"]:
            d = mpath.parent / r["name"]
            if r["status"] == "done" and d not in kept_dirs and (d / "checkpoint.pt").exists():
                (d / "checkpoint.pt").unlink()
    for sweep, runs in keep.values():
        for r in runs:
            if r["status"] == "done":
                slim_checkpoint(DATA / sweep / r["name"])
    manifest_path = ROOT / "data" / "manifest.json"
    manifest = json.loads(manifest_path.read_text())
    entries = [e for e in manifest["entries"] if e["name"] not in keep]
    # what a person wrote about an entry (why it is superseded, how it was made) survives its rewrite
    notes = {e["name"]: {k: e[k] for k in ("superseded", "note") if k in e} for e in manifest["entries"]}
    for name, (sweep, runs) in keep.items():
        cfgs = [json.loads((DATA / sweep / r["name"] / "config.json").read_text()) for r in runs]
        last = [read_metrics(DATA / sweep / r["name"])[-1] for r in runs]
        steps = {int(x["env_steps"]) for x in last}
        total = cfgs[0]["train"]["total_steps"]
        entries.append({
            "name": name,
            "algorithm": cfgs[0]["train"]["algo"],
            "env": cfgs[0]["train"]["env_id"].split("/")[-1],
            "preset": cfgs[0].get("preset"),
            "seeds": [r["seed"] for r in runs],
            "env_steps": total if all(r["status"] == "done" for r in runs) else min(steps),
            "complete": all(r["status"] == "done" for r in runs),
            "final_greedy_success": {str(r["seed"]): x["eval_success_rate"] for r, x in zip(runs, last, strict=True)},
            "runs": [f"seed_tasks/{sweep}/{r['name']}" for r in runs],
            "commands": [c["command"] + f" --out data/seed_tasks/{sweep}/{r['name']}" for c, r in zip(cfgs, runs, strict=True)],
            "commit": cfgs[0]["commit"],
            "date": time.strftime("%Y-%m-%d", time.gmtime()),
            **notes.get(name, {}),
        })
    manifest["entries"] = entries
    manifest_path.write_text(json.dumps(manifest, indent=2) + "\n")
    print(f"shipped checkpoints of {sorted(keep)}; data/manifest.json has {len(entries)} entries")


def main() -> int:
    ship()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
