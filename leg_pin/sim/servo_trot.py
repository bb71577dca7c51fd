"""The quadruped trotting in MuJoCo: every leg's cylinders servoed along its trot foot path.

Model and servos as in :mod:`leg_pin.sim.stand` (nothing from leg_pin's dynamics is
fed forward). :func:`simulate_trot`: targets along each leg's trot foot path in its hip frame
(:func:`leg_pin.quadruped.trot.trot_motion`, trunk moving), contacts doing the rest; the result
(:class:`TrotResult`) holds how far the trunk goes, how much the stance feet slip, how much the
trunk tips, and the peak servo forces against the whole-robot inverse dynamics.
:func:`pinocchio_configurations` turns its samples into the configurations of the Pinocchio model of
the simulated robot (for a replay; a robot whose feet are not where MuJoCo had them is refused).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._util.mujoco import import_mujoco
from ..errors import QuadrupedMotionError, SimulationError, TrotError
from ..loaders.mujoco import mujoco_from_parameters
from ..model.description import joint_values
from ..model.kinematics import LegPose, inverse_kinematics
from ..model.quadruped import ClosedLoopQuadruped, quadruped_from_parameters
from ..model.quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    QuadrupedParameters,
    is_mirrored,
    load_quadruped_parameters,
)
from ..motion.trot import TrotSpec
from ..quadruped.dynamics import QuadrupedDynamics, peak_forces
from ..quadruped.trot import TrotMotion, trot_motion
from ._mujoco_quadruped import SAMPLE_S, MujocoQuadruped, check_span
from .stand import MAX_SETTLE_S

#: Most trot periods a run may simulate (any positive number up to it).
MAX_PERIODS = 20.0
#: Longest simulated trot, periods x period [s]: the controls of every time step are computed up
#: front (about 100 MB for 60 s at the 5e-5 s timestep), so this bounds memory and time (~2 min).
MAX_TROT_S = 60.0
#: Instants per period of the up-front workspace check of a trot's foot paths.
CHECK_INSTANTS = 401
#: Farthest a replayed foot may lie from where MuJoCo had it [m]. The feet hang on the kinematic
#: tree, so the Pinocchio model of the simulated robot puts them there to round-off, or within one
#: time step's travel for a record whose feet are the kinematics before the step's qpos (a swing
#: foot moves up to ~2 m/s: 0.1 mm in the precise model's 5e-5 s, 1.8 mm measured in the fast
#: model's 1 ms, some 4 mm in the 2 ms one); a robot with other hips or legs puts them decimetres
#: away.
SAME_ROBOT_TOL_M = 5e-3


@dataclass(frozen=True)
class TrotResult:
    """The quadruped trotting in MuJoCo.

    Attributes:
        trot: The trot.
        t: Instants, (N,) [s].
        trunk_position_m: Trunk centre, (N, 3) [m].
        trunk_rpy_rad: Trunk roll, pitch, yaw, (N, 3) [rad].
        foot_position_m: Foot points in the world, (N, 4, 3) [m].
        contact_force_n: Ground force on each foot, (N, 4, 3) [N].
        stance: Commanded stance of each leg, (N, 4).
        tau: Servo forces, (N, 4, 3) [N].
        qpos: MuJoCo qpos of every sample, (N, nq) (for a replay).
        peak_inverse_dynamics_n: Peak |tau| of the whole-robot inverse dynamics of the trot, (4, 3)
            [N].
        wall_s: Wall-clock time [s].
    """

    trot: TrotSpec
    t: np.ndarray
    trunk_position_m: np.ndarray
    trunk_rpy_rad: np.ndarray
    foot_position_m: np.ndarray
    contact_force_n: np.ndarray
    stance: np.ndarray
    tau: np.ndarray
    qpos: np.ndarray
    peak_inverse_dynamics_n: np.ndarray
    wall_s: float

    def distance_m(self) -> float:
        """Distance the trunk covered along the walking direction [m]."""
        axis = 0 if self.trot.direction == "straight" else 1
        return float(self.trunk_position_m[-1, axis] - self.trunk_position_m[0, axis])

    def planned_distance_m(self) -> float:
        """Distance the trot plans for the same time: 2 lambda per period (trunk moving) [m]."""
        return 2.0 * self.trot.step_m * float(self.t[-1] - self.t[0]) / self.trot.period_s

    def stance_slip_m(self) -> float:
        """Largest horizontal travel of a foot within one of its commanded stance phases [m]."""
        worst = 0.0
        for k in range(4):
            s = self.stance[:, k]
            edges = np.flatnonzero(np.diff(np.concatenate([[0], s.astype(int), [0]])))
            for a, b in zip(edges[::2], edges[1::2], strict=True):
                # leave the first and last 10 % of the stance out (touchdown, lift-off)
                margin = max(1, (b - a) // 10)
                seg = self.foot_position_m[a + margin : b - margin, k, :2]
                if len(seg) > 1:
                    worst = max(worst, float(np.linalg.norm(seg - seg[0], axis=1).max()))
        return worst

    def peak_tau_n(self) -> np.ndarray:
        """Peak |servo force| per leg and cylinder, (4, 3) [N]."""
        return np.abs(self.tau).max(axis=0)


def _rpy(quat_wxyz: np.ndarray) -> np.ndarray:
    w, x, y, z = quat_wxyz
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([roll, pitch, yaw])


def check_trot_run(
    trot: TrotSpec, periods: float, params: QuadrupedParameters | None = None
) -> float:
    """Check a trot run before any simulation: the periods, the simulated time, the feet's paths.

    Cheap (one period of foot paths at :data:`CHECK_INSTANTS` instants), so a command calls it
    before the standing test as well.

    Args:
        trot: The trot.
        periods: Periods to simulate, in (0, :data:`MAX_PERIODS`].
        params: Quadruped parameters, legs included (library default, when omitted: the packaged
            ``quadruped.yaml`` with the packaged leg; a robot of your own must be passed).

    Returns:
        ``periods`` as a float.

    Raises:
        SimulationError: Bad periods, or periods x period beyond :data:`MAX_TROT_S`.
        TrotError: Not a :class:`~leg_pin.motion.trot.TrotSpec`.
        ClearanceError: Legs interfering at the trot's nominal stance.
        WorkspaceError: A foot path outside its leg's workspace.
    """
    periods = check_span(periods, 0.0, MAX_PERIODS, "trot periods", "periods", lo_open=True)
    if not isinstance(trot, TrotSpec):
        raise TrotError(f"trot must be a leg_pin.motion.trot.TrotSpec, got {trot!r}")
    simulated = periods * trot.period_s
    if simulated > MAX_TROT_S:
        raise SimulationError(
            f"trot of {periods:g} periods x {trot.period_s:g} s = {simulated:g} s simulated: "
            f"the limit is {MAX_TROT_S:g} s (fewer --periods or a shorter --period)"
        )
    trot_motion(
        trot, np.linspace(0.0, trot.period_s, CHECK_INSTANTS), params or load_quadruped_parameters()
    )
    return periods


def _hip_frame_ik(leg: str, p: np.ndarray, params: QuadrupedParameters) -> LegPose:
    """Inverse kinematics of one leg's hip-frame foot points (a right leg through the mirror)."""
    return inverse_kinematics(p @ MIRROR_Y if is_mirrored(leg) else p, params.leg)


