r"""Stable subgoal representations (HESS: Li et al., 2021/2022), the pieces as pure functions.

Instead of a hand-designed subgoal space, learn :math:`\phi: s \mapsto z \in \mathbb{R}^d` (d = 2) in which the
top level proposes subgoals and the level below is rewarded for reaching them. Three ideas keep it useful:

**1. Slowness (triplet) loss.** States one step apart map close; states :math:`c` steps apart at least a margin apart
(the margin on the dimension-averaged squared distance, as in HESS's code):

.. math::

    L_\text{slow} = \underbrace{\overline{(\phi(s_t) - \phi(s_{t+1}))^2}}_{\text{near: pull}}
                   + \max\!\big(0,\; m - \overline{(\phi(s_t) - \phi(s_{t+c}))^2}\big).

**2. Stability regulariser.** The representation must not drift where it already fits: for the :math:`k\%`
best-fitted states (lowest triplet loss) penalise moving away from the previous :math:`\phi_\text{old}`:

.. math::

    L = L_\text{slow} + \lambda(e) \cdot \operatorname{mean}_{s \in S_k} \overline{(\phi(s) - \phi_\text{old}(s))^2} ,
    \qquad \lambda(e) = \begin{cases} f\,\lambda & e \le E \\ \lambda & e > E \end{cases}

with the squared difference *averaged* over the latent dimensions (HESS's code; ``stable_reduce="sum"`` sums them,
d times larger) and HESS's schedule: :math:`\lambda = 0.1` after episode :math:`E = 500` and
:math:`f\lambda = 0.001` before it (``stable_coeff``, ``stable_early_factor``, ``stable_switch``;
``stable_coeff=0`` switches the term off altogether).

``stable_selection="paper"`` takes the k% *lowest*-loss states (the paper's "best fitted"); ``"code"`` takes
``argsort(p)[int(kN):]`` as HESS's released code does, i.e. everything *except* the k% best fitted. docs/reference.md section 4
flags this discrepancy; both are here and a tutorial can compare them.

**3. Prioritised sampling.** Each stored state keeps its last triplet loss :math:`p` (initially 1); triplets are
drawn from the highest-:math:`p` half (``hi_ratio``), so training focuses where :math:`\phi` fits worst.
:func:`prioritised_indices` says it in one line (a stable sort of every priority at every draw); the update draws
from :class:`TopShare` instead, which keeps the same order under the 100 changes a step makes, so it draws exactly
the same indices (tested) without sorting up to 200,000 priorities 50,000 times a round.

**Active subgoal choice.** Count-based *novelty* of latent cells (a grid of cell size 3 over z) and a *potential*
per cell (how close past subgoals from there got, accumulated): among candidate states within ``radius`` of the
current latent state, pick the one minimising ``novelty + potential_weight * potential`` and push it a further
``delta`` along the direction from the current state. HESS's novelty is a *future* count: along the states where
the high level decides, :math:`N_t = n(z_t) + 0.99\,N_{t+1}` (:func:`future_counts`), averaged per cell, so a
cell is novel when little was visited *after* it, not only in it. HESS's potential is keyed by the cell of the
*chosen* subgoal and updated after *active* choices only. It is used with probability

.. math::

    p_\text{active} = \frac{e^{1-x}}{e^{1-x} + e^{x}}, \qquad x = 10 \cdot \text{train success rate}.

The update interval ``I`` (episodes between representation updates) is a field: 100 by default, 50-150 sensible.
"""

from __future__ import annotations

import copy
from collections import defaultdict
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from hrl_edu.nets import adam, mlp

SELECTIONS = ("paper", "code")
#: fewer triplet anchors than this: re-sorting is as cheap as the sorted pool (benchmarks/bench_phi_pool.py)
SORTED_POOL_MIN = 10_000


# ------------------------------------------------------------------------------------- the losses


def slowness_loss(z_t: torch.Tensor, z_next: torch.Tensor, z_far: torch.Tensor, margin: float = 1.0) -> torch.Tensor:
    """Per-sample triplet loss (B,): near pairs pulled together, c-apart pairs pushed to at least ``margin``."""
    near = ((z_t - z_next) ** 2).mean(-1)
    far = torch.clamp(margin - ((z_t - z_far) ** 2).mean(-1), min=0.0)
    return near + far


