"""hrl_edu.shaping's potentials and terms on hand-made inputs: the default scale, and float64 results whatever
float type the inputs come in (float32 flags from a replay buffer, extended-precision potentials).

Each test pins one behaviour that tests/test_curriculum_shaping.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md). Expected values are written out by hand.
"""

import numpy as np
import pytest

from hrl_edu.shaping import negative_distance, ng_shaping, paper_shaping


def test_negative_distance_default_scale_is_one():
    assert negative_distance([[3.0, 4.0]], [[0.0, 0.0]]).tolist() == [-5.0]


def test_ng_shaping_with_float32_terminated_flags_keeps_gamma_in_float64():
    # 1 - float32 flags in float32 would turn gamma 0.99 into float32(0.99) = 0.99000000953...
    f = ng_shaping(np.zeros(2), np.ones(2), 0.99, np.float32([0.0, 1.0]))
    assert f.dtype == np.float64 and f.tolist() == [0.99, 0.0]


def test_terms_and_potential_are_float64_for_extended_precision_inputs():
    one, zero = np.ones(2, dtype=np.longdouble), np.zeros(2)
    for f in (ng_shaping(one, zero, 0.9), ng_shaping(zero, one, 0.9), ng_shaping(zero, zero, 0.9, one),
              paper_shaping(one, zero), paper_shaping(zero, one)):
        assert f.dtype == np.float64
    for d in (negative_distance([one], [zero]), negative_distance([zero], [one])):
        assert d.dtype == np.float64 and d.tolist() == [-np.sqrt(2.0)]


def test_negative_distance_is_minus_the_distance_over_scale_between_two_nonzero_points():
    # |(4, 6) - (1, 2)| = |(3, 4)| = 5; scale 2 halves it. Rows are independent; the last axis is the vector.
    d = negative_distance([[4.0, 6.0], [1.0, 2.0]], [[1.0, 2.0], [1.0, 2.0]], scale=2.0)
    assert d.tolist() == [-2.5, 0.0]
    assert negative_distance([4.0, 6.0], [1.0, 2.0], scale=0.5).tolist() == -10.0


def test_negative_distance_names_both_shapes_when_the_last_axes_differ():
    with pytest.raises(ValueError, match=r"achieved \(1, 2\) and goal \(1, 3\) differ in their last axis"):
        negative_distance([[0.0, 0.0]], [[0.0, 0.0, 0.0]])
