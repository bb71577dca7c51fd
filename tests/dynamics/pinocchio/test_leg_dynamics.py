"""Pinocchio constrained dynamics along foot trajectories: loop closure at position, velocity and
acceleration level, unique cylinder forces, the forward check with pin.constraintDynamics, the
power balance, and agreement with the hand-derived Lagrangian model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from helpers import FILE_GEOMETRY_RTOL, assert_close, random_reachable_feet

from leg_pin.dynamics import hand as lagrangian
from leg_pin.dynamics.pinocchio import LegDynamics
from leg_pin.dynamics.pinocchio._block_triangular import BlockTriangular, condition_estimate
from leg_pin.dynamics.pinocchio._row_program import RowInverse
from leg_pin.dynamics.pinocchio.actuation import check_singular
from leg_pin.errors import LegPinError, SingularityError, WorkspaceError
from leg_pin.model.configuration import configuration_from_pose
from leg_pin.model.kinematics import forward_kinematics, inverse_kinematics, reachable
from leg_pin.model.loader import loop_residuals
from leg_pin.motion.gait import GaitSpec, gait_trajectory

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_rng = np.random.default_rng(2024)
#: Smooth analytic foot trajectory: p = p0 + A sin(w t + phase) per axis, around (0, 0, -0.8) m.
P0 = np.array([0.0, 0.0, -0.8])
AMPLITUDE = _rng.uniform([0.05, 0.03, 0.03], [0.10, 0.06, 0.07])  # [m]
OMEGA = 2 * np.pi * _rng.uniform(1.0, 2.0, size=3)  # [rad/s]
PHASE = _rng.uniform(0.0, 2 * np.pi, size=3)  # [rad]
F_AMPLITUDE = np.array([150.0, 80.0, 300.0])  # [N], ground force around (0, 0, 1200) N


def sinusoid(t):
    """p, v, a (N, 3) of the test trajectory and a smooth ground force (N, 3) at times t [s]."""
    arg = OMEGA * np.asarray(t, dtype=float)[:, None] + PHASE
    p = P0 + AMPLITUDE * np.sin(arg)
    v = AMPLITUDE * OMEGA * np.cos(arg)
    a = -AMPLITUDE * OMEGA**2 * np.sin(arg)
    f = np.array([0.0, 0.0, 1200.0]) + F_AMPLITUDE * np.cos(arg + 0.3)
    return p, v, a, f


T_SAMPLES = np.sort(_rng.uniform(0.0, 2.0, size=30))


@pytest.fixture(scope="module")
def dyn(leg, params):
    return LegDynamics(leg, params)


@pytest.fixture(scope="module")
def case(dyn):
    p, v, a, f = sinusoid(T_SAMPLES)
    assert reachable(p).all(), "test trajectory must stay inside the workspace"
    return (p, v, a, f), dyn.inverse_dynamics(p, v, a, f)


def _frame_ids(leg):
    return [(leg.model.getFrameId(a), leg.model.getFrameId(b)) for a, b in leg.loop_frames]


def test_loops_closed_at_position_velocity_and_acceleration_level(dyn, case):
    (p, v, a, _), res = case
    model = dyn.leg.model  # the loaded model itself, not the copy inside LegDynamics
    data = model.createData()
    fid = dyn.leg.foot_frame_id
    worst = {"pos": 0.0, "vel": 0.0, "acc": 0.0, "jc_qdot": 0.0}
    foot_v, foot_a = np.empty_like(v), np.empty_like(a)
    cmodels = dyn.leg.constraint_models
    cdatas = [cm.createData() for cm in cmodels]
    for i in range(len(p)):
        worst["pos"] = max(
            worst["pos"], float(np.abs(loop_residuals(dyn.leg, data, res.q[i])).max())
        )
        pin.forwardKinematics(model, data, res.q[i], res.qdot[i], res.qddot[i])
        pin.updateFramePlacements(model, data)
        for fa, fb in _frame_ids(dyn.leg):
            dv = (
                pin.getFrameVelocity(model, data, fa, LWA).linear
                - pin.getFrameVelocity(model, data, fb, LWA).linear
            )
            da = (
                pin.getFrameClassicalAcceleration(model, data, fa, LWA).linear
                - pin.getFrameClassicalAcceleration(model, data, fb, LWA).linear
            )
            worst["vel"] = max(worst["vel"], float(np.abs(dv).max()))
            worst["acc"] = max(worst["acc"], float(np.abs(da).max()))
        foot_v[i] = pin.getFrameVelocity(model, data, fid, LWA).linear
        foot_a[i] = pin.getFrameClassicalAcceleration(model, data, fid, LWA).linear
        # Pinocchio's own stacked constraint Jacobian (LOCAL frames, 18 rows) annihilates qdot.
        pin.computeJointJacobians(model, data, res.q[i])
        for cm, cd in zip(cmodels, cdatas, strict=True):
            cm.calc(model, data, cd)
        jc = pin.getConstraintsJacobian(model, data, cmodels, cdatas)
        worst["jc_qdot"] = max(worst["jc_qdot"], float(np.abs(jc @ res.qdot[i]).max()))
    v_scale, a_scale = np.abs(v).max(), np.abs(a).max()
    assert worst["pos"] <= 1e-12, worst
    # (q, qdot, qddot) come from the exact geometry, the model from the 13-digit file: they agree to
    # its resolution
    tol_v, tol_a = FILE_GEOMETRY_RTOL * v_scale, 10 * FILE_GEOMETRY_RTOL * a_scale
    assert worst["vel"] <= tol_v and worst["jc_qdot"] <= tol_v, worst
    assert worst["acc"] <= tol_a, worst
    assert_close(foot_v, v, atol=tol_v, what="foot velocity from (q, qdot)")
    assert_close(foot_a, a, atol=tol_a, what="foot acceleration from (q, qdot, qddot)")
    assert_close(res.lengths, inverse_kinematics(p).lengths, atol=0.0, what="lengths = actuated q")


def test_jacobians_and_time_variation_match_pinocchio(dyn):
    feet = random_reachable_feet(25, seed=5)
    pose = inverse_kinematics(feet)
    q = configuration_from_pose(dyn.leg, pose)
    jc, jfoot = dyn.jacobians_at(q, pose.points)
    model = dyn.leg.model  # the loaded model itself, not the copy inside LegDynamics
    data = model.createData()
    cmodels = dyn.leg.constraint_models
    cdatas = [cm.createData() for cm in cmodels]
    qdot = np.random.default_rng(6).normal(size=q.shape)
    dj, _ = dyn.jacobian_time_variation(dyn.joint_jacobians(q), qdot)
    normal = np.setdiff1d(np.arange(18), dyn.kept_rows)
    assert len(dyn.kept_rows) == 12
    traj = dyn.joint_trajectory(feet, np.zeros_like(feet), np.zeros_like(feet))
    assert_close(traj.loop_jacobian, jc, atol=0.0, what="trajectory's J_c")
    assert_close(traj.foot_jacobian, jfoot, atol=0.0, what="trajectory's J_foot")
    for i in range(len(q)):
        pin.computeJointJacobians(model, data, q[i])
        pin.updateFramePlacements(model, data)
        for cm, cd in zip(cmodels, cdatas, strict=True):
            cm.calc(model, data, cd)
        jc_pin = pin.getConstraintsJacobian(
            model, data, cmodels, cdatas
        )  # rows in each loop's LOCAL frame 1
        r_leg = data.oMi[model.getJointId("hip_roll")].rotation
        for k, cm in enumerate(cmodels):
            r1 = (data.oMi[cm.joint1_id] * cm.joint1_placement).rotation
            # the analytic J_c (exact geometry) against Pinocchio's (the 13-digit file): entries ~1
            # m
            jc_k = r1.T @ r_leg @ jc[i, 3 * k : 3 * k + 3]
            assert_close(jc_k, jc_pin[3 * k : 3 * k + 3], atol=FILE_GEOMETRY_RTOL, what="J_c")
        jfoot_pin = pin.getFrameJacobian(model, data, dyn.leg.foot_frame_id, LWA)[:3]
        assert_close(jfoot[i], jfoot_pin, atol=FILE_GEOMETRY_RTOL, what="J_foot")
        # The rows along the plane normals vanish, in leg-frame axes and in Pinocchio's LOCAL frames
        # alike.
        assert float(np.abs(jc[i, normal]).max()) <= 1e-15
        # (Pinocchio's: up to the file model's loop gap, ~1e-13 m, which a hip roll rate turns into
        # a normal velocity)
        assert float(np.abs(jc_pin[normal]).max()) <= FILE_GEOMETRY_RTOL
        assert np.linalg.matrix_rank(np.vstack([jc[i, dyn.kept_rows], jfoot[i]])) == 15
        pin.computeJointJacobiansTimeVariation(model, data, q[i], qdot[i])
        assert_close(dj[:, i], data.dJ, atol=1e-14, what="dJ/dt")


def test_block_triangular_inverse_matches_dense(dyn):
    fm = dyn._foot_map(random_reachable_feet(10, seed=8))
    assert_close(fm.t_inv, np.linalg.inv(fm.t), rtol=1e-12, what="block inverse of the foot map")
    assert sorted(k for _, k in dyn._foot_index.blocks.blocks) == [
        1,
        2,
        2,
        2,
        8,
    ]  # hip roll, 3 loops of 2, pantograph
    # A random matrix with hidden dense diagonal blocks (sizes 1, 3, 2, 1, 2), scrambled.
    rng = np.random.default_rng(7)
    sizes = [1, 3, 2, 1, 2]
    n = sum(sizes)
    pattern = np.tril(rng.random((n, n)) < 0.4)
    o = 0
    for k in sizes:
        pattern[o : o + k, o : o + k] = True
        o += k
    values = np.where(pattern, rng.normal(size=(4, n, n)), 0.0) + 4.0 * np.eye(n)
    perm_r, perm_c = rng.permutation(n), rng.permutation(n)
    blocks = BlockTriangular(pattern[perm_r][:, perm_c])
    t = values[:, perm_r][:, :, perm_c][:, blocks.rows][:, :, blocks.cols]
    assert sorted(k for _, k in blocks.blocks) == sorted(sizes)
    for o, k in blocks.blocks:
        assert not t[:, o : o + k, o + k :].any(), "permuted matrix is block lower-triangular"
    assert_close(
        blocks.inverse(t), np.linalg.inv(t), rtol=1e-12, what="block inverse, random pattern"
    )
    with pytest.raises(LegPinError, match="structurally singular"):
        BlockTriangular(np.array([[True, True], [False, False]]))


def test_bordered_pantograph_block_matches_dense(dyn):
    """The pantograph's 8 x 8 block is inverted through a 2 x 2 border around three 2 x 2 blocks;
    on random values with its pattern it matches numpy.linalg.inv, and a sample whose interior
    pivot is nearly singular (the block itself regular) falls back to the pivoting inverse."""
    blocks = dyn._foot_index.blocks
    big = [i for i, (_, k) in enumerate(blocks.blocks) if k == 8]
    assert len(big) == 1
    o, k = blocks.blocks[big[0]]
    bordered = blocks.bordered[big[0]]
    assert bordered is not None and bordered.interior_size == 6
    assert [size for _, size in bordered.interior.blocks] == [2, 2, 2]
    pattern = blocks.pattern[o : o + k, o : o + k]
    rng = np.random.default_rng(11)
    d = np.where(pattern, rng.normal(size=(6, k, k)), 0.0)
    first = bordered.interior.blocks[0][0]
    d[5, first : first + 2, first : first + 2] = [
        [1.0, 2.0],
        [1.0, 2.0 + 1e-9],
    ]  # interior pivot cond ~1e10
    assert np.linalg.cond(d[5]) < 1e12, "the block itself stays regular"
    scale = np.abs(d).reshape(6, -1).max(axis=1)
    assert_close(bordered.inverse(d, scale), np.linalg.inv(d), rtol=1e-10, what="bordered inverse")
    assert_close(
        bordered.inverse(d[:5], scale[:5]),
        np.linalg.inv(d[:5]),
        rtol=1e-12,
        what="bordered, good pivots",
    )


def test_row_program_inverts_like_the_batched_form(dyn):
    """The foot map's inverse written out entry by entry (RowInverse, what the pipeline runs) equals
    the batched block form to round-off on random values with the map's pattern; a sample with a
    poorly conditioned interior pivot is inverted again by the batched form (bit for bit its
    answer), and a singular diagonal block gives non-finite entries the singularity check flags."""
    blocks, index = dyn._foot_index.blocks, dyn._foot_index
    rows = RowInverse(blocks, index.t_dst)
    assert rows.program.registers < 200 < len(rows.program.ops) < 1000  # rows reused, zeros skipped
    rng = np.random.default_rng(5)
    n = 9
    values = rng.normal(size=(n, len(index.t_dst)))
    t = np.zeros((n, 225))
    t[:, index.t_dst] = values
    t = t.reshape(n, 15, 15) + 3.0 * np.eye(15)  # the diagonal is structural: regular blocks
    values = t.reshape(n, -1)[:, index.t_dst]
    o = next(o for o, k in blocks.blocks if k == 8)
    first = o + blocks.bordered[[k for _, k in blocks.blocks].index(8)].interior.blocks[0][0]
    t[4, first : first + 2, first : first + 2] = [[1.0, 2.0], [1.0, 2.0 + 1e-9]]
    values[4] = t[4].reshape(-1)[index.t_dst]
    t[7, 0, 0] = values[7, list(index.t_dst).index(0)] = 0.0  # the hip-roll block: singular
    scale = np.abs(t).reshape(n, -1).max(axis=1)
    batched, written_out = blocks.inverse(t, scale), rows(values, scale)
    regular = [i for i in range(n) if i != 7]
    assert_close(written_out[regular], batched[regular], rtol=1e-13, what="row program")
    assert_close(written_out[regular], np.linalg.inv(t[regular]), rtol=1e-9, what="vs dense")
    assert np.array_equal(written_out[4], batched[4])  # inverted again by the batched form
    assert not np.isfinite(written_out[7]).all()
    assert not np.isfinite(condition_estimate(t[7:8], written_out[7:8])).any()


def test_row_programs_compute_the_entries_and_the_drift(dyn):
    """The pipeline's Jacobian entries (EntryProgram) are those of the batched form kept for
    jacobians_at, bit for bit; its acceleration right-hand side (DriftProgram) is Pinocchio's:
    [-R_leg^T (gamma_1 - gamma_2) of the kept loop rows; R_leg^T (a - gamma_foot)] with gamma the
    frames' classical accelerations at qddot = 0 (pin.getFrameClassicalAcceleration)."""
    feet = random_reachable_feet(12, seed=21)
    rng = np.random.default_rng(21)
    v, a = rng.normal(scale=0.4, size=feet.shape), rng.normal(scale=4.0, size=feet.shape)
    fm = dyn._foot_map(feet)
    vals_hip, flat_leg = dyn._entry_values(
        dyn.joint_jacobians(fm.q), fm.pts, fm.c, fm.s
    )  # the batched form
    assert np.array_equal(fm.leg, flat_leg.T)
    assert np.array_equal(
        fm.foot_hip, vals_hip.transpose(1, 0, 2).reshape(len(feet), -1).T[dyn._index.jfoot_src]
    )
    qdot = (fm.z @ v[:, :, None])[:, :, 0]
    rhs = dyn._drift(fm.jac, qdot, fm.pts, fm.c, fm.s, a)
    model, data = dyn.leg.model, dyn.leg.model.createData()
    expected = np.empty_like(rhs)
    for i in range(len(feet)):
        pin.forwardKinematics(model, data, fm.q[i], qdot[i], np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        gamma = [
            pin.getFrameClassicalAcceleration(model, data, fa, LWA).linear
            - pin.getFrameClassicalAcceleration(model, data, fb, LWA).linear
            for fa, fb in _frame_ids(dyn.leg)
        ]
        gamma.append(
            pin.getFrameClassicalAcceleration(model, data, dyn.leg.foot_frame_id, LWA).linear - a[i]
        )
        c, s = fm.c[i], fm.s[i]
        leg_axes = [np.array([g[0], c * g[1] + s * g[2], c * g[2] - s * g[1]]) for g in gamma]
        expected[i] = -np.concatenate(leg_axes)[[*dyn.kept_rows, 18, 19, 20]]
    scale = np.abs(expected).max()
    assert_close(rhs, expected, atol=10 * FILE_GEOMETRY_RTOL * scale, what="drift right-hand side")


def test_tau_is_unique_and_the_constrained_equation_holds(dyn, case):
    (p, v, a, f), res = case
    model = dyn.leg.model  # the loaded model itself, not the copy inside LegDynamics
    data = model.createData()
    cmodels = dyn.leg.constraint_models
    cdatas = [cm.createData() for cm in cmodels]
    scale = np.abs(res.tau).max()
    assert_close(
        res.residual, np.zeros_like(res.residual), atol=1e-11 * scale, what="residual of the result"
    )
    rng = np.random.default_rng(9)
    worst_tau_null, worst_residual = 0.0, 0.0
    for i in range(len(p)):
        # Everything from Pinocchio alone: rnea, the foot frame Jacobian, the LOCAL constraint
        # Jacobian.
        b = pin.rnea(model, data, res.q[i], res.qdot[i], res.qddot[i])
        pin.computeJointJacobians(model, data, res.q[i])
        pin.updateFramePlacements(model, data)
        b = b - pin.getFrameJacobian(model, data, dyn.leg.foot_frame_id, LWA)[:3].T @ f[i]
        for cm, cd in zip(cmodels, cdatas, strict=True):
            cm.calc(model, data, cd)
        jc_pin = pin.getConstraintsJacobian(model, data, cmodels, cdatas)
        r_leg = data.oMi[model.getJointId("hip_roll")].rotation
        lam_local = np.concatenate(
            [
                (data.oMi[cm.joint1_id] * cm.joint1_placement).rotation.T
                @ r_leg
                @ res.lam[i, 3 * k : 3 * k + 3]
                for k, cm in enumerate(cmodels)
            ]
        )
        s_t = np.zeros((model.nv, 3))
        s_t[dyn.idx_v, np.arange(3)] = 1.0
        kkt = np.hstack([s_t, jc_pin.T])  # [S^T, J_c^T], 15 x 21, rank 15
        x = np.concatenate([res.tau[i], lam_local])
        worst_residual = max(worst_residual, float(np.abs(kkt @ x - b).max()))
        # Its null space (6 = 21 - 15) has no tau component: tau is unique, lambda is not.
        _, sv, vt = np.linalg.svd(kkt)
        assert sv[14] > 1e-3 * sv[0]
        null = vt[15:].T
        assert null.shape[1] == 6
        worst_tau_null = max(worst_tau_null, float(np.abs(null[:3]).max()))
        other = x + null @ rng.normal(
            scale=1000.0, size=6
        )  # another loop-force solution, > 100 N away
        assert float(np.abs(other[3:] - lam_local).max()) > 100.0
        assert_close(kkt @ other, b, atol=1e-9 * scale, what="equation with the other loop forces")
        assert_close(other[:3], res.tau[i], atol=1e-9 * scale, what="tau of the other solution")
        # Least squares on the full system (minimum norm) returns the same tau.
        lsq = np.linalg.lstsq(kkt, b, rcond=None)[0]
        assert_close(lsq[:3], res.tau[i], atol=1e-10 * scale, what="tau, least squares")
    assert worst_residual <= 1e-11 * scale, worst_residual
    assert worst_tau_null <= 1e-12, worst_tau_null


def test_constraint_dynamics_returns_the_foot_acceleration(dyn, case):
    (p, v, a, f), res = case
    fwd = dyn.forward_dynamics(res.q, res.qdot, res.tau, f)
    assert_close(
        fwd.foot_acceleration, a, rtol=1e-8, what="pin.constraintDynamics foot acceleration"
    )
    assert_close(fwd.qddot, res.qddot, rtol=1e-8, what="pin.constraintDynamics qddot")
    assert (fwd.iterations <= 10).all()
    # rneaInParallel with two threads gives the same forces.
    two = LegDynamics(dyn.leg, dyn.params, num_threads=2).inverse_dynamics(p, v, a, f)
    assert_close(two.tau, res.tau, atol=0.0, what="tau, two rnea threads")
    # Without the ground force the foot does not follow the trajectory: the check is not vacuous.
    free = dyn.forward_dynamics(res.q, res.qdot, res.tau)
    assert np.abs(free.foot_acceleration - a).max() > 1.0


def test_power_balance(dyn):
    """sum tau_j ldot_j + F_ground . v = d(T + U)/dt, T and U from Pinocchio, d/dt by central
    differences of step h = 1e-5 s (truncation h^2/6 |E'''| ~ 1e-7 W, round-off ~ 1e-16 |E| / h ~
    1e-10 W)
    against powers of ~1e3 W that cancel to |dE/dt| ~ 20 W."""
    t = T_SAMPLES[::3]
    h = 1e-5
    p, v, a, f = sinusoid(t)
    res = dyn.inverse_dynamics(p, v, a, f)
    power = np.einsum("ij,ij->i", res.tau, res.ldot) + np.einsum("ij,ij->i", f, v)
    energy = []
    for dt in (-h, h):
        pp, vv, aa, ff = sinusoid(t + dt)
        r = dyn.inverse_dynamics(pp, vv, aa, ff)
        energy.append(dyn.kinetic_energy(r.q, r.qdot) + dyn.potential_energy(r.q))
    de_dt = (energy[1] - energy[0]) / (2 * h)
    scale = max(np.abs(res.tau * res.ldot).max(), np.abs(f * v).max())
    assert scale > 100.0  # the cylinders and the ground do real work; most of it cancels
    assert_close(power, de_dt, atol=1e-8 * scale, what="power balance [W]")


def test_energies_and_foot_mass_matrix(dyn, case):
    (p, v, _, _), res = case
    kin = dyn.kinetic_energy(res.q, res.qdot)
    d = dyn.foot_mass_matrix(p)
    assert_close(d, np.swapaxes(d, 1, 2), atol=0.0, rtol=1e-14, what="D symmetric")
    assert (np.linalg.eigvalsh(d) > 0).all()
    assert_close(0.5 * np.einsum("ni,nij,nj->n", v, d, v), kin, rtol=1e-12, what="T = 1/2 v^T D v")
    m = dyn.mass_matrix(res.q)
    assert_close(
        0.5 * np.einsum("ni,nij,nj->n", res.qdot, m, res.qdot),
        kin,
        rtol=1e-12,
        what="T = 1/2 qd^T M qd",
    )
    # U = g sum m_i z_Ci: total mass 16.75 kg, every centre of mass below the hip.
    u = dyn.potential_energy(res.q)
    assert (u < 0).all() and (u > -16.75 * dyn.params.gravity * 4 * dyn.params.geometry.l).all()


def test_velocity_map_against_finite_differences(dyn):
    feet = random_reachable_feet(20, seed=12)
    gv = dyn.velocity_map(feet)
    # Far from the singularity threshold everywhere in the workspace.
    wide = random_reachable_feet(400, seed=13)
    fm = dyn._foot_map(wide)
    gv_wide = fm.z[:, dyn.idx_v]
    assert condition_estimate(fm.t, fm.t_inv).max() < 1e2
    assert condition_estimate(gv_wide, np.linalg.inv(gv_wide)).max() < 1e3
    h = 1e-6
    fd = np.empty_like(gv)
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        fd[:, :, j] = (
            inverse_kinematics(feet + step).lengths - inverse_kinematics(feet - step).lengths
        ) / (2 * h)
    assert_close(gv, fd, atol=1e-8, what="GV_pin vs central differences of the analytic lengths")


@pytest.mark.parametrize(
    "spec",
    [
        GaitSpec(),
        GaitSpec(
            direction="straight", step_m=0.6, lift_m=0.15, swing_s=0.7, stance_s=1.3, load_n=800.0
        ),
    ],
    ids=["validation", "straight"],
)
def test_agrees_with_the_hand_derived_model(dyn, spec):
    """GV, D, T, U and tau against leg_pin.dynamics.hand along whole gaits, <= 1e-9 relative to the
    largest |value| of each quantity."""
    traj = gait_trajectory(spec, samples=101)
    res = dyn.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground)
    hand = lagrangian.inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground, dyn.params)
    assert_close(res.tau, hand.tau, rtol=1e-9, what="tau")
    assert_close(res.ldot, hand.ldot, rtol=1e-9, what="l_dot")
    assert_close(
        dyn.velocity_map(traj.p),
        lagrangian.velocity_model(traj.p, dyn.params).GV,
        rtol=1e-9,
        what="GV",
    )
    assert_close(
        dyn.foot_mass_matrix(traj.p),
        lagrangian.mass_matrix(traj.p, dyn.params),
        rtol=1e-9,
        what="D",
    )
    assert_close(
        dyn.kinetic_energy(res.q, res.qdot),
        lagrangian.kinetic_energy(traj.p, traj.v, dyn.params),
        rtol=1e-9,
        what="T",
    )
    assert_close(
        dyn.potential_energy(res.q),
        lagrangian.potential_energy(traj.p, dyn.params),
        rtol=1e-9,
        what="U",
    )


