"""The leg's actuation solve (leg_pin.dynamics.actuation_forces): tau = GV^-T Z^T b, with its
singularity check."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.dynamics import actuation_forces, get_model
from leg_pin.errors import SingularityError
from leg_pin.model.kinematics import inverse_kinematics

#: Foot points inside the workspace (hip frame) [m].
FEET = np.array([[0.0, 0.0, -0.8], [0.06, 0.04, -0.75], [-0.08, -0.05, -0.85], [0.1, 0.0, -0.9]])


@pytest.fixture(scope="module")
def pin_model():
    return get_model("pinocchio")


def test_virtual_work_with_a_finite_difference_actuation_map(pin_model):
    """GV_fd^T tau = Z^T b, with GV_fd = d l / d p by central differences of the inverse kinematics.

    tau is the force whose virtual work on the cylinders balances that of b on every loop-consistent
    joint motion qdot = Z v; the finite differences share no code with the Jacobians behind Z.
    """
    z, _ = pin_model.dynamics.foot_maps(FEET)
    b = np.random.default_rng(7).normal(
        scale=100.0, size=(len(FEET), z.shape[1])
    )  # any joint force [N, N m]
    tau = actuation_forces(z, b, pin_model.dynamics.idx_v, FEET)
    h = 1e-6  # [m]
    gv_fd = np.empty((len(FEET), 3, 3))
    for k in range(3):
        step = np.zeros(3)
        step[k] = h
        plus = inverse_kinematics(FEET + step, pin_model.params).lengths
        minus = inverse_kinematics(FEET - step, pin_model.params).lengths
        gv_fd[:, :, k] = (plus - minus) / (2 * h)
    lhs = np.einsum("nij,ni->nj", gv_fd, tau)  # GV_fd^T tau
    rhs = np.einsum("nqj,nq->nj", z, b)  # Z^T b
    assert_close(lhs, rhs, rtol=1e-7, what="GV_fd^T tau against Z^T b")


def test_it_is_the_pinocchio_models_force_solve(pin_model):
    """From the model's own Z and b = rnea - J_foot^T F it returns the model's cylinder forces (to
    round-off: the model runs the same solve as a row program)."""
    rng = np.random.default_rng(3)
    v, a, f = rng.normal(size=(3, len(FEET), 3)) * np.array([[[0.5]], [[5.0]], [[300.0]]])
    res = pin_model.inverse_dynamics(FEET, v, a, f).details
    b = res.rnea - np.einsum("nj,njq->nq", f, res.trajectory.foot_jacobian)
    tau = actuation_forces(res.trajectory.z_map, b, pin_model.dynamics.idx_v, FEET)
    assert_close(
        tau, res.tau, rtol=1e-12, what="actuation_forces against PinocchioModel.inverse_dynamics"
    )


def test_a_singular_actuation_map_names_the_sample():
    z = np.random.default_rng(1).normal(size=(3, 6, 3))
    z[2, [0, 2, 4]] = [
        [1.0, 2.0, 0.0],
        [2.0, 4.0, 0.0],
        [0.0, 0.0, 1.0],
    ]  # GV of sample 2 has rank 2
    b = np.ones((3, 6))
    with pytest.raises(
        SingularityError, match=r"front leg, sample 2: the actuation map GV = d l / d p is singular"
    ):
        actuation_forces(
            z, b, [0, 2, 4], np.zeros((3, 3)), describe=lambda i: f"front leg, sample {i}"
        )
    tau = actuation_forces(z[:2], b[:2], [0, 2, 4], np.zeros((2, 3)))  # the regular samples alone
    gv = z[:2][:, [0, 2, 4]]
    assert_close(
        np.einsum("nij,ni->nj", gv, tau),
        np.einsum("nqj,nq->nj", z[:2], b[:2]),
        rtol=1e-12,
        what="GV^T tau",
    )
