r"""Instruments that say *why* a goal-conditioned actor-critic run fails, and a reading of them.

A sparse-reward run that stays at 0 success looks the same whatever broke. A few measurements,
taken on a batch of the level's own replay buffer, tell the usual causes apart:

=====================  ===========================================  =====================================
instrument             definition (batch of B rows)                 what a bad value means
=====================  ===========================================  =====================================
``sat``                share of actor outputs with |u| > 3,         the actor sits on its bounds
                       u = pre-tanh (``tanh(3) = 0.995``)           (bang-bang); dpi/du ~ 0 there
``q_sens``             mean Q(s, pi(s, g), g) - Q(s, a_unif, g)     ~ 0: the critic ignores the action,
                                                                    so the actor gets no direction
``logit_out6``         share of bounded-critic logits beyond +-6    the sigmoid is flat: dQ/da ~ 0
                       (``sigmoid(6) = 0.9975``)
``r0_<kind>``          share of rows with r = 0, per transition     hindsight goals ~ 1: relabels are
                       kind (ha hindsight action, hg hindsight      trivial (already reached), they
                       goal, test subgoal test)                     teach nothing about moving
``r0pos_<kind>``       the same on the subgoal's position dims      as above, for where the body is
``in_big``             share of the network's inputs (state and     > 0: some inputs lie far outside the
                       goal, as the first layer sees them) whose    unit range the first layer's
                       RMS over the batch exceeds 3                 initialisation expects
``in_big_energy``      share of sum_k RMS_k^2 those inputs carry    ~ 1: they drown every other input
                                                                    (raw positions beside joint angles)
``in_const``           share of inputs constant over the batch      inputs that carry no information
=====================  ===========================================  =====================================

:func:`level_instruments` computes them for one learner (DDPG or SAC); :meth:`hrl_edu.hac.HAC.diagnostics`
for every level of a hierarchy, and :func:`hrl_edu.train.train` writes them into ``metrics.csv`` at
every evaluation. :func:`readings` turns one row into one line per level; ``hrl-edu diagnose RUN_DIR``
prints them; :func:`plot_instruments` draws runs side by side. A run made before the input-scale
instruments were recorded gets them from :func:`probe_inputs` (random-action episodes of the run's own env, fed
as its config says the networks were fed).

Everything here is pure: a batch in, numbers out; the generator is the caller's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

#: |pre-tanh| above this counts as saturated (tanh(3) = 0.995)
SAT_THRESHOLD = 3.0
#: |logit| above this counts as a saturated sigmoid (sigmoid(6) = 0.9975)
LOGIT_THRESHOLD = 6.0
#: an input whose RMS over a batch is above this lies outside the unit range the first layer's initialisation
#: (weights drawn from one range for every input) expects
INPUT_RANGE = 3.0
#: transition-kind codes of hrl_edu.hac (0, 1, 2) and their short names in the metrics
KIND_NAMES = ("ha", "hg", "test")

__all__ = [
    "saturation",
    "logit_summary",
    "reward_zero_share",
    "position_zero_share",
    "input_scale",
    "level_instruments",
    "probe_inputs",
    "readings",
    "diagnose",
    "plot_instruments",
    "subgoal_alignment",
]


def saturation(preact, threshold: float = SAT_THRESHOLD) -> float:
    """Share of pre-tanh actor outputs with ``|u| > threshold`` (all rows and action dimensions).

    >>> saturation(np.array([[0.0, 5.0], [-4.0, 1.0]]))
    0.5
    """
    u = np.abs(np.asarray(preact, dtype=np.float64))
    return float(np.mean(u > threshold)) if u.size else float("nan")


def logit_summary(logits, threshold: float = LOGIT_THRESHOLD) -> dict[str, float]:
    """``{"logit_out6": share beyond +-threshold, "logit_mean": mean}`` of a critic's pre-sigmoid logits.

    >>> logit_summary(np.array([-10.0, 0.0, 2.0, 8.0]))
    {'logit_out6': 0.5, 'logit_mean': 0.0}
    """
    x = np.asarray(logits, dtype=np.float64)
    return {"logit_out6": float(np.mean(np.abs(x) > threshold)), "logit_mean": float(np.mean(x))}


def reward_zero_share(reward, kind, prefix: str = "r0") -> dict[str, float]:
    """Share of ``reward == 0`` rows per transition kind (codes 0, 1, 2 -> ``ha``, ``hg``, ``test``).

    Kinds absent from the batch are left out.

    >>> reward_zero_share(np.array([0.0, -1.0, 0.0, 0.0]), np.array([0, 0, 1, 1]))
    {'r0_ha': 0.5, 'r0_hg': 1.0}
    """
    reward, kind = np.asarray(reward), np.asarray(kind)
    out = {}
    for code, name in enumerate(KIND_NAMES):
        sel = kind == code
        if sel.any():
            out[f"{prefix}_{name}"] = float(np.mean(reward[sel] == 0.0))
    return out


def position_zero_share(achieved, goal, threshold, dims, kind) -> dict[str, float]:
    """``reward_zero_share`` of the reward recomputed on the dimensions ``dims`` alone (e.g. x, y).

    ``achieved`` and ``goal`` are ``(B, U)`` subgoals; a row counts as reached when every chosen
    dimension is within its threshold.
    """
    dims = np.asarray(dims, np.int64)
    a, g = np.asarray(achieved)[:, dims], np.asarray(goal)[:, dims]
    reached = np.all(np.abs(a - g) < np.asarray(threshold)[dims], axis=-1)
    return reward_zero_share(np.where(reached, 0.0, -1.0), kind, prefix="r0pos")


def input_scale(x, threshold: float = INPUT_RANGE) -> dict[str, float]:
    r"""How the network's inputs ``x`` (``(B, D)``: state and goal, as the first layer sees them) sit against its range.

    With ``RMS_k = sqrt(mean_b x_{bk}^2)`` per input ``k``: ``in_big`` = share of inputs with ``RMS_k > threshold``;
    ``in_big_energy`` = :math:`\sum_{k\ \mathrm{big}} RMS_k^2 / \sum_k RMS_k^2`, the share of the first layer's
    input those inputs carry (at initialisation every weight has the same spread, so a unit's pre-activation variance
    is proportional to :math:`\sum_k RMS_k^2`); ``in_rms_max`` the largest ``RMS_k``, ``in_rms_max_dim`` its index;
    ``in_const`` = share of inputs constant over the batch.

    >>> out = input_scale(np.array([[10.0, 1.0, 0.5], [-10.0, -1.0, 0.5]]))
    >>> out["in_big"], round(out["in_big_energy"], 3), out["in_rms_max"], out["in_const"]
    (0.3333333333333333, 0.988, 10.0, 0.3333333333333333)
    """
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 2 or not x.size:
        raise ValueError(f"input_scale needs a (batch, inputs) array with rows; got shape {x.shape}")
    rms = np.sqrt(np.mean(x**2, axis=0))
    big = rms > threshold
    total = float(np.sum(rms**2))
    return {"in_big": float(np.mean(big)), "in_big_energy": float(np.sum(rms[big] ** 2) / total) if total > 0 else 0.0,
            "in_rms_max": float(rms.max()), "in_rms_max_dim": float(np.argmax(rms)),
            "in_const": float(np.mean(np.ptp(x, axis=0) <= 1e-12 * (1 + np.abs(x).max(axis=0))))}


def _network_inputs(learner, obs, goal) -> np.ndarray:
    """``[obs, goal]`` as the learner's first layer sees them: through its input normaliser when it has one."""
    norm = getattr(learner, "norm", None)
    if norm is not None:
        with torch.no_grad():
            obs, goal = norm(obs, goal)
    return torch.cat([obs, goal], dim=-1).numpy()


