"""Recipes: the set-ups that learn, by name, each with the runs that measured it.

A recipe is one YAML file in ``hrl_edu/settings/recipes/`` (packaged data, so ``hrl-edu train --recipe NAME`` works
wherever the package is installed)::

    what: one line, shown by `hrl-edu recipes`
    algo: hac
    env: AntReacher-v0
    env_kwargs: {body: heavy, subgoal: xy}     # arguments of the env's constructor
    preset: null                               # a named preset of the algorithm, or null
    overrides: {time_scales: [25, 20], ...}    # `--set key=value` pairs (lists for tuples)
    steps: 100000                              # the budget it was measured at
    measured:
      data: data/seed_tasks/ant_reacher_ablation   # the sweep (or directory of runs) that measured it
      config: time_scales=25-20                    # its runs are the directories <config>_s<seed>
    attributed:                                # optional: what each change from the published method is worth
      - {change: 200 level-0 updates per episode (HAC 40), experiment: ant_reacher,
         with: h_fast_physics_batch256, without: h_f_40_updates}

The measured result is never written in the file: ``hrl-edu recipes`` computes it from those runs' metrics.csv
(:func:`summarise_runs`), so it cannot drift from the data. Nor is an attribution: each ``attributed`` entry names a comparison
``with - without`` of an experiment's spec (``experiments/<name>/spec.yaml``), and the listing prints that
experiment's answer (:func:`contributions`: its sustained difference, Welch interval and Holm verdict within the
experiment's own family), so a recipe called "HAC plus ..." shows what each "plus" measured. The runs live in the repository's ``data/``, which a
wheel does not ship: without them the listing says so.

The *sustained score* of a run is the mean of its last three evaluations' greedy success: one 20-episode evaluation
is a noisy estimate, and a run that touched the target once and fell back should not count as having learned.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

RECIPE_DIR = Path(__file__).resolve().parent / "settings" / "recipes"
KEYS = ("what", "algo", "env", "env_kwargs", "preset", "overrides", "steps", "measured", "attributed")
#: the keys of one ``attributed`` entry
ATTRIBUTED_KEYS = ("change", "experiment", "with", "without")
REQUIRED = ("what", "algo", "env", "steps", "measured")
#: evaluations a sustained score averages
LAST = 3


@dataclass
class Recipe:
    name: str
    what: str
    algo: str
    env: str
    steps: int
    measured: dict
    env_kwargs: dict = field(default_factory=dict)
    preset: str | None = None
    overrides: dict = field(default_factory=dict)
    attributed: list = field(default_factory=list)
    """each change's comparison: ``{change, experiment, with, without}`` (see :func:`contributions`)"""

    def set_pairs(self) -> dict[str, str]:
        """The overrides as ``--set`` strings (a list becomes ``a,b``, a bool ``true``/``false``)."""
        def text(v):
            if isinstance(v, bool):
                return "true" if v else "false"
            if isinstance(v, (list, tuple)):
                return ",".join(str(x) for x in v)
            return "none" if v is None else str(v)

        return {k: text(v) for k, v in self.overrides.items()}


def names() -> list[str]:
    """The recipes' names, sorted."""
    return sorted(p.stem for p in RECIPE_DIR.glob("*.yaml"))


def load(name: str) -> Recipe:
    """The recipe ``name``; ValueError naming it and the allowed names (or the bad key) otherwise."""
    import yaml

    path = RECIPE_DIR / f"{name}.yaml"
    if not re.fullmatch(r"[A-Za-z0-9_\-]+", name or "") or not path.exists():
        raise ValueError(f"unknown recipe {name!r}; allowed: {', '.join(names())}")
    data = yaml.safe_load(path.read_text()) or {}
    unknown = sorted(set(data) - set(KEYS))
    if unknown:
        raise ValueError(f"recipe {name}: unknown keys {unknown}; allowed: {', '.join(KEYS)}")
    missing = [k for k in REQUIRED if k not in data]
    if missing:
        raise ValueError(f"recipe {name}: missing keys {missing}")
    if not {"data", "config"} <= set(data["measured"] or {}):
        raise ValueError(f"recipe {name}: measured needs data (a directory of runs) and config (their label)")
    attributed = data.get("attributed") or []
    if not isinstance(attributed, list):
        raise ValueError(f"recipe {name}: attributed is a list of {{{', '.join(ATTRIBUTED_KEYS)}}}; got {attributed!r}")
    for i, entry in enumerate(attributed):
        if not isinstance(entry, dict) or set(entry) != set(ATTRIBUTED_KEYS):
            got = sorted(entry) if isinstance(entry, dict) else repr(entry)
            raise ValueError(f"recipe {name}: attributed[{i}] needs exactly the keys {', '.join(ATTRIBUTED_KEYS)}; "
                             f"got {got}")
    return Recipe(name=name, **data)


