"""The quadruped in MuJoCo: standing on its four feet, and the trot, with the cylinders servoed.

Model: ``mjcf/scene_quadruped.xml`` (``mjcf/quadruped.xml`` on its ground plane: free trunk, loops as
site connects, a sphere contact at each foot point, friction 1). The twelve cylinders are position-servoed by the MJCF's
``*_servo`` actuators (kp = 1e9 N/m, kv = 1e6 N s/m); nothing from leg_pin's dynamics is fed
forward.

* :func:`simulate_stand`: targets at the nominal stance (ctrl = 0), a settling time, then a hold:
  the trunk height change, the sum of the four vertical contact forces against m g, and each
  cylinder's servo force against leg_pin's whole-robot static forces
  (:func:`whole_robot_static_forces`, the free-flyer inverse dynamics of
  :mod:`leg_pin.quadruped.dynamics` with the front and hind foot loads that balance the robot).
* :func:`simulate_trot`: targets along each leg's trot foot path in its hip frame
  (:func:`leg_pin.quadruped.trot.trot_motion`, trunk moving), contacts doing the rest: how far the
  trunk goes, how much the stance feet slip, how much the trunk tips, the peak servo forces against
  the whole-robot inverse dynamics.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .._mujoco import import_mujoco
from ..dynamics.mujoco import MAX_LOOP_GAP_M
from ..errors import SimulationError, TrotError
from ..loaders.mujoco import MujocoRobot, geom_contact_forces, load_mujoco, mujoco_from_parameters
from ..model.description import ACTUATED_JOINTS, joint_values
from ..model.kinematics import inverse_kinematics
from ..model.quadruped import ClosedLoopQuadruped, load_quadruped, quadruped_from_parameters
from ..model.quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    QuadrupedParameters,
    is_mirrored,
    load_quadruped_parameters,
)
from ..motion.gait import FootTrajectory, GaitSpec
from ..motion.trot import TrotSpec
from .dynamics import QuadrupedDynamics, peak_forces
from .trot import TrotMotion, trot_motion

#: Interval between recorded samples [s].
SAMPLE_S = 0.005


def _static_motion(params: QuadrupedParameters, loads_n: np.ndarray) -> TrotMotion:
    """The robot standing still, every foot at its stance point, foot k carrying loads_n[:, k] [N] (N samples)."""
    h = params.leg.nominal_height
    n = loads_n.shape[0]
    t = np.arange(n, dtype=float)
    spec = GaitSpec(step_m=0.0, lift_m=0.0, height_m=h)
    feet = {}
    for k, leg in enumerate(LEG_NAMES):
        f = np.zeros((n, 3))
        f[:, 2] = loads_n[:, k]
        foot = np.tile([0.0, 0.0, -h], (n, 1))
        feet[leg] = FootTrajectory(t, foot, np.zeros((n, 3)), np.zeros((n, 3)), f, np.ones(n, dtype=bool), spec)
    position = np.tile([0.0, 0.0, h - params.hip_z], (n, 1))
    return TrotMotion(
        t=t,
        trot=TrotSpec("straight", 1e-3, 0.0, height_m=h, weight_n=params.robot_weight),
        trunk="fixed",
        left_limit=np.zeros(n, dtype=bool),
        trunk_position_m=position,
        trunk_velocity_m_s=np.zeros((n, 3)),
        trunk_acceleration_m_s2=np.zeros((n, 3)),
        feet=feet,
        hips_m={leg: params.hip_position(leg) for leg in LEG_NAMES},
    )


def whole_robot_static_forces(params: QuadrupedParameters | None = None) -> tuple[np.ndarray, np.ndarray]:
    """leg_pin's cylinder forces of the quadruped standing still on its four feet (stance points).

    The foot loads are the statically consistent ones: left and right feet alike (mirror symmetry),
    front and hind loads solved from the whole robot's balance (the free-flyer rows of
    :class:`~leg_pin.quadruped.dynamics.QuadrupedDynamics`: vertical force and pitch moment zero).
    The legs' own centres of mass lie off their hips, so front and hind loads differ from m g / 4.

    Returns:
        (tau, loads): cylinder forces, (4, 3) [N] (legs in LEG_NAMES order; upper, lower, swing), and
        the vertical foot loads, (4,) [N].
    """
    params = params or load_quadruped_parameters()
    dynamics = QuadrupedDynamics(quadruped_from_parameters(params))
    front = np.array([leg[1] == "f" for leg in LEG_NAMES], dtype=float)
    quarter = params.robot_weight / 4
    trial = np.array([np.full(4, quarter), np.full(4, quarter) + front, np.full(4, quarter) + (1 - front)])
    wrench = dynamics.inverse_dynamics(_static_motion(params, trial)).base_wrench[:, [2, 4]]  # force z, moment y
    slope = np.stack([wrench[1] - wrench[0], wrench[2] - wrench[0]], axis=1)  # d W / d (front, hind load)
    front_load, hind_load = quarter + np.linalg.solve(slope, -wrench[0])
    loads = np.where(front > 0, front_load, hind_load)
    result = dynamics.inverse_dynamics(_static_motion(params, loads[None, :]))
    return result.tau[0], loads


class _Quadruped:
    """Index bookkeeping of the MuJoCo quadruped."""

    def __init__(self, robot: MujocoRobot) -> None:
        m = robot.model
        self.robot = robot
        self.servo = np.array([[m.actuator(f"{leg}_{c}_servo").id for c in ACTUATED_JOINTS] for leg in LEG_NAMES])
        self.qadr = np.array([[m.joint(f"{leg}_{c}").qposadr[0] for c in ACTUATED_JOINTS] for leg in LEG_NAMES])
        self.feet_geom = np.array([m.geom(f"{leg}_foot_contact").id for leg in LEG_NAMES])
        self.feet_body = np.array([m.body(f"{leg}_foot").id for leg in LEG_NAMES])
        self.kp = m.actuator_gainprm[self.servo, 0]
        self.kv = -m.actuator_biasprm[self.servo, 2]
        self.l_stance = m.actuator_biasprm[self.servo, 0] / self.kp
        self.weight_n = float(m.body_mass.sum() * -m.opt.gravity[2])

    def contact_forces(self) -> np.ndarray:
        """World force of the ground on each foot, (4, 3) [N]."""
        return geom_contact_forces(self.robot.model, self.robot.data, self.feet_geom)

    def check(self, t_s: float) -> None:
        d = self.robot.data
        gaps = self.robot.loop_gaps()
        if not (np.isfinite(d.qpos).all() and gaps.max() <= MAX_LOOP_GAP_M):
            raise SimulationError(
                f"MuJoCo quadruped diverged by t = {t_s:.4g} s: largest loop gap {gaps.max():.3e} m "
                f"(limit {MAX_LOOP_GAP_M:g} m)"
            )


#: Documented bounds of the simulated spans [s] (the quadruped steps at about 10,000 steps per
#: simulated second on the development machine, so these keep a run within minutes).
MAX_SETTLE_S = 10.0
MAX_HOLD_S = 30.0
#: Most trot periods a run may simulate (any positive number up to it).
MAX_PERIODS = 20.0
#: Longest simulated trot, periods x period [s]: the controls of every time step are computed up
#: front (about 100 MB for 60 s at the 5e-5 s timestep), so this bounds memory and time (~2 min).
MAX_TROT_S = 60.0
#: Instants per period of the up-front workspace check of a trot's foot paths.
CHECK_INSTANTS = 401
#: Targets of the standing test: trunk height change [m], vertical force error, cylinder force error.
STAND_TARGETS = (1e-3, 5e-3, 1e-2)


def _span(value: float, lo: float, hi: float, what: str, unit: str, lo_open: bool = False) -> float:
    """Check one simulated span; a bad value raises naming the value and its range."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (lo < value if lo_open else lo <= value) and value <= hi
    if not ok:
        left = "(" if lo_open else "["
        raise SimulationError(f"{what} = {value!r} {unit}: must be a finite number in {left}{lo:g}, {hi:g}] {unit}")
    return float(value)


