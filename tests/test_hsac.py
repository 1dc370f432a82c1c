"""HSAC / HSAC-DCL (hrl_edu.hsac): the meta-controller, options, SMDP discount, shaping, bad input, checkpoints."""

import io
import math

import numpy as np
import pytest
import torch
from state_paths import tensors as _tensors

from hrl_edu import baselines, hsac, shaping, train
from hrl_edu.curriculum import CurriculumConfig
from hrl_edu.hsac import HSAC, HSACConfig, SubGoal
from hrl_edu.sac import DiscreteSACConfig, SACConfig

REACH = "hrl_edu/ArmReach7DoF-v0"
SMALL = SACConfig(hidden=(32, 32))
META = DiscreteSACConfig(hidden=(32, 32), gamma=0.95)


@pytest.fixture(scope="module")
def env():
    e = train.make_env(REACH)
    yield e
    e.close()


def agent(env, seed=0, subgoals=None, **kw):
    kw.setdefault("learning_starts", 10**9)  # random actions, no updates: fast and deterministic
    kw.setdefault("batch_size", 32)
    kw.setdefault("meta_batch_size", 8)
    kw.setdefault("buffer_size", 5_000)
    return HSAC(env, HSACConfig(**kw), SMALL, META, CurriculumConfig(), subgoals=subgoals, seed=seed)


def test_registered_as_hsac_and_hsac_dcl():
    assert {"hsac", "hsac-dcl"} <= set(train.ALGORITHMS)
    with pytest.raises(ValueError, match="preset"):
        train.ALGORITHMS["hsac"].defaults(None, "reverse")  # hsac has no curriculum to vary


def test_meta_probabilities_are_a_distribution(env):
    a = agent(env)
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        p = a.option_probabilities(obs)
        with torch.no_grad():
            logits = a.meta.policy(torch.as_tensor(a.meta_obs(obs))[None])[0].numpy().astype(np.float64)
        want = np.exp(logits - logits.max()) / np.exp(logits - logits.max()).sum()  # softmax, written out here
        np.testing.assert_allclose(p, want, rtol=1e-5)
        assert p.shape == (2,) and math.isclose(p.sum(), 1.0, rel_tol=1e-6)


def _meta_batch(a, n=64, seed=0):
    rng = np.random.default_rng(seed)
    return {"obs": rng.normal(size=(n, a.meta_dim)), "action": rng.integers(0, a.n, n).astype(float),
            "reward": -np.ones(n), "next_obs": rng.normal(size=(n, a.meta_dim)), "terminated": np.zeros(n),
            "discount": np.full(n, 0.95**10)}


def test_meta_alpha_moves_toward_the_entropy_target(env):
    # A fresh policy is near uniform (entropy ~ log 2) above the target 0.6 log 2: alpha must fall ...
    a = agent(env)
    assert a.meta.target_entropy == pytest.approx(0.6 * math.log(2))
    alphas = [a.meta.update(_meta_batch(a, seed=i))["alpha"] for i in range(30)]
    assert alphas[-1] < alphas[0]
    # ... and with a target above the achievable entropy it must rise.
    b = agent(env)
    b.meta.target_entropy = 2.0
    alphas = [b.meta.update(_meta_batch(b, seed=i))["alpha"] for i in range(30)]
    assert alphas[-1] > alphas[0]


def test_option_done_rule():
    assert hsac.option_done(True, 1, 10, False)  # sub-goal reached
    assert hsac.option_done(False, 10, 10, False)  # time limit
    assert hsac.option_done(False, 3, 10, True)  # episode over
    assert not hsac.option_done(False, 9, 10, False)


def _always(env):  # reached at once: every option lasts one step
    return [SubGoal("a", 3, lambda o, g: hsac._ee(o), hsac._ee, 10.0), SubGoal("b", 3, lambda o, g: g, hsac._ee, 10.0)]


def _never(env):  # never reached: options run to their time limit
    return [SubGoal("a", 3, lambda o, g: g, hsac._ee, 1e-9), SubGoal("b", 3, lambda o, g: g + 0.1, hsac._ee, 1e-9)]


def test_options_end_on_success_or_time_limit(env):
    s = agent(env, subgoals=_always(env)).run_episode(env, train=True, seed=0)
    assert s["options"] == 50 and s["option_len"] == 1 and s["sub_success"] == 1
    s = agent(env, subgoals=_never(env), option_steps=7).run_episode(env, train=True, seed=0)
    assert s["options"] == 8 and s["sub_success"] == 0  # 7 options of 7 steps + one cut by the episode end (1 step)