def _actor_parts(learner, obs, goal):
    """(pre-tanh u, greedy action) of a DDPG (deterministic actor) or SAC (Gaussian mean) learner."""
    actor = learner.actor
    if hasattr(learner, "q1"):  # SAC: the mean of the Gaussian is the greedy pre-activation
        mean, _ = actor.preactivation(obs, goal)
        return mean, torch.tanh(mean) * actor.half_range + actor.mid
    u = actor.preactivation(obs, goal)
    return u, actor.squash(u)


def level_instruments(learner, batch: dict, rng: np.random.Generator, position=None) -> dict[str, float]:
    """The instruments of one learner on one batch of its replay (see the module docstring).

    ``batch``: ``obs (B, S)``, ``goal (B, G)``, ``action (B, A)``, ``reward (B,)``, ``kind (B,)``.
    ``position``: optional ``(achieved_subgoal (B, U), threshold (U,), dims)`` for ``r0pos_*``.
    ``rng`` draws the uniform random actions of ``q_sens``.
    """
    obs = torch.as_tensor(np.asarray(batch["obs"], np.float32))
    goal = torch.as_tensor(np.asarray(batch["goal"], np.float32))
    critic = learner.q1 if hasattr(learner, "q1") else learner.critic
    low, high = learner.low, learner.high
    uniform = torch.as_tensor(rng.uniform(low, high, size=(len(obs), low.size)).astype(np.float32))
    with torch.no_grad():
        u, pi = _actor_parts(learner, obs, goal)
        q_pi = critic(obs, pi, goal)
        q_rand = critic(obs, uniform, goal)
        out = {
            "sat": saturation(u.numpy()),
            "q_pi": float(q_pi.mean()),
            "q_sens": float((q_pi - q_rand).mean()),
        }
        if critic.q_bound is not None:
            out.update(logit_summary(critic.logit(obs, pi, goal).numpy()))
    out.update(input_scale(_network_inputs(learner, obs, goal)))
    if "kind" in batch:
        out.update(reward_zero_share(batch["reward"], batch["kind"]))
        if position is not None:
            achieved, threshold, dims = position
            out.update(position_zero_share(achieved, batch["goal"], threshold, dims, batch["kind"]))
    return out


