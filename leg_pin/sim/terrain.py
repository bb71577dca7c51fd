"""The ground the quadruped walks on: flat, a ramp, a cross slope, a kerb or random tiles.

A :class:`Terrain` is described in the **walking frame**: x along the walking direction, y to its
left, z up, origin on the ground under the trunk's start (the trunk starts above world (0, 0)).
The walking direction is world +X for the straight trot and world +Y for the lateral one: every
query and the geometry take its heading ``heading_rad`` (0 = +X, pi/2 = +Y), and the walking
frame is the world frame turned by that heading about the world's z axis.

Specs (:func:`parse_terrain`, ``str(terrain)`` gives the canonical one back):

* ``flat`` (the default): the plane z = 0.
* ``ramp:DEG[@X]``: flat up to X m ahead (default 1 m), then a plane rising DEG degrees along the
  walking direction (negative DEG descends): z = tan(DEG) max(x - X, 0).
* ``cross:DEG``: the whole ground tilted DEG degrees about the walking axis through the origin,
  positive DEG raising the left side: z = y tan(DEG). The robot starts on it
  (:meth:`Terrain.initial_tilt_rotation`).
* ``step:H[@X]``: a kerb of height H m at X m ahead (default 1 m; negative H: a step down):
  z = H for x >= X (H > 0) or x > X (H < 0), else 0. On the edge the height is the upper level's.
* ``tiles:H[:SEED]``: square tiles of :data:`TILE_M` (0.25 m) side, each at a height drawn
  uniformly in [0, H) m by ``numpy.random.default_rng(SEED)`` (default SEED 0), covering
  x in [:data:`TILES_START_M`, :data:`TILES_END_M`] = [1, 40] m and
  |y| <= :data:`TILES_HALF_WIDTH_M` = 2 m, with flat ground z = 0 around them (so the robot
  starts on flat ground): tile (i, j) spans x in 1 + 0.25 [i, i + 1], y in -2 + 0.25 [j, j + 1],
  its height ``default_rng(SEED).uniform(0, H, (156, 16))[i, j]``. On a shared edge the height is
  the higher tile's.

Limits: |DEG| <= :data:`MAX_RAMP_DEG` (ramp) and :data:`MAX_CROSS_DEG` (cross), |H| <=
:data:`MAX_STEP_M` (step), 0 < H <= :data:`MAX_TILE_M` (tiles), X in [:data:`MIN_START_M`,
:data:`MAX_START_M`], SEED an integer in [0, :data:`SEED_END`); anything else is refused with one
line naming the value and its limit (:class:`~leg_pin.errors.LegPinValueError`).

:meth:`Terrain.add_to_spec` builds the same ground in a ``mujoco.MjSpec`` of the quadruped's scene
from boxes (exact planes, sharp kerb edges) and planes; the queries (:meth:`Terrain.height_m`,
:meth:`Terrain.normal`, :meth:`Terrain.slope_rotation`) are the exact surface of that geometry
inside the covered area (:data:`COVER_BACK_M`, :data:`COVER_AHEAD_M`, :data:`COVER_HALF_WIDTH_M`:
x in [-50, 100] m, |y| <= 50 m; beyond it the geometry ends and the queries continue their
formulas).
"""

from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._util.mujoco import import_mujoco
from ..errors import LegPinValueError

