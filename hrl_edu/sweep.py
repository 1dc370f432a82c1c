"""Sweeps: many runs (configs x seeds) from one spec file, in parallel, resumable, recorded.

    hrl-edu sweep SPEC --out DIR [--backend local|ray] [--workers N] [--address ADDR] [--quiet]

The spec (YAML or JSON; JSON needs nothing extra, YAML needs PyYAML)::

    name: her-ratio            # optional; default: the spec file's name
    algo: sac-her              # one of `hrl-edu train`'s algorithms
    env: PointReach-v0         # a goal env id
    steps: 20000               # env steps per run
    seeds: 3                   # a count (seeds 0, 1, 2) or a list: [0, 7, 11]
    env_kwargs: {}             # optional, passed to the env of every run
    preset: null               # optional, a named preset of the algorithm
    overrides:                 # optional, `--set` pairs shared by every run
      hidden: [64, 64]
      eval_every: 1000
    grid:                      # optional: the cartesian product of these values ...
      n_sampled_goal: [0, 4]
      lr: [0.001, 0.0003]
    configs:                   # ... and/or a list of override sets
      - {batch_size: 256}
      - {batch_size: 64, train_freq: 2}
      - {env.control: joint}   # an ``env.`` key is an env_kwargs entry of this config's runs

The runs are every config x every seed. A config is ``overrides``, then one entry of ``configs``, then one
point of ``grid`` (with both, every entry of ``configs`` is crossed with every grid point; with neither, the
sweep is one config over the seeds). Keys and values are those of ``hrl-edu train --set key=value``: a key is a
config field (``lr``) or ``section.field`` (``sac.lr``); a value is a number, a string, a boolean or a list
(``[64, 64]``, the same as ``"64,64"``). ``seed`` and ``total_steps`` are the sweep's own (``seeds``, ``steps``).
A key ``env.NAME`` is not a config field but an argument of the env's constructor for that config's runs (on top of
``env_kwargs``; its value as JSON, else a string), so that one sweep can compare env variants. A key ``arm``
names the config: its runs are ``DIR/<arm>_s<seed>`` instead of a name made of its keys.

The output directory::

    DIR/manifest.json                  what ran: the spec, and per run its config, seed, status
                                       (pending | running | done | failed | interrupted), wall time,
                                       attempts, final metrics, and the traceback of a failure
    DIR/<config>_s<seed>/              one run directory each (config.json, metrics.csv, checkpoint.pt, ...)
                                       named by the config's own keys: n_sampled_goal=4_lr=0.001_s0

Rerunning the same command continues an interrupted sweep: finished runs are skipped (their files are not
touched), unfinished ones continue from their last evaluation (``resume.pt``) or restart when they had none,
failed ones are tried again. Raising ``steps`` extends every run. A failing run is recorded with its traceback
and the others go on. One sweep process works in a directory at a time (``DIR/.sweep.lock``). Summarise
with ``hrl-edu report DIR`` (:mod:`hrl_edu.report`).

Backends: ``local`` is a process pool (spawned processes, one run each at a time; default: one per core);
``ray`` sends each run to a Ray cluster as a 1-CPU task (``pip install "ray[default]"``): without
``--address`` it starts a local Ray, with ``--address HOST:PORT`` (or ``ray://HOST:10001``, or ``auto``) it
joins a running cluster, whose nodes need hrl-edu installed and ``DIR`` on a shared filesystem (a cluster
with token authentication also needs ``RAY_AUTH_MODE=token`` and its token, see Ray's docs). A Ray address
where nothing answers fails within seconds.

From Python::

    from hrl_edu import sweep
    manifest = sweep.run_sweep("sweeps/her.yaml", "runs/her", workers=2)
"""

from __future__ import annotations

import contextlib
import datetime
import difflib
import hashlib
import itertools
import json
import os
import re
import socket
import sys
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path

#: a config's optional name: its runs are DIR/<arm>_s<seed> (else a label made of its keys); not a config field
ARM_KEY = "arm"
#: the keys a spec may have
SPEC_KEYS = ("name", "algo", "env", "steps", "seeds", "grid", "configs", "overrides", "env_kwargs", "preset")
REQUIRED_KEYS = ("algo", "env", "steps", "seeds")
#: override keys the sweep sets itself (with the spec key to use instead)
RESERVED = {"seed": "seeds", "total_steps": "steps", "algo": "algo", "env_id": "env"}
#: a config key with this prefix is an env constructor argument (env.control -> env_kwargs["control"])
ENV_PREFIX = "env."
#: seconds to wait for a Ray address to answer before giving up
RAY_CONNECT_TIMEOUT = 3.0
#: attempts (about a second each) of ray.init to reach a cluster's GCS at an address that accepts connections
RAY_CONNECT_RETRIES = 4


