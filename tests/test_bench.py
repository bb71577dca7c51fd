"""The benchmark's arithmetic, checked against clocks with known ticks, and its crosscheck job.

Timings of the machine are never asserted: the clocks are injected, so every reported figure
(samples/s, us per sample, ratios, the CPU time of the best wall-clock run) has a known value.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from helpers import assert_close

from leg_pin import bench


class TickClock:
    """A clock whose consecutive start/stop readings are ``durations[k]`` apart (in call order)."""

    def __init__(self, durations: list[float], start_s: float = 0.0) -> None:
        self.durations = list(durations)
        self.now_s = start_s
        self._running = False

    def __call__(self) -> float:
        if self._running:
            self.now_s += self.durations.pop(0)
        self._running = not self._running
        return self.now_s


#: Wall and CPU durations [s] of the three timed jobs, three repeats each, in the order run() times them.
WALL = {"hand": [0.004, 0.002, 0.003], "pinocchio": [0.050, 0.040, 0.060], "rnea": [0.010, 0.020, 0.008]}
CPU = {"hand": [0.0041, 0.0019, 0.0001], "pinocchio": [0.030, 0.036, 0.001], "rnea": [0.002, 0.001, 0.009]}
SAMPLES = 51


@pytest.fixture(scope="module")
def measured():
    wall = TickClock([d for job in ("hand", "pinocchio", "rnea") for d in WALL[job]])
    cpu = TickClock([d for job in ("hand", "pinocchio", "rnea") for d in CPU[job]])
    m = bench.run(SAMPLES, repeats=3, crosscheck=False, clock=wall, cpu_clock=cpu)
    assert wall.durations == [] and cpu.durations == [], "every job timed exactly `repeats` times"
    return m


def test_figures_come_from_the_fastest_wall_clock_repeat(measured):
    # fastest wall repeats: hand 2 ms (2nd), Pinocchio 40 ms (2nd), rnea 8 ms (3rd); CPU of those same repeats
    expected = {
        "samples": 51.0,
        "hand_s": 0.002,
        "hand_cpu_s": 0.0019,
        "hand_samples_per_s": 25_500.0,
        "pinocchio_s": 0.040,
        "pinocchio_cpu_s": 0.036,
        "pinocchio_samples_per_s": 1275.0,
        "pinocchio_us_per_sample": 40_000.0 / 51,
        "rnea_us": 8000.0 / 51,
        "rnea_cpu_us": 9000.0 / 51,
        "pinocchio_over_rnea": 5.0,
        "pinocchio_over_rnea_cpu": 4.0,
        "hand_over_pinocchio_speedup": 20.0,
    }
    assert set(measured) == set(expected)
    for key, value in expected.items():  # differences of a running sum < 0.2 s: rounding ~1e-17 s
        assert_close(measured[key], value, rtol=1e-12, what=key)


def test_report_prints_the_figures(measured):
    report = bench.format_report(measured)
    assert "51 samples per call" in report
    assert "25,500 samples/s" in report and "(39.22 us/sample; target >= 200,000 samples/s)" in report
    assert "1,275 samples/s" in report and "(784.31 us/sample)" in report
    assert "156.86 us        (CPU 176.47 us)" in report
    assert "5.00 x         (CPU 4.00 x; target <= 5 x)" in report
    assert "20.0 x" in report
    assert "crosscheck" not in report  # not asked for, not reported


@pytest.mark.slow
def test_crosscheck_job_runs_the_command_into_a_temporary_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    written: list[list[str]] = []
    real_job = bench._run_job

    def job_and_listing(argv):
        real_job(argv)
        written.append(sorted(p.name for p in Path(argv[-1]).iterdir()))

    monkeypatch.setattr(bench, "_run_job", job_and_listing)
    m = bench.run(21, repeats=1, crosscheck=True)
    assert "crosscheck_error" not in m, m.get("crosscheck_error")
    assert m["crosscheck_s"] > 0
    assert len(written) == 1 and "fig4_cylinder_forces.png" in written[0] and "straight_hand.csv" in written[0]
    assert list(tmp_path.iterdir()) == []  # nothing written into the current directory
    argv = bench.crosscheck_command("OUT")
    assert argv[0] == sys.executable and argv[-2:] == ["--out", "OUT"]
    assert "crosscheck command end to end" in bench.format_report(m)


def test_a_crosscheck_job_that_cannot_run_is_reported(monkeypatch):
    failing = [sys.executable, "-c", "import sys; sys.exit('leg-pin crosscheck: error: no model files here')"]
    monkeypatch.setattr(bench, "crosscheck_command", lambda out_dir: failing)
    m = bench.run(21, repeats=1, crosscheck=True)
    assert "crosscheck_s" not in m
    assert "exit code 1: leg-pin crosscheck: error: no model files here" in m["crosscheck_error"]
    assert "crosscheck command end to end    not measured: crosscheck job did not run" in bench.format_report(m)
