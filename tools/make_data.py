"""Regenerate the reference runs in data/ from their commands, and write data/manifest.json.

    python tools/make_data.py            # every entry (minutes)
    python tools/make_data.py --only sac-her_PointReach

Each entry is one `hrl-edu train` command per seed. A run directory keeps config.json (which records
the command, the commit and every config field), metrics.csv and checkpoint.pt; resume.pt (the replay
buffer) is dropped to keep data/ small. The manifest line says what ran, with which command and commit,
when, and the final greedy success per seed.
"""

from __future__ import annotations

import argparse
import datetime
import json
import shutil
from pathlib import Path

from hrl_edu import train

DATA = Path(__file__).resolve().parent.parent / "data"
POINT = {"hidden": "64,64", "eval_every": "500", "eval_episodes": "20"}

#: name -> (algo, env, steps, seeds, overrides)
ENTRIES = {
    "sac-her_PointReach": ("sac-her", "PointReach-v0", 6000, (0, 1, 2), POINT),
    "sac_PointReach": ("sac", "PointReach-v0", 6000, (0, 1, 2), POINT),
    "ddpg-her_PointReach": ("ddpg-her", "PointReach-v0", 6000, (0, 1, 2), {**POINT, "hidden": "64,64,64"}),
    "ddpg_PointReach": ("ddpg", "PointReach-v0", 6000, (0, 1, 2), {**POINT, "hidden": "64,64,64"}),
}


def make(name: str) -> dict:
    algo, env, steps, seeds, overrides = ENTRIES[name]
    finals, commands = {}, []
    for seed in seeds:
        out = DATA / "runs" / f"{name}_s{seed}"
        if out.exists():
            shutil.rmtree(out)
        train.train(algo, env, steps=steps, seed=seed, out=out, overrides=dict(overrides), progress=True)
        (out / "resume.pt").unlink()
        cfg = json.loads((out / "config.json").read_text())
        commands.append(cfg["command"] + f" --out data/runs/{out.name}")
        finals[seed] = train.read_metrics(out)[-1]["eval_success_rate"]
    return {
        "name": name,
        "algorithm": algo,
        "env": env,
        "preset": None,
        "seeds": list(seeds),
        "env_steps": steps,
        "final_greedy_success": finals,
        "runs": [f"runs/{name}_s{s}" for s in seeds],
        "commands": commands,
        "commit": cfg["commit"],
        "date": datetime.date.today().isoformat(),
    }


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--only", nargs="*", default=None, help="entry names (default: all)")
    args = p.parse_args()
    path = DATA / "manifest.json"
    manifest = {e["name"]: e for e in json.loads(path.read_text())["entries"]} if path.exists() else {}
    for name in args.only or list(ENTRIES):
        if name not in ENTRIES:
            raise SystemExit(f"unknown entry {name!r}; allowed: {', '.join(ENTRIES)}")
        manifest[name] = make(name)
        path.write_text(json.dumps({"entries": list(manifest.values())}, indent=2) + "\n")
        print("wrote", name, manifest[name]["final_greedy_success"])


if __name__ == "__main__":
    main()
