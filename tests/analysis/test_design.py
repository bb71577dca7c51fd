"""Design optimisation: the problem, the pure evaluation, NSGA-II on every back-end, outputs, bad input."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from helpers import REPO, assert_close
from hypothesis import given, settings
from hypothesis import strategies as st

from leg_pin.analysis.design import bench as design_bench
from leg_pin.analysis.design.backends import (
    CHUNKS_PER_WORKER,
    BatchInterrupted,
    DaskBackend,
    LocalBackend,
    chunk_bounds,
)
from leg_pin.analysis.design.evaluate import _transmission_sines, evaluate_design, stroke_transmission
from leg_pin.analysis.design.optimise import optimise
from leg_pin.analysis.design.outputs import write_outputs
from leg_pin.analysis.design.problem import (
    CONSTRAINT_NAMES,
    default_problem_dict,
    load_problem,
    problem_from_dict,
)
from leg_pin.cli import main as cli_main
from leg_pin.errors import DesignError
from leg_pin.model.kinematics import forward_kinematics
from leg_pin.model.params import default_parameters, load_parameters, parameters_yaml

#: Budget and seed of the small runs (a few seconds; seed 3 finds feasible designs within 96 evaluations).
BUDGET, SEED = 96, 3


@pytest.fixture(scope="module")
def problem():
    return load_problem()


@pytest.fixture(scope="module")
def small_run(problem):
    return optimise(problem, BUDGET, SEED, progress=False)


def _with(problem, **values):
    x = problem.baseline_x()
    for name, value in values.items():
        x[problem.names.index(name.replace("__", "."))] = value
    return x


def test_paper_design_measures_and_its_lower_dead_point(problem):
    e = evaluate_design(problem, problem.baseline_x())
    # the paper's leg: peak 12.5 kN, 26 % hydraulic margin at the 0.9 m step (measured before the optimiser existed)
    assert_close(e.metrics["peak_force_n"], 12500.0, rtol=0.01, what="paper's peak force")
    assert_close(e.metrics["min_hydraulic_margin"], 0.26, atol=0.01, what="paper's hydraulic margin")
    # l6 - l5 = stroke_min: the lower cylinder's dead point sits on its stroke end (cos mu = -1, G = 1)
    assert_close(stroke_transmission(default_parameters())[1, 0], -1.0, atol=1e-12, what="lower cos mu at stroke_min")
    assert e.violated == ("dead_point_transmission_angle",)
    assert "lower cylinder reaches its dead point at stroke_min" in e.violations[0]
    assert np.isfinite(e.F).all() and np.isfinite(e.G).all()


def test_transmission_angle_is_worst_at_a_stroke_end(params):
    """Law-of-cosines value at the stroke ends = the pose's own sine; inside the stroke it is larger."""
    lim = params.limits
    l2 = np.linspace(lim.stroke_min, lim.stroke_max, 41)
    lengths = np.stack([l2, np.full_like(l2, 0.30), np.full_like(l2, 0.2975)], axis=-1)
    sines = _transmission_sines(forward_kinematics(lengths, params, check=False))[:, 0]
    ends = np.sqrt(1.0 - stroke_transmission(params)[0] ** 2)
    assert_close(sines[[0, -1]], ends, atol=1e-12, what="upper transmission sine at the stroke ends")
    assert sines[1:-1].min() >= ends.min() - 1e-12


def test_gait_outside_the_strokes_is_infeasible_with_its_constraint(problem):
    e = evaluate_design(problem, _with(problem, geometry__gamma_deg=45.0))
    assert e.G[CONSTRAINT_NAMES.index("gait_stroke_margin")] > 0.0
    assert e.metrics["min_stroke_distance_m"] < 0.0  # outside, not merely inside the margin
    assert any(v.startswith("gait_stroke_margin:") and "mm from a stroke end" in v for v in e.violations)
    assert not e.feasible and np.isfinite(e.F).all() and np.isfinite(e.G).all()


def test_dead_point_inside_the_stroke_is_infeasible_with_its_constraint(problem):
    # l6 = 0.36 m, l5 = 0.05 m: l6 - l5 = 0.31 m > stroke_min, the crank cannot reach the short lengths
    e = evaluate_design(problem, _with(problem, geometry__l6_m=0.36))
    assert e.G[CONSTRAINT_NAMES.index("dead_point_transmission_angle")] > 1.0
    assert any("lower cylinder's dead point lies inside its stroke" in v for v in e.violations)
    assert not e.feasible and np.isfinite(e.F).all() and np.isfinite(e.G).all()


