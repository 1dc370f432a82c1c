r"""A dynamic curriculum over a finite set of sub-goals (HSAC-DCL), and the variants it should be compared with.

The HSAC-DCL paper (seed ``000``) tracks, per sub-goal :math:`i`, the sub-controller's average reward, policy
entropy and success rate, turns them into a difficulty score :math:`D_i` ("sub-goals with low performance are
assigned higher difficulty scores"; low reward, low entropy and low success all raise it) and picks the next
sub-goal with

.. math::

    P(g_i) = \frac{\exp(-D_i/\tau)}{\sum_j \exp(-D_j/\tau)}.

Difficulty here (weights are fields; statistics are exponential moving averages with step ``smoothing``):

.. math::

    D_i = w_r\,(1 - \hat r_i) + w_h\,(1 - \hat h_i) + w_s\,(1 - \bar s_i)

where :math:`\bar s_i \in [0,1]` is the smoothed success rate and :math:`\hat r_i, \hat h_i` are the smoothed reward
and entropy scaled to [0, 1]:

* ``scaling="running"`` (default): by the running range of that statistic, the lowest and highest smoothed value
  any sub-goal has had so far, :math:`\hat x_i = (x_i - x_{lo})/(x_{hi} - x_{lo})`. A small difference between
  sub-goals stays a small difference in :math:`D`.
* ``scaling="across"``: min-max *across sub-goals* at this moment (the literal reading of the paper's "scores").
  With two sub-goals each term is then exactly 0 or 1 whenever the two values differ at all, so noise in the
  entropy (which SAC's temperature holds near one target) flips :math:`D` by a full unit.

Sub-goals never practised have no statistics: they take no part in the scaling and get the mean difficulty of the
practised ones (with none practised, every variant is uniform).

**The trap in the paper's formula.** :math:`\exp(-D_i/\tau)` gives the *easiest* sub-goals the highest
probability, so a sub-goal that is failing gets practised least: the opposite of a curriculum that pushes the
frontier. So :class:`DynamicCurriculum` offers three variants side by side, and tutorial 08 compares them:

=======================  ======================================================================
``variant``              probability
=======================  ======================================================================
``"paper"``              :math:`\propto \exp(-D_i/\tau)` (as written: favours easy sub-goals)
``"reverse"``            :math:`\propto \exp(+D_i/\tau)` (favours hard sub-goals)
``"learning_progress"``  :math:`\propto \exp(LP_i/\tau)`, :math:`LP_i = |\bar s^{fast}_i - \bar s^{slow}_i|`
                         (absolute change of the success rate: practise what is changing)
=======================  ======================================================================

As :math:`\tau \to \infty` every variant tends to uniform; as :math:`\tau \to 0` to the arg-max of its score.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

VARIANTS = ("paper", "reverse", "learning_progress")
SCALINGS = ("running", "across")


def softmax(scores, tau: float) -> np.ndarray:
    """:math:`\\exp(x_i/\\tau) / \\sum_j \\exp(x_j/\\tau)`, computed stably (max subtracted)."""
    if not tau > 0:
        raise ValueError(f"tau must be > 0 (a temperature); got {tau}")
    x = np.asarray(scores, dtype=np.float64) / tau
    x = x - x.max()
    e = np.exp(x)
    return e / e.sum()


def minmax(x: np.ndarray) -> np.ndarray:
    """Scale to [0, 1] across entries; all-equal entries give 0.5."""
    x = np.asarray(x, dtype=np.float64)
    span = x.max() - x.min()
    return np.full_like(x, 0.5) if span < 1e-12 else (x - x.min()) / span


def in_range(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Scale to [0, 1] by a given range (e.g. a running one), clipped; an empty range gives 0.5."""
    x = np.asarray(x, dtype=np.float64)
    return np.full_like(x, 0.5) if not hi - lo > 1e-12 else np.clip((x - lo) / (hi - lo), 0.0, 1.0)


