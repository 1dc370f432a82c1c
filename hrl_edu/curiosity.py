r"""Curiosity for hierarchies (CHAC: Röder et al., 2020): one forward model per level, surprise as reward.

Each level :math:`i` learns a forward model :math:`f_i(s, a) \approx s'` of *its own* dynamics: at level 0
:math:`a` is the primitive action and :math:`s'` the next state; at a higher level :math:`a` is the subgoal it set
and :math:`s'` the state after the level below's attempt. Its prediction error is the surprise

.. math::

    e = \frac{1}{n}\sum_k \big(f_i(s, a)_k - s'_k\big)^2,

normalised with a low and a high reference error into :math:`[-1, 0]` and mixed with the extrinsic reward:

.. math::

    r_c = \frac{e - e_{lo}}{e_{hi} - e_{lo}} - 1, \qquad r = \eta\, r_e + (1 - \eta)\, r_c .

Surprising transitions (high :math:`e`) get :math:`r_c` near 0 (the best value under a :math:`-1/0` reward), so the
agent is drawn towards what it cannot predict yet.

What CHAC's code does (docs/reference.md section 3), and the switches here:

* the bonus is computed **at learning time** on every sampled batch, for **every** transition kind, penalties
  included (``apply_to="all"``; ``"no_penalty"`` leaves subgoal-testing penalties untouched);
* ``min``/``max`` are updated only while the list of seen errors is shorter than the level's buffer, then frozen
  (``normalisation="minmax"`` with ``freeze_minmax=True``; ``freeze_minmax=False`` keeps updating forever, the
  paper's plainer reading);
* errors outside the range are clipped, so :math:`r_c` always lies in :math:`[-1, 0]`;
* the forward model takes one Adam step (MSE) on the same batch.

**Why the default is neither** (``normalisation="window"``). CHAC's range is fixed by the *untrained* forward
model: its first errors are the largest it will ever make, so once it has learned, every error sits near
:math:`e_{\min}` and :math:`r_c \approx -1` for every transition: CHAC then equals the constant control
:math:`r_c = -1` up to noise (docs/reference.md section 8 has the run). An all-time min/max keeps the same
extremes.
``"window"`` takes :math:`e_{lo}, e_{hi}` as the ``window_trim`` and ``1 - window_trim`` quantiles of the last
``window`` errors (this batch included): the range follows the model as it learns, so :math:`r_c` keeps ranking
transitions by how surprising they are *now*.

**Controls** (``signal``): each keeps CHAC's rescaling :math:`\eta r_e + (1-\eta) r_c` and changes only
where :math:`r_c` comes from, so a difference to ``surprise`` is the surprise's *pairing with transitions*:

* ``constant``: :math:`r_c = -1`, no forward model (matches the range's floor, not the surprise's mean);
* ``matched``: the forward model trains and computes the surprise :math:`r_c^{s}` of the batch as usual, but the
  agent gets :math:`r_c = \mu + \sigma\,\xi`, :math:`\xi \sim \mathcal N(0, 1)` i.i.d., with :math:`\mu,
  \sigma` the mean and standard deviation of this batch's :math:`r_c^{s}`: the same mean and spread as the
  surprise, independent of the transition (not clipped, so both moments match; a draw may leave [-1, 0]);
* ``shuffled``: :math:`r_c = r_c^{s}_{\pi(k)}` for a random permutation :math:`\pi` of the batch: the very
  same values (identical distribution), their pairing with transitions destroyed.

Every signal but ``constant`` works with either normalisation (the range is updated from the real errors).

Pseudocode, per level update (plugged into :meth:`hrl_edu.hac.HAC.update` as a reward hook)::

    e  = prediction_error(f_i(s, a), s')          # no gradient
    minmax.update(e)                              # while not frozen
    r  = mix(r_e, normalise(e, minmax), eta)      # the learner trains on this r
    one MSE step of f_i on (s, a) -> s'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from hrl_edu import hac
from hrl_edu.agent import AlgoSpec
from hrl_edu.nets import mlp

APPLY_TO = ("all", "no_penalty")
SIGNALS = ("surprise", "constant", "matched", "shuffled")
NORMALISATIONS = ("window", "minmax")


def prediction_error(pred, target) -> np.ndarray:
    """Mean squared error per sample over the state dimensions: (B, n), (B, n) -> (B,)."""
    pred, target = np.asarray(pred), np.asarray(target)
    if pred.shape != target.shape:
        raise ValueError(f"prediction {pred.shape} and target {target.shape} shapes differ")
    return ((pred - target) ** 2).mean(axis=-1)


def normalise(err, lo: float, hi: float) -> np.ndarray:
    """:math:`r_c = (e - lo)/(hi - lo) - 1`, clipped to [-1, 0]; 0 span gives -1 (no surprise signal yet)."""
    err = np.asarray(err, dtype=np.float64)
    if not hi > lo:
        return np.full_like(err, -1.0)
    return np.clip((err - lo) / (hi - lo), 0.0, 1.0) - 1.0


def mix(r_extrinsic, r_curiosity, eta: float) -> np.ndarray:
    """:math:`\\eta r_e + (1-\\eta) r_c`; ``eta = 1`` gives the extrinsic reward back exactly."""
    if not 0.0 <= eta <= 1.0:
        raise ValueError(f"eta must be in [0, 1]; got {eta}")
    r_e = np.asarray(r_extrinsic, dtype=np.float32)
    if eta == 1.0:
        return r_e.copy()
    return (eta * r_e + (1.0 - eta) * np.asarray(r_curiosity, dtype=np.float32)).astype(np.float32)


def control(r_surprise, signal: str, rng: np.random.Generator) -> np.ndarray:
    """The r_c the agent gets from a batch's surprise ``r_surprise`` (B,) under ``signal`` (module docstring):
    ``surprise`` itself, ``matched`` = mean + std * N(0, 1) draws of its moments, ``shuffled`` = a permutation."""
    r = np.asarray(r_surprise, dtype=np.float64)
    if signal == "surprise":
        return r
    if signal == "matched":
        return r.mean() + r.std() * rng.standard_normal(r.shape)
    if signal == "shuffled":
        return r[rng.permutation(r.size)]
    raise ValueError(f"signal {signal!r} has no surprise to transform; allowed: surprise, matched, shuffled")


class RunningMinMax:
    """Min and max of every error seen, frozen after ``freeze_after`` errors (CHAC) or never (None)."""

    def __init__(self, freeze_after: int | None = None):
        self.lo, self.hi, self.count, self.freeze_after = np.inf, -np.inf, 0, freeze_after

    @property
    def frozen(self) -> bool:
        return self.freeze_after is not None and self.count >= self.freeze_after

    def update(self, err) -> None:
        if self.frozen:
            return
        err = np.asarray(err)
        if err.size:
            self.lo, self.hi = min(self.lo, float(err.min())), max(self.hi, float(err.max()))
            self.count += err.size

    def state_dict(self) -> dict:
        return {"lo": self.lo, "hi": self.hi, "count": self.count}

    def load_state_dict(self, s: dict) -> None:
        self.lo, self.hi, self.count = s["lo"], s["hi"], s["count"]


class WindowRange:
    """``lo``/``hi`` = the ``trim`` and ``1 - trim`` quantiles of the last ``size`` errors seen (a ring)."""

    def __init__(self, size: int = 10_000, trim: float = 0.05):
        if size < 2:
            raise ValueError(f"window must hold at least 2 errors; got {size}")
        if not 0.0 <= trim < 0.5:
            raise ValueError(f"window_trim must be in [0, 0.5); got {trim}")
        self.size, self.trim = int(size), float(trim)
        self.buf = np.zeros(self.size)
        self.n = self.pos = 0
        self.lo, self.hi = np.inf, -np.inf

    def update(self, err) -> None:
        err = np.asarray(err, dtype=np.float64).ravel()[-self.size:]
        idx = (self.pos + np.arange(err.size)) % self.size
        self.buf[idx] = err
        self.pos = int((self.pos + err.size) % self.size)
        self.n = min(self.n + err.size, self.size)
        if self.n:
            self.lo, self.hi = (float(q) for q in np.quantile(self.buf[:self.n], [self.trim, 1.0 - self.trim]))

    def state_dict(self) -> dict:
        return {"buf": self.buf.copy(), "n": self.n, "pos": self.pos, "lo": self.lo, "hi": self.hi}

    def load_state_dict(self, s: dict) -> None:
        self.buf[:] = s["buf"]
        self.n, self.pos, self.lo, self.hi = int(s["n"]), int(s["pos"]), s["lo"], s["hi"]


@dataclass
class CuriosityConfig:
    """Hyperparameters of CHAC's curiosity (one forward model per level)."""

    #: what a saved config.json without these fields meant (runs made before the field existed): it loads as made
    SAVED_BEFORE = {"normalisation": "minmax"}

    eta: float = 0.5
    """Weight of the extrinsic reward: r = eta r_e + (1 - eta) r_c (CHAC default 0.5)."""
    hidden: tuple[int, ...] = (256, 256, 256)
    """Forward model hidden layers (the RCHAC report uses 256x3; CHAC's click default is 128x3)."""
    lr: float = 1e-3
    """Adam learning rate of the forward models (CHAC ``fw_lr``)."""
    apply_to: str = "all"
    """Which transitions get the bonus: ``all`` (CHAC's code, penalties included) or ``no_penalty``."""
    normalisation: str = "window"
    """How e_lo, e_hi are found. ``window``: quantiles of the last ``window`` errors (follows the learning model;
    this package's default, see the module docstring). ``minmax``: CHAC's min and max of the errors seen, frozen
    per ``freeze_minmax`` (CHAC's paper and code)."""
    freeze_minmax: bool = True
    """``minmax`` only: freeze min/max once as many errors were seen as the level's buffer holds (CHAC's code);
    False keeps the all-time min/max (the CHAC paper's plainer reading)."""
    window: int = 10_000
    """``window`` only: how many recent errors set the range (about 10 batches of 1024)."""
    window_trim: float = 0.05
    """``window`` only: e_lo, e_hi are the trim and 1 - trim quantiles (0 = the window's min and max)."""
    signal: str = "surprise"
    """``surprise``: r_c from the forward model (CHAC). ``constant``: r_c = -1 always and no forward model is
    trained, a control: it keeps CHAC's rescaling of the reward (eta r_e - (1 - eta)) without the surprise.
    ``matched``: Gaussian draws with this batch's surprise mean and std, independent of the transitions.
    ``shuffled``: this batch's surprise values in a random order (a permutation within the batch). Both train
    the forward model as ``surprise`` does (see the module docstring)."""

    def __post_init__(self):
        self.hidden = tuple(self.hidden)
        if self.signal not in SIGNALS:
            raise ValueError(f"signal {self.signal!r} unknown; allowed: {', '.join(SIGNALS)}")
        if not 0.0 <= self.eta <= 1.0:
            raise ValueError(f"eta must be in [0, 1]; got {self.eta}")
        if self.apply_to not in APPLY_TO:
            raise ValueError(f"apply_to {self.apply_to!r} unknown; allowed: {', '.join(APPLY_TO)}")
        if self.normalisation not in NORMALISATIONS:
            raise ValueError(f"normalisation {self.normalisation!r} unknown; allowed: {', '.join(NORMALISATIONS)}")
        if self.window < 2:
            raise ValueError(f"window must be >= 2 errors; got {self.window}")
        if not 0.0 <= self.window_trim < 0.5:
            raise ValueError(f"window_trim must be in [0, 0.5); got {self.window_trim}")


