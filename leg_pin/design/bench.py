"""Design optimisation benchmarks, measured side by side in one run (never asserted by tests).

* ``design_evals_per_s``: evaluations per second of :func:`~leg_pin.design.evaluate.evaluate_design`
  in one process (one worker), the full default gait set, on a uniform random batch of designs;
* ``design_scaling_2_workers``: wall time of the same batch on one worker over its wall time on a
  two-worker local process pool (pool started and warmed up before timing). The two are timed in
  alternation, ``repeats`` times each, and the best of each is kept, so a change of the machine's
  load during the run falls on both;
* ``design_scaling_2_workers_cpu``: the same ratio from CPU times: the one-worker CPU time over the
  CPU time of the busier pool worker. It is what the split of the work allows when each worker has
  a core of its own (it leaves out the round trips and the waits), so on a shared machine it is the
  figure to compare with the wall-clock one: a large gap means the cores were busy with other work;
* ``design_optimise_scaling_2_workers``: a whole seeded NSGA-II run of the larger budget on one
  worker (``design_optimise_1_worker_s``) over the same run on a started two-worker pool
  (``design_optimise_2_workers_s``): the batch ratio with the optimiser's own
  serial part (ask and tell, about 4 ms per generation) and one batch per generation;
  ``design_optimise_scaling_2_workers_cpu`` is its critical-path CPU form: the one-worker run's CPU
  time over (this process's CPU time during the pool run + the sum over generations of the busier
  worker's CPU time), the wall ratio a machine with a free core per process would show;
* ``design_pool_start_s``: starting and warming a two-worker pool (kept out of the other timings);
* ``design_budget_small_s`` / ``design_budget_large_s``: a whole seeded NSGA-II run in one process
  of ``design_budget_small`` / ``design_budget_large`` evaluations, and ``design_budget_cost_ratio``
  = (time per evaluation at the larger budget) / (at the smaller): 1 for a cost linear in the
  budget;
* ``design_load_avg_1min``: the machine's one-minute load average at the end (``os.getloadavg``;
  above the core count, other work competed for the cores).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable

import numpy as np

from ..errors import DesignError
from .backends import LocalBackend
from .evaluate import DesignEvaluation, evaluate_design
from .nsga2 import optimise
from .problem import DesignProblem, load_problem


def _batch(problem: DesignProblem, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return problem.lower + rng.random((n, len(problem.variables))) * (problem.upper - problem.lower)


def _timed(fn: Callable[[], object]) -> tuple[float, float]:
    """Wall time [s] of one call of ``fn`` and the CPU time [s] of this thread during it."""
    w0, c0 = time.perf_counter(), time.thread_time()
    fn()
    return time.perf_counter() - w0, time.thread_time() - c0


class _CriticalPath:
    """A back-end wrapper adding up, per batch, the CPU time of the busier worker [s]."""

    def __init__(self, backend: LocalBackend) -> None:
        self.backend = backend
        self.description = backend.description
        self.busiest_cpu_s = 0.0

    def map(
        self, problem: DesignProblem, xs: np.ndarray, progress: Callable[[int], None] | None = None
    ) -> list[DesignEvaluation]:
        """Evaluate ``xs`` on the wrapped back-end.

        Adds the busier worker's CPU time of the batch [s].

        Args:
            problem: The design problem.
            xs: Design vectors, (n, n_var).
            progress: Called with the number of designs done.
        """
        out = self.backend.map(problem, xs, progress)
        self.busiest_cpu_s += max(self.backend.last_worker_cpu_s.values(), default=0.0)
        return out


def _optimise_cpu(
    problem: DesignProblem, budget: int, backend: LocalBackend
) -> tuple[float, float]:
    """Wall time [s] and critical-path CPU time [s] of one seeded NSGA-II run on ``backend``."""
    path = _CriticalPath(backend)
    wall, main_cpu = _timed(lambda: optimise(problem, budget, seed=0, backend=path, progress=False))  # type: ignore[arg-type]
    return wall, main_cpu if backend.workers == 1 else main_cpu + path.busiest_cpu_s


def measure_design_benchmark(
    designs: int = 400,
    budgets: tuple[int, int] = (120, 480),
    repeats: int = 3,
    problem: DesignProblem | None = None,
) -> dict[str, float]:
    """Measure every design benchmark once, side by side.

    Args:
        designs: Designs per timed batch, >= 2.
        budgets: Two optimisation budgets (evaluations) for the linear-cost check, smaller first.
        repeats: Repeats per timing, >= 1 (the best is kept).
        problem: The design problem (default: the packaged one).

    Returns:
        A flat dict: rates per second, wall and CPU times [s], the ratios and the load average.
    """
    if designs < 2 or repeats < 1 or not 1 <= budgets[0] < budgets[1]:
        raise DesignError(
            "design benchmark needs designs >= 2, repeats >= 1 and budgets 1 <= small < large; "
            f"got designs {designs}, repeats {repeats}, budgets {budgets}"
        )
    problem = problem or load_problem()
    xs = _batch(problem, designs, 0)
    evaluate_design(problem, xs[0])  # warm-up (imports, template cache)
    small, large = budgets

    serial = LocalBackend(1)
    pool = LocalBackend(2)
    one = two = one_cpu = two_cpu = opt_one = opt_two = opt_one_cpu = opt_two_cpu = float("inf")
    try:
        start_s, _ = _timed(lambda: pool.start(problem))
        for _ in range(repeats):  # alternate, so that a change of load falls on both
            wall, _ = _timed(lambda: serial.map(problem, xs))
            if wall < one:
                one, one_cpu = wall, sum(serial.last_worker_cpu_s.values())
            wall, _ = _timed(lambda: pool.map(problem, xs))
            if wall < two:
                two, two_cpu = wall, max(pool.last_worker_cpu_s.values())
        for _ in range(repeats):
            wall, cpu = _optimise_cpu(problem, large, serial)
            if wall < opt_one:
                opt_one, opt_one_cpu = wall, cpu
            wall, cpu = _optimise_cpu(problem, large, pool)
            if wall < opt_two:
                opt_two, opt_two_cpu = wall, cpu
    finally:
        pool.close()
    out = {
        "design_batch": float(designs),
        "design_evals_per_s": designs / one,
        "design_batch_1_worker_s": one,
        "design_batch_2_workers_s": two,
        "design_scaling_2_workers": one / two,
        "design_batch_1_worker_cpu_s": one_cpu,
        "design_batch_2_workers_busiest_cpu_s": two_cpu,
        "design_scaling_2_workers_cpu": one_cpu / two_cpu,
        "design_pool_start_s": start_s,
        "design_optimise_1_worker_s": opt_one,
        "design_optimise_2_workers_s": opt_two,
        "design_optimise_scaling_2_workers": opt_one / opt_two,
        "design_optimise_scaling_2_workers_cpu": opt_one_cpu / opt_two_cpu,
    }
    t_small = min(
        _timed(lambda: optimise(problem, small, seed=0, progress=False))[0] for _ in range(repeats)
    )
    out["design_budget_small"] = float(small)
    out["design_budget_small_s"] = t_small
    out["design_budget_large"] = float(large)
    out["design_budget_large_s"] = opt_one  # the one-worker run above: same call, same budget
    out["design_budget_cost_ratio"] = (opt_one / large) / (t_small / small)
    out["design_load_avg_1min"] = os.getloadavg()[0]
    return out


if __name__ == "__main__":  # pragma: no cover - manual run
    import json

    print(json.dumps(measure_design_benchmark(), indent=2))