@dataclass(frozen=True)
class StandResult:
    """The quadruped standing in MuJoCo (samples every SAMPLE_S over the hold).

    Attributes:
        t: Instants since the start of the hold, (N,) [s].
        trunk_height_m: Trunk-centre height, (N,) [m].
        contact_force_n: Ground force on each foot, (N, 4, 3) [N], world axes.
        tau: Servo forces, (N, 4, 3) [N] (legs in LEG_NAMES order; upper, lower, swing).
        static_tau: leg_pin's whole-robot static forces, (4, 3) [N].
        static_loads_n: The vertical foot loads behind them, (4,) [N].
        weight_n: m g of the MuJoCo model [N].
        settle_s: Settling time before the hold [s].
        wall_s: Wall-clock time of the simulation [s].
    """

    t: np.ndarray
    trunk_height_m: np.ndarray
    contact_force_n: np.ndarray
    tau: np.ndarray
    static_tau: np.ndarray
    static_loads_n: np.ndarray
    weight_n: float
    settle_s: float
    wall_s: float

    @property
    def height_change_m(self) -> float:
        """Largest minus smallest trunk height over the hold [m]."""
        return float(np.ptp(self.trunk_height_m))

    @property
    def vertical_force_error(self) -> float:
        """Largest |sum of vertical contact forces - m g| / m g over the hold."""
        total = self.contact_force_n[:, :, 2].sum(axis=1)
        return float(np.abs(total - self.weight_n).max() / self.weight_n)

    @property
    def cylinder_force_error(self) -> np.ndarray:
        """Per leg and cylinder, the force error over the hold relative to the leg's largest force, (4, 3).

        Largest |tau_MuJoCo - tau_static| over the hold divided by the leg's largest |tau_static|
        (the swing cylinders carry ~0 N standing, so a per-cylinder ratio would divide by round-off).
        """
        scale = np.abs(self.static_tau).max(axis=1, keepdims=True)
        return np.abs(self.tau - self.static_tau).max(axis=0) / scale

    @property
    def meets_targets(self) -> bool:
        """Trunk height within 1 mm, contact forces within 0.5 % of m g, cylinders within 1 %."""
        height, force, cylinder = STAND_TARGETS
        return bool(
            self.height_change_m <= height
            and self.vertical_force_error <= force
            and self.cylinder_force_error.max() <= cylinder
        )


