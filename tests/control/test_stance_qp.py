"""The stance QP: forces inside the friction pyramids, a feasible wrench reproduced, an infeasible
QP's fallback."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.control.leg_maps import LegMaps
from leg_pin.control.stance_qp import QPSettings, StanceQP, wrench_matrix
from leg_pin.model.description import cylinder_force_range_n
from leg_pin.model.quadruped_description import load_quadruped_parameters

WEIGHT_N = 2400.0
#: The packaged robot's cylinder force range [N] (tau_min = -pull, tau_max = push).
_PULL_N, TAU_MAX_N = cylinder_force_range_n(load_quadruped_parameters().leg)
TAU_MIN_N = -_PULL_N
TAU_RANGE_N = (TAU_MIN_N, TAU_MAX_N)
#: Four stance feet relative to the centre of mass (world) [m], and the diagonal pair lf + rh.
FEET = np.array(
    [[0.5, 0.25, -0.85], [0.5, -0.25, -0.85], [-0.5, 0.25, -0.85], [-0.5, -0.25, -0.85]]
)


@pytest.fixture(scope="module")
def legs():
    maps = LegMaps(load_quadruped_parameters())
    assert maps.tau_range_n == TAU_RANGE_N  # the QP's range is the legs'
    hip_feet = np.tile([0.0, 0.0, -0.8], (4, 1))
    return maps.evaluate(hip_feet, 0 * hip_feet, 0 * hip_feet)


def _pyramid_ok(forces, mu, tol=1e-6):
    return bool(np.all(np.abs(forces[:, :2]) <= mu * forces[:, 2:3] + tol))


@pytest.mark.parametrize("feet", [slice(None), [0, 3]], ids=["four feet", "diagonal pair"])
def test_feasible_wrench_is_reproduced_inside_the_pyramids(legs, feet):
    qp = StanceQP(WEIGHT_N, tau_range_n=TAU_RANGE_N)
    r = FEET[feet]
    n = len(r)
    # a wrench made by known forces well inside every constraint
    rng = np.random.default_rng(3)
    truth = np.column_stack(
        [rng.uniform(-80, 80, n), rng.uniform(-80, 80, n), rng.uniform(900, 1300, n)]
    )
    if n == 2:  # no internal force along the pair's line: the minimum-norm solution is unique
        a = wrench_matrix(r)
        truth = (np.linalg.pinv(a) @ (a @ truth.ravel())).reshape(n, 3)
    wrench = wrench_matrix(r) @ truth.ravel()
    result = qp.solve(r, wrench, legs.tau0_n[feet], legs.statics[feet])
    assert result.solved and qp.fallbacks == 0
    assert_close(result.wrench, wrench, rtol=1e-6, what="wrench of the QP's forces")
    assert _pyramid_ok(result.forces_n, qp.settings.friction)
    tau = legs.tau0_n[feet] + np.einsum("kij,kj->ki", legs.statics[feet], result.forces_n)
    assert np.all(tau <= qp.settings.tau_margin * TAU_MAX_N + 1e-3)
    assert np.all(tau >= qp.settings.tau_margin * TAU_MIN_N - 1e-3)


def test_tangential_demand_beyond_friction_stays_in_the_pyramids(legs):
    qp = StanceQP(WEIGHT_N, tau_range_n=TAU_RANGE_N)
    wrench = np.array([3000.0, -2000.0, WEIGHT_N, 0.0, 0.0, 0.0])  # more than mu m g sideways
    result = qp.solve(FEET, wrench, legs.tau0_n, legs.statics)
    assert result.solved
    assert _pyramid_ok(result.forces_n, qp.settings.friction)
    assert np.all(result.forces_n[:, 2] >= qp.settings.fz_min_n - 1e-6)
    assert np.all(result.forces_n[:, 2] <= qp.settings.fz_max_n + 1e-6)


def test_cylinder_limits_bound_the_forces(legs):
    qp = StanceQP(WEIGHT_N, QPSettings(fz_max_n=1e5), tau_range_n=TAU_RANGE_N)
    wrench = np.array(
        [0.0, 0.0, 40 * WEIGHT_N, 0.0, 0.0, 0.0]
    )  # far beyond what the cylinders push
    result = qp.solve(FEET, wrench, legs.tau0_n, legs.statics)
    assert result.solved
    tau = legs.tau0_n + np.einsum("kij,kj->ki", legs.statics, result.forces_n)
    assert tau.max() <= qp.settings.tau_margin * TAU_MAX_N + 1e-3
    assert (
        tau.max() >= 0.99 * qp.settings.tau_margin * TAU_MAX_N
    )  # the binding limit is the cylinder's


def test_infeasible_qp_falls_back_to_the_static_share_and_counts(legs):
    qp = StanceQP(WEIGHT_N, tau_range_n=TAU_RANGE_N)
    tau0 = legs.tau0_n.copy()
    tau0[1, 0] = (
        2.0 * TAU_MAX_N
    )  # a leg whose own dynamics already need twice what its upper cylinder gives
    result = qp.solve(FEET, np.array([0.0, 0.0, WEIGHT_N, 0.0, 0.0, 0.0]), tau0, legs.statics)
    assert not result.solved
    assert qp.fallbacks == 1 and qp.solves == 1
    assert_close(
        result.forces_n, np.tile([0.0, 0.0, WEIGHT_N / 4], (4, 1)), atol=0.0, what="fallback forces"
    )


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_compiled_build_equals_the_numpy_build(n):
    """StanceQP.build (one compiled call) gives build_stance_qp's matrices, on seeded inputs."""
    from leg_pin.control.stance_qp import build_stance_qp

    rng = np.random.default_rng(n)
    qp = StanceQP(WEIGHT_N, tau_range_n=TAU_RANGE_N)
    for _ in range(20):
        r, tau0 = rng.normal(size=(n, 3)), 1e3 * rng.normal(size=(n, 3))
        wrench, statics = 1e2 * rng.normal(size=6), 10.0 * rng.normal(size=(n, 3, 3))
        turned, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        for ground in (None, turned):
            got = qp.build(r, wrench, tau0, statics, ground)
            ref = build_stance_qp(
                r, wrench, tau0, statics, WEIGHT_N, qp.settings, TAU_RANGE_N, ground
            )
            for name in ("wrench_matrix", "hessian", "gradient", "constraints", "lower", "upper"):
                a, b = getattr(got, name), getattr(ref, name)
                assert a.shape == b.shape, name
                finite = np.isfinite(b)
                assert np.array_equal(np.isfinite(a), finite), name  # the one-sided rows
                scale = max(1.0, float(np.abs(b[finite]).max()))
                assert np.abs(a[finite] - b[finite]).max() <= 1e-12 * scale, name
            assert got.weight_n == ref.weight_n


