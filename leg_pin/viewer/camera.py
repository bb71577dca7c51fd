"""A recorded page's camera: a framing of the scene, and its counterpart for the live view."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Default vertical field of view of the camera [deg].
DEFAULT_FOV_DEG = 45.0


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


def live_camera(camera: Camera) -> Camera:
    """The camera for the live view, whose orbit target is meshcat's fixed origin.

    meshcat's commands cannot move the orbit target (the page sets it from JavaScript), so the
    live camera keeps the page camera's viewing direction and backs off by |target| / sin(fov/2):
    what the page frames around its target stays in view around the origin.
    """
    position = np.asarray(camera.position_m, dtype=float)
    target = np.asarray(camera.target_m, dtype=float)
    offset = position - target
    distance = float(np.linalg.norm(offset)) + float(np.linalg.norm(target)) / math.sin(
        math.radians(0.5 * camera.fov_deg)
    )
    return Camera(
        _point(offset / np.linalg.norm(offset) * distance), (0.0, 0.0, 0.0), camera.fov_deg
    )


def _point(values) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return (x, y, z)
