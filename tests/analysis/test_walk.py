"""The walk measured: the slip measures, and the report of a synthetic record (falls, short walks,
the push). The physical-contact measures on a real walk: test_walk_metrics_contact.py."""

from __future__ import annotations

import json

import numpy as np
import pytest

from leg_pin.analysis.walk.metrics import IMPACT_S, contact_slip_m, flagged_slip_m, stance_slip_m
from leg_pin.model.mjcf import FOOT_RADIUS_M
from leg_pin.model.quadruped_description import load_quadruped_parameters


def test_rolling_foot_does_not_slip_but_a_sliding_one_does():
    t = np.linspace(0.0, 0.5, 101)
    stance = np.zeros((101, 1), dtype=bool)
    stance[:, 0] = True
    omega = np.zeros((101, 1, 3))
    omega[:, 0, 1] = 0.8  # turning about +y at 0.8 rad/s
    rolling = -np.cross(
        omega, [0.0, 0.0, -FOOT_RADIUS_M]
    )  # centre velocity of rolling without slip
    assert contact_slip_m(t, rolling, omega, stance, 0.0) == pytest.approx(0.0, abs=1e-15)
    centre = np.cumsum(np.r_[[[0.0, 0.0, 0.0]], rolling[1:, 0] * np.diff(t)[:, None]], axis=0)[
        :, None, :
    ]
    assert stance_slip_m(t, centre, stance, 0.0) == pytest.approx(
        FOOT_RADIUS_M * 0.8 * 0.4, rel=0.03
    )
    sliding = np.zeros((101, 1, 3))
    sliding[:, 0, 0] = 0.01  # 10 mm/s
    # over a physical stance (here the whole record in contact): from IMPACT_S after touchdown to
    # lift-off (the measure was the middle 80 % of the controller's stance flags, 0.01 * 0.4 m)
    assert contact_slip_m(t, sliding, 0 * omega, stance, 0.0) == pytest.approx(
        0.01 * (0.5 - IMPACT_S), rel=1e-9
    )
    # the former measure, over the middle 80 % of the flags, kept beside it
    assert flagged_slip_m(t, sliding, 0 * omega, stance, 0.0) == pytest.approx(0.01 * 0.4, rel=0.03)


# ------------------------------------------------------------------ a figure the record cannot give
def _record(t: np.ndarray, spec, fell_at_s=None, height_m: float = 0.837, speed_m_s: float = 0.6):
    """A synthetic walk record at the instants ``t``: the trunk moving at ``speed_m_s``, legs
    alternating stance."""
    from leg_pin.sim.walk import WalkResult

    n = t.size
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 2] = speed_m_s * t, height_m
    stance = np.zeros((n, 4), dtype=bool)
    stance[:, [0, 3]] = ((t % 1.0) >= 0.5)[:, None]
    stance[:, [1, 2]] = ((t % 1.0) < 0.5)[:, None]
    zeros = np.zeros((n, 4, 3))
    contact = np.zeros((n, 4, 3))
    contact[..., 2] = 600.0 * stance
    return WalkResult(
        spec=spec,
        t=t,
        trunk_position_m=pos,
        trunk_rpy_rad=np.zeros((n, 3)),
        trunk_velocity_m_s=np.zeros((n, 3)),
        trunk_angular_velocity_rad_s=np.zeros((n, 3)),
        foot_position_m=zeros,
        foot_velocity_m_s=zeros,
        foot_angular_velocity_rad_s=zeros,
        contact_force_n=contact,
        stance=stance,
        lengths_m=zeros + 0.28,
        rates_m_s=zeros,
        tau_n=zeros + 1000.0,
        qpos=np.zeros((n, 67)),
        saturated_fraction=None if fell_at_s is not None and fell_at_s < 2.0 else 0.0,
        qp_solves=n,
        qp_fallbacks=0,
        fell_at_s=fell_at_s,
        fall_reason="" if fell_at_s is None else "trunk height 0.4 m below 0.5 m",
        control_s=0.001,
        control_steps=n,
        wall_s=1.0,
        params=load_quadruped_parameters(),
    )


def _report(result):
    from leg_pin.analysis.walk.metrics import walk_metrics
    from leg_pin.analysis.walk.report import WalkReport, energy_index

    return WalkReport(
        result, walk_metrics(result), energy_index(result, 2400.0), 0.8, np.full((4, 3), 1e4)
    )


def _spec(duration_s: float = 0.1, push=None):
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.sim.walk import WalkSpec

    return WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), duration_s, push)


