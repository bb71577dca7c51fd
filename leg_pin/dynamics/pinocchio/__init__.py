"""The Pinocchio constrained model of the leg (registry name ``"pinocchio"``).

Inverse and forward dynamics.

Given a foot trajectory (p, v, a) in the hip frame and the force of the ground on the foot, this
package builds constraint-consistent joint trajectories of the closed-loop model of
:func:`~leg_pin.loaders.load_pinocchio` and solves for the three cylinder forces. Everything is
batched
over samples: arrays are (N, ...), SI units, hip frame unless stated otherwise.

Modules: :mod:`.kinematics` (:class:`LegKinematics`: position, velocity and acceleration levels),
:mod:`.actuation` (:func:`actuation_forces`, the actuation solve tau = GV^-T Z^T b, also used by the
quadruped), :mod:`.leg_dynamics` (:class:`LegDynamics`: inverse and forward dynamics, energies,
foot-coordinate maps), :mod:`.results` (result types), :mod:`.model` (:class:`PinocchioModel`, the
registry adapter); private: ``_batch`` (batched helpers, :func:`rnea_batch`), ``_constraint_index``
(which Jacobian entries are computed and where they go), ``_block_triangular`` (the block-triangular
form and its batched inverse), ``_row_program`` (the per-sample algebra below written out as
straight-line programs over rows of samples).

Position level
    q comes from the analytic pose (:func:`~leg_pin.model.configuration.configuration_from_pose`,
    every loop closed to round-off).

Velocity level
    One ``pin.computeJointJacobians`` call per sample gives the world-frame joint Jacobian J
    (column k: the spatial motion of joint k, linear part at the hip origin O). A point P
    carried by body j moves with ``J_P qdot``, ``J_P = J_lin - [P]x J_ang`` restricted to the
    columns supporting j (what ``pin.getFrameJacobian(..., LOCAL_WORLD_ALIGNED)`` returns). Each
    loop k is a pin shared by two bodies whose frames coincide at the mechanism point P_k (taken
    from the analytic pose; at construction each loop's frames are matched to a mechanism point
    against Pinocchio's frame placements, and the tests compare the Jacobians with
    ``pin.getConstraintsJacobian`` and ``pin.getFrameJacobian`` to round-off); its
    rows ``J_c,k = R_leg^T (J_P,1 - J_P,2)`` are expressed in the leg-frame axes (the hip frame
    rolled by the hip roll phi). Every loop is planar, so one row per loop, along its plane
    normal, is identically zero (18 rows, rank 12): leg-frame y for the five loops of the leg
    plane, x for the swing-cylinder loop K (lateral plane x = x_M). These rows are located, not
    assumed: at construction the row of each loop that vanishes at several configurations is
    found and the remaining 12 are checked to be independent. With the foot rows,

        A qdot = [J_sel; R_leg^T J_foot] qdot = [0; R_leg^T v],   Z = A^-1[:, 12:] R_leg^T,

    qdot = Z v: Z maps the foot velocity (hip axes) to qdot (J_c Z = 0, J_foot Z = I).

Acceleration level
    The classical acceleration of P at qddot = 0 (the drift) is
    ``gamma_P = a_j + alpha_j x P + omega_j x v_P``: (a_j, alpha_j) is body j's spatial
    acceleration at O at qddot = 0, ``sum_{k in support(j)} dJ_k qdot_k``, with
    ``dJ_k = V_parent(k) x J_k`` (spatial cross product, V the bodies' spatial velocities from J
    and qdot). This is Pinocchio's ``data.dJ`` of ``computeJointJacobiansTimeVariation`` (the
    tests compare the two to round-off), here obtained without a second Pinocchio pass. Then

        A qddot = [-gamma_sel; R_leg^T (a - gamma_foot)].

    Drift terms are used rather than a particular solution of ``pin.constraintDynamics`` plus a
    null-space correction because they are exact (no proximal iterations) and cost no extra
    Pinocchio call; ``pin.constraintDynamics`` stays as the independent forward check.

    A is block lower-triangular up to a permutation of rows and columns (the hip roll, the swing
    loop, the pantograph, and each planar cylinder loop form separate blocks), found once at
    construction from its sparsity (:mod:`._block_triangular`); A^-1 is then built
    block by block (one 8x8 block, inverted through a 2x2 border around three 2x2 rhombus blocks;
    the rest 1x1 and 2x2), cheaper than batched dense solves
    (docs/results.md#the-block-inverse-of-the-foot-coordinate-map). Entries outside that structure
    are exact zeros or round-off (|x| <= 1e-12 of the largest entry, checked on every call). Which
    entries of the Jacobians are computed and where they go is worked out once, at construction
    (:mod:`._constraint_index`).

Batching
    Every step is batched over samples, in chunks of :data:`CHUNK_SAMPLES` (the samples are
    independent: any chunk size gives the same numbers bit for bit). The per-sample algebra
    between the Pinocchio calls -- the Jacobian entries, A^-1 and Z, the drift terms, the
    actuation and loop-force solves -- is written out once at construction, entry by entry
    without the structural zeros, and run one numpy call per scalar operation on rows of all the
    samples (``_row_program``: ~3,000 operations, ~2.5 µs a sample, where the same algebra as
    batched products of small matrices took ~6 µs). Sums over a body's supporting joints walk
    the tree rather than multiplying by a 0/1 matrix, so no large BLAS call starts BLAS threads.
    Measured: docs/results.md#pinocchio-inverse-dynamics-per-sample.

Dynamics
    ``pin.rneaInParallel`` (one call for all samples) gives b0 = rnea(q, qdot, qddot). With S the
    selection of the three cylinder coordinates (upper AB, lower CD, swing KN),

        S^T tau + J_c^T lam = b0 - J_foot^T F_ground = b.

    [S^T, J_sel^T] is square and regular away from singularities, so tau and the 12 in-plane loop
    forces are unique; the six plane-normal components of lam multiply zero rows of J_c and are
    undetermined (returned as 0). Projecting on Z (J_c Z = 0): ``GV^T tau = Z^T b`` with
    ``GV = S Z`` (l_dot = GV v), so ``tau = GV^-T Z^T b`` (:func:`actuation_forces`, which the
    quadruped uses; the single leg runs the same solve as a row program); the loop
    forces solve ``A^T [lam_sel; 0] = b - S^T tau``. tau > 0 pushes the cylinder apart (it is the
    generalised force on the prismatic coordinate = cylinder length). lam_k is the force on the body
    of the loop's first frame from the body of its second frame, leg-frame axes [N].

Forward direction
    :meth:`LegDynamics.forward_dynamics` feeds ``S^T tau + J_foot^T F_ground`` to
    ``pin.constraintDynamics`` (proximal settings: the zero rows make its plain Cholesky
    singular) and returns qddot and Pinocchio's classical foot acceleration.

Energies and foot-coordinate maps
    ``pin.computeKineticEnergy`` and ``pin.computePotentialEnergy`` per sample; GV_pin = S Z and
    D_pin = Z^T M Z (M from ``pin.crba``) for comparison with the hand-derived model.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from ._batch import rnea_batch
    from .actuation import SINGULAR_CONDITION, actuation_forces
    from .kinematics import CHUNK_SAMPLES, LegKinematics
    from .leg_dynamics import LegDynamics
    from .model import PinocchioModel
    from .results import ForwardDynamicsResult, InverseDynamicsResult, JointTrajectory

#: Public name -> submodule that defines it.
_EXPORTS = {
    "rnea_batch": "_batch",
    "SINGULAR_CONDITION": "actuation",
    "actuation_forces": "actuation",
    "CHUNK_SAMPLES": "kinematics",
    "LegKinematics": "kinematics",
    "LegDynamics": "leg_dynamics",
    "PinocchioModel": "model",
    "ForwardDynamicsResult": "results",
    "InverseDynamicsResult": "results",
    "JointTrajectory": "results",
}

__all__ = [
    "CHUNK_SAMPLES",
    "SINGULAR_CONDITION",
    "ForwardDynamicsResult",
    "InverseDynamicsResult",
    "JointTrajectory",
    "LegDynamics",
    "LegKinematics",
    "PinocchioModel",
    "actuation_forces",
    "rnea_batch",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
