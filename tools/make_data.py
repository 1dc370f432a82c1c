"""Regenerate the reference runs in data/ from their commands, and write data/manifest.json.

    python tools/make_data.py            # every entry (minutes)
    python tools/make_data.py --only sac-her_PointReach
    python tools/make_data.py --only hac2_FourRooms hac3_FourRooms --jobs 2   # an entry's seeds in 2 processes

Each entry is one `hrl-edu train` command per seed. A run directory keeps config.json (which records
the command, the commit and every config field), metrics.csv and checkpoint.pt; resume.pt (the replay
buffer) is dropped to keep data/ small. The manifest line says what ran, with which command and commit,
when, and the final greedy success per seed.
"""

from __future__ import annotations

import argparse
import datetime
import json
import multiprocessing
import os
import shutil
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from hrl_edu import train

DATA = Path(__file__).resolve().parent.parent / "data"
POINT = {"hidden": "64,64", "eval_every": "500", "eval_episodes": "20"}
#: PointFourRooms: an evaluation every 5k steps so the curves have points (HAC's default is every 10k)
FOURROOMS = {"eval_every": "5000", "eval_episodes": "20"}
#: one env-step budget for every FourRooms entry (HAC vs flat SAC+HER at the same budget); chosen
#: from a measured run so the whole set fits ~30 minutes with --jobs 2 (see benchmarks/README.md)
FOURROOMS_STEPS = 60_000
#: learnability runs on the seed-paper tasks: an evaluation every 10k steps, 20 greedy episodes
LEARN = {"eval_every": "10000", "eval_episodes": "20"}

#: name -> (algo, env, steps, seeds, overrides)
ENTRIES = {
    "sac-her_PointReach": ("sac-her", "PointReach-v0", 6000, (0, 1, 2), POINT),
    "sac_PointReach": ("sac", "PointReach-v0", 6000, (0, 1, 2), POINT),
    "ddpg-her_PointReach": ("ddpg-her", "PointReach-v0", 6000, (0, 1, 2), {**POINT, "hidden": "64,64,64"}),
    "ddpg_PointReach": ("ddpg", "PointReach-v0", 6000, (0, 1, 2), {**POINT, "hidden": "64,64,64"}),
    # hierarchies on PointFourRooms (experiment hac_four_rooms judges these)
    "hac2_FourRooms": ("hac", "PointFourRooms-v0", FOURROOMS_STEPS, (0, 1, 2, 3, 4), {"levels": "2", **FOURROOMS}),
    "hac3_FourRooms": ("hac", "PointFourRooms-v0", FOURROOMS_STEPS, (0, 1, 2, 3, 4), {"levels": "3", **FOURROOMS}),
    "hac2-notest_FourRooms": ("hac", "PointFourRooms-v0", FOURROOMS_STEPS, (0, 1, 2),
                              {"levels": "2", "subgoal_test_prob": "0", **FOURROOMS}),
    # ~4x HAC's time per env step: 2 seeds (not 3) so the set fits its time budget at the same env-step budget
    "sac-her_FourRooms": ("sac-her", "PointFourRooms-v0", FOURROOMS_STEPS, (0, 1), {"hidden": "64,64", **FOURROOMS}),
    # evidence of learnability: 2-level HAC with `--preset tuned` on three seed-paper tasks (tutorial 04).
    # Budgets sized so the four runs fit ~40 minutes one after the other on one core; measured (evaluations
    # included, another training on the second core): UR5 ~185 env steps/s (~540 s a seed), Causal ~210 (474 s),
    # Ant ~270 (666 s).
    "learn_ur5": ("hac", "UR5Reacher-v0", 100_000, (0, 1), LEARN),
    "learn_causal": ("hac", "CausalDependency-v0", 100_000, (0,), LEARN),
    "learn_ant": ("hac", "AntReacher-v0", 180_000, (0,), LEARN),
    # tutorial 10's trained hierarchy on a gymnasium-robotics maze (through the adapter), played on video there
    # (the shipped run was stopped after an evaluation before its last steps: its manifest entry's note says where)
    "maze_hac2": ("hac", "PointMaze_UMaze-v3", 60_000, (0,), {"levels": "2", "eval_every": "5000",
                                                             "eval_episodes": "20"}),
}