class SweepError(ValueError):
    """A bad spec, a sweep directory that holds another sweep, or a backend that cannot start."""


# -------------------------------------------------------------------------------------------------
# The spec
# -------------------------------------------------------------------------------------------------


@dataclass
class Job:
    """One run of a sweep: a config and a seed, trained into ``DIR/name``."""

    name: str
    seed: int
    config: dict[str, str]
    """The config's own overrides (from ``configs`` and ``grid``): what tells it from the others."""
    overrides: dict[str, str]
    """Everything passed to ``train`` as ``--set`` pairs: ``overrides`` of the spec, then ``config``."""
    env_kwargs: dict = field(default_factory=dict)
    """The env's constructor arguments: the spec's ``env_kwargs``, then the config's ``env.`` keys."""


@dataclass
class Spec:
    """A checked spec: every key normalised (seeds a list, values ``--set`` strings)."""

    name: str
    algo: str
    env: str
    steps: int
    seeds: list[int]
    configs: list[dict[str, str]]
    overrides: dict[str, str] = field(default_factory=dict)
    env_kwargs: dict = field(default_factory=dict)
    preset: str | None = None

    def jobs(self) -> list[Job]:
        """Every (config, seed), configs outermost, with unique deterministic directory names."""
        labels = _labels(self.configs)
        jobs = []
        for cfg, label in zip(self.configs, labels, strict=True):
            both = {k: v for k, v in {**self.overrides, **cfg}.items() if k != ARM_KEY}
            sets = {k: v for k, v in both.items() if not k.startswith(ENV_PREFIX)}
            env = {**self.env_kwargs, **{k[len(ENV_PREFIX):]: _env_value(v) for k, v in both.items()
                                         if k.startswith(ENV_PREFIX)}}
            jobs += [Job(f"{label}_s{seed}", seed, dict(cfg), sets, env) for seed in self.seeds]
        return jobs


def _env_value(text: str):
    """An ``env.`` value (a ``--set`` string) as the env gets it: JSON (numbers, true/false, lists), else the text."""
    if text == "none":
        return None
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def load_spec(source: str | Path | dict, check: bool = True) -> Spec:
    """Read a spec (a YAML/JSON file, or a dict) and check it; raises :class:`SweepError` naming the problem.

    ``check=True`` also checks the algorithm, the env, the preset and every override key against the
    algorithm's config fields (it makes the env once); values are checked by each run.
    """
    if isinstance(source, dict):
        data, default_name = source, "sweep"
    else:
        path = Path(source)
        if not path.is_file():
            raise SweepError(f"spec file {path} does not exist")
        data, default_name = _read_spec_file(path), path.stem
    spec = parse_spec(data, default_name)
    if check:
        check_spec(spec)
    return spec


