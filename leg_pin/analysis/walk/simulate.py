"""The quadruped walking in MuJoCo under the trot controller of :mod:`leg_pin.control`.

Model: ``mjcf/quadruped.xml`` as generated (or built from the given parameters), with the position
servos switched off: the twelve force actuators alone act, their forces the controller's, held for
one control period (zero-order hold at :data:`CONTROL_HZ`). The controller reads the
:class:`~leg_pin.control.controller.Measurement` of :class:`~._mujoco.WalkModel` (``qpos``, ``qvel``,
binary foot contacts) and nothing else; MuJoCo's contact forces are recorded for the report only.

A start-up of :data:`START_S` (standing, then the speed ramp) precedes the measured walk. The walk
stops early when the robot falls (:data:`FALL_HEIGHT_M`, :data:`FALL_TILT_RAD`) or the simulation
diverges (non-finite state, loops open beyond 1 mm): the result keeps every sample up to then.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..._mujoco import import_mujoco
from ...control.controller import TrotController
from ...dynamics.mujoco import MAX_LOOP_GAP_M
from ...errors import LegPinError, LegPinValueError
from ...loaders.mujoco import mujoco_from_parameters
from ...model.quadruped_description import QuadrupedParameters, load_quadruped_parameters
from ...motion.trot import TrotSpec
from ._mujoco import WalkModel, rpy

#: Control rate [Hz] (zero-order hold between control steps).
CONTROL_HZ = 1000.0
#: Recorded samples per second [Hz].
RECORD_HZ = 200.0
#: Start-up before the measured walk [s]: standing until TROT_START_S, then the trot with its
#: commanded speed ramped up over RAMP_S.
START_S = 2.0
TROT_START_S = 0.3
RAMP_S = 1.5
#: Longest measured walk [s] (the quadruped simulates at roughly 1/3 to 1/2 of real time).
MAX_DURATION_S = 60.0
#: A fall: trunk centre below this height [m], or roll or pitch beyond this angle [rad].
FALL_HEIGHT_M = 0.5
FALL_TILT_RAD = math.radians(30.0)


@dataclass(frozen=True)
class Push:
    """A sideways push on the trunk: ``force_n`` along +Y (world) for ``duration_s`` from ``start_s``.

    Attributes:
        force_n: Force [N] (its sign: +Y, the robot's left).
        duration_s: Duration [s].
        start_s: Instant it begins, from the start of the measured walk [s].
    """

    force_n: float
    duration_s: float
    start_s: float

    @property
    def impulse_n_s(self) -> float:
        """Impulse |F| S [N s]."""
        return abs(self.force_n) * self.duration_s


@dataclass(frozen=True)
class WalkSpec:
    """A walk: the trot, how long it is measured, an optional push.

    Attributes:
        trot: The trot (direction, step lambda, lift H, period T).
        duration_s: Measured walk after the start-up [s], in (0, MAX_DURATION_S].
        push: Optional sideways push.
    """

    trot: TrotSpec
    duration_s: float = 10.0
    push: Push | None = None

    def __post_init__(self) -> None:
        """Check the duration and the push.

        Raises:
            LegPinValueError: A duration or a push outside its range.
        """
        d = self.duration_s
        if isinstance(d, bool) or not isinstance(d, (int, float)) or not (math.isfinite(d) and 0 < d <= MAX_DURATION_S):
            raise LegPinValueError(f"walk duration = {d!r} s: must be a number in (0, {MAX_DURATION_S:g}] s")
        p = self.push
        if p is not None:
            for value, what, lo, hi in (
                (p.force_n, "push force", -1e5, 1e5),
                (p.duration_s, "push duration", 0.0, d),
                (p.start_s, "push start", 0.0, d),
            ):
                if not (math.isfinite(value) and lo <= value <= hi):
                    raise LegPinValueError(f"{what} = {value!r}: must be a finite number in [{lo:g}, {hi:g}]")

    @property
    def commanded_speed_m_s(self) -> float:
        """2 lambda / T [m/s]."""
        return 2.0 * self.trot.step_m / self.trot.period_s


@dataclass(frozen=True)
class WalkResult:
    """The simulated walk, sampled at RECORD_HZ from t = 0 (start-up included).

    Attributes:
        spec: The walk.
        t: Instants, (N,) [s].
        trunk_position_m: (N, 3) [m]. trunk_rpy_rad: roll, pitch, yaw, (N, 3) [rad].
        trunk_velocity_m_s: (N, 3) [m/s] (world). trunk_angular_velocity_rad_s: (N, 3) [rad/s] (trunk axes).
        foot_position_m: Foot points (the contact spheres' centres), world, (N, 4, 3) [m].
        foot_velocity_m_s, foot_angular_velocity_rad_s: The foot spheres' velocity and angular velocity,
            world axes, (N, 4, 3) [m/s, rad/s] (record only: the slip of the contact point).
        contact_force_n: Ground force on each foot as MuJoCo computed it (record only), (N, 4, 3) [N].
        stance: Legs under force control, (N, 4).
        lengths_m, rates_m_s, tau_n: Cylinder lengths [m], rates [m/s], forces [N], each (N, 4, 3).
        qpos: MuJoCo qpos per sample, (N, nq).
        saturated_fraction: Fraction of control steps x cylinders at the hydraulic limit.
        qp_solves, qp_fallbacks: QPs solved and fallbacks taken.
        fell_at_s: Instant of a fall (None: no fall). fall_reason: Why ("" without fall).
        control_s: Wall time in the controller [s]. control_steps: Steps taken. wall_s: Wall time [s].
    """

    spec: WalkSpec
    t: np.ndarray
    trunk_position_m: np.ndarray
    trunk_rpy_rad: np.ndarray
    trunk_velocity_m_s: np.ndarray
    trunk_angular_velocity_rad_s: np.ndarray
    foot_position_m: np.ndarray
    foot_velocity_m_s: np.ndarray
    foot_angular_velocity_rad_s: np.ndarray
    contact_force_n: np.ndarray
    stance: np.ndarray
    lengths_m: np.ndarray
    rates_m_s: np.ndarray
    tau_n: np.ndarray
    qpos: np.ndarray
    saturated_fraction: float
    qp_solves: int
    qp_fallbacks: int
    fell_at_s: float | None
    fall_reason: str
    control_s: float
    control_steps: int
    wall_s: float


def _fall(walk: WalkModel, data, position: np.ndarray, angles: np.ndarray, robot) -> str:
    if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
        return "the simulation diverged (non-finite state)"
    if position[2] < FALL_HEIGHT_M:
        return f"trunk height {position[2]:.3f} m below {FALL_HEIGHT_M:g} m"
    if max(abs(angles[0]), abs(angles[1])) > FALL_TILT_RAD:
        return f"trunk tilted: roll {math.degrees(angles[0]):+.1f} deg, pitch {math.degrees(angles[1]):+.1f} deg"
    gap = float(robot.loop_gaps().max())
    if gap > MAX_LOOP_GAP_M:
        return f"loops opened by {gap:.3e} m (limit {MAX_LOOP_GAP_M:g} m)"
    return ""


#: Recorded quantities, in the order :func:`_record` appends them.
_KEYS = ("t", "pos", "rpy", "vel", "omega", "feet", "foot_v", "foot_w", "contact", "stance", "l", "ld", "tau", "qpos")


def _record(rec: dict[str, list], walk: WalkModel, data, meas, angles: np.ndarray, out) -> None:
    """Append one sample: the measurement, the record-only MuJoCo quantities, the controller's output."""
    values = (
        meas.t_s,
        meas.trunk_position_m,
        angles,
        meas.trunk_velocity_m_s,
        meas.trunk_angular_velocity_rad_s,
        data.xpos[walk.feet_body].copy(),
        *walk.foot_twists(data),
        walk.contact_forces(data),
        out.stance,
        meas.lengths_m,
        meas.rates_m_s,
        out.tau_n,
        data.qpos.copy(),
    )
    for key, value in zip(_KEYS, values, strict=True):
        rec[key].append(value)


def _result(spec: WalkSpec, rec: dict[str, list], ctl: TrotController, run: dict, wall_s: float) -> WalkResult:
    """The :class:`WalkResult` of the recorded samples and the run's counters."""
    arr = {k: np.array(v) for k, v in rec.items()}
    return WalkResult(
        spec=spec,
        t=arr["t"],
        trunk_position_m=arr["pos"],
        trunk_rpy_rad=arr["rpy"],
        trunk_velocity_m_s=arr["vel"],
        trunk_angular_velocity_rad_s=arr["omega"],
        foot_position_m=arr["feet"],
        foot_velocity_m_s=arr["foot_v"],
        foot_angular_velocity_rad_s=arr["foot_w"],
        contact_force_n=arr["contact"],
        stance=arr["stance"],
        lengths_m=arr["l"],
        rates_m_s=arr["ld"],
        tau_n=arr["tau"],
        qpos=arr["qpos"],
        saturated_fraction=run["saturated"] / (12.0 * ctl.steps) if ctl.steps else 0.0,
        qp_solves=ctl.qp.solves,
        qp_fallbacks=ctl.qp.fallbacks,
        fell_at_s=run["fell_at_s"],
        fall_reason=run["fall_reason"],
        control_s=run["control_s"],
        control_steps=ctl.steps,
        wall_s=wall_s,
    )


def simulate_walk(
    spec: WalkSpec, params: QuadrupedParameters | None = None, controller: TrotController | None = None
) -> WalkResult:
    """Walk the quadruped in MuJoCo: START_S of start-up, then ``spec.duration_s`` measured.

    Args:
        spec: The walk.
        params: Quadruped parameters (default: the packaged ones; the MuJoCo model is built from them).
        controller: The controller (default: :class:`~leg_pin.control.controller.TrotController` with its
            default gains, trot starting at TROT_START_S, speed ramp RAMP_S).

    Returns:
        The :class:`WalkResult` (up to the fall if the robot fell).
    """
    mujoco = import_mujoco()

    params = params or load_quadruped_parameters()
    robot = mujoco_from_parameters(quadruped=params, robot="quadruped", actuation="force")  # servos off
    m, d = robot.model, robot.data
    walk = WalkModel(m)
    ctl = controller or TrotController(params, spec.trot, start_s=TROT_START_S, ramp_s=RAMP_S)
    substeps = max(1, round(1.0 / (CONTROL_HZ * m.opt.timestep)))
    per_record = max(1, round(CONTROL_HZ / RECORD_HZ))
    steps = round((START_S + spec.duration_s) * CONTROL_HZ)
    trunk_body = m.body("trunk").id
    push = spec.push
    rec: dict[str, list] = {k: [] for k in _KEYS}
    mujoco.mj_forward(m, d)
    began, control_s, saturated = time.perf_counter(), 0.0, 0
    fell_at, reason = None, ""
    for i in range(steps + 1):
        t = i / CONTROL_HZ
        meas = walk.measure(d, t)
        tic = time.perf_counter()
        try:
            out = ctl.step(meas)
        except LegPinError as exc:  # e.g. a measured foot outside its leg's workspace: the walk has failed
            fell_at, reason = t, f"the controller stopped: {exc}"
            break
        control_s += time.perf_counter() - tic
        saturated += int(out.saturated.sum())
        d.ctrl[walk.force.ravel()] = out.tau_n.ravel()
        angles = rpy(meas.trunk_rotation)
        if i % per_record == 0:
            _record(rec, walk, d, meas, angles, out)
        reason = _fall(walk, d, meas.trunk_position_m, angles, robot) if i % per_record == 0 else ""
        if reason:
            fell_at = t
            break
        if i == steps:
            break
        d.xfrc_applied[trunk_body, :] = 0.0
        if push is not None and START_S + push.start_s <= t < START_S + push.start_s + push.duration_s:
            d.xfrc_applied[trunk_body, 1] = push.force_n
        mujoco.mj_step(m, d, nstep=substeps)
    run = {"fell_at_s": fell_at, "fall_reason": reason, "control_s": control_s, "saturated": saturated}
    return _result(spec, rec, ctl, run, time.perf_counter() - began)
