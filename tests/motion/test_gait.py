"""Gait (paper eq. 105-106 plus the stance phase): derivatives, continuity, phases, and its
workspace check."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.errors import GaitWorkspaceError, LegPinError, PoseWorkspaceError, WorkspaceError
from leg_pin.model.kinematics import reachable
from leg_pin.motion.gait import (
    GaitError,
    GaitSpec,
    check_workspace,
    foot_trajectory,
    gait_trajectory,
    sample_times,
)

#: Gaits used by most tests: the validation case, a straight gait with T0 != Ts, and a seeded random
#: one.
_rng = np.random.default_rng(1234)


SPECS = [
    GaitSpec(),
    GaitSpec(
        direction="straight",
        step_m=0.6,
        lift_m=0.1,
        swing_s=0.7,
        stance_s=1.3,
        load_n=800.0,
        height_m=0.75,
    ),
    GaitSpec(
        direction="lateral",
        step_m=float(_rng.uniform(0.02, 0.2)),
        lift_m=float(_rng.uniform(0.02, 0.2)),
        swing_s=float(_rng.uniform(0.3, 1.5)),
        stance_s=float(_rng.uniform(0.3, 1.5)),
        load_n=float(_rng.uniform(100.0, 2000.0)),
        height_m=float(_rng.uniform(0.7, 0.9)),
    ),
]


IDS = ["validation", "straight_uneven", "random_lateral"]


def _switches(spec: GaitSpec) -> list[float]:
    """Instants where a profile changes branch: mid-swing, touchdown, mid-stance, period end."""
    t0, ts = spec.swing_s, spec.stance_s
    return [0.0, 0.5 * t0, t0, t0 + 0.5 * ts, t0 + ts]


def _dense(spec: GaitSpec):
    """Trajectory on 4001 sample instants plus mid-swing and touchdown (which need not be on the
    grid)."""
    return foot_trajectory(
        spec, np.union1d(sample_times(spec, 4001), [0.5 * spec.swing_s, spec.swing_s])
    )


def _one_sided(spec: GaitSpec, t: float, eps: float = 1e-9):
    before = foot_trajectory(spec, t - eps)
    after = foot_trajectory(spec, t + eps)
    return before, after


# ------------------------------------------------------------------------------------------
# Derivatives and continuity


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_v_and_a_are_time_derivatives_of_p(spec):
    """Central differences (h = 1e-5 s) on a fine grid, excluding 1e-4 s around each branch switch.

    Measured errors on these gaits: <= 1.6e-9 m/s for v, <= 2.8e-8 m/s^2 for a (truncation h^2/6
        |p'''|).
    """
    h = 1e-5
    t = np.linspace(-0.3, spec.period_s + 0.3, 4001)  # also crosses the period wrap on both sides
    tau = np.mod(t, spec.period_s)
    keep = np.ones_like(t, dtype=bool)
    for s in _switches(spec):
        keep &= np.abs(tau - s) > 1e-4
        keep &= np.abs(tau - s - spec.period_s) > 1e-4
    t = t[keep]
    mid, plus, minus = (foot_trajectory(spec, t + d) for d in (0.0, h, -h))
    assert_close(
        mid.v, (plus.p - minus.p) / (2 * h), atol=1e-8, what="v vs central difference of p"
    )
    assert_close(
        mid.a, (plus.v - minus.v) / (2 * h), atol=2e-7, what="a vs central difference of v"
    )
    assert len(t) > 3500


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_position_and_velocity_are_continuous_at_every_switch(spec):
    """p and v are continuous at mid-swing, touchdown, mid-stance and the period wrap."""
    eps = 1e-9
    for s in _switches(spec):
        before, after = _one_sided(spec, s, eps)
        # |p(s+eps) - p(s-eps)| <= 2 eps |v| and |v(s+eps) - v(s-eps)| <= 2 eps |a| if continuous.
        assert_close(after.p, before.p, atol=1e-12 + 2 * eps * 2.0, what=f"p across t = {s}")
        assert_close(after.v, before.v, atol=1e-12 + 2 * eps * 100.0, what=f"v across t = {s}")
    # The foot is at rest at lift-off and touchdown (parabolic profile and lift both start/end at
    # rest).
    for s in (0.0, spec.swing_s, spec.period_s):
        assert_close(foot_trajectory(spec, s).v, np.zeros((1, 3)), atol=1e-15, what=f"v at t = {s}")


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_acceleration_jumps_where_the_profile_switches(spec):
    """Moving-coordinate acceleration: +4l/T0^2 -> -4l/T0^2 at mid-swing, -4l/T0^2 -> -4l/Ts^2 at
    touchdown, -4l/Ts^2 -> +4l/Ts^2 at mid-stance, +4l/Ts^2 -> +4l/T0^2 at the wrap; the vertical
    acceleration (cycloid) is continuous and 0 at lift-off, apex and touchdown."""
    lam, t0, ts, k = spec.step_m, spec.swing_s, spec.stance_s, spec.axis
    sw, st = 4 * lam / t0**2, 4 * lam / ts**2
    expected = {0.5 * t0: (sw, -sw), t0: (-sw, -st), t0 + 0.5 * ts: (-st, st), t0 + ts: (st, sw)}
    for s, (a_before, a_after) in expected.items():
        before, after = _one_sided(spec, s)
        assert_close(before.a[0, k], a_before, atol=1e-9, rtol=1e-9, what=f"a before t = {s}")
        assert_close(after.a[0, k], a_after, atol=1e-9, rtol=1e-9, what=f"a after t = {s}")
        assert_close(after.a[0, 2], before.a[0, 2], atol=1e-6, what=f"vertical a across t = {s}")
        assert_close(after.a[0, 2], 0.0, atol=1e-6, what=f"vertical a at t = {s}")


def test_acceleration_is_continuous_at_touchdown_and_wrap_when_swing_equals_stance():
    spec = GaitSpec()  # T0 = Ts = 1 s
    for s in (spec.swing_s, spec.period_s):
        before, after = _one_sided(spec, s)
        assert_close(after.a, before.a, atol=1e-6, what=f"a across t = {s}")


# ------------------------------------------------------------------------------------------
# Shape of the path


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_moving_coordinate_spans_the_step(spec):
    traj = _dense(spec)
    k, lam = spec.axis, spec.step_m
    s = traj.p[:, k]
    assert_close(s.min(), -lam / 2, atol=1e-15, what="min of the moving coordinate")
    assert_close(s.max(), lam / 2, atol=1e-15, what="max of the moving coordinate")
    assert_close(
        foot_trajectory(spec, [0.0, spec.swing_s, spec.period_s]).p[:, k],
        [-lam / 2, lam / 2, -lam / 2],
        atol=1e-15,
        what="moving coordinate at lift-off, touchdown, end of stance",
    )
    # Forward in swing, back in stance, and never beyond the step.
    swing, stance = ~traj.stance, traj.stance
    assert (np.diff(s[swing]) >= 0).all() and (np.diff(s[stance]) <= 0).all()
    other = 1 - k
    assert_close(
        traj.p[:, other], np.zeros(len(traj)), atol=0.0, what="the other horizontal coordinate"
    )
    assert_close(traj.v[:, other], np.zeros(len(traj)), atol=0.0, what="its velocity")


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_apex_at_mid_swing_and_foot_on_the_ground_in_stance(spec):
    traj = _dense(spec)
    apex = foot_trajectory(spec, 0.5 * spec.swing_s)
    assert_close(apex.p[0, 2], -spec.height_m + spec.lift_m, atol=1e-15, what="foot z at T0/2")
    assert_close(apex.v[0, 2], 0.0, atol=1e-15, what="vertical speed at the apex")
    assert_close(
        traj.p[:, 2].max(), -spec.height_m + spec.lift_m, atol=1e-15, what="highest foot point"
    )
    assert (traj.p[~traj.stance, 2] >= -spec.height_m - 1e-15).all(), "swing foot below the ground"
    assert_close(apex.p[0, spec.axis], 0.0, atol=1e-15, what="moving coordinate at the apex")
    st = traj.stance
    assert_close(
        traj.p[st, 2], np.full(st.sum(), -spec.height_m), atol=0.0, what="stance foot height"
    )
    assert_close(traj.v[st, 2], np.zeros(st.sum()), atol=0.0, what="stance vertical speed")
    load = np.zeros((st.sum(), 3))
    load[:, 2] = spec.load_n
    assert_close(traj.f_ground[st], load, atol=0.0, what="stance ground force")
    assert_close(
        traj.f_ground[~st], np.zeros(((~st).sum(), 3)), atol=0.0, what="swing ground force"
    )


def test_touchdown_instant_belongs_to_stance_and_period_end_too():
    spec = GaitSpec(swing_s=0.6, stance_s=0.9)
    t = [0.0, 0.6 - 1e-12, 0.6, 1.5, 1.5 + 1e-12, 3.0, 3.6]
    traj = foot_trajectory(spec, t)
    assert traj.stance.tolist() == [False, False, True, True, False, False, True]
    assert_close(traj.f_ground[:, 2], [0, 0, 1200, 1200, 0, 0, 1200], atol=0.0, what="fz_ground")
    # Instants outside [0, period] are reduced modulo the period.
    base_t = np.array([0.2, 0.9, 1.3])
    base = foot_trajectory(spec, base_t)
    for periods in (-1, 1, 3):
        shifted = foot_trajectory(spec, base_t + periods * spec.period_s)
        assert shifted.stance.tolist() == base.stance.tolist()
        for name in ("p", "v", "a", "f_ground"):
            assert_close(
                getattr(shifted, name),
                getattr(base, name),
                atol=1e-12,
                what=f"{name} {periods} periods away",
            )


def test_straight_moves_x_and_lateral_moves_y():
    straight = gait_trajectory(GaitSpec(direction="straight"), 101)
    lateral = gait_trajectory(GaitSpec(direction="lateral"), 101)
    assert_close(straight.p[:, 0], lateral.p[:, 1], atol=0.0, what="same profile on X and Y")
    assert_close(straight.p[:, 2], lateral.p[:, 2], atol=0.0, what="same lift")
    assert np.ptp(straight.p[:, 0]) > 0.09 and np.ptp(straight.p[:, 1]) == 0.0
    assert np.ptp(lateral.p[:, 1]) > 0.09 and np.ptp(lateral.p[:, 0]) == 0.0


def test_sample_times_cover_one_period_with_both_ends():
    spec = GaitSpec()
    t = sample_times(spec, 2001)
    assert t.shape == (2001,) and t[0] == 0.0 and t[-1] == spec.period_s
    assert t[1000] == spec.swing_s  # touchdown falls on the grid exactly
    assert_close(np.diff(t), np.full(2000, 0.001), atol=1e-15, what="time step")
    traj = gait_trajectory(spec, 2001)
    assert traj.stance[1000] and not traj.stance[999]
    assert_close(traj.p[-1], traj.p[0], atol=1e-15, what="the cycle closes")


def test_validation_gait_is_inside_the_workspace(params):
    traj = gait_trajectory(GaitSpec(), 2001)
    assert reachable(traj.p, params).all()
    check_workspace(traj, params)


# ------------------------------------------------------------------------------------------
# Bad input


@pytest.mark.parametrize(
    "changes, words",
    [
        ({"swing_s": 0.0}, ["swing_s", "0.001 <= swing_s <= 1000 s"]),
        ({"swing_s": -1.0}, ["swing_s", "0.001 <= swing_s"]),
        ({"stance_s": 0.0}, ["stance_s", "0.001 <= stance_s"]),
        ({"step_m": -0.1}, ["step_m", "0 <= step_m <= 10 m"]),
        ({"lift_m": -0.01}, ["lift_m", "0 <= lift_m"]),
        ({"load_n": -5.0}, ["load_n", "0 <= load_n <= 1e+06 N"]),
        ({"height_m": 0.0}, ["height_m", "0 < height_m"]),
        ({"step_m": float("nan")}, ["step_m", "finite"]),
        ({"swing_s": float("inf")}, ["swing_s", "finite"]),
        ({"load_n": "1200"}, ["load_n", "number"]),
        ({"direction": "diagonal"}, ["direction", "diagonal"]),
    ],
)
def test_bad_gait_spec_raises_naming_value_and_limit(changes, words):
    with pytest.raises(GaitError) as info:
        GaitSpec(**changes)
    assert isinstance(info.value, LegPinError)
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize("samples", [1, 0, -3, 2.5, True])
def test_bad_sample_count_raises(samples):
    with pytest.raises(GaitError, match="samples"):
        sample_times(GaitSpec(), samples)


def test_non_finite_instant_raises():
    with pytest.raises(GaitError, match="instant 1 is not finite"):
        foot_trajectory(GaitSpec(), [0.0, float("nan")])


@pytest.mark.parametrize(
    "spec, limit",
    [
        (
            GaitSpec(direction="lateral", step_m=0.8),
            "phi >= phi_min",
        ),  # rolls too far at the step ends
        (
            GaitSpec(direction="straight", step_m=0.3, lift_m=0.6),
            "theta <= theta_max",
        ),  # folds too far mid-swing
    ],
    ids=["lateral_step_too_long", "lift_too_high"],
)
def test_leaving_the_workspace_says_when_and_where(params, spec, limit):
    traj = gait_trajectory(spec, 401)
    ok = reachable(traj.p, params)
    assert not ok.all()
    first = int(np.flatnonzero(~ok)[0])
    with pytest.raises(WorkspaceError) as info:
        check_workspace(traj, params)
    err = info.value
    assert err.sample == first and err.time_s == traj.t[first]
    assert_close(err.foot_m, traj.p[first], atol=0.0, what="reported foot point")
    text = str(err)
    assert f"t = {traj.t[first]:.6g} s" in text and "foot point" in text and limit in text
    assert ("stance phase" if traj.stance[first] else "swing phase") in text
    assert "sample 0," not in text
    assert err.limit is not None and err.limit.startswith(limit) and f"violates {err.limit}" in text


def test_the_gait_workspace_error_is_built_from_its_fields(params):
    import pickle

    traj = gait_trajectory(GaitSpec(direction="lateral", step_m=0.8), 401)
    ok = reachable(traj.p, params)
    outside = np.flatnonzero(~ok)
    with pytest.raises(GaitWorkspaceError) as info:
        check_workspace(traj, params)
    err = info.value
    assert (
        isinstance(err, WorkspaceError)
        and isinstance(err, LegPinError)
        and isinstance(err, ValueError)
    )
    assert err.sample == outside[0] and err.samples == len(traj) and err.outside == len(outside)
    assert err.time_s == traj.t[outside[0]] and err.last_time_s == traj.t[outside[-1]]
    assert err.stance == bool(traj.stance[outside[0]])
    with pytest.raises(PoseWorkspaceError) as single:  # what the kinematics say of that one point
        from leg_pin.model.kinematics import inverse_kinematics

        inverse_kinematics(traj.p[err.sample], params)
    assert err.where == single.value.detail and err.limit == single.value.limit
    fields = {
        k: getattr(err, k)
        for k in ("sample", "samples", "time_s", "last_time_s", "outside", "stance", "where")
    }
    rebuilt = GaitWorkspaceError(**fields, foot_m=err.foot_m, limit=err.limit)
    assert str(rebuilt) == str(err)  # the message is the fields'
    copy = pickle.loads(pickle.dumps(err))  # a helper process's error comes back whole
    assert type(copy) is GaitWorkspaceError and str(copy) == str(err) and copy.limit == err.limit
    assert_close(copy.foot_m, err.foot_m, atol=0.0, what="foot point after pickling")


def test_the_gait_workspace_message_reads_as_before():
    err = GaitWorkspaceError(
        sample=3,
        samples=401,
        time_s=0.015,
        last_time_s=0.5,
        outside=98,
        stance=False,
        where="foot point [0.0, 0.4, -0.8] m (...), violates phi >= phi_min = -30 deg",
        foot_m=np.array([0.0, 0.4, -0.8]),
        limit="phi >= phi_min = -30 deg",
    )
    assert str(err) == (
        "gait trajectory leaves the workspace at t = 0.015 s (swing phase, sample 3 of 401): "
        "foot point [0.0, 0.4, -0.8] m (...), violates phi >= phi_min = -30 deg; "
        "98 of 401 samples are outside, between t = 0.015 s and t = 0.5 s"
    )
