import os

# Tests run at the smoke budget unless told otherwise.
os.environ.setdefault("HRL_EDU_BUDGET", "smoke")
# TensorBoard event files only where a test asks for them (tests/test_train.py): they cost an import per process
os.environ.setdefault("HRL_EDU_TENSORBOARD", "0")
import torch

torch.set_num_threads(1)  # small nets: one thread is faster and steadier on 2 shared cores


import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

# No wall-clock limits in the tests: hypothesis's 200 ms deadline per example fails on a busy machine, not on a bug.
settings.register_profile("hrl-edu", deadline=None)
settings.load_profile("hrl-edu")


@pytest.fixture(scope="session")
def course_build(tmp_path_factory):
    """The assignments made from the tutorials (tools/assignments.py), built once for the coursework and site tests."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
    import assignments

    out = tmp_path_factory.mktemp("assignments")
    assignments.build(out, cell_timeout=10)
    return out


# `make test` runs the suite on two workers (pytest-xdist, `--dist loadgroup`). Tests that share a module-scoped
# fixture (a trained run, a JupyterLab server) stay on one worker so the fixture is built once; the coursework and
# site tests share the session's assignments build; test_resume's two tests of a family share its straight run.
# Everything else is spread test by test.
_GROUPS = {"test_coursework.py": "course", "test_docs.py": "course"}
_MODULE_GROUPED = {"test_browser.py", "test_chac.py", "test_sweep.py", "test_bad_states.py"}


def _group(item) -> str | None:
    name = item.path.name
    if name == "test_resume.py" and hasattr(item, "callspec") and "algo" in item.callspec.params:
        return f"resume-{item.callspec.params['algo']}"
    return _GROUPS.get(name) or (name if name in _MODULE_GROUPED else None)


def pytest_collection_modifyitems(config, items):
    for item in items:
        group = _group(item)
        if group:
            item.add_marker(pytest.mark.xdist_group(group))


# The notebooks' times (tests/test_notebooks.py records them): a report at the end of the run, never an assert.
_NOTEBOOK_TIMES: list[tuple[str, float, float]] = []


def pytest_runtest_logreport(report):
    if report.when == "call":
        _NOTEBOOK_TIMES.extend(v for k, v in report.user_properties if k == "notebook_seconds")


def pytest_terminal_summary(terminalreporter):
    if not _NOTEBOOK_TIMES:
        return
    terminalreporter.section("notebook times at the smoke budget (a report, not a test)")
    for name, took, budget in sorted(_NOTEBOOK_TIMES):
        note = "" if took <= budget else f"  over its {budget:g} s budget (a loaded machine, or a notebook that grew)"
        terminalreporter.write_line(f"{name:<40} {took:7.1f} s  (budget {budget:g} s){note}")
