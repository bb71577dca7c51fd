"""Swing legs: a foothold from the trunk's velocity (Raibert), the paper's foot path to it.

Foothold (world, horizontal): the hip's position at touchdown, predicted with the trunk's measured
velocity, plus half the stance's travel v_cmd T_stance / 2 (so that the stance is centred under the
hip), plus k (v - v_cmd) (Raibert's velocity feedback: a trunk that runs ahead steps further out),
plus a shift with the centre of mass's position error across, plus the offset of the robot's centre of mass from the trunk centre (so that each diagonal's
support line passes under it), v in the world frame.

Path (world): from the lift-off point to the foothold with the paper's profiles: horizontal eq. 105
(at rest in the world at lift-off and at touchdown: no tangential impact), vertical eq. 106 (lift H
above the straight line from the lift-off height to the touchdown height). The touchdown height is
a little below the ground contact so that the foot reaches the ground on time; a foot the schedule
puts in stance that has not touched yet keeps descending at a set speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..motion.gait import _cycloid_lift, _parabolic


@dataclass(frozen=True)
class SwingSettings:
    """Foothold rule and swing path.

    Attributes:
        raibert_gain_s: k of the velocity feedback k (v - v_cmd) along world x and y [s]. Across the
            diagonal support line a foothold shifted by dy changes the lateral velocity by about
            (g / h) (2 / sqrt(5)) dy T_stance over a stance (the inverted pendulum about the line), so
            k_y ~ 0.18 s would cancel a lateral velocity in one stance; k_y = 0.15 s stays below it.
        position_gain: Foothold shift per metre of centre-of-mass position error, world x and y [m/m]
            (a trunk right of its course steps right to be pushed back left).
        foothold_limit_m: Largest |x|, |y| of a foothold from its hip [m] (the workspace at the nominal
            height: |x| < 0.61 m, |y| < 0.21 m, the hip roll limit of 15 deg).
        touchdown_depth_m: Touchdown target below the ground contact height [m].
        descend_m_s: Descent speed of a foot the schedule puts in stance before it touches [m/s].
    """

    raibert_gain_s: tuple[float, float] = (0.35, 0.15)
    position_gain: tuple[float, float] = (0.0, 0.2)
    foothold_limit_m: tuple[float, float] = (0.45, 0.12)
    touchdown_depth_m: float = 0.02
    descend_m_s: float = 0.3



@dataclass(frozen=True)
class FootTarget:
    """Desired foot motion in the world.

    Attributes:
        position_m: (3,) [m].
        velocity_m_s: (3,) [m/s].
        acceleration_m_s2: (3,) [m/s^2].
    """

    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray


def foothold(
    hip_world_m: np.ndarray,
    velocity_m_s: np.ndarray,
    command_m_s: np.ndarray,
    remaining_s: float,
    stance_s: float,
    offset_m: np.ndarray,
    gain_s: tuple[float, float],
    limit_m: np.ndarray,
    position_error_m: np.ndarray,
    position_gain: tuple[float, float],
) -> np.ndarray:
    """Raibert's foothold, world horizontal components (x, y) [m].

    Args:
        hip_world_m: Hip position now, (3,) [m].
        velocity_m_s: Trunk velocity (world), (3,) [m/s].
        command_m_s: Commanded trunk velocity (world), (3,) [m/s].
        remaining_s: Time left until touchdown [s].
        stance_s: Stance duration [s].
        offset_m: Offset of the centre of mass from the trunk centre, world axes, (3,) [m].
        gain_s: Raibert gains k along world x and y [s].
        limit_m: Largest |x|, |y| of the foothold from the predicted hip (inside the leg's workspace), (2,) [m].
        position_error_m: Centre of mass minus its commanded position, world, (3,) [m].
        position_gain: Gains of the position error along world x and y [m/m].
    """
    v, vc = velocity_m_s[:2], command_m_s[:2]
    hip = hip_world_m[:2] + v * max(remaining_s, 0.0)
    step = 0.5 * stance_s * vc + np.asarray(gain_s) * (v - vc) + np.asarray(position_gain) * position_error_m[:2]
    step = np.clip(step + offset_m[:2], -limit_m, limit_m)
    return hip + step


def swing_target(
    start_m: np.ndarray,
    end_xy_m: np.ndarray,
    ground_z_m: float,
    lift_m: float,
    since_s: float,
    swing_s: float,
    settings: SwingSettings,
) -> FootTarget:
    """The foot's desired motion ``since_s`` after lift-off (eq. 105 horizontally, eq. 106 vertically).

    Args:
        start_m: Foot at lift-off, world, (3,) [m].
        end_xy_m: Foothold, world (x, y), (2,) [m].
        ground_z_m: Height of the foot point when it touches the ground [m].
        lift_m: Lift height H [m].
        since_s: Time since lift-off [s] (beyond ``swing_s``: late touchdown, the foot keeps descending).
        swing_s: Swing duration [s].
        settings: Touchdown depth and descent speed.
    """
    u = np.array([min(max(since_s, 0.0), swing_s)])
    s, sd, sdd = (x[0] for x in _parabolic(u, swing_s, 1.0))
    z, zd, zdd = (x[0] for x in _cycloid_lift(u, swing_s, lift_m))
    end = np.array([end_xy_m[0], end_xy_m[1], ground_z_m - settings.touchdown_depth_m])
    span = end - start_m
    position = start_m + span * s
    position[2] = start_m[2] + span[2] * s + z
    velocity = span * sd
    velocity[2] += zd
    acceleration = span * sdd
    acceleration[2] += zdd
    late = since_s - swing_s
    if late > 0.0:
        position[2] -= settings.descend_m_s * late
        velocity = np.array([0.0, 0.0, -settings.descend_m_s])
        acceleration = np.zeros(3)
    return FootTarget(position, velocity, acceleration)
