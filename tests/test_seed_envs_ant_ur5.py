"""HAC's Ant Reacher, Ant Four Rooms and UR5 Reacher: the task definitions of docs/reference.md sections 1a and 1b.

The generic contract (env checker, stepped reward == compute_reward, truncation, seeded reset)
is checked for every env in tests/test_envs.py; these tests check what is specific to each task.
"""

import hrl_edu  # noqa: F401, I001  (first: it picks the GL backend before mujoco is imported)
import gymnasium as gym
import mujoco
import numpy as np
import pytest

from hrl_edu.envs.ant import INITIAL_QPOS, AntFourRoomsEnv, AntReacherEnv
from hrl_edu.envs.point import room_of
from hrl_edu.envs.ur5 import GOAL_HIGH, GOAL_LOW, INITIAL_LIFT_ELBOW, UR5ReacherEnv, bound_angle

ANT_IDS = ["hrl_edu/AntReacher-v0", "hrl_edu/AntFourRooms-v0"]
DEG = np.pi / 180


def make(env_id, **kw):
    return gym.make(env_id, **kw).unwrapped


def ant_state(xyz, vxy=(0.0, 0.0)):
    """A hand-made ant state: HAC's start pose with the torso at xyz, moving at vxy."""
    qpos = INITIAL_QPOS.copy()
    qpos[:3] = xyz
    qvel = np.zeros(14)
    qvel[:2] = vxy
    return np.concatenate([qpos, qvel])


# -- Ant: the task definition ------------------------------------------------------------------


@pytest.mark.parametrize(
    "env_id, gear, steps, goal_hi, thr, sub_xy, sub_thr",
    [
        ("hrl_edu/AntReacher-v0", 16, 500, 9.5, [0.5, 0.5, 0.2], 11.75, [0.5, 0.5, 0.2, 0.5, 0.5]),
        ("hrl_edu/AntFourRooms-v0", 15, 700, 6.5, [0.4, 0.4, 0.2], 8.0, [0.4, 0.4, 0.2, 0.8, 0.8]),
    ],
)
def test_ant_task_constants(env_id, gear, steps, goal_hi, thr, sub_xy, sub_thr):
    env = gym.make(env_id)
    e = env.unwrapped
    assert env.spec.max_episode_steps == steps
    m = e.model
    assert m.opt.timestep == 0.02 and int(m.opt.integrator) == int(mujoco.mjtIntegrator.mjINT_RK4)
    assert e.frame_skip == 15 and m.opt.timestep * e.frame_skip == pytest.approx(0.3)
    assert (m.nq, m.nv, m.nu) == (15, 14, 8)
    np.testing.assert_array_equal(m.actuator_gear[:, 0], gear)
    np.testing.assert_array_equal(m.actuator_ctrlrange, [[-1, 1]] * 8)
    assert e.action_space.shape == (8,)
    assert np.all(e.action_space.low == -1) and np.all(e.action_space.high == 1)
    space = e.observation_space
    assert space["observation"].shape == (29,)
    assert space["achieved_goal"].shape == space["desired_goal"].shape == (3,)
    np.testing.assert_allclose(space["desired_goal"].low, [-goal_hi, -goal_hi, 0.45])
    np.testing.assert_allclose(space["desired_goal"].high, [goal_hi, goal_hi, 0.55])
    np.testing.assert_allclose(e.goal_threshold, thr)
    np.testing.assert_allclose(e.subgoal_low, [-sub_xy, -sub_xy, 0, -3, -3])
    np.testing.assert_allclose(e.subgoal_high, [sub_xy, sub_xy, 1, 3, 3])
    np.testing.assert_allclose(e.subgoal_threshold, sub_thr)
    # every joint in the model is where the 29-dim state says it is
    assert int(m.jnt_type[0]) == int(mujoco.mjtJoint.mjJNT_FREE)
    assert all(int(t) == int(mujoco.mjtJoint.mjJNT_HINGE) for t in m.jnt_type[1:])


