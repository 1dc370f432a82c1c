"""Every tutorial is a test: it runs top to bottom at the smoke budget.

Its time is a report, not an assert (a loaded machine is not a bug): the terminal summary of the run lists each
notebook's seconds against its budget (tests/conftest.py). A cell that runs for ``HANG_S`` is a hang and fails.

A notebook must be committed without outputs (learners open a clean page; diffs stay readable).
"""

import json
import os
import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

TUTORIALS = sorted((Path(__file__).resolve().parent.parent / "tutorials").glob("*.ipynb"))
#: the time a notebook should take at the smoke budget on a quiet machine, seconds (default for unlisted ones):
#: reported beside the measured time at the end of the run
BUDGET_S = {"00_setup_and_rendering.ipynb": 60}
DEFAULT_BUDGET_S = 120
#: a cell still running after this long is hung
HANG_S = 1800


def test_there_are_tutorials():
    assert TUTORIALS, "no notebooks found in tutorials/"


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.name)
def test_committed_without_outputs(path):
    nb = json.loads(path.read_text())
    dirty = [i for i, c in enumerate(nb["cells"]) if c["cell_type"] == "code" and (c.get("outputs") or c.get("execution_count"))]
    assert not dirty, f"{path.name}: cells {dirty} hold outputs; strip them (make strip)"


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.name)
def test_notebook_runs_at_smoke_budget(path, tmp_path, monkeypatch, record_property):
    monkeypatch.setenv("HRL_EDU_BUDGET", "smoke")
    monkeypatch.setenv("HRL_EDU_OUT", str(tmp_path))  # notebooks write runs and videos here
    nb = nbformat.read(path, as_version=4)
    budget = BUDGET_S.get(path.name, DEFAULT_BUDGET_S)
    client = NotebookClient(nb, timeout=HANG_S, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    took = time.perf_counter() - start
    record_property("notebook_seconds", (path.name, round(took, 1), budget))  # the terminal summary's report
    print(f"{path.name}: {took:.1f} s (budget {budget} s, HRL_EDU_BUDGET={os.environ['HRL_EDU_BUDGET']})")
