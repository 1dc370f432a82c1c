"""hrl-edu SAC+HER against stable-baselines3 SAC + HerReplayBuffer, matched settings, in one run.

    nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py                  # PointReach-v0, 6000 steps x 3 seeds (4-7 min)
    nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env PointReach-v0 --steps 6000 --seeds 3 --eval-every 1000
    nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4   # 15000 steps x 3 seeds (~20 min)
    nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env all        # both (FetchReach only if installed)
    python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --quick                    # smoke check, about a minute
    nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --profile        # where the time of one env step goes

Needs the ``bench`` extra (``pip install stable-baselines3``); FetchReach needs gymnasium-robotics.

What it does, per env, per seed, per library (one training at a time, each in a fresh process so that
neither library inherits the other's warm caches or allocator state; the order alternates by seed):

* trains SAC+HER with the same settings (network widths, batch, gradient steps per env step, learning
  starts, learning rate, gamma, tau, entropy autotuning from alpha=1 with target -dim(A), HER
  ``future`` with n_sampled_goal=4, buffer size, seed, one torch thread);
* evaluates greedily every ``--eval-every`` env steps on the same fixed episodes for both libraries
  (hrl-edu's own schedule: episodes seeded 10000+i on a separate env, success = info["is_success"]
  at the last step; SB3: a callback doing exactly that, ``deterministic=True``);
* times the training loop, excluding evaluation for both (and hrl-edu's checkpoint/metrics writes
  at each evaluation, reported separately since SB3 does no such writes).

Timing wrappers are installed at runtime in the worker process only (they wrap, never change, the
library functions). Results: printed tables plus JSON and CSV under ``data/sac_her_vs_sb3/``, and every run as
an hrl-edu run directory (``config.json``, ``metrics.csv``) in ``data/sac_her_vs_sb3/<env>_<tag>_<stamp>/``, where
the experiments ``sac_her_vs_sb3`` and ``sac_her_defaults`` judge them by the protocol (``hrl-edu report --compare
NAME``). ``--to-runs FILE.json`` writes the run directories of an earlier invocation's JSON. ``--profile`` writes to
``data/benchmarks/``.

FetchReach-v4 with gymnasium-robotics 1.4.2 fails on mujoco >= 3.12 (``mjtJoint`` members stop comparing
equal to numpy ints, so ``assert joint_type in (mjJNT_HINGE, mjJNT_SLIDE)`` fails in
``gymnasium_robotics.utils.mujoco_utils``). Unless ``--no-fetch-patch``, the script then applies the
package's fix, :func:`hrl_edu.envs.robotics.fix_joint_type_comparison` (that module sees ``mujoco`` with
``mjtJoint`` members as plain ints, so every joint-type comparison there is int against int). Nothing on
disk changes.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import datetime as _dt
import functools
import json
import multiprocessing as mp
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "data" / "sac_her_vs_sb3"
PROFILES = ROOT / "data" / "benchmarks"

POINT = "hrl_edu/PointReach-v0"
FETCH = "FetchReach-v4"

# Per-env default budgets (env steps, evaluation period). FetchReach: SB3 alone measured 0.80 greedy
# success after 10k steps with gamma .95, lr 1e-3, net [64, 64] (these settings) and 1.00 at 15k with its
# defaults; 10k lands on the knee of the curve, so the default runs to 15k (evaluations include 10k).
DEFAULT_BUDGET = {POINT: (6000, 1000), FETCH: (15000, 2500)}
QUICK_BUDGET = {POINT: (1500, 500), FETCH: (1500, 500)}

# The matched settings (hrl-edu field name -> value). SB3 gets the same numbers under its own names.
MATCHED = {
    "hidden": (64, 64),
    "batch_size": 256,
    "learning_starts": 1000,
    "train_freq": 1,
    "gradient_steps": 1,
    "lr": 1e-3,
    "gamma": 0.95,
    "tau": 0.005,
    "buffer_size": 1_000_000,
    "n_sampled_goal": 4,
    "her_strategy": "future",
    "alpha_init": 1.0,  # SB3 ent_coef="auto" starts at 1.0
    "autotune": True,
    "target_entropy": None,  # both: -dim(A)
    "final_init": None,  # both: PyTorch's default init of the last layers (SB3's, and hrl-edu's flat default)
    "sb3_inputs": "dict",  # SB3 only: "dict" = MultiInputPolicy's flattened dict; "obs+goal" = hrl-edu's inputs
    "defaults": "matched",  # "own": each library at its own defaults (the fields above are then not passed)
}
HRL_EDU_FIELDS = [k for k in MATCHED if k not in ("sb3_inputs", "defaults")]
EVAL_SEED = 10_000
EVAL_EPISODES = 20
#: hrl-edu's env steps/s over SB3's at these matched settings that the package aims for
SPEED_TARGET = 2.5
#: ... and with each library at its own defaults (``--defaults own``)
SPEED_TARGET_OWN = 1.5
#: with ``--defaults own`` the learning-phase rate counts from here (SB3 starts updating at 100, hrl-edu at 1000)
OWN_LEARNING_FROM = 1000
TORCH_THREADS = 1


# -------------------------------------------------------------------------------------------------
# FetchReach: availability and the runtime fix
# -------------------------------------------------------------------------------------------------


def _patch_mujoco_utils() -> None:
    """Make gymnasium-robotics compare joint types as ints: the package's fix (hrl_edu.envs.robotics)."""
    from hrl_edu.envs import robotics

    robotics.fix_joint_type_comparison()


def setup_env(env_id: str, fetch_patch: bool) -> None:
    """Register the env's package in this process (and patch gymnasium-robotics if asked)."""
    import gymnasium as gym

    import hrl_edu.envs  # noqa: F401  (registers hrl_edu/*)

    if env_id == FETCH:
        import gymnasium_robotics

        gym.register_envs(gymnasium_robotics)
        if fetch_patch:
            _patch_mujoco_utils()


def fetch_status(allow_patch: bool) -> tuple[bool, bool, str]:
    """(usable, patched, message) for FetchReach-v4 in this environment."""
    try:
        import gymnasium_robotics  # noqa: F401
    except ImportError:
        return False, False, "FetchReach-v4 skipped: gymnasium-robotics is not installed (pip install gymnasium-robotics)"
    import gymnasium as gym
    import mujoco

    ver = f"gymnasium-robotics {_version('gymnasium_robotics')}, mujoco {mujoco.__version__}"
    setup_env(FETCH, fetch_patch=False)
    try:
        env = gym.make(FETCH)
        env.reset(seed=0)
        env.close()
        return True, False, f"FetchReach-v4 works unpatched ({ver})"
    except AssertionError:
        first = traceback.format_exc().strip().splitlines()
        where = next((ln.strip() for ln in first if "mujoco_utils.py" in ln), "mujoco_utils")
        where = "gymnasium_robotics/utils/mujoco_utils.py" + where.split("mujoco_utils.py\"")[-1]
        broken = (f"FetchReach-v4 FAILS unpatched ({ver}): AssertionError at {where} "
                  "(mjtJoint members vs numpy ints)")
    except Exception as exc:  # anything else: report, do not try to fix
        return False, False, f"FetchReach-v4 FAILS ({ver}): {type(exc).__name__}: {exc}"
    if not allow_patch:
        return False, False, broken + "; --no-fetch-patch given, so it is skipped"
    try:
        _patch_mujoco_utils()
        env = gym.make(FETCH)
        env.reset(seed=0)
        env.step(env.action_space.sample())
        env.close()
    except Exception as exc:
        return False, False, broken + f"; the int patch did not help either ({type(exc).__name__}: {exc})"
    return True, True, broken + "; RUN WITH the in-script int patch of gymnasium_robotics.utils.mujoco_utils"


# -------------------------------------------------------------------------------------------------
# Workers (each runs in a fresh process)
# -------------------------------------------------------------------------------------------------


def _load() -> tuple[float, float, float]:
    return tuple(round(x, 2) for x in os.getloadavg())


