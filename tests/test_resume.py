"""Checkpoints and resume, for every algorithm family, checked against what the live run did.

Two properties, each of which fails when its mechanism is switched off:

* **resume is exact**: a run stopped at its first evaluation and continued with ``--resume`` writes the same
  metrics.csv (all but wall-clock columns) and the same final parameters, bit for bit, as the run that never
  stopped. A resume that drops a replay buffer, a random generator, a normaliser or the curriculum's state
  shows up here.
* **a checkpoint is the live agent**: the agent :func:`hrl_edu.train.load_run` rebuilds from a run directory
  re-evaluates to exactly the returns the live agent logged at its last evaluation (greedy evaluation is
  deterministic) and holds every tensor of checkpoint.pt, which a freshly built agent of the same seed does not.
  Two loads of one directory would agree even if loading did nothing; these comparisons do not.
"""

import numpy as np
import pytest
import torch
from state_paths import tensors as _tensors

from hrl_edu import train

FLAT = {"hidden": "32,32", "learning_starts": "50", "batch_size": "32", "eval_episodes": "2", "eval_every": "150",
        "buffer_size": "2000"}
HAC = {"levels": "2", "time_scales": "10,10", "hac.batch_size": "32", "updates_per_episode": "3",
       "learning_starts_episodes": "1", "min_buffer_size": "10", "ddpg.hidden": "16,16",
       "eval_every": "300", "eval_episodes": "2"}
REG = {"regularisation.first_update": "1", "regularisation.interval": "2", "regularisation.steps_per_update": "5",
       "regularisation.c": "5", "regularisation.hidden": "16", "hac_reg.store_size": "500"}
HSAC = {"learning_starts": "40", "eval_every": "100", "eval_episodes": "2", "batch_size": "16",
        "meta_batch_size": "8", "buffer_size": "2000", "sac.hidden": "16,16", "meta.hidden": "16,16"}

#: family -> (env, overrides, steps of the uninterrupted run); the interrupted one stops at its first evaluation
FAMILIES = {
    "sac-her": ("PointReach-v0", FLAT, 300),
    "ddpg-her": ("PointReach-v0", FLAT, 300),
    "sac": ("PointReach-v0", FLAT, 300),
    "hac": ("PointFourRooms-v0", HAC, 600),
    "chac": ("PointFourRooms-v0", {**HAC, "curiosity.hidden": "16"}, 600),
    "hac-reg": ("PointFourRooms-v0", {**HAC, **REG}, 600),
    "rchac": ("PointFourRooms-v0", {**HAC, **REG, "curiosity.hidden": "16"}, 600),
    "hsac": ("hrl_edu/ArmReach7DoF-v0", HSAC, 200),
    "hsac-dcl": ("hrl_edu/ArmReach7DoF-v0", HSAC, 200),
}


def _train(tmp_path, algo, name, steps, resume=False):
    env_id, sets, _ = FAMILIES[algo]
    return train.train(algo, env_id, steps=steps, seed=0, out=tmp_path / name, progress=False,
                       overrides=None if resume else sets, resume=resume)


_STRAIGHT: dict = {}


@pytest.fixture(scope="module")
def straight_runs(tmp_path_factory):
    """The uninterrupted run of each family, trained once for both tests."""
    def get(algo):
        if algo not in _STRAIGHT:
            _STRAIGHT[algo] = _train(tmp_path_factory.mktemp(algo), algo, "straight", FAMILIES[algo][2])
        return _STRAIGHT[algo]
    yield get
    _STRAIGHT.clear()


def _without_wall(rows):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def _same_nan(a, b):
    """Row lists equal, NaN equal to NaN (an empty cell is NaN in both)."""
    if len(a) != len(b) or any(set(x) != set(y) for x, y in zip(a, b, strict=True)):
        return False
    return all(x[k] == y[k] or (x[k] != x[k] and y[k] != y[k]) for x, y in zip(a, b, strict=True) for k in x)


def _differing(a, b) -> list[str]:
    """Paths of the tensors that differ between two state dicts (or exist in only one)."""
    ta, tb = dict(_tensors(a)), dict(_tensors(b))
    assert ta and tb, "no parameters found in the state dict"
    return sorted(set(ta) ^ set(tb)) + [k for k in ta.keys() & tb.keys()
                                         if not np.array_equal(ta[k], tb[k], equal_nan=True)]


def _assert_same_parameters(a, b):
    differ = _differing(a, b)
    assert not differ, f"parameters differ: {differ[:5]}"


@pytest.mark.parametrize("algo", list(FAMILIES))
def test_resume_is_bit_for_bit_the_uninterrupted_run(tmp_path, algo, straight_runs):
    steps = FAMILIES[algo][2]
    first_eval = int(FAMILIES[algo][1]["eval_every"])
    straight = straight_runs(algo)
    part = _train(tmp_path, algo, "part", first_eval)
    assert len(train.read_metrics(part)) == 1
    _train(tmp_path, algo, "part", steps, resume=True)
    want, got = train.read_metrics(straight), train.read_metrics(part)
    assert len(want) >= 2, "the uninterrupted run must evaluate after the interruption point"
    assert _same_nan(_without_wall(want), _without_wall(got)), (want, got)
    _assert_same_parameters(torch.load(straight / "checkpoint.pt", weights_only=False),
                            torch.load(part / "checkpoint.pt", weights_only=False))


@pytest.mark.parametrize("algo", ["sac-her", "ddpg-her", "hac", "chac", "rchac", "hsac-dcl"])
def test_loaded_checkpoint_reproduces_the_live_agents_last_evaluation(algo, straight_runs):
    out = straight_runs(algo)
    last = train.read_metrics(out)[-1]
    run = train.load_run(out)
    cfg = run.train_cfg
    env = run.make_env()
    got = train.evaluate(run.agent, env, cfg.eval_episodes, cfg.eval_seed)
    assert got["eval_return"] == last["eval_return"] and got["eval_success_rate"] == last["eval_success_rate"]
    # what was loaded is the checkpoint, every tensor of it; a freshly built agent of the same seed differs
    saved = torch.load(out / "checkpoint.pt", weights_only=False)["agent"]
    _assert_same_parameters(run.agent.state_dict(), saved)
    fresh = train._algo(algo).build(env, run.sections, cfg.seed)
    assert _differing(fresh.state_dict(), saved), "the check cannot tell a loaded agent from a fresh one"
    env.close()
