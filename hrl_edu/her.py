r"""Hindsight Experience Replay (HER) as pure functions over an :class:`~hrl_edu.replay.EpisodeReplay`.

Idea (Andrychowicz et al., 2017, "Hindsight Experience Replay", arXiv:1707.01495)
---------------------------------------------------------------------------------
With a sparse goal reward an agent that never reaches its goal :math:`g` only ever sees
:math:`r = -1` and learns nothing. But every failed episode *did* reach somewhere: had the goal
been a state the agent actually visited, the same actions would have been a success. HER
replays each transition a second time *as if* the goal had been a goal achieved later in the
same episode, and recomputes the reward for that goal. A goal-conditioned off-policy learner
(DDPG, SAC, TD3 with inputs :math:`[s, g]`) then learns from every episode, and generalises
from the achieved goals towards the desired ones.

Key equations
-------------
Goal-conditioned transition and sparse reward (Fetch / Gymnasium-Robotics convention),
with :math:`\phi` mapping a state to the goal space (``achieved_goal``):

.. math::

    r_t = r(\phi(s_{t+1}), g) = -\mathbb{1}\left[\lVert \phi(s_{t+1}) - g \rVert > \epsilon\right]
    \in \{-1, 0\}

Relabelling a transition :math:`t` of an episode :math:`s_0, \dots, s_T` with a hindsight goal
chosen at index :math:`t'` (always the *next* achieved goal of transition :math:`t'`):

.. math::

    g' = \phi(s_{t'+1}), \qquad r'_t = r(\phi(s_{t+1}), g'),

where the strategy picks :math:`t'` as

===========  ========================================================  ============================
strategy     :math:`t'`                                                function
===========  ========================================================  ============================
``future``   :math:`t' \sim \mathcal{U}\{t, \dots, T-1\}` (inclusive)  :func:`future_goal_indices`
``final``    :math:`t' = T-1`                                          :func:`final_goal_indices`
``episode``  :math:`t' \sim \mathcal{U}\{0, \dots, T-1\}`              :func:`episode_goal_indices`
===========  ========================================================  ============================

With ``future`` and :math:`t' = t` the transition itself reaches the goal, so every relabelled
set contains real successes. The paper stores :math:`k` = ``n_sampled_goal`` hindsight copies
per real transition; relabelling at *sample time* (as SB3 and OpenAI baselines' HER do)
gets the same 1 : k mix in expectation by relabelling a fraction

.. math::

    \rho_\text{her} = 1 - \frac{1}{k + 1} \qquad (k = 4 \Rightarrow \rho = 0.8)

of every minibatch. Here, as in SB3's ``HerReplayBuffer``, the first
:math:`\lfloor \rho B \rfloor` rows of a batch of :math:`B` i.i.d. samples are relabelled.

Pseudocode (sample-time HER, what :func:`sample_her_batch` does)
-----------------------------------------------------------------
1. Draw :math:`B` transitions :math:`i_1, \dots, i_B` uniformly from the finished episodes.
2. Mark the first :math:`\lfloor \rho B \rfloor` of them for relabelling (``her_mask``).
3. For each marked :math:`i` (transition :math:`t` of its episode) pick :math:`t'` with the strategy.
4. Set :math:`g_i \leftarrow \phi(s_{t'+1})` (``next_achieved_goal`` of :math:`t'`).
5. Recompute :math:`r_i = r(\phi(s_{t+1}), g_i)` for all marked rows in **one vectorised call**.
6. Keep ``terminated`` (or, if the task ends on success, set it to :math:`[r_i = 0]`).
7. Return :math:`(s, g, a, r, s', \text{terminated})` to the learner.

HAC's hindsight goals (Levy et al., 2019) differ: at the end of an attempt it picks the last
transition plus uniform indices and relabels *every* transition of the attempt with each
goal, including transitions after the goal index; see :func:`hac_goal_indices` and
:func:`hac_relabel_episode`.

The reward function
-------------------
Every function here takes ``reward_fn(achieved_goal, desired_goal, info)`` that is
**vectorised over leading axes**: inputs ``(..., goal_dim)`` → rewards ``(...)``, exactly like
``GoalEnv.compute_reward`` of Gymnasium-Robotics. A per-row function (``np.linalg.norm(a - d)``
without ``axis=-1``) silently returns one number for the whole batch; call
:func:`check_vectorised_reward` once when you build a trainer.

>>> import numpy as np
>>> def reward_fn(achieved, desired, info=None):
...     return -(np.abs(achieved - desired).max(-1) > 0.5).astype(np.float32)
>>> check_vectorised_reward(reward_fn, goal_dim=2)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from hrl_edu.replay import EpisodeReplay

__all__ = [
    "STRATEGIES",
    "check_vectorised_reward",
    "episode_goal_indices",
    "final_goal_indices",
    "future_goal_indices",
    "get_strategy",
    "hac_goal_indices",
    "hac_relabel_episode",
    "her_ratio",
    "relabel",
    "sample_her_batch",
]

RewardFn = Callable[[np.ndarray, np.ndarray, object], np.ndarray]


# ---------------------------------------------------------------------------------- goal choice
def _episode_of(idx, ep_start, ep_len, capacity):
    """(start slot, length, offset of idx inside its episode) for every index, vectorised."""
    idx = np.asarray(idx, dtype=np.int64)
    start = ep_start[idx]
    length = ep_len[idx]
    if np.any(length < 1):
        bad = idx[length < 1][:5].tolist()
        raise ValueError(
            f"slots {bad} belong to no finished episode (ep_len == 0); sample indices with "
            "EpisodeReplay.sample_indices, which returns valid slots only"
        )
    offset = (idx - start) % capacity  # t: position of the transition inside its episode
    return start, length, offset


def future_goal_indices(idx, ep_start, ep_len, capacity, rng):
    r"""For each slot, a slot of the same episode at or after it: :math:`t' \sim \mathcal{U}\{t, \dots, T-1\}`.

    Args:
        idx: ``(n,)`` slots of the transitions to relabel.
        ep_start, ep_len: the buffer's per-slot ``(capacity,)`` arrays (``buf.ep_start``, ``buf.ep_len``).
        capacity: ring size, for the wrap-around.
        rng: ``np.random.Generator``.

    Returns:
        ``(n,)`` int64 slots :math:`(s + t') \bmod C`. Inclusive of :math:`t` itself.
    """
    start, length, offset = _episode_of(idx, ep_start, ep_len, capacity)
    t_goal = rng.integers(offset, length)  # uniform on [t, T-1]: high is exclusive
    return (start + t_goal) % capacity


def final_goal_indices(idx, ep_start, ep_len, capacity, rng=None):
    r"""For each slot, the last slot of its episode: :math:`t' = T-1` (``rng`` unused)."""
    start, length, _ = _episode_of(idx, ep_start, ep_len, capacity)
    return (start + length - 1) % capacity


def episode_goal_indices(idx, ep_start, ep_len, capacity, rng):
    r"""For each slot, a uniform slot of its episode: :math:`t' \sim \mathcal{U}\{0, \dots, T-1\}`."""
    start, length, _ = _episode_of(idx, ep_start, ep_len, capacity)
    return (start + rng.integers(0, length)) % capacity


#: Goal-selection strategies by name (all share one signature; pass a callable to add your own).
STRATEGIES: dict[str, Callable] = {
    "future": future_goal_indices,
    "final": final_goal_indices,
    "episode": episode_goal_indices,
}


def get_strategy(strategy) -> Callable:
    """The goal-index function for a strategy name (or a callable, returned as is)."""
    if callable(strategy):
        return strategy
    if strategy not in STRATEGIES:
        raise ValueError(f"unknown HER strategy {strategy!r}; allowed: {sorted(STRATEGIES)} or a callable")
    return STRATEGIES[strategy]


def her_ratio(n_sampled_goal: int) -> float:
    r"""Fraction of a batch that is relabelled: :math:`1 - 1/(k+1)` (k=4 → 0.8, k=0 → 0)."""
    if (
        isinstance(n_sampled_goal, bool)
        or not isinstance(n_sampled_goal, (int, np.integer))
        or n_sampled_goal < 0
    ):
        raise ValueError(f"n_sampled_goal must be a non-negative int, got {n_sampled_goal!r}")
    return 1.0 - 1.0 / (int(n_sampled_goal) + 1)


# ---------------------------------------------------------------------------------- relabelling
def _select_rows(info, mask: np.ndarray, n: int):
    """Restrict ``info`` to the relabelled rows: None, a length-n array, or a dict of them."""
    if info is None:
        return None
    if isinstance(info, Mapping):
        return {k: (np.asarray(v)[mask] if np.ndim(v) > 0 and len(v) == n else v) for k, v in info.items()}
    if isinstance(info, np.ndarray) and info.ndim > 0 and len(info) == n:
        return info[mask]
    if isinstance(info, (list, tuple)) and len(info) == n:  # e.g. a list of per-step info dicts
        return [item for item, keep in zip(info, mask.tolist(), strict=True) if keep]
    return info


def _call_reward(reward_fn, achieved, desired, info, where: str) -> np.ndarray:
    reward = np.asarray(reward_fn(achieved, desired, info))
    want = achieved.shape[:-1]
    if reward.shape != want:
        raise ValueError(
            f"{where}: reward_fn returned shape {reward.shape} for goals of shape {achieved.shape}; "
            f"expected {want}. compute_reward must be vectorised over leading axes (reduce with axis=-1); "
            "see check_vectorised_reward"
        )
    return reward.astype(np.float32, copy=False)


def relabel(
    batch: Mapping[str, np.ndarray],
    goal_source: np.ndarray,
    her_mask: np.ndarray,
    reward_fn: RewardFn,
    info=None,
    terminate_on_success: bool = False,
    success_reward: float = 0.0,
    goal_key: str = "desired_goal",
) -> dict[str, np.ndarray]:
    r"""Replace the goal of the rows in ``her_mask`` and recompute their rewards (pure).

    Args:
        batch: rows of transitions with at least ``goal_key``, ``next_achieved_goal``,
            ``reward`` and ``terminated`` (e.g. ``EpisodeReplay.gather(idx)``).
        goal_source: new goals, either ``(n, goal_dim)`` aligned with the batch (only the masked
            rows are read) or ``(m, goal_dim)`` for the ``m = her_mask.sum()`` masked rows in order.
        her_mask: ``(n,)`` bool, rows to relabel.
        reward_fn: vectorised ``reward_fn(achieved_goal, desired_goal, info) -> (m,)``.
        info: forwarded to ``reward_fn``; a length-n array, or a dict of length-n arrays, is
            restricted to the masked rows first.
        terminate_on_success: if the task *ends on success*, set ``terminated`` of relabelled
            rows to :math:`[r' = \text{success\_reward}]`. Otherwise keep the stored flag.
        success_reward: reward value that means "goal reached" (0 for the -1/0 sparse reward).
        goal_key: name of the goal column (``"desired_goal"`` for buffer rows, ``"goal"`` for learner batches).

    Returns:
        A new dict: ``goal_key``, ``reward`` and ``terminated`` are new arrays; the other
        columns are the caller's arrays (not copied). For every masked row :math:`i`:

        .. math:: g_i \leftarrow g'_i, \qquad r_i \leftarrow r(\phi(s_{t+1})_i, g'_i)

    With ``terminate_on_success=True`` a relabelled row that was stored as terminated for a
    reason other than success (say, the robot fell) loses that flag: only use it when success
    is the only way the task terminates.
    """
    for key in (goal_key, "next_achieved_goal", "reward", "terminated"):
        if key not in batch:
            raise ValueError(f"relabel: batch has no {key!r} column; it has {sorted(batch)}")
    goals = np.asarray(batch[goal_key])
    n = goals.shape[0]
    mask = np.asarray(her_mask)
    if mask.dtype != bool or mask.shape != (n,):
        raise ValueError(
            f"relabel: her_mask must be a bool array of shape ({n},), got {mask.dtype} {mask.shape}"
        )
    m = int(mask.sum())
    goal_source = np.asarray(goal_source)
    if goal_source.shape[1:] != goals.shape[1:] or goal_source.shape[0] not in (n, m):
        raise ValueError(
            f"relabel: goal_source has shape {goal_source.shape}; expected ({n}, *{goals.shape[1:]}) "
            f"(aligned rows) or ({m}, *{goals.shape[1:]}) (the masked rows)"
        )
    new_goal = goals.copy()
    reward = np.array(batch["reward"], copy=True)
    terminated = np.array(batch["terminated"], copy=True)
    if m:
        rows = np.flatnonzero(mask)  # integer rows: cheaper than repeating the boolean mask
        new_goal[rows] = goal_source if goal_source.shape[0] == m else np.take(goal_source, rows, axis=0)
        # ONE vectorised call for every relabelled row. The reward of transition t is a
        # function of where the agent ARRIVED, phi(s_{t+1}) = next_achieved_goal, never of
        # where it started: r_t = r(phi(s_{t+1}), g).
        achieved = np.take(np.asarray(batch["next_achieved_goal"]), rows, axis=0)
        desired = np.take(new_goal, rows, axis=0)
        new_reward = _call_reward(reward_fn, achieved, desired, _select_rows(info, mask, n), "relabel")
        reward[rows] = new_reward
        # CRITICAL: `terminated` means "the MDP ended, do not bootstrap", i.e. a true terminal
        # state. Running out of time (truncation) is NOT terminal, so we never derive
        # terminated from "this was the last transition of its episode" (the `final` strategy
        # picks exactly that transition's goal). A time-limit end marked terminal teaches the
        # critic that the world stops at step T, which a goal-conditioned value cannot know.
        # Only success under the new goal (terminate_on_success) or the stored flag count.
        if terminate_on_success:
            terminated[rows] = new_reward == success_reward
    out = dict(batch)
    out[goal_key] = new_goal
    out["reward"] = reward
    out["terminated"] = terminated
    return out


def sample_her_batch(
    buffer: EpisodeReplay,
    batch_size: int,
    reward_fn: RewardFn | None,
    rng: np.random.Generator,
    strategy="future",
    n_sampled_goal: int = 4,
    terminate_on_success: bool = False,
    keep: tuple[str, ...] = (),
) -> dict[str, np.ndarray]:
    r"""Sample a learner batch from ``buffer`` with a fraction :math:`1 - 1/(k+1)` relabelled.

    Args:
        buffer: an :class:`~hrl_edu.replay.EpisodeReplay` holding :func:`~hrl_edu.replay.goal_fields`.
        batch_size: rows :math:`B`.
        reward_fn: vectorised ``reward_fn(achieved_goal, desired_goal, info)`` (unused when k = 0).
        rng: ``np.random.Generator`` (all randomness comes from it).
        strategy: ``"future"`` (default), ``"final"``, ``"episode"`` or a callable with the
            signature of :func:`future_goal_indices`.
        n_sampled_goal: :math:`k`; 0 turns HER off (the batch is exactly what was stored).
        terminate_on_success: see :func:`relabel`.
        keep: more buffer fields to return as they are stored (e.g. ``("achieved_goal", "next_achieved_goal")``
            for a shaping term computed against the batch's goals).

    Returns:
        ================  =====================  ==============================================
        key               shape, dtype           content
        ================  =====================  ==============================================
        ``obs``           ``(B, obs_dim)`` f32   :math:`s_t`
        ``goal``          ``(B, goal_dim)`` f32  desired goal, or the hindsight goal if ``her_mask``
        ``action``        ``(B, act_dim)`` f32   :math:`a_t`
        ``reward``        ``(B,)`` f32           stored, or recomputed for the new goal
        ``next_obs``      ``(B, obs_dim)`` f32   :math:`s_{t+1}`
        ``terminated``    ``(B,)`` f32           1.0 = true terminal (never a time limit)
        ``her_mask``      ``(B,)`` bool          rows that were relabelled (the first ones)
        ================  =====================  ==============================================
    """
    strategy_fn = get_strategy(strategy)  # fail on a bad name before touching the buffer
    rho = her_ratio(n_sampled_goal)
    if isinstance(batch_size, bool) or not isinstance(batch_size, (int, np.integer)) or batch_size < 1:
        raise ValueError(f"sample_her_batch: batch_size must be a positive int, got {batch_size!r}")
    names = ["obs", "desired_goal", "action", "reward", "next_obs", "terminated"]
    names += [k for k in keep if k not in names]
    n_her = int(rho * batch_size)
    if n_her:
        if "next_achieved_goal" not in names:
            names.append("next_achieved_goal")
        if reward_fn is None:
            raise ValueError(
                "sample_her_batch: reward_fn is None but n_sampled_goal > 0 needs it to recompute rewards"
            )
    missing = [k for k in names if k not in buffer.fields]
    if missing:
        raise ValueError(
            f"sample_her_batch: buffer lacks fields {missing}; build it with "
            "EpisodeReplay(capacity, goal_fields(obs_dim, goal_dim, act_dim))"
        )

    idx = buffer.sample_indices(batch_size, rng)
    rows = buffer.gather(idx, names)
    her_mask = np.zeros(batch_size, dtype=bool)
    her_mask[:n_her] = True  # rows are i.i.d., so relabelling the first ones is unbiased (as SB3)
    if n_her:
        goal_idx = strategy_fn(idx[:n_her], buffer.ep_start, buffer.ep_len, buffer.capacity, rng)
        # CRITICAL: the hindsight goal is the NEXT achieved goal phi(s_{t'+1}) of transition t',
        # not phi(s_{t'}). With `future` (t' may equal t) this makes the relabelled transition a
        # guaranteed success when t' = t (the agent did reach phi(s_{t+1})), and `final` uses
        # the true last state of the episode, s_T, which no stored `achieved_goal` holds.
        new_goals = np.take(buffer.data["next_achieved_goal"], goal_idx, axis=0)
        rows = relabel(rows, new_goals, her_mask, reward_fn, terminate_on_success=terminate_on_success)

    f32 = np.float32
    return {
        "obs": rows["obs"].astype(f32, copy=False),
        "goal": rows["desired_goal"].astype(f32, copy=False),
        "action": rows["action"].astype(f32, copy=False),
        "reward": rows["reward"].astype(f32, copy=False),
        "next_obs": rows["next_obs"].astype(f32, copy=False),
        "terminated": rows["terminated"].astype(f32, copy=False),
        "her_mask": her_mask,
        **{k: rows[k] for k in keep},
    }


# ---------------------------------------------------------------------------------- HAC
def hac_goal_indices(ep_len: int, rng: np.random.Generator, n_goals: int = 2) -> np.ndarray:
    r"""HAC's hindsight-goal indices for an attempt of ``ep_len`` transitions.

    ``n_goals - 1`` indices uniform on :math:`\{0, \dots, T-1\}` plus the last one, :math:`T-1`
    (HAC's ``num_replay_goals = 2``: one uniform index and the final transition). Sorted,
    int64, shape ``(n_goals,)``; repeats are possible.
    """
    if isinstance(ep_len, bool) or not isinstance(ep_len, (int, np.integer)) or ep_len < 1:
        raise ValueError(f"hac_goal_indices: ep_len must be a positive int, got {ep_len!r}")
    if isinstance(n_goals, bool) or not isinstance(n_goals, (int, np.integer)) or n_goals < 1:
        raise ValueError(f"hac_goal_indices: n_goals must be a positive int, got {n_goals!r}")
    idx = np.empty(int(n_goals), dtype=np.int64)
    idx[:-1] = rng.integers(0, ep_len, size=int(n_goals) - 1)
    idx[-1] = ep_len - 1
    return np.sort(idx)


def hac_relabel_episode(
    episode: Mapping[str, np.ndarray],
    goal_indices,
    reward_fn: RewardFn,
    success_reward: float = 0.0,
    goal_key: str = "desired_goal",
) -> list[dict[str, np.ndarray]]:
    r"""HAC hindsight-goal transitions: every transition of the attempt, once per chosen goal (pure).

    For each goal index :math:`j` the goal is :math:`g' = \phi(s_{j+1})` (``next_achieved_goal[j]``)
    and *every* transition :math:`t = 0..T-1` (also :math:`t > j`) gets

    .. math:: r'_t = r(\phi(s_{t+1}), g') \in \{-1, 0\}, \qquad \text{terminated}_t = [r'_t = 0].

    Args:
        episode: ``{field: (T, *shape)}`` with at least ``next_achieved_goal``.
        goal_indices: indices into the attempt, e.g. :func:`hac_goal_indices`.
        reward_fn: vectorised reward; called once for all goals × transitions.
        success_reward: reward meaning "reached" (terminated where the reward equals it).
        goal_key: column that receives the new goal.

    Returns:
        One episode dict per goal (copies, same fields plus ``goal_key``, ``reward`` and
        ``terminated`` as float32), ready for ``EpisodeReplay.add_episode``.
    """
    if "next_achieved_goal" not in episode:
        raise ValueError(
            f"hac_relabel_episode: episode has no 'next_achieved_goal'; it has {sorted(episode)}"
        )
    next_ag = np.asarray(episode["next_achieved_goal"])
    T = next_ag.shape[0]
    gi = np.asarray(goal_indices, dtype=np.int64).reshape(-1)
    if gi.size == 0 or gi.min() < 0 or gi.max() >= T:
        raise ValueError(
            f"hac_relabel_episode: goal_indices {gi.tolist()} must be non-empty and in [0, {T - 1}]"
        )
    G = gi.size
    goals = next_ag[gi]  # (G, goal_dim): the state reached by transition j, see sample_her_batch
    achieved = np.broadcast_to(next_ag, (G, *next_ag.shape)).reshape(G * T, -1)
    desired = np.repeat(goals, T, axis=0)  # (G*T, goal_dim), goal-major
    reward = _call_reward(reward_fn, achieved, desired, None, "hac_relabel_episode").reshape(G, T)
    # HAC: done = reached. Here done IS a terminal (the level's goal is met, no bootstrapping).
    terminated = (reward == success_reward).astype(np.float32)
    out = []
    for g in range(G):
        ep = {k: np.array(v, copy=True) for k, v in episode.items()}
        ep[goal_key] = np.repeat(goals[g : g + 1], T, axis=0).astype(np.float32)
        ep["reward"] = reward[g].copy()
        ep["terminated"] = terminated[g].copy()
        out.append(ep)
    return out


# ---------------------------------------------------------------------------------- checks
def check_vectorised_reward(reward_fn: RewardFn, goal_dim: int, info=None) -> None:
    """Raise if ``reward_fn`` is not vectorised over leading axes (SB3 issue #1337).

    Calls ``reward_fn`` on goals of shape ``(n, goal_dim)`` and ``(2, m, goal_dim)`` (``n, m != goal_dim``,
    so that reducing the wrong axis is caught) and checks that the rewards have shape ``(n,)``
    and ``(2, m)``, and that each call agrees row by row with the same goals flattened.

    Raises:
        TypeError: ``reward_fn`` raised on batched input.
        ValueError: wrong output shape (named in the message), or rows that depend on each other.
    """
    if isinstance(goal_dim, bool) or not isinstance(goal_dim, (int, np.integer)) or goal_dim < 1:
        raise ValueError(f"check_vectorised_reward: goal_dim must be a positive int, got {goal_dim!r}")
    rng = np.random.default_rng(0)
    # Leading sizes differ from goal_dim, so that reducing the wrong axis changes the shape.
    n = 7 if goal_dim != 7 else 5
    m = 3 if goal_dim != 3 else 4
    for lead in ((n,), (2, m)):
        achieved = rng.uniform(-1.0, 1.0, size=(*lead, goal_dim)).astype(np.float32)
        desired = achieved + rng.uniform(-1.0, 1.0, size=achieved.shape).astype(np.float32)
        desired.reshape(-1, goal_dim)[::2] = achieved.reshape(-1, goal_dim)[::2]  # half the rows: reached
        try:
            reward = np.asarray(reward_fn(achieved, desired, info))
        except Exception as exc:  # any failure on a batch is the user error we report
            raise TypeError(
                f"reward_fn(achieved_goal, desired_goal, info) failed on a batch of goals of shape "
                f"{achieved.shape}; it must accept batches (..., goal_dim). The error was "
                f"{type(exc).__name__}: {exc}"
            ) from exc
        if reward.shape != lead:
            raise ValueError(
                f"reward_fn is not vectorised: goals of shape {achieved.shape} gave rewards of shape "
                f"{reward.shape}, expected {lead}. Reduce over the goal axis only, e.g. "
                "np.linalg.norm(a - d, axis=-1) (SB3 issue #1337)"
            )
        # Same goals, flattened to (N, goal_dim), and only its first 3 rows: same rewards per row?
        a2, d2 = achieved.reshape(-1, goal_dim), desired.reshape(-1, goal_dim)
        for k in (a2.shape[0], 3):
            part = np.asarray(reward_fn(a2[:k], d2[:k], info))
            if part.shape != (k,) or not np.allclose(part, reward.reshape(-1)[:k], equal_nan=True):
                raise ValueError(
                    f"reward_fn gives rows {list(range(k))} of a batch shaped {achieved.shape} other rewards "
                    f"when called on those rows alone as shape {(k, goal_dim)} (got shape {part.shape}): "
                    "each row's reward must depend on that row only"
                )
