"""The quadruped walking in MuJoCo under the trot controller of :mod:`leg_pin.control`.

Model: ``mjcf/quadruped.xml`` as generated (or built from the given parameters), or one of its
faster variants (:attr:`WalkSpec.model`: ``"fast"``, ``quadruped_fast.xml``, 1 ms step;
``"learning"``, ``quadruped_learning.xml``, 2 ms), with the position servos switched off: the
twelve force actuators alone act, their forces the controller's, held for one control period
(zero-order hold at :data:`CONTROL_HZ`, or once per MuJoCo step when the step is longer: 500 Hz
on the 2 ms model). The controller reads (:attr:`WalkSpec.state`) what the robot's sensors give
through the state estimator (the MJCF's IMU, cylinder and touch sensors, computed once per control
step by :class:`~.sensors.SensorSuite`, with noise and 1 ms latency; MuJoCo's sensors are off in
its steps, the dynamics the same), or with ``state="perfect"`` the exact
:class:`~leg_pin.control.controller.Measurement` of :class:`~._walk_model.WalkModel` (``qpos``,
``qvel``, binary foot contacts). The record, the falls and the report use the exact state; MuJoCo's
contact forces are recorded for the report only.

A start-up of :data:`START_S` (standing, then the speed ramp) precedes the measured walk. The walk
stops early when the robot falls (:data:`FALL_HEIGHT_M`, :data:`FALL_TILT_RAD`), the controller
stops (a measured foot outside its leg's workspace) or the simulation diverges (non-finite state,
loops open beyond 1 mm), at whatever instant, start-up included: the result keeps every sample up
to then (a non-finite state is never recorded), possibly none after the start-up.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from .._util.mujoco import import_mujoco
from ..control.command import VelocityCommand
from ..control.controller import ControlOutput, Measurement, TrotController
from ..control.estimation import ImuNoise, StateEstimator
from ..dynamics.mujoco import MAX_LOOP_GAP_M
from ..errors import LegPinError, LegPinValueError
from ..loaders.mujoco import mujoco_from_parameters
from ..model.mjcf import MODELS, model_settings
from ..model.quadruped_description import QuadrupedParameters, load_quadruped_parameters
from ..motion.trot import TrotSpec
from ..quadruped.trot import trot_motion
from ._walk_model import WalkModel, rpy
from .experiment import ModelChange, WrenchSchedule
from .hydraulic_drive import ACTUATIONS, HydraulicDrive, HydraulicTotals
from .sensors import SensorSuite
from .terrain import Terrain

#: Control rate [Hz] (zero-order hold between control steps); on a model whose step is longer than
#: its period, one control step per MuJoCo step (:func:`control_hz`).
CONTROL_HZ = 1000.0
#: Recorded samples per second [Hz]: every ``round(control rate / RECORD_HZ)``-th control step
#: (200 Hz at 1 kHz, 250 Hz at 500 Hz).
RECORD_HZ = 200.0
#: Longest MuJoCo step at which the hydraulic drive is accurate [s]: it advances the oil chambers
#: once per MuJoCo step, and at 1 ms their pressures ring (a 3 s walk's energy index 1.50 against
#: 0.79 at 5e-5 s; 0.795 at 5e-4 s). Measurements: docs/fast-model.md.
HYDRAULIC_MAX_STEP_S = 5.0e-4
#: Start-up before the measured walk [s]: standing until TROT_START_S, then the trot with its
#: commanded speed ramped up over RAMP_S.
START_S = 2.0
TROT_START_S = 0.3
RAMP_S = 1.5
#: Longest measured walk [s] (the quadruped simulates at roughly 1/3 to 1/2 of real time).
MAX_DURATION_S = 60.0
#: A push's recovery is measured this long after the push ends [s] (the walk must last until then).
PUSH_RECOVERY_S = 2.0
#: Simulated time between two calls of :func:`simulate_walk`'s ``progress`` [s] (50 control steps
#: at 1 kHz: a progress bar costs nothing measurable).
PROGRESS_S = 0.05
#: What the controller reads: the state estimator on the robot's sensors, or MuJoCo's exact state.
STATES = ("estimated", "perfect")
#: Limits of a velocity command (:class:`~leg_pin.control.command.VelocityCommand`): forward speed
#: up to the walk table's fast row (step 0.6 m at 1 s), sideways up to the lateral trot's 0.2 m
#: step at 1 s, yaw rate [m/s, m/s, rad/s]; :func:`check_gait` also checks the steps that the
#: command's speeds need at the trot's period against the workspace.
COMMAND_LIMITS = {"max_speed_m_s": 1.2, "max_lateral_m_s": 0.4, "max_yaw_rate_rad_s": 0.6}
#: A fall: trunk centre below this height [m], or roll or pitch beyond this angle [rad].
FALL_HEIGHT_M = 0.5
FALL_TILT_RAD = math.radians(30.0)


@dataclass(frozen=True)
class Push:
    """A horizontal trunk push: ``force_n`` for ``duration_s`` from ``start_s``.

    Its direction: ``direction_deg`` from the trunk's heading, counter-clockwise seen from above
    (0 forward, 90 the robot's left, the default, +Y on either trot; 180 backward), fixed in the
    world for the push (the heading when it begins). It acts at the trunk's centre of mass (what
    MuJoCo's ``xfrc_applied`` acts at).

    Attributes:
        force_n: Force [N] (negative: the opposite direction).
        duration_s: Duration [s].
        start_s: Instant it begins, from the start of the measured walk [s].
        direction_deg: Direction from the trunk's heading [deg].
    """

    force_n: float
    duration_s: float
    start_s: float
    direction_deg: float = 90.0

    @property
    def impulse_n_s(self) -> float:
        """Impulse |F| S [N s]."""
        return abs(self.force_n) * self.duration_s

    @property
    def end_s(self) -> float:
        """Instant it ends, from the start of the measured walk [s]."""
        return self.start_s + self.duration_s

    def recovery_window_s(self, period_s: float) -> tuple[float, float]:
        """The period over which its recovery is measured [s].

        It is the one ending PUSH_RECOVERY_S after the push ends.

        From the start of the measured walk; :class:`WalkSpec` refuses a push whose window is not
        inside the measured walk (it would begin in the start-up or end after the walk).

        Args:
            period_s: The trot's period T [s].
        """
        end = self.end_s + PUSH_RECOVERY_S
        return end - period_s, end


@dataclass(frozen=True)
class WalkSpec:
    """A walk: the trot, how long it is measured, an optional push.

    Attributes:
        trot: The trot (direction, step lambda, lift H, period T).
        duration_s: Measured walk after the start-up [s], in (0, MAX_DURATION_S].
        push: Optional sideways push; its recovery window (:meth:`Push.recovery_window_s`) must lie
            inside the measured walk.
        actuation: ``"ideal"``: MuJoCo applies the controller's cylinder forces as they are;
            ``"hydraulic"``: through each cylinder's force loop, servo valve and oil
            (:mod:`leg_pin.sim.hydraulic_drive`; on a model stepping at most
            :data:`HYDRAULIC_MAX_STEP_S`: the precise one).
        model: The MuJoCo quadruped walked on (:data:`~leg_pin.model.mjcf.MODELS`):
            ``"precise"`` (``quadruped.xml``, 5e-5 s step), ``"fast"`` (``quadruped_fast.xml``,
            1 ms) or ``"learning"`` (``quadruped_learning.xml``, 2 ms, control at 500 Hz).
        terrain: The ground (:class:`~.terrain.Terrain`, in the walking frame; default flat).
        command: A heading-frame velocity command (:class:`~leg_pin.control.command.
            VelocityCommand`, its time counted from the start of the measured walk; the start-up
            brings the robot to its first value); None: the trot's 2 lambda / T along its
            direction.
        state: What the controller reads (:data:`STATES`): ``"estimated"``, the robot's sensors
            (the MJCF's IMU, cylinder and touch sensors with ``noise``, 1 ms late) through the
            state estimator (:class:`~leg_pin.control.estimation.StateEstimator`: a Kalman filter
            fusing the IMU with leg kinematics); ``"perfect"``, MuJoCo's exact state and contacts.
            The record and the falls are the exact state's either way.
        noise: The sensors' noise, biases and latency (default
            :class:`~leg_pin.control.estimation.ImuNoise`: a tactical-grade MEMS IMU;
            ``ImuNoise.none()``: exact sensors); only with ``state="estimated"``.
        noise_seed: Seed of the sensors' noise and biases.
        change: What the robot walked differs in from the one the controller models
            (:class:`~.experiment.ModelChange`: a payload, a centre-of-mass offset, the ground's
            friction, an ``MjSpec`` hook of one's own).
        wrenches: External wrenches on the trunk over time (:class:`~.experiment.WrenchSchedule`,
            times from the start of the measured walk).
    """

    trot: TrotSpec
    duration_s: float = 10.0
    push: Push | None = None
    actuation: str = "ideal"
    model: str = "precise"
    terrain: Terrain = Terrain()
    command: VelocityCommand | None = None
    state: str = "estimated"
    noise: ImuNoise | None = None
    noise_seed: int = 0
    change: ModelChange = ModelChange()
    wrenches: WrenchSchedule = WrenchSchedule()

    def __post_init__(self) -> None:
        """Check the duration, the push, the actuation and the model.

        Raises:
            LegPinValueError: A duration or a push outside its range, a push whose recovery the
                walk ends before, an unknown actuation or model, or hydraulic actuation on a model
                whose step is longer than :data:`HYDRAULIC_MAX_STEP_S`.
        """
        if self.actuation not in ACTUATIONS:
            raise LegPinValueError(
                f"actuation = {self.actuation!r}: must be one of {', '.join(ACTUATIONS)}"
            )
        if not isinstance(self.model, str) or self.model not in MODELS:
            raise LegPinValueError(f"model = {self.model!r}: must be one of {', '.join(MODELS)}")
        if not isinstance(self.state, str) or self.state not in STATES:
            raise LegPinValueError(f"state = {self.state!r}: must be one of {', '.join(STATES)}")
        step = model_settings(self.model).timestep_s
        if self.actuation == "hydraulic" and step > HYDRAULIC_MAX_STEP_S:
            raise LegPinValueError(
                f"actuation = 'hydraulic' on model = {self.model!r}: its step {step:g} s is longer "
                f"than the hydraulic drive's {HYDRAULIC_MAX_STEP_S:g} s (use model 'precise')"
            )
        d = self.duration_s
        if (
            isinstance(d, bool)
            or not isinstance(d, (int, float))
            or not (math.isfinite(d) and 0 < d <= MAX_DURATION_S)
        ):
            raise LegPinValueError(
                f"walk duration = {d!r} s: must be a number in (0, {MAX_DURATION_S:g}] s"
            )
        self.wrenches.check_within(d)
        p = self.push
        if p is not None and self.command is not None:
            raise LegPinValueError(
                "a push with a velocity command: its recovery is measured against the trot's "
                "2 lambda / T; push a commanded walk with a wrench (WalkSpec.wrenches, --wrench)"
            )
        if p is not None:
            for value, what, lo, hi in (
                (p.force_n, "push force", -1e5, 1e5),
                (p.duration_s, "push duration", 0.0, d),
                (p.start_s, "push start", 0.0, d),
                (p.direction_deg, "push direction", -360.0, 360.0),
            ):
                if not (math.isfinite(value) and lo <= value <= hi):
                    raise LegPinValueError(
                        f"{what} = {value!r}: must be a finite number in [{lo:g}, {hi:g}]"
                    )
            first, last = p.recovery_window_s(self.trot.period_s)
            if last > d + 1e-9:
                raise LegPinValueError(
                    f"a push ending at {p.end_s:g} s needs a walk of >= {last:g} s "
                    "to measure the recovery "
                    f"{PUSH_RECOVERY_S:g} s after it (duration_s = {d:g} s)"
                )
            if first < -1e-9:
                period = self.trot.period_s
                raise LegPinValueError(
                    f"a push ending at {p.end_s:g} s: its recovery, the speed over the period "
                    f"({period:g} s) ending {PUSH_RECOVERY_S:g} s after it, "
                    "would begin in the start-up; it must end at >= "
                    f"{period - PUSH_RECOVERY_S:g} s"
                )

    @property
    def commanded_speed_m_s(self) -> float:
        """2 lambda / T [m/s] (with a command: its first segment's horizontal speed)."""
        if self.command is not None:
            vx, vy, _ = self.command.at(0.0)
            return math.hypot(vx, vy)
        return 2.0 * self.trot.step_m / self.trot.period_s

    @property
    def heading_rad(self) -> float:
        """The walking direction in the world [rad] (0: +X, the straight trot; pi/2: +Y)."""
        return 0.0 if self.trot.direction == "straight" else 0.5 * math.pi


def control_hz(timestep_s: float) -> float:
    """The walk's control rate on a model stepping ``timestep_s`` [s] [Hz].

    CONTROL_HZ, or one control step per MuJoCo step when the step is longer than its period.

    Args:
        timestep_s: MuJoCo's step [s].
    """
    return min(CONTROL_HZ, 1.0 / timestep_s)


@dataclass(frozen=True)
class WalkResult:
    """The simulated walk, sampled at RECORD_HZ (at 1 kHz control) from t = 0 (start-up included).

    Attributes:
        spec: The walk.
        t: Instants, (N,) [s].
        trunk_position_m: (N, 3) [m]. trunk_rpy_rad: roll, pitch, yaw, (N, 3) [rad].
        trunk_velocity_m_s: (N, 3) [m/s] (world). trunk_angular_velocity_rad_s: (N, 3) [rad/s]
            (trunk axes).
        foot_position_m: Foot points (the contact spheres' centres), world, (N, 4, 3) [m].
        foot_velocity_m_s, foot_angular_velocity_rad_s: The foot spheres' velocity and angular
            velocity, world axes, (N, 4, 3) [m/s, rad/s] (record only: the slip of the contact
            point).
        contact_force_n: Ground force on each foot as MuJoCo computed it (record only), (N, 4, 3)
            [N].
        stance: Legs under force control, (N, 4).
        lengths_m, rates_m_s, tau_n: Cylinder lengths [m], rates [m/s], forces [N], each (N, 4, 3).
        qpos: MuJoCo qpos per sample, (N, nq).
        saturated_fraction: Fraction of the measured walk's control steps (t >= START_S) x cylinders
            at the hydraulic limit (None: no control step after the start-up, a fall in it).
        qp_solves, qp_fallbacks: QPs solved and fallbacks taken.
        fell_at_s: Instant of a fall (None: no fall). fall_reason: Why ("" without fall).
        control_s: Wall time in the controller [s]. control_steps: Steps taken. wall_s: Wall time
            [s].
        params: The robot that walked (its metrics and report are that robot's).
        hydraulics: Under hydraulic actuation, the valves' and chambers' record (None: ideal).
        loop_gap_m: The largest loop gap of each sample (the distance between a loop connect's
            two sites), (N,) [m].
        cpu_s: CPU time of the walk (this process) [s]. control_cpu_s: Its share in the
            controller [s].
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
    saturated_fraction: float | None
    qp_solves: int
    qp_fallbacks: int
    fell_at_s: float | None
    fall_reason: str
    control_s: float
    control_steps: int
    wall_s: float
    params: QuadrupedParameters
    hydraulics: HydraulicWalk | None = None
    loop_gap_m: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0))
    cpu_s: float = 0.0
    control_cpu_s: float = 0.0

    @property
    def loop_gap_max_m(self) -> float | None:
        """The largest loop gap over the walk, start-up included [m] (None: no sample)."""
        return float(self.loop_gap_m.max()) if self.loop_gap_m.size else None

    @property
    def simulated_s(self) -> float:
        """The time simulated: the last sample's instant [s] (0 without a sample)."""
        return float(self.t[-1]) if self.t.size else 0.0

    @property
    def realtime_factor(self) -> float | None:
        """Simulated time over wall time, start-up included (None: nothing simulated)."""
        return self.simulated_s / self.wall_s if self.simulated_s > 0 and self.wall_s > 0 else None

    @property
    def simulation_s(self) -> float:
        """Wall time outside the controller: MuJoCo's steps and the walk's bookkeeping [s]."""
        return self.wall_s - self.control_s

    @property
    def simulation_cpu_s(self) -> float:
        """CPU time outside the controller [s]."""
        return self.cpu_s - self.control_cpu_s


@dataclass(frozen=True)
class HydraulicWalk:
    """The hydraulic side of a walk, sampled with it (N samples).

    Attributes:
        pressures_pa: Chamber pressures (cap, annulus) of each cylinder, (N, 2, 4, 3) [Pa].
        spool: Spool positions, (N, 4, 3) [-], in [-1, 1].
        supply_flow_m3_s: Flow each valve draws from the supply, (N, 4, 3) [m^3/s].
        force_n: The cylinder forces MuJoCo applied (pressure force less friction), (N, 4, 3)
            [N] (``WalkResult.tau_n`` holds the controller's wanted forces).
        totals: What the supply delivered over the measured walk (None: no measured step).
    """

    pressures_pa: np.ndarray
    spool: np.ndarray
    supply_flow_m3_s: np.ndarray
    force_n: np.ndarray
    totals: HydraulicTotals | None


class WalkInterrupted(BaseException):  # noqa: N818 (named like KeyboardInterrupt, its usual cause)
    """A walk stopped from outside before its end (:func:`simulate_walk` with ``keep_partial``).

    A ``BaseException``, as its cause: ``except Exception`` lets it by.

    Attributes:
        result: The walk up to the interruption: every sample recorded until then (none of the
            unfinished control step), the run's counters and clocks so far.
        at_s: The simulated time reached when it stopped [s] (the last sample's instant or later).
        cause: What stopped it (``KeyboardInterrupt``, or the command line's exception of a signal).
    """

    def __init__(self, result: WalkResult, at_s: float, cause: BaseException) -> None:
        """Hold the partial walk and its cause.

        Args:
            result: The walk up to the interruption.
            at_s: The simulated time reached [s].
            cause: What stopped it.
        """
        super().__init__(f"walk interrupted at t = {at_s:.3f} s")
        self.result, self.at_s, self.cause = result, at_s, cause


@dataclass
class RunCounters:
    """The run's counters, filled in as the walk is simulated.

    Attributes:
        fell_at_s: Instant of a fall or a stop (None: none) [s].
        fall_reason: Why ("" without fall).
        control_s: Wall time in the controller [s].
        control_cpu_s: CPU time in the controller [s].
        saturated: Cylinder forces at the hydraulic limit over the measured walk's control steps.
        measured_steps: Control steps of the measured walk (t >= START_S).
    """

    fell_at_s: float | None = None
    fall_reason: str = ""
    control_s: float = 0.0
    control_cpu_s: float = 0.0
    saturated: int = 0
    measured_steps: int = 0

    def stop(self, t_s: float, reason: str) -> None:
        """Record that the walk ended early at ``t_s`` [s] for ``reason``."""
        self.fell_at_s, self.fall_reason = t_s, reason

    @property
    def saturated_fraction(self) -> float | None:
        """Fraction of the measured steps x cylinders at the limit (None: no measured step)."""
        return self.saturated / (12.0 * self.measured_steps) if self.measured_steps else None


def _diverged(data) -> bool:
    """Whether MuJoCo's state holds a non-finite number.

    Such a state is never measured nor recorded.
    """
    # a sum is finite only if every term is (a NaN or an infinity makes it NaN or infinite)
    return not math.isfinite(float(data.qpos.sum()) + float(data.qvel.sum()))


def _fall(position: np.ndarray, angles: np.ndarray, gap: float, ground_m: float = 0.0) -> str:
    """Why the robot has fallen at this sample ("" when it stands).

    Trunk too low above the ground under it (``ground_m``: its height [m]) or tilted, loops opened
    (``gap``: the largest loop gap [m]).
    """
    height = position[2] - ground_m
    if height < FALL_HEIGHT_M:
        return f"trunk {height:.3f} m above the ground, below {FALL_HEIGHT_M:g} m"
    if max(abs(angles[0]), abs(angles[1])) > FALL_TILT_RAD:
        return (
            f"trunk tilted: roll {math.degrees(angles[0]):+.1f} deg, "
            f"pitch {math.degrees(angles[1]):+.1f} deg"
        )
    if gap > MAX_LOOP_GAP_M:
        return f"loops opened by {gap:.3e} m (limit {MAX_LOOP_GAP_M:g} m)"
    return ""


#: Recorded quantities, in the order :func:`_record` appends them.
_KEYS = (
    "t",
    "pos",
    "rpy",
    "vel",
    "omega",
    "feet",
    "foot_v",
    "foot_w",
    "contact",
    "stance",
    "l",
    "ld",
    "tau",
    "qpos",
    "gap",
)
#: Recorded under hydraulic actuation: pressures, spools, supply flows, applied forces.
_HYDRAULIC_KEYS = ("hyd_p", "hyd_spool", "hyd_q", "hyd_f")
#: Shape of one sample of each (``qpos``: (nq,)), for the arrays of a walk that recorded none.
_SAMPLE_SHAPES: dict[str, tuple[int, ...]] = {
    "t": (),
    "gap": (),
    "pos": (3,),
    "rpy": (3,),
    "vel": (3,),
    "omega": (3,),
    "stance": (4,),
    **{k: (4, 3) for k in ("feet", "foot_v", "foot_w", "contact", "l", "ld", "tau")},
    "hyd_p": (2, 4, 3),
    **{k: (4, 3) for k in ("hyd_spool", "hyd_q", "hyd_f")},
}


def _record(rec: dict[str, list], sim: _Simulation, meas, angles: np.ndarray, out) -> float:
    """Append one sample: the measurement, record-only MuJoCo quantities, the controller output.

    Returns:
        The sample's largest loop gap [m] (recorded last: ``loop_gaps`` updates MuJoCo's
        positions to ``qpos``).
    """
    walk, data = sim.walk, sim.data
    values = (
        meas.t_s,
        meas.trunk_position_m,
        angles,
        meas.trunk_velocity_m_s,
        meas.trunk_angular_velocity_rad_s,
        data.xpos[walk.feet_body],  # a copy (an index array)
        *walk.foot_twists(data),
        walk.contact_forces(data),
        out.stance,
        meas.lengths_m,
        meas.rates_m_s,
        out.tau_n,
        data.qpos.copy(),
    )
    for key, value in zip(_KEYS[:-1], values, strict=True):
        rec[key].append(value)
    gap = float(sim.robot.loop_gaps().max())
    rec["gap"].append(gap)
    return gap


def _arrays(rec: Mapping[str, list], nq: int) -> dict[str, np.ndarray]:
    """The recorded samples as arrays, of the right shapes also when none was recorded.

    Args:
        rec: Samples per key of :data:`_KEYS`.
        nq: MuJoCo's ``nq`` (the width of ``qpos``).
    """
    out = {}
    for key, values in rec.items():
        if values:
            out[key] = np.array(values)
        else:
            shape = (0, *_SAMPLE_SHAPES.get(key, (nq,)))
            out[key] = np.zeros(shape, dtype=bool if key == "stance" else float)
    return out


def _result(
    spec: WalkSpec,
    arr: dict[str, np.ndarray],
    ctl: TrotController,
    run: RunCounters,
    clocks: tuple[float, float],
    params: QuadrupedParameters,
) -> WalkResult:
    """The :class:`WalkResult` of the recorded samples and the run's counters.

    Args:
        spec: The walk.
        arr: The recorded samples (:func:`_arrays`).
        ctl: The controller.
        run: The run's counters.
        clocks: Wall and CPU time of the walk [s].
        params: The robot that walked.
    """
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
        saturated_fraction=run.saturated_fraction,
        qp_solves=ctl.qp.solves,
        qp_fallbacks=ctl.qp.fallbacks,
        fell_at_s=run.fell_at_s,
        fall_reason=run.fall_reason,
        control_s=run.control_s,
        control_steps=ctl.steps,
        wall_s=clocks[0],
        params=params,
        loop_gap_m=arr["gap"],
        cpu_s=clocks[1],
        control_cpu_s=run.control_cpu_s,
    )


#: Instants over one trot period at which :func:`check_gait` checks the planned foot paths.
GAIT_CHECK_SAMPLES = 201


def check_gait(spec: WalkSpec, params: QuadrupedParameters) -> None:
    """Refuse a trot whose planned foot paths leave a leg's workspace.

    :func:`simulate_walk` runs this check first.

    The check of ``leg-pin quadruped``: every leg's foot path over one period
    (:data:`GAIT_CHECK_SAMPLES` instants, the trunk moving) inside its leg's workspace, and the legs
    clear of each other and of the trunk at the nominal stance. It needs the robot, which
    :class:`WalkSpec` does not hold.

    Args:
        spec: The walk.
        params: Quadruped parameters.

    Raises:
        WorkspaceError: A planned foot path outside its leg's workspace (leg, time, point, limit).
        ClearanceError: Legs interfering with the trunk or each other at the nominal stance.
    """
    instants = np.linspace(0.0, spec.trot.period_s, GAIT_CHECK_SAMPLES)
    trot_motion(spec.trot, instants, params, trunk="moving")
    if spec.command is None:
        return
    spec.command.check_limits(**COMMAND_LIMITS)
    period = spec.trot.period_s
    # each hip's velocity: the trunk's and the yaw rate's at the hip (wz x hip)
    hip_x, hip_y = params.hip_x, params.hip_y
    segments = spec.command.segments
    forward = max(abs(s.vx_m_s) + abs(s.wz_rad_s) * hip_y for s in segments)
    lateral = max(abs(s.vy_m_s) + abs(s.wz_rad_s) * hip_x for s in segments)
    for direction, speed in (("straight", forward), ("lateral", lateral)):
        if speed > 0.0:  # the step the command's speed needs: lambda = v T / 2
            trot = dataclasses.replace(spec.trot, direction=direction, step_m=0.5 * speed * period)
            trot_motion(trot, instants, params, trunk="moving")


def simulate_walk(
    spec: WalkSpec,
    params: QuadrupedParameters | None = None,
    controller: TrotController | None = None,
    *,
    progress: Callable[[float], None] | None = None,
    keep_partial: bool = False,
    spec_hook: Callable[[Any], None] | None = None,
    step_hook: Callable[[Any, Any, float], None] | None = None,
) -> WalkResult:
    """Walk the quadruped in MuJoCo: START_S of start-up, then ``spec.duration_s`` measured.

    The trot is checked against the robot first (:func:`check_gait`): a gait outside the workspace
    is refused before MuJoCo is loaded. Neither ``progress``, ``keep_partial`` nor a ``step_hook``
    that only reads changes the walk: its samples are the same, bit for bit.

    Args:
        spec: The walk.
        params: Quadruped parameters (default: the packaged ones; the MuJoCo model is built from
            them).
        controller: The controller (default: :class:`~leg_pin.control.controller.TrotController`
            with its default gains, trot starting at TROT_START_S, speed ramp RAMP_S).
        progress: Called with the simulated time reached [s] every :data:`PROGRESS_S` of it, and
            once at the end (a progress bar; None: not called).
        keep_partial: On a ``KeyboardInterrupt`` (Ctrl-C) or another exception that is not an
            ``Exception`` (a signal the command line turned into one) during the steps, raise
            :class:`WalkInterrupted` holding the walk up to then instead of the bare exception.
        spec_hook: Called with the MuJoCo model's ``mujoco.MjSpec`` (the terrain already in it)
            before it is compiled: a payload, another friction, a body or a sensor of one's own
            (None: the model as generated).
        step_hook: Called at the start of every control step, before the controller reads the
            state, with MuJoCo's model, its data and the simulated time t [s] that data is at (t
            = 0: nothing simulated yet): a live viewer (it must only read them; None: not called,
            and the control step does no work for it). What it raises ends the walk as it would
            at that point of a step (a ``KeyboardInterrupt``, with ``keep_partial``: a
            :class:`WalkInterrupted` holding the walk up to t).

    Returns:
        The :class:`WalkResult` (up to the fall if the robot fell).

    Raises:
        WorkspaceError: A planned foot path outside its leg's workspace (nothing is simulated).
        ClearanceError: Legs interfering with the trunk or each other at the nominal stance.
        WalkInterrupted: With ``keep_partial``: the walk was stopped from outside (its ``cause``).
    """
    params = params or load_quadruped_parameters()
    check_gait(spec, params)
    mujoco = import_mujoco()
    robot = mujoco_from_parameters(
        params.leg,
        params,
        "quadruped",
        actuation="force",
        model=spec.model,
        spec_hook=_spec_editor(spec, spec_hook),
    )  # servos off
    _stand_on(spec.terrain.initial_tilt_rotation(spec.heading_rad), robot.model, robot.data)
    sim = _Simulation(mujoco, spec, robot, controller or default_controller(spec, params))
    rec: dict[str, list] = {k: [] for k in _KEYS + (_HYDRAULIC_KEYS if sim.drive else ())}
    sim.mujoco.mj_forward(sim.model, sim.data)
    began, began_cpu = time.perf_counter(), time.process_time()
    run = RunCounters()
    try:
        _steps(sim, rec, run, progress, step_hook)
    except BaseException as exc:
        if not keep_partial or isinstance(exc, Exception):
            raise
        _trim(rec)
        clocks = (time.perf_counter() - began, time.process_time() - began_cpu)
        # raised here, so that no frame of its traceback keeps the exception (and the run) alive
        raise WalkInterrupted(_finish(sim, rec, run, clocks, params), sim.reached_s, exc) from exc
    clocks = (time.perf_counter() - began, time.process_time() - began_cpu)
    return _finish(sim, rec, run, clocks, params)


def default_controller(spec: WalkSpec, params: QuadrupedParameters) -> TrotController:
    """The walk's controller: default gains, the trot from TROT_START_S, the speed ramp RAMP_S.

    With the walk's command (its time counted from START_S) if it has one.

    Args:
        spec: The walk.
        params: Quadruped parameters.
    """
    command = None if spec.command is None else spec.command.at
    return TrotController(
        params,
        spec.trot,
        start_s=TROT_START_S,
        ramp_s=RAMP_S,
        command=command,
        command_from_s=START_S if command is not None else None,
    )


def _spec_editor(
    spec: WalkSpec, hook: Callable[[Any], None] | None
) -> Callable[[Any], None] | None:
    """The MjSpec edit of a walk: its terrain, its model change, then the caller's ``hook``.

    None: nothing to do.
    """
    change = spec.change.as_hook()
    if spec.terrain.kind == "flat" and change is None and hook is None:
        return None

    def edit(mj_spec: Any) -> None:
        spec.terrain.add_to_spec(mj_spec, spec.heading_rad)
        if change is not None:
            change(mj_spec)
        if hook is not None:
            hook(mj_spec)

    return edit


def _stand_on(rotation: np.ndarray, model: Any, data: Any) -> None:
    """Turn the robot's start pose rigidly by ``rotation`` about the world origin (a cross slope).

    The free joint's position p -> R p and orientation Q -> R Q; the joints unchanged.
    """
    if np.array_equal(rotation, np.eye(3)):
        return
    mujoco = import_mujoco()
    adr = int(model.joint("trunk_free").qposadr[0])
    q = data.qpos
    q[adr : adr + 3] = rotation @ q[adr : adr + 3]
    turn, quat = np.empty(4), np.empty(4)
    mujoco.mju_mat2Quat(turn, np.ascontiguousarray(rotation).ravel())
    mujoco.mju_mulQuat(quat, turn, q[adr + 3 : adr + 7].copy())
    q[adr + 3 : adr + 7] = quat


def _finish(
    sim: _Simulation,
    rec: dict[str, list],
    run: RunCounters,
    clocks: tuple[float, float],
    params: QuadrupedParameters,
) -> WalkResult:
    """The :class:`WalkResult` of the recorded samples (the hydraulic record too, if any)."""
    arrays = _arrays(rec, sim.model.nq)
    result = _result(sim.spec, arrays, sim.ctl, run, clocks, params)
    if sim.drive is None:
        return result
    return dataclasses.replace(result, hydraulics=_hydraulic_walk(arrays, sim.drive.totals()))


def _steps(
    sim: _Simulation,
    rec: dict[str, list],
    run: RunCounters,
    progress: Callable[[float], None] | None,
    step_hook: Callable[[Any, Any, float], None] | None = None,
) -> None:
    """Every control step of the walk, ``progress`` called every PROGRESS_S and at the end.

    ``step_hook`` (model, data, t) is called before each step (none: the step as it is).
    """
    every = max(1, round(PROGRESS_S * sim.hz))
    advance = sim.advance if step_hook is None else _hooked(sim, step_hook)
    for i in range(sim.steps + 1):
        if not advance(i, rec, run):
            break
        if progress is not None and i % every == 0:
            progress(sim.reached_s)
    if progress is not None:
        progress(sim.reached_s)


def _hooked(
    sim: _Simulation, hook: Callable[[Any, Any, float], None]
) -> Callable[[int, dict[str, list], RunCounters], bool]:
    """``sim.advance`` with ``hook(model, data, t)`` called first, t = the step's instant [s]."""
    model, data, hz, advance = sim.model, sim.data, sim.hz, sim.advance

    def hooked(i: int, rec: dict[str, list], run: RunCounters) -> bool:
        hook(model, data, i / hz)
        return advance(i, rec, run)

    return hooked


def _trim(rec: dict[str, list]) -> None:
    """Drop a sample an interruption left half-recorded: every list cut to the shortest one's."""
    n = min((len(values) for values in rec.values()), default=0)
    for values in rec.values():
        del values[n:]


def _hydraulic_walk(arrays: dict[str, np.ndarray], totals: HydraulicTotals | None) -> HydraulicWalk:
    """The :class:`HydraulicWalk` of the recorded hydraulic samples."""
    return HydraulicWalk(
        pressures_pa=arrays["hyd_p"],
        spool=arrays["hyd_spool"],
        supply_flow_m3_s=arrays["hyd_q"],
        force_n=arrays["hyd_f"],
        totals=totals,
    )


class _Simulation:
    """The MuJoCo side of a walk: its model and data, the controller, the control and record rates.

    Args:
        mujoco: The ``mujoco`` module.
        spec: The walk.
        robot: The force-actuated MuJoCo quadruped
            (``mujoco_from_parameters(..., actuation="force")``).
        ctl: The controller.
    """

    def __init__(self, mujoco, spec: WalkSpec, robot, ctl: TrotController) -> None:
        """Set up the rates and the step counts (see the class docstring)."""
        self.mujoco = mujoco
        self.spec, self.robot, self.ctl = spec, robot, ctl
        self.model, self.data = robot.model, robot.data
        # MuJoCo's sensors off in its steps (the dynamics as they are): SensorSuite computes
        # what the estimator reads once per control step
        self.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
        self.walk = WalkModel(self.model)
        self.hz = control_hz(self.model.opt.timestep)
        self.sensors: SensorSuite | None = None
        self.estimator: StateEstimator | None = None
        if spec.state == "estimated":
            noise = ImuNoise() if spec.noise is None else spec.noise
            self.sensors = SensorSuite(self.model, noise, seed=spec.noise_seed)
            self.estimator = StateEstimator(ctl.params, 1.0 / self.hz, noise)
            q = self.walk.free_q
            self.estimator.reset(self.data.qpos[q : q + 3].copy())
        self.substeps = max(1, round(1.0 / (self.hz * self.model.opt.timestep)))
        self.per_record = max(1, round(self.hz / RECORD_HZ))
        self.steps = math.ceil(
            (START_S + spec.duration_s) * self.hz - 1e-6
        )  # at least the duration asked for
        self.measured_from = round(START_S * self.hz)
        self.trunk_body = self.model.body("trunk").id
        #: The trunk's row of ``xfrc_applied`` and the force actuators' ``ctrl`` indices, (12,).
        self._trunk_wrench = self.data.xfrc_applied[self.trunk_body]
        self._force_index = self.walk.force.ravel()
        self.reached_s = 0.0  # the simulated time MuJoCo's state has reached [s]
        self.push_direction: np.ndarray | None = None  # the push's, set when it begins
        self.drive: HydraulicDrive | None = None
        if spec.actuation == "hydraulic":
            leg = ctl.params.leg
            hyd = leg.hydraulics
            self.drive = HydraulicDrive(
                mujoco,
                self.model,
                self.data,
                self.walk.force,
                self.walk.qadr,
                self.walk.dofadr,
                (leg.limits.stroke_min, leg.limits.stroke_max),
                hyd.cylinder,
                hyd.valve,
            )

    def control(
        self, i: int, t: float, run: RunCounters, exact: bool = True
    ) -> tuple[Measurement | None, ControlOutput] | None:
        """Stage 1: measure, run the controller, apply its forces.

        None if the walk diverged or stopped (the reason in ``run``).

        Args:
            i: Control step.
            t: Its instant [s].
            run: The run's counters (controller time, saturation, an early end).
            exact: Measure the exact state (the record's) also when the controller reads its
                sensors (False: the measurement returned is None then).
        """
        d = self.data
        if _diverged(d):
            run.stop(t, "the simulation diverged (non-finite state)")
            return None
        # the exact state: the record's, the falls' (and the controller's, state="perfect")
        perfect = self.estimator is None or self.sensors is None
        meas = self.walk.measure(d, t) if exact or perfect else None
        tic, tic_cpu = time.perf_counter(), time.process_time()
        try:
            if self.estimator is None or self.sensors is None:
                assert meas is not None  # measured above (perfect)
                out = self.ctl.step(meas)
            else:  # what the robot's sensors and its estimator give
                # the reading's shapes are SensorSuite.read's by construction: not checked again
                reading = self.sensors.read(d, t)
                out = self.ctl.step(self.estimator.update(reading, shapes_checked=True))
        except (
            LegPinError
        ) as exc:  # e.g. a measured foot outside its leg's workspace: the walk has failed
            run.stop(t, f"the controller stopped: {exc}")
            return None
        run.control_s += time.perf_counter() - tic
        run.control_cpu_s += time.process_time() - tic_cpu
        if i >= self.measured_from:
            run.measured_steps += 1
            run.saturated += int(out.saturated.sum())
        if self.drive is None:
            d.ctrl[self._force_index] = out.tau_n.ravel()
        else:
            if i == 0:
                self.drive.start(out.tau_n)
            self.drive.measuring = i >= self.measured_from
            self.drive.control(out.tau_n, 1.0 / self.hz)
        return meas, out

    def record(
        self,
        t: float,
        rec: dict[str, list],
        meas: Measurement,
        out: ControlOutput,
        run: RunCounters,
    ) -> bool:
        """Stage 2: record one sample; False when the robot has fallen (in ``run``).

        Args:
            t: The instant [s].
            rec: Samples per key of :data:`_KEYS`.
            meas: The step's measurement.
            out: The controller's output.
            run: The run's counters.
        """
        angles = rpy(meas.trunk_rotation)
        gap = _record(rec, self, meas, angles, out)
        if self.drive is not None:
            sample = self.drive.sample()
            rec["hyd_p"].append(sample["pressures"])
            rec["hyd_spool"].append(sample["spool"])
            rec["hyd_q"].append(sample["q_supply"])
            rec["hyd_f"].append(sample["force"])
        terrain = self.spec.terrain
        ground = 0.0  # flat: Terrain.height_m's zero
        if terrain.kind != "flat":
            x, y, _ = meas.trunk_position_m
            ground = float(terrain.height_m(x, y, self.spec.heading_rad))
        reason = _fall(meas.trunk_position_m, angles, gap, ground)
        if reason:
            run.stop(t, reason)
        return not reason

    def integrate(self, t: float) -> None:
        """Stage 3: the push (if it acts at ``t`` [s]) and one control period of MuJoCo steps."""
        d, push, body = self.data, self.spec.push, self.trunk_body
        self._trunk_wrench[:] = 0.0
        if (
            push is not None
            and START_S + push.start_s <= t < START_S + push.start_s + push.duration_s
        ):
            if self.push_direction is None:  # fixed in the world from the trunk's heading now
                xmat = d.xmat[body]
                yaw = math.atan2(float(xmat[3]), float(xmat[0]))
                angle = yaw + math.radians(push.direction_deg)
                self.push_direction = np.array([math.cos(angle), math.sin(angle), 0.0])
            d.xfrc_applied[body, :3] = push.force_n * self.push_direction
        if self.spec.wrenches.wrenches:
            d.xfrc_applied[body] += self.spec.wrenches.applied(
                t - START_S, d.xpos[body], d.xmat[body], d.xipos[body]
            )
        if self.drive is None:
            self.mujoco.mj_step(self.model, d, nstep=self.substeps)
        else:
            self.drive.step(self.substeps, t)

    def advance(self, i: int, rec: dict[str, list], run: RunCounters) -> bool:
        """One control step ``i``: control, record (every ``per_record`` and the last), integrate.

        Args:
            i: Control step.
            rec: Samples per key of :data:`_KEYS`.
            run: The run's counters.

        Returns:
            False when the walk ends at this step (fall, stop, divergence or its last step).
        """
        t = i / self.hz
        records = i % self.per_record == 0 or i == self.steps  # the last instant too
        step = self.control(i, t, run, exact=records)
        if step is None:
            return False
        meas, out = step
        if records and not self.record(t, rec, cast(Measurement, meas), out, run):
            return False  # the walk is recorded to its end
        if i == self.steps:
            return False
        self.integrate(t)
        self.reached_s = (i + 1) / self.hz
        return True