def difficulty(reward, entropy, success, weights=(1.0, 1.0, 1.0), ranges=None, visited=None) -> np.ndarray:
    """:math:`D_i = w_r(1-\\hat r_i) + w_h(1-\\hat h_i) + w_s(1-s_i)` (pure; see the module docstring).

    ``ranges``: ``((r_lo, r_hi), (h_lo, h_hi))`` scale reward and entropy (``scaling="running"``); None scales
    min-max across the sub-goals (``"across"``). ``visited`` (bool per sub-goal, default all): only those are
    scaled; the others get the mean difficulty of the visited ones."""
    reward, entropy, success = (np.asarray(v, dtype=np.float64) for v in (reward, entropy, success))
    if not reward.shape == entropy.shape == success.shape or reward.ndim != 1:
        raise ValueError(f"reward, entropy, success must be 1-D of one length; got {reward.shape}, {entropy.shape}, {success.shape}")
    w = np.asarray(weights, dtype=np.float64)
    if w.shape != (3,):
        raise ValueError(f"weights must be 3 numbers (reward, entropy, success); got shape {w.shape}")
    seen = np.ones(reward.shape, bool) if visited is None else np.asarray(visited, bool)
    d = np.zeros_like(reward)
    if not seen.any():
        return d
    if ranges is None:
        r_hat, h_hat = minmax(reward[seen]), minmax(entropy[seen])
    else:
        (r_lo, r_hi), (h_lo, h_hi) = ranges
        r_hat, h_hat = in_range(reward[seen], r_lo, r_hi), in_range(entropy[seen], h_lo, h_hi)
    d[seen] = w[0] * (1 - r_hat) + w[1] * (1 - h_hat) + w[2] * (1 - success[seen])
    d[~seen] = d[seen].mean()
    return d


@dataclass
class CurriculumConfig:
    """Hyperparameters of :class:`DynamicCurriculum`."""

    variant: str = "paper"
    """One of ``paper`` (exp(-D/tau), as written), ``reverse`` (exp(+D/tau)), ``learning_progress``."""
    tau: float = 0.5
    """Softmax temperature: large -> uniform, small -> greedy."""
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0)
    """Weights of (reward, entropy, success) in the difficulty score."""
    smoothing: float = 0.1
    """EMA step of the tracked statistics (1 = only the last episode counts)."""
    slow_smoothing: float = 0.02
    """EMA step of the slow success average, for learning progress (must be < smoothing)."""
    scaling: str = "running"
    """How reward and entropy are put on [0, 1]: ``running`` (the running range of each statistic over all
    sub-goals and time) or ``across`` (min-max across sub-goals now: 0 or 1 with two sub-goals)."""

    def __post_init__(self):
        if self.scaling not in SCALINGS:
            raise ValueError(f"scaling {self.scaling!r} unknown; allowed: {', '.join(SCALINGS)}")
        if self.variant not in VARIANTS:
            raise ValueError(f"variant {self.variant!r} unknown; allowed: {', '.join(VARIANTS)}")
        if not self.tau > 0:
            raise ValueError(f"tau must be > 0; got {self.tau}")
        self.weights = tuple(float(w) for w in self.weights)
        if len(self.weights) != 3:
            raise ValueError(f"weights must be 3 numbers (reward, entropy, success); got {self.weights}")
        if not 0 < self.smoothing <= 1 or not 0 < self.slow_smoothing < self.smoothing:
            raise ValueError(
                f"need 0 < slow_smoothing < smoothing <= 1; got smoothing={self.smoothing}, slow_smoothing={self.slow_smoothing}"
            )


