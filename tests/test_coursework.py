"""Coursework: the exercises' nbgrader markup, the student and instructor builds, and grading.

The build (``make assignments``) and the grader (``make grade``) are run here on the real tutorials: every student
notebook runs top to bottom at the smoke budget and reports each exercise as not solved yet; the instructor
notebooks are the tutorials themselves, which ``test_notebooks.py`` executes with every check asserted; a solved, a
partly solved and a broken submission of tutorial 00 and a solved and an unsolved one of tutorial 10, made here, are
graded.
"""

import copy
import csv
import json
import re
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import grade  # noqa: E402

from hrl_edu import exercises  # noqa: E402

#: the tutorials with exercises: every one of the course path 00-10 (test below)
TUTORIALS = sorted(p for p in (ROOT / "tutorials").glob("[0-9][0-9]_*.ipynb") if p.stem in exercises.EXERCISES)


def test_every_tutorial_of_the_course_path_has_exercises():
    course = {p.stem for p in (ROOT / "tutorials").glob("[0-9][0-9]_*.ipynb")}
    assert len(course) == 11 and course <= set(exercises.EXERCISES), sorted(course - set(exercises.EXERCISES))
#: library code that answers an exercise: printed only after the tutorial's first exercise
GIVEAWAYS = {
    "00": ["getsource(success_reward)"],
    "01": ["getsource(ddpg.td_target)", "getsource(sac.SAC.update)"],
    "02": ["getsource(her.future_goal_indices)", "getsource(her.final_goal_indices)"],
    "03": ["getsource(nets.Critic.forward)", "getsource(hac.subgoal_penalty)", "getsource(hac.hindsight_action)"],
    "05": ["getsource(curiosity.normalise)", "getsource(curiosity.RunningMinMax)"],
    "06": ["getsource(reg.slowness_loss)", "getsource(reg.select_stable)"],
    "10": ["getsource(adapter._find_goal_dims)", "getsource(GoalEnvAdapter._bisect_threshold)"],
}


@pytest.mark.parametrize("path", [p for p in TUTORIALS if p.stem[:2] in GIVEAWAYS], ids=lambda p: p.stem)
def test_library_answers_print_only_after_the_students_pass(path):
    """Wherever a student notebook prints the library's answer to an exercise, the print sits under an
    ``if exercises.check_...(...):`` of that notebook: a student sees the answer only once theirs passes."""
    gated = 0
    for i, c in enumerate(_cells(path)):
        lines = _src(c).splitlines()
        for j, line in enumerate(lines):
            if not any(call in line for call in GIVEAWAYS[path.stem[:2]]):
                continue
            indent = len(line) - len(line.lstrip())
            guard = next((g for g in reversed(lines[:j]) if g.strip() and len(g) - len(g.lstrip()) < indent), "")
            assert re.match(r"\s*if exercises\.check_\w+\(", guard), (
                f"{path.name} cell {i}: {line.strip()!r} prints an answer without a pass gate (under {guard.strip()!r})")
            gated += 1
    assert gated, f"{path.name}: none of {GIVEAWAYS[path.stem[:2]]} is printed; update GIVEAWAYS"


def _cells(path):
    return json.loads(Path(path).read_text())["cells"]


def _meta(cell):
    return cell.get("metadata", {}).get("nbgrader", {})


def _src(cell):
    return "".join(cell["source"])


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_exercises_are_marked_in_nbgraders_convention(path):
    cells = _cells(path)
    grades = [c for c in cells if _meta(c).get("grade")]
    assert len(grades) >= 2, f"{path.name}: {len(grades)} graded exercises; every tutorial has at least two"
    ids = [_meta(c)["grade_id"] for c in cells if _meta(c)]
    assert len(ids) == len(set(ids)), f"{path.name}: duplicate grade_ids {ids}"
    assert not [c for c in cells if "solution" in c.get("metadata", {}).get("tags", [])], "old hand-made 'solution' tags"
    checks = []
    for i, c in enumerate(cells):
        m = _meta(c)
        if m.get("solution"):
            assert "### BEGIN SOLUTION" in _src(c) and "### END SOLUTION" in _src(c), f"{path.name} cell {i}: no solution markers"
            assert c["cell_type"] == "code" and not m.get("grade")
        if m.get("grade"):
            src = _src(c)
            assert m.get("locked") and m.get("points", 0) > 0, f"{path.name} cell {i}: a grade cell is locked and has points"
            assert "### BEGIN HIDDEN TESTS" in src and "assert ok" in src, f"{path.name} cell {i}: no hidden graded assert"
            found = re.findall(r"exercises\.(check_\w+)\(", src)
            assert found and hasattr(exercises, found[0]), f"{path.name} cell {i}: must call an hrl_edu.exercises checker"
            assert any(_meta(p).get("solution") for p in cells[:i]), f"{path.name} cell {i}: no answer cell before it"
            checks.append(found[0])
    listed = [name for name, _ in exercises.EXERCISES[path.stem]]
    assert checks == listed, f"{path.name}: grade cells call {checks}; hrl_edu.exercises.EXERCISES lists {listed}"


