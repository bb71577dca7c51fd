"""The ground under the robot, estimated from where its feet stand (as HyQ on slopes).

Each foot's last stance point (its foot point, the contact sphere's centre, in the world) is kept;
the plane z = h + s_x x + s_y y of least squares through the four is the plane the robot stands on
(offset from the ground by the foot's radius along its normal). Its slopes are low-pass filtered
(time constant :attr:`GroundSettings.slope_time_constant_s`: a kerb's transient tilt is damped,
a ramp's persistent one followed); its height is that of the four points under the filtered slopes
(no lag: on a ramp the height changes as the robot walks).

The ground frame (:meth:`GroundEstimate.rotation`): its z axis the plane's upward normal, its x
axis the heading's direction projected on the plane (the friction pyramids' frame); the trunk's
attitude reference (:meth:`GroundEstimate.heading_rotation`) pitches with the plane along the
heading and stays level across it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import LegPinValueError


@dataclass(frozen=True)
class GroundSettings:
    """How the ground plane is estimated.

    Attributes:
        slope_time_constant_s: Low-pass time constant of the plane's slopes [s].
        max_slope_rad: Largest slope the estimate reports [rad] (a plane beyond it is clipped to
            it: feet far out of plane are a stumble, not a slope).
    """

    slope_time_constant_s: float = 0.1
    max_slope_rad: float = math.radians(25.0)

    def __post_init__(self) -> None:
        """Refuse a time constant that is not positive, or a slope bound outside (0, 90) deg."""
        t, a = self.slope_time_constant_s, self.max_slope_rad
        if not (isinstance(t, int | float) and math.isfinite(t) and t > 0.0):
            raise LegPinValueError(f"slope_time_constant_s = {t!r} s: must be a number > 0 s")
        if not (isinstance(a, int | float) and 0.0 < a < 0.5 * math.pi):
            raise LegPinValueError(f"max_slope_rad = {a!r} rad: must be in (0, pi/2) rad")


@dataclass(frozen=True)
class GroundEstimate:
    """z = height_m + slope_x x + slope_y y, the plane of the foot points, world frame.

    Attributes:
        height_m: Height at the world origin [m].
        slope_x: dz/dx [-].
        slope_y: dz/dy [-].
    """

    height_m: float
    slope_x: float
    slope_y: float

    def height_at(self, x_m: Any, y_m: Any) -> Any:
        """The plane's height over (x, y) [m]: a float for floats, an array for arrays."""
        return self.height_m + self.slope_x * x_m + self.slope_y * y_m

    def unit_normal(self) -> tuple[float, float, float]:
        """The unit upward normal as three floats (a control step's arithmetic: no numpy)."""
        scale = 1.0 / math.sqrt(1.0 + self.slope_x * self.slope_x + self.slope_y * self.slope_y)
        return -self.slope_x * scale, -self.slope_y * scale, scale

    @property
    def normal(self) -> np.ndarray:
        """Unit upward normal, (3,)."""
        return np.array(self.unit_normal())

    def rotation(self, yaw_rad: float) -> np.ndarray:
        """World-from-ground rotation, (3, 3): z the normal, x the heading's projection."""
        nx, ny, nz = self.unit_normal()
        hx, hy = math.cos(yaw_rad), math.sin(yaw_rad)
        along = hx * nx + hy * ny
        x0, x1, x2 = hx - along * nx, hy - along * ny, -along * nz  # the heading on the plane
        scale = 1.0 / math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
        x0, x1, x2 = x0 * scale, x1 * scale, x2 * scale
        y0, y1, y2 = ny * x2 - nz * x1, nz * x0 - nx * x2, nx * x1 - ny * x0  # n x x
        return np.array([[x0, y0, nx], [x1, y1, ny], [x2, y2, nz]])

    def heading_rotation(self, yaw_rad: float) -> np.ndarray:
        """World-from-trunk target: heading ``yaw_rad``, pitched with the plane, roll level, (3, 3).

        The trunk's x axis is the heading's direction on the plane; its y axis stays horizontal
        (on a cross slope the trunk stays level across it: its legs then stand vertically, under
        their hips, and the centre of mass over the feet).
        """
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        rise = self.slope_x * c + self.slope_y * s  # dz along the heading
        scale = 1.0 / math.sqrt(1.0 + rise * rise)
        x0, x1, x2 = c * scale, s * scale, rise * scale
        # y = (-s, c, 0); z = x cross y
        return np.array([[x0, -s, -x2 * c], [x1, c, -x2 * s], [x2, 0.0, x0 * c + x1 * s]])


def _fit(points: np.ndarray) -> tuple[float, float, float]:
    """Least-squares plane z = h + a x + b y through (k, 3) points (k >= 3, not collinear)."""
    rows = points.tolist()  # four points: float arithmetic beats numpy's per-call cost
    k = len(rows)
    mx, my, mz = (sum(r[i] for r in rows) / k for i in range(3))
    sxx = sxy = syy = sxz = syz = 0.0
    for x, y, z in rows:
        dx, dy, dz = x - mx, y - my, z - mz
        sxx, sxy, syy = sxx + dx * dx, sxy + dx * dy, syy + dy * dy
        sxz, syz = sxz + dx * dz, syz + dy * dz
    det = sxx * syy - sxy * sxy
    a = (sxz * syy - syz * sxy) / det
    b = (syz * sxx - sxz * sxy) / det
    return mz - a * mx - b * my, a, b


class GroundEstimator:
    """The filtered plane of the feet's last stance points (see the module docstring).

    Args:
        feet_m: The four foot points at the start (all standing), world, (4, 3) [m].
        settings: Filter settings.
    """

    def __init__(self, feet_m: np.ndarray, settings: GroundSettings | None = None) -> None:
        """Start from the plane of the feet at the start (see the class docstring)."""
        self.settings = settings or GroundSettings()
        self.points_m = np.array(feet_m, dtype=float)
        self._sx, self._sy = self._clipped(*_fit(self.points_m)[1:])
        self._t: float | None = None
        self.plane = self._plane()

    def _clipped(self, sx: float, sy: float) -> tuple[float, float]:
        """The slopes scaled back to ``max_slope_rad`` when steeper."""
        limit = math.tan(self.settings.max_slope_rad)
        norm = math.hypot(sx, sy)
        scale = 1.0 if norm <= limit else limit / norm
        return sx * scale, sy * scale

    def _plane(self) -> GroundEstimate:
        sx, sy = self._sx, self._sy
        rows = self.points_m.tolist()
        h = sum(z - sx * x - sy * y for x, y, z in rows) / len(rows)
        return GroundEstimate(h, sx, sy)

    def update(self, t_s: float, feet_m: np.ndarray, stance: np.ndarray) -> GroundEstimate:
        """Take the stance feet's points and return the plane at ``t_s`` [s].

        Args:
            t_s: The instant [s].
            feet_m: Foot points, world, (4, 3) [m].
            stance: Feet standing (their points are taken), (4,).
        """
        if stance.any():
            self.points_m[stance] = feet_m[stance]
        dt = 0.0 if self._t is None else max(t_s - self._t, 0.0)
        self._t = t_s
        if dt > 0.0:
            sx, sy = self._clipped(*_fit(self.points_m)[1:])
            k = 1.0 - math.exp(-dt / self.settings.slope_time_constant_s)
            self._sx += k * (sx - self._sx)
            self._sy += k * (sy - self._sy)
        self.plane = self._plane()
        return self.plane
