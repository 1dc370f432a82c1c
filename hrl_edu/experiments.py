"""Experiments: one folder per research question, one protocol for every verdict.

    hrl-edu experiments                       # every experiment: question, arms, runs finished
    hrl-edu run-experiment NAME [--workers N] # train (or continue) its sweeps, every seed to its budget
    hrl-edu report --compare NAME             # the protocol's table; rewrites experiments/NAME/README.md

An experiment is ``experiments/<name>/spec.yaml``::

    name: causal_curiosity
    question: Does CHAC's surprise help 2-level HAC?
    tutorial: "05"                          # optional: the tutorial that teaches the answer
    regime: where the baseline stands ...   # optional: why the task and budget can show an effect either way
    sweeps:                                 # one or more sweeps, each trained into its own data directory
      main: {spec: sweep.yaml, runs: data/seed_tasks/causal_curiosity}   # a sweep spec file of this folder ...
      hac: {runs: data/causal_regime/causal2, from: causal_regime}         # ... or another experiment's runs,
      old: {runs: data/x/runs, made_by: "python experiments/x/run_x.py ..."}   # ... or runs a script made
    arms:                                   # optional names: arm -> sweep/run name without its _s<seed>
      surprise: main/curiosity.signal=surprise           # (or a list of them: one arm's seeds from two sweeps)
    instruments: [l1_subgoal_success]       # optional: metrics.csv columns shown per arm (mean of the last evaluations)
    protocol:
      metric: eval_success_rate             # the score of an evaluation: a metrics.csv column
      offset: 0                             # optional: added to every evaluation's score, e.g. the episode length
                                            # with metric eval_return turns -1/0 rewards into steps at the goal
      budget: 40000                         # env steps every run must reach; a run cut short is left out
                                            # (or {sweep: steps, ...}; default: each sweep spec's steps)
      seeds: 5                              # fewest seeds per arm for a verdict
      last: 3                               # the sustained score: the mean of a run's last 3 evaluations
      level: 0.95
      target: {arm: surprise, score: 0.5, seeds: 3}   # optional: "met" = sustained >= score in >= seeds runs
                                                      # (or a list of such targets)
      baseline: {arm: hac, max_sustained: 0.7, min_mean: 0.05}   # optional: the regime check (below)
      comparisons:                          # the family: Holm-Bonferroni across all of them, both endpoints
        - [surprise, hac]                   # arm a - arm b

**The protocol.** Every run is scored on two endpoints, always shown side by side: the *sustained score*, the
mean of its last ``last`` evaluations (what the agent holds at the budget, not its best moment), and the *mean
over evaluations* (an area under the curve, which also credits learning sooner). A run whose last evaluation is
below the budget was cut short: it is listed, marked, and left out of every verdict and target. So is a run
that was not trained in one piece: one continued from ``checkpoint.pt`` with empty replay buffers (a *warm
restart*, ``config.json``'s ``warm_restarts``) is another experiment, another arm. A run continued from its
``resume.pt`` (replay buffers, optimisers and random states; ``config.json``'s ``resumes``) under the commit it
started with is the same run: its metrics equal those of the run that never stopped (``tests/test_train.py`` and
``tests/test_chac.py`` check it), so it counts. A run trained
past the budget is scored on its evaluations up to the first one at or beyond the budget: the same numbers as a
run stopped there, since no schedule in training reads the total number of steps. For each
comparison and endpoint, the difference of means over seeds gets Welch's interval and p-value; the p-values of
the whole family (comparisons x 2 endpoints) are adjusted by Holm's step-down method, a test still without data
counting as p = 1 (so a verdict given before the family is complete stands when the rest arrive). A verdict is ``better`` /
``worse`` when the Holm-adjusted p is below ``1 - level`` and each arm has at least ``seeds`` finished runs,
else ``inconclusive``. The unadjusted interval and p are shown beside the adjusted p.

**The regime.** A comparison can only show an effect either way if its baseline has room above it and learns
something within the budget. ``baseline`` states the check: the baseline arm's mean sustained score at most
``max_sustained`` (room above) and its mean over evaluations above ``min_mean`` (it learns); the README reports
both and whether the question is askable there.

From Python (tutorials, the README's tables)::

    from hrl_edu import experiments
    exp = experiments.load_experiment("causal_curiosity")
    exp.scores["surprise"]["sustained"]       # per run, in seed order
    exp.comparisons                           # rows: a, b, endpoint, difference, lo, hi, p, p_holm, verdict
"""

from __future__ import annotations

import datetime
import json
import math
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hrl_edu import report

#: the repository's root (a clone or an editable install): experiments/ and data/ are found from here
ROOT = Path(__file__).resolve().parent.parent
EXPERIMENTS = ROOT / "experiments"
ENDPOINTS = ("sustained", "mean")
ENDPOINT_TEXT = {"sustained": "sustained (mean of the last evaluations)", "mean": "mean over evaluations"}
SPEC_KEYS = ("name", "question", "tutorial", "regime", "sweeps", "arms", "protocol", "instruments", "notes")
SWEEP_KEYS = ("spec", "runs", "from", "made_by")
PROTOCOL_KEYS = ("metric", "offset", "budget", "seeds", "last", "level", "target", "comparisons", "baseline")
BASELINE_KEYS = ("arm", "max_sustained", "min_mean")
TARGET_KEYS = ("arm", "score", "seeds")


