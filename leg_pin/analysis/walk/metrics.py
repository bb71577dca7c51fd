"""The walk's targets: speed, attitude, height, stance-foot slip, cylinder forces, push recovery.

The targets are those of the issue table.

Every figure is measured over the walk after the start-up (t >= START_S), on the recorded samples:

* mean speed: the trunk centre's displacement along the walking direction over the measured time,
  against the commanded 2 lambda / T;
* attitude: the largest |roll| and |pitch| (off flat ground, relative to the local ground:
  :func:`local_attitude_rad`);
* height: the largest deviation of the trunk centre's height from its nominal standing height (the
  MJCF's stance: hips ``nominal_height`` above the ground plus the foot sphere's radius), above the
  ground under it along its normal (judged on flat ground only);
* a velocity command: each change's mean velocity over its settled window (:func:`command_errors`)
  in place of the mean speed;
* slip: per stance (a run of samples in which the leg is force-controlled), the largest horizontal
  sliding of the foot's contact point over the middle 80 % of the stance (:func:`contact_slip_m`;
  the foot sphere's centre also rolls, reported beside it);
* forces: the largest |tau| and the fraction of control steps x cylinders limited to the hydraulic
  range;
* a push: no fall, and the mean speed over the period that ends 2 s after the push ends within 5 %
  (:class:`~.simulate.WalkSpec` refuses a push whose period is not inside the measured walk).

A figure the record cannot give is None, "not measured", never NaN or a stand-in number: after a
fall in the start-up nothing is recorded after it (every figure), a walk shorter than one recorded
interval has no speed, one in which no stance begins after the start-up no slip, a fall before the
push's recovery period ends no recovery. Its target is then neither met nor missed (None in
:meth:`WalkMetrics.checks`), and the walk has not met its targets (:attr:`WalkMetrics.met`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...model.mjcf import FOOT_RADIUS_M, quadruped_stance_height_m
from ...motion.gait import DIRECTIONS
from ...sim.walk import PUSH_RECOVERY_S as PUSH_RECOVERY_S  # re-exported: the targets are here
from ...sim.walk import START_S, WalkResult

#: Targets per gait class: (speed tolerance, attitude [deg], height [m], slip [m], saturated
#: fraction).
TARGETS = {"nominal": (0.05, 1.0, 0.010, 0.005, 0.01), "fast": (0.10, 3.0, 0.040, 0.010, 0.01)}
#: Off flat ground (:class:`~leg_pin.sim.terrain.Terrain`), per kind: (speed tolerance, attitude
#: relative to the local ground [deg], slip [m], saturated fraction); the height is reported, not
#: judged (over a kerb or tiles the ideal height is a matter of definition).
TERRAIN_TARGETS = {
    "ramp": (0.05, 2.0, 0.005, 0.01),
    "cross": (0.05, 2.0, 0.005, 0.01),
    "step": (0.05, 3.0, 0.005, 0.01),
    "tiles": (0.05, 3.0, 0.005, 0.01),
}
#: A velocity command's tracking: each change's mean velocity from this long after it to the next
#: change [s] (a window of at least one trot period) within COMMAND_SPEED_TOLERANCE of the command
#: (of 0.1 m/s for a command slower than that) and its yaw rate within COMMAND_YAW_RATE_TOLERANCE.
COMMAND_SETTLE_S = 1.0
COMMAND_SPEED_TOLERANCE = 0.05
COMMAND_YAW_RATE_TOLERANCE = 0.03
#: Steps from which a walk is judged against the "fast" row (the energy study's 0.6 m step).
FAST_STEP_M = 0.6
#: Push recovery: speed within this fraction, PUSH_RECOVERY_S after the push ends.
PUSH_SPEED_TOLERANCE = 0.05


def _within(value: float | None, limit: float) -> bool | None:
    """Whether value <= limit; None when the value was not measured."""
    return None if value is None else value <= limit


@dataclass(frozen=True)
class WalkMetrics:
    """The measured walk against its targets (None: not measured, see the module docstring).

    Attributes:
        duration_s: Time measured (after the start-up; up to a fall; 0 after a fall in the start-up)
            [s].
        mean_speed_m_s: Mean speed along the walking direction [m/s]. commanded_speed_m_s: 2 lambda
            / T.
        max_roll_deg, max_pitch_deg: Largest |roll|, |pitch| [deg].
        height_error_m: Largest |trunk height - nominal| [m].
        max_slip_m: Largest stance-foot slip: sliding of the contact point (middle 80 % of a stance)
            [m].
        max_foot_travel_m: Largest travel of a stance foot's sphere centre, rolling included [m].
        peak_tau_n: Largest |tau| per leg and cylinder, (4, 3) [N] (under hydraulic actuation, of
            the forces applied).
        saturated_fraction: Fraction of the measured control steps x cylinders at the hydraulic
            limit.
        recovered_speed_m_s: Mean speed over the period ending PUSH_RECOVERY_S after the push [m/s]
            (None: no push, or not measured).
        fell: Whether the robot fell. targets: The row judged against (speed tol, deg, m, m,
            fraction).
        pushed: Whether the walk had a push (its recovery is a target, measured or not).
        terrain: The terrain's kind; off flat ground the attitude is relative to the local ground
            (:func:`local_attitude_rad`), the height above it, and the targets those of
            :data:`TERRAIN_TARGETS` (the height not judged).
        command_errors: Under a velocity command, per change measured (:func:`command_errors`):
            (instant [s], speed error [-], yaw-rate error [rad/s]); None: no command.
    """

    duration_s: float
    mean_speed_m_s: float | None
    commanded_speed_m_s: float
    max_roll_deg: float | None
    max_pitch_deg: float | None
    height_error_m: float | None
    max_slip_m: float | None
    max_foot_travel_m: float | None
    peak_tau_n: np.ndarray | None
    saturated_fraction: float | None
    recovered_speed_m_s: float | None
    fell: bool
    targets: tuple[float, float, float, float, float]
    pushed: bool = False
    terrain: str = "flat"
    command_errors: tuple[tuple[float, float, float], ...] | None = None

    @property
    def speed_error(self) -> float | None:
        """|mean speed / commanded - 1| (None: not measured)."""
        return (
            None
            if self.mean_speed_m_s is None
            else abs(self.mean_speed_m_s / self.commanded_speed_m_s - 1.0)
        )

    @property
    def recovery_error(self) -> float | None:
        """|recovered speed / commanded - 1| (None: no push, or not measured)."""
        r = self.recovered_speed_m_s
        return None if r is None else abs(r / self.commanded_speed_m_s - 1.0)

    def checks(self) -> dict[str, bool | None]:
        """Target name -> met (True), missed (False) or not measured (None)."""
        speed, tilt, height, slip, saturation = self.targets
        tilted = (
            None
            if self.max_roll_deg is None or self.max_pitch_deg is None
            else max(self.max_roll_deg, self.max_pitch_deg)
        )
        out = {
            "no fall": not self.fell,
            "speed": _within(self.speed_error, speed),
            "attitude": _within(tilted, tilt),
            "height": _within(self.height_error_m, height),
            "slip": _within(self.max_slip_m, slip),
            "forces": _within(self.saturated_fraction, saturation),
        }
        if self.terrain != "flat":
            del out["height"]
        if self.command_errors is not None:
            del out["speed"]
            out["command"] = (
                None
                if not self.command_errors
                else all(
                    e <= COMMAND_SPEED_TOLERANCE and w <= COMMAND_YAW_RATE_TOLERANCE
                    for _, e, w in self.command_errors
                )
            )
        if self.pushed or self.recovered_speed_m_s is not None:
            out["push recovery"] = _within(self.recovery_error, PUSH_SPEED_TOLERANCE)
        return out

    @property
    def missed(self) -> list[str]:
        """The targets missed."""
        return [k for k, v in self.checks().items() if v is False]

    @property
    def not_measured(self) -> list[str]:
        """The targets not measured."""
        return [k for k, v in self.checks().items() if v is None]

    @property
    def met(self) -> bool:
        """Every target measured and met."""
        return all(v is True for v in self.checks().values())


def stance_slip_m(
    t: np.ndarray, feet_m: np.ndarray, stance: np.ndarray, t_from_s: float
) -> float | None:
    """Largest horizontal foot travel over the middle 80 % of any stance [m].

    Only stances that begin at or after t_from_s count.

    None when no such stance was recorded (none began at or after t_from_s with three samples or
    more).

    Args:
        t: Instants, (N,) [s].
        feet_m: Foot points, world, (N, 4, 3) [m].
        stance: Stance flags, (N, 4).
        t_from_s: First instant considered [s].
    """
    worst = None
    for k in range(feet_m.shape[1]):
        edges = np.flatnonzero(np.diff(np.concatenate([[0], stance[:, k].astype(int), [0]])))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            if t[a] < t_from_s or b - a < 3:
                continue
            margin = max(1, round(0.1 * (b - a)))
            seg = feet_m[a + margin : b - margin, k, :2]
            if len(seg) > 1:
                travel = float(np.linalg.norm(seg - seg[0], axis=1).max())
                worst = travel if worst is None else max(worst, travel)
    return worst


def contact_slip_m(
    t: np.ndarray,
    velocity_m_s: np.ndarray,
    omega_rad_s: np.ndarray,
    stance: np.ndarray,
    t_from_s: float,
) -> float | None:
    """Largest sliding of a foot's contact point over the middle 80 % of a stance [m].

    Only stances beginning at or after t_from_s count.

    None when no such stance was recorded (as :func:`stance_slip_m`).

    The foot is a sphere of radius r fixed to the foot body, which turns with the leg's axis (the
    foot points along OI): over a stance it rolls, so its centre travels r times the leg's swing
    angle (13 mm at step 0.3 m) without sliding. The slip is the travel of the material point in
    contact, the integral of v + omega x (0, 0, -r) (trapezoid rule on the recorded samples).

    Args:
        t: Instants, (N,) [s].
        velocity_m_s: Foot sphere centre velocities, world, (N, 4, 3) [m/s].
        omega_rad_s: Foot angular velocities, world, (N, 4, 3) [rad/s].
        stance: Stance flags, (N, 4).
        t_from_s: First instant considered [s].
    """
    if t.size < 2:
        return None
    contact = velocity_m_s + np.cross(omega_rad_s, np.array([0.0, 0.0, -FOOT_RADIUS_M]))
    steps = 0.5 * (contact[1:] + contact[:-1]) * np.diff(t)[:, None, None]
    travel = np.concatenate([np.zeros((1,) + contact.shape[1:]), np.cumsum(steps, axis=0)])
    return stance_slip_m(t, travel, stance, t_from_s)


def recovered_speed_m_s(result: WalkResult) -> float | None:
    """Mean speed along the walking direction after the push [m/s].

    Over the period that ends PUSH_RECOVERY_S after the push ends.

    Args:
        result: The simulated walk.

    Returns:
        The speed; None without a push, or when the record ends before that period does (a fall).
    """
    push, trot = result.spec.push, result.spec.trot
    if push is None:
        return None
    first, last = (START_S + x for x in push.recovery_window_s(trot.period_s))
    if result.t.size == 0 or result.t[-1] < last - 1e-6:
        return None
    win = (result.t >= first - 1e-9) & (result.t <= last + 1e-9)
    tt, pp = result.t[win], result.trunk_position_m[win, DIRECTIONS[trot.direction]]
    return float((pp[-1] - pp[0]) / (tt[-1] - tt[0])) if tt.size > 1 and tt[-1] > tt[0] else None


def local_attitude_rad(result: WalkResult) -> np.ndarray:
    """Roll and pitch of the trunk relative to the local ground, (N, 2) [rad].

    The local ground: the least-squares plane through the terrain under the four feet (what the
    robot stands across: on a ramp its surface; over a ramp's foot, a kerb or tiles the plane of
    the ground under its feet). Its frame: the trunk's heading on that plane, level across it (what
    the controller aims at: pitched with a ramp, level across a cross slope). On flat ground, the
    trunk's roll and pitch.

    Args:
        result: The simulated walk.
    """
    spec, rpy = result.spec, result.trunk_rpy_rad
    if spec.terrain.kind == "flat" or rpy.shape[0] == 0:
        return rpy[:, :2].copy()
    c, s = np.cos(rpy[:, 2]), np.sin(rpy[:, 2])
    x, y = result.foot_position_m[..., 0], result.foot_position_m[..., 1]  # (N, 4)
    z = spec.terrain.height_m(x, y, spec.heading_rad)
    dx, dy, dz = (a - a.mean(axis=1, keepdims=True) for a in (x, y, z))
    sxx, sxy, syy = (dx * dx).sum(1), (dx * dy).sum(1), (dy * dy).sum(1)
    sxz, syz = (dx * dz).sum(1), (dy * dz).sum(1)
    det = sxx * syy - sxy * sxy
    slope_x, slope_y = (sxz * syy - syz * sxy) / det, (syz * sxx - sxz * sxy) / det
    ground_pitch = -np.arctan(slope_x * c + slope_y * s)  # ZYX pitch of a trunk lying on it
    return np.stack([rpy[:, 0], rpy[:, 1] - ground_pitch], axis=-1)


def _height_above_ground(result: WalkResult, mask: np.ndarray) -> np.ndarray:
    """The trunk centre's height above the ground under it, along the ground's normal [m]."""
    spec, pos = result.spec, result.trunk_position_m[mask]
    ground = spec.terrain.height_m(pos[:, 0], pos[:, 1], spec.heading_rad)
    normal_z = spec.terrain.normal(pos[:, 0], pos[:, 1], spec.heading_rad)[..., 2]
    return (pos[:, 2] - ground) * normal_z


def command_errors(result: WalkResult) -> tuple[tuple[float, float, float], ...] | None:
    """Each command change's tracking: mean velocity over its settled window against the command.

    The window: from COMMAND_SETTLE_S after the change to the next change (or the end of the
    walk), if it lasts at least one trot period; the velocity in the trunk's heading frame.

    Returns:
        (instant [s], |v - v_cmd| / max(|v_cmd|, 0.1 m/s), |wz - wz_cmd| [rad/s]) per change
        measured; None without a command.
    """
    command = result.spec.command
    if command is None:
        return None
    out = []
    t, period = result.t - START_S, result.spec.trot.period_s
    changes = (*command.changes_s, math.inf)
    for start, end in zip(changes[:-1], changes[1:], strict=True):
        win = (t >= start + COMMAND_SETTLE_S - 1e-9) & (t <= min(end, t[-1] if t.size else 0.0))
        if win.sum() < 2 or t[win][-1] - t[win][0] < period - 1e-6:
            continue
        yaw = np.unwrap(result.trunk_rpy_rad[win, 2])
        v = result.trunk_velocity_m_s[win, :2].mean(axis=0)
        c, s = math.cos(float(yaw.mean())), math.sin(float(yaw.mean()))
        v_heading = np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1]])
        vx, vy, wz = command.at(start)
        speed_error = float(np.hypot(*(v_heading - (vx, vy)))) / max(math.hypot(vx, vy), 0.1)
        tt = result.t[win]
        yaw_rate = float((yaw[-1] - yaw[0]) / (tt[-1] - tt[0]))
        out.append((float(start), speed_error, abs(yaw_rate - wz)))
    return tuple(out)


def _acting_forces(result: WalkResult) -> np.ndarray:
    """The cylinder forces on the robot, (N, 4, 3) [N].

    The controller's under ideal actuation, the ones MuJoCo applied under hydraulic actuation.
    """
    return result.tau_n if result.hydraulics is None else result.hydraulics.force_n


def walk_metrics(result: WalkResult) -> WalkMetrics:
    """Measure a walk against the targets of its gait class.

    None where the record cannot give a figure.

    Args:
        result: The simulated walk.
    """
    params = result.params  # the robot that walked (its nominal height)
    spec = result.spec
    axis = DIRECTIONS[spec.trot.direction]
    w = result.t >= START_S - 1e-9
    measured = bool(w.any())  # False: a fall in the start-up
    t, pos = result.t[w], result.trunk_position_m[w]
    duration = float(t[-1] - t[0]) if t.size > 1 else 0.0
    rpy = np.degrees(np.abs(local_attitude_rad(result)[w]))
    row = "fast" if spec.trot.step_m >= FAST_STEP_M - 1e-12 else "nominal"
    targets = TARGETS[row]
    if spec.terrain.kind != "flat":
        speed, tilt, slip, saturation = TERRAIN_TARGETS[spec.terrain.kind]
        targets = (speed, tilt, targets[2], slip, saturation)
    return WalkMetrics(
        duration_s=duration,
        mean_speed_m_s=float((pos[-1, axis] - pos[0, axis]) / duration) if duration > 0 else None,
        commanded_speed_m_s=spec.commanded_speed_m_s,
        max_roll_deg=float(rpy[:, 0].max()) if measured else None,
        max_pitch_deg=float(rpy[:, 1].max()) if measured else None,
        height_error_m=float(
            np.abs(_height_above_ground(result, w) - quadruped_stance_height_m(params)).max()
        )
        if measured
        else None,
        max_slip_m=contact_slip_m(
            result.t,
            result.foot_velocity_m_s,
            result.foot_angular_velocity_rad_s,
            result.stance,
            START_S,
        ),
        max_foot_travel_m=stance_slip_m(result.t, result.foot_position_m, result.stance, START_S),
        peak_tau_n=np.abs(_acting_forces(result)[w]).max(axis=0) if measured else None,
        saturated_fraction=result.saturated_fraction,
        recovered_speed_m_s=recovered_speed_m_s(result),
        fell=result.fell_at_s is not None,
        targets=targets,
        pushed=spec.push is not None,
        terrain=spec.terrain.kind,
        command_errors=command_errors(result),
    )