@pytest.mark.parametrize("feet", [slice(None), [0, 3]], ids=["four feet", "diagonal pair"])
def test_daqp_and_proxqp_find_the_same_forces(legs, feet):
    """The two solvers agree on the optimum: DAQP's active set exactly, ProxQP to its tolerance
    (the squeeze between the feet, fixed only by the small regularisation, the loosest part)."""
    r = FEET[feet]
    statics = legs.statics[feet]
    wrench = np.array([150.0, -80.0, WEIGHT_N, 40.0, -60.0, 10.0])
    tight = QPSettings(solver="proxqp", eps_abs=1e-9)
    got = {
        name: StanceQP(WEIGHT_N, settings, tau_range_n=TAU_RANGE_N).solve(
            r, wrench, legs.tau0_n[feet], statics
        )
        for name, settings in (("daqp", QPSettings()), ("proxqp", tight))
    }
    assert all(s.solved for s in got.values())
    assert got["daqp"].status == "DAQP_SOLVED" and got["proxqp"].status == "PROXQP_SOLVED"
    assert np.abs(got["daqp"].forces_n - got["proxqp"].forces_n).max() <= 5e-3  # N
    assert_close(got["daqp"].wrench, got["proxqp"].wrench, atol=1e-6)


def test_unknown_solver_is_refused_with_the_choices():
    from leg_pin.errors import LegPinValueError

    with pytest.raises(LegPinValueError, match="solver = 'osqp': must be one of daqp, proxqp"):
        QPSettings(solver="osqp")
