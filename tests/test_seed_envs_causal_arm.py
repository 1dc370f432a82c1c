"""Causal Dependency and the 7-DoF arm (Reach, Push): task rules, physics, bad input.

The generic contract (env checker, stepped reward == compute_reward, truncation, seeded reset)
is checked for these ids in tests/test_envs.py; here are the task-specific facts.
"""

import gymnasium as gym
import numpy as np
import pytest

import hrl_edu  # noqa: F401  (registers the envs)
from hrl_edu.envs import arm, causal
from hrl_edu.envs.arm import ArmPush7DoFEnv, ArmReach7DoFEnv
from hrl_edu.envs.causal import CausalDependencyEnv

CAUSAL_IDS = ["hrl_edu/CausalDependency-v0", "hrl_edu/CausalDependency2-v0", "hrl_edu/CausalDependency3-v0"]
ARM_IDS = ["hrl_edu/ArmReach7DoF-v0", "hrl_edu/ArmPush7DoF-v0"]
ZERO2 = np.zeros(2, np.float32)


def _drive_rod(env, target, steps):
    """Proportional controller for the rod; returns the rewards seen."""
    rewards = []
    for _ in range(steps):
        a = np.clip((np.asarray(target) - env.rod_pos()[:2]) / causal.ACTION_SCALE, -1, 1).astype(np.float32)
        _, r, *_ = env.step(a)
        rewards.append(r)
    return rewards


def _drive_ee(env, target, steps):
    for _ in range(steps):
        a = np.clip((np.asarray(target) - env.ee_pos()) / arm.EE_STEP, -1, 1).astype(np.float32)
        env.step(a)


# -- registration, seeding, placement ------------------------------------------------------------


def test_ids_and_episode_limits():
    for env_id, limit in zip(CAUSAL_IDS, (50, 100, 150), strict=True):
        assert gym.spec(env_id).max_episode_steps == limit  # max(50, 50 n)
    assert gym.spec("hrl_edu/ArmReach7DoF-v0").max_episode_steps == 50
    assert gym.spec("hrl_edu/ArmPush7DoF-v0").max_episode_steps == 100


@pytest.mark.parametrize("env_id", CAUSAL_IDS + ARM_IDS)
def test_seeded_reset_deterministic_and_seeds_differ(env_id):
    env = gym.make(env_id)
    a, _ = env.reset(seed=7)
    env.step(env.action_space.sample())
    b, _ = env.reset(seed=7)
    c, _ = env.reset(seed=8)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    assert not np.array_equal(a["desired_goal"], c["desired_goal"])


@pytest.mark.parametrize("n", [1, 2, 3])
def test_causal_placement_apart_and_on_the_table(n):
    env = CausalDependencyEnv(n_buttons=n)
    assert env.observation_space["observation"].shape == (12 + 4 * n,)
    for seed in range(30):
        obs, info = env.reset(seed=seed)
        g = obs["desired_goal"]
        assert np.all(np.abs(g - causal.TABLE_XY) <= causal.OBJ_RANGE)
        buttons = env.button_pos()[:, :2]
        assert buttons.shape == (n, 2)
        assert np.all(np.linalg.norm(buttons - g, axis=1) >= causal.BUTTON_GOAL_GAP)
        for i in range(n):
            for j in range(i):
                assert np.linalg.norm(buttons[i] - buttons[j]) >= causal.BUTTON_BUTTON_GAP
        rod = env.rod_pos()
        assert np.linalg.norm(rod[:2] - g) >= causal.ROD_GOAL_GAP and rod[2] == pytest.approx(causal.ROD_Z)
        assert not env.pressed.any() and env.cage_angle() == 0.0 and info["is_success"] == 0.0


def test_push_block_starts_on_the_table_away_from_the_goal():
    env = ArmPush7DoFEnv()
    for seed in range(30):
        obs, _ = env.reset(seed=seed)
        b = env.block_pos()
        assert b[2] == pytest.approx(arm.TABLE_TOP + arm.BLOCK_HALF)
        assert np.linalg.norm(b[:2] - obs["desired_goal"]) >= arm.BLOCK_GOAL_GAP
        np.testing.assert_allclose(obs["achieved_goal"], b[:2])


# -- success test on hand-placed states ----------------------------------------------------------


