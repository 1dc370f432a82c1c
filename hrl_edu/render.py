"""Off-screen rendering without a display: choose a GL backend, then render cheaply.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and cannot switch
afterwards. So the choice must happen before anything imports ``mujoco``; importing
``hrl_edu`` does it for you (see ``hrl_edu/__init__.py``).

The rule, in order:

1. ``MUJOCO_GL`` is already set: respect it (and set ``PYOPENGL_PLATFORM`` to match
   when that is unset). If it cannot start, the first renderer raises
   :class:`GLBackendError` naming the value and what to install.
2. Otherwise try ``egl`` then ``osmesa``, each in a short subprocess (a failed backend
   cannot be unloaded from this process), and keep the first that makes a GL context.
3. None works: :class:`GLBackendError` says what was tried, what failed and which
   packages to install.

Rendering defaults to *cheap* settings (no shadows, no reflections): in software GL
(Mesa llvmpipe) shadows cost about 5x. Pass ``pretty=True`` for nicer frames.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass, field

#: Backends that work without a display, in the order we try them.
HEADLESS_BACKENDS = ("egl", "osmesa")
#: Every value of MUJOCO_GL that MuJoCo understands ("glfw" needs a display).
ALLOWED_BACKENDS = ("egl", "osmesa", "glfw")

INSTALL_HELP = """\
How to get an off-screen GL backend:
  Debian/Ubuntu (EGL, preferred):  sudo apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1
  Debian/Ubuntu (OSMesa fallback): sudo apt-get install libosmesa6   (and set PYOPENGL_PLATFORM=osmesa)
  Fedora:  sudo dnf install mesa-libEGL mesa-dri-drivers mesa-libOSMesa
  macOS:   off-screen EGL/OSMesa are not available; unset MUJOCO_GL (MuJoCo then uses CGL/glfw with a screen)
  Colab:   import os; os.environ["MUJOCO_GL"] = "egl"  in the first cell, before importing hrl_edu or mujoco
