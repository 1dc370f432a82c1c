"""hrl_edu.curiosity's wiring and ring buffer on tiny hand-made inputs: the window range's ring, attach's per-level
forward models and batch hook, and CHAC's sections, build and checkpoint (no training).

Each test pins one behaviour that tests/test_curiosity.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md); tests/test_chac.py checks CHAC by training runs, too slow for mutation testing.
"""

from types import SimpleNamespace

import numpy as np
import pytest
import torch
from messages import full

from hrl_edu import agent as agent_mod
from hrl_edu import curiosity, hac
from hrl_edu.curiosity import (
    Curiosity,
    CuriosityConfig,
    RunningMinMax,
    WindowRange,
    control,
    mix,
    normalise,
    prediction_error,
)


def same_weights(a: torch.nn.Module, b: torch.nn.Module) -> bool:
    sa, sb = a.state_dict(), b.state_dict()
    return sa.keys() == sb.keys() and all(torch.equal(sa[k], sb[k]) for k in sa)


# ------------------------------------------------------------------------- the pure pieces
def test_prediction_error_refuses_other_shapes_and_normalise_is_float64():
    with pytest.raises(ValueError, match=full("prediction (2, 3) and target (2, 2) shapes differ")):
        prediction_error(np.zeros((2, 3)), np.zeros((2, 2)))
    r = normalise(np.float32([0.5, 2.0]), 0.0, 1.0)
    assert r.dtype == np.float64 and r.tolist() == [-0.5, 0.0]
    flat = normalise(np.float32([0.1, 0.2]), 1.0, 1.0)  # no span: -1 for each error
    assert flat.dtype == np.float64 and flat.shape == (2,) and flat.tolist() == [-1.0, -1.0]


def test_mix_is_float32_exact_at_eta_one_and_refuses_eta_outside_the_unit_interval():
    r_e = np.array([0.0, -1.0, -1.0])  # float64 in
    out = mix(r_e, [np.nan, 0.5, -0.5], 1.0)  # eta = 1: r_e exactly, whatever r_c is
    assert out.dtype == np.float32 and out.tolist() == [0.0, -1.0, -1.0]
    rng = np.random.default_rng(0)
    re32, rc32 = rng.uniform(-1, 0, 1000).astype(np.float32), rng.uniform(-1, 0, 1000).astype(np.float32)
    got = mix(re32, rc32, 0.3)
    assert got.dtype == np.float32
    assert np.array_equal(got, np.float32(0.3) * re32 + np.float32(1.0 - 0.3) * rc32)  # in float32 arithmetic
    rc64 = rng.uniform(-1, 0, 1000)  # r_c as control() returns it, float64: cast to float32 before mixing
    assert np.array_equal(mix(re32, rc64, 0.3), np.float32(0.3) * re32 + np.float32(1.0 - 0.3) * rc64.astype(np.float32))
    for bad in (1.5, -0.1):
        with pytest.raises(ValueError, match=full(f"eta must be in [0, 1]; got {bad}")):
            mix(r_e, r_e, bad)


def test_control_draws_and_its_message():
    r = np.float32([-1.0, -0.5, 0.0, -0.25])
    assert control(r, "surprise", np.random.default_rng(0)).dtype == np.float64
    r64 = r.astype(np.float64)
    want = r64.mean() + r64.std() * np.random.default_rng(5).standard_normal(4)
    np.testing.assert_allclose(control(r, "matched", np.random.default_rng(5)), want, rtol=1e-12)
    with pytest.raises(ValueError, match=full("signal 'constant' has no surprise to transform; allowed: surprise, "
                                              "matched, shuffled")):
        control(r, "constant", np.random.default_rng(0))


def test_running_minmax_freezes_after_exactly_its_count():
    m = RunningMinMax(3)
    assert (m.lo, m.hi, m.count, m.frozen) == (np.inf, -np.inf, 0, False)
    m.update([1.0, 2.0])
    assert not m.frozen
    m.update([5.0])  # the third error: counted, then frozen
    m.update([9.0])
    assert (m.lo, m.hi, m.count, m.frozen) == (1.0, 5.0, 3, True)


def test_config_checks_and_their_messages():
    CuriosityConfig(window=2, window_trim=0.0)  # the smallest window is allowed
    for kw, message in (({"apply_to": "x"}, "apply_to 'x' unknown; allowed: all, no_penalty"),
                        ({"normalisation": "x"}, "normalisation 'x' unknown; allowed: window, minmax"),
                        ({"window": 1}, "window must be >= 2 errors; got 1"),
                        ({"window_trim": 0.5}, "window_trim must be in [0, 0.5); got 0.5"),
                        ({"window_trim": 1.0}, "window_trim must be in [0, 0.5); got 1.0")):
        with pytest.raises(ValueError, match=full(message)):
            CuriosityConfig(**kw)