def _servo_controls(
    motion: TrotMotion, q: MujocoQuadruped, params: QuadrupedParameters
) -> tuple[np.ndarray, np.ndarray]:
    """Cylinder lengths along the trot and the servo controls tracking them, both (steps, 4, 3) [m].

    The control is the target length plus the damping term's lead
    (kv / kp) l_dot, so that the servo force kp (l_target - l) + kv (ldot_target - ldot) damps the
    velocity error only.
    """
    t_steps = motion.t
    lengths = np.empty((t_steps.size, 4, 3))
    for k, leg in enumerate(LEG_NAMES):
        lengths[:, k] = _hip_frame_ik(leg, motion.feet[leg].p, params).lengths
    ldot = np.gradient(lengths, t_steps, axis=0, edge_order=2)
    return lengths, lengths + (q.kv / q.kp) * ldot


def _planned_forces(
    trot: TrotSpec, t_steps: np.ndarray, per_sample: int, params: QuadrupedParameters
) -> np.ndarray:
    """The whole-robot inverse dynamics' cylinder forces of the trot at every step, (S, 4, 3) [N].

    Evaluated at the recorded samples and interpolated linearly between them (the hydraulic
    impedance's feed-forward).
    """
    t_samples = t_steps[::per_sample]
    motion = trot_motion(trot, t_samples, params, trunk="moving")
    tau = QuadrupedDynamics(quadruped_from_parameters(params)).inverse_dynamics(motion).tau
    flat = tau.reshape(t_samples.size, -1)
    out = np.stack([np.interp(t_steps, t_samples, flat[:, k]) for k in range(flat.shape[1])], 1)
    return out.reshape(t_steps.size, 4, 3)