class ForwardModel(nn.Module):
    """:math:`f(s, a) \\to \\hat s'`, an MLP on the concatenation [s, a]."""

    def __init__(self, obs_dim: int, act_dim: int, hidden=(256, 256, 256)):
        super().__init__()
        self.net = mlp(obs_dim + act_dim, tuple(hidden), obs_dim)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat([obs, action], dim=-1))


class Curiosity:
    """One level's forward model, its running min/max and the reward it adds to sampled batches."""

    def __init__(self, obs_dim: int, act_dim: int, config: CuriosityConfig | None = None, capacity: int | None = None,
                 seed: int = 0):
        self.config = cfg = config or CuriosityConfig()
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            self.model = ForwardModel(obs_dim, act_dim, cfg.hidden)
        self.opt = torch.optim.Adam(self.model.parameters(), lr=cfg.lr)
        self.rng = np.random.default_rng([seed, 3001])  # the controls' draws: their own stream
        if cfg.normalisation == "window":
            self.minmax: RunningMinMax | WindowRange = WindowRange(cfg.window, cfg.window_trim)
        else:
            self.minmax = RunningMinMax(capacity if cfg.freeze_minmax else None)

    def error(self, obs, action, next_obs) -> np.ndarray:
        """Per-sample prediction error; any float dtype in (the model runs in float32, as in train_step)."""
        obs, action = (torch.as_tensor(np.asarray(x, np.float32)) for x in (obs, action))
        with torch.no_grad():
            pred = self.model(obs, action).numpy()
        return prediction_error(pred, np.asarray(next_obs, np.float32))

    def reward(self, batch: dict, penalty_mask: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
        """The mixed reward for ``batch`` (obs, action, next_obs, reward) and diagnostics; updates min/max."""
        if self.config.signal == "constant":
            err = np.zeros(len(batch["reward"]))
            r_c = np.full(len(batch["reward"]), -1.0)
        else:
            err = self.error(batch["obs"], batch["action"], batch["next_obs"])
            self.minmax.update(err)
            r_c = control(normalise(err, self.minmax.lo, self.minmax.hi), self.config.signal, self.rng)
        mixed = mix(batch["reward"], r_c, self.config.eta)
        if self.config.apply_to == "no_penalty" and penalty_mask is not None:
            mixed[penalty_mask] = np.asarray(batch["reward"])[penalty_mask]
        p10, p50, p90 = np.quantile(r_c, [0.1, 0.5, 0.9])  # the distribution, not only its mean (tutorial 05)
        return mixed, {"curiosity_mean": float(r_c.mean()), "curiosity_p10": float(p10),
                       "curiosity_p50": float(p50), "curiosity_p90": float(p90), "fw_error": float(err.mean())}

    def train_step(self, batch: dict) -> float:
        """One MSE step of the forward model on (s, a) -> s' (none for the constant control: returns 0)."""
        if self.config.signal == "constant":
            return 0.0
        obs, act, nxt = (torch.as_tensor(np.asarray(batch[k], np.float32)) for k in ("obs", "action", "next_obs"))
        loss = ((self.model(obs, act) - nxt) ** 2).mean()
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        self.opt.step()
        return float(loss.item())

    def state_dict(self) -> dict:
        return {"model": self.model.state_dict(), "opt": self.opt.state_dict(), "minmax": self.minmax.state_dict(),
                "rng": self.rng.bit_generator.state}

    def load_state_dict(self, s: dict) -> None:
        saved = "window" if "buf" in s["minmax"] else "minmax"
        if saved != self.config.normalisation:
            raise ValueError(f"this forward model was saved with curiosity.normalisation={saved!r}, the config says "
                             f"{self.config.normalisation!r}: load it with --set curiosity.normalisation={saved}")
        self.model.load_state_dict(s["model"])
        self.opt.load_state_dict(s["opt"])
        self.minmax.load_state_dict(s["minmax"])
        if "rng" in s:  # saved before the controls existed: nothing drawn yet
            self.rng.bit_generator.state = s["rng"]


# ------------------------------------------------------------------------------------------------
# CHAC = HAC + one Curiosity per level, plugged in through HAC's batch hooks
# ------------------------------------------------------------------------------------------------


def attach(agent, config: CuriosityConfig, seed: int = 0) -> list[Curiosity]:
    """Give every level of a HAC ``agent`` its forward model and add the curiosity reward as a batch hook.

    The hook runs after the hooks already attached (so a reward another hook recomputes is the r_e mixed
    here), replaces ``batch["reward"]`` by ``eta r_e + (1 - eta) r_c`` and trains the forward model on the
    same batch. Returns the per-level :class:`Curiosity` objects (the caller checkpoints them).
    """
    models = [Curiosity(agent.obs_dim, lvl.act_dim, config, capacity=lvl.buffer.capacity, seed=seed + 1000 + i)
              for i, lvl in enumerate(agent.levels)]

    def hook(level: int, batch: dict) -> dict:
        cur = models[level]
        mixed, info = cur.reward(batch, penalty_mask=batch["kind"] == hac.SUBGOAL_TEST)
        batch["reward"] = mixed
        info["fw_loss"] = cur.train_step(batch)
        return info

    agent.batch_hooks.append(hook)
    return models


class CHAC(hac.HAC):
    """HAC whose every level learns from ``eta r_e + (1 - eta) r_c`` (see the module docstring)."""

    def __init__(self, env, config, learner_config, curiosity_config: CuriosityConfig, seed: int = 0):
        super().__init__(env, config, learner_config, seed=seed)
        self.curiosity_config = curiosity_config
        self.curiosity = attach(self, curiosity_config, seed)

    def state_dict(self) -> dict:
        return {**super().state_dict(), "curiosity": [c.state_dict() for c in self.curiosity]}

    def load_state_dict(self, state: dict) -> None:
        super().load_state_dict(state)
        if "curiosity" not in state:
            raise ValueError("this checkpoint has no forward models: it was saved by plain HAC, not CHAC")
        for c, s in zip(self.curiosity, state["curiosity"], strict=True):
            c.load_state_dict(s)


def _defaults(env, preset):
    return {**hac.SPEC.defaults(env, preset), "curiosity": CuriosityConfig()}


def _build(env, sections, seed):
    cfg = sections["hac"]
    return CHAC(env, cfg, sections[cfg.learner], sections["curiosity"], seed=seed)


#: the entries of :data:`hrl_edu.algorithms.ALGORITHMS` this module defines
ALGORITHM_SPECS = {"chac": AlgoSpec(_defaults, _build, default_steps=hac.SPEC.default_steps,
                                           train_defaults=hac.SPEC.train_defaults,
                                           doc="Curious HAC (Röder et al. 2020): HAC + per-level forward-model curiosity")}
