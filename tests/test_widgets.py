"""hrl_edu.widgets: a knob's figure is drawn before the first render and redrawn at every change."""

import pytest
from ipywidgets import FloatSlider

from hrl_edu import widgets


def _draw(fig, a):
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, a])
    ax.set_ylim(0, 1)


def test_drawn_on_first_render_and_on_every_change():
    box = widgets.figure_slider(_draw, FloatSlider(value=0.2, min=0, max=1))
    first = box.image.value
    assert first[:8] == b"\x89PNG\r\n\x1a\n" and box.redraws == 1, "the figure must exist before any slider move"
    assert widgets.FIGURE_CLASS in box.image._dom_classes and widgets.SLIDER_CLASS in box.slider._dom_classes
    box.slider.value = 0.9
    assert box.redraws == 2 and box.image.value != first
    box.slider.value = 0.2
    assert box.image.value == first, "the same value draws the same picture"


def test_bad_input_is_a_clear_error():
    with pytest.raises(TypeError, match="draw must be a function"):
        widgets.figure_slider("not a function", FloatSlider())
    with pytest.raises(TypeError, match="ipywidgets slider"):
        widgets.figure_slider(_draw, 0.5)
    with pytest.raises(ZeroDivisionError):   # an error in draw shows at once, not inside a callback
        widgets.figure_slider(lambda fig, v: 1 / 0, FloatSlider())


def test_each_picture_says_what_it_shows():
    """The summary in the PNG is the figure's own content (read back from the artists), for the value drawn."""
    import numpy as np

    def draw(fig, a):
        ax = fig.add_subplot()
        ax.plot([0, 1, 2], [0, a, 2 * a])
        ax.bar([0, 1], [a, 1 - a])
        ax.imshow(np.full((3, 3), a))
        ax.set_title(f"a = {a:.2f}")

    box = widgets.figure_slider(draw, FloatSlider(value=0.25, min=0, max=1))
    s = widgets.read_summary(box.image.value)
    assert s["value"] == 0.25 and s["axes"][0]["title"] == "a = 0.25"
    assert s["axes"][0]["lines"] == [[0.0, 0.25, 0.5]] and s["axes"][0]["bars"] == [[0.25, 0.75]]
    assert s["axes"][0]["images"] == [{"min": 0.25, "max": 0.25, "mean": 0.25}]
    box.slider.value = 0.75
    s = widgets.read_summary(box.image.value)
    assert s["value"] == 0.75 and s["axes"][0]["bars"] == [[0.75, 0.25]]
    with pytest.raises(ValueError, match="PNG bytes"):
        widgets.read_summary(b"not a png")
