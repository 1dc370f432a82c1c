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