def test_causal_success_rule_on_placed_rod():
    env = CausalDependencyEnv()
    obs, _ = env.reset(seed=0)
    g = obs["desired_goal"]
    for b in env.button_pos():  # press the button by placing the rod on it
        env.set_rod_xy(b[:2])
        env.step(ZERO2)
    assert env.cage_open
    env.set_rod_xy(g + [0.03, -0.03])  # within 0.041 in both coordinates (Euclidean 0.042)
    _, r, _, _, info = env.step(ZERO2)
    assert r == 0.0 and info["is_success"] == 1.0
    env.set_rod_xy(g + [0.06, 0.0])
    _, r, *_ = env.step(ZERO2)
    assert r == -1.0
    # exactly at the threshold is not a success (strict <), a hair inside is
    thr = causal.THRESHOLD
    assert env.compute_reward(np.array([0.0, thr]), np.zeros(2)) == -1.0
    assert env.compute_reward(g + [thr - 1e-6, -(thr - 1e-6)], g) == 0.0


def test_reach_success_rule_on_placed_arm():
    env = ArmReach7DoFEnv()
    env.reset(seed=0)
    env.set_joint_pos(arm.HOME_REACH)
    ee = env.ee_pos()
    np.testing.assert_allclose(ee, [0.45, 0.0, 0.60], atol=2e-3)
    for offset, expect in (([0.04, -0.04, 0.04], 0.0), ([0.0, 0.0, 0.06], -1.0), ([0.0501, 0.0, 0.0], -1.0)):
        goal = ee + offset
        env.reset(seed=0, options={"goal": goal})
        env.set_joint_pos(arm.HOME_REACH)
        obs = env._obs()
        np.testing.assert_allclose(obs["achieved_goal"], ee)
        assert env.compute_reward(obs["achieved_goal"], obs["desired_goal"]) == expect
    assert env.compute_reward(np.array([0.0, 0.0, 0.05]), np.zeros(3)) == -1.0  # at the threshold
    # stepping with a zero action holds the arm, so the stepped reward agrees
    env.reset(seed=0, options={"goal": ee + [0.02, 0.02, -0.02]})
    env.set_joint_pos(arm.HOME_REACH)
    _, r, _, _, info = env.step(np.zeros(3, np.float32))
    assert r == 0.0 and info["is_success"] == 1.0


def test_push_success_rule_on_placed_block():
    env = ArmPush7DoFEnv()
    obs, _ = env.reset(seed=0)
    g = obs["desired_goal"]
    env.set_block_pos(g + [0.04, 0.04])
    _, r, *_ = env.step(np.zeros(3, np.float32))
    assert r == 0.0
    env.set_block_pos(g + [0.0, 0.07])
    _, r, *_ = env.step(np.zeros(3, np.float32))
    assert r == -1.0
    assert env.compute_reward(np.array([0.05, 0.0]), np.zeros(2)) == -1.0
    assert env.compute_reward(g + [0.0499, -0.0499], g) == 0.0