def _peak_rss_mb() -> float:
    """Peak resident memory of this (fresh, one-run) worker process, MB (Linux reports ru_maxrss in KiB)."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run_hrl_edu_readable(env_id: str, seed: int, steps: int, eval_every: int, fetch_patch: bool, matched: dict) -> dict:
    """hrl-edu with ``sac.fast_update=false``: the readable update the tutorials show, line by line."""
    return run_hrl_edu(env_id, seed, steps, eval_every, fetch_patch, matched, fast_update=False)


def run_hrl_edu(env_id: str, seed: int, steps: int, eval_every: int, fetch_patch: bool, matched: dict,
                fast_update: bool = True, extra: dict | None = None, label: str | None = None) -> dict:
    """One hrl-edu run: the matched settings (or its own defaults), then ``extra`` (a ``--variant``'s ``--set`` pairs)."""
    MATCHED.update(matched)  # a spawned process re-imports this module with the defaults
    setup_env(env_id, fetch_patch)
    import torch

    from hrl_edu import train

    torch.set_num_threads(TORCH_THREADS)
    clock = {"first": None, "eval": 0.0, "io": 0.0, "rows": []}
    orig_eval, orig_save, orig_write = train.evaluate, train.runs.atomic_torch_save, train.runs.write_metrics
    orig_run = train.FlatAgent.run_episode

    def run_episode(self, env, train, seed=None, on_step=None):  # noqa: A002 - the library's argument name
        if train and clock["first"] is None:
            clock["first"] = time.perf_counter()
        return orig_run(self, env, train, seed=seed, on_step=on_step)

    def evaluate(agent, env, episodes, seed):
        t = time.perf_counter()
        # training time so far, evaluation and I/O excluded
        clock["rows"].append((agent.env_steps, t - clock["first"] - clock["eval"] - clock["io"]))
        out = orig_eval(agent, env, episodes, seed)
        clock["eval"] += time.perf_counter() - t
        return out

    def timed_io(fn):
        def wrapped(*a, **k):
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                clock["io"] += time.perf_counter() - t

        return wrapped

    train.FlatAgent.run_episode = run_episode
    train.evaluate = evaluate
    train.runs.atomic_torch_save = timed_io(orig_save)  # the run-directory writes train() makes
    train.runs.write_metrics = timed_io(orig_write)

    overrides = {} if MATCHED["defaults"] == "own" else {k: _fmt(MATCHED[k]) for k in HRL_EDU_FIELDS}
    overrides.update(extra or {})
    overrides.update(eval_every=str(eval_every), eval_episodes=str(EVAL_EPISODES), eval_seed=str(EVAL_SEED),
                     torch_threads=str(TORCH_THREADS), fast_update=str(fast_update).lower())
    tmp = Path(tempfile.mkdtemp(prefix="bench_hrl_"))
    load0 = _load()
    t0 = time.perf_counter()
    try:
        run_dir = train.train("sac-her", env_id, steps=steps, seed=seed, out=tmp / "run", overrides=overrides,
                              progress=False)
        t1 = time.perf_counter()
        metrics = train.read_metrics(run_dir)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    train_s = t1 - clock["first"] - clock["eval"] - clock["io"]
    rows = []
    for m, (n, ts) in zip(metrics, clock["rows"], strict=True):
        assert int(m["env_steps"]) == n, (m["env_steps"], n)
        rows.append({"env_steps": n, "success": float(m["eval_success_rate"]), "return": float(m["eval_return"]),
                     "train_s": ts})
    return {
        "lib": label or ("hrl-edu" if fast_update else READABLE), "overrides": overrides, "env": env_id, "seed": seed, "steps": int(metrics[-1]["env_steps"]),
        "train_s": train_s, "eval_s": clock["eval"], "io_s": clock["io"], "wall_s": t1 - t0,
        "setup_s": clock["first"] - t0, "rows": rows, "load_before": load0, "load_after": _load(),
        "peak_rss_mb": _peak_rss_mb(),
    }


def _sb3_evaluate(model, env, episodes: int, seed: int) -> tuple[float, float]:
    """Greedy episodes seeded seed+i; success = info["is_success"] at the last step (as hrl-edu)."""
    succ, rets = [], []
    for i in range(episodes):
        obs, info = env.reset(seed=seed + i)
        done, total = False, 0.0
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            done = terminated or truncated
        succ.append(float(info.get("is_success", 0.0)))
        rets.append(total)
    return float(np.mean(succ)), float(np.mean(rets))


def _obs_goal_extractor():
    """An SB3 features extractor that feeds [observation, desired_goal] only, as hrl-edu does."""
    import torch
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

    class ObsGoal(BaseFeaturesExtractor):
        def __init__(self, observation_space):
            dim = observation_space["observation"].shape[0] + observation_space["desired_goal"].shape[0]
            super().__init__(observation_space, features_dim=dim)

        def forward(self, obs):
            return torch.cat([obs["observation"], obs["desired_goal"]], dim=1)

    return ObsGoal


def build_sb3(env_id: str, seed: int):
    import gymnasium as gym
    from stable_baselines3 import SAC, HerReplayBuffer

    env = gym.make(env_id)
    m = MATCHED
    policy_kwargs = {} if m["defaults"] == "own" else {"net_arch": list(m["hidden"])}
    if m.get("sb3_inputs") == "obs+goal":
        policy_kwargs["features_extractor_class"] = _obs_goal_extractor()
    if m["defaults"] == "own":  # SB3's own defaults; HerReplayBuffer's are future with n_sampled_goal 4
        return SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer, policy_kwargs=policy_kwargs or None,
                   seed=seed, device="cpu", verbose=0)
    model = SAC(
        "MultiInputPolicy",
        env,
        learning_rate=m["lr"],
        buffer_size=m["buffer_size"],
        learning_starts=m["learning_starts"],
        batch_size=m["batch_size"],
        tau=m["tau"],
        gamma=m["gamma"],
        train_freq=m["train_freq"],
        gradient_steps=m["gradient_steps"],
        ent_coef="auto",  # learned, starting from 1.0
        target_entropy="auto",  # -dim(A)
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": m["n_sampled_goal"], "goal_selection_strategy": m["her_strategy"]},
        policy_kwargs=policy_kwargs,
        seed=seed,
        device="cpu",
        verbose=0,
    )
    return model


def run_sb3_matched(env_id: str, seed: int, steps: int, eval_every: int, fetch_patch: bool, matched: dict) -> dict:
    """SB3 at the matched settings inside a ``--defaults own`` run (so that hrl-edu's matched variant has a partner)."""
    return run_sb3(env_id, seed, steps, eval_every, fetch_patch, {**matched, "defaults": "matched"}, label=SB3_MATCHED)


def run_sb3(env_id: str, seed: int, steps: int, eval_every: int, fetch_patch: bool, matched: dict,
            label: str = "SB3") -> dict:
    MATCHED.update(matched)
    setup_env(env_id, fetch_patch)
    import gymnasium as gym
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    torch.set_num_threads(TORCH_THREADS)
    eval_env = gym.make(env_id)

    class Eval(BaseCallback):
        def __init__(self):
            super().__init__()
            self.next_eval, self.eval_s, self.rows = eval_every, 0.0, []
            self.t_start = self.t_end = None

        def _on_training_start(self):
            self.t_start = time.perf_counter()

        def _on_step(self):
            # Called right after env.step of step num_timesteps (updates so far: steps before it).
            if self.num_timesteps >= self.next_eval or self.num_timesteps >= steps:
                t = time.perf_counter()
                ts = t - self.t_start - self.eval_s
                s, r = _sb3_evaluate(self.model, eval_env, EVAL_EPISODES, EVAL_SEED)
                self.rows.append({"env_steps": int(self.num_timesteps), "success": s, "return": r, "train_s": ts})
                while self.next_eval <= self.num_timesteps:
                    self.next_eval += eval_every
                self.eval_s += time.perf_counter() - t
            return True

        def _on_training_end(self):
            self.t_end = time.perf_counter()

    load0 = _load()
    t0 = time.perf_counter()
    model = build_sb3(env_id, seed)
    cb = Eval()
    model.learn(total_timesteps=steps, callback=cb, progress_bar=False)
    t1 = time.perf_counter()
    eval_env.close()
    return {
        "lib": label, "env": env_id, "seed": seed, "steps": int(model.num_timesteps),
        "settings": {"net_arch": model.policy.net_args["net_arch"], "learning_starts": model.learning_starts,
                     "lr": model.learning_rate, "gamma": model.gamma, "batch_size": model.batch_size, "tau": model.tau},
        "train_s": cb.t_end - cb.t_start - cb.eval_s, "eval_s": cb.eval_s, "io_s": 0.0, "wall_s": t1 - t0,
        "setup_s": cb.t_start - t0, "rows": cb.rows, "load_before": load0, "load_after": _load(),
        "peak_rss_mb": _peak_rss_mb(),
    }


