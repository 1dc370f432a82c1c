r"""Episode replay: a fixed-size ring buffer that remembers where each episode starts and ends.

Idea
----
An off-policy learner (DDPG, SAC, HAC's levels) trains on transitions
:math:`(s_t, a_t, r_t, s_{t+1}, d_t)` drawn uniformly from past experience. Hindsight
Experience Replay (:mod:`hrl_edu.her`) needs one thing more: for a sampled transition it must
find *other transitions of the same episode* (its future, its last step). So next to each
stored transition we keep the slot where its episode starts and the episode's length:

.. math::

    \text{ep\_start}[i] = s, \qquad \text{ep\_len}[i] = L
    \quad\Longrightarrow\quad \text{episode of slot } i = \{(s + k) \bmod C : 0 \le k < L\}

where :math:`C` is the capacity. Everything is preallocated (one numpy array of shape
``(C, *shape)`` per field), so memory is fixed whatever the length of the run.

Ring-buffer rules
-----------------
1. Transitions are written contiguously at the write head ``pos``, modulo :math:`C`
   (an episode may wrap around the end of the arrays).
2. An episode becomes *valid* (samplable) only once it has ended: through
   :meth:`EpisodeReplay.add_episode`, or :meth:`EpisodeReplay.add` followed by
   :meth:`EpisodeReplay.end_episode`. The steps of an unfinished episode are never sampled,
   since their future is not known yet.
3. When the write head overwrites *any* slot of an old episode, the *whole* old episode is
   invalidated: otherwise HER could pick a "future" goal from a slot that now holds another
   episode's data.

Because the head always overwrites the oldest data first, the valid transitions always
form one contiguous arc of the ring, from the start of the oldest surviving episode to the
end of the newest finished one. Sampling is therefore :math:`O(\text{batch})`:

.. math::

    i = (\text{head} + u) \bmod C, \qquad u \sim \mathcal{U}\{0, \dots, N_\text{valid}-1\}.

Shape contract
--------------
==========================  =========================  =====================================
field                       stored shape               meaning
==========================  =========================  =====================================
``obs``                     ``(C, obs_dim)``           :math:`s_t` (without the goal)
``achieved_goal``           ``(C, goal_dim)``          :math:`\phi(s_t)`
``desired_goal``            ``(C, goal_dim)``          :math:`g` (the episode's goal)
``action``                  ``(C, act_dim)``           :math:`a_t`
``reward``                  ``(C,)``                   :math:`r_t = r(\phi(s_{t+1}), g)`
``next_obs``                ``(C, obs_dim)``           :math:`s_{t+1}`
``next_achieved_goal``      ``(C, goal_dim)``          :math:`\phi(s_{t+1})`
``terminated``              ``(C,)``                   1.0 only for a true terminal state
``ep_start``, ``ep_len``    ``(C,)`` int64             episode bookkeeping per slot
``valid``                   ``(C,)`` bool              slot may be sampled
==========================  =========================  =====================================

:func:`goal_fields` builds that field dict. Any other set of fields works too.

Example
-------
>>> import numpy as np
>>> buf = EpisodeReplay(100, goal_fields(obs_dim=4, goal_dim=2, act_dim=2))
>>> T = 10
>>> episode = {name: np.zeros((T, *shape), np.float32) for name, shape in buf.fields.items()}
>>> buf.add_episode(episode)
>>> len(buf)
10
>>> buf.sample_indices(3, np.random.default_rng(0)).shape
(3,)
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["EpisodeReplay", "goal_fields", "GOAL_FIELD_NAMES"]

#: The fields a goal-conditioned trainer stores (see :func:`goal_fields`).
GOAL_FIELD_NAMES = (
    "obs",
    "achieved_goal",
    "desired_goal",
    "action",
    "reward",
    "next_obs",
    "next_achieved_goal",
    "terminated",
)

_STATE_VERSION = 1


def goal_fields(obs_dim: int, goal_dim: int, act_dim: int) -> dict[str, tuple[int, ...]]:
    """Field dict of a goal-conditioned transition, for :class:`EpisodeReplay`.

    Args:
        obs_dim: size of the observation *without* the goal (``obs["observation"]``).
        goal_dim: size of the goal space (``obs["achieved_goal"]``).
        act_dim: size of the action.

    Returns:
        field name -> shape: ``obs`` (obs_dim,), ``achieved_goal`` (goal_dim,), ``desired_goal`` (goal_dim,),
        ``action`` (act_dim,), ``reward`` (), ``next_obs`` (obs_dim,), ``next_achieved_goal`` (goal_dim,),
        ``terminated`` ().
    """
    dims = {"obs_dim": obs_dim, "goal_dim": goal_dim, "act_dim": act_dim}
    for name, value in dims.items():
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise ValueError(f"goal_fields: {name} must be a positive int, got {value!r}")
    o, g, a = int(obs_dim), int(goal_dim), int(act_dim)
    return {
        "obs": (o,),
        "achieved_goal": (g,),
        "desired_goal": (g,),
        "action": (a,),
        "reward": (),
        "next_obs": (o,),
        "next_achieved_goal": (g,),
        "terminated": (),
    }


def _as_shape(name: str, shape) -> tuple[int, ...]:
    if isinstance(shape, (int, np.integer)) and not isinstance(shape, bool):
        shape = (int(shape),)
    try:
        shape = tuple(int(s) for s in shape)
    except TypeError:
        raise ValueError(
            f"field {name!r}: shape must be a tuple of ints such as (3,) or () for a scalar, got {shape!r}"
        ) from None
    if any(s < 0 for s in shape):
        raise ValueError(f"field {name!r}: shape {shape} has a negative dimension")
    return shape


class EpisodeReplay:
    """Preallocated ring buffer of whole episodes, with per-slot episode bookkeeping.

    Args:
        capacity: number of transitions kept (the ring size :math:`C`).
        fields: ``{name: per-transition shape}``, e.g. :func:`goal_fields` (``()`` = scalar).
        dtypes: optional ``{name: dtype}`` overrides; every other field is ``float32``.

    Attributes:
        data: ``{name: array of shape (capacity, *shape)}``, the storage (read it, don't resize it).
        ep_start: ``(capacity,)`` int64, slot where the episode of each slot starts.
        ep_len: ``(capacity,)`` int64, length of that episode (0 for a never-finished slot).
        valid: ``(capacity,)`` bool, slots that :meth:`sample_indices` may return.
    """

    def __init__(
        self,
        capacity: int,
        fields: Mapping[str, tuple[int, ...]],
        dtypes: Mapping[str, object] | None = None,
    ):
        if isinstance(capacity, bool) or not isinstance(capacity, (int, np.integer)) or capacity < 1:
            raise ValueError(f"EpisodeReplay: capacity must be a positive int, got {capacity!r}")
        if not isinstance(fields, Mapping) or len(fields) == 0:
            raise ValueError(
                f"EpisodeReplay: fields must be a non-empty dict {{name: shape}} (e.g. goal_fields(...)), got {fields!r}"
            )
        dtypes = dict(dtypes or {})
        unknown = sorted(set(dtypes) - set(fields))
        if unknown:
            raise ValueError(
                f"EpisodeReplay: dtypes names unknown fields {unknown}; fields are {sorted(fields)}"
            )
        self.capacity = int(capacity)
        self.fields: dict[str, tuple[int, ...]] = {str(k): _as_shape(k, v) for k, v in fields.items()}
        self.dtypes: dict[str, np.dtype] = {k: np.dtype(dtypes.get(k, np.float32)) for k in self.fields}
        self.data: dict[str, np.ndarray] = {
            k: np.zeros((self.capacity, *shape), dtype=self.dtypes[k]) for k, shape in self.fields.items()
        }
        self.ep_start = np.zeros(self.capacity, dtype=np.int64)
        self.ep_len = np.zeros(self.capacity, dtype=np.int64)
        self.valid = np.zeros(self.capacity, dtype=bool)
        self._reset_counters()

    # ------------------------------------------------------------------ bookkeeping
    def _reset_counters(self) -> None:
        self.pos = 0  # write head: next slot to write
        self._head = 0  # oldest valid slot (meaningful only when _n_valid > 0)
        self._n_valid = 0  # valid slots form the arc [_head, _head + _n_valid) mod C
        self._pending_start = 0  # first slot of the unfinished episode (incremental API)
        self._pending_len = 0
        self.n_episodes = 0  # finished episodes ever stored (including overwritten ones)
        self.n_transitions = 0  # transitions ever written

    def __len__(self) -> int:
        """Number of valid (samplable) transitions."""
        return self._n_valid

    @property
    def pending_len(self) -> int:
        """Transitions added with :meth:`add` whose episode has not ended yet."""
        return self._pending_len

    @property
    def nbytes(self) -> int:
        """Bytes of preallocated storage (fixed for the life of the buffer)."""
        return (
            sum(a.nbytes for a in self.data.values())
            + self.ep_start.nbytes
            + self.ep_len.nbytes
            + self.valid.nbytes
        )

    def __repr__(self) -> str:
        return (
            f"EpisodeReplay(capacity={self.capacity}, valid={self._n_valid}, pending={self._pending_len}, "
            f"episodes_added={self.n_episodes}, fields={self.fields})"
        )

    def _invalidate_overwritten(self, slots: np.ndarray) -> None:
        """Invalidate every whole episode that owns one of ``slots`` (about to be overwritten)."""
        hit = slots[self.valid[slots]]
        if hit.size == 0:
            return
        starts, first = np.unique(self.ep_start[hit], return_index=True)
        lengths = self.ep_len[hit][first]
        # The write head always overwrites the oldest data first, so the episodes hit are the
        # oldest valid ones: the valid arc shrinks from its old end. Visit them oldest first
        # (in write order from the head) so that the arc's start ends up after the last one.
        order = np.argsort((starts - self.pos) % self.capacity, kind="stable")
        # One python iteration per overwritten *episode* (a handful), not per transition.
        for start, length in zip(starts[order].tolist(), lengths[order].tolist(), strict=True):
            self.valid[(start + np.arange(length)) % self.capacity] = False
            self._head = (start + length) % self.capacity
            self._n_valid -= length
        if self._n_valid == 0:
            self._head = self.pos

    def _finish(self, start: int, length: int) -> None:
        """Mark the episode occupying ``length`` slots from ``start`` as finished and valid."""
        slots = (start + np.arange(length)) % self.capacity
        self.ep_start[slots] = start
        self.ep_len[slots] = length
        self.valid[slots] = True
        if self._n_valid == 0:
            self._head = start
        self._n_valid += length
        self.n_episodes += 1
        self._pending_start = self.pos  # where the next incremental episode will begin

    def _check_names(self, item: Mapping, what: str) -> None:
        if not isinstance(item, Mapping):
            raise ValueError(f"{what} must be a dict {{field: array}}, got {type(item).__name__}")
        missing = [k for k in self.fields if k not in item]
        extra = [k for k in item if k not in self.fields]
        if missing or extra:
            raise ValueError(
                f"{what}: missing fields {missing}, unexpected fields {extra}; "
                f"this buffer stores exactly {list(self.fields)}"
            )

    def _check_shapes(self, item: Mapping, leading: tuple[int, ...], what: str) -> None:
        for k, shape in self.fields.items():
            got = np.shape(item[k])
            want = (*leading, *shape)
            if got != want:
                raise ValueError(f"{what}: field {k!r} has shape {got}, expected {want}")

    # ------------------------------------------------------------------ writing
    def add_episode(self, episode: Mapping[str, np.ndarray]) -> None:
        """Store a whole finished episode of ``T`` transitions (each field shaped ``(T, *shape)``).

        The episode is written contiguously from the write head, modulo the capacity; any old
        episode it touches is invalidated as a whole. Raises ``ValueError`` for a missing,
        extra or misshaped field, ``T == 0`` or ``T > capacity``.
        """
        if self._pending_len:
            raise RuntimeError(
                f"add_episode: {self._pending_len} transitions of an unfinished episode were added with add(); "
                "call end_episode() before add_episode()"
            )
        self._check_names(episode, "add_episode")
        lengths = {k: (np.shape(v)[0] if np.ndim(v) > 0 else None) for k, v in episode.items()}
        T = next(iter(lengths.values()))
        if T is None or any(n != T for n in lengths.values()):
            raise ValueError(
                f"add_episode: every field needs the same leading length T; got lengths {lengths}"
            )
        if T == 0:
            raise ValueError(
                "add_episode: the episode is empty (T=0); an episode needs at least one transition"
            )
        if T > self.capacity:
            raise ValueError(
                f"add_episode: episode length T={T} exceeds capacity={self.capacity}; "
                f"use a buffer with capacity >= {T} (ideally many episodes long)"
            )
        self._check_shapes(episode, (T,), "add_episode")
        start = self.pos
        slots = (start + np.arange(T)) % self.capacity
        self._invalidate_overwritten(slots)
        for k in self.fields:
            self.data[k][slots] = episode[k]
        self.pos = (start + T) % self.capacity
        self.n_transitions += T
        self._finish(start, T)

    def add(self, transition: Mapping[str, np.ndarray]) -> None:
        """Append one transition (each field shaped ``shape``) to the current, unfinished episode.

        The transition is not samplable until :meth:`end_episode` closes its episode.
        """
        if self._pending_len >= self.capacity:
            raise ValueError(
                f"add: the unfinished episode already holds {self._pending_len} transitions = capacity "
                f"{self.capacity}; an episode cannot be longer than the capacity (call end_episode() or "
                "use a larger buffer)"
            )
        self._check_names(transition, "add")
        self._check_shapes(transition, (), "add")
        slot = self.pos
        self._invalidate_overwritten(np.array([slot]))
        if self._pending_len == 0:
            self._pending_start = slot
        for k in self.fields:
            self.data[k][slot] = transition[k]
        self.ep_start[slot] = self._pending_start
        self.ep_len[slot] = 0  # unknown until the episode ends
        self.pos = (slot + 1) % self.capacity
        self._pending_len += 1
        self.n_transitions += 1

    def end_episode(self) -> None:
        """Close the episode built with :meth:`add`; its transitions become samplable."""
        if self._pending_len == 0:
            raise RuntimeError("end_episode: no transition was added with add() since the last episode ended")
        self._finish(self._pending_start, self._pending_len)
        self._pending_len = 0

    def clear(self) -> None:
        """Forget everything (storage is kept allocated and zeroed)."""
        for a in self.data.values():
            a.fill(0)
        self.ep_start.fill(0)
        self.ep_len.fill(0)
        self.valid.fill(False)
        self._reset_counters()

    # ------------------------------------------------------------------ reading
    def sample_indices(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` slots drawn uniformly (with replacement) from the valid transitions.

        Returns an int64 array of shape ``(n,)``. Raises ``RuntimeError`` if no episode has
        finished yet.
        """
        if not isinstance(rng, np.random.Generator):
            raise TypeError(
                f"rng must be a numpy Generator (np.random.default_rng(seed)), got {type(rng).__name__}"
            )
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"sample_indices: n must be a non-negative int, got {n!r}")
        if self._n_valid == 0:
            raise RuntimeError(
                f"EpisodeReplay holds no finished episode yet (0 valid transitions, {self._pending_len} pending "
                "in an unfinished episode): sampling needs at least one episode closed by add_episode() or "
                "end_episode(). Start updates later (e.g. after the first episode) or use shorter episodes."
            )
        return (self._head + rng.integers(0, self._n_valid, size=int(n))) % self.capacity

    def gather(self, idx: np.ndarray, names=None) -> dict[str, np.ndarray]:
        """``{name: data[name][idx]}`` for ``names`` (default: every field); copies."""
        names = list(self.fields) if names is None else list(names)
        unknown = [k for k in names if k not in self.data]
        if unknown:
            raise ValueError(f"gather: unknown fields {unknown}; this buffer stores {list(self.fields)}")
        idx = np.asarray(idx)
        # np.take along axis 0 is the same as data[k][idx], about twice as fast for 2-d fields.
        return {k: np.take(self.data[k], idx, axis=0) for k in names}

    def check_invariants(self) -> None:
        """Raise ``RuntimeError`` if the bookkeeping is inconsistent (an O(capacity) debug check).

        Checks: the valid slots are exactly the arc ``[head, head + len(self))`` of the ring, and
        every valid slot's episode is wholly valid, with the same ``ep_start``/``ep_len``.
        """
        arc = np.zeros(self.capacity, dtype=bool)
        arc[(self._head + np.arange(self._n_valid)) % self.capacity] = True
        if not np.array_equal(arc, self.valid):
            raise RuntimeError(
                f"valid mask ({int(self.valid.sum())} slots) is not the arc head={self._head}, n={self._n_valid}"
            )
        idx = np.flatnonzero(self.valid)
        s, n = self.ep_start[idx], self.ep_len[idx]
        if np.any(n < 1) or np.any(n > self.capacity):
            raise RuntimeError("a valid slot has an episode length outside [1, capacity]")
        offset = (idx - s) % self.capacity
        if np.any(offset >= n):
            raise RuntimeError("a valid slot lies outside the episode its ep_start/ep_len describe")
        if not (
            np.array_equal(self.ep_start[s], s) and np.array_equal(self.ep_len[s], n) and self.valid[s].all()
        ):
            raise RuntimeError("a valid slot's episode start slot disagrees about the episode")
        last = (s + n - 1) % self.capacity
        if not (np.array_equal(self.ep_start[last], s) and self.valid[last].all()):
            raise RuntimeError("a valid slot's episode end slot disagrees about the episode")

    # ------------------------------------------------------------------ checkpointing
    def state_dict(self, compact: bool = False) -> dict:
        """Everything needed to resume: config, storage (copied), bookkeeping and write head.

        Plain numpy arrays and python scalars, so ``torch.save`` / ``pickle`` handle it.
        The copy doubles the storage's memory for as long as the dict lives. ``compact=True``
        leaves out the never-written tail of the arrays (a fresh 1e6 buffer is mostly zeros);
        :meth:`load_state_dict` pads it back.
        """
        used = self.capacity if (not compact or self.n_transitions >= self.capacity) else self.pos
        return {
            "version": _STATE_VERSION,
            "capacity": self.capacity,
            "fields": {k: tuple(v) for k, v in self.fields.items()},
            "dtypes": {k: v.str for k, v in self.dtypes.items()},
            "used": used,
            "data": {k: v[:used].copy() for k, v in self.data.items()},
            "ep_start": self.ep_start[:used].copy(),
            "ep_len": self.ep_len[:used].copy(),
            "valid": self.valid[:used].copy(),
            "pos": self.pos,
            "head": self._head,
            "n_valid": self._n_valid,
            "pending_start": self._pending_start,
            "pending_len": self._pending_len,
            "n_episodes": self.n_episodes,
            "n_transitions": self.n_transitions,
        }

    def load_state_dict(self, state: Mapping) -> None:
        """Restore a :meth:`state_dict`; capacity, fields and dtypes must match this buffer."""
        if state.get("version") != _STATE_VERSION:
            raise ValueError(
                f"load_state_dict: state version {state.get('version')!r}, expected {_STATE_VERSION}"
            )
        theirs = (
            int(state["capacity"]),
            {k: tuple(v) for k, v in state["fields"].items()},
            dict(state["dtypes"]),
        )
        ours = (self.capacity, self.fields, {k: v.str for k, v in self.dtypes.items()})
        if theirs != ours:
            raise ValueError(
                "load_state_dict: the state was saved from a different buffer: "
                f"(capacity, fields, dtypes) = {theirs}, this buffer has {ours}; "
                "build the buffer with EpisodeReplay.from_state_dict(state) instead"
            )
        used = int(state.get("used", self.capacity))  # a compact state holds only the written prefix
        for k in self.fields:
            self.data[k][used:] = 0
            np.copyto(self.data[k][:used], state["data"][k])
        for name, fill in (("ep_start", 0), ("ep_len", 0), ("valid", False)):
            arr = getattr(self, name)
            arr[used:] = fill
            np.copyto(arr[:used], state[name])
        self.pos = int(state["pos"])
        self._head = int(state["head"])
        self._n_valid = int(state["n_valid"])
        self._pending_start = int(state["pending_start"])
        self._pending_len = int(state["pending_len"])
        self.n_episodes = int(state["n_episodes"])
        self.n_transitions = int(state["n_transitions"])

    @classmethod
    def from_state_dict(cls, state: Mapping) -> EpisodeReplay:
        """A new buffer built and filled from a :meth:`state_dict`."""
        buf = cls(int(state["capacity"]), dict(state["fields"]), dict(state["dtypes"]))
        buf.load_state_dict(state)
        return buf
