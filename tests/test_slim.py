"""Evaluation-only checkpoints (`hrl-edu slim`): the same greedy agent in a quarter of the bytes, and a clear error
when training is asked to continue from one."""

import shutil
import subprocess
import sys

import pytest
import torch

from hrl_edu import train

TINY = {"learning_starts": "50", "batch_size": "16", "eval_episodes": "2", "eval_every": "100", "buffer_size": "1000"}
RUNS = {  # a flat learner and a two-level hierarchy (levels nest their learners' states in a list)
    "ddpg-her": ("PointReach-v0", {**TINY, "hidden": "64,64"}, 200),
    "hac": ("PointFourRooms-v0", {"eval_episodes": "2", "eval_every": "200", "batch_size": "16", "ddpg.hidden": "64,64",
                                   "learning_starts_episodes": "1", "time_scales": "5,5"}, 400),
}


@pytest.fixture(scope="module", params=sorted(RUNS))
def pair(request, tmp_path_factory):
    """A trained run and its slimmed copy."""
    algo = request.param
    env, sets, steps = RUNS[algo]
    root = tmp_path_factory.mktemp(algo)
    full = train.train(algo, env, steps=steps, seed=0, out=root / "full", overrides=sets, progress=False)
    slim = shutil.copytree(full, root / "slim")
    (slim / "resume.pt").unlink()
    return algo, full, slim, train.slim_checkpoint(slim)


def _tensors(state, path=""):
    if isinstance(state, dict):
        for k, v in state.items():
            yield from _tensors(v, f"{path}/{k}")
    elif isinstance(state, (list, tuple)):
        for i, v in enumerate(state):
            yield from _tensors(v, f"{path}/{i}")
    elif isinstance(state, torch.Tensor):
        yield path, state


def test_slim_state_drops_optimisers_and_targets_only():
    state = {"actor": {"w": 1.0}, "actor_target": {"w": 1.0}, "actor_opt": {"state": {}},
             "levels": [{"critic": {"b": 0.0}, "critic_target": {}, "opt": {}}], "target_entropy": -2.0, "steps": 7}
    assert train.slim_state(state) == {"actor": {"w": 1.0}, "levels": [{"critic": {"b": 0.0}}], "target_entropy": -2.0,
                                       "steps": 7}


def test_slim_checkpoint_is_smaller_and_loads_the_same_networks(pair):
    algo, full, slim, (before, after) = pair
    assert after < 0.5 * before, (algo, before, after)
    a, b = train.load_run(full).agent.state_dict(), train.load_run(slim).agent.state_dict()
    kept = dict(_tensors(train.slim_state(a)))
    got = dict(_tensors(b))
    assert kept and all(torch.equal(v, got[k]) for k, v in kept.items())
    # and they are the trained networks, not the ones the seed builds (else the equalities above would be empty)
    run = train.load_run(full)
    fresh = dict(_tensors(train._algo(algo).build(run.make_env(), run.sections, run.train_cfg.seed).state_dict()))
    assert any(not torch.equal(v, fresh[k]) for k, v in kept.items() if "actor" in k)
    # each target network is rebuilt as a copy of its online network
    targets = [k for k in got if "_target/" in k]
    assert targets and all(torch.equal(got[k], got[k.replace("_target/", "/")]) for k in targets)


def test_slim_checkpoint_replays_the_same_greedy_evaluation(pair):
    _, full, slim, _ = pair
    a = train.evaluate_run(full, episodes=3, seed=4)
    b = train.evaluate_run(slim, episodes=3, seed=4)
    assert a == b


def test_slimming_twice_changes_nothing(pair):
    _, _, slim, (_, after) = pair
    stamp = (slim / "checkpoint.pt").stat().st_mtime_ns
    assert train.slim_checkpoint(slim) == (after, after)
    assert (slim / "checkpoint.pt").stat().st_mtime_ns == stamp  # not rewritten


@pytest.mark.parametrize("resume", [True, "warm"])
def test_training_refuses_to_continue_from_a_slim_checkpoint(pair, tmp_path, resume):
    algo, full, slim, _ = pair
    out = shutil.copytree(slim, tmp_path / "run")
    if resume is True:  # an exact resume needs resume.pt too: give it the full run's
        shutil.copy(full / "resume.pt", out / "resume.pt")
    env, _, steps = RUNS[algo]
    with pytest.raises(ValueError, match=r"checkpoint.pt is an evaluation-only checkpoint .*training cannot continue"):
        train.train(algo, env, steps=2 * steps, out=out, resume=resume, progress=False)


def test_cli_slim_reports_sizes_and_names_a_missing_checkpoint(pair, tmp_path):
    _, full, _, _ = pair
    out = shutil.copytree(full, tmp_path / "run")
    ok = subprocess.run([sys.executable, "-m", "hrl_edu.cli", "slim", str(out)], capture_output=True, text=True,
                        timeout=300)
    assert ok.returncode == 0 and "MB ->" in ok.stdout, ok.stderr
    bad = subprocess.run([sys.executable, "-m", "hrl_edu.cli", "slim", str(tmp_path)], capture_output=True, text=True,
                         timeout=300)
    assert bad.returncode != 0 and "has no checkpoint.pt to slim" in bad.stderr