REDUCTIONS = ("mean", "sum")


def stability_loss(z: torch.Tensor, z_old: torch.Tensor, weight: float, reduce: str = "mean") -> torch.Tensor:
    """:math:`\\lambda \\cdot` the mean over rows of the squared drift :math:`(z - z_\\text{old})^2`, averaged
    over the latent dimensions (``reduce="mean"``, HESS's code) or summed over them (``"sum"``)."""
    if reduce not in REDUCTIONS:
        raise ValueError(f"stable_reduce {reduce!r} unknown; allowed: {', '.join(REDUCTIONS)}")
    if z.shape[0] == 0:
        return z.sum() * 0.0
    sq = (z - z_old) ** 2
    return weight * (sq.mean(-1) if reduce == "mean" else sq.sum(-1)).mean()


def stability_weight(episode: int | None, coeff: float, early_factor: float = 0.01, switch: int = 500) -> float:
    """HESS's schedule of lambda: ``early_factor * coeff`` up to episode ``switch``, ``coeff`` after it.

    HESS: 0.001 rising to 0.1 after episode 500 (coeff 0.1, factor 0.01). ``episode=None`` gives ``coeff``."""
    if episode is None or episode > switch:
        return float(coeff)
    return float(early_factor * coeff)


def select_stable(losses, k: float = 0.3, mode: str = "paper") -> np.ndarray:
    """Indices of the states the stability term anchors (see the module docstring for the two modes)."""
    if mode not in SELECTIONS:
        raise ValueError(f"stable_selection {mode!r} unknown; allowed: {', '.join(SELECTIONS)}")
    if not 0.0 <= k <= 1.0:
        raise ValueError(f"k must be a fraction in [0, 1]; got {k}")
    order = np.argsort(np.asarray(losses), kind="stable")
    cut = int(k * len(order))
    return order[:cut] if mode == "paper" else order[cut:]


def prioritised_indices(priorities, n: int, rng: np.random.Generator, hi_ratio: float = 0.5) -> np.ndarray:
    """``n`` indices drawn uniformly from the ``hi_ratio`` share of entries with the highest priority."""
    p = np.asarray(priorities)
    if p.size == 0:
        raise ValueError("no states to sample from")
    top = max(1, int(np.ceil(hi_ratio * p.size)))
    pool = np.argsort(-p, kind="stable")[:top]
    return pool[rng.integers(0, pool.size, n)]


class TopShare:
    """The pool :func:`prioritised_indices` draws from, kept sorted as priorities change.

    ``members`` (increasing indices into ``priorities``) are the candidates. The pool is the ``hi_ratio`` share of
    them with the highest priority, in the order of a stable sort of the negated priorities (ties by index), so
    ``draw`` returns exactly ``members[prioritised_indices(priorities[members], n, rng, hi_ratio)]`` for the same
    ``rng``. ``update`` re-files only the changed entries (a search, a delete and an insert in one sorted array),
    where a fresh sort of every priority at every draw costs O(N log N).

    Priorities must be finite and >= 0 (triplet losses are). Each entry is filed under the complex number
    ``-p + 1j * index``: NumPy orders complex numbers by real part, then imaginary part, which is exactly the
    stable sort's order (larger ``p`` first, ties by index; indices below 2**53 are exact in a float).
    """

    def __init__(self, priorities, members, hi_ratio: float = 0.5):
        self.members = np.asarray(members, dtype=np.int64)
        if self.members.size == 0:
            raise ValueError("no states to sample from")
        values = self._checked(np.asarray(priorities, dtype=np.float64)[self.members])
        self.value = np.full(int(self.members.max()) + 1, np.nan)   # NaN: not a candidate
        self.value[self.members] = values                            # (-0.0 and 0.0 compare equal: ties by index)
        self.order = np.sort(self._keys(self.members, self.value[self.members]))
        self.top = max(1, int(np.ceil(hi_ratio * self.members.size)))

    @staticmethod
    def accepts(values) -> bool:
        """Whether priorities can be filed here: all finite and >= 0."""
        values = np.asarray(values, dtype=np.float64)
        return bool(np.isfinite(values).all() and (values >= 0).all())

    @classmethod
    def _checked(cls, values: np.ndarray) -> np.ndarray:
        if not cls.accepts(values):
            bad = values[~(np.isfinite(values) & (values >= 0))][:3]
            raise ValueError(f"TopShare needs finite priorities >= 0 (triplet losses); got {bad}; "
                             "use prioritised_indices")
        return values

    @staticmethod
    def _keys(indices, values) -> np.ndarray:
        keys = np.empty(len(indices), dtype=np.complex128)
        keys.real, keys.imag = -values, indices
        return keys

    def draw(self, n: int, rng: np.random.Generator) -> np.ndarray:
        return self.order[rng.integers(0, self.top, n)].imag.astype(np.int64)

    def update(self, indices, values) -> None:
        """Set ``priorities[indices] = values`` (NumPy's rule for repeated indices: the last one wins)."""
        indices = np.asarray(indices, dtype=np.int64).ravel()
        values = self._checked(np.asarray(values, dtype=np.float64).ravel())
        if indices.shape != values.shape:
            raise ValueError(f"one value per index needed; got {indices.size} indices and {values.size} values")
        _, first_from_end = np.unique(indices[::-1], return_index=True)
        last = indices.size - 1 - first_from_end          # the last occurrence of each index
        i, v = indices[last], values[last]
        inside = (i >= 0) & (i < self.value.size)         # outside: not a candidate, nothing to re-file
        i, v = i[inside], v[inside]
        old = self.value[i]
        moved = ~np.isnan(old) & (old != v)               # NaN: not a candidate (no triplet starts there)
        i, v, old = i[moved], v[moved], old[moved]
        if i.size == 0:
            return
        kept = np.delete(self.order, np.searchsorted(self.order, self._keys(i, old)))
        new = np.sort(self._keys(i, v))
        self.order = np.insert(kept, np.searchsorted(kept, new), new)
        self.value[i] = v