#: entries trained with a named preset (`hrl-edu train ... --preset NAME`); the others use none
ENTRY_PRESETS = {"learn_ur5": "tuned", "learn_causal": "tuned", "learn_ant": "tuned"}

MAX_JOBS = 2


def _run_seed(name: str, seed: int, progress: bool = True) -> tuple[str, float, str]:
    """Train one seed of an entry into data/runs/<name>_s<seed>; returns (command, final success, commit)."""
    algo, env, steps, _, overrides = ENTRIES[name]
    out = DATA / "runs" / f"{name}_s{seed}"
    if out.exists():
        shutil.rmtree(out)
    train.train(algo, env, steps=steps, seed=seed, out=out, overrides=dict(overrides), progress=progress,
                preset=ENTRY_PRESETS.get(name))
    (out / "resume.pt").unlink()
    cfg = json.loads((out / "config.json").read_text())
    final = train.read_metrics(out)[-1]["eval_success_rate"]
    if not progress:
        print(f"  {out.name}: final greedy success {final:.2f}", flush=True)
    return cfg["command"] + f" --out data/runs/{out.name}", final, cfg["commit"]


def _entry(name: str, results: list[tuple[str, float, str]]) -> dict:
    algo, env, steps, seeds, _ = ENTRIES[name]
    return {
        "name": name,
        "algorithm": algo,
        "env": env,
        "preset": ENTRY_PRESETS.get(name),
        "seeds": list(seeds),
        "env_steps": steps,
        "final_greedy_success": {seed: r[1] for seed, r in zip(seeds, results, strict=True)},
        "runs": [f"runs/{name}_s{s}" for s in seeds],
        "commands": [r[0] for r in results],
        "commit": results[-1][2],
        "date": datetime.date.today().isoformat(),
    }


def make(name: str) -> dict:
    """Train every seed of an entry, one after the other, in this process."""
    return _entry(name, [_run_seed(name, seed) for seed in ENTRIES[name][3]])


def make_parallel(names: list[str], jobs: int, done) -> None:
    """Train the seeds of all ``names`` in ``jobs`` spawned processes; ``done(name, entry)`` as each entry completes.

    All seeds share one pool (an entry's last seed does not leave a core idle), longest runs first:
    flat learners update every env step and cost several times HAC's per-episode updates.
    """
    tasks = [(name, seed) for name in names for seed in ENTRIES[name][3]]
    tasks.sort(key=lambda t: (ENTRIES[t[0]][0] == "hac", names.index(t[0])))
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {t: pool.submit(_run_seed, t[0], t[1], False) for t in tasks}
        pending = set(names)
        for t in tasks:  # results in submission order; an entry is written once all its seeds are back
            futures[t].result()
            for name in [n for n in pending if all(futures[(n, s)].done() for s in ENTRIES[n][3])]:
                pending.discard(name)
                done(name, _entry(name, [futures[(name, s)].result() for s in ENTRIES[name][3]]))
        for name in sorted(pending, key=names.index):
            done(name, _entry(name, [futures[(name, s)].result() for s in ENTRIES[name][3]]))


def main():
    os.environ.setdefault("HRL_EDU_TENSORBOARD", "0")  # data/ ships metrics.csv, not event files
    p = argparse.ArgumentParser()
    p.add_argument("--only", nargs="*", default=None, help="entry names (default: all)")
    p.add_argument("--jobs", type=int, default=1,
                   help=f"seeds of an entry trained at once, in separate processes (1..{MAX_JOBS})")
    args = p.parse_args()
    if not 1 <= args.jobs <= MAX_JOBS:
        raise SystemExit(f"--jobs must be between 1 and {MAX_JOBS}; got {args.jobs}")
    path = DATA / "manifest.json"
    manifest = {e["name"]: e for e in json.loads(path.read_text())["entries"]} if path.exists() else {}
    names = args.only or list(ENTRIES)
    for name in names:  # check every name before training anything
        if name not in ENTRIES:
            raise SystemExit(f"unknown entry {name!r}; allowed: {', '.join(ENTRIES)}")

    def done(name, entry):
        manifest[name] = entry
        path.write_text(json.dumps({"entries": list(manifest.values())}, indent=2) + "\n")
        print("wrote", name, entry["final_greedy_success"], flush=True)

    if args.jobs > 1:
        make_parallel(names, args.jobs, done)
    else:
        for name in names:
            done(name, make(name))


if __name__ == "__main__":
    main()
