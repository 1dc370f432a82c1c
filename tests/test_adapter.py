"""GoalEnvAdapter and contract(): a goal env written elsewhere, in the package's contract.

A small goal env defined here (gymnasium-robotics' conventions, no MuJoCo) runs everywhere; the
gymnasium-robotics mazes and Fetch run when the ``robotics`` extra is installed (CI installs it).
"""

import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

import hrl_edu  # noqa: F401  (GL choice, env registration)
from hrl_edu import envs, train
from hrl_edu.envs import GoalEnvAdapter, contract, robotics
from hrl_edu.hac import HAC, HACConfig

needs_robotics = pytest.mark.skipif(
    not robotics.available(), reason="gymnasium-robotics is not installed (pip install -e \".[robotics]\")"
)


class ToyGoalEnv(gym.Env):
    """A 2-d point in gymnasium-robotics' conventions: reward 1 within 0.3 of the goal, else 0; info["success"].

    ``hide_position`` leaves the position out of the observation (as AntMaze does).
    """

    metadata = {"render_modes": []}

    def __init__(self, hide_position=False, dense=False):
        self.hide, self.dense = hide_position, dense
        obs_dim = 2 if hide_position else 4
        inf = np.full(obs_dim, np.inf)
        g = spaces.Box(-np.inf, np.inf, (2,), np.float64)
        self.observation_space = spaces.Dict(
            {"observation": spaces.Box(-inf, inf, dtype=np.float64), "achieved_goal": g, "desired_goal": g}
        )
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)

    def compute_reward(self, achieved_goal, desired_goal, info):
        d = np.linalg.norm(np.asarray(achieved_goal) - np.asarray(desired_goal), axis=-1)
        return np.exp(-d) if self.dense else (d <= 0.3).astype(np.float64)

    def _obs(self):
        extra = self.vel if self.hide else np.concatenate([self.pos, self.vel])
        return {"observation": extra.copy(), "achieved_goal": self.pos.copy(), "desired_goal": self.goal.copy()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.pos = self.np_random.uniform(-1, 1, 2)
        self.vel = np.zeros(2)
        self.goal = self.np_random.uniform(-1, 1, 2)
        return self._obs(), {"success": bool(np.linalg.norm(self.pos - self.goal) <= 0.3)}

    def step(self, action):
        self.vel = 0.1 * np.asarray(action, np.float64)
        self.pos = self.pos + self.vel
        obs = self._obs()
        r = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], None))
        return obs, r, False, False, {"success": r == 1.0}


def _toy(**kw):
    return gym.wrappers.TimeLimit(ToyGoalEnv(**{k: kw.pop(k) for k in ("hide_position", "dense") if k in kw}), 20), kw


def _rollout(env, seed, steps):
    """(rewards, infos, obs) of a seeded episode with seeded random actions."""
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    rewards, infos, observations = [], [info], [obs]
    for _ in range(steps):
        obs, r, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        rewards.append(r)
        infos.append(info)
        observations.append(obs)
        if terminated or truncated:
            break
    return np.array(rewards), infos, observations


# ------------------------------------------------------------------------------------ contract()


class ThresholdOverride(gym.Wrapper):
    """A plain wrapper that changes one piece of the contract."""

    subgoal_threshold = np.array([0.123, 0.123])


def test_contract_reads_the_outermost_definition_through_the_wrappers():
    env = ThresholdOverride(gym.make("hrl_edu/PointFourRooms-v0"))
    c = contract(env)
    assert np.array_equal(c.subgoal_threshold, [0.123, 0.123])  # the wrapper's, not the env's
    assert c.compute_reward is not None and c.goal_to_xyz == env.unwrapped.goal_to_xyz  # the rest: the env's
    hac = HAC(env, HACConfig(levels=2))
    assert np.allclose(hac.sub_threshold, 0.123), "HAC must read the subgoal space through the wrappers"


def test_contract_names_what_is_missing_and_the_adapter():
    env, _ = _toy()
    with pytest.raises(AttributeError, match=r"ToyGoalEnv \(in TimeLimit\) has no 'subgoal_low'.*GoalEnvAdapter"):
        _ = contract(env).subgoal_low
    assert not hasattr(contract(env), "project_to_subgoal") and hasattr(contract(env), "compute_reward")
    with pytest.raises(ValueError, match=r"ToyGoalEnv \(in TimeLimit\) lacks \['subgoal_low'.*GoalEnvAdapter"):
        HAC(env, HACConfig(levels=2))


