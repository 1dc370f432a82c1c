"""Summaries of many runs: statistics over seeds per config and budget, curves, steps to a threshold.

    hrl-edu report DIR [--out DIR] [--metric eval_success_rate ...] [--threshold 0.9] [--n-boot 10000]

``DIR`` is a sweep directory (``hrl-edu sweep``) or any directory holding run directories (searched
recursively; a run directory is one with a ``metrics.csv``). Runs are grouped by their config: everything in
``config.json`` but the seed (and the bookkeeping: commit, version, command). A sweep's ``manifest.json``, when
there, leaves out the runs it does not list as ``done``. Written to ``--out`` (default ``DIR``)::

    report.csv              per group, metric and budget (env steps): n seeds, mean, std (ddof=1),
                            and a seeded 95% bootstrap interval of the mean (ci_low, ci_high)
    steps_to_threshold.csv  per run: the first env_steps with eval_success_rate >= threshold (NaN: never)
    curves_<metric>.png     learning curves, mean over seeds with a +-std band (and .svg)

Runs of a group are aligned on their evaluation env steps. When those differ between seeds (episodes that
end early, so evaluations fall at different episode ends) each row is put at its *budget*, the evaluation point
it was made for: ``eval_every * floor(env_steps / eval_every)``, and ``total_steps`` for the last row.

The statistics are plain functions, for notebooks and tests::

    bootstrap_ci([0.8, 0.9, 1.0], n_boot=10_000, seed=0)   # (low, high) of the mean
    steps_to_threshold([500, 1000, 1500], [0.2, 0.95, 1.0], 0.9)   # 1000
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

DEFAULT_METRICS = ("eval_success_rate", "eval_return")
#: fewest seeds per group for a verdict other than "inconclusive" (a claim needs >= 5 seeds)
MIN_SEEDS = 5
#: config.json keys that are bookkeeping, not config
_META = ("hrl_edu_version", "commit", "command")

# -------------------------------------------------------------------------------------------------
# Statistics (pure)
# -------------------------------------------------------------------------------------------------


def bootstrap_ci(values: Sequence[float], n_boot: int = 10_000, seed: int = 0, level: float = 0.95) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean: resample ``values`` with replacement ``n_boot`` times.

    Seeded, so the same values give the same interval. NaNs are dropped; fewer than two values give
    ``(nan, nan)`` (one seed says nothing about the spread).
    """
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1); got {level}")
    if n_boot < 1:
        raise ValueError(f"n_boot must be >= 1; got {n_boot}")
    x = np.asarray(values, dtype=float).ravel()
    x = x[~np.isnan(x)]
    if len(x) < 2:
        return float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, len(x), size=(n_boot, len(x)))].mean(axis=1)
    alpha = (1 - level) / 2
    lo, hi = np.quantile(means, [alpha, 1 - alpha])
    return float(lo), float(hi)


def _two_groups(a, b, level: float) -> tuple[np.ndarray, np.ndarray]:
    """The non-NaN values of two groups as float arrays, after checking ``level``."""
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1); got {level}")
    x, y = (np.asarray(v, dtype=float).ravel() for v in (a, b))
    return x[~np.isnan(x)], y[~np.isnan(y)]


