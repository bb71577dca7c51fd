"""Multi-objective optimisation of the leg's design with pymoo's NSGA-II, seeded and reproducible.

The optimiser runs pymoo's ask-and-tell loop: NSGA-II proposes a batch of designs, a back-end
(:mod:`~leg_pin.design.backends`) evaluates them, the results are told back. Constraints
are handled the pymoo way (constraint domination: a feasible design beats an infeasible one,
infeasible ones are ranked by their total violation).

Reproducibility: pymoo draws every random number from one ``numpy.random.Generator`` seeded by
``seed``; the evaluations are pure and returned in batch order, so the same seed gives the same
designs, the same evaluations and the same Pareto front with any back-end and any number of
workers.

Initial population: Latin hypercube sampling of the bounds (pymoo's ``LHS``, same generator) with
its first member replaced by the paper's design, so the search starts from the published leg as a
designer would (it is infeasible by the transmission-angle constraint alone, which two of its
cylinders break at their shortest: the lower at its dead point, the upper at 10.74 deg; see
:mod:`~leg_pin.design.evaluate`).

Budget: exactly ``budget`` evaluations; the last generation is truncated if the budget is not a
multiple of the population size (pymoo accepts a partial ``tell``). The Pareto set is taken over
every evaluation made (feasible, non-dominated), which with NSGA-II's elitism is also the final
population's front.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import DesignError
from .backends import BatchInterrupted, DaskBackend, LocalBackend
from .evaluate import DesignEvaluation
from .problem import CONSTRAINT_NAMES, DesignProblem


@dataclass(frozen=True)
class DesignRun:
    """The outcome of one optimisation.

    Attributes:
        problem: The design problem.
        seed: The seed.
        budget: The evaluations asked for.
        evaluations: Every evaluation, in the order made.
        generations: Batches told to NSGA-II (the initial population counts as one).
        interrupted: True if Ctrl-C stopped the run early (``evaluations`` is what finished).
        backend: Description of the back-end.
        seconds: Wall time of the optimisation [s].
    """

    problem: DesignProblem
    seed: int
    budget: int
    evaluations: tuple[DesignEvaluation, ...]
    generations: int
    interrupted: bool
    backend: str
    seconds: float

    def pareto_indices(self) -> list[int]:
        """Indices in ``evaluations`` of feasible non-dominated designs, by their objectives.

        Sorted by the first objective (the peak force by default), ties by the next; equal
        objective vectors are kept once (the first evaluated).
        """
        feasible = [i for i, e in enumerate(self.evaluations) if e.feasible]
        if not feasible:
            return []
        F = np.array([self.evaluations[i].F for i in feasible])
        keep = []
        seen: set[tuple[float, ...]] = set()
        for k, i in enumerate(feasible):
            dominated = np.any(np.all(F <= F[k], axis=1) & np.any(F < F[k], axis=1))
            key = tuple(F[k])
            if not dominated and key not in seen:
                seen.add(key)
                keep.append(i)
        return sorted(keep, key=lambda i: tuple(self.evaluations[i].F))

    def pareto(self) -> list[DesignEvaluation]:
        """The feasible non-dominated evaluations, by the first objective (see above)."""
        return [self.evaluations[i] for i in self.pareto_indices()]


#: Most evaluations one run may take (about 5 min on one worker of the development machine).
MAX_BUDGET = 100_000


#: Largest seed (numpy's seeds are 32-bit).
MAX_SEED = 2**32 - 1


def check_budget(budget: Any) -> int:
    """The budget as an int, or :class:`DesignError` naming the value and the limit 1..MAX_BUDGET.

    Args:
        budget: Design evaluations.
    """
    if isinstance(budget, bool) or not isinstance(budget, (int, np.integer)):
        raise DesignError(f"budget must be an integer number of evaluations >= 1, got {budget!r}")
    if budget < 1:
        raise DesignError(f"budget = {budget} breaks the limit budget >= 1 (evaluations)")
    if budget > MAX_BUDGET:
        raise DesignError(
            f"budget = {budget} breaks the limit budget <= {MAX_BUDGET} (evaluations)"
        )
    return int(budget)


def check_seed(seed: Any) -> int:
    """The seed as an int, or :class:`DesignError` naming the value and the limit 0..MAX_SEED.

    Args:
        seed: Seed of the optimiser.
    """
    if (
        isinstance(seed, bool)
        or not isinstance(seed, (int, np.integer))
        or not 0 <= seed <= MAX_SEED
    ):
        raise DesignError(f"seed must be an integer in [0, {MAX_SEED}], got {seed!r}")
    return int(seed)


def _algorithm(problem: DesignProblem, pop_size: int, seed: int) -> tuple[Any, Any]:
    """The pymoo problem and NSGA-II set up for ask-and-tell.

    Its first population is seeded with the paper's design.

    Args:
        problem: The design problem.
        pop_size: Population size.
        seed: Seed of pymoo's random generator.

    Returns:
        (the pymoo problem, the NSGA-II algorithm).
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.core.termination import NoTermination
    from pymoo.operators.sampling.lhs import LHS

    pm = Problem(
        n_var=len(problem.variables),
        n_obj=len(problem.objectives),
        n_ieq_constr=len(CONSTRAINT_NAMES),
        xl=problem.lower,
        xu=problem.upper,
    )
    initial = LHS().do(pm, pop_size, random_state=np.random.default_rng(seed)).get("X")
    initial[0] = np.clip(problem.baseline_x(), problem.lower, problem.upper)
    algorithm = NSGA2(pop_size=pop_size, sampling=initial, eliminate_duplicates=True)
    algorithm.setup(pm, termination=NoTermination(), seed=seed, verbose=False)
    return pm, algorithm