# ------------------------------------------------------------------------------------------------
# Reading a run
# ------------------------------------------------------------------------------------------------


def _levels(row: dict) -> list[int]:
    return sorted({int(k[1 : k.index("_")]) for k in row if k[0] == "l" and k[1 : k.find("_")].isdigit()})


def readings(row: dict) -> list[str]:
    """One line per level reading its instruments in ``row`` (a metrics.csv row), worst symptom first.

    The thresholds are absolute: a random action instead of the policy's costs about one step's reward
    (-1) whatever H is, so ``q_sens`` < 0.05 means the critic barely tells them apart.
    """
    lines = []
    levels = _levels(row)
    for i in levels:
        def get(key, i=i):
            v = row.get(f"l{i}_{key}")
            return None if v is None or (isinstance(v, float) and np.isnan(v)) else float(v)

        problems = []
        sat, sens, logits, hg = get("sat"), get("q_sens"), get("logit_out6"), get("r0_hg")
        if sat is not None and sat > 0.8:
            problems.append(f"saturated: {sat:.0%} of actions at the bound")
        if sens is not None and abs(sens) < 0.05:  # < 1/20 of one step's reward: the action hardly matters
            problems.append(f"its critic ignores the action (Q(pi) - Q(random) = {sens:+.3f})")
        if logits is not None and logits > 0.5:
            problems.append(f"{logits:.0%} of its critic's logits beyond +-6 (flat sigmoid, dQ/da ~ 0)")
        big, energy = get("in_big"), get("in_big_energy")
        if energy is not None and energy > 0.5:
            dim = get("in_rms_max_dim")
            problems.append(f"inputs out of scale: {big:.0%} of its inputs have RMS above {INPUT_RANGE:g} (largest "
                            f"{get('in_rms_max'):.1f}" + (f", input {dim:.0f}" if dim is not None else "") + ") and "
                            f"carry {energy:.0%} of what its first layer sees; normalise them "
                            "(ddpg.normalise_inputs=true)")
        if hg is not None and hg > 0.9:
            pos = get("r0pos_hg")
            extra = f"; {pos:.0%} in position alone" if pos is not None else ""
            problems.append(f"hindsight goals trivial: {hg:.0%} already reached{extra}")
        above = row.get(f"l{i + 1}_subgoal_success")
        if above is not None and not np.isnan(float(above)) and float(above) < 0.1:
            problems.append(f"reaches {float(above):.0%} of level {i + 1}'s subgoals")
        # a level that does its job is not failing, whatever an instrument says (a walking ant's torques
        # are often bang-bang): competence first = subgoals reached below the top, success at the top
        competence = above if i < levels[-1] else row.get("eval_success_rate")
        if competence is not None and not np.isnan(float(competence)) and float(competence) >= 0.5:
            what = f"of level {i + 1}'s subgoals" if i < levels[-1] else "greedy success"
            parts = [f"{k} {get(k):.2f}" for k in ("sat", "q_sens", "logit_out6", "r0_hg") if get(k) is not None]
            lines.append(f"level {i}: works ({float(competence):.0%} {what}; " + ", ".join(parts) + ")")
        elif problems:
            lines.append(f"level {i}: " + "; ".join(problems))
        else:
            parts = [f"{k} {get(k):.2f}" for k in ("sat", "q_sens", "logit_out6", "r0_hg") if get(k) is not None]
            lines.append(f"level {i}: no symptom (" + ", ".join(parts) + ")")
    return lines