def test_bad_input_names_the_sample(dyn, case):
    (p, v, a, f), res = case
    for name, arrays in (
        ("foot position p", (p, v, a, f)),
        ("foot velocity v", (p, v, a, f)),
        ("foot acceleration a", (p, v, a, f)),
        ("ground force f_ground", (p, v, a, f)),
    ):
        k = (
            "foot position p",
            "foot velocity v",
            "foot acceleration a",
            "ground force f_ground",
        ).index(name)
        bad = [x.copy() for x in arrays]
        bad[k][7, 1] = np.nan
        with pytest.raises(WorkspaceError, match=r"sample 7\b") as err:
            dyn.inverse_dynamics(*bad)
        assert name.split()[0] in str(err.value) and isinstance(err.value, LegPinError)
    with pytest.raises(WorkspaceError, match=r"expected shape"):
        dyn.inverse_dynamics(p[:, :2], v, a, f)
    with pytest.raises(WorkspaceError, match=r"expected shape \(30, 3\)"):
        dyn.inverse_dynamics(p, v[:-1], a, f)
    far = p.copy()
    far[4] = [0.0, 0.0, -0.2]  # theta = 79 deg > theta_max: pantograph folded too far
    with pytest.raises(WorkspaceError, match=r"sample 4\b"):
        dyn.inverse_dynamics(far, v, a, f)
    with pytest.raises(WorkspaceError, match=r"sample 0\b"):
        dyn.inverse_dynamics(np.array([[0.0, 0.0, 0.5]]), v[:1], a[:1], f[:1])
    q_bad = res.q.copy()
    q_bad[3, 2] = np.inf
    with pytest.raises(WorkspaceError, match=r"q: sample 3\b"):
        dyn.forward_dynamics(q_bad, res.qdot, res.tau, f)
    with pytest.raises(WorkspaceError, match=r"expected shape"):
        dyn.kinetic_energy(res.q[:, :14], res.qdot)


