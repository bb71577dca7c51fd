"""The walk's honest measures: slip over physical contact, early touchdowns, the QP's cap.

On a short real walk (fast model, 1 s measured) doctored with ``dataclasses.replace``: a foot that
slides while still flagged swing, stance flags that come late, forces put on the QP's cap. The
record's samples are 5 ms apart (RECORD_HZ).
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from leg_pin.analysis.walk.metrics import (
    CONTACT_THRESHOLD_N,
    EARLY_TOUCHDOWN_S,
    IMPACT_S,
    QP_CAP_RTOL,
    contact_point_path_m,
    contact_slip_m,
    foot_contact,
    qp_cap_fraction,
    touchdowns,
    walk_metrics,
    window_travel,
    windows,
)
from leg_pin.control.stance_qp import QPSettings
from leg_pin.errors import LegPinValueError
from leg_pin.model.description import cylinder_force_range_n
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import START_S, WalkResult, WalkSpec, simulate_walk

SLIDE_M = 0.007  # the doctored slide


@pytest.fixture(scope="module")
def walk() -> WalkResult:
    trot = TrotSpec(direction="straight", step_m=0.3, lift_m=0.15, period_s=1.0)
    return simulate_walk(WalkSpec(trot, 1.0, model="fast"))


def _contact_window(r: WalkResult, leg: int) -> tuple[int, int]:
    """The first physical stance of ``leg`` that begins in the measured walk: (first, stop)."""
    runs = windows(foot_contact(r.contact_force_n))
    pick = (runs.leg == leg) & (r.t[runs.first] >= START_S) & (runs.stop - runs.first > 20)
    k = int(np.flatnonzero(pick)[0])
    return int(runs.first[k]), int(runs.stop[k])


def test_windows_are_the_runs_of_each_leg_in_time_order():
    flags = np.zeros((8, 4), dtype=bool)
    flags[1:3, 0] = flags[5:8, 0] = flags[0:8, 2] = flags[7, 3] = True
    runs = windows(flags)
    assert runs.leg.tolist() == [0, 0, 2, 3]
    assert runs.first.tolist() == [1, 5, 0, 7] and runs.stop.tolist() == [3, 8, 8, 8]
    # the travel of a point over them, from a sample on: a window of fewer than two samples none
    t = np.arange(8) * 0.005
    points = np.zeros((8, 4, 3))
    points[:, 2, 0] = 0.001 * np.arange(8)  # leg 2 moves 1 mm per sample
    worst = window_travel(t, points, runs, 1)
    assert worst is not None and worst.leg == 2 and worst.t_s == 0.0
    assert worst.travel_m == pytest.approx(0.006)  # samples 1 .. 7
    assert window_travel(t, points, runs, 7) is None


def test_contact_is_the_force_norm_above_the_threshold_and_bad_thresholds_are_refused():
    force = np.zeros((3, 4, 3))
    force[0, 0] = (0.0, 0.0, CONTACT_THRESHOLD_N + 1.0)  # on flat ground
    force[1, 1] = (CONTACT_THRESHOLD_N + 1.0, 0.0, 0.0)  # against a kerb's riser: z is 0
    force[2, 2] = (0.0, 0.0, CONTACT_THRESHOLD_N - 1.0)  # a graze below the threshold
    assert np.argwhere(foot_contact(force)).tolist() == [[0, 0], [1, 1]]
    for bad in (0.0, -5.0, math.nan, math.inf):
        with pytest.raises(LegPinValueError, match=r"contact threshold = .* must be a finite"):
            foot_contact(force, bad)


@pytest.mark.slow
def test_the_real_walk_has_its_physical_stances_and_no_early_touchdown(walk):
    m = walk_metrics(walk)
    # 1 s measured, period 1 s: each leg touches down once (the start-up's stances excluded)
    assert m.contact_stances == 4 and m.early_touchdowns == 0
    assert m.early_touchdown_lead_s is None and m.early_touchdown_force_n is None
    assert m.max_slip_m is not None and m.max_slip_m < 1e-3 and m.checks()["slip"] is True
    assert m.max_slip_at is not None and m.max_slip_at[0] in ("lf", "rf", "lh", "rh")
    assert START_S <= m.max_slip_at[1] <= walk.t[-1]
    assert m.flagged_slip_m is not None and m.flagged_slip_m < 1e-3
    # the foot lands still moving: the impact's travel is larger than the slip, and not judged
    assert m.touchdown_slide_m is not None and m.touchdown_slide_m > m.max_slip_m
    assert m.qp_cap_fraction == 0.0  # flat ground at 0.6 m/s: the stance forces stay below it


@pytest.mark.slow
def test_a_foot_sliding_in_contact_while_flagged_swing_is_caught_by_the_physical_slip(walk):
    leg = 1
    a, b = _contact_window(walk, leg)
    t = walk.t
    # the foot slides 7 mm along +y at a constant speed over the window's measured part, and the
    # controller flags it swing all along (a foot it never saw land)
    start = a + round(IMPACT_S * 200.0)
    speed = SLIDE_M / (t[b - 1] - t[start])
    velocity = walk.foot_velocity_m_s.copy()
    velocity[start:b, leg, 1] += speed
    stance = walk.stance.copy()
    stance[a:b, leg] = False
    slid = dataclasses.replace(walk, foot_velocity_m_s=velocity, stance=stance)
    m, before = walk_metrics(slid), walk_metrics(walk)
    assert m.max_slip_m == pytest.approx(SLIDE_M, abs=0.3e-3)  # the doctored slide, to the walk's
    assert m.max_slip_at == ("rf", pytest.approx(t[a]))
    assert m.checks()["slip"] is False  # 7 mm > 5 mm
    # the former measure, over the stance flags, does not see it
    assert m.flagged_slip_m is not None and m.flagged_slip_m < 1e-3
    assert m.flagged_slip_m <= before.flagged_slip_m + 1e-12
    # and the stance is an early touchdown, flagged swing for the whole of it
    assert m.early_touchdowns == 1 and m.early_touchdown_lead_s == pytest.approx(t[b] - t[a])
    assert m.early_touchdown_force_n == pytest.approx(
        np.linalg.norm(walk.contact_force_n[a:b, leg], axis=-1).max()
    )


@pytest.mark.slow
def test_a_slide_within_the_impact_is_the_touchdown_slide_not_the_slip(walk):
    leg = 0
    a, b = _contact_window(walk, leg)
    velocity = walk.foot_velocity_m_s.copy()
    velocity[a, leg, 0] += 1.0  # 1 m/s more at the first sample in contact: 2.5 mm by trapezoid
    m = walk_metrics(dataclasses.replace(walk, foot_velocity_m_s=velocity))
    before = walk_metrics(walk)
    assert m.max_slip_m == pytest.approx(before.max_slip_m, abs=1e-12)  # measured after it
    # by hand: the window's own impact travel (two samples after touchdown), shifted 2.5 mm in x
    path = contact_point_path_m(walk.t, walk.foot_velocity_m_s, walk.foot_angular_velocity_rad_s)
    own = path[a + 1 : a + 3, leg, :2] - path[a, leg, :2]
    doctored = float(np.linalg.norm(own + (0.0025, 0.0), axis=1).max())
    assert doctored > before.touchdown_slide_m
    assert m.touchdown_slide_m == pytest.approx(doctored, rel=1e-9)
    # measured from touchdown instead, the same record's slip is the impact's
    t = walk.t
    slip_from_touchdown = contact_slip_m(
        t,
        velocity,
        walk.foot_angular_velocity_rad_s,
        foot_contact(walk.contact_force_n),
        START_S,
        impact_s=0.0,
    )
    assert slip_from_touchdown is not None and slip_from_touchdown > 2e-3


@pytest.mark.slow
def test_late_stance_flags_are_counted_as_early_touchdowns_with_their_lead(walk):
    lag = 8  # samples: 40 ms, the early touchdowns
    stance = walk.stance.copy()
    landed = []
    for leg in (0, 3):
        a, _ = _contact_window(walk, leg)
        stance[a : a + lag, leg] = False
        landed.append((a, leg))
    late = dataclasses.replace(walk, stance=stance)
    m = walk_metrics(late)
    assert m.contact_stances == 4 and m.early_touchdowns == 2
    assert m.early_touchdown_lead_s == pytest.approx(lag * 0.005)
    carried = max(
        np.linalg.norm(walk.contact_force_n[a : a + lag, leg], axis=-1).max() for a, leg in landed
    )
    assert m.early_touchdown_force_n == pytest.approx(carried)
    # two samples (10 ms) flagged swing are not an early touchdown; three (15 ms) are
    for samples, expected in ((2, 0), (3, 1)):
        stance = walk.stance.copy()
        a, _ = _contact_window(walk, 2)
        stance[a : a + samples, 2] = False
        count = touchdowns(walk.t, walk.contact_force_n, stance, START_S)
        assert count.early == expected and count.stances == 4, samples
    assert EARLY_TOUCHDOWN_S == pytest.approx(0.010)


@pytest.mark.slow
def test_the_qp_cap_fraction_against_a_hand_count(walk):
    pull, push = cylinder_force_range_n(walk.params.leg)
    margin = QPSettings().tau_margin
    measured = walk.t >= START_S - 1e-9
    rows = np.flatnonzero(measured)
    tau = walk.tau_n.copy()
    stance_rows = rows[walk.stance[rows, 0]]
    swing_rows = rows[~walk.stance[rows, 0]]
    tau[stance_rows[:10], 0, 0] = margin * push  # ten on the cap pushing
    tau[stance_rows[10:15], 0, 1] = -margin * pull  # five on the cap pulling
    tau[stance_rows[15:20], 0, 2] = margin * push * (1.0 - 0.5 * QP_CAP_RTOL)  # within tolerance
    tau[stance_rows[20:30], 0, 0] = 0.99 * margin * push  # below it: not counted
    tau[swing_rows[:10], 0, 0] = margin * push  # a swing leg: not the QP's, not counted
    start_up = np.flatnonzero(~measured & walk.stance[:, 0])[:10]
    tau[start_up, 0, 0] = margin * push  # in the start-up: not counted
    capped = dataclasses.replace(walk, tau_n=tau)
    stance_cylinders = 3 * int(walk.stance[measured].sum())
    assert qp_cap_fraction(walk) == 0.0
    assert qp_cap_fraction(capped) == pytest.approx(20 / stance_cylinders, rel=1e-12)
    assert walk_metrics(capped).qp_cap_fraction == pytest.approx(20 / stance_cylinders)
    # a smaller margin puts more on the cap: every stance cylinder above 10 % of its range
    lower = qp_cap_fraction(walk, 0.1)
    assert lower is not None and lower > 0.0
    for bad in (0.0, 1.5, math.nan):
        with pytest.raises(LegPinValueError, match=r"tau_margin = .* must be a number in \(0, 1\]"):
            qp_cap_fraction(walk, bad)
    # reported, not a target: the checks do not name it
    assert "qp cap" not in walk_metrics(capped).checks()


@pytest.mark.slow
def test_the_report_gives_the_new_measures_in_text_and_json(walk):
    from leg_pin.analysis.walk.report import report_summary, report_text, walk_report
    from leg_pin.cli._finite import require_finite

    report = walk_report(walk, quasi_static=False)
    m = report.metrics
    summary = report_summary(report)
    require_finite(summary, "walk summary")
    loaded = json.loads(json.dumps(summary, allow_nan=False))
    assert loaded["max_slip_m"] == pytest.approx(m.max_slip_m)
    assert m.max_slip_at is not None
    assert loaded["max_slip_at"] == {"leg": m.max_slip_at[0], "touchdown_s": m.max_slip_at[1]}
    assert loaded["qp_cap_fraction"] == 0.0 and loaded["flagged_slip_m"] == m.flagged_slip_m
    assert loaded["contact"] == {
        "threshold_n": CONTACT_THRESHOLD_N,
        "impact_s": IMPACT_S,
        "stances": 4,
        "early_touchdowns": 0,
        "early_touchdown_lead_s": None,
        "early_touchdown_force_n": None,
    }
    text = report_text(report)
    leg, at = m.max_slip_at
    assert f"({leg}, touchdown at t = {at:.3f} s)" in text
    assert "physical contact from 10 ms after touchdown to lift-off" in text
    assert "touchdowns (ground force > 20 N, bounces included): 4, 0 early touchdowns" in text
    assert (
        "stance cylinders at the QP's cap (95 % of the hydraulic range; reported, not a target): "
        "0.000 % of the samples x stance cylinders"
    ) in text
    assert "the former measure" in text and "nan" not in text.lower()