def test_parameter_yaml_round_trip(tmp_path, params):
    path = tmp_path / "leg.yaml"
    path.write_text(parameters_yaml(params, header="round trip"))
    assert load_parameters(path) == params


def test_small_budget_pareto_design_beats_the_paper_and_its_yaml_reproduces_it(problem, small_run, tmp_path):
    baseline = evaluate_design(problem, problem.baseline_x())
    front = small_run.pareto()
    assert len(small_run.evaluations) == BUDGET and front
    best = front[0]
    assert best.feasible and (best.G <= 0.0).all()
    assert best.F[0] < baseline.F[0]
    summary = write_outputs(small_run, tmp_path / "out")
    json.dumps(summary)  # JSON-ready (no NaN, no numpy types)
    first = summary["pareto"][0]
    assert first["peak_force_n"] == best.F[0] and summary["evaluations"] == BUDGET
    assert summary["baseline"]["peak_force_n"] == baseline.F[0]
    # load the written YAML back as a base leg: the same design, the same objectives
    loaded = load_parameters(first["params_file"])
    assert loaded == problem.parameters(best.x)
    again = load_problem(base=loaded)
    assert_close(evaluate_design(again, again.baseline_x()).F, best.F, rtol=1e-12, what="objectives from the YAML")
    for checks in summary["crosscheck"].values():
        assert all(c["passed"] and c["max_rel_error"] <= 1e-9 for c in checks)
    out = tmp_path / "out"
    assert (out / "pareto.csv").read_text().count("\n") == len(front) + 1
    assert (out / "front.png").stat().st_size > 0 and "cross-check" in (out / "report.md").read_text().lower()


def _front(run):
    return np.array([e.F for e in run.pareto()]), np.array([e.x for e in run.evaluations])


def test_same_seed_same_front_on_every_backend(problem, small_run):
    f1, x1 = _front(small_run)
    pool = LocalBackend(2)
    try:
        f2, x2 = _front(optimise(problem, BUDGET, SEED, pool, progress=False))
    finally:
        pool.close()
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        f3, x3 = _front(optimise(problem, BUDGET, SEED, DaskBackend(client=client), progress=False))
    assert np.array_equal(x1, x2) and np.array_equal(x1, x3)
    assert np.array_equal(f1, f2) and np.array_equal(f1, f3)


def test_ctrl_c_returns_what_finished(problem):
    xs = np.tile(problem.baseline_x(), (6, 1))
    calls = []

    def progress(n):
        calls.append(n)
        if len(calls) == 3:
            raise KeyboardInterrupt

    with pytest.raises(BatchInterrupted) as info:
        LocalBackend(1).map(problem, xs, progress)
    assert sorted(info.value.finished) == [0, 1, 2]

    class StopsInSecondBatch(LocalBackend):
        def map(self, problem, xs, progress=None):
            if getattr(self, "done", False):
                raise BatchInterrupted({0: evaluate_design(problem, xs[0])})
            self.done = True
            return super().map(problem, xs, progress)

    run = optimise(problem, 48, SEED, StopsInSecondBatch(1), progress=False)
    assert run.interrupted and len(run.evaluations) == problem.pop_size + 1 and run.generations == 1


def test_bad_budget_and_bounds(problem):
    for budget in (0, -3, 2.5):
        with pytest.raises(DesignError, match="budget"):
            optimise(problem, budget)
    raw = default_problem_dict()
    raw["variables"]["geometry.l3_m"] = [0.2, 0.1]
    with pytest.raises(DesignError, match=r"geometry.l3_m: bounds cross: lower = 0.2 must be < upper = 0.1"):
        problem_from_dict(raw)
    raw = default_problem_dict()
    raw["variables"]["nominal_height_m"] = [0.7, 1.2]
    with pytest.raises(DesignError, match="nominal_height"):
        problem_from_dict(raw)


@pytest.mark.parametrize(
    ("address", "message"),
    [
        ("udp://127.0.0.1:8786", "not a Dask address"),
        ("tcp://", "not a Dask address"),
        ("tcp://127.0.0.1:9", "cannot reach"),
    ],
)
def test_bad_scheduler_fails_within_seconds(address, message):
    start = time.perf_counter()
    with pytest.raises(DesignError, match=message):
        DaskBackend(address, timeout_s=2.0)
    assert time.perf_counter() - start < 10.0