class ExperimentError(ValueError):
    """A spec or its runs cannot be read; the message names the file and the problem."""


# -------------------------------------------------------------------------------------------------
# Pure statistics of the protocol
# -------------------------------------------------------------------------------------------------


def sustained(values, last: int = 3) -> float:
    """The sustained score of one run: the mean of its last ``last`` evaluations (all of them if fewer)."""
    v = np.asarray(values, dtype=float).ravel()
    if last < 1:
        raise ValueError(f"last must be >= 1 evaluation; got {last}")
    if v.size == 0:
        return float("nan")
    return float(v[-last:].mean())


def welch_p(a, b) -> float:
    r"""Two-sided p-value of Welch's t test of ``mean(a) = mean(b)``.

    .. math:: t = \frac{\bar a - \bar b}{\sqrt{s_a^2/n_a + s_b^2/n_b}},\quad p = 2\,(1 - F_\nu(|t|))

    with Welch's :math:`\nu` (:func:`hrl_edu.report.welch_diff_ci`). Fewer than two values in a group: NaN.
    Both groups constant: 0 if their means differ, else 1.
    """
    x, y = report._two_groups(a, b, 0.95)
    if len(x) < 2 or len(y) < 2:
        return float("nan")
    d = float(x.mean() - y.mean())
    va, vb = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    se2 = va + vb
    if se2 == 0:
        return 0.0 if d != 0 else 1.0
    nu = se2**2 / ((va**2 / (len(x) - 1) if va else 0.0) + (vb**2 / (len(y) - 1) if vb else 0.0))
    t = abs(d) / math.sqrt(se2)
    return float(min(1.0, 2.0 * (1.0 - report.t_cdf(t, nu))))


def holm(pvalues) -> np.ndarray:
    r"""Holm-Bonferroni adjusted p-values of a family of ``m`` tests (NaN entries are not tests).

    Sort the p-values :math:`p_{(1)} \le \dots \le p_{(m)}`; the adjusted value of the i-th is
    :math:`\max_{j \le i} \min(1, (m - j + 1)\,p_{(j)})`. Rejecting where the adjusted p is below alpha keeps the
    chance of any false claim in the family at most alpha, whatever the tests' dependence.
    """
    p = np.asarray(pvalues, dtype=float).ravel()
    out = np.full(p.shape, np.nan)
    ok = np.flatnonzero(~np.isnan(p))
    m = len(ok)
    if m == 0:
        return out
    order = ok[np.argsort(p[ok], kind="stable")]
    running = 0.0
    for i, idx in enumerate(order):
        running = max(running, min(1.0, (m - i) * p[idx]))
        out[idx] = running
    return out


def family_verdicts(pairs, level: float = 0.95, min_seeds: int = report.MIN_SEEDS) -> list[dict]:
    """The protocol over a family: ``pairs`` is a list of ``(a_values, b_values)``; returns per pair its
    difference, Welch interval (unadjusted), p, Holm-adjusted p over the whole list (a pair without data counts
    as p = 1), and the verdict."""
    rows = []
    for a, b in pairs:
        x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        lo, hi = report.welch_diff_ci(x, y, level)
        d = float(x.mean() - y.mean()) if len(x) and len(y) else float("nan")
        rows.append({"difference": d, "lo": lo, "hi": hi, "p": welch_p(x, y), "n_a": len(x), "n_b": len(y)})
    # A test without data yet counts as p = 1 (the worst case): the family is the declared one from the first run
    # on, and since Holm's adjusted p only falls as other p-values fall, a verdict stated early is never withdrawn.
    adjusted = holm([r["p"] if np.isfinite(r["p"]) else 1.0 for r in rows])
    alpha = 1.0 - level
    for r, ph in zip(rows, adjusted, strict=True):
        r["p_holm"] = float(ph) if np.isfinite(r["p"]) else float("nan")
        enough = min(r["n_a"], r["n_b"]) >= min_seeds
        if not enough or not np.isfinite(ph) or ph >= alpha:
            r["verdict"] = "inconclusive"
        else:
            r["verdict"] = "better" if r["difference"] > 0 else "worse"
        r["verdict_unadjusted"] = report.verdict((r["lo"], r["hi"]), n=min(r["n_a"], r["n_b"]), min_seeds=min_seeds)
    return rows


# -------------------------------------------------------------------------------------------------
# Specs and runs
# -------------------------------------------------------------------------------------------------


@dataclass
class RunScore:
    """One run's scores under the protocol."""

    run: Path
    seed: int | None
    last_step: int
    complete: bool
    """whether the run's last evaluation reached the budget (else it was cut short and is left out)"""
    sustained: float
    mean: float
    final: float
    n_evals: int
    commit: str = "unknown"
    restarted: str = ""
    """why the run is not one piece, or "": continued from checkpoint.pt with empty replay buffers (a warm restart),
    or resumed from resume.pt under another commit than it started with; such a run is another arm, left out"""
    in_progress: bool = False
    """its sweep's manifest says it is still pending or running (not finished, not cut short)"""
    instruments: dict[str, float] = field(default_factory=dict)
    """the spec's instrument columns, each the mean of the run's last ``last`` evaluations (NaN where absent)"""

    @property
    def counted(self) -> bool:
        """finished at the budget in one piece: the runs verdicts and targets count"""
        return self.complete and not self.restarted