def simulate_stand(
    settle_s: float = 1.0, hold_s: float = 5.0, params: QuadrupedParameters | None = None
) -> StandResult:
    """Let the quadruped stand in MuJoCo: servos at the nominal stance, settle, then hold.

    Args:
        settle_s: Settling time before the recorded hold [s].
        hold_s: Recorded hold [s].
        params: Quadruped parameters (default: the packaged ones).

    Raises:
        SimulationError: The simulation diverged (non-finite state, loops open beyond 1 mm).
    """
    mujoco = import_mujoco()

    settle_s = _span(settle_s, 0.0, MAX_SETTLE_S, "settling time settle_s", "s")
    hold_s = _span(hold_s, 0.0, MAX_HOLD_S, "hold time hold_s", "s", lo_open=True)
    params = params or load_quadruped_parameters()
    robot = mujoco_from_parameters(quadruped=params, robot="quadruped")
    q = _Quadruped(robot)
    m, d = robot.model, robot.data
    mujoco.mj_resetData(m, d)
    d.ctrl[:] = 0.0  # servo targets = the stance lengths; force actuators off
    began = time.perf_counter()
    per_sample = max(1, round(SAMPLE_S / m.opt.timestep))
    n_settle, n_hold = round(settle_s / SAMPLE_S), round(hold_s / SAMPLE_S) + 1
    for k in range(n_settle):
        mujoco.mj_step(m, d, nstep=per_sample)
        q.check(k * SAMPLE_S)
    heights, contacts, taus = [], [], []
    for k in range(n_hold):
        if k:
            mujoco.mj_step(m, d, nstep=per_sample)
        mujoco.mj_forward(m, d)
        q.check(settle_s + k * SAMPLE_S)
        heights.append(float(d.qpos[2]))
        contacts.append(q.contact_forces())
        taus.append(d.actuator_force[q.servo].copy())
    static_tau, static_loads = whole_robot_static_forces(params)
    return StandResult(
        t=np.arange(n_hold) * SAMPLE_S,
        trunk_height_m=np.array(heights),
        contact_force_n=np.array(contacts),
        tau=np.array(taus),
        static_tau=static_tau,
        static_loads_n=static_loads,
        weight_n=q.weight_n,
        settle_s=settle_s,
        wall_s=time.perf_counter() - began,
    )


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
        peak_inverse_dynamics_n: Peak |tau| of the whole-robot inverse dynamics of the trot, (4, 3) [N].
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


def check_trot_run(trot: TrotSpec, periods: float, params: QuadrupedParameters | None = None) -> float:
    """Check a trot run before any simulation: the periods, the simulated time, the feet's paths.

    Cheap (one period of foot paths at :data:`CHECK_INSTANTS` instants), so a command calls it
    before the standing test as well.

    Args:
        trot: The trot.
        periods: Periods to simulate, in (0, :data:`MAX_PERIODS`].
        params: Quadruped parameters (default: the packaged ones).

    Returns:
        ``periods`` as a float.

    Raises:
        SimulationError: Bad periods, or periods x period beyond :data:`MAX_TROT_S`.
        TrotError: Not a :class:`~leg_pin.motion.trot.TrotSpec`.
        ClearanceError: Legs interfering at the trot's nominal stance.
        WorkspaceError: A foot path outside its leg's workspace.
    """
    periods = _span(periods, 0.0, MAX_PERIODS, "trot periods", "periods", lo_open=True)
    if not isinstance(trot, TrotSpec):
        raise TrotError(f"trot must be a leg_pin.motion.trot.TrotSpec, got {trot!r}")
    simulated = periods * trot.period_s
    if simulated > MAX_TROT_S:
        raise SimulationError(
            f"trot of {periods:g} periods x {trot.period_s:g} s = {simulated:g} s simulated: the limit is "
            f"{MAX_TROT_S:g} s (fewer --periods or a shorter --period)"
        )
    trot_motion(trot, np.linspace(0.0, trot.period_s, CHECK_INSTANTS), params or load_quadruped_parameters())
    return periods


