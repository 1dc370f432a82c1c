"""Time each tutorial, run top to bottom at a budget: ``python tools/time_tutorials.py --budget standard``.

The notebooks run as ``tests/test_notebooks.py`` runs them (nbclient, a fresh ``python3`` kernel per notebook, its
working folder ``tutorials/``), one at a time, in the order given (default: all of ``tutorials/``). The executed copies
go to ``--out`` (default ``build/times/``) and so do the runs and videos (``HRL_EDU_OUT``): ``tutorials/`` is never
written. A record of the times (seconds, whether each finished, the first line and cell of an error, the load average
at start and end) is written as JSON (``--record``, default ``OUT/times.json``) after every notebook.

Torch takes as many threads as the process has CPUs unless ``OMP_NUM_THREADS`` says otherwise; on a machine that
other processes keep busy set ``OMP_NUM_THREADS=1`` (as ``make test`` does): two threads made tutorial 01's SAC updates
about ten times slower on a busy 2-core machine. The variable is recorded with the times.

On Linux the kernel is put in this command's scheduler group (its autogroup niceness): jupyter_client starts each
kernel in a session of its own, which would otherwise run at niceness 0 whatever this command's priority.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

ROOT = Path(__file__).resolve().parent.parent
TUTORIALS = ROOT / "tutorials"
#: recorded with the times (torch's threads per process: hrl_edu.agent.default_torch_threads reads OMP_NUM_THREADS)
THREAD_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS")


def loadavg() -> list[float] | None:
    try:
        return [float(x) for x in Path("/proc/loadavg").read_text().split()[:3]]
    except OSError:
        return None


def autogroup_nice(pid: int | str = "self") -> int | None:
    try:
        return int(Path(f"/proc/{pid}/autogroup").read_text().split()[-1])
    except (OSError, ValueError, IndexError):
        return None


def join_my_priority(pid: int) -> None:
    """Give the kernel's scheduler group (a new session: jupyter_client starts it with setsid) this process's niceness."""
    mine = autogroup_nice()
    if mine is None or autogroup_nice(pid) == mine:
        return
    try:
        Path(f"/proc/{pid}/autogroup").write_text(str(mine))
    except OSError as err:
        print(f"  (could not set the kernel's scheduler group to nice {mine}: {err})", file=sys.stderr)


def run_one(path: Path, out: Path, hang_s: int) -> dict:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=hang_s, kernel_name="python3", resources={"metadata": {"path": str(TUTORIALS)}})
    entry = {"notebook": path.name, "load_start": loadavg()}
    start = time.perf_counter()
    try:
        with client.setup_kernel():
            pid = getattr(client.km.provisioner, "pid", None)
            if pid:
                join_my_priority(pid)
                entry["kernel_autogroup_nice"] = autogroup_nice(pid)
            for index, cell in enumerate(nb.cells):
                entry["cell"] = index
                client.execute_cell(cell, index)
        entry.update(finished=True, error=None)
        entry.pop("cell")
    except CellExecutionError as err:
        lines = [ln for ln in str(err).splitlines() if ln.strip()]
        first = next((ln for ln in reversed(lines) if ln and not ln.startswith((" ", "-"))), lines[-1] if lines else "")
        entry.update(finished=False, error=first)
    except Exception as err:  # a hang (timeout) or a dead kernel
        entry.update(finished=False, error=f"{type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}")
    entry["seconds"] = round(time.perf_counter() - start, 1)
    entry["load_end"] = loadavg()
    nbformat.write(nb, out / path.name)
    return entry


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("notebooks", nargs="*", help="names in tutorials/ (e.g. 00 or 00_setup_and_rendering.ipynb); default all")
    ap.add_argument("--budget", default="standard", help="HRL_EDU_BUDGET for the notebooks (default standard)")
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "times", help="executed copies and runs (default build/times)")
    ap.add_argument("--record", type=Path, default=None, help="the JSON record (default OUT/times.json)")
    ap.add_argument("--hang", type=int, default=3 * 3600, help="a cell running this many seconds is hung (default 3 h)")
    args = ap.parse_args(argv)

    paths = sorted(TUTORIALS.glob("*.ipynb"))
    if args.notebooks:
        chosen = []
        for name in args.notebooks:
            match = [p for p in paths if p.name == name or p.name.startswith(name + "_")]
            if len(match) != 1:
                ap.error(f"{name!r} names {len(match)} tutorials")
            chosen += match
        paths = chosen
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    record_path = args.record or out / "times.json"
    os.environ["HRL_EDU_BUDGET"] = args.budget
    os.environ["HRL_EDU_OUT"] = str(out / "runs")

    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    except OSError:
        commit = ""
    record = {
        "budget": args.budget,
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "commit": commit or None,
        "command": "".join(f"{v}={os.environ[v]} " for v in THREAD_VARS if v in os.environ)
        + "python tools/time_tutorials.py --budget " + args.budget + "".join(" " + n for n in args.notebooks),
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(terse=True), "python": platform.python_version(),
                    **{v: os.environ.get(v) for v in THREAD_VARS}, "autogroup_nice": autogroup_nice()},
        "notebooks": [],
    }
    for path in paths:
        print(f"{path.name}: running at HRL_EDU_BUDGET={args.budget} (load {loadavg()})", flush=True)
        entry = run_one(path, out, args.hang)
        record["notebooks"].append(entry)
        state = "finished" if entry["finished"] else f"FAILED in cell {entry['cell']}: {entry['error']}"
        print(f"{path.name}: {entry['seconds']:.1f} s, {state} (load {entry['load_start']} -> {entry['load_end']})", flush=True)
        record_path.write_text(json.dumps(record, indent=1) + "\n")
    return 0 if all(e["finished"] for e in record["notebooks"]) else 1


if __name__ == "__main__":
    sys.exit(main())