def test_curiosity_builds_from_its_config_and_seed():
    cfg = CuriosityConfig(hidden=(8,), lr=0.01)
    c = Curiosity(3, 2, cfg, seed=4)
    assert sum(p.numel() for p in c.model.parameters()) == (5 * 8 + 8) + (8 * 3 + 3)  # [s, a] -> 8 -> s'
    assert c.opt.param_groups[0]["lr"] == 0.01
    assert c.rng.bit_generator.state == np.random.default_rng([4, 3001]).bit_generator.state
    assert same_weights(Curiosity(3, 2, cfg).model, Curiosity(3, 2, cfg, seed=0).model)  # default seed 0
    assert not same_weights(Curiosity(3, 2, cfg, seed=1).model, Curiosity(3, 2, cfg, seed=0).model)
    free = Curiosity(3, 2, CuriosityConfig(hidden=(8,), normalisation="minmax", freeze_minmax=False), capacity=10)
    assert free.minmax.freeze_after is None
    assert Curiosity(3, 2, CuriosityConfig(hidden=(8,), normalisation="minmax"), capacity=10).minmax.freeze_after == 10


def test_reward_mixes_penalties_unless_told_not_to_and_reports_its_diagnostics():
    rng = np.random.default_rng(3)
    b = {"obs": rng.normal(size=(6, 3)).astype(np.float32), "action": rng.normal(size=(6, 2)).astype(np.float32),
         "next_obs": rng.normal(size=(6, 3)).astype(np.float32), "reward": np.full(6, -27.0, np.float32)}
    mask = np.array([True, False, True, False, False, False])
    c = Curiosity(3, 2, CuriosityConfig(hidden=(8,), eta=0.5, normalisation="minmax"))  # apply_to="all"
    err = c.error(b["obs"], b["action"], b["next_obs"])
    mixed, info = c.reward(b, penalty_mask=mask)
    assert np.all(mixed[mask] != -27.0)  # "all": the penalties get the bonus too
    assert sorted(info) == ["curiosity_mean", "curiosity_p10", "curiosity_p50", "curiosity_p90", "fw_error"]
    assert info["fw_error"] == pytest.approx(float(err.mean()))


# ------------------------------------------------------------------------- the window's ring
def test_window_range_defaults_and_a_fresh_range():
    w = WindowRange()
    assert (w.size, w.trim, w.n, w.pos, w.lo, w.hi) == (10_000, 0.05, 0, 0, np.inf, -np.inf)
    two = WindowRange(size=2, trim=0.0)  # the smallest window
    two.update([5.0])
    assert (two.lo, two.hi, two.n) == (5.0, 5.0, 1)  # the one error only, not the empty slot
    with pytest.raises(ValueError, match=full("window must hold at least 2 errors; got 1")):
        WindowRange(size=1)


def test_window_range_keeps_the_last_errors_in_a_ring():
    w = WindowRange(size=3, trim=0.0)
    w.update([1.0, 2.0])
    w.update([3.0, 4.0])  # the ring now holds 2, 3, 4 (1 overwritten)
    assert (w.lo, w.hi, w.n, w.pos) == (2.0, 4.0, 3, 1)
    assert sorted(w.buf.tolist()) == [2.0, 3.0, 4.0]
    w.update([10.0, 20.0, 30.0, 40.0])  # more than the ring holds: its last 3
    assert (w.lo, w.hi) == (20.0, 40.0) and sorted(w.buf.tolist()) == [20.0, 30.0, 40.0]


def test_window_range_state_round_trip_restores_the_ring():
    w = WindowRange(size=4, trim=0.0)
    w.update([5.0, 1.0, 3.0])
    again = WindowRange(size=4, trim=0.0)
    again.load_state_dict(w.state_dict())
    assert again.buf.tolist() == w.buf.tolist() == [5.0, 1.0, 3.0, 0.0]
    for r in (w, again):
        r.update([2.0, 9.0])  # overwrites slot 3 and then slot 0 (the 5)
    assert (again.lo, again.hi) == (w.lo, w.hi) == (1.0, 9.0)


