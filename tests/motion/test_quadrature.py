"""Quadrature over one gait period: exact for cubics on each smooth segment, the kink-aware |f|
rule, bad node counts.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.errors import EnergyError
from leg_pin.motion.gait import GaitSpec
from leg_pin.motion.quadrature import abs_integral, quadrature

# ------------------------------------------------------------------------------------- quadrature


def test_quadrature_is_exact_for_cubics_on_each_segment():
    spec = GaitSpec("straight", 0.3, 0.1, 0.4, 0.6)
    t, w = quadrature(spec, 64)
    assert t.shape == w.shape == (64,)
    assert np.all(np.diff(t) > 0) and 0.0 < t[0] and t[-1] < spec.period_s
    # No node on the phase boundaries (mid-swing, touchdown, mid-stance).
    for boundary in (0.2, 0.4, 0.7):
        assert np.min(np.abs(t - boundary)) > 1e-3
    assert_close(w.sum(), spec.period_s, rtol=1e-14, what="sum of weights")
    poly = 3.0 * t**3 - 2.0 * t**2 + t - 5.0
    period = spec.period_s
    exact = 0.75 * period**4 - 2.0 / 3.0 * period**3 + 0.5 * period**2 - 5.0 * period
    assert_close(w @ poly, exact, rtol=1e-13, what="integral of a cubic")


def test_abs_integral_exact_for_a_line_crossing_zero_and_equal_to_gauss_otherwise():
    spec = GaitSpec("straight", 0.3, 0.1, 0.5, 0.5)
    t, w = quadrature(spec, 8 * 3)
    c = 0.38  # between the two nodes of the panel [1/3, 5/12] (nodes 0.351, 0.399)
    exact = 0.5 * c**2 + 0.5 * (1.0 - c) ** 2  # int_0^1 |t - c| dt
    assert_close(abs_integral(t - c, w), exact, rtol=1e-13, what="int |t - c|")
    positive = 2.0 + np.sin(t)
    assert_close(
        abs_integral(positive, w), w @ positive, rtol=1e-15, what="no sign change: plain Gauss"
    )
    two = np.stack([t - c, -(t - c)], axis=-1)
    assert_close(abs_integral(two, w), [exact, exact], rtol=1e-13, what="column-wise")


def test_bad_sample_counts_are_clear_errors():
    spec = GaitSpec()
    for bad in (0, 4, 12, 100, 8.0, True):
        with pytest.raises(EnergyError, match="multiple of 8"):
            quadrature(spec, bad)
