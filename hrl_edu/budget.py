"""One knob for how much compute a tutorial or test spends: ``HRL_EDU_BUDGET``.

* ``smoke``: every cell runs, tiny sizes (CI; a whole tutorial in well under two minutes);
* ``standard``: what a learner runs on a laptop (a few minutes per training; a whole tutorial from half a minute to
  half an hour on a busy 2-core machine, as docs/instructor_guide.md lists);
* ``full``: the sizes behind the reference results in ``data/``.

A tutorial states its sizes in one place, visibly::

    steps = budget.pick(smoke=2_000, standard=50_000, full=200_000)
"""

from __future__ import annotations

import os

LEVELS = ("smoke", "standard", "full")
DEFAULT = "standard"


def current() -> str:
    """The active budget, from ``HRL_EDU_BUDGET`` (default ``standard``)."""
    value = os.environ.get("HRL_EDU_BUDGET", DEFAULT).strip().lower()
    if value not in LEVELS:
        raise ValueError(f"HRL_EDU_BUDGET={value!r} is not a budget; allowed: {', '.join(LEVELS)}")
    return value


def pick(smoke, standard, full=None, budget: str | None = None):
    """The value for the active budget (``full`` defaults to ``standard``)."""
    level = budget or current()
    if level not in LEVELS:
        raise ValueError(f"budget {level!r} unknown; allowed: {', '.join(LEVELS)}")
    return {"smoke": smoke, "standard": standard, "full": standard if full is None else full}[level]


def is_smoke() -> bool:
    return current() == "smoke"


def output_dir(*parts: str):
    """Where tutorials write runs and videos: ``$HRL_EDU_OUT`` (tests set it) or ``./runs``."""
    from pathlib import Path

    path = Path(os.environ.get("HRL_EDU_OUT", "runs")).joinpath(*parts)
    path.mkdir(parents=True, exist_ok=True)
    return path


def data_path(*parts: str):
    """A path inside the repository's ``data/`` (reference runs and checkpoints; see data/manifest.json)."""
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent / "data"
    path = root.joinpath(*parts)
    if not path.exists():
        raise FileNotFoundError(
            f"{path} does not exist: data/ ships with a clone of hrl-edu (regenerate with python tools/make_data.py)"
        )
    return path