def test_smdp_discount_gamma_k_is_stored(env):
    R, d = hsac.smdp_return([-1.0, -1.0, 0.0], 0.9)
    assert R == pytest.approx(-1.9) and d == pytest.approx(0.729)
    with pytest.raises(ValueError):
        hsac.smdp_return([], 0.9)
    a = agent(env, subgoals=_never(env), option_steps=7)
    a.run_episode(env, train=True, seed=0)
    m = a.meta_buffer.gather(np.arange(len(a.meta_buffer)))
    k = np.array([7] * 7 + [1])
    assert np.allclose(m["discount"], 0.95**k)
    assert np.allclose(m["reward"][:7], -(1 - 0.95**7) / 0.05)  # never reached the far targets: r = -1 each step
    assert (m["terminated"] == 0).all()  # a time limit is not terminal


def test_sub_goal_success_is_terminal_for_the_sub_controller(env):
    a = agent(env, subgoals=_always(env))
    a.run_episode(env, train=True, seed=0)
    b = a.sub_buffers[0]
    if len(b):
        assert (b.data["terminated"][: len(b)] == 1).all()


@pytest.mark.parametrize("form", shaping.FORMS)
def test_shaping_form_is_applied_to_sub_controller_rewards(env, form):
    a = agent(env, shaping=form, option_steps=10)
    a.run_episode(env, train=True, seed=3)
    g, scale = a.sub_config.gamma, a.config.potential_scale
    seen = 0
    for i, buf in enumerate(a.sub_buffers):
        n = len(buf)
        if n == 0:
            continue
        d = buf.gather(np.arange(n))
        reached = np.all(np.abs(d["next_achieved_goal"] - d["desired_goal"]) < a.subgoals[i].threshold, axis=-1)
        sparse = np.where(reached, 0.0, -1.0)
        phi = shaping.negative_distance(d["achieved_goal"], d["desired_goal"], scale)
        phi_next = shaping.negative_distance(d["next_achieved_goal"], d["desired_goal"], scale)
        phi_0 = phi[buf.ep_start[:n]]  # each option is one "episode" of the sub-controller's buffer
        expect = {"none": sparse, "ng": sparse + g * (1 - d["terminated"]) * phi_next - phi,
                  "paper": sparse + phi_next - phi_0}[form]
        assert np.allclose(d["reward"], expect, atol=1e-4), form
        seen += n
    assert seen == 50


def test_bad_input_errors(env):
    with pytest.raises(ValueError, match="empty"):
        agent(env, subgoals=[])
    with pytest.raises(ValueError, match="at least two|>= 2"):
        agent(env, subgoals=hsac.reach_subgoals()[:1])
    wrong = [SubGoal("flat", 3, lambda o, g: g[:2], hsac._ee), hsac.reach_subgoals()[1]]
    with pytest.raises(ValueError, match="'flat'.*shape \\(2,\\)"):
        agent(env, subgoals=wrong)
    with pytest.raises(ValueError, match="unique"):
        agent(env, subgoals=hsac.reach_subgoals() * 2)
    with pytest.raises(ValueError, match="shaping"):
        HSACConfig(shaping="potential")
    with pytest.raises(ValueError, match="curriculum_prob"):
        HSACConfig(curriculum_prob=1.5)
    point = train.make_env("hrl_edu/PointReach-v0")
    with pytest.raises(ValueError, match="no sub-goal set"):
        HSAC(point)
    point.close()


def test_push_subgoals_shapes_and_behind_point():
    e = train.make_env("hrl_edu/ArmPush7DoF-v0")
    obs, _ = e.reset(seed=0)
    sgs = hsac.check_subgoals(hsac.push_subgoals(), obs)
    assert [s.name for s in sgs] == ["behind", "push"]
    p = hsac.behind_block([0.5, 0.0], [0.3, 0.0])  # goal on -x side: stand on the +x side of the block
    assert p == pytest.approx([0.5 + hsac.BEHIND, 0.0, hsac.PUSH_Z])
    e.close()


def test_curriculum_or_uniform_picks_training_options(env):
    s = agent(env, curriculum=True, curriculum_prob=1.0).run_episode(env, train=True, seed=0)
    assert s["chosen_curriculum"] == 1 and s["chosen_meta"] == 0
    s = agent(env, curriculum=False, curriculum_prob=1.0).run_episode(env, train=True, seed=0)
    assert s["chosen_uniform"] == 1 and s["chosen_meta"] == 0
    s = agent(env, curriculum_prob=0.0).run_episode(env, train=True, seed=0)
    assert s["chosen_meta"] == 1


