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
"""

from __future__ import annotations

import io
from collections.abc import Callable

#: CSS classes the browser test looks for
SLIDER_CLASS = "hrl-edu-slider"
FIGURE_CLASS = "hrl-edu-figure"


def render_png(draw: Callable, value, figsize=(6.0, 3.0), dpi: int = 80) -> bytes:
    """PNG bytes of a fresh figure drawn by ``draw(fig, value)``."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    draw(fig, value)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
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
