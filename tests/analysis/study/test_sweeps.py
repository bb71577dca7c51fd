"""Running the sweeps: per-point failures, two models agree, peaks read off the samples, levers,
convergence."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import PointFailure
from leg_pin.analysis.study import energy_sweeps, model_crosscheck, peak_sweeps, run_study
from leg_pin.analysis.study.sweeps import (
    convergence_nodes,
    lever_feet,
    node_convergence,
    static_levers,
)
from leg_pin.analysis.study.tables import failure_lines
from leg_pin.dynamics import get_model
from leg_pin.motion.quadrature import MAX_NODES


def test_out_of_workspace_points_are_reported_per_point_and_the_sweep_completes(params, small):
    settings = replace(small, fig6a_steps_m=(0.3, 1.6, 0.6), fig7a_steps_m=(0.05, 0.6, 0.10))
    sweeps = energy_sweeps(params, settings, get_model("hand", params))
    # 1.6 m straight: beyond the leg's reach 4 l; 0.6 m lateral: hip roll beyond its 15 deg limit.
    for name, bad_index, limit in (
        ("6a", 1, "< 4 l = 1.04 m"),
        ("7a", 1, "violates phi >= phi_min = -15 deg"),
    ):
        points = sweeps[name].points
        failure = points[bad_index]
        assert isinstance(failure, PointFailure)
        assert failure.index == bad_index and failure.reason == "workspace"
        assert limit in failure.message, failure.message
        assert failure.time_s is not None and failure.foot_m is not None
        assert [isinstance(p, PointFailure) for p in points] == [i == bad_index for i in range(3)]
        assert all(p.eta_abs > 0 for p in points if not isinstance(p, PointFailure))
    listed = run_study(
        params, replace(settings, fig5_lateral_steps_m=(0.05, 0.9, 0.25)), stream=None
    ).failures()
    assert {(name, value) for name, value, _ in listed} == {
        ("fig5_lateral", 0.9),
        ("6a", 1.6),
        ("7a", 0.6),
    }
    text = "\n".join(failure_lines(run_study(params, settings, stream=None)))
    assert "6a, value 1600 mm (point 1)" in text and "7a, value 600 mm (point 1)" in text


def test_sweeps_agree_between_hand_and_pinocchio_models(params, small):
    settings = replace(
        small,
        fig6a_steps_m=(0.5,),
        fig6b_lifts_m=(0.2,),
        fig7a_steps_m=(0.15,),
        fig7b_lifts_m=(0.15,),
    )
    hand = energy_sweeps(params, settings, get_model("hand", params))
    pin = energy_sweeps(params, settings, get_model("pinocchio", params), per_point=True)
    for name in ("6a", "6b", "7a", "7b"):
        (a,), (b,) = hand[name].points, pin[name].points
        assert_close(b.eta_abs, a.eta_abs, rtol=1e-6, what=f"eta {name}")
        assert_close(b.eta_hydraulic, a.eta_hydraulic, rtol=1e-6, what=f"eta_hyd {name}")


def test_lift_height_only_changes_the_swing_phase(baseline, small):
    """The stance path does not depend on H, so stance forces (touchdown, lift-off) must not
    either."""
    for name, sweep in baseline.peak_sweeps.items():
        if not name.startswith("lift_"):
            continue
        _, points = sweep.ok()
        assert len(points) == len(small.lift_test_lifts_m)
        for p in points[1:]:
            assert_close(
                p.touchdown_n, points[0].touchdown_n, rtol=1e-12, what=f"{name} touchdown force"
            )
            assert_close(
                p.liftoff_n, points[0].liftoff_n, rtol=1e-12, what=f"{name} lift-off force"
            )
            assert_close(
                p.stance_min_n, points[0].stance_min_n, rtol=1e-12, what=f"{name} stance minimum"
            )
        swing = [p.swing_peak_n.max() for p in points]
        assert swing[-1] > swing[0]  # but the swing phase does feel the lift


def test_peak_points_are_consistent_with_the_samples(params, small):
    dyn = get_model("hand", params)
    sweeps = peak_sweeps(
        params, replace(small, fig5_straight_steps_m=(0.5,), fig5_lateral_steps_m=(0.2,)), dyn
    )
    for name in ("fig5_straight", "fig5_lateral"):
        (point,) = sweeps[name].points
        t, tau, _ = point.series
        mag = np.abs(tau)
        assert_close(point.peak_n, mag.max(axis=0), rtol=0.0, what="peak")
        itd = int(np.flatnonzero(np.isclose(t, point.spec.swing_s))[0])
        assert_close(point.touchdown_n, mag[itd], rtol=0.0, what="touchdown")
        for j in range(3):
            if point.carries_force[j]:
                assert point.at_touchdown[j] == (mag[itd, j] >= 0.99 * mag[:, j].max())


def test_static_levers_are_the_force_per_newton_of_foot_load(params, baseline):
    """Independent of GV: the hand model's forces at rest with 1 N of upward ground force, minus
    those without it."""
    model = get_model("hand", params)
    feet = lever_feet(params, baseline.settings)
    assert set(baseline.levers) == set(feet)
    for name, foot in feet.items():
        p, zero = foot[None, :], np.zeros((1, 3))
        loaded = model.inverse_dynamics(p, zero, zero, np.array([[0.0, 0.0, 1.0]])).tau[0]
        free = model.inverse_dynamics(p, zero, zero, zero).tau[0]
        assert_close(
            baseline.levers[name], loaded - free, rtol=1e-9, atol=1e-12, what=f"lever at {name}"
        )


def test_static_levers_leave_out_points_outside_the_workspace(params):
    levers = static_levers(
        params, {"far": np.array([5.0, 0.0, -0.8]), "nominal": np.array([0.0, 0.0, -0.8])}
    )
    assert set(levers) == {"nominal"}


@pytest.mark.parametrize(
    ("nodes", "expected"), [(8, 16), (256, 512), (MAX_NODES // 2, MAX_NODES), (MAX_NODES, None)]
)
def test_convergence_nodes_double_within_the_limit_or_halve(nodes, expected):
    n = convergence_nodes(nodes)
    assert n % 8 == 0 and 8 <= n <= MAX_NODES and n != nodes
    assert n == (expected if expected is not None else max(8, (nodes // 2) // 8 * 8))


def test_node_convergence_is_the_largest_relative_change(baseline, params, small):
    fine = energy_sweeps(params, small, get_model("hand", params), samples=2 * small.energy_samples)
    conv = node_convergence(baseline.energy_sweeps, fine)
    assert set(conv) == set(baseline.energy_sweeps)
    for name, value in conv.items():
        _, coarse = baseline.energy_sweeps[name].ok()
        _, refined = fine[name].ok()
        changes = [abs(c.eta_abs / r.eta_abs - 1.0) for c, r in zip(coarse, refined, strict=True)]
        assert_close(value, max(changes), atol=1e-15, what=f"convergence of {name}")
        assert value < 1e-3  # the integral has converged at 128 nodes already
    empty = {"6a": replace(fine["6a"], values=(), points=())}
    assert math.isnan(node_convergence(empty, empty)["6a"])  # no point evaluated in both


def test_model_crosscheck_of_the_middle_points(baseline):
    out = model_crosscheck(baseline, "pinocchio")
    assert set(out) == set(baseline.energy_sweeps)
    for name, (value, eta_run, eta_other) in out.items():
        sweep = baseline.energy_sweeps[name]
        assert value == sweep.values[len(sweep.values) // 2]
        assert_close(eta_other, eta_run, rtol=1e-6, what=f"eta of {name} by the two models")


def test_run_study_counts_every_point_once(baseline, small):
    n_peak = sum(len(s.values) for s in baseline.peak_sweeps.values())
    assert n_peak == len(small.fig5_straight_steps_m) + len(small.fig5_lateral_steps_m) + 2 * len(
        small.lift_test_lifts_m
    )
    assert all(
        len(s.points) == len(s.values)
        for s in [*baseline.peak_sweeps.values(), *baseline.energy_sweeps.values()]
    )
    assert baseline.convergence is None and baseline.model == "hand" and baseline.seconds > 0
