"""The gait CSV format: exact round trip, tolerant reader, atomic writer, clear errors on bad
files."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from helpers import assert_close, one_line, temporary_files

from leg_pin.errors import TrajectoryFileError
from leg_pin.motion import trajectory_csv
from leg_pin.motion.gait import GaitSpec, foot_trajectory, gait_trajectory
from leg_pin.motion.trajectory_csv import COLUMNS, read_csv, write_csv

# ------------------------------------------------------------------------------------------
# CSV


def _dynamics_like(n: int, seed: int):
    """Seeded arbitrary (N, 3) arrays standing for lengths, rates and forces (the CSV does not
    care)."""
    rng = np.random.default_rng(seed)
    return rng.uniform(0.25, 0.4, (n, 3)), rng.normal(0, 0.1, (n, 3)), rng.normal(0, 3000.0, (n, 3))


def test_csv_round_trip_is_exact(tmp_path):
    traj = gait_trajectory(GaitSpec(), 257)
    lengths, ldot, tau = _dynamics_like(len(traj), 7)
    path = write_csv(tmp_path / "gait.csv", traj, lengths, ldot, tau)
    lines = path.read_text().splitlines()
    # the units line, one unit per column, then the header (column names unchanged)
    assert lines[0] == (
        "# units: s,m,m,m,m/s,m/s,m/s,m/s^2,m/s^2,m/s^2,N,N,N,m,m,m,m/s,m/s,m/s,N,N,N"
    )
    assert len(lines[0].removeprefix("# units: ").split(",")) == len(COLUMNS)
    assert lines[1] == ",".join(COLUMNS)
    assert lines[1] == (
        "t,px,py,pz,vx,vy,vz,ax,ay,az,fx_ground,fy_ground,fz_ground,l_upper,l_lower,l_swing,"
        "ldot_upper,ldot_lower,ldot_swing,tau_upper,tau_lower,tau_swing"
    )
    assert len(lines) == 2 + len(traj)
    # numpy reads it as a table of numbers with its comment and header skipped
    assert np.loadtxt(path, delimiter=",", skiprows=2).shape == (len(traj), len(COLUMNS))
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
    text += "".join(
        ",".join(repr(float(cols[c][i])) for c in order) + ",x\n" for i in range(len(traj))
    )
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
        read_csv(
            _write_text_csv(
                tmp_path, [c for c in header if c not in ("py", "l_lower")], [good_row[:-2]]
            )
        )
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


# ----------------------------------------------------------------------------- class 9: CSV details
def _write_gait_csv(
    path: Path, n: int = 5, dt: float = 0.01, bom: bool = False, times=None
) -> None:
    rows = [",".join(COLUMNS)]
    for t in times if times is not None else [i * dt for i in range(n)]:
        rows.append(",".join([repr(t)] + [repr(0.1 * (j + 1)) for j in range(len(COLUMNS) - 1)]))
    data = ("\n".join(rows) + "\n").encode()
    path.write_bytes((b"\xef\xbb\xbf" if bom else b"") + data)


def test_csv_with_utf8_bom_reads_like_without(tmp_path):
    plain, marked = tmp_path / "plain.csv", tmp_path / "bom.csv"
    _write_gait_csv(plain)
    _write_gait_csv(marked, bom=True)
    a, b = read_csv(plain), read_csv(marked)
    for name, column in a.columns().items():
        assert np.array_equal(column, b.columns()[name])


def test_csv_huge_field_is_a_clear_error(tmp_path):
    path = tmp_path / "huge.csv"
    _write_gait_csv(path, n=2)
    with path.open("a") as handle:
        handle.write('"' + "9" * 200_000 + '"' + ",0" * (len(COLUMNS) - 1) + "\n")
    with pytest.raises(TrajectoryFileError, match=r"line 4: field larger than field limit") as info:
        read_csv(path)
    one_line(info.value)
    wide = tmp_path / "wide.csv"
    _write_gait_csv(wide, n=2)
    with wide.open("a") as handle:
        handle.write("x" * 100_000 + ",0" * (len(COLUMNS) - 1) + "\n")
    with pytest.raises(
        TrajectoryFileError, match=r"line 4, column 't': 'xxxx.*' is not a number"
    ) as info:
        read_csv(wide)
    one_line(info.value)


def test_csv_rows_and_time_span_are_bounded(tmp_path, monkeypatch):
    span = tmp_path / "span.csv"
    _write_gait_csv(span, n=3, dt=2000.0)  # 4000 s
    with pytest.raises(
        TrajectoryFileError, match="time spans 4000 s .* more than the limit of 3600 s"
    ):
        read_csv(span)
    overflow = tmp_path / "overflow.csv"
    _write_gait_csv(overflow, times=[-1.5e308, 1.5e308])  # the difference overflows
    with pytest.raises(TrajectoryFileError, match="time spans inf s"):
        read_csv(overflow)
    monkeypatch.setattr(trajectory_csv, "MAX_ROWS", 10)
    ok, rows = tmp_path / "ok.csv", tmp_path / "rows.csv"
    _write_gait_csv(ok, n=10)
    assert len(read_csv(ok)) == 10
    _write_gait_csv(rows, n=11)
    with pytest.raises(TrajectoryFileError, match="more than the limit of 10 samples"):
        read_csv(rows)


def test_csv_writer_refuses_what_the_reader_would(tmp_path):
    from leg_pin.motion.gait import FootTrajectory

    n = 3
    t = np.array([0.0, 2000.0, 4000.0])
    zeros = np.zeros((n, 3))
    fields = {f.name for f in dataclasses.fields(FootTrajectory)}
    traj = FootTrajectory(**{name: (t if name == "t" else zeros) for name in fields})
    path = tmp_path / "g.csv"
    with pytest.raises(TrajectoryFileError, match="more than the limit of 3600 s"):
        trajectory_csv.write_csv(path, traj, zeros, zeros, zeros)
    assert not path.exists() and temporary_files(tmp_path) == []