def test_train_step_accepts_a_float64_batch_as_float32():
    rng = np.random.default_rng(1)
    b64 = {"obs": rng.normal(size=(5, 3)), "action": rng.normal(size=(5, 2)), "next_obs": rng.normal(size=(5, 3))}
    b32 = {k: v.astype(np.float32) for k, v in b64.items()}
    cfg = CuriosityConfig(hidden=(8,))
    one, two = Curiosity(3, 2, cfg, seed=0), Curiosity(3, 2, cfg, seed=0)
    assert one.train_step(b64) == two.train_step(b32) > 0
    assert same_weights(one.model, two.model)


# ------------------------------------------------------------------------- attach
def _fake_agent():
    levels = [SimpleNamespace(act_dim=2, buffer=SimpleNamespace(capacity=50)),
              SimpleNamespace(act_dim=3, buffer=SimpleNamespace(capacity=70))]
    return SimpleNamespace(obs_dim=3, levels=levels, batch_hooks=[])


def test_attach_gives_each_level_its_own_seeded_model_with_the_config_and_its_buffer_size():
    cfg = CuriosityConfig(hidden=(8,), normalisation="minmax", eta=0.25)
    for seed, kw in ((4, {"seed": 4}), (0, {})):  # default seed 0
        agent = _fake_agent()
        models = curiosity.attach(agent, cfg, **kw)
        assert len(models) == 2 and len(agent.batch_hooks) == 1
        for i, (m, lvl) in enumerate(zip(models, agent.levels, strict=True)):
            assert m.config is cfg and m.minmax.freeze_after == lvl.buffer.capacity
            twin = Curiosity(3, lvl.act_dim, cfg, capacity=lvl.buffer.capacity, seed=seed + 1000 + i)
            assert same_weights(m.model, twin.model), (seed, i)


def test_attach_hook_runs_after_earlier_hooks_and_mixes_the_reward_of_its_level():
    cfg = CuriosityConfig(hidden=(8,), normalisation="minmax", eta=0.25, apply_to="no_penalty")
    agent = _fake_agent()

    def earlier(level, batch):  # a hook attached before: its reward is the r_e mixed by curiosity's hook
        batch["reward"] = batch["reward"] - 1.0

    agent.batch_hooks.append(earlier)
    models = curiosity.attach(agent, cfg, seed=1)
    assert agent.batch_hooks[0] is earlier and len(agent.batch_hooks) == 2
    rng = np.random.default_rng(0)
    B = 6
    batch = {"obs": rng.normal(size=(B, 3)).astype(np.float32), "action": rng.normal(size=(B, 3)).astype(np.float32),
             "next_obs": rng.normal(size=(B, 3)).astype(np.float32), "reward": np.zeros(B, np.float32),
             "kind": np.array([hac.SUBGOAL_TEST, 0, 1, 0, hac.SUBGOAL_TEST, 1])}
    with torch.no_grad():  # the surprise by hand: per-sample MSE of level 1's model, scaled by its min and max
        pred = models[1].model(torch.as_tensor(batch["obs"]), torch.as_tensor(batch["action"])).numpy()
    err = ((pred - batch["next_obs"]) ** 2).mean(-1)
    r_c = (err - err.min()) / (err.max() - err.min()) - 1.0
    before0 = [p.detach().clone() for p in models[0].model.parameters()]
    before1 = [p.detach().clone() for p in models[1].model.parameters()]
    for hook in agent.batch_hooks:
        info = hook(1, batch)
    r_e = -1.0
    penalty = batch["kind"] == hac.SUBGOAL_TEST
    np.testing.assert_allclose(batch["reward"][penalty], r_e)  # no_penalty: the penalties keep r_e
    np.testing.assert_allclose(batch["reward"][~penalty], 0.25 * r_e + 0.75 * r_c[~penalty], rtol=1e-5, atol=1e-6)
    assert info["fw_loss"] > 0 and models[1].minmax.count == B and models[0].minmax.count == 0
    assert all(torch.equal(p, q) for p, q in zip(before0, models[0].model.parameters(), strict=True))  # level 0 idle
    assert not all(torch.equal(p, q) for p, q in zip(before1, models[1].model.parameters(), strict=True))  # trained


# ------------------------------------------------------------------------- CHAC: sections, build, checkpoint
@pytest.fixture(scope="module")
def env():
    return agent_mod.make_env("PointFourRooms-v0")


