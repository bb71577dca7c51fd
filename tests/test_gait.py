"""Gait (paper eq. 105-106 plus the stance phase), its workspace check, the gait CSV and the
gait command's error handling."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_close

from leg_pin.cli import main as leg_pin_main
from leg_pin.errors import LegPinError, WorkspaceError
from leg_pin.model.kinematics import reachable
from leg_pin.motion.gait import GaitError, GaitSpec, check_workspace, foot_trajectory, gait_trajectory, sample_times
from leg_pin.motion.trajectory_csv import COLUMNS, TrajectoryFileError, read_csv, write_csv


def gait_main(argv):
    """``leg-pin gait ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["gait", *argv])


#: Gaits used by most tests: the validation case, a straight gait with T0 != Ts, and a seeded random one.
_rng = np.random.default_rng(1234)
SPECS = [
    GaitSpec(),
    GaitSpec(direction="straight", step_m=0.6, lift_m=0.1, swing_s=0.7, stance_s=1.3, load_n=800.0, height_m=0.75),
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
    """Trajectory on 4001 sample instants plus mid-swing and touchdown (which need not be on the grid)."""
    return foot_trajectory(spec, np.union1d(sample_times(spec, 4001), [0.5 * spec.swing_s, spec.swing_s]))


def _one_sided(spec: GaitSpec, t: float, eps: float = 1e-9):
    before = foot_trajectory(spec, t - eps)
    after = foot_trajectory(spec, t + eps)
    return before, after


# ------------------------------------------------------------------------------------------
# Derivatives and continuity


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_v_and_a_are_time_derivatives_of_p(spec):
    """Central differences (h = 1e-5 s) on a fine grid, excluding 1e-4 s around each branch switch.

    Measured errors on these gaits: <= 1.6e-9 m/s for v, <= 2.8e-8 m/s^2 for a (truncation h^2/6 |p'''|).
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
    assert_close(mid.v, (plus.p - minus.p) / (2 * h), atol=1e-8, what="v vs central difference of p")
    assert_close(mid.a, (plus.v - minus.v) / (2 * h), atol=2e-7, what="a vs central difference of v")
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
    # The foot is at rest at lift-off and touchdown (parabolic profile and lift both start/end at rest).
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
    assert_close(traj.p[:, other], np.zeros(len(traj)), atol=0.0, what="the other horizontal coordinate")
    assert_close(traj.v[:, other], np.zeros(len(traj)), atol=0.0, what="its velocity")


@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_apex_at_mid_swing_and_foot_on_the_ground_in_stance(spec):
    traj = _dense(spec)
    apex = foot_trajectory(spec, 0.5 * spec.swing_s)
    assert_close(apex.p[0, 2], -spec.height_m + spec.lift_m, atol=1e-15, what="foot z at T0/2")
    assert_close(apex.v[0, 2], 0.0, atol=1e-15, what="vertical speed at the apex")
    assert_close(traj.p[:, 2].max(), -spec.height_m + spec.lift_m, atol=1e-15, what="highest foot point")
    assert (traj.p[~traj.stance, 2] >= -spec.height_m - 1e-15).all(), "swing foot below the ground"
    assert_close(apex.p[0, spec.axis], 0.0, atol=1e-15, what="moving coordinate at the apex")
    st = traj.stance
    assert_close(traj.p[st, 2], np.full(st.sum(), -spec.height_m), atol=0.0, what="stance foot height")
    assert_close(traj.v[st, 2], np.zeros(st.sum()), atol=0.0, what="stance vertical speed")
    load = np.zeros((st.sum(), 3))
    load[:, 2] = spec.load_n
    assert_close(traj.f_ground[st], load, atol=0.0, what="stance ground force")
    assert_close(traj.f_ground[~st], np.zeros(((~st).sum(), 3)), atol=0.0, what="swing ground force")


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
            assert_close(getattr(shifted, name), getattr(base, name), atol=1e-12, what=f"{name} {periods} periods away")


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
        (GaitSpec(direction="lateral", step_m=0.8), "phi >= phi_min"),  # rolls too far at the step ends
        (GaitSpec(direction="straight", step_m=0.3, lift_m=0.6), "theta <= theta_max"),  # folds too far mid-swing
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


# ------------------------------------------------------------------------------------------
# CSV


def _dynamics_like(n: int, seed: int):
    """Seeded arbitrary (N, 3) arrays standing for lengths, rates and forces (the CSV does not care)."""
    rng = np.random.default_rng(seed)
    return rng.uniform(0.25, 0.4, (n, 3)), rng.normal(0, 0.1, (n, 3)), rng.normal(0, 3000.0, (n, 3))


def test_csv_round_trip_is_exact(tmp_path):
    traj = gait_trajectory(GaitSpec(), 257)
    lengths, ldot, tau = _dynamics_like(len(traj), 7)
    path = write_csv(tmp_path / "gait.csv", traj, lengths, ldot, tau)
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(COLUMNS)
    assert lines[0] == (
        "t,px,py,pz,vx,vy,vz,ax,ay,az,fx_ground,fy_ground,fz_ground,l_upper,l_lower,l_swing,"
        "ldot_upper,ldot_lower,ldot_swing,tau_upper,tau_lower,tau_swing"
    )
    assert len(lines) == 1 + len(traj)
    table = read_csv(path)
    for name, expected in [
        ("t", traj.t),
        ("p", traj.p),
        ("v", traj.v),
        ("a", traj.a),
        ("f_ground", traj.f_ground),
        ("lengths", lengths),
        ("ldot", ldot),
        ("tau", tau),
    ]:
        assert_close(getattr(table, name), expected, atol=0.0, what=f"{name} after the round trip")
    assert list(table.columns()) == list(COLUMNS)
    assert not list(tmp_path.glob(".*.tmp")), "temporary file left behind"


def test_csv_reader_accepts_reordered_and_extra_columns(tmp_path):
    traj = gait_trajectory(GaitSpec(), 11)
    lengths, ldot, tau = _dynamics_like(len(traj), 8)
    table = read_csv(write_csv(tmp_path / "a.csv", traj, lengths, ldot, tau))
    cols = table.columns()
    order = list(reversed(COLUMNS))
    text = ",".join(order + ["note"]) + "\n"
    text += "".join(",".join(repr(float(cols[c][i])) for c in order) + ",x\n" for i in range(len(traj)))
    (tmp_path / "b.csv").write_text(text)
    again = read_csv(tmp_path / "b.csv")
    assert_close(again.tau, tau, atol=0.0, what="tau from the reordered file")
    assert_close(again.p, traj.p, atol=0.0, what="p from the reordered file")


def test_csv_writer_refuses_bad_output_and_leaves_nothing(tmp_path):
    traj = gait_trajectory(GaitSpec(), 21)
    lengths, ldot, tau = _dynamics_like(len(traj), 9)
    with pytest.raises(TrajectoryFileError, match="does not exist"):
        write_csv(tmp_path / "missing" / "gait.csv", traj, lengths, ldot, tau)
    target = tmp_path / "gait.csv"
    target.write_text("previous\n")
    bad_tau = tau.copy()
    bad_tau[5, 1] = np.inf
    with pytest.raises(TrajectoryFileError, match=r"'tau_lower' is not finite at sample 5"):
        write_csv(target, traj, lengths, ldot, bad_tau)
    with pytest.raises(TrajectoryFileError, match=r"lengths: expected shape \(21, 3\)"):
        write_csv(target, traj, lengths[:-1], ldot, tau)
    backwards = foot_trajectory(traj.spec, traj.t[::-1])
    with pytest.raises(TrajectoryFileError, match="time must increase"):
        write_csv(target, backwards, lengths, ldot, tau)
    with pytest.raises(TrajectoryFileError, match="is a folder"):
        write_csv(tmp_path, traj, lengths, ldot, tau)
    assert target.read_text() == "previous\n", "a refused write must not touch the existing file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gait.csv"]


def _write_text_csv(tmp_path, header, rows, name="bad.csv"):
    path = tmp_path / name
    path.write_text("\n".join([",".join(header), *(",".join(r) for r in rows)]) + "\n")
    return path


def test_csv_reader_rejects_bad_files(tmp_path):
    good_row = ["0.0"] + ["1.0"] * (len(COLUMNS) - 1)
    row2 = ["0.1"] + ["1.0"] * (len(COLUMNS) - 1)
    header = list(COLUMNS)
    with pytest.raises(TrajectoryFileError, match="missing column\\(s\\) tau_swing"):
        read_csv(_write_text_csv(tmp_path, header[:-1], [good_row[:-1]]))
    with pytest.raises(TrajectoryFileError, match="missing column\\(s\\) py, l_lower"):
        read_csv(_write_text_csv(tmp_path, [c for c in header if c not in ("py", "l_lower")], [good_row[:-2]]))
    with pytest.raises(TrajectoryFileError, match="duplicated column"):
        read_csv(_write_text_csv(tmp_path, header + ["t"], [good_row + ["0"]]))
    nan_row = list(row2)
    nan_row[COLUMNS.index("fz_ground")] = "nan"
    with pytest.raises(TrajectoryFileError, match="'fz_ground' is not finite at line 3"):
        read_csv(_write_text_csv(tmp_path, header, [good_row, nan_row]))
    word_row = list(row2)
    word_row[COLUMNS.index("vx")] = "fast"
    with pytest.raises(TrajectoryFileError, match="line 3, column 'vx': 'fast' is not a number"):
        read_csv(_write_text_csv(tmp_path, header, [good_row, word_row]))
    with pytest.raises(TrajectoryFileError, match="time must increase strictly, but line 3"):
        read_csv(_write_text_csv(tmp_path, header, [row2, good_row]))
    with pytest.raises(TrajectoryFileError, match="time must increase strictly"):
        read_csv(_write_text_csv(tmp_path, header, [good_row, good_row]))
    with pytest.raises(TrajectoryFileError, match="line 2 has 21 fields"):
        read_csv(_write_text_csv(tmp_path, header, [good_row[:-1]]))
    with pytest.raises(TrajectoryFileError, match="no samples"):
        read_csv(_write_text_csv(tmp_path, header, []))
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(TrajectoryFileError, match="empty file"):
        read_csv(tmp_path / "empty.csv")
    with pytest.raises(TrajectoryFileError, match="does not exist"):
        read_csv(tmp_path / "nothing.csv")


# ------------------------------------------------------------------------------------------
# Command line: bad input stops before any output (these paths need no dynamics model)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--swing", "0"], ["swing_s", "0.001 <= swing_s"]),
        (["--step", "-0.1"], ["step_m", "0 <= step_m"]),
        (["--lift", "nan"], ["lift_m", "finite"]),
        (["--samples", "1"], ["samples", "2 <= N"]),
        (["--direction", "lateral", "--step", "0.8"], ["leaves the workspace", "t = ", "foot point"]),
    ],
)
def test_gait_command_bad_input_exits_2_without_output(tmp_path, capsys, argv, words):
    out = tmp_path / "gait.csv"
    assert gait_main([*argv, "--csv", str(out)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in captured.err
    for word in words:
        assert word in err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_gait_command_refuses_missing_output_folder(tmp_path, capsys):
    assert gait_main(["--csv", str(tmp_path / "nowhere" / "gait.csv")]) == 2
    assert "does not exist" in capsys.readouterr().err
