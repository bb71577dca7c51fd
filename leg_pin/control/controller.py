"""The trot controller: gait schedule, trunk wrench, stance-force QP, swing legs.

All in cylinder forces.

Sensing (:class:`Measurement`): what the robot measures, nothing else: the trunk's position,
orientation, linear velocity (world) and angular velocity (trunk frame) — from the state estimator
(:mod:`.estimation`) on the robot's sensors, or exact in simulation —, the twelve cylinder lengths
and rates, and one binary contact flag per foot. The controller never sees contact forces,
constraint forces or a plan's ideal forces, nor the terrain: it estimates the ground from its feet.

One control step (:meth:`TrotController.step`):

1. the schedule (:mod:`.schedule`) says which legs stand and which swing: a leg stands when the
   schedule puts it in stance and its foot touches, or when it touches late in its swing (it has
   landed early on higher ground; unless it is behind its path: a stumble on a riser, it rises and
   goes on); at a handover before the new pair has landed (fewer than two such legs), the legs that
   stood the step before and still touch keep carrying (so that no step loads one foot alone); a
   stance leg near its hip-roll limit brings the swing down early (step timing); the robot stands
   when its command is rest;
2. the legs' maps (:mod:`.leg_maps`): foot points from the lengths (forward kinematics), their
   velocities through the closed-loop foot Jacobian, and one call of the hand-derived inverse
   dynamics giving each leg's cylinder forces as an affine function of its ground force;
3. the reference (:mod:`.reference`: the command's velocity and heading, rate limited) and the
   ground (:mod:`.ground`: the plane of the feet's last stance points);
4. stance (:mod:`.stance_qp`): a trunk wrench from feedback on the velocity (with a bounded
   integral of its error), the height above the ground plane, the orientation (pitched with the
   plane along the heading, level across it) and the angular velocity (gravity and the reference's
   acceleration compensated with the total robot mass), spread over the stance feet by the QP
   (friction pyramids in the ground plane's frame), and mapped to cylinder forces through each
   leg's statics plus its own gravity and dynamics;
5. swing (:mod:`.swing`): Raibert's foothold on the ground plane and the paper's foot path,
   tracked in cylinder space (PD on the lengths and rates that the inverse kinematics of the path
   gives) with the leg's own inverse dynamics along the path as feed-forward;
6. every force inside the hydraulic range (a force beyond it is the cylinder's limit: counted),
   the range of the legs' cylinders (:func:`~leg_pin.model.description.cylinder_force_range_n` of
   the parameters the controller is built with).

The robot: :func:`leg_pin.control._body.robot_body` (one rigid body at the nominal stance). The
default command is 2 lambda / T along the trot's direction, the speed of ``leg-pin quadruped``'s
trot (its stance feet do not slip), ramped up from rest over ``ramp_s``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import LegPinValueError
from ..model.kinematics import reachable
from ..model.quadruped_description import LEG_NAMES, QuadrupedParameters
from ..motion.gait import DIRECTIONS, cycloid_lift
from ..motion.trot import TrotSpec
from ._body import robot_body
from .ground import GroundEstimate, GroundEstimator, GroundSettings
from .leg_maps import MIRRORS, AffineCylinderForces, LegMaps, LegState
from .reference import (
    CommandFunction,
    Reference,
    ReferenceSettings,
    VelocityReference,
    constant_command,
)
from .schedule import LegPhase, TrotSchedule
from .stance_qp import QPSettings, StanceQP, StanceSolution
from .swing import FootTarget, SwingSettings, foothold_at, swing_point

#: The robot stands when its command is rest and its reference velocity has come below this
#: [m/s] (and its yaw rate below STAND_YAW_RATE_RAD_S [rad/s]); it trots again when the command
#: moves.
STAND_SPEED_M_S = 0.02
STAND_YAW_RATE_RAD_S = 0.02
#: A ground plane whose slopes are both below this is flat for the friction pyramids (1e-4: 0.006
#: deg; the QP keeps its constant friction rows, which a warm-started ProxQP likes) [-].
FLAT_SLOPE = 1e-4


@dataclass(frozen=True)
class Measurement:
    """What the controller reads at one instant.

    Attributes:
        t_s: Time [s].
        trunk_position_m: Trunk centre in the world, (3,) [m].
        trunk_rotation: World-from-trunk rotation matrix, (3, 3).
        trunk_velocity_m_s: Trunk centre's velocity, world axes, (3,) [m/s].
        trunk_angular_velocity_rad_s: Trunk angular velocity, trunk axes (a gyroscope), (3,)
            [rad/s].
        lengths_m: Cylinder lengths, (4, 3) [m] (legs in LEG_NAMES order; upper, lower, swing).
        rates_m_s: Cylinder rates, (4, 3) [m/s].
        contact: Binary contact of each foot, (4,).
    """

    t_s: float
    trunk_position_m: np.ndarray
    trunk_rotation: np.ndarray
    trunk_velocity_m_s: np.ndarray
    trunk_angular_velocity_rad_s: np.ndarray
    lengths_m: np.ndarray
    rates_m_s: np.ndarray
    contact: np.ndarray


@dataclass(frozen=True)
class Gains:
    """Feedback gains.

    Attributes:
        position: Centre-of-mass position gains along the walking direction, across it, vertical
            [1/s^2] (times the mass: N/m).
        velocity: Its velocity gains, same axes [1/s].
        orientation: Orientation gains (roll, pitch, yaw) [1/s^2] (times the inertia: N m/rad).
        angular_velocity: Angular-velocity gains [1/s].
        swing_kp_n_m: Swing legs' cylinder stiffness [N/m].
        swing_kd_n_s_m: Swing legs' cylinder damping [N s/m].
    """

    position: tuple[float, float, float] = (10.0, 10.0, 400.0)
    velocity: tuple[float, float, float] = (3.0, 3.0, 40.0)
    orientation: tuple[float, float, float] = (1000.0, 1000.0, 100.0)
    angular_velocity: tuple[float, float, float] = (60.0, 60.0, 20.0)
    swing_kp_n_m: float = 1.0e6
    swing_kd_n_s_m: float = 2.0e4


@dataclass(frozen=True)
class ControlOutput:
    """One control step's result.

    Attributes:
        tau_n: Cylinder forces to apply, (4, 3) [N], inside the hydraulic range.
        stance: Legs controlled as stance legs (force distribution), (4,).
        qp_solved: False when the QP fell back to the static share (True with no stance foot).
        saturated: Cylinders whose force was limited to the hydraulic range, (4, 3).
        foot_targets_m: Swing legs' desired foot points in the world, (4, 3) [m] (NaN for stance
            legs).
        stance_qp: The stance QP's :class:`~.stance_qp.StanceSolution` (None with no stance foot).
    """

    tau_n: np.ndarray
    stance: np.ndarray
    qp_solved: bool
    saturated: np.ndarray
    foot_targets_m: np.ndarray
    stance_qp: StanceSolution | None = None


@dataclass(frozen=True)
class Sensed:
    """What one step derives from its measurement and schedule (stage :meth:`TrotController.sense`).

    Attributes:
        omega_w: Trunk angular velocity, world axes, (3,) [rad/s].
        legs: The legs' measured foot points and velocities in their hip frames
            (:class:`~.leg_maps.LegState`).
        feet_w: Foot points in the world, (4, 3) [m].
        stance: Legs the schedule puts in stance that have contact, (4,).
        com_m: Centre of mass in the world, (3,) [m].
    """

    omega_w: np.ndarray
    legs: LegState
    feet_w: np.ndarray
    stance: np.ndarray
    com_m: np.ndarray

    @property
    def swing(self) -> np.ndarray:
        """Legs controlled as swing legs (not :attr:`stance`), (4,)."""
        return ~self.stance


@dataclass(frozen=True)
class SwingTargets:
    """Desired hip-frame motion of the swing legs (stage :meth:`TrotController.swing_targets`).

    NaN elsewhere.

    Attributes:
        position_m: Foot point, hip frame, (4, 3) [m].
        velocity_m_s: Its velocity, (4, 3) [m/s].
        acceleration_m_s2: Its acceleration, (4, 3) [m/s^2].
        world_m: Foot point in the world, (4, 3) [m].
    """

    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    world_m: np.ndarray


@dataclass(frozen=True)
class LegForceTargets:
    """The legs' affine cylinder-force maps along their targets.

    Stage :meth:`TrotController.leg_dynamics`.

    Attributes:
        maps: Per-leg cylinder forces, affine in the ground force
            (:class:`~.leg_maps.AffineCylinderForces`).
        foot_targets_m: Swing legs' desired foot points in the world, (4, 3) [m] (NaN for stance
            legs; a target outside its leg's workspace replaced by where the foot is).
    """

    maps: AffineCylinderForces
    foot_targets_m: np.ndarray


@dataclass(frozen=True)
class StanceForces:
    """Stance legs' cylinder forces (stage :meth:`TrotController.stance_forces`).

    Attributes:
        tau_n: Cylinder forces of the stance legs, (n, 3) [N] (n stance legs, in leg order).
        solution: The stance QP's :class:`~.stance_qp.StanceSolution` (None with no stance foot).
    """

    tau_n: np.ndarray
    solution: StanceSolution | None


def _rotation_error(rotation: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation vector taking the trunk to ``target``, world axes [rad].

    The vector of log(target R^T): ``rotation`` R and ``target`` world-from-trunk, (3, 3).
    """
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = (rotation @ target.T).tolist()
    cos = min(max(0.5 * (r00 + r11 + r22 - 1.0), -1.0), 1.0)
    angle = math.acos(cos)
    scale = 1.0 if angle < 1e-9 else angle / math.sin(angle)
    return np.array([r21 - r12, r02 - r20, r10 - r01]) * (-0.5 * scale)