def bootstrap_diff_ci(a: Sequence[float], b: Sequence[float], n_boot: int = 10_000, seed: int = 0,
                      level: float = 0.95) -> tuple[float, float]:
    """Percentile bootstrap interval of ``mean(a) - mean(b)`` for two independent groups (e.g. seeds of two
    variants): each group resampled with replacement on its own. Fewer than two values in a group: (nan, nan).

    With 3 seeds per group the interval is optimistic (few distinct resamples); read it beside the values.
    """
    x, y = _two_groups(a, b, level)
    if len(x) < 2 or len(y) < 2:
        return float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    diff = (x[rng.integers(0, len(x), (n_boot, len(x)))].mean(1) - y[rng.integers(0, len(y), (n_boot, len(y)))].mean(1))
    alpha = (1 - level) / 2
    lo, hi = np.quantile(diff, [alpha, 1 - alpha])
    return float(lo), float(hi)


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the regularised incomplete beta function (modified Lentz), for t_cdf."""
    tiny, qab, qap, qam = 1e-300, a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        for num in (m * (b - m) * x / ((qam + m2) * (a + m2)), -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-14:
            break
    return h


def t_cdf(t: float, df: float) -> float:
    """Student's t distribution function, through the regularised incomplete beta I_x(df/2, 1/2), x = df/(df+t^2).

    >>> round(t_cdf(0.0, 3), 6), round(t_cdf(2.353363, 3), 4)
    (0.5, 0.95)
    """
    if df <= 0:
        raise ValueError(f"df must be > 0; got {df}")
    x = df / (df + t * t)
    a, b = df / 2.0, 0.5
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)) if x < 1 else 0.0
    ibeta = front * _betacf(a, b, x) / a if x < (a + 1) / (a + b + 2) else 1.0 - front * _betacf(b, a, 1 - x) / b
    return 1.0 - 0.5 * ibeta if t > 0 else 0.5 * ibeta


def t_quantile(p: float, df: float) -> float:
    """The p-quantile of Student's t with ``df`` degrees of freedom (bisection on :func:`t_cdf`)."""
    if not 0 < p < 1:
        raise ValueError(f"p must be in (0, 1); got {p}")
    lo, hi = -1e3, 1e3
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if t_cdf(mid, df) < p else (lo, mid)
    return (lo + hi) / 2


def welch_diff_ci(a: Sequence[float], b: Sequence[float], level: float = 0.95) -> tuple[float, float]:
    r"""Welch's t interval of ``mean(a) - mean(b)`` for two independent groups with unequal variances.

    .. math::

        \bar a - \bar b \pm t_{1-\alpha/2,\,\nu}\,\sqrt{s_a^2/n_a + s_b^2/n_b},\qquad
        \nu = \frac{(s_a^2/n_a + s_b^2/n_b)^2}{\frac{(s_a^2/n_a)^2}{n_a-1} + \frac{(s_b^2/n_b)^2}{n_b-1}}

    Unlike a percentile bootstrap it keeps its nominal coverage with few seeds when the values are near normal
    (``tests/test_stats_coverage.py`` measures both on synthetic data). Fewer than two values in a group:
    (nan, nan); both groups constant: (d, d).
    """
    x, y = _two_groups(a, b, level)
    if len(x) < 2 or len(y) < 2:
        return float("nan"), float("nan")
    d = float(x.mean() - y.mean())
    va, vb = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    se2 = va + vb
    if se2 == 0:
        return d, d
    nu = se2**2 / ((va**2 / (len(x) - 1) if va else 0.0) + (vb**2 / (len(y) - 1) if vb else 0.0))
    half = t_quantile(1 - (1 - level) / 2, nu) * math.sqrt(se2)
    return d - half, d + half


def verdict(interval: tuple[float, float], better: str = "better", worse: str = "worse", n: int | None = None,
            min_seeds: int = MIN_SEEDS) -> str:
    """``better`` if the interval of a difference lies above 0, ``worse`` if below, else ``"inconclusive"``; also
    ``"inconclusive"`` when ``n`` (the smaller group's number of seeds) is given and below ``min_seeds``."""
    lo, hi = interval
    if n is not None and n < min_seeds:
        return "inconclusive"
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return "inconclusive"
    if lo > 0:
        return better
    if hi < 0:
        return worse
    return "inconclusive"