def test_singular_configuration_is_reported(dyn, params):
    """Near the lower cylinder's dead point (l4 -> l6 - l5 = stroke_min: O, D, C aligned) the
    actuation map GV degenerates: reported as a SingularityError naming the sample, like the
    hand-derived model does, instead of huge forces. 1e-12 m from it both models still answer."""
    lengths = np.array(
        [[0.30, 0.30, 0.30], [0.30, 0.255 + 1e-12, 0.30], [0.32, 0.255 + 1e-15, 0.28]]
    )
    assert params.geometry.l6 - params.geometry.l5 == pytest.approx(
        params.limits.stroke_min, abs=1e-15
    )
    feet = forward_kinematics(lengths, params).foot
    zero = np.zeros_like(feet)
    ok = dyn.inverse_dynamics(feet[:2], zero[:2], zero[:2])
    hand = lagrangian.inverse_dynamics(feet[:2], zero[:2], zero[:2], params=params)
    assert_close(ok.tau, hand.tau, rtol=1e-6, what="tau 1e-12 m from the dead point")
    with pytest.raises(SingularityError, match=r"sample 2\b.*actuation map GV"):
        dyn.inverse_dynamics(feet, zero, zero)
    with pytest.raises(SingularityError):
        lagrangian.inverse_dynamics(feet, zero, zero, params=params)
    # A degenerate foot map (singular diagonal block) gives a non-finite estimate, also reported.
    t = np.broadcast_to(np.eye(15), (2, 15, 15)).copy()
    t[1, 5, 5] = 0.0
    cond = condition_estimate(t, dyn._foot_index.blocks.inverse(t))
    assert cond[0] == 1.0 and not np.isfinite(cond[1])
    with pytest.raises(SingularityError, match="sample 1"):
        check_singular(cond, "test map", np.zeros((2, 3)))


