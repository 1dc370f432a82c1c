"""Mutation testing of the maths modules with mutmut, and the report of its results.

    python tools/mutate.py                                # every module of MODULES, against the fast tests
    python tools/mutate.py --modules shaping her          # some of them
    python tools/mutate.py --modules her --tests tests/test_replay_her.py   # against some tests
    python tools/mutate.py --survivors --modules her      # the diff of each surviving mutant, to judge it
    python tools/mutate.py --verify tests/test_her_direct.py --modules her   # which survivors new tests kill
    python tools/mutate.py --report-only                  # rewrite the report from the record

mutmut reads its settings from ``[tool.mutmut]`` of the pyproject.toml in the directory it runs in. So that a run
can name its modules and tests without editing the project's file, it runs in ``build/mutate``: links to the
project's folders and a pyproject.toml whose ``[tool.mutmut]`` is the project's, with ``only_mutate`` and the test
selection of this run. Each set of modules has a directory of its own (``build/mutate/her``, ``build/mutate/all``),
since mutmut starts over when the test selection changes; mutmut keeps its results there (``mutants/``) and tries
each mutant once, so a stopped run continues where it stopped; ``--fresh`` starts over.

A module's run takes every mutant of it, or those of the functions ``FUNCTIONS`` names (``hac``: its pure
helpers; ``rchac``: all but its registration; mutmut runs named mutants again, so a stopped run of these starts over; finish it with ``--order`` and ``--mutants``, below). Each mutant runs only the tests that executed its function in mutmut's first (stats) run, on ``--max-children``
processes (default 1: the machines are shared).

After a run, each module's counts, its tests, the wall time and the load average during the run go into
``data/benchmarks/mutation.json`` (the record, committed), and ``data/benchmarks/mutation.md`` is written
from it. Every surviving mutant has a one-line verdict in the record (``"survivors"``): ``equivalent: <why the
value cannot change>`` or ``killed by <test id>`` (a test added after the run, seen to fail with the mutant
applied); a new survivor starts as ``not judged yet``. A mutant no selected test reached (mutmut's ``no tests``)
counts as a survivor.

``--verify TESTS`` checks tests written after a run against its survivors without a new mutmut run (a new test
selection would make mutmut start the module over): in one process inside the run's ``mutants/`` it runs the
tests once with no mutant (they must pass), then once with each surviving mutant active (mutmut's trampoline
switch), and records ``killed by <first failing test>`` for every survivor a test fails with. The clean run has no
time limit; a mutant's run stops after ``--timeout`` s of wall time (120 by default) and then counts as failed, so on
a loaded machine raise it. Where the run's directory is gone (``build/`` is not committed), ``--verify`` first
generates the mutants (mutmut's first step, no run) and takes the survivors to check from the record.

A stopped run is finished without redoing what it tried (mutmut keeps which mutants it tried only in the run's
directory) in two steps:

    python tools/mutate.py --order --modules rchac > order.txt      # mutmut's order of trying, no mutant run
    python tools/mutate.py --modules rchac --mutants untried.txt --note "..."   # run only the named mutants

mutmut tries the mutants by their estimated time, the summed stats-run durations of the tests that executed
each one's function (so a function's mutants come together, the cheapest functions first; equal times keep the
source order); ``--order`` runs the stats step in the run's directory (which the later run reuses) and prints
each mutant with that time, in that order, so a stopped run's tried mutants are a leading part of the list (check
it against the record's survivors: they must all lie within it). ``--mutants FILE`` (one mutant name a line,
``x_f__mutmut_3`` or the module-qualified name) runs only those, with the record's tests of the module, and adds
their results to the module's record as the continuation of its earlier runs. The file must name every mutant
the earlier runs had not tried; where the record cannot tell which those were (it keeps the survivors, not the
killed), name the superset the order allows (each function's mutants past its last recorded survivor): a
mutant tried again counts once. The new survivors join the judged ones (as ``not judged yet``), every other
mutant with a result counts as killed, and a named mutant left without a result as not run.
"""


from __future__ import annotations

import argparse
import fnmatch
import json
import os
import shutil
import subprocess
import sys
import threading
import time
from collections import Counter
from datetime import datetime, timezone
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parent.parent
WORK_ROOT = ROOT / "build" / "mutate"
RECORD = ROOT / "data" / "benchmarks" / "mutation.json"
REPORT = ROOT / "data" / "benchmarks" / "mutation.md"
#: the maths modules (hrl_edu/NAME.py)
MODULES = ["her", "hac", "ddpg", "sac", "nets", "fast_update", "shaping", "curriculum", "curiosity",
           "regularisation", "rchac", "report", "envs/adapter", "diagnostics", "exercises"]
