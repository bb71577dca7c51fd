"""Benchmarks of the design optimisation, measured side by side in one run (never asserted by tests).

* ``design_evals_per_s``: evaluations per second of :func:`~leg_pin.analysis.design.evaluate.evaluate_design`
  in one process (one worker), the full default gait set, on a Latin-hypercube batch of designs;
* ``design_scaling_2_workers``: wall time of the same batch on one worker over its wall time on a
  two-worker local process pool (pool started and warmed up before timing);
* ``design_budget_<N>_s`` for two budgets: a whole seeded NSGA-II run in one process, and
  ``design_budget_cost_ratio`` = (time per evaluation at the larger budget) / (at the smaller): 1 for a
  cost linear in the budget.
"""

from __future__ import annotations

import time

import numpy as np

from .backends import LocalBackend
from .evaluate import evaluate_design
from .optimise import optimise
from .problem import DesignProblem, load_problem


def _batch(problem: DesignProblem, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return problem.lower + rng.random((n, len(problem.variables))) * (problem.upper - problem.lower)


def measure(
    designs: int = 400, budgets: tuple[int, int] = (120, 480), repeats: int = 3, problem: DesignProblem | None = None
) -> dict[str, float]:
    """Measure every design benchmark once, side by side.

    Args:
        designs: Designs per timed batch.
        budgets: Two optimisation budgets (evaluations) for the linear-cost check.
        repeats: Repeats per timing (the best is kept).
        problem: The design problem (default: the packaged one).

    Returns:
        A flat dict: rates per second, wall times [s] and the ratios.
    """
    problem = problem or load_problem()
    xs = _batch(problem, designs, 0)
    evaluate_design(problem, xs[0])  # warm-up (imports, template cache)

    def best(fn) -> float:
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
        return min(times)

    serial = LocalBackend(1)
    one = best(lambda: serial.map(problem, xs))
    pool = LocalBackend(2)
    try:
        pool.map(problem, xs[:8])  # start and warm the workers
        two = best(lambda: pool.map(problem, xs))
    finally:
        pool.close()
    out = {
        "design_batch": float(designs),
        "design_evals_per_s": designs / one,
        "design_batch_1_worker_s": one,
        "design_batch_2_workers_s": two,
        "design_scaling_2_workers": one / two,
    }
    small, large = budgets
    t_small = best(lambda: optimise(problem, small, seed=0, progress=False))
    t_large = best(lambda: optimise(problem, large, seed=0, progress=False))
    out[f"design_budget_{small}_s"] = t_small
    out[f"design_budget_{large}_s"] = t_large
    out["design_budget_cost_ratio"] = (t_large / large) / (t_small / small)
    return out


if __name__ == "__main__":  # pragma: no cover - manual run
    import json

    print(json.dumps(measure(), indent=2))