@pytest.mark.parametrize("env_id", ANT_IDS)
def test_ant_observation_layout_and_subgoal_projection(env_id):
    e = make(env_id)
    obs, _ = e.reset(seed=0)
    s = obs["observation"]
    np.testing.assert_array_equal(s[:15], e.data.qpos)
    np.testing.assert_array_equal(s[15:], e.data.qvel)
    np.testing.assert_array_equal(obs["achieved_goal"], s[:3])
    state = ant_state([1.0, -2.0, 1.4], vxy=(5.0, -7.0))
    np.testing.assert_allclose(e.project_to_subgoal(state), [1.0, -2.0, 1.0, 3.0, -3.0])
    state = ant_state([1.0, -2.0, 0.5], vxy=(0.5, -0.2))
    np.testing.assert_allclose(e.project_to_subgoal(state), [1.0, -2.0, 0.5, 0.5, -0.2])
    batch = np.random.default_rng(0).normal(size=(7, 3, 29)) * 5
    sub = e.project_to_subgoal(batch)
    assert sub.shape == (7, 3, 5)
    assert np.all(sub[..., 2] <= 1) and np.all(np.abs(sub[..., 3:]) <= 3)
    # goals and subgoals are drawn at their xyz
    np.testing.assert_array_equal(e.goal_to_xyz(obs["desired_goal"]), obs["desired_goal"])
    np.testing.assert_array_equal(e.goal_to_xyz([1.0, 2.0, 0.5, 3.0, -3.0]), [1.0, 2.0, 0.5])


@pytest.mark.parametrize("env_id", ANT_IDS)
def test_ant_success_on_hand_placed_states(env_id):
    e = make(env_id)
    g = np.array([3.0, 4.0, 0.5])
    thr = e.goal_threshold
    reward = lambda xyz: float(e.compute_reward(e.achieved_goal(ant_state(xyz)), g))  # noqa: E731
    assert reward(g) == 0.0
    assert reward(g + 0.99 * thr) == 0.0  # just inside in every coordinate at once (per dimension)
    assert reward(g - 0.99 * thr) == 0.0
    zero = np.zeros(3)  # at 0, |thr - 0| is exactly thr in floating point
    for k in range(3):  # exactly at the threshold is a miss (strict <), and so is just beyond it
        off = np.zeros(3)
        off[k] = thr[k]
        assert float(e.compute_reward(e.achieved_goal(ant_state(off)), zero)) == -1.0
        assert reward(g + 1.01 * off) == -1.0 and reward(g - 1.01 * off) == -1.0
    # through step: the ant put down at the goal succeeds; a threshold away it does not
    for shift, expect in ((0.0, 1.0), (thr[0] + 0.3, 0.0)):
        e.reset(seed=0, options={"goal": g})
        e.data.qpos[:] = ant_state(g + [shift, 0, 0.05])[:15]
        e.data.qvel[:] = 0
        _, r, _, _, info = e.step(np.zeros(8, np.float32))
        assert info["is_success"] == expect and r == expect - 1.0


@pytest.mark.parametrize("env_id", ANT_IDS)
def test_ant_seeded_reset_and_rollout_are_deterministic(env_id):
    def rollout(seed):
        e = make(env_id)
        obs, _ = e.reset(seed=seed)
        acts = np.random.default_rng(seed).uniform(-1, 1, (20, 8)).astype(np.float32)
        out = [obs["observation"], obs["desired_goal"]]
        for a in acts:
            obs, *_ = e.step(a)
        return out + [obs["observation"]]

    a, b, c = rollout(7), rollout(7), rollout(8)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[1], c[1])


@pytest.mark.parametrize("env_id, wall", [("hrl_edu/AntReacher-v0", 12.0), ("hrl_edu/AntFourRooms-v0", 8.25)])
def test_ant_physics_stays_finite_under_random_actions(env_id, wall):
    e = make(env_id)
    e.reset(seed=3)
    acts = np.random.default_rng(3).uniform(-1, 1, (1000, 8)).astype(np.float32)
    zs = []
    for a in acts:
        obs, *_ = e.step(a)
        s = obs["observation"]
        assert np.all(np.isfinite(s))
        zs.append(s[2])
    assert np.all(np.abs(s[:2]) < wall)  # still inside the arena
    assert 0.1 < min(zs) and max(zs) < 2.0  # on the floor: neither sunk nor flying
    assert np.abs(s[15:]).max() < 50
    np.testing.assert_allclose(np.linalg.norm(s[3:7]), 1.0, atol=1e-6)  # a unit quaternion