# ------------------------------------------------------------------------------------ the toy env


def test_toy_rewards_and_success_are_converted_exactly():
    raw, _ = _toy()
    adapted = GoalEnvAdapter(_toy()[0], subgoal_low=[-2, -2], subgoal_high=[2, 2])
    assert adapted.reward_offset == -1.0
    r_raw, i_raw, o_raw = _rollout(raw, seed=4, steps=20)
    r_ad, i_ad, o_ad = _rollout(adapted, seed=4, steps=20)
    assert np.array_equal(r_ad, r_raw - 1.0) and set(np.unique(r_ad)) <= {-1.0, 0.0}
    assert [i["is_success"] for i in i_ad] == [float(i["success"]) for i in i_raw]
    for r, o in zip(r_ad, o_ad[1:], strict=True):  # the stepped reward is compute_reward of what the step reached
        assert r == adapted.compute_reward(o["achieved_goal"], o["desired_goal"], None)
    rng = np.random.default_rng(0)
    ag, dg = rng.uniform(-1, 1, (2, 50, 2)), rng.uniform(-1, 1, (2, 50, 2))
    batch = adapted.compute_reward(ag, dg, None)
    assert batch.shape == (2, 50) and np.array_equal(batch, raw.unwrapped.compute_reward(ag, dg, None) - 1.0)
    assert 0 < (batch == 0).sum() < batch.size  # both outcomes present


def test_toy_subgoal_space_is_found_in_the_observation_and_projects_batches():
    env = GoalEnvAdapter(_toy()[0], subgoal_low=[-2, -2], subgoal_high=[2, 2])
    assert env.subgoal_dims.tolist() == [0, 1] and not env.append_achieved_goal
    assert np.allclose(env.goal_threshold, 0.3, atol=1e-9)  # measured by bisection on compute_reward
    _, _, obs = _rollout(env, seed=1, steps=10)
    states = np.stack([o["observation"] for o in obs])
    achieved = np.stack([o["achieved_goal"] for o in obs])
    assert np.array_equal(env.project_to_subgoal(states), achieved)
    assert np.array_equal(env.project_to_subgoal(states.reshape(1, *states.shape))[0], achieved)
    assert np.array_equal(env.project_to_subgoal(states[3]), achieved[3])


def test_toy_without_position_gets_the_achieved_goal_appended():
    env = GoalEnvAdapter(_toy(hide_position=True)[0], subgoal_low=[-2, -2], subgoal_high=[2, 2])
    assert env.append_achieved_goal and env.observation_space["observation"].shape == (4,)
    _, _, obs = _rollout(env, seed=2, steps=5)
    for o in obs:
        assert o["observation"].shape == (4,) and np.array_equal(o["observation"][-2:], o["achieved_goal"])
        assert np.array_equal(env.project_to_subgoal(o["observation"]), o["achieved_goal"])
    with pytest.raises(ValueError, match="does not contain the achieved goal.*append_achieved_goal=True"):
        GoalEnvAdapter(_toy(hide_position=True)[0], subgoal_low=[-2, -2], subgoal_high=[2, 2],
                       append_achieved_goal=False)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({}, r"no subgoal bounds.*subgoal_low=\[2 numbers\]"),
        ({"dense": True, "subgoal_low": [-1, -1], "subgoal_high": [1, 1]}, "dense reward cannot be converted"),
        ({"subgoal_low": [-1, -1]}, "pass both subgoal_low and subgoal_high"),
        ({"subgoal_low": [1, -1], "subgoal_high": [0, 1]}, "low < high"),
        ({"subgoal_low": [-1, -1], "subgoal_high": [1, 1], "subgoal_threshold": [0.1, 0.1, 0.1]},
         "subgoal_threshold=.*2 positive numbers"),
        ({"subgoal_low": [-1, -1], "subgoal_high": [1, 1], "subgoal_dims": [0, 9]}, r"subgoal_dims=\[0, 9\]"),
    ],
)
def test_toy_what_cannot_be_adapted_is_named(kwargs, match):
    env, rest = _toy(**kwargs)
    with pytest.raises(ValueError, match=match):
        GoalEnvAdapter(env, **rest)


