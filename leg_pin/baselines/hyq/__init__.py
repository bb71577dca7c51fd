"""Serial-leg baseline: a hip-fixed leg of IIT's HyQ (HAA, HFE, KFE) on the hybrid leg's foot task.

Model. ``hyq_no_sensors.urdf`` of the ``example-robot-data`` package (located by
:func:`find_hyq_urdf`) is loaded with ``pin.buildModelFromUrdf`` (kinematics and inertia only, no
geometry, so meshes are never opened) with its trunk fixed in the world; every joint but the chosen
leg's three is locked at 0 with ``pin.buildReducedModel``. The leg is then a 3-DOF serial chain:
hip abduction/adduction (HAA, roll about the trunk's X axis), hip and knee flexion/extension (HFE,
KFE, parallel pitch axes). The foot point is the origin of the ``<leg>_foot`` frame (centre of the
foot sphere). Joint damping in the URDF (0.1 N m s/rad) is not part of ``pin.rnea`` and is ignored,
as the hybrid leg's model ignores friction.

Hip frame. Origin at the HAA joint, axes of the trunk (X forward, Y left, Z up) — the counterpart
of the hybrid leg's hip frame (origin O on the roll axis, same axes). At q = 0 HyQ's leg hangs
straight down below the HAA axis (HFE 0.08 m below it, thigh 0.35 m, shank 0.346 m).

Nominal foot point. The gait (:mod:`leg_pin.motion.gait`) is centred on (0, 0, -height) in the hip
frame. For HyQ the height is the depth of the foot right below the HAA joint with the knee flexed to
the middle of its URDF range (|KFE| = (0.349 + 2.443)/2 = 1.396 rad, 80 deg); it gives 0.613 m. Why:
the hybrid leg's nominal point (0.80 m) is at 0.80 of its longest reach (1.005 m, pantograph at its
15 deg limit) with the pantograph half-angle (39.7 deg) inside its 15-75 deg range; HyQ's mid-range
knee puts the foot at 0.80 of its longest reach from the HAA axis (0.765 m, knee at its 0.349 rad
limit), so both legs can lengthen and shorten by comparable fractions about their nominal point. The
foot right below the hip mirrors the hybrid leg's path, centred below its hip O: the vertical load
then has no lever arm about the hip pitch axis and all of it about the knee. HyQ's own ``standing``
posture in the package's SRDF (knee 1.5 rad, 0.589 m) is close to it; pass ``knee_flexion_rad=1.5``
to :func:`load_hyq_leg` for it, or set the gait's ``height_m`` directly.

Out of reach. HyQ's leg is shorter than the hybrid leg (0.696 m of links against 1.04 m); every foot
point is checked against the URDF's joint limits and the leg's geometric reach and a gait that
leaves them raises :class:`~leg_pin.errors.WorkspaceError` naming the time, the point and the limit.
Nothing is clipped; :func:`max_step` finds the longest step HyQ can walk with a given lift.

Dynamics. q from the closed-form inverse kinematics (:mod:`leg_pin.baselines.hyq._kinematics`),
polished by Newton on the Pinocchio model; q_dot = J^-1 v, q_ddot = J^-1 (a - J_dot q_dot) with J
the foot's linear Jacobian (LOCAL_WORLD_ALIGNED) and J_dot q_dot Pinocchio's classical acceleration
of the foot at q_ddot = 0; tau = rnea(q, q_dot, q_ddot) - J^T F with F the force of the ground on
the foot ((0, 0, load) in stance), the same convention as the hybrid leg's
``tau = GV^-T (f - f_ground)``.

Comparison (:func:`compare_with_hybrid`). HyQ's efforts are joint torques [N m], the hybrid leg's
are cylinder forces [N]: they are reported side by side but are not comparable. Power [W], energy
[J] and the energy index eta = PE / (m g L1) (paper eq. 107-108, PE = 4 legs x integral of
sum_j |tau_j rate_j| dt over one period, m g = 2400 N, L1 = step) are. The 1200 N stance load is
about 2.8 times what HyQ itself (86.8 kg in this URDF) puts on each of its two stance legs in a
trot; its knee torque then exceeds the URDF's 150 N m effort limit, which is reported, not enforced.
The trapezoidal rule on the uniform gait grid is used for both legs (peaks need the grid's exact
touchdown instant); with 2001 samples per period eta changes by < 1e-5 relative when doubled.

Modules: :mod:`.leg` (the model, inverse kinematics, joint motion, inverse dynamics), :mod:`.gait`
(a gait's dynamics, the longest step, actuator figures, the energy-index sweeps), :mod:`.compare`
(the comparison with the hybrid leg and its Markdown table); ``_files`` locates the URDF,
``_kinematics`` is the closed-form position kinematics.
"""

from __future__ import annotations

from ._files import HYQ_URDF_ENV, HYQ_URDF_NAME, find_hyq_urdf, hyq_package_dir
from .compare import (
    ACTUATORS_HYBRID,
    ComparisonRow,
    compare_with_hybrid,
    comparison_markdown,
    hybrid_actuators,
)
from .gait import (
    ActuatorSummary,
    HyQGait,
    actuator_summary,
    energy_sweep_specs,
    gait_dynamics,
    hyq_spec,
    max_step,
)
from .leg import (
    LEG_NAMES,
    SRDF_STANDING_KNEE_FLEXION_RAD,
    HyQLeg,
    JointMotion,
    foot_position,
    hyq_inverse_dynamics,
    hyq_inverse_kinematics,
    joint_motion,
    load_hyq_leg,
)

__all__ = [
    "ACTUATORS_HYBRID",
    "HYQ_URDF_ENV",
    "HYQ_URDF_NAME",
    "LEG_NAMES",
    "SRDF_STANDING_KNEE_FLEXION_RAD",
    "ActuatorSummary",
    "ComparisonRow",
    "HyQGait",
    "HyQLeg",
    "JointMotion",
    "actuator_summary",
    "compare_with_hybrid",
    "comparison_markdown",
    "energy_sweep_specs",
    "find_hyq_urdf",
    "foot_position",
    "gait_dynamics",
    "hybrid_actuators",
    "hyq_inverse_dynamics",
    "hyq_inverse_kinematics",
    "hyq_package_dir",
    "hyq_spec",
    "joint_motion",
    "load_hyq_leg",
    "max_step",
]