def main(argv: list[str]) -> int:
    return cli_main(["design", *argv])


def test_cli_bad_input_is_a_clear_error(tmp_path, capsys):
    assert main(["--budget", "0", "--out", str(tmp_path), "--quiet"]) == 2
    assert "budget = 0 breaks the limit budget >= 1" in capsys.readouterr().err
    assert main(["--scheduler", "nonsense://x:1", "--out", str(tmp_path), "--quiet"]) == 2
    assert "not a Dask address" in capsys.readouterr().err


def test_cli_json(tmp_path, capsys):
    argv = ["--budget", "24", "--seed", "1", "--workers", "1", "--out", str(tmp_path), "--json", "--quiet"]
    assert main([*argv, "--no-virtual-prototype"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["evaluations"] == 24 and "peak_force_n" in summary["baseline"]
    assert all(math.isfinite(p["peak_force_n"]) and p["params_file"] for p in summary["pareto"])


@pytest.mark.slow
def test_chosen_designs_pass_the_virtual_prototype(problem, small_run, tmp_path):
    """Each chosen design's validation and straight gaits through MuJoCo: the report's table and the JSON agree."""
    summary = write_outputs(small_run, tmp_path / "out", virtual_prototype=True)
    rows = summary["virtual_prototype"]
    assert rows and all(len(r) == 2 for r in rows.values())
    for label, checks in rows.items():
        for check in checks:
            # the prototype's servo forces follow the hand model within the paper's ADAMS band
            assert check["meets_targets"], (label, check)
            assert max(check["max_force_difference_n"]) <= 17.0 and check["max_path_error_m"] <= 1e-3
    report = (tmp_path / "out" / "report.md").read_text()
    assert "## The MuJoCo virtual prototype" in report and "| NO |" not in report


@settings(max_examples=300, deadline=None, derandomize=True)
@given(n=st.integers(0, 5000), workers=st.integers(1, 16))
def test_chunks_cover_the_batch_in_falling_sizes(n, workers):
    """Properties of the guided split, not its formula: an exact ordered cover, falling sizes, no chunk over
    a fair share, single designs at the tail, every worker busy, and O(K log n) chunks (K chunks per round)."""
    bounds = chunk_bounds(n, workers)
    assert [i for lo, hi in bounds for i in range(lo, hi)] == list(range(n))  # every design once, in order
    sizes = [hi - lo for lo, hi in bounds]
    assert all(size >= 1 for size in sizes) and sizes == sorted(sizes, reverse=True)
    k = CHUNKS_PER_WORKER * workers
    assert all(size <= math.ceil(n / k) for size in sizes)  # no chunk larger than a 1/K share of the batch
    # The last min(n, K - 1) chunks hold one design each: no worker waits long for a large last chunk.
    tail = min(n, k - 1)
    assert sizes[len(sizes) - tail :] == [1] * tail
    assert len(bounds) >= min(n, workers)  # every worker gets a chunk when there are enough designs
    # Each chunk takes at least 1/K of what is left, so the designs left fall by (1 - 1/K) per chunk down to K.
    assert len(bounds) <= k * math.log(max(n / k, 1.0)) + k + 1


def _same(a, b):
    return all(
        np.array_equal(x.F, y.F) and np.array_equal(x.G, y.G) and x.violations == y.violations
        for x, y in zip(a, b, strict=True)
    )


def test_warm_pool_matches_this_process_and_restarts_for_another_problem(problem):
    xs = design_bench._batch(problem, 12, 5)
    stricter = dataclasses.replace(problem, constraints=dataclasses.replace(problem.constraints, stroke_margin_m=0.020))
    serial = [evaluate_design(problem, x) for x in xs]
    serial_stricter = [evaluate_design(stricter, x) for x in xs]
    stroke = CONSTRAINT_NAMES.index("gait_stroke_margin")
    assert not np.array_equal([e.G[stroke] for e in serial], [e.G[stroke] for e in serial_stricter])
    pool = LocalBackend(2)
    try:
        pool.start(problem)
        assert _same(pool.map(problem, xs), serial)
        assert 1 <= len(pool.last_worker_cpu_s) <= 2 and all(c > 0 for c in pool.last_worker_cpu_s.values())
        # another problem: the workers keep their problem, so the pool must restart with the new one
        assert _same(pool.map(stricter, xs), serial_stricter)
    finally:
        pool.close()


def _run_script(code: str, tmp_path, timeout_s: float = 120.0) -> subprocess.CompletedProcess:
    script = tmp_path / "run_design.py"
    script.write_text(textwrap.dedent(code))
    return subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=timeout_s, cwd=tmp_path
    )


def test_design_script_runs_on_a_two_worker_pool(tmp_path):
    # spawned workers import the main script: scripts/design.py must not run its command then
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "scripts" / "design.py"),
            "--budget",
            "24",
            "--seed",
            "1",
            "--workers",
            "2",
            "--out",
            str(tmp_path / "out"),
            "--json",
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(done.stdout)["evaluations"] == 24


