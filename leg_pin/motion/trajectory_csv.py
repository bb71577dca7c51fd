"""The gait CSV file: one row per sample instant, SI units, hip frame.

Columns (header row first, in this order)::

    t,px,py,pz,vx,vy,vz,ax,ay,az,fx_ground,fy_ground,fz_ground,
    l_upper,l_lower,l_swing,ldot_upper,ldot_lower,ldot_swing,tau_upper,tau_lower,tau_swing

:func:`write_csv` puts one comment line before the header, ``# units: s,m,m,m,m/s,...``: each
column's unit, in column order (``pandas.read_csv(path, comment="#")`` and ``numpy.loadtxt``
skip it; :func:`read_csv` skips any leading ``#`` lines).

t [s]; foot position p [m], velocity v [m/s], acceleration a [m/s^2]; force of the ground on the
foot f_ground [N]; cylinder lengths l [m], their rates ldot [m/s] and forces tau [N] (> 0 pushes
the cylinder apart) for upper = cylinder AB, lower = CD, swing = KN. Values are written with
Python's ``repr`` (shortest text that reads back to the same double), so a round trip is exact.

:func:`write_csv` refuses non-finite values, non-increasing time and an output folder that does not
exist, and writes through a temporary file renamed into place (never a half-written file).
:func:`read_csv` checks the header, that every value is a finite number and that time increases.
A UTF-8 byte-order mark (spreadsheet exports) is accepted. Both functions bound the work a file can
cause: at most :data:`MAX_ROWS` samples spanning at most :data:`MAX_TIME_SPAN_S` seconds, and
:func:`read_csv` refuses a file larger than :data:`MAX_CSV_BYTES`, binary or non-UTF-8 content and
a field longer than the csv module's limit, each with a message naming the file and the limit.
"""

from __future__ import annotations

import csv
from array import array
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from .._util.atomic import check_output_writable, write_atomic
from .._util.text import short_repr
from ..errors import OutputPathError, TrajectoryFileError
from ..model.kinematics import CYLINDERS
from .gait import FootTrajectory

#: Most samples (data rows) a gait CSV may hold.
MAX_ROWS = 1_000_000
#: Longest time span t[-1] - t[0] of a gait CSV [s].
MAX_TIME_SPAN_S = 3600.0
#: Largest gait CSV file :func:`read_csv` reads [bytes] (MAX_ROWS rows of 22 numbers fit).
MAX_CSV_BYTES = 1024 * 1024 * 1024

#: Cylinder names in column order (upper = AB, lower = CD, swing = KN).
#: Column groups: name of the (N, 3) array -> its three column names ("t" is the only (N,) one).
COLUMN_GROUPS = {
    "p": ("px", "py", "pz"),
    "v": ("vx", "vy", "vz"),
    "a": ("ax", "ay", "az"),
    "f_ground": ("fx_ground", "fy_ground", "fz_ground"),
    "lengths": tuple(f"l_{c}" for c in CYLINDERS),
    "ldot": tuple(f"ldot_{c}" for c in CYLINDERS),
    "tau": tuple(f"tau_{c}" for c in CYLINDERS),
}
#: The header, exactly.
COLUMNS = ("t", *(name for group in COLUMN_GROUPS.values() for name in group))
#: Unit of each column group ("t": seconds).
GROUP_UNITS = {
    "t": "s",
    "p": "m",
    "v": "m/s",
    "a": "m/s^2",
    "f_ground": "N",
    "lengths": "m",
    "ldot": "m/s",
    "tau": "N",
}
#: The comment line before the header: every column's unit, in column order.
UNITS_LINE = "# units: " + ",".join(
    ["s", *(GROUP_UNITS[group] for group, names in COLUMN_GROUPS.items() for _ in names)]
)


@dataclass(frozen=True)
class GaitTable:
    """Contents of a gait CSV file (SI units, hip frame).

    Attributes:
        t: Sample instants, (N,) [s], strictly increasing.
        p: Foot position, (N, 3) [m].
        v: Foot velocity, (N, 3) [m/s].
        a: Foot acceleration, (N, 3) [m/s^2].
        f_ground: Force of the ground on the foot, (N, 3) [N].
        lengths: Cylinder lengths (upper, lower, swing), (N, 3) [m].
        ldot: Cylinder length rates, (N, 3) [m/s].
        tau: Cylinder forces, (N, 3) [N].
    """

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    f_ground: np.ndarray
    lengths: np.ndarray
    ldot: np.ndarray
    tau: np.ndarray

    def __len__(self) -> int:
        """Number of samples N."""
        return self.t.shape[0]

    def columns(self) -> dict[str, np.ndarray]:
        """Column name -> (N,) array, in file order."""
        out = {"t": self.t}
        for group, names in COLUMN_GROUPS.items():
            values = getattr(self, group)
            out.update({name: values[:, j] for j, name in enumerate(names)})
        return out