def active_probability(success_rate: float) -> float:
    """:math:`e^{1-x} / (e^{1-x} + e^{x})` with :math:`x = 10 \\cdot` success rate (HESS's ``count_prob``)."""
    x = 10.0 * float(success_rate)
    return float(1.0 / (1.0 + np.exp(2 * x - 1)))


def dense_reward(z_next, z_goal, scale: float = 0.1) -> np.ndarray:
    r"""HESS's low-level reward in the learned space, :math:`r = -\text{scale} \cdot \lVert z' - g \rVert_2`
    (raw latent units; HESS's code: scale 0.1). (B, d), (B, d) -> (B,) float32."""
    d = np.asarray(z_next, dtype=np.float64) - np.asarray(z_goal, dtype=np.float64)
    return (-float(scale) * np.linalg.norm(d, axis=-1)).astype(np.float32)


def attempt_reach(z, ep_ids, steps: int) -> float:
    r"""How far one attempt of ``steps`` primitive steps moves in latent space, measured on stored trajectories:
    the root mean square over pairs (t, t + steps) of the same episode and over the latent dimensions of
    :math:`z_{t+\text{steps}} - z_t`. (N, d), (N,) in time order -> a float (0 when no pair exists)."""
    z, ep_ids = np.asarray(z, dtype=np.float64), np.asarray(ep_ids)
    if steps < 1:
        raise ValueError(f"steps must be >= 1; got {steps}")
    if len(z) <= steps:
        return 0.0
    same = ep_ids[steps:] == ep_ids[:-steps]
    if not same.any():
        return 0.0
    return float(np.sqrt(np.mean((z[steps:][same] - z[:-steps][same]) ** 2)))


# ------------------------------------------------------------------------------ novelty, potential


class LatentCounts:
    """Visit counts of latent grid cells (cell size ``cell``): the novelty measure (fewer visits = more novel)."""

    def __init__(self, cell: float = 3.0):
        if not cell > 0:
            raise ValueError(f"cell size must be > 0; got {cell}")
        self.cell = cell
        self.counts: dict[tuple, int] = defaultdict(int)

    def keys(self, z) -> list[tuple]:
        return [tuple(k) for k in np.floor(np.atleast_2d(z) / self.cell).astype(np.int64)]

    def add(self, z) -> None:
        for k in self.keys(z):
            self.counts[k] += 1

    def count(self, z) -> np.ndarray:
        return np.array([self.counts.get(k, 0) for k in self.keys(z)], dtype=np.float64)