def _start_pose(q: MujocoQuadruped, motion: TrotMotion, params: QuadrupedParameters) -> None:
    """Every leg's joints at its first trot sample (trunk above, as the model's reset left it)."""
    m, d = q.robot.model, q.robot.data
    for leg in LEG_NAMES:
        pose = _hip_frame_ik(leg, motion.feet[leg].p[:1], params)
        for name, value in joint_values(pose, params.leg).items():
            d.qpos[m.joint(f"{leg}_{name}").qposadr[0]] = value[0]


def _record(
    q: MujocoQuadruped,
    plan: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    n: int,
    per_sample: int,
) -> dict[str, np.ndarray]:
    """Step the servoed trot, recording n samples every per_sample steps.

    Positions are relative to the start. ``plan``: (servo controls, lengths, rates, planned
    forces) per step.
    """
    mujoco = import_mujoco()
    m, d = q.robot.model, q.robot.data
    start_xy = d.qpos[:2].copy()
    rec: dict[str, list] = {name: [] for name in ("trunk", "rpy", "feet", "contact", "tau", "qpos")}
    ctrl, lengths, rates, planned = plan
    for i in range(n):
        if i:
            steps = slice((i - 1) * per_sample, i * per_sample)
            q.follow(per_sample, ctrl[steps], lengths[steps], rates[steps], planned[steps])
        d.ctrl[q.servo] = ctrl[i * per_sample]
        mujoco.mj_forward(m, d)
        q.check(i * SAMPLE_S)
        pos = d.qpos[:3].copy()
        pos[:2] -= start_xy
        rec["trunk"].append(pos)
        rec["rpy"].append(_rpy(d.qpos[3:7]))
        rec["feet"].append(d.xpos[q.feet_body].copy())
        rec["contact"].append(q.contact_forces())
        rec["tau"].append(q.cylinder_forces())
        rec["qpos"].append(d.qpos.copy())
    return {name: np.array(values) for name, values in rec.items()}


def simulate_trot(
    trot: TrotSpec,
    periods: float = 3.0,
    settle_s: float = 0.5,
    params: QuadrupedParameters | None = None,
    actuation: str = "ideal",
) -> TrotResult:
    """Run a trot in MuJoCo: every leg's servos follow its trot foot path in its hip frame.

    Args:
        trot: The trot (its load and weight are what the contacts give: they are not applied).
        periods: Periods to simulate after settling.
        settle_s: Standing time at the first sample's leg configurations before the trot starts [s].
        params: Quadruped parameters, legs included (library default, when omitted: the packaged
            ``quadruped.yaml`` with the packaged leg; a robot of your own must be passed).
        actuation: ``"ideal"`` (the MJCF's position servos) or ``"hydraulic"`` (valve-driven
            cylinders following the same lengths; see
            :mod:`leg_pin.dynamics.mujoco.hydraulic_servo`).

    Returns:
        The :class:`TrotResult`; its replay (:func:`pinocchio_configurations`) needs the Pinocchio
        model of the same ``params``.

    Raises:
        WorkspaceError: A foot path outside its leg's workspace.
        SimulationError: The simulation diverged.
    """
    mujoco = import_mujoco()

    params = params or load_quadruped_parameters()
    periods = check_trot_run(trot, periods, params)
    settle_s = check_span(settle_s, 0.0, MAX_SETTLE_S, "settling time settle_s", "s")
    robot = mujoco_from_parameters(
        params.leg,
        params,
        robot="quadruped",
        actuation="servo" if actuation == "ideal" else "force",
    )
    q = MujocoQuadruped(robot, params.leg, actuation)
    m, d = q.robot.model, q.robot.data
    dt = m.opt.timestep
    per_sample = max(1, round(SAMPLE_S / dt))
    n = round(periods * trot.period_s / SAMPLE_S) + 1
    motion = trot_motion(trot, np.arange((n - 1) * per_sample + 1) * dt, params, trunk="moving")
    lengths, ctrl = _servo_controls(motion, q, params)
    rates = (ctrl - lengths) * (q.kp / q.kv)  # the controls lead the lengths by (kv / kp) l_dot
    planned = _planned_forces(trot, motion.t, per_sample, params) if q.hydraulic else ctrl * 0.0

    mujoco.mj_resetData(m, d)
    _start_pose(q, motion, params)
    d.ctrl[:] = 0.0
    d.ctrl[q.servo] = lengths[0]
    began = time.perf_counter()
    if q.hydraulic is not None:
        q.hydraulic.start(planned[0])
    q.follow(round(settle_s / dt), lengths[0], lengths[0], np.zeros_like(lengths[0]), planned[0])
    q.check(0.0)
    rec = _record(q, (ctrl, lengths, rates, planned), n, per_sample)
    wall = time.perf_counter() - began
    samples = np.arange(n) * per_sample
    stance = np.stack([motion.feet[leg].stance[samples] for leg in LEG_NAMES], axis=1)
    peaks = peak_forces(trot, QuadrupedDynamics(quadruped_from_parameters(params)))
    return TrotResult(
        trot=trot,
        t=np.arange(n) * SAMPLE_S,
        trunk_position_m=rec["trunk"],
        trunk_rpy_rad=rec["rpy"],
        foot_position_m=rec["feet"],
        contact_force_n=rec["contact"],
        stance=stance,
        tau=rec["tau"],
        qpos=rec["qpos"],
        peak_inverse_dynamics_n=np.asarray(peaks),
        wall_s=wall,
    )


