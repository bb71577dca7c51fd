"""The design benchmarks' figures: their arithmetic on a tiny run (the timings themselves are never
asserted)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.design import bench as design_bench
from leg_pin.errors import DesignError


def test_design_benchmark_figures_are_consistent(problem):
    """The figures' arithmetic on a tiny run (the timings themselves are never asserted)."""
    m = design_bench.measure_design_benchmark(
        designs=6, budgets=(6, 12), repeats=1, problem=problem
    )
    assert all(isinstance(v, float) and math.isfinite(v) and v > 0 for v in m.values()), m
    assert_close(
        m["design_evals_per_s"], 6 / m["design_batch_1_worker_s"], rtol=1e-12, what="evaluations/s"
    )
    assert_close(
        m["design_scaling_2_workers"],
        m["design_batch_1_worker_s"] / m["design_batch_2_workers_s"],
        rtol=1e-12,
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
        m["design_budget_cost_ratio"],
        (m["design_budget_large_s"] / 12) / (m["design_budget_small_s"] / 6),
        rtol=1e-12,
    )
    for bad in ({"designs": 1}, {"repeats": 0}, {"budgets": (12, 6)}):
        with pytest.raises(DesignError, match="design benchmark needs"):
            design_bench.measure_design_benchmark(problem=problem, **bad)


def test_the_benchmark_batch_is_seeded_and_inside_the_bounds(problem):
    a, b = design_bench._batch(problem, 50, 9), design_bench._batch(problem, 50, 9)
    assert np.array_equal(a, b) and a.shape == (50, len(problem.variables))
    assert (a >= problem.lower).all() and (a <= problem.upper).all()
    assert not np.array_equal(a, design_bench._batch(problem, 50, 10))


def test_timed_measures_wall_and_thread_cpu():
    wall, cpu = design_bench._timed(lambda: sum(i * i for i in range(20000)))
    assert wall > 0.0 and cpu >= 0.0 and math.isfinite(wall + cpu)