@pytest.mark.parametrize(
    "samples", [0, 1, 304]
)  # nothing at all, the first instant only, up to 1.515 s
def test_a_fall_in_the_start_up_is_reported_not_measured_never_nan(samples):
    from leg_pin.analysis.walk.report import report_summary, report_text
    from leg_pin.cli._finite import require_finite

    report = _report(_record(np.arange(samples) / 200.0, _spec(), fell_at_s=samples / 200.0))
    m = report.metrics
    assert m.duration_s == 0.0 and m.fell and not m.met
    for figure in (
        "mean_speed_m_s",
        "max_roll_deg",
        "max_pitch_deg",
        "height_error_m",
        "max_slip_m",
        "max_slip_at",
        "flagged_slip_m",
        "touchdown_slide_m",
        "contact_stances",
        "early_touchdowns",
        "early_touchdown_lead_s",
        "qp_cap_fraction",
    ):
        assert getattr(m, figure) is None, figure
    assert (
        m.peak_tau_n is None
        and m.saturated_fraction is None
        and m.speed_error is None
        and report.eta is None
    )
    assert m.checks() == {
        "no fall": False,
        **dict.fromkeys(("speed", "attitude", "height", "slip", "forces")),
    }
    assert m.missed == ["no fall"] and m.not_measured == [
        "speed",
        "attitude",
        "height",
        "slip",
        "forces",
    ]
    summary = report_summary(report)
    require_finite(
        summary, "walk summary"
    )  # no value is NaN: the guard needs no exception for the walk
    assert (
        summary["fell_during_start_up"] is True
        and summary["peak_tau_n"] is None
        and summary["eta"] is None
    )
    assert json.loads(json.dumps(summary, allow_nan=False))["mean_speed_m_s"] is None
    text = report_text(report)
    assert "nan" not in text.lower() and "MISSED" not in text
    assert f"FELL at t = {samples / 200:.3f} s, during the start-up" in text
    assert "  mean speed: not measured" in text and "  cylinder forces: not measured" in text
    assert text.endswith(
        "targets: missed: no fall; not measured: speed, attitude, height, slip, forces"
    )


def test_a_walk_too_short_for_a_figure_leaves_only_that_figure_not_measured():
    from leg_pin.analysis.walk.report import report_text

    # 3 ms measured: one sample after the start-up, no speed and no stance begun in it; no fall
    m = _report(_record(np.arange(401) / 200.0, _spec(0.003))).metrics
    assert m.mean_speed_m_s is None and m.max_slip_m is None and m.max_roll_deg == 0.0
    assert m.checks()["speed"] is None and m.checks()["height"] is True and not m.met
    # 1 s measured: every figure
    report = _report(_record(np.arange(601) / 200.0, _spec(1.0)))
    assert report.metrics.mean_speed_m_s == pytest.approx(0.6) and report.metrics.max_slip_m == 0.0
    assert report.metrics.met and report_text(report).endswith("targets: all met")
    # its feet touch down when flagged stance: six stances begin at t = 2.0 (rf, lh), 2.5 (lf, rh)
    # and 3.0 s (rf, lh, the last sample), none early
    m = report.metrics
    assert m.contact_stances == 6 and m.early_touchdowns == 0 and m.early_touchdown_lead_s is None
    assert m.max_slip_at == ("lf", 2.5) and m.qp_cap_fraction == 0.0  # 1 kN: far from the cap


def test_the_push_recovery_is_not_measured_when_the_walk_falls_before_its_period_ends():
    from leg_pin.analysis.walk.report import report_text
    from leg_pin.sim.walk import Push

    spec = _spec(3.0, Push(100.0, 0.1, 0.5))  # recovery: the speed over t = 3.6 .. 4.6 s
    fell = _report(_record(np.arange(801) / 200.0, spec, fell_at_s=4.0))
    assert (
        fell.metrics.recovered_speed_m_s is None and fell.metrics.checks()["push recovery"] is None
    )
    assert "push: not measured (target <= 5 % off)" in report_text(fell)
    walked = _report(_record(np.arange(1001) / 200.0, spec)).metrics
    assert (
        walked.recovered_speed_m_s == pytest.approx(0.6)
        and walked.checks()["push recovery"] is True
    )


def test_no_stance_no_slip():
    stance = np.zeros((10, 1), dtype=bool)
    t = np.arange(10) / 200.0
    assert stance_slip_m(t, np.zeros((10, 1, 3)), stance, 0.0) is None
    assert contact_slip_m(t[:0], np.zeros((0, 1, 3)), np.zeros((0, 1, 3)), stance[:0], 0.0) is None