def _generation(
    problem: DesignProblem,
    pm: Any,
    algorithm: Any,
    backend: Any,
    evaluations: list[DesignEvaluation],
    budget: int,
    bar: Any,
) -> bool:
    """One ask, evaluate and tell of NSGA-II, appended to ``evaluations``.

    Returns False if Ctrl-C stopped the batch.

    Args:
        problem: The design problem.
        pm: pymoo's problem.
        algorithm: The set-up NSGA-II.
        backend: Where to evaluate.
        evaluations: The evaluations so far (extended in place).
        budget: The evaluations asked for (the batch is cut to what is left).
        bar: The progress bar (tqdm).
    """
    from pymoo.core.evaluator import Evaluator
    from pymoo.problems.static import StaticProblem

    pop = algorithm.ask()
    pop = pop[: budget - len(evaluations)]
    try:
        batch = backend.map(problem, pop.get("X"), bar.update)
    except BatchInterrupted as stop:
        evaluations.extend(stop.finished[i] for i in sorted(stop.finished))
        return False
    evaluations.extend(batch)
    F = np.array([e.F for e in batch])
    G = np.array([e.G for e in batch])
    Evaluator().eval(StaticProblem(pm, F=F, G=G), pop)
    algorithm.tell(infills=pop)
    return True


def optimise(
    problem: DesignProblem,
    budget: int,
    seed: int = 0,
    backend: LocalBackend | DaskBackend | None = None,
    progress: bool | None = None,
) -> DesignRun:
    """Run NSGA-II on the design problem for ``budget`` evaluations.

    Args:
        problem: The design problem.
        budget: Number of design evaluations, >= 1.
        seed: Seed of pymoo's random generator, >= 0.
        backend: Where to evaluate (default: this process).
        progress: Show a tqdm bar on stderr (runs over a second only); None: if stderr is a
            terminal.

    Returns:
        The :class:`DesignRun`; on Ctrl-C it holds what had finished (``interrupted=True``).

    Raises:
        DesignError: A bad budget or seed.
    """
    from tqdm import tqdm

    budget = check_budget(budget)
    seed = check_seed(seed)
    backend = backend or LocalBackend(1)
    pm, algorithm = _algorithm(problem, max(2, min(problem.pop_size, budget)), seed)
    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(
        total=budget, unit="design", file=sys.stderr, delay=1.0, disable=not show, desc="design"
    )
    evaluations: list[DesignEvaluation] = []
    generations = 0
    interrupted = False
    start = time.perf_counter()
    try:
        while len(evaluations) < budget:
            if not _generation(problem, pm, algorithm, backend, evaluations, budget, bar):
                interrupted = True
                break
            generations += 1
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    return DesignRun(
        problem=problem,
        seed=seed,
        budget=budget,
        evaluations=tuple(evaluations),
        generations=generations,
        interrupted=interrupted,
        backend=backend.description,
        seconds=time.perf_counter() - start,
    )
