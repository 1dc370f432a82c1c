"""Checking functions for the tutorials' exercises (and the grader's tests).

Each ``check_*`` takes the learner's function (or measured value), runs it on cases with known answers, and
prints ``correct: ...`` and returns True, or raises ``AssertionError`` saying what is off and how to look for
it. A stub that still raises ``NotImplementedError`` is reported as "not solved yet" and returns False, so a
student's notebook still runs top to bottom. The graded version of a check is ``assert check_*(...)``: a stub
then scores 0 (see the instructor guide, ``docs/instructor_guide.md``).

"Predict, then measure" exercises use :func:`check_measurement`: the measured value must fall in the range
a correct measurement gives (:data:`EXPECTED`), and the printed feedback compares it with the prediction.

:data:`EXERCISES` lists every exercise by tutorial.
"""

from __future__ import annotations

import sys

import numpy as np


def _attempt(fn, *args):
    try:
        got = fn(*args)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function")), None
    _returned(fn, got)
    return True, got


def _returned(fn, got) -> None:
    """A function that returns None usually lacks its ``return``: say so, rather than report a shape or a value."""
    if got is None:
        raise AssertionError(f"{getattr(fn, '__name__', 'your function')}: your function returned None "
                             "(is its last line a `return ...`?)")


def _not_solved(name: str) -> bool:
    print(f"{name}: not solved yet (it raises NotImplementedError). Replace the stub and run again.")
    return False


def check_go_to_goal(policy, episodes: int = 20, seed: int = 0) -> bool:
    """Exercise 00: a hand-written ``policy(obs) -> action`` must solve PointReach-v0 in >= 90% of episodes."""
    import gymnasium as gym

    env = gym.make("hrl_edu/PointReach-v0")
    obs, _ = env.reset(seed=seed)
    ok, action = _attempt(policy, obs)
    if not ok:
        return False
    action = np.asarray(action)
    assert action.shape == env.action_space.shape, f"the action must have shape {env.action_space.shape}; got {action.shape}"
    successes = []
    for ep in range(episodes):
        obs, _ = env.reset(seed=seed + ep)
        done = False
        while not done:
            a = np.asarray(policy(obs), dtype=np.float32)
            assert env.action_space.contains(a), f"action {a} leaves the action space [-1, 1]^2: bound it (np.clip)"
            obs, r, term, trunc, info = env.step(a)
            done = term or trunc
        successes.append(info["is_success"])
    rate = float(np.mean(successes))
    assert rate >= 0.9, f"success {rate:.2f} over {episodes} episodes; needs >= 0.9 (does the point stop at the goal?)"
    print(f"correct: success {rate:.2f} over {episodes} episodes")
    return True


def check_td_target(fn) -> bool:
    """Exercise 01: ``fn(reward, terminated, q_next, gamma)`` must equal r + gamma (1 - d) Q'."""
    rng = np.random.default_rng(0)
    r = -rng.integers(0, 2, 8).astype(np.float32)
    d = rng.integers(0, 2, 8).astype(np.float32)
    q = rng.uniform(-20, 0, 8).astype(np.float32)
    ok, got = _attempt(fn, r, d, q, 0.98)
    if not ok:
        return False
    want = r + 0.98 * (1 - d) * q
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    assert got.shape == want.shape, f"expected shape {want.shape}; got {got.shape}"
    bad = np.flatnonzero(~np.isclose(got, want, atol=1e-5))
    if len(bad):
        mistakes = {  # the usual slips, each named when the answer matches it everywhere
            "a sign error: the bootstrap is added, r + gamma (1 - d) Q'": r - 0.98 * (1 - d) * q,
            "bootstrapping after a terminal state: multiply gamma Q' by (1 - terminated)": r + 0.98 * q,
            "the terminal mask inverted: (1 - terminated), not terminated": r + 0.98 * d * q,
            "the discount left out: gamma multiplies Q'": r + (1 - d) * q,
            "the reward left out": 0.98 * (1 - d) * q,
        }
        hint = next((k for k, v in mistakes.items() if np.allclose(got, v, atol=1e-5)),
                    "y = r + gamma (1 - terminated) Q(s', a')")
        k = bad[0]
        raise AssertionError(f"wrong at rows {bad.tolist()}: e.g. r={r[k]}, terminated={d[k]}, q_next={q[k]:.3f} "
                             f"gives {want[k]:.3f}, you returned {got[k]:.3f} ({hint})")
    print("correct: r + gamma * (1 - terminated) * Q(s', a')")
    return True


def check_final_strategy(fn) -> bool:
    """Exercise 02: ``fn(idx, ep_start, ep_len, capacity)`` returns each transition's episode-final slot."""
    capacity = 10
    ep_start = np.array([8, 8, 8, 8, 2, 2, 2, 5, 5, 8])  # episode at 8 wraps: slots 8, 9, 0, 1
    ep_len = np.array([4, 4, 4, 4, 3, 3, 3, 2, 2, 4])
    idx = np.array([0, 1, 2, 3, 4, 5, 6, 7, 8, 9])
    ok, got = _attempt(fn, idx, ep_start, ep_len, capacity)
    if not ok:
        return False
    want = (ep_start + ep_len - 1) % capacity
    got = np.asarray(got).reshape(-1)
    bad = np.flatnonzero(got != want)
    assert not len(bad), (
        f"slot {idx[bad[0]]} (episode starting at {ep_start[bad[0]]}, length {ep_len[bad[0]]}): expected "
        f"{want[bad[0]]}, got {got[bad[0]]} (remember the ring wraps: take it modulo capacity)"
    )
    print("correct: the last slot of each transition's own episode, modulo the capacity")
    return True