@dataclass
class Experiment:
    name: str
    folder: Path
    spec: dict
    protocol: dict
    arms: dict[str, list[RunScore]]
    """every arm's runs, finished or not, in seed order"""
    budgets: dict[str, int] = field(default_factory=dict)
    """every arm's budget (env steps)"""
    comparisons: list[dict] = field(default_factory=list)
    targets: list[dict] = field(default_factory=list)
    regime: dict | None = None
    """the baseline check: arm, sustained, mean, room (bool), learns (bool), n"""

    @property
    def scores(self) -> dict[str, dict[str, np.ndarray]]:
        """Per arm, per endpoint (and ``final``), the scores of its finished runs in seed order."""
        out = {}
        for arm, runs in self.arms.items():
            done = [r for r in runs if r.counted]
            out[arm] = {k: np.array([getattr(r, k) for r in done]) for k in (*ENDPOINTS, "final")}
            out[arm]["seeds"] = np.array([r.seed for r in done])
        return out

    def comparison(self, a: str, b: str, endpoint: str = "sustained") -> dict:
        """The row of the family for ``a - b`` on ``endpoint``."""
        for row in self.comparisons:
            if row["a"] == a and row["b"] == b and row["endpoint"] == endpoint:
                return row
        raise KeyError(f"{self.name}: no comparison {a} - {b} on {endpoint}; the spec's are "
                       f"{sorted({(r['a'], r['b']) for r in self.comparisons})}")


def experiment_names() -> list[str]:
    """Every experiment folder with a spec.yaml."""
    return sorted(p.parent.name for p in EXPERIMENTS.glob("*/spec.yaml"))


def _spec_path(name: str | Path) -> Path:
    p = Path(name)
    if p.suffix in (".yaml", ".yml", ".json") and p.exists():
        return p.resolve()
    if p.is_dir() and (p / "spec.yaml").exists():
        return (p / "spec.yaml").resolve()
    q = EXPERIMENTS / str(name) / "spec.yaml"
    if q.exists():
        return q
    names = experiment_names()
    import difflib

    close = difflib.get_close_matches(str(name), names, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise ExperimentError(f"no experiment {str(name)!r}{hint}; the experiments are: {', '.join(names) or 'none'}")


def read_spec(name: str | Path) -> tuple[dict, Path]:
    """The checked spec of an experiment (by name, folder or spec file) and its folder."""
    path = _spec_path(name)
    try:
        import yaml

        spec = yaml.safe_load(path.read_text())
    except Exception as exc:  # noqa: BLE001 - a spec that does not parse says why
        raise ExperimentError(f"{path}: cannot be read as YAML: {exc}") from None
    if not isinstance(spec, dict):
        raise ExperimentError(f"{path}: an experiment spec is a mapping; got {type(spec).__name__}")
    unknown = sorted(set(spec) - set(SPEC_KEYS))
    if unknown:
        raise ExperimentError(f"{path}: unknown key(s) {unknown}; allowed: {', '.join(SPEC_KEYS)}")
    for key in ("question", "sweeps", "protocol"):
        if key not in spec:
            raise ExperimentError(f"{path}: missing {key!r}")
    if not isinstance(spec["sweeps"], dict) or not spec["sweeps"]:
        raise ExperimentError(f"{path}: 'sweeps' maps a name to {{spec: FILE, runs: DIR}}; got {spec['sweeps']!r}")
    for sname, sw in spec["sweeps"].items():
        if not isinstance(sw, dict) or "runs" not in sw:
            raise ExperimentError(f"{path}: sweep {sname!r} needs 'runs' (its data directory); got {sw!r}")
        bad = sorted(set(sw) - set(SWEEP_KEYS))
        if bad:
            raise ExperimentError(f"{path}: sweep {sname!r}: unknown key(s) {bad}; allowed: {', '.join(SWEEP_KEYS)}")
        if not {"spec", "from", "made_by"} & set(sw):
            raise ExperimentError(f"{path}: sweep {sname!r} needs 'spec' (a sweep file of this folder), 'from' (the "
                                  "experiment whose runs these are) or 'made_by' (the command that made them)")
        if "spec" in sw and not (path.parent / sw["spec"]).exists():
            raise ExperimentError(f"{path}: sweep {sname!r}: spec file {sw['spec']!r} is not in {path.parent}")
    proto = spec["protocol"]
    if not isinstance(proto, dict):
        raise ExperimentError(f"{path}: 'protocol' is a mapping; got {proto!r}")
    bad = sorted(set(proto) - set(PROTOCOL_KEYS))
    if bad:
        raise ExperimentError(f"{path}: protocol: unknown key(s) {bad}; allowed: {', '.join(PROTOCOL_KEYS)}")
    budget = proto.get("budget")
    if isinstance(budget, dict):
        bad = sorted(set(budget) - set(spec["sweeps"]))
        if bad:
            raise ExperimentError(f"{path}: protocol.budget names no sweep {bad}; the sweeps: {', '.join(spec['sweeps'])}")
        for k, v in budget.items():
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ExperimentError(f"{path}: protocol.budget.{k} must be an integer >= 1; got {v!r}")
    elif budget is not None and (isinstance(budget, bool) or not isinstance(budget, int) or budget < 1):
        raise ExperimentError(f"{path}: protocol.budget must be an integer >= 1 or {{sweep: steps}}; got {budget!r}")
    for key, lo in (("seeds", 1), ("last", 1)):
        v = proto.get(key, lo)
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ExperimentError(f"{path}: protocol.{key} must be an integer >= {lo}; got {v!r}")
    offset = proto.get("offset", 0)
    if isinstance(offset, bool) or not isinstance(offset, (int, float)) or not math.isfinite(offset):
        raise ExperimentError(f"{path}: protocol.offset must be a finite number; got {offset!r}")
    level = proto.get("level", 0.95)
    if not isinstance(level, (int, float)) or not 0 < level < 1:
        raise ExperimentError(f"{path}: protocol.level must be in (0, 1); got {level!r}")
    targets = proto.get("target") or []
    for target in targets if isinstance(targets, list) else [targets]:
        if not isinstance(target, dict) or set(target) - set(TARGET_KEYS) or not {"arm", "score", "seeds"} <= set(target):
            raise ExperimentError(f"{path}: protocol.target is {{arm, score, seeds}} or a list of them; got {target!r}")
        if not 0 <= target["score"] <= 1:
            raise ExperimentError(f"{path}: protocol.target.score must be in [0, 1]; got {target['score']!r}")
    base = proto.get("baseline")
    if base is not None and (not isinstance(base, dict) or set(base) != set(BASELINE_KEYS)):
        raise ExperimentError(f"{path}: protocol.baseline is {{arm, max_sustained, min_mean}}; got {base!r}")
    for pair in proto.get("comparisons", []) or []:
        if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(x, str) for x in pair)):
            raise ExperimentError(f"{path}: a comparison is a pair [arm_a, arm_b]; got {pair!r}")
    return spec, path.parent