READABLE = "hrl-edu readable"
SB3_MATCHED = "SB3 matched"
#: hrl-edu (fast_update, its default), hrl-edu with fast_update=false (the tutorials' code), SB3
WORKERS = {"hrl-edu": run_hrl_edu, READABLE: run_hrl_edu_readable, "SB3": run_sb3}


def _in_fresh_process(fn, *args):
    ctx = mp.get_context("spawn")
    with cf.ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
        return pool.submit(fn, *args).result()


# -------------------------------------------------------------------------------------------------
# Profile: where one env step's time goes
# -------------------------------------------------------------------------------------------------


class _Timers:
    def __init__(self):
        self.t: dict[str, float] = {}
        self.n: dict[str, int] = {}
        self.on = False

    def wrap(self, name, fn):
        def wrapped(*a, **k):
            if not self.on:
                return fn(*a, **k)
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                self.t[name] = self.t.get(name, 0.0) + time.perf_counter() - t
                self.n[name] = self.n.get(name, 0) + 1

        return wrapped


def profile_hrl_edu(env_id: str, steps: int, fetch_patch: bool, matched: dict, top: int) -> dict:
    """Time act, env.step, buffer add, HER sample and update per env step in the learning phase."""
    MATCHED.update(matched)
    setup_env(env_id, fetch_patch)
    import cProfile
    import io
    import pstats

    import torch

    from hrl_edu import her, train
    from hrl_edu.replay import EpisodeReplay
    from hrl_edu.sac import SAC

    torch.set_num_threads(TORCH_THREADS)
    T = _Timers()
    env = train.make_env(env_id)
    sections = train._algo("sac-her").defaults(env, None)
    cfg = train.TrainConfig(seed=0)
    train.apply_overrides(sections, cfg, {k: _fmt(MATCHED[k]) for k in HRL_EDU_FIELDS})
    torch.manual_seed(0)
    agent = train._algo("sac-her").build(env, sections, 0)
    env.step = T.wrap("env.step", env.step)
    agent.learner.act = T.wrap("act (SAC.act)", agent.learner.act)
    agent.buffer.add = T.wrap("buffer add (EpisodeReplay.add)", agent.buffer.add)
    agent.buffer.end_episode = T.wrap("buffer end_episode", agent.buffer.end_episode)
    her.sample_her_batch = T.wrap("HER sample (sample_her_batch)", her.sample_her_batch)
    agent.learner.update = T.wrap("update (SAC.update)", agent.learner.update)
    assert isinstance(agent.buffer, EpisodeReplay) and isinstance(agent.learner, SAC)

    env.reset(seed=0)
    while agent.env_steps < MATCHED["learning_starts"]:  # warm-up, not profiled
        agent.run_episode(env, train=True)
    n0 = agent.env_steps
    T.on = True
    prof = cProfile.Profile()
    t = time.perf_counter()
    prof.enable()
    while agent.env_steps < n0 + steps:
        agent.run_episode(env, train=True)
    prof.disable()
    total = time.perf_counter() - t
    T.on = False
    n = agent.env_steps - n0
    s = io.StringIO()
    pstats.Stats(prof, stream=s).sort_stats("tottime").print_stats(top)
    # cProfile roughly doubles the time of small Python calls; a second pass without it gives true rates.
    t = time.perf_counter()
    T.t.clear()
    T.n.clear()
    T.on = True
    n1 = agent.env_steps
    while agent.env_steps < n1 + steps:
        agent.run_episode(env, train=True)
    total_plain = time.perf_counter() - t
    n_plain = agent.env_steps - n1
    parts = {k: v / n_plain * 1e6 for k, v in T.t.items()}
    parts["loop overhead (rest of run_episode)"] = total_plain / n_plain * 1e6 - sum(parts.values())
    return {"lib": "hrl-edu", "steps": n_plain, "us_per_step": total_plain / n_plain * 1e6, "parts_us": parts,
            "calls": dict(T.n), "cprofile": s.getvalue().replace(str(ROOT) + "/", ""), "cprofile_steps": n, "cprofile_s": total}


def profile_sb3(env_id: str, steps: int, fetch_patch: bool, matched: dict, top: int) -> dict:
    MATCHED.update(matched)
    setup_env(env_id, fetch_patch)
    import torch
    from stable_baselines3 import SAC

    torch.set_num_threads(TORCH_THREADS)
    T = _Timers()
    model = build_sb3(env_id, 0)
    model.learn(total_timesteps=MATCHED["learning_starts"], progress_bar=False)  # warm-up, not profiled
    venv = model.get_env()
    venv.step = T.wrap("env.step (VecEnv, Monitor)", venv.step)
    model._sample_action = T.wrap("act (_sample_action)", model._sample_action)
    model.replay_buffer.add = T.wrap("buffer add (HerReplayBuffer.add)", model.replay_buffer.add)
    model.replay_buffer.sample = T.wrap("HER sample (HerReplayBuffer.sample)", model.replay_buffer.sample)
    orig_train = SAC.train
    model.train = T.wrap("train() incl. sample", lambda *a, **k: orig_train(model, *a, **k))
    T.on = True
    t = time.perf_counter()
    model.learn(total_timesteps=steps, reset_num_timesteps=False, progress_bar=False)
    total = time.perf_counter() - t
    n = steps
    parts = {k: v / n * 1e6 for k, v in T.t.items()}
    parts["update (train() minus sample)"] = parts.pop("train() incl. sample") - parts["HER sample (HerReplayBuffer.sample)"]
    parts["loop overhead (rest of learn)"] = total / n * 1e6 - sum(parts.values())
    return {"lib": "SB3", "steps": n, "us_per_step": total / n * 1e6, "parts_us": parts, "calls": dict(T.n)}


# -------------------------------------------------------------------------------------------------
# Summaries and printing
# -------------------------------------------------------------------------------------------------


def _fmt(v) -> str:
    if isinstance(v, tuple):
        return ",".join(str(x) for x in v)
    return "none" if v is None else str(v)


def _version(dist: str) -> str:
    from importlib import metadata

    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


def _ms(values) -> tuple[float, float]:
    a = np.asarray(values, dtype=float)
    return float(a.mean()), float(a.std(ddof=1)) if a.size > 1 else 0.0


def _pm(values, fmt="{:.0f}") -> str:
    m, s = _ms(values)
    return f"{fmt.format(m)} ± {fmt.format(s)}"


def _learning_rate(run: dict, learning_starts: int) -> float:
    """Env steps/s after learning_starts (every step has an update): from the eval rows' train clocks."""
    rows = [r for r in run["rows"] if r["env_steps"] >= learning_starts]
    if len(rows) < 1:
        return float("nan")
    first = rows[0]
    steps = run["steps"] - first["env_steps"]
    secs = run["train_s"] - first["train_s"]
    return steps / secs if steps > 0 and secs > 0 else float("nan")


def _success_at(runs: list[dict], steps: list[int]) -> list[list[float]]:
    """Per evaluation step, the success of each run (runs in seed order)."""
    return [[next(r["success"] for r in run["rows"] if r["env_steps"] == n) for run in runs] for n in steps]


