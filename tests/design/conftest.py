"""Fixtures shared by the design tests: the packaged problem, the paper's design evaluated, one
small run."""

from __future__ import annotations

import pytest

from leg_pin.design.evaluate import evaluate_design
from leg_pin.design.nsga2 import optimise
from leg_pin.design.problem import load_problem

#: Budget and seed of the small run (a few seconds; seed 3 finds feasible designs within 96
#: evaluations).
BUDGET, SEED = 96, 3


@pytest.fixture(scope="session")
def problem():
    return load_problem()


@pytest.fixture(scope="session")
def paper(problem):
    """The evaluation of the paper's design."""
    return evaluate_design(problem, problem.baseline_x())


@pytest.fixture(scope="session")
def small_run(problem):
    return optimise(problem, BUDGET, SEED, progress=False)


@pytest.fixture(scope="session")
def written(small_run, tmp_path_factory):
    """The small run's outputs written once: (folder, JSON summary)."""
    from leg_pin.design.outputs import write_outputs

    out = tmp_path_factory.mktemp("design") / "out"
    return out, write_outputs(small_run, out)


@pytest.fixture(scope="session")
def with_values(problem):
    """A function: the paper's design vector with some variables changed (``geometry__l6_m`` for
    ``geometry.l6_m``)."""

    def vector(**values):
        x = problem.baseline_x()
        for name, value in values.items():
            x[problem.names.index(name.replace("__", "."))] = value
        return x

    return vector