Then check with:  hrl-edu doctor"""


class GLBackendError(RuntimeError):
    """No OpenGL backend could start; the message says what was tried and how to fix it."""


@dataclass
class BackendChoice:
    """What :func:`ensure_gl_backend` decided, for ``hrl-edu doctor`` and error messages."""

    backend: str | None = None
    source: str = ""  # "MUJOCO_GL" (user's), "probe" (ours), or "" (none)
    failures: dict[str, str] = field(default_factory=dict)


_CHOICE: BackendChoice | None = None

#: the OSMesa library under the names PyOpenGL and MuJoCo load it by (Debian's libosmesa6 ships .so.8)
_OSMESA_NAMES = ("libOSMesa.so", "libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.dylib")
OSMESA_MISSING = (
    "the OSMesa library (libOSMesa) is not installed. Debian/Ubuntu: sudo apt-get install libosmesa6; "
    "Fedora: sudo dnf install mesa-libOSMesa. Or unset MUJOCO_GL to let hrl-edu choose (EGL first)"
)


def osmesa_available() -> bool:
    """Can the OSMesa library be loaded? (Without it PyOpenGL fails obscurely, at ``import mujoco``.)"""
    import ctypes
    import ctypes.util

    for name in (*_OSMESA_NAMES, ctypes.util.find_library("OSMesa")):
        if not name:
            continue
        try:
            ctypes.CDLL(name)
            return True
        except OSError:
            continue
    return False

_PROBE = (
    "import mujoco\n"
    "ctx = mujoco.GLContext(16, 16)\n"
    "ctx.make_current()\n"
    "ctx.free()\n"
)


def _probe(backend: str, timeout: float = 60.0) -> str | None:
    """Try to make a GL context with ``backend`` in a subprocess; return None or the error text."""
    if backend == "osmesa" and not osmesa_available():
        return OSMESA_MISSING
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        out = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=timeout
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"{type(exc).__name__}: {exc}"
    if out.returncode == 0:
        return None
    lines = [ln for ln in (out.stderr or out.stdout).strip().splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit code {out.returncode}"


def _no_backend_message(failures: dict[str, str]) -> str:
    tried = "\n".join(f"  {name}: {why}" for name, why in failures.items())
    return f"No OpenGL backend for MuJoCo could start off-screen.\nTried:\n{tried}\n{INSTALL_HELP}"


def ensure_gl_backend(strict: bool = True) -> BackendChoice:
    """Choose the GL backend before ``mujoco`` is imported, and set ``MUJOCO_GL``.

    Parameters
    ----------
    strict:
        Raise :class:`GLBackendError` when no backend works. ``hrl_edu/__init__`` calls
        this with ``strict=False`` so that the library imports on machines without GL
        (training needs no rendering); the first renderer then raises instead.
    """
    global _CHOICE
    if _CHOICE is not None and (_CHOICE.backend or not strict):
        return _CHOICE
    choice = BackendChoice()
    user = os.environ.get("MUJOCO_GL")
    if user:
        if user.lower() not in ALLOWED_BACKENDS:
            raise GLBackendError(
                f"MUJOCO_GL={user!r} is not a backend MuJoCo knows; allowed: {', '.join(ALLOWED_BACKENDS)}.\n"
                "Unset it to let hrl-edu choose, or\n" + INSTALL_HELP
            )
        choice.backend, choice.source = user.lower(), "MUJOCO_GL"
        if user.lower() == "osmesa" and not osmesa_available():
            # MuJoCo cannot even be imported then (PyOpenGL's "'NoneType' object has no attribute
            # 'glGetError'"), so this is an error whatever ``strict`` says.
            raise GLBackendError(f"MUJOCO_GL='osmesa' is set, but {OSMESA_MISSING}.")
        if user.lower() in HEADLESS_BACKENDS:
            os.environ.setdefault("PYOPENGL_PLATFORM", user.lower())
    elif "mujoco" in sys.modules:
        # Too late to choose: mujoco already read its (unset) MUJOCO_GL at import.
        choice.failures["(none)"] = "mujoco was imported before hrl_edu, with MUJOCO_GL unset"
    else:
        for name in HEADLESS_BACKENDS:
            err = _probe(name)
            if err is None:
                choice.backend, choice.source = name, "probe"
                os.environ["MUJOCO_GL"] = name
                os.environ["PYOPENGL_PLATFORM"] = name
                break
            choice.failures[name] = err
    _CHOICE = choice
    if choice.backend is None and strict:
        raise GLBackendError(_no_backend_message(choice.failures))
    return choice


def backend_choice() -> BackendChoice:
    """The decision made at import (without probing again)."""
    return _CHOICE if _CHOICE is not None else ensure_gl_backend(strict=False)


# ----------------------------------------------------------------------------------------------
# Renderer helpers (these import mujoco, so they come after the backend choice)
# ----------------------------------------------------------------------------------------------

#: Colour of the desired (end) goal marker: gold.
GOAL_RGBA = (1.0, 0.8, 0.1, 0.55)
#: Subgoal markers, one colour per hierarchy level that *sets* the subgoal (level 1 = just above
#: the primitive level): blue, magenta, green, orange, ... (cycled for deeper hierarchies).
LEVEL_RGBA = (
    (0.15, 0.55, 1.0, 0.5),
    (0.95, 0.25, 0.85, 0.5),
    (0.2, 0.9, 0.35, 0.5),
    (1.0, 0.5, 0.1, 0.5),
)


def level_rgba(level: int) -> tuple[float, float, float, float]:
    """Marker colour of a subgoal set by hierarchy ``level`` (1 = lowest subgoal-setting level)."""
    if level < 1:
        raise ValueError(f"level must be >= 1 (level 0 acts, it sets no subgoal); got {level}")
    return LEVEL_RGBA[(level - 1) % len(LEVEL_RGBA)]


def make_renderer(model, width: int = 320, height: int = 240, pretty: bool = False):
    """A ``mujoco.Renderer`` with cheap settings (shadows and reflections off) unless ``pretty``.

    Raises :class:`GLBackendError` with the fix when no GL context can be created.
    Close it when done (``with`` or ``.close()``): under OSMesa an open renderer prints an
    ignored exception at interpreter exit.
    """
    choice = ensure_gl_backend(strict=False)
    if choice.backend is None:
        raise GLBackendError(_no_backend_message(choice.failures))
    import mujoco

    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
        raise ValueError(
            f"render size {width}x{height} exceeds the model's offscreen buffer "
            f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}; "
            "raise <visual><global offwidth=.. offheight=../></visual> in the XML or render smaller"
        )
    try:
        renderer = mujoco.Renderer(model, height=height, width=width)
    except Exception as exc:  # mujoco raises assorted types (FatalError, AttributeError, ...)
        raise GLBackendError(
            f"MUJOCO_GL={os.environ.get('MUJOCO_GL')!r} (chosen by {choice.source or 'nobody'}) "
            f"could not create a GL context: {type(exc).__name__}: {exc}\n"
            f"Allowed backends: {', '.join(ALLOWED_BACKENDS)}.\n{INSTALL_HELP}"
        ) from exc
    set_cheap(renderer.scene, not pretty)
    return renderer


def set_cheap(scene, cheap: bool = True) -> None:
    """Switch shadows and reflections off (cheap) or on (pretty) in an ``mjvScene``."""
    import mujoco

    on = 0 if cheap else 1
    scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = on
    scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = on


def add_marker(scene, pos, rgba, size: float = 0.05, kind: str = "sphere") -> None:
    """Append a translucent marker geom to ``scene`` (after ``update_scene``, before ``render``).

    Markers live only in the rendered scene, never in the physics model, so they cannot
    collide with the agent. ``kind`` is "sphere" or "cylinder" (a flat disc, good for top views).
    """
    import mujoco
    import numpy as np

    if scene.ngeom >= scene.maxgeom:
        raise RuntimeError(f"scene is full ({scene.maxgeom} geoms); cannot add another marker")
    types = {"sphere": mujoco.mjtGeom.mjGEOM_SPHERE, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER}
    if kind not in types:
        raise ValueError(f"marker kind {kind!r} unknown; allowed: {sorted(types)}")
    pos = np.asarray(pos, dtype=np.float64).reshape(-1)
    if pos.shape != (3,):
        raise ValueError(f"marker position must have 3 coordinates (x, y, z); got shape {pos.shape}")
    sz = np.array([size, size, size]) if kind == "sphere" else np.array([size, size, 0.005])
    mujoco.mjv_initGeom(
        scene.geoms[scene.ngeom],
        type=types[kind],
        size=sz,
        pos=pos,
        mat=np.eye(3).reshape(-1),
        rgba=np.asarray(rgba, dtype=np.float32),
    )
    scene.ngeom += 1


def gl_info() -> dict[str, str]:
    """Backend, GL vendor/renderer strings (needs a current context: makes a tiny one)."""
    choice = backend_choice()
    info = {"backend": str(choice.backend), "chosen_by": choice.source or "-"}
    if choice.backend is None:
        return info
    import mujoco

    ctx = mujoco.GLContext(16, 16)
    ctx.make_current()
    try:
        from OpenGL import GL

        for key, enum in (("vendor", GL.GL_VENDOR), ("renderer", GL.GL_RENDERER), ("version", GL.GL_VERSION)):
            raw = GL.glGetString(enum)
            info[key] = raw.decode() if raw else "?"
    finally:
        ctx.free()
    return info
