"""hrl_edu.her on tiny hand-made inputs: the argument checks and their messages, what reward_fn receives, the
dtypes and copies the docstrings promise, and the probe goals of check_vectorised_reward.

Each test pins one behaviour that tests/test_replay_her.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md). Expected values are written out here, not computed by hrl_edu.
"""


import numpy as np
import pytest
from messages import full

from hrl_edu import her
from hrl_edu.replay import EpisodeReplay, goal_fields


def reward_fn(achieved, desired, info=None):
    return -(np.abs(achieved - desired).max(-1) > 0.5).astype(np.float32)


def episode(k, T):
    """Episode k of T transitions whose achieved goal at step t is 100 k + t (as in test_replay_her)."""
    ag = (100.0 * k + np.arange(T + 1, dtype=np.float32))[:, None]
    return {"obs": ag[:-1].copy(), "achieved_goal": ag[:-1].copy(), "desired_goal": np.full((T, 1), -1000.0, np.float32),
            "action": np.zeros((T, 1), np.float32), "reward": np.full(T, -1.0, np.float32), "next_obs": ag[1:].copy(),
            "next_achieved_goal": ag[1:].copy(), "terminated": np.zeros(T, np.float32)}


def buffer(lengths=(4, 6)):
    buf = EpisodeReplay(sum(lengths), goal_fields(1, 1, 1))
    for k, T in enumerate(lengths):
        buf.add_episode(episode(k, T))
    return buf


def rows(n=4):
    """A batch of n rows with goal_dim 1; row i arrived at 10 i."""
    return {"desired_goal": np.full((n, 1), -5.0, np.float32), "next_achieved_goal": 10.0 * np.arange(n)[:, None],
            "reward": np.full(n, -1.0, np.float32), "terminated": np.zeros(n, np.float32)}



# ------------------------------------------------------------------------- goal choice and the ratio
def test_slots_of_no_finished_episode_are_named_in_the_error_five_at_most():
    buf = EpisodeReplay(12, goal_fields(1, 1, 1))  # slots 0-2: an episode of 3, slot 3: one of 1, slots 4-11: none
    buf.add_episode(episode(0, 3))
    buf.add_episode(episode(1, 1))
    idx = np.array([3, 4, 5, 6, 7, 8, 9])
    with pytest.raises(ValueError, match=full("slots [4, 5, 6, 7, 8] belong to no finished episode (ep_len == 0); "
                                              "sample indices with EpisodeReplay.sample_indices, which returns valid "
                                              "slots only")):
        her.final_goal_indices(idx, buf.ep_start, buf.ep_len, buf.capacity)
    # slots given as floats are cast to int: the last slot of episode 0 is 2, of episode 1 is 3
    assert her.final_goal_indices(np.array([0.0, 3.0]), buf.ep_start, buf.ep_len, buf.capacity).tolist() == [2, 3]


def test_get_strategy_returns_a_callable_as_it_is():
    def mine(idx, ep_start, ep_len, capacity, rng):
        return idx

    assert her.get_strategy(mine) is mine
    assert her.get_strategy("final") is her.final_goal_indices


def test_her_ratio_accepts_zero_and_refuses_bools_floats_and_negatives():
    assert her.her_ratio(0) == 0.0 and her.her_ratio(np.int64(3)) == 0.75
    for bad in (True, 1.5, -1):
        with pytest.raises(ValueError, match=full(f"n_sampled_goal must be a non-negative int, got {bad!r}")):
            her.her_ratio(bad)