def simulate_trot(
    trot: TrotSpec, periods: float = 3.0, settle_s: float = 0.5, params: QuadrupedParameters | None = None
) -> TrotResult:
    """Run a trot in MuJoCo: every leg's servos follow its trot foot path in its hip frame.

    Args:
        trot: The trot (its load and weight are what the contacts give: they are not applied).
        periods: Periods to simulate after settling.
        settle_s: Standing time at the first sample's leg configurations before the trot starts [s].
        params: Quadruped parameters (default: the packaged ones).

    Raises:
        WorkspaceError: A foot path outside its leg's workspace.
        SimulationError: The simulation diverged.
    """
    mujoco = import_mujoco()

    params = params or load_quadruped_parameters()
    periods = check_trot_run(trot, periods, params)
    settle_s = _span(settle_s, 0.0, MAX_SETTLE_S, "settling time settle_s", "s")
    robot = mujoco_from_parameters(quadruped=params, robot="quadruped")
    q = _Quadruped(robot)
    m, d = robot.model, robot.data
    dt = m.opt.timestep
    per_sample = max(1, round(SAMPLE_S / dt))
    n = round(periods * trot.period_s / SAMPLE_S) + 1
    t_steps = np.arange((n - 1) * per_sample + 1) * dt
    motion = trot_motion(trot, t_steps, params, trunk="moving")
    lengths = np.empty((t_steps.size, 4, 3))
    for k, leg in enumerate(LEG_NAMES):
        p = motion.feet[leg].p
        lengths[:, k] = inverse_kinematics(p @ MIRROR_Y if is_mirrored(leg) else p, params.leg).lengths
    ldot = np.gradient(lengths, t_steps, axis=0, edge_order=2)
    ctrl = (lengths - q.l_stance) + (q.kv / q.kp) * ldot

    mujoco.mj_resetData(m, d)
    for leg in LEG_NAMES:  # start: every leg at its first trot sample, trunk above
        p0 = motion.feet[leg].p[:1]
        pose = inverse_kinematics(p0 @ MIRROR_Y if is_mirrored(leg) else p0, params.leg)
        values = joint_values(pose, params.leg)
        for name, value in values.items():
            d.qpos[m.joint(f"{leg}_{name}").qposadr[0]] = value[0]
    d.ctrl[:] = 0.0
    d.ctrl[q.servo] = lengths[0] - q.l_stance
    began = time.perf_counter()
    mujoco.mj_step(m, d, nstep=round(settle_s / dt))
    q.check(0.0)
    start_xy = d.qpos[:2].copy()
    rec: dict[str, list] = {name: [] for name in ("trunk", "rpy", "feet", "contact", "tau", "qpos")}
    for i in range(n):
        if i:
            for j in range((i - 1) * per_sample, i * per_sample):
                d.ctrl[q.servo] = ctrl[j]
                mujoco.mj_step(m, d)
        d.ctrl[q.servo] = ctrl[i * per_sample]
        mujoco.mj_forward(m, d)
        q.check(i * SAMPLE_S)
        pos = d.qpos[:3].copy()
        pos[:2] -= start_xy
        rec["trunk"].append(pos)
        rec["rpy"].append(_rpy(d.qpos[3:7]))
        rec["feet"].append(d.xpos[q.feet_body].copy())
        rec["contact"].append(q.contact_forces())
        rec["tau"].append(d.actuator_force[q.servo].copy())
        rec["qpos"].append(d.qpos.copy())
    wall = time.perf_counter() - began
    samples = np.arange(n) * per_sample
    stance = np.stack([motion.feet[leg].stance[samples] for leg in LEG_NAMES], axis=1)
    peaks = peak_forces(trot, QuadrupedDynamics(quadruped_from_parameters(params)))
    return TrotResult(
        trot=trot,
        t=np.arange(n) * SAMPLE_S,
        trunk_position_m=np.array(rec["trunk"]),
        trunk_rpy_rad=np.array(rec["rpy"]),
        foot_position_m=np.array(rec["feet"]),
        contact_force_n=np.array(rec["contact"]),
        stance=stance,
        tau=np.array(rec["tau"]),
        qpos=np.array(rec["qpos"]),
        peak_inverse_dynamics_n=np.asarray(peaks),
        wall_s=wall,
    )