# -- Ant: initial states and goal samplers -----------------------------------------------------


def test_ant_reacher_start_is_far_from_the_goal():
    e = make("hrl_edu/AntReacher-v0")
    for seed in range(60):
        obs, _ = e.reset(seed=seed)
        s, g = obs["observation"], obs["desired_goal"]
        assert np.linalg.norm(s[:2] - g[:2]) >= 8.0
        assert np.all(np.abs(s[:2]) <= 9.5) and np.all(np.abs(g[:2]) <= 9.5)
        assert 0.45 <= g[2] <= 0.55
        np.testing.assert_array_equal(s[2:15], INITIAL_QPOS[2:])  # the rest of HAC's fixed pose
        np.testing.assert_array_equal(s[15:], 0.0)


def test_ant_reacher_chac_sampler_uses_the_four_rooms_goals():
    e = AntReacherEnv(goal_sampler="chac")
    goals = []
    for seed in range(60):
        obs, _ = e.reset(seed=seed)
        g, s = obs["desired_goal"], obs["observation"]
        assert np.all(np.abs(g[:2]) >= 3.0) and np.all(np.abs(g[:2]) <= 6.5)
        assert np.linalg.norm(s[:2] - g[:2]) >= 8.0  # the reacher's start rule still applies
        goals.append(g)
    assert len({room_of(g[:2]) for g in goals}) == 4  # all four quadrants occur
    # the paper's sampler does put goals near the centre
    p = AntReacherEnv()
    assert any(np.all(np.abs(p.reset(seed=s)[0]["desired_goal"][:2]) < 3) for s in range(60))


def test_ant_four_rooms_start_and_goal_in_different_rooms():
    e = make("hrl_edu/AntFourRooms-v0")
    pairs = set()
    for seed in range(60):
        obs, _ = e.reset(seed=seed)
        g, s = obs["desired_goal"], obs["observation"]
        assert room_of(g[:2]) != room_of(s[:2])
        pairs.add((room_of(s[:2]), room_of(g[:2])))
        for xy in (g[:2], s[:2]):
            assert np.all(np.abs(xy) >= 3.0) and np.all(np.abs(xy) <= 6.5)
        assert 0.45 <= g[2] <= 0.55 and s[2] == 0.55
    assert len(pairs) >= 8  # many (start room, goal room) combinations, not a fixed one
    lo, hi = AntFourRoomsEnv.paper_goal_space
    np.testing.assert_allclose(hi, [6, 6, 0.55])


@pytest.mark.parametrize(
    "start, force, check",
    [
        ((-2.0, 2.0), (50, 0), lambda s: s[0] < -0.5),  # NW room pushed east: the centre wall holds
        ((2.0, 5.0), (0, -50), lambda s: s[1] > 0.5),  # NE room pushed south: the centre cross holds
        ((2.0, -6.0), (0, -50), lambda s: -8.0 < s[1]),  # SE room pushed south: the outer wall holds
        ((7.2, 2.0), (0, -50), lambda s: s[1] > 0.5),  # NE room pushed south at x=7.2: the stick-out holds
        ((-2.0, 5.0), (50, 0), lambda s: s[0] > 1.0),  # through the north doorway (3.5 < y < 6.5)
        ((5.0, -2.0), (0, 50), lambda s: s[1] > 1.0),  # through the east doorway
    ],
)
def test_four_rooms_walls_block_the_ant_and_doorways_do_not(start, force, check):
    e = make("hrl_edu/AntFourRooms-v0")
    e.reset(seed=0, options={"goal": np.array([5.0, 5.0, 0.5])})
    e.data.qpos[:2] = start
    torso = e.model.body("torso").id
    e.data.xfrc_applied[torso, :2] = force  # a steady push on the torso (about 2/3 of its weight)
    for _ in range(30):  # 9 s
        obs, *_ = e.step(np.zeros(8, np.float32))
    s = obs["observation"]
    assert check(s[:2]), f"from {start} pushed by {force}: torso ended at {s[:3]}"
    assert s[2] < 2.0  # not over the walls