def _seed_of(run: Path) -> int | None:
    m = re.fullmatch(r".*_s(\d+)", run.name)
    return int(m.group(1)) if m else None


def _budgets(spec: dict, folder: Path) -> dict[str, int]:
    """sweep -> its budget: protocol.budget (one for all, or per sweep), else the sweep spec's (or manifest's) steps."""
    return {sname: _sweep_budget(spec, folder, sname, frozenset()) for sname in spec["sweeps"]}


def _sweep_budget(spec: dict, folder: Path, sname: str, seen: frozenset) -> int:
    """One sweep's budget. Two experiments may each read the other's runs (``from``): ``seen`` holds the experiments
    already asked, so the lookup never goes round that loop."""
    budget = spec["protocol"].get("budget")
    sw = spec["sweeps"][sname]
    b = budget.get(sname) if isinstance(budget, dict) else budget
    if b is None and "spec" in sw:
        from hrl_edu import sweep

        b = sweep.load_spec(folder / sw["spec"], check=False).steps
    if b is None and "from" in sw:  # the experiment that made these runs knows their budget
        src, src_folder = read_spec(sw["from"])
        same = [k for k, v in src["sweeps"].items() if v["runs"] == sw["runs"]]
        if same and src_folder.resolve() not in seen:
            b = _sweep_budget(src, src_folder, same[0], seen | {folder.resolve()})
    if b is None and (ROOT / sw["runs"] / "manifest.json").exists():
        b = json.loads((ROOT / sw["runs"] / "manifest.json").read_text())["spec"]["steps"]
    if b is None:
        raise ExperimentError(f"{folder / 'spec.yaml'}: sweep {sname!r} has no budget: set protocol.budget")
    return int(b)


def _arm_runs(spec: dict, folder: Path) -> dict[str, tuple[str, list[Path]]]:
    """arm -> (its sweep, its run directories: every run with a metrics.csv, finished or not)."""
    found: dict[str, list[Path]] = {}
    for sname, sw in spec["sweeps"].items():
        d = ROOT / sw["runs"]
        if not d.is_dir():
            continue  # not run yet: its arms have no runs
        for m in sorted(d.glob("*/metrics.csv")):
            run = m.parent
            base = re.sub(r"_s\d+$", "", run.name)
            found.setdefault(f"{sname}/{base}", []).append(run)
    aliases = spec.get("arms") or {}
    arms: dict[str, list[Path]] = {}
    if aliases:
        for arm, refs in aliases.items():
            refs = refs if isinstance(refs, list) else [refs]
            for ref in refs:
                if not isinstance(ref, str) or "/" not in ref or ref.split("/", 1)[0] not in spec["sweeps"]:
                    raise ExperimentError(f"{folder / 'spec.yaml'}: arm {arm!r}: {ref!r} is not SWEEP/RUN-NAME with "
                                          f"a sweep of {sorted(spec['sweeps'])}")
            sweeps = {ref.split("/", 1)[0] for ref in refs}
            arms[arm] = (sorted(sweeps)[0], [r for ref in refs for r in found.get(ref, [])])
    else:
        arms = {(k.split("/", 1)[1] if len(spec["sweeps"]) == 1 else k): (k.split("/", 1)[0], v)
                for k, v in found.items()}
    return {arm: (sw, sorted(runs, key=lambda r: (_seed_of(r) is None, _seed_of(r) or 0, r.name)))
            for arm, (sw, runs) in arms.items()}


