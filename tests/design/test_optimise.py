"""NSGA-II: the exact budget, the Pareto set, Ctrl-C, seeds and budgets refused with their
limits."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.design.backends import BatchInterrupted, LocalBackend
from leg_pin.design.evaluate import evaluate_design
from leg_pin.design.nsga2 import MAX_BUDGET, MAX_SEED, check_budget, check_seed, optimise
from leg_pin.errors import DesignError


def test_small_run_finds_feasible_designs_that_beat_the_paper(small_run, paper):
    assert len(small_run.evaluations) == small_run.budget == 96 and not small_run.interrupted
    front = small_run.pareto()
    assert front and all(e.feasible and (e.G <= 0.0).all() for e in front)
    assert front[0].F[0] < paper.F[0]
    # the first member of the initial population is the paper's design
    assert np.array_equal(
        small_run.evaluations[0].x,
        np.clip(paper.x, small_run.problem.lower, small_run.problem.upper),
    )


def test_pareto_set_is_the_feasible_non_dominated_set(small_run):
    """By brute force over every evaluation: nothing feasible dominates a Pareto design, and every
    feasible design left out is dominated by (or equal to) one in the set."""
    feasible = [e for e in small_run.evaluations if e.feasible]
    front = small_run.pareto()
    F = np.array([e.F for e in feasible])

    def dominates(a, b):
        return bool(np.all(a <= b) and np.any(a < b))

    for e in front:
        assert not any(dominates(f, e.F) for f in F)
    keys = {tuple(e.F) for e in front}
    for e in feasible:
        if tuple(e.F) not in keys:
            assert any(dominates(p.F, e.F) for p in front)
    peaks = [e.F[0] for e in front]
    assert peaks == sorted(peaks) and len(keys) == len(front)


def test_a_budget_that_is_not_a_multiple_of_the_population_is_met_exactly(problem):
    budget = problem.pop_size + 6
    run = optimise(problem, budget, seed=1, progress=False)
    assert len(run.evaluations) == budget and run.generations == 2


def test_ctrl_c_in_a_batch_keeps_what_finished(problem):
    class StopsInSecondBatch(LocalBackend):
        def map(self, problem, xs, progress=None):
            if getattr(self, "done", False):
                raise BatchInterrupted({0: evaluate_design(problem, xs[0])})
            self.done = True
            return super().map(problem, xs, progress)

    run = optimise(problem, 48, 3, StopsInSecondBatch(1), progress=False)
    assert run.interrupted and len(run.evaluations) == problem.pop_size + 1 and run.generations == 1


def test_keyboard_interrupt_outside_a_batch_stops_the_run(problem):
    class Raises(LocalBackend):
        def map(self, problem, xs, progress=None):
            raise KeyboardInterrupt

    run = optimise(problem, 48, 3, Raises(1), progress=False)
    assert run.interrupted and run.evaluations == () and run.generations == 0


@pytest.mark.parametrize(
    ("budget", "message"),
    [
        (0, "budget = 0 breaks the limit budget >= 1"),
        (-3, "budget = -3 breaks the limit budget >= 1"),
        (MAX_BUDGET + 1, f"budget = {MAX_BUDGET + 1} breaks the limit budget <= {MAX_BUDGET}"),
        (2.5, "budget must be an integer"),
        (True, "budget must be an integer"),
    ],
)
def test_bad_budget_names_the_value_and_the_limit(problem, budget, message):
    with pytest.raises(DesignError, match=message):
        check_budget(budget)
    with pytest.raises(DesignError, match=message):
        optimise(problem, budget)


@pytest.mark.parametrize("seed", [-1, MAX_SEED + 1, 1.5, "0"])
def test_bad_seed_names_the_range(seed):
    with pytest.raises(DesignError, match=rf"seed must be an integer in \[0, {MAX_SEED}\]"):
        check_seed(seed)


def test_good_budget_and_seed_pass_as_ints():
    assert check_budget(np.int64(5)) == 5 and check_seed(np.uint32(7)) == 7