def check_output_path(path: str | Path) -> Path:
    """Check up front that a gait CSV can be written at ``path``.

    Args:
        path: The output file.

    Returns:
        ``path`` as a Path.

    Raises:
        TrajectoryFileError: The folder is missing or not writable, the path is a folder, a
            read-only file or a special file (see
            :func:`leg_pin._util.atomic.check_output_writable`).
    """
    try:
        return check_output_writable(path)
    except OutputPathError as exc:
        raise TrajectoryFileError(str(exc)) from None


def _group(name: str, values, n: int) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.shape != (n, 3):
        raise TrajectoryFileError(
            f"{name}: expected shape ({n}, 3) (one row per sample), got {array.shape}"
        )
    return array


def _check_table(table: np.ndarray, what: str, label) -> None:
    """Finite values and strictly increasing time in an (N, 22) table; ``label(i)`` names row i."""
    if table.shape[0] == 0:
        raise TrajectoryFileError(f"{what}: no samples")
    if table.shape[0] > MAX_ROWS:
        raise TrajectoryFileError(
            f"{what}: {table.shape[0]} samples, more than the limit of {MAX_ROWS}"
        )
    bad = ~np.isfinite(table)
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        at = f"t = {table[i, 0]!r} s" if np.isfinite(table[i, 0]) else "time not finite"
        raise TrajectoryFileError(
            f"{what}: column {COLUMNS[j]!r} is not finite at {label(i)} ({at}): {table[i, j]!r}"
        )
    with np.errstate(over="ignore"):  # a difference beyond the float range is inf: refused below
        steps = np.diff(table[:, 0])
    if (steps <= 0.0).any():
        i = int(np.flatnonzero(steps <= 0.0)[0])
        raise TrajectoryFileError(
            f"{what}: time must increase strictly, but {label(i + 1)} has t = "
            f"{table[i + 1, 0]!r} s after t = {table[i, 0]!r} s"
        )
    span = float(table[-1, 0]) - float(table[0, 0])
    if not span <= MAX_TIME_SPAN_S:  # also catches an overflowing difference (inf)
        raise TrajectoryFileError(
            f"{what}: time spans {span:g} s (t = {table[0, 0]!r} ... {table[-1, 0]!r} s), more "
            f"than the limit of {MAX_TIME_SPAN_S:g} s"
        )


def write_csv(
    path: str | Path,
    traj: FootTrajectory,
    lengths: npt.ArrayLike,
    ldot: npt.ArrayLike,
    tau: npt.ArrayLike,
) -> Path:
    """Write the gait CSV atomically.

    Args:
        path: Output file; its folder must exist.
        traj: Foot trajectory (t, p, v, a, f_ground) of N samples, time strictly increasing.
        lengths: Cylinder lengths (upper, lower, swing), (N, 3) [m].
        ldot: Cylinder length rates, (N, 3) [m/s].
        tau: Cylinder forces, (N, 3) [N].

    Returns:
        The path written.

    Raises:
        TrajectoryFileError: Missing output folder, wrong shapes, a non-finite value (naming the
            column and row), non-increasing time, more than :data:`MAX_ROWS` samples or a time
            span over :data:`MAX_TIME_SPAN_S`. Nothing is written in that case.
        OutputPathError: The file cannot be written (read-only, a special file, disk full).
    """
    path = check_output_path(path)
    t = np.asarray(traj.t, dtype=float)
    if t.ndim != 1:
        raise TrajectoryFileError(f"t: expected a 1-D array of instants, got shape {t.shape}")
    n = t.shape[0]
    groups = {
        "p": traj.p,
        "v": traj.v,
        "a": traj.a,
        "f_ground": traj.f_ground,
        "lengths": lengths,
        "ldot": ldot,
        "tau": tau,
    }
    table = np.column_stack([t, *(_group(name, values, n) for name, values in groups.items())])
    _check_table(table, f"refusing to write {path}", lambda i: f"sample {i}")
    lines = [UNITS_LINE, ",".join(COLUMNS)]
    lines.extend(",".join(map(repr, row)) for row in table.tolist())
    write_atomic(path, "\n".join(lines) + "\n")
    return path


