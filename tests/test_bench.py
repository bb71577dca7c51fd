"""The benchmark's arithmetic, checked against clocks with known ticks, its crosscheck job, the
design figures (a small fake measure) and the MuJoCo simulation hook (a fake model registered as
"mujoco").

Timings of the machine are never asserted: the clocks are injected, so every reported figure
(samples/s, us per sample, ratios, the CPU time of the best wall-clock run) has a known value.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from helpers import assert_close

from leg_pin import bench
from leg_pin.dynamics import hand, registry
from leg_pin.errors import DesignError
from leg_pin.motion.gait import GaitSpec, gait_trajectory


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


#: Wall and CPU durations [s] of the three timed jobs, three repeats each, in the order run() times
#: them.
WALL = {
    "hand": [0.004, 0.002, 0.003],
    "pinocchio": [0.050, 0.040, 0.060],
    "rnea": [0.010, 0.020, 0.008],
}
CPU = {
    "hand": [0.0041, 0.0019, 0.0001],
    "pinocchio": [0.030, 0.036, 0.001],
    "rnea": [0.002, 0.001, 0.009],
}
SAMPLES = 51


@pytest.fixture(scope="module")
def measured():
    wall = TickClock([d for job in ("hand", "pinocchio", "rnea") for d in WALL[job]])
    cpu = TickClock([d for job in ("hand", "pinocchio", "rnea") for d in CPU[job]])
    m = bench.run(
        SAMPLES,
        repeats=3,
        crosscheck=False,
        design=False,
        simulate=False,
        clock=wall,
        cpu_clock=cpu,
    )
    assert wall.durations == [] and cpu.durations == [], "every job timed exactly `repeats` times"
    return m


def test_figures_come_from_the_fastest_wall_clock_repeat(measured):
    # fastest wall repeats: hand 2 ms (2nd), Pinocchio 40 ms (2nd), rnea 8 ms (3rd); CPU of those
    # same repeats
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
    assert (
        "25,500 samples/s" in report and "(39.22 us/sample; target >= 200,000 samples/s)" in report
    )
    assert "1,275 samples/s" in report and "(784.31 us/sample)" in report
    assert "156.86 us        (CPU 176.47 us)" in report
    assert "5.00 x         (CPU 4.00 x; target <= 3 x)" in report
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
    m = bench.run(21, repeats=1, crosscheck=True, design=False, simulate=False)
    assert "crosscheck_error" not in m, m.get("crosscheck_error")
    assert m["crosscheck_s"] > 0
    assert (
        len(written) == 1
        and "fig4_cylinder_forces.png" in written[0]
        and "straight_hand.csv" in written[0]
    )
    assert list(tmp_path.iterdir()) == []  # nothing written into the current directory
    argv = bench.crosscheck_command("OUT")
    assert argv[0] == sys.executable and argv[-2:] == ["--out", "OUT"]
    assert "crosscheck command end to end" in bench.format_report(m)


def test_a_crosscheck_job_that_cannot_run_is_reported(monkeypatch):
    failing = [
        sys.executable,
        "-c",
        "import sys; sys.exit('leg-pin crosscheck: error: no model files here')",
    ]
    monkeypatch.setattr(bench, "crosscheck_command", lambda out_dir: failing)
    m = bench.run(21, repeats=1, crosscheck=True, design=False, simulate=False)
    assert "crosscheck_s" not in m
    assert "exit code 1: leg-pin crosscheck: error: no model files here" in m["crosscheck_error"]
    assert (
        "crosscheck command end to end    not measured: crosscheck job did not run"
        in bench.format_report(m)
    )


#: What a design measure returns (the keys of leg_pin.design.bench.measure_design_benchmark), round
#: values.
DESIGN = {
    "design_batch": 400.0,
    "design_evals_per_s": 250.0,
    "design_batch_1_worker_s": 1.6,
    "design_batch_2_workers_s": 1.0,
    "design_scaling_2_workers": 1.6,
    "design_batch_1_worker_cpu_s": 1.5,
    "design_batch_2_workers_busiest_cpu_s": 0.8,
    "design_scaling_2_workers_cpu": 1.875,
    "design_pool_start_s": 0.5,
    "design_optimise_1_worker_s": 2.4,
    "design_optimise_2_workers_s": 1.5,
    "design_optimise_scaling_2_workers": 1.6,
    "design_optimise_scaling_2_workers_cpu": 1.75,
    "design_budget_small": 120.0,
    "design_budget_small_s": 0.6,
    "design_budget_large": 480.0,
    "design_budget_large_s": 2.4,
    "design_budget_cost_ratio": 1.0,
    "design_load_avg_1min": 2.5,
}


def _three_jobs_clocks(extra_wall=(), extra_cpu=()):
    wall = TickClock(
        [d for job in ("hand", "pinocchio", "rnea") for d in WALL[job]] + list(extra_wall)
    )
    cpu = TickClock(
        [d for job in ("hand", "pinocchio", "rnea") for d in CPU[job]] + list(extra_cpu)
    )
    return wall, cpu


def test_design_figures_join_the_run_and_the_report():
    calls = []

    def fake_measure():
        calls.append(1)
        return dict(DESIGN)

    wall, cpu = _three_jobs_clocks()
    m = bench.run(
        SAMPLES,
        repeats=3,
        crosscheck=False,
        simulate=False,
        design_measure=fake_measure,
        clock=wall,
        cpu_clock=cpu,
    )
    assert calls == [1] and wall.durations == []
    assert {k: m[k] for k in DESIGN} == DESIGN and "design_error" not in m
    report = bench.format_report(m)
    assert "batches of 400 designs (load average 2.50 on this machine)" in report
    assert "250 designs/s   (target >= 100 per core)" in report
    assert "1.60 x         (CPU 1.88 x; target >= 1.7 x)" in report
    assert "NSGA-II run, 2 workers / 1               1.60 x" in report
    assert "1.60 x         (CPU 1.75 x; budget 480: 2.40 s vs 1.50 s)" in report
    assert (
        "1.00 x         (budget 480: 2.40 s over budget 120: 0.60 s, per evaluation; linear: 1)"
        in report
    )
    assert "design pool start (2 workers)            0.50 s" in report


def test_a_design_benchmark_that_cannot_run_is_reported():
    def failing():
        raise DesignError("only 1 of 2 design workers started within 120 s")

    wall, cpu = _three_jobs_clocks()
    m = bench.run(
        SAMPLES,
        repeats=3,
        crosscheck=False,
        simulate=False,
        design_measure=failing,
        clock=wall,
        cpu_clock=cpu,
    )
    assert not any(k.startswith("design_") and k != "design_error" for k in m)
    assert (
        m["design_error"]
        == "design benchmark did not run: only 1 of 2 design workers started within 120 s"
    )
    assert (
        "design optimisation              not measured: design benchmark did not run"
        in bench.format_report(m)
    )


def test_design_can_be_skipped():
    wall, cpu = _three_jobs_clocks()
    m = bench.run(
        SAMPLES,
        repeats=3,
        crosscheck=False,
        simulate=False,
        design=False,
        clock=wall,
        cpu_clock=cpu,
    )
    assert not any(k.startswith("design") for k in m) and "design" not in bench.format_report(m)


class FakeSimulation:
    """A "mujoco" stand-in: the hand model's answer, recording the instants it was given."""

    name = "mujoco"

    def __init__(self, params=None):
        self.params = params
        self.instants = []

    def inverse_dynamics(self, p, v, a, f_ground=None, *, t=None):
        self.instants.append(t)
        return hand.HandModel(self.params).inverse_dynamics(p, v, a, f_ground)