# ------------------------------------------------------------------------- relabel
def test_relabel_argument_errors_are_value_errors_with_their_messages():
    b = rows(4)
    mask = np.array([True, False, True, False])
    no_reward = {k: v for k, v in b.items() if k != "reward"}
    with pytest.raises(ValueError, match=full("relabel: batch has no 'reward' column; it has "
                                              "['desired_goal', 'next_achieved_goal', 'terminated']")):
        her.relabel(no_reward, np.zeros((4, 1)), mask, reward_fn)
    for bad_mask in (np.ones(3, bool), np.ones(4, np.int64)):  # a bool mask of the wrong length; an int mask
        with pytest.raises(ValueError, match=full(f"relabel: her_mask must be a bool array of shape (4,), got "
                                                  f"{bad_mask.dtype} {bad_mask.shape}")):
            her.relabel(b, np.zeros((4, 1)), bad_mask, reward_fn)
    with pytest.raises(ValueError, match=full("relabel: goal_source has shape (4, 2); expected (4, *(1,)) "
                                              "(aligned rows) or (2, *(1,)) (the masked rows)")):
        her.relabel(b, np.zeros((4, 2)), mask, reward_fn)  # right row count, wrong goal_dim


def test_relabel_reads_a_goal_source_of_the_masked_rows_in_order_and_names_itself():
    b = rows(4)
    mask = np.array([True, False, True, False])
    out = her.relabel(b, np.array([[10.0], [7.0]]), mask, reward_fn)  # m = 2 rows: for rows 0 and 2
    assert out["desired_goal"].ravel().tolist() == [10.0, -5.0, 7.0, -5.0]
    assert out["reward"].tolist() == [-1.0, -1.0, -1.0, -1.0]  # row 0 arrived at 0, row 2 at 20
    out = her.relabel(b, np.array([[0.0], [9.0], [20.0], [9.0]]), mask, reward_fn)  # n rows: rows 0 and 2 read
    assert out["desired_goal"].ravel().tolist() == [0.0, -5.0, 20.0, -5.0] and out["reward"].tolist() == [0, -1, 0, -1]
    with pytest.raises(ValueError, match=r"^relabel: reward_fn returned shape \(\) for goals of shape \(2, 1\); "
                                         r"expected \(2,\)\. .* see check_vectorised_reward$"):
        her.relabel(b, np.zeros((2, 1)), mask, lambda a, d, info: np.float32(0.0))


def test_relabel_with_terminate_on_success_leaves_the_callers_arrays_alone():
    b = rows(3)
    before = {k: v.copy() for k, v in b.items()}
    out = her.relabel(b, np.array([[0.0], [10.0], [99.0]]), np.ones(3, bool), reward_fn, terminate_on_success=True)
    assert out["terminated"].tolist() == [1.0, 1.0, 0.0] and out["reward"].tolist() == [0.0, 0.0, -1.0]
    assert all(np.array_equal(b[k], before[k]) for k in b)


def test_relabel_hands_reward_fn_the_masked_rows_of_its_info():
    """None stays None; a dict's length-n arrays are masked, its other values pass as they are; a length-n array or
    list is masked; anything else (a 0-d array, a list or array of another length, a number) passes unchanged."""
    b = rows(4)
    mask = np.array([True, False, True, True])
    seen = []

    def spy(achieved, desired, info):
        seen.append(info)
        return np.zeros(achieved.shape[:-1], np.float32)

    def passed(info):
        seen.clear()
        her.relabel(b, np.zeros((4, 1)), mask, spy, info=info)
        (got,) = seen
        return got

    assert passed(None) is None
    d = passed({"per_row": np.array([1, 2, 3, 4]), "scalar": 3.0, "other": np.arange(5), "zero_d": np.array(7)})
    assert sorted(d) == ["other", "per_row", "scalar", "zero_d"]
    assert d["per_row"].tolist() == [1, 3, 4] and d["scalar"] == 3.0
    assert d["other"].tolist() == [0, 1, 2, 3, 4] and d["zero_d"].shape == () and int(d["zero_d"]) == 7
    assert passed(np.array([5.0, 6.0, 7.0, 8.0])).tolist() == [5.0, 7.0, 8.0]
    assert passed(["a", "b", "c", "d"]) == ["a", "c", "d"]
    assert passed(("a", "b", "c", "d")) == ["a", "c", "d"]
    assert passed(["a", "b"]) == ["a", "b"]
    longer = np.arange(6.0)
    assert passed(longer) is longer
    zero_d = np.array(2.0)
    assert passed(zero_d) is zero_d
    assert passed(7) == 7


