"""Swing legs: a foothold from the trunk's velocity (Raibert), the paper's foot path to it.

Foothold (world, horizontal): the hip's position at touchdown, predicted with the hip's measured
velocity (the trunk's and its turn's), plus half the stance's travel v_cmd T_stance / 2 (so that
the stance is centred under the hip), plus k (v - v_cmd) (Raibert's velocity feedback: a trunk
that runs ahead steps further out), plus a shift with the controller's catch-up (the bounded
integral of its velocity error), plus the offset of the robot's centre of mass from the trunk
centre (so that each diagonal's support line passes under it); the gains and the limits in the
heading frame (forward, left).

Path (world): from the lift-off point to the foothold with the paper's profiles: horizontal eq. 105
(at rest in the world at lift-off and at touchdown: no tangential impact), vertical eq. 106 (lift H
above the straight line from the lift-off height to the touchdown height, the estimated ground's
under the foothold). The touchdown height is a little below the ground contact so that the foot
reaches the ground on time; a foot the schedule puts in stance that has not touched yet keeps
descending at a set speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..motion.gait import cycloid_lift, parabolic


@dataclass(frozen=True)
class SwingSettings:
    """Foothold rule and swing path.

    Attributes:
        raibert_gain_s: k of the velocity feedback k (v - v_cmd) along world x and y [s]. Across the
            diagonal support line a foothold shifted by dy changes the sideways velocity by about
            (g / h) (2 / sqrt(5)) dy T_stance over a stance (the inverted pendulum about the line),
            so k_y ~ 0.2 s cancels a sideways velocity in about one stance; measured on 6 s walks,
            k_y = 0.25 s gave the least sway and slip (0.08 s let the sway grow until a foot left
            the hip-roll range, 0.15 s left more sway and twice the slip).
        position_gain: Foothold shift per metre of centre-of-mass position error, world x and y
            [m/m] (a trunk right of its course steps right to be pushed back left).
        foothold_limit_m: Largest |x|, |y| of a foothold from its hip [m] (the workspace at the
            nominal height: |x| < 0.61 m, |y| < 0.21 m, the hip roll limit of 15 deg).
        touchdown_depth_m: Touchdown target below the ground contact height [m].
        descend_m_s: Descent speed of a foot the schedule puts in stance before it touches [m/s].
        early_touchdown_fraction: A swing foot that touches after this fraction of its swing has
            landed early (a higher ground: a kerb, a tile, a ramp's start) and stands [-]; before
            it, a touch is a scuff and the swing goes on.
        caught_fraction: A swing foot still touching before this fraction of its swing is caught
            (against a riser): it rises where it is and goes forward once free [-].
        arrive_m: A foot touching late in its swing farther than this from its foothold has
            stumbled on a riser: it rises the lift height where it is (to within this) and goes on,
            once a swing; nearer, it has landed [m].
        hurry_roll_fraction: A stance leg past this fraction of its hip-roll limit ends the swing
            early (:meth:`~leg_pin.control.controller.TrotController.step`'s step timing) [-].
        hurry_s: What is left of a swing ended early [s].
    """

    raibert_gain_s: tuple[float, float] = (0.35, 0.25)
    position_gain: tuple[float, float] = (0.0, 0.1)
    foothold_limit_m: tuple[float, float] = (0.45, 0.12)
    touchdown_depth_m: float = 0.02
    descend_m_s: float = 0.3
    early_touchdown_fraction: float = 0.6
    caught_fraction: float = 0.3
    arrive_m: float = 0.05
    hurry_roll_fraction: float = 0.6
    hurry_s: float = 0.06


@dataclass(frozen=True)
class FootTarget:
    """Desired foot motions in the world, one row per swing leg.

    Attributes:
        position_m: (k, 3) [m].
        velocity_m_s: (k, 3) [m/s].
        acceleration_m_s2: (k, 3) [m/s^2].
    """

    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray


def foothold(
    hip_world_m: np.ndarray,
    velocity_m_s: np.ndarray,
    command_m_s: np.ndarray,
    remaining_s: np.ndarray,
    stance_s: float,
    offset_m: np.ndarray,
    settings: SwingSettings,
    position_error_m: np.ndarray,
    yaw_rad: float = 0.0,
) -> np.ndarray:
    """Raibert's footholds, world horizontal components (x, y), (k, 2) [m].

    The gains and the limits act in the heading frame (forward, left) of ``yaw_rad``.

    Args:
        hip_world_m: Hips now, (k, 3) [m].
        velocity_m_s: Hip velocities (world), (k, 3), or the trunk's, (3,) [m/s].
        command_m_s: Their commanded velocities (world), (k, 3) or (3,) [m/s].
        remaining_s: Time left until each touchdown, (k,) [s].
        stance_s: Stance duration [s].
        offset_m: Offset of the centre of mass from the trunk centre, world axes, (3,) [m].
        settings: Gains and limits.
        position_error_m: The controller's catch-up, negated: where the centre of mass is ahead
            of its reference, world, (3,) [m].
        yaw_rad: The heading the gains and limits are taken in [rad] (0: world axes).
    """
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    turn = np.array([[c, -s], [s, c]])  # world from heading
    v, vc = velocity_m_s[..., :2], command_m_s[..., :2]
    hip = hip_world_m[:, :2] + np.maximum(remaining_s, 0.0)[:, None] * v
    step = 0.5 * stance_s * vc @ turn + np.asarray(settings.raibert_gain_s) * ((v - vc) @ turn)
    step = step + np.asarray(settings.position_gain) * (position_error_m[:2] @ turn)
    step = step + offset_m[:2] @ turn
    limit = np.asarray(settings.foothold_limit_m)
    return hip + np.clip(step, -limit, limit) @ turn.T


def swing_target(
    start_m: np.ndarray,
    end_xy_m: np.ndarray,
    ground_z_m: float | np.ndarray,
    lift_m: float,
    since_s: np.ndarray,
    swing_s: float,
    settings: SwingSettings,
    horizontal_from_s: np.ndarray | None = None,
) -> FootTarget:
    """The feet's desired motion ``since_s`` after lift-off (eq. 105 horizontal, eq. 106 vertical).

    Args:
        start_m: Feet at lift-off, world, (k, 3) [m].
        end_xy_m: Footholds, world (x, y), (k, 2) [m].
        ground_z_m: Height of the foot point when it touches the ground, (k,) or one for all
            [m].
        lift_m: Lift height H [m].
        since_s: Time since lift-off, (k,) [s] (beyond ``swing_s``: late touchdown, the foot keeps
            descending).
        swing_s: Swing duration [s].
        settings: Touchdown depth and descent speed.
        horizontal_from_s: Time since lift-off at which each foot's horizontal motion starts,
            (k,) [s] (a foot held back by an obstacle starts late from where it is: ``start_m``'s
            horizontal part is then that point); None: at lift-off.
    """
    since = np.asarray(since_s, dtype=float)
    u = np.minimum(np.maximum(since, 0.0), swing_s)
    if horizontal_from_s is None:
        s, sd, sdd = parabolic(u, swing_s, 1.0)
    else:
        late = np.minimum(np.asarray(horizontal_from_s, dtype=float), 0.9 * swing_s)
        s, sd, sdd = parabolic(np.maximum(u - late, 0.0), swing_s - late, 1.0)
    z, zd, zdd = cycloid_lift(u, swing_s, lift_m)
    span = np.empty((len(u), 3))  # lift-off point -> foothold (at the touchdown height)
    span[:, :2] = end_xy_m
    span[:, 2] = ground_z_m - settings.touchdown_depth_m
    span -= start_m
    position = start_m + span * s[:, None]
    velocity = span * sd[:, None]
    acceleration = span * sdd[:, None]
    position[:, 2] += z
    velocity[:, 2] += zd
    acceleration[:, 2] += zdd
    late = since - swing_s
    if (late > 0.0).any():  # late touchdown: straight down at the descent speed
        is_late = late > 0.0
        position[is_late, 2] -= settings.descend_m_s * late[is_late]
        velocity[is_late] = (0.0, 0.0, -settings.descend_m_s)
        acceleration[is_late] = 0.0
    return FootTarget(position, velocity, acceleration)