def future_counts(counts_along: np.ndarray, gamma: float = 0.99) -> np.ndarray:
    """:math:`N_t = n(z_t) + \\gamma N_{t+1}` backwards along a trajectory (HESS's future count)."""
    out = np.zeros(len(counts_along))
    acc = 0.0
    for t in range(len(counts_along) - 1, -1, -1):
        acc = counts_along[t] + gamma * acc
        out[t] = acc
    return out


def cell_future_counts(trajectories, counts: LatentCounts, gamma: float = 0.99) -> dict[tuple, float]:
    """HESS's novelty table: per latent cell, the mean future count of the boundary states that fell in it.

    ``trajectories`` is a list of (T_i, d) arrays of latent states where the high level decided, in time order;
    along each, :func:`future_counts` of their visit counts; each cell gets the mean over its states."""
    sums: dict[tuple, float] = defaultdict(float)
    ns: dict[tuple, int] = defaultdict(int)
    for z in trajectories:
        z = np.atleast_2d(np.asarray(z, dtype=np.float64))
        if not len(z):
            continue
        for k, v in zip(counts.keys(z), future_counts(counts.count(z), gamma), strict=True):
            sums[k] += float(v)
            ns[k] += 1
    return {k: sums[k] / ns[k] for k in sums}


class LatentPotential:
    """Per latent cell, the accumulated final distance to the subgoals set from there (lower = reachable)."""

    def __init__(self, cell: float = 3.0):
        self.grid = LatentCounts(cell)
        self.total: dict[tuple, float] = defaultdict(float)

    def add(self, z_key, final_distance: float) -> None:
        """Add ``final_distance`` to the cell of ``z_key`` (HESS: the chosen subgoal's cell)."""
        for k in self.grid.keys(z_key):
            self.total[k] += float(final_distance)  # a running sum, as HESS's code keeps it

    def value(self, z) -> np.ndarray:
        return np.array([self.total.get(k, 0.0) for k in self.grid.keys(z)])


def choose_subgoal(z_now, candidates, novelty, potential, radius: float = 20.0, potential_weight: float = 10.0,
                   delta: float = 5.0) -> np.ndarray | None:
    """HESS's active choice: the candidate within ``radius`` with the lowest ``novelty + w * potential``,
    pushed ``delta`` further along (candidate - z_now). None when no candidate is near enough."""
    z_now, cand = np.asarray(z_now, dtype=np.float64), np.asarray(candidates, dtype=np.float64)
    near = np.linalg.norm(cand - z_now, axis=-1) < radius
    if not near.any():
        return None
    score = np.asarray(novelty, dtype=np.float64) + potential_weight * np.asarray(potential, dtype=np.float64)
    score = np.where(near, score, np.inf)
    best = cand[int(np.argmin(score))]
    direction = best - z_now
    norm = np.linalg.norm(direction)
    return best if norm < 1e-9 else best + delta * direction / norm


# --------------------------------------------------------------------------- the representation