def _statuses(run: Path) -> dict[str, str]:
    """A live sweep's run statuses (its manifest, while its lock file says a sweep works there); else nothing."""
    manifest = run.parent / "manifest.json"
    if not manifest.exists() or not (run.parent / ".sweep.lock").exists():
        return {}
    try:
        return {r["name"]: r["status"] for r in json.loads(manifest.read_text())["runs"]}
    except (json.JSONDecodeError, KeyError, TypeError):
        return {}


def score_run(run: Path, metric: str, budget: int, last: int, instruments=(), offset: float = 0.0) -> RunScore:
    from hrl_edu.train import read_metrics

    try:
        rows = read_metrics(run)
    except (ValueError, FileNotFoundError) as exc:
        raise ExperimentError(f"{run}: {exc}") from None
    if not rows or metric not in rows[0]:
        raise ExperimentError(f"{run}/metrics.csv has no {metric!r} column; it has {sorted(rows[0]) if rows else 'no rows'}")
    reached = [i for i, r in enumerate(rows) if r["env_steps"] >= budget]
    if reached:  # trained past the budget: scored on its evaluations up to it (nothing in training reads the total)
        rows = rows[: reached[0] + 1]
    v = np.array([r[metric] for r in rows], dtype=float) + offset
    last_step = int(rows[-1]["env_steps"])
    commit, restarted = "unknown", ""
    cfg = run / "config.json"
    if cfg.exists():
        try:
            data = json.loads(cfg.read_text())
        except json.JSONDecodeError:
            data = {}
        commit = data.get("commit", "unknown")
        warm = [w for w in data.get("warm_restarts", []) if w.get("env_steps", 0) < budget]
        moved = [r for r in data.get("resumes", []) if r.get("env_steps", 0) < budget and r.get("commit") != commit]
        if warm:
            restarted = "warm-restarted at " + ", ".join(f"{w['env_steps'] // 1000}k" for w in warm)
        elif moved:
            restarted = "resumed under another commit at " + ", ".join(f"{r['env_steps'] // 1000}k" for r in moved)
    return RunScore(run=run, seed=_seed_of(run), last_step=last_step, complete=last_step >= budget, restarted=restarted,
                    sustained=sustained(v, last), mean=float(v.mean()), final=float(v[-1]), n_evals=len(v),
                    commit=commit, in_progress=last_step < budget and _statuses(run).get(run.name) in
                    ("pending", "running", "interrupted"),
                    instruments={k: sustained([r.get(k, float("nan")) for r in rows], last) for k in instruments})


def load_experiment(name: str | Path) -> Experiment:
    """Read an experiment's spec and runs, score every run and answer its comparisons by the protocol."""
    spec, folder = read_spec(name)
    proto = {"metric": "eval_success_rate", "offset": 0, "seeds": report.MIN_SEEDS, "last": 3, "level": 0.95,
             "comparisons": [], **spec["protocol"]}
    budgets = _budgets(spec, folder)
    found = _arm_runs(spec, folder)
    instruments = spec.get("instruments") or []
    if not isinstance(instruments, list) or not all(isinstance(k, str) for k in instruments):
        raise ExperimentError(f"{folder / 'spec.yaml'}: instruments is a list of metrics.csv columns; got {instruments!r}")
    arms = {arm: [score_run(r, proto["metric"], budgets[sw], proto["last"], instruments, proto["offset"]) for r in runs]
            for arm, (sw, runs) in found.items()}
    exp = Experiment(name=spec.get("name", folder.name), folder=folder, spec=spec, protocol=proto, arms=arms,
                     budgets={arm: budgets[sw] for arm, (sw, _) in found.items()})
    scores = exp.scores
    pairs, labels = [], []
    for a, b in proto["comparisons"] or []:
        for arm in (a, b):
            if arm not in arms:
                raise ExperimentError(f"{folder / 'spec.yaml'}: comparison {a} - {b}: no arm {arm!r}; the arms are "
                                      f"{', '.join(arms) or 'none (no runs yet)'}")
        for ep in ENDPOINTS:
            pairs.append((scores[a][ep], scores[b][ep]))
            labels.append({"a": a, "b": b, "endpoint": ep})
    rows = family_verdicts(pairs, proto["level"], proto["seeds"])
    exp.comparisons = [{**lab, **row} for lab, row in zip(labels, rows, strict=True)]
    base = proto.get("baseline")
    if base is not None:
        if base["arm"] not in arms:
            raise ExperimentError(f"{folder / 'spec.yaml'}: baseline arm {base['arm']!r} is not an arm: {', '.join(arms)}")
        sc = scores[base["arm"]]
        sus = float(sc["sustained"].mean()) if len(sc["sustained"]) else float("nan")
        mean = float(sc["mean"].mean()) if len(sc["mean"]) else float("nan")
        exp.regime = {**base, "sustained": sus, "mean": mean, "n": len(sc["sustained"]),
                      "room": bool(sus <= base["max_sustained"]), "learns": bool(mean > base["min_mean"])}
    targets = proto.get("target") or []
    for t in targets if isinstance(targets, list) else [targets]:
        if t["arm"] not in arms:
            raise ExperimentError(f"{folder / 'spec.yaml'}: target arm {t['arm']!r} is not an arm: {', '.join(arms)}")
        s = scores[t["arm"]]["sustained"]
        hit = int((s >= t["score"]).sum())
        exp.targets.append({**t, "reached": hit, "n": len(s), "runs": len(arms[t["arm"]]),
                            "restarted": sum(bool(r.complete and r.restarted) for r in arms[t["arm"]]),
                            "budget": exp.budgets[t["arm"]], "met": bool(hit >= t["seeds"])})
    return exp


