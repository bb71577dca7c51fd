"""A recorded page's camera: a framing of the scene, fixed or following a path."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

#: Default vertical field of view of the camera [deg].
DEFAULT_FOV_DEG = 45.0
#: A following camera frames this many times the robot's reach around its target: room for the
#: ground and the feet's paths around the robot (and for the controls panel over the view's
#: top-right corner).
FOLLOW_MARGIN = 1.25


@dataclass(frozen=True)
class Camera:
    """Perspective camera of the page.

    Attributes:
        position_m: Camera position in the world frame (Z up) [m].
        target_m: Point it looks at and orbits around [m].
        fov_deg: Vertical field of view [deg].
    """

    position_m: tuple[float, float, float]
    target_m: tuple[float, float, float]
    fov_deg: float = DEFAULT_FOV_DEG


def default_camera(
    points_m: np.ndarray, motion_xy_m: tuple[float, float], fov_deg: float = DEFAULT_FOV_DEG
) -> Camera:
    """A camera that frames ``points_m`` from the side of the motion.

    Looks from the -Y side (X forward to the right of the screen, Z up), 15 deg above the
    horizon, turned toward +X by 20 deg when the motion is along X and by up to 45 deg when it is
    along Y (so a lateral motion is not seen end-on).

    Args:
        points_m: Points to keep in view, (K, 3) [m].
        motion_xy_m: Extent of the motion along X and Y (e.g. summed peak-to-peak travel) [m].
        fov_deg: Vertical field of view [deg].
    """
    lo, hi = points_m.min(axis=0), points_m.max(axis=0)
    target = 0.5 * (lo + hi)
    radius = 0.5 * float(np.linalg.norm(hi - lo)) + 0.05
    return _framing(target, radius, motion_xy_m, fov_deg)


def follow_camera(
    points_m: np.ndarray,
    target_m: npt.ArrayLike,
    motion_xy_m: tuple[float, float],
    fov_deg: float = DEFAULT_FOV_DEG,
) -> Camera:
    """A camera aimed at ``target_m`` that frames ``points_m`` around it (a camera that follows).

    As :func:`default_camera`, but the orbit target is the given point (the start of the path the
    camera follows) and the distance frames :data:`FOLLOW_MARGIN` times the farthest point of
    ``points_m`` from it: the robot's points expressed relative to the followed target, so the
    robot stays in view as it goes.

    Args:
        points_m: Points to keep in view around the target, (K, 3) [m].
        target_m: Orbit target, (3,) [m].
        motion_xy_m: Extent of the motion along X and Y [m] (turns the view as for
            :func:`default_camera`).
        fov_deg: Vertical field of view [deg].
    """
    target = np.asarray(target_m, dtype=float)
    radius = FOLLOW_MARGIN * float(np.linalg.norm(points_m - target, axis=1).max()) + 0.05
    return _framing(target, radius, motion_xy_m, fov_deg)


def smooth_path(points_m: npt.ArrayLike, window: int) -> np.ndarray:
    """A path smoothed by a centred moving average over one gait period.

    Each point becomes the trapezoidal mean of the path over ``window`` sample intervals centred on
    it (the window's two end samples weighted by half): over one gait period sampled ``window``
    times, exactly the period's mean, so a trunk's stop-and-go or swaying advance becomes its steady
    progress. Beyond its ends the path is continued by its first and last periods, shifted by their
    advance (a periodic motion on a steady progress is continued exactly), so the ends are smoothed
    as the middle is; a path of one period or less is averaged over a window shrinking toward its
    ends instead (to the point itself at either end).

    Args:
        points_m: Points, (N, D) [m].
        window: Sample intervals averaged, >= 1 (an odd number counts as the even one below it;
            1: no smoothing).

    Returns:
        The smoothed points, (N, D) [m].
    """
    p = np.asarray(points_m, dtype=float)
    n = p.shape[0]
    half = max(0, int(window) // 2)
    w = 2 * half
    if half == 0:
        return p.copy()
    if n > w:
        left = p[w - half : w] - (p[w] - p[0])
        right = p[n - 1 - w + 1 : n - w + half] + (p[n - 1] - p[n - 1 - w])
        padded = np.concatenate([left, p, right])
        sums = np.concatenate([np.zeros((1,) + p.shape[1:]), np.cumsum(padded, axis=0)])
        k = np.arange(n) + half
        return (
            sums[k + half + 1] - sums[k - half] - 0.5 * (padded[k - half] + padded[k + half])
        ) / w
    sums = np.concatenate([np.zeros((1,) + p.shape[1:]), np.cumsum(p, axis=0)])
    k = np.arange(n)
    reach = np.minimum(np.minimum(k, n - 1 - k), half)
    lo, hi = k - reach, k + reach
    width = np.maximum(2 * reach, 1).reshape((-1,) + (1,) * (p.ndim - 1))
    out = (sums[hi + 1] - sums[lo] - 0.5 * (p[lo] + p[hi])) / width
    out[reach == 0] = p[reach == 0]  # the ends exactly
    return out


def _framing(
    target: np.ndarray, radius: float, motion_xy_m: tuple[float, float], fov_deg: float
) -> Camera:
    """The camera looking at ``target`` (3,) [m] from the side that keeps ``radius`` [m] in view.

    Args:
        target: Orbit target, (3,) [m].
        radius: Radius of the sphere around the target to keep in view [m].
        motion_xy_m: Extent of the motion along X and Y [m].
        fov_deg: Vertical field of view [deg].
    """
    ex, ey = (max(0.0, float(v)) for v in motion_xy_m)
    lateral = ey / (ex + ey) if ex + ey > 0.0 else 0.0
    azimuth = math.radians(20.0 + 25.0 * lateral)
    elevation = math.radians(15.0)
    direction = np.array(
        [
            math.sin(azimuth) * math.cos(elevation),
            -math.cos(azimuth) * math.cos(elevation),
            math.sin(elevation),
        ]
    )
    distance = radius / math.sin(math.radians(0.5 * fov_deg))
    return Camera(_point(target + distance * direction), _point(target), float(fov_deg))


def _point(values) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return (x, y, z)
