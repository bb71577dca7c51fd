"""What a study run gives: sweeps split into evaluated points and failures, peak events, light
copies."""

from __future__ import annotations

import pickle
from dataclasses import replace

import numpy as np

from leg_pin.analysis.energy import PointFailure
from leg_pin.analysis.study import Sweep


def test_ok_and_failures_partition_a_sweep(baseline):
    sweep = baseline.energy_sweeps["6a"]
    failure = PointFailure(1, "workspace", "outside")
    mixed = replace(sweep, points=(sweep.points[0], failure, *sweep.points[2:]))
    values, points = mixed.ok()
    assert list(values) == [v for k, v in enumerate(sweep.values) if k != 1] and len(points) == len(
        values
    )
    assert mixed.failures() == [(sweep.values[1], failure)]
    assert not any(isinstance(p, PointFailure) for p in points)


def test_peak_events_match_the_peak_times(baseline):
    for sweep in baseline.peak_sweeps.values():
        for point in sweep.ok()[1]:
            for j in range(3):
                event = point.peak_event(j)
                if event == "touchdown":
                    assert np.isclose(point.peak_time_s[j], point.spec.swing_s)
                elif event == "lift-off":
                    assert np.isclose(
                        point.peak_time_s[j], point.spec.swing_s + point.spec.stance_s
                    )
                elif event == "swing":
                    assert point.peak_time_s[j] < point.spec.swing_s and not point.peak_in_stance[j]
                elif event == "no force":
                    assert not point.carries_force[j]


def test_the_swing_cylinder_carries_no_force_in_straight_walking(baseline):
    """Straight walking keeps the foot in the leg's plane: the lateral four-bar's cylinder carries
    nothing."""
    for point in baseline.peak_sweeps["fig5_straight"].ok()[1]:
        assert (
            list(point.carries_force) == [True, True, False] and point.peak_event(2) == "no force"
        )


def test_negative_work_is_between_zero_and_the_absolute_work(baseline):
    for sweep in baseline.energy_sweeps.values():
        for point in sweep.ok()[1]:
            neg = point.leg_negative_J
            assert (neg >= -1e-12).all() and (neg <= point.leg_abs_J + 1e-12).all()
            np.testing.assert_allclose(
                point.leg_abs_J - 2.0 * neg, point.leg_signed_J, rtol=0, atol=1e-9
            )


def test_light_results_drop_only_the_series(baseline):
    light = baseline.light()
    assert all(p.series is None for s in light.peak_sweeps.values() for p in s.ok()[1])
    assert any(p.series is not None for s in baseline.peak_sweeps.values() for p in s.ok()[1])
    for name, sweep in light.peak_sweeps.items():
        for a, b in zip(sweep.ok()[1], baseline.peak_sweeps[name].ok()[1], strict=True):
            assert np.array_equal(a.peak_n, b.peak_n) and np.array_equal(
                a.touchdown_n, b.touchdown_n
            )
    assert light.energy_sweeps is baseline.energy_sweeps
    assert len(pickle.dumps(light)) < len(pickle.dumps(baseline)) / 2


def test_failures_list_every_sweep(baseline):
    bad = PointFailure(0, "singular", "singular sample")
    sweep = baseline.peak_sweeps["fig5_lateral"]
    broken = replace(baseline, peak_sweeps={**baseline.peak_sweeps, "fig5_lateral": replace(
        sweep, points=(bad, *sweep.points[1:]))})  # fmt: skip
    assert (
        broken.failures() == [("fig5_lateral", sweep.values[0], bad)] and baseline.failures() == []
    )
    assert isinstance(sweep, Sweep)