@dataclass
class RegularisationConfig:
    """Hyperparameters of the learned subgoal representation (HESS)."""

    #: what a saved config.json without these fields meant (runs made before they existed): it loads as made
    SAVED_BEFORE = {"stable_reduce": "sum", "stable_early_factor": 1.0, "stable_switch": 0}

    latent_dim: int = 2
    """Dimension of z = phi(s) (HESS: 2)."""
    hidden: tuple[int, ...] = (100,)
    """Hidden layers of phi: one of 100 as in the RCHAC report (HESS's code uses 100, 100)."""
    lr: float = 1e-3
    """Adam learning rate of phi. HESS: 1e-4 with 50,000 steps per round; with our ``steps_per_update``
    (500) 1e-4 leaves the triplet loss far from its floor (``benchmarks/phi_lr.py`` measures both)."""
    c: int = 20
    """Steps between the anchor and the far state of a triplet (HESS: the high-level interval)."""
    margin: float = 1.0
    """Margin of the far pair on the dimension-averaged squared distance."""
    interval: int = 100
    """Episodes between representation updates (I; 50-150 sensible)."""
    first_update: int = 10
    """Training episode after which phi is learned the first time (then every ``interval`` episodes)."""
    steps_per_update: int = 500
    """Gradient steps per representation update (HESS: 50,000 of batch 100; scaled down for a CPU)."""
    batch_size: int = 100
    """Triplets per gradient step."""
    stable_k: float = 0.3
    """Fraction k of states the stability term covers."""
    stable_selection: str = "paper"
    """``paper``: the k% best-fitted states; ``code``: HESS's released slice argsort(p)[int(kN):]."""
    stable_coeff: float = 0.1
    """Weight lambda of the stability term after episode ``stable_switch`` (HESS: 0.1); 0 switches it off."""
    stable_early_factor: float = 0.01
    """lambda up to episode ``stable_switch`` is this times ``stable_coeff`` (HESS: 0.001 = 0.01 x 0.1)."""
    stable_switch: int = 500
    """Training episode after which lambda = ``stable_coeff`` (HESS: 500; 0 gives a constant lambda)."""
    stable_reduce: str = "mean"
    """Squared drift averaged over latent dimensions (``mean``, HESS's code) or summed (``sum``, d times larger)."""
    hi_ratio: float = 0.5
    """Triplets are drawn from this share of highest-loss states (prioritised sampling)."""
    cell: float = 3.0
    """Latent grid cell size for novelty counts and potentials."""
    sorted_pool: bool = True
    """Draw the prioritised triplets from :class:`TopShare` (the same indices as re-sorting every priority at every
    step, which ``False`` does, at a small part of the cost once the store holds many states)."""

    def __post_init__(self):
        self.hidden = tuple(self.hidden)
        if self.stable_selection not in SELECTIONS:
            raise ValueError(f"stable_selection {self.stable_selection!r} unknown; allowed: {', '.join(SELECTIONS)}")
        if self.stable_reduce not in REDUCTIONS:
            raise ValueError(f"stable_reduce {self.stable_reduce!r} unknown; allowed: {', '.join(REDUCTIONS)}")
        if self.stable_coeff < 0 or self.stable_early_factor < 0 or self.stable_switch < 0:
            raise ValueError(f"stable_coeff, stable_early_factor, stable_switch must be >= 0; got {self.stable_coeff}, "
                             f"{self.stable_early_factor}, {self.stable_switch}")
        for name in ("latent_dim", "c", "interval", "first_update", "steps_per_update", "batch_size"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)}")