def _compare(a_runs: list[dict], b_runs: list[dict]) -> dict:
    """Greedy success of a against b at their common evaluations, on the protocol's two endpoints (the sustained
    score, the mean of the last 3 evaluations, and the mean over evaluations): Welch's interval, p and the
    Holm-adjusted verdict over both (:func:`hrl_edu.experiments.family_verdicts`), and the speed target's rule
    (difference >= -pooled sd)."""
    from hrl_edu import experiments

    steps = sorted(set.intersection(*(set(r["env_steps"] for r in run["rows"]) for run in a_runs + b_runs)))
    sa, sb = np.array(_success_at(a_runs, steps)).T, np.array(_success_at(b_runs, steps)).T   # (seeds, evals)
    ends = {"sustained": (lambda m: [experiments.sustained(row) for row in m]),
            "mean_over_evals": (lambda m: [float(row.mean()) for row in m])}
    pairs = {key: (f(sa), f(sb)) for key, f in ends.items()}
    rows = experiments.family_verdicts(list(pairs.values()))
    out = {"steps": steps}
    for (key, (xa, xb)), row in zip(pairs.items(), rows, strict=True):
        (ma, sda), (mb, sdb) = _ms(xa), _ms(xb)
        pooled = float(np.sqrt((sda ** 2 + sdb ** 2) / 2))
        out[key] = {"a": (ma, sda), "b": (mb, sdb), "diff": row["difference"], "pooled_sd": pooled,
                    "pass": row["difference"] >= -pooled, "welch95": (row["lo"], row["hi"]), "p": row["p"],
                    "p_holm": row["p_holm"], "verdict": row["verdict"]}
    return out


def summarise_variants(runs: list[dict], variants: list[str], learning_starts: int) -> dict:
    """Each ``--variant`` against the base hrl-edu run and SB3 of the same seeds: speed ratios per seed, success."""
    refs = ["hrl-edu", "SB3", SB3_MATCHED]
    by = {lib: [r for r in runs if r["lib"] == lib] for lib in [*refs, *variants]}
    out = {}
    for v in variants:
        d = {"overrides": by[v][0]["overrides"]}
        for ref in refs:
            if not by[ref]:
                continue
            d[f"ratio_vs_{ref}"] = _ms([a["steps"] / a["train_s"] / (b["steps"] / b["train_s"])
                                        for a, b in zip(by[v], by[ref], strict=True)])
            d[f"success_vs_{ref}"] = _compare(by[v], by[ref])
        d["steps_per_s"] = _ms([r["steps"] / r["train_s"] for r in by[v]])
        d["learning_phase_steps_per_s"] = _ms([_learning_rate(r, learning_starts) for r in by[v]])
        d["peak_rss_mb"] = _ms([r["peak_rss_mb"] for r in by[v]])
        d["success"] = [{"env_steps": n, "seeds": x} for n, x in
                        zip(d["success_vs_SB3"]["steps"], _success_at(by[v], d["success_vs_SB3"]["steps"]), strict=True)]
        out[v] = d
    return out