# -------------------------------------------------------------------------------------------------
# Text: the table and the README
# -------------------------------------------------------------------------------------------------


def _f(x, digits: int = 2, sign: bool = False) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:+.{digits}f}" if sign else f"{x:.{digits}f}"


def _p(x) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return "<0.001" if x < 0.001 else f"{x:.3f}"


def arm_table(exp: Experiment) -> list[str]:
    """Markdown rows: per arm, finished runs, sustained and mean over evaluations (mean +- sd, per seed)."""
    rows = ["| arm | budget | finished / runs | sustained: mean +- sd | per seed | mean over evaluations | per seed |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for arm, runs in exp.arms.items():
        done = [r for r in runs if r.counted]
        short = [r for r in runs if not r.complete]
        pieces = [r for r in runs if r.complete and r.restarted]
        cells = []
        for ep in ENDPOINTS:
            v = np.array([getattr(r, ep) for r in done])
            sd = float(v.std(ddof=1)) if len(v) > 1 else float("nan")
            cells.append(f"{_f(float(v.mean()) if len(v) else float('nan'))} +- {_f(sd)}")
            cells.append(" / ".join(_f(x) for x in v) or "-")
        status = f"{len(done)} / {len(runs)}"
        going = [r for r in short if r.in_progress]
        cut = [r for r in short if not r.in_progress]
        if going:
            status += " (training: " + ", ".join(f"s{r.seed} at {r.last_step // 1000}k" for r in going) + ")"
        if cut:
            status += " (cut short: " + ", ".join(f"s{r.seed} at {r.last_step // 1000}k" for r in cut) + ")"
        if pieces:
            status += " (not one piece, not counted: " + ", ".join(f"s{r.seed} {r.restarted}" for r in pieces) + ")"
        rows.append(f"| {arm} | {exp.budgets[arm] // 1000}k | {status} | {cells[0]} | {cells[1]} | {cells[2]} | {cells[3]} |")
    return rows


def instrument_table(exp: Experiment) -> list[str]:
    """Markdown rows: per arm, each instrument's mean over finished runs (of each run's last evaluations)."""
    keys = exp.spec.get("instruments") or []
    if not keys:
        return []
    rows = ["| arm | " + " | ".join(f"`{k}`" for k in keys) + " |", "| --- |" + " --- |" * len(keys)]
    for arm, runs in exp.arms.items():
        done = [r for r in runs if r.counted]
        cells = []
        for k in keys:
            v = np.array([r.instruments.get(k, float("nan")) for r in done], dtype=float)
            v = v[~np.isnan(v)]
            cells.append(f"{v.mean():.2f} ({' / '.join(f'{x:.2f}' for x in v)})" if len(v) else "-")
        rows.append(f"| {arm} | " + " | ".join(cells) + " |")
    return rows


def comparison_table(exp: Experiment) -> list[str]:
    rows = ["| comparison | endpoint | difference [Welch 95%] | p | p (Holm) | verdict |",
            "| --- | --- | --- | --- | --- | --- |"]
    for r in exp.comparisons:
        verdict = r["verdict"] if r["verdict"] == "inconclusive" else f"**{r['verdict']}**"
        if r["verdict"] != r["verdict_unadjusted"]:
            verdict += f" (unadjusted: {r['verdict_unadjusted']})"
        rows.append(f"| {r['a']} - {r['b']} | {r['endpoint']} | {_f(r['difference'], sign=True)} "
                    f"[{_f(r['lo'], sign=True)}, {_f(r['hi'], sign=True)}] | {_p(r['p'])} | {_p(r['p_holm'])} | "
                    f"{verdict} |")
    return rows


def format_compare(exp: Experiment) -> str:
    """What ``hrl-edu report --compare`` prints."""
    p = exp.protocol
    budgets = sorted(set(exp.budgets.values()))
    lines = [f"{exp.name}: {exp.spec['question']}",
             f"protocol: {_metric_text(p)} at {' / '.join(f'{b:,}' for b in budgets) or '?'} env steps, sustained = mean of the last {p['last']} "
             f"evaluations, >= {p['seeds']} seeds per arm, Welch {p['level']:.0%}, Holm over "
             f"{len(exp.comparisons)} tests", ""]
    lines += arm_table(exp) + [""]
    if exp.comparisons:
        lines += comparison_table(exp) + [""]
    for t in exp.targets:
        lines.append(f"target: {target_text(t)}")
    if exp.regime:
        lines.append(f"regime: {regime_text(exp.regime)}")
    return "\n".join(lines)


def regime_text(r: dict) -> str:
    if not r["n"]:
        return f"baseline {r['arm']}: no finished run yet"
    room = "room above it" if r["room"] else f"no room above it (> {r['max_sustained']})"
    learns = "learns" if r["learns"] else f"does not learn (mean over evaluations <= {r['min_mean']})"
    ok = r["room"] and r["learns"]
    return (f"baseline {r['arm']} ({r['n']} finished seeds): sustained {r['sustained']:.2f}, mean over evaluations "
            f"{r['mean']:.2f}: {room}, {learns} -> {'an effect either way can show here' if ok else 'not a regime that can answer'}")


def _metric_text(p: dict) -> str:
    return p["metric"] + (f" {'+' if p['offset'] > 0 else '-'} {abs(p['offset']):g}" if p.get("offset") else "")


def target_text(t: dict) -> str:
    pieces = t.get("restarted", 0)
    short = t["runs"] - t["n"] - pieces
    left = [f"{short} cut short"] * bool(short) + [f"{pieces} not trained in one piece"] * bool(pieces)
    cut = f" ({', '.join(left)}, not counted)" if left else ""
    return (f"{t['arm']} sustained >= {t['score']} in >= {t['seeds']} seeds at {t['budget']:,} env steps: "
            f"{t['reached']} of {t['n']} finished runs{cut}: "
            f"{'met' if t['met'] else 'open (too few finished runs to reach it yet)' if t['n'] < t['seeds'] and t['runs'] == t['n'] else 'not met'}")


def _commit() -> str:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=10)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def plot(exp: Experiment, path: Path | None = None) -> Path | None:
    """Learning curves of every arm's finished runs (mean over seeds, +- one sd) into ``path`` (default
    ``experiments/NAME/curves.png``); None when no arm has a finished run."""
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hrl_edu import plots

    groups = {arm: [r.run for r in runs if r.counted] for arm, runs in exp.arms.items()}
    groups = {k: v for k, v in groups.items() if v}
    if not groups:
        return None
    path = path or exp.folder / "curves.png"
    fig, ax = plt.subplots(figsize=(7.5, 4))
    plots.learning_curves(groups, exp.protocol["metric"], ax=ax, spread="std")
    ax.set_ylabel(exp.protocol["metric"].replace("_", " "))
    ax.set_xlabel("env steps")
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x / 1000:g}k"))
    ax.set_title(f"{exp.name}: mean over seeds, band +- 1 sd")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_scores(exp: Experiment, arms: list[str] | None = None, axes=None):
    """Each finished seed's two protocol scores, one row per arm: the sustained score (filled dot) in the left
    panel, the mean over evaluations (open dot) in the right, the arm's mean as a bar. An arm with fewer than the
    protocol's seeds is drawn in grey: no verdict can use it yet. Returns the figure."""
    import matplotlib.pyplot as plt

    arms = list(arms or exp.arms)
    if axes is None:
        fig, axes = plt.subplots(1, 2, figsize=(10, 0.45 * len(arms) + 1.2), sharey=True, constrained_layout=True)
    fig = axes[0].figure
    titles = {"sustained": f"sustained (mean of the last {exp.protocol['last']})", "mean": "mean over evaluations"}
    for ax, ep, fill in zip(axes, ENDPOINTS, (True, False), strict=True):
        for y, arm in enumerate(arms):
            v = np.asarray(exp.scores[arm][ep], dtype=float)
            colour = "tab:blue" if len(v) >= exp.protocol["seeds"] else "0.6"
            dy = 0.08 * (np.arange(len(v)) - (len(v) - 1) / 2)   # seeds side by side, so equal scores stay visible
            ax.scatter(v, y + dy, s=28, color=colour if fill else "none", edgecolors=colour, zorder=3)
            if len(v):
                ax.plot([v.mean()] * 2, [y - 0.3, y + 0.3], color=colour, lw=2)
        ax.set_title(titles[ep], fontsize=9)
        ax.set_xlabel(exp.protocol["metric"].replace("_", " "))
        if "success" in exp.protocol["metric"] and not exp.protocol.get("offset"):
            ax.set_xlim(-0.03, 1.03)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(range(len(arms)), [f"{a} ({len(exp.scores[a]['sustained'])})" for a in arms], fontsize=8)
    axes[0].invert_yaxis()
    fig.suptitle(f"{exp.name}: one dot per finished seed (seeds in brackets; grey: fewer than "
                 f"{exp.protocol['seeds']})", fontsize=9)
    return fig


