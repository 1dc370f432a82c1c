import os

# Tests run at the smoke budget unless told otherwise.
os.environ.setdefault("HRL_EDU_BUDGET", "smoke")
# TensorBoard event files only where a test asks for them (tests/test_train.py): they cost an import per process
os.environ.setdefault("HRL_EDU_TENSORBOARD", "0")
import torch

torch.set_num_threads(1)  # small nets: one thread is faster and steadier on 2 shared cores


import pytest  # noqa: E402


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
