"""The gait CSV format: exact round trip, tolerant reader, atomic writer, clear errors on bad files."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.motion.gait import GaitSpec, foot_trajectory, gait_trajectory
from leg_pin.motion.trajectory_csv import COLUMNS, TrajectoryFileError, read_csv, write_csv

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
