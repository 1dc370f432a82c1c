"""Grade a folder of submissions with nbgrader: ``python tools/grade.py SUBMISSIONS [--out build/grades]``.

``SUBMISSIONS`` holds one folder per student, each with the student's notebooks under their assignment names::

    SUBMISSIONS/alice/01_goal_conditioned_rl.ipynb
    SUBMISSIONS/alice/02_hindsight_experience_replay.ipynb
    SUBMISSIONS/bob/01_goal_conditioned_rl.ipynb

Every notebook is executed by ``nbgrader autograde`` in a fresh kernel at the smoke budget (the exercises do not
depend on it; ``--budget`` changes it): the grade cells are restored from the source first (a student cannot edit
the tests, and deleted ones are put back), a cell running past ``--cell-timeout`` is interrupted and the rest still
runs, and the whole notebook is stopped after ``--timeout`` seconds. A notebook that cannot be graded at all (not a
notebook, an unknown name, a timeout) scores 0 on each of its exercises, with the reason as feedback; the others are
graded as usual. It writes::

    OUT/grades.csv                           one row per student, notebook and exercise: score, max_score, feedback
    OUT/feedback/STUDENT/NOTEBOOK.html       nbgrader's feedback: the graded notebook with scores and outputs
    OUT/feedback/STUDENT/summary.md          each exercise's score and the checker's message
    OUT/course/                              the nbgrader course the grading ran in (gradebook.db, autograded/)

The course is made from the tutorials by tools/assignments.py (``--course`` reuses a built one).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import assignments  # noqa: E402

ROOT = assignments.ROOT
STUDENT_ID = re.compile(r"^[A-Za-z0-9_.-]+$")
FIELDS = ["student", "notebook", "exercise", "score", "max_score", "feedback"]


def exercises_of(source: Path) -> list[tuple[str, float]]:
    """(grade_id, points) of every graded cell of a source notebook, in order."""
    return [(m["grade_id"], float(m.get("points", 0))) for m in assignments.nbgrader_cells(source) if m.get("grade")]


def _run(cmd, cwd, env, timeout):
    """Run ``cmd`` in its own process group; on timeout kill the group (kernels included). Returns (code, output)."""
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        return proc.returncode, out
    except subprocess.TimeoutExpired:
        doomed = _descendants(proc.pid)   # kernels start sessions of their own: find them before the group goes
        os.killpg(proc.pid, signal.SIGKILL)
        for pid in doomed:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        out, _ = proc.communicate()
        return None, out


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (Linux /proc; elsewhere none are found and only the group is killed)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def _errors(cell) -> list[str]:
    names = [o.get("ename") for o in cell.get("outputs", []) if o.get("output_type") == "error"]
    if "CellTimeoutError" in names:   # nbgrader's record of a cell it interrupted (with the KeyboardInterrupt it sent)
        return ["CellTimeoutError: it ran past the cell time limit and was stopped"]
    return [f"{o.get('ename')}: {o.get('evalue')}" for o in cell.get("outputs", []) if o.get("output_type") == "error"]


def _cell_messages(notebook: Path) -> dict[str, str]:
    """grade_id -> what the grade cell printed or raised, from an autograded notebook, after what the answer cells
    since the previous grade cell raised (e.g. a missing import, or a loop stopped at the cell time limit)."""
    nb = json.loads(notebook.read_text())
    messages, answer_errors = {}, []
    for cell in nb["cells"]:
        meta = cell.get("metadata", {}).get("nbgrader", {})
        if meta.get("solution"):
            answer_errors += [f"your answer cell raised {e}" for e in _errors(cell)]
        if not meta.get("grade"):
            continue
        parts = list(answer_errors)
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                parts.append(f"{out.get('ename')}: {out.get('evalue')}")
            elif out.get("output_type") == "stream":
                parts.append("".join(out.get("text", "")).strip())
        text = " | ".join(p for p in parts if p)
        messages[meta["grade_id"]] = re.sub(r"\s+", " ", text)[:500] or "(no output)"
        answer_errors = []
    return messages


def _scores(course: Path, assignment: str, student: str) -> dict[str, tuple[float, float]]:
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gb:
        nb = gb.find_submission_notebook(assignment, assignment, student)
        return {g.name: (float(g.score), float(g.max_score)) for g in nb.grades}


def grade(submissions: Path, out: Path, course: Path | None = None, timeout: float = 900, cell_timeout: int = 120,
          budget: str = "smoke") -> list[dict]:
    """Grade every submission under ``submissions``; writes ``out`` (see the module docstring) and returns the rows."""
    submissions, out = Path(submissions).resolve(), Path(out).resolve()
    if not submissions.is_dir():
        raise SystemExit(f"{submissions} is not a folder of submissions (one folder per student)")
    if not timeout > 0 or not cell_timeout > 0:
        raise SystemExit(f"timeouts must be > 0 seconds; got --timeout {timeout}, --cell-timeout {cell_timeout}")
    if budget not in ("smoke", "standard", "full"):
        raise SystemExit(f"--budget {budget!r} is not a budget; allowed: smoke, standard, full")
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    work = out / "course"
    if course is None:
        assignments.build(out / "build", cell_timeout)
        course = out / "build" / "course"
    course = Path(course).resolve()
    if not (course / "gradebook.db").exists():
        raise SystemExit(f"{course} is not a built course (no gradebook.db): run tools/assignments.py first")
    shutil.copytree(course, work, ignore=shutil.ignore_patterns("submitted", "autograded", "feedback"))
    names = sorted(p.name for p in (work / "source").iterdir() if p.is_dir())
    assignments.write_config(work, names, cell_timeout)  # this copy's own root and this run's cell timeout
    nbgrader = assignments.nbgrader_bin()

    rows: list[dict] = []
    students = sorted(p for p in submissions.iterdir() if p.is_dir())
    if not students:
        raise SystemExit(f"{submissions} holds no student folders (expected SUBMISSIONS/STUDENT/NN_name.ipynb)")
    for sdir in students:
        student = sdir.name
        notebooks = sorted(sdir.glob("*.ipynb"))
        fb_dir = out / "feedback" / student
        fb_dir.mkdir(parents=True, exist_ok=True)
        summary = [f"# Feedback for {student}", ""]
        if not STUDENT_ID.match(student):
            rows.append(dict(student=student, notebook="", exercise="", score=0, max_score=0,
                             feedback="student folder name must use letters, digits, '_', '.', '-' only: not graded"))
            continue
        if not notebooks:
            summary.append("No notebook found in the submission.")
        for nb_path in notebooks:
            name = nb_path.stem
            if name not in names:
                rows.append(dict(student=student, notebook=nb_path.name, exercise="", score=0, max_score=0,
                                 feedback=f"not an assignment of this course (expected one of: {', '.join(names)})"))
                summary += [f"## {nb_path.name}", "", rows[-1]["feedback"], ""]
                continue
            target = work / "submitted" / student / name
            target.mkdir(parents=True, exist_ok=True)
            shutil.copy(nb_path, target / f"{name}.ipynb")
            with tempfile.TemporaryDirectory(prefix="hrl-edu-grade-") as tmp:
                env = assignments.tool_env(HRL_EDU_BUDGET=budget, HRL_EDU_OUT=tmp, MPLBACKEND="Agg")
                code, log = _run([nbgrader, "autograde", name, "--student", student, "--force"], work, env, timeout)
            expected = exercises_of(work / "source" / name / f"{name}.ipynb")
            graded = work / "autograded" / student / name / f"{name}.ipynb"
            if code is None:
                problem = f"stopped after {timeout:.0f} s (the notebook's time limit): not graded"
            elif code != 0 or not graded.exists():
                last = [ln for ln in log.splitlines() if ln.strip()][-3:]
                problem = "could not be graded (is it the assignment's notebook?): " + " / ".join(last)[:400]
            else:
                problem = None
            if problem:
                for gid, pts in expected:
                    rows.append(dict(student=student, notebook=name, exercise=gid, score=0.0, max_score=pts, feedback=problem))
            else:
                scores, messages = _scores(work, name, student), _cell_messages(graded)
                for gid, pts in expected:
                    score, max_score = scores.get(gid, (0.0, pts))
                    msg = messages.get(gid, "(cell missing)")
                    rows.append(dict(student=student, notebook=name, exercise=gid, score=score, max_score=max_score,
                                     feedback=msg))
                _run([nbgrader, "generate_feedback", name, "--student", student, "--force"], work, assignments.tool_env(), 300)
                html = work / "feedback" / student / name / f"{name}.html"
                if html.exists():
                    shutil.copy(html, fb_dir / f"{name}.html")
            mine = [r for r in rows if r["student"] == student and r["notebook"] == name]
            summary += [f"## {name}: {sum(r['score'] for r in mine):g} / {sum(r['max_score'] for r in mine):g}", ""]
            summary += [f"* `{r['exercise']}`: {r['score']:g} / {r['max_score']:g}: {r['feedback']}" for r in mine] + [""]
        (fb_dir / "summary.md").write_text("\n".join(summary) + "\n")

    with open(out / "grades.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("submissions", type=Path, help="folder with one folder of notebooks per student")
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "grades", help="output folder (default build/grades)")
    ap.add_argument("--course", type=Path, default=None, help="a course built by tools/assignments.py (default: build one)")
    ap.add_argument("--timeout", type=float, default=900, help="seconds one notebook may run in all (default 900)")
    ap.add_argument("--cell-timeout", type=int, default=120, help="seconds one cell may run (default 120)")
    ap.add_argument("--budget", default="smoke", help="HRL_EDU_BUDGET while grading (default smoke)")
    args = ap.parse_args(argv)
    rows = grade(args.submissions, args.out, args.course, args.timeout, args.cell_timeout, args.budget)
    total = {}
    for r in rows:
        got, top = total.get(r["student"], (0.0, 0.0))
        total[r["student"]] = (got + float(r["score"]), top + float(r["max_score"]))
    for student, (got, top) in total.items():
        print(f"{student}: {got:g} / {top:g}")
    print(f"scores: {args.out / 'grades.csv'}; feedback: {args.out / 'feedback'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
