"""The training loop: episodes, greedy evaluation on a fixed schedule, resume.

The loop (the same for every algorithm; an *agent* owns how an episode is played)::

    for each training episode:
        stats = agent.run_episode(env, train=True)      # acts, stores transitions, updates
        env_steps += stats["steps"]
        if env_steps >= next_eval:                      # fixed schedule, in env steps
            evaluate greedily on a fixed set of seeded episodes
            append a row to metrics.csv; save checkpoint.pt and resume.pt

Where the rest lives: the algorithms by name in :mod:`hrl_edu.algorithms`, what an algorithm and an env must
provide (and ``--set`` overrides) in :mod:`hrl_edu.agent`, the flat SAC/DDPG+HER agent in :mod:`hrl_edu.flat`,
the run directory's files (metrics, checkpoints, provenance) in :mod:`hrl_edu.runs`. Their public names are
re-exported here, so ``hrl_edu.train.X`` keeps working.
"""

from __future__ import annotations

import json
import os
import time
from collections import defaultdict
from dataclasses import asdict, dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from hrl_edu import runs
from hrl_edu.agent import (  # noqa: F401
    AlgoSpec,
    TrainConfig,
    apply_overrides,
    check_goal_env,
    check_positive,
    default_torch_threads,
    make_env,
)
from hrl_edu.algorithms import ALGORITHMS, lookup  # noqa: F401
from hrl_edu.envs.contract import contract
from hrl_edu.flat import FLAT_SAC, FlatAgent, OffPolicyConfig  # noqa: F401
from hrl_edu.runs import InconsistentResume, git_commit, read_metrics, slim_checkpoint, slim_state  # noqa: F401

_algo = lookup  # the name tests and benchmarks use


@dataclass
class Run:
    """A loaded run: the agent, its configs and its env id."""

    agent: object
    train_cfg: TrainConfig
    sections: dict
    env_kwargs: dict = field(default_factory=dict)
    preset: str | None = None

    def make_env(self, **kwargs) -> gym.Env:
        return make_env(self.train_cfg.env_id, **{**self.env_kwargs, **kwargs})


def load_run(run_dir: str | Path) -> Run:
    """Load an agent from its run directory alone (config.json + checkpoint.pt)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} does not exist")
    cfg_path, ckpt_path = run_dir / "config.json", run_dir / "checkpoint.pt"
    if not cfg_path.exists():
        raise FileNotFoundError(f"{run_dir} has no config.json: not a run directory made by `hrl-edu train`")
    if not ckpt_path.exists():
        raise FileNotFoundError(
            f"{run_dir} has no checkpoint.pt: the run stopped before its first evaluation (checkpoints are "
            "written at each evaluation); train longer or lower eval_every"
        )
    data, train_cfg = runs.read_config(run_dir)
    spec = lookup(train_cfg.algo)
    env = make_env(train_cfg.env_id, **data.get("env_kwargs", {}))
    sections = runs.sections_from_json(spec, env, data["sections"], data.get("preset"))
    agent = spec.build(env, sections, train_cfg.seed)
    state = runs.load_torch(ckpt_path, ("agent",))
    if state.get("slim"):
        state["agent"] = runs.unslim(state["agent"], agent.state_dict())
    try:
        agent.load_state_dict(state["agent"])
    except Exception as exc:
        raise ValueError(f"{ckpt_path} could not be loaded ({type(exc).__name__}: {exc})") from exc
    env.close()
    return Run(agent, train_cfg, sections, data.get("env_kwargs", {}), data.get("preset"))



def _note_continuation(out: Path, key: str, env_steps: int, **extra) -> None:
    """Append a continuation (``resumes`` or ``warm_restarts``) with its step and commit to the run's config.json."""
    data = json.loads((out / "config.json").read_text())
    data.setdefault(key, []).append({"env_steps": int(env_steps), "commit": git_commit(), **extra})
    (out / "config.json").write_text(json.dumps(data, indent=2))