def test_a_worker_that_dies_is_a_design_error(tmp_path):
    # no main guard: each spawned worker re-runs this file while it starts, and dies
    done = _run_script(
        """
        from leg_pin.analysis.design.backends import LocalBackend
        from leg_pin.analysis.design.problem import load_problem

        problem = load_problem()
        LocalBackend(2).map(problem, [problem.baseline_x()] * 4)
        """,
        tmp_path,
    )
    assert done.returncode != 0
    assert "DesignError: a design worker process exited abruptly" in done.stderr
    assert 'needs an `if __name__ == "__main__":` guard' in done.stderr


def test_design_benchmark_figures_are_consistent(problem):
    """The figures' arithmetic on a tiny run (the timings themselves are never asserted)."""
    m = design_bench.measure(designs=6, budgets=(6, 12), repeats=1, problem=problem)
    assert all(isinstance(v, float) and math.isfinite(v) and v > 0 for v in m.values()), m
    assert_close(m["design_evals_per_s"], 6 / m["design_batch_1_worker_s"], rtol=1e-12, what="evaluations/s")
    assert_close(
        m["design_scaling_2_workers"], m["design_batch_1_worker_s"] / m["design_batch_2_workers_s"], rtol=1e-12
    )
    assert_close(
        m["design_scaling_2_workers_cpu"],
        m["design_batch_1_worker_cpu_s"] / m["design_batch_2_workers_busiest_cpu_s"],
        rtol=1e-12,
    )
    assert_close(
        m["design_optimise_scaling_2_workers"],
        m["design_optimise_1_worker_s"] / m["design_optimise_2_workers_s"],
        rtol=1e-12,
    )
    assert (m["design_budget_small"], m["design_budget_large"]) == (6.0, 12.0)
    assert_close(
        m["design_budget_cost_ratio"], (m["design_budget_large_s"] / 12) / (m["design_budget_small_s"] / 6), rtol=1e-12
    )
    for bad in ({"designs": 1}, {"repeats": 0}, {"budgets": (12, 6)}):
        with pytest.raises(DesignError, match="design benchmark needs"):
            design_bench.measure(problem=problem, **bad)


def test_a_silent_listener_or_an_http_server_is_no_scheduler_within_the_timeout():
    import http.server
    import socket
    import threading

    silent = socket.create_server(("127.0.0.1", 0))  # accepts (the kernel's backlog) and never writes
    http_server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    threading.Thread(target=http_server.serve_forever, daemon=True).start()
    try:
        cases = [
            (f"tcp://127.0.0.1:{silent.getsockname()[1]}", "no Dask scheduler answered"),
            (f"tcp://127.0.0.1:{http_server.server_port}", "no Dask scheduler answered"),
            (f"ws://127.0.0.1:{http_server.server_port}", "an HTTP server, not a Dask websocket endpoint"),
        ]
        for address, message in cases:
            start = time.perf_counter()
            with pytest.raises(DesignError, match=message):
                DaskBackend(address, timeout_s=0.3)
            assert time.perf_counter() - start < 2.0  # before: no limit of its own (45 s until killed)
    finally:
        http_server.shutdown()
        http_server.server_close()
        silent.close()


def test_a_real_scheduler_passes_the_handshake_probe():
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None, protocol="tcp://"
    ) as cluster:
        backend = DaskBackend(cluster.scheduler_address, timeout_s=5.0)
        try:
            assert backend.workers == 1 and backend.address == cluster.scheduler_address
        finally:
            backend.close()
