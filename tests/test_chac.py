"""CHAC: HAC with per-level curiosity, through HAC's batch hooks."""

import numpy as np
import pytest
import torch

from hrl_edu import train

SMALL = {"levels": "2", "time_scales": "10,10", "batch_size": "64", "updates_per_episode": "5",
         "learning_starts_episodes": "1", "min_buffer_size": "10", "ddpg.hidden": "32,32",
         "eval_every": "400", "eval_episodes": "3"}


def _run(tmp_path, algo, name, **extra):
    out = train.train(algo, "PointFourRooms-v0", steps=800, seed=0, out=tmp_path / name,
                      overrides={**SMALL, **extra}, progress=False)
    return train.read_metrics(out)


@pytest.fixture(scope="module")
def hac_run(tmp_path_factory):
    """Plain HAC at the shared seed: what CHAC with eta = 1 must equal and CHAC with eta < 1 must not."""
    tmp = tmp_path_factory.mktemp("hac")
    return _run(tmp, "hac", "hac"), tmp / "hac"


def _level_critics(run_dir):
    state = torch.load(run_dir / "checkpoint.pt", weights_only=False)["agent"]
    return [{k: v for k, v in lvl["critic"].items()} for lvl in state["levels"]]


def test_eta_one_is_exactly_hac(tmp_path, hac_run):
    hac = hac_run[0]
    chac = _run(tmp_path, "chac", "chac", eta="1.0", **{"curiosity.hidden": "16"})
    keys = [k for k in hac[0] if k != "wall_s"]
    assert [[r[k] for k in keys] for r in hac] == [[r[k] for k in keys] for r in chac]
    assert "l0_fw_loss" in chac[-1] and "l1_curiosity_mean" in chac[-1]


def test_chac_curiosity_changes_learning_and_stays_bounded(tmp_path, hac_run):
    hac, hac_dir = hac_run
    rows = _run(tmp_path, "chac", "chac", eta="0.5", **{"curiosity.hidden": "16"})
    last = rows[-1]
    for lvl in (0, 1):
        # a signal, not its bounds (those hold by construction, tests/test_curiosity.py): neither the -1 of "no
        # span yet" nor one value across the batch
        assert -1.0 < last[f"l{lvl}_curiosity_mean"] < 0.0
        assert last[f"l{lvl}_curiosity_p10"] < last[f"l{lvl}_curiosity_p90"]
        assert np.isfinite(last[f"l{lvl}_fw_loss"]) and last[f"l{lvl}_fw_loss"] > 0
    # changes learning: the same seed, the same episodes until the first update; with r = 0.5 r_e + 0.5 r_c the
    # critics learn other values than HAC's, at both levels (eta = 1 gives HAC's exactly, above)
    for lvl in (0, 1):
        assert rows[0][f"l{lvl}_critic_loss"] != hac[0][f"l{lvl}_critic_loss"], lvl
    for lvl, (mine, theirs) in enumerate(zip(_level_critics(tmp_path / "chac"), _level_critics(hac_dir), strict=True)):
        assert any(not torch.equal(mine[k], theirs[k]) for k in mine), f"level {lvl} critic is HAC's"


def test_chac_checkpoint_round_trip(tmp_path):
    rows = _run(tmp_path, "chac", "c", **{"curiosity.hidden": "16"})
    run = train.load_run(tmp_path / "c")
    assert len(run.agent.curiosity) == 2
    saved = torch.load(tmp_path / "c" / "checkpoint.pt", weights_only=False)["agent"]["curiosity"]
    fresh = train._algo("chac").build(run.make_env(), run.sections, run.train_cfg.seed)
    for lvl, (loaded, untrained, want) in enumerate(zip(run.agent.curiosity, fresh.curiosity, saved, strict=True)):
        # the forward models and the running min/max are the saved ones, not those of a freshly built agent
        assert all(torch.equal(v, want["model"][k]) for k, v in loaded.model.state_dict().items()), lvl
        assert not all(torch.equal(v, want["model"][k]) for k, v in untrained.model.state_dict().items()), lvl
        assert (loaded.minmax.lo, loaded.minmax.hi) == (want["minmax"]["lo"], want["minmax"]["hi"]) != (
            untrained.minmax.lo, untrained.minmax.hi)
    env = run.make_env()
    got = train.evaluate(run.agent, env, run.train_cfg.eval_episodes, run.train_cfg.eval_seed)
    assert got["eval_return"] == rows[-1]["eval_return"]  # the live agent's last evaluation, replayed


def test_hac_checkpoint_is_refused_by_chac(tmp_path):
    _run(tmp_path, "hac", "h")
    state = torch.load(tmp_path / "h" / "checkpoint.pt", weights_only=False)
    run = train.load_run(tmp_path / "h")
    from hrl_edu import curiosity
    from hrl_edu.curiosity import CuriosityConfig

    chac = curiosity.CHAC(run.make_env(), run.sections["hac"], run.sections["ddpg"], CuriosityConfig(hidden=(16,)))
    with pytest.raises(ValueError, match="no forward models"):
        chac.load_state_dict(state["agent"])


@pytest.mark.parametrize("algo", ["hac", "chac"])
def test_interrupted_run_resumed_from_resume_pt_equals_the_run_in_one_piece(tmp_path, algo):
    """A run stopped at an evaluation and continued from resume.pt (replay buffers, optimisers, random states and
    the curiosity normaliser) writes the same metrics as the run that never stopped: the resumed run is the same
    experiment, unlike a warm restart from checkpoint.pt alone."""
    extra = {"curiosity.hidden": "16", "curiosity.normalisation": "minmax"} if algo == "chac" else {}
    kw = dict(seed=0, overrides={**SMALL, **extra}, progress=False)
    whole = train.train(algo, "PointFourRooms-v0", steps=1200, out=tmp_path / "whole", **kw)
    part = train.train(algo, "PointFourRooms-v0", steps=800, out=tmp_path / "part", **kw)
    train.train(algo, "PointFourRooms-v0", steps=1200, out=part, resume=True, **kw)
    a, b = train.read_metrics(whole), train.read_metrics(part)
    keys = [k for k in a[0] if k != "wall_s"]
    assert [int(r["env_steps"]) for r in b][-1] >= 1200 and len(a) == len(b) >= 3
    assert [[r[k] for k in keys] for r in a] == [[r[k] for k in keys] for r in b]