#: the mutants a module's run takes, as globs of mutmut's names (default: all of them), and why
FUNCTIONS = {"hac": ([f"x_{f}__mutmut_*" for f in ("default_time_scales", "goal_reward", "hindsight_action",
                                                      "subgoal_penalty", "hindsight_goal_transitions",
                                                      "window_goal_indices", "buffer_capacity")]
                     + ["xǁHACConfigǁ*"],
                     "its pure helpers, `default_time_scales`, `HACConfig`'s checks and the transition maths "
                     "(`goal_reward`, `hindsight_action`, `subgoal_penalty`, `hindsight_goal_transitions`, "
                     "`window_goal_indices`, `buffer_capacity`); the `HAC` class, `episode_transitions`, the input "
                     "checks and the registration need an agent built or trained"),
             "rchac": (["xǁHACRegConfigǁ*", "xǁHACRegǁ*", "xǁRCHACǁ*"],
                       "`HACRegConfig`'s checks and every method of `HACReg` and `RCHAC`; not `_specs`, the "
                       "registration: it runs once at import, before any test, so no test reaches its mutants"),
             "diagnostics": ([f"x_{f}__mutmut_*" for f in ("saturation", "logit_summary", "reward_zero_share",
                                                             "position_zero_share", "input_scale", "_network_inputs",
                                                             "_actor_parts", "level_instruments", "_levels",
                                                             "readings")],
                             "the instruments (`saturation`, `logit_summary`, `reward_zero_share`, "
                             "`position_zero_share`, `input_scale`, `level_instruments` and its two helpers) and "
                             "their reading (`readings`, `_levels`); not `subgoal_alignment`, `probe_inputs`, "
                             "`diagnose` and `plot_instruments`, which need a trained run or an env's episodes")}
#: what mutmut's statuses mean here
KILLED = {"killed", "caught by type check", "timeout", "segfault"}
SURVIVED = {"survived", "no tests"}
UNJUDGED = "not judged yet"


def workdir(modules: list[str]) -> Path:
    """The run's directory: one per set of modules."""
    if sorted(modules) == sorted(MODULES):
        return WORK_ROOT / "all"
    return WORK_ROOT / "+".join(m.replace("/", ".") for m in modules)


def _stage(work: Path, modules: list[str], tests: list[str]) -> None:
    work.mkdir(parents=True, exist_ok=True)
    for name in ("hrl_edu", "tests", "data", "experiments", "tutorials", "tools", "docs", "benchmarks",
                 "README.md", "constraints.txt", "Makefile"):
        link = work / name
        if not link.exists():
            link.symlink_to(ROOT / name)
    with open(ROOT / "pyproject.toml", "rb") as f:
        cfg = tomllib.load(f)["tool"]["mutmut"]
    cfg["only_mutate"] = [f"hrl_edu/{m}.py" for m in modules]
    cfg["pytest_add_cli_args_test_selection"] = tests
    lines = ["[tool.mutmut]"] + [f"{k} = {json.dumps(v)}" for k, v in cfg.items()]
    (work / "pyproject.toml").write_text("\n".join(lines) + "\n")


def results(work: Path) -> dict[str, dict[str, str]]:
    """{module: {mutant name: status}} from the last run's files."""
    sys.path.insert(0, str(work))
    from mutmut.stats import status_by_exit_code

    out: dict[str, dict[str, str]] = {}
    for meta in sorted((work / "mutants" / "hrl_edu").rglob("*.py.meta")):
        module = meta.relative_to(work / "mutants" / "hrl_edu").as_posix()[: -len(".py.meta")]
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        globs = FUNCTIONS.get(module, (["*"], ""))[0]
        out[module] = {k: status_by_exit_code[v] for k, v in codes.items()
                       if any(fnmatch.fnmatchcase(k.rsplit(".", 1)[-1], g) for g in globs)}
    return out


def diff(work: Path, mutant: str) -> str:
    """The mutant's diff (``mutmut show``)."""
    res = subprocess.run([sys.executable, "-m", "mutmut", "show", mutant], cwd=work, capture_output=True, text=True)
    return res.stdout