def subgoal_alignment(agent, env, episodes: int = 4, seed: int = 10_000, dims=slice(0, 2)) -> dict[str, float]:
    """Does the top level send level 0 towards the goal? Greedy episodes of a 2-level HAC agent, traced.

    Per attempt, the cosine between the subgoal's direction from the attempt's start and the goal's direction
    (on the coordinates ``dims``, default x, y); ~0 means the top level proposes reachable subgoals in no
    particular direction: level 0 works, level 1 has not learned where to go. Returns the mean cosine, the
    level-0 hit rate, the mean subgoal distance and the success rate.
    """
    from hrl_edu import trace

    eps = [trace.greedy_trace(agent, env, seed=seed + i) for i in range(episodes)]
    cos = trace.cos_to_goal(eps, dims)
    dist = [float(np.linalg.norm((a["subgoal"] - a["start"])[dims])) for ep in eps for a in ep["attempts"]]
    hits, success = [ep["hit_rate"] for ep in eps], [ep["is_success"] for ep in eps]
    return {"cos_to_goal": float(np.mean(cos)) if cos else float("nan"), "hit_rate": float(np.mean(hits)),
            "subgoal_distance": float(np.mean(dist)), "success": float(np.mean(success))}


INSTRUMENT_KEYS = ("sat", "q_sens", "q_pi", "logit_out6", "r0_ha", "r0_hg", "r0pos_hg", "r0_test", "in_big",
                   "in_big_energy", "in_rms_max")
#: the input-scale instruments (what :func:`probe_inputs` adds to a run recorded without them)
INPUT_KEYS = ("in_big", "in_big_energy", "in_rms_max", "in_rms_max_dim", "in_const")


