"""The training loop and run directories: reproducible, resumable, loadable, with clear errors."""

import csv
import json
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from hrl_edu import train
from hrl_edu.envs.base import success_reward

TINY = {"hidden": "32,32", "learning_starts": "100", "batch_size": "32", "eval_episodes": "3", "eval_every": "200",
        "buffer_size": "5000"}


def _run(tmp_path, name="run", algo="sac-her", steps=400, seed=0, **extra):
    return train.train(algo, "PointReach-v0", steps=steps, seed=seed, out=tmp_path / name,
                       overrides={**TINY, **extra}, progress=False)


def _rows(path):
    with open(path / "metrics.csv") as fh:
        return list(csv.DictReader(fh))


def _without_wall(rows):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


@pytest.mark.parametrize("algo", ["sac-her", "sac", "ddpg-her", "ddpg"])
def test_run_directory_contents(tmp_path, algo):
    out = _run(tmp_path, algo=algo)
    for name in ("config.json", "metrics.csv", "checkpoint.pt", "resume.pt"):
        assert (out / name).exists(), name
    rows = _rows(out)
    assert [int(r["env_steps"]) for r in rows] == [200, 400]
    for col in ("env_steps", "episodes", "eval_success_rate", "eval_return", "wall_s", "train_success_rate"):
        assert col in rows[0]
    assert "critic_loss" in rows[-1] and rows[-1]["critic_loss"] != ""
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["train"]["algo"] == algo and cfg["commit"] and cfg["command"].startswith("hrl-edu train")


def test_same_seed_same_metrics(tmp_path):
    a = _rows(_run(tmp_path, "a", seed=3))
    b = _rows(_run(tmp_path, "b", seed=3))
    c = _rows(_run(tmp_path, "c", seed=4))
    assert _without_wall(a) == _without_wall(b)
    assert _without_wall(a) != _without_wall(c)


def test_resume_continues_exactly(tmp_path):
    full = _rows(_run(tmp_path, "full", steps=600))
    part = _run(tmp_path, "part", steps=400)
    train.train("sac-her", "PointReach-v0", steps=600, out=part, resume=True, progress=False)
    resumed = _rows(part)
    assert [r["env_steps"] for r in resumed] == ["200", "400", "600"]
    assert _without_wall(resumed) == _without_wall(full)
    # the continuation is on record with its commit, so the protocol can tell it from a run resumed under other code
    cfg = json.loads((part / "config.json").read_text())
    assert [r["env_steps"] for r in cfg["resumes"]] == [400] and cfg["resumes"][0]["commit"] == cfg["commit"]


def test_load_run_from_directory_alone_is_the_trained_agent(tmp_path):
    out = _run(tmp_path)
    run = train.load_run(out)
    env = run.make_env()
    # greedy evaluation is deterministic: the loaded agent replays the live agent's last evaluation exactly
    got = train.evaluate(run.agent, env, run.train_cfg.eval_episodes, run.train_cfg.eval_seed)
    last = train.read_metrics(out)[-1]
    assert (got["eval_return"], got["eval_success_rate"]) == (last["eval_return"], last["eval_success_rate"])
    # ... and it is not the untrained agent the same seed builds (what a loader that loads nothing returns)
    fresh = train._algo("sac-her").build(env, run.sections, run.train_cfg.seed)
    obs, _ = env.reset(seed=0)
    assert not np.array_equal(run.agent.act(obs), fresh.act(obs))
    # evaluate_run plays the same greedy episodes from the directory alone
    res = train.evaluate_run(out, episodes=run.train_cfg.eval_episodes, seed=run.train_cfg.eval_seed)
    assert (res["eval_return"], res["eval_success_rate"]) == (last["eval_return"], last["eval_success_rate"])