#: The kinds of terrain, in the order of the specs' list.
KINDS = ("flat", "ramp", "cross", "step", "tiles")
#: The specs' forms, as the refusal of an unknown kind lists them.
FORMS = "flat, ramp:DEG[@X], cross:DEG, step:H[@X], tiles:H[:SEED]"
#: Steepest ramp, up or down [deg].
MAX_RAMP_DEG = 20.0
#: Steepest cross slope, either side up [deg].
MAX_CROSS_DEG = 12.0
#: Highest kerb, up or down [m].
MAX_STEP_M = 0.15
#: Highest tile [m] (tile heights lie in [0, H), 0 < H <= this).
MAX_TILE_M = 0.08
#: Nearest and farthest start X of a ramp or a kerb [m] ahead of the trunk's start.
MIN_START_M = 0.6  # the front feet stand at x = 0.5 m (spheres of 0.035 m)
MAX_START_M = 50.0
#: Start X of a ramp or a kerb when the spec gives none [m].
DEFAULT_START_M = 1.0
#: Seeds of the tiles: integers in [0, SEED_END).
SEED_END = 2**31
#: Side of a square tile [m].
TILE_M = 0.25
#: The tiled area [m]: x in [TILES_START_M, TILES_END_M], |y| <= TILES_HALF_WIDTH_M.
TILES_START_M = 1.0
TILES_END_M = 40.0
TILES_HALF_WIDTH_M = 2.0
#: Depth of a tile's box below z = 0 [m] (each tile is one box from there up to its height).
TILE_DEPTH_M = 0.1
#: The area the built geometry covers, walking frame [m]: x in [-COVER_BACK_M, COVER_AHEAD_M],
#: |y| <= COVER_HALF_WIDTH_M (a 60 s walk at 1.25 m/s goes 75 m; turns stay far from its sides).
COVER_BACK_M = 50.0
COVER_AHEAD_M = 100.0
COVER_HALF_WIDTH_M = 50.0
#: Thickness of the ramp's and the kerb's boxes [m].
SLAB_M = 1.0
#: Height of the scene's ground plane under a cross slope [m] (it meets the slope 470 m or more to
#: the side, at 12 deg).
CROSS_FLOOR_M = -100.0
#: The scene's ground geom, whose contact settings the terrain's geoms copy.
GROUND_GEOM = "ground"
#: Every terrain geom's name starts so.
GEOM_PREFIX = "terrain_"
#: The ground geom's settings each terrain geom copies (those this MuJoCo has).
COPIED_SETTINGS = (
    "contype",
    "conaffinity",
    "condim",
    "priority",
    "friction",
    "solmix",
    "solref",
    "solimp",
    "margin",
    "gap",
    "group",
    "material",
    "rgba",
)

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_GRAMMAR = {
    "flat": (re.compile(r"flat"), "flat"),
    "ramp": (re.compile(r"ramp:(?P<value>[^:@]*)(?:@(?P<start>[^:@]*))?"), "ramp:DEG[@X]"),
    "cross": (re.compile(r"cross:(?P<value>[^:@]*)"), "cross:DEG"),
    "step": (re.compile(r"step:(?P<value>[^:@]*)(?:@(?P<start>[^:@]*))?"), "step:H[@X]"),
    "tiles": (re.compile(r"tiles:(?P<value>[^:@]*)(?::(?P<seed>[^:@]*))?"), "tiles:H[:SEED]"),
}
#: The fields' defaults (a field its kind does not use keeps its default).
_DEFAULTS: dict[str, float] = {
    "slope_deg": 0.0,
    "rise_m": 0.0,
    "start_m": DEFAULT_START_M,
    "seed": 0,
}
_TILE_ROWS = round((TILES_END_M - TILES_START_M) / TILE_M)
_TILE_COLUMNS = round(2.0 * TILES_HALF_WIDTH_M / TILE_M)


