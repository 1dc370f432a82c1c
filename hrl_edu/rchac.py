r"""HAC in a learned subgoal space (HESS's regularised representation), and RCHAC = that + CHAC's curiosity.

The RCHAC report (building on Röder et al.'s CHAC and Li et al.'s HESS, ICLR 2022) asks whether a learned,
*stable* subgoal representation helps Curious HAC when nobody hands the agent a subgoal space. This module
gives the two agents needed to ask it, on top of :class:`hrl_edu.hac.HAC`:

* ``hac-reg``: HAC whose subgoal space is :math:`z = \phi(s)` (:mod:`hrl_edu.regularisation`), learned every
  ``interval`` episodes from the states the agent visited. The env's ``project_to_subgoal`` is never read.
* ``rchac``: ``hac-reg`` + one forward model per level (:func:`hrl_edu.curiosity.attach`), and the report's
  choice of the anchored states: ranked by the top level's critic instead of by the triplet loss.

How the pieces plug into HAC (2 levels shown; more levels use the same rule at every level above 0)
---------------------------------------------------------------------------------------------------
Write :math:`\bar\phi(s) = \phi(s) / \kappa` for what HAC sees (``latent_scale`` :math:`\kappa`, see the trap).

* **Subgoals are offsets** (HESS: ``relative_subgoals=True``). The top level outputs
  :math:`\Delta \in [-b, b]^d`; level 0 receives the absolute target :math:`z^* = \bar\phi(s_0) + \Delta`
  (:math:`s_0` the state where the attempt starts) and is rewarded for reaching it:

  .. math:: r_0(s', z^*) = 0 \text{ if } \max_k |\bar\phi(s')_k - z^*_k| < \epsilon \text{ else } -1 .

  The hindsight action of a missed subgoal is the offset that *was* achieved,
  :math:`\bar\phi(s') - \bar\phi(s_0)`. With ``relative_subgoals=False`` the top level proposes :math:`z^*`
  itself (a box :math:`[-b, b]^d` that must then cover the latent range).
* **Level 0's reward** (``low_reward``): ``sparse`` is the hit test above (HAC); ``dense`` is HESS's
  :math:`r_0 = -0.1\,\lVert \phi(s') - \kappa z^* \rVert_2` in raw latent units
  (:func:`~hrl_edu.regularisation.dense_reward`, factor ``dense_scale``), so a target out of reach still
  ranks actions by how close they get. Either way ``terminated`` is the hit test (HAC ends the attempt there).
  TRAP: HAC bounds level 0's critic to :math:`[-H_0, 0]`; a dense return below :math:`-H_0` is clipped.
* **Offsets sized to one attempt** (``offsets``): ``box`` takes the action as the offset,
  :math:`\Delta = a \in [-b, b]^d`. ``measured`` and ``margin`` scale it, :math:`\Delta = \rho a` with
  :math:`\rho = m R / b` (``reach_multiple`` :math:`m`), so the box edge is :math:`m` times one attempt's reach
  :math:`R` (phi_bar units): ``measured`` re-measures :math:`R` on the stored trajectories after every phi update
  (:func:`~hrl_edu.regularisation.attempt_reach` over :math:`H_0` steps, logged as ``phi_attempt_reach``);
  ``margin`` takes :math:`R = \sqrt{m_{triplet}}/\kappa`, where the triplet loss puts states :math:`c` steps
  apart. Hindsight actions are :math:`(\bar\phi(s') - \bar\phi(s_0))/\rho`, clipped to the box (as HAC's
  ``subgoal_radius`` clips them); ``threshold`` stays in phi_bar units (set it below :math:`\rho b`).
* **Hit rates by who chose the subgoal**: per training episode ``l{top}_hit_policy`` / ``l{top}_hit_active`` and
  the mean raw-latent miss at the attempt's end (``l{top}_miss_dist_*``); at each evaluation (greedy, so policy
  subgoals only) ``eval_l{top}_hit_policy`` and ``eval_l{top}_miss_dist_policy`` (through :meth:`HACReg.diagnostics`).
* **The HESS-faithful set-up** is :data:`HESS_SETUP` (``--set`` overrides); the defaults are this package's.
* **phi moves, so level 0's rewards are recomputed.** A stored level-0 transition keeps its target
  :math:`z^*` (in the coordinates of the phi of its time); on every sampled batch its reward and ``terminated``
  are recomputed with the *current* :math:`\bar\phi(s')` (a batch hook; ``l0_stale_reward_share`` logs how many
  changed). This is why stability matters: where phi stays put, old targets keep their meaning.
* **Learning phi** (every ``regularisation.interval`` episodes, the first after ``first_update``): the slowness
  loss on triplets from the stored trajectories, prioritised by each state's last loss, plus the stability
  term on the ``stable_k`` best-ranked states (:meth:`hrl_edu.regularisation.Representation.update`).
  Ranking (``ranking``): ``loss`` (HESS: lowest triplet loss = best fitted) or ``critic`` (RCHAC: highest
  :math:`Q_{top}(s, g, \pi_{top}(s, g))`, the states the top level already values).
* **Active subgoal choice** (HESS, ``active=True``): when the top level explores, with probability
  :math:`p_{active}` (:func:`~hrl_edu.regularisation.active_probability` of the recent training success) its
  subgoal is chosen by novelty + potential among stored states instead of by its actor
  (:func:`~hrl_edu.regularisation.choose_subgoal`), in raw latent units as HESS has them.

Pseudocode, one training episode::

    HAC episode, with project_to_subgoal := phi_bar and level-0 goals phi_bar(s0) + Delta
    store every primitive state (with its episode id and task goal); count its latent cell (novelty)
    after an attempt at an active choice z*: potential[cell(z*)] += |phi(s_end) - z*|      (HESS)
    every future_every episodes: novelty[cell] <- mean future count of the top level's decision states
    HAC updates; level-0 batches: r, terminated <- reward(phi_bar(s'), z*)   (then curiosity for rchac)
    if due(episode): rank <- triplet loss (hac-reg) or -Q_top (rchac); Representation.update(store, rank)

CRITICAL traps
--------------
* HESS's latent values are tens of units across (the margin sets the scale, not the arena); fed raw into
  HAC's un-normalised DDPG networks they saturate them. HAC works in :math:`\bar\phi = \phi/\kappa`
  (``latent_scale``, 10 by default); novelty cells, the radius and the push of the active choice stay in raw
  units, as HESS has them.
* Before the first update phi is a random network: level 0 chases targets in a space that means little. The
  first update comes after ``first_update`` episodes, with HAC's ``learning_starts_episodes`` by default.
* A checkpoint must carry phi: an agent loaded without it would read its subgoals in another space.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import torch

from hrl_edu import curiosity as _curiosity
from hrl_edu import hac as _hac
from hrl_edu import regularisation as reg
from hrl_edu.agent import AlgoSpec
from hrl_edu.envs.base import success_reward

RANKINGS = ("loss", "critic")
LOW_REWARDS = ("sparse", "dense")
OFFSETS = ("box", "measured", "margin")
NOVELTIES = ("future", "visits")
POTENTIALS = ("hess", "start_all")


@dataclass
class HACRegConfig:
    """How HAC uses the learned representation (the representation itself: :class:`~hrl_edu.regularisation.RegularisationConfig`)."""

    #: what a saved config.json without these fields meant (runs made before they existed): it loads as made
    SAVED_BEFORE = {"novelty": "visits", "potential": "start_all"}

    relative_subgoals: bool = True
    """The top level proposes offsets Delta from phi(s) (HESS) instead of absolute latent points."""
    subgoal_bound: float = 1.0
    """b: the top level's actions lie in [-b, b] per latent dimension (in phi / latent_scale units)."""
    threshold: float = 0.1
    """epsilon: level 0 reached its target when every ``|phi_bar(s') - z*|_k < epsilon``."""
    latent_scale: float = 10.0
    """kappa: HAC sees phi(s) / kappa (HESS-sized latent values saturate HAC's networks, see the trap)."""
    store_size: int = 200_000
    """Primitive states kept for learning phi (a ring; oldest dropped first)."""
    ranking: str = "loss"
    """Which states the stability term anchors: ``loss`` (HESS: best fitted) or ``critic`` (RCHAC: highest Q_top)."""
    recompute_rewards: bool = True
    """Recompute level 0's sampled rewards with the current phi (off: the rewards of the phi of their time)."""
    active: bool = True
    """HESS's active subgoal choice (novelty + potential) when the top level explores."""
    candidates: int = 500
    """Stored states drawn as candidates for an active choice."""
    radius: float | None = None
    """Active choice: candidates within this raw-latent distance of phi(s). None: ``subgoal_bound * latent_scale
    - push``, so a chosen and pushed point always lies inside the top level's action box (nothing clipped).
    HESS uses 20 with its action range 20; a radius beyond the box gets the choice clipped (``active_clipped``)."""
    novelty: str = "future"
    """``future``: HESS's future counts along the top level's decision states (recomputed every ``future_every``
    episodes); ``visits``: the plain visit count of the candidate's cell."""
    future_every: int = 10
    """Episodes between recomputations of the future-count table (HESS: 10)."""
    potential: str = "hess"
    """``hess``: the potential is keyed by the cell of the chosen subgoal and updated after active choices only
    (HESS's code). ``start_all``: keyed by the cell the attempt starts in, after every top-level attempt."""
    potential_weight: float = 10.0
    """Active choice: score = novelty + weight * potential, both scaled to [0, 1] over the candidates."""
    push: float = 5.0
    """Active choice: the chosen point is pushed this far (raw latent) beyond the candidate (HESS: 5)."""
    success_window: int = 10
    """Training episodes in the success rate that sets p_active."""
    low_reward: str = "sparse"
    """Level 0's reward for its latent target z*: ``sparse`` (HAC's hit test: 0 when every
    ``|phi_bar(s') - z*|_k < threshold``, else -1) or ``dense`` (HESS: ``-dense_scale ||phi(s') - z*||_2`` in raw
    latent units). ``terminated`` is the hit test either way. ``dense`` needs ``recompute_rewards``."""
    dense_scale: float = 0.1
    """``dense`` only: the factor of the latent distance (HESS's code: 0.1, on raw latent units)."""
    offsets: str = "box"
    """How the top level's action a in [-b, b]^d becomes the offset Delta (module docstring): ``box``: Delta = a
    (phi_bar units); ``measured``: Delta = rho a with rho = reach_multiple * R / b, R the latent distance one level-0
    attempt moves on the stored trajectories (:func:`~hrl_edu.regularisation.attempt_reach`, phi_bar units,
    re-measured after each phi update; rho = 1 before the first); ``margin``: R = sqrt(margin) / latent_scale, the
    distance the triplet loss sets c steps apart (one attempt's when c = H_0)."""
    reach_multiple: float = 1.0
    """``measured`` / ``margin`` only: the box edge b maps to this many attempt reaches."""

    def __post_init__(self):
        if self.low_reward not in LOW_REWARDS:
            raise ValueError(f"low_reward {self.low_reward!r} unknown; allowed: {', '.join(LOW_REWARDS)}")
        if self.low_reward == "dense" and not self.recompute_rewards:
            raise ValueError("low_reward='dense' is computed on sampled batches: it needs recompute_rewards=True")
        if self.offsets not in OFFSETS:
            raise ValueError(f"offsets {self.offsets!r} unknown; allowed: {', '.join(OFFSETS)}")
        if self.offsets != "box" and not self.relative_subgoals:
            raise ValueError(f"offsets={self.offsets!r} scales offsets: it needs relative_subgoals=True")
        for name in ("dense_scale", "reach_multiple"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0; got {getattr(self, name)!r}")
        if self.ranking not in RANKINGS:
            raise ValueError(f"ranking {self.ranking!r} unknown; allowed: {', '.join(RANKINGS)}")
        if self.novelty not in NOVELTIES:
            raise ValueError(f"novelty {self.novelty!r} unknown; allowed: {', '.join(NOVELTIES)}")
        if self.potential not in POTENTIALS:
            raise ValueError(f"potential {self.potential!r} unknown; allowed: {', '.join(POTENTIALS)}")
        if self.radius is not None and not self.radius > 0:
            raise ValueError(f"radius must be None or > 0; got {self.radius!r}")
        for name in ("subgoal_bound", "threshold", "latent_scale"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0; got {getattr(self, name)!r}")
        if self.threshold >= self.subgoal_bound:
            raise ValueError(f"threshold={self.threshold} must be below subgoal_bound={self.subgoal_bound}: "
                             "otherwise every subgoal counts as reached at once")
        for name in ("store_size", "candidates", "success_window", "future_every"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)!r}")


class HACReg(_hac.HAC):
    """HAC whose subgoal space is learned (see the module docstring)."""

    def __init__(self, env: gym.Env, config: _hac.HACConfig, learner_config, reg_config: reg.RegularisationConfig,
                 hr_config: HACRegConfig, seed: int = 0):
        if config.levels < 2:
            raise ValueError(f"hac-reg needs levels >= 2 (a level above 0 proposes subgoals); got levels={config.levels}")
        self.hr = hr_config
        obs_dim = env.observation_space["observation"].shape[0]
        goal_dim = env.observation_space["desired_goal"].shape[0]
        self.rep = reg.Representation(obs_dim, reg_config, seed=seed + 2000)
        self._store_s = np.zeros((hr_config.store_size, obs_dim), np.float32)
        self._store_g = np.zeros((hr_config.store_size, goal_dim), np.float32)
        self._store_ep = np.zeros(hr_config.store_size, np.int64)
        self._store_p = np.ones(hr_config.store_size)
        self._store_n = self._store_pos = 0
        self.novelty = reg.LatentCounts(reg_config.cell)
        self.potential = reg.LatentPotential(reg_config.cell)
        self._recent = deque(maxlen=hr_config.success_window)
        self.reg_stats: dict[str, float] = {}
        super().__init__(env, config, learner_config, seed=seed)
        self.batch_hooks.append(self._recompute_hook)
        self.act_rng = np.random.default_rng([seed, 2001])  # active choices: their own stream
        self._attempt_goal = None
        self._attempt_active = False  # whether the current top-level attempt pursues an active choice
        self._start_of_attempt = None
        self._boundary: deque = deque(maxlen=hr_config.store_size)  # (episode, state) where the top level decided
        self.future_table: dict[tuple, float] = {}
        self.offset_scale = 1.0  # rho: latent offset per unit of the top level's action (offsets != "box")
        if hr_config.offsets == "margin":
            self.offset_scale = self.margin_reach() * hr_config.reach_multiple / hr_config.subgoal_bound
        self._eval_split: dict[str, list[float]] = {}  # evaluation-time hit counts, read by diagnostics()
        self._split: dict[str, list[float]] = {}  # this episode's hit counts per kind of subgoal

    # ------------------------------------------------------------------ the learned subgoal space
    def _subgoal_space(self, u):
        d, b = self.rep.config.latent_dim, self.hr.subgoal_bound
        return (np.full(d, -b, np.float32), np.full(d, b, np.float32), np.full(d, self.hr.threshold), self.phi_bar)

    def phi_bar(self, states) -> np.ndarray:
        """What HAC sees: phi(s) / latent_scale, for one state (S,) or a batch (B, S)."""
        z = self.rep(np.atleast_2d(states)) / self.hr.latent_scale
        return z[0] if np.ndim(states) == 1 else z

    def margin_reach(self) -> float:
        """R of ``offsets="margin"``: sqrt(margin) / latent_scale, the per-dimension RMS distance in phi_bar units
        that the triplet loss puts between states c steps apart."""
        return float(np.sqrt(self.rep.config.margin)) / self.hr.latent_scale

    def _lower_goal(self, level, action, start):
        goal = (start + self.offset_scale * action).astype(np.float32) if self.hr.relative_subgoals else action
        if level == self.config.levels - 1:
            self._attempt_goal = goal  # for the potential, once the attempt is over
            if self._training:
                self._boundary.append((self.train_episodes, np.array(self._state, np.float32)))
        return goal

    def _achieved_action(self, level, start):
        if not self.hr.relative_subgoals:
            return self._sub
        a = (self._sub - start) / self.offset_scale
        if self.hr.offsets != "box":  # a small rho would blow a long move up far beyond the box (HAC clips to +-R too)
            b = self.hr.subgoal_bound
            a = np.clip(a, -b, b)
        return a

    def _run_level(self, i, goal, testing):
        missed = super()._run_level(i, goal, testing)
        if i == self.config.levels - 2:
            # the top level's subgoal hit rate, split by who chose the subgoal (read before _attempt_over resets it)
            kind = "active" if self._attempt_active else "policy"
            dist = float(np.linalg.norm((self._sub - goal) * self.hr.latent_scale))
            tally = self._split.setdefault(kind, [0.0, 0.0, 0.0])
            tally[0] += float(self._status[i])
            tally[1] += 1.0
            tally[2] += dist
            if self._training and self._attempt_goal is not None:
                self._attempt_over(self._start_of_attempt)
        return missed

    def _attempt_over(self, start) -> None:
        """The potential, once a top-level attempt is over: how far (raw latent) it ended from its target."""
        if self.hr.potential == "hess" and not self._attempt_active:
            return
        kappa = self.hr.latent_scale
        miss = float(np.linalg.norm((self._sub - self._attempt_goal) * kappa))
        key = self._attempt_goal if self.hr.potential == "hess" else start
        self.potential.add(np.asarray(key) * kappa, miss)
        self._attempt_active = False

    def _propose(self, lvl, goal, explore):
        action = lvl.learner.act(self._state, goal, explore)
        top = self.config.levels - 1
        if lvl.index == top:
            self._attempt_active = False
            self._start_of_attempt = np.array(self._sub, np.float32)
        if (lvl.index == top and explore and self.hr.active and self.rep.updates > 0 and self._store_n > 0
                and self.act_rng.random() < self.p_active()):
            chosen = self._active_choice()
            if chosen is not None:
                clipped = np.clip(chosen, self.sub_low, self.sub_high).astype(np.float32)  # an action of the box
                self.reg_stats["active_choices"] = self.reg_stats.get("active_choices", 0) + 1
                self.reg_stats["active_clipped"] = (self.reg_stats.get("active_clipped", 0)
                                                    + int(not np.allclose(clipped, chosen)))
                action = clipped
                self._attempt_active = True
        return action

    def search_radius(self) -> float:
        """The active choice's radius in raw latent units (see ``HACRegConfig.radius``)."""
        if self.hr.radius is not None:
            return self.hr.radius
        box = self.hr.subgoal_bound * self.offset_scale * self.hr.latent_scale  # the box's half-width, raw units
        if self.hr.offsets != "box":  # a box of about one attempt is smaller than the push: search half of it
            return max(box - self.hr.push, 0.5 * box)
        return max(box - self.hr.push, 1e-6)

    def novelty_of(self, z) -> np.ndarray:
        """Novelty of latent points: HESS's future count of their cell (``novelty="future"``; cells without a
        decision state fall back to their visit count), or the plain visit count (``"visits"``)."""
        visits = self.novelty.count(z)
        if self.hr.novelty == "visits" or not self.future_table:
            return visits
        keys = self.novelty.keys(z)
        return np.array([self.future_table.get(k, v) for k, v in zip(keys, visits, strict=True)])

    def update_future_table(self) -> None:
        """Recompute HESS's future counts along each stored episode's top-level decision states, current phi."""
        if not self._boundary:
            self.future_table = {}
            return
        eps = np.array([e for e, _ in self._boundary])
        z = self.rep(np.stack([s for _, s in self._boundary]))
        cuts = np.flatnonzero(np.diff(eps)) + 1
        self.future_table = reg.cell_future_counts(np.split(z, cuts), self.novelty)

    def p_active(self) -> float:
        """HESS's probability of an active choice, from the recent training success rate."""
        return reg.active_probability(float(np.mean(self._recent)) if self._recent else 0.0)

    def _active_choice(self) -> np.ndarray | None:
        idx = self.act_rng.integers(0, self._store_n, min(self.hr.candidates, self._store_n))
        cand = self.rep(self._store_s[idx])
        nov = self.novelty_of(cand)
        pot = self.potential.value(cand)
        scale = lambda x: x / x.max() if x.max() > 0 else x  # noqa: E731 - both terms in [0, 1]
        z_now = self._sub * self.hr.latent_scale
        z = reg.choose_subgoal(z_now, cand, scale(nov), scale(pot), self.search_radius(), self.hr.potential_weight,
                               self.hr.push)
        if z is None:
            return None
        z = z / self.hr.latent_scale
        return (z - self._sub) / self.offset_scale if self.hr.relative_subgoals else z

    # ------------------------------------------------------------------ the state store
    def _step_env(self, action):
        super()._step_env(action)
        if self._training:
            p = self._store_pos
            self._store_s[p] = self._state
            self._store_g[p] = self._goals[-1]
            self._store_ep[p] = self.train_episodes  # the episode being played (counted at its end)
            self._store_p[p] = 1.0  # a new state: top priority until phi has seen it
            self._store_pos = (p + 1) % self.hr.store_size
            self._store_n = min(self._store_n + 1, self.hr.store_size)

    def _stored(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The stored (states, task goals, episode ids, priorities) in time order."""
        n, pos = self._store_n, self._store_pos
        order = np.arange(n) if n < self.hr.store_size else (np.arange(n) + pos) % n
        return self._store_s[order], self._store_g[order], self._store_ep[order], order

    # ------------------------------------------------------------------ the episode
    def run_episode(self, env, train, seed=None, on_step=None, *, update=True):
        """HAC's episode (see the module docstring). Extra stats, per episode, for the top level's subgoals chosen
        by its policy (``policy``) and by the active choice (``active``, training only): ``l{top}_hit_{kind}`` (share
        reached by level 0) and ``l{top}_miss_dist_{kind}`` (mean raw-latent distance from the target at the
        attempt's end); evaluation episodes are tallied for :meth:`diagnostics` (``eval_l{top}_*``)."""
        self._attempt_goal, self._attempt_active = None, False
        self._split: dict[str, list[float]] = {}
        first = self._store_pos
        stats = super().run_episode(env, train, seed=seed, on_step=on_step, update=update)
        top = self.config.levels - 1
        if not train:
            for kind, (hit, n, dist) in self._split.items():
                acc = self._eval_split.setdefault(kind, [0.0, 0.0, 0.0])
                acc[0], acc[1], acc[2] = acc[0] + hit, acc[1] + n, acc[2] + dist
            return stats
        for kind, (hit, n, dist) in self._split.items():
            stats[f"l{top}_hit_{kind}"] = hit / n
            stats[f"l{top}_miss_dist_{kind}"] = dist / n
        n_new = stats["steps"]
        rows = (first + np.arange(n_new)) % self.hr.store_size
        # counted with the phi of their time, as HESS's counts are; phi's stability keeps old cells meaningful
        self.novelty.add(self.rep(self._store_s[rows]))
        self._recent.append(stats["is_success"])
        if self.rep.due(self.train_episodes):
            stats.update(self.update_representation())
        if self.hr.novelty == "future" and self.train_episodes % self.hr.future_every == 0:
            self.update_future_table()
        stats["p_active"] = self.p_active()
        stats.update(self.reg_stats)
        self.reg_stats = {}
        return stats

    def diagnostics(self, n: int = 1024) -> dict[str, float]:
        """HAC's instruments, plus the top level's subgoal hit rate and final latent miss distance over the
        evaluation episodes played since the last call (``eval_l{top}_hit_policy``, ``eval_l{top}_miss_dist_policy``;
        greedy evaluation makes no active choices, so only ``policy`` appears; training splits are in the stats)."""
        out = super().diagnostics(n)
        top = self.config.levels - 1
        for kind, (hit, cnt, dist) in self._eval_split.items():
            if cnt:
                out[f"eval_l{top}_hit_{kind}"] = hit / cnt
                out[f"eval_l{top}_miss_dist_{kind}"] = dist / cnt
        self._eval_split = {}
        return out

    def update_representation(self) -> dict[str, float]:
        """One round of phi learning on the stored states (slowness + stability, prioritised)."""
        states, goals, eps, order = self._stored()
        rank = None
        if self.hr.ranking == "critic":
            rank = -self.top_values(states, goals)  # highest value = best fitted
        out = self.rep.update(states, eps, self._store_p[order], rank=rank, episode=self.train_episodes)
        self._store_p[order] = out["priorities"]
        result = {"phi_slowness_loss": float(np.mean(out["slowness_loss"][-50:])), "phi_updates": self.rep.updates,
                  "phi_drift": out["drift"], "phi_stable_weight": out["stable_weight"]}
        if out["stability_loss"]:
            result["phi_stability_loss"] = float(np.mean(out["stability_loss"][-50:]))
        # one level-0 attempt's latent reach under the new phi (phi_bar units): the instrument of offsets="measured"
        reach = reg.attempt_reach(self.phi_bar(states), eps, self.levels[0].H)
        result["phi_attempt_reach"] = reach
        if self.hr.offsets == "measured" and reach > 0:
            self.offset_scale = reach * self.hr.reach_multiple / self.hr.subgoal_bound
        result["offset_scale"] = self.offset_scale
        return result

    def top_values(self, states, goals) -> np.ndarray:
        """Q_top(s, g, pi_top(s, g)) for arrays of states and task goals (the critic's evaluation)."""
        learner = self.levels[-1].learner
        out = []
        with torch.no_grad():
            for i in range(0, len(states), 8192):
                s, g = torch.as_tensor(states[i:i + 8192]), torch.as_tensor(goals[i:i + 8192])
                a = learner.actor(s, g)
                a = a[0] if isinstance(a, tuple) else a
                q = learner.critic(obs=s, action=a, goal=g)   # by name: goal and action often share a size
                q = q[0] if isinstance(q, tuple) else q
                out.append(q.reshape(-1).numpy())
        return np.concatenate(out) if out else np.zeros(0)

    def _recompute_hook(self, level: int, batch: dict) -> dict | None:
        """Level 0: reward and terminated from the current phi (penalties live above level 0)."""
        if level != 0 or not self.hr.recompute_rewards:
            return None
        achieved = self.phi_bar(batch["next_obs"])
        hit = success_reward(achieved, batch["goal"], self.sub_threshold)
        stale = float(np.mean(hit != batch["reward"]))  # stored rewards are the hit test of the phi of their time
        if self.hr.low_reward == "dense":
            kappa = self.hr.latent_scale
            batch["reward"] = reg.dense_reward(achieved * kappa, np.asarray(batch["goal"]) * kappa, self.hr.dense_scale)
        else:
            batch["reward"] = hit
        batch["terminated"] = (hit == 0.0).astype(np.float32)
        return {"stale_reward_share": stale}

    def _markers(self):
        return []  # level 0's goals are latent points: nothing to draw in the arena

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        return {**super().state_dict(), "representation": self.rep.state_dict(), "offset_scale": self.offset_scale}

    def load_state_dict(self, state: dict) -> None:
        if "representation" not in state:
            raise ValueError("this checkpoint has no subgoal representation phi: it was saved by plain HAC/CHAC, "
                             "not hac-reg or rchac")
        super().load_state_dict(state)
        self.rep.load_state_dict(state["representation"])
        self.offset_scale = float(state.get("offset_scale", 1.0))  # saved before the field: offsets were "box"

    def resume_state(self) -> dict:
        states, goals, eps, order = self._stored()
        return {**super().resume_state(), "store": {"s": states, "g": goals, "ep": eps, "p": self._store_p[order]},
                "novelty": dict(self.novelty.counts), "potential": dict(self.potential.total),
                "recent": list(self._recent), "act_rng": self.act_rng.bit_generator.state,
                "boundary": list(self._boundary), "future_table": dict(self.future_table)}

    def load_resume_state(self, state: dict) -> None:
        super().load_resume_state(state)
        st = state["store"]
        n = len(st["s"])
        self._store_s[:n], self._store_g[:n], self._store_ep[:n], self._store_p[:n] = st["s"], st["g"], st["ep"], st["p"]
        self._store_n, self._store_pos = n, n % self.hr.store_size
        self.novelty.counts.clear()
        self.novelty.counts.update(state["novelty"])
        self.potential.total.clear()
        self.potential.total.update(state["potential"])
        self._recent.clear()
        self._recent.extend(state["recent"])
        self.act_rng.bit_generator.state = state["act_rng"]
        self._boundary.clear()
        self._boundary.extend(state.get("boundary", []))
        self.future_table = dict(state.get("future_table", {}))


class RCHAC(HACReg):
    """HAC + learned subgoal space + CHAC's per-level curiosity (the RCHAC report's combination)."""

    def __init__(self, env, config, learner_config, reg_config, hr_config, curiosity_config, seed: int = 0):
        super().__init__(env, config, learner_config, reg_config, hr_config, seed=seed)
        self.curiosity_config = curiosity_config
        # attached after the reward recomputation: curiosity mixes with the reward of the current phi
        self.curiosity = _curiosity.attach(self, curiosity_config, seed)

    def state_dict(self) -> dict:
        return {**super().state_dict(), "curiosity": [c.state_dict() for c in self.curiosity]}

    def load_state_dict(self, state: dict) -> None:
        if "curiosity" not in state:
            raise ValueError("this checkpoint has no forward models: it was saved by hac-reg, not rchac")
        super().load_state_dict(state)
        for c, s in zip(self.curiosity, state["curiosity"], strict=True):
            c.load_state_dict(s)


#: the ``--set`` overrides of the HESS-faithful set-up of hac-reg (docs/reference.md section 4): HESS's dense
#: low-level reward, anchors ranked by the triplet loss, the active choice, phi trained 50,000 steps at 1e-4 per
#: round; offsets scaled to one attempt's measured reach (HESS's own box is far larger, its dense reward makes
#: distant targets learnable; this package's sparse default cannot)
HESS_SETUP = {"hac_reg.low_reward": "dense", "hac_reg.dense_scale": "0.1", "hac_reg.ranking": "loss",
              "hac_reg.active": "true", "hac_reg.offsets": "measured", "regularisation.lr": "1e-4",
              "regularisation.steps_per_update": "50000"}


# ------------------------------------------------------------------------------- registration

def _specs() -> dict[str, AlgoSpec]:
    base = _hac.SPEC

    def defaults_reg(env, preset):
        return {**base.defaults(env, preset), "regularisation": reg.RegularisationConfig(), "hac_reg": HACRegConfig()}

    def defaults_rchac(env, preset):
        return {**defaults_reg(env, preset), "hac_reg": HACRegConfig(ranking="critic"),
                "curiosity": _curiosity.CuriosityConfig()}

    def build_reg(env, s, seed):
        cfg = s["hac"]
        return HACReg(env, cfg, s[cfg.learner], s["regularisation"], s["hac_reg"], seed=seed)

    def build_rchac(env, s, seed):
        cfg = s["hac"]
        return RCHAC(env, cfg, s[cfg.learner], s["regularisation"], s["hac_reg"], s["curiosity"], seed=seed)

    common = {"default_steps": base.default_steps, "train_defaults": base.train_defaults}
    return {"hac-reg": AlgoSpec(defaults_reg, build_reg, doc="HAC in a learned, stable subgoal "
                                       "space (HESS's representation, Li et al. 2022)", **common),
            "rchac": AlgoSpec(defaults_rchac, build_rchac, doc="RCHAC: HAC + HESS's representation "
                                     "+ CHAC's curiosity, anchored states ranked by the critic", **common)}


#: the entries of :data:`hrl_edu.algorithms.ALGORITHMS` this module defines
ALGORITHM_SPECS = _specs()

__all__ = ["HACReg", "HACRegConfig", "RCHAC", "RANKINGS", "NOVELTIES", "POTENTIALS", "LOW_REWARDS", "OFFSETS",
           "HESS_SETUP"]
