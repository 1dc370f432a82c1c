"""Run directories: the files a run leaves, how they are read back, and where a run came from.

A *run directory* holds everything needed to load a run back, and nothing else is needed::

    config.json        what ran: algorithm, env, seed, every config field, version, commit
    metrics.csv        one row per evaluation: env_steps, episodes, eval_success_rate, eval_return,
                       wall_s, train_success_rate and the mean losses since the previous row
    checkpoint.pt      the agent's weights and optimisers (small; what data/ ships)
    resume.pt          replay buffers and random states (only needed by --resume)

Writes are atomic (a temporary file, then ``os.replace``), so a killed run leaves the previous evaluation's files.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import subprocess
from dataclasses import asdict
from pathlib import Path

import torch

from hrl_edu.agent import AlgoSpec, TrainConfig


class InconsistentResume(ValueError):
    """resume.pt and checkpoint.pt of a run directory are at different env steps (stopped between two saves)."""


def git_commit(root: str | Path | None = None) -> str:
    """The commit of the hrl-edu checkout, or ``unknown``; ``-dirty+src.<hash>`` when it differs from that commit.

    Dirty means a source file (``hrl_edu/``, ``benchmarks/``, ``tools/``, an experiment's script
    ``experiments/*/*.py``, ``pyproject.toml``, ``constraints.txt``) changed *or* is untracked: a run made with a new, uncommitted module is not clean, while
    outputs (``data/``, run directories, an experiment's regenerated README) never make it dirty. ``<hash>`` is the first
    12 hex digits of the SHA-256 of every ``.py`` file of the package (path and bytes), so two runs with the same
    dirty tree carry the same tag. ``root``: the checkout (default: the one this package was loaded from)."""
    import hashlib

    root = Path(__file__).resolve().parent.parent if root is None else Path(root)
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if sha.returncode != 0:
            return "unknown"
        # an experiment's script (one that drives another library) is source; its spec and README are not
        source = ["--", "hrl_edu", "benchmarks", "tools", ":(glob)experiments/**/*.py", "pyproject.toml",
                  "constraints.txt"]
        tracked = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", *source], cwd=root,
                                 capture_output=True, text=True, timeout=10)
        untracked = subprocess.run(["git", "ls-files", "--others", "--exclude-standard", *source], cwd=root,
                                   capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    if not (tracked.stdout.strip() or untracked.stdout.strip()):
        return sha.stdout.strip()
    h = hashlib.sha256()
    for f in sorted((root / "hrl_edu").rglob("*.py")):
        h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes())
    return f"{sha.stdout.strip()}-dirty+src.{h.hexdigest()[:12]}"


def atomic_torch_save(obj, path: Path) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(obj, tmp)
    os.replace(tmp, path)


def write_metrics(path: Path, rows: list[dict]) -> None:
    cols: list[str] = []
    for row in rows:
        cols.extend(k for k in row if k not in cols)
    tmp = path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=cols)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)


def _number(text: str):
    if text == "":
        return float("nan")  # a column that row has no value for (e.g. a loss before the first update)
    try:
        return int(text)
    except ValueError:
        return float(text)


def read_metrics(run_dir: str | Path) -> list[dict[str, float]]:
    """The rows of a run's metrics.csv as dicts of numbers (ints stay ints; empty cells become NaN).

    A row with fewer or more cells than the header (a truncated or garbled file) or a cell that is not a
    number raises ValueError naming the file, the line and the column: nothing is silently read as NaN.
    """
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist: not a run directory, or no evaluation yet")
    rows = []
    try:
        with path.open(newline="") as fh:
            reader = csv.DictReader(fh)
            for row in reader:
                line = reader.line_num
                if None in row or None in row.values():
                    n = len([v for k, v in row.items() if k is not None and v is not None]) + len(row.get(None) or [])
                    raise ValueError(f"{path}, line {line}: {n} cells, the header has {len(reader.fieldnames)} "
                                     "(a truncated or corrupt row)")
                parsed = {}
                for k, v in row.items():
                    try:
                        parsed[k] = _number(v)
                    except ValueError:
                        raise ValueError(f"{path}, line {line}, column {k!r}: {v!r} is not a number") from None
                rows.append(parsed)
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"{path} is not a readable metrics file ({type(exc).__name__}: {exc})") from None
    if rows and "env_steps" not in rows[0]:
        raise ValueError(f"{path} has no env_steps column (columns: {list(rows[0])}): not a metrics.csv of hrl-edu")
    return rows


def sections_to_json(sections: dict) -> dict:
    return {name: asdict(cfg) for name, cfg in sections.items()}


def sections_from_json(spec: AlgoSpec, env, data: dict, preset: str | None) -> dict:
    sections = spec.defaults(env, preset)
    for name, cfg in sections.items():
        if name not in data:
            raise ValueError(f"config.json has no section {name!r} (sections: {sorted(data)})")
        known = {f.name for f in dataclasses.fields(cfg)}
        unknown = set(data[name]) - known
        if unknown:
            raise ValueError(f"config.json section {name!r} has unknown fields {sorted(unknown)}")
        kwargs = {k: tuple(v) if isinstance(getattr(cfg, k), tuple) and isinstance(v, list) else v for k, v in data[name].items()}
        # a field the saved run predates takes the value that run had, not today's default (SAVED_BEFORE)
        legacy = {k: v for k, v in getattr(type(cfg), "SAVED_BEFORE", {}).items() if k not in kwargs}
        sections[name] = type(cfg)(**{**legacy, **kwargs})
    return sections


