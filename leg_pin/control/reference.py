"""The trunk's reference motion: a velocity and a heading, from a command, rate limited.

The controller tracks velocity and heading, not a position: a pushed robot does not return to its
old path (it walks on from where the push left it at the commanded velocity). The command is a
trunk-frame (heading-frame) velocity (vx forward, vy left [m/s], wz yaw rate [rad/s]), given as a
function of time (:class:`~.command.VelocityCommand`, or the trot's constant 2 lambda / T along its
direction). The reference moves towards it at a bounded rate (a change of command becomes a ramp),
its heading psi integrates the yaw rate, and its world-frame velocity and acceleration are the
heading frame's turned by psi:

    v_w = Rz(psi) (vx, vy, 0),    a_w = Rz(psi) (ax, ay, 0) + wz e_z x v_w.

Vertical components are the ground's business (the controller adds them from its ground plane).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import LegPinValueError

#: A command: instant [s] -> (vx [m/s], vy [m/s], wz [rad/s]) in the heading frame.
CommandFunction = Callable[[float], tuple[float, float, float]]


@dataclass(frozen=True)
class ReferenceSettings:
    """How fast the reference follows its command.

    Attributes:
        accel_m_s2: Largest rate of change of the reference velocity after the start-up
            [m/s^2] (a change of 0.5 m/s takes 0.5 s at 1 m/s^2).
        yaw_accel_rad_s2: Largest rate of change of the reference yaw rate [rad/s^2].
        catch_up_m: Bounds of the integral of the horizontal velocity error, forward and left in
            the heading frame [m]: the position the controller may still catch up (a steady-state
            error of the velocity vanishes; a push's displacement beyond the bound is not undone).
            Forward the stance forces alone cannot hold the speed (their moment about the centre
            of mass limits them): 0.15 m brings the mean speed within 0.1 % on flat ground and a
            10 deg ramp (0.05 m left it 5 % slow); sideways 0.05 m.
        catch_up_rate_m_s: Largest velocity error the integral takes, per axis [m/s]: a steady
            error (a few cm/s) is integrated whole, a push's (1-2 m/s) at this rate only, so the
            robot does not slow down afterwards to give the push's distance back (with the whole
            error, 450 N s forward left the speed 17 % low 1-2 s after the push).
    """

    accel_m_s2: float = 1.0
    yaw_accel_rad_s2: float = 1.0
    catch_up_m: tuple[float, float] = (0.15, 0.05)
    catch_up_rate_m_s: float = 0.05

    def __post_init__(self) -> None:
        """Refuse a rate limit or a bound that is not a number >= 0 (inf: no rate limit)."""
        values = {
            "accel_m_s2": self.accel_m_s2,
            "yaw_accel_rad_s2": self.yaw_accel_rad_s2,
            "catch_up_m[0]": self.catch_up_m[0],
            "catch_up_m[1]": self.catch_up_m[1],
            "catch_up_rate_m_s": self.catch_up_rate_m_s,
        }
        for name, value in values.items():
            if not (isinstance(value, int | float) and value >= 0.0):  # NaN fails too
                raise LegPinValueError(f"{name} = {value!r}: must be a number >= 0")


@dataclass(frozen=True)
class Reference:
    """The reference of one control step.

    Attributes:
        velocity_m_s: Horizontal velocity, world axes, (3,) [m/s] (z = 0).
        acceleration_m_s2: Its feed-forward acceleration, world axes, (3,) [m/s^2].
        yaw_rad: Heading psi [rad].
        yaw_rate_rad_s: Its rate wz [rad/s].
        command: The heading-frame velocity the reference is moving towards (vx, vy, wz).
    """

    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    yaw_rad: float
    yaw_rate_rad_s: float
    command: tuple[float, float, float]


def _towards(value: float, target: float, step: float) -> tuple[float, float]:
    """``value`` moved towards ``target`` by at most ``step``, and the move's sign (-1, 0, 1).

    A step of 0 (no time passed) moves nothing; an infinite one (no rate limit) jumps.
    """
    delta = target - value
    if step == 0.0:
        return value, 0.0
    if abs(delta) <= step:
        return target, 0.0
    return value + math.copysign(step, delta), math.copysign(1.0, delta)


class VelocityReference:
    """The rate-limited reference of a command (see the module docstring).

    Args:
        command: The command, called with the time since ``command_from_s`` (the constant first
            value before it) [s].
        start_s: Instant the trot starts: the reference is at rest before it [s].
        command_from_s: Instant the command's time counts from [s] (>= ``start_s``).
        startup_accel_m_s2: Rate limit from ``start_s`` to ``command_from_s`` (the start-up's ramp)
            [m/s^2]; the settings' after it.
        settings: Rate limits.
        yaw_rad: Initial heading [rad].
    """

    def __init__(
        self,
        command: CommandFunction,
        start_s: float,
        command_from_s: float,
        startup_accel_m_s2: float,
        settings: ReferenceSettings | None = None,
        yaw_rad: float = 0.0,
    ) -> None:
        """Start at rest (see the class docstring)."""
        self.command, self.settings = command, settings or ReferenceSettings()
        self.start_s, self.command_from_s = float(start_s), float(command_from_s)
        self.startup_accel_m_s2 = float(startup_accel_m_s2)
        self._first = command(0.0)
        self._t: float | None = None
        self._v = [0.0, 0.0, 0.0]  # vx, vy, wz (heading frame)
        self._yaw = float(yaw_rad)
        self._last: Reference | None = None

    def target(self, t_s: float) -> tuple[float, float, float]:
        """The command at ``t_s`` [s]: at rest before the trot, then the command."""
        if t_s < self.start_s:
            return (0.0, 0.0, 0.0)
        if t_s < self.command_from_s:
            return self._first
        return self.command(t_s - self.command_from_s)

    def update(self, t_s: float) -> Reference:
        """The reference at ``t_s`` [s], advanced from the previous call's instant.

        Called again at the same instant, the same reference.
        """
        last = self._last
        if last is not None and self._t == t_s:
            return last
        dt = 0.0 if self._t is None else max(t_s - self._t, 0.0)
        # the command held since the previous instant moves the reference over the interval
        before = t_s if self._t is None else self._t
        target = self.target(before)
        s = self.settings
        accel = self.startup_accel_m_s2 if before < self.command_from_s else s.accel_m_s2
        self._yaw += dt * self._v[2]  # the heading integrates the yaw rate held over the step
        step = accel * dt if dt > 0.0 else 0.0
        vx, sx = _towards(self._v[0], target[0], step)
        vy, sy = _towards(self._v[1], target[1], step)
        wz, _ = _towards(self._v[2], target[2], s.yaw_accel_rad_s2 * dt if dt > 0.0 else 0.0)
        self._v, self._t = [vx, vy, wz], t_s
        c, sn = math.cos(self._yaw), math.sin(self._yaw)
        velocity = np.array([c * vx - sn * vy, sn * vx + c * vy, 0.0])
        ax, ay = (accel * sign if sign else 0.0 for sign in (sx, sy))  # no inf * 0
        acceleration = np.array(
            [c * ax - sn * ay - wz * velocity[1], sn * ax + c * ay + wz * velocity[0], 0.0]
        )
        self._last = Reference(velocity, acceleration, self._yaw, wz, target)
        return self._last


def constant_command(vx_m_s: float, vy_m_s: float = 0.0, wz_rad_s: float = 0.0) -> CommandFunction:
    """A command that never changes: (vx, vy, wz) at every instant."""
    value = (float(vx_m_s), float(vy_m_s), float(wz_rad_s))
    return lambda _t: value