def readme(exp: Experiment, figure: Path | None = None) -> str:
    """The experiment's README.md text, made from its runs."""
    name, spec, p = exp.name, exp.spec, exp.protocol
    commits = sorted({r.commit for runs in exp.arms.values() for r in runs})
    out = [f"# {name}", "", f"**Question.** {spec['question']}", ""]
    if spec.get("tutorial"):
        out += [f"Taught in tutorial {spec['tutorial']}.", ""]
    if spec.get("regime"):
        out += [f"**Regime.** {spec['regime'].strip()}", ""]
    budgets = " / ".join(f"{b:,}" for b in sorted(set(exp.budgets.values()))) or "?"
    out += [f"**Protocol.** `{_metric_text(p)}` at a fixed budget ({budgets} env steps), every seed run to the "
            f"end; the sustained score is the mean of a run's last {p['last']} evaluations, shown beside the mean "
            f"over evaluations. Verdicts need >= {p['seeds']} finished seeds per arm; Welch's {p['level']:.0%} "
            f"interval and p, Holm-adjusted across the {len(exp.comparisons)} tests below (comparisons x the two "
            "endpoints). Runs cut short are listed and left out.", ""]
    out += ["## Arms", ""] + arm_table(exp) + [""]
    if exp.comparisons:
        out += ["## Comparisons", ""] + comparison_table(exp) + [""]
    if spec.get("instruments"):
        out += ["## Instruments", "", f"Each run's mean over its last {p['last']} evaluations, averaged over the "
                "arm's finished runs (per seed in brackets); tutorial 09 explains each column.", ""]
        out += instrument_table(exp) + [""]
    if exp.targets:
        out += ["## Targets", ""] + [f"- {target_text(t)}" for t in exp.targets] + [""]
    if exp.regime:
        out += ["## Where the baseline stands", "", regime_text(exp.regime) + ".", ""]
    if figure is not None:
        out += [f"![learning curves]({figure.name})", ""]
    if spec.get("notes"):
        out += ["## Notes", "", spec["notes"].strip(), ""]
    out += ["## Commands", "", "```bash"]
    for sname, sw in spec["sweeps"].items():
        if "spec" in sw:
            out.append(f"hrl-edu sweep experiments/{exp.folder.name}/{sw['spec']} --out {sw['runs']} --workers 2")
        elif "from" in sw:
            out.append(f"# {sname}: the runs of experiment {sw['from']} ({sw['runs']})")
        else:
            out.append(f"{sw['made_by']}    # {sname}: {sw['runs']}")
    out += [f"hrl-edu report --compare {exp.folder.name}      # this README, from the runs", "```", ""]
    out += [f"Runs made at commit(s) {', '.join(commits) or '-'}; this README written by "
            f"`hrl-edu report --compare {exp.folder.name}` at {_commit()} on {datetime.date.today().isoformat()}.", ""]
    return "\n".join(out)


