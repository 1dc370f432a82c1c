"""Invariants of hrl_edu.replay.EpisodeReplay and hrl_edu.her, one per test.

Every episode is synthetic and self-describing: the achieved goal at step t of episode k is
[100 k + t] (t = 0..T), and obs carries the same code. A stored or relabelled goal g therefore
tells exactly which episode (g // 100) and which next state (g % 100) it came from, and the
sparse reward below is 0 exactly when the goal equals the next achieved goal.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrl_edu import her
from hrl_edu.replay import EpisodeReplay, goal_fields

FAR = -1000.0  # desired goal of every synthetic episode: never reached


def reward_fn(achieved, desired, info=None):
    return -(np.abs(achieved - desired).max(-1) > 0.5).astype(np.float32)


def make_episode(k, T, desired=FAR):
    """Episode k of T transitions; achieved goal at step t is 100 k + t."""
    ag = (100.0 * k + np.arange(T + 1, dtype=np.float32))[:, None]
    return {
        "obs": ag[:-1].copy(),
        "achieved_goal": ag[:-1].copy(),
        "desired_goal": np.full((T, 1), desired, np.float32),
        "action": np.zeros((T, 1), np.float32),
        "reward": np.full(T, -1.0, np.float32),
        "next_obs": ag[1:].copy(),
        "next_achieved_goal": ag[1:].copy(),
        "terminated": np.zeros(T, np.float32),
    }


def make_buffer(lengths, capacity=None):
    capacity = capacity or sum(lengths)
    buf = EpisodeReplay(capacity, goal_fields(1, 1, 1))
    for k, T in enumerate(lengths):
        buf.add_episode(make_episode(k, T))
    return buf


def code(x):
    """(episode k, step t) of a code 100 k + t."""
    x = np.rint(np.asarray(x)).astype(np.int64).ravel()
    return x // 100, x % 100


def add_incrementally(buf, episode):
    T = len(episode["reward"])
    for t in range(T):
        buf.add({k: v[t] for k, v in episode.items()})
    buf.end_episode()


LENGTHS = [5, 1, 9, 3, 7]  # episode k has LENGTHS[k] transitions


# ------------------------------------------------------------------------- goal strategies
def test_future_never_picks_a_past_goal_and_is_inclusive():
    buf = make_buffer(LENGTHS)
    rng = np.random.default_rng(0)
    idx = buf.sample_indices(20_000, rng)
    g = her.future_goal_indices(idx, buf.ep_start, buf.ep_len, buf.capacity, rng)
    k, t = code(buf.data["achieved_goal"][idx])
    kg, tg = code(buf.data["achieved_goal"][g])
    assert np.array_equal(kg, k)
    assert np.all(tg >= t)
    assert np.all(tg < np.asarray(LENGTHS)[k])
    assert np.any(tg == t) and np.any(tg > t)  # inclusive of t itself, and not only t


def test_final_picks_the_episodes_last_transition():
    buf = make_buffer(LENGTHS)
    rng = np.random.default_rng(1)
    idx = buf.sample_indices(2_000, rng)
    g = her.final_goal_indices(idx, buf.ep_start, buf.ep_len, buf.capacity, rng)
    k, _ = code(buf.data["achieved_goal"][idx])
    kg, tg = code(buf.data["achieved_goal"][g])
    assert np.array_equal(kg, k)
    assert np.array_equal(tg, np.asarray(LENGTHS)[k] - 1)


def test_episode_strategy_stays_inside_the_episode_and_covers_it():
    buf = make_buffer(LENGTHS)
    rng = np.random.default_rng(2)
    idx = buf.sample_indices(20_000, rng)
    g = her.episode_goal_indices(idx, buf.ep_start, buf.ep_len, buf.capacity, rng)
    k, t = code(buf.data["achieved_goal"][idx])
    kg, tg = code(buf.data["achieved_goal"][g])
    assert np.array_equal(kg, k)
    assert np.all((tg >= 0) & (tg < np.asarray(LENGTHS)[k]))
    assert np.any(tg < t)  # unlike `future`, earlier goals are allowed
    assert set(zip(kg.tolist(), tg.tolist(), strict=True)) == {
        (e, s) for e, T in enumerate(LENGTHS) for s in range(T)
    }


def test_future_follows_an_episode_that_wraps_around_the_ring():
    buf = EpisodeReplay(10, goal_fields(1, 1, 1))
    buf.add_episode(make_episode(0, 7))  # slots 0..6
    buf.add_episode(make_episode(1, 6))  # slots 7,8,9,0,1,2: wraps, invalidates episode 0
    assert buf.ep_start[0] == 7 and buf.ep_len[0] == 6
    rng = np.random.default_rng(3)
    idx = np.array([7, 9, 0, 2] * 500)
    g = her.future_goal_indices(idx, buf.ep_start, buf.ep_len, buf.capacity, rng)
    _, t = code(buf.data["achieved_goal"][idx])
    kg, tg = code(buf.data["achieved_goal"][g])
    assert np.all(kg == 1) and np.all(tg >= t) and np.all(tg <= 5)
    assert set(g.tolist()) == {7, 8, 9, 0, 1, 2}
    assert np.array_equal(her.final_goal_indices(idx, buf.ep_start, buf.ep_len, 10), np.full(idx.size, 2))


def test_unknown_strategy_names_the_allowed_ones():
    buf = make_buffer(LENGTHS)
    with pytest.raises(ValueError, match=r"'futur'.*episode.*final.*future"):
        her.sample_her_batch(buf, 8, reward_fn, np.random.default_rng(0), strategy="futur")
    assert set(her.STRATEGIES) == {"future", "final", "episode"}


# ------------------------------------------------------------------------- relabelling
def test_relabelled_rows_get_a_hindsight_goal_and_a_recomputed_reward():
    buf = make_buffer(LENGTHS)
    batch = her.sample_her_batch(buf, 4096, reward_fn, np.random.default_rng(4), strategy="future")
    m = batch["her_mask"]
    k, t = code(batch["obs"])
    kg, tg1 = code(batch["goal"][m])  # tg1 = t' + 1: the NEXT achieved goal of t'
    assert np.array_equal(kg, k[m]) and np.all(tg1 >= t[m] + 1)
    expected = np.where(batch["goal"][m, 0] == batch["next_obs"][m, 0], 0.0, -1.0)
    assert np.array_equal(batch["reward"][m], expected)
    assert (expected == 0).any() and (expected == -1).any()
    assert np.all(batch["goal"][~m] == FAR) and np.all(batch["reward"][~m] == -1.0)


def test_n_sampled_goal_zero_leaves_the_batch_untouched():
    buf = make_buffer(LENGTHS)

    def must_not_be_called(*args):
        raise AssertionError("reward_fn called although HER is off")

    batch = her.sample_her_batch(buf, 512, must_not_be_called, np.random.default_rng(5), n_sampled_goal=0)
    idx = buf.sample_indices(512, np.random.default_rng(5))  # the same draw
    assert not batch["her_mask"].any()
    for key, field in [
        ("obs", "obs"),
        ("goal", "desired_goal"),
        ("action", "action"),
        ("reward", "reward"),
        ("next_obs", "next_obs"),
        ("terminated", "terminated"),
    ]:
        assert np.array_equal(batch[key], buf.data[field][idx]), key


@pytest.mark.parametrize("k", [1, 2, 4, 8])
def test_her_ratio_is_one_minus_one_over_k_plus_one(k):
    buf = make_buffer(LENGTHS)
    rng = np.random.default_rng(6)
    sizes = rng.integers(50, 300, size=200)
    n_her = n_goal_changed = 0
    for b in sizes:
        batch = her.sample_her_batch(buf, int(b), reward_fn, rng, n_sampled_goal=k)
        n_her += batch["her_mask"].sum()
        n_goal_changed += (batch["goal"][:, 0] != FAR).sum()
    rho = 1 - 1 / (k + 1)
    assert her.her_ratio(k) == pytest.approx(rho)
    assert n_her == n_goal_changed  # exactly the masked rows carry a new goal
    assert n_her / sizes.sum() == pytest.approx(rho, abs=2 / sizes.mean())  # floor per batch


def test_relabel_is_pure_and_keeps_the_stored_terminated_flag_by_default():
    buf = make_buffer(LENGTHS)
    idx = buf.sample_indices(64, np.random.default_rng(7))
    rows = buf.gather(idx)
    before = {k: v.copy() for k, v in rows.items()}
    mask = np.arange(64) % 2 == 0
    final = buf.data["next_achieved_goal"][
        her.final_goal_indices(idx, buf.ep_start, buf.ep_len, buf.capacity)
    ]
    out = her.relabel(rows, final, mask, reward_fn)
    for k in rows:
        assert np.array_equal(rows[k], before[k]), f"relabel mutated its input {k!r}"
    assert np.array_equal(out["desired_goal"][mask], final[mask])
    # The last transition of every episode now reaches its (final) goal, but the episode ended
    # on a time limit: it must NOT become terminal.
    assert (out["reward"][mask] == 0).any()
    assert np.all(out["terminated"] == 0)


def test_terminate_on_success_sets_terminated_from_the_new_reward_only_on_relabelled_rows():
    buf = make_buffer(LENGTHS)
    batch = her.sample_her_batch(buf, 2048, reward_fn, np.random.default_rng(8), terminate_on_success=True)
    m = batch["her_mask"]
    assert np.array_equal(batch["terminated"][m], (batch["reward"][m] == 0).astype(np.float32))
    assert batch["terminated"][m].any()
    assert np.all(batch["terminated"][~m] == 0)


def test_learner_batch_is_float32_with_the_documented_shapes():
    buf = EpisodeReplay(100, goal_fields(obs_dim=4, goal_dim=2, act_dim=3))
    T = 10
    buf.add_episode({n: np.ones((T, *s)) for n, s in buf.fields.items()})
    batch = her.sample_her_batch(buf, 32, reward_fn, np.random.default_rng(0))
    shapes = {
        "obs": (32, 4),
        "goal": (32, 2),
        "action": (32, 3),
        "reward": (32,),
        "next_obs": (32, 4),
        "terminated": (32,),
        "her_mask": (32,),
    }
    assert {k: v.shape for k, v in batch.items()} == shapes
    assert all(v.dtype == np.float32 for k, v in batch.items() if k != "her_mask")
    assert batch["her_mask"].dtype == bool


# ------------------------------------------------------------------------- ring buffer
def test_sample_indices_is_uniform_over_valid_transitions():
    buf = EpisodeReplay(20, goal_fields(1, 1, 1))
    for k, T in enumerate([6, 6, 6, 5]):  # the last one overwrites episode 0 (slots 18..19, 0..2)
        buf.add_episode(make_episode(k, T))
    valid = np.flatnonzero(buf.valid)
    assert len(buf) == valid.size == 17
    counts = np.bincount(buf.sample_indices(170_000, np.random.default_rng(9)), minlength=20)
    assert np.all(counts[~buf.valid] == 0)
    assert np.allclose(counts[valid], 10_000, rtol=0.05)


def test_overwriting_part_of_an_episode_invalidates_all_of_it():
    buf = EpisodeReplay(10, goal_fields(1, 1, 1))
    buf.add_episode(make_episode(0, 4))  # 0..3
    buf.add_episode(make_episode(1, 4))  # 4..7
    buf.add_episode(make_episode(2, 3))  # 8, 9, 0: touches only slot 0 of episode 0
    k, _ = code(buf.data["obs"][np.flatnonzero(buf.valid)])
    assert set(k.tolist()) == {1, 2}
    assert len(buf) == 7 and not buf.valid[1:4].any()
    buf.check_invariants()


def test_one_write_that_invalidates_episodes_across_the_ring_end_keeps_the_survivors():
    buf = EpisodeReplay(10, goal_fields(1, 1, 1))
    for k, T in enumerate([7, 2, 1, 3, 4]):  # ends with X: 7..8, Y: 9, Z: 0..2, W: 3..6, head at 7
        buf.add_episode(make_episode(k, T))
    buf.add_episode(make_episode(5, 5))  # slots 7, 8, 9, 0, 1: invalidates X, Y and Z at once
    k, _ = code(buf.data["obs"][np.flatnonzero(buf.valid)])
    assert set(k.tolist()) == {4, 5} and len(buf) == 9
    buf.check_invariants()
    assert buf.valid[buf.sample_indices(1000, np.random.default_rng(0))].all()


def test_unfinished_episode_is_never_sampled():
    buf = make_buffer([3], capacity=10)
    ep = make_episode(1, 4)
    for t in range(4):
        buf.add({k: v[t] for k, v in ep.items()})
    assert len(buf) == 3 and buf.pending_len == 4
    assert set(buf.sample_indices(1000, np.random.default_rng(0)).tolist()) == {0, 1, 2}
    buf.end_episode()
    assert len(buf) == 7


def test_incremental_add_end_episode_equals_add_episode():
    lengths = [4, 7, 2, 9, 5, 6]  # wraps and overwrites in a ring of 13
    a = EpisodeReplay(13, goal_fields(1, 1, 1))
    b = EpisodeReplay(13, goal_fields(1, 1, 1))
    for k, T in enumerate(lengths):
        a.add_episode(make_episode(k, T))
        add_incrementally(b, make_episode(k, T))
        sa, sb = a.state_dict(), b.state_dict()
        assert sa.keys() == sb.keys()
        for key in sa:
            if key == "data":
                assert all(np.array_equal(sa["data"][f], sb["data"][f]) for f in sa["data"])
            elif isinstance(sa[key], np.ndarray):
                assert np.array_equal(sa[key], sb[key]), key
            else:
                assert sa[key] == sb[key], key


@settings(max_examples=200, deadline=None)
@given(  # many short episodes in a small ring: lots of wrapping, overwriting and garbage gaps
    capacity=st.integers(1, 24),
    plan=st.lists(st.tuples(st.integers(1, 10), st.booleans()), min_size=1, max_size=30),
    unfinished=st.integers(0, 24),
    seed=st.integers(0, 2**32 - 1),
)
def test_sampling_never_crosses_an_episode_or_an_overwritten_slot(capacity, plan, unfinished, seed):
    buf = EpisodeReplay(capacity, goal_fields(1, 1, 1))
    owner = np.full(capacity, -1)  # oracle: which episode last wrote each slot
    length, pos = {}, 0
    for k, (T, incremental) in enumerate(plan):
        T = min(T, capacity)
        ep = make_episode(k, T)
        add_incrementally(buf, ep) if incremental else buf.add_episode(ep)
        owner[(pos + np.arange(T)) % capacity], length[k], pos = k, T, (pos + T) % capacity
    unfinished = min(unfinished, capacity)
    ep = make_episode(len(plan), max(unfinished, 1))
    for t in range(unfinished):  # an unfinished episode may overwrite more old data
        buf.add({f: v[t] for f, v in ep.items()})
        owner[pos], pos = len(plan), (pos + 1) % capacity
    survivors = [k for k, T in length.items() if (owner == k).sum() == T]
    expected_valid = np.isin(owner, survivors)

    buf.check_invariants()
    assert np.array_equal(buf.valid, expected_valid)
    assert len(buf) == expected_valid.sum()
    k_slot, _ = code(buf.data["obs"])
    assert np.array_equal(k_slot[buf.valid], owner[buf.valid])  # stored data is intact
    if not survivors:
        with pytest.raises(RuntimeError, match="no finished episode"):
            buf.sample_indices(1, np.random.default_rng(seed))
        return
    rng = np.random.default_rng(seed)
    idx = buf.sample_indices(300, rng)
    assert buf.valid[idx].all()
    k, t = code(buf.data["obs"][idx])
    for name, fn in her.STRATEGIES.items():
        g = fn(idx, buf.ep_start, buf.ep_len, buf.capacity, rng)
        assert buf.valid[g].all(), name
        kg, tg = code(buf.data["obs"][g])
        assert np.array_equal(kg, k), name
        assert np.all(tg < np.array([length[e] for e in k.tolist()])), name
        if name == "future":
            assert np.all(tg >= t)
    batch = her.sample_her_batch(buf, 64, reward_fn, rng)
    kb, tb = code(batch["obs"])
    kg, tg1 = code(batch["goal"][batch["her_mask"]])
    assert np.array_equal(kg, kb[batch["her_mask"]]) and np.all(tg1 > tb[batch["her_mask"]])


def test_state_dict_round_trip_resumes_identically():
    buf = EpisodeReplay(16, goal_fields(1, 1, 1))
    for k, T in enumerate([5, 6, 7]):
        buf.add_episode(make_episode(k, T))
    ep = make_episode(3, 4)
    for t in range(2):  # an unfinished episode is part of the state too
        buf.add({f: v[t] for f, v in ep.items()})
    state = buf.state_dict()
    clone = EpisodeReplay.from_state_dict(state)
    other = EpisodeReplay(16, goal_fields(1, 1, 1))
    other.load_state_dict(state)
    for copy in (clone, other):
        for t in range(2, 4):
            copy.add({f: v[t] for f, v in ep.items()})
        copy.end_episode()
    for t in range(2, 4):
        buf.add({f: v[t] for f, v in ep.items()})
    buf.end_episode()
    state["data"]["obs"][:] = 0  # the saved dict is a copy, not a view of the live buffer
    for copy in (clone, other):
        assert len(copy) == len(buf)
        assert np.array_equal(copy.valid, buf.valid) and np.array_equal(copy.data["obs"], buf.data["obs"])
        assert np.array_equal(copy.ep_start, buf.ep_start) and np.array_equal(copy.ep_len, buf.ep_len)
        b1 = her.sample_her_batch(copy, 32, reward_fn, np.random.default_rng(11))
        b2 = her.sample_her_batch(buf, 32, reward_fn, np.random.default_rng(11))
        assert all(np.array_equal(b1[k], b2[k]) for k in b1)


def test_load_state_dict_rejects_a_different_buffer():
    state = make_buffer([3], capacity=8).state_dict()
    with pytest.raises(ValueError, match="capacity"):
        EpisodeReplay(9, goal_fields(1, 1, 1)).load_state_dict(state)


def test_clear_empties_the_buffer():
    buf = make_buffer(LENGTHS)
    buf.clear()
    assert len(buf) == 0 and not buf.valid.any() and buf.pos == 0
    with pytest.raises(RuntimeError):
        buf.sample_indices(1, np.random.default_rng(0))
    buf.add_episode(make_episode(0, 3))
    assert len(buf) == 3


def test_memory_is_fixed_whatever_the_run_length():
    buf = EpisodeReplay(50, goal_fields(1, 1, 1))
    nbytes, arrays = buf.nbytes, {k: id(v) for k, v in buf.data.items()}
    for k in range(100):
        buf.add_episode(make_episode(k % 90, 7))
    assert buf.nbytes == nbytes and {k: id(v) for k, v in buf.data.items()} == arrays
    assert all(v.dtype == np.float32 for v in buf.data.values())


# ------------------------------------------------------------------------- clear errors
def test_episode_longer_than_capacity_is_a_clear_error():
    buf = EpisodeReplay(5, goal_fields(1, 1, 1))
    with pytest.raises(ValueError, match=r"T=6 exceeds capacity=5"):
        buf.add_episode(make_episode(0, 6))
    for t in range(5):
        buf.add({f: v[t] for f, v in make_episode(0, 6).items()})
    with pytest.raises(ValueError, match="capacity"):
        buf.add({f: v[5] for f, v in make_episode(0, 6).items()})


def test_missing_field_is_a_clear_error():
    ep = make_episode(0, 3)
    del ep["next_achieved_goal"]
    with pytest.raises(ValueError, match="missing fields \\['next_achieved_goal'\\]"):
        EpisodeReplay(10, goal_fields(1, 1, 1)).add_episode(ep)


def test_misshaped_field_is_a_clear_error():
    ep = make_episode(0, 3)
    ep["action"] = np.zeros((3, 2))
    with pytest.raises(ValueError, match=r"'action' has shape \(3, 2\), expected \(3, 1\)"):
        EpisodeReplay(10, goal_fields(1, 1, 1)).add_episode(ep)
    with pytest.raises(ValueError, match="same leading length"):
        EpisodeReplay(10, goal_fields(1, 1, 1)).add_episode({**make_episode(0, 3), "reward": np.zeros(2)})


def test_sampling_an_empty_buffer_is_an_actionable_error():
    buf = EpisodeReplay(10, goal_fields(1, 1, 1))
    with pytest.raises(RuntimeError, match="no finished episode.*end_episode"):
        her.sample_her_batch(buf, 4, reward_fn, np.random.default_rng(0))
    buf.add({f: v[0] for f, v in make_episode(0, 2).items()})
    with pytest.raises(RuntimeError, match="1 pending"):
        buf.sample_indices(4, np.random.default_rng(0))


def test_misused_incremental_api_is_a_clear_error():
    buf = EpisodeReplay(10, goal_fields(1, 1, 1))
    with pytest.raises(RuntimeError, match="no transition"):
        buf.end_episode()
    buf.add({f: v[0] for f, v in make_episode(0, 2).items()})
    with pytest.raises(RuntimeError, match="end_episode"):
        buf.add_episode(make_episode(1, 2))


# ------------------------------------------------------------------------- reward-fn check
def test_check_vectorised_reward_accepts_a_vectorised_function():
    her.check_vectorised_reward(reward_fn, goal_dim=3)
    her.check_vectorised_reward(lambda a, d, info: -np.linalg.norm(a - d, axis=-1), goal_dim=2)


def test_check_vectorised_reward_catches_a_function_that_reduces_the_whole_batch():
    def not_vectorised(achieved, desired, info=None):
        return -float(np.linalg.norm(achieved - desired) > 0.5)  # no axis=-1

    with pytest.raises(ValueError, match=r"shape \(\)"):
        her.check_vectorised_reward(not_vectorised, goal_dim=3)


def test_check_vectorised_reward_catches_a_wrong_axis_and_a_per_row_function():
    with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
        her.check_vectorised_reward(lambda a, d, info: -np.abs(a - d).max(axis=1), goal_dim=3)

    def per_row(achieved, desired, info=None):
        return -1.0 if abs(achieved[0] - desired[0]) > 0.5 else 0.0  # truth value of an array

    with pytest.raises(TypeError, match=r"shape \(7, 2\)"):
        her.check_vectorised_reward(per_row, goal_dim=2)


def test_check_vectorised_reward_catches_rows_that_depend_on_each_other():
    def batch_normalised(achieved, desired, info=None):
        d = np.abs(achieved - desired).max(-1)
        return -d / d.max()  # right shape, but a row's reward depends on the other rows

    with pytest.raises(ValueError, match="depend on that row only"):
        her.check_vectorised_reward(batch_normalised, goal_dim=2)


def test_relabel_reports_a_non_vectorised_reward_fn():
    buf = make_buffer(LENGTHS)
    with pytest.raises(ValueError, match=r"returned shape \(\)"):
        her.sample_her_batch(buf, 16, lambda a, d, info: np.float32(0.0), np.random.default_rng(0))


# ------------------------------------------------------------------------- HAC hindsight goals
def test_hac_goal_indices_are_the_last_plus_uniform_ones():
    rng = np.random.default_rng(12)
    draws = np.array([her.hac_goal_indices(9, rng, n_goals=2) for _ in range(2000)])
    assert draws.shape == (2000, 2) and np.all(draws[:, 1] == 8)
    assert np.all(draws[:, 0] <= draws[:, 1]) and set(draws[:, 0].tolist()) == set(range(9))
    assert np.array_equal(her.hac_goal_indices(1, rng, n_goals=3), [0, 0, 0])


def test_hac_relabel_episode_relabels_every_transition_with_every_goal():
    ep = make_episode(2, 6)
    out = her.hac_relabel_episode(ep, [1, 5], reward_fn)
    assert len(out) == 2
    for j, e in zip([1, 5], out, strict=True):
        assert set(e) == set(ep) and all(e[f].shape == ep[f].shape for f in ep)
        assert np.all(e["desired_goal"] == ep["next_achieved_goal"][j])  # also for t > j
        hit = np.arange(6) == j
        assert np.array_equal(e["reward"], np.where(hit, 0.0, -1.0))
        assert np.array_equal(e["terminated"], hit.astype(np.float32))
        assert np.array_equal(e["obs"], ep["obs"])
    assert np.all(ep["desired_goal"] == FAR)  # input untouched


def test_compact_state_dict_round_trip_equals_full():
    from hrl_edu.replay import EpisodeReplay, goal_fields

    buf = EpisodeReplay(1000, goal_fields(3, 2, 2))
    rng = np.random.default_rng(0)
    for T in (5, 7):
        buf.add_episode({k: rng.normal(size=(T, *s)).astype(np.float32) for k, s in buf.fields.items()})
    compact = buf.state_dict(compact=True)
    assert compact["data"]["obs"].shape[0] == 12  # only the written slots
    back = EpisodeReplay.from_state_dict(compact)
    full = EpisodeReplay.from_state_dict(buf.state_dict())
    for k in buf.fields:
        np.testing.assert_array_equal(back.data[k], full.data[k])
    np.testing.assert_array_equal(back.valid, full.valid)
    np.testing.assert_array_equal(back.sample_indices(50, np.random.default_rng(1)), buf.sample_indices(50, np.random.default_rng(1)))