def compare(a: Sequence[float], b: Sequence[float], better: str = "better", worse: str = "worse",
            level: float = 0.95, min_seeds: int = MIN_SEEDS) -> dict:
    """One research question's answer: ``mean(a) - mean(b)`` over seeds, Welch's interval and the verdict.

    The verdict is ``better`` / ``worse`` only when the interval excludes 0 *and* each group has at least
    ``min_seeds`` values; otherwise ``"inconclusive"``. Returns ``difference, lo, hi, n_a, n_b, verdict``."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    lo, hi = welch_diff_ci(x, y, level)
    d = float(x.mean() - y.mean()) if len(x) and len(y) else float("nan")
    return {"difference": d, "lo": lo, "hi": hi, "n_a": len(x), "n_b": len(y),
            "verdict": verdict((lo, hi), better, worse, n=min(len(x), len(y)), min_seeds=min_seeds)}


def run_scores(run_dirs: Sequence[str | Path], metric: str = "eval_success_rate") -> dict[str, np.ndarray]:
    """Per run: ``final`` (the last evaluation's ``metric``) and ``mean`` (its mean over the run's evaluations, an
    area under the curve that also credits learning sooner), in the order of ``run_dirs``."""
    from hrl_edu.train import read_metrics

    finals, means = [], []
    for d in run_dirs:
        rows = read_metrics(d)
        if not rows or metric not in rows[0]:
            raise ValueError(f"{d}: metrics.csv has no {metric!r} values")
        v = np.array([r[metric] for r in rows], dtype=float)
        finals.append(v[-1])
        means.append(v.mean())
    return {"final": np.array(finals), "mean": np.array(means)}


def steps_to_threshold(xs: Sequence[float], ys: Sequence[float], thr: float = 0.9) -> float:
    """The first ``xs[i]`` with ``ys[i] >= thr`` (xs in increasing order); NaN if ``ys`` never gets there."""
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    if xs.shape != ys.shape or xs.ndim != 1:
        raise ValueError(f"xs and ys must be 1-D of the same length; got shapes {xs.shape} and {ys.shape}")
    if len(xs) > 1 and np.any(np.diff(xs) <= 0):
        raise ValueError("xs must be strictly increasing")
    hit = np.nonzero(ys >= thr)[0]
    return float(xs[hit[0]]) if len(hit) else float("nan")


def censored_median(values: Sequence[float]) -> float:
    """Median of steps-to-threshold where NaN means *never* (ranked last): NaN when half or more never got there."""
    x = np.asarray(values, dtype=float)
    if len(x) == 0:
        return float("nan")
    m = np.median(np.where(np.isnan(x), np.inf, x))
    return float(m) if np.isfinite(m) else float("nan")


def describe(values: Sequence[float], n_boot: int = 10_000, seed: int = 0, level: float = 0.95) -> dict:
    """n, mean, std (ddof=1), ci_low, ci_high of the non-NaN values."""
    x = np.asarray(values, dtype=float).ravel()
    x = x[~np.isnan(x)]
    lo, hi = bootstrap_ci(x, n_boot, seed, level)
    return {
        "n": len(x),
        "mean": float(x.mean()) if len(x) else float("nan"),
        "std": float(x.std(ddof=1)) if len(x) > 1 else float("nan"),
        "ci_low": lo,
        "ci_high": hi,
    }


# -------------------------------------------------------------------------------------------------
# Finding and grouping runs
# -------------------------------------------------------------------------------------------------


def find_runs(root: str | Path) -> list[Path]:
    """Run directories (with a metrics.csv) in ``root`` (or ``root`` itself), minus a sweep's unfinished runs."""
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"{root} is not a directory")
    if (root / "metrics.csv").exists():
        return [root]
    runs = sorted(p.parent for p in root.rglob("metrics.csv"))
    manifest = root / "manifest.json"
    if manifest.exists():
        try:
            status = {r["name"]: r["status"] for r in json.loads(manifest.read_text())["runs"]}
        except (json.JSONDecodeError, KeyError, TypeError):
            status = {}
        runs = [r for r in runs if status.get(str(r.relative_to(root)), "done") == "done"]
    if not runs:
        raise FileNotFoundError(f"{root} holds no run directories (directories with a metrics.csv)")
    return runs


def _run_config(run_dir: Path) -> tuple[dict, int | None]:
    """(the config that defines a group, the seed) of a run directory."""
    path = run_dir / "config.json"
    if not path.exists():  # metrics only: group by the name without its _s<seed> suffix
        m = re.fullmatch(r"(.*)_s(\d+)", run_dir.name)
        return ({"name": m.group(1)}, int(m.group(2))) if m else ({"name": run_dir.name}, None)
    data = json.loads(path.read_text())
    key = {k: v for k, v in data.items() if k not in _META}
    train = dict(key.get("train", {}))
    seed = train.pop("seed", None)
    key["train"] = train
    return key, seed


def _flatten(d: dict, prefix: str = "") -> dict[str, object]:
    out = {}
    for k, v in d.items():
        path = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(_flatten(v, path + "."))
        else:
            out[path] = v
    return out