class LoadSampler:
    """The 1-minute load average, sampled every ``every`` seconds while a run lasts."""

    def __init__(self, every: float = 30.0):
        self.every, self.samples, self._stop = every, [os.getloadavg()[0]], threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        while not self._stop.wait(self.every):
            self.samples.append(os.getloadavg()[0])

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.samples.append(os.getloadavg()[0])


# ------------------------------------------------------------------------------------- finishing a stopped run
def order(work: Path, modules: list[str]) -> list[tuple[str, float]]:
    """The mutants of ``modules`` (those FUNCTIONS names) in the order ``mutmut run`` tries them, each with its
    estimated time: mutmut's own steps up to its stats run (kept in ``work``, so the next run there reuses it)."""
    from mutmut import __main__ as mm

    here = os.getcwd()
    os.chdir(work)
    try:
        _start_generation(mm)
        sys.path[:] = [q for q in sys.path if Path(q or ".").resolve() != ROOT]  # the mutants, not the project
        mm.setup_source_paths()
        mm.store_lines_covered_by_tests()
        mm.create_mutants(1)
        mm.collect_or_load_stats(mm.get_mutant_runner(1), mutants_caught_by_type_checker={},
                                 apply_config_invalidation=True)
        names = [f"hrl_edu.{m.replace('/', '.')}.{g}" for m in modules for g in FUNCTIONS.get(m, (["*"], ""))[0]]
        mutants, _ = mm.collect_source_file_mutation_data(mutant_names=names)
        mutants = sorted(mutants, key=lambda x: mm.estimated_worst_case_time(x[1]))  # as mm._run sorts them
        return [(name, mm.estimated_worst_case_time(name)) for _, name, _ in mutants]
    finally:
        os.chdir(here)


def record_continuation(record: dict, module: str, statuses: dict[str, str], run: dict) -> None:
    """Add the results of a run of named mutants (``statuses``) to a module's record of its earlier runs.

    The named mutants hold every mutant the earlier runs had not tried, and may hold some they had (where the
    record cannot tell which): a mutant tried again counts once. The new survivors join the record's; the module's
    mutants not among the survivors and with a result are killed; a named mutant without a result counts as not run.
    """
    entry = record["modules"][module]
    old = entry.get("survivors", {})
    short = {k: k.rsplit(".", 1)[-1] for k in statuses}
    new_survived = [short[k] for k, s in statuses.items() if s == "survived" and short[k] not in old]
    new_no_tests = [short[k] for k, s in statuses.items() if s == "no tests" and short[k] not in old]
    entry["survived"] += len(new_survived)
    entry["no_tests"] = entry.get("no_tests", 0) + len(new_no_tests)
    entry["not_run"] = sum(s not in KILLED | SURVIVED for s in statuses.values())
    entry["killed"] = entry["mutants"] - entry["survived"] - entry["no_tests"] - entry["not_run"]
    survivors = {**old, **{n: UNJUDGED for n in new_survived + new_no_tests}}
    entry["survivors"] = dict(sorted(survivors.items(), key=_natural))
    entry.setdefault("runs", []).append(run)


# ------------------------------------------------------------------------------------- verifying new tests
def _verify_worker(work: Path, names: list[str], tests: list[str], timeout: int = 120) -> int:
    """Inside the run's mutants/: the tests with no mutant (no time limit: the imports are paid there), then with
    each mutant (at most ``timeout`` s of wall time); one JSON line per mutant."""
    import signal

    import pytest
    from mutmut.mutation.trampoline import set_mutant_under_test

    class Failures:
        def __init__(self):
            self.failed: list[str] = []

        def pytest_runtest_logreport(self, report):
            if report.failed:
                self.failed.append(report.nodeid)

    def alarm(signum, frame):
        raise TimeoutError(f"the mutant ran for over {timeout} s")

    signal.signal(signal.SIGALRM, alarm)
    args = ["-q", "-x", "-p", "no:randomly", "-p", "no:cacheprovider", "--no-header", "--rootdir", ".",
            "-o", "addopts=", *tests]

    def run(limit: int = timeout) -> list[str]:
        f = Failures()
        signal.alarm(limit)  # 0: none
        try:
            code = pytest.main(args, plugins=[f])
        except TimeoutError as exc:
            return [str(exc)]
        finally:
            signal.alarm(0)
        return f.failed or ([f"pytest exit code {int(code)}"] if code != 0 else [])

    import hrl_edu

    if not Path(hrl_edu.__file__).resolve().is_relative_to(work / "mutants"):
        raise SystemExit(f"hrl_edu imported from {hrl_edu.__file__}, not from the mutants")
    set_mutant_under_test("")
    clean = run(0)
    if clean:
        print(json.dumps({"mutant": "", "failed": clean}), flush=True)
        return 1
    for name in names:
        set_mutant_under_test(name)
        print(json.dumps({"mutant": name, "failed": run()}), flush=True)
    set_mutant_under_test("")
    return 0