def probe_inputs(run_dir: str | Path, episodes: int = 5, max_steps: int = 200, seed: int = 0) -> dict[str, float]:
    """The input-scale instruments of every level of a run, measured without its checkpoint or replay buffer.

    Plays ``episodes`` random-action episodes (at most ``max_steps`` steps each) of the run's env (``config.json``:
    env id and arguments) and feeds each level the inputs it gets: the state with the task goal (top level) or
    with subgoals, states reached later in the episode (the levels below). With ``normalise_inputs`` in the
    learner's config, the inputs are normalised as :class:`hrl_edu.nets.InputNorm` does, with the probe's own
    mean and variance. Returns ``{"l{i}_in_big": ..., ...}``.
    """
    import json

    from hrl_edu.agent import make_env
    from hrl_edu.envs import contract

    data = json.loads((Path(run_dir) / "config.json").read_text())
    sections = data.get("sections", {})
    hac_cfg = sections.get("hac", {})
    levels = int(hac_cfg.get("levels", 1))
    learner_cfg = sections.get(hac_cfg.get("learner", "ddpg"), {})
    env = make_env(data["train"]["env_id"], **data.get("env_kwargs", {}))
    c = contract(env)
    rng = np.random.default_rng(seed)
    states, goals, later = [], [], []
    for ep in range(episodes):
        obs, _ = env.reset(seed=seed + ep)
        ep_states = [obs["observation"]]
        for _ in range(max_steps):
            obs, _, terminated, truncated, _ = env.step(rng.uniform(env.action_space.low, env.action_space.high)
                                                        .astype(env.action_space.dtype))
            ep_states.append(obs["observation"])
            goals.append(obs["desired_goal"])
            if terminated or truncated:
                break
        ep_states = np.asarray(ep_states)
        t = np.arange(1, len(ep_states))
        states.append(ep_states[t - 1])
        later.append(ep_states[np.minimum(t + rng.integers(0, 20, t.size), len(ep_states) - 1)])
    env.close()
    states, goals, later = np.concatenate(states), np.asarray(goals), np.concatenate(later)
    out = {}
    for i in range(levels):
        goal = goals if i == levels - 1 else np.asarray(c.project_to_subgoal(later))
        x = np.hstack([states, goal])
        if learner_cfg.get("normalise_inputs"):
            clip = float(learner_cfg.get("norm_clip", 5.0))
            x = np.clip((x - x.mean(0)) / np.sqrt(x.var(0) + 1e-2), -clip, clip)
        out.update({f"l{i}_{k}": v for k, v in input_scale(x).items()})
    return out