def test_ant_render_shows_the_goal_marker():
    e = make("hrl_edu/AntFourRooms-v0", render_mode="rgb_array")
    e.reset(seed=0)
    frame = e.render()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    gold = (r > 180) & (g > 140) & (b < 90)
    assert gold.sum() > 10, "no gold goal marker in the frame"
    e.close()


# -- Ant: bad input ----------------------------------------------------------------------------


def test_ant_unknown_goal_sampler_names_the_allowed_ones():
    with pytest.raises(ValueError, match=r"goal_sampler='levy'.*'paper', 'chac'"):
        AntReacherEnv(goal_sampler="levy")
    with pytest.raises(TypeError):
        AntFourRoomsEnv(goal_sampler="chac")  # Four Rooms has only the one sampler


@pytest.mark.parametrize(
    "env_id, goal",
    [
        ("hrl_edu/AntReacher-v0", [10.0, 0.0, 0.5]),
        ("hrl_edu/AntReacher-v0", [0.0, 0.0, 0.7]),
        ("hrl_edu/AntFourRooms-v0", [7.0, 5.0, 0.5]),
        ("hrl_edu/AntFourRooms-v0", [5.0, 5.0, 0.3]),
    ],
)
def test_ant_goal_outside_the_goal_space(env_id, goal):
    e = gym.make(env_id)
    with pytest.raises(ValueError, match="outside the goal space"):
        e.reset(options={"goal": np.array(goal)})
    with pytest.raises(ValueError, match=r"goal must have shape \(3,\)"):
        e.reset(options={"goal": np.array(goal[:2])})


def test_ant_action_outside_the_bounds():
    e = gym.make("hrl_edu/AntReacher-v0")
    e.reset(seed=0)
    with pytest.raises(ValueError, match="outside the action space"):
        e.step(np.full(8, 1.5, np.float32))


# -- UR5 -----------------------------------------------------------------------------------------


def test_ur5_task_constants():
    env = gym.make("hrl_edu/UR5Reacher-v0")
    e = env.unwrapped
    m = e.model
    assert env.spec.max_episode_steps == 600
    assert m.opt.timestep == 0.002 and e.frame_skip == 15
    assert (m.nq, m.nv, m.nu) == (3, 3, 3)
    assert [m.joint(i).name for i in range(3)] == ["shoulder_pan", "shoulder_lift", "elbow"]
    np.testing.assert_array_equal(m.actuator_gainprm[:, 0], 10)
    np.testing.assert_array_equal(m.actuator_biasprm[:, :3], [[0, 0, -10]] * 3)
    assert all(int(t) == int(mujoco.mjtBias.mjBIAS_AFFINE) for t in m.actuator_biastype)
    np.testing.assert_allclose(e.action_space.high, [3.15, 5, 3.15], rtol=1e-6)
    np.testing.assert_allclose(e.action_space.low, [-3.15, -5, -3.15], rtol=1e-6)
    np.testing.assert_allclose(e.goal_threshold, np.full(3, 10 * DEG))
    np.testing.assert_allclose(e.subgoal_high, [2 * np.pi] * 3 + [4] * 3)
    np.testing.assert_allclose(e.subgoal_low, [-2 * np.pi] * 3 + [-4] * 3)
    np.testing.assert_allclose(e.subgoal_threshold, [10 * DEG] * 3 + [2] * 3)
    space = e.observation_space
    assert space["observation"].shape == (6,)
    np.testing.assert_allclose(space["desired_goal"].low, [-np.pi, -np.pi / 4, -np.pi / 4])
    np.testing.assert_allclose(space["desired_goal"].high, [np.pi, 0, np.pi / 4])