def _start_generation(mm) -> None:
    """mutmut's first steps in the run's directory (the current one): its settings, the copied sources."""
    from mutmut.configuration import reset_config

    reset_config()  # the run's pyproject.toml, not one read before (that would mutate every module)
    mm.set_mutant_under_test("mutant_generation")
    mm.config()
    os.makedirs(mm.get_mutants_dir(), exist_ok=True)
    mm.copy_src_dir()
    mm.copy_also_copy_files()


def generate(work: Path) -> None:
    """Write the mutants of the run's modules into ``work/mutants`` without running them (mutmut's first step)."""
    from mutmut import __main__ as mm

    here = os.getcwd()
    os.chdir(work)
    try:
        _start_generation(mm)
        mm.setup_source_paths()
        mm.create_mutants(1)
    finally:
        os.chdir(here)


def verify(work: Path, modules: list[str], tests: list[str], only: tuple[str, ...] = ("*",), timeout: int = 120) -> None:
    """Run ``tests`` against every survivor of ``modules`` whose name matches a glob of ``only``; record the kills.

    The survivors are the run's; where this copy of the run has no result for a mutant (its mutants were
    generated here after the run, on another checkout), the record's survivors of that module are taken."""
    if not (work / "mutants" / "hrl_edu").is_dir():
        _stage(work, modules, [])
        generate(work)
    res = results(work)
    record = load_record()
    names = []
    for m in modules:
        prefix = f"hrl_edu.{m.replace('/', '.')}."
        recorded = record["modules"].get(m, {}).get("survivors", {})
        names += [k for k, s in res.get(m, {}).items()
                  if (s in SURVIVED or (s == "not checked" and k[len(prefix):] in recorded))
                  and any(fnmatch.fnmatchcase(k.rsplit(".", 1)[-1], g) for g in only)]
    # the tests as they are now, where the mutants import from, with the helper modules they import (conftest,
    # messages, ...), which may be newer than the run's copy of tests/
    helpers = [p.relative_to(ROOT).as_posix() for p in (ROOT / "tests").glob("*.py") if not p.name.startswith("test_")]
    for t in [*helpers, *tests]:
        src = ROOT / t.split("::")[0]
        dest = work / "mutants" / src.relative_to(ROOT)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest)
    env = {**os.environ, "HRL_EDU_BUDGET": "smoke", "PYTHONPATH": str(work / "mutants")}
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--verify-worker", *tests, "--modules", *modules, "--timeout", str(timeout), "--names",
                           *names], cwd=work / "mutants", env=env, capture_output=True, text=True, check=False)
    found = {}
    for line in proc.stdout.splitlines():
        if line.startswith("{"):
            item = json.loads(line)
            found[item["mutant"]] = item["failed"]
    record = load_record()  # as it is now: other runs may have written it meanwhile
    if "" in found or proc.returncode:
        raise SystemExit(f"the tests do not pass without a mutant, or the check failed:\n{proc.stdout[-3000:]}"
                         f"\n{proc.stderr[-3000:]}")
    for module in modules:
        survivors = record["modules"].get(module, {}).get("survivors", {})
        for name, failed in found.items():
            short = name.rsplit(".", 1)[-1]
            if short not in survivors or name not in names or not name.startswith(f"hrl_edu.{module.replace('/', '.')}."):
                continue
            if failed:
                test = "tests/" + failed[0].split("tests/", 1)[-1] if "tests/" in failed[0] else failed[0]
                survivors[short] = f"killed by {test} (seen to fail with the mutant active)"
            elif survivors[short].startswith("killed by") and _killed_by_one_of(survivors[short], tests):
                # only a kill by one of these tests is withdrawn: a kill by another test was not re-checked
                survivors[short] = UNJUDGED
            print(f"{short}: {'killed by ' + failed[0] if failed else 'survives'}")
    save_record(record)


