"""The walk CSV: a ``# units:`` line first, one unit per column; Ctrl-C (SIGTERM) during a walk
writes the CSV and the figure of the walk up to then, its first line saying so, and exits 130
(143) with one line on stderr.

The signal is sent to the real command once its progress bar is drawn on a pseudo-terminal: the
walk has stepped for a second by then.
"""

from __future__ import annotations

import dataclasses
import re
import signal

import numpy as np
import pytest
from helpers import pty_run

from leg_pin.analysis.walk.report import csv_text, write_walk_csv
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import RECORD_HZ, HydraulicWalk, WalkSpec, simulate_walk

#: Seconds allowed for the walk to draw its bar, and then to end after the signal [s].
TIMEOUT_S = 120.0
#: The units the CSV gives the columns of each kind (by name, or the prefix of their names).
UNITS = {
    "t": "s",
    "trunk_x": "m",
    "trunk_roll": "rad",
    "trunk_vz": "m/s",
    "trunk_wy": "rad/s",
    "foot_rh_z": "m",
    "contact_lf_fz": "N",
    "stance_lh": "1",
    "length_rf_swing": "m",
    "rate_lf_upper": "m/s",
    "tau_rh_lower": "N",
    "power_lf_upper": "W",
    "p_cap_lf_upper": "Pa",
    "p_ann_rh_swing": "Pa",
    "valve_lh_lower": "1",
    "q_supply_rf_upper": "m^3/s",
    "force_lf_swing": "N",
}


def test_the_walk_csv_opens_with_one_unit_per_column_hydraulic_columns_too(tmp_path):
    spec = WalkSpec(TrotSpec("straight", 0.3, 0.15, 1.0, height_m=0.8), 0.01, model="fast")
    walk = simulate_walk(spec)
    n = walk.t.size
    zeros = np.zeros((n, 4, 3))
    hydraulic = dataclasses.replace(  # the record of a hydraulic walk, its columns appended
        walk, hydraulics=HydraulicWalk(np.zeros((n, 2, 4, 3)), zeros, zeros, zeros, None)
    )
    for result in (walk, hydraulic):
        path = write_walk_csv(result, tmp_path / "walk.csv")
        lines = path.read_text().splitlines()
        assert lines[0].startswith("# units: ") and lines[1:] == csv_text(result).splitlines()
        units, header = lines[0][len("# units: ") :].split(","), lines[1].split(",")
        assert len(units) == len(header)
        given = dict(zip(header, units, strict=True))
        assert {name: given[name] for name in UNITS if name in given} == {
            name: unit for name, unit in UNITS.items() if name in given
        }
        table = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)
        assert table.shape == (n, len(header))
    assert "p_cap_lf_upper" in given  # the hydraulic columns were checked


def _interrupt_walk(argv: list[str], cwd, signum: int) -> tuple[int, str, str]:
    """Run ``python -m leg_pin walk ARGV``, stderr a pseudo-terminal, and send ``signum`` once its
    bar is drawn. Returns (exit code, stdout, what the terminal shows)."""

    def signal_once_drawn(drawn: bytes, popen) -> bool:
        if re.search(rb"walk: +\d+%", drawn):
            popen.send_signal(signum)
            return True
        return False

    code, out, drawn, sent = pty_run(["walk", *argv], cwd, 2 * TIMEOUT_S, signal_once_drawn)
    assert sent, f"the walk never drew its bar (exit {code}): {drawn!r}"
    return code, out, drawn


@pytest.mark.parametrize(
    ("signum", "by", "word"),
    [(signal.SIGINT, "Ctrl-C", "interrupted"), (signal.SIGTERM, "SIGTERM", "terminated")],
    ids=["sigint", "sigterm"],
)
def test_a_stopped_walk_writes_its_csv_and_figure_up_to_then(signum, by, word, tmp_path):
    table, figure = tmp_path / "walk.csv", tmp_path / "walk.png"
    argv = ["--model", "fast", "--duration", "30", "--csv", str(table), "--figure", str(figure)]
    code, out, drawn = _interrupt_walk(argv, tmp_path, signum)
    assert code == 128 + signum, drawn
    # one line after the bar's: where the walk stopped, out of its 2 s + 30 s
    last = drawn.rstrip("\r\n").split("\r\n")[-1]
    stop = re.fullmatch(
        rf"leg-pin walk: {word} at t = ([\d.]+) s of 32 s: wrote the walk up to then", last
    )
    assert stop, drawn
    at_s = float(stop.group(1))
    assert out.splitlines() == [f"wrote {table}", f"wrote {figure}"]  # no report: no whole walk
    lines = table.read_text().splitlines()
    assert lines[0] == (
        f"# interrupted at t = {at_s:.3f} s ({by}): the walk stopped before its end"
    )
    assert lines[1].startswith("# units: s,m,m,m,rad,") and lines[2].startswith("t,trunk_x,")
    t = np.loadtxt(table, delimiter=",", skiprows=3, ndmin=2)[:, 0]
    # every sample up to the stop, none after: 200 Hz from t = 0 to within a sample of it
    assert np.allclose(t, np.arange(t.size) / RECORD_HZ, atol=1e-9, rtol=0.0)
    assert 0.0 <= at_s - t[-1] <= 1.0 / RECORD_HZ + 1e-9 and at_s < 32.0
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["walk.csv", "walk.png"]  # no temp file
