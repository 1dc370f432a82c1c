"""Learning curves with spread over seeds, and maps of the point-mass arenas.

A claim about learning is a curve over several seeds with its spread, never one run::

    plots.learning_curves({"SAC+HER": her_dirs, "SAC": flat_dirs})
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from hrl_edu.runs import read_metrics


def budget_of(run_dir: str | Path) -> Callable[[int], int]:
    """Map a run's env-step count to its scheduled evaluation point (its *budget*).

    ``floor(steps / eval_every) * eval_every``, and ``total_steps`` for the last evaluation (which may fall
    past it), from the run's config.json; the identity when the run has no such config.
    """
    import json

    path = Path(run_dir) / "config.json"
    cfg = json.loads(path.read_text()).get("train", {}) if path.exists() else {}
    every, total = cfg.get("eval_every"), cfg.get("total_steps")
    if not every or not total:
        return int
    return lambda s: int(total) if s >= total else int(every * (s // every))


def aligned(run_dirs: Sequence[str | Path], metric: str = "eval_success_rate", x: str = "env_steps"):
    """Stack one metric of several runs on their common ``x`` values.

    Evaluations happen at the first episode end past each scheduled point, so seeds of the same
    config evaluate at slightly different env steps (e.g. 45,107 vs 45,019). Each row is therefore
    placed at its scheduled budget (:func:`budget_of`). Budgets all runs share are kept; a run
    lacking the metric raises, naming it. Returns (budgets, array (runs, points)).
    """
    if not run_dirs:
        raise ValueError("no run directories given")
    series = []
    for d in run_dirs:
        rows = read_metrics(d)
        if not rows or metric not in rows[0]:
            have = sorted(rows[0]) if rows else []
            raise ValueError(f"{d}: metrics.csv has no column {metric!r}; columns: {have}")
        budget = budget_of(d) if x == "env_steps" else int
        series.append({budget(int(r[x])): r[metric] for r in rows})
    common = sorted(set.intersection(*(set(s) for s in series)))
    if not common:
        raise ValueError(f"the runs share no {x} values: were they evaluated on the same schedule?")
    return np.array(common), np.array([[s[c] for c in common] for s in series], dtype=float)


def sample_std(ys: np.ndarray) -> np.ndarray:
    """Sample standard deviation over seeds (axis 0, ddof=1), the one convention of the package's tables and
    bands; NaN with a single seed (the spread of one run is unknown, not zero)."""
    ys = np.asarray(ys, dtype=float)
    if len(ys) < 2:
        return np.full(ys.shape[1:], np.nan)
    return ys.std(0, ddof=1)


#: One colour per learner wherever it appears, so a curve keeps its colour from one tutorial to the next.
LABEL_COLOURS = {"SAC": "tab:blue", "DDPG": "tab:orange", "SAC + HER": "tab:green", "DDPG + HER": "tab:red"}


def learning_curves(
    groups: Mapping[str, Sequence[str | Path]],
    metric: str = "eval_success_rate",
    ax=None,
    spread: str = "std",
    title: str | None = None,
    colours: Mapping[str, str] | None = None,
):
    """Mean over seeds with a shaded band (``std``: one sample standard deviation, ddof=1; or ``minmax``) for each
    labelled group of runs, or (``seeds``) the mean with every seed's own curve drawn thin, which keeps groups whose
    bands would overlap apart. A group of one run has no std band. The legend sits outside the axes, to the right,
    so it never covers a curve.

    A label found in ``colours`` (or else in :data:`LABEL_COLOURS`) gets that colour; others take the next of
    matplotlib's cycle.
    """
    import matplotlib.pyplot as plt

    if spread not in ("std", "minmax", "seeds"):
        raise ValueError(f"spread must be 'std', 'minmax' or 'seeds'; got {spread!r}")
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3.5))
    for label, dirs in groups.items():
        xs, ys = aligned(dirs, metric)
        mean = ys.mean(0)
        sd = sample_std(ys)
        lo, hi = (mean - sd, mean + sd) if spread == "std" else (ys.min(0), ys.max(0))
        if metric.endswith("success_rate"):  # a rate's band stays inside [0, 1]
            lo, hi = np.clip(lo, 0, 1), np.clip(hi, 0, 1)
        colour = (colours or {}).get(label, LABEL_COLOURS.get(label))
        (line,) = ax.plot(xs, mean, lw=2, label=f"{label} (n={len(dirs)})", **({"color": colour} if colour else {}))
        if spread == "seeds":
            for y in ys:
                ax.plot(xs, y, color=line.get_color(), lw=0.7, alpha=0.45)
        else:
            ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2)
    ax.set_xlabel("env steps")
    ylabel = metric.replace("_", " ")
    if metric.endswith("success_rate"):
        ylabel += " (share of episodes)"
    ax.set_ylabel(ylabel)
    if metric.endswith("success_rate"):
        ax.set_ylim(-0.03, 1.03)
    ax.grid(alpha=0.3)
    what = {"std": "line: mean; band: ± 1 std over seeds", "minmax": "line: mean; band: min-max over seeds",
            "seeds": "thick: mean; thin: each seed"}[spread]
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title=what, title_fontsize=7, frameon=False)
    if title:
        ax.set_title(title)
    return ax


def final_table(groups: Mapping[str, Sequence[str | Path]], metric: str = "eval_success_rate") -> list[dict]:
    """Last value of ``metric`` per group: mean, std (ddof=1; NaN for one run), min, max and n (for a printed
    summary)."""
    out = []
    for label, dirs in groups.items():
        _, ys = aligned(dirs, metric)
        last = ys[:, -1]
        out.append({"group": label, "mean": float(last.mean()), "std": float(sample_std(last)),
                    "min": float(last.min()), "max": float(last.max()), "n": len(dirs)})
    return out


def wall_boxes(env) -> list[tuple[float, float, float, float]]:
    """An env's walls seen from above: every box geom of its MuJoCo model, as (cx, cy, hx, hy)
    (the input of :func:`hrl_edu.trace.walk_summary`'s ``walls``)."""
    import mujoco

    m = env.unwrapped.model
    return [(float(m.geom_pos[i][0]), float(m.geom_pos[i][1]), float(m.geom_size[i][0]), float(m.geom_size[i][1]))
            for i in range(m.ngeom) if int(m.geom_type[i]) == int(mujoco.mjtGeom.mjGEOM_BOX)]


def arena(env, ax=None):
    """Draw an env's walls (:func:`wall_boxes`) seen from above; returns the axes. A point-mass env's axes end at
    its ``arena`` half-size, others at the walls' extent."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    if ax is None:
        _, ax = plt.subplots(figsize=(4, 4))
    boxes = wall_boxes(env)
    for x, y, hx, hy in boxes:
        ax.add_patch(Rectangle((x - hx, y - hy), 2 * hx, 2 * hy, color="0.25"))
    half = getattr(env.unwrapped, "arena", None)
    lim = float(half) + 0.2 if half is not None else max(max(abs(x) + hx, abs(y) + hy) for x, y, hx, hy in boxes)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    if not ax.get_xlabel():
        ax.set_xlabel("x (m)")
    if not ax.get_ylabel():
        ax.set_ylabel("y (m)")
    return ax


def small_multiples(n: int, ncols: int = 3, panel=(3.2, 2.4), sharey: bool = True, title: str | None = None):
    """A grid of ``n`` small panels (one per seed, say) in a constrained-layout figure, unused panels hidden:
    ``fig, axes = small_multiples(5)``; ``axes`` is flat, of length ``n``. For curves whose bands would overlap
    into one smear when drawn on one axes."""
    import matplotlib.pyplot as plt

    if n < 1:
        raise ValueError(f"small_multiples needs at least one panel; got n={n}")
    ncols = max(1, min(int(ncols), n))
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(panel[0] * ncols, panel[1] * nrows + (0.4 if title else 0)),
                             sharex=True, sharey=sharey, squeeze=False, constrained_layout=True)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig, list(axes.flat[:n])