@pytest.fixture(scope="module")
def built(course_build):
    return course_build


def test_build_writes_student_and_instructor_versions(built):
    names = [p.name for p in TUTORIALS]
    assert sorted(p.name for p in (built / "student").glob("*.ipynb")) == names
    for path in TUTORIALS:
        assert (built / "instructor" / path.name).read_bytes() == path.read_bytes(), "the instructor's = the tutorial"
        cells = _cells(built / "student" / path.name)
        text = "\n".join(_src(c) for c in cells)
        assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text, f"{path.name}: answers or hidden tests leaked"
        answers = {_meta(c)["grade_id"]: _src(c) for c in _cells(path) if _meta(c).get("solution")}
        for c in cells:
            m = _meta(c)
            if m.get("solution"):
                assert "raise NotImplementedError()" in _src(c), f"{path.name}: {m['grade_id']} has no stub"
                body = answers[m["grade_id"]].split("### BEGIN SOLUTION")[1].split("### END SOLUTION")[0]
                assert body.strip() not in _src(c), f"{path.name}: the answer of {m['grade_id']} is in the student version"
            if m.get("grade"):
                assert c["metadata"].get("editable") is False and c["metadata"].get("deletable") is False
        first = next(i for i, c in enumerate(cells) if _meta(c).get("grade"))
        before = "\n".join(_src(c) for c in cells[:first] if c["cell_type"] == "code")
        for call in GIVEAWAYS.get(path.stem[:2], []):
            assert call not in before, f"{path.name}: {call} prints an answer before the first exercise"


@pytest.mark.slow
@pytest.mark.parametrize("name", [p.name for p in TUTORIALS], ids=lambda n: n[:2])
def test_student_notebook_runs_and_reports_every_exercise_unsolved(built, name, tmp_path, monkeypatch):
    monkeypatch.setenv("HRL_EDU_BUDGET", "smoke")
    monkeypatch.setenv("HRL_EDU_OUT", str(tmp_path))
    monkeypatch.delenv("MPLBACKEND", raising=False)  # the inline backend: the kept copy shows its plots
    nb = nbformat.read(built / "student" / name, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "tutorials")}}).execute()
    # kept for the site test (tests/test_docs.py), which renders these pages instead of running them a second time
    (built / "executed" / "student").mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, built / "executed" / "student" / name)
    graded = [c for c in nb.cells if c.get("metadata", {}).get("nbgrader", {}).get("grade")]
    for c in graded:
        printed = "".join(o.get("text", "") for o in c.outputs if o.get("output_type") == "stream")
        assert "not solved yet" in printed, f"{name}, {c.metadata.nbgrader.grade_id}: printed {printed!r}"


# ------------------------------------------------------------------------------------------------ grading

NAME = "00_setup_and_rendering"


def _submission(built, solve=(), edit=None, name=NAME):
    """The student notebook of tutorial ``name`` (00) with the answers of ``solve`` filled in from the instructor's."""
    nb = json.loads((built / "student" / f"{name}.ipynb").read_text())
    answers = {_meta(c)["grade_id"]: c["source"] for c in _cells(built / "instructor" / f"{name}.ipynb") if _meta(c).get("solution")}
    for c in nb["cells"]:
        if _meta(c).get("grade_id") in solve:
            c["source"] = copy.deepcopy(answers[_meta(c)["grade_id"]])
    if edit:
        edit(nb)
    return nb


def _write(root, student, nb, name=NAME):
    (root / student).mkdir(parents=True, exist_ok=True)
    (root / student / f"{name}.ipynb").write_text(nb if isinstance(nb, str) else json.dumps(nb))


def _break(nb):
    cells = nb["cells"]
    for c in cells:
        gid = _meta(c).get("grade_id")
        if gid == "t00_sparse_reward_answer":
            c["source"] = "import a_module_nobody_installed\n" + "".join(c["source"])
        if gid == "t00_random_reach_answer":
            c["source"] = "def predict_random_reach():\n    return 0.1\n\nwhile True:   # loops forever\n    pass\n"
    nb["cells"] = [c for c in cells if _meta(c).get("grade_id") != "t00_go_to_goal"]   # a deleted grade cell
    nb["cells"].insert(1, {"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [], "id": "raises01",
                           "source": "raise RuntimeError('a student cell that raises')"})