# ------------------------------------------------------------------------- sample_her_batch
def test_sample_her_batch_defaults_relabel_four_fifths_and_keep_the_stored_terminated_flag():
    out = her.sample_her_batch(buffer(), 100, reward_fn, np.random.default_rng(0))
    assert out["her_mask"].sum() == 80 and out["her_mask"][:80].all()  # k = 4: floor(0.8 * 100); k = 5 gives 83
    # `future` may pick t' = t, so some relabelled rows reach their goal; by default they stay non-terminal
    assert (out["reward"][:80] == 0.0).any() and not out["terminated"].any()


def test_sample_her_batch_accepts_one_row_and_refuses_other_batch_sizes():
    out = her.sample_her_batch(buffer(), 1, reward_fn, np.random.default_rng(0))
    assert out["obs"].shape == (1, 1) and out["her_mask"].tolist() == [False]  # floor(0.8 * 1) = 0
    for bad in (0, True, 2.0):
        with pytest.raises(ValueError, match=full(f"sample_her_batch: batch_size must be a positive int, got {bad!r}")):
            her.sample_her_batch(buffer(), bad, reward_fn, np.random.default_rng(0))


def test_sample_her_batch_returns_the_kept_fields_as_stored():
    out = her.sample_her_batch(buffer(), 12, reward_fn, np.random.default_rng(1), n_sampled_goal=0,
                               keep=("achieved_goal", "reward"))
    assert set(out) == {"obs", "goal", "action", "reward", "next_obs", "terminated", "her_mask", "achieved_goal"}
    assert np.array_equal(out["achieved_goal"], out["obs"])  # the synthetic episodes store obs = achieved goal


def test_sample_her_batch_errors_name_what_is_missing():
    with pytest.raises(ValueError, match=full("sample_her_batch: reward_fn is None but n_sampled_goal > 0 needs it "
                                              "to recompute rewards")):
        her.sample_her_batch(buffer(), 8, None, np.random.default_rng(0))
    bare = EpisodeReplay(10, {"obs": (1,), "action": (1,), "reward": (), "terminated": ()})
    ep = episode(0, 3)
    bare.add_episode({k: ep[k] for k in ("obs", "action", "reward", "terminated")})
    with pytest.raises(ValueError, match=full("sample_her_batch: buffer lacks fields ['desired_goal', 'next_obs', "
                                              "'next_achieved_goal']; build it with EpisodeReplay(capacity, "
                                              "goal_fields(obs_dim, goal_dim, act_dim))")):
        her.sample_her_batch(bare, 8, reward_fn, np.random.default_rng(0))


# ------------------------------------------------------------------------- HAC
def test_hac_goal_indices_are_int64_with_independent_uniform_draws():
    rng = np.random.default_rng(3)
    draws = np.array([her.hac_goal_indices(9, rng, n_goals=4) for _ in range(50)])
    assert draws.dtype == np.int64 and np.all(draws[:, -1] == 8)
    assert any(len(set(d[:3].tolist())) > 1 for d in draws)  # three draws, not one draw repeated
    assert her.hac_goal_indices(6, rng).shape == (2,)  # default n_goals = 2
    assert her.hac_goal_indices(1, rng, n_goals=1).tolist() == [0]


def test_hac_goal_indices_refuse_bad_arguments_with_their_messages():
    rng = np.random.default_rng(0)
    for bad in (0, True, 2.0):
        with pytest.raises(ValueError, match=full(f"hac_goal_indices: ep_len must be a positive int, got {bad!r}")):
            her.hac_goal_indices(bad, rng)
        with pytest.raises(ValueError, match=full(f"hac_goal_indices: n_goals must be a positive int, got {bad!r}")):
            her.hac_goal_indices(5, rng, n_goals=bad)


