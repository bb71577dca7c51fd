"""The verdict criteria: pure functions of sampled curves, checked on curves whose answer is
known."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import EnergyError
from leg_pin.analysis.study.criteria import (
    FAILS,
    HOLDS,
    LINEAR_R2,
    PARTLY,
    UNTESTED,
    combine,
    flattening_ratio,
    linear_r2,
    monotonic,
    refined_minimum,
)

#: The grid of Fig. 7a (lateral steps 50-250 mm every 25 mm) and of Fig. 6a (100-900 mm every 100
#: mm) [m].
STEPS_7A = np.round(np.arange(0.05, 0.2501, 0.025), 6)
STEPS_6A = np.round(np.arange(0.1, 0.9001, 0.1), 6)


def test_linear_r2_of_a_line_is_one_and_of_a_curve_is_the_squared_correlation():
    x = STEPS_7A
    assert_close(linear_r2(x, 200.0 + 4000.0 * x), 1.0, atol=1e-12, what="R^2 of a line")
    curved = np.exp(20.0 * x)
    # For a least-squares line, R^2 equals the squared Pearson correlation (an independent formula).
    assert_close(
        linear_r2(x, curved), np.corrcoef(x, curved)[0, 1] ** 2, atol=1e-12, what="R^2 of exp"
    )
    assert linear_r2(x, curved) < LINEAR_R2


def test_flattening_ratio_of_a_flat_end_is_zero_and_of_a_line_is_one():
    assert_close(
        flattening_ratio(STEPS_6A, np.minimum(STEPS_6A, 0.7), 0.7, 0.9),
        0.0,
        atol=1e-12,
        what="flat end",
    )
    assert_close(flattening_ratio(STEPS_6A, 3.0 * STEPS_6A, 0.7, 0.9), 1.0, atol=1e-12, what="line")
    assert (
        flattening_ratio(STEPS_6A[:-1], STEPS_6A[:-1], 0.7, 0.9) is None
    )  # 900 mm not in the sweep


def test_combine_counts_parts_that_could_not_be_evaluated():
    assert combine({"a": True, "b": True}) == HOLDS
    assert combine({"a": True, "b": False}) == PARTLY
    assert combine({"a": False, "b": False}) == FAILS
    assert combine({"a": True, "b": None}) == f"{HOLDS} (1 part not evaluated)"
    assert combine({"a": None}) == UNTESTED


def test_monotonic_needs_every_step_in_one_direction():
    assert monotonic(np.array([1.0, 2.0, 3.0]), increasing=True)
    assert not monotonic(np.array([1.0, 2.0, 2.0]), increasing=True)  # a level step
    assert monotonic(np.array([3.0, 2.0, 1.0]), increasing=False)
    assert not monotonic(np.array([1.0]), increasing=True) and not monotonic(
        np.array([]), increasing=False
    )


@pytest.mark.parametrize("vertex", [0.083, 0.1, 0.137])
def test_refined_minimum_is_the_vertex_of_a_parabola_anywhere_in_a_cell(vertex):
    eta = 1.0 + 2.0 * (STEPS_7A - vertex) ** 2
    assert_close(refined_minimum(STEPS_7A, eta), vertex, atol=1e-12, what="vertex")


def test_refined_minimum_at_an_end_is_an_error():
    with pytest.raises(EnergyError, match="interior minimum"):
        refined_minimum(STEPS_7A, STEPS_7A)


def test_flattening_ratio_is_none_for_a_flat_curve():
    assert flattening_ratio(STEPS_6A, np.ones_like(STEPS_6A), 0.7, 0.9) is None


def test_linear_r2_of_a_constant_is_one():
    assert linear_r2(STEPS_7A, np.full_like(STEPS_7A, 3.0)) == 1.0