# -- physics ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [
        lambda: CausalDependencyEnv(n_buttons=3),
        lambda: ArmReach7DoFEnv(),
        lambda: ArmReach7DoFEnv(control="joint"),
        lambda: ArmPush7DoFEnv(),
        lambda: ArmPush7DoFEnv(control="joint"),
    ],
    ids=["causal3", "reach-ee", "reach-joint", "push-ee", "push-joint"],
)
def test_physics_finite_under_long_random_actions(make):
    env = make()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for i in range(600):
        a = rng.uniform(-1, 1, env.action_space.shape)
        if (i // 50) % 2:
            a = np.sign(a)  # bang-bang stretches: the hardest on the servos and contacts
        obs, *_ = env.step(a.astype(np.float32))
        assert env.observation_space.contains(obs), f"observation left its space at step {i}"
    assert np.isfinite(env.data.qpos).all() and np.isfinite(env.data.qvel).all()
    assert not any(w.number for w in env.data.warning), "MuJoCo raised a warning"


def test_ee_control_moves_the_fingertip_where_asked():
    env = ArmReach7DoFEnv()
    env.reset(seed=0)
    for axis in range(3):
        for sign in (1.0, -1.0):
            p = env.ee_pos()
            a = np.zeros(3, np.float32)
            a[axis] = sign
            env.step(a)
            move = env.ee_pos() - p
            assert sign * move[axis] > 0.015, f"axis {axis} sign {sign}: {move}"
            assert np.abs(np.delete(move, axis)).max() < 0.5 * abs(move[axis])


def test_scripted_reach_succeeds_in_the_goal_box_corners():
    env = ArmReach7DoFEnv()
    for corner in ([0.3, -0.25, 0.45], [0.6, 0.25, 0.7], [0.6, -0.25, 0.45]):
        env.reset(seed=1, options={"goal": np.array(corner)})
        _drive_ee(env, corner, 30)
        assert env.compute_reward(env.ee_pos(), np.array(corner)) == 0.0, corner


def test_scripted_push_moves_the_block():
    env = ArmPush7DoFEnv()
    env.reset(seed=0, options={"goal": np.array([0.6, 0.0])})
    env.set_block_pos([0.45, 0.0])
    _drive_ee(env, [0.36, 0.0, 0.5], 10)  # behind the block, above the table
    _drive_ee(env, [0.36, 0.0, 0.43], 6)  # down to the block's height
    b0 = env.block_pos()
    np.testing.assert_allclose(b0[:2], [0.45, 0.0], atol=1e-3)  # not touched yet
    for _ in range(6):
        env.step(np.array([1.0, 0.0, 0.0], np.float32))
    b1 = env.block_pos()
    assert b1[0] - b0[0] > 0.05, "the fingertip did not push the block"
    assert abs(b1[1]) < 0.02 and b1[2] < arm.TABLE_TOP + 2 * arm.BLOCK_HALF, "pushed sideways or tipped"


def test_causal_cage_blocks_until_the_button_is_pressed():
    env = CausalDependencyEnv()
    obs, _ = env.reset(seed=3)
    g = obs["desired_goal"]
    button = env.button_pos()[0, :2]
    # push into the closed cage from eight directions: never a success, cage stays shut
    for ang in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        env.set_rod_xy(g + 0.12 * np.array([np.cos(ang), np.sin(ang)]))
        if np.linalg.norm(env.rod_pos()[:2] - button) < 0.09:
            continue  # that approach starts on the button
        rewards = _drive_rod(env, g, 25)
        assert max(rewards) == -1.0, f"reached the caged goal from angle {ang:.2f}"
        gap = np.abs(env.rod_pos()[:2] - g).max()
        assert gap > causal.THRESHOLD + 0.01, gap
        assert not env.pressed.any() and abs(env.cage_angle()) < 0.05
    # touch the button: it is pressed, the cage swings open, the goal becomes reachable
    _drive_rod(env, button, 20)
    _, _, _, _, info = env.step(ZERO2)
    assert env.pressed.all() and info["cage_open"] and info["buttons_pressed"] == 1
    assert env.cage_angle() == pytest.approx(causal.CAGE_OPEN_ANGLE, abs=0.02)
    np.testing.assert_allclose(env.model.geom_rgba[env._button_geom[0]], causal.PRESSED_RGBA)
    rewards = _drive_rod(env, g, 25)
    assert rewards[-1] == 0.0
    # a new episode closes the cage and un-presses the button
    env.reset(seed=4)
    assert not env.pressed.any() and env.cage_angle() == 0.0
    np.testing.assert_allclose(env.model.geom_rgba[env._button_geom[0]], causal.BUTTON_RGBA)


def test_causal_two_buttons_need_both():
    env = CausalDependencyEnv(n_buttons=2)
    obs, _ = env.reset(seed=5)
    b1, b2 = env.button_pos()[:, :2]
    _drive_rod(env, b1, 20)
    assert env.pressed.tolist() == [True, False] and abs(env.cage_angle()) < 0.05
    assert obs["observation"][12:14].tolist() == [0.0, 0.0]
    _drive_rod(env, b2, 25)
    assert env.pressed.all() and env.cage_angle() == pytest.approx(causal.CAGE_OPEN_ANGLE, abs=0.02)


def test_subgoal_projection_vectorised():
    states = np.zeros((4, 5, 28))
    c = CausalDependencyEnv(n_buttons=3)
    assert c.project_to_subgoal(states).shape == (4, 5, 2)
    assert c.subgoal_low.shape == c.subgoal_high.shape == c.subgoal_threshold.shape == (2,)
    r = ArmReach7DoFEnv()
    assert r.project_to_subgoal(np.zeros((4, 5, 17))).shape == (4, 5, 3)
    p = ArmPush7DoFEnv()
    obs, _ = p.reset(seed=0)
    sub = p.project_to_subgoal(obs["observation"])
    np.testing.assert_allclose(sub, np.r_[p.ee_pos(), p.block_pos()[:2]])
    assert p.project_to_subgoal(np.zeros((4, 5, 32))).shape == (4, 5, 5)
    assert ArmPush7DoFEnv(subgoal="block").project_to_subgoal(np.zeros((3, 32))).shape == (3, 2)
    np.testing.assert_allclose(p.goal_to_xyz(obs["desired_goal"])[2], arm.TABLE_TOP + arm.BLOCK_HALF)


# -- bad input ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [0, 4, -1, 1.5, True, "2"])
def test_button_count_out_of_range(n):
    with pytest.raises(ValueError, match=r"1\.\.3"):
        CausalDependencyEnv(n_buttons=n)


def test_unknown_variant_options():
    with pytest.raises(ValueError, match="allowed: \\['ee', 'joint'\\]"):
        ArmReach7DoFEnv(control="torque")
    with pytest.raises(ValueError, match="allowed: \\['ee_block', 'block'\\]"):
        ArmPush7DoFEnv(subgoal="ee")
    with pytest.raises(TypeError):
        gym.make("hrl_edu/CausalDependency-v0", n_levers=2)
    with pytest.raises(ValueError, match="unknown reset options"):
        CausalDependencyEnv().reset(options={"buttons": 2})


@pytest.mark.parametrize(
    "env_id, goal",
    [
        ("hrl_edu/CausalDependency-v0", [0.0, 0.0]),
        ("hrl_edu/CausalDependency-v0", [0.922 + 0.25, 0.25]),  # on the table, outside +-0.2
        ("hrl_edu/ArmReach7DoF-v0", [0.45, 0.0, 0.2]),  # under the table
        ("hrl_edu/ArmPush7DoF-v0", [1.2, 0.0]),  # off the table
    ],
)
def test_goal_outside_goal_space(env_id, goal):
    env = gym.make(env_id)
    with pytest.raises(ValueError, match="outside the goal space"):
        env.reset(options={"goal": np.array(goal)})


@pytest.mark.parametrize("env_id", CAUSAL_IDS[:1] + ARM_IDS)
def test_goal_of_wrong_shape_and_bad_actions(env_id):
    env = gym.make(env_id)
    with pytest.raises(ValueError, match="goal must have shape"):
        env.reset(options={"goal": np.zeros(4)})
    env.reset(seed=0)
    n = env.action_space.shape[0]
    with pytest.raises(ValueError, match="outside the action space"):
        env.step(np.full(n, 1.5, np.float32))
    with pytest.raises(ValueError, match="outside the action space"):
        env.step(np.full(n, np.nan, np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(n + 1, np.float32))
    with pytest.raises(RuntimeError, match="reset"):
        gym.make(env_id).unwrapped.step(np.zeros(n, np.float32))


def test_joint_mode_action_space():
    env = ArmPush7DoFEnv(control="joint")
    assert env.action_space.shape == (7,)
    env.reset(seed=0)
    q = env.joint_pos()
    a = np.zeros(7, np.float32)
    a[0] = 1.0
    env.step(a)
    assert env.joint_pos()[0] - q[0] > 0.02


# -- goal pendulum (HAC's pendulum, section 1c) --------------------------------------------------------


def test_pendulum_start_and_goal_ranges():
    from hrl_edu.envs.pendulum import GOAL_ANGLE, GoalPendulumEnv

    env = GoalPendulumEnv()
    for seed in range(30):
        obs, info = env.reset(seed=seed)
        assert abs(env.angle()) >= np.pi / 4 - 1e-9, "start within 45 degrees of upright"
        assert np.all(np.abs(obs["desired_goal"]) <= [GOAL_ANGLE, 0.6])
        assert info["is_success"] == 0.0
    assert gym.spec("hrl_edu/GoalPendulum-v0").max_episode_steps == 1000


def test_pendulum_success_rule_and_gravity():
    from hrl_edu.envs.pendulum import THRESHOLD, GoalPendulumEnv

    env = GoalPendulumEnv()
    env.reset(seed=0, options={"goal": np.array([0.0, 0.0])})  # HAC's test goal
    env.set_state(0.1, 0.3)  # 5.7 degrees, 0.3 rad/s: inside [9.5 degrees, 0.6]
    obs = env._obs()
    np.testing.assert_allclose(obs["achieved_goal"], [0.1, 0.3])
    assert env.compute_reward(obs["achieved_goal"], obs["desired_goal"]) == 0.0
    env.set_state(0.2, 0.0)  # 11.5 degrees
    assert env.compute_reward(env._obs()["achieved_goal"], np.zeros(2)) == -1.0
    assert env.compute_reward(np.array([THRESHOLD[0], 0.0]), np.zeros(2)) == -1.0  # at the threshold
    # without torque the pole falls from near upright and swings through hanging down
    env.set_state(0.1, 0.0)
    seen = [env.step(np.zeros(1, np.float32))[0]["observation"][0] for _ in range(60)]
    assert min(seen) < -0.9  # cos(theta) near -1: hanging down
    # angles are reported in (-pi, pi] however far the hinge has wound
    env.set_state(2 * np.pi + 0.05)
    assert env.angle() == pytest.approx(0.05)


def test_pendulum_physics_finite_and_bad_goal():
    env = gym.make("hrl_edu/GoalPendulum-v0")
    env.reset(seed=0)
    for i in range(1000):
        obs, *_ = env.step(np.array([1.0 if (i // 40) % 2 else -1.0], np.float32))
        assert env.observation_space.contains(obs)
    with pytest.raises(ValueError, match="outside the goal space"):
        env.reset(options={"goal": np.array([1.0, 0.0])})
