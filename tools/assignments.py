"""Build the course's assignments from the tutorials with nbgrader: ``python tools/assignments.py [--out build/assignments]``.

The tutorials are the *source* (instructor) notebooks: every exercise's answer sits between nbgrader's
``### BEGIN SOLUTION`` / ``### END SOLUTION`` markers in a cell marked as a solution, and its grade cell holds the
visible check plus the graded ``assert`` between ``### BEGIN HIDDEN TESTS`` / ``### END HIDDEN TESTS``.
``nbgrader generate_assignment`` turns each into the student version (answers replaced by stubs that raise
``NotImplementedError``, hidden tests removed, grade cells locked). This writes::

    OUT/student/NN_name.ipynb       what students get
    OUT/instructor/NN_name.ipynb    the source, with the answers and the hidden tests
    OUT/course/                     the nbgrader course directory (source, release, gradebook.db) that
                                    tools/grade.py grades against

Only notebooks with at least one exercise are built (all eleven tutorials have some).

``--work DIR`` (what ``make lab`` uses) also copies each student notebook to DIR unless DIR already has it, so a
student's own work there is never overwritten (delete a notebook to get a fresh copy).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TUTORIALS = ROOT / "tutorials"

CONFIG = """\
# nbgrader configuration of the hrl-edu course (written by tools/assignments.py)
c = get_config()  # noqa: F821
c.CourseDirectory.course_id = "hrl-edu"
c.CourseDirectory.root = {root!r}
c.CourseDirectory.db_assignments = {assignments!r}
# grading: a cell that runs longer than this is interrupted and the notebook goes on (infinite loops)
c.Execute.timeout = {cell_timeout}
# grading: grade cells a student deleted are put back (scored from the source's tests)
c.OverwriteCells.add_missing_cells = True
# the student version: the answer's place holds a stub that raises, as the checkers expect
c.ClearSolutions.code_stub = {{"python": "# YOUR CODE HERE\\nraise NotImplementedError()"}}
"""


def nbgrader_cells(path: Path) -> list[dict]:
    """The nbgrader metadata of every marked cell of a notebook."""
    nb = json.loads(path.read_text())
    return [c["metadata"]["nbgrader"] for c in nb["cells"] if "nbgrader" in c.get("metadata", {})]


def tutorials_with_exercises() -> list[Path]:
    return [p for p in sorted(TUTORIALS.glob("[0-9][0-9]_*.ipynb")) if any(m.get("grade") for m in nbgrader_cells(p))]


def nbgrader_bin() -> str:
    exe = Path(sys.executable).with_name("nbgrader")
    if not exe.exists():
        raise SystemExit(f"nbgrader is not installed next to {sys.executable}: pip install -e '.[dev]' (or make)")
    return str(exe)


def tool_env(**extra) -> dict:
    """The environment for nbgrader's subprocesses: it calls ``alembic`` from this Python's bin folder."""
    env = dict(os.environ, **extra)
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    return env


def write_config(course: Path, names: list[str], cell_timeout: int) -> None:
    course.mkdir(parents=True, exist_ok=True)
    (course / "nbgrader_config.py").write_text(
        CONFIG.format(root=str(course), assignments=[{"name": n} for n in names], cell_timeout=int(cell_timeout))
    )


def nbgrader_api(course: Path):
    """nbgrader's Python API on ``course`` with its ``nbgrader_config.py`` (one process for every assignment)."""
    from nbgrader.apps import NbGraderAPI
    from nbgrader.coursedir import CourseDirectory
    from traitlets.config.loader import PyFileConfigLoader

    os.environ.update(PATH=tool_env()["PATH"])  # nbgrader runs `alembic` from this Python's bin folder
    config = PyFileConfigLoader("nbgrader_config.py", path=str(course)).load_config()
    return NbGraderAPI(coursedir=CourseDirectory(config=config), config=config)


def build(out: Path, cell_timeout: int = 300, quiet: bool = True) -> dict[str, Path]:
    """Write the student and instructor notebooks and the nbgrader course under ``out``; returns ``{name: student path}``."""
    out = Path(out).resolve()
    paths = tutorials_with_exercises()
    if not paths:
        raise SystemExit(f"no tutorial in {TUTORIALS} has nbgrader grade cells")
    for sub in ("student", "instructor", "course"):
        shutil.rmtree(out / sub, ignore_errors=True)
    course = out / "course"
    names = [p.stem for p in paths]
    write_config(course, names, cell_timeout)
    api = nbgrader_api(course)
    built = {}
    for path in paths:
        src = course / "source" / path.stem
        src.mkdir(parents=True)
        shutil.copy(path, src / path.name)
        result = api.generate_assignment(path.stem, force=True)
        if not result["success"]:
            raise SystemExit(f"nbgrader generate_assignment {path.stem} failed:\n{result.get('log', '')}\n{result.get('error', '')}")
        for sub, made in (("student", course / "release" / path.stem / path.name), ("instructor", path)):
            (out / sub).mkdir(parents=True, exist_ok=True)
            shutil.copy(made, out / sub / path.name)
        built[path.stem] = out / "student" / path.name
        if not quiet:
            print(f"{path.stem}: {sum(1 for m in nbgrader_cells(path) if m.get('grade'))} graded exercises", flush=True)
    return built


def copy_new(built: dict[str, Path], work: Path) -> list[Path]:
    """Copy the student notebooks in ``built`` to ``work``, skipping any that is already there; returns the copied."""
    work.mkdir(parents=True, exist_ok=True)
    copied = []
    for student in built.values():
        target = work / student.name
        if not target.exists():
            shutil.copy(student, target)
            copied.append(target)
    return copied


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "assignments", help="build folder (default build/assignments)")
    ap.add_argument("--cell-timeout", type=int, default=int(os.environ.get("HRL_EDU_CELL_TIMEOUT", 300)),
                    help="seconds a cell may run when grading (default 300)")
    ap.add_argument("--work", type=Path, default=None,
                    help="also copy the student notebooks to this folder, keeping any already there (make lab)")
    args = ap.parse_args(argv)
    built = build(args.out, args.cell_timeout, quiet=False)
    print(f"{len(built)} assignments: students' notebooks in {args.out / 'student'}, instructor's in "
          f"{args.out / 'instructor'}, nbgrader course in {args.out / 'course'}")
    if args.work is not None:
        copied = copy_new(built, args.work)
        print(f"{args.work}: {len(copied)} new student notebooks, {len(built) - len(copied)} kept as they were")
    return 0


if __name__ == "__main__":
    sys.exit(main())
