"""The tutorials' knobs in a real browser: JupyterLab started here, each notebook run in headless Chromium.

For tutorial 08's temperature slider, and the eta (05) and H (03) sliders: the figure must be drawn on first render,
before anyone touches the slider, and must change when the slider is dragged, and what it shows must follow the
slider: each PNG carries what it plots (``hrl_edu.widgets.figure_summary``: the value drawn, titles, bar heights,
image ranges), read back here from the image the browser shows. The value drawn and the value in the figure's title
must be the slider's readout, and the plotted numbers must move as the notebook's maths says they do (:data:`EXPECT`). Needs Debian's ``chromium`` and the
``playwright`` package (its driver ships in the wheel; no browser is downloaded). Under CI both must be present:
the test fails rather than skips.
"""

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--disable-quic", "--no-first-run"]
TOKEN = "hrl-edu-browser-test"
WAIT_S = float(os.environ.get("HRL_EDU_BROWSER_WAIT", 600))  # a notebook's cells, run by the browser, at the smoke budget
NOTEBOOKS = ["08_hsac_dcl.ipynb", "05_curiosity.ipynb", "03_hierarchical_actor_critic.ipynb"]

# Part of `make test`. Each notebook opens in a workspace of its own: sharing one, JupyterLab restored the earlier
# tests' tabs and a hidden one could become the current widget (the cause of the time-outs once seen on a loaded
# machine). HRL_EDU_BROWSER=0 leaves it out; `make test-browser` runs it alone.
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(os.environ.get("HRL_EDU_BROWSER") == "0",
                                 reason="HRL_EDU_BROWSER=0 leaves the browser test out")]


# the figure image's pixels: a hash, the count of non-white pixels, and its size
PIXELS = """(sel) => {
  const im = document.querySelector(sel);
  if (!im || !im.complete || !im.naturalWidth) return null;
  const c = document.createElement('canvas');
  c.width = im.naturalWidth; c.height = im.naturalHeight;
  const g = c.getContext('2d'); g.drawImage(im, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let h = 0, ink = 0;
  for (let i = 0; i < d.length; i += 4) {
    h = (h * 31 + d[i] + 3 * d[i + 1] + 7 * d[i + 2]) >>> 0;
    if (d[i] + d[i + 1] + d[i + 2] < 600) ink++;
  }
  return [h, ink, c.width, c.height];
}"""


# what the shown image says it plots: the JSON text chunk hrl_edu.widgets.render_png writes into every PNG
SUMMARY = """async (sel) => {
  const im = document.querySelector(sel);
  if (!im || !im.src) return null;
  const buf = new Uint8Array(await (await fetch(im.src)).arrayBuffer());
  const view = new DataView(buf.buffer), text = new TextDecoder('latin1');
  for (let pos = 8; pos + 8 <= buf.length; ) {
    const len = view.getUint32(pos), kind = text.decode(buf.subarray(pos + 4, pos + 8));
    if (kind === 'tEXt') {
      const data = buf.subarray(pos + 8, pos + 8 + len), nul = data.indexOf(0);
      if (text.decode(data.subarray(0, nul)) === 'hrl-edu-figure') return JSON.parse(text.decode(data.subarray(nul + 1)));
    }
    pos += 12 + len;
  }
  return null;
}"""


def _title_number(summary, pattern):
    import re

    titles = " | ".join(ax["title"] for ax in summary["axes"])
    found = re.search(pattern, titles)
    assert found, f"no {pattern!r} in the figure's titles {titles!r}"
    return float(found.group(1))


def _paper_max(s):
    return max(s["axes"][0]["bars"][0])        # the 'paper' curriculum's largest probability


def _check_08(before, after):
    # P = softmax(-D / tau): a lower temperature sharpens it, so the largest probability grows as tau falls
    for s in (before, after):
        assert all(abs(sum(b) - 1) < 1e-3 for b in s["axes"][0]["bars"]), f"probabilities must sum to 1: {s['axes'][0]['bars']}"
    assert (_paper_max(after) - _paper_max(before)) * (after["value"] - before["value"]) < 0, (
        f"tau {before['value']} -> {after['value']}: the largest P went {_paper_max(before)} -> {_paper_max(after)}")


def _check_05(before, after):
    # r = eta r_e + (1 - eta) r_c, and r_e (-1 off the goal) lies below r_c: the map's mean falls as eta grows
    m0, m1 = before["axes"][0]["images"][0]["mean"], after["axes"][0]["images"][0]["mean"]
    assert (m1 - m0) * (after["value"] - before["value"]) < 0, (
        f"eta {before['value']} -> {after['value']}: the mean reward on the map went {m0} -> {m1}")


def _check_03(before, after):
    # the map shows max(Q, -H): it never goes below the H shown, and the reachable share grows with H
    for s in (before, after):
        low = s["axes"][0]["images"][0]["min"]
        assert low >= -s["value"] - 1e-4, f"H = {s['value']}: the map goes down to {low}, below -H"
    share = [_title_number(s, r"reachable share (\d+)%") for s in (before, after)]
    assert (share[1] - share[0]) * (after["value"] - before["value"]) >= 0, f"H {before['value']} -> {after['value']}: {share}"


#: notebook -> (the slider's value as the figure's title writes it, what must hold between two pictures)
EXPECT = {"08_hsac_dcl.ipynb": (r"tau = ([\d.]+)", _check_08), "05_curiosity.ipynb": (r"eta = ([\d.]+)", _check_05),
          "03_hierarchical_actor_critic.ipynb": (r"H = (\d+)", _check_03)}