def print_variants(vs: dict) -> str:
    lines = ["Variants of hrl-edu (the base run's settings, then the variant's --set pairs), per seed against the base",
             "hrl-edu run and SB3 of the same seed. Success: sustained (mean of the last 3 evaluations) and mean over",
             "evaluations, difference with the pooled sd and Welch's 95 % interval (verdict Holm-adjusted over both).", "",
             "| variant | env steps/s | / hrl-edu base | / SB3 | / SB3 matched | sustained success | - base [Welch 95 %] "
             "| - SB3 (pooled sd) | - SB3 matched (pooled sd) | mean over evals | - base [Welch 95 %] | - SB3 (pooled sd) "
             "| - SB3 matched (pooled sd) | peak RSS MB |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for v, d in vs.items():
        cells = [v, f"{d['steps_per_s'][0]:.0f} ± {d['steps_per_s'][1]:.0f}"]
        for ref in ("hrl-edu", "SB3", SB3_MATCHED):
            r = d.get(f"ratio_vs_{ref}")
            cells.append(f"{r[0]:.2f}x ± {r[1]:.2f}" if r else "-")
        for key in ("sustained", "mean_over_evals"):
            b, sb = d.get("success_vs_hrl-edu", {}).get(key), d["success_vs_SB3"][key]
            sm = d.get(f"success_vs_{SB3_MATCHED}", {}).get(key)
            cells.append(f"{sb['a'][0]:.2f} ± {sb['a'][1]:.2f}")
            cells.append(f"{b['diff']:+.2f} [{b['welch95'][0]:+.2f}, {b['welch95'][1]:+.2f}] {b['verdict']}" if b else "-")
            for c in (sb, sm):
                cells.append(f"{c['diff']:+.2f} ({c['pooled_sd']:.2f}) {'pass' if c['pass'] else 'FAIL'}" if c else "-")
        cells.append(f"{d['peak_rss_mb'][0]:.0f}")
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for v, d in vs.items():
        own = ("eval_every", "eval_episodes", "eval_seed", "torch_threads", "fast_update")
        lines.append(f"{v}: --set {' '.join(f'{k}={x}' for k, x in d['overrides'].items() if k not in own)}")
        lines.append("  per evaluation (seeds): " + "; ".join(
            f"{row['env_steps']}: {' '.join(f'{x:.2f}' for x in row['seeds'])}" for row in d["success"]))
    text = "\n".join(lines)
    print(text, flush=True)
    return text


def summarise(env_id: str, runs: list[dict], learning_starts: int) -> dict:
    libs = [lib for lib in WORKERS if any(r["lib"] == lib for r in runs)]
    by = {lib: [r for r in runs if r["lib"] == lib] for lib in libs}
    out = {"env": env_id, "libs": {}}
    for lib, rs in by.items():
        rate = [r["steps"] / r["train_s"] for r in rs]
        rate_io = [r["steps"] / (r["train_s"] + r["io_s"]) for r in rs]
        lrate = [_learning_rate(r, learning_starts) for r in rs]
        out["libs"][lib] = {
            "steps_per_s": _ms(rate), "steps_per_s_incl_io": _ms(rate_io), "learning_phase_steps_per_s": _ms(lrate),
            "train_s": _ms([r["train_s"] for r in rs]), "eval_s": _ms([r["eval_s"] for r in rs]),
            "io_s": _ms([r["io_s"] for r in rs]), "wall_s": _ms([r["wall_s"] for r in rs]),
            "rates": rate, "rates_incl_io": rate_io, "learning_rates": lrate,
            "peak_rss_mb": _ms([r.get("peak_rss_mb", float("nan")) for r in rs]),
        }
    h, s = out["libs"]["hrl-edu"], out["libs"]["SB3"]
    # ratio per seed (same seed, adjacent runs: shares the machine load of that moment), then mean/sd
    out["ratio_steps_per_s"] = _ms([a / b for a, b in zip(h["rates"], s["rates"], strict=True)])
    out["ratio_steps_per_s_incl_io"] = _ms([a / b for a, b in zip(h["rates_incl_io"], s["rates"], strict=True)])
    out["ratio_learning_phase"] = _ms([a / b for a, b in zip(h["learning_rates"], s["learning_rates"], strict=True)])
    if READABLE in out["libs"]:  # the fast path against the readable one, per seed (adjacent runs)
        rd = out["libs"][READABLE]
        out["ratio_fast_readable"] = _ms([a / b for a, b in zip(h["rates"], rd["rates"], strict=True)])
        out["ratio_fast_readable_learning_phase"] = _ms(
            [a / b for a, b in zip(h["learning_rates"], rd["learning_rates"], strict=True)])
        out["ratio_readable_sb3"] = _ms([a / b for a, b in zip(rd["rates"], s["rates"], strict=True)])
        same = all(
            [row["success"] for row in a["rows"]] == [row["success"] for row in b["rows"]]
            for a, b in zip(by["hrl-edu"], by[READABLE], strict=True)
        )
        out["fast_readable_same_success"] = same
    table = []
    steps_h = [[r["env_steps"] for r in run["rows"]] for run in by["hrl-edu"]]
    steps_s = [[r["env_steps"] for r in run["rows"]] for run in by["SB3"]]
    common = sorted(set.intersection(*(set(x) for x in steps_h + steps_s)))
    for n in common:
        sh = [next(r["success"] for r in run["rows"] if r["env_steps"] == n) for run in by["hrl-edu"]]
        ss = [next(r["success"] for r in run["rows"] if r["env_steps"] == n) for run in by["SB3"]]
        table.append({"env_steps": n, "hrl_edu": _ms(sh), "sb3": _ms(ss), "diff": float(np.mean(sh) - np.mean(ss)),
                      "hrl_edu_seeds": sh, "sb3_seeds": ss})
    out["success"] = table
    if table:
        last = table[-1]
        pooled = float(np.sqrt((last["hrl_edu"][1] ** 2 + last["sb3"][1] ** 2) / 2))
        auc_h = [float(np.mean(col)) for col in zip(*[row["hrl_edu_seeds"] for row in table], strict=True)]
        auc_s = [float(np.mean(col)) for col in zip(*[row["sb3_seeds"] for row in table], strict=True)]
        pooled_auc = float(np.sqrt((_ms(auc_h)[1] ** 2 + _ms(auc_s)[1] ** 2) / 2))
        out["target_success"] = {
            "final_diff": last["diff"], "final_pooled_sd": pooled, "final_pass": last["diff"] >= -pooled,
            "mean_over_evals_hrl_edu": _ms(auc_h), "mean_over_evals_sb3": _ms(auc_s),
            "mean_over_evals_diff": float(np.mean(auc_h) - np.mean(auc_s)), "mean_over_evals_pooled_sd": pooled_auc,
            "mean_over_evals_pass": float(np.mean(auc_h) - np.mean(auc_s)) >= -pooled_auc,
        }
        cmp = _compare(by["hrl-edu"], by["SB3"])
        out["target_success"].update(sustained_welch95=cmp["sustained"]["welch95"],
                                     sustained_verdict=cmp["sustained"]["verdict"],
                                     mean_over_evals_welch95=cmp["mean_over_evals"]["welch95"],
                                     mean_over_evals_verdict=cmp["mean_over_evals"]["verdict"])
    target = SPEED_TARGET_OWN if MATCHED["defaults"] == "own" else SPEED_TARGET
    out["target_speed"] = {"ratio": out["ratio_steps_per_s"][0], "target": target,
                           "pass": out["ratio_steps_per_s"][0] >= target}
    return out


def print_summary(summary: dict, header: str) -> str:
    lines = [header, ""]
    L = summary["libs"]
    lines.append("Speed: training env steps/s (evaluation excluded for both; hrl-edu's checkpoint/metrics writes at each")
    lines.append("evaluation excluded too and shown separately). mean ± sd over seeds")
    lines.append("")
    lines.append("| library | env steps/s | steps/s after learning_starts | train s | eval s | ckpt+metrics I/O s | "
                 "end-to-end wall s | peak RSS MB |")
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for lib in L:
        d = L[lib]
        name = "hrl-edu (fast_update, default)" if lib == "hrl-edu" and READABLE in L else lib
        name = "hrl-edu readable (fast_update=false)" if lib == READABLE else name
        lines.append(
            f"| {name} | {d['steps_per_s'][0]:.0f} ± {d['steps_per_s'][1]:.0f} | "
            f"{d['learning_phase_steps_per_s'][0]:.0f} ± {d['learning_phase_steps_per_s'][1]:.0f} | "
            f"{d['train_s'][0]:.1f} ± {d['train_s'][1]:.1f} | {d['eval_s'][0]:.1f} | {d['io_s'][0]:.2f} | "
            f"{d['wall_s'][0]:.1f} ± {d['wall_s'][1]:.1f} | {d['peak_rss_mb'][0]:.0f} |"
        )
    r, ri, rl = summary["ratio_steps_per_s"], summary["ratio_steps_per_s_incl_io"], summary["ratio_learning_phase"]
    lines.append(
        f"| ratio hrl-edu/SB3 | {r[0]:.2f}x ± {r[1]:.2f} | {rl[0]:.2f}x ± {rl[1]:.2f} | | | "
        f"(with I/O: {ri[0]:.2f}x) | | |"
    )
    if "ratio_fast_readable" in summary:
        f, fl, rs = (summary["ratio_fast_readable"], summary["ratio_fast_readable_learning_phase"],
                     summary["ratio_readable_sb3"])
        lines.append(f"| ratio hrl-edu fast/readable | {f[0]:.2f}x ± {f[1]:.2f} | {fl[0]:.2f}x ± {fl[1]:.2f} | | | | | |")
        lines.append(f"| ratio hrl-edu readable/SB3 | {rs[0]:.2f}x ± {rs[1]:.2f} | | | | | | |")
        lines.append("")
        lines.append("fast and readable hrl-edu runs: "
                     + ("the same success at every evaluation, every seed" if summary["fast_readable_same_success"]
                        else "success DIFFERS at some evaluation (the paths are not equivalent here)"))
    lines.append("")
    lines.append("Greedy success rate at equal env steps (20 fixed episodes, seeds 10000..10019; mean ± sd over seeds)")
    lines.append("")
    lines.append("| env steps | hrl-edu | SB3 | difference hrl-edu - SB3 | hrl-edu per seed | SB3 per seed |")
    lines.append("| --- | --- | --- | --- | --- | --- |")
    for row in summary["success"]:
        lines.append(
            f"| {row['env_steps']} | {row['hrl_edu'][0]:.2f} ± {row['hrl_edu'][1]:.2f} | "
            f"{row['sb3'][0]:.2f} ± {row['sb3'][1]:.2f} | {row['diff']:+.2f} | "
            f"{' '.join(f'{x:.2f}' for x in row['hrl_edu_seeds'])} | {' '.join(f'{x:.2f}' for x in row['sb3_seeds'])} |"
        )
    lines.append("")
    ts, tv = summary.get("target_success"), summary["target_speed"]
    if ts:
        lines.append(
            f"Target 'success no worse than SB3 within seed spread' (pass if diff >= -pooled sd): final eval "
            f"{ts['final_diff']:+.2f} vs -{ts['final_pooled_sd']:.2f} -> {'PASS' if ts['final_pass'] else 'FAIL'}; "
            f"mean over all evals {ts['mean_over_evals_hrl_edu'][0]:.2f} vs {ts['mean_over_evals_sb3'][0]:.2f} "
            f"({ts['mean_over_evals_diff']:+.2f} vs -{ts['mean_over_evals_pooled_sd']:.2f}) -> "
            f"{'PASS' if ts['mean_over_evals_pass'] else 'FAIL'}; Welch 95 % of the difference (Holm over the two): "
            f"sustained [{ts['sustained_welch95'][0]:+.2f}, {ts['sustained_welch95'][1]:+.2f}] {ts['sustained_verdict']}, "
            f"mean over evals [{ts['mean_over_evals_welch95'][0]:+.2f}, {ts['mean_over_evals_welch95'][1]:+.2f}] "
            f"{ts['mean_over_evals_verdict']}"
        )
    lines.append(
        f"Target 'at least {tv['target']}x SB3 env steps/s': {tv['ratio']:.2f}x -> {'PASS' if tv['pass'] else 'FAIL'}"
    )
    text = "\n".join(lines)
    print(text, flush=True)
    return text


INPUTS_NOTE = {
    "dict": """- inputs: SB3's MultiInputPolicy flattens the WHOLE dict observation, [achieved_goal, desired_goal, observation], into
  the actor and critics; hrl-edu feeds [observation, desired_goal]. On these envs achieved_goal is a copy of part of
  the observation (PointReach: x, y; FetchReach: gripper position), so SB3 only gets a redundant input.
  (--sb3-inputs obs+goal gives SB3 exactly hrl-edu's inputs.)""",
    "obs+goal": """- inputs: MATCHED here (--sb3-inputs obs+goal): SB3 gets a features extractor feeding [observation, desired_goal],
  hrl-edu's inputs, instead of MultiInputPolicy's [achieved_goal, desired_goal, observation].""",
}


def _one_lib_table(runs: list[dict]) -> list[dict]:
    steps = sorted(set.intersection(*(set(r["env_steps"] for r in run["rows"]) for run in runs)))
    return [{"env_steps": n, "success_seeds": [next(r["success"] for r in run["rows"] if r["env_steps"] == n)
                                                for run in runs]} for n in steps]


def _print_one_lib(summary: dict, lib: str, env_id: str, runs: list[dict]) -> str:
    rates = [r["steps"] / r["train_s"] for r in runs]
    lines = [f"== {env_id.split('/')[-1]}: {lib} only (SB3 inputs {MATCHED['sb3_inputs']}), {summary['steps']} steps x seeds "
             f"{summary['seeds']}: {_pm(rates)} env steps/s", "",
             f"| env steps | {lib} greedy success | per seed |", "| --- | --- | --- |"]
    for row in summary["success"]:
        m, sd = _ms(row["success_seeds"])
        lines.append(f"| {row['env_steps']} | {m:.2f} ± {sd:.2f} | {' '.join(f'{x:.2f}' for x in row['success_seeds'])} |")
    text = "\n".join(lines)
    print(text, flush=True)
    return text


NOTES = """Matched (both libraries): actor and twin critics with hidden {hidden}, ReLU; batch 256; 1 gradient step per env
step (train_freq 1); {ls} uniform-random warm-up steps; Adam lr {lr} for actor, critics and temperature; gamma {gamma};
tau {tau}; alpha learned in log space from 1.0 towards target entropy -dim(A); HER future (t' in [t, T-1], goal =
next achieved goal) with n_sampled_goal 4 (80% of each batch relabelled at sample time); only finished episodes sampled;
time-limit ends are not terminal; buffer 1e6 transitions; seeds as given; 1 torch thread; greedy (deterministic)
evaluation every {ev} env steps on the same 20 seeded episodes; success = info["is_success"] at the last step.
Not matched (implementation choices of each library, kept as they are):
{inputs}
- actor heads: hrl-edu's actor is one MLP whose last layer gives mean and log_std; SB3 has separate mean and log_std
  heads on a shared body (both start from PyTorch's default init).
- critic loss: SB3 0.5 * (MSE1 + MSE2), hrl-edu MSE1 + MSE2 (same direction; Adam is nearly scale-invariant).
- update order: SB3 updates alpha first and reuses one policy sample for the actor and alpha losses, drawn before the
  critic step; hrl-edu steps critic, actor (a fresh sample), then alpha. Both use the alpha from before the step.
- first update: SB3 after step learning_starts + 1, hrl-edu after step learning_starts (one update more in total).
- Adam: hrl-edu uses torch's fused CPU kernel, SB3 the default; random streams differ (same seed numbers only).
- loops: SB3 wraps the env in Monitor + DummyVecEnv and samples from a 1e6-slot buffer by scanning its valid mask;
  hrl-edu steps the gym env directly and samples from the contiguous valid arc. These are part of what is measured."""


OWN_NOTES = """Own defaults (--defaults own): each library as a user gets it, nothing matched but the env, the seeds, one torch
thread and the evaluation (every N env steps, the same 20 seeded greedy episodes for both).
- hrl-edu: `hrl-edu train sac-her` defaults: {hrl}
- SB3: SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer) defaults (HER future, n_sampled_goal 4): {sb3}
The learning-phase rate counts from step 1000 for both (SB3 updates from step 100)."""


def _hrl_edu_defaults() -> dict:
    """The sac-her defaults a user gets (the fields that the matched mode sets)."""
    import dataclasses

    import hrl_edu.envs  # noqa: F401
    from hrl_edu import train

    env = train.make_env("hrl_edu/PointReach-v0")
    sections = train._algo("sac-her").defaults(env, None)
    env.close()
    flat = {**dataclasses.asdict(sections["loop"]), **dataclasses.asdict(sections["sac"])}
    return {k: flat[k] for k in ("hidden", "batch_size", "learning_starts", "lr", "gamma", "tau", "final_init")
            if k in flat}


# -------------------------------------------------------------------------------------------------
# Main
# -------------------------------------------------------------------------------------------------


def _git(*args) -> str:
    try:
        r = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=10)
        return r.stdout.strip() if r.returncode == 0 else "unknown"
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def _rel(path: str) -> str:
    try:
        return str(Path(path).relative_to(Path.cwd()))
    except ValueError:
        return path