def test_adapter_refuses_an_env_without_the_goal_api():
    with pytest.raises(ValueError, match="must be a Dict with keys"):
        GoalEnvAdapter(gym.make("Pendulum-v1"))


def test_toy_trains_with_hac_through_the_adapter():
    env = GoalEnvAdapter(_toy()[0], subgoal_low=[-2, -2], subgoal_high=[2, 2])
    agent = HAC(env, HACConfig(levels=2, time_scales=(5, 4), learning_starts_episodes=1, updates_per_episode=2))
    for seed in range(3):
        stats = agent.run_episode(env, train=True, seed=seed)
    assert stats["steps"] > 0 and "l1_subgoal_success" in stats


# ------------------------------------------------------------------------------------ gymnasium-robotics


def _raw(env_id):
    """The task as gymnasium-robotics makes it, without the adapter."""
    robotics.register()
    return gym.make(env_id)


@needs_robotics
def test_maze_rewards_and_success_are_converted_exactly():
    raw = _raw("PointMaze_UMaze-v3")
    adapted = envs.make("PointMaze_UMaze-v3")
    assert isinstance(adapted, GoalEnvAdapter) and adapted.reward_offset == -1.0
    assert np.array_equal(adapted.goal_threshold, [0.45, 0.45])
    # start next to the goal so that both outcomes occur
    r_raw, i_raw, _ = _rollout(raw, seed=0, steps=300)
    r_ad, i_ad, o_ad = _rollout(adapted, seed=0, steps=300)
    assert np.array_equal(r_ad, r_raw - 1.0)
    assert [i["is_success"] for i in i_ad] == [float(i["success"]) for i in i_raw]
    rng = np.random.default_rng(1)
    ag = rng.uniform(-1.5, 1.5, (64, 2))
    dg = ag + rng.uniform(-0.6, 0.6, (64, 2))
    batch = adapted.compute_reward(ag, dg, None)
    assert np.array_equal(batch, raw.unwrapped.compute_reward(ag, dg, None) - 1.0)
    assert 0 < (batch == 0).sum() < 64
    states = np.stack([o["observation"] for o in o_ad])
    assert np.array_equal(adapted.project_to_subgoal(states), np.stack([o["achieved_goal"] for o in o_ad]))
    assert np.allclose(adapted.subgoal_low, -1.5) and np.allclose(adapted.subgoal_high, 1.5)


@needs_robotics
def test_ant_maze_observation_gets_the_torso_position():
    env = envs.make("AntMaze_UMaze-v5")
    assert env.append_achieved_goal
    n = _raw("AntMaze_UMaze-v5").observation_space["observation"].shape[0]
    assert env.observation_space["observation"].shape == (n + 2,)
    _, _, obs = _rollout(env, seed=0, steps=3)
    states = np.stack([o["observation"] for o in obs])
    assert np.array_equal(env.project_to_subgoal(states), np.stack([o["achieved_goal"] for o in obs]))


@needs_robotics
def test_fetch_loads_and_keeps_its_reward_convention():
    raw = _raw("FetchReach-v4")
    adapted = envs.make("FetchReach-v4")
    assert adapted.reward_offset == 0.0 and adapted.subgoal_dims.tolist() == [0, 1, 2]
    assert np.allclose(adapted.goal_threshold, raw.unwrapped.distance_threshold)
    r_raw, i_raw, _ = _rollout(raw, seed=3, steps=50)
    r_ad, i_ad, o_ad = _rollout(adapted, seed=3, steps=50)
    assert np.array_equal(r_ad, r_raw) and set(np.unique(r_ad)) <= {-1.0, 0.0}
    assert [i["is_success"] for i in i_ad[1:]] == [float(i["is_success"]) for i in i_raw[1:]]
    assert i_ad[0]["is_success"] in (0.0, 1.0)  # Fetch's reset says nothing: the adapter fills it in
    states = np.stack([o["observation"] for o in o_ad])
    assert np.array_equal(adapted.project_to_subgoal(states), np.stack([o["achieved_goal"] for o in o_ad]))
    goals = np.stack([o["desired_goal"] for o in o_ad])
    assert np.all((goals >= adapted.subgoal_low - 1e-6) & (goals <= adapted.subgoal_high + 1e-6))


