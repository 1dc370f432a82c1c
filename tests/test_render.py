"""Off-screen rendering: frames, markers, both backends, and the errors when GL cannot start."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hrl_edu
from hrl_edu import render, video

ROOT = Path(hrl_edu.__file__).resolve().parent


def _frame(env_id="hrl_edu/PointFourRooms-v0", markers=()):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=3)
    env.unwrapped.set_markers(markers)
    img = env.render()
    env.close()
    return img


@pytest.mark.parametrize("env_id", ["hrl_edu/PointReach-v0", "hrl_edu/PointFourRooms-v0"])
def test_frame_shape_and_not_blank(env_id):
    img = _frame(env_id)
    assert img.shape == (240, 320, 3) and img.dtype == np.uint8
    assert img.std() > 10, "frame is (nearly) a single colour"


def test_markers_change_pixels_where_drawn():
    plain = _frame()
    marked = _frame(markers=[(np.array([-1.2, -1.2]), render.level_rgba(1))])
    diff = np.abs(plain.astype(int) - marked.astype(int)).sum(-1) > 30
    assert diff.sum() > 20, "the subgoal marker is not visible"
    ys, xs = np.nonzero(diff)
    # (-1.2, -1.2) is the bottom-left quadrant of a top-down image
    assert xs.mean() < 160 and ys.mean() > 120


def test_marker_colours_differ_per_level():
    assert len({render.level_rgba(i) for i in range(1, 5)}) == 4
    with pytest.raises(ValueError, match="level must be >= 1"):
        render.level_rgba(0)


def test_cheap_settings_switch_shadows_and_reflections_off():
    import mujoco

    env = gym.make("hrl_edu/PointReach-v0", render_mode="rgb_array")
    env.reset(seed=0)
    env.render()
    flags = env.unwrapped._renderer.scene.flags
    assert flags[mujoco.mjtRndFlag.mjRND_SHADOW] == 0 and flags[mujoco.mjtRndFlag.mjRND_REFLECTION] == 0
    env.close()


def test_video_writes_a_readable_mp4(tmp_path):
    env = gym.make("hrl_edu/PointReach-v0", render_mode="rgb_array")
    frames, summary = video.record_episode(env, lambda o: np.zeros(2, np.float32), max_steps=10, seed=0)
    env.close()
    assert len(frames) == 11 and summary["steps"] == 10
    path = video.write_mp4(frames, tmp_path / "clip.mp4", fps=10)
    import mediapy

    back = mediapy.read_video(str(path))
    assert back.shape[1:] == (240, 320, 3) and len(back) == 11


def test_video_rejects_bad_frames():
    with pytest.raises(ValueError, match=r"\(T, H, W, 3\)"):
        video.write_mp4(np.zeros((4, 5)), "x.mp4")


_RENDER_SNIPPET = textwrap.dedent(
    """
    import numpy as np, gymnasium as gym, hrl_edu
    from hrl_edu import render
    env = gym.make("hrl_edu/PointFourRooms-v0", render_mode="rgb_array")
    env.reset(seed=3)
    a = env.render().copy()
    env.unwrapped.set_markers([(np.array([-1.2, -1.2]), render.level_rgba(2))])
    b = env.render()
    env.close()
    print(render.backend_choice().backend, a.shape, int(a.std() > 10), int((np.abs(a.astype(int) - b).sum(-1) > 30).sum() > 20))
    np.save(__import__("sys").argv[1], a)
    """
)


def _run(snippet, env_extra, *args):
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    env.update(env_extra)
    return subprocess.run([sys.executable, "-c", snippet, *args], env=env, capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(not render.osmesa_available(),
                    reason="libosmesa6 (the OSMesa library) is not installed: only EGL can be checked here")
def test_egl_and_osmesa_both_render_the_same_frame(tmp_path):
    out = {}
    for backend in ("egl", "osmesa"):
        res = _run(_RENDER_SNIPPET, {"MUJOCO_GL": backend}, str(tmp_path / f"{backend}.npy"))
        assert res.returncode == 0, res.stderr[-2000:]
        assert res.stdout.split()[0] == backend
        assert res.stdout.strip().endswith("1 1"), res.stdout
        out[backend] = np.load(tmp_path / f"{backend}.npy")
    assert np.abs(out["egl"].astype(int) - out["osmesa"].astype(int)).mean() < 2.0


def test_osmesa_without_its_library_names_the_package_to_install():
    # render.py alone, with the library reported missing: what a machine without libosmesa6 sees
    snippet = textwrap.dedent(
        f"""
        import importlib.util, os, sys
        os.environ["MUJOCO_GL"] = "osmesa"
        spec = importlib.util.spec_from_file_location("r", {str(ROOT / "render.py")!r})
        r = importlib.util.module_from_spec(spec); sys.modules["r"] = r; spec.loader.exec_module(r)
        r.osmesa_available = lambda: False
        try:
            r.ensure_gl_backend(strict=False)
        except r.GLBackendError as e:
            print("ERR", e)
        """
    )
    res = _run(snippet, {})
    assert res.returncode == 0, res.stderr[-2000:]
    assert "ERR MUJOCO_GL='osmesa'" in res.stdout and "apt-get install libosmesa6" in res.stdout


@pytest.mark.skipif(render.osmesa_available(), reason="libosmesa6 is installed: the missing-library error cannot occur")
def test_import_with_osmesa_missing_says_which_package_to_install():
    res = _run("import hrl_edu", {"MUJOCO_GL": "osmesa"})
    assert res.returncode != 0
    assert "GLBackendError" in res.stderr and "libosmesa6" in res.stderr and "glGetError" not in res.stderr


def test_probe_picks_a_backend_when_mujoco_gl_is_unset(tmp_path):
    res = _run(_RENDER_SNIPPET, {}, str(tmp_path / "a.npy"))
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.split()[0] in ("egl", "osmesa")


def test_no_working_backend_gives_one_error_with_the_fix():
    # render.py imports nothing of hrl_edu: load it alone, make every probe fail, ask for a backend.
    snippet = textwrap.dedent(
        f"""
        import importlib.util, sys
        spec = importlib.util.spec_from_file_location("r", {str(ROOT / "render.py")!r})
        r = importlib.util.module_from_spec(spec); sys.modules["r"] = r; spec.loader.exec_module(r)
        r._probe = lambda name: f"simulated: lib{{name}} missing"
        try:
            r.ensure_gl_backend(strict=True)
        except r.GLBackendError as e:
            print(e)
        """
    )
    res = _run(snippet, {})
    msg = res.stdout
    assert res.returncode == 0, res.stderr[-2000:]
    assert "egl: simulated: libegl missing" in msg and "osmesa: simulated: libosmesa missing" in msg
    assert "libegl1" in msg and "libosmesa6" in msg and "macOS" in msg and "Colab" in msg


def test_unknown_mujoco_gl_value_is_named():
    res = _run("import hrl_edu", {"MUJOCO_GL": "vulkan"})
    assert res.returncode != 0
    assert "MUJOCO_GL='vulkan'" in res.stderr and "egl, osmesa, glfw" in res.stderr


def test_backend_that_cannot_start_is_named_at_first_render():
    snippet = textwrap.dedent(
        """
        import gymnasium as gym, hrl_edu
        from hrl_edu.render import GLBackendError
        env = gym.make("hrl_edu/PointReach-v0", render_mode="rgb_array"); env.reset(seed=0)
        try:
            env.render()
        except GLBackendError as e:
            print("ERR", e)
        """
    )
    res = _run(snippet, {"MUJOCO_GL": "glfw", "DISPLAY": ""})
    assert "ERR MUJOCO_GL='glfw'" in res.stdout and "libegl1" in res.stdout


def test_doctor_reports_a_working_backend():
    res = subprocess.run([sys.executable, "-m", "hrl_edu.cli", "doctor"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "GL backend" in res.stdout and "frames/s" in res.stdout and res.stdout.strip().endswith("OK")


@pytest.mark.skipif(not render.osmesa_available(),
                    reason="libosmesa6 (the OSMesa library) is not installed: no fallback to check")
def test_egl_failing_makes_the_probe_choose_osmesa_and_frames_render(tmp_path):
    # render.py alone, its EGL probe made to fail (a machine without libEGL); OSMesa's probe is the real one
    snippet = textwrap.dedent(
        f"""
        import importlib.util, os, sys
        import numpy as np
        spec = importlib.util.spec_from_file_location("r", {str(ROOT / "render.py")!r})
        r = importlib.util.module_from_spec(spec); sys.modules["r"] = r; spec.loader.exec_module(r)
        real = r._probe
        r._probe = lambda name: "simulated: libEGL.so.1 missing" if name == "egl" else real(name)
        choice = r.ensure_gl_backend(strict=True)
        print("CHOSE", choice.backend, choice.source, os.environ["MUJOCO_GL"], os.environ["PYOPENGL_PLATFORM"])
        print("FAILED", choice.failures)
        import gymnasium as gym, hrl_edu
        from hrl_edu import render
        env = gym.make("hrl_edu/PointFourRooms-v0", render_mode="rgb_array"); env.reset(seed=3)
        frame = env.render()
        print("RENDERED", render.backend_choice().backend, frame.shape, int(frame.std() > 10))
        np.save(sys.argv[1], frame)
        """
    )
    res = _run(snippet, {}, str(tmp_path / "f.npy"))
    assert res.returncode == 0, res.stderr[-2000:]
    assert "CHOSE osmesa probe osmesa osmesa" in res.stdout, res.stdout
    assert "'egl': 'simulated: libEGL.so.1 missing'" in res.stdout
    assert "RENDERED osmesa (240, 320, 3) 1" in res.stdout, res.stdout
    # the same scene as EGL draws it (the default backend here), to rendering precision
    egl = _run(_RENDER_SNIPPET, {"MUJOCO_GL": "egl"}, str(tmp_path / "egl.npy"))
    if egl.returncode == 0:
        assert np.abs(np.load(tmp_path / "f.npy").astype(int) - np.load(tmp_path / "egl.npy").astype(int)).mean() < 2.0