def _killed_by_one_of(verdict: str, tests: list[str]) -> bool:
    """Whether ``verdict`` ("killed by TEST (seen ...)") names one of ``tests``: a file, or a test id in one."""
    killer = verdict.removeprefix("killed by ").split(" ", 1)[0]
    return any(killer == t or killer.startswith((t + "::", t + "[")) for t in tests)


# ------------------------------------------------------------------------------------- the record
def load_record() -> dict:
    return json.loads(RECORD.read_text()) if RECORD.exists() else {"modules": {}, "notes": []}


def save_record(record: dict) -> None:
    RECORD.write_text(json.dumps(record, indent=1, ensure_ascii=False) + "\n")


def record_module(record: dict, module: str, statuses: dict[str, str], tests: list[str],
                  run: dict | None) -> None:
    """Put a module's latest statuses into the record; keep the verdicts of the mutants that still survive."""
    entry = record["modules"].setdefault(module, {})
    old = entry.get("survivors", {})
    short = {k: k.rsplit(".", 1)[-1] for k in statuses}  # hrl_edu.her.x_relabel__mutmut_3 -> x_relabel__mutmut_3
    c = Counter(statuses.values())
    entry.update({
        "tests": tests,
        "mutants": len(statuses),
        "killed": sum(c[s] for s in KILLED),
        "survived": c["survived"],
        "no_tests": c["no tests"],
        "not_run": len(statuses) - sum(c[s] for s in KILLED | SURVIVED),
        "survivors": {short[k]: old.get(short[k], UNJUDGED) for k, s in sorted(statuses.items(), key=_natural)
                      if s in SURVIVED},
    })
    if run is not None:
        entry.setdefault("runs", []).append(run)


def _natural(item):
    name = item[0]
    head, _, num = name.rpartition("_")
    return (head, int(num) if num.isdigit() else 0)


def counts(entry: dict) -> dict:
    """tried, killed now (with the tests added after the run), survivors left and the scores."""
    survivors = entry.get("survivors", {})
    tried = entry["killed"] + entry["survived"] + entry.get("no_tests", 0)
    later = sum(v.startswith("killed by") for v in survivors.values())
    left = len(survivors) - later
    return {"tried": tried, "later": later, "left": left,
            "equivalent": sum(v.startswith("equivalent") for v in survivors.values()),
            "unjudged": sum(v == UNJUDGED for v in survivors.values()),
            "accepted": sum(v.startswith("not killed") for v in survivors.values()),
            "score_run": entry["killed"] / tried if tried else None,
            "score_now": (entry["killed"] + later) / tried if tried else None}


def _pct(x) -> str:
    return "-" if x is None else f"{x:.0%}"


def _minutes(s: float) -> str:
    return f"{s / 60:.0f} min" if s >= 90 else f"{s:.0f} s"