class DynamicCurriculum:
    """Track per-sub-goal performance and sample the next sub-goal (see the module docstring)."""

    def __init__(self, n_goals: int, config: CurriculumConfig | None = None, seed: int = 0):
        if not isinstance(n_goals, (int, np.integer)) or n_goals < 1:
            raise ValueError(f"a curriculum needs at least one sub-goal; got n_goals={n_goals!r}")
        self.n = int(n_goals)
        self.config = config or CurriculumConfig()
        self.rng = np.random.default_rng(seed)
        self.reward = np.zeros(self.n)
        self.entropy = np.zeros(self.n)
        self.success = np.zeros(self.n)
        self.success_slow = np.zeros(self.n)
        self.counts = np.zeros(self.n, dtype=np.int64)
        self.ranges = np.array([[np.inf, -np.inf], [np.inf, -np.inf]])  # running (lo, hi) of reward, entropy

    def update(self, i: int, reward: float, entropy: float, success: float) -> None:
        """Fold one episode (or N steps) of sub-goal ``i`` into its moving averages."""
        if not 0 <= i < self.n:
            raise ValueError(f"sub-goal index {i} out of range [0, {self.n})")
        a, b = self.config.smoothing, self.config.slow_smoothing
        if self.counts[i] == 0:  # first visit: start the averages at the observation
            self.reward[i], self.entropy[i] = reward, entropy
            self.success[i] = self.success_slow[i] = success
        else:
            self.reward[i] += a * (reward - self.reward[i])
            self.entropy[i] += a * (entropy - self.entropy[i])
            self.success[i] += a * (success - self.success[i])
            self.success_slow[i] += b * (success - self.success_slow[i])
        self.counts[i] += 1
        for row, x in enumerate((self.reward[i], self.entropy[i])):  # the running range of the smoothed values
            self.ranges[row] = min(self.ranges[row, 0], x), max(self.ranges[row, 1], x)

    def difficulty(self) -> np.ndarray:
        ranges = None if self.config.scaling == "across" else self.ranges
        return difficulty(self.reward, self.entropy, self.success, self.config.weights, ranges, self.counts > 0)

    def learning_progress(self) -> np.ndarray:
        """:math:`|\\bar s^{fast} - \\bar s^{slow}|`; a sub-goal never practised gets the mean of the practised."""
        lp = np.abs(self.success - self.success_slow)
        seen = self.counts > 0
        if seen.any():
            lp[~seen] = lp[seen].mean()
        return lp

    def scores(self) -> np.ndarray:
        """What the softmax ranks: -D (paper), +D (reverse) or LP (learning progress)."""
        v = self.config.variant
        if v == "learning_progress":
            return self.learning_progress()
        d = self.difficulty()
        return -d if v == "paper" else d

    def probabilities(self) -> np.ndarray:
        return softmax(self.scores(), self.config.tau)

    def sample(self) -> int:
        return int(self.rng.choice(self.n, p=self.probabilities()))

    def state_dict(self) -> dict:
        keys = ("reward", "entropy", "success", "success_slow", "counts", "ranges")
        return {k: getattr(self, k).copy() for k in keys} | {"rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        """Restore; a state saved before the running ranges existed gets them from its visited sub-goals' values."""
        for k in ("reward", "entropy", "success", "success_slow", "counts"):
            getattr(self, k)[:] = state[k]
        if "ranges" in state:
            self.ranges[:] = state["ranges"]
        else:
            seen = self.counts > 0
            for row, x in enumerate((self.reward[seen], self.entropy[seen])):
                self.ranges[row] = (x.min(), x.max()) if x.size else (np.inf, -np.inf)
        self.rng.bit_generator.state = state["rng"]


class CurriculumGoalSampler:
    """Use a curriculum to pick goals for *any* goal env: one sampler per goal region.

    ``regions[i](rng) -> goal`` draws a goal of region i (e.g. rings at growing distance from the start).
    Call :meth:`next_goal` before ``env.reset(options={"goal": goal})`` and :meth:`report` after the episode.
    """

    def __init__(self, regions: Sequence[Callable[[np.random.Generator], np.ndarray]], goal_shape: tuple[int, ...],
                 config: CurriculumConfig | None = None, seed: int = 0):
        if len(regions) == 0:
            raise ValueError("the set of goal regions is empty; give at least one region sampler")
        self.regions = list(regions)
        self.goal_shape = tuple(goal_shape)
        self.curriculum = DynamicCurriculum(len(regions), config, seed)
        self.rng = np.random.default_rng(seed + 1)
        self.current: int | None = None

    def next_goal(self) -> np.ndarray:
        self.current = self.curriculum.sample()
        goal = np.asarray(self.regions[self.current](self.rng), dtype=np.float64)
        if goal.shape != self.goal_shape:
            raise ValueError(f"region {self.current} returned a goal of shape {goal.shape}; expected {self.goal_shape}")
        return goal

    def report(self, reward: float, entropy: float, success: float) -> None:
        if self.current is None:
            raise RuntimeError("report() before next_goal(): no region is active")
        self.curriculum.update(self.current, reward, entropy, success)
