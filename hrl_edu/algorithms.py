"""The algorithms ``hrl-edu train ALGO`` knows, by name: one table, written out.

Each entry is an :class:`~hrl_edu.agent.AlgoSpec` defined beside its agent. The table is read-only; a new
algorithm is one line here (and a module that defines its spec).
"""

from __future__ import annotations

from types import MappingProxyType

from hrl_edu import curiosity, hac, hsac, rchac
from hrl_edu.agent import AlgoSpec
from hrl_edu.flat import flat_spec

ALGORITHMS: MappingProxyType[str, AlgoSpec] = MappingProxyType({
    "sac-her": flat_spec("sac", use_her=True),
    "sac": flat_spec("sac", use_her=False),
    "ddpg-her": flat_spec("ddpg", use_her=True),
    "ddpg": flat_spec("ddpg", use_her=False),
    "hac": hac.SPEC,
    "chac": curiosity.ALGORITHM_SPECS["chac"],
    "hac-reg": rchac.ALGORITHM_SPECS["hac-reg"],
    "rchac": rchac.ALGORITHM_SPECS["rchac"],
    "hsac": hsac.ALGORITHM_SPECS["hsac"],
    "hsac-dcl": hsac.ALGORITHM_SPECS["hsac-dcl"],
})


def lookup(name: str) -> AlgoSpec:
    """The spec of algorithm ``name``; ValueError naming it and the allowed names when it is unknown."""
    if name not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {name!r}; allowed: {', '.join(sorted(ALGORITHMS))}")
    return ALGORITHMS[name]