def _fmt(v) -> str:
    if isinstance(v, list):
        return ",".join(_fmt(x) for x in v)
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def group_runs(run_dirs: Sequence[str | Path]) -> dict[str, list[Path]]:
    """Runs grouped by config (all but the seed), each group labelled by what tells it from the others."""
    configs, seeds, order = {}, {}, []
    for d in map(Path, run_dirs):
        key, seed = _run_config(d)
        text = json.dumps(key, sort_keys=True)
        if text not in configs:
            configs[text] = (key, [])
            order.append(text)
        configs[text][1].append(d)
        seeds[d] = seed
    flat = {t: _flatten(configs[t][0]) for t in order}
    paths = sorted({p for f in flat.values() for p in f}, key=lambda p: (p != "train.algo", p))
    differ = []
    for p in paths:
        if len({json.dumps(f.get(p), sort_keys=True) for f in flat.values()}) == 1:
            continue
        if p.startswith("sections.") and p.count(".") >= 2:
            section = p.split(".", 2)[1]  # a section some algorithms lack: told apart by the algorithm already
            have = [f[p] for f in flat.values() if p in f]
            if not all(any(q.startswith(f"sections.{section}.") for q in f) for f in flat.values()) and (
                len({json.dumps(v, sort_keys=True) for v in have}) == 1  # differs only by being absent
            ):
                continue
        differ.append(p)
    short = {}
    for p in differ:
        last = p.rsplit(".", 1)[-1]
        short[p] = last if sum(q.rsplit(".", 1)[-1] == last for q in differ) == 1 else p.removeprefix("sections.")
    groups: dict[str, list[Path]] = {}
    for t in order:
        f = flat[t]
        if differ:
            label = ", ".join(f"{short[p]}={_fmt(f[p])}" for p in differ if p in f)  # absent fields say nothing
        else:
            label = " ".join(str(f[p]).split("/")[-1] for p in ("train.algo", "train.env_id") if p in f) or "runs"
        if label in groups:  # different configs that print alike
            label = f"{label} #{sum(g.startswith(label) for g in groups) + 1}"
        groups[label] = sorted(configs[t][1], key=lambda d: (seeds[d] is None, seeds[d] or 0, d.name))
    return groups


# -------------------------------------------------------------------------------------------------
# Alignment
# -------------------------------------------------------------------------------------------------


def _read(run_dir: Path) -> list[dict]:
    from hrl_edu.train import read_metrics

    return read_metrics(run_dir)


def align(run_dirs: Sequence[str | Path], metric: str = "eval_success_rate") -> tuple[np.ndarray, np.ndarray, bool]:
    """``(budgets, values (runs, points), exact)`` of one metric: :func:`hrl_edu.plots.aligned`, plus
    ``exact`` = whether the runs evaluated at the very same env steps (no row had to be moved to its budget)."""
    from hrl_edu.plots import aligned

    xs, ys = aligned(run_dirs, metric)
    steps = [{int(r["env_steps"]) for r in _read(Path(d))} for d in run_dirs]
    return xs, ys, all(set(map(int, xs)) <= s for s in steps)


# -------------------------------------------------------------------------------------------------
# The report
# -------------------------------------------------------------------------------------------------