def _format(value: float) -> str:
    """The shortest text that reads back as ``value`` (``10`` for 10.0)."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


class _Piece(NamedTuple):
    """One geom of the terrain, walking frame: a box (half sizes) or a plane (the ground's size)."""

    name: str
    plane: bool
    half_m: tuple[float, float, float]
    centre_m: tuple[float, float, float]
    rotation: np.ndarray


@lru_cache(maxsize=16)
def _tile_heights(rise_m: float, seed: int) -> np.ndarray:
    """The tiles' heights [m], (rows along x, columns along y), read-only."""
    heights = np.random.default_rng(seed).uniform(0.0, rise_m, size=(_TILE_ROWS, _TILE_COLUMNS))
    heights.setflags(write=False)
    return heights


def _yaw(angle_rad: float) -> np.ndarray:
    """Rotation about z by ``angle_rad``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _roll(angle_rad: float) -> np.ndarray:
    """Rotation about x by ``angle_rad``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _pitch(angle_rad: float) -> np.ndarray:
    """Rotation about y by ``angle_rad``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _limit_problem(kind: str, slope_deg: float, rise_m: float, start_m: float) -> str | None:
    """What breaks a limit (the refusal's text after the spec), or None."""
    if kind == "ramp" and abs(slope_deg) > MAX_RAMP_DEG:
        limit = math.copysign(MAX_RAMP_DEG, slope_deg)
        return f"slope {_format(slope_deg)} deg beyond the limit of {_format(limit)} deg"
    if kind == "cross" and abs(slope_deg) > MAX_CROSS_DEG:
        limit = math.copysign(MAX_CROSS_DEG, slope_deg)
        return f"cross slope {_format(slope_deg)} deg beyond the limit of {_format(limit)} deg"
    if kind == "step" and abs(rise_m) > MAX_STEP_M:
        limit = math.copysign(MAX_STEP_M, rise_m)
        return f"kerb height {_format(rise_m)} m beyond the limit of {_format(limit)} m"
    if kind == "tiles" and not 0.0 < rise_m <= MAX_TILE_M:
        return (
            f"tile height {_format(rise_m)} m outside the limits 0 < H <= {_format(MAX_TILE_M)} m"
        )
    if kind in ("ramp", "step") and not MIN_START_M <= start_m <= MAX_START_M:
        return (
            f"start X = {_format(start_m)} m outside the limits "
            f"[{_format(MIN_START_M)}, {_format(MAX_START_M)}] m"
        )
    return None


def _check(terrain: Terrain, text: str) -> None:
    """Refuse a terrain whose fields break their kind's form or limits (``text`` names it)."""
    where = f"terrain {text!r}"
    if terrain.kind not in KINDS:
        raise LegPinValueError(f"{where}: unknown kind {terrain.kind!r} ({FORMS})")
    values = {"slope_deg": terrain.slope_deg, "rise_m": terrain.rise_m, "start_m": terrain.start_m}
    for name, value in values.items():
        if (
            isinstance(value, bool)
            or not isinstance(value, numbers.Real)
            or not math.isfinite(value)
        ):
            raise LegPinValueError(f"{where}: {name} = {value!r} is not a finite number")
    seed = terrain.seed
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= seed < SEED_END:
        raise LegPinValueError(
            f"{where}: seed {seed!r} is not an integer in [0, 2**31) = [0, {SEED_END})"
        )
    used = {
        "flat": (),
        "ramp": ("slope_deg", "start_m"),
        "cross": ("slope_deg",),
        "step": ("rise_m", "start_m"),
        "tiles": ("rise_m", "seed"),
    }[terrain.kind]
    for name in ("slope_deg", "rise_m", "start_m", "seed"):
        if name not in used and getattr(terrain, name) != _DEFAULTS[name]:
            raise LegPinValueError(
                f"{where}: {name} does not apply to {terrain.kind} "
                f"(leave it at {_DEFAULTS[name]!r}; {_GRAMMAR[terrain.kind][1]})"
            )
    problem = _limit_problem(terrain.kind, terrain.slope_deg, terrain.rise_m, terrain.start_m)
    if problem is not None:
        raise LegPinValueError(f"{where}: {problem}")


@dataclass(frozen=True)
class Terrain:
    """The ground, in the walking frame (the module's docstring gives every kind's surface).

    Build one with :func:`parse_terrain` (or :meth:`parse`) from a spec, or from its fields; a
    field its kind does not use stays at its default.

    Attributes:
        kind: ``"flat"``, ``"ramp"``, ``"cross"``, ``"step"`` or ``"tiles"``.
        slope_deg: The ramp's slope along x, or the cross slope about x (positive: the left side
            up) [deg].
        rise_m: The kerb's height (negative: a step down), or the tiles' height bound H [m].
        start_m: Where the ramp or the kerb begins, X m ahead of the start [m].
        seed: The tiles' seed (``numpy.random.default_rng``).

    Raises:
        LegPinValueError: An unknown kind, a non-finite value, a value beyond its limit, or a
            field set that its kind does not use (one line naming the value and its limit).
    """

    kind: str = "flat"
    slope_deg: float = 0.0
    rise_m: float = 0.0
    start_m: float = DEFAULT_START_M
    seed: int = 0

    def __post_init__(self) -> None:
        """Check the kind, the values and their limits."""
        try:
            text = self._spec_text()
        except (TypeError, ValueError):  # a field that is no number: the refusal names it
            text = repr(self)
        _check(self, text)
        for name in ("slope_deg", "rise_m", "start_m"):  # -0 reads as 0; ints as floats
            object.__setattr__(self, name, float(getattr(self, name)) + 0.0)
        object.__setattr__(self, "seed", int(self.seed))

    @classmethod
    def parse(cls, text: str) -> Terrain:
        """The terrain of a spec: as :func:`parse_terrain`.

        Args:
            text: The spec, e.g. ``"ramp:10@2"``.
        """
        return parse_terrain(text)

    def _spec_text(self) -> str:
        """The canonical spec (every value written, X and SEED included)."""
        if self.kind == "ramp":
            return f"ramp:{_format(self.slope_deg)}@{_format(self.start_m)}"
        if self.kind == "cross":
            return f"cross:{_format(self.slope_deg)}"
        if self.kind == "step":
            return f"step:{_format(self.rise_m)}@{_format(self.start_m)}"
        if self.kind == "tiles":
            return f"tiles:{_format(self.rise_m)}:{self.seed}"
        return str(self.kind)

    def __str__(self) -> str:
        """The canonical spec, e.g. ``ramp:10@1``: :func:`parse_terrain` reads it back equal."""
        return self._spec_text()

    # ------------------------------------------------------------------------------ queries
    def height_m(self, x_m: ArrayLike, y_m: ArrayLike, heading_rad: float = 0.0) -> np.ndarray:
        """The ground's surface height at world points.

        Args:
            x_m: World x of the points [m], any shape (broadcast with ``y_m``).
            y_m: World y of the points [m].
            heading_rad: The walking direction in the world [rad] (0: +X, pi/2: +Y).

        Returns:
            The height z of the surface there [m], the points' shape. On a kerb's or a tile's
            edge, the upper level's.
        """
        x, y = _walking_frame(x_m, y_m, heading_rad)
        if self.kind == "ramp":
            return math.tan(math.radians(self.slope_deg)) * np.maximum(x - self.start_m, 0.0)
        if self.kind == "cross":
            return math.tan(math.radians(self.slope_deg)) * y
        if self.kind == "step":
            on_kerb = x >= self.start_m if self.rise_m > 0.0 else x > self.start_m
            return np.where(on_kerb, self.rise_m, 0.0)
        if self.kind == "tiles":
            return self._tile_height(x, y)
        return np.zeros_like(x)

    def edge_distance_m(
        self, x_m: ArrayLike, y_m: ArrayLike, heading_rad: float = 0.0
    ) -> np.ndarray:
        """Horizontal distance from world points to the nearest edge of the ground [m].

        An edge: where the height jumps (a kerb's, a tile's sides, the tiled area's border);
        infinite on ground without one (flat, a ramp, a cross slope).

        Args:
            x_m: World x of the points [m], any shape (broadcast with ``y_m``).
            y_m: World y of the points [m].
            heading_rad: The walking direction in the world [rad].
        """
        x, y = _walking_frame(x_m, y_m, heading_rad)
        if self.kind == "step" and self.rise_m != 0.0:
            return np.abs(x - self.start_m)
        if self.kind != "tiles":
            return np.full_like(x, np.inf)
        # the tiles' sides: the grid's lines, each over the tiled area's span
        hw, rows, columns = TILES_HALF_WIDTH_M, _TILE_ROWS, _TILE_COLUMNS
        across = TILES_START_M + TILE_M * np.clip(np.round((x - TILES_START_M) / TILE_M), 0, rows)
        along = -hw + TILE_M * np.clip(np.round((y + hw) / TILE_M), 0, columns)
        to_across = np.hypot(x - across, y - np.clip(y, -hw, hw))
        to_along = np.hypot(y - along, x - np.clip(x, TILES_START_M, TILES_END_M))
        return np.minimum(to_across, to_along)

    def _tile_height(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The tiles' height at walking-frame points [m].

        The highest tile whose closed square holds the point; 0 outside the tiled area.
        """
        heights = _tile_heights(self.rise_m, self.seed)
        a = (x - TILES_START_M) / TILE_M
        b = (y + TILES_HALF_WIDTH_M) / TILE_M
        out = np.zeros_like(a)
        for i in {0: np.floor(a), 1: np.ceil(a) - 1.0}.values():  # both sides of an edge
            for j in {0: np.floor(b), 1: np.ceil(b) - 1.0}.values():
                inside = (i >= 0) & (i < _TILE_ROWS) & (j >= 0) & (j < _TILE_COLUMNS)
                row = np.where(inside, i, 0).astype(int)
                column = np.where(inside, j, 0).astype(int)
                out = np.maximum(out, np.where(inside, heights[row, column], 0.0))
        return out

    def normal(self, x_m: ArrayLike, y_m: ArrayLike, heading_rad: float = 0.0) -> np.ndarray:
        """The surface's unit upward normal at world points, world axes.

        Args:
            x_m: World x of the points [m], any shape (broadcast with ``y_m``).
            y_m: World y of the points [m].
            heading_rad: The walking direction in the world [rad] (0: +X, pi/2: +Y).

        Returns:
            The normals, the points' shape + (3,). On a kerb's or a tile's vertical face, the
            normal of the top it belongs to (here always +z); at the ramp's foot x = X, the flat
            ground's.
        """
        x, y = _walking_frame(x_m, y_m, heading_rad)
        local = np.zeros(x.shape + (3,))
        local[..., 2] = 1.0
        angle = math.radians(self.slope_deg)
        if self.kind == "ramp":
            local[x > self.start_m] = (-math.sin(angle), 0.0, math.cos(angle))
        elif self.kind == "cross":
            local[...] = (0.0, -math.sin(angle), math.cos(angle))
        return local @ _yaw(heading_rad).T

    def slope_rotation(
        self,
        x_m: ArrayLike,
        y_m: ArrayLike,
        heading_rad: float = 0.0,
        yaw_rad: ArrayLike | None = None,
    ) -> np.ndarray:
        """The ground frame at world points: z axis the normal, x axis a heading on the surface.

        The x axis is the horizontal direction (the walking direction, or ``yaw_rad``) projected
        vertically onto the surface: the tangent in the vertical plane of that direction, so it
        has that yaw (on a ramp or a cross slope walked along its axis, the same as the
        orthogonal projection). The y axis is z x x.

        Args:
            x_m: World x of the point(s) [m] (a scalar: one point; arrays broadcast with ``y_m``).
            y_m: World y of the point(s) [m].
            heading_rad: The walking direction in the world [rad] (0: +X, pi/2: +Y).
            yaw_rad: The horizontal direction projected on the surface as the x axis, world yaw
                [rad] (e.g. the trunk's yaw, broadcast with the points); None: the walking
                direction ``heading_rad``.

        Returns:
            The rotation(s) ground frame -> world, columns x, y, z, shape (3, 3) for one point,
            else the points' shape + (3, 3).
        """
        z = self.normal(x_m, y_m, heading_rad)
        yaw = np.asarray(heading_rad if yaw_rad is None else yaw_rad, dtype=float)
        side = np.stack(np.broadcast_arrays(-np.sin(yaw), np.cos(yaw), np.zeros_like(yaw)), axis=-1)
        x = np.cross(side, z)  # on the surface and in the vertical plane of the direction
        x /= np.linalg.norm(x, axis=-1, keepdims=True)
        return np.stack(np.broadcast_arrays(x, np.cross(z, x), z), axis=-1)

    def initial_tilt_rotation(self, heading_rad: float = 0.0) -> np.ndarray:
        """The rotation to apply to the robot's whole start pose (so it stands on this ground).

        Identity except for ``cross``: the rotation by DEG about the walking axis through the
        origin (world (0, 0, 0), direction (cos heading, sin heading, 0)), which turns the flat
        ground z = 0 into the cross slope. Apply it rigidly to the free joint: position p -> R p,
        orientation Q -> R Q (the joints unchanged); feet standing on z = 0 then stand on the slope.

        Args:
            heading_rad: The walking direction in the world [rad] (0: +X, pi/2: +Y).

        Returns:
            The rotation matrix, (3, 3).
        """
        if self.kind != "cross":
            return np.eye(3)
        yaw = _yaw(heading_rad)
        return yaw @ _roll(math.radians(self.slope_deg)) @ yaw.T

    # ------------------------------------------------------------------------------ geometry
    def add_to_spec(self, spec: Any, heading_rad: float = 0.0) -> None:
        """Make MuJoCo's ground this terrain: edit a quadruped scene's ``MjSpec`` in place.

        The scene's ground geom (:data:`GROUND_GEOM`, a plane at z = 0) stays, so code that names
        it keeps working; each new geom, named ``terrain_*``, copies its contact settings
        (:data:`COPIED_SETTINGS`: contype, conaffinity, condim, friction, solref, solimp, margin,
        material, rgba, ...). ``flat`` (and a ramp, cross slope or kerb of 0) leaves the spec
        unchanged. The geometry, walking frame, boxes :data:`SLAB_M` thick:

        * ramp up: the plane stays; ``terrain_ramp``, a box whose top face is the slope from x = X
          to :data:`COVER_AHEAD_M`;
        * ramp down: ``terrain_flat``, a box with its top at z = 0 from x = -:data:`COVER_BACK_M`
          to X, then ``terrain_ramp``; the plane moves below the ramp's lowest point;
        * cross: ``terrain_cross``, a plane through the origin tilted about x; the scene's plane
          moves down to :data:`CROSS_FLOOR_M`;
        * step up: the plane stays; ``terrain_kerb``, a box with its top at H from x = X on;
          step down: ``terrain_flat`` (top z = 0 up to x = X) and the plane moved to z = H;
        * tiles: the plane stays; ``terrain_tile_I_J``, one box per tile from
          z = -:data:`TILE_DEPTH_M` to its height (2496 boxes).

        Boxes reach |y| <= :data:`COVER_HALF_WIDTH_M`.

        Args:
            spec: A ``mujoco.MjSpec`` of a quadruped scene (``mjcf/scene_quadruped*.xml``).
            heading_rad: The walking direction in the world [rad] (0: +X, pi/2: +Y).

        Raises:
            LegPinValueError: The spec has no ground geom, or already has terrain geoms.
        """
        mujoco = import_mujoco()
        ground = spec.geom(GROUND_GEOM)
        if ground is None:
            raise LegPinValueError(
                f"terrain {str(self)!r}: the spec has no geom named {GROUND_GEOM!r} to copy the "
                "ground's contact settings from"
            )
        taken = [g.name for g in spec.geoms if g.name.startswith(GEOM_PREFIX)]
        if taken:
            raise LegPinValueError(
                f"terrain {str(self)!r}: the spec already has terrain geoms ({taken[0]!r}, ...): "
                "add a terrain to a scene once"
            )
        pieces, ground_z_m = self._pieces()
        yaw = _yaw(heading_rad)
        for piece in pieces:
            quat = np.empty(4)
            mujoco.mju_mat2Quat(quat, (yaw @ piece.rotation).ravel())
            geom = spec.worldbody.add_geom(
                name=piece.name,
                type=mujoco.mjtGeom.mjGEOM_PLANE if piece.plane else mujoco.mjtGeom.mjGEOM_BOX,
                size=list(ground.size) if piece.plane else list(piece.half_m),
                pos=list(yaw @ np.asarray(piece.centre_m)),
                quat=list(quat),
            )
            for name in COPIED_SETTINGS:
                if hasattr(ground, name):
                    setattr(geom, name, getattr(ground, name))
        if ground_z_m is not None:
            ground.pos = [ground.pos[0], ground.pos[1], ground_z_m]

    def _pieces(self) -> tuple[list[_Piece], float | None]:
        """The geoms in the walking frame, and the ground plane's new height (None: it stays)."""
        angle = math.radians(self.slope_deg)
        if self.kind == "ramp" and angle != 0.0:
            return self._ramp_pieces(angle)
        if self.kind == "cross" and angle != 0.0:
            origin = (0.0, 0.0, 0.0)
            return [_Piece("terrain_cross", True, origin, origin, _roll(angle))], CROSS_FLOOR_M
        if self.kind == "step" and self.rise_m > 0.0:
            top = self.rise_m
            return [_box("terrain_kerb", self.start_m, COVER_AHEAD_M, top - SLAB_M, top)], None
        if self.kind == "step" and self.rise_m < 0.0:
            return [_box("terrain_flat", -COVER_BACK_M, self.start_m, -SLAB_M, 0.0)], self.rise_m
        if self.kind == "tiles":
            return self._tile_pieces(), None
        return [], None

    def _ramp_pieces(self, angle: float) -> tuple[list[_Piece], float | None]:
        """The ramp's box (and, descending, the flat box before it) and the plane's height."""
        length = COVER_AHEAD_M - self.start_m  # along x
        normal = np.array([-math.sin(angle), 0.0, math.cos(angle)])
        top = np.array([0.5 * (self.start_m + COVER_AHEAD_M), 0.0, 0.5 * length * math.tan(angle)])
        centre = top - 0.5 * SLAB_M * normal
        half = (0.5 * length / math.cos(angle), COVER_HALF_WIDTH_M, 0.5 * SLAB_M)
        ramp = _Piece("terrain_ramp", False, half, tuple(centre), _pitch(-angle))
        if angle > 0.0:
            return [ramp], None
        flat = _box("terrain_flat", -COVER_BACK_M, self.start_m, -SLAB_M, 0.0)
        return [flat, ramp], length * math.tan(angle) - 2.0 * SLAB_M

    def _tile_pieces(self) -> list[_Piece]:
        """One box per tile, from z = -TILE_DEPTH_M up to its height."""
        heights = _tile_heights(self.rise_m, self.seed)
        pieces = []
        for (i, j), top in np.ndenumerate(heights):
            x0 = TILES_START_M + i * TILE_M
            y0 = -TILES_HALF_WIDTH_M + j * TILE_M
            pieces.append(
                _box(f"terrain_tile_{i}_{j}", x0, x0 + TILE_M, -TILE_DEPTH_M, float(top), y0)
            )
        return pieces


def _box(name: str, x0: float, x1: float, z0: float, z1: float, y0: float | None = None) -> _Piece:
    """An upright box over x in [x0, x1], z in [z0, z1].

    Across: y in [y0, y0 + TILE_M] (a tile's, y0 given), else |y| <= COVER_HALF_WIDTH_M.
    """
    if y0 is None:
        y_half, y_centre = COVER_HALF_WIDTH_M, 0.0
    else:
        y_half, y_centre = 0.5 * TILE_M, y0 + 0.5 * TILE_M
    half = (0.5 * (x1 - x0), y_half, 0.5 * (z1 - z0))
    return _Piece(name, False, half, (0.5 * (x0 + x1), y_centre, 0.5 * (z0 + z1)), np.eye(3))


def _walking_frame(
    x_m: ArrayLike, y_m: ArrayLike, heading_rad: float
) -> tuple[np.ndarray, np.ndarray]:
    """World points (x, y) in the walking frame of heading ``heading_rad``, as float arrays."""
    x, y = np.broadcast_arrays(np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float))
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    return c * x + s * y, -s * x + c * y


def _number(field: str, what: str, where: str) -> float:
    """A finite number from a spec's field (``what`` names it, ``where`` the spec)."""
    field = field.strip()
    if _NUMBER.fullmatch(field) is None:
        try:
            float(field)
        except ValueError:
            raise LegPinValueError(f"{where}: {what} {field!r} is not a number") from None
        raise LegPinValueError(f"{where}: {what} {field} is not finite")
    value = float(field)
    if not math.isfinite(value):
        raise LegPinValueError(f"{where}: {what} {field} is not finite")
    return value + 0.0


def parse_terrain(text: str) -> Terrain:
    """The terrain of a spec: ``flat``, ``ramp:DEG[@X]``, ``cross:DEG``, ``step:H[@X]``, ...

    The forms: :data:`FORMS`; the module's docstring gives each surface, its defaults and limits.

    Args:
        text: The spec (whitespace around it and around its numbers is ignored).

    Returns:
        The :class:`Terrain`; ``str()`` of it is the canonical spec.

    Raises:
        LegPinValueError: An unknown kind, a malformed spec, a value that is not a finite number,
            or one beyond its limit: one line naming the spec, the value and the limit, e.g.
            ``terrain 'ramp:25': slope 25 deg beyond the limit of 20 deg``.
    """
    where = f"terrain {text!r}"
    spec = text.strip() if isinstance(text, str) else ""
    kind = re.split(r"[:@]", spec, maxsplit=1)[0]
    if kind not in _GRAMMAR:
        raise LegPinValueError(f"{where}: unknown kind {kind!r} ({FORMS})")
    grammar, form = _GRAMMAR[kind]
    match = grammar.fullmatch(spec)
    if match is None:
        raise LegPinValueError(f"{where}: not of the form {form}")
    fields = match.groupdict()
    values: dict[str, Any] = {"kind": kind}
    if kind in ("ramp", "cross"):
        values["slope_deg"] = _number(fields["value"], "slope DEG", where)
    if kind in ("step", "tiles"):
        values["rise_m"] = _number(fields["value"], "height H", where)
    if fields.get("start") is not None:
        values["start_m"] = _number(fields["start"], "start X", where)
    if fields.get("seed") is not None:
        seed = fields["seed"].strip()
        if re.fullmatch(r"\d+", seed) is None or int(seed) >= SEED_END:
            raise LegPinValueError(
                f"{where}: seed {seed!r} is not an integer in [0, 2**31) = [0, {SEED_END})"
            )
        values["seed"] = int(seed)
    problem = _limit_problem(
        kind,
        values.get("slope_deg", 0.0),
        values.get("rise_m", 0.0),
        values.get("start_m", DEFAULT_START_M),
    )
    if problem is not None:
        raise LegPinValueError(f"{where}: {problem}")
    return Terrain(**values)