def hac_episode(T=5, goal_dim=1):
    nag = np.stack([np.arange(1, T + 1, dtype=np.float32) * (j + 1) for j in range(goal_dim)], -1)  # row t: (t+1)*(1..d)
    return {"obs": np.arange(T, dtype=np.float32)[:, None], "next_achieved_goal": nag}


def test_hac_relabel_episode_goal_indices_may_be_any_int_like_shape_and_must_be_in_range():
    ep = hac_episode(5)
    for gi in ([0], [4], [[0], [3]], [1.0, 3.0], np.array([2], np.int32)):
        out = her.hac_relabel_episode(ep, gi, reward_fn)
        want = np.asarray(gi, np.int64).ravel()
        assert len(out) == want.size
        for g, j in zip(out, want, strict=True):
            assert np.array_equal(g["desired_goal"], np.full((5, 1), j + 1.0, np.float32))  # next_achieved_goal[j]
    for gi in ([], [5], [-1], [0, 5]):
        with pytest.raises(ValueError, match=full(f"hac_relabel_episode: goal_indices {list(gi)} must be non-empty "
                                                  "and in [0, 4]")):
            her.hac_relabel_episode(ep, gi, reward_fn)
    with pytest.raises(ValueError, match=full("hac_relabel_episode: episode has no 'next_achieved_goal'; it has "
                                              "['obs']")):
        her.hac_relabel_episode({"obs": ep["obs"]}, [0], reward_fn)


def test_hac_relabel_episode_with_two_dimensional_goals_float32_and_copies():
    ep = hac_episode(4, goal_dim=2)  # next_achieved_goal[t] = (t + 1, 2 (t + 1))
    out = her.hac_relabel_episode(ep, [1, 3], reward_fn)
    for g, j in zip(out, (1, 3), strict=True):
        assert g["desired_goal"].dtype == np.float32 and g["terminated"].dtype == np.float32
        assert g["reward"].dtype == np.float32
        assert g["desired_goal"].tolist() == [[j + 1.0, 2.0 * (j + 1)]] * 4
        assert g["reward"].tolist() == [0.0 if t == j else -1.0 for t in range(4)]
        assert g["terminated"].tolist() == [1.0 if t == j else 0.0 for t in range(4)]
    out[0]["obs"][:] = 99.0
    out[0]["next_achieved_goal"][:] = 99.0
    assert ep["obs"].ravel().tolist() == [0.0, 1.0, 2.0, 3.0] and ep["next_achieved_goal"][0].tolist() == [1.0, 2.0]
    assert out[1]["obs"].ravel().tolist() == [0.0, 1.0, 2.0, 3.0]  # each goal's episode is a copy of its own


def test_hac_relabel_episode_names_itself_when_reward_fn_is_not_vectorised():
    with pytest.raises(ValueError, match=r"^hac_relabel_episode: reward_fn returned shape \(\) "):
        her.hac_relabel_episode(hac_episode(3), [0], lambda a, d, info: np.float32(0.0))


# ------------------------------------------------------------------------- check_vectorised_reward
def test_check_vectorised_reward_goal_dim_must_be_a_positive_int():
    her.check_vectorised_reward(reward_fn, goal_dim=1)
    for bad in (0, True, 2.0):
        with pytest.raises(ValueError, match=full(f"check_vectorised_reward: goal_dim must be a positive int, got {bad!r}")):
            her.check_vectorised_reward(reward_fn, goal_dim=bad)


