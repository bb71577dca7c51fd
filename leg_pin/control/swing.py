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

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..motion.gait import cycloid_lift_at, parabolic_at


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

    The gains and the limits act in the heading frame (forward, left) of ``yaw_rad``. Float
    arithmetic, one foot at a time (a control step has one to four): no BLAS kernel, so the same
    bits on every CPU.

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
    k = len(hip_world_m)
    v, vc = (_rows(x, k) for x in (velocity_m_s, command_m_s))
    hips, remaining = np.asarray(hip_world_m)[:, :2].tolist(), np.asarray(remaining_s).tolist()
    error, offset = np.asarray(position_error_m)[:2].tolist(), np.asarray(offset_m)[:2].tolist()
    out = [
        foothold_at(hip, vel, cmd, left, stance_s, offset, settings, error, yaw_rad)
        for hip, vel, cmd, left in zip(hips, v, vc, remaining, strict=True)
    ]
    return np.array(out).reshape(k, 2)


def foothold_at(
    hip_xy_m: Sequence[float],
    velocity_xy_m_s: Sequence[float],
    command_xy_m_s: Sequence[float],
    remaining_s: float,
    stance_s: float,
    offset_xy_m: Sequence[float],
    settings: SwingSettings,
    position_error_xy_m: Sequence[float],
    yaw_rad: float = 0.0,
) -> tuple[float, float]:
    """One foot's :func:`foothold`, world (x, y) [m], from floats.

    Args:
        hip_xy_m: Its hip now, world (x, y) [m].
        velocity_xy_m_s: The hip's velocity, world (x, y) [m/s].
        command_xy_m_s: Its commanded velocity, world (x, y) [m/s].
        remaining_s: Time left until touchdown [s].
        stance_s: Stance duration [s].
        offset_xy_m: Offset of the centre of mass from the trunk centre, world (x, y) [m].
        settings: Gains and limits.
        position_error_xy_m: Where the centre of mass is ahead of its reference, world (x, y) [m].
        yaw_rad: The heading the gains and limits are taken in [rad].
    """
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    (kf, kl), (pf, pl) = settings.raibert_gain_s, settings.position_gain
    limit_f, limit_l = settings.foothold_limit_m
    (hx, hy), (vx, vy), (cx, cy) = hip_xy_m, velocity_xy_m_s, command_xy_m_s
    (ex, ey), (ox, oy) = position_error_xy_m, offset_xy_m
    dx, dy = vx - cx, vy - cy
    # in the heading frame (forward, left)
    f = 0.5 * stance_s * (c * cx + s * cy) + kf * (c * dx + s * dy)
    f += pf * (c * ex + s * ey) + (c * ox + s * oy)
    lat = 0.5 * stance_s * (c * cy - s * cx) + kl * (c * dy - s * dx)
    lat += pl * (c * ey - s * ex) + (c * oy - s * ox)
    f, lat = min(max(f, -limit_f), limit_f), min(max(lat, -limit_l), limit_l)
    ahead = max(remaining_s, 0.0)
    return hx + ahead * vx + (c * f - s * lat), hy + ahead * vy + (s * f + c * lat)


def _rows(vector: np.ndarray, k: int) -> list:
    """(x, y) of each of k rows of a (k, 3) array, or of one (3,) vector for all k, as floats."""
    a = np.asarray(vector, dtype=float)
    return a[:, :2].tolist() if a.ndim == 2 else [a[:2].tolist()] * k


def _values(x: float | np.ndarray, k: int) -> list:
    """The k floats of a (k,) array, or one number k times."""
    a = np.asarray(x, dtype=float)
    return a.tolist() if a.ndim == 1 else [float(a)] * k


def swing_point(
    start_m: tuple[float, float, float],
    end_xy_m: tuple[float, float],
    ground_z_m: float,
    lift_m: float,
    since_s: float,
    swing_s: float,
    settings: SwingSettings,
    horizontal_from_s: float = 0.0,
) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """One foot's desired motion ``since_s`` after lift-off: :func:`swing_target` for one foot.

    Args:
        start_m: Foot at lift-off, world (x, y, z) [m].
        end_xy_m: Foothold, world (x, y) [m].
        ground_z_m: Height of the foot point when it touches the ground [m].
        lift_m: Lift height H [m].
        since_s: Time since lift-off [s] (beyond ``swing_s``: late touchdown).
        swing_s: Swing duration [s].
        settings: Touchdown depth and descent speed.
        horizontal_from_s: Time since lift-off at which the horizontal motion starts [s].

    Returns:
        Position [m], velocity [m/s], acceleration [m/s^2], world, each (x, y, z).
    """
    u = min(max(since_s, 0.0), swing_s)
    late = min(horizontal_from_s, 0.9 * swing_s)
    if late == 0.0 or u > late:
        s, sd, sdd = parabolic_at(u - late, swing_s - late, 1.0)
    else:  # held where it is (no horizontal acceleration either)
        s = sd = sdd = 0.0
    z, zd, zdd = cycloid_lift_at(u, swing_s, lift_m)
    x0, y0, z0 = start_m
    dx, dy = end_xy_m[0] - x0, end_xy_m[1] - y0
    dz = (ground_z_m - settings.touchdown_depth_m) - z0
    position = (x0 + dx * s, y0 + dy * s, z0 + dz * s + z)
    if since_s > swing_s:  # late touchdown: straight down at the descent speed
        drop = settings.descend_m_s
        return (
            (position[0], position[1], position[2] - drop * (since_s - swing_s)),
            (0.0, 0.0, -drop),
            (0.0, 0.0, 0.0),
        )
    return position, (dx * sd, dy * sd, dz * sd + zd), (dx * sdd, dy * sdd, dz * sdd + zdd)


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

    Each foot through :func:`swing_point` (float arithmetic).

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
    k = len(start_m)
    since, ground = (_values(x, k) for x in (since_s, ground_z_m))
    late = [0.0] * k if horizontal_from_s is None else _values(horizontal_from_s, k)
    rows = [
        swing_point(tuple(p), tuple(e), g, lift_m, t, swing_s, settings, h)
        for p, e, g, t, h in zip(
            np.asarray(start_m).tolist(),
            np.asarray(end_xy_m).tolist(),
            ground,
            since,
            late,
            strict=True,
        )
    ]
    out = np.array(rows).reshape(k, 3, 3)
    return FootTarget(out[:, 0].copy(), out[:, 1].copy(), out[:, 2].copy())