def train_kwargs(name: str, steps: int | None = None, overrides: dict[str, str] | None = None,
                 env_kwargs: dict | None = None, preset: str | None = None) -> dict:
    """The arguments of :func:`hrl_edu.train.train` for recipe ``name``; the caller's ``steps``, ``overrides`` and
    ``env_kwargs`` go on top of the recipe's (a smoke run, a longer run, one setting changed)."""
    r = load(name)
    if preset is not None and r.preset is not None and preset != r.preset:
        raise ValueError(f"recipe {name} uses --preset {r.preset}; got --preset {preset}")
    return {"algo": r.algo, "env_id": r.env, "steps": r.steps if steps is None else steps,
            "overrides": {**r.set_pairs(), **(overrides or {})}, "preset": preset or r.preset,
            "env_kwargs": {**r.env_kwargs, **(env_kwargs or {})}}


# -------------------------------------------------------------------------------------------------
# The measured result (pure functions of metrics rows; the score itself is hrl_edu.experiments')
# -------------------------------------------------------------------------------------------------


def sustained_score(rows: list[dict], metric: str = "eval_success_rate", last: int = LAST) -> float:
    """Mean of ``metric`` over a run's last ``last`` evaluations: :func:`hrl_edu.experiments.sustained`, the
    protocol's one definition, on metrics rows."""
    from hrl_edu.experiments import sustained

    if not rows:
        raise ValueError("a run with no evaluation has no sustained score")
    return sustained([float(r[metric]) for r in rows], last)


def summarise_runs(runs: dict[str, list[dict]], budget: int, metric: str = "eval_success_rate",
                   last: int = LAST) -> dict:
    """What a recipe's runs measured: ``runs`` maps a run's name to its metrics rows.

    A run that stopped before ``budget`` env steps is *cut short*: it is listed but left out of the scores.
    Returns ``{"scores": {run: sustained}, "mean": mean of those or None, "seeds": how many finished,
    "cut_short": {run: env steps reached}, "budget": budget}``.
    """
    scores, cut = {}, {}
    for run, rows in sorted(runs.items()):
        reached = int(rows[-1]["env_steps"]) if rows else 0
        if reached < budget:
            cut[run] = reached
        else:
            scores[run] = sustained_score(rows, metric, last)
    mean = sum(scores.values()) / len(scores) if scores else None
    return {"scores": scores, "mean": mean, "seeds": len(scores), "cut_short": cut, "budget": budget}


def run_dirs(recipe: Recipe, root: str | Path) -> list[Path]:
    """The run directories ``<data>/<config>_s<seed>`` of a recipe, under the checkout ``root``."""
    data = Path(root) / recipe.measured["data"]
    pattern = re.compile(re.escape(str(recipe.measured["config"])) + r"_s\d+")
    return sorted(p for p in data.glob("*_s*") if p.is_dir() and pattern.fullmatch(p.name)) if data.is_dir() else []


def measured(recipe: Recipe, root: str | Path) -> dict | None:
    """:func:`summarise_runs` of the recipe's runs found under ``root``, or None when there are none."""
    from hrl_edu.runs import read_metrics

    dirs = [d for d in run_dirs(recipe, root) if (d / "metrics.csv").exists()]
    if not dirs:
        return None
    return summarise_runs({d.name: read_metrics(d) for d in dirs}, recipe.steps)