def test_check_vectorised_reward_probes_with_the_same_float32_goals_in_the_unit_box_half_of_them_reached():
    calls = []

    def spy(achieved, desired, info):
        calls.append((achieved.copy(), desired.copy(), info))
        return reward_fn(achieved, desired)

    marker = object()
    her.check_vectorised_reward(spy, goal_dim=2, info=marker)
    first = [(a.copy(), d.copy()) for a, d, _ in calls]
    assert all(info is marker for _, _, info in calls)  # info is passed to every call
    # per probe: the batch, the same goals flattened, and their first 3 rows
    assert [a.shape for a, _, _ in calls] == [(7, 2), (7, 2), (3, 2), (2, 3, 2), (6, 2), (3, 2)]
    for a, d, _ in calls:
        a2, d2 = a.reshape(-1, 2), d.reshape(-1, 2)
        assert a.dtype == np.float32 and d.dtype == np.float32
        assert np.all(np.abs(a) <= 1.0) and len(np.unique(a2, axis=0)) == len(a2)  # distinct rows in [-1, 1]^2
        assert np.array_equal(d2[::2], a2[::2]) and np.all(np.abs(d2 - a2)[1::2] <= 1.0)
        assert np.all(d2[1::2] != a2[1::2])
    calls.clear()
    her.check_vectorised_reward(spy, goal_dim=2, info=marker)
    assert all(np.array_equal(a, a0) and np.array_equal(d, d0) for (a, d, _), (a0, d0) in zip(calls, first, strict=True))


def test_check_vectorised_reward_leading_sizes_avoid_goal_dim():
    """A reduction over axis 0 keeps the shape exactly when the leading size equals goal_dim; the probes avoid it."""
    def axis0(a, d, info):
        return -np.abs(a - d).max(axis=0)

    with pytest.raises(ValueError, match=r"goals of shape \(5, 7\) gave rewards of shape \(7,\)"):
        her.check_vectorised_reward(axis0, goal_dim=7)

    def axis1(a, d, info):
        return -np.abs(a - d).max(axis=1)  # the goal axis of a 2-d batch, the m axis of a (2, m, goal_dim) one

    with pytest.raises(ValueError, match=r"goals of shape \(2, 3, 4\) gave rewards of shape \(2, 4\)"):
        her.check_vectorised_reward(axis1, goal_dim=4)
    with pytest.raises(ValueError, match=r"goals of shape \(2, 4, 3\) gave rewards of shape \(2, 3\)"):
        her.check_vectorised_reward(axis1, goal_dim=3)  # m = 4 when goal_dim = 3


def test_check_vectorised_reward_messages():
    def raises(a, d, info):
        raise ZeroDivisionError("boom")

    with pytest.raises(TypeError, match=r"The error was ZeroDivisionError: boom$"):
        her.check_vectorised_reward(raises, goal_dim=2)
    with pytest.raises(ValueError, match=r"e\.g\. np\.linalg\.norm\(a - d, axis=-1\) \(SB3 .*\)$"):
        her.check_vectorised_reward(lambda a, d, info: np.float32(0.0), goal_dim=2)

    def batch_normalised(achieved, desired, info=None):
        dist = np.abs(achieved - desired).max(-1)
        return -dist / dist.max()

    with pytest.raises(ValueError, match=r"each row's reward must depend on that row only$"):
        her.check_vectorised_reward(batch_normalised, goal_dim=2)


def test_check_vectorised_reward_compares_every_row_of_the_flattened_batch():
    """A function that is right on 2-d batches but wrong from row 4 on of a 3-d one: only the call on all the
    flattened rows (not the one on its first 3) shows it."""
    def wrong_tail(a, d, info):
        r = reward_fn(a, d)
        if a.ndim == 3:
            r = r.copy()
            r.reshape(-1)[4:] -= 1.0
        return r

    with pytest.raises(ValueError, match=r"^reward_fn gives rows \[0, 1, 2, 3, 4, 5\] of a batch shaped \(2, 3, 2\)"):
        her.check_vectorised_reward(wrong_tail, goal_dim=2)


def test_check_vectorised_reward_accepts_a_reward_that_is_nan_for_some_rows():
    nans = []

    def nan_far(a, d, info):
        dist = np.abs(a - d).max(-1)
        r = np.where(dist > 0.9, np.nan, -(dist > 0.5).astype(np.float32))  # NaN for the same rows every call
        r = r.astype(np.float32)
        nans.append(int(np.isnan(r).sum()))
        return r

    her.check_vectorised_reward(nan_far, goal_dim=2)
    assert nans[0] > 0  # the probe did hit a NaN row
