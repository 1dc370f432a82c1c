r"""Hierarchical Actor-Critic (HAC): a hierarchy of goal-conditioned policies trained in parallel.

Levy, Konidaris, Platt & Saenko, "Learning Multi-Level Hierarchies with Hindsight", ICLR 2019
(arXiv:1712.00948). Implementation details follow the authors' code and CHAC's PyTorch port
(``docs/reference.md`` section 2); where they differ, :class:`HACConfig` has a documented switch.

Idea
----
Level :math:`i` of a :math:`k`-level hierarchy is a goal-conditioned policy
:math:`\pi_i(s, g_i)`. The top level gets the task goal; every other level gets its goal
from the level above, as a **subgoal** (a point of the subgoal space, e.g. an ``[x, y]``
position), and has at most :math:`H_i` actions to reach it. Level 0's actions are the
env's actions. Learning all levels *at the same time* is hard because the levels above see a
non-stationary world: what a subgoal leads to changes as the level below learns. HAC makes
each level's transitions look as if the level below were already optimal, with three kinds
of replayed transition.

The three transition kinds (level :math:`i`, goal :math:`g_i`, action :math:`a_i` taken in
:math:`s`, state :math:`s'` after the action (after level :math:`i-1` returned), and
:math:`\phi_i` = the level's "achieved goal" map: ``project_to_subgoal`` below the top,
the env's ``achieved_goal`` at the top):

1. **Hindsight action** (Alg. 1 L13-L15). If the level below missed the subgoal, pretend the
   subgoal was where it actually went. Then the transition is what an *optimal* lower level
   would have produced:

   .. math::

       \tilde a_i = \begin{cases} a_i & i = 0 \text{ or } a_i \text{ reached} \\
                                  \mathrm{project\_to\_subgoal}(s') & \text{otherwise} \end{cases},
       \qquad r = \begin{cases} 0 & \phi_i(s') \approx g_i \\ -1 & \text{otherwise} \end{cases},
       \qquad \text{terminated} = [r = 0]

2. **Hindsight goal** (Alg. 1 L16, L19). At the end of the attempt, replay its hindsight-action
   transitions again with goals the level did reach, :math:`g' = \phi_i(s'_{t'})` for
   :math:`t'` chosen by a HER strategy (:mod:`hrl_edu.her`), rewards recomputed:
   :math:`r'_t = r(\phi_i(s'_t), g')`, terminated :math:`= [r'_t = 0]`.

3. **Subgoal testing** (Alg. 1 L8, L11-L12). With probability :math:`\lambda` a subgoal is
   *tested*: every level below acts greedily (no noise, no random actions). If it is still
   missed, the level is told the subgoal was bad:

   .. math:: (s,\; g_i,\; a_i,\; r = -H_i,\; s',\; \text{terminated} = 1)

   Without this, hindsight actions only ever show subgoals that *were* reached and the level
   would happily propose unreachable ones (inside a wall).

Critic bound. With rewards in :math:`\{-1, 0\}` and at most :math:`H_i` actions per attempt the
return lies in :math:`[-H_i, 0]`, and the penalty is :math:`-H_i`. Each level's critic is
:math:`Q_i = -H_i \cdot \sigma(\cdot)` (:class:`hrl_edu.nets.Critic` with ``q_bound = H_i``),
no target networks, optionally with the TD target clipped to :math:`[-H_i, 0]` (Levy).
TRAP: 0 (goal reached) and :math:`-H_i` (the penalty, and every clipped target) are the sigmoid's
asymptotes, so regressing onto them drives the critic's logits towards :math:`\pm\infty`, where
:math:`\partial Q / \partial a \approx 0` and the actor stops learning. ``q_slack`` (in the
learner's config) widens the range so both ends sit at finite logits; :meth:`HAC.diagnostics`
measures the share of saturated logits.

Algorithm 1 (the paper's, in our words; the line numbers are cited in the code)
--------------------------------------------------------------------------------
::

     1  for each episode: s <- reset(), g <- task goal; TRAIN-LEVEL(k-1, s, g); update every level
     2  function TRAIN-LEVEL(i, s, g_i):
     3      attempts <- 0
     4      repeat (until H_i attempts, or g_n reached for some n >= i, or the episode ends):
     5          explore <- training and level i is not inside a subgoal test
     6          a_i <- pi_i(s, g_i) (+ noise / a random action if explore)
     7          if i > 0:
     8              test <- (inside a test) or (training and U(0,1) < lambda)
     9              s' <- TRAIN-LEVEL(i-1, s, a_i)         (every level below greedy if test)
    10          else: s' <- env.step(a_0)
    11          if i > 0 and a_i was missed by level i-1:
    12              if test: store (s, g_i, a_i, -H_i, s', terminated=1)          [subgoal test]
    13              a_i <- project_to_subgoal(s')                               [hindsight action]
    14          r <- 0 if g_i reached at s' else -1
    15          store (s, g_i, a_i, r, s', terminated = [r == 0])              [hindsight action]
    16          keep (s, a_i, s', phi_i(s')) for hindsight goals
    17          s <- s', attempts <- attempts + 1
    18      end repeat
    19      store the attempt's hindsight-goal transitions (HER over lines 15-16)  [hindsight goal]
    20      return s'

"Missed" (L11) means level :math:`i-1` used all its :math:`H_{i-1}` actions without reaching
the subgoal, as in Levy's code (``maxed_out``): a level cut short because a higher goal was
reached, or because the env's time ran out, has not been given a fair test.

Training schedule: after every training episode, ``updates_per_episode`` updates per level on
batches drawn uniformly from that level's buffer (after ``learning_starts_episodes``
episodes, and once the buffer holds ``min_buffer_size`` transitions). Hindsight goals are
relabelled when they are *stored* (end of each attempt), so a buffer holds exactly the
transitions the level learns from, each tagged with its kind (:func:`episode_transitions`).

Greedy evaluation (``train=False``): no noise and no subgoal tests at any level, nothing
stored; as in Levy's test mode the top level may keep proposing subgoals until the env's
time limit (``eval_until_timeout``), while training stops it after :math:`H_{top}` subgoals.

What to expect on ``PointFourRooms-v0`` (2 levels): without target networks (the papers' setting) a
level-0 critic can saturate at :math:`Q \approx 0` and never recover, so hrl-edu's default keeps them
(``tests/test_hac.py``'s learning check uses that; the seeds' numbers are in docs/reference.md section 8).

Shapes (``S`` = ``obs["observation"]`` size, ``G`` = task goal size, ``U`` = subgoal size,
``A`` = env action size)
---------------------------------------------------------------------------------------------
=========  =================  ==================  ============================================
level      goal it receives   action it outputs   achieved-goal map :math:`\phi_i`
=========  =================  ==================  ============================================
0 (<top)   ``(U,)`` subgoal   ``(A,)`` env action ``project_to_subgoal(s)``, threshold ``subgoal_threshold``
0<i<top    ``(U,)`` subgoal   ``(U,)`` subgoal    ``project_to_subgoal(s)``, threshold ``subgoal_threshold``
top        ``(G,)`` task goal ``(U,)`` subgoal    ``obs["achieved_goal"]``, reward ``env.compute_reward``
=========  =================  ==================  ============================================

(With one level the top *is* level 0: goal ``(G,)``, action ``(A,)``; that is DDPG + HER.)
Every level observes the full state ``s`` ``(S,)``. Each level's buffer stores rows
``obs (S,)``, ``goal``, ``action``, ``reward ()``, ``next_obs (S,)``, ``terminated ()`` and
``kind ()`` (int8: 0 hindsight action, 1 hindsight goal, 2 subgoal test).

CRITICAL traps
--------------
* A time limit (``truncated``) ends the episode at *every* level and is never stored as
  ``terminated``: only "this level's goal was reached" and the subgoal-testing penalty are
  terminal.
* Subgoals are **absolute** points of the subgoal space (not offsets from the state).
* Hindsight goals are achieved goals of the *next* state :math:`\phi_i(s'_{t'})`.
* The penalty is stored with the *original* subgoal :math:`a_i`, not the hindsight action:
  it is a statement about the action that was proposed.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np

from hrl_edu import her, render
from hrl_edu.agent import AlgoSpec, check_goal_env
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.envs.base import success_reward
from hrl_edu.envs.contract import contract
from hrl_edu.replay import EpisodeReplay
from hrl_edu.sac import SAC, SACConfig

__all__ = [
    "HAC",
    "HACConfig",
    "KINDS",
    "PRESETS",
    "buffer_capacity",
    "default_time_scales",
    "episode_transitions",
    "goal_reward",
    "hindsight_action",
    "hindsight_goal_transitions",
    "subgoal_penalty",
    "window_goal_indices",
]

#: transition kinds, by their code in a buffer's ``kind`` field
KINDS = ("hindsight_action", "hindsight_goal", "subgoal_test")
HINDSIGHT_ACTION, HINDSIGHT_GOAL, SUBGOAL_TEST = 0, 1, 2

#: learner name -> (learner class, config class)
LEARNERS = {"ddpg": (DDPG, DDPGConfig), "sac": (SAC, SACConfig)}

#: hindsight-goal strategies: the HER ones plus Levy's "hac"
HINDSIGHT_GOALS = (*her.STRATEGIES, "hac")


def default_time_scales(levels: int) -> tuple[int, ...]:
    """Default ``H`` per level (level 0 first), chosen so that ``prod(H) >= 500`` (PointFourRooms' limit).

    1 level: ``(500,)`` (a flat learner with the whole episode); 2: ``(20, 25)`` (20 primitive
    steps of ~0.1 units cover a 1.9-unit room; 25 subgoals fill the 500 steps); 3: ``(8, 8, 8)``;
    more: ``ceil(500 ** (1 / levels))`` each.
    """
    table = {1: (500,), 2: (20, 25), 3: (8, 8, 8)}
    if levels in table:
        return table[levels]
    return (int(math.ceil(500 ** (1.0 / levels))),) * levels


@dataclass
class HACConfig:
    """Hyperparameters of :class:`HAC`. Defaults: the papers' (Levy's ant / CHAC), adjusted for the point mass as noted."""

    levels: int = 2
    """Number of levels k (1 = flat DDPG + HER; the papers use 2 or 3)."""
    time_scales: tuple[int, ...] = (20, 25)
    """H per level, level 0 first: the most actions level i takes for one goal. One entry per level
    (checked when the agent is built). The papers use one H for all levels (Levy ant 10, CHAC 27);
    (20, 25) fits the point mass: 20 steps of ~0.1 units cross a room, 20 * 25 = the 500-step limit.
    While time_scales is still a default, changing ``levels`` replaces it with
    :func:`default_time_scales` for the new number of levels."""
    learner: str = "ddpg"
    """Learner at every level: "ddpg" (HAC's choice) or "sac" (its own section configures it)."""
    subgoal_test_prob: float = 0.3
    """lambda: probability that a subgoal is tested (all lower levels greedy; -H_i if missed). Levy, CHAC: 0.3."""
    hindsight_goal: str = "future"
    """Hindsight-goal strategy per attempt: "future" | "final" | "episode" (HER, ``n_sampled_goal`` goals per
    transition) or "hac" (Levy: the last transition plus uniform ones, each relabelling the whole attempt,
    ``n_hindsight_goals`` goals). "future" learns faster on the point mass."""
    n_sampled_goal: int = 4
    """Hindsight goals per transition for "future" / "final" / "episode" (HER's k)."""
    n_hindsight_goals: int = 2
    """Goals per attempt for "hac" (Levy's num_replay_goals = 2: one uniform index plus the last)."""
    updates_per_episode: int = 40
    """Gradient updates per level after each training episode (Levy num_updates, CHAC n_train_batches: 40)."""
    l0_updates_per_episode: int | None = None
    """Level 0's updates per episode; None = ``updates_per_episode``. Level 0 stores ``prod(H[1:])`` times
    more transitions per episode than the top level (the ant: 25x), so one count for all levels gives it
    few updates per transition: 40 per 500-step episode is 0.08 updates per env step."""
    batch_size: int = 1024
    """Transitions per update, drawn uniformly from the level's buffer (Levy, CHAC: 1024)."""
    buffer_episodes: int = 500
    """Episodes of transitions each buffer holds: capacity_i = transitions per attempt * attempts per
    episode * buffer_episodes (Levy's episodes_to_store = 500), see :func:`buffer_capacity`."""
    max_buffer_size: int = 1_000_000
    """Cap on any level's buffer capacity (Levy: 1e7). 1e6 keeps memory and resume files small."""
    learning_starts_episodes: int = 10
    """Training episodes before the first update (Levy 25-30, CHAC 30). 10 on the point mass: its
    full 500-step episodes fill the buffers quickly, and 30 would waste a fifth of a short run."""
    min_buffer_size: int = 250
    """A level updates only once its buffer holds more than this many transitions (Levy: 250)."""
    clip_target: bool = True
    """Clip the TD target to [-H_i, 0] (Levy: True; CHAC: False). TRAP: this keeps targets inside the
    critic's range but puts many of them exactly ON its ends (0, -H_i), the sigmoid's asymptotes, which
    pushes the logits towards +-infinity (saturation; dQ/da ~ 0). The critic's ``q_slack`` avoids that."""
    atomic_noise: float = 0.2
    """Level 0's Gaussian exploration noise std, as a fraction of the action half-range (Levy ant, CHAC: 0.2)."""
    subgoal_noise: float = 0.2
    """Higher levels' noise std, as a fraction of the subgoal-space half-range (Levy ant, CHAC: 0.2)."""
    random_action_prob: float = 0.3
    """When exploring, probability of a uniform random action/subgoal instead (Levy ant, CHAC: 0.3).
    The noise fields apply to DDPG; SAC explores by sampling its policy."""
    gamma: float = 0.98
    """Discount at every level (Levy's and CHAC's critics: 0.98)."""
    subgoal_radius: float | None = None
    """None = HAC: absolute subgoals anywhere in the subgoal space. R > 0: *relative* subgoals on the position
    dimensions (the env's ``subgoal_position_dims``, else every dimension), as in HIRO (Nachum et al. 2018):
    a level above 0 outputs an offset in [-R, R] from where its attempt starts, level i-1 gets start + offset,
    and the hindsight action is the achieved offset (clipped to +-R). Other dimensions stay absolute.
    Why: an untrained top level proposes points across the arena (and its noise, 0.2 of the half-range, is
    2.35 m on the ant's 11.75 m box), level 0 cannot reach them in H_0 actions, and its critic learns that
    nothing it does matters; the greedy ant then stands still. Offsets keep proposals, random ones included,
    spread over what level 0 can reach. Not used by hac-reg / rchac, which have their own offsets."""
    l0_goal_horizon: int = 0
    """Where level 0's hindsight goals come from (below the top level only). 0 = HAC: the achieved
    subgoals of the same attempt (at most H_0 steps ahead). N > 0 = the next N primitive steps of the
    *episode*, across attempt boundaries (HER's "future" within that window, ``n_sampled_goal`` goals
    per transition; ``hindsight_goal`` is not used at level 0). Why: if the body moves less than the
    subgoal threshold in H_0 steps under exploration (the ant: ~0.4 against 0.5), nearly every
    same-attempt goal is already met at the start and teaches nothing about moving."""
    eval_until_timeout: bool = True
    """Greedy evaluation only: the top level keeps proposing subgoals until its goal is reached or the env's
    time limit ends the episode, instead of stopping after H_top subgoals (Levy's test mode). Training
    always stops at H_top. Without a time limit on the env (``env.spec.max_episode_steps`` unset) H_top applies."""

    def __post_init__(self):
        # Runs after every ``--set`` too (train.apply_overrides), so it checks each field on its own
        # and leaves the levels/time_scales *length* check to check_lengths() (agent build time):
        # `--set levels=3 --set time_scales=10,10,10` passes through a state with 3 levels, 2 scales.
        if isinstance(self.levels, bool) or not isinstance(self.levels, (int, np.integer)) or self.levels < 1:
            raise ValueError(
                f"levels must be an int >= 1 (1 = flat, 2 or 3 as in the papers); got {self.levels!r}"
            )
        self.levels = int(self.levels)
        try:
            scales = tuple(self.time_scales)
        except TypeError:
            raise ValueError(
                f"time_scales must be a tuple of ints >= 1, one per level; got {self.time_scales!r}"
            ) from None
        if not scales or any(isinstance(h, bool) or not float(h).is_integer() or h < 1 for h in scales):
            raise ValueError(
                f"time_scales must be ints >= 1, one per level (level 0 first); got {self.time_scales!r}"
            )
        scales = tuple(int(h) for h in scales)
        if len(scales) != self.levels and scales == default_time_scales(len(scales)):
            scales = default_time_scales(self.levels)  # still a default: follow the number of levels
        self.time_scales = scales
        if self.learner not in LEARNERS:
            raise ValueError(f"learner must be one of {sorted(LEARNERS)}; got {self.learner!r}")
        if self.hindsight_goal not in HINDSIGHT_GOALS:
            raise ValueError(
                f"hindsight_goal must be one of {list(HINDSIGHT_GOALS)}; got {self.hindsight_goal!r}"
            )
        for name in ("subgoal_test_prob", "random_action_prob", "gamma"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be in [0, 1]; got {getattr(self, name)!r}")
        for name, low in (
            ("n_sampled_goal", 0),
            ("n_hindsight_goals", 1),
            ("updates_per_episode", 0),
            ("batch_size", 1),
            ("buffer_episodes", 1),
            ("max_buffer_size", 1),
            ("learning_starts_episodes", 0),
            ("min_buffer_size", 0),
            ("l0_goal_horizon", 0),
        ):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"{name} must be an int >= {low}; got {value!r}")
        if self.l0_updates_per_episode is not None and (
            isinstance(self.l0_updates_per_episode, bool) or not float(self.l0_updates_per_episode).is_integer()
            or self.l0_updates_per_episode < 0
        ):
            raise ValueError(f"l0_updates_per_episode must be None or an int >= 0; got {self.l0_updates_per_episode!r}")
        if self.l0_updates_per_episode is not None:
            self.l0_updates_per_episode = int(self.l0_updates_per_episode)
        if self.subgoal_radius is not None:
            r = float(self.subgoal_radius)
            if not (math.isfinite(r) and r > 0):
                raise ValueError(f"subgoal_radius must be None or a finite number > 0; got {self.subgoal_radius!r}")
            self.subgoal_radius = r
        for name in ("atomic_noise", "subgoal_noise"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0; got {getattr(self, name)!r}")

    def check_lengths(self) -> None:
        """Raise ``ValueError`` unless ``time_scales`` has exactly one H per level."""
        if len(self.time_scales) != self.levels:
            example = ",".join(str(h) for h in default_time_scales(self.levels))
            raise ValueError(
                f"time_scales={self.time_scales} has {len(self.time_scales)} entries but levels={self.levels}; "
                f"give one H per level, level 0 first, e.g. --set time_scales={example}"
            )


#: Named hyperparameter sets: {preset: {section: {field: value}}}: the switches where Levy's and CHAC's
#: code differ, and "tuned" (the learnability runs of tutorial 04); per-task values: :func:`task_preset`.
PRESETS: dict[str, dict[str, dict]] = {
    # The papers' code: no target networks (Levy's README: "Removed Target Networks").
    "levy": {
        "hac": {"hindsight_goal": "hac", "n_hindsight_goals": 2, "clip_target": True},
        "ddpg": {"use_target_networks": False},
    },
    "chac": {
        "hac": {
            "hindsight_goal": "hac",
            "n_hindsight_goals": 2,
            "clip_target": False,
            "time_scales": (27, 27),
        },
        "ddpg": {"use_target_networks": False},
    },
    # The learnability set-up (data/runs/learn_*, tutorial 04): 2 levels, smaller batches and
    # per-task update counts and time scales in task_preset(task, "tuned"). Unlike "levy"/"chac" it keeps
    # hrl-edu's default target networks (DDPG tau 0.05; the deviation is explained in _defaults); stated here
    # so the preset does not depend on that default.
    "tuned": {
        "hac": {"levels": 2, "batch_size": 256},
        "ddpg": {"use_target_networks": True},
    },
}


# -------------------------------------------------------------------------------------------------
# Pure helpers: the math of the three transition kinds
# -------------------------------------------------------------------------------------------------


def goal_reward(reached: bool) -> tuple[float, float]:
    """``(reward, terminated)`` of a level's transition: ``(0, 1)`` if its goal was reached, else ``(-1, 0)``."""
    return (0.0, 1.0) if reached else (-1.0, 0.0)


def hindsight_action(level: int, action, reached: bool, achieved_subgoal) -> np.ndarray:
    """The action stored in a hindsight-action transition (Alg. 1 L13).

    Level 0: the executed action. Level i > 0: the subgoal ``action`` if the level below
    ``reached`` it, else ``achieved_subgoal`` = ``project_to_subgoal(s')``, the subgoal that was
    actually reached. Returns a new float32 array.

    >>> hindsight_action(1, [1.0, 1.0], False, [0.2, 0.5])
    array([0.2, 0.5], dtype=float32)
    """
    if level == 0 or reached:
        return np.array(action, dtype=np.float32)
    return np.array(achieved_subgoal, dtype=np.float32)


def subgoal_penalty(tested: bool, missed: bool, horizon: int) -> tuple[float, float] | None:
    """``(reward, terminated)`` of the subgoal-testing transition (Alg. 1 L12), or ``None`` if none is stored.

    Only a subgoal that was *tested* and *missed* is penalised, with ``-H_i`` (``horizon``, the
    proposing level's time scale: the bottom of its critic's range) and ``terminated = 1``, so the
    TD target is the penalty itself (no bootstrapping).

    >>> subgoal_penalty(True, True, 25), subgoal_penalty(True, False, 25), subgoal_penalty(False, True, 25)
    ((-25.0, 1.0), None, None)
    """
    if tested and missed:
        return -float(horizon), 1.0
    return None


def hindsight_goal_transitions(
    next_achieved: np.ndarray,
    reward_fn: Callable,
    rng: np.random.Generator,
    strategy: str = "future",
    n_sampled_goal: int = 4,
    n_hindsight_goals: int = 2,
) -> dict[str, np.ndarray]:
    r"""Hindsight-goal relabelling of one attempt of ``T`` transitions (Alg. 1 L19), pure.

    Args:
        next_achieved: ``(T, goal_dim)``, :math:`\phi_i(s'_t)` of each transition of the attempt.
        reward_fn: vectorised ``reward_fn(achieved, desired, info) -> (n,)`` in {-1, 0}.
        rng: all randomness comes from it.
        strategy: "future" / "final" / "episode": ``n_sampled_goal`` goals per transition, indices
            from :mod:`hrl_edu.her` (``future`` inclusive of t); "hac": ``n_hindsight_goals`` goal
            indices per attempt (:func:`hrl_edu.her.hac_goal_indices`: uniform ones plus the last),
            each relabelling *every* transition (:func:`hrl_edu.her.hac_relabel_episode`).

    Returns:
        a dict: ``row`` (n,) int64 index of the source transition in the attempt, ``goal`` (n, goal_dim),
        ``reward`` (n,) and ``terminated`` (n,), with :math:`g' = \phi_i(s'_{t'})`,
        :math:`r = r(\phi_i(s'_t), g')` and terminated :math:`= [r = 0]`.
    """
    next_achieved = np.asarray(next_achieved, dtype=np.float32)
    T = next_achieved.shape[0]
    if strategy == "hac":
        goal_idx = her.hac_goal_indices(T, rng, n_goals=n_hindsight_goals)
        episode = {"next_achieved_goal": next_achieved, "row": np.arange(T)}
        eps = her.hac_relabel_episode(episode, goal_idx, reward_fn, goal_key="goal")
        return {
            "row": np.concatenate([ep["row"] for ep in eps]).astype(np.int64),
            "goal": np.concatenate([ep["goal"] for ep in eps]).astype(np.float32),
            "reward": np.concatenate([ep["reward"] for ep in eps]).astype(np.float32),
            "terminated": np.concatenate([ep["terminated"] for ep in eps]).astype(np.float32),
        }
    strategy_fn = her.get_strategy(strategy)
    rows = np.repeat(np.arange(T, dtype=np.int64), n_sampled_goal)  # k copies of every transition
    n = rows.size
    if n == 0:
        return {
            "row": rows,
            "goal": np.zeros((0, next_achieved.shape[1]), np.float32),
            "reward": np.zeros(0, np.float32),
            "terminated": np.zeros(0, np.float32),
        }
    # The attempt is one "episode" of a ring of size T starting at slot 0.
    goal_idx = strategy_fn(rows, np.zeros(T, np.int64), np.full(T, T, np.int64), T, rng)
    batch = {
        "goal": np.zeros((n, next_achieved.shape[1]), np.float32),
        "next_achieved_goal": next_achieved[rows],
        "reward": np.zeros(n, np.float32),
        "terminated": np.zeros(n, np.float32),
    }
    # HAC: a hindsight goal that is reached ends the level's task -> terminated = [r == 0].
    out = her.relabel(
        batch,
        next_achieved[goal_idx],
        np.ones(n, bool),
        reward_fn,
        terminate_on_success=True,
        goal_key="goal",
    )
    return {"row": rows, "goal": out["goal"], "reward": out["reward"], "terminated": out["terminated"]}


def window_goal_indices(rows: np.ndarray, T: int, horizon: int, rng: np.random.Generator) -> np.ndarray:
    r"""Goal indices :math:`t' \sim U\{t, ..., \min(t + horizon, T - 1)\}` for each row ``t`` (pure, vectorised).

    >>> window_goal_indices(np.array([0, 3, 9]), 10, 0, np.random.default_rng(0)).tolist()
    [0, 3, 9]
    """
    rows = np.asarray(rows, np.int64)
    last = np.minimum(rows + horizon, T - 1)
    return rows + np.floor(rng.random(rows.size) * (last - rows + 1)).astype(np.int64)


def buffer_capacity(level: int, config: HACConfig) -> int:
    r"""Transitions level ``level``'s buffer holds (the rule of docs/reference.md section 2, with H per level).

    .. math::

        C_i = \min\Big(\text{max\_buffer\_size},\;
              \underbrace{H_i (1 + n_g) + \lceil \lambda H_i \rceil [i > 0]}_{\text{per attempt}}
              \cdot \underbrace{\textstyle\prod_{j > i} H_j}_{\text{attempts per episode}}
              \cdot \text{buffer\_episodes}\Big)

    with :math:`n_g` hindsight goals per transition (Levy: 3H = H actions + 2H goals, plus
    ``H/3`` penalties above level 0). Never below the worst case of one attempt,
    :math:`H_i (2 + n_g)`, so an attempt always fits.
    """
    config.check_lengths()
    H = config.time_scales
    n_goals = config.n_hindsight_goals if config.hindsight_goal == "hac" else config.n_sampled_goal
    per_attempt = H[level] * (1 + n_goals) + (
        math.ceil(config.subgoal_test_prob * H[level]) if level > 0 else 0
    )
    attempts = int(np.prod(H[level + 1 :], dtype=np.int64)) if level + 1 < len(H) else 1
    worst_attempt = H[level] * (2 + n_goals)
    return int(
        max(worst_attempt, min(config.max_buffer_size, per_attempt * attempts * config.buffer_episodes))
    )


# -------------------------------------------------------------------------------------------------
# The hierarchy
# -------------------------------------------------------------------------------------------------


class _Level:
    """One level: its learner, buffer, horizon, reward, and scratch space for the current attempt."""

    def __init__(self, index, H, learner, obs_dim, goal_dim, act_dim, reward_fn, capacity):
        self.index, self.H, self.learner, self.reward_fn = index, H, learner, reward_fn
        self.goal_dim, self.act_dim = goal_dim, act_dim
        fields = {
            "obs": (obs_dim,),
            "goal": (goal_dim,),
            "action": (act_dim,),
            "reward": (),
            "next_obs": (obs_dim,),
            "terminated": (),
            "kind": (),
        }
        self.buffer = EpisodeReplay(capacity, fields, dtypes={"kind": np.int8})
        # Scratch arrays for one attempt (at most H transitions; a level has one attempt at a time).
        f32 = np.float32
        self.s = np.zeros((H, obs_dim), f32)
        self.a = np.zeros((H, act_dim), f32)  # hindsight action
        self.r = np.zeros(H, f32)
        self.s2 = np.zeros((H, obs_dim), f32)
        self.d = np.zeros(H, f32)
        self.ag2 = np.zeros((H, goal_dim), f32)  # phi_i(s'), for hindsight goals
        self.pen_s = np.zeros((H, obs_dim), f32)
        self.pen_a = np.zeros((H, act_dim), f32)  # the original (missed) subgoal
        self.pen_s2 = np.zeros((H, obs_dim), f32)
        self.n = self.n_pen = 0


class HAC:
    """A k-level HAC agent with the interface of :class:`hrl_edu.flat.FlatAgent`.

    Parameters
    ----------
    env:
        A goal env (dict observation, vectorised ``compute_reward``). With 2+ levels its contract
        (read through its wrappers: :func:`hrl_edu.envs.contract`) must have ``subgoal_low``,
        ``subgoal_high``, ``subgoal_threshold`` and ``project_to_subgoal(state)``.
    config:
        A :class:`HACConfig`.
    learner_config:
        A :class:`~hrl_edu.ddpg.DDPGConfig` (or :class:`~hrl_edu.sac.SACConfig` for ``learner="sac"``)
        used as the template of every level's learner. HAC sets ``q_bound = H_i``, ``gamma``,
        ``clip_target`` and (DDPG) the exploration fields from ``config``: leave those at their
        defaults in the template. Default: ``DDPGConfig(use_target_networks=False)``.
    seed:
        Seeds every level's networks and exploration, and the agent's generator (subgoal tests,
        hindsight goals, batch sampling).

    Attributes
    ----------
    levels:
        ``levels[i].learner`` (the level's DDPG/SAC), ``levels[i].buffer`` (its
        :class:`~hrl_edu.replay.EpisodeReplay`), ``levels[i].H``.
    """

    def __init__(self, env: gym.Env, config: HACConfig | None = None, learner_config=None, seed: int = 0):
        self.config = cfg = config if config is not None else HACConfig()
        cfg.check_lengths()
        learner_cls, cfg_cls = LEARNERS[cfg.learner]
        if learner_config is None:
            learner_config = DDPGConfig(use_target_networks=False) if cfg.learner == "ddpg" else SACConfig()
        if not isinstance(learner_config, cfg_cls):
            raise ValueError(
                f"learner={cfg.learner!r} needs a {cfg_cls.__name__} as learner_config; got {type(learner_config).__name__}"
            )
        _check_template(learner_config, cfg)
        check_goal_env(env)
        space = env.observation_space
        self.obs_dim = space["observation"].shape[0]
        self.goal_dim = space["desired_goal"].shape[0]
        self.action_low = np.asarray(env.action_space.low, np.float32)
        self.action_high = np.asarray(env.action_space.high, np.float32)
        self.action_dtype = env.action_space.dtype
        u = contract(env)  # read through the wrappers: an adapter may supply the contract
        top = cfg.levels - 1
        self._position_dims = None
        if cfg.levels > 1:
            self.sub_low, self.sub_high, self.sub_threshold, self.project = self._subgoal_space(u)
            sub_threshold = self.sub_threshold

            def sub_reward(achieved, desired, info=None):
                return success_reward(achieved, desired, sub_threshold)
        else:
            self.sub_low = self.sub_high = self.sub_threshold = None
            self.project = None
            sub_reward = None
        self.sub_dim = 0 if self.sub_low is None else self.sub_low.size
        self.top_reward = u.compute_reward  # the top level is rewarded as the env rewards the task

        seeds = np.random.SeedSequence(seed).generate_state(cfg.levels + 1)
        self.rng = np.random.default_rng(int(seeds[-1]))
        self.levels: list[_Level] = []
        for i, H in enumerate(cfg.time_scales):
            goal_dim = self.goal_dim if i == top else self.sub_dim
            low, high = (self.action_low, self.action_high) if i == 0 else (self.sub_low, self.sub_high)
            if i > 0 and cfg.subgoal_radius is not None:  # offsets on the position dims: [-R, R]
                low, high = low.copy(), high.copy()
                low[self._rel_dims()], high[self._rel_dims()] = -cfg.subgoal_radius, cfg.subgoal_radius
            overrides = {"q_bound": float(H), "gamma": cfg.gamma, "clip_target": cfg.clip_target}
            if cfg.learner == "ddpg":
                overrides["noise_std"] = cfg.atomic_noise if i == 0 else cfg.subgoal_noise
                overrides["random_action_prob"] = cfg.random_action_prob
            level_cfg = dataclasses.replace(learner_config, **overrides)
            learner = learner_cls(self.obs_dim, goal_dim, low, high, level_cfg, seed=int(seeds[i]))
            reward_fn = self.top_reward if i == top else sub_reward
            self.levels.append(
                _Level(i, H, learner, self.obs_dim, goal_dim, low.size, reward_fn, buffer_capacity(i, cfg))
            )
        self.train_episodes = 0  # training episodes played (for learning_starts_episodes)
        self.env_steps = 0  # training env steps
        self.n_updates = 0  # update rounds done (one round = updates_per_episode per level)
        self._record: list[list[dict]] | None = None
        self._batch = None  # preallocated update batches, per level (built on first update)
        #: ``hook(level, batch) -> dict | None`` called on every sampled batch before the update (see :meth:`update`)
        self.batch_hooks: list[Callable[[int, dict], dict | None]] = []

    # ------------------------------------------------------------------------------ episode
    def run_episode(
        self,
        env: gym.Env,
        train: bool,
        seed: int | None = None,
        on_step: Callable | None = None,
        *,
        update: bool = True,
    ) -> dict:
        """Play one episode through the whole hierarchy (Alg. 1 L1). Returns its statistics.

        ``train=True``: explore, test subgoals, store the three transition kinds per level, then
        (``update``) do ``updates_per_episode`` updates per level. ``train=False``: greedy at every
        level, nothing stored, no subgoal tests. ``on_step(markers)`` is called before every
        primitive action and once at the end, with each level's current subgoal as a
        (goal-space point, rgba) pair (:func:`hrl_edu.render.level_rgba`).

        Stats: ``steps``, ``return``, ``is_success`` (the env's, at the last step); per level i >= 1
        ``l{i}_subgoal_success`` (share of its subgoals reached) and, when training,
        ``l{i}_penalty_share`` (share of its tested subgoals that were missed and penalised, when
        it tested any); ``l{i}_critic_loss``, ``l{i}_actor_loss``, ... (means of the updates, when
        there were any).
        """
        cfg = self.config
        top = cfg.levels - 1
        obs, info = env.reset(seed=seed)
        self._env, self._training, self._on_step = env, train, on_step
        self._steps, self._return, self._info, self._done = 0, 0.0, info, False
        self._state = obs["observation"]
        self._ag = obs["achieved_goal"]
        self._sub = self.project(self._state) if self.project is not None else None
        self._goals: list[np.ndarray | None] = [None] * cfg.levels
        self._status = np.zeros(cfg.levels, dtype=bool)  # goal of level j reached at the current state
        self._proposed = np.zeros(cfg.levels, np.int64)  # subgoals set by level j
        self._hit = np.zeros(cfg.levels, np.int64)  # ... reached by level j-1
        self._tested = np.zeros(cfg.levels, np.int64)
        self._penalised = np.zeros(cfg.levels, np.int64)
        self._ep0: list[tuple] = []  # level 0's attempts, for episode-wide hindsight goals (l0_goal_horizon)

        # Levy's test mode: in evaluation the top level may use the env's whole time limit.
        limited = getattr(env.spec, "max_episode_steps", None) is not None
        self._top_unbounded = (not train) and cfg.eval_until_timeout and limited
        self._run_level(top, np.asarray(obs["desired_goal"]), testing=False)
        if train and self._ep0:
            self._store_episode_goals_l0()
        if on_step is not None:
            on_step(self._markers())

        stats = {
            "steps": self._steps,
            "return": self._return,
            "is_success": float(self._info.get("is_success", 0.0)),
        }
        for j in range(1, cfg.levels):
            if self._proposed[j]:
                stats[f"l{j}_subgoal_success"] = float(self._hit[j] / self._proposed[j])
            if train and self._tested[j]:
                stats[f"l{j}_penalty_share"] = float(self._penalised[j] / self._tested[j])
        if train:
            self.env_steps += self._steps
            self.train_episodes += 1
            if update and self.train_episodes > cfg.learning_starts_episodes:
                stats.update(self.update())
        self._env = self._on_step = None
        return stats

    def _run_level(self, i: int, goal: np.ndarray, testing: bool) -> bool:
        """TRAIN-LEVEL(i, s, goal) of Algorithm 1. Returns whether level i *missed*: all H_i used, goal not reached."""
        cfg = self.config
        lvl = self.levels[i]
        self._goals[i] = goal
        explore = self._training and not testing  # L5
        lvl.n = lvl.n_pen = 0
        attempts = 0
        while True:  # L4
            k = lvl.n
            if self._training:
                lvl.s[k] = self._state  # copy s now: some envs update their observation arrays in place
            action = self._propose(lvl, goal, explore)  # L6
            if i > 0:
                start = self._sub  # where the attempt starts, in the subgoal space (for relative subgoals)
                test = testing or (self._training and self.rng.random() < cfg.subgoal_test_prob)  # L8
                # L9: level i-1 pursues the subgoal
                lower_missed = self._run_level(i - 1, self._lower_goal(i, action, start), test)
                reached = bool(self._status[i - 1])
                self._proposed[i] += 1
                self._hit[i] += reached
            else:
                self._step_env(action)  # L10
                test = lower_missed = reached = False
                start = None
            attempts += 1
            if self._training:
                # L11-L12: penalise a tested subgoal that the level below missed.
                # CRITICAL: the penalty row keeps the ORIGINAL subgoal (the proposal being judged) and is
                # terminal, so its TD target is -H_i itself; the hindsight action below replaces it.
                penalty = subgoal_penalty(test, lower_missed, lvl.H)
                if penalty is not None:
                    p = lvl.n_pen
                    lvl.pen_s[p], lvl.pen_a[p], lvl.pen_s2[p] = lvl.s[k], action, self._state
                    lvl.n_pen += 1
                    self._penalised[i] += 1
                self._tested[i] += test
                # L13: level 0 keeps the executed action; above, the subgoal if reached, else the subgoal
                # that WAS reached, project_to_subgoal(s'). CRITICAL: subgoals are absolute points of the
                # subgoal space (not offsets from s), so the hindsight action is the projection itself.
                lvl.a[k] = hindsight_action(i, action, reached, self._achieved_action(i, start) if i > 0 else None)
                lvl.r[k], lvl.d[k] = goal_reward(bool(self._status[i]))  # L14-L15
                lvl.s2[k] = self._state
                # L16: phi_i(s') for hindsight goals. CRITICAL: the NEXT state's achieved goal.
                lvl.ag2[k] = self._ag if i == cfg.levels - 1 else self._sub
                lvl.n += 1
            # L4: stop when out of attempts, when this or a higher level's goal is reached, or when the
            # episode is over. CRITICAL: a time limit (truncated) stops every level, but nothing above
            # marks it terminal: terminated is only "goal reached" or the subgoal-testing penalty.
            out_of_attempts = attempts >= lvl.H and not (i == cfg.levels - 1 and self._top_unbounded)
            if self._done or out_of_attempts or self._status[i:].any():
                break
        if self._training:
            self._store_attempt(lvl)  # L19
        return attempts >= lvl.H and not self._status[i]

    # ----------------------------------------------- the subgoal space: what a subclass may replace
    def _subgoal_space(self, u) -> tuple[np.ndarray, np.ndarray, np.ndarray, Callable]:
        """``(low, high, threshold, project)`` of the subgoal space: the env's hand-designed one, checked.

        :mod:`hrl_edu.rchac` replaces it with a learned representation phi(s)."""
        low, high, thr = _check_subgoal_space(u, self.obs_dim)
        # which subgoal dimensions are positions (for the position-only relabel instrument), if the env says
        dims = getattr(u, "subgoal_position_dims", None)
        self._position_dims = None if dims is None else np.asarray(dims, np.int64)
        return low, high, thr, u.project_to_subgoal

    def _propose(self, lvl: _Level, goal: np.ndarray, explore: bool) -> np.ndarray:
        """Level ``lvl``'s action for ``goal`` at the current state (Alg. 1 L6)."""
        return lvl.learner.act(self._state, goal, explore)

    def _rel_dims(self) -> np.ndarray:
        """Subgoal dimensions that are offsets when ``subgoal_radius`` is set: the positions, else all."""
        return self._position_dims if self._position_dims is not None else np.arange(self.sub_dim)

    def _lower_goal(self, level: int, action: np.ndarray, start: np.ndarray) -> np.ndarray:
        """The goal level ``level - 1`` receives for ``action``: the absolute subgoal itself (HAC), or with
        ``subgoal_radius`` the start plus the offset on the position dimensions."""
        if self.config.subgoal_radius is None:
            return action
        goal = np.array(action, dtype=np.float32)
        d = self._rel_dims()
        goal[d] = start[d] + action[d]
        return np.clip(goal, self.sub_low, self.sub_high).astype(np.float32)

    def _achieved_action(self, level: int, start: np.ndarray) -> np.ndarray:
        """The action of ``level`` that would have led where the level below went (hindsight action):
        project_to_subgoal(s'), or its offset from the start with ``subgoal_radius`` (clipped to +-R)."""
        if self.config.subgoal_radius is None:
            return self._sub
        a = np.array(self._sub, dtype=np.float32)
        d, r = self._rel_dims(), self.config.subgoal_radius
        a[d] = np.clip(self._sub[d] - start[d], -r, r)
        return a

    def _step_env(self, action: np.ndarray) -> None:
        """Execute a primitive action and recompute which level's goal is reached at the new state."""
        if self._on_step is not None:
            self._on_step(self._markers())
        obs, reward, terminated, truncated, info = self._env.step(
            action.astype(self.action_dtype, copy=False)
        )
        self._steps += 1
        self._return += float(reward)
        self._info = info
        self._state = obs["observation"]
        self._ag = obs["achieved_goal"]
        top = self.config.levels - 1
        self._status[top] = self.top_reward(self._ag, self._goals[top], None) == 0.0
        if top > 0:
            self._sub = self.project(self._state)
            for j in range(top):
                self._status[j] = self.levels[j].reward_fn(self._sub, self._goals[j]) == 0.0
        # Either ends the episode everywhere. Env termination is not stored as terminal either: only a
        # level's own goal is terminal for it (a goal env terminates on success, which that covers).
        self._done = bool(terminated or truncated)

    def _markers(self) -> list:
        """(goal-space point, rgba) of each level's current subgoal.

        The env's ``subgoal_marker(subgoal, state)`` places it when the env has one (the ant draws an
        x-y subgoal at the torso's height); otherwise the subgoal's first goal_dim coordinates, and a
        subgoal with fewer coordinates than the goal is not drawn."""
        out = []
        place = getattr(contract(self._env), "subgoal_marker", None) if self._env is not None else None
        for j in range(1, self.config.levels):
            sub = self._goals[j - 1]
            if sub is None:
                continue
            if place is not None:
                point = place(sub, self._state)
            elif self.sub_dim >= self.goal_dim:
                point = sub[: self.goal_dim]
            else:
                continue
            out.append((np.array(point, dtype=np.float64), render.level_rgba(j)))
        return out

    def _episode_goals_l0(self) -> bool:
        """Whether level 0's hindsight goals are drawn episode-wide (``l0_goal_horizon``) instead of per attempt."""
        return self.config.l0_goal_horizon > 0 and self.config.levels > 1

    def _store_attempt(self, lvl: _Level) -> None:
        """Write the attempt's three transition kinds into the level's buffer (Alg. 1 L12, L15, L19)."""
        cfg = self.config
        T, P = lvl.n, lvl.n_pen
        goal = np.asarray(self._goals[lvl.index], np.float32)
        if lvl.index == 0 and self._episode_goals_l0():
            # Hindsight goals later, over the episode (_store_episode_goals_l0); keep the attempt.
            self._ep0.append((lvl.s[:T].copy(), lvl.a[:T].copy(), lvl.s2[:T].copy(), lvl.ag2[:T].copy()))
            hg = {"row": np.zeros(0, np.int64), "goal": np.zeros((0, lvl.goal_dim), np.float32),
                  "reward": np.zeros(0, np.float32), "terminated": np.zeros(0, np.float32)}
        else:
            hg = hindsight_goal_transitions(
                lvl.ag2[:T],
                lvl.reward_fn,
                self.rng,
                cfg.hindsight_goal,
                cfg.n_sampled_goal,
                cfg.n_hindsight_goals,
            )
        rows = hg["row"]
        n_hg = rows.size
        episode = {
            "obs": np.concatenate([lvl.s[:T], lvl.s[rows], lvl.pen_s[:P]]),
            "goal": np.concatenate(
                [
                    np.broadcast_to(goal, (T, lvl.goal_dim)),
                    hg["goal"],
                    np.broadcast_to(goal, (P, lvl.goal_dim)),
                ]
            ),
            "action": np.concatenate([lvl.a[:T], lvl.a[rows], lvl.pen_a[:P]]),
            "reward": np.concatenate([lvl.r[:T], hg["reward"], np.full(P, -float(lvl.H), np.float32)]),
            "next_obs": np.concatenate([lvl.s2[:T], lvl.s2[rows], lvl.pen_s2[:P]]),
            "terminated": np.concatenate([lvl.d[:T], hg["terminated"], np.ones(P, np.float32)]),
            "kind": np.concatenate(
                [
                    np.full(T, HINDSIGHT_ACTION, np.int8),
                    np.full(n_hg, HINDSIGHT_GOAL, np.int8),
                    np.full(P, SUBGOAL_TEST, np.int8),
                ]
            ),
        }
        lvl.buffer.add_episode(episode)
        if self._record is not None:
            self._record[lvl.index].append(episode)

    def _store_episode_goals_l0(self) -> None:
        r"""Level 0's hindsight goals over the whole episode (``l0_goal_horizon`` = N > 0).

        For every level-0 transition t of the episode, ``n_sampled_goal`` goals
        :math:`g' = \phi(s'_{t'})` with :math:`t' \sim U\{t, \dots, \min(t + N, T - 1)\}`
        (:func:`window_goal_indices`), rewards recomputed, terminated = [r = 0]."""
        lvl, cfg = self.levels[0], self.config
        s, a, s2, ag2 = (np.concatenate(x) for x in zip(*self._ep0, strict=True))
        self._ep0 = []
        rows = np.repeat(np.arange(len(s), dtype=np.int64), cfg.n_sampled_goal)
        goal_idx = window_goal_indices(rows, len(s), cfg.l0_goal_horizon, self.rng)
        goal = ag2[goal_idx]
        reward = np.asarray(lvl.reward_fn(ag2[rows], goal), np.float32)
        episode = {
            "obs": s[rows], "goal": goal, "action": a[rows], "reward": reward, "next_obs": s2[rows],
            "terminated": (reward == 0.0).astype(np.float32),
            "kind": np.full(rows.size, HINDSIGHT_GOAL, np.int8),
        }
        if rows.size:
            lvl.buffer.add_episode(episode)
        if self._record is not None:
            self._record[0].append(episode)

    # ------------------------------------------------------------------------------ instruments
    def diagnostics(self, n: int = 1024) -> dict[str, float]:
        """Each level's instruments on ``n`` transitions of its buffer (:mod:`hrl_edu.diagnostics`).

        ``l{i}_sat`` share of actor outputs with |pre-tanh| > 3; ``l{i}_q_sens`` =
        mean Q(s, pi(s, g), g) - Q(s, a_uniform, g); ``l{i}_logit_out6`` share of critic logits
        beyond +-6 and ``l{i}_logit_mean``; ``l{i}_r0_{ha,hg,test}`` share of r = 0 rows per
        transition kind, and ``l{i}_r0pos_{ha,hg}`` the same on the subgoal's position dimensions
        alone (below the top, when the env names them). Uses its own generator: calling it does
        not change the training run."""
        from hrl_edu import diagnostics as diag

        rng = np.random.default_rng(12345 + self.n_updates)
        out: dict[str, float] = {}
        for lvl in self.levels:
            if len(lvl.buffer) == 0:
                continue
            idx = lvl.buffer.sample_indices(min(n, len(lvl.buffer)), rng)
            batch = {k: lvl.buffer.data[k][idx] for k in lvl.buffer.fields}
            pos = None
            if lvl.index < self.config.levels - 1 and self._position_dims is not None:
                pos = (self.project(batch["next_obs"]), self.sub_threshold, self._position_dims)
            stats = diag.level_instruments(lvl.learner, batch, rng, position=pos)
            out.update({f"l{lvl.index}_{k}": v for k, v in stats.items()})
        return out

    # ------------------------------------------------------------------------------ learning
    def update(self) -> dict[str, float]:
        """``updates_per_episode`` updates per level, on uniform batches of its buffer. Returns mean losses ``l{i}_*``.

        Before each learner step, every function in :attr:`batch_hooks` is called as
        ``hook(level, batch)``; ``batch`` holds float32 ``obs, goal, action, reward, next_obs,
        terminated`` and int8 ``kind`` (codes of :data:`KINDS`), each ``(B, ...)``. A hook may set
        ``batch["reward"]`` to a new ``(B,)`` array (e.g. curiosity's ``eta r_e + (1 - eta) r_c``) and
        may return a dict of floats, averaged into the stats as ``l{level}_{key}``. Hooks keep (and
        checkpoint) their own state.
        """
        cfg = self.config
        out: dict[str, float] = {}
        if self._batch is None:
            self._batch = [
                {
                    k: np.zeros((cfg.batch_size, *shape), lvl.buffer.dtypes[k])
                    for k, shape in lvl.buffer.fields.items()
                }
                for lvl in self.levels
            ]
        for lvl, arrays in zip(self.levels, self._batch, strict=True):
            buf = lvl.buffer
            n_updates = cfg.updates_per_episode
            if lvl.index == 0 and cfg.l0_updates_per_episode is not None:
                n_updates = cfg.l0_updates_per_episode
            if len(buf) <= cfg.min_buffer_size or len(buf) == 0 or n_updates == 0:
                continue
            sums: dict[str, float] = defaultdict(float)
            for _ in range(n_updates):
                idx = buf.sample_indices(cfg.batch_size, self.rng)
                for k, arr in arrays.items():
                    np.take(buf.data[k], idx, axis=0, out=arr)  # into the preallocated batch
                batch = dict(arrays)  # a hook may replace entries; the preallocated arrays stay ours
                for hook in self.batch_hooks:
                    for k, v in (hook(lvl.index, batch) or {}).items():
                        sums[k] += v
                for k, v in lvl.learner.update(batch).items():
                    sums[k] += v
            out.update({f"l{lvl.index}_{k}": v / n_updates for k, v in sums.items()})
        self.n_updates += 1
        return out

    # ------------------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        """Every level's learner (nets, optimisers, exploration generator): what ``checkpoint.pt`` holds."""
        return {
            "levels": [lvl.learner.state_dict() for lvl in self.levels],
            "config": dataclasses.asdict(self.config),
        }

    def load_state_dict(self, state: dict) -> None:
        """Restore :meth:`state_dict` into an agent built with the same config and env."""
        saved = state["levels"]
        if len(saved) != len(self.levels):
            raise ValueError(f"the checkpoint has {len(saved)} levels, this agent {len(self.levels)}")
        for lvl, learner_state in zip(self.levels, saved, strict=True):
            lvl.learner.load_state_dict(learner_state)

    def resume_state(self) -> dict:
        """Buffers, the agent's generator and counters: what ``resume.pt`` holds (with :meth:`state_dict`, an exact resume)."""
        return {
            "buffers": [lvl.buffer.state_dict(compact=True) for lvl in self.levels],
            "rng": self.rng.bit_generator.state,
            "train_episodes": self.train_episodes,
            "env_steps": self.env_steps,
            "n_updates": self.n_updates,
        }

    def load_resume_state(self, state: dict) -> None:
        for lvl, buf_state in zip(self.levels, state["buffers"], strict=True):
            lvl.buffer.load_state_dict(buf_state)
        self.rng.bit_generator.state = state["rng"]
        self.train_episodes = int(state["train_episodes"])
        self.env_steps = int(state["env_steps"])
        self.n_updates = int(state["n_updates"])


def episode_transitions(
    agent: HAC, env: gym.Env, seed: int | None = None, update: bool = False
) -> list[dict]:
    """Play one *training* episode and return, per level, the transitions it stored, with their kind.

    Returns a list (level 0 first) of dicts of arrays: ``obs``, ``goal``, ``action``, ``reward``,
    ``next_obs``, ``terminated``, ``kind`` (str: ``"hindsight_action"``, ``"hindsight_goal"`` or
    ``"subgoal_test"``), ``attempt`` (index of the attempt at that level), plus ``"stats"`` (the
    episode's statistics) in the first dict. The transitions are stored in the buffers as usual;
    ``update=True`` also runs the post-episode updates.
    """
    agent._record = [[] for _ in agent.levels]
    try:
        stats = agent.run_episode(env, train=True, seed=seed, update=update)
        record = agent._record
    finally:
        agent._record = None
    out = []
    for lvl, attempts in zip(agent.levels, record, strict=True):
        if attempts:
            level = {k: np.concatenate([a[k] for a in attempts]) for k in attempts[0]}
            level["attempt"] = np.concatenate([np.full(len(a["kind"]), n) for n, a in enumerate(attempts)])
        else:
            level = {k: np.zeros((0, *shape), lvl.buffer.dtypes[k]) for k, shape in lvl.buffer.fields.items()}
            level["attempt"] = np.zeros(0, np.int64)
        level["kind"] = np.asarray(KINDS, dtype=object)[level["kind"].astype(np.int64)]
        out.append(level)
    out[0]["stats"] = stats
    return out


# -------------------------------------------------------------------------------------------------
# Input checks and buffer (de)serialisation
# -------------------------------------------------------------------------------------------------


def _check_subgoal_space(u, obs_dim: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The env's subgoal bounds and threshold, checked; ValueError naming what is wrong."""
    name = getattr(u, "label", type(u).__name__)
    missing = [
        a
        for a in ("subgoal_low", "subgoal_high", "subgoal_threshold", "project_to_subgoal")
        if not hasattr(u, a)
    ]
    if missing:
        raise ValueError(
            f"HAC with 2+ levels needs the env to define a subgoal space: {name} lacks {missing} "
            "(subgoal_low, subgoal_high, subgoal_threshold arrays of one shape (U,), and "
            "project_to_subgoal(state) -> (U,)); wrap a gymnasium goal env in hrl_edu.envs.GoalEnvAdapter, "
            "or use levels=1"
        )
    low = np.asarray(u.subgoal_low, np.float32)
    high = np.asarray(u.subgoal_high, np.float32)
    thr = np.asarray(u.subgoal_threshold, np.float64)
    if low.ndim != 1 or low.size == 0 or high.shape != low.shape or thr.shape != low.shape:
        raise ValueError(
            f"{name}: subgoal_low {low.shape}, subgoal_high {high.shape} and subgoal_threshold {thr.shape} "
            "must all be 1-d arrays of the same shape (U,), U >= 1"
        )
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(low < high)):
        raise ValueError(f"{name}: subgoal bounds must be finite with low < high; got low={low}, high={high}")
    if not np.all(thr > 0):
        raise ValueError(f"{name}: subgoal_threshold must be > 0 in every dimension; got {thr}")
    if not callable(u.project_to_subgoal):
        raise ValueError(f"{name}.project_to_subgoal must be a function state -> (U,)")
    try:
        proj = np.asarray(u.project_to_subgoal(np.zeros(obs_dim)))
    except NotImplementedError:
        raise ValueError(
            f"{name}.project_to_subgoal is not implemented; HAC with 2+ levels needs it"
        ) from None
    if proj.shape != low.shape:
        raise ValueError(
            f"{name}.project_to_subgoal(state) returned shape {proj.shape}; it must match the subgoal bounds {low.shape}"
        )
    return low, high, thr


#: fields HAC sets in every level's learner config (from HACConfig), per learner
_CONTROLLED = {
    "ddpg": {
        "q_bound": "time_scales",
        "gamma": "gamma",
        "clip_target": "clip_target",
        "noise_std": "atomic_noise / subgoal_noise",
        "random_action_prob": "random_action_prob",
    },
    "sac": {"q_bound": "time_scales", "gamma": "gamma", "clip_target": "clip_target"},
}


def _check_template(template, cfg: HACConfig) -> None:
    """Refuse a learner template that sets a field HAC controls (it would be silently ignored)."""
    fresh = type(template)()
    hac_values = {
        "gamma": cfg.gamma,
        "clip_target": cfg.clip_target,
        "random_action_prob": cfg.random_action_prob,
    }
    for name, hac_field in _CONTROLLED[cfg.learner].items():
        value = getattr(template, name)
        if value != getattr(fresh, name) and (name not in hac_values or value != hac_values[name]):
            raise ValueError(
                f"{cfg.learner}.{name}={value!r}: HAC sets {name} for every level from hac.{hac_field}; "
                f"leave {cfg.learner}.{name} at its default and set hac.{hac_field.split(' ')[0]} instead"
            )


# -------------------------------------------------------------------------------------------------
# Registration with train.py
# -------------------------------------------------------------------------------------------------


#: the per-task values of :data:`PRESETS` (a data file, so the values and their reasons live outside the logic)
TASK_PRESETS_FILE = Path(__file__).resolve().parent / "settings" / "task_presets.yaml"


@functools.cache
def _task_presets() -> dict:
    import yaml

    return yaml.safe_load(TASK_PRESETS_FILE.read_text())


def task_preset(task: str, preset: str) -> dict:
    """The per-task values of ``preset`` for ``task`` (``{}`` for a task without any): HAC's fields, and a
    learner's under its section name (``{"ddpg": {...}}``); lists become tuples, as the config fields are."""

    def tuples(value):
        if isinstance(value, dict):
            return {k: tuples(v) for k, v in value.items()}
        return tuple(value) if isinstance(value, list) else value

    return tuples(_task_presets().get(task, {}).get(preset, {}))


def _defaults(env: gym.Env, preset: str | None) -> dict:
    # DEVIATION from the papers (which drop target networks): without them a level-0 critic can collapse to
    # Q ~ 0 on PointFourRooms (docs/reference.md section 8). The faithful setting is `--preset levy` / `chac` or
    # `--set use_target_networks=false`.
    sections = {"hac": HACConfig(), "ddpg": DDPGConfig(use_target_networks=True), "sac": SACConfig()}
    if preset is not None:
        if preset not in PRESETS:
            raise ValueError(
                f"hac: unknown preset {preset!r}; allowed: {', '.join(sorted(PRESETS))} (or none)"
            )
        for section, values in PRESETS[preset].items():
            sections[section] = dataclasses.replace(sections[section], **values)
        task = env.spec.id.split("/")[-1] if getattr(env, "spec", None) else ""
        task_values = task_preset(task, preset)
        for section in ("ddpg", "sac"):  # a task may set learner fields too: {"ddpg": {...}}
            if section in task_values:
                sections[section] = dataclasses.replace(sections[section], **task_values.pop(section))
        if task_values:
            sections["hac"] = dataclasses.replace(sections["hac"], **task_values)
    return sections


def _build(env: gym.Env, sections: dict, seed: int) -> HAC:
    cfg = sections["hac"]
    return HAC(env, cfg, sections[cfg.learner], seed=seed)


#: the entries of :data:`hrl_edu.algorithms.ALGORITHMS` this module defines
SPEC = AlgoSpec(
        _defaults,
        _build,
        default_steps=200_000,
        train_defaults={"eval_every": 10_000},
        doc="Hierarchical Actor-Critic (Levy et al. 2019): k levels of DDPG with hindsight actions, "
        "hindsight goals and subgoal testing",
)
ALGORITHM_SPECS = {"hac": SPEC}
