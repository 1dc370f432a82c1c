"""Mutation testing of the maths modules with mutmut (the last result, written up: data/benchmarks/mutation.md).

    python tools/mutate.py                                # every module of MODULES, against the fast tests
    python tools/mutate.py --modules shaping her          # some of them
    python tools/mutate.py --modules shaping --tests tests/test_curriculum_shaping.py   # against some tests
    python tools/mutate.py --report-only                  # print the last results' table

mutmut reads its settings from ``[tool.mutmut]`` of the pyproject.toml in the directory it runs in. So that a run
can name its modules and tests without editing the project's file, it runs in ``build/mutate``: links to the
project's folders and a pyproject.toml whose ``[tool.mutmut]`` is the project's, with ``only_mutate`` and the test
selection of this run. mutmut keeps its results there (``build/mutate/mutants``) and tries each mutant once, so a
stopped run continues where it stopped; ``--fresh`` starts over.

Each mutant runs only the tests that executed its function in mutmut's first (stats) run, on ``--max-children``
processes (default 1: the machines are shared).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parent.parent
WORK = ROOT / "build" / "mutate"
#: the maths modules (hrl_edu/NAME.py)
MODULES = ["her", "hac", "ddpg", "sac", "nets", "fast_update", "shaping", "curriculum", "curiosity",
           "regularisation", "rchac", "report", "envs/adapter", "diagnostics", "exercises"]
#: what mutmut's statuses mean here
KILLED = {"killed", "caught by type check", "timeout", "segfault"}


def _stage(modules: list[str], tests: list[str]) -> None:
    WORK.mkdir(parents=True, exist_ok=True)
    for name in ("hrl_edu", "tests", "data", "experiments", "tutorials", "tools", "docs", "benchmarks",
                 "README.md", "constraints.txt", "Makefile"):
        link = WORK / name
        if not link.exists():
            link.symlink_to(ROOT / name)
    with open(ROOT / "pyproject.toml", "rb") as f:
        cfg = tomllib.load(f)["tool"]["mutmut"]
    cfg["only_mutate"] = [f"hrl_edu/{m}.py" for m in modules]
    cfg["pytest_add_cli_args_test_selection"] = tests
    lines = ["[tool.mutmut]"] + [f"{k} = {json.dumps(v)}" for k, v in cfg.items()]
    (WORK / "pyproject.toml").write_text("\n".join(lines) + "\n")


def results() -> dict[str, dict[str, str]]:
    """{module: {mutant name: status}} from the last run's files."""
    sys.path.insert(0, str(WORK))
    from mutmut.stats import status_by_exit_code

    out: dict[str, dict[str, str]] = {}
    for meta in sorted((WORK / "mutants" / "hrl_edu").rglob("*.py.meta")):
        module = meta.relative_to(WORK / "mutants" / "hrl_edu").as_posix()[: -len(".py.meta")]
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        out[module] = {k: status_by_exit_code[v] for k, v in codes.items()}
    return out


def diff(mutant: str) -> str:
    """The mutant's diff (``mutmut show``)."""
    res = subprocess.run([sys.executable, "-m", "mutmut", "show", mutant], cwd=WORK, capture_output=True, text=True)
    return res.stdout


def summary_table(res: dict[str, dict[str, str]]) -> str:
    rows = ["| module | mutants | killed | survived | not run (no test reached it / not yet) | score |",
            "| --- | ---: | ---: | ---: | ---: | ---: |"]
    for module, statuses in res.items():
        c = Counter(statuses.values())
        killed = sum(c[s] for s in KILLED)
        tried = killed + c["survived"]
        score = f"{killed / tried:.0%}" if tried else "-"
        rows.append(f"| {module} | {len(statuses)} | {killed} | {c['survived']} | "
                    f"{len(statuses) - tried} | {score} |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--modules", nargs="+", default=MODULES, help="modules of hrl_edu (default: the maths modules)")
    ap.add_argument("--tests", nargs="*", default=[], help="test files or ids (default: the fast tests)")
    ap.add_argument("--max-children", type=int, default=1)
    ap.add_argument("--fresh", action="store_true", help="forget the last results")
    ap.add_argument("--report-only", action="store_true", help="print the last results' table only")
    args = ap.parse_args(argv)
    unknown = [m for m in args.modules if m not in MODULES]
    if unknown:
        ap.error(f"unknown module(s) {unknown}; allowed: {' '.join(MODULES)}")
    if not args.report_only:
        if args.fresh:
            shutil.rmtree(WORK / "mutants", ignore_errors=True)
        _stage(args.modules, args.tests)
        env = {**os.environ, "HRL_EDU_BUDGET": "smoke", "PYTHONPATH": ""}
        start = time.time()
        names = [f"hrl_edu.{m.replace('/', '.')}.*" for m in args.modules]
        subprocess.run([sys.executable, "-m", "mutmut", "run", "--max-children", str(args.max_children), *names],
                       cwd=WORK, env=env, check=False)
        print(f"mutmut: {time.time() - start:.0f} s for {' '.join(args.modules)}")
    print(summary_table({m: s for m, s in results().items() if m in args.modules}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