def summary_table(record: dict) -> str:
    rows = ["| module | mutants | tried | killed | survived | killed by the tests added since | left (of tried) "
            "| score as run | score now | wall time | load average |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for module in [m for m in MODULES if m in record["modules"]]:
        e = record["modules"][module]
        k = counts(e)
        runs = e.get("runs", [])
        wall = _minutes(sum(s["wall_s"] for s in runs)) if runs else "-"
        loads = [x for s in runs for x in (s["load_min"], s["load_max"])]
        load = f"{min(loads):.1f}-{max(loads):.1f}" if loads else "-"
        left = f"{k['left']} ({k['left'] / k['tried']:.0%})" if k["tried"] else "-"
        rows.append(f"| {module} | {e['mutants']} | {k['tried']} | {e['killed']} | "
                    f"{e['survived'] + e.get('no_tests', 0)} | {k['later']} | {left} | {_pct(k['score_run'])} | "
                    f"{_pct(k['score_now'])} | {wall} | {load} |")
    return "\n".join(rows)


def render(record: dict) -> str:
    import mutmut

    run = [m for m in MODULES if m in record["modules"]]
    missing = [m for m in MODULES if m not in run]
    out = ["# Mutation testing: the results of `make mutate`", "",
           f"mutmut {getattr(mutmut, '__version__', '3')} (`tools/mutate.py`, one process), written by "
           "`python tools/mutate.py --report-only` from `data/benchmarks/mutation.json`. "
           f"Modules run: {', '.join(f'`{m}`' for m in run) or 'none'}. "
           f"**Not run: {', '.join(f'`{m}`' for m in missing) or 'none'}.**", "",
           "\"tried\" counts the mutants mutmut checked (a mutant no selected test reaches counts as survived); "
           "\"left\" is the survivors that no test kills now, i.e. the equivalent ones (and any not judged yet). "
           "Wall time is mutmut's, stats and clean runs included; the load average is the 1-minute one, sampled "
           "every 30 s, on a 2-core machine.", "",
           summary_table(record), ""]
    for module in run:
        e = record["modules"][module]
        k = counts(e)
        out += [f"## {module}", "", f"Tests: {' '.join(f'`{t}`' for t in e.get('tests', [])) or 'the fast tests'}.",
                ""]
        if module in FUNCTIONS:
            out += [f"Mutated: {FUNCTIONS[module][1]}.", ""]
        if e.get("not_run"):
            out += [f"{e['not_run']} of its {e['mutants']} mutants were not run (the run was stopped).", ""]
        for s in e.get("runs", []):
            out.append(f"- run of {s['date']}: {_minutes(s['wall_s'])}, load average {s['load_min']:.1f}-"
                       f"{s['load_max']:.1f}" + (f"; {s['note']}" if s.get("note") else ""))
        if e.get("runs"):
            out.append("")
        if not e.get("survivors"):
            out += ["No mutant survived.", ""]
            continue
        out += [f"Surviving mutants ({len(e['survivors'])}; {k['later']} killed by tests added since, "
                f"{k['equivalent']} equivalent" + (f", {k['accepted']} not killed" if k["accepted"] else "")
                + (f", {k['unjudged']} not judged yet" if k["unjudged"] else "")
                + "), one line per verdict:", ""]
        by_verdict: dict[str, list[str]] = {}
        for name, verdict in e["survivors"].items():
            by_verdict.setdefault(verdict, []).append(name)
        for verdict, names in by_verdict.items():
            out.append(f"- {_names(names)}: {verdict}")
        out.append("")
    if record.get("notes"):
        out += ["## Cost, and what the whole run would take", ""] + [f"- {n}" for n in record["notes"]] + [""]
    return "\n".join(out)


def _names(names: list[str]) -> str:
    """``x_f__mutmut_3``, ``x_f__mutmut_5`` -> ``x_f__mutmut_{3,5}``."""
    by_function: dict[str, list[str]] = {}
    for n in names:
        head, _, num = n.rpartition("__mutmut_")
        by_function.setdefault(head, []).append(num)
    return ", ".join(f"`{head}__mutmut_{nums[0]}`" if len(nums) == 1 else f"`{head}__mutmut_{{{','.join(nums)}}}`"
                     for head, nums in by_function.items())


def write_report(record: dict) -> None:
    REPORT.write_text(render(record))
    print(f"wrote {REPORT.relative_to(ROOT)}")


def run_named(work: Path, args, record: dict) -> int:
    """``--mutants FILE``: mutmut on the named mutants of one module, with the record's tests of it."""
    if len(args.modules) != 1 or args.modules[0] not in record["modules"]:
        raise SystemExit("--mutants takes one module that the record has")
    module = args.modules[0]
    prefix = f"hrl_edu.{module.replace('/', '.')}."
    wanted = [line.split()[-1] for line in Path(args.mutants).read_text().splitlines() if line.strip()]
    names = [n if n.startswith(prefix) else prefix + n for n in wanted]
    _stage(work, args.modules, record["modules"][module]["tests"])
    env = {**os.environ, "HRL_EDU_BUDGET": "smoke", "PYTHONPATH": ""}
    start = time.time()
    with LoadSampler() as load:
        subprocess.run([sys.executable, "-m", "mutmut", "run", "--max-children", str(args.max_children), *names],
                       cwd=work, env=env, check=False)
    wall = time.time() - start
    statuses = {k: v for k, v in results(work).get(module, {}).items() if k in set(names)}
    untried = [k for k, v in statuses.items() if v not in KILLED | SURVIVED]
    print(f"mutmut: {wall:.0f} s for {len(names)} mutants of {module}; {len(untried)} without a result")
    run = {"date": datetime.now(timezone.utc).strftime("%Y-%m-%d"), "wall_s": round(wall),
           "load_min": round(min(load.samples), 1), "load_max": round(max(load.samples), 1)}
    if args.note:
        run["note"] = args.note
    record = load_record()  # as it is now: other runs may have written it while this one ran
    record_continuation(record, module, statuses, run)
    save_record(record)
    print(summary_table(record))
    write_report(record)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--modules", nargs="+", default=MODULES, help="modules of hrl_edu (default: the maths modules)")
    ap.add_argument("--tests", nargs="*", default=[], help="test files or ids (default: the fast tests)")
    ap.add_argument("--max-children", type=int, default=1)
    ap.add_argument("--fresh", action="store_true", help="forget the last results")
    ap.add_argument("--report-only", action="store_true", help="rewrite the report from the record, run nothing")
    ap.add_argument("--record-only", action="store_true",
                    help="take the last results of --modules into the record (no timing), run nothing")
    ap.add_argument("--survivors", action="store_true", help="print each surviving mutant's diff, run nothing")
    ap.add_argument("--verify", nargs="+", metavar="TEST", help="record which survivors of --modules these tests kill")
    ap.add_argument("--only", nargs="+", default=["*"], help="with --verify: the survivors whose name matches a glob")
    ap.add_argument("--timeout", type=int, default=120,
                    help="with --verify: wall seconds a run with a mutant may take (over it counts as a failure)")
    ap.add_argument("--order", action="store_true",
                    help="print the mutants of --modules in mutmut's order of trying them (stats run, no mutant run)")
    ap.add_argument("--mutants", metavar="FILE",
                    help="run only the mutants FILE names (one a line) and add their results to the record")
    ap.add_argument("--note", help="the note of the run in the record")
    ap.add_argument("--verify-worker", nargs="+", help=argparse.SUPPRESS)
    ap.add_argument("--names", nargs="*", default=[], help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.verify_worker:
        return _verify_worker(workdir(args.modules), args.names, args.verify_worker, args.timeout)
    unknown = [m for m in args.modules if m not in MODULES]
    if unknown:
        ap.error(f"unknown module(s) {unknown}; allowed: {' '.join(MODULES)}")
    record = load_record()
    work = workdir(args.modules)
    if args.order:
        if args.mutants or args.verify or len(args.modules) != 1:
            ap.error("--order takes one module and no other action")
        _stage(work, args.modules, record["modules"].get(args.modules[0], {}).get("tests", args.tests))
        os.environ.update({"HRL_EDU_BUDGET": "smoke", "PYTHONPATH": ""})
        for i, (name, t) in enumerate(order(work, args.modules), 1):
            print(f"{i}\t{t:.3f}\t{name.rsplit('.', 1)[-1]}")
        return 0
    if args.mutants:
        return run_named(work, args, record)
    if args.survivors:
        for module in args.modules:
            for name, status in results(work).get(module, {}).items():
                if status in SURVIVED:
                    print(diff(work, name))
        return 0
    if args.verify:
        verify(work, args.modules, args.verify, args.only, args.timeout)
        record = load_record()
    elif not args.report_only:
        run = None
        if not args.record_only:
            if args.fresh:
                shutil.rmtree(work / "mutants", ignore_errors=True)
            _stage(work, args.modules, args.tests)
            env = {**os.environ, "HRL_EDU_BUDGET": "smoke", "PYTHONPATH": ""}
            start = time.time()
            # mutmut runs every named mutant again, and skips those with a result only when none is named
            names = [f"hrl_edu.{m.replace('/', '.')}.{g}" for m in args.modules
                     for g in FUNCTIONS.get(m, (["*"], ""))[0]] if any(m in FUNCTIONS for m in args.modules) else []
            with LoadSampler() as load:
                subprocess.run([sys.executable, "-m", "mutmut", "run", "--max-children", str(args.max_children),
                                *names], cwd=work, env=env, check=False)
            wall = time.time() - start
            print(f"mutmut: {wall:.0f} s for {' '.join(args.modules)}")
            run = {"date": datetime.now(timezone.utc).strftime("%Y-%m-%d"), "wall_s": round(wall),
                       "load_min": round(min(load.samples), 1), "load_max": round(max(load.samples), 1)}
            if len(args.modules) > 1:
                run["note"] = f"one run for {' '.join(args.modules)}"
        res = results(work)
        record = load_record()  # as it is now: other runs may have written it while this one ran
        for module in args.modules:
            if module in res:
                record_module(record, module, res[module], args.tests, run)
        save_record(record)
    print(summary_table(record))
    write_report(record)
    return 0


if __name__ == "__main__":
    sys.exit(main())