def diagnose(run_dir: str | Path) -> str:
    """A text report of a run directory: the instruments at the first, middle and last evaluation, and the readings.

    Raises ``FileNotFoundError`` / ``ValueError`` naming the directory when it has no metrics or no instruments.
    """
    from hrl_edu.runs import read_metrics

    run_dir = Path(run_dir)
    if not (run_dir / "metrics.csv").exists():
        raise FileNotFoundError(f"{run_dir} has no metrics.csv: not a run directory (hrl-edu train ... --out DIR makes one)")
    rows = read_metrics(run_dir)
    if not rows:
        raise ValueError(f"{run_dir}/metrics.csv has no evaluation rows yet")
    levels = _levels(rows[-1])
    have = [k for k in INSTRUMENT_KEYS if any(f"l{i}_{k}" in rows[-1] for i in levels)]
    if not have:
        raise ValueError(
            f"{run_dir}/metrics.csv has no instruments (l0_sat, l0_q_sens, ...): it was made by an older "
            "hrl-edu or by an algorithm without HAC's levels"
        )
    picks = sorted({0, len(rows) // 2, len(rows) - 1})
    lines = [f"run {run_dir}: {len(rows)} evaluations, last at {int(rows[-1]['env_steps'])} env steps, "
             f"greedy success {rows[-1].get('eval_success_rate', float('nan')):.2f}"]
    last = dict(rows[-1])
    if not any(f"l{i}_in_big" in last for i in levels) and (run_dir / "config.json").exists():
        probed = probe_inputs(run_dir)
        last.update(probed)
        lines.append("input scale (not recorded by this run; probed on random-action episodes of its env, fed as "
                     "its config feeds the networks):")
        for i in levels:
            lines.append(f"  level {i}: " + ", ".join(f"{k} {probed[f'l{i}_{k}']:.2f}" for k in INPUT_KEYS
                                                       if f"l{i}_{k}" in probed))
    header = f"{'env steps':>10} {'level':>5} " + " ".join(f"{k:>10}" for k in have + ["subgoal_hit"])
    lines.append(header)
    for r in (rows[p] for p in picks):
        for i in levels:
            vals = [r.get(f"l{i}_{k}", float("nan")) for k in have] + [r.get(f"l{i + 1}_subgoal_success", float("nan"))]
            lines.append(f"{int(r['env_steps']):>10} {i:>5} " + " ".join(f"{float(v):>10.3f}" for v in vals))
    lines.append("reading (last evaluation):")
    lines += ["  " + line for line in readings(last)]
    return "\n".join(lines)


def plot_instruments(runs: dict, level: int = 0, keys=("eval_success_rate", "sat", "q_sens", "logit_out6", "r0_hg",
                     "subgoal_hit"), axes=None, colors: dict | None = None, ncols: int | None = None):
    """Curves of the instruments of several runs side by side. Returns the figure.

    ``runs`` = {label: run_dir} (one line each) or {label: [run_dir, ...]} (a group: one colour, one line per run,
    one legend entry). ``colors`` = {label: colour} (default: the tab10 cycle). ``ncols`` wraps the panels into a
    grid (default: one row). The legend sits outside the panels, below them. ``subgoal_hit`` is the share of level
    ``level + 1``'s subgoals that level ``level`` reached.
    """
    import matplotlib.pyplot as plt

    from hrl_edu.runs import read_metrics

    if axes is None:
        ncols = len(keys) if ncols is None else int(ncols)
        nrows = -(-len(keys) // ncols)
        fig, axes = plt.subplots(nrows, ncols, figsize=(3.1 * ncols, 2.6 * nrows + 0.6), constrained_layout=True,
                                 squeeze=False)
        for ax in np.asarray(axes).flat[len(keys):]:
            ax.set_visible(False)
    else:
        fig = np.asarray(axes).flat[0].figure
    titles = {
        "eval_success_rate": ("greedy success", "share of episodes"),
        "sat": (f"level {level}: actor outputs with |u| > 3", "share of outputs"),
        "q_sens": (f"level {level}: Q(pi) - Q(random)", "Q difference"),
        "logit_out6": (f"level {level}: critic logits beyond +-6", "share of logits"),
        "r0_hg": (f"level {level}: hindsight goals already met", "share of relabels"),
        "subgoal_hit": (f"level {level}: subgoals reached", "share of subgoals"),
    }
    colors = dict(colors or {})
    for n, (label, dirs) in enumerate(runs.items()):
        dirs = [dirs] if isinstance(dirs, (str, Path)) else list(dirs)
        colour = colors.get(label, plt.cm.tab10.colors[n % 10])
        for j, run_dir in enumerate(dirs):
            rows = read_metrics(run_dir)
            x = np.array([r["env_steps"] for r in rows]) / 1000
            for ax, key in zip(np.asarray(axes).flat, keys, strict=False):
                col = key if key == "eval_success_rate" else (
                    f"l{level + 1}_subgoal_success" if key == "subgoal_hit" else f"l{level}_{key}")
                y = np.array([r.get(col, np.nan) for r in rows], dtype=float)
                ax.plot(x, y, color=colour, alpha=0.75 if len(dirs) > 1 else 1.0,
                        label=(f"{label} ({len(dirs)} runs)" if len(dirs) > 1 else label) if j == 0 else None)
    for ax, key in zip(np.asarray(axes).flat, keys, strict=False):
        title, ylabel = titles.get(key, (key, key))
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("env steps (thousands)")
        ax.set_ylabel(ylabel, fontsize=8)
        ax.grid(alpha=0.3)
    handles, labels = np.asarray(axes).flat[0].get_legend_handles_labels()
    constrained = type(fig.get_layout_engine()).__name__ == "ConstrainedLayoutEngine"
    fig.legend(handles, labels, loc="outside lower center" if constrained else "lower center",
               ncols=min(len(labels), 4), fontsize=8, frameon=False)
    return fig