def _parse_rows(path: Path, reader: Iterator[list[str]]) -> tuple[np.ndarray, int]:
    """Header check, then every data row parsed straight to floats: an (N, 22) table in file order.

    Leading comment lines (``#``, e.g. the units line) are skipped. Rows are converted as they are
    read (8 bytes per value held, not the text), blank rows are tolerated at the end only, and
    reading stops past :data:`MAX_ROWS` data rows. Returns the table and the header's line number.
    """
    first = next(reader, None)
    line = 1  # 1-based line number in the file (one row per line)
    while first and first[0].lstrip().startswith("#"):
        first = next(reader, None)
        line += 1
    header_line = line
    if first is None:
        raise TrajectoryFileError(
            f"{path}: empty file (expected a header row: {','.join(COLUMNS)})"
        )
    header = [name.strip() for name in first]
    duplicated = sorted({name for name in header if header.count(name) > 1})
    if duplicated:
        shown = ", ".join(short_repr(name, 30)[1:-1] for name in duplicated[:5])
        raise TrajectoryFileError(f"{path}: duplicated column(s) {shown} in the header")
    missing = [name for name in COLUMNS if name not in header]
    if missing:
        raise TrajectoryFileError(
            f"{path}: missing column(s) {', '.join(missing)} in the header (expected "
            f"{','.join(COLUMNS)})"
        )
    index = [header.index(name) for name in COLUMNS]
    values = array("d")
    blank: tuple[list[str], int] | None = (
        None  # first blank row since the last data row, and its line
    )

    def parse(row: list[str], line: int) -> None:
        if len(row) != len(header):
            raise TrajectoryFileError(
                f"{path}: line {line} has {len(row)} fields, the header has {len(header)}"
            )
        for j, k in enumerate(index):
            try:
                values.append(float(row[k]))
            except ValueError:
                raise TrajectoryFileError(
                    f"{path}: line {line}, column {COLUMNS[j]!r}: {short_repr(row[k])} is not a "
                    "number"
                ) from None

    for row in reader:
        line += 1
        if not any(field.strip() for field in row):
            blank = blank or (row, line)
            continue
        if blank is not None:  # a blank row inside the data: refused as that row
            parse(*blank)
        if len(values) >= MAX_ROWS * len(COLUMNS):
            raise TrajectoryFileError(
                f"{path}: more than the limit of {MAX_ROWS} samples (line {line})"
            )
        parse(row, line)
    return np.frombuffer(values, dtype=float).reshape(-1, len(COLUMNS)).copy(), header_line


def read_csv(path: str | Path) -> GaitTable:
    """Read and validate a gait CSV.

    Columns may come in any order and extra columns are ignored; every column of
    :data:`COLUMNS` must be present exactly once.

    Args:
        path: The CSV file.

    Returns:
        The :class:`GaitTable`.

    Raises:
        TrajectoryFileError: Missing, unreadable, binary, non-UTF-8 or oversized file, a field
            longer than the csv module's limit, missing or duplicated column (named), a row with
            the wrong number of fields, a value that is not a finite number (naming row and
            column), no data rows or more than :data:`MAX_ROWS`, time not strictly increasing or
            spanning more than :data:`MAX_TIME_SPAN_S`.
    """
    path = Path(path)
    if not path.is_file():
        raise TrajectoryFileError(f"gait CSV {path} does not exist or is not a file")
    try:
        size = path.stat().st_size
        with path.open("rb") as raw:
            head = raw.read(8192)
    except OSError as exc:
        raise TrajectoryFileError(f"cannot read gait CSV {path}: {exc.strerror or exc}") from exc
    if size > MAX_CSV_BYTES:
        raise TrajectoryFileError(
            f"gait CSV {path} has {size} bytes, more than the limit of {MAX_CSV_BYTES}"
        )
    if b"\0" in head:
        raise TrajectoryFileError(
            f"gait CSV {path} is binary, not text (NUL byte at offset {head.index(0)})"
        )
    reader = None
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:
            reader = csv.reader(handle)
            table, header_line = _parse_rows(path, reader)
    except TrajectoryFileError:
        raise
    except UnicodeDecodeError as exc:
        line = reader.line_num + 1 if reader is not None else 1
        raise TrajectoryFileError(
            f"gait CSV {path} is not UTF-8 text (byte 0x{exc.object[exc.start]:02x} near line "
            f"{line})"
        ) from None
    except csv.Error as exc:
        line = reader.line_num if reader is not None else 1
        raise TrajectoryFileError(f"{path}: line {line}: {exc}") from None
    except OSError as exc:
        raise TrajectoryFileError(f"cannot read gait CSV {path}: {exc.strerror or exc}") from exc
    # data row i sits on file line header_line + 1 + i
    _check_table(table, str(path), lambda i: f"line {header_line + 1 + i}")
    arrays = {"t": table[:, 0].copy()}
    col = 1
    for group in COLUMN_GROUPS:
        arrays[group] = table[:, col : col + 3].copy()
        col += 3
    return GaitTable(**arrays)