def test_simulation_of_the_validation_gait_is_timed_when_mujoco_is_registered(monkeypatch):
    built = []

    def factory(params):
        built.append(FakeSimulation(params))
        return built[-1]

    monkeypatch.setattr(registry, "_FACTORIES", {**registry._FACTORIES, "mujoco": factory})
    # repeats 3 -> best of max(1, 3 // 3) = 1 simulation run, timed after the three model jobs
    wall, cpu = _three_jobs_clocks(extra_wall=[0.75], extra_cpu=[0.70])
    m = bench.run(SAMPLES, repeats=3, crosscheck=False, design=False, clock=wall, cpu_clock=cpu)
    assert wall.durations == [] and cpu.durations == []
    assert_close(m["simulate_validation_s"], 0.75, rtol=1e-12, what="simulation wall time")
    assert_close(m["simulate_validation_cpu_s"], 0.70, rtol=1e-12, what="simulation CPU time")
    assert len(built) == 1 and len(built[0].instants) == 1
    assert_close(
        built[0].instants[0], gait_trajectory(GaitSpec(), SAMPLES).t, atol=0.0, what="instants t"
    )
    assert (
        "MuJoCo simulation, validation gait       0.750 s         (CPU 0.700 s)"
        in bench.format_report(m)
    )


def test_simulation_without_mujoco_is_reported_not_measured(monkeypatch):
    factories = {k: v for k, v in registry._FACTORIES.items() if k != "mujoco"}
    monkeypatch.setattr(registry, "_FACTORIES", factories)
    wall, cpu = _three_jobs_clocks()
    m = bench.run(SAMPLES, repeats=3, crosscheck=False, design=False, clock=wall, cpu_clock=cpu)
    assert "simulate_validation_s" not in m
    assert (
        m["simulate_validation_error"]
        == "no 'mujoco' dynamics model is registered (available: hand, pinocchio)"
    )
    report = bench.format_report(m)
    assert (
        "MuJoCo simulation, validation gait not measured: no 'mujoco' dynamics model is registered"
        in report
    )