@pytest.mark.slow
def test_grading_scores_solved_partly_solved_and_broken_submissions(built, tmp_path):
    subs = tmp_path / "submissions"
    all_answers = {"t00_go_to_goal_answer", "t00_sparse_reward_answer", "t00_random_reach_answer"}
    _write(subs, "solved", _submission(built, all_answers))
    _write(subs, "partly", _submission(built, {"t00_sparse_reward_answer"}))
    _write(subs, "broken", _submission(built, all_answers, edit=_break))
    _write(subs, "garbled", "this is not a notebook")
    _write(subs, "garbled", _submission(built), name="99_not_a_tutorial")
    out = tmp_path / "grades"
    grade.grade(subs, out, course=built / "course", timeout=900, cell_timeout=30)

    with open(out / "grades.csv") as fh:
        rows = list(csv.DictReader(fh))
    score = {(r["student"], r["exercise"]): float(r["score"]) for r in rows if r["exercise"]}
    feedback = {(r["student"], r["exercise"] or r["notebook"]): r["feedback"] for r in rows}
    ex = ("t00_go_to_goal", "t00_sparse_reward", "t00_random_reach")
    assert [score["solved", e] for e in ex] == [1, 1, 1]
    assert [score["partly", e] for e in ex] == [0, 1, 0]
    assert "not solved yet" in feedback["partly", "t00_go_to_goal"]
    # broken: its deleted grade cell is restored and its (right) answer scores; the rest fail with their reason
    assert [score["broken", e] for e in ex] == [1, 0, 0]
    assert "your answer cell raised ModuleNotFoundError" in feedback["broken", "t00_sparse_reward"]
    assert "NameError" in feedback["broken", "t00_random_reach"]   # its answer cell was interrupted before defining it
    assert "your answer cell raised" in feedback["broken", "t00_random_reach"]           # ... and the feedback says so
    assert [score["garbled", e] for e in ex] == [0, 0, 0] and "could not be graded" in feedback["garbled", "t00_go_to_goal"]
    assert "not an assignment" in feedback["garbled", "99_not_a_tutorial.ipynb"]
    for student in ("solved", "partly", "broken"):
        assert (out / "feedback" / student / f"{NAME}.html").stat().st_size > 1000
        assert "t00_go_to_goal" in (out / "feedback" / student / "summary.md").read_text()


@pytest.mark.slow
def test_grading_scores_tutorial_10s_two_exercises(built, tmp_path):
    """Tutorial 10's two exercises are graded like 00's: both answers score, the stubs score 0 and say why."""
    name = "10_bring_your_own_task"
    answers = {_meta(c)["grade_id"] for c in _cells(built / "instructor" / f"{name}.ipynb") if _meta(c).get("solution")}
    subs = tmp_path / "submissions"
    _write(subs, "solved", _submission(built, answers, name=name), name=name)
    _write(subs, "stub", _submission(built, name=name), name=name)
    rows = grade.grade(subs, tmp_path / "grades", course=built / "course", timeout=900, cell_timeout=120)
    score = {(r["student"], r["exercise"]): float(r["score"]) for r in rows if r["exercise"]}
    ex = ("t10_goal_dims", "t10_threshold")
    assert [score["solved", e] for e in ex] == [1, 1] and [score["stub", e] for e in ex] == [0, 0], score
    assert all("not solved yet" in r["feedback"] for r in rows if r["student"] == "stub")


@pytest.mark.slow
def test_grading_stops_a_notebook_at_its_time_limit(built, tmp_path):
    subs = tmp_path / "submissions"
    _write(subs, "slow", _submission(built))
    rows = grade.grade(subs, tmp_path / "grades", course=built / "course", timeout=2, cell_timeout=10)
    assert rows and all(r["score"] == 0 and "stopped after 2 s" in r["feedback"] for r in rows)


def test_grading_rejects_bad_input(built, tmp_path):
    with pytest.raises(SystemExit, match="not a folder of submissions"):
        grade.grade(tmp_path / "missing", tmp_path / "out", course=built / "course")
    (tmp_path / "empty").mkdir()
    with pytest.raises(SystemExit, match="holds no student folders"):
        grade.grade(tmp_path / "empty", tmp_path / "out", course=built / "course")
    with pytest.raises(SystemExit, match="not a built course"):
        _write(tmp_path / "one", "s", "{}")
        grade.grade(tmp_path / "one", tmp_path / "out", course=tmp_path)


def test_make_lab_copies_new_student_notebooks_and_keeps_a_students_own(tmp_path):
    """`make lab` (tools/assignments.py --work DIR) copies each student notebook once: a student's edited copy stays."""
    import assignments

    built = {}
    for name in ("00_a", "01_b"):
        built[name] = tmp_path / "student" / f"{name}.ipynb"
        built[name].parent.mkdir(exist_ok=True)
        built[name].write_text(f"fresh {name}")
    work = tmp_path / "coursework"
    assert sorted(p.name for p in assignments.copy_new(built, work)) == ["00_a.ipynb", "01_b.ipynb"]
    (work / "00_a.ipynb").write_text("my answers")
    built["00_a"].write_text("rebuilt 00_a")
    assert assignments.copy_new(built, work) == []
    assert (work / "00_a.ipynb").read_text() == "my answers" and (work / "01_b.ipynb").read_text() == "fresh 01_b"