def report(
    root: str | Path,
    out: str | Path | None = None,
    metrics: Sequence[str] = DEFAULT_METRICS,
    threshold: float = 0.9,
    threshold_metric: str = "eval_success_rate",
    n_boot: int = 10_000,
    seed: int = 0,
    level: float = 0.95,
    plots: bool = True,
) -> dict:
    """Write report.csv, steps_to_threshold.csv and the curves for the runs under ``root``; returns the tables.

    Returns ``{"groups": {label: [run dirs]}, "rows": report rows, "thresholds": per-run rows,
    "summary": per-group rows, "files": [paths written]}``.
    """
    if threshold_metric.endswith("success_rate") and not 0.0 <= threshold <= 1.0:
        raise ValueError(f"threshold must be in [0, 1] ({threshold_metric} is a rate); got {threshold}")
    root = Path(root)
    out = Path(out) if out is not None else root
    out.mkdir(parents=True, exist_ok=True)
    groups = group_runs(find_runs(root))
    if metrics is DEFAULT_METRICS:  # the defaults the runs have; a metric asked for by name must be there
        available = set(_read(next(iter(groups.values()))[0])[0])
        metrics = [m for m in metrics if m in available] or list(metrics)
    metrics = list(metrics)

    rows = []
    finals: dict[str, dict] = {}
    for label, dirs in groups.items():
        for metric in metrics:
            xs, ys, _ = align(dirs, metric)
            for j, x in enumerate(xs):
                rows.append({"group": label, "metric": metric, "env_steps": int(x),
                             **describe(ys[:, j], n_boot, seed, level)})
            finals.setdefault(label, {})[metric] = rows[-1]

    thresholds, summary = [], []
    for label, dirs in groups.items():
        per_seed = []
        for d in dirs:
            run_rows = _read(d)
            if run_rows and threshold_metric in run_rows[0]:
                steps = steps_to_threshold([r["env_steps"] for r in run_rows], [r[threshold_metric] for r in run_rows], threshold)
            else:
                steps = float("nan")
            per_seed.append(steps)
            thresholds.append({"group": label, "run": str(d.relative_to(root)) if d != root else d.name,
                               "seed": _run_config(d)[1], "metric": threshold_metric, "threshold": threshold,
                               "env_steps": steps if math.isnan(steps) else int(steps)})
        reached = [s for s in per_seed if not math.isnan(s)]
        final = finals[label].get(metrics[0], {})
        summary.append({
            "group": label, "n": len(dirs), "metric": metrics[0], "env_steps": final.get("env_steps"),
            "mean": final.get("mean"), "std": final.get("std"), "ci_low": final.get("ci_low"),
            "ci_high": final.get("ci_high"), "reached": len(reached),
            "median_steps_to_threshold": censored_median(per_seed),
        })

    files = [out / "report.csv", out / "steps_to_threshold.csv"]
    _write_csv(files[0], rows, ["group", "metric", "env_steps", "n", "mean", "std", "ci_low", "ci_high"])
    _write_csv(files[1], thresholds, ["group", "run", "seed", "metric", "threshold", "env_steps"])
    if plots:
        for metric in metrics:
            files += _plot(groups, metric, out / f"curves_{metric}")
    return {"groups": groups, "rows": rows, "thresholds": thresholds, "summary": summary, "files": files}


def _write_csv(path: Path, rows: list[dict], cols: list[str]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if isinstance(r[k], float) and math.isnan(r[k]) else r[k]) for k in cols})


def _plot(groups: dict[str, list[Path]], metric: str, stem: Path) -> list[Path]:
    import matplotlib.pyplot as plt

    from hrl_edu import plots

    fig, ax = plt.subplots(figsize=(7, 4))
    plots.learning_curves(groups, metric, ax=ax, spread="std")
    fig.tight_layout()
    paths = [stem.with_suffix(".png"), stem.with_suffix(".svg")]
    for p in paths:
        fig.savefig(p, dpi=120)
    plt.close(fig)
    return paths


def format_summary(result: dict, threshold: float) -> str:
    """The per-group summary as an aligned text table (what ``hrl-edu report`` prints)."""
    lines = []
    summary = result["summary"]
    if not summary:
        return ""
    metric = summary[0]["metric"]
    width = max(len(s["group"]) for s in summary)
    lines.append(f"{'group':<{width}}  n  final {metric} mean +- std [95% CI]        steps to {threshold:g} (median, reached)")
    for s in summary:
        ci = "[n<2]" if _missing(s["ci_low"]) else f"[{s['ci_low']:.3f}, {s['ci_high']:.3f}]"
        std = "-" if _missing(s["std"]) else f"{s['std']:.3f}"
        med = s["median_steps_to_threshold"]
        med = "never" if _missing(med) else f"{med:.0f}"
        lines.append(f"{s['group']:<{width}}  {s['n']}  {s['mean']:.3f} +- {std} {ci} at {s['env_steps']} steps"
                     f"    {med} ({s['reached']}/{s['n']})")
    return "\n".join(lines)


def _missing(x) -> bool:
    return x is None or (isinstance(x, float) and math.isnan(x))