def _read_spec_file(path: Path) -> dict:
    text = path.read_text()
    suffix = path.suffix.lower()
    if suffix == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise SweepError(f"{path} is not valid JSON: {exc}") from None
    else:
        try:
            import yaml
        except ImportError:
            if suffix in (".yaml", ".yml"):
                raise SweepError(
                    f"{path} is YAML, which needs PyYAML: pip install pyyaml (or write the spec as JSON)"
                ) from None
            try:
                data = json.loads(text)
            except json.JSONDecodeError as exc:
                raise SweepError(f"{path} is not valid JSON ({exc}); for YAML, pip install pyyaml") from None
        else:
            try:
                data = yaml.safe_load(text)
            except yaml.YAMLError as exc:
                raise SweepError(f"{path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise SweepError(f"{path}: a spec is a mapping of keys ({', '.join(SPEC_KEYS)}); got {type(data).__name__}")
    return data


def parse_spec(data: dict, default_name: str = "sweep") -> Spec:
    """Check a spec's structure and normalise it (no imports of torch or the envs)."""
    if not isinstance(data, dict):
        raise SweepError(f"a spec is a mapping; got {type(data).__name__}")
    for key in data:
        if key not in SPEC_KEYS:
            close = difflib.get_close_matches(str(key), SPEC_KEYS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise SweepError(f"unknown key {key!r} in the spec{hint}; allowed keys: {', '.join(SPEC_KEYS)}")
    missing = [k for k in REQUIRED_KEYS if k not in data]
    if missing:
        raise SweepError(f"the spec is missing {', '.join(repr(k) for k in missing)} (required: {', '.join(REQUIRED_KEYS)})")

    name = data.get("name") or default_name
    if not isinstance(name, str):
        raise SweepError(f"name must be a string; got {name!r}")
    for key in ("algo", "env"):
        if not isinstance(data[key], str) or not data[key]:
            raise SweepError(f"{key} must be a non-empty string; got {data[key]!r}")
    steps = _positive_int(data["steps"], "steps")
    seeds = _seeds(data["seeds"])
    preset = data.get("preset")
    if preset is not None and not isinstance(preset, str):
        raise SweepError(f"preset must be a string or null; got {preset!r}")
    env_kwargs = data.get("env_kwargs") or {}
    if not isinstance(env_kwargs, dict):
        raise SweepError(f"env_kwargs must be a mapping; got {env_kwargs!r}")

    base = _override_dict(data.get("overrides") or {}, "overrides")
    configs: list[dict[str, str]] = [{}]
    if "configs" in data:
        raw = data["configs"]
        if not isinstance(raw, list):
            raise SweepError(f"configs must be a list of override mappings; got {type(raw).__name__}")
        if not raw:
            raise SweepError("configs is empty: it would make no runs (leave it out for a single config)")
        configs = [_override_dict(c if c is not None else {}, f"configs[{i}]") for i, c in enumerate(raw)]
    if "grid" in data:
        grid = data["grid"]
        if not isinstance(grid, dict):
            raise SweepError(f"grid must be a mapping of key -> list of values; got {type(grid).__name__}")
        if not grid:
            raise SweepError("grid is empty: it would make no runs (give each key a list of values, or leave it out)")
        axes = []
        for key, values in grid.items():
            where = f"grid.{key}"
            if not isinstance(values, list):
                raise SweepError(f"{where} must be a list of values; got {values!r} (write [{values!r}] for one value)")
            if not values:
                raise SweepError(f"{where} is an empty list: the grid would make no runs")
            texts = [_text(v, where) for v in values]
            if len(set(texts)) != len(texts):
                raise SweepError(f"{where} repeats a value: {values!r}")
            axes.append([(str(key), t) for t in texts])
        points = [dict(p) for p in itertools.product(*axes)]
        for i, cfg in enumerate(configs):
            both = sorted(set(cfg) & set(map(str, grid)))
            if both:
                raise SweepError(f"{', '.join(both)} set by both grid and configs[{i}]: keep it in one of them")
        configs = [{**cfg, **pt} for cfg in configs for pt in points]
    for cfg in configs:
        for key in {**base, **cfg}:
            _check_reserved(key)
    seen: dict[str, int] = {}
    for i, cfg in enumerate(configs):
        full = json.dumps({**base, **cfg}, sort_keys=True)
        if full in seen:
            raise SweepError(f"configs {seen[full]} and {i} are the same config ({full}): each would run twice")
        seen[full] = i
    return Spec(name, data["algo"], data["env"], steps, seeds, configs, base, dict(env_kwargs), preset)


def check_spec(spec: Spec) -> None:
    """Check the algorithm, env, preset and override keys against the real configs (makes the env once)."""
    import dataclasses

    from hrl_edu import train

    if spec.algo not in train.ALGORITHMS:
        close = difflib.get_close_matches(spec.algo, list(train.ALGORITHMS), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise SweepError(f"unknown algorithm {spec.algo!r}{hint}; allowed: {', '.join(sorted(train.ALGORITHMS))}")
    try:
        env = train.make_env(spec.env, **spec.env_kwargs)
    except (ValueError, TypeError) as exc:
        raise SweepError(f"env {spec.env!r} with env_kwargs {spec.env_kwargs}: {exc}") from None
    seen = [spec.env_kwargs]
    for job in spec.jobs():  # each config's env variant (its env. keys) is made once too
        if job.env_kwargs not in seen:
            seen.append(job.env_kwargs)
            try:
                train.make_env(spec.env, **job.env_kwargs).close()
            except (ValueError, TypeError) as exc:
                raise SweepError(f"config {_label(job.config)}: env {spec.env!r} with env_kwargs {job.env_kwargs}: "
                                 f"{exc}") from None
    try:
        sections = train.ALGORITHMS[spec.algo].defaults(env, spec.preset)
    except (ValueError, KeyError) as exc:
        raise SweepError(f"preset {spec.preset!r}: {exc}") from None
    finally:
        env.close()
    fields = {"train": {f.name for f in dataclasses.fields(train.TrainConfig)}}
    fields.update({s: {f.name for f in dataclasses.fields(c)} for s, c in sections.items()})
    allowed = sorted(f"{s}.{n}" for s, names in fields.items() for n in names)
    for i, cfg in enumerate(spec.configs):
        for key in {**spec.overrides, **cfg}:
            if key.startswith(ENV_PREFIX) or key == ARM_KEY:
                continue  # an env constructor argument (checked by making the env above), or the arm's name
            sec, _, name = key.rpartition(".")
            ok = name in fields.get(sec, ()) if sec else any(name in names for names in fields.values())
            if not ok:
                where = "overrides" if key in spec.overrides and key not in cfg else f"config {i} ({_label(cfg)})"
                close = difflib.get_close_matches(key, allowed + sorted({n for v in fields.values() for n in v}), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise SweepError(f"{where}: {key!r} is not a config field of {spec.algo}{hint}; allowed: {', '.join(allowed)}")


def _check_reserved(key: str) -> None:
    name = key.rpartition(".")[2]
    if name in RESERVED:
        raise SweepError(f"{key!r} cannot be overridden in a sweep: use the spec key {RESERVED[name]!r}")


def _positive_int(value, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value) or value < 1:
        raise SweepError(f"{what} must be a positive integer; got {value!r}")
    return int(value)


def _seeds(value) -> list[int]:
    if isinstance(value, bool):
        raise SweepError(f"seeds must be a count or a list of integers; got {value!r}")
    if isinstance(value, int):
        if value < 1:
            raise SweepError(f"seeds: {value} makes no runs; give a count >= 1 (seeds 0..n-1) or a list of seeds")
        return list(range(value))
    if isinstance(value, list):
        if not value:
            raise SweepError("seeds is an empty list: it would make no runs")
        if any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in value):
            raise SweepError(f"seeds must be non-negative integers; got {value!r}")
        if len(set(value)) != len(value):
            raise SweepError(f"seeds repeats a seed: {value!r}")
        return list(value)
    raise SweepError(f"seeds must be a count or a list of integers; got {value!r}")


def _override_dict(value, where: str) -> dict[str, str]:
    if not isinstance(value, dict):
        raise SweepError(f"{where} must be a mapping of key -> value; got {value!r}")
    out = {}
    for key, v in value.items():
        if not isinstance(key, str) or not key:
            raise SweepError(f"{where}: keys must be config field names; got {key!r}")
        out[key] = _text(v, f"{where}.{key}")
    return out


def _text(value, where: str) -> str:
    """A spec value as the string ``--set key=value`` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "none"
    if isinstance(value, (int, str)):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)) and all(isinstance(v, (int, float, str)) and not isinstance(v, bool) for v in value):
        return ",".join(_text(v, where) for v in value)
    raise SweepError(f"{where}: a value is a number, string, boolean or list of numbers; got {value!r}")


def _label(cfg: dict[str, str]) -> str:
    if ARM_KEY in cfg:
        return re.sub(r"[^A-Za-z0-9._=+-]", "-", cfg[ARM_KEY])
    if not cfg:
        return "default"
    text = "_".join(f"{k}={v}" for k, v in cfg.items())
    return re.sub(r"[^A-Za-z0-9._=+-]", "-", text.replace(",", "-"))


def _labels(configs: list[dict[str, str]], max_len: int = 80) -> list[str]:
    labels = [_label(c) for c in configs]
    counts = {lab: labels.count(lab) for lab in labels}
    out = []
    for cfg, lab in zip(configs, labels, strict=True):
        if counts[lab] > 1 or len(lab) > max_len:
            digest = hashlib.sha1(json.dumps(cfg, sort_keys=True).encode()).hexdigest()[:8]
            lab = f"{lab[: max_len - 9]}-{digest}"
        out.append(lab)
    return out


# -------------------------------------------------------------------------------------------------
# One run (executed in a worker process)
# -------------------------------------------------------------------------------------------------


def run_job(job: dict) -> dict:
    """Train one run of a sweep; never raises: a failure comes back with its traceback.

    ``job``: out, algo, env, steps, seed, overrides, env_kwargs, preset and ``mode`` (fresh | resume | restart).
    """
    start = time.perf_counter()
    out = Path(job["out"])
    try:
        from hrl_edu import train

        if job["mode"] in ("resume", "warm"):
            try:
                train.train(job["algo"], job["env"], steps=job["steps"], out=out,
                            resume=True if job["mode"] == "resume" else "warm", progress=False)
            except train.InconsistentResume:
                # stopped between the two saves of an evaluation: checkpoint.pt is ahead of resume.pt, so continue
                # from the checkpoint with empty replay buffers (config.json records the warm restart)
                train.train(job["algo"], job["env"], steps=job["steps"], out=out, resume="warm", progress=False)
        else:
            train.train(job["algo"], job["env"], steps=job["steps"], seed=job["seed"], out=out,
                        overrides=job["overrides"], preset=job["preset"], env_kwargs=job["env_kwargs"],
                        progress=False, overwrite=job["mode"] == "restart")
        last = train.read_metrics(out)[-1]
        final = {k: last[k] for k in ("env_steps", "eval_success_rate", "eval_return") if k in last}
        return {"status": "done", "wall_s": time.perf_counter() - start, "final": final, "error": None}
    except BaseException as exc:  # noqa: BLE001  (a run's failure is data; KeyboardInterrupt ends the worker)
        if isinstance(exc, KeyboardInterrupt):
            raise
        return {"status": "failed", "wall_s": time.perf_counter() - start, "final": None,
                "error": traceback.format_exc()}


def run_state(run_dir: Path, steps: int) -> tuple[str, int]:
    """``(state, env_steps)`` of a run directory: ``done`` (its metrics reach ``steps``, and a checkpoint, if
    there is one, is of that step), ``resume`` (has resume.pt),
    ``warm`` (a checkpoint and metrics at the same step but no resume.pt, as in a fresh clone: continued
    with empty replay buffers, see :func:`hrl_edu.train.train`), ``restart`` (something there but nothing
    to continue from) or ``fresh`` (nothing there)."""
    from hrl_edu import train

    metrics, ckpt, res, cfg = (run_dir / n for n in ("metrics.csv", "checkpoint.pt", "resume.pt", "config.json"))
    last = 0
    if metrics.exists():
        try:
            rows = train.read_metrics(run_dir)
            last = int(rows[-1]["env_steps"]) if rows else 0
        except (OSError, ValueError, KeyError):
            last = 0
    # trained to the end: with its final checkpoint, or with none (a finished run whose checkpoint was pruned before
    # shipping keeps its metrics and must not be trained again)
    if last >= steps and (not ckpt.exists() or _checkpoint_steps(ckpt) == last):
        return "done", last
    if res.exists() and cfg.exists():
        return "resume", last
    if last > 0 and cfg.exists() and ckpt.exists() and _checkpoint_steps(ckpt) == last:
        return "warm", last  # a clone: checkpoint and metrics, no replay buffers (kept out of git)
    if any(p.exists() for p in (metrics, ckpt, res, cfg)):
        return "restart", last
    return "fresh", 0


def _checkpoint_steps(path: Path) -> int | None:
    import torch

    try:
        return int(torch.load(path, map_location="cpu", weights_only=False)["env_steps"])
    except Exception:  # noqa: BLE001  (an unreadable checkpoint is not a finished run)
        return None


# -------------------------------------------------------------------------------------------------
# Backends: submit(job) -> handle, wait() -> [(handle, result)], close()
# -------------------------------------------------------------------------------------------------


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # macOS, Windows
        return os.cpu_count() or 1


def _worker_init() -> None:
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(var, "1")


@contextlib.contextmanager
def _main_hidden():
    """Keep spawned workers from re-running the caller's script (they need hrl_edu only, never ``__main__``).

    Without this a script calling :func:`run_sweep` outside ``if __name__ == "__main__":`` would run again
    in every worker (how ``spawn`` prepares a child). The flip side: an algorithm registered by the script
    itself is unknown to the workers; add it to :data:`hrl_edu.algorithms.ALGORITHMS`.
    """
    main = sys.modules.get("__main__")
    saved = {k: main.__dict__[k] for k in ("__file__", "__spec__") if main is not None and k in main.__dict__}
    try:
        if "__file__" in saved:
            del main.__file__
        if "__spec__" in saved:
            main.__spec__ = None
        yield
    finally:
        if main is not None:
            main.__dict__.update(saved)


class LocalBackend:
    """One single-process pool per worker slot (spawn: no forked torch or GL state).

    A run whose process dies (killed, out of memory, ``os._exit``) breaks only its own pool: that run is recorded
    as failed and the slot gets a new process, while the runs in the other slots go on. (One shared pool would
    fail every run in flight when one process dies.)
    """

    def __init__(self, workers: int):
        import concurrent.futures as cf
        import multiprocessing
        from concurrent.futures.process import BrokenProcessPool

        self._cf, self._broken = cf, BrokenProcessPool
        self.workers = workers
        self._ctx = multiprocessing.get_context("spawn")
        self._pools: list = [None] * workers
        self._slot: dict = {}  # future -> index of its pool

    def _new_pool(self):
        return self._cf.ProcessPoolExecutor(1, mp_context=self._ctx, initializer=_worker_init)

    def submit(self, job: dict):
        busy = set(self._slot.values())
        free = [i for i in range(self.workers) if i not in busy]
        if not free:
            raise RuntimeError(f"all {self.workers} workers are busy: wait() for a result before submitting")
        i = free[0]
        if self._pools[i] is None:  # first use, or its process died and broke it
            self._pools[i] = self._new_pool()
        with _main_hidden():  # submit spawns the worker process
            fut = self._pools[i].submit(run_job, job)
        self._slot[fut] = i
        return fut

    def wait(self, timeout: float = 1.0) -> list:
        if not self._slot:
            return []
        done, _ = self._cf.wait(list(self._slot), timeout=timeout, return_when=self._cf.FIRST_COMPLETED)
        out = []
        for fut in done:
            i = self._slot.pop(fut)
            try:
                out.append((fut, fut.result()))
            except self._broken as exc:
                self._pools[i].shutdown(wait=False, cancel_futures=True)
                self._pools[i] = None
                out.append((fut, _crashed(f"the worker process died ({exc}); killed, or out of memory?")))
            except Exception as exc:  # noqa: BLE001
                out.append((fut, _crashed(f"{type(exc).__name__}: {exc}")))
        return out

    def close(self, cancel: bool = False) -> None:
        for pool in self._pools:
            if pool is not None:
                pool.shutdown(wait=not cancel, cancel_futures=cancel)


class RayBackend:
    """Each run a 1-CPU Ray task (on a local Ray, or on the cluster at ``address``)."""

    def __init__(self, workers: int | None, address: str | None):
        # joining a cluster: ray.init retries a silent GCS ~1 s at a time, 20 times by default (read at import)
        retries_set = address not in (None, "local") and "RAY_NUM_REDIS_GET_RETRIES" not in os.environ
        if retries_set:
            os.environ["RAY_NUM_REDIS_GET_RETRIES"] = str(RAY_CONNECT_RETRIES)
        try:
            import ray
        except ImportError:
            raise SweepError(
                'the ray backend needs Ray: pip install "ray[default]" (or use --backend local)'
            ) from None
        finally:
            if retries_set:
                del os.environ["RAY_NUM_REDIS_GET_RETRIES"]
        self.ray = ray
        self._owns = False
        if not ray.is_initialized():
            if address not in (None, "auto", "local"):
                check_ray_address(address)
            kwargs = {"include_dashboard": False, "log_to_driver": False}
            if address is None or address == "local":  # a new local Ray, even when one runs already
                address, kwargs["num_cpus"] = "local", workers or default_workers()
            try:
                ray.init(address=address, **kwargs)
            except ConnectionError as exc:
                if address == "auto":
                    raise SweepError(f"--address auto: {exc} (start one with `ray start --head`)") from None
                raise SweepError(
                    f"could not join a Ray cluster at {address!r} ({exc}). Something answers there, but not a Ray "
                    "head that accepts us: give the address `ray start --head` prints (HOST:6379 by default), and for "
                    "a cluster with token authentication (Ray's default) export RAY_AUTH_MODE=token with its token "
                    "in ~/.ray/auth_token or RAY_AUTH_TOKEN"
                ) from None
            self._owns = True
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.workers = workers or max(1, cpus)
        self._remote = ray.remote(num_cpus=1, max_retries=0)(run_job)
        self._pending: list = []

    def submit(self, job: dict):
        ref = self._remote.remote(job)
        self._pending.append(ref)
        return ref

    def wait(self, timeout: float = 1.0) -> list:
        if not self._pending:
            return []
        done, self._pending = self.ray.wait(self._pending, num_returns=1, timeout=timeout)
        out = []
        for ref in done:
            try:
                out.append((ref, self.ray.get(ref)))
            except Exception as exc:  # noqa: BLE001  (the worker died: a Ray error, not the run's)
                out.append((ref, _crashed(f"Ray task failed: {type(exc).__name__}: {exc}")))
        return out

    def close(self, cancel: bool = False) -> None:
        if cancel:
            for ref in self._pending:
                self.ray.cancel(ref, force=True)
        if self._owns:
            self.ray.shutdown()


def check_ray_address(address: str, timeout: float = RAY_CONNECT_TIMEOUT) -> None:
    """Raise :class:`SweepError` within ``timeout`` seconds when nothing answers at a Ray address.

    (``ray.init`` itself retries an unreachable address for minutes.)
    """
    text = address[len("ray://"):] if address.startswith("ray://") else address
    host, _, port = text.rpartition(":")
    if not host:
        host, port = text, "10001" if address.startswith("ray://") else "6379"
    try:
        port_n = int(port)
    except ValueError:
        raise SweepError(f"Ray address {address!r} is not HOST:PORT, ray://HOST:PORT or auto") from None
    try:
        socket.create_connection((host.strip("[]"), port_n), timeout=timeout).close()
    except OSError as exc:
        raise SweepError(
            f"the Ray address {address!r} does not answer ({exc}; waited {timeout:.0f} s). Is the cluster up? "
            "Start one with `ray start --head` and pass the address it prints, or leave --address out for a local Ray."
        ) from None


def _crashed(message: str) -> dict:
    return {"status": "failed", "wall_s": None, "final": None, "error": message}


def make_backend(backend: str, workers: int | None, address: str | None):
    if backend == "local":
        if address:
            raise SweepError("--address is for --backend ray")
        return LocalBackend(workers or default_workers())
    if backend == "ray":
        return RayBackend(workers, address)
    raise SweepError(f"unknown backend {backend!r}; allowed: local, ray")


# -------------------------------------------------------------------------------------------------
# The sweep
# -------------------------------------------------------------------------------------------------


def _now() -> str:
    return datetime.datetime.now().isoformat(timespec="seconds")


def _write_json(path: Path, data: dict) -> None:
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, path)


def _prepare_manifest(spec: Spec, out: Path, jobs: list[Job]) -> dict:
    """The manifest to continue from (checking that ``out`` holds this sweep), or a new one."""
    path = out / "manifest.json"
    old = json.loads(path.read_text()) if path.exists() else None
    if old is not None:
        for key in ("algo", "env", "env_kwargs", "preset"):
            if old["spec"].get(key) != json.loads(json.dumps(getattr(spec, key))):
                raise SweepError(
                    f"{out} holds a sweep with {key}={old['spec'].get(key)!r}, not {getattr(spec, key)!r}: "
                    "choose another --out (or delete it)"
                )
    old_runs = {r["name"]: r for r in (old or {}).get("runs", [])}
    runs = []
    for job in jobs:
        rec = old_runs.get(job.name)
        if rec is not None and rec.get("overrides") != job.overrides:
            raise SweepError(
                f"{out / job.name} was run with overrides {rec.get('overrides')}, but the spec now gives "
                f"{job.overrides}: choose another --out (or delete that run)"
            )
        if rec is None:
            rec = {"name": job.name, "seed": job.seed, "config": job.config, "overrides": job.overrides,
                   **({"env_kwargs": job.env_kwargs} if job.env_kwargs != spec.env_kwargs else {}),
                   "status": "pending", "attempts": 0, "wall_s": 0.0, "started": None, "finished": None,
                   "resumed_from": None, "final": None, "error": None}
        runs.append(rec)
    from hrl_edu import train

    return {
        "name": spec.name,
        "spec": asdict(spec),
        "created": (old or {}).get("created", _now()),
        "updated": _now(),
        "hrl_edu_version": train.runs.package_version(),
        "commit": train.git_commit(),
        "backend": (old or {}).get("backend"),
        "runs": runs,
    }


def run_sweep(
    spec: str | Path | dict | Spec,
    out: str | Path,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    progress: bool = True,
) -> dict:
    """Run (or continue) a sweep into ``out``; returns the manifest (also in ``out/manifest.json``).

    Does not raise for failing runs: they are ``failed`` in the manifest, with their traceback.
    """
    if not isinstance(spec, Spec):
        spec = load_spec(spec)
    out = Path(out).resolve()
    jobs = spec.jobs()
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out {out} is a file")
    out.mkdir(parents=True, exist_ok=True)
    with _Lock(out / ".sweep.lock"):
        return _run(spec, out, jobs, backend, workers, address, progress)


class _Lock:
    """One sweep process per directory: a second one (same host, process alive) is refused."""

    def __init__(self, path: Path):
        self.path = path

    def __enter__(self):
        host = socket.gethostname()
        if self.path.exists():
            try:
                held = json.loads(self.path.read_text())
            except (OSError, json.JSONDecodeError):
                held = {}
            if held.get("host") == host and held.get("pid") != os.getpid() and _alive(held.get("pid")):
                raise SweepError(
                    f"another sweep (pid {held['pid']}) is running in {self.path.parent}; wait for it or stop it "
                    f"(a stale lock: delete {self.path})"
                )
        self.path.write_text(json.dumps({"pid": os.getpid(), "host": host, "since": _now()}))
        return self

    def __exit__(self, *exc):
        self.path.unlink(missing_ok=True)


def _alive(pid) -> bool:
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _run(spec: Spec, out: Path, jobs: list[Job], backend: str, workers: int | None, address: str | None,
         progress: bool) -> dict:
    manifest = _prepare_manifest(spec, out, jobs)
    records = {r["name"]: r for r in manifest["runs"]}
    path = out / "manifest.json"

    todo = []
    for job in jobs:
        rec = records[job.name]
        state, last = run_state(out / job.name, spec.steps)
        if state == "done":
            if rec["status"] != "done":  # finished, but the sweep was stopped before it recorded so
                rec.update(status="done", error=None, finished=rec.get("finished") or _now())
            continue
        rec["status"] = "pending"
        todo.append((job, state, last))

    n_done = sum(r["status"] == "done" for r in manifest["runs"])
    if not todo:
        _write_json(path, manifest)
        if progress:
            print(f"sweep {spec.name}: all {len(jobs)} runs already done in {out}")
        return manifest

    be = make_backend(backend, workers, address)
    manifest["backend"] = {"name": backend, "workers": be.workers, "address": address}
    _write_json(path, manifest)
    slots = min(be.workers, len(todo))
    from tqdm.auto import tqdm

    tty = hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
    bar = tqdm(total=len(jobs), initial=n_done, desc=f"sweep {spec.name}", unit="run", disable=not progress,
               dynamic_ncols=True, mininterval=0.5 if tty else 30.0)
    queue = list(todo)
    running: dict = {}
    n_failed = 0
    t0 = time.perf_counter()

    def note():
        bar.set_postfix_str(f"done {n_done}, running {len(running)}, failed {n_failed}, pending {len(queue)}")

    try:
        while queue or running:
            while queue and len(running) < slots:
                job, state, last = queue.pop(0)
                mode = state  # fresh | resume | restart
                rec = records[job.name]
                rec.update(status="running", started=_now(), attempts=rec.get("attempts", 0) + 1,
                           resumed_from=last if mode in ("resume", "warm") else None, error=None)
                handle = be.submit({"out": str(out / job.name), "algo": spec.algo, "env": spec.env,
                                    "steps": spec.steps, "seed": job.seed, "overrides": job.overrides,
                                    "env_kwargs": job.env_kwargs, "preset": spec.preset, "mode": mode})
                running[handle] = job
                _write_json(path, manifest)
            note()
            for handle, result in be.wait(timeout=1.0):
                job = running.pop(handle)
                rec = records[job.name]
                rec.update(status=result["status"], finished=_now(), final=result["final"], error=result["error"])
                if result["wall_s"] is not None:
                    rec["wall_s"] = round(rec.get("wall_s", 0.0) + result["wall_s"], 3)
                manifest["updated"] = _now()
                _write_json(path, manifest)
                if result["status"] == "done":
                    n_done += 1
                    succ = (result["final"] or {}).get("eval_success_rate")
                    msg = f"done   {job.name} ({result['wall_s']:.1f} s" + (f", success {succ:.2f})" if succ is not None else ")")
                else:
                    n_failed += 1
                    last_line = (result["error"] or "").strip().splitlines()[-1:] or ["?"]
                    msg = f"FAILED {job.name}: {last_line[0]} (traceback in {path.name})"
                bar.update(1)
                note()
                if progress:
                    bar.write(msg)
    except BaseException:
        for job in running.values():
            records[job.name].update(status="interrupted", finished=_now())
        manifest["updated"] = _now()
        _write_json(path, manifest)
        bar.close()
        be.close(cancel=True)
        raise
    bar.close()
    be.close()
    manifest["wall_s"] = round(time.perf_counter() - t0, 3)
    manifest["updated"] = _now()
    _write_json(path, manifest)
    if progress:
        failed = [r["name"] for r in manifest["runs"] if r["status"] == "failed"]
        print(f"sweep {spec.name}: {n_done}/{len(jobs)} done, {len(failed)} failed"
              + (f" ({', '.join(failed)})" if failed else "") + f"; manifest {path}")
    return manifest


def summary(manifest: dict) -> dict[str, int]:
    """Counts of runs per status."""
    counts: dict[str, int] = {}
    for r in manifest["runs"]:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    return counts
