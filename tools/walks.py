"""Where a 2-level HAC sweep's greedy episodes go: each seed's checkpoint traced on the 20 evaluation goals.

    python tools/walks.py ant_four_rooms          # data/seed_tasks/ant_four_rooms_walks.{json,png}

Success alone says that an episode failed, not where. For each run with a checkpoint this plays the evaluation
goals (seeds eval_seed .. eval_seed + 19, the episodes of the run's own evaluation) through
:func:`hrl_edu.trace.greedy_trace` and records, per seed: success, the share of subgoals level 0 reached, how far
level 0 moved per attempt and how far its subgoals were (x, y), how much closer to the goal the ant ended than it
started, the share of episodes that ended in the goal's quadrant (its room, in a four-rooms arena), and the share
of subgoals behind a wall (the straight line from the attempt's start crosses one) with level 0's hit rate on those
and on the clear ones. The figure draws each
episode's path (the ends of its attempts) over the arena, green when it reached the goal.

Reading it: an episode of n attempts of d metres each walks about n * d (the *bound*). A bound below the distance to
the goal says level 0 is too slow for the task's step limit; a bound well above it with little *progress* says the
ant walks but the top level does not steer it (through a doorway, say).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data" / "seed_tasks"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", help="a sweep folder under data/seed_tasks (e.g. ant_four_rooms)")
    ap.add_argument("--episodes", type=int, default=20, help="evaluation goals per seed (default 20)")
    args = ap.parse_args(argv)
    if args.episodes < 1:
        raise SystemExit(f"--episodes must be >= 1, got {args.episodes}")
    sweep = DATA / args.sweep
    if not (sweep / "manifest.json").exists():
        raise SystemExit(f"{sweep} is not a sweep folder (no manifest.json); have: "
                         f"{sorted(p.parent.name for p in DATA.glob('*/manifest.json'))}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import torch

    from hrl_edu import plots, trace, train
    from hrl_edu.train import git_commit

    torch.set_num_threads(1)
    runs = [r for r in json.loads((sweep / "manifest.json").read_text())["runs"] if (sweep / r["name"] / "checkpoint.pt").exists()]
    if not runs:
        raise SystemExit(f"no run of {sweep} has a checkpoint.pt to trace")
    fig, axes = plt.subplots(1, len(runs), figsize=(3.3 * len(runs), 3.5), constrained_layout=True, squeeze=False)
    result = {"command": f"python tools/walks.py {args.sweep}" + (f" --episodes {args.episodes}" if args.episodes != 20 else ""),
              "commit": git_commit(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "runs": {}}
    for ax, r in zip(axes[0], runs, strict=True):
        run = train.load_run(sweep / r["name"])
        levels = getattr(getattr(run.agent, "config", None), "levels", None)
        if levels != 2:
            raise SystemExit(f"{r['name']}: {run.train_cfg.algo} with levels={levels}; the trace reads 2-level HAC runs")
        env = run.make_env()
        seed0 = run.train_cfg.eval_seed
        eps = [trace.greedy_trace(run.agent, env, seed=seed0 + i) for i in range(args.episodes)]
        steps = int(train.read_metrics(sweep / r["name"])[-1]["env_steps"])
        stats = {"env_steps": steps, **trace.walk_summary(eps, walls=plots.wall_boxes(env))}
        result["runs"][r["name"]] = stats
        plots.arena(env, ax)
        for ep in eps:
            pts = np.array([ep["attempts"][0]["start"][:2]] + [a["end"][:2] for a in ep["attempts"]])
            ax.plot(pts[:, 0], pts[:, 1], "-", lw=0.8, color="tab:green" if ep["is_success"] else "tab:red", alpha=0.7)
            ax.plot(*pts[0], "o", ms=2.5, color="k")
            ax.plot(*np.asarray(ep["goal"])[:2], "*", ms=6, color="tab:blue")
        ax.set_title(f"{r['name']} at {steps // 1000}k\nsuccess {stats['success']:.2f}, {stats['moved']:.2f} m/attempt",
                     fontsize=8)
        ax.tick_params(labelsize=7)
        print(f"{r['name']} ({steps} steps): " + ", ".join(f"{k} {v:.2f}" for k, v in stats.items()
                                                          if isinstance(v, float)), flush=True)
    fig.suptitle(f"{args.sweep}: greedy episodes (dot start, star goal; green = reached)", fontsize=9)
    png, js = DATA / f"{args.sweep}_walks.png", DATA / f"{args.sweep}_walks.json"
    fig.savefig(png, dpi=90)
    js.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {png.relative_to(ROOT)} and {js.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