def _cross(omega: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Each row of r turned by omega: omega x r_k, (k, 3) (np.cross's arithmetic, in floats)."""
    wx, wy, wz = omega.tolist()
    return np.array(
        [[wy * z - wz * y, wz * x - wx * z, wx * y - wy * x] for x, y, z in r.tolist()]
    ).reshape(-1, 3)


@dataclass
class _SwingMemory:
    start_m: np.ndarray = field(default_factory=lambda: np.full((4, 3), np.nan))
    hold_xy_m: np.ndarray = field(default_factory=lambda: np.full((4, 2), np.nan))
    was_stance: np.ndarray = field(default_factory=lambda: np.ones(4, dtype=bool))
    horizontal_from_s: np.ndarray = field(default_factory=lambda: np.zeros(4))
    rising: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=bool))
    hurried: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=bool))
    rose: np.ndarray = field(default_factory=lambda: np.zeros(4, dtype=bool))
    rise_to_m: np.ndarray = field(default_factory=lambda: np.full((4, 3), np.nan))
    target_m: np.ndarray = field(default_factory=lambda: np.full((4, 3), np.nan))
    target_velocity_m_s: np.ndarray = field(default_factory=lambda: np.zeros((4, 3)))


class TrotController:
    """Balance controller of the trot (see the module docstring).

    Args:
        params: Quadruped parameters.
        trot: The trot (direction, step lambda, lift H, period T; load and weight are not used).
        start_s: Instant the trot starts (every leg stands before) [s].
        ramp_s: Time the commanded speed takes to rise from 0 to the command's first value at the
            start [s] (the start-up's rate limit: its first speed over ``ramp_s``).
        gains: Feedback gains.
        qp: Force-distribution settings.
        swing: Foothold and swing-path settings.
        command: The heading-frame velocity command, a function of the time since
            ``command_from_s`` [s] returning (vx [m/s], vy [m/s], wz [rad/s]) (e.g. a
            :class:`~.command.VelocityCommand`'s ``at``); default: the trot's 2 lambda / T along its
            direction, constant.
        command_from_s: Instant the command's time counts from [s] (default: the end of the
            start-up's ramp, ``start_s + ramp_s``); before it, the command's first value.
        reference: Rate limits of the reference velocity and heading.
        ground: The ground-plane estimate's settings.
    """

    def __init__(
        self,
        params: QuadrupedParameters,
        trot: TrotSpec,
        start_s: float = 0.3,
        ramp_s: float = 1.0,
        gains: Gains | None = None,
        qp: QPSettings | None = None,
        swing: SwingSettings | None = None,
        *,
        command: CommandFunction | None = None,
        command_from_s: float | None = None,
        reference: ReferenceSettings | None = None,
        ground: GroundSettings | None = None,
    ) -> None:
        """Set up the maps, the QP, the schedule and the reference (see the class docstring)."""
        self.params, self.trot = params, trot
        self.gains, self.swing = gains or Gains(), swing or SwingSettings()
        self.body = robot_body(params)
        self.weight_n = self.body.mass_kg * params.leg.gravity
        self.maps = LegMaps(params)
        self.qp = StanceQP(self.weight_n, qp, tau_range_n=self.maps.tau_range_n)
        self.schedule = TrotSchedule(trot.period_s, start_s)
        if not (isinstance(ramp_s, int | float) and math.isfinite(ramp_s) and ramp_s >= 0.0):
            raise LegPinValueError(f"ramp_s = {ramp_s!r} s: must be a finite number >= 0 s")
        self.ramp_s = float(ramp_s)
        self.hips_m = np.stack([params.hip_position(leg) for leg in LEG_NAMES])
        self.speed_m_s = 2.0 * trot.step_m / trot.period_s
        if command is None:
            along = self.speed_m_s * np.eye(3)[DIRECTIONS[trot.direction]]
            command = constant_command(along[0], along[1])
        first = command(0.0)
        startup = math.hypot(first[0], first[1]) / self.ramp_s if self.ramp_s > 0 else math.inf
        self.reference = VelocityReference(
            command,
            start_s,
            start_s + self.ramp_s if command_from_s is None else command_from_s,
            startup,
            reference,
        )
        self.ground_settings = ground or GroundSettings()
        self.ground: GroundEstimator | None = None
        self.stand_height_m = params.leg.nominal_height - float(self.hips_m[0, 2])
        stance = np.tile([0.0, 0.0, -params.leg.nominal_height], (4, 1))
        self._jacobian = self.maps.evaluate(stance, 0 * stance, 0 * stance).jacobian
        self._memory = _SwingMemory()
        g = self.gains  # the attitude gains as arrays, once (the trunk wrench uses them every step)
        self._kr, self._kw = np.asarray(g.orientation), np.asarray(g.angular_velocity)
        self._catch_up_m = np.zeros(3)  # integral of the horizontal velocity error (bounded)
        self._t_last: float | None = None
        self._target_rotation = np.eye(3)
        self.saturation_count = 0
        self.workspace_holds = 0
        self.limit_holds = 0
        self.hurries = 0
        self.stumbles = 0
        limits = params.leg.limits
        self._roll_limit_rad = min(abs(limits.phi_min), abs(limits.phi_max))
        self.steps = 0

    def _hurry(self, sensed: Sensed, phase: LegPhase) -> bool:
        """End the swing early when a stance leg nears its hip-roll limit (step timing).

        A push sideways carries the trunk over its stance feet; once a stance leg's hip roll passes
        ``hurry_roll_fraction`` of its limit, the swinging pair is brought down within
        ``hurry_s`` (the schedule shifted) so that it takes the load before the stance leg reaches
        its limit. True when the schedule was shifted.
        """
        s = self.swing
        times, durations = phase.phase_time_s.tolist(), phase.phase_duration_s.tolist()
        swinging = [
            not stands and math.isfinite(d)
            for stands, d in zip(phase.stance.tolist(), durations, strict=True)
        ]
        stance = sensed.stance.tolist()
        if not any(swinging) or not any(stance):
            return False
        left = max(d - t for d, t, k in zip(durations, times, swinging, strict=True) if k)
        began = min(t for t, k in zip(times, swinging, strict=True) if k)
        if left <= s.hurry_s or began < 0.3 * self.schedule.swing_s:
            return False
        roll = max(  # the stance legs' hip roll [rad]
            abs(math.atan2(y, -z))
            for (_, y, z), k in zip(sensed.legs.foot_m.tolist(), stance, strict=True)
            if k
        )
        if roll < s.hurry_roll_fraction * self._roll_limit_rad:
            return False
        sch, shift = self.schedule, left - s.hurry_s
        self.schedule = dataclasses.replace(
            sch,
            start_s=sch.start_s - shift,
            stop_s=sch.stop_s - shift,  # a pending stop too
        )
        self._memory.hurried |= np.array(swinging)
        self.hurries += 1
        return True

    def _start_or_stop(self, t_s: float) -> None:
        """Stand when the command is rest and the reference has come to it; trot again when not.

        Standing begins at the next touchdown (the swinging pair lands first); a command that
        moves again cancels a stop not yet reached, or restarts the trot from now.
        """
        ref, sch = self.command(t_s), self.schedule
        if t_s < sch.start_s:
            return
        rest = ref.command == (0.0, 0.0, 0.0)
        settled = rest and float(np.abs(ref.velocity_m_s).max()) < STAND_SPEED_M_S
        settled = settled and abs(ref.yaw_rate_rad_s) < STAND_YAW_RATE_RAD_S
        if t_s >= sch.stop_s:  # standing: no distance to catch up (nor after the restart)
            self._catch_up_m = np.zeros(3)
        if settled and math.isinf(sch.stop_s):
            self.schedule = dataclasses.replace(sch, stop_s=sch.boundary_after(t_s))
        elif not rest and math.isfinite(sch.stop_s):
            if t_s < sch.stop_s:
                self.schedule = dataclasses.replace(sch, stop_s=math.inf)
            else:
                self.schedule = TrotSchedule(sch.period_s, t_s)

    def command(self, t_s: float) -> Reference:
        """The reference at ``t_s`` [s] (:class:`~.reference.Reference`: velocity and heading)."""
        return self.reference.update(t_s)

    def _track(self, m: Measurement, sensed: Sensed) -> None:
        """Advance the ground plane and the bounded integral of the velocity error to ``m.t_s``."""
        if self.ground is None:
            self.ground = GroundEstimator(sensed.feet_w, self.ground_settings)
        plane = self.ground.update(m.t_s, sensed.feet_w, sensed.stance)
        ref = self.command(m.t_s)
        dt = 0.0 if self._t_last is None else max(m.t_s - self._t_last, 0.0)
        self._t_last = m.t_s
        settings = self.reference.settings
        forward, left = settings.catch_up_m
        rate = settings.catch_up_rate_m_s
        c, sn = math.cos(ref.yaw_rad), math.sin(ref.yaw_rad)
        (ex, ey, _), (dx, dy, _) = self._catch_up_m, ref.velocity_m_s - m.trunk_velocity_m_s
        # in the heading frame: the error's rate bounded (a push is not integrated), the sum too
        df = min(max(c * dx + sn * dy, -rate), rate)
        dl = min(max(-sn * dx + c * dy, -rate), rate)
        f = min(max(c * ex + sn * ey + dt * df, -forward), forward)
        lat = min(max(-sn * ex + c * ey + dt * dl, -left), left)
        self._catch_up_m = np.array([c * f - sn * lat, sn * f + c * lat, 0.0])
        self._target_rotation = plane.heading_rotation(ref.yaw_rad)

    def _height_target(self, plane: GroundEstimate, trunk_m: np.ndarray) -> float:
        """The centre of mass's target height [m].

        The trunk standing on the plane with its legs along the normal, stand height above it.
        """
        stand = self.stand_height_m / plane.unit_normal()[2]  # along the vertical
        x, y, _ = trunk_m.tolist()
        trunk_z = plane.height_at(x, y) + stand
        return trunk_z + float(self._target_rotation[2] @ self.body.com_m)

    def _wrench(self, m: Measurement, com_m: np.ndarray, omega_w: np.ndarray) -> np.ndarray:
        """Desired ground wrench on the robot, world.

        Force [N], moment about the centre of mass [N m]. The gains (forward, left, vertical) act
        in the heading frame; the velocity reference runs along the ground plane.
        """
        ref = self.command(m.t_s)
        assert self.ground is not None  # set by _track
        plane = self.ground.plane
        (rx, ry, _), (vx, vy, vz) = ref.velocity_m_s.tolist(), m.trunk_velocity_m_s.tolist()
        (ex, ey, _), (ax, ay, az) = self._catch_up_m.tolist(), ref.acceleration_m_s2.tolist()
        dx, dy, dz = rx - vx, ry - vy, plane.slope_x * rx + plane.slope_y * ry - vz
        ez = self._height_target(plane, m.trunk_position_m) - float(com_m[2])
        c, sn = math.cos(ref.yaw_rad), math.sin(ref.yaw_rad)
        (kvf, kvl, kvz), (kpf, kpl, kpz) = self.gains.velocity, self.gains.position
        f = kvf * (c * dx + sn * dy) + kpf * (c * ex + sn * ey)  # heading frame
        left = kvl * (-sn * dx + c * dy) + kpl * (-sn * ex + c * ey)
        mass = self.body.mass_kg
        force = (
            mass * ((c * f - sn * left) + ax),
            mass * ((sn * f + c * left) + ay),
            mass * ((kvz * dz + kpz * ez) + az + self.params.leg.gravity),
        )
        wx, wy, wz = omega_w.tolist()
        alpha = self._kr * _rotation_error(m.trunk_rotation, self._target_rotation) + self._kw * (
            -wx,
            -wy,
            ref.yaw_rate_rad_s - wz,
        )
        rot = m.trunk_rotation
        moment = rot @ (self.body.inertia_kg_m2 @ (alpha @ rot))  # R I R^T alpha
        return np.array([*force, *moment.tolist()])

    def sense(self, m: Measurement, phase: LegPhase) -> Sensed:
        """Stage 1: the measured legs and feet, and which legs stand.

        Args:
            m: The :class:`Measurement`.
            phase: The schedule's :class:`~.schedule.LegPhase` at ``m.t_s``.

        Returns:
            The :class:`Sensed`.
        """
        rot = m.trunk_rotation
        omega_w = rot @ m.trunk_angular_velocity_rad_s
        lengths, past = self.maps.within_stroke(m.lengths_m)  # a cylinder pressed on its stop
        self.limit_holds += past
        legs = self.maps.feet(lengths, m.rates_m_s, self._jacobian)
        feet_w = m.trunk_position_m + (rot @ (self.hips_m + legs.foot_m).T).T
        contact = np.asarray(m.contact, dtype=bool)
        # a swing foot touching in the second part of its swing has landed early (a higher ground),
        # unless it is still short of its foothold: then it has stumbled on a riser (once a swing)
        early = phase.phase_time_s >= self.swing.early_touchdown_fraction * phase.phase_duration_s
        mem = self._memory
        # (a swing brought down early is behind its path by design: no stumble then)
        touched = contact & ~phase.stance & early
        if touched.any():
            self._stumbles(touched & ~mem.rose & ~mem.rising & ~mem.hurried, feet_w)
        stance = contact & (phase.stance | early) & ~(mem.rising & ~phase.stance)
        if np.count_nonzero(stance) < 2:  # a handover before the new pair has landed: the old one
            stance = stance | (self._memory.was_stance & contact)  # still carries
        com = m.trunk_position_m + rot @ self.body.com_m
        return Sensed(omega_w, legs, feet_w, stance, com)

    def _stumbles(self, stumbled: np.ndarray, feet_w: np.ndarray) -> None:
        """The touching swing feet behind their path's last target: they rise where they are.

        Args:
            stumbled: Swing feet touching late in their swing, not risen yet this swing, (4,).
            feet_w: Foot points in the world, (4, 3) [m].
        """
        if not stumbled.any():
            return
        mem = self._memory
        lag = mem.target_m[:, :2] - feet_w[:, :2]  # behind the target, along the path?
        heading = mem.target_velocity_m_s[:, :2]
        speed = np.sqrt((heading * heading).sum(axis=1))
        stumbled = stumbled & (
            (lag * heading).sum(axis=1) > self.swing.arrive_m * np.maximum(speed, 1e-9)
        )
        if stumbled.any():  # it rises the lift height where it is, then goes on (swing_targets)
            mem.rising |= stumbled
            mem.rise_to_m[stumbled] = feet_w[stumbled] + [0.0, 0.0, self.trot.lift_m]
            self.stumbles += int(stumbled.sum())

    def swing_targets(self, m: Measurement, sensed: Sensed, phase: LegPhase) -> SwingTargets:
        """Stage 2: desired hip-frame motion of the swing legs, and their world points.

        A leg the schedule swings follows its path to the foothold; one the schedule puts in stance
        without contact keeps descending: at the end of its path (late touchdown) or where it is
        (contact lost in stance).

        Args:
            m: The :class:`Measurement`.
            sensed: Stage 1's :class:`Sensed`.
            phase: The schedule's :class:`~.schedule.LegPhase`.

        Returns:
            The :class:`SwingTargets`.
        """
        pos, vel, acc, world = np.full((4, 4, 3), np.nan)
        legs = np.flatnonzero(sensed.swing)
        if legs.size == 0:
            return SwingTargets(pos, vel, acc, world)
        rot, mem = m.trunk_rotation, self._memory
        hips_w = (rot @ self.hips_m[legs].T).T
        since = self._swing_times(m, sensed, phase, legs)
        target = self._paths(m, sensed, phase, legs, since, hips_w)
        self._rise(legs, sensed.feet_w, phase, target)
        mem.target_m[legs] = target.position_m
        mem.target_velocity_m_s[legs] = target.velocity_m_s
        hip_velocity = m.trunk_velocity_m_s + _cross(sensed.omega_w, hips_w)
        pos[legs] = (target.position_m - m.trunk_position_m - hips_w) @ rot
        vel[legs] = (target.velocity_m_s - hip_velocity) @ rot
        acc[legs] = target.acceleration_m_s2 @ rot
        world[legs] = target.position_m
        return SwingTargets(pos, vel, acc, world)

    def _swing_times(
        self, m: Measurement, sensed: Sensed, phase: LegPhase, legs: np.ndarray
    ) -> np.ndarray:
        """The swing legs' time since lift-off [s], (k,); lift-offs and catches into the memory.

        A leg that stood the step before starts its path where its foot is. A leg the schedule
        puts in stance (late touchdown) is past its swing: its time runs on from ``swing_s``. A
        swing foot still touching early in its swing is caught (against a riser): it rises where it
        is, and goes forward once free.

        Args:
            m: The :class:`Measurement`.
            sensed: Stage 1's :class:`Sensed`.
            phase: The schedule's phase.
            legs: The swing legs, (k,).
        """
        mem, swing_s, feet_w = self._memory, self.schedule.swing_s, sensed.feet_w
        caught_s = self.swing.caught_fraction * swing_s
        since = np.empty(legs.size)
        for i, leg in enumerate(legs.tolist()):
            lifted = bool(mem.was_stance[leg])
            if lifted:  # lift-off: the path starts where the foot is
                mem.start_m[leg] = feet_w[leg]
                mem.hold_xy_m[leg] = feet_w[leg, :2]
                mem.horizontal_from_s[leg] = 0.0
                mem.rising[leg] = mem.rose[leg] = mem.hurried[leg] = False
            t, duration = float(phase.phase_time_s[leg]), float(phase.phase_duration_s[leg])
            if phase.stance[leg]:
                since[i] = swing_s + (0.0 if lifted or not math.isfinite(duration) else t)
                continue
            since[i] = t
            if m.contact[leg] and t < caught_s:
                mem.start_m[leg, :2] = feet_w[leg, :2]
                mem.horizontal_from_s[leg] = t
        return since

    def _paths(
        self,
        m: Measurement,
        sensed: Sensed,
        phase: LegPhase,
        legs: np.ndarray,
        since: np.ndarray,
        arms: np.ndarray,
    ) -> FootTarget:
        """The swing legs' points on their paths, world; the footholds of those the schedule swings.

        Raibert's foothold (:func:`~.swing.foothold_at`) from the hip's velocity (the trunk's and
        its turn's) and the reference's (with its turn), into the swing memory; then each leg's
        point on the path to its foothold (:func:`~.swing.swing_point`), on the ground plane.

        Args:
            m: The :class:`Measurement`.
            sensed: Stage 1's :class:`Sensed`.
            phase: The schedule's phase.
            legs: The swing legs, (k,).
            since: Their time since lift-off, (k,) [s].
            arms: Their hips from the trunk centre, world axes, (k, 3) [m].
        """
        assert self.ground is not None  # set by _track
        mem, plane, ref, sch = self._memory, self.ground.plane, self.command(m.t_s), self.schedule
        (px, py, _), (vx, vy, _) = m.trunk_position_m.tolist(), m.trunk_velocity_m_s.tolist()
        (wx, wy, wz), (rx, ry, _) = sensed.omega_w.tolist(), ref.velocity_m_s.tolist()
        turn = ref.yaw_rate_rad_s
        offset = (m.trunk_rotation @ self.body.com_m)[:2].tolist()
        error = (-self._catch_up_m[:2]).tolist()
        rows = []
        for (ax, ay, az), leg, t in zip(arms.tolist(), legs.tolist(), since.tolist(), strict=True):
            if not phase.stance[leg]:  # hip velocity v + w x arm, command v_ref + w_ref e_z x arm
                mem.hold_xy_m[leg] = foothold_at(
                    (px + ax, py + ay),
                    (vx + (wy * az - wz * ay), vy + (wz * ax - wx * az)),
                    (rx - turn * ay, ry + turn * ax),
                    sch.swing_s - t,
                    sch.stance_s,
                    offset,
                    self.swing,
                    error,
                    ref.yaw_rad,
                )
            hx, hy = mem.hold_xy_m[leg].tolist()
            ground = plane.height_at(hx, hy)
            rows.append(
                swing_point(
                    mem.start_m[leg].tolist(),
                    (hx, hy),
                    ground,
                    self.trot.lift_m,
                    t,
                    sch.swing_s,
                    self.swing,
                    float(mem.horizontal_from_s[leg]),
                )
            )
        out = np.array(rows).reshape(-1, 3, 3)
        return FootTarget(out[:, 0].copy(), out[:, 1].copy(), out[:, 2].copy())

    def _rise(
        self, legs: np.ndarray, feet_w: np.ndarray, phase: LegPhase, target: FootTarget
    ) -> None:
        """A stumbled foot's target: straight up to its rise point; risen, its path goes on.

        Args:
            legs: The swing legs (the rows of ``target``, edited in place).
            feet_w: Foot points in the world, (4, 3) [m].
            phase: The schedule's phase.
            target: The swing legs' path targets.
        """
        mem = self._memory
        rising = mem.rising[legs]
        if not rising.any():
            return
        over = rising & phase.stance[legs]  # its swing time is up: it comes down where it is
        risen = rising & ~over
        risen &= feet_w[legs, 2] >= mem.rise_to_m[legs, 2] - self.swing.arrive_m
        if over.any():
            done = legs[over]
            mem.rising[done], mem.rose[done] = False, True
            mem.start_m[done], mem.hold_xy_m[done] = feet_w[done], feet_w[done, :2]
            target.position_m[over] = feet_w[done]
            target.velocity_m_s[over] = (0.0, 0.0, -self.swing.descend_m_s)
            target.acceleration_m_s2[over] = 0.0
        if risen.any():  # from here the path runs on to the foothold, from where the foot is
            done = legs[risen]
            mem.rising[done], mem.rose[done] = False, True
            u = np.minimum(phase.phase_time_s[done], self.schedule.swing_s)
            lift, _, _ = cycloid_lift(u, self.schedule.swing_s, self.trot.lift_m)
            mem.start_m[done] = feet_w[done] - lift[:, None] * [0.0, 0.0, 1.0]  # no lift twice
            mem.horizontal_from_s[done] = phase.phase_time_s[done]
        up = rising & ~risen & ~over
        target.position_m[up] = mem.rise_to_m[legs[up]]
        target.velocity_m_s[up] = 0.0
        target.acceleration_m_s2[up] = 0.0

    def leg_dynamics(self, sensed: Sensed, targets: SwingTargets) -> LegForceTargets:
        """Stage 3: each leg's cylinder forces, affine in its ground force, along its target.

        Stance legs where they are (at rest), swing legs along their targets; a swing target outside
        its leg's workspace: that leg holds where it is (counted in ``workspace_holds``).

        Args:
            sensed: Stage 1's :class:`Sensed`.
            targets: Stage 2's :class:`SwingTargets`.

        Returns:
            The :class:`LegForceTargets`.
        """
        swing, legs, world = sensed.swing, sensed.legs, targets.world_m.copy()
        p = np.where(swing[:, None], targets.position_m, legs.foot_m)
        v = np.where(swing[:, None], targets.velocity_m_s, legs.foot_velocity_m_s)
        a = np.where(swing[:, None], targets.acceleration_m_s2, 0.0)
        try:
            dyn = self.maps.evaluate(p, v, a)
        except (
            LegPinValueError
        ):  # a swing target outside its leg's workspace: those legs hold where they are
            out = swing & ~reachable(np.einsum("kij,kj->ki", MIRRORS, p), self.params.leg)
            self.workspace_holds += int(out.sum())
            p, v, a = (
                np.where(out[:, None], x, y) for x, y in ((legs.foot_m, p), (0 * v, v), (0 * a, a))
            )
            world[out] = sensed.feet_w[out]
            p = self._into_workspace(p)  # a measured foot at (or a hair past) a joint limit
            dyn = self.maps.evaluate(p, v, a)
        self._jacobian = np.where(sensed.stance[:, None, None], dyn.jacobian, self._jacobian)
        return LegForceTargets(dyn, world)

    def _into_workspace(self, foot_m: np.ndarray) -> np.ndarray:
        """Foot points moved towards the nominal stance point until inside the workspace, (4, 3).

        A measured foot past a joint limit (MuJoCo's limits are soft, a push can press a leg on
        one) is evaluated at the nearest point on the segment to the nominal stance point that
        the leg reaches (counted in ``limit_holds``); points inside are returned as they are.
        """
        home = np.array([0.0, 0.0, -self.params.leg.nominal_height])
        scale = np.linspace(1.0, 0.0, 41)[:, None, None]
        trial = home + scale * (foot_m - home)  # (41, 4, 3)
        mirrored = np.einsum("kij,skj->ski", MIRRORS, trial)
        ok = reachable(mirrored.reshape(-1, 3), self.params.leg).reshape(41, 4)
        first = np.argmax(ok, axis=0)  # the largest scale reached (the home point always is)
        self.limit_holds += int((first > 0).sum())
        return trial[first, np.arange(4)]

    def stance_forces(
        self, m: Measurement, sensed: Sensed, dyn: AffineCylinderForces
    ) -> StanceForces:
        """Stage 4: the trunk wrench spread over the stance feet by the QP, as cylinder forces.

        Args:
            m: The :class:`Measurement`.
            sensed: Stage 1's :class:`Sensed`.
            dyn: Stage 3's affine maps.

        Returns:
            The :class:`StanceForces`.
        """
        stance = sensed.stance
        if not stance.any():
            return StanceForces(dyn.tau0_n[stance], None)
        statics_w = dyn.statics[stance] @ m.trunk_rotation.T
        assert self.ground is not None  # set by _track
        plane = self.ground.plane
        flat = max(abs(plane.slope_x), abs(plane.slope_y)) < FLAT_SLOPE
        problem = self.qp.build(
            sensed.feet_w[stance] - sensed.com_m,
            self._wrench(m, sensed.com_m, sensed.omega_w),
            dyn.tau0_n[stance],
            statics_w,
            None if flat else plane.rotation(self.command(m.t_s).yaw_rad),
        )
        solution = self.qp.solve_problem(problem)
        return StanceForces(
            dyn.tau0_n[stance] + np.einsum("kij,kj->ki", statics_w, solution.forces_n), solution
        )

    def swing_forces(self, m: Measurement, sensed: Sensed, dyn: AffineCylinderForces) -> np.ndarray:
        """Stage 5: swing legs' cylinder forces, (k, 3) [N].

        Inverse dynamics plus PD on lengths and rates.

        Args:
            m: The :class:`Measurement`.
            sensed: Stage 1's :class:`Sensed`.
            dyn: Stage 3's affine maps (their lengths and rates the targets').
        """
        g = self.gains
        feedback = g.swing_kp_n_m * (dyn.lengths_m - m.lengths_m) + g.swing_kd_n_s_m * (
            dyn.rates_m_s - m.rates_m_s
        )
        return (dyn.tau0_n + feedback)[sensed.swing]

    def assemble(
        self, sensed: Sensed, legs: LegForceTargets, stance: StanceForces, swing_n: np.ndarray
    ) -> ControlOutput:
        """Stage 6: every leg's forces, limited to the hydraulic range (limits counted).

        Args:
            sensed: Stage 1's :class:`Sensed`.
            legs: Stage 3's :class:`LegForceTargets`.
            stance: Stage 4's :class:`StanceForces`.
            swing_n: Stage 5's swing-leg cylinder forces, (k, 3) [N].

        Returns:
            The :class:`ControlOutput`.
        """
        tau = legs.maps.tau0_n.copy()
        tau[sensed.stance] = stance.tau_n
        tau[sensed.swing] = swing_n
        limited = np.minimum(np.maximum(tau, self.maps.tau_min_n), self.maps.tau_max_n)
        saturated = limited != tau
        self.saturation_count += int(np.count_nonzero(saturated))
        self.steps += 1
        solved = stance.solution is None or stance.solution.solved
        return ControlOutput(
            limited, sensed.stance, solved, saturated, legs.foot_targets_m, stance.solution
        )

    def step(self, m: Measurement) -> ControlOutput:
        """Cylinder forces for one measurement: the stages in order (see the module docstring).

        Args:
            m: The :class:`Measurement`.

        Returns:
            The :class:`ControlOutput`.
        """
        self._start_or_stop(m.t_s)
        phase = self.schedule.phase(m.t_s)
        mem = self._memory
        before = (self.limit_holds, self.stumbles, mem.rising.copy(), mem.rise_to_m.copy())
        sensed = self.sense(m, phase)
        if self._hurry(sensed, phase):  # sensed again under the shifted schedule, counted once
            self.limit_holds, self.stumbles = before[0], before[1]
            mem.rising[:], mem.rise_to_m[:] = before[2], before[3]
            phase = self.schedule.phase(m.t_s)
            sensed = self.sense(m, phase)
        self._track(m, sensed)
        targets = self.swing_targets(m, sensed, phase)
        self._memory.was_stance = sensed.stance.copy()
        legs = self.leg_dynamics(sensed, targets)
        stance = self.stance_forces(m, sensed, legs.maps)
        swing_n = self.swing_forces(m, sensed, legs.maps)
        return self.assemble(sensed, legs, stance, swing_n)