def contributions(recipe: Recipe) -> list[dict]:
    """Each ``attributed`` change of ``recipe`` as its experiment answers it.

    Per entry: ``change``, ``experiment``, ``budget`` (the ``with`` arm's), the spec's comparison rows for
    ``with - without`` on the two endpoints (``sustained`` and ``mean``: difference, lo, hi, p_holm, verdict, n_a,
    n_b; :func:`hrl_edu.experiments.load_experiment`) and ``min_seeds`` (the experiment's seeds for a verdict), or ``error`` when the experiment cannot be read (no
    ``experiments/`` folder, as in an installed wheel) or does not declare the comparison."""
    from hrl_edu import experiments

    loaded, out = {}, []
    for entry in recipe.attributed:
        name = entry["experiment"]
        row = {"change": entry["change"], "experiment": name, "with": entry["with"], "without": entry["without"]}
        try:
            if name not in loaded:
                loaded[name] = experiments.load_experiment(name)
            exp = loaded[name]
            row["budget"], row["min_seeds"] = exp.budgets.get(entry["with"]), exp.protocol["seeds"]
            for endpoint in experiments.ENDPOINTS:
                row[endpoint] = _with_minus_without(exp, entry["with"], entry["without"], endpoint)
        except (experiments.ExperimentError, KeyError, FileNotFoundError) as err:
            row["error"] = str(err).strip("'\"")
        out.append(row)
    return out


def _with_minus_without(exp, a: str, b: str, endpoint: str) -> dict:
    """The spec's row for ``a - b``, or its row for ``b - a`` turned round (an ablation declares ``removed - full``):
    the difference and interval negated, better and worse swapped, the p-values unchanged."""
    try:
        return dict(exp.comparison(a, b, endpoint))
    except KeyError:
        r = dict(exp.comparison(b, a, endpoint))   # KeyError again (naming the spec's pairs) when neither is declared
    swap = {"better": "worse", "worse": "better"}
    r.update(a=a, b=b, difference=-r["difference"], lo=-r["hi"], hi=-r["lo"], n_a=r["n_b"], n_b=r["n_a"],
             verdict=swap.get(r["verdict"], r["verdict"]),
             verdict_unadjusted=swap.get(r["verdict_unadjusted"], r["verdict_unadjusted"]))
    return r


def contribution_text(c: dict) -> str:
    """One line of the listing for one :func:`contributions` entry."""
    where = f"({c['experiment']}: {c['with']} - {c['without']})"
    if "error" in c:
        return f"{c['change']}: not available here {where}: {c['error']}"
    s = c["sustained"]
    budget = f" at {c['budget'] // 1000}k" if c.get("budget") else ""
    seeds = f"{s['n_a']} v {s['n_b']} seeds{budget}"
    if not (s["n_a"] and s["n_b"]):
        return f"{c['change']}: not measured yet, {seeds} {where}"
    if min(s["n_a"], s["n_b"]) < c["min_seeds"]:
        verdict = f"no verdict before {c['min_seeds']} seeds an arm"
    else:
        p = s["p_holm"]
        verdict = s["verdict"] + ("" if math.isnan(p) else f" (Holm p {'< 0.001' if p < 0.001 else f'{p:.3f}'})")
    return (f"{c['change']}: {s['difference']:+.2f} [{s['lo']:+.2f}, {s['hi']:+.2f}] sustained, {verdict}, "
            f"{seeds} {where}")


def default_root() -> Path:
    """Where ``data/`` is looked for: the working directory if it has one, else the checkout this package is in."""
    here = Path.cwd()
    return here if (here / "data").is_dir() else Path(__file__).resolve().parent.parent


def table(root: str | Path | None = None) -> str:
    """The lines ``hrl-edu recipes`` prints: each recipe, its budget and its measured sustained score."""
    root = default_root() if root is None else Path(root)
    lines = [f"{'recipe':<18} {'algo':<6} {'env':<22} {'budget':>9}  sustained success (mean of the last {LAST} "
             "evaluations per seed)"]
    for name in names():
        r = load(name)
        m = measured(r, root)
        if m is None:
            result = f"no runs under {root / r.measured['data']} (the runs are in the repository's data/)"
        else:
            per_seed = " ".join(f"{s:.2f}" for s in m["scores"].values())
            result = (f"{m['mean']:.2f} over {m['seeds']} seed{'s' * (m['seeds'] != 1)} ({per_seed})" if m["seeds"] else "no finished run")
            if m["cut_short"]:
                reached = ", ".join(f"{v // 1000}k" for v in m["cut_short"].values())
                result += f"; {len(m['cut_short'])} cut short before the budget (at {reached}), left out"
        lines.append(f"{name:<18} {r.algo:<6} {r.env:<22} {r.steps:>9,}  {result}")
        lines.append(f"{'':<18} {r.what}  [{r.measured['data']}, {r.measured['config']}]")
        if r.attributed:
            lines.append(f"{'':<18} what each change measured (with - without it, Welch 95%, Holm within its experiment):")
            lines += [f"{'':<20} {contribution_text(c)}" for c in contributions(r)]
    return "\n".join(lines)
