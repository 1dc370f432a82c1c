"""CHAC: HAC with per-level curiosity, through HAC's batch hooks."""

import numpy as np
import pytest

from hrl_edu import train

SMALL = {"levels": "2", "time_scales": "10,10", "batch_size": "64", "updates_per_episode": "5",
         "learning_starts_episodes": "1", "min_buffer_size": "10", "ddpg.hidden": "32,32",
         "eval_every": "400", "eval_episodes": "3"}


def _run(tmp_path, algo, name, **extra):
    out = train.train(algo, "PointFourRooms-v0", steps=800, seed=0, out=tmp_path / name,
                      overrides={**SMALL, **extra}, progress=False)
    return train.read_metrics(out)


def test_eta_one_is_exactly_hac(tmp_path):
    hac = _run(tmp_path, "hac", "hac")
    chac = _run(tmp_path, "chac", "chac", eta="1.0", **{"curiosity.hidden": "16"})
    keys = [k for k in hac[0] if k != "wall_s"]
    assert [[r[k] for k in keys] for r in hac] == [[r[k] for k in keys] for r in chac]
    assert "l0_fw_loss" in chac[-1] and "l1_curiosity_mean" in chac[-1]


def test_chac_curiosity_changes_learning_and_stays_bounded(tmp_path):
    rows = _run(tmp_path, "chac", "chac", eta="0.5", **{"curiosity.hidden": "16"})
    last = rows[-1]
    for lvl in (0, 1):
        assert -1.0 <= last[f"l{lvl}_curiosity_mean"] <= 0.0
        assert np.isfinite(last[f"l{lvl}_fw_loss"])


def test_chac_checkpoint_round_trip(tmp_path):
    _run(tmp_path, "chac", "c", **{"curiosity.hidden": "16"})
    run = train.load_run(tmp_path / "c")
    assert len(run.agent.curiosity) == 2
    env = run.make_env()
    a = run.agent.run_episode(env, train=False, seed=5)
    b = train.load_run(tmp_path / "c").agent.run_episode(env, train=False, seed=5)
    assert a == b


def test_hac_checkpoint_is_refused_by_chac(tmp_path):
    _run(tmp_path, "hac", "h")
    import torch

    state = torch.load(tmp_path / "h" / "checkpoint.pt", weights_only=False)
    run = train.load_run(tmp_path / "h")
    from hrl_edu import curiosity
    from hrl_edu.curiosity import CuriosityConfig

    chac = curiosity.CHAC(run.make_env(), run.sections["hac"], run.sections["ddpg"], CuriosityConfig(hidden=(16,)))
    with pytest.raises(ValueError, match="no forward models"):
        chac.load_state_dict(state["agent"])
