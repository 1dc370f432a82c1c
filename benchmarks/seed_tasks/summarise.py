"""Summarise the seed-task sweeps in data/seed_tasks into data/seed_tasks/README.md and one plot per sweep.

    python benchmarks/seed_tasks/summarise.py            # after the sweeps of benchmarks/seed_tasks/*.yaml
    python benchmarks/seed_tasks/summarise.py --ship     # also: prune finished runs' checkpoints to the shipped
                                                         # ones (SHIP) and write their data/manifest.json entries

For every sweep directory (one with a manifest.json): per config, the greedy success of each seed at its last
evaluation, the best evaluation, the first env steps at which the task's target was met, and the reading of
the instruments (hrl_edu.diagnostics) at the last evaluation of the first seed. Curves: greedy success per
seed, one colour per config (data/seed_tasks/<sweep>.png). The README records the commands and the commits.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data" / "seed_tasks"
SPECS = ROOT / "benchmarks" / "seed_tasks"
#: task -> (success target, seeds that must meet it) from the targets in the README
TARGETS = {"ant_level0": (0.5, 2), "ant_reacher": (0.8, 2), "ant_reacher_ablation": (0.8, 2), "ant_four_rooms": (0.5, 2),
           "causal": (0.5, 2), "push": (0.5, 2)}


def _label(config: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in config.items()) or "(the spec's shared settings)"


def summarise_sweep(sweep: Path) -> tuple[list[str], Path | None]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hrl_edu import diagnostics
    from hrl_edu.train import read_metrics

    manifest = json.loads((sweep / "manifest.json").read_text())
    target, need = TARGETS.get(sweep.name, (0.5, 2))
    groups: dict[str, list[dict]] = {}
    for run in manifest["runs"]:
        groups.setdefault(_label(run["config"]), []).append(run)
    spec = manifest["spec"]
    lines = [f"### `{sweep.name}`: {spec['algo']} on {spec['env']}, {spec['steps']:,} env steps per run", ""]
    spec_file = SPECS / f"{sweep.name}.yaml"
    if spec_file.exists():
        lines.append(f"`hrl-edu sweep benchmarks/seed_tasks/{sweep.name}.yaml --out data/seed_tasks/{sweep.name}` "
                     f"(sweep commit `{manifest.get('commit', '?')}`; each run's config.json has its own command "
                     "and commit).")
        lines.append("")
    lines += [f"Target: greedy success >= {target} on the 20 evaluation goals in >= {need} seeds.", "",
              "| config | seeds done | last evaluation per seed | best per seed | steps to target per seed | met | instruments at the end (first seed) |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    fig, ax = plt.subplots(figsize=(6.5, 3.4), constrained_layout=True)
    for colour, (label, runs) in zip(plt.cm.tab10.colors, groups.items(), strict=False):
        last, best, reach, reading = [], [], [], ""
        done = 0
        for run in runs:
            d = sweep / run["name"]
            if not (d / "metrics.csv").exists():
                continue
            rows = read_metrics(d)
            if not rows:
                continue
            done += run["status"] == "done"
            s = np.array([r["eval_success_rate"] for r in rows])
            x = np.array([r["env_steps"] for r in rows])
            # an unfinished run says where it stopped
            last.append(f"{s[-1]:.2f}" if run["status"] == "done" else f"{s[-1]:.2f} (at {x[-1] / 1000:.0f}k)")
            best.append(f"{s.max():.2f}")
            hit = np.flatnonzero(s >= target)
            reach.append(f"{x[hit[0]] / 1000:.0f}k" if hit.size else "-")
            ax.plot(x / 1000, s, color=colour, alpha=0.8, label=label if len(last) == 1 else None)
            if not reading:
                reading = " / ".join(diagnostics.readings(rows[-1]))
        met = sum(r != "-" for r in reach)
        lines.append(f"| {label} | {done}/{len(runs)} | {' '.join(last)} | {' '.join(best)} | {' '.join(reach)} | "
                     f"{met}/{len(runs)} | {reading} |")
    ax.axhline(target, color="grey", ls=":", lw=1)
    ax.set(xlabel="env steps (k)", ylabel="greedy success", ylim=(-0.03, 1.03), title=sweep.name)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper left")
    png = DATA / f"{sweep.name}.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    lines += comparisons(sweep, manifest)
    lines += ["", f"![{sweep.name}]({png.name})", ""]
    lines += walks(sweep)
    return lines, png


def walks(sweep: Path) -> list[str]:
    """The table and figure of benchmarks/seed_tasks/walks.py for this sweep, when it has been run."""
    path = DATA / f"{sweep.name}_walks.json"
    if not path.exists():
        return []
    w = json.loads(path.read_text())
    lines = [f"Where the greedy episodes go: `{w['command']}` (commit `{w['commit']}`, {w['date']}), each seed's "
             "checkpoint on the 20 evaluation goals. *m/attempt*: how far level 0 moved per subgoal (x, y); "
             "*bound*: attempts x m/attempt, how far an episode walks at that pace; *cos*: whether level 1's subgoals "
             "point at the goal; *progress*: how much closer to the goal the ant ended than it started; *adjacent*, "
             "*diagonal*: goals one and two doorways away; *behind a wall*: subgoals whose straight line from the "
             "attempt's start crosses a wall, and level 0's hit rate on those and on the clear ones.", "",
             "| run | env steps | success | subgoals reached | subgoal distance (m) | m/attempt | bound (m) | "
             "cos(subgoal, goal) | start to goal (m) | progress (m) | ends in the goal's room: all / adjacent / diagonal | "
             "behind a wall | reached: behind / clear |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]

    def pct(x):
        return "-" if x is None else f"{x:.2f}"

    for name, r in w["runs"].items():
        lines.append(f"| {name} | {r['env_steps'] / 1000:.0f}k | {r['success']:.2f} | {r['hit_rate']:.2f} | "
                     f"{r['subgoal_distance']:.2f} | {r['moved']:.2f} | {r['bound']:.1f} | {r['cos_to_goal']:+.2f} | "
                     f"{r['start_to_goal']:.1f} | {r['progress']:.1f} | {pct(r['ends_in_goal_quadrant'])} / "
                     f"{pct(r['ends_in_goal_quadrant_adjacent'])} / {pct(r['ends_in_goal_quadrant_diagonal'])} | "
                     f"{pct(r.get('blocked'))} | {pct(r.get('hit_rate_blocked'))} / {pct(r.get('hit_rate_clear'))} |")
    return lines + ["", f"![{sweep.name} walks]({sweep.name}_walks.png)", ""]


def _base(config: dict, configs: list[dict]) -> dict | None:
    """The config this one adds settings to: the largest other config whose settings it contains (else the
    sweep's first config), so that each difference is one fix measured against what it was added to."""
    items = set(config.items())
    subsets = [c for c in configs if c != config and set(c.items()) < items]
    if subsets:
        return max(subsets, key=len)
    return configs[0] if configs and configs[0] != config else None


def _finals(sweep: Path, manifest: dict) -> tuple[dict[tuple, list[tuple[float, float]]], dict[tuple, dict]]:
    """Finished runs per config: (final greedy success, mean over the evaluations) per seed."""
    from hrl_edu.train import read_metrics

    finals: dict[tuple, list[tuple[float, float]]] = {}
    as_given: dict[tuple, dict] = {}  # the config in the spec's order, for its label
    for run in manifest["runs"]:
        d = sweep / run["name"]
        if run["status"] == "done" and (d / "metrics.csv").exists():
            s = [float(r["eval_success_rate"]) for r in read_metrics(d)]
            key = tuple(sorted(run["config"].items()))
            finals.setdefault(key, []).append((s[-1], float(np.mean(s))))
            as_given[key] = run["config"]
    return finals, as_given


def comparisons(sweep: Path, manifest: dict) -> list[str]:
    """Per config against its base config: final greedy success and its mean over the evaluations (the area under
    the curve, which also credits learning sooner), difference of means with Welch's 95% interval over the finished
    seeds."""
    from hrl_edu.report import verdict, welch_diff_ci

    finals, as_given = _finals(sweep, manifest)
    pairs = []  # (label, base label, values, base values)
    configs = [as_given[k] for k in finals]
    for config in configs:
        base = _base(config, configs)
        if base is not None:
            pairs.append((_label(config), _label(base), finals[tuple(sorted(config.items()))],
                          finals[tuple(sorted(base.items()))]))
    if not pairs:
        return []
    lines = ["", "Each config against the one it adds settings to: final greedy success and its mean over the "
             "evaluations (which also credits learning sooner), difference of means with Welch's 95% interval over "
             "the finished seeds (`hrl_edu.report.welch_diff_ci`); `inconclusive` when it spans 0 or either config "
             "has fewer than 5 seeds.", "",
             "| config | against | n | base n | final: mean ± sd | base | difference [95% interval] | verdict | "
             "mean over evaluations: difference [95% interval] | verdict |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    sd = lambda v: float(np.std(v, ddof=1)) if len(v) > 1 else float("nan")  # noqa: E731
    for label, base_label, a, b in pairs:
        row = [label, base_label, str(len(a)), str(len(b))]
        for i in (0, 1):
            x, y = [v[i] for v in a], [v[i] for v in b]
            lo, hi = welch_diff_ci(x, y)
            if i == 0:
                row += [f"{np.mean(x):.2f} ± {sd(x):.2f}", f"{np.mean(y):.2f} ± {sd(y):.2f}"]
            row.append(f"{np.mean(x) - np.mean(y):+.2f} [{lo:+.2f}, {hi:+.2f}]" if np.isfinite(lo)
                       else "(needs 2 seeds each)")
            row.append(verdict((lo, hi), n=min(len(x), len(y))))
        lines.append("| " + " | ".join(row) + " |")
    return lines


#: comparisons between sweeps of one task, preset, budget and seed set: (question, (sweep, config), (base sweep,
#: config)); each pair differs in what the question names
CROSS = [
    ("the learned subgoal space, curious HAC (RCHAC - CHAC)",
     ("causal_rchac", {"regularisation.stable_coeff": "0.1"}), ("causal_curiosity", {"curiosity.signal": "surprise"})),
    ("the learned subgoal space, no curiosity (hac-reg - HAC)",
     ("causal_hess", {}), ("causal_curiosity", {"curiosity.eta": "1.0"})),
]


def cross_comparisons() -> list[str]:
    """CROSS's pairs over their finished seeds, as in :func:`comparisons`; pairs whose sweeps are missing are left
    out."""
    from hrl_edu.report import compare

    rows = []
    for question, (sa, ca), (sb, cb) in CROSS:
        got = []
        for sweep, config in ((sa, ca), (sb, cb)):
            path = DATA / sweep / "manifest.json"
            if not path.exists():
                break
            finals, _ = _finals(DATA / sweep, json.loads(path.read_text()))
            got.append(finals.get(tuple(sorted(config.items())), []))
        if len(got) < 2 or not (got[0] and got[1]):
            continue
        row = [question, f"`{sa}` {_label(ca)}", f"`{sb}` {_label(cb)}", f"{len(got[0])} vs {len(got[1])}"]
        for i in (0, 1):
            r = compare([v[i] for v in got[0]], [v[i] for v in got[1]])
            row.append(f"{r['difference']:+.2f} [{r['lo']:+.2f}, {r['hi']:+.2f}]" if np.isfinite(r["lo"])
                       else "(needs 2 seeds each)")
            row.append(r["verdict"])
        rows.append("| " + " | ".join(row) + " |")
    if not rows:
        return []
    return ["## Across sweeps", "",
            "Pairs of configs from different sweeps of the same task, preset, budget and seeds (`CROSS` in "
            "`benchmarks/seed_tasks/summarise.py`): difference of means with Welch's 95% interval over the finished "
            "seeds; `inconclusive` when it spans 0 or either arm has fewer than 5 seeds.", "",
            "| question | arm | against | n | final: difference [95% interval] | verdict | "
            "mean over evaluations: difference [95% interval] | verdict |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |", *rows, ""]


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
        })
    manifest["entries"] = entries
    manifest_path.write_text(json.dumps(manifest, indent=2) + "\n")
    print(f"shipped checkpoints of {sorted(keep)}; data/manifest.json has {len(entries)} entries")


def main() -> int:
    from hrl_edu.train import git_commit

    if "--ship" in sys.argv[1:]:
        ship()

    sweeps = sorted(p.parent for p in DATA.glob("*/manifest.json"))
    if not sweeps:
        print(f"no sweeps in {DATA}", file=sys.stderr)
        return 1
    out = ["# The seed papers' tasks: runs, targets and instruments", "",
           "Made by `python benchmarks/seed_tasks/summarise.py` at commit "
           f"`{git_commit()}` on {time.strftime('%Y-%m-%d', time.gmtime())}, from the sweeps below. "
           "Greedy success is measured on 20 fixed evaluation goals (seeds 10000-10019) at every evaluation. "
           "The instrument columns are explained in `hrl_edu/diagnostics.py` and tutorial 09.", ""]
    for sweep in sweeps:
        lines, _ = summarise_sweep(sweep)
        out += lines
    out += cross_comparisons()
    (DATA / "README.md").write_text("\n".join(out) + "\n")
    print(f"wrote {DATA / 'README.md'} ({len(sweeps)} sweeps)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