def train(
    algo: str,
    env_id: str,
    steps: int | None = None,
    seed: int = 0,
    out: str | Path = "runs/run",
    overrides: dict[str, str] | None = None,
    preset: str | None = None,
    resume: bool = False,
    progress: bool = True,
    env_kwargs: dict | None = None,
    overwrite: bool = False,
) -> Path:
    """Train ``algo`` on ``env_id`` into the run directory ``out`` and return its path.

    ``overrides`` are ``--set`` pairs (strings, typed by the config field). ``resume=True``
    continues the run found in ``out`` exactly (its config wins; ``steps`` may extend it).
    ``resume="warm"`` continues a run that has no ``resume.pt`` (replay buffers are too large to ship
    in git, so a clone has only ``checkpoint.pt``): weights, optimisers and counters from the checkpoint,
    *empty* replay buffers, a fresh env stream. Not exact; ``config.json`` records each warm restart.
    ``overwrite=True`` deletes a run already in ``out`` first (tutorials re-run cells).
    """
    out = Path(out)
    spec = lookup(algo)
    env_kwargs = dict(env_kwargs or {})
    warm = resume == "warm"
    if resume not in (False, True, "warm"):
        raise ValueError(f"resume must be False, True or 'warm'; got {resume!r}")
    if warm:
        for name in ("config.json", "checkpoint.pt", "metrics.csv"):
            if not (out / name).exists():
                raise FileNotFoundError(f"warm resume: {out} has no {name} to continue from")
    if resume:
        if not warm and not (out / "resume.pt").exists():
            raise FileNotFoundError(f"--resume: {out} has no resume.pt to continue from")
        if not (out / "config.json").exists():
            raise FileNotFoundError(f"--resume: {out} has no config.json to continue from")
        data, train_cfg = runs.read_config(out)
        if train_cfg.algo != algo:
            raise ValueError(f"--resume: {out} was trained with {train_cfg.algo!r}, not {algo!r}")
        env_kwargs = data.get("env_kwargs", {})
        preset = data.get("preset")
        if steps is not None:
            check_positive("steps", steps, "env steps of training")
            train_cfg.total_steps = steps
        env = make_env(train_cfg.env_id, **env_kwargs)
        sections = runs.sections_from_json(spec, env, data["sections"], preset)
    else:
        if overwrite and out.exists():
            for name in ("config.json", "metrics.csv", "checkpoint.pt", "resume.pt"):
                (out / name).unlink(missing_ok=True)
        if (out / "checkpoint.pt").exists() or (out / "metrics.csv").exists():
            raise FileExistsError(f"{out} already holds a run; pass --resume to continue it or choose another --out")
        if steps is not None:
            check_positive("steps", steps, "env steps of training")
        env = make_env(env_id, **env_kwargs)
        train_cfg = TrainConfig(algo=algo, env_id=env.spec.id if env.spec else env_id, seed=seed, **spec.train_defaults)
        train_cfg.total_steps = steps if steps is not None else spec.default_steps
        sections = spec.defaults(env, preset)
        apply_overrides(sections, train_cfg, overrides or {})

    torch.set_num_threads(train_cfg.torch_threads or default_torch_threads())
    torch.manual_seed(train_cfg.seed)
    eval_env = make_env(train_cfg.env_id, **env_kwargs)
    agent = spec.build(env, sections, train_cfg.seed)
    out.mkdir(parents=True, exist_ok=True)

    rows: list[dict] = []
    env_steps = episodes = 0
    wall_before = 0.0
    next_eval = train_cfg.eval_every
    first_seed: int | None = train_cfg.seed
    if warm:
        ckpt = runs.load_torch(out / "checkpoint.pt", ("agent", "env_steps"))
        runs.refuse_slim(out / "checkpoint.pt", ckpt)
        agent.load_state_dict(ckpt["agent"])
        env_steps = int(ckpt["env_steps"])
        rows = [r for r in runs.read_rows(out) if r["env_steps"] <= env_steps]
        if not rows or int(rows[-1]["env_steps"]) != env_steps:
            raise ValueError(f"warm resume: {out}/checkpoint.pt is at {env_steps} env steps but metrics.csv "
                             "has no row there; the run cannot be continued")
        episodes, wall_before = int(rows[-1]["episodes"]), float(rows[-1]["wall_s"])
        next_eval = train_cfg.eval_every * (env_steps // train_cfg.eval_every + 1)
        for name, value in (("env_steps", env_steps), ("train_episodes", episodes)):
            if hasattr(agent, name):  # counters the agent keeps (HAC: learning_starts_episodes)
                setattr(agent, name, value)
        first_seed = train_cfg.seed + 1_000_003 * (episodes + 1)  # a fresh env stream, seeded
        _note_continuation(out, "warm_restarts", env_steps, note="replay buffers started empty")
    elif resume:
        ckpt = runs.load_torch(out / "checkpoint.pt", ("agent", "env_steps"))
        runs.refuse_slim(out / "checkpoint.pt", ckpt)
        res = runs.load_torch(out / "resume.pt", ("agent", "env_steps", "episodes", "next_eval", "wall_s", "env_rng"))
        if int(ckpt["env_steps"]) != int(res["env_steps"]):
            # checkpoint.pt and resume.pt are saved one after the other: a kill in between leaves them apart
            raise InconsistentResume(
                f"--resume: {out}/checkpoint.pt is at {int(ckpt['env_steps'])} env steps but resume.pt at "
                f"{int(res['env_steps'])}: the run was stopped between the two saves of an evaluation, so it "
                "cannot continue exactly. Continue from checkpoint.pt with empty replay buffers "
                "(train(..., resume=\"warm\"), what `hrl-edu sweep` does) or train it again")
        agent.load_state_dict(ckpt["agent"])
        agent.load_resume_state(res["agent"])
        env_steps, episodes, next_eval, wall_before = res["env_steps"], res["episodes"], res["next_eval"], res["wall_s"]
        env.reset(seed=train_cfg.seed)  # then overwrite its random state with the saved one
        env.unwrapped.np_random.bit_generator.state = res["env_rng"]
        first_seed = None
        # an exact continuation is the same run; recorded so that a reader (and the protocol) can check the commit
        _note_continuation(out, "resumes", env_steps)
        rows = [r for r in runs.read_rows(out) if r["env_steps"] <= env_steps]
    else:
        (out / "config.json").write_text(
            json.dumps(
                {
                    "train": asdict(train_cfg),
                    "sections": runs.sections_to_json(sections),
                    "preset": preset,
                    "env_kwargs": env_kwargs,
                    "hrl_edu_version": runs.package_version(),
                    "commit": git_commit(),
                    "command": runs.command_line(algo, env_id, train_cfg, overrides, preset, env_kwargs),
                },
                indent=2,
            )
        )

    from tqdm.auto import tqdm

    writer = _tensorboard_writer(out)

    bar = tqdm(total=train_cfg.total_steps, initial=min(env_steps, train_cfg.total_steps), disable=not progress,
               desc=f"{algo} {train_cfg.env_id.split('/')[-1]} seed {train_cfg.seed}", unit="step")
    start = time.perf_counter()
    window: dict[str, list[float]] = defaultdict(list)
    while env_steps < train_cfg.total_steps:
        stats = agent.run_episode(env, train=True, seed=first_seed)
        first_seed = None
        env_steps += stats["steps"]
        episodes += 1
        bar.update(min(stats["steps"], max(0, train_cfg.total_steps - bar.n)))
        window["train_success_rate"].append(stats["is_success"])
        for k, v in stats.items():
            if k not in ("steps", "return", "is_success"):
                window[k].append(v)
        if env_steps >= next_eval or env_steps >= train_cfg.total_steps:
            row = {"env_steps": env_steps, "episodes": episodes}
            row.update(evaluate(agent, eval_env, train_cfg.eval_episodes, train_cfg.eval_seed))
            row["wall_s"] = round(wall_before + time.perf_counter() - start, 3)
            row.update({k: float(np.mean(v)) for k, v in window.items()})
            if hasattr(agent, "diagnostics"):  # per-level instruments (hrl_edu.diagnostics)
                row.update(agent.diagnostics())
            rows.append(row)
            window.clear()
            while next_eval <= env_steps:
                next_eval += train_cfg.eval_every
            runs.write_metrics(out / "metrics.csv", rows)
            if writer is not None:
                for k, v in row.items():
                    if k != "env_steps":
                        writer.add_scalar(k, v, env_steps)
                writer.flush()
            runs.atomic_torch_save({"agent": agent.state_dict(), "env_steps": env_steps}, out / "checkpoint.pt")
            runs.atomic_torch_save(
                {
                    "agent": agent.resume_state(),
                    "env_steps": env_steps,
                    "episodes": episodes,
                    "next_eval": next_eval,
                    "wall_s": row["wall_s"],
                    "env_rng": env.unwrapped.np_random.bit_generator.state,
                },
                out / "resume.pt",
            )
            bar.set_postfix(success=f"{row['eval_success_rate']:.2f}")
    bar.close()
    if writer is not None:
        writer.close()
    env.close()
    eval_env.close()
    return out


def _tensorboard_writer(out: Path):
    """A TensorBoard writer into ``out/tb`` when the ``tensorboard`` package is installed (optional), else None."""
    if os.environ.get("HRL_EDU_TENSORBOARD", "1") == "0":
        return None
    try:
        from torch.utils.tensorboard import SummaryWriter
    except ImportError:  # tensorboard not installed: metrics.csv is the record
        return None
    return SummaryWriter(log_dir=str(out / "tb"))



def evaluate(agent, env: gym.Env, episodes: int, seed: int) -> dict[str, float]:
    """Greedy episodes seeded ``seed + i``; success = ``info["is_success"]`` at the last step."""
    check_positive("episodes", episodes, "evaluation episodes")
    succ, rets, lens = [], [], []
    for i in range(episodes):
        s = agent.run_episode(env, train=False, seed=seed + i)
        succ.append(s["is_success"])
        rets.append(s["return"])
        lens.append(s["steps"])
    return {
        "eval_success_rate": float(np.mean(succ)),
        "eval_return": float(np.mean(rets)),
        "eval_success_std": float(np.std(succ, ddof=1)) if len(succ) > 1 else float("nan"),  # ddof=1, as everywhere
        "eval_ep_len": float(np.mean(lens)),
    }



def evaluate_run(run_dir: str | Path, episodes: int = 20, seed: int = 12345, video: str | Path | None = None,
                 video_episodes: int = 1) -> dict:
    """Load a run from its directory and evaluate it greedily; optionally write an mp4 of the first episodes."""
    check_positive("episodes", episodes, "evaluation episodes")
    check_positive("video_episodes", video_episodes, "episodes in the video")
    run = load_run(run_dir)
    env = run.make_env(render_mode="rgb_array") if video else run.make_env()
    result = evaluate(run.agent, env, episodes, seed)
    if video:
        from hrl_edu import video as _video

        frames = []
        for i in range(video_episodes):
            def grab(markers, _env=env):
                contract(_env).set_markers(markers)
                frames.append(_env.render())

            run.agent.run_episode(env, train=False, seed=seed + i, on_step=grab)
        _video.write_mp4(frames, video, fps=env.metadata.get("render_fps", 20))
        result["video"] = str(video)
    env.close()
    return {"episodes": episodes, **result}