def test_checkpoint_round_trip_gives_identical_greedy_actions(env, tmp_path):
    a = agent(env, seed=0, learning_starts=100)
    for ep in range(3):
        a.run_episode(env, train=True, seed=ep)  # 150 steps: both levels have been updated
    buf = io.BytesIO()
    torch.save(a.state_dict(), buf)
    buf.seek(0)
    b = agent(env, seed=5)
    b.load_state_dict(torch.load(buf, weights_only=False))
    for seed in (20, 21):
        obs, _ = env.reset(seed=seed)
        a.begin_episode(), b.begin_episode()
        for _ in range(15):
            x, y = a.act(obs), b.act(obs)
            assert np.array_equal(x, y) and a.active[0] == b.active[0]
            obs, *_ = env.step(x)
    assert a.run_episode(env, train=False, seed=9)["return"] == b.run_episode(env, train=False, seed=9)["return"]


def test_train_load_run_and_resume_exactly(tmp_path):
    sets = {"learning_starts": "50", "eval_every": "100", "eval_episodes": "2", "batch_size": "32",
            "meta_batch_size": "8", "buffer_size": "2000"}
    out = train.train("hsac", REACH, steps=100, seed=0, out=tmp_path / "r", progress=False, overrides=sets)
    run = train.load_run(out)
    assert isinstance(run.agent, HSAC) and not run.agent.config.curriculum
    saved = dict(_tensors(torch.load(out / "checkpoint.pt", weights_only=False)["agent"]))
    fresh = HSAC(run.make_env(), run.sections["hsac"], run.sections["sac"], run.sections["meta"],
                 run.sections["curriculum"], seed=0)
    loaded, untrained = dict(_tensors(run.agent.state_dict())), dict(_tensors(fresh.state_dict()))
    assert loaded.keys() == saved.keys() and all(np.array_equal(loaded[k], saved[k]) for k in saved)
    assert not all(np.array_equal(untrained[k], saved[k]) for k in saved.keys() & untrained.keys())
    # resume continues from resume.pt exactly: the rows and weights of a run that never stopped
    train.train("hsac", REACH, steps=200, out=out, resume=True, progress=False)
    straight = train.train("hsac", REACH, steps=200, seed=0, out=tmp_path / "s", progress=False, overrides=sets)
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]  # noqa: E731
    resumed = train.read_metrics(out)
    assert [r["env_steps"] for r in resumed] == [100, 200] and "use_reach" in resumed[-1]
    assert strip(resumed) == strip(train.read_metrics(straight))
    a = torch.load(out / "checkpoint.pt", weights_only=False)["agent"]["subs"][0]["actor"]
    b = torch.load(straight / "checkpoint.pt", weights_only=False)["agent"]["subs"][0]["actor"]
    assert all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.slow
def test_hsac_dcl_improves_on_arm_reach(tmp_path):
    """Seeded end-to-end: 10 000 steps of hsac-dcl (paper curriculum, Ng shaping) on ArmReach, evaluated at 5 000 and
    10 000 steps only (the curve every 1 000 steps, over 3 seeds, is data/hsac_dcl/runs/hsac_dcl/dcl-paper-ng_ArmReach7DoF_s*).

    The evaluation set (20 goals, seeds 10000-10019) is easier than it looks: doing nothing already solves 4 goals
    (0.20), since some goals lie within the threshold at reset. Stated result (seed 0, this code): success 0.05 and
    return -47.05 at 5 000 steps, 0.65 and -21.1 at 10 000 (the shipped seed-0 run, made by an earlier commit, ended
    at 0.40 and -30.45; the evaluation schedule does not change training). Asserted: success at least 0.15 above doing
    nothing and above random actions, and the return 5 above doing nothing's.
    """
    out = train.train("hsac-dcl", REACH, steps=10_000, seed=0, out=tmp_path / "r", progress=False,
                      overrides={"eval_every": "5000", "eval_episodes": "20"})
    last = train.read_metrics(out)[-1]
    env = train.make_env(REACH)
    base = baselines.scores(env, 20, 10_000)
    env.close()
    print(f"hsac-dcl at {last['env_steps']} steps: success {last['eval_success_rate']:.2f}, return "
          f"{last['eval_return']:.2f}; baselines {base}")
    assert last["env_steps"] == 10_000
    for name, b in base.items():
        assert last["eval_success_rate"] >= b["eval_success_rate"] + 0.15, (name, last, b)
    assert last["eval_return"] > base["do_nothing"]["eval_return"] + 5, (last, base)
