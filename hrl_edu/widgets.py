"""A slider that redraws a matplotlib figure: the tutorials' knobs.

``figure_slider(draw, slider)`` returns a widget box holding ``slider`` and an image of the figure that
``draw(fig, value)`` makes. The figure is rendered to PNG *before* the box is displayed, so the first render
already shows the plot for the slider's initial value (nothing waits for a first move of the slider), and every
change of the slider's value re-renders it. The figure is a bare :class:`matplotlib.figure.Figure`, not a pyplot
one: no global state, no inline-backend hooks, the same picture in JupyterLab, in an executed notebook and in the
rendered course site.

>>> from ipywidgets import FloatSlider
>>> def draw(fig, a):
...     fig.add_subplot().plot([0, 1], [0, a])
>>> box = figure_slider(draw, FloatSlider(value=0.5, min=0, max=1))
>>> len(box.image.value) > 0 and box.redraws
1

Each PNG also carries what it shows, as JSON in a ``tEXt`` chunk named :data:`SUMMARY_KEY` (:func:`figure_summary`:
the slider value it was drawn for, each axes' title and labels, the y values of its lines, the heights of its bars,
the range and mean of its images), so a test in a browser can check what the figure shows, not only that its pixels
changed (:func:`read_summary` reads it back).

>>> read_summary(box.image.value)["value"], read_summary(box.image.value)["axes"][0]["lines"]
(0.5, [[0.0, 0.5]])
"""

from __future__ import annotations

import io
import json
import struct
import zlib
from collections.abc import Callable

#: CSS classes the browser test looks for
SLIDER_CLASS = "hrl-edu-slider"
FIGURE_CLASS = "hrl-edu-figure"
#: the PNG text chunk that holds :func:`figure_summary`
SUMMARY_KEY = "hrl-edu-figure"


def _number(v):
    return None if v is None else round(float(v), 6)


def figure_summary(fig, value=None) -> dict:
    """What a figure shows, as plain numbers: ``{"value": value, "axes": [...]}`` with, per visible axes, its
    ``title``, ``xlabel``, ``ylabel``, ``lines`` (each line's y values), ``bars`` (each bar container's heights) and
    ``images`` (``min``, ``max``, ``mean`` of each image's data). Colour-bar axes are included like any other."""
    from matplotlib.container import BarContainer

    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        images = []
        for im in ax.get_images():
            a = im.get_array()
            if a is not None and getattr(a, "size", 0):
                images.append({"min": _number(a.min()), "max": _number(a.max()), "mean": _number(a.mean())})
        out.append({
            "title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
            "lines": [[_number(y) for y in line.get_ydata()] for line in ax.get_lines()],
            "bars": [[_number(r.get_height()) for r in c] for c in ax.containers if isinstance(c, BarContainer)],
            "images": images,
        })
    return {"value": _number(value) if isinstance(value, (int, float)) else value, "axes": out}


def read_summary(png: bytes) -> dict | None:
    """The :func:`figure_summary` stored in a PNG made by :func:`render_png`, or None when it has none."""
    if bytes(png[:8]) != b"\x89PNG\r\n\x1a\n":
        raise ValueError("read_summary needs PNG bytes (they start with the PNG signature)")
    png = bytes(png)
    pos = 8
    while pos + 8 <= len(png):
        (length,), kind = struct.unpack(">I", png[pos:pos + 4]), png[pos + 4:pos + 8]
        data = png[pos + 8:pos + 8 + length]
        if kind == b"tEXt" and data.split(b"\0", 1)[0] == SUMMARY_KEY.encode():
            return json.loads(data.split(b"\0", 1)[1].decode("latin-1"))
        if kind == b"zTXt" and data.split(b"\0", 1)[0] == SUMMARY_KEY.encode():
            return json.loads(zlib.decompress(data.split(b"\0", 1)[1][1:]).decode("latin-1"))
        pos += 12 + length
    return None


def render_png(draw: Callable, value, figsize=(6.0, 3.0), dpi: int = 80) -> bytes:
    """PNG bytes of a fresh figure drawn by ``draw(fig, value)``, with its :func:`figure_summary` in a text chunk."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    draw(fig, value)
    buf = io.BytesIO()
    summary = json.dumps(figure_summary(fig, value), separators=(",", ":"), ensure_ascii=True)
    fig.savefig(buf, format="png", metadata={SUMMARY_KEY: summary})
    return buf.getvalue()


def figure_slider(draw: Callable, slider, figsize=(6.0, 3.0), dpi: int = 80):
    """A ``VBox(slider, image)`` whose image is ``draw(fig, slider.value)``, drawn now and on every change.

    The box carries ``.slider``, ``.image`` and ``.redraws`` (how many times it has drawn). ``draw`` must
    accept ``(fig, value)``; an exception in it is raised here on the first draw (not hidden in a callback).
    """
    import ipywidgets as w

    if not callable(draw):
        raise TypeError(f"draw must be a function draw(fig, value); got {type(draw).__name__}")
    if not hasattr(slider, "observe") or not hasattr(slider, "value"):
        raise TypeError(f"slider must be an ipywidgets slider (with .value and .observe); got {type(slider).__name__}")
    image = w.Image(value=render_png(draw, slider.value, figsize, dpi), format="png")
    image.add_class(FIGURE_CLASS)
    slider.add_class(SLIDER_CLASS)
    box = w.VBox([slider, image])
    box.slider, box.image, box.redraws = slider, image, 1

    def redraw(change):
        image.value = render_png(draw, change["new"], figsize, dpi)
        box.redraws += 1

    slider.observe(redraw, names="value")
    return box