def test_walk_figures_are_the_walk_measures_and_reported(monkeypatch):
    calls = []

    def fake_walk(repeats, clock, cpu_clock):
        calls.append(repeats)
        return {
            "walk_control_step_us": 612.5,
            "walk_control_step_cpu_us": 600.0,
            "walk_10s_s": 31.0,
            "walk_10s_cpu_s": 30.5,
            "walk_10s_control_us": 700.0,
        }

    wall, cpu = _three_jobs_clocks()
    m = bench.run(
        SAMPLES,
        repeats=3,
        crosscheck=False,
        design=False,
        simulate=False,
        walk=True,
        walk_measure=fake_walk,
        clock=wall,
        cpu_clock=cpu,
    )
    assert calls == [3] and m["walk_10s_s"] == 31.0
    report = bench.format_report(m)
    assert (
        "walk: one control step                  612.5 us        (CPU 600.0 us; target <= 250 us)"
        in report
    )
    assert "walk: 10 s of walking simulated          31.0 s" in report


def test_a_walk_benchmark_that_cannot_run_is_reported():
    def failing(repeats, clock, cpu_clock):
        raise DesignError("no MuJoCo here")

    m = bench.run(
        21,
        repeats=1,
        crosscheck=False,
        design=False,
        simulate=False,
        walk=True,
        walk_measure=failing,
    )
    assert m["walk_error"] == "walk benchmark did not run: no MuJoCo here"
    assert "walk: not measured: walk benchmark did not run: no MuJoCo here" in bench.format_report(
        m
    )


def test_the_crosscheck_job_runs_with_pythons_bytecode_cache(monkeypatch):
    """A machine's PYTHONDONTWRITEBYTECODE is not the job's: an installed copy reads its cache."""
    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    monkeypatch.setenv("LEG_PIN_BENCH_PROBE", "kept")
    env = bench.job_environment()
    assert "PYTHONDONTWRITEBYTECODE" not in env and env["LEG_PIN_BENCH_PROBE"] == "kept"
