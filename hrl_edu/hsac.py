r"""Hierarchical SAC with a dynamic curriculum (HSAC-DCL, seed paper ``000``), and its ablation ``hsac``.

Idea
----
A **meta-controller** :math:`\mu_{meta}` looks at the state (and the task goal) and picks one of N
**sub-controllers**. Sub-controller :math:`i` is a goal-conditioned SAC that pursues its own
**sub-goal** :math:`g_i` (e.g. "halfway to the target", "get behind the block") with primitive
actions until the sub-goal is reached or its time runs out; then the meta-controller picks again.
A sub-controller with its sub-goal is an *option* (Sutton, Precup & Singh 1999).

Two levels, two rewards
-----------------------
**Meta-controller** (discrete SAC, :class:`hrl_edu.sac.DiscreteSAC`). An option started in
:math:`s_t` that ran :math:`k` primitive steps gives one semi-MDP transition

.. math::

    R = \sum_{j=0}^{k-1} \gamma^j\, r^{ext}_{t+j}, \qquad
    y = R + \gamma^{k}\,(1 - d)\, V_{meta}(s_{t+k}), \qquad
    V(s) = \sum_o \pi(o|s)\,\big(\min_j Q_j(s, o) - \alpha \log \pi(o|s)\big)

with :math:`r^{ext}` the task's own sparse reward (:func:`smdp_return`; ``discount`` = :math:`\gamma^k`
is stored per sample, CRITICAL: a fixed :math:`\gamma` would treat a 10-step option as one step).
The paper says the meta-controller "uses a Gaussian policy": a Gaussian is a density over a
continuous space and does not fit a choice among N sub-controllers, so we use the categorical
softmax policy of discrete SAC (Christodoulou 2019); the expectations over options are exact sums.

**Sub-controller** :math:`i` (continuous SAC, :class:`hrl_edu.sac.SAC`, its own twin critics,
targets and temperature) sees :math:`(s, \text{target}_i)` and gets the sparse sub-goal reward plus
a shaping term (``HSACConfig.shaping``, :mod:`hrl_edu.shaping`), with potential
:math:`\Phi(s) = -\lVert \phi_i(s) - \text{target}_i \rVert / \text{potential\_scale}`:

=========  ================================================================================  ====================
``form``   sub-controller reward at step t                                                   keeps optimal policy
=========  ================================================================================  ====================
``ng``     :math:`r^{sub}_t + \gamma\,(1-d)\,\Phi(s_{t+1}) - \Phi(s_t)`                      yes (telescopes)
``paper``  :math:`r^{sub}_t + \Phi(s_{t+1}) - \Phi(s_0)`, :math:`s_0` = option start         no
``none``   :math:`r^{sub}_t = 0` on sub-goal success, else :math:`-1`                        (sparse)
=========  ================================================================================  ====================

Inside an option the sub-controllers also use hindsight targets (``her_k``, default 4: 80% of each
batch gets a target the option reached later, with reward, shaping and terminal flag recomputed,
:func:`relabel_sub_batch`); the paper has no HER, ``--set her_k=0`` turns it off. The benchmark in
``data/hsac_dcl`` runs with it on; compare with ``sac-her``, not only with ``sac``.

An option ends (:func:`option_done`) when its sub-goal is reached (a terminal state *for the
sub-controller*: ``terminated = 1`` in its buffer), after ``option_steps`` steps (a time limit:
``terminated = 0``, it must bootstrap), or when the episode ends. The target of a sub-goal is
computed once, when the option starts, from the observation and the task goal.

How the curriculum enters (a decision the paper leaves open)
------------------------------------------------------------
The paper says "the curriculum selects the next sub-goal with a probability
:math:`\propto e^{-D_i/\tau}`" but also that the meta-controller "learns to select" the
sub-controller. Both cannot pick every option. Our rule, **during training only**::

    at each option start:
        with probability curriculum_prob:   o ~ curriculum       (hsac-dcl: DynamicCurriculum.probabilities())
                                                                  (hsac:     uniform over the N sub-goals)
        otherwise:                          o ~ pi_meta(.|s, g)   (the meta-controller's own soft policy)
    after the option: curriculum.update(o, mean shaped reward, sub-controller entropy, sub-goal reached)

Why this and not a bias of the meta-controller's logits: (1) the curriculum decides which sub-goal is
*practised* (the paper's purpose for it) while the meta-controller keeps learning *which sub-goal helps
the task*; (2) discrete SAC is off-policy, so the meta-controller learns from every option whatever
picked it (its critic regresses :math:`Q(s, o)` of the option actually run); (3) evaluation is the
greedy meta-controller alone, so the curriculum can only help through what it taught; (4) ``hsac``
differs from ``hsac-dcl`` in exactly one thing, the distribution of those practised options. The
curriculum's difficulty :math:`D_i` and its three variants (``paper`` favours easy sub-goals as
written, ``reverse`` hard ones, ``learning_progress`` changing ones) are in :mod:`hrl_edu.curriculum`.
It is updated after every option (the paper: "after each episode, or a fixed number of timesteps").

Recurrent networks
------------------
The paper mentions RNNs "for adaptive weights" without a design. We leave the GRU out: the arm tasks
are fully observed Markov states (joint angles, velocities, fingertip and block positions), so a
memory has nothing to remember; it would need sequence replay (stored hidden states, burn-in) that
obscures the one idea of this module; and it makes every update several times slower on a CPU.

Pseudocode of :meth:`HSAC.run_episode` (``train=True``)
-------------------------------------------------------
::

    s <- reset()
    while the episode is not over:
        o <- choose (curriculum / uniform with prob. curriculum_prob, else pi_meta)   # option start
        target <- subgoals[o].target(s, g); s_0 <- s
        repeat:                                                                        # the option
            a ~ pi_o(.|s, target)  (uniform before learning_starts)
            s', r_ext <- env.step(a); reached <- subgoals[o].success(s', target)
            store (s, target, a, r_sub + F, s', terminated=reached or env-terminal) for sub-controller o
            one SAC update of sub-controller o (after learning_starts)
        until reached or option_steps steps or episode end
        store (s_0 | g, o, R = sum gamma^j r_ext, s | g, terminated, discount = gamma^k) for the meta-controller
        meta_gradient_steps updates of the meta-controller; curriculum.update(o, ...)

Sub-goal sets (``hsac.subgoals``): ``default`` has two per arm task; ``graded`` (ArmPush7DoF) has three of
growing difficulty, ``behind`` (fingertip only), ``nudge`` (the block 8 cm towards the goal) and ``push`` (the
task), so that a curriculum has something to choose: with ``curriculum_prob=1`` every training option is its pick.

Only the active sub-controller stores and learns from a step (so ``hsac`` spends as many gradient
steps as flat SAC). Every step is also valid off-policy data for the *other* sub-controllers (their
targets are computable): sharing it is the exercise at the end of tutorial 08.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from hrl_edu import her, render, shaping
from hrl_edu.agent import AlgoSpec
from hrl_edu.curriculum import CurriculumConfig, DynamicCurriculum
from hrl_edu.flat import FLAT_SAC
from hrl_edu.replay import EpisodeReplay, goal_fields
from hrl_edu.sac import SAC, DiscreteSAC, DiscreteSACConfig, SACConfig

# -------------------------------------------------------------------------------------------------
# Sub-goals
# -------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SubGoal:
    """One sub-goal: where to go (from the observation and the task goal) and how to tell it is reached.

    ``target(obs, goal)`` and ``achieved(obs)`` return points of the same ``dim``-dimensional space;
    ``obs`` is the env's dict observation, ``goal`` the task goal (``obs["desired_goal"]``). Reached when
    every coordinate is within ``threshold`` (the env's per-dimension success rule).
    """

    name: str
    """Shown in plots, stats (``use_<name>``) and videos."""
    dim: int
    """Size of the sub-goal space."""
    target: Callable[[dict, np.ndarray], np.ndarray]
    """``(obs, task goal) -> target`` of shape ``(dim,)``; evaluated once per option, at its start."""
    achieved: Callable[[dict], np.ndarray]
    """``obs -> point`` of shape ``(dim,)``: where the state is in the sub-goal space."""
    threshold: float = 0.05
    """Per-coordinate success distance."""

    def target_of(self, obs: dict, goal) -> np.ndarray:
        return _checked(self.target(obs, np.asarray(goal)), self.dim, f"sub-goal {self.name!r}: target(obs, goal)")

    def achieved_of(self, obs: dict) -> np.ndarray:
        return _checked(self.achieved(obs), self.dim, f"sub-goal {self.name!r}: achieved(obs)")

    def success(self, achieved, target) -> bool:
        return bool(np.all(np.abs(np.asarray(achieved) - np.asarray(target)) < self.threshold))


def _checked(x, dim: int, what: str) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.shape != (dim,):
        raise ValueError(f"{what} returned shape {x.shape}; the sub-goal space has shape ({dim},)")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{what} returned non-finite values {x.tolist()}")
    return x


def check_subgoals(subgoals: Sequence[SubGoal], obs: dict | None = None) -> list[SubGoal]:
    """Refuse an empty set, duplicate names, a lone sub-goal, and (given ``obs``) functions of the wrong shape."""
    subgoals = list(subgoals)
    if not subgoals:
        raise ValueError("the set of sub-goals is empty: a hierarchy needs at least two sub-goals to choose from")
    if len(subgoals) < 2:
        raise ValueError(f"one sub-goal ({subgoals[0].name!r}) leaves the meta-controller nothing to choose; give >= 2")
    for sg in subgoals:
        if not isinstance(sg, SubGoal):
            raise TypeError(f"sub-goals must be SubGoal instances; got {type(sg).__name__}")
        if sg.dim < 1 or not sg.threshold > 0:
            raise ValueError(f"sub-goal {sg.name!r}: dim must be >= 1 and threshold > 0; got {sg.dim}, {sg.threshold}")
    names = [sg.name for sg in subgoals]
    if len(set(names)) != len(names):
        raise ValueError(f"sub-goal names must be unique; got {names}")
    if obs is not None:
        for sg in subgoals:
            sg.target_of(obs, obs["desired_goal"])
            sg.achieved_of(obs)
    return subgoals


# Observation layout of the arm tasks (hrl_edu.envs.arm): fingertip xyz at 14:17, block xyz at 17:20.
EE, BLOCK = slice(14, 17), slice(17, 20)
BEHIND = 0.06  # metres behind the block (block half-size 0.025 + fingertip radius + margin)
PUSH_Z = 0.43  # the lowest fingertip height in "ee" mode: block mid-height


def _ee(obs):
    return np.asarray(obs["observation"])[EE]


def reach_subgoals() -> list[SubGoal]:
    """ArmReach7DoF: (0) ``halfway``: the fingertip halfway from where it is to the target; (1) ``reach``: the target.

    Staged targets along the way from the start to the goal, both in fingertip xyz with the task's 5 cm
    threshold. Both are harmless once the goal is reached (halfway from the goal to the goal is the goal),
    so a meta-controller that switches late cannot undo a success. (An earlier "hover 10 cm above the
    target" sub-goal could: picked near the end of an episode, it lifted the fingertip off the goal.)
    """
    def halfway(obs, goal):
        ee = _ee(obs)
        return ee + 0.5 * (np.asarray(goal, dtype=np.float64)[:3] - ee)

    return [
        SubGoal("halfway", 3, halfway, _ee, 0.05),
        SubGoal("reach", 3, lambda obs, goal: np.asarray(goal, dtype=np.float64)[:3], _ee, 0.05),
    ]


def behind_block(block_xy, goal_xy, gap: float = BEHIND) -> np.ndarray:
    """Fingertip xyz ``gap`` behind the block on the line from the goal through the block (pure)."""
    block_xy, goal_xy = np.asarray(block_xy, dtype=np.float64), np.asarray(goal_xy, dtype=np.float64)
    d = block_xy - goal_xy
    n = np.linalg.norm(d)
    u = d / n if n > 1e-6 else np.array([-1.0, 0.0])
    xy = block_xy + gap * u
    return np.array([xy[0], xy[1], PUSH_Z])


def push_subgoals() -> list[SubGoal]:
    """ArmPush7DoF: (0) ``behind``: fingertip behind the block, seen from the goal; (1) ``push``: block xy to the goal.

    Reach behind, then push. ``behind`` lives in fingertip xyz (threshold 3 cm), ``push`` in block xy
    (the task's 5 cm). The behind-point is fixed when the option starts.
    """
    def behind(obs, goal):
        return behind_block(np.asarray(obs["observation"])[BLOCK][:2], goal)

    return [
        SubGoal("behind", 3, behind, _ee, 0.03),
        SubGoal("push", 2, lambda obs, goal: np.asarray(goal, dtype=np.float64)[:2],
                lambda obs: np.asarray(obs["observation"])[BLOCK][:2], 0.05),
    ]


NUDGE, NUDGE_THRESHOLD = 0.08, 0.03  # a short push: 8 cm towards the goal, to within 3 cm


def nudge_target(block_xy, goal_xy, step: float = NUDGE) -> np.ndarray:
    """Block xy moved ``step`` towards the goal, or the goal itself when it is nearer (pure)."""
    block_xy, goal_xy = np.asarray(block_xy, dtype=np.float64), np.asarray(goal_xy, dtype=np.float64)
    d = goal_xy - block_xy
    n = np.linalg.norm(d)
    return goal_xy.copy() if n <= step else block_xy + step * d / n


def graded_push_subgoals() -> list[SubGoal]:
    """ArmPush7DoF, three sub-goals of growing difficulty for a curriculum to choose among:
    (0) ``behind`` (fingertip only, as in :func:`push_subgoals`), (1) ``nudge``: the block 8 cm towards the goal
    (block xy, 3 cm; needs contact but a short push), (2) ``push``: the block to the goal (the task itself).

    With the block >= 10 cm from the goal at the start, ``nudge`` is never reached when its option starts
    (every direction of an 8 cm move leaves at least one coordinate more than 3 cm away)."""
    block = lambda obs: np.asarray(obs["observation"])[BLOCK][:2]  # noqa: E731
    two = push_subgoals()
    nudge = SubGoal("nudge", 2, lambda obs, goal: nudge_target(block(obs), np.asarray(goal)[:2]), block,
                    NUDGE_THRESHOLD)
    return [two[0], nudge, two[1]]


#: sub-goal sets by name, then env id (without the ``hrl_edu/`` namespace); ``hsac.subgoals`` picks the name
SUBGOAL_SETS: dict[str, dict[str, Callable[[], list[SubGoal]]]] = {
    "default": {"ArmReach7DoF-v0": reach_subgoals, "ArmPush7DoF-v0": push_subgoals},
    "graded": {"ArmPush7DoF-v0": graded_push_subgoals},
}


def subgoals_for(env: gym.Env, name: str = "default") -> list[SubGoal]:
    """The sub-goal set ``name`` of a known env, or a ``ValueError`` naming the known ones."""
    env_id = env.spec.id.split("/")[-1] if env.spec is not None else type(env.unwrapped).__name__
    if name not in SUBGOAL_SETS:
        raise ValueError(f"hsac: sub-goal set {name!r} unknown; allowed: {', '.join(SUBGOAL_SETS)}")
    if env_id not in SUBGOAL_SETS[name]:
        raise ValueError(
            f"hsac: no sub-goal set {name!r} for {env_id!r}; it has: {', '.join(SUBGOAL_SETS[name])}. "
            "Pass HSAC(env, ..., subgoals=[SubGoal(...), ...]) or add one to hsac.SUBGOAL_SETS"
        )
    return SUBGOAL_SETS[name][env_id]()


# -------------------------------------------------------------------------------------------------
# Pure pieces
# -------------------------------------------------------------------------------------------------


def smdp_return(rewards: Sequence[float], gamma: float) -> tuple[float, float]:
    """``(R, gamma^k)`` of an option that earned ``rewards`` over k steps: ``R = sum_j gamma^j r_j``."""
    r = np.asarray(rewards, dtype=np.float64)
    if r.ndim != 1 or r.size == 0:
        raise ValueError(f"an option lasts at least one step; got rewards of shape {r.shape}")
    return float(np.sum(gamma ** np.arange(r.size) * r)), float(gamma**r.size)


def option_done(reached: bool, steps: int, limit: int, episode_over: bool) -> bool:
    """An option ends on sub-goal success, after ``limit`` steps, or with the episode."""
    return bool(reached or steps >= limit or episode_over)


def sub_reward(form: str, reached: bool, phi_s, phi_next, phi_s0, gamma: float, terminated: bool) -> float:
    """Sparse sub-goal reward (0 reached / -1) plus the shaping term of ``form`` (:func:`hrl_edu.shaping.shaped_reward`)."""
    r = 0.0 if reached else -1.0
    return float(shaping.shaped_reward(form, r, phi_s, phi_next, phi_s0, gamma, float(terminated)))


def relabel_sub_batch(b: dict, buf: EpisodeReplay, idx, rng, ratio: float, threshold: float, form: str,
                      scale: float, gamma: float) -> dict:
    r"""Give a fraction ``ratio`` of a sub-controller batch a target its option reached later, and recompute.

    The buffer's episodes are options, so ``future`` picks :math:`t' \in [t, T-1]` of the same option and
    :math:`\text{target}' = \phi(s_{t'+1})`. For the relabelled rows the sparse reward, the terminal flag
    (reached = terminal for a sub-controller) and the shaping term are recomputed with
    :math:`\text{target}'`; the ``paper`` form needs :math:`\Phi(s_0)`, from the option's first slot.
    CRITICAL: the shaping must be recomputed too, or a relabelled row keeps the old target's progress bonus.
    A relabelled row is terminal iff its new target is reached (the goal envs here never terminate on their own).
    """
    b = dict(b)
    n = len(idx)
    mask = rng.random(n) < ratio
    if not mask.any():
        return b
    j = her.future_goal_indices(idx[mask], buf.ep_start, buf.ep_len, buf.capacity, rng)
    target = buf.data["next_achieved_goal"][j].astype(np.float64)
    ach, ach_next = b["achieved_goal"][mask].astype(np.float64), b["next_achieved_goal"][mask].astype(np.float64)
    ach_0 = buf.data["achieved_goal"][buf.ep_start[idx[mask]]].astype(np.float64)
    reached = np.all(np.abs(ach_next - target) < threshold, axis=-1)
    phi = shaping.negative_distance(ach, target, scale)
    phi_next = shaping.negative_distance(ach_next, target, scale)
    phi_0 = shaping.negative_distance(ach_0, target, scale)
    sparse = np.where(reached, 0.0, -1.0)
    for k, v in (("desired_goal", target), ("reward", shaping.shaped_reward(form, sparse, phi, phi_next, phi_0, gamma,
                                                                            reached.astype(float))),
                 ("terminated", reached.astype(float))):
        col = b[k].copy()
        col[mask] = v
        b[k] = col
    return b


# -------------------------------------------------------------------------------------------------
# Config
# -------------------------------------------------------------------------------------------------


@dataclass
class HSACConfig:
    """The hierarchy: options, shaping, curriculum use and the update schedule."""

    curriculum: bool = True
    """``True`` (hsac-dcl): practised options come from :class:`DynamicCurriculum`; ``False`` (hsac): uniform."""
    curriculum_prob: float = 0.5
    """Training only: probability that an option is chosen by the curriculum (or uniformly) instead of pi_meta."""
    shaping: str = "ng"
    """Sub-controller shaping: ``ng`` (policy-invariant), ``paper`` (Phi(s') - Phi(s_0)) or ``none``."""
    potential_scale: float = 0.05
    """Phi = -distance / potential_scale: distance in units of the success threshold."""
    option_steps: int = 10
    """Time limit of an option, in primitive steps."""
    buffer_size: int = 100_000
    """Replay capacity of each sub-controller and of the meta-controller (preallocated)."""
    batch_size: int = 256
    """Sub-controller batch size."""
    meta_batch_size: int = 64
    """Meta-controller batch size (it sees ~1 transition per option, far fewer than the sub-controllers)."""
    learning_starts: int = 1_000
    """Env steps of uniform random primitive actions before the first update."""
    gradient_steps: int = 1
    """Updates of the active sub-controller per env step."""
    her_k: int = 4
    """Hindsight relabelling of the sub-controllers' targets (``future`` within the option, HAC-style):
    a fraction k/(k+1) of each batch gets a target the option did reach, and its sparse reward, shaping and
    terminal flag are recomputed for that target (:func:`relabel_sub_batch`). 0 = off (the paper has no HER)."""
    share_experience: bool = False
    """Also store every step in the *other* sub-controllers' buffers, relabelled with their own targets
    (intra-option learning; their targets are computed at the option start too). Gradient steps unchanged."""
    meta_gradient_steps: int = 1
    """Updates of the meta-controller per finished option."""
    subgoals: str = "default"
    """Which sub-goal set of :data:`SUBGOAL_SETS`: ``default`` (two per arm task) or ``graded`` (ArmPush7DoF:
    behind / nudge / push, three of growing difficulty, :func:`graded_push_subgoals`)."""

    def __post_init__(self):
        if self.subgoals not in SUBGOAL_SETS:
            raise ValueError(f"subgoals {self.subgoals!r} unknown; allowed: {', '.join(SUBGOAL_SETS)}")
        if self.shaping not in shaping.FORMS:
            raise ValueError(f"shaping {self.shaping!r} unknown; allowed: {', '.join(shaping.FORMS)}")
        if not 0.0 <= self.curriculum_prob <= 1.0:
            raise ValueError(f"curriculum_prob must be in [0, 1]; got {self.curriculum_prob}")
        if not self.potential_scale > 0:
            raise ValueError(f"potential_scale must be > 0; got {self.potential_scale}")
        for name in ("option_steps", "buffer_size", "batch_size", "meta_batch_size", "gradient_steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)}")
        if self.her_k < 0:
            raise ValueError(f"her_k must be >= 0; got {self.her_k}")
        if self.learning_starts < 0 or self.meta_gradient_steps < 0:
            raise ValueError("learning_starts and meta_gradient_steps must be >= 0")


# -------------------------------------------------------------------------------------------------
# The agent
# -------------------------------------------------------------------------------------------------

_META_FIELDS = lambda m: {"obs": (m,), "action": (), "reward": (), "next_obs": (m,), "terminated": (), "discount": ()}  # noqa: E731


class HSAC:
    """Meta-controller (discrete SAC) over N goal-conditioned SAC sub-controllers (see the module docstring).

    The agent interface of :class:`hrl_edu.flat.FlatAgent`: ``run_episode``, ``act``,
    ``state_dict``/``load_state_dict``, ``resume_state``/``load_resume_state``.
    """

    def __init__(
        self,
        env: gym.Env,
        config: HSACConfig | None = None,
        sub_config: SACConfig | None = None,
        meta_config: DiscreteSACConfig | None = None,
        curriculum_config: CurriculumConfig | None = None,
        subgoals: Sequence[SubGoal] | None = None,
        seed: int = 0,
    ):
        self.config = cfg = config or HSACConfig()
        self.sub_config = sub_config or SACConfig()
        self.meta_config = meta_config or DiscreteSACConfig()
        obs0, _ = env.reset(seed=seed)  # only to check the sub-goal functions' shapes
        self.subgoals = check_subgoals(subgoals_for(env, cfg.subgoals) if subgoals is None else subgoals, obs0)
        self.n = len(self.subgoals)
        s = env.observation_space
        self.obs_dim, self.goal_dim = s["observation"].shape[0], s["desired_goal"].shape[0]
        self.low, self.high = env.action_space.low, env.action_space.high
        self.act_dim = self.low.size
        self.action_dtype = env.action_space.dtype
        self.subs = [
            SAC(self.obs_dim, sg.dim, self.low, self.high, self.sub_config, seed=seed + 100 * (i + 1))
            for i, sg in enumerate(self.subgoals)
        ]
        self.sub_buffers = [EpisodeReplay(cfg.buffer_size, goal_fields(self.obs_dim, sg.dim, self.act_dim))
                            for sg in self.subgoals]
        self.meta_dim = self.obs_dim + self.goal_dim
        self.meta = DiscreteSAC(self.meta_dim, self.n, self.meta_config, seed=seed)
        self.meta_buffer = EpisodeReplay(cfg.buffer_size, _META_FIELDS(self.meta_dim))
        self.curriculum = DynamicCurriculum(self.n, curriculum_config, seed=seed + 7)
        self.sub_entropy = np.zeros(self.n)  # last update's policy entropy per sub-controller (for D_i)
        self.rng = np.random.default_rng(seed + 1)
        self.env_steps = 0
        self._act_state: dict | None = None

    # -- choosing ----------------------------------------------------------------------------
    def meta_obs(self, obs: dict) -> np.ndarray:
        """What the meta-controller sees: the observation and the task goal."""
        return np.concatenate([obs["observation"], obs["desired_goal"]]).astype(np.float32)

    def option_probabilities(self, obs: dict) -> np.ndarray:
        """pi_meta(.|s, g) as a numpy array of N probabilities."""
        import torch

        with torch.no_grad():
            logits = self.meta.policy(torch.as_tensor(self.meta_obs(obs))[None])
        return logits.softmax(-1)[0].numpy().astype(np.float64)

    def choose(self, obs: dict, train: bool) -> tuple[int, str]:
        """``(option, who chose it)``: ``curriculum`` / ``uniform`` / ``meta`` (training), ``greedy`` (evaluation)."""
        if not train:
            return int(self.meta.act(self.meta_obs(obs), explore=False)), "greedy"
        if self.rng.random() < self.config.curriculum_prob:
            if self.config.curriculum:
                return int(self.rng.choice(self.n, p=self.curriculum.probabilities())), "curriculum"
            return int(self.rng.integers(self.n)), "uniform"
        return int(self.meta.act(self.meta_obs(obs), explore=True)), "meta"

    def _potential(self, achieved, target) -> float:
        return float(shaping.negative_distance(achieved, target, self.config.potential_scale))

    # -- one episode -------------------------------------------------------------------------
    def run_episode(self, env: gym.Env, train: bool, seed: int | None = None, on_step: Callable | None = None) -> dict:
        """Play one episode of options; when ``train``, store and update both levels. Returns its statistics."""
        cfg = self.config
        obs, info = env.reset(seed=seed)
        goal = obs["desired_goal"]
        losses: dict[str, list[float]] = defaultdict(list)
        use = np.zeros(self.n)
        chosen = defaultdict(int)
        total, steps, done, n_options, n_reached = 0.0, 0, False, 0, 0
        while not done:
            o, who = self.choose(obs, train)
            chosen[who] += 1
            sg, sub = self.subgoals[o], self.subs[o]
            # the buffers that learn from this option: the active one, or all (share_experience)
            learners = list(range(self.n)) if (train and cfg.share_experience) else [o]
            targets = {j: self.subgoals[j].target_of(obs, goal) for j in learners}
            target = targets[o]
            start_obs = obs
            phi_0 = {j: self._potential(self.subgoals[j].achieved_of(obs), targets[j]) for j in learners}
            phi_s = dict(phi_0)
            ext, shaped, k, reached = [], [], 0, False
            while True:
                if on_step is not None:
                    on_step(self.markers(o, target))
                if train and self.env_steps < cfg.learning_starts:
                    action = self.rng.uniform(self.low, self.high)
                else:
                    action = sub.act(obs["observation"], target, explore=train)
                next_obs, reward, terminated, truncated, info = env.step(action.astype(self.action_dtype))
                reached = sg.success(sg.achieved_of(next_obs), target)
                if train:
                    for j in learners:  # sub-controller j's view of this step, with its own target
                        sj = self.subgoals[j]
                        ach, ach_next = sj.achieved_of(obs), sj.achieved_of(next_obs)
                        reached_j = sj.success(ach_next, targets[j])
                        phi_next = self._potential(ach_next, targets[j])
                        term_j = reached_j or bool(terminated)  # CRITICAL: the option's time limit is not terminal
                        r_sub = sub_reward(cfg.shaping, reached_j, phi_s[j], phi_next, phi_0[j],
                                           self.sub_config.gamma, term_j)
                        self.sub_buffers[j].add({
                            "obs": obs["observation"], "achieved_goal": ach, "desired_goal": targets[j],
                            "action": action, "reward": r_sub, "next_obs": next_obs["observation"],
                            "next_achieved_goal": ach_next, "terminated": float(term_j),
                        })
                        phi_s[j] = phi_next
                        if j == o:
                            shaped.append(r_sub)
                    self.env_steps += 1
                    if self.env_steps >= cfg.learning_starts and len(self.sub_buffers[o]) >= cfg.batch_size:
                        for _ in range(cfg.gradient_steps):
                            out = sub.update(self._sub_batch(o))
                            self.sub_entropy[o] = out["entropy"]
                            for key, v in out.items():
                                losses[f"sub_{key}"].append(v)
                ext.append(float(reward))
                total, steps, k, obs = total + float(reward), steps + 1, k + 1, next_obs
                use[o] += 1
                done = bool(terminated or truncated)
                if option_done(reached, k, cfg.option_steps, done):
                    break
            n_options += 1
            n_reached += int(reached)
            if train:
                for j in learners:
                    self.sub_buffers[j].end_episode()
                R, discount = smdp_return(ext, self.meta_config.gamma)
                self.meta_buffer.add({"obs": self.meta_obs(start_obs), "action": float(o), "reward": R,
                                      "next_obs": self.meta_obs(obs), "terminated": float(terminated),
                                      "discount": discount})
                self.meta_buffer.end_episode()
                if self.env_steps >= cfg.learning_starts and len(self.meta_buffer) >= cfg.meta_batch_size:
                    for _ in range(cfg.meta_gradient_steps):
                        for key, v in self.meta.update(self._meta_batch()).items():
                            losses[f"meta_{key}"].append(v)
                if cfg.curriculum:  # hsac (no curriculum) neither updates nor logs one
                    self.curriculum.update(o, float(np.mean(shaped)), float(self.sub_entropy[o]), float(reached))
        if on_step is not None:
            on_step([])
        stats = {"steps": steps, "return": total, "is_success": float(info.get("is_success", 0.0)),
                 "options": n_options, "option_len": steps / n_options, "sub_success": n_reached / n_options}
        for i, sgi in enumerate(self.subgoals):
            stats[f"use_{sgi.name}"] = use[i] / steps
        if train:
            for who in ("curriculum", "uniform", "meta"):
                stats[f"chosen_{who}"] = chosen[who] / n_options
            for i, p in enumerate(self.curriculum.probabilities() if cfg.curriculum else ()):
                stats[f"p_{self.subgoals[i].name}"] = float(p)
        stats.update({key: float(np.mean(v)) for key, v in losses.items()})
        return stats

    def _sub_batch(self, o: int) -> dict:
        cfg, buf = self.config, self.sub_buffers[o]
        idx = buf.sample_indices(cfg.batch_size, self.rng)
        b = buf.gather(idx)
        if cfg.her_k > 0:
            b = relabel_sub_batch(b, buf, idx, self.rng, her.her_ratio(cfg.her_k), self.subgoals[o].threshold,
                                  cfg.shaping, cfg.potential_scale, self.sub_config.gamma)
        return {"obs": b["obs"], "goal": b["desired_goal"], "action": b["action"], "reward": b["reward"],
                "next_obs": b["next_obs"], "terminated": b["terminated"]}

    def _meta_batch(self) -> dict:
        buf = self.meta_buffer
        return buf.gather(buf.sample_indices(self.config.meta_batch_size, self.rng))

    def markers(self, option: int, target) -> list:
        """The active sub-goal's target, in the sub-controller's colour (``render.level_rgba(option + 1)``)."""
        return [(np.asarray(target, dtype=np.float64), render.level_rgba(option + 1))]

    # -- greedy acting outside run_episode (videos, checks) ------------------------------------
    def begin_episode(self) -> None:
        """Forget the running option (call after ``env.reset`` when driving :meth:`act` yourself)."""
        self._act_state = None

    def act(self, obs: dict, explore: bool = False) -> np.ndarray:
        """One primitive action: keeps the running option until it ends, then asks the meta-controller."""
        st = self._act_state
        if st is not None:
            sg = self.subgoals[st["option"]]
            if option_done(sg.success(sg.achieved_of(obs), st["target"]), st["k"], self.config.option_steps, False):
                st = None
        if st is None:
            o = int(self.meta.act(self.meta_obs(obs), explore=explore))
            st = {"option": o, "target": self.subgoals[o].target_of(obs, obs["desired_goal"]), "k": 0}
        st["k"] += 1
        self._act_state = st
        return self.subs[st["option"]].act(obs["observation"], st["target"], explore=explore)

    @property
    def active(self) -> tuple[int, np.ndarray] | None:
        """``(option, target)`` of the option :meth:`act` is running, or ``None``."""
        return None if self._act_state is None else (self._act_state["option"], self._act_state["target"])

    # -- checkpoints -------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {"meta": self.meta.state_dict(), "subs": [s.state_dict() for s in self.subs],
                "curriculum": self.curriculum.state_dict(), "sub_entropy": self.sub_entropy.copy()}

    def load_state_dict(self, state: dict) -> None:
        if len(state["subs"]) != self.n:
            raise ValueError(f"checkpoint has {len(state['subs'])} sub-controllers; this agent has {self.n}")
        self.meta.load_state_dict(state["meta"])
        for s, sd in zip(self.subs, state["subs"], strict=True):
            s.load_state_dict(sd)
        self.curriculum.load_state_dict(state["curriculum"])
        self.sub_entropy[:] = state["sub_entropy"]

    def resume_state(self) -> dict:
        return {"sub_buffers": [_compact(b) for b in self.sub_buffers], "meta_buffer": _compact(self.meta_buffer),
                "rng": self.rng.bit_generator.state, "env_steps": self.env_steps}

    def load_resume_state(self, state: dict) -> None:
        for b, s in zip(self.sub_buffers, state["sub_buffers"], strict=True):
            _uncompact(b, s)
        _uncompact(self.meta_buffer, state["meta_buffer"])
        self.rng.bit_generator.state = state["rng"]
        self.env_steps = int(state["env_steps"])


def _compact(buf: EpisodeReplay) -> dict:
    """``buf.state_dict()`` without the never-written tail of the preallocated storage."""
    state = buf.state_dict()
    used = buf.capacity if buf.n_transitions >= buf.capacity else buf.pos
    state["data"] = {k: v[:used].copy() for k, v in state["data"].items()}
    state["used"] = used
    return state


def _uncompact(buf: EpisodeReplay, state: dict) -> None:
    state = dict(state)
    used = int(state.pop("used", buf.capacity))
    data = {}
    for k, v in state["data"].items():
        full = np.zeros((buf.capacity, *buf.fields[k]), buf.dtypes[k])
        full[:used] = v
        data[k] = full
    state["data"] = data
    buf.load_state_dict(state)


# -------------------------------------------------------------------------------------------------
# Registration with train.py: ``hrl-edu train hsac-dcl ENV`` / ``hrl-edu train hsac ENV``
# -------------------------------------------------------------------------------------------------

#: presets: ``--preset <variant>`` picks the curriculum variant of hsac-dcl
PRESETS = {"paper": {"variant": "paper"}, "reverse": {"variant": "reverse"},
           "learning_progress": {"variant": "learning_progress"}}


def _spec(curriculum: bool) -> AlgoSpec:
    name = "hsac-dcl" if curriculum else "hsac"

    def defaults(env, preset):
        # CRITICAL (speed on 2 shared cores): 64x64 nets for both levels; the meta gamma equals the
        # sub-controllers' so that R and gamma^k are in the same units as flat SAC's returns.
        cur = CurriculumConfig()
        if preset is not None:
            if not curriculum or preset not in PRESETS:
                allowed = ", ".join(PRESETS) if curriculum else "none (hsac has no curriculum)"
                raise ValueError(f"{name}: unknown preset {preset!r}; allowed: {allowed}")
            cur = dataclasses.replace(cur, **PRESETS[preset])
        # the sub-controllers are flat SAC+HER's learner: the same settings (hrl_edu.flat.FLAT_SAC)
        return {"hsac": HSACConfig(curriculum=curriculum), "sac": SACConfig(**FLAT_SAC),
                "meta": DiscreteSACConfig(hidden=(64, 64), gamma=0.95), "curriculum": cur}

    def build(env, sections, seed):
        if sections["hsac"].curriculum != curriculum:
            raise ValueError(f"{name}: hsac.curriculum={sections['hsac'].curriculum} contradicts the algorithm; "
                             f"train {'hsac' if curriculum else 'hsac-dcl'} instead")
        return HSAC(env, sections["hsac"], sections["sac"], sections["meta"], sections["curriculum"], seed=seed)

    doc = ("hierarchical SAC, meta-controller over sub-goal SACs, "
           + ("options practised by a dynamic curriculum (HSAC-DCL)" if curriculum else "uniform practice, no curriculum"))
    return AlgoSpec(defaults, build, default_steps=10_000, doc=doc)


#: the entries of :data:`hrl_edu.algorithms.ALGORITHMS` this module defines
ALGORITHM_SPECS = {"hsac-dcl": _spec(True), "hsac": _spec(False)}