def test_results_do_not_depend_on_the_chunk_size(leg, params, case):
    """The pipeline runs in chunks of samples; the samples are independent, so any chunk size gives
    the same numbers bit for bit, and an error in a later chunk names the sample's index in the
    whole input."""
    (p, v, a, f), whole = case
    chunked = LegDynamics(leg, params, chunk_samples=7)  # 30 samples: chunks of 7, 7, 7, 7, 2
    res = chunked.inverse_dynamics(p, v, a, f)
    for name in ("tau", "lam", "q", "qdot", "qddot", "lengths", "ldot", "residual", "rnea"):
        assert np.array_equal(getattr(res, name), getattr(whole, name)), name
    traj = chunked.joint_trajectory(p, v, a)
    for name in ("q", "qdot", "qddot", "z_map", "foot_jacobian", "loop_entries"):
        assert np.array_equal(getattr(traj, name), getattr(whole.trajectory, name)), name
    assert np.array_equal(traj.loop_jacobian, whole.trajectory.loop_jacobian)
    far = p.copy()
    far[23] = [0.0, 0.0, -0.2]  # in the fourth chunk
    with pytest.raises(WorkspaceError, match=r"sample 23\b"):
        chunked.inverse_dynamics(far, v, a, f)
    with pytest.raises(LegPinError, match="chunk_samples"):
        LegDynamics(leg, params, chunk_samples=0)


def test_solver_comparison_solves_the_same_systems():
    """The benchmark of the block-triangular inverse against batched numpy.linalg.solve compares
    like with like: both give the same Z columns, solves and singularity estimates."""
    from leg_pin.dynamics.pinocchio._solver_comparison import compare

    m = compare(samples=40, repeats=1)
    assert m["max_rel_difference"] <= 1e-13
    assert m["block_ms"] > 0.0 and m["dense_solve_ms"] > 0.0