def read_config(run_dir: Path) -> tuple[dict, TrainConfig]:
    """config.json of a run directory and its TrainConfig; ValueError naming the file when it is corrupt."""
    cfg_path = run_dir / "config.json"
    try:
        data = json.loads(cfg_path.read_text())
        train_cfg = TrainConfig(**data["train"])
        if not isinstance(data["sections"], dict):
            raise TypeError(f"'sections' is a {type(data['sections']).__name__}, not a mapping")
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{cfg_path} is not valid JSON ({exc}): the file is corrupt") from None
    except KeyError as exc:
        raise ValueError(f"{cfg_path} is not a valid hrl-edu config: it has no field {exc}") from None
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{cfg_path} is not a valid hrl-edu config: {exc}") from None
    return data, train_cfg


def load_torch(path: Path, fields: tuple[str, ...]) -> dict:
    """``torch.load`` of checkpoint.pt / resume.pt; ValueError naming the file when it cannot be read."""
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:  # noqa: BLE001  (pickle, zip and EOF errors all mean a damaged file)
        raise ValueError(f"{path} could not be loaded ({type(exc).__name__}: {exc}): the file is corrupt or "
                         "truncated") from None
    missing = [f for f in fields if not isinstance(state, dict) or f not in state]
    if missing:
        raise ValueError(f"{path} has no {', '.join(missing)}: not a {path.name} written by hrl-edu")
    return state


#: what only training needs in a learner's state: optimiser moments (``opt``, ``*_opt``) and target networks
#: (``*_target``)
_TRAINING_ONLY = ("_opt", "_target")


def _training_only(key) -> bool:
    return isinstance(key, str) and (key == "opt" or key.endswith(_TRAINING_ONLY))


def slim_state(state):
    """An agent's ``state_dict()`` without what only training needs (optimiser state, target networks).

    What is left (actors, critics, temperatures, normalisers, counters) is what greedy evaluation, the instruments
    and the videos use: about a quarter of a DDPG checkpoint. :func:`load_run` rebuilds the rest (targets equal to
    their online networks, fresh optimisers); training cannot continue from it."""
    if isinstance(state, dict):
        return {k: slim_state(v) for k, v in state.items() if not _training_only(k)}
    if isinstance(state, (list, tuple)):
        return type(state)(slim_state(v) for v in state)
    return state


def unslim(slim, fresh):
    """``fresh`` (a newly built agent's state) with ``slim``'s values: a missing ``X_target`` takes ``X``'s values,
    a missing optimiser keeps the fresh one."""
    if isinstance(fresh, dict) and isinstance(slim, dict):
        out = {}
        for k, v in fresh.items():
            if k in slim:
                out[k] = unslim(slim[k], v)
            elif isinstance(k, str) and k.endswith("_target") and k[: -len("_target")] in slim:
                out[k] = unslim(slim[k[: -len("_target")]], v)
            else:
                out[k] = v
        return out
    if isinstance(fresh, (list, tuple)) and isinstance(slim, (list, tuple)) and len(fresh) == len(slim):
        return type(fresh)(unslim(a, b) for a, b in zip(slim, fresh, strict=True))
    return slim


def slim_checkpoint(run_dir: str | Path) -> tuple[int, int]:
    """Rewrite ``run_dir/checkpoint.pt`` as an evaluation-only checkpoint (:func:`slim_state`); returns its size in
    bytes before and after. ``hrl-edu slim RUN_DIR`` on the command line."""
    path = Path(run_dir) / "checkpoint.pt"
    if not path.exists():
        raise FileNotFoundError(f"{run_dir} has no checkpoint.pt to slim")
    state = load_torch(path, ("agent", "env_steps"))
    before = path.stat().st_size
    if not state.get("slim"):
        atomic_torch_save({"agent": slim_state(state["agent"]), "env_steps": state["env_steps"], "slim": True}, path)
    return before, path.stat().st_size


def refuse_slim(path: Path, ckpt: dict) -> None:
    if ckpt.get("slim"):
        raise ValueError(f"{path} is an evaluation-only checkpoint (`hrl-edu slim`: no optimiser state or target "
                         "networks), so training cannot continue from it; load it with load_run / `hrl-edu eval`, "
                         "or train the run again")



def read_rows(out: Path) -> list[dict]:
    return read_metrics(out) if (out / "metrics.csv").exists() else []


def package_version() -> str:
    from hrl_edu import __version__

    return __version__


def command_line(algo, env_id, cfg: TrainConfig, overrides, preset, env_kwargs=None) -> str:
    parts = ["hrl-edu", "train", algo, env_id, "--steps", str(cfg.total_steps), "--seed", str(cfg.seed)]
    if preset:
        parts += ["--preset", preset]
    for k, v in (env_kwargs or {}).items():
        text = v if isinstance(v, str) and v.strip() == v and v else json.dumps(v, separators=(",", ":"))
        parts += ["--env-kwarg", f"{k}={text}"]
    for k, v in (overrides or {}).items():
        parts += ["--set", f"{k}={v}"]
    return " ".join(parts)