class Representation:
    """phi(s), its frozen copy phi_old, per-state priorities, and the scheduled update."""

    def __init__(self, obs_dim: int, config: RegularisationConfig | None = None, seed: int = 0):
        self.config = cfg = config or RegularisationConfig()
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            self.phi: nn.Module = mlp(obs_dim, cfg.hidden, cfg.latent_dim)
        self.phi_old: nn.Module | None = None
        self.opt = adam(self.phi.parameters(), cfg.lr, torch.device("cpu"))  # fused: 50,000 steps a round
        self.rng = np.random.default_rng(seed)
        self.updates = 0

    def __call__(self, states) -> np.ndarray:
        with torch.no_grad():
            return self.phi(torch.as_tensor(np.asarray(states, np.float32))).numpy()

    def due(self, episode: int) -> bool:
        """True after training episode ``first_update``, then every ``interval`` episodes (counted from 1)."""
        first, every = self.config.first_update, self.config.interval
        return episode >= first and (episode - first) % every == 0

    def anchors(self, ep_ids: np.ndarray) -> np.ndarray:
        """The states a triplet can start from: those with a state c steps later in the same trajectory."""
        c = self.config.c
        ok = np.flatnonzero(np.r_[ep_ids[c:] == ep_ids[:-c], np.zeros(c, bool)])
        if ok.size == 0:
            raise ValueError(f"no trajectory is longer than c={c} steps: cannot form triplets")
        return ok

    def triplet_indices(self, ep_ids: np.ndarray, n: int, priorities: np.ndarray):
        """Anchors with a successor and a state c steps later in the same trajectory, chosen by priority."""
        ok = self.anchors(ep_ids)
        pick = ok[prioritised_indices(priorities[ok], n, self.rng, self.config.hi_ratio)]
        return pick, pick + 1, pick + self.config.c

    def update(self, states: np.ndarray, ep_ids: np.ndarray, priorities: np.ndarray | None = None,
               rank: np.ndarray | None = None, episode: int | None = None) -> dict:
        """One scheduled round: freeze phi_old, then ``steps_per_update`` triplet steps with the stability term.

        ``states`` (N, obs_dim) are consecutive states of stored trajectories and ``ep_ids`` (N,) which trajectory
        each belongs to. ``rank`` (N,), lower = better fitted, chooses the states the stability term anchors
        (default: the priorities, i.e. each state's last triplet loss, HESS; RCHAC ranks by the critic's value).
        ``episode`` (training episodes so far) sets lambda by HESS's schedule (:func:`stability_weight`; None: the
        final ``stable_coeff``). Returns the losses, the updated per-state priorities, the anchored indices
        (``stable``), lambda (``stable_weight``) and the mean drift of phi over the round (``drift``).
        """
        cfg = self.config
        states = np.asarray(states, np.float32)
        ep_ids = np.asarray(ep_ids)
        p = np.ones(len(states)) if priorities is None else np.asarray(priorities, dtype=np.float64).copy()
        weight = stability_weight(episode, cfg.stable_coeff, cfg.stable_early_factor, cfg.stable_switch)
        regularise = self.phi_old is not None and weight > 0
        self.phi_old = copy.deepcopy(self.phi).requires_grad_(False)
        if rank is not None and np.shape(rank) != (len(states),):
            raise ValueError(f"rank must have one value per state, shape ({len(states)},); got {np.shape(rank)}")
        ranking = p if rank is None else np.asarray(rank, dtype=np.float64)
        stable = select_stable(ranking, cfg.stable_k, cfg.stable_selection) if regularise else np.array([], int)
        S = torch.as_tensor(states)
        slow_hist, stab_hist = [], []
        # the same draws as triplet_indices(ep_ids, batch_size, p), from a pool kept sorted instead of re-sorted
        ok = self.anchors(ep_ids)
        use_pool = cfg.sorted_pool and ok.size >= SORTED_POOL_MIN and TopShare.accepts(p[ok])
        pool = TopShare(p, ok, cfg.hi_ratio) if use_pool else None
        for _ in range(cfg.steps_per_update):
            if pool is None:
                a, b, f = self.triplet_indices(ep_ids, cfg.batch_size, p)
            else:
                a = pool.draw(cfg.batch_size, self.rng)
                b, f = a + 1, a + cfg.c
            # one forward for the three (a batch of 3n rows, the same per-row maths): less per-call overhead
            z_a, z_b, z_f = self.phi(S[np.concatenate([a, b, f])]).split(len(a))
            per = slowness_loss(z_a, z_b, z_f, cfg.margin)
            loss = per.mean()
            if regularise and stable.size:
                rows = stable[self.rng.integers(0, stable.size, min(cfg.batch_size, stable.size))]
                st = stability_loss(self.phi(S[rows]), self.phi_old(S[rows]), weight, cfg.stable_reduce)
                loss = loss + st
                stab_hist.append(float(st.detach()))
            self.opt.zero_grad(set_to_none=True)
            loss.backward()
            self.opt.step()
            p[a] = per.detach().numpy()  # prioritisation: remember how badly each anchor fits
            if pool is not None:
                pool.update(a, p[a])
            slow_hist.append(float(per.detach().mean()))
        self.updates += 1
        with torch.no_grad():  # how far phi moved this round (raw latent units), an instrument of its stability
            drift = float(torch.linalg.vector_norm(self.phi(S) - self.phi_old(S), dim=-1).mean()) if len(S) else 0.0
        return {"slowness_loss": slow_hist, "stability_loss": stab_hist, "priorities": p, "stable": stable,
                "stable_weight": weight, "drift": drift}

    def state_dict(self) -> dict:
        return {"phi": self.phi.state_dict(), "phi_old": None if self.phi_old is None else self.phi_old.state_dict(),
                "opt": self.opt.state_dict(), "rng": self.rng.bit_generator.state, "updates": self.updates}

    def load_state_dict(self, s: dict) -> None:
        self.phi.load_state_dict(s["phi"])
        if s["phi_old"] is None:
            self.phi_old = None
        else:
            self.phi_old = copy.deepcopy(self.phi).requires_grad_(False)
            self.phi_old.load_state_dict(s["phi_old"])
        # a copy: torch's Optimizer.load_state_dict keeps the given moment tensors, so loading another live
        # Representation's state_dict would otherwise make both optimisers update the same Adam buffers
        self.opt.load_state_dict(copy.deepcopy(s["opt"]))
        self.rng.bit_generator.state = s["rng"]
        self.updates = int(s["updates"])
