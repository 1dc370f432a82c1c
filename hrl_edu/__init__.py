"""hrl-edu: hierarchical reinforcement learning, one idea per module.

Importing the package chooses an off-screen GL backend (see :mod:`hrl_edu.render`)
*before* MuJoCo is imported anywhere, then registers the environments
(``hrl_edu/<Name>-v0``) with gymnasium.
"""

from hrl_edu import render as _render

_render.ensure_gl_backend(strict=False)

from hrl_edu import envs as _envs  # noqa: E402, F401  (must follow the GL choice; registers the envs)

__version__ = "0.1.0"
__all__ = ["__version__"]