@needs_robotics
def test_fetch_push_subgoal_is_the_object():
    env = envs.make("FetchPush-v4")
    assert env.subgoal_dims.tolist() == [3, 4, 5]


@needs_robotics
def test_the_fetch_fix_is_what_makes_fetch_load():
    """Without the fix, on a mujoco whose enum comparison is broken, FetchReach fails as described."""
    if not robotics.joint_types_compare_broken():
        pytest.skip("this mujoco compares mjtJoint members with numpy ints: Fetch needs no fix")
    code = (
        "import gymnasium as gym, gymnasium_robotics\n"
        "gym.register_envs(gymnasium_robotics)\n"
        "try:\n    gym.make('FetchReach-v4').reset(seed=0); print('LOADED')\n"
        "except AssertionError:\n    print('ASSERTION')\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert res.stdout.strip().splitlines()[-1] == "ASSERTION", res.stdout + res.stderr
    assert robotics.fix_joint_type_comparison()
    import mujoco
    from gymnasium_robotics.utils import mujoco_utils

    assert mujoco_utils.mujoco.mjtJoint.mjJNT_HINGE == int(mujoco.mjtJoint.mjJNT_HINGE)
    assert mujoco_utils.mujoco.mj_step is mujoco.mj_step  # everything else is the real module
    assert isinstance(mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint)  # mujoco itself is untouched


@needs_robotics
@pytest.mark.parametrize("algo, env_id", [("sac-her", "PointMaze_UMaze-v3"), ("hac", "PointMaze_UMaze-v3"),
                                          ("hac", "FetchReach-v4")])
def test_train_accepts_robotics_ids(algo, env_id, tmp_path):
    overrides = {"eval_every": "100", "eval_episodes": "2"}
    if algo == "hac":
        overrides["levels"] = "2"
    else:
        overrides["learning_starts"] = "50"
    out = train.train(algo, env_id, steps=100, out=tmp_path / "run", overrides=overrides, progress=False)
    rows = train.read_metrics(out)
    assert rows and rows[-1]["env_steps"] >= 100
    run = train.load_run(out)  # the run directory alone brings the adapted env back
    env = run.make_env()
    assert isinstance(env, GoalEnvAdapter)
    assert train.evaluate(run.agent, env, 1, seed=0)["eval_ep_len"] > 0


@needs_robotics
def test_maze_draws_markers():
    env = envs.make("PointMaze_UMaze-v3", render_mode="rgb_array")
    env.reset(seed=0)
    plain = env.render().copy()
    env.set_markers([(np.array([1.0, -1.0]), (0.15, 0.55, 1.0, 1.0))])
    marked = env.render()
    env.close()
    assert plain.std() > 5
    assert (np.abs(plain.astype(int) - marked.astype(int)).sum(-1) > 30).sum() > 20, "the marker is not visible"


@needs_robotics
def test_adapter_options_pass_through_make():
    env = envs.make("PointMaze_UMaze-v3", adapter={"subgoal_threshold": 0.2}, continuing_task=False)
    assert np.array_equal(env.subgoal_threshold, [0.2, 0.2]) and env.terminate_on_success
    assert not envs.make("PointMaze_UMaze-v3").terminate_on_success


@needs_robotics
def test_a_dense_maze_is_refused_with_the_fix():
    with pytest.raises(ValueError, match=r"A dense reward cannot be converted.*reward_type='sparse'"):
        envs.make("PointMaze_UMaze-v3", reward_type="dense")


@needs_robotics
@pytest.mark.parametrize("name", ["hac", "sac-her"])
def test_maze_sweep_specs_are_valid(name):
    from pathlib import Path

    from hrl_edu import sweep

    spec = sweep.load_spec(Path(__file__).resolve().parent.parent / "experiments" / "maze" / f"{name}.yaml")
    assert spec.algo == name and spec.env == "PointMaze_UMaze-v3" and len(spec.seeds) == 3