def test_cli_eval_writes_a_video_of_the_greedy_episode(tmp_path):
    import mediapy

    out = _run(tmp_path)
    path = tmp_path / "v.mp4"
    res = subprocess.run([sys.executable, "-m", "hrl_edu.cli", "eval", str(out), "--episodes", "1", "--seed", "7",
                          "--video", str(path)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and f"video={path}" in res.stdout, res.stderr[-2000:]
    run = train.load_run(out)
    env = run.make_env(render_mode="rgb_array")
    steps = run.agent.run_episode(env, train=False, seed=7)["steps"]
    frame = env.render()
    fps = env.metadata["render_fps"]
    env.close()
    back = mediapy.read_video(str(path))
    # one frame before each step and one after the last: the episode the video says it shows, at the env's rate
    assert len(back) == steps + 1 and back.shape[1:] == frame.shape == (240, 320, 3), (back.shape, steps)
    assert back.metadata.fps == fps
    assert back.std() > 1.0  # not a blank frame


def test_cli_train_and_eval(tmp_path):
    out = tmp_path / "cli"
    sets = [x for k, v in TINY.items() for x in ("--set", f"{k}={v}")]
    cmd = [sys.executable, "-m", "hrl_edu.cli", "train", "sac-her", "PointReach-v0", "--steps", "200",
           "--out", str(out), "--quiet", *sets]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    res = subprocess.run([sys.executable, "-m", "hrl_edu.cli", "eval", str(out), "--episodes", "2"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and "eval_success_rate=" in res.stdout, res.stderr[-2000:]


# -- bad input -------------------------------------------------------------------------------------


def test_unknown_algorithm(tmp_path):
    with pytest.raises(ValueError, match="unknown algorithm 'sac-hrr'; allowed: .*sac-her"):
        train.train("sac-hrr", "PointReach-v0", out=tmp_path / "x")


def test_unknown_set_key_lists_allowed(tmp_path):
    with pytest.raises(ValueError, match="--set hiden: no such config field; allowed: .*sac.hidden"):
        train.train("sac-her", "PointReach-v0", out=tmp_path / "x", overrides={"hiden": "64"})


def test_bad_set_value(tmp_path):
    with pytest.raises(ValueError, match="--set batch_size=many"):
        train.train("sac-her", "PointReach-v0", out=tmp_path / "x", overrides={"batch_size": "many"})
    with pytest.raises(ValueError, match="her_strategy"):
        train.train("sac-her", "PointReach-v0", out=tmp_path / "x", overrides={"her_strategy": "past"})


def test_set_value_of_the_wrong_type_names_the_type(tmp_path):
    for key, value, kind in (("batch_size", "banana", "int"), ("lr", "fast", "float"), ("hidden", "a,b", "int")):
        with pytest.raises(ValueError, match=rf"--set {key}={value}: expected .*the field is (an? |a tuple of ){kind}"):
            train.train("sac-her", "PointReach-v0", out=tmp_path / "x", overrides={key: value})


@pytest.mark.parametrize("steps", [-5, 0])
def test_zero_or_negative_steps_are_refused(tmp_path, steps):
    with pytest.raises(ValueError, match=rf"steps must be an integer >= 1 \(env steps of training\); got {steps}"):
        train.train("sac-her", "PointReach-v0", steps=steps, out=tmp_path / "x")
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("key", ["eval_every", "eval_episodes", "total_steps"])
@pytest.mark.parametrize("value", ["0", "-3"])
def test_zero_or_negative_schedule_settings_are_refused(tmp_path, key, value):
    # eval_every=0 used to spin forever in the loop's schedule update
    with pytest.raises(ValueError, match=rf"--set {key}={value}: {key} must be an integer >= 1 .*got {value}"):
        train.train("sac-her", "PointReach-v0", steps=10, out=tmp_path / "x", overrides={key: value})


def test_evaluation_needs_at_least_one_episode(tmp_path):
    out = _run(tmp_path)
    with pytest.raises(ValueError, match=r"episodes must be an integer >= 1 \(evaluation episodes\); got 0"):
        train.evaluate_run(out, episodes=0)


@pytest.mark.parametrize("args, match", [
    (["train", "sac-her", "PointReach-v0", "--steps", "-5"], "steps must be an integer >= 1"),
    (["train", "sac-her", "PointReach-v0", "--steps", "0"], "steps must be an integer >= 1"),
    (["train", "sac-her", "PointReach-v0", "--steps", "10", "--set", "eval_every=0"], "eval_every must be an integer >= 1"),
    (["eval", "RUN", "--episodes", "0"], "episodes must be an integer >= 1"),
])
def test_cli_refuses_empty_budgets_with_exit_code_2(tmp_path, args, match):
    args = [str(tmp_path / "run") if a == "RUN" else a for a in args]
    if args[0] == "train":
        args += ["--out", str(tmp_path / "t"), "--quiet"]
    res = subprocess.run([sys.executable, "-m", "hrl_edu.cli", *args], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and match in res.stderr, res.stdout + res.stderr


def test_run_directory_without_checkpoint(tmp_path):
    (tmp_path / "r").mkdir()
    with pytest.raises(FileNotFoundError, match="no config.json"):
        train.load_run(tmp_path / "r")
    (tmp_path / "r" / "config.json").write_text("{}")
    with pytest.raises(FileNotFoundError, match="no checkpoint.pt"):
        train.load_run(tmp_path / "r")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        train.load_run(tmp_path / "nope")


def test_corrupt_checkpoint_says_why(tmp_path):
    out = _run(tmp_path)
    (out / "checkpoint.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="checkpoint.pt could not be loaded"):
        train.load_run(out)


def test_refuses_to_overwrite_a_run(tmp_path):
    out = _run(tmp_path)
    with pytest.raises(FileExistsError, match="--resume"):
        train.train("sac-her", "PointReach-v0", out=out)


class _FlatObsEnv(gym.Env):
    observation_space = spaces.Box(-1, 1, (4,))
    action_space = spaces.Box(-1, 1, (2,))


class _NotVectorisedEnv(gym.Env):
    observation_space = spaces.Dict({k: spaces.Box(-1, 1, (2,)) for k in ("observation", "achieved_goal", "desired_goal")})
    action_space = spaces.Box(-1, 1, (2,))

    def compute_reward(self, achieved, desired, info):
        return float(success_reward(achieved, desired, np.full(2, 0.1)).reshape(-1)[0])  # one float: a common bug


def test_non_dict_observation_space_is_refused():
    with pytest.raises(ValueError, match="must be a Dict with keys"):
        train.check_goal_env(_FlatObsEnv())


def test_non_vectorised_compute_reward_is_detected():
    with pytest.raises((TypeError, ValueError), match="vectori"):
        train.check_goal_env(_NotVectorisedEnv())


def test_tensorboard_logs_the_metrics_rows(tmp_path, monkeypatch):
    pytest.importorskip("tensorboard", reason="tensorboard is in the dev extra: pip install -e '.[dev]'")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    monkeypatch.setenv("HRL_EDU_TENSORBOARD", "1")  # the suite turns it off elsewhere (conftest)
    out = _run(tmp_path)
    acc = EventAccumulator(str(out / "tb"))
    acc.Reload()
    rows = train.read_metrics(out)
    for tag in ("eval_success_rate", "eval_return", "critic_loss"):
        events = acc.Scalars(tag)
        assert [e.step for e in events] == [r["env_steps"] for r in rows], tag
        np.testing.assert_allclose([e.value for e in events], [r[tag] for r in rows], rtol=1e-6, err_msg=tag)


def test_tensorboard_off_writes_no_events(tmp_path, monkeypatch):
    monkeypatch.setenv("HRL_EDU_TENSORBOARD", "0")
    out = _run(tmp_path)
    assert not (out / "tb").exists()


def test_evaluate_reports_the_sample_std_of_its_episodes():
    import numpy as np

    from hrl_edu import train as _t

    class Alternating:  # succeeds on even seeds
        def run_episode(self, env, train, seed):
            return {"is_success": float(seed % 2 == 0), "return": -1.0, "steps": 5}

    out = _t.evaluate(Alternating(), None, episodes=4, seed=0)
    assert out["eval_success_rate"] == 0.5
    assert out["eval_success_std"] == pytest.approx(np.std([1, 0, 1, 0], ddof=1))  # 0.577; ddof=0 gives 0.5