def test_chac_sections_are_hacs_for_the_preset_plus_a_default_curiosity_section(env):
    spec = curiosity.ALGORITHM_SPECS["chac"]
    for preset in (None, "chac"):
        sections = spec.defaults(env, preset)
        want = hac.SPEC.defaults(env, preset)
        assert sections == {**want, "curiosity": CuriosityConfig()}, preset
    assert spec.defaults(env, "chac")["hac"] != spec.defaults(env, None)["hac"]  # the preset changes HAC's section
    # a task with values of its own under the preset: the env is passed on (only its id is read)
    causal = SimpleNamespace(spec=SimpleNamespace(id="hrl_edu/CausalDependency-v0"))
    got = spec.defaults(causal, "chac")["hac"]
    assert (got.levels, got.time_scales, got.learning_starts_episodes) == (2, (27, 27), 30)


def _small_sections(env):
    sections = curiosity.ALGORITHM_SPECS["chac"].defaults(env, None)
    sections["curiosity"] = CuriosityConfig(hidden=(8,), eta=0.3)
    return sections


def test_chac_build_wires_the_sections_and_the_seed(env):
    sections = _small_sections(env)
    a = curiosity.ALGORITHM_SPECS["chac"].build(env, sections, 7)
    assert isinstance(a, curiosity.CHAC) and a.config is sections["hac"]
    assert a.curiosity_config is sections["curiosity"] and len(a.curiosity) == len(a.levels)
    plain = hac.HAC(env, sections["hac"], sections[sections["hac"].learner], seed=7)  # CHAC's HAC part: seed 7's
    for lvl, mine in zip(plain.levels, a.levels, strict=True):
        assert same_weights(lvl.learner.critic, mine.learner.critic) and same_weights(lvl.learner.actor, mine.learner.actor)
    assert a.batch_hooks[-1] is not None and len(a.batch_hooks) == len(plain.batch_hooks) + 1
    for i, (c, lvl) in enumerate(zip(a.curiosity, a.levels, strict=True)):
        assert c.config is sections["curiosity"]
        assert same_weights(c.model, Curiosity(a.obs_dim, lvl.act_dim, sections["curiosity"], seed=7 + 1000 + i).model)


def test_chac_uses_the_learner_section_and_seed_zero_by_default(env):
    import dataclasses

    sections = _small_sections(env)
    learner = sections["hac"].learner
    sections[learner] = dataclasses.replace(sections[learner], hidden=(16, 16))
    a = curiosity.ALGORITHM_SPECS["chac"].build(env, sections, 0)
    assert a.levels[0].learner.config.hidden == (16, 16)
    b = curiosity.CHAC(env, sections["hac"], sections[learner], sections["curiosity"])  # default seed 0
    assert same_weights(a.levels[0].learner.critic, b.levels[0].learner.critic)
    assert same_weights(a.curiosity[0].model, b.curiosity[0].model)


def test_chac_checkpoint_round_trip_and_a_plain_hac_state_refused(env):
    sections = _small_sections(env)
    spec = curiosity.ALGORITHM_SPECS["chac"]
    a = spec.build(env, sections, 1)
    rng = np.random.default_rng(0)
    for c, lvl in zip(a.curiosity, a.levels, strict=True):  # something to restore: a trained model and a range
        b = {"obs": rng.normal(size=(4, a.obs_dim)).astype(np.float32),
             "action": rng.normal(size=(4, lvl.act_dim)).astype(np.float32),
             "next_obs": rng.normal(size=(4, a.obs_dim)).astype(np.float32), "reward": np.zeros(4, np.float32)}
        c.reward(b)
        c.train_step(b)
    state = a.state_dict()
    assert len(state["curiosity"]) == len(a.levels)
    fresh = spec.build(env, sections, 2)
    assert not same_weights(fresh.curiosity[0].model, a.curiosity[0].model)
    fresh.load_state_dict(state)
    for mine, theirs in zip(fresh.curiosity, a.curiosity, strict=True):
        assert same_weights(mine.model, theirs.model)
        assert (mine.minmax.lo, mine.minmax.hi) == (theirs.minmax.lo, theirs.minmax.hi)
    for lvl, mine in zip(a.levels, fresh.levels, strict=True):
        assert same_weights(lvl.learner.critic, mine.learner.critic)  # HAC's part restored too
    with pytest.raises(ValueError):  # one forward model too few
        spec.build(env, sections, 3).load_state_dict({**state, "curiosity": state["curiosity"][:-1]})
    hac_only = {k: v for k, v in state.items() if k != "curiosity"}
    with pytest.raises(ValueError, match=full("this checkpoint has no forward models: it was saved by plain HAC, "
                                              "not CHAC")):
        spec.build(env, sections, 3).load_state_dict(hac_only)