def write_readme(exp: Experiment) -> Path:
    """Regenerate ``experiments/NAME/README.md`` (and its figure) from the runs."""
    fig = plot(exp)
    path = exp.folder / "README.md"
    path.write_text(readme(exp, fig))
    return path


def answer(exp: Experiment, row: dict) -> str:
    """One comparison's answer in words: the verdict on both endpoints, with the numbers."""
    both = [r for r in exp.comparisons if r["a"] == row["a"] and r["b"] == row["b"]]
    parts = []
    for r in both:
        v = r["verdict"] if r["verdict"] == "inconclusive" else f"**{r['verdict']}**"
        parts.append(f"{r['endpoint']} {_f(r['difference'], sign=True)} [{_f(r['lo'], sign=True)}, "
                     f"{_f(r['hi'], sign=True)}] {v}")
    return "; ".join(parts)


def index(names: list[str] | None = None) -> str:
    """experiments/README.md: every experiment's question, where it stands, and each comparison's answer."""
    names = names or experiment_names()
    out = ["# Experiments", "",
           "One folder per research question: `spec.yaml` (its sweeps, arms and protocol) and `README.md` (its "
           "tables and figure, made from the runs in `data/` by `hrl-edu report --compare NAME`). Every verdict "
           "follows one protocol (`hrl_edu/experiments.py`): a fixed budget with every seed run to the end, the "
           "sustained score (mean of a run's last 3 evaluations) beside the mean over evaluations, Welch's 95% "
           "interval, >= 5 finished seeds per arm and Holm's adjustment across each experiment's family of "
           "comparisons. `hrl-edu report --compare all` rewrites every README and this page.", "",
           "| experiment | question | tutorial | arms (finished / runs) | answers: a - b, endpoint, difference [Welch 95%] verdict (Holm) |",
           "| --- | --- | --- | --- | --- |"]
    for name in names:
        exp = load_experiment(name)
        arms = ", ".join(f"{a} {sum(r.counted for r in rs)}/{len(rs)}" for a, rs in exp.arms.items())
        seen, answers = set(), []
        for row in exp.comparisons:
            if (row["a"], row["b"]) in seen:
                continue
            seen.add((row["a"], row["b"]))
            answers.append(f"{row['a']} - {row['b']}: {answer(exp, row)}")
        answers += [target_text(t) for t in exp.targets]
        q = " ".join(exp.spec["question"].split())
        out.append(f"| [{name}]({name}/README.md) | {q} | {exp.spec.get('tutorial', '-')} | {arms} | "
                   f"{'<br>'.join(answers) or '-'} |")
    return "\n".join(out) + "\n"


def write_index() -> Path:
    """Rewrite experiments/README.md (:func:`index`); returns its path."""
    (EXPERIMENTS / "README.md").write_text(index())
    return EXPERIMENTS / "README.md"


def write_all() -> list[Path]:
    """Rewrite every experiment's README and the index; returns the files written."""
    paths = [write_readme(load_experiment(n)) for n in experiment_names()]
    return [*paths, write_index()]


def run(name: str | Path, workers: int | None = None, only: str | None = None, progress: bool = True) -> dict:
    """Train (or continue) an experiment's own sweeps into their data directories; returns manifests by sweep."""
    from hrl_edu import sweep

    spec, folder = read_spec(name)
    todo = {k: v for k, v in spec["sweeps"].items() if "spec" in v and (only is None or k == only)}
    if only is not None and not todo:
        raise ExperimentError(f"{name}: no sweep {only!r} of its own; its sweeps: "
                              f"{', '.join(k for k, v in spec['sweeps'].items() if 'spec' in v)}")
    return {k: sweep.run_sweep(folder / v["spec"], ROOT / v["runs"], workers=workers, progress=progress)
            for k, v in todo.items()}