def check_superiority(fn) -> bool:
    """Exercise 07: ``fn(a, b)`` = share of pairs (one seed of a, one of b) where a's value beats b's, ties 1/2."""
    cases = [
        ([0.5, 0.6, 0.7], [0.1, 0.2, 0.3], 1.0),  # every a above every b
        ([0.1, 0.2], [0.5, 0.6], 0.0),
        ([0.3, 0.3], [0.3, 0.3], 0.5),  # ties count half
        ([0.2, 0.8], [0.5], 0.5),
        ([0.1, 0.4, 0.9], [0.4, 0.5], 2.5 / 6),
    ]
    for a, b, want in cases:
        ok, got = _attempt(fn, np.array(a), np.array(b))
        if not ok:
            return False
        assert abs(float(got) - want) < 1e-9, (
            f"a={a}, b={b}: expected {want:.3f}, got {float(got):.3f} (compare every a with every b; a tie counts 1/2)"
        )
    print("correct: the probability that a random seed of a beats a random seed of b")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 00


def check_sparse_reward(fn) -> bool:
    """Exercise 00: ``fn(achieved, desired, threshold)`` = 0 where every coordinate is within its threshold, else -1.

    Must work on any leading shape (HER calls it on whole batches) and test each dimension on its own.
    """
    thr = np.array([0.1, 0.5])
    achieved = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [1.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
    desired = np.array([[0.05, 0.45], [0.12, 0.0], [0.0, 0.55], [1.0, 1.0], [0.09, -0.49], [0.0, 0.5]])
    want = np.array([0.0, -1.0, -1.0, 0.0, 0.0, -1.0])   # the last row sits exactly at its threshold: not reached
    try:
        got = fn(achieved, desired, thr)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    got = np.asarray(got, dtype=np.float64)
    assert got.shape == want.shape, f"one reward per row: expected shape {want.shape}, got {got.shape} (reduce over the last axis only)"
    bad = np.flatnonzero(got != want)
    if len(bad):
        k = bad[0]
        hint = ("the test is per dimension, |a_k - d_k| < thr_k for every k, not a Euclidean distance"
                if k in (0, 4) else "exactly at the threshold is not within it: |a_k - d_k| < thr_k, strictly"
                if k == 5 else "a single coordinate beyond its threshold means failure (-1)")
        raise AssertionError(f"row {k}: achieved {achieved[k]}, desired {desired[k]}, threshold {thr}: expected "
                             f"{want[k]}, got {got[k]} ({hint})")
    batch = np.random.default_rng(0).uniform(-1, 1, size=(3, 4, 2))
    got = np.asarray(fn(batch, batch + 0.2, thr))
    assert got.shape == (3, 4), f"a (3, 4, 2) batch of goals must give (3, 4) rewards; got {got.shape} (use axis=-1)"
    assert (got == -1).all(), "0.2 off in x (threshold 0.1) is a failure everywhere"
    below = np.asarray(fn(np.array([[0.1, 0.0]]), np.array([[-0.1, 0.0]]), thr), dtype=np.float64).reshape(-1)
    assert below.tolist() == [-1.0], (f"achieved [0.1, 0.0], desired [-0.1, 0.0], threshold {thr}: expected [-1.0], "
                                      f"got {below.tolist()} (the distance is |a_k - d_k|, np.abs of the difference: "
                                      "a desired goal below the achieved one is as far as one above)")
    print("correct: 0 only where every coordinate is within its threshold, on any batch shape")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 01


def check_sac_target(fn) -> bool:
    """Exercise 01: ``fn(reward, terminated, q1_next, q2_next, logp_next, alpha, gamma)`` = SAC's soft TD target.

    ``y = r + gamma (1 - d) (min(Q1', Q2') - alpha log pi(a' | s'))``.
    """
    rng = np.random.default_rng(1)
    n = 8
    r = -rng.integers(0, 2, n).astype(np.float64)
    d = np.array([0, 0, 1, 0, 0, 1, 0, 0], dtype=np.float64)
    q1, q2 = rng.uniform(-20, 0, n), rng.uniform(-20, 0, n)
    logp = rng.uniform(-3, 1, n)
    alpha, gamma = 0.2, 0.98
    try:
        got = fn(r, d, q1, q2, logp, alpha, gamma)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    want = r + gamma * (1 - d) * (np.minimum(q1, q2) - alpha * logp)
    assert got.shape == want.shape, f"expected shape {want.shape}; got {got.shape}"
    if not np.allclose(got, want, atol=1e-6):
        candidates = {
            "the max of the two critics instead of the min": r + gamma * (1 - d) * (np.maximum(q1, q2) - alpha * logp),
            "+ alpha log pi instead of - alpha log pi": r + gamma * (1 - d) * (np.minimum(q1, q2) + alpha * logp),
            "bootstrapping through terminal transitions": r + gamma * (np.minimum(q1, q2) - alpha * logp),
            "the entropy term outside the discount": r + gamma * (1 - d) * np.minimum(q1, q2) - alpha * logp,
        }
        hint = next((k for k, v in candidates.items() if np.allclose(got, v, atol=1e-6)), None)
        k = int(np.flatnonzero(~np.isclose(got, want, atol=1e-6))[0])
        raise AssertionError(f"row {k}: expected {want[k]:.4f}, got {got[k]:.4f}"
                             + (f": that is {hint}" if hint else " (min over the twin critics, minus alpha log pi, "
                                "all inside gamma (1 - terminated))"))
    print("correct: y = r + gamma (1 - d) (min_i Q_i(s', a') - alpha log pi(a'|s'))")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 02


def check_future_strategy(fn) -> bool:
    """Exercise 02: ``fn(idx, ep_start, ep_len, capacity, rng)`` returns, per slot, a uniform slot at or after it
    in its own episode (``future``, inclusive of the transition itself), wrapping around the ring."""
    capacity = 10
    # a full ring of three episodes: slots 8, 9, 0, 1 (wrapping), 2, 3, 4 and 5, 6, 7
    ep_start = np.array([8, 8, 2, 2, 2, 5, 5, 5, 8, 8])
    ep_len = np.array([4, 4, 3, 3, 3, 3, 3, 3, 4, 4])
    idx = np.repeat(np.array([8, 9, 0, 1, 2, 4, 5, 7]), 400)
    try:
        got = fn(idx, ep_start, ep_len, capacity, np.random.default_rng(0))
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    got = np.asarray(got).reshape(-1)
    assert got.shape == idx.shape, f"one goal slot per index: expected shape {idx.shape}, got {got.shape}"
    assert np.issubdtype(got.dtype, np.integer), f"slots are integers; got dtype {got.dtype}"
    offset = lambda slot, start: (slot - start) % capacity  # noqa: E731  position inside the episode
    t, t_goal = offset(idx, ep_start[idx]), offset(got, ep_start[idx])
    outside = (got < 0) | (got >= capacity) | (ep_start[np.clip(got, 0, capacity - 1)] != ep_start[idx]) | (t_goal >= ep_len[idx])
    if outside.any():
        k = int(np.flatnonzero(outside)[0])
        raise AssertionError(f"slot {idx[k]} (episode starting at {ep_start[idx[k]]}, length {ep_len[idx[k]]}) got goal slot "
                             f"{got[k]}, outside its episode (remember the ring wraps: modulo the capacity)")
    past = t_goal < t
    if past.any():
        k = int(np.flatnonzero(past)[0])
        raise AssertionError(f"slot {idx[k]} got goal slot {got[k]}, which comes *before* it in the episode: future goals "
                             "are drawn from t' >= t")
    for slot in (8, 0, 4):
        picks = set(got[idx == slot].tolist())
        start, length = ep_start[slot], ep_len[slot]
        allowed = {(start + j) % capacity for j in range(offset(slot, start), length)}
        assert picks == allowed, (f"slot {slot}: over 400 draws you returned {sorted(picks)}, but every slot of "
                                  f"{sorted(int(a) for a in allowed)} should come up (uniform on t..T-1, t itself included)")
    counts = np.bincount(got[idx == 8], minlength=capacity)[[8, 9, 0, 1]]
    assert counts.min() > 60, f"slot 8's four future slots were drawn {counts.tolist()} times in 400: not uniform"
    assert counts.max() < 130, f"slot 8's four future slots were drawn {counts.tolist()} times in 400: not uniform"
    print("correct: uniform on the transition's own future, itself included, across the ring's wrap")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 03


def check_penalty(fn) -> bool:
    """Exercise 03: ``fn(tested, missed, horizon)`` = ``(reward, terminated)`` of the subgoal-testing transition, or None."""
    from hrl_edu import hac

    cases = [(t, m) for t in (True, False) for m in (True, False)]
    try:
        got = [fn(t, m, 7) for t, m in cases]
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    want = [hac.subgoal_penalty(t, m, 7) for t, m in cases]
    for (t, m), g, w in zip(cases, got, want, strict=True):
        if w is None:
            assert g is None, f"tested={t}, missed={m}: no penalty transition is stored (return None); got {g}"
        else:
            assert g is not None and tuple(map(float, g)) == w, (
                f"tested={t}, missed={m}, horizon 7: expected (reward, terminated) = {w}, got {g} "
                "(the penalty is -H, and terminated = 1 so the target does not bootstrap)")
    print("correct: only a tested and missed subgoal is penalised, with -H and no bootstrap")
    return True


def check_bounded_critic(fn) -> bool:
    """Exercise 03: ``fn(x, horizon, q_init)`` = HAC's bounded critic output ``-H sigmoid(x + offset)``, where the
    offset makes ``x = 0`` give ``q_init``."""
    from hrl_edu import nets

    x = np.linspace(-30, 30, 13)
    try:
        got = fn(x, 10, -0.067)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    got = np.asarray(got, dtype=np.float64)
    for H, q0 in ((10, -0.067), (25, -0.067), (3, -1.0)):
        off = nets.bounded_q_offset(H, q0)
        want = -H / (1 + np.exp(-(x + off)))
        got = np.asarray(fn(x, H, q0), dtype=np.float64)
        assert got.shape == x.shape, f"one Q per input: expected shape {x.shape}, got {got.shape}"
        at0 = float(np.asarray(fn(np.zeros(1), H, q0)).reshape(-1)[0])
        assert abs(at0 - q0) < 1e-6, (f"H={H}: x = 0 must give q_init = {q0}; got {at0:.4f} (choose the offset b with "
                                      "-H sigmoid(b) = q_init, i.e. b = -log(H / (-q_init) - 1))")
        assert (got >= -H - 1e-9).all() and (got <= 1e-9).all(), f"H={H}: outputs {got.min():.2f}..{got.max():.2f} leave [-H, 0]"
        assert np.allclose(got, want, atol=1e-6), f"H={H}: differs from -H sigmoid(x + b) by up to {np.abs(got - want).max():.2e}"
    print("correct: Q = -H sigmoid(x + b) stays in [-H, 0] and starts at the optimistic q_init")
    return True


def check_hindsight_action(fn) -> bool:
    """Exercise 03: ``fn(level, action, reached, achieved_subgoal)`` = the action a hindsight-action transition stores."""
    from hrl_edu import hac

    cases = [(1, [1.0, 1.0], False, [0.2, 0.5]), (1, [1.0, 1.0], True, [0.98, 1.01]), (0, [0.3, -0.4], False, [9.0, 9.0]),
             (2, [0.5, 0.5, 0.1], False, [0.1, 0.2, 0.3])]
    for level, a, reached, ach in cases:
        try:
            got = fn(level, np.array(a), reached, np.array(ach))
        except NotImplementedError:
            return _not_solved(getattr(fn, "__name__", "your function"))
        _returned(fn, got)
        want = hac.hindsight_action(level, a, reached, ach)
        assert np.allclose(np.asarray(got, dtype=np.float64), want), (
            f"level {level}, action {a}, reached={reached}, achieved {ach}: expected {np.round(np.asarray(want, dtype=np.float64), 4).tolist()}, "
            f"got {np.round(np.asarray(got, dtype=np.float64), 4).tolist()} "
            + ("(level 0 stores what it executed)" if level == 0 else
               "(a reached subgoal is kept; a missed one is replaced by what was achieved)"))
    print("correct: the subgoal if reached, else what the level below achieved; level 0 keeps its action")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 04


def check_sim_seconds(fn) -> bool:
    """Exercise 04: ``fn(env)`` = the simulated seconds one ``env.step`` advances (physics time step x frames)."""
    import gymnasium as gym

    import hrl_edu  # noqa: F401  registers the envs

    for env_id in ("hrl_edu/PointReach-v0", "hrl_edu/AntReacher-v0", "hrl_edu/UR5Reacher-v0", "hrl_edu/CausalDependency-v0"):
        env = gym.make(env_id)
        env.reset(seed=0)
        try:
            got = fn(env)
        except NotImplementedError:
            env.close()
            return _not_solved(getattr(fn, "__name__", "your function"))
        _returned(fn, got)
        u = env.unwrapped
        t0 = float(u.data.time)
        env.step(env.action_space.sample())
        want = float(u.data.time) - t0
        env.close()
        assert got is not None and abs(float(got) - want) < 1e-9, (
            f"{env_id}: one step advances the simulation by {want:.4g} s, you returned {got} (look at "
            "env.unwrapped.model.opt.timestep and env.unwrapped.frame_skip)")
    print("correct: seconds per step = physics time step x physics steps per action")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 05


def check_normalise(fn) -> bool:
    """Exercise 05: ``fn(err, lo, hi)`` = CHAC's curiosity reward ``(e - lo)/(hi - lo) - 1``, clipped to [-1, 0];
    a zero span (``hi <= lo``: nothing seen yet) gives -1 everywhere."""
    from hrl_edu import curiosity

    err = np.array([0.1, 0.3, 0.5, 0.0, 0.9])
    try:
        got = fn(err, 0.1, 0.5)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    cases = [((err, 0.1, 0.5), "inside the range and beyond it"), ((err, 0.2, 0.2), "a zero span"),
             ((err, 0.5, 0.1), "hi < lo")]
    for args, what in cases:
        got = np.asarray(fn(*args), dtype=np.float64)
        want = curiosity.normalise(*args)
        assert got.shape == want.shape, f"{what}: expected shape {want.shape}, got {got.shape}"
        if not np.allclose(got, want):
            k = int(np.flatnonzero(~np.isclose(got, want))[0])
            raise AssertionError(f"{what}: error {args[0][k]} with lo={args[1]}, hi={args[2]}: expected {want[k]}, got {got[k]} "
                                 + ("(errors outside [lo, hi] are clipped, so r_c stays in [-1, 0])" if args[1] < args[2]
                                    else "(no span yet: no surprise signal, r_c = -1)"))
    print("correct: r_c = (e - min)/(max - min) - 1 in [-1, 0], and -1 before there is a span")
    return True


def check_frozen_minmax(fn) -> bool:
    """Exercise 05: ``fn(batches, freeze_after)`` = ``(lo, hi)`` after CHAC's rule: update the min and max with each
    batch while fewer than ``freeze_after`` errors have been seen (a batch that crosses the limit still counts),
    then freeze (``freeze_after=None``: never)."""
    from hrl_edu import curiosity

    batches = [np.array([0.8, 0.2, 0.5]), np.array([0.1, 0.9, 0.4]), np.array([2.0, 0.05]), np.array([3.0])]
    for freeze in (6, 4, 3, None, 1):
        try:
            got = fn([b.copy() for b in batches], freeze)
        except NotImplementedError:
            return _not_solved(getattr(fn, "__name__", "your function"))
        _returned(fn, got)
        ref = curiosity.RunningMinMax(freeze_after=freeze)
        for b in batches:
            ref.update(b)
        got = tuple(float(v) for v in got)
        assert np.allclose(got, (ref.lo, ref.hi)), (
            f"freeze_after={freeze}: expected (lo, hi) = ({ref.lo}, {ref.hi}), got {got} "
            "(count errors, not batches; a batch arriving once the count has reached freeze_after changes nothing)")
    print("correct: min and max follow the errors until freeze_after of them have been seen, then stay")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 06


def check_slowness(fn) -> bool:
    """Exercise 06: ``fn(z_t, z_next, z_far, margin)`` = HESS's per-sample slowness (triplet) loss, shape ``(B,)``."""
    import torch

    from hrl_edu import regularisation as reg

    g = torch.Generator().manual_seed(0)
    z_t, z_next = torch.randn(64, 2, generator=g), torch.randn(64, 2, generator=g) * 0.1
    z_far = z_t + torch.randn(64, 2, generator=g) * torch.linspace(0.1, 3, 64)[:, None]   # some inside, some beyond
    z_next = z_t + z_next
    try:
        got = fn(z_t, z_next, z_far, 1.0)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    want = reg.slowness_loss(z_t, z_next, z_far, 1.0)
    got = torch.as_tensor(got, dtype=want.dtype)
    assert got.shape == want.shape, f"one loss per sample: expected shape {tuple(want.shape)}, got {tuple(got.shape)}"
    if not torch.allclose(got, want, atol=1e-5):
        near, far = ((z_t - z_next) ** 2), ((z_t - z_far) ** 2)
        slips = {  # the usual ones, named when the answer matches one
            "the squared differences summed over the latent dimensions: average them (mean, not sum)":
                near.sum(-1) + torch.clamp(1.0 - far.sum(-1), min=0.0),
            "the far term not clamped: beyond the margin it must be 0 (clamp at 0)": near.mean(-1) + 1.0 - far.mean(-1),
            "the norm instead of the squared distance": (z_t - z_next).norm(dim=-1) + torch.clamp(1.0 - (z_t - z_far).norm(dim=-1), min=0.0),
        }
        hint = next((k for k, v in slips.items() if torch.allclose(got, v.to(got.dtype), atol=1e-5)),
                    "near term mean_k (z_t - z_next)^2, far term max(0, margin - mean_k (z_t - z_far)^2)")
        raise AssertionError(f"differs from the library by up to {float((got - want).abs().max()):.3f}: {hint}")
    print("correct: near pairs pulled in, far pairs pushed to at least the margin")
    return True


def check_anchors(fn) -> bool:
    """Exercise 06: ``fn(losses, k)`` = indices of the ``int(k N)`` lowest-loss states (the paper's anchors)."""
    from hrl_edu import regularisation as reg

    losses = np.random.default_rng(1).uniform(0, 2, 50).round(1)     # with ties
    try:
        got = fn(losses, 0.3)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    got = {int(i) for i in got}
    want = {int(i) for i in reg.select_stable(losses, 0.3, "paper")}
    assert len(got) == len(want), f"expected {len(want)} anchored states (int(k * N)), got {len(got)}"
    assert got == want, f"should be the {len(want)} lowest losses; extra {sorted(got - want)}, missing {sorted(want - got)}"
    print("correct: the k% best-fitted states")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 07


def check_auc(fn, results_dir=None) -> bool:
    """Exercise 07: ``fn(successes)`` = a run's area under the curve as the RCHAC experiment defines it; checked
    against the ``auc`` column of the shipped ``data/rchac/results.csv`` on real runs."""
    import csv

    from hrl_edu import budget, train

    root = budget.data_path("rchac") if results_dir is None else results_dir
    with open(root / "results.csv") as fh:
        rows = [r for r in csv.DictReader(fh)][:6]
    for r in rows:
        succ = np.array([m["eval_success_rate"] for m in train.read_metrics(root / r["run"])])
        try:
            got = fn(succ.copy())
        except NotImplementedError:
            return _not_solved(getattr(fn, "__name__", "your function"))
        _returned(fn, got)
        want = float(r["auc"])
        assert abs(float(got) - want) < 1e-9, (
            f"{r['run']}: its {len(succ)} evaluations {np.round(succ, 2).tolist()} have AUC {want:.4f} in results.csv; "
            f"you returned {float(got):.4f} (the experiment's AUC is the plain mean over the evaluations, in [0, 1])")
    print("correct: the mean greedy success over the evaluations, as in results.csv")
    return True


# ---------------------------------------------------------------------------------------------------------
# tutorial 08


def check_curriculum_probs(fn) -> bool:
    """Exercise 08: ``fn(difficulty, tau)`` = the paper's curriculum ``P_i = exp(-D_i/tau) / sum_j exp(-D_j/tau)``,
    stable for small tau."""
    from hrl_edu import curriculum

    cases = [(np.array([0.0, 1.5, 3.0]), 0.5), (np.array([2.0, 2.0]), 1.0), (np.array([0.1, 2.9, 1.0, 0.5]), 0.01),
             (np.array([1.0, 2.0, 3.0]), 1000.0),
             (np.array([8.0, 9.5, 9.0]), 0.01)]   # exp(-800) is 0 in float64: without the max subtracted, 0 / 0
    for D, tau in cases:
        try:
            got = fn(D.copy(), tau)
        except NotImplementedError:
            return _not_solved(getattr(fn, "__name__", "your function"))
        _returned(fn, got)
        got = np.asarray(got, dtype=np.float64)
        want = curriculum.softmax(-D, tau)
        assert got.shape == want.shape, f"one probability per sub-goal: expected shape {want.shape}, got {got.shape}"
        assert np.all(np.isfinite(got)), (f"D={D.tolist()}, tau={tau}: non-finite probabilities {got.tolist()} "
                                          "(subtract the largest score before exp: it cancels in the ratio)")
        if not np.allclose(got, want, atol=1e-9):
            hint = ("that favours the hardest sub-goal: the paper's form is exp(-D/tau)"
                    if np.allclose(got, curriculum.softmax(D, tau), atol=1e-9) else "normalise so the probabilities sum to 1")
            raise AssertionError(f"D={D.tolist()}, tau={tau}: expected {np.round(want, 4).tolist()}, got {np.round(got, 4).tolist()} ({hint})")
    print("correct: P(g_i) proportional to exp(-D_i / tau), computed stably")
    return True


def check_ng_shaping(fn) -> bool:
    """Exercise 08: ``fn(phi_s, phi_next, gamma, terminated)`` = Ng's shaping term ``gamma (1 - d) Phi(s') - Phi(s)``;
    along a trajectory its discounted sum telescopes to ``gamma^T Phi(s_T) - Phi(s_0)``."""
    from hrl_edu import shaping

    Phi = -np.abs(np.random.default_rng(2).normal(size=21)).cumsum()[::-1] / 5
    d = np.zeros(20)
    try:
        got = fn(Phi[:-1], Phi[1:], 0.95, d)
    except NotImplementedError:
        return _not_solved(getattr(fn, "__name__", "your function"))
    _returned(fn, got)
    got = np.asarray(got, dtype=np.float64)
    want = shaping.ng_shaping(Phi[:-1], Phi[1:], 0.95, d)
    assert got.shape == want.shape, f"one term per transition: expected shape {want.shape}, got {got.shape}"
    if not np.allclose(got, want):
        hint = ("that is the paper's Phi(s) - Phi(s_0), not policy-invariant" if np.allclose(got, Phi[1:] - Phi[0])
                else "F = gamma * Phi(s') - Phi(s): the discount multiplies the *next* state's potential")
        raise AssertionError(f"differs by up to {np.abs(got - want).max():.3f}: {hint}")
    disc = 0.95 ** np.arange(20)
    assert np.isclose((disc * got).sum(), 0.95**20 * Phi[-1] - Phi[0]), "the discounted sum must telescope"
    end = np.asarray(fn(np.array([-1.0]), np.array([-0.5]), 0.95, np.array([1.0])), dtype=np.float64)
    assert np.allclose(end, [1.0]), (f"at a terminal transition Phi(s') counts as 0: F = -Phi(s) = 1.0; got {end.tolist()} "
                                     "(multiply gamma Phi(s') by (1 - terminated))")
    print("correct: F = gamma (1 - d) Phi(s') - Phi(s); its discounted sum telescopes to gamma^T Phi(s_T) - Phi(s_0)")
    return True


# ---------------------------------------------------------------------------------------------------------
# predict, then measure

#: key -> (low, high, what is measured, how the range was found). A correct measurement lands in the range
#: whatever the seeds; a prediction outside it is feedback, not a failure.
EXPECTED: dict[str, tuple[float, float, str, str]] = {
    "random_reach_rate": (0.0, 0.25, "share of 50 PointReach-v0 episodes in which uniform random actions touch the goal",
                          "0.04-0.08 over 4 seeds of 50 episodes"),
    "random_button_rate": (0.0, 0.5, "share of 20 CausalDependency-v0 episodes in which uniform random actions press the button",
                           "0.05-0.30 over 4 seeds of 20 episodes"),
}


def check_measurement(key: str, measure, predict) -> bool:
    """A "predict, then measure" exercise: ``measure()`` must land in :data:`EXPECTED` ``[key]``'s range.

    ``predict()`` returns the learner's prediction, a number written down *before* measuring; the feedback
    compares the two. Either function still raising ``NotImplementedError`` is "not solved yet".
    """
    if key not in EXPECTED:
        raise ValueError(f"unknown measurement {key!r}; known: {', '.join(sorted(EXPECTED))}")
    lo, hi, what, how = EXPECTED[key]
    try:
        prediction = predict()
    except NotImplementedError:
        return _not_solved(f"{getattr(predict, '__name__', 'your prediction')} (write your prediction first)")
    _returned(predict, prediction)
    try:
        value = measure()
    except NotImplementedError:
        return _not_solved(getattr(measure, "__name__", "your measurement"))
    _returned(measure, value)
    prediction, value = float(prediction), float(value)
    assert lo <= value <= hi, (f"{what}: you measured {value:.3f}, outside [{lo}, {hi}] ({how}); check the measuring "
                               "code (number of episodes, what counts as a hit)")
    verdict = "close to it" if abs(prediction - value) <= 0.1 else "off: why?"
    print(f"correct measurement: {what} = {value:.3f} (a correct measurement lands in [{lo}, {hi}]); your prediction "
          f"{prediction:.3f} was {verdict}")
    return True


#: Every exercise, by tutorial: (checker, what it asks). The instructor guide's table is made from this.
def check_saturation(fn) -> bool:
    """Exercise 09: ``fn(preact)`` = share of pre-tanh actor outputs with ``|u| > 3`` over all rows and dimensions."""
    from hrl_edu import diagnostics

    rng = np.random.default_rng(9)
    cases = [np.array([[0.0, 3.5], [-3.01, 2.99]]), rng.normal(0, 3, (64, 8)), np.zeros((5, 2)), np.full((3, 1), -3.0)]
    for u in cases:
        ok, got = _attempt(fn, u)
        if not ok:
            return False
        want = diagnostics.saturation(u)
        assert got is not None and abs(float(got) - want) < 1e-9, (
            f"for u of shape {u.shape} expected {want:.4f}, got {got}: count |u| > 3 (strictly) over every entry, "
            "then divide by the number of entries")
    print("correct: the share of saturated actor outputs, |u| > 3 where tanh is flat")
    return True


def _t_cdf(x: float, df: float, n: int = 4000) -> float:
    """Student's t CDF: 1/2 plus the density's integral from 0 to x (Simpson's rule). The checker's own, so that it
    does not grade against the library's :func:`hrl_edu.report.t_quantile` it lets students use."""
    import math

    ax = abs(x)
    if ax == 0:
        return 0.5
    grid = np.linspace(0.0, ax, n + 1)
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    pdf = c * (1 + grid**2 / df) ** (-(df + 1) / 2)
    area = (ax / n / 3) * (pdf[0] + pdf[-1] + 4 * pdf[1:-1:2].sum() + 2 * pdf[2:-1:2].sum())
    return 0.5 + math.copysign(area, x)


def _t_ppf(p: float, df: float) -> float:
    lo, hi = 0.0, 100.0
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _t_cdf(mid, df) < p else (lo, mid)
    return (lo + hi) / 2


def _welch_verdict(a, b, level=0.95, ddof=1, df_rule="welch", z=False) -> str:
    """The verdict from Welch's interval, or from one of the usual slips (``level``, ``ddof``, pooled df, z)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    va, vb = a.var(ddof=ddof) / len(a), b.var(ddof=ddof) / len(b)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1)) if df_rule == "welch" else len(a) + len(b) - 2
    q = 1.959963984540054 if z else _t_ppf(1 - (1 - level) / 2, df)
    d, half = a.mean() - b.mean(), q * np.sqrt(va + vb)
    return "better" if d - half > 0 else "worse" if d + half < 0 else "inconclusive"


#: check_verdict's slips: (what the message says, the arguments of _welch_verdict that make it)
_VERDICT_SLIPS = [
    ("a normal quantile (z = 1.96) instead of Student's t: with few seeds t_0.975(df) is larger", {"z": True}),
    ("pooled degrees of freedom (n_a + n_b - 2) instead of Welch-Satterthwaite's", {"df_rule": "pooled"}),
    ("a 90% interval (t_0.95) instead of a 95% one (t_0.975)", {"level": 0.90}),
    ("variances with ddof=0 (divide by n) instead of ddof=1 (divide by n - 1)", {"ddof": 0}),
]


def check_verdict(fn) -> bool:
    """Exercise 09: ``fn(a, b)`` = "better" / "worse" / "inconclusive" from Welch's 95% interval of mean(a) - mean(b).

    Graded against the checker's own Welch interval (its own t quantile), on cases where each usual slip (z = 1.96,
    pooled degrees of freedom, a 90% interval, ddof=0) changes some verdict, so the message can name it. Calling
    :func:`hrl_edu.report.welch_diff_ci` (the answer) is refused."""
    from hrl_edu import report

    rng = np.random.default_rng(90)
    cases = [([0.8, 0.9, 1.0, 0.85, 0.95], [0.0, 0.1, 0.05, 0.0, 0.1]), ([0.1, 0.0, 0.05], [0.9, 0.8, 0.95]),
             ([0.5, 0.9, 0.1], [0.4, 0.6, 0.5]), (list(rng.normal(0.5, 0.2, 5)), list(rng.normal(0.45, 0.2, 5))),
             # each slip below changes at least one of these verdicts, and no two slips change the same ones
             ([0.28, 0.46, 0.53, 0.45], [0.62, 0.6, 0.63, 0.36, 0.72]), ([0.47, 0.61, 0.67], [0.38, 0.42, 0.35]),
             ([0.4, 0.14, 0.53, 0.46, 0.54], [0.67, 0.61, 0.51, 0.53]), ([0.42, 0.37, 0.4, 0.46], [0.49, 0.77, 0.81])]
    called = []
    original = report.welch_diff_ci

    def spy(*args, **kwargs):
        called.append("welch_diff_ci")
        return original(*args, **kwargs)

    report.welch_diff_ci = spy
    try:
        got = []
        for a, b in cases:
            ok, answer = _attempt(fn, a, b)
            if not ok:
                return False
            got.append(answer)
    finally:
        report.welch_diff_ci = original
    code = getattr(fn, "__code__", None)  # also a call through `from hrl_edu.report import welch_diff_ci`
    called += ["welch_diff_ci"] if "welch_diff_ci" in (*getattr(code, "co_names", ()), *getattr(code, "co_freevars", ())) else []
    assert not called, ("your function calls report.welch_diff_ci, which is the answer: compute the interval "
                        "yourself (means, variances with ddof=1, Welch-Satterthwaite df, report.t_quantile(0.975, df))")
    want = [_welch_verdict(a, b) for a, b in cases]
    if got != want:
        slip = next((what for what, kw in _VERDICT_SLIPS if got == [_welch_verdict(a, b, **kw) for a, b in cases]), None)
        k = next(i for i, (g, w) in enumerate(zip(got, want, strict=True)) if g != w)
        a, b = cases[k]
        raise AssertionError(f"a={np.round(a, 2).tolist()}, b={np.round(b, 2).tolist()}: expected {want[k]!r}, got "
                             f"{got[k]!r}" + (f": that is {slip}" if slip else
                             ". Welch: se^2 = var(a)/n_a + var(b)/n_b (ddof=1), Welch-Satterthwaite df, "
                             "half-width t_0.975(df) * se; 'inconclusive' when the interval contains 0"))
    # an alias taken before this check (`w = report.welch_diff_ci`) escapes the spy and the name test above
    assert not _reaches(fn, original, *cases[0]), ("your function calls report.welch_diff_ci (under another name), "
                                                   "which is the answer: compute the interval yourself")
    print("correct: a verdict that says 'inconclusive' whenever Welch's interval spans 0")
    return True


def _reaches(fn, target, *args) -> bool:
    """Whether ``fn(*args)`` calls ``target``, by any name or path: a profile hook sees every Python call."""
    hit = []

    def hook(frame, event, _arg):
        if event == "call" and frame.f_code is target.__code__:
            hit.append(frame.f_code)

    old = sys.getprofile()
    sys.setprofile(hook)
    try:
        fn(*args)
    except Exception:  # noqa: BLE001  (the answer already ran once above; only the calls matter here)
        pass
    finally:
        sys.setprofile(old)
    return bool(hit)


EXERCISES: dict[str, list[tuple[str, str]]] = {
    "00_setup_and_rendering": [("check_go_to_goal", "a proportional controller for PointReach"),
                               ("check_sparse_reward", "the vectorised, per-dimension sparse reward"),
                               ("check_measurement", "predict, then measure: how often random actions touch the goal")],
    "01_goal_conditioned_rl": [("check_td_target", "the one-step TD target with terminal transitions"),
                               ("check_sac_target", "SAC's soft target: twin critics and the entropy term")],
    "02_hindsight_experience_replay": [("check_final_strategy", "HER's final strategy on a ring buffer"),
                                       ("check_future_strategy", "HER's future relabelling, inclusive, across the wrap")],
    "03_hierarchical_actor_critic": [("check_penalty", "the subgoal-testing penalty"),
                                     ("check_bounded_critic", "the bounded critic -H sigmoid(x + b)"),
                                     ("check_hindsight_action", "the hindsight action")],
    "04_environment_gallery": [("check_sim_seconds", "simulated seconds per env step"),
                               ("check_measurement", "predict, then measure: how often random actions press the button")],
    "05_curiosity": [("check_normalise", "CHAC's normalisation of the prediction error"),
                     ("check_frozen_minmax", "the min and max that freeze")],
    "06_subgoal_representation": [("check_slowness", "HESS's slowness (triplet) loss"),
                                  ("check_anchors", "the paper's anchored states")],
    "07_rchac_research_question": [("check_superiority", "the probability of superiority"),
                                   ("check_auc", "a run's area under the curve")],
    "08_hsac_dcl": [("check_curriculum_probs", "the DCL softmax"),
                    ("check_ng_shaping", "Ng's shaping term and its telescoping sum")],
    "09_reading_a_failing_run": [("check_saturation", "the saturation instrument"),
                                 ("check_verdict", "a verdict from Welch's interval, inconclusive when it spans 0")],
}


# ---------------------------------------------------------------------------------------------------------
# tutorial 10: its checkers (entered in EXERCISES below them)


def _maze_probe(seed: int = 0, steps: int = 12):
    """(observations (N, D), achieved goals (N, G)) of one seeded PointMaze_UMaze-v3 reset and random steps."""
    import gymnasium as gym

    from hrl_edu.envs import robotics

    robotics.register()
    env = gym.make("PointMaze_UMaze-v3")
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    states, achieved = [obs["observation"]], [obs["achieved_goal"]]
    for _ in range(steps):
        obs, *_ = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        states.append(obs["observation"])
        achieved.append(obs["achieved_goal"])
    env.close()
    return np.array(states, dtype=np.float64), np.array(achieved, dtype=np.float64)


def check_goal_dims(fn) -> bool:
    """Exercise 10: ``fn(observations, achieved)`` (``(N, D)`` and ``(N, G)`` arrays of probed states) = the ``G``
    observation indices whose entry equals each achieved-goal coordinate at *every* probed state (an int array), or
    None when some coordinate has no such entry (AntMaze: the adapter must append the achieved goal)."""
    from hrl_edu.envs import adapter

    obs, ag = _maze_probe()
    rng = np.random.default_rng(3)
    # the goal at entries 4 and 1 of a 6-d state; entry 2 equals the goal's x at the first state only
    moved = rng.normal(size=(8, 6))
    moved_ag = moved[:, [4, 1]].copy()
    moved[0, 2] = moved_ag[0, 0]
    hidden = rng.normal(size=(8, 5))                      # AntMaze-like: the position is nowhere in the state
    hidden_ag = rng.normal(size=(8, 2))
    cases = [("PointMaze_UMaze-v3's probe", obs, ag), ("a state with the goal at entries 4 and 1", moved, moved_ag),
             ("a state without the achieved goal", hidden, hidden_ag)]
    for what, o, g in cases:
        try:
            got = fn(o.copy(), g.copy())
        except NotImplementedError:
            return _not_solved(getattr(fn, "__name__", "your function"))
        want = adapter._find_goal_dims(list(zip(o, g, strict=True)))
        if want is None:
            assert got is None, (f"{what}: no observation entry equals the achieved goal at every state, so the answer "
                                 f"is None (the adapter then appends it); you returned {got}")
            continue
        assert got is not None, f"{what}: expected the indices {want.tolist()}; you returned None"
        got = np.asarray(got).reshape(-1)
        assert got.shape == want.shape, (f"{what}: one index per goal coordinate ({want.size}); you returned "
                                         f"{got.tolist()}")
        assert np.issubdtype(got.dtype, np.integer), f"{what}: indices are integers; got dtype {got.dtype}"
        if not np.array_equal(got, want):
            k = int(np.flatnonzero(got != want)[0])
            off = np.abs(o[:, got[k]] - g[:, k]) if 0 <= got[k] < o.shape[1] else None
            hint = (f"entry {got[k]} equals goal coordinate {k} at {int((off < 1e-9).sum())} of the {len(o)} states "
                    "only: it must match at every state" if off is not None and (off < 1e-9).any()
                    else f"entry {got[k]} is not goal coordinate {k} (compare each column of the observations with "
                         "each column of the achieved goals)")
            raise AssertionError(f"{what}: expected {want.tolist()}, got {got.tolist()}: {hint}")
    print("correct: the entries equal to the achieved goal at every probed state, in goal order, or None")
    return True


def check_threshold(fn) -> bool:
    """Exercise 10: ``fn(reward, achieved)`` = the largest offset ``d`` of the goal along coordinate 0 for which
    ``reward(achieved, goal)`` (-1 missed / 0 reached) still says reached, to within 1e-6, by bisection."""
    import gymnasium as gym

    from hrl_edu.envs import GoalEnvAdapter, robotics

    robotics.register()
    maze = GoalEnvAdapter(gym.make("PointMaze_UMaze-v3"))
    ag0 = np.array([0.3, -0.2])

    def strict(thr):
        return lambda a, g, info=None: -(np.abs(np.asarray(g) - np.asarray(a)) >= thr).any(-1).astype(np.float64)

    def euclid(thr):
        return lambda a, g, info=None: -(np.linalg.norm(np.asarray(g) - np.asarray(a), axis=-1) > thr).astype(np.float64)

    cases = [("PointMaze_UMaze-v3 (adapted)", maze.compute_reward, 0.45), ("a per-coordinate 0.05", strict(0.05), 0.05),
             ("a Euclidean 2.7", euclid(2.7), 2.7), ("a per-coordinate 120.0", strict(120.0), 120.0)]
    for what, reward, want in cases:
        try:
            got = fn(reward, ag0.copy())
        except NotImplementedError:
            maze.close()
            return _not_solved(getattr(fn, "__name__", "your function"))
        if got is None:
            maze.close()
            raise AssertionError(f"{what}: your function returned None (is its last line a `return ...`?); return the "
                                 "distance as a float")
        got = float(got)
        reached = float(np.asarray(reward(ag0, ag0 + np.array([got, 0.0])))) == 0.0
        if abs(got - want) > 1e-6:
            maze.close()
            raise AssertionError(
                f"{what}: the threshold is {want}; you returned {got:.6g}, which the reward counts as "
                + ("reached, so a larger offset might be too (keep bisecting: lo = mid when mid is reached)" if reached
                   else "missed (the answer must still count as reached: hi = mid when mid is missed)")
                + ("; start the bracket wide enough to hold the threshold (e.g. hi = 1e3)" if want > 10 else ""))
    maze.close()
    print("correct: the largest offset that still counts as reached, found by bisection")
    return True


EXERCISES["10_bring_your_own_task"] = [("check_goal_dims", "which observation entries are the achieved goal"),
                                       ("check_threshold", "the success threshold, measured by bisection")]