def test_ur5_chac_variant():
    e = UR5ReacherEnv(variant="chac")
    m = e.model
    np.testing.assert_array_equal(m.actuator_gainprm[:, 0], [100, 100, 50])
    np.testing.assert_array_equal(m.actuator_biasprm[:, 2], [-100, -100, -50])
    assert e.frame_skip == 20
    np.testing.assert_allclose(e.goal_threshold, np.array([5 / 3, 2.5, 5]) * DEG)
    np.testing.assert_array_equal(e.action_space.low, -1)
    np.testing.assert_array_equal(e.action_space.high, 1)
    # the default stays Levy's (the model is loaded afresh for every env)
    np.testing.assert_array_equal(UR5ReacherEnv().model.actuator_gainprm[:, 0], 10)


def test_ur5_goals_follow_the_rejection_rule_and_the_start_is_fixed():
    e = make("hrl_edu/UR5Reacher-v0")
    pans = []
    for seed in range(80):
        obs, _ = e.reset(seed=seed)
        g, s = obs["desired_goal"], obs["observation"]
        assert np.all(g >= GOAL_LOW) and np.all(g <= GOAL_HIGH)
        assert abs(g[0]) > np.pi / 4
        p = e.site_positions(g)
        assert p["elbow"][2] > 0.05 and p["wrist"][2] > 0.15
        assert abs(s[0]) <= np.pi / 8
        np.testing.assert_array_equal(s[1:3], INITIAL_LIFT_ELBOW)
        np.testing.assert_array_equal(s[3:], 0.0)
        pans.append(g[0])
    assert min(pans) < -np.pi / 2 and max(pans) > np.pi / 2  # both sides, well spread
    # the rule rejects what it should
    assert not e.goal_is_feasible([0.3, -0.5, 0.0])  # pan too close to straight ahead
    assert not e.goal_is_feasible([2.0, 0.0, np.pi / 4])  # forearm pointing down: wrist too low
    assert e.goal_is_feasible([2.0, -np.pi / 4, 0.0])


def test_ur5_success_on_hand_placed_states():
    e = make("hrl_edu/UR5Reacher-v0")
    g = np.array([2.0, -0.5, 0.3])
    reward = lambda q, v=(0, 0, 0): float(e.compute_reward(e.achieved_goal(np.r_[q, v]), g))  # noqa: E731
    assert reward(g) == 0.0
    assert reward(g + 9.9 * DEG) == 0.0 and reward(g - 9.9 * DEG) == 0.0
    assert reward(g, v=(3.0, -3.0, 3.0)) == 0.0  # the end goal ignores speeds
    zero = np.zeros(3)  # at 0, |thr - 0| is exactly thr in floating point
    for k in range(3):  # exactly at the threshold is a miss (strict <), and so is just beyond it
        q = np.zeros(3)
        q[k] = e.goal_threshold[k]
        assert float(e.compute_reward(e.achieved_goal(np.r_[q, 0, 0, 0]), zero)) == -1.0
        q = g.copy()
        q[k] += 10.1 * DEG
        assert reward(q) == -1.0
    # the subgoal includes speeds: 2 rad/s is the threshold
    s = np.r_[g, 1.9, 0, 0]
    np.testing.assert_allclose(e.project_to_subgoal(s), s)
    np.testing.assert_allclose(e.project_to_subgoal(np.r_[g, 9, -9, 1]), np.r_[g, 4, -4, 1])
    assert e.project_to_subgoal(np.zeros((5, 2, 6))).shape == (5, 2, 6)


def test_ur5_bound_angle():
    np.testing.assert_allclose(
        bound_angle([0.5, -0.5, 7.0, -7.0]), [0.5, -0.5, 7.0 - 2 * np.pi, -7.0 + 2 * np.pi]
    )