def _python() -> str:
    """The interpreter as a project-relative name (``.venv/bin/python``), not the machine's path to it."""
    exe = sys.executable
    return exe[exe.index(".venv"):] if ".venv" in exe else _rel(exe)


def _seeds(text: str) -> list[int]:
    if "," in text:
        return [int(x) for x in text.split(",") if x.strip()]
    return list(range(int(text)))


def runs_root(out_dir: Path, json_stem: str, env_id: str, n_envs: int) -> Path:
    """Where one invocation's runs of one env go: its JSON's name without the prefix (and the env, if it ran several)."""
    stem = json_stem.removeprefix("sac_her_vs_sb3_")
    return out_dir / (stem if n_envs == 1 else f"{env_id.split('/')[-1]}_{stem}")


def write_runs(root: Path, meta: dict, runs: list[dict]) -> list[Path]:
    """Each run as an hrl-edu run directory, ``<lib>_s<seed>/`` with ``config.json`` (the invocation's command and
    commit, the run's settings and timing) and ``metrics.csv`` (one row per evaluation), so that
    :mod:`hrl_edu.experiments` scores it like any sweep's run."""
    dirty = meta.get("dirty_files")
    commit = meta["commit"] + ("-dirty" if isinstance(dirty, list) and dirty else "")
    out = []
    for r in runs:
        d = root / f"{r['lib'].replace(' ', '-')}_s{r['seed']}"
        d.mkdir(parents=True, exist_ok=True)
        cfg = {"library": "SB3" if r["lib"].startswith("SB3") else "hrl-edu", "arm": r["lib"], "env_id": r["env"],
               "seed": r["seed"], "total_steps": r["steps"], "defaults": meta.get("defaults") or "matched",
               "settings": r.get("overrides") or r.get("settings") or meta.get("matched", {}),
               "command": meta["command"], "commit": commit, "date": meta["date"],
               "timing": {k: r[k] for k in ("train_s", "eval_s", "io_s", "wall_s", "setup_s", "peak_rss_mb",
                                            "load_before", "load_after") if k in r}}
        (d / "config.json").write_text(json.dumps(cfg, indent=2, default=str) + "\n")
        with (d / "metrics.csv").open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["env_steps", "eval_success_rate", "eval_return", "train_s"])
            for row in r["rows"]:
                w.writerow([row["env_steps"], row["success"], row["return"], round(row["train_s"], 3)])
        out.append(d)
    return out


