"""Every tutorial is a test: it runs top to bottom at the smoke budget within its time budget.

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
#: wall-clock budget per notebook at the smoke budget, seconds (default for unlisted ones)
BUDGET_S = {"00_setup_and_rendering.ipynb": 60}
DEFAULT_BUDGET_S = 120


def test_there_are_tutorials():
    assert TUTORIALS, "no notebooks found in tutorials/"


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.name)
def test_committed_without_outputs(path):
    nb = json.loads(path.read_text())
    dirty = [i for i, c in enumerate(nb["cells"]) if c["cell_type"] == "code" and (c.get("outputs") or c.get("execution_count"))]
    assert not dirty, f"{path.name}: cells {dirty} hold outputs; strip them (make strip)"


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.name)
def test_notebook_runs_at_smoke_budget(path, tmp_path, monkeypatch):
    monkeypatch.setenv("HRL_EDU_BUDGET", "smoke")
    monkeypatch.setenv("HRL_EDU_OUT", str(tmp_path))  # notebooks write runs and videos here
    nb = nbformat.read(path, as_version=4)
    budget = BUDGET_S.get(path.name, DEFAULT_BUDGET_S)
    client = NotebookClient(nb, timeout=budget, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    took = time.perf_counter() - start
    assert took < budget, f"{path.name} took {took:.0f} s, over its {budget} s budget"
    print(f"{path.name}: {took:.1f} s (budget {budget} s, HRL_EDU_BUDGET={os.environ['HRL_EDU_BUDGET']})")