def pinocchio_configurations(result: TrotResult, robot: ClosedLoopQuadruped) -> np.ndarray:
    """The MuJoCo trot's qpos as the Pinocchio quadruped's q.

    Free flyer xyz + quaternion xyzw, joints by name.

    There is no default robot: the result holds no parameters, and a replay on another robot
    (e.g. the packaged one for a trot of your own) would draw what was not simulated.

    Args:
        result: The MuJoCo trot (:func:`simulate_trot`, or a walk's
            :meth:`~leg_pin.analysis.walk.report.WalkReport.as_trot_result`).
        robot: The Pinocchio model of the simulated robot (``load_pinocchio("quadruped", params)``
            of the parameters simulated); its MuJoCo model (built from ``robot.params``) gives each
            joint's qpos address.

    Returns:
        q, (N, 67).

    Raises:
        QuadrupedMotionError: qpos of another size than the robot's MuJoCo model, or ``robot`` is
            not the simulated robot (a foot farther than :data:`SAME_ROBOT_TOL_M` from where MuJoCo
            had it).
    """
    mj = mujoco_from_parameters(
        robot.params.leg, robot.params, robot="quadruped", scene=False
    ).model
    if result.qpos.ndim != 2 or result.qpos.shape[1] != mj.nq:
        raise QuadrupedMotionError(
            f"trot qpos of shape {result.qpos.shape}: the robot's MuJoCo model has nq {mj.nq}"
        )
    model = robot.model
    q = np.zeros((result.qpos.shape[0], model.nq))
    q[:, :3] = result.qpos[:, :3]
    q[:, 3:6], q[:, 6] = result.qpos[:, 4:7], result.qpos[:, 3]  # (w, x, y, z) -> (x, y, z, w)
    for j in range(2, model.njoints):
        q[:, model.joints[j].idx_q] = result.qpos[:, mj.joint(model.names[j]).qposadr[0]]
    _check_same_robot(result, robot, q)
    return q


def _check_same_robot(result: TrotResult, robot: ClosedLoopQuadruped, q: np.ndarray) -> None:
    """Raise unless ``robot`` at ``q`` puts every foot where MuJoCo had it.

    Checked at the first, middle and last sample.

    Args:
        result: The MuJoCo trot (its feet, (N, 4, 3) [m]).
        robot: The Pinocchio quadruped of the replay.
        q: Its configurations, (N, nq).
    """
    data = robot.model.createData()
    n = q.shape[0]
    for i in sorted({0, n // 2, n - 1}):
        pin.framesForwardKinematics(robot.model, data, q[i])
        for k, leg in enumerate(LEG_NAMES):
            gap = float(
                np.linalg.norm(
                    data.oMf[robot.foot_frame_ids[leg]].translation - result.foot_position_m[i, k]
                )
            )
            if not gap <= SAME_ROBOT_TOL_M:
                raise QuadrupedMotionError(
                    f"the robot given is not the simulated one: at t = {result.t[i]:g} s "
                    f"its {leg} foot is {gap:.4g} m from where MuJoCo had it "
                    f"(limit {SAME_ROBOT_TOL_M:g} m); pass the Pinocchio "
                    "model of the simulated parameters"
                )
