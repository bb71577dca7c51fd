"""The pure evaluation of one design: the paper's design measured, each constraint named per
cylinder, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.design import bench as design_bench
from leg_pin.design.evaluate import (
    PENALTY_ETA,
    PENALTY_FORCE_N,
    evaluate_design,
    stroke_transmission,
)
from leg_pin.design.problem import CONSTRAINT_NAMES
from leg_pin.dynamics import get_model
from leg_pin.errors import DesignError
from leg_pin.motion.gait import GaitSpec, foot_trajectory, sample_times


def test_paper_design_measures(paper):
    # the paper's leg: peak 12.5 kN, 26 % hydraulic margin at the 0.9 m step (measured before the
    # optimiser existed)
    assert_close(paper.metrics["peak_force_n"], 12500.0, rtol=0.01, what="paper's peak force")
    assert_close(
        paper.metrics["min_hydraulic_margin"], 0.26, atol=0.01, what="paper's hydraulic margin"
    )
    assert paper.metrics["evaluated_fraction"] == 1.0
    assert np.isfinite(paper.F).all() and np.isfinite(paper.G).all()
    assert paper.F[0] == paper.metrics["peak_force_n"] and paper.F[1] == paper.metrics["eta"]
    assert_close(
        paper.metrics["eta"], np.mean([paper.metrics["eta_0"], paper.metrics["eta_1"]]), rtol=1e-15
    )


def test_paper_design_breaks_the_transmission_rule_on_two_cylinders(paper, params):
    """The lower cylinder's dead point sits on stroke_min (l6 - l5 = stroke_min) AND the upper
    cylinder's transmission angle at stroke_min is 10.74 deg < 15 deg: one constraint, both
    cylinders named."""
    cos_mu = stroke_transmission(params)
    assert_close(cos_mu[1, 0], -1.0, atol=1e-12, what="lower cos mu at stroke_min")
    upper_deg = math.degrees(math.acos(abs(cos_mu[0, 0])))
    assert_close(upper_deg, 10.74, atol=0.005, what="upper transmission angle at stroke_min [deg]")
    assert_close(paper.metrics["min_transmission_angle_upper_deg"], upper_deg, rtol=1e-12)
    assert_close(paper.metrics["min_transmission_angle_lower_deg"], 0.0, atol=1e-5)
    assert paper.metrics["min_transmission_angle_swing_deg"] > 15.0
    assert paper.violated == ("dead_point_transmission_angle",)
    assert_close(paper.G[CONSTRAINT_NAMES.index("dead_point_transmission_angle")], 1.0, atol=1e-9)
    assert len(paper.violations) == 2
    upper, lower = paper.violations
    assert upper.startswith(
        "dead_point_transmission_angle: the upper cylinder's transmission angle at stroke_min"
    )
    assert "10.74 deg" in upper and ">= 15 deg" in upper
    assert "lower cylinder reaches its dead point at stroke_min" in lower


def test_gait_outside_the_strokes_names_each_cylinder(problem, with_values):
    e = evaluate_design(problem, with_values(geometry__gamma_deg=45.0))
    assert e.G[CONSTRAINT_NAMES.index("gait_stroke_margin")] > 0.0
    assert e.metrics["min_stroke_distance_m"] < 0.0  # outside, not merely inside the margin
    stroke = [v for v in e.violations if v.startswith("gait_stroke_margin:")]
    assert stroke and all("cylinder's length at a gait sample is" in v for v in stroke)
    named = {v.split("the ", 1)[1].split(" ")[0] for v in stroke}
    assert named <= {"upper", "lower", "swing"} and len(named) == len(stroke)
    assert not e.feasible and np.isfinite(e.F).all() and np.isfinite(e.G).all()


def test_dead_point_inside_the_stroke(problem, with_values):
    # l6 = 0.36 m, l5 = 0.05 m: l6 - l5 = 0.31 m > stroke_min, the crank cannot reach the short
    # lengths
    e = evaluate_design(problem, with_values(geometry__l6_m=0.36))
    assert e.G[CONSTRAINT_NAMES.index("dead_point_transmission_angle")] > 1.0
    assert any("lower cylinder's dead point lies inside its stroke" in v for v in e.violations)
    assert e.metrics["min_transmission_angle_lower_deg"] == 0.0
    assert not e.feasible and np.isfinite(e.F).all() and np.isfinite(e.G).all()


@pytest.fixture(scope="module")
def random_designs(problem):
    return [evaluate_design(problem, x) for x in design_bench._batch(problem, 40, 11)]


def test_violations_name_exactly_the_violated_constraints(random_designs, paper):
    """Every sentence starts with a constraint's name, and the names are those with G > 0 (no more,
    no fewer)."""
    for e in [paper, *random_designs]:
        named = {v.split(":", 1)[0] for v in e.violations}
        if "parameters" in named:  # a non-physical leg: every constraint is set violated
            assert e.violated == CONSTRAINT_NAMES and len(e.violations) == 1
            continue
        assert named == set(e.violated), (named, e.violated)
        for v in e.violations:
            if (
                v.startswith(("dead_point", "gait_stroke", "hydraulic"))
                and "no gait sample" not in v
            ):
                assert re_named_cylinder(v), v


def re_named_cylinder(sentence: str) -> bool:
    return any(f"the {c} cylinder" in sentence for c in ("upper", "lower", "swing"))


def test_objectives_and_constraints_are_finite_for_any_design(random_designs):
    for e in random_designs:
        assert np.isfinite(e.F).all() and np.isfinite(e.G).all()
        assert e.F[0] <= PENALTY_FORCE_N and e.F[1] <= PENALTY_ETA
        assert e.feasible == (not e.violated) == bool((e.G <= 0).all())


def test_evaluation_is_pure(problem):
    x = design_bench._batch(problem, 1, 2)[0]
    a, b = evaluate_design(problem, x), evaluate_design(problem, list(x))
    assert np.array_equal(a.F, b.F) and np.array_equal(a.G, b.G) and a.metrics == b.metrics
    assert a.violations == b.violations


def test_peak_force_is_the_registry_hand_model_on_the_gait_set(problem, paper, params):
    """An independent recomputation: the Fig. 5 gait set through get_model("hand") at the leg's own
    height."""
    pg = problem.peak_gaits
    peaks = np.zeros(3)
    for direction, step, lift in pg.cases():
        spec = GaitSpec(
            direction, step, lift, pg.swing_s, pg.stance_s, pg.load_n, params.nominal_height
        )
        traj = foot_trajectory(spec, sample_times(spec, pg.samples))
        tau = get_model("hand", params).inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground).tau
        peaks = np.maximum(peaks, np.abs(tau).max(axis=0))
    for name, value in zip(("upper", "lower", "swing"), peaks, strict=True):
        assert_close(
            paper.metrics[f"peak_force_{name}_n"], value, rtol=1e-9, what=f"{name} peak force"
        )


def test_non_physical_leg_is_infeasible_not_an_error(problem, with_values):
    e = evaluate_design(problem, with_values(geometry__l6_m=0.0))
    assert e.violated == CONSTRAINT_NAMES and e.violations[0].startswith("parameters: ")
    assert tuple(e.F) == (PENALTY_FORCE_N, PENALTY_ETA)


@pytest.mark.parametrize("x", [[0.1, 0.2], "x"])
def test_a_wrong_design_vector_is_a_design_error(problem, x):
    with pytest.raises((DesignError, ValueError)):
        evaluate_design(problem, x)


def test_a_nan_design_is_a_design_error(problem):
    x = problem.baseline_x()
    x[0] = math.nan
    with pytest.raises(DesignError, match="must be finite"):
        evaluate_design(problem, x)
