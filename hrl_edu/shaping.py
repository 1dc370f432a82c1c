r"""Reward shaping from a potential: Ng et al.'s form, which keeps optimal policies, and HSAC-DCL's variant.

**Potential-based shaping** (Ng, Harada & Russell, 1999) adds

.. math::

    F(s, s') = \gamma\,\Phi(s', g) - \Phi(s, g)

to every reward. Along any trajectory the added terms telescope,

.. math::

    \sum_{t=0}^{T-1} \gamma^t F(s_t, s_{t+1}) = \gamma^T \Phi(s_T, g) - \Phi(s_0, g),

so every policy's return changes by the same amount up to the start state (and the end, which vanishes for
:math:`\gamma^T \to 0` or :math:`\Phi(s_T) = 0` at terminal states): the ranking of policies, hence the optimal
policy, is unchanged. Proof sketch: :math:`Q'(s,a) = Q(s,a) - \Phi(s)` solves the shaped Bellman equation.

**The HSAC-DCL paper's form** (seed ``000``) calls itself potential-based but writes

.. math::

    F(s, g) = \Phi(s, g) - \Phi(s_0, g),

a bonus for the progress *made since the start*, paid at every step. It does not telescope: staying near the
goal for a long time earns it again and again, so it can change which policy is optimal (e.g. lingering instead
of finishing). Both are here; tutorial 08 measures the difference.

``TRAP``: at a true terminal state the next potential must count as 0 for Ng's guarantee
(:func:`ng_shaping` does this with ``terminated``); at a time-limit truncation it must not.
"""

from __future__ import annotations

import numpy as np

FORMS = ("ng", "paper", "none")


def negative_distance(achieved, goal, scale: float = 1.0) -> np.ndarray:
    """Default potential :math:`\\Phi(s, g) = -\\lVert \\phi(s) - g \\rVert / \\text{scale}` (vectorised over leading axes)."""
    achieved, goal = np.asarray(achieved, dtype=np.float64), np.asarray(goal, dtype=np.float64)
    if achieved.shape[-1] != goal.shape[-1]:
        raise ValueError(f"achieved {achieved.shape} and goal {goal.shape} differ in their last axis")
    return -np.linalg.norm(achieved - goal, axis=-1) / scale


def ng_shaping(phi_s, phi_next, gamma: float, terminated=0.0) -> np.ndarray:
    """:math:`F = \\gamma (1 - d) \\Phi(s') - \\Phi(s)`: Ng et al.'s policy-invariant shaping term."""
    phi_s, phi_next = np.asarray(phi_s, dtype=np.float64), np.asarray(phi_next, dtype=np.float64)
    return gamma * (1.0 - np.asarray(terminated, dtype=np.float64)) * phi_next - phi_s


def paper_shaping(phi_s, phi_s0) -> np.ndarray:
    """:math:`F = \\Phi(s) - \\Phi(s_0)`: the HSAC-DCL paper's term (not policy-invariant)."""
    return np.asarray(phi_s, dtype=np.float64) - np.asarray(phi_s0, dtype=np.float64)


def shaped_reward(form: str, reward, phi_s, phi_next, phi_s0, gamma: float, terminated=0.0) -> np.ndarray:
    """Extrinsic reward plus the shaping term of ``form`` (``ng``, ``paper`` or ``none``).

    For ``paper`` the term uses the state the reward is paid for, :math:`s' = s_{t+1}`.
    """
    reward = np.asarray(reward, dtype=np.float64)
    if form == "none":
        return reward
    if form == "ng":
        return reward + ng_shaping(phi_s, phi_next, gamma, terminated)
    if form == "paper":
        return reward + paper_shaping(phi_next, phi_s0)
    raise ValueError(f"shaping form {form!r} unknown; allowed: {', '.join(FORMS)}")