def stand_report(result: StandResult) -> str:
    """The standing test's numbers against its targets."""
    err = result.cylinder_force_error
    lines = [
        f"quadruped standing in MuJoCo: settle {result.settle_s:g} s, hold {result.t[-1]:g} s, "
        f"wall {result.wall_s:.1f} s",
        f"  trunk height change over the hold: {1e3 * result.height_change_m:.3e} mm (target <= 1 mm)",
        f"  sum of vertical contact forces vs m g = {result.weight_n:.2f} N: largest error "
        f"{100 * result.vertical_force_error:.4f} % (target <= 0.5 %)",
        "  vertical foot loads (MuJoCo vs leg_pin's static balance) [N]: "
        + ", ".join(
            f"{leg} {result.contact_force_n[-1, k, 2]:.2f} vs {result.static_loads_n[k]:.2f}"
            for k, leg in enumerate(LEG_NAMES)
        ),
        "  cylinder forces vs leg_pin's whole-robot static forces (error / leg's largest static force):",
    ]
    for k, leg in enumerate(LEG_NAMES):
        cells = ", ".join(
            f"{c.split('_')[1]} {result.tau[-1, k, j]:9.2f} N vs {result.static_tau[k, j]:9.2f} N "
            f"({100 * err[k, j]:.3f} %)"
            for j, c in enumerate(ACTUATED_JOINTS)
        )
        lines.append(f"    {leg}: {cells}")
    lines.append(f"  largest cylinder force error: {100 * err.max():.3f} % (target <= 1 %)")
    return "\n".join(lines)


def trot_report(result: TrotResult) -> str:
    """What the MuJoCo trot did: distance, slip, tipping, peak forces against the inverse dynamics."""
    rpy = np.degrees(result.trunk_rpy_rad)
    s = result.trot
    lines = [
        f"quadruped trot in MuJoCo: {s.direction}, step {s.step_m:g} m, lift {s.lift_m:g} m, period {s.period_s:g} s, "
        f"{result.t[-1]:g} s simulated, wall {result.wall_s:.1f} s",
        f"  trunk travelled {result.distance_m():.4f} m along the walking direction "
        f"(planned {result.planned_distance_m():.4f} m); "
        f"height {result.trunk_position_m[:, 2].min():.4f}..{result.trunk_position_m[:, 2].max():.4f} m",
        f"  trunk roll {rpy[:, 0].min():+.3f}..{rpy[:, 0].max():+.3f} deg, pitch {rpy[:, 1].min():+.3f}.."
        f"{rpy[:, 1].max():+.3f} deg, yaw {rpy[:, 2].min():+.3f}..{rpy[:, 2].max():+.3f} deg",
        f"  largest stance-foot slip (middle 80 % of each stance): {1e3 * result.stance_slip_m():.3f} mm",
        "  peak |servo force| vs peak |tau| of the whole-robot inverse dynamics [N]:",
    ]
    peaks, inv = result.peak_tau_n(), result.peak_inverse_dynamics_n
    for k, leg in enumerate(LEG_NAMES):
        cells = ", ".join(
            f"{c.split('_')[1]} {peaks[k, j]:8.1f} vs {inv[k, j]:8.1f}" for j, c in enumerate(ACTUATED_JOINTS)
        )
        lines.append(f"    {leg}: {cells}")
    return "\n".join(lines)


def pinocchio_configurations(result: TrotResult, robot: ClosedLoopQuadruped | None = None) -> np.ndarray:
    """The MuJoCo trot's qpos as the Pinocchio quadruped's q (free flyer xyz + quaternion xyzw, joints by name).

    Args:
        result: The MuJoCo trot.
        robot: The Pinocchio quadruped (default: :func:`~leg_pin.model.quadruped.load_quadruped`).

    Returns:
        q, (N, 67).
    """
    robot = robot or load_quadruped()
    mj = load_mujoco("quadruped").model
    model = robot.model
    q = np.zeros((result.qpos.shape[0], model.nq))
    q[:, :3] = result.qpos[:, :3]
    q[:, 3:6], q[:, 6] = result.qpos[:, 4:7], result.qpos[:, 3]  # (w, x, y, z) -> (x, y, z, w)
    for j in range(2, model.njoints):
        q[:, model.joints[j].idx_q] = result.qpos[:, mj.joint(model.names[j]).qposadr[0]]
    return q
