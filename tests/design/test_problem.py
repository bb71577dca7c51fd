"""The design problem: the packaged file's variables and bounds, the leg of a design vector, bad
input."""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import DESIGN_PROBLEM_TEXT, mutated_parameter_text, one_line
from hypothesis import HealthCheck, given, settings

from leg_pin.design.problem import (
    CONSTRAINT_NAMES,
    OBJECTIVE_NAMES,
    default_problem_dict,
    load_problem,
    problem_from_dict,
)
from leg_pin.errors import (
    DesignError,
    LegPinError,
)
from leg_pin.model.params import default_parameters, load_parameters, parameters_yaml


def test_the_paper_design_is_the_baseline_and_lies_inside_every_box(problem, params):
    x = problem.baseline_x()
    assert len(x) == len(problem.variables) == len(problem.names) == len(set(problem.names))
    assert (problem.lower < problem.upper).all()
    assert (problem.lower <= x).all() and (x <= problem.upper).all()
    # the leg of the baseline vector is the paper's leg itself (degrees in the file, radians inside)
    assert problem.parameters(x) == params
    assert (
        OBJECTIVE_NAMES == ("peak_force_n", "eta")
        and len(CONSTRAINT_NAMES) == len(set(CONSTRAINT_NAMES)) == 6
    )


def test_a_design_vector_changes_exactly_its_variable(problem):
    k = problem.names.index("geometry.l6_m")
    x = problem.baseline_x()
    x[k] += 0.01
    changed, base = problem.parameters(x), problem.parameters(problem.baseline_x())
    assert math.isclose(changed.geometry.l6, base.geometry.l6 + 0.01, rel_tol=0.0, abs_tol=1e-15)
    assert changed.replace(geometry__l6=base.geometry.l6) == base


def test_every_variable_reads_back_from_its_leg_in_the_file_units(problem):
    """value_of(parameters(x)) = x for random designs: degrees in the file, radians in the leg, both
    ways."""
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(8):
        x = problem.lower + rng.random(len(problem.variables)) * (problem.upper - problem.lower)
        try:
            leg = problem.parameters(x)
        except LegPinError:
            continue  # a non-physical draw
        back = np.array([v.value_of(leg) for v in problem.variables])
        np.testing.assert_allclose(back, x, rtol=1e-12, atol=1e-12)
        checked += 1
    assert checked >= 3


@pytest.mark.parametrize("x", [np.zeros(3), np.full(100, 0.3)])
def test_wrong_length_design_vector_is_a_design_error(problem, x):
    with pytest.raises(
        DesignError, match=rf"design vector must have shape \({len(problem.variables)},\)"
    ):
        problem.parameters(x)


def test_non_finite_variable_is_named(problem):
    x = problem.baseline_x()
    x[2] = math.nan
    with pytest.raises(
        DesignError, match=rf"design variable {problem.names[2]} = .*nan.*: must be finite"
    ):
        problem.parameters(x)


def test_non_physical_leg_is_a_parameter_error(problem):
    x = problem.baseline_x()
    x[problem.names.index("geometry.l6_m")] = -0.1
    with pytest.raises(LegPinError):
        problem.parameters(x)


def test_bad_bounds_are_named():
    raw = default_problem_dict()
    raw["variables"]["geometry.l3_m"] = [0.2, 0.1]
    with pytest.raises(
        DesignError, match=r"geometry.l3_m: bounds cross: lower = 0.2 must be < upper = 0.1"
    ):
        problem_from_dict(raw)
    raw = default_problem_dict()
    raw["variables"]["nominal_height_m"] = [0.7, 1.2]
    with pytest.raises(DesignError, match="nominal_height"):
        problem_from_dict(raw)


def test_unknown_top_level_key_is_refused():
    raw = default_problem_dict()
    raw["objectivs"] = {}
    with pytest.raises(DesignError, match="objectivs"):
        problem_from_dict(raw)


def test_missing_problem_file_is_a_file_error(tmp_path):
    with pytest.raises(LegPinError, match="missing.yaml"):
        load_problem(tmp_path / "missing.yaml")


def test_another_base_leg_is_the_baseline(params):
    base = default_parameters().replace(nominal_height=0.75)
    assert load_problem(base=base).parameters(load_problem(base=base).baseline_x()) == base


def test_a_design_leg_round_trips_exactly_through_its_parameter_file(tmp_path, problem):
    """A design vector of odd values (not the packaged ones) reads back bit for bit."""
    x = problem.baseline_x() * (1.0 + 1e-3 / 3.0)
    leg = problem.parameters(x)
    exact = {v.key: float(value) for v, value in zip(problem.variables, x, strict=True)}
    path = tmp_path / "design.yaml"
    path.write_text(parameters_yaml(leg, exact, "design"))
    assert load_parameters(path) == leg


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=mutated_parameter_text(DESIGN_PROBLEM_TEXT))
def test_mutated_design_problem_files_load_with_bounded_work_or_fail_with_one_line(data):
    from leg_pin.design.problem import MAX_POP_SIZE, MAX_SAMPLES_PER_DESIGN, load_problem
    from leg_pin.errors import LegPinError
    from leg_pin.model.workspace import MAX_GRID

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.yaml"
        path.write_bytes(data)
        started = time.perf_counter()
        try:
            problem = load_problem(path)
        except LegPinError as exc:
            assert one_line(exc).strip()
        else:
            gaits = problem.peak_gaits
            per_design = (len(gaits.straight_steps_m) + len(gaits.lateral_steps_m)) * gaits.samples
            per_design += len(problem.trots.cases) * problem.trots.samples
            assert per_design <= MAX_SAMPLES_PER_DESIGN
            assert (
                2 <= problem.constraints.workspace_grid <= MAX_GRID
                and 4 <= problem.pop_size <= MAX_POP_SIZE
            )
        assert time.perf_counter() - started < 5.0