def test_ur5_goal_marker_is_the_hand_position_from_forward_kinematics():
    e = make("hrl_edu/UR5Reacher-v0")
    e.reset(seed=0)
    before = e.data.qpos.copy()
    # all zero: the arm straight out along +x (UR5-like offsets: 0.136 - 0.12 + 0.11 to the side)
    np.testing.assert_allclose(e.goal_to_xyz([0.0, 0.0, 0.0]), [0.917, 0.126, 0.089], atol=1e-9)
    np.testing.assert_allclose(e.goal_to_xyz([np.pi / 2, 0.0, 0.0]), [-0.126, 0.917, 0.089], atol=1e-9)
    up = e.goal_to_xyz([0.0, -np.pi / 2, 0.0])  # the upper arm vertical, the forearm straight on
    assert up[2] == pytest.approx(0.089 + 0.917) and up[0] == pytest.approx(0.0, abs=1e-9)
    # a subgoal (angles || speeds) is drawn at its angles' hand position
    np.testing.assert_allclose(e.goal_to_xyz([0.3, -0.2, 0.1, 1, 1, 1]), e.goal_to_xyz([0.3, -0.2, 0.1]))
    np.testing.assert_array_equal(e.data.qpos, before)  # the scratch data, not the simulation


@pytest.mark.parametrize("variant", ["levy", "chac"])
def test_ur5_is_solvable_within_the_action_bounds(variant):
    """A joint-speed P-controller with gravity feed-forward reaches sampled goals quickly."""
    e = UR5ReacherEnv(variant=variant)
    lo, hi = e.action_space.low, e.action_space.high
    gain = e.model.actuator_gainprm[:, 0]
    for seed in range(3):
        obs, _ = e.reset(seed=seed)
        g = obs["desired_goal"]
        for _ in range(200):
            mujoco.mj_forward(e.model, e.data)
            a = 3.0 * (g - obs["observation"][:3]) + e.data.qfrc_bias / gain
            obs, r, *_ = e.step(np.clip(a, lo, hi).astype(np.float32))
            if r == 0:
                break
        assert r == 0, f"seed {seed}: goal {g} not reached in 200 steps"


@pytest.mark.parametrize("variant", ["levy", "chac"])
def test_ur5_physics_stays_finite_under_random_actions(variant):
    e = UR5ReacherEnv(variant=variant)
    e.reset(seed=0)
    e.action_space.seed(0)
    for _ in range(1000):
        obs, *_ = e.step(e.action_space.sample())
        assert np.all(np.isfinite(obs["observation"]))
    assert np.abs(obs["observation"][3:]).max() < 20


def test_ur5_seeded_reset_is_deterministic():
    a = make("hrl_edu/UR5Reacher-v0").reset(seed=5)[0]
    b = make("hrl_edu/UR5Reacher-v0").reset(seed=5)[0]
    c = make("hrl_edu/UR5Reacher-v0").reset(seed=6)[0]
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    assert not np.array_equal(a["desired_goal"], c["desired_goal"])


def test_ur5_bad_input():
    with pytest.raises(ValueError, match=r"variant='paper'.*'levy', 'chac'"):
        UR5ReacherEnv(variant="paper")
    e = gym.make("hrl_edu/UR5Reacher-v0")
    with pytest.raises(ValueError, match="outside the goal space"):
        e.reset(options={"goal": np.array([0.0, 0.5, 0.0])})  # shoulder lift must be in [-pi/4, 0]
    with pytest.raises(ValueError, match=r"goal must have shape \(3,\)"):
        e.reset(options={"goal": np.zeros(6)})
    e = make("hrl_edu/UR5Reacher-v0")
    e.reset(seed=0)
    with pytest.raises(ValueError, match="outside the action space"):
        e.step(np.array([0.0, 5.5, 0.0], np.float32))  # +-5 on the shoulder lift
    e.step(np.array([3.15, -5.0, 3.15], np.float32))  # the bounds themselves are fine


def test_ur5_render_shows_arm_and_marker():
    e = make("hrl_edu/UR5Reacher-v0", render_mode="rgb_array")
    e.reset(seed=0)
    frame = e.render()
    assert frame.shape == (240, 320, 3)
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    assert ((r > 180) & (g > 140) & (b < 90)).sum() > 5, "no gold goal marker in the frame"
    assert ((b > r + 60) & (b > 120)).sum() > 20, "the blue joint housings are not in the frame"
    e.close()