def _shows_the_readout(name, summary, readout):
    """The picture is the one for the slider's current value: the value drawn and the title's equal the readout."""
    value = float(readout)
    assert summary is not None, f"{name}: the figure's PNG carries no summary (hrl_edu.widgets.render_png)"
    tol = 0.006 + 0.006 * abs(value)          # the readout and the title round to 2-3 significant digits
    assert abs(summary["value"] - value) <= tol, f"{name}: the figure was drawn for {summary['value']}, the slider reads {readout}"
    shown = _title_number(summary, EXPECT[name][0])
    assert abs(shown - value) <= tol, f"{name}: the figure's title shows {shown}, the slider reads {readout}"


def _require():
    missing = []
    if not Path(CHROMIUM).exists():
        missing.append("Debian's chromium (apt-get install chromium)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("playwright (pip install -e '.[dev]')")
    if missing:
        message = "the browser test needs " + " and ".join(missing)
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    _require()
    root = tmp_path_factory.mktemp("lab")
    for name in NOTEBOOKS:
        shutil.copy(ROOT / "tutorials" / name, root / name)
    port = _free_port()
    # every cell stays rendered (no windowing of long notebooks), and no news pop-up over the page
    settings = root / "settings"
    (settings / "@jupyterlab" / "notebook-extension").mkdir(parents=True)
    (settings / "@jupyterlab" / "notebook-extension" / "tracker.jupyterlab-settings").write_text('{"windowingMode": "none"}')
    (settings / "@jupyterlab" / "apputils-extension").mkdir(parents=True)
    (settings / "@jupyterlab" / "apputils-extension" / "notification.jupyterlab-settings").write_text(
        '{"fetchNews": "false", "checkForUpdates": false}')
    env = dict(os.environ, HRL_EDU_BUDGET="smoke", HRL_EDU_OUT=str(root / "out"), MPLBACKEND="Agg",
               JUPYTERLAB_SETTINGS_DIR=str(settings))
    log = open(root / "lab.log", "w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyterlab", "--no-browser", "--ip=127.0.0.1", f"--port={port}", "--allow-root",
         f"--IdentityProvider.token={TOKEN}", f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True",
         "--ServerApp.disable_check_xsrf=False"],
        env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.time() + float(os.environ.get("HRL_EDU_LAB_START_S", 600))
        while True:
            try:
                urllib.request.urlopen(f"{url}/api/status?token={TOKEN}", timeout=5)
                break
            except OSError:
                if proc.poll() is not None or time.time() > deadline:
                    raise RuntimeError(f"JupyterLab did not start: {(root / 'lab.log').read_text()[-2000:]}") from None
                time.sleep(1)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()


@pytest.fixture(scope="module")
def browser(lab):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        yield b
        b.close()


@pytest.mark.parametrize("name", NOTEBOOKS, ids=lambda n: n[:2])
def test_knob_is_drawn_on_first_render_and_redrawn_when_moved(lab, browser, name, tmp_path):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    try:
        # a workspace of its own, reset: JupyterLab would otherwise restore the earlier tests' tabs and could make
        # one of them the current widget
        page.goto(f"{lab}/lab/workspaces/{name[:2]}/tree/{name}?reset&token={TOKEN}")
        page.wait_for_function("""(name) => { const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
                                  return w && w.sessionContext && w.context && w.context.path.endsWith(name); }""",
                               arg=name, timeout=120_000)
        page.wait_for_function("""() => { const s = window.jupyterapp.shell.currentWidget.sessionContext;
                                          return s.session && s.session.kernel && s.session.kernel.status === 'idle'; }""",
                               timeout=180_000)
        # look inside this notebook's panel only
        panel = page.evaluate("() => window.jupyterapp.shell.currentWidget.id")
        scope = f'[id="{panel}"]'
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        figure = f"{scope} img.hrl-edu-figure"
        page.wait_for_selector(figure, state="attached", timeout=WAIT_S * 1000)
        page.wait_for_function(f"(sel) => ({PIXELS})(sel) !== null", arg=figure, timeout=60_000)
        first = page.evaluate(PIXELS, figure)
        page.screenshot(path=str(tmp_path / f"{name}_first.png"))
        assert first[1] > 0.02 * first[2] * first[3], f"{name}: the knob's figure is blank on first render: {first}"

        handle = page.locator(f"{scope} .hrl-edu-slider .noUi-handle").first
        readout = page.locator(f"{scope} .hrl-edu-slider .widget-readout").first
        before = readout.inner_text()
        shown_before = page.evaluate(SUMMARY, figure)
        _shows_the_readout(name, shown_before, before)
        handle.scroll_into_view_if_needed()
        page.wait_for_timeout(500)
        box = handle.bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x - 60, y, steps=6)   # every knob starts at its right end or in the middle: drag left
        page.mouse.up()
        changed = f"([sel, h]) => {{ const p = ({PIXELS})(sel); return p && p[0] !== h; }}"
        try:
            page.wait_for_function(changed, arg=[figure, first[0]], timeout=30_000)
        except Exception:   # the drag did not take: move the same handle with the keyboard, as a user can
            handle.focus()
            for _ in range(5):
                page.keyboard.press("ArrowLeft")
            page.wait_for_function(changed, arg=[figure, first[0]], timeout=120_000)
        page.screenshot(path=str(tmp_path / f"{name}_moved.png"))
        after = page.evaluate(PIXELS, figure)
        assert readout.inner_text() != before, f"{name}: the slider's value did not change ({before})"
        assert after[0] != first[0] and after[1] > 0, f"{name}: the figure did not change when the slider moved"
        page.wait_for_timeout(1000)   # let a redraw in flight land before reading what the figure shows
        shown_after = page.evaluate(SUMMARY, figure)
        _shows_the_readout(name, shown_after, readout.inner_text())
        EXPECT[name][1](shown_before, shown_after)
    finally:
        page.close()