def to_runs(paths: list[str], out_dir: Path) -> list[Path]:
    """The run directories of earlier invocations, from their JSON (which keeps every evaluation of every run)."""
    roots = []
    for path in map(Path, paths):
        data = json.loads(path.read_text())
        envs = sorted({r["env"] for r in data["runs"]})
        for env_id in envs:
            root = runs_root(out_dir, path.stem, env_id, len(envs))
            write_runs(root, data, [r for r in data["runs"] if r["env"] == env_id])
            roots.append(root)
    return roots


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--env", default="PointReach-v0",
                   help="PointReach-v0 (default), FetchReach-v4, or all (PointReach, plus FetchReach when gymnasium-robotics works)")
    p.add_argument("--steps", type=int, default=None, help="env steps per run (default: 6000 PointReach, 10000 FetchReach)")
    p.add_argument("--seeds", default="3", help="a count (3 -> seeds 0,1,2) or a comma list (0,5,7)")
    p.add_argument("--eval-every", type=int, default=None, help="env steps between evaluations (default: 1000 PointReach, 2000 FetchReach)")
    p.add_argument("--hidden", default="64,64", help="hidden widths of actor and critics, both libraries (default 64,64)")
    p.add_argument("--sb3-inputs", choices=["dict", "obs+goal"], default="dict",
                   help="SB3 network inputs: dict (MultiInputPolicy default: achieved_goal, desired_goal, observation) "
                        "or obs+goal (a features extractor giving [observation, desired_goal], exactly hrl-edu's inputs)")
    p.add_argument("--libs", default=",".join(WORKERS),
                   help=f"comma list of {list(WORKERS)} (default all three; ratios to SB3 need hrl-edu and SB3)")
    p.add_argument("--defaults", choices=["matched", "own"], default="matched",
                   help="matched (the settings above, both libraries) or own (each library at its own defaults: "
                        "hrl-edu's SACConfig/OffPolicyConfig, SB3's SAC with HerReplayBuffer; --hidden is then ignored)")
    p.add_argument("--variant", action="append", default=[], metavar="NAME:KEY=VALUE[,KEY=VALUE...]",
                   help="an extra hrl-edu run per seed: the base settings plus these --set pairs (repeatable), e.g. "
                        "'ls100:learning_starts=100' or 'w64:hidden=64;64' (';' separates list items)")
    p.add_argument("--sb3-matched", action="store_true",
                   help="with --defaults own: also run SB3 at the matched settings (a partner for a matched hrl-edu variant)")
    p.add_argument("--from-runs", metavar="JSONL",
                   help="train nothing: summarise the runs an interrupted invocation kept (its *_runs.jsonl), over the "
                        "seeds where every library and variant finished; give the same other options")
    p.add_argument("--quick", action="store_true", help="tiny smoke check: 1500 steps, 1 seed, eval every 500")
    p.add_argument("--profile", action="store_true", help="only profile one env step of each library (no comparison)")
    p.add_argument("--profile-steps", type=int, default=2000, help="learning-phase env steps profiled")
    p.add_argument("--no-fetch-patch", action="store_true", help="do not patch gymnasium-robotics at runtime")
    p.add_argument("--out", default=None, help="directory for the JSON and CSV results and the run directories "
                   "(default data/sac_her_vs_sb3; with --profile, data/benchmarks)")
    p.add_argument("--to-runs", nargs="+", metavar="JSON",
                   help="train nothing: write the run directories of these earlier invocations' JSON into --out")
    a = p.parse_args(argv)
    if a.to_runs:
        for root in to_runs(a.to_runs, Path(a.out or RESULTS)):
            print(f"wrote {_rel(str(root))}/")
        return 0

    MATCHED["hidden"] = tuple(int(x) for x in a.hidden.split(","))
    MATCHED["sb3_inputs"] = a.sb3_inputs
    MATCHED["defaults"] = a.defaults
    libs = [x.strip() for x in a.libs.split(",") if x.strip()]
    if not libs or set(libs) - set(WORKERS):
        p.error(f"--libs {a.libs}: allowed {', '.join(WORKERS)}")
    if a.profile and a.defaults == "own":
        p.error("--profile runs the matched settings only")
    variants: dict[str, dict[str, str]] = {}
    for text in a.variant:
        vname, _, pairs = text.partition(":")
        kv = [x.partition("=") for x in pairs.split(",") if x.strip()]
        if not vname or vname in WORKERS or vname in variants or not kv or any(not k or not eq for k, eq, _ in kv):
            p.error(f"--variant {text!r}: expected a new NAME:KEY=VALUE[,KEY=VALUE...]")
        variants[vname] = {k.strip(): v.strip().replace(";", ",") for k, _, v in kv}
    if variants and "hrl-edu" not in libs:
        p.error("--variant needs the base hrl-edu run in --libs (variants are compared with it per seed)")
    workers = {**{lib: WORKERS[lib] for lib in WORKERS if lib in libs},
               **({SB3_MATCHED: run_sb3_matched} if a.sb3_matched else {}),
               **{v: functools.partial(run_hrl_edu, extra=kv, label=v) for v, kv in variants.items()}}
    if a.sb3_matched and a.defaults != "own":
        p.error("--sb3-matched only adds to --defaults own (the matched SB3 run is the default otherwise)")
    learning_from = OWN_LEARNING_FROM if a.defaults == "own" else MATCHED["learning_starts"]
    if a.quick:
        a.seeds = a.seeds if a.seeds != "3" else "1"
    seeds = _seeds(a.seeds)
    name = {"pointreach-v0": POINT, "hrl_edu/pointreach-v0": POINT, "fetchreach-v4": FETCH}
    fetch_ok, fetch_patched, fetch_msg = fetch_status(allow_patch=not a.no_fetch_patch)
    if a.env == "all":
        envs = [POINT] + ([FETCH] if fetch_ok else [])
    elif a.env.lower() in name:
        envs = [name[a.env.lower()]]
    else:
        p.error(f"--env {a.env}: allowed PointReach-v0, FetchReach-v4, all")
    print(fetch_msg, flush=True)
    if FETCH in envs and not fetch_ok:
        envs.remove(FETCH)
        print("FetchReach-v4 is NOT benchmarked.", flush=True)
    if not envs:
        return 1

    commit, dirty = _git("rev-parse", "HEAD"), _git("status", "--porcelain", "--untracked-files=no")
    import hashlib

    diff_sha = hashlib.sha1(_git("diff", "HEAD", "--", "hrl_edu").encode()).hexdigest()[:12]
    meta = {
        "command": " ".join([f"nice -n {os.nice(0)}" if os.nice(0) else "", _python(), *sys.argv]).strip(),
        "commit": commit, "dirty_files": [ln.strip() for ln in dirty.splitlines()] if dirty != "unknown" else dirty,
        "hrl_edu_diff_sha1": diff_sha,
        "date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "load_avg_start": _load(), "cpus": os.cpu_count(), "nice": os.nice(0),
        "machine": f"{platform.platform()}, {platform.processor() or platform.machine()}",
        "python": platform.python_version(),
        "versions": {d: _version(d) for d in ("hrl-edu", "stable-baselines3", "torch", "numpy", "gymnasium", "mujoco",
                                               "gymnasium-robotics")},
        "fetch": fetch_msg, "fetch_patched": fetch_patched,
        "matched": {k: (list(v) if isinstance(v, tuple) else v) for k, v in MATCHED.items()},
        "defaults": a.defaults, "variants": variants,
        "eval": {"episodes": EVAL_EPISODES, "seed": EVAL_SEED}, "torch_threads": TORCH_THREADS,
    }
    print(f"commit {commit}{' (working tree has changes: ' + ', '.join(meta['dirty_files']) + ')' if dirty not in ('', 'unknown') else ''}")
    print(f"date {meta['date']}, load average {meta['load_avg_start']} on {meta['cpus']} cpus, nice {meta['nice']}")
    print(f"versions {meta['versions']}", flush=True)
    out_dir = Path(a.out or (PROFILES if a.profile else RESULTS))
    out_dir.mkdir(parents=True, exist_ok=True)
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")

    if a.profile:
        results = {}
        for env_id in envs:
            prof = {}
            for lib, fn in (("hrl-edu", profile_hrl_edu), ("SB3", profile_sb3)):
                args = (env_id, a.profile_steps, fetch_patched, dict(MATCHED), 25 if lib == "hrl-edu" else 0)
                prof[lib] = _in_fresh_process(fn, *args)
            results[env_id] = prof
            print(f"\n== profile {env_id}: {a.profile_steps} learning-phase env steps (after {MATCHED['learning_starts']} "
                  f"warm-up), hidden {_fmt(MATCHED['hidden'])}, 1 torch thread; microseconds per env step")
            print("\n| part | hrl-edu µs/step | SB3 µs/step |\n| --- | --- | --- |")
            keys = ["act", "env.step", "buffer add", "HER sample", "update", "loop overhead"]
            for k in keys:
                h = sum(v for n, v in prof["hrl-edu"]["parts_us"].items() if n.startswith(k))
                s = sum(v for n, v in prof["SB3"]["parts_us"].items() if n.startswith(k))
                lines_h = [n for n in prof["hrl-edu"]["parts_us"] if n.startswith(k)]
                print(f"| {k} ({', '.join(lines_h) or '-'}) | {h:.0f} | {s:.0f} |")
            h_end = prof["hrl-edu"]["parts_us"].get("buffer end_episode", 0.0)
            print(f"| buffer end_episode (hrl-edu) | {h_end:.0f} | - |")
            print(f"| total | {prof['hrl-edu']['us_per_step']:.0f} | {prof['SB3']['us_per_step']:.0f} |")
            print(f"\nsteps/s: hrl-edu {1e6 / prof['hrl-edu']['us_per_step']:.0f}, SB3 {1e6 / prof['SB3']['us_per_step']:.0f}")
            print(f"\ncProfile of hrl-edu ({prof['hrl-edu']['cprofile_steps']} steps, {prof['hrl-edu']['cprofile_s']:.1f} s "
                  "with the profiler on), top functions by own time:")
            print(prof["hrl-edu"]["cprofile"])
        path = out_dir / f"profile_sac_her_{stamp}.json"
        meta["load_avg_end"] = _load()
        path.write_text(json.dumps({**meta, "profile": results}, indent=2, default=str))
        print(f"wrote {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")
        return 0

    all_runs, summaries, texts, partials = [], {}, [], []
    for env_id in envs:
        steps, every = (QUICK_BUDGET if a.quick else DEFAULT_BUDGET)[env_id]
        steps = a.steps if a.steps is not None else steps
        every = a.eval_every if a.eval_every is not None else every
        short = env_id.split("/")[-1]
        what = "each library at its own defaults" if a.defaults == "own" else f"hidden {_fmt(MATCHED['hidden'])}"
        print(f"\n== {short}: {steps} env steps x seeds {seeds}, {what}, eval every {every} "
              f"steps on {EVAL_EPISODES} fixed episodes", flush=True)
        partial = out_dir / f"sac_her_vs_sb3_{short}_{stamp}_runs.jsonl"  # each run as it ends: a cut-off run keeps them
        runs = []
        if a.from_runs:
            kept = [r for r in map(json.loads, Path(a.from_runs).read_text().splitlines()) if r["env"] == env_id]
            seeds = [sd for sd in seeds if {r["lib"] for r in kept if r["seed"] == sd} >= set(workers)]
            runs = [r for sd in seeds for r in kept if r["seed"] == sd and r["lib"] in workers]
            meta["from_runs"] = {"file": _rel(a.from_runs), "complete_seeds": seeds}
            print(f"  from {a.from_runs}: seeds {seeds} complete for every library", flush=True)
        partials.append(partial)
        for i, seed in enumerate([] if a.from_runs else seeds):
            order = list(workers)
            order = order[i % len(order):] + order[:i % len(order)]  # rotate the order by seed
            for lib in order:
                r = _in_fresh_process(workers[lib], env_id, seed, steps, every, fetch_patched, dict(MATCHED))
                runs.append(r)
                with partial.open("a") as fh:
                    fh.write(json.dumps(r, default=str) + "\n")
                print(f"  {lib:16s} seed {seed}: {r['steps']} steps, {r['steps'] / r['train_s']:.0f} steps/s, "
                      f"peak RSS {r['peak_rss_mb']:.0f} MB "
                      f"(train {r['train_s']:.1f} s, eval {r['eval_s']:.1f} s, I/O {r['io_s']:.2f} s, wall {r['wall_s']:.1f} s), "
                      f"final success {r['rows'][-1]['success']:.2f}, load {r['load_before'][0]}->{r['load_after'][0]}",
                      flush=True)
        all_runs += runs
        if "hrl-edu" not in libs or "SB3" not in libs:
            summaries[env_id] = {"env": env_id, "steps": steps, "eval_every": every, "seeds": seeds,
                                 "success": _one_lib_table(runs)}
            texts.append(_print_one_lib(summaries[env_id], libs[0], env_id, runs))
            continue
        summ = summarise(env_id, runs, learning_from)
        summ.update(steps=steps, eval_every=every, seeds=seeds)
        summaries[env_id] = summ
        header = (f"== {short}: {steps} env steps x {len(seeds)} seeds {seeds}, {what}, "
                  f"eval every {every} steps, SB3 inputs {MATCHED['sb3_inputs']}" + (" [FetchReach ran with the in-script int patch]" if env_id == FETCH and fetch_patched else ""))
        print()
        texts.append(print_summary(summ, header))
        if variants:
            summ["variants"] = summarise_variants(runs, list(variants), learning_from)
            print()
            texts.append(print_variants(summ["variants"]))
    notes = NOTES.format(inputs=INPUTS_NOTE[MATCHED["sb3_inputs"]], hidden=_fmt(MATCHED["hidden"]), ls=MATCHED["learning_starts"], lr=MATCHED["lr"],
                         gamma=MATCHED["gamma"], tau=MATCHED["tau"], ev="N")
    if a.defaults == "own":
        notes = OWN_NOTES.format(hrl=_hrl_edu_defaults(),
                                 sb3=next((r["settings"] for r in all_runs if r["lib"] == "SB3"), "not run"))
    print("\nNotes\n" + notes)
    meta["load_avg_end"] = _load()
    print(f"\nload average at the end {meta['load_avg_end']}")

    tag = "_".join(e.split("/")[-1] for e in envs) + ("_quick" if a.quick else "")
    tag += "" if MATCHED["sb3_inputs"] == "dict" else "_sb3-obs+goal"
    tag += "" if len(libs) == len(WORKERS) else "_" + "+".join(x.replace(" ", "-") for x in libs)
    tag += "_own-defaults" if a.defaults == "own" else ""
    tag += "_variants" if variants else ""
    jpath, cpath = out_dir / f"sac_her_vs_sb3_{tag}_{stamp}.json", out_dir / f"sac_her_vs_sb3_{tag}_{stamp}.csv"
    jpath.write_text(json.dumps({**meta, "summaries": summaries, "runs": all_runs, "tables": texts, "notes": notes},
                                indent=2, default=str))
    with cpath.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["# command", meta["command"]])
        w.writerow(["# commit", commit, "dirty", ";".join(meta["dirty_files"]) if isinstance(meta["dirty_files"], list) else dirty])
        w.writerow(["# date", meta["date"], "load_avg_start", *meta["load_avg_start"], "load_avg_end", *meta["load_avg_end"]])
        w.writerow(["env", "lib", "seed", "env_steps", "eval_success_rate", "eval_return", "train_s_at_eval",
                    "run_steps", "run_train_s", "run_eval_s", "run_io_s", "run_wall_s", "run_steps_per_s",
                    "load_before_1min", "load_after_1min", "peak_rss_mb"])
        for r in all_runs:
            for row in r["rows"]:
                w.writerow([r["env"], r["lib"], r["seed"], row["env_steps"], row["success"], row["return"],
                            round(row["train_s"], 3), r["steps"], round(r["train_s"], 3), round(r["eval_s"], 3),
                            round(r["io_s"], 3), round(r["wall_s"], 3), round(r["steps"] / r["train_s"], 1),
                            r["load_before"][0], r["load_after"][0], round(r["peak_rss_mb"], 1)])
    for env_id in envs:  # the runs, as run directories the experiments read
        root = runs_root(out_dir, jpath.stem, env_id, len(envs))
        write_runs(root, meta, [r for r in all_runs if r["env"] == env_id])
        print(f"wrote {_rel(str(root))}/ (one run directory per run)")
    for pth in partials:  # the full results are written
        pth.unlink(missing_ok=True)
    for pth in (jpath, cpath):
        print(f"wrote {pth.relative_to(ROOT) if pth.is_relative_to(ROOT) else pth}")
    if fetch_ok and FETCH not in envs:
        print("(FetchReach-v4 is available too: run with --env FetchReach-v4 or --env all)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
