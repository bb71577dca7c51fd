"""Experiments on the walk: a model modifier and a schedule of external wrenches on the trunk.

* :class:`ModelChange` edits the MuJoCo model the robot walks in (its ``mujoco.MjSpec``, before it
  is compiled) in ways the controller does not know: it models the robot from its parameters, so a
  payload, a centre-of-mass error or another ground friction are disturbances to it. Each field is
  neutral by default; :meth:`ModelChange.as_hook` gives the edit as an ``MjSpec`` hook (None when
  nothing changes), :meth:`ModelChange.apply` makes it.
* :class:`WrenchSchedule` holds wrenches (:class:`Wrench`): a force (and a torque) on the
  trunk, world frame, acting at a point fixed in the trunk, for a time.
  :meth:`WrenchSchedule.applied` gives the total as MuJoCo's ``data.xfrc_applied`` row of the
  trunk wants it. MuJoCo applies that row's
  force at the body's centre of mass ``data.xipos`` and its torque about that point, both in world
  axes (``mj_xfrcAccumulate``: ``mj_applyFT(..., xfrc_applied[i, :3], xfrc_applied[i, 3:],
  xipos[i], i, ...)``), so a force F at a trunk point p (world ``p_w``) is the row
  ``(F, (p_w - xipos) x F + torque)``.

Times of a wrench count from the start of the measured walk, as a
:class:`~leg_pin.sim.walk.Push`'s: the walk's start-up (``leg_pin.sim.walk.START_S``, 2 s)
precedes them.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._util.mujoco import import_mujoco
from ..errors import LegPinValueError
from .terrain import GEOM_PREFIX, GROUND_GEOM

#: Heaviest payload [kg] (the robot itself: 244.65 kg).
MAX_PAYLOAD_KG = 500.0
#: Largest component of a payload position or of a centre-of-mass offset, trunk frame [m] (the
#: trunk is a box of half-sizes 0.6, 0.25, 0.125 m).
MAX_OFFSET_M = 0.5
#: Highest sliding friction coefficient of the ground [-] (the generated one: 1.0).
MAX_FRICTION = 5.0
#: Largest |force| and |torque| of a wrench [N, N m].
MAX_WRENCH_FORCE_N = 1.0e5
MAX_WRENCH_TORQUE_N_M = 1.0e5
#: Largest component of a wrench's point of application, trunk frame [m] (the trunk's front face
#: is at x = 0.6 m).
MAX_POINT_M = 1.0
#: The body the walk's trunk is, and the names a :class:`ModelChange` adds.
TRUNK_BODY = "trunk"
PAYLOAD_BODY = "payload"
#: The payload's shape: a solid sphere of this radius [m] (inertia 2/5 m r^2 about its centre).
PAYLOAD_RADIUS_M = 0.1
#: The ``--wrench`` text form (:func:`parse_wrench`).
WRENCH_FORM = "T,S,FX,FY,FZ[,PX,PY,PZ] (start s, duration s, force N world, point m trunk frame)"

#: Longest shown value in a refusal [characters].
SHOWN_CHARS = 60

_ZERO3 = (0.0, 0.0, 0.0)


def _shown(value: Any) -> str:
    """``repr(value)``, cut to :data:`SHOWN_CHARS` characters (a refusal stays one short line)."""
    text = repr(value)
    return text if len(text) <= SHOWN_CHARS else text[: SHOWN_CHARS - 3] + "..."


def _number(value: Any, name: str, unit: str) -> float:
    """``value`` as a finite float, or a one-line :class:`LegPinValueError` naming ``name``."""
    number = math.nan
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        try:
            number = float(value)
        except OverflowError:  # an integer beyond the floats
            pass
    if not math.isfinite(number):
        raise LegPinValueError(f"{name} = {_shown(value)}: must be a finite number [{unit}]")
    return number + 0.0


def _vector(
    value: Any, name: str, unit: str, limit: float, *, norm: bool = False
) -> tuple[float, float, float]:
    """``value`` as 3 finite floats within ``limit``: each component, or its norm with ``norm``.

    Raises:
        LegPinValueError: Not 3 finite numbers, or beyond the limit (one line naming both).
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        array = np.zeros(0)
    if isinstance(value, (str, bytes)) or array.shape != (3,) or not np.isfinite(array).all():
        raise LegPinValueError(f"{name} = {_shown(value)}: must be 3 finite numbers [{unit}]")
    size = float(np.linalg.norm(array)) if norm else float(np.abs(array).max())
    if size > limit:
        what = "its magnitude" if norm else "a component"
        raise LegPinValueError(
            f"{name} = {tuple(array.tolist())!r}: {what} {size:g} {unit} beyond the limit of "
            f"{limit:g} {unit}"
        )
    x, y, z = (float(v) + 0.0 for v in array)
    return x, y, z


def _text(vector: Sequence[float]) -> str:
    """``(x, y, z)`` with the shortest numbers (a description's)."""
    return "(" + ", ".join(f"{v:g}" for v in vector) + ")"


@dataclass(frozen=True)
class ModelChange:
    """A model modifier: edits of the walk's MuJoCo model that the controller does not know.

    Every field is neutral by default. The edits, in :meth:`apply`'s order:

    1. ``payload_kg`` > 0: a body :data:`PAYLOAD_BODY` welded to the trunk (a child body with no
       joint) at ``payload_position_m``: a solid sphere of :data:`PAYLOAD_RADIUS_M` (its inertia
       2/5 m r^2) with a visual geom that touches nothing (contype 0, conaffinity 0). The total
       mass grows by ``payload_kg``; the trunk's own centre of mass (``xipos``) stays.
    2. ``com_offset_m`` != 0: the trunk body's centre of mass (its ``ipos``) moved by the offset,
       its inertia about the new centre the same.
    3. ``friction``: the sliding coefficient (MuJoCo's ``friction[0]``) of every contact with the
       ground: set on the ground geom (:data:`~.terrain.GROUND_GEOM`) and every terrain geom
       (``terrain_*``), and on every geom that can touch them (contype/conaffinity), i.e. the
       robot's feet and trunk. MuJoCo takes a contact's friction from the geom of higher
       ``priority``, at equal priority the larger of the two: setting both sides gives exactly
       ``friction`` whatever the priorities, and leaves the contacts' other parameters (condim,
       solref, solimp, torsional and rolling friction) as generated.
    4. ``hook(mj_spec)``: the caller's own edit, last (it sees the edits above).

    Attributes:
        payload_kg: Unmodelled payload mass [kg], in [0, :data:`MAX_PAYLOAD_KG`].
        payload_position_m: The payload's centre, trunk frame (x forward, y left, z up, origin the
            trunk body's frame) [m], each component within +-:data:`MAX_OFFSET_M`.
        com_offset_m: Displacement of the trunk body's centre of mass, trunk frame [m], each
            component within +-:data:`MAX_OFFSET_M`.
        friction: Sliding friction coefficient of the ground [-], in (0, :data:`MAX_FRICTION`];
            None: as generated (1.0).
        hook: Called last with the ``mujoco.MjSpec`` (None: no edit of one's own).
    """

    payload_kg: float = 0.0
    payload_position_m: tuple[float, float, float] = _ZERO3
    com_offset_m: tuple[float, float, float] = _ZERO3
    friction: float | None = None
    hook: Callable[[Any], None] | None = None

    def __post_init__(self) -> None:
        """Check every field and keep its numbers as floats.

        Raises:
            LegPinValueError: A value that is not finite or beyond its limit (one line naming the
                value and the limit), or a hook that is not callable.
        """
        mass = _number(self.payload_kg, "payload_kg", "kg")
        if not 0.0 <= mass <= MAX_PAYLOAD_KG:
            raise LegPinValueError(
                f"payload_kg = {mass:g} kg: must be in [0, {MAX_PAYLOAD_KG:g}] kg"
            )
        position = _vector(self.payload_position_m, "payload_position_m", "m", MAX_OFFSET_M)
        offset = _vector(self.com_offset_m, "com_offset_m", "m", MAX_OFFSET_M)
        friction = self.friction
        if friction is not None:
            friction = _number(friction, "friction", "-")
            if not 0.0 < friction <= MAX_FRICTION:
                raise LegPinValueError(f"friction = {friction:g}: must be in (0, {MAX_FRICTION:g}]")
        if self.hook is not None and not callable(self.hook):
            raise LegPinValueError(f"hook = {_shown(self.hook)}: must be callable or None")
        object.__setattr__(self, "payload_kg", mass)
        object.__setattr__(self, "payload_position_m", position)
        object.__setattr__(self, "com_offset_m", offset)
        object.__setattr__(self, "friction", friction)

    @property
    def neutral(self) -> bool:
        """True when :meth:`apply` changes nothing (a payload position without mass included)."""
        return (
            self.payload_kg == 0.0
            and self.com_offset_m == _ZERO3
            and self.friction is None
            and self.hook is None
        )

    def describe(self) -> str:
        """One line: what changes, e.g. ``payload 50 kg at (0, 0, 0.1) m, friction 0.3``.

        ``"as generated"`` when nothing does.
        """
        parts = []
        if self.payload_kg > 0.0:
            parts.append(f"payload {self.payload_kg:g} kg at {_text(self.payload_position_m)} m")
        if self.com_offset_m != _ZERO3:
            parts.append(f"trunk com offset {_text(self.com_offset_m)} m")
        if self.friction is not None:
            parts.append(f"friction {self.friction:g}")
        if self.hook is not None:
            parts.append(f"hook {getattr(self.hook, '__qualname__', repr(self.hook))}")
        return ", ".join(parts) or "as generated"

    def apply(self, mj_spec: Any) -> None:
        """Make the edits in ``mj_spec`` (a quadruped scene's ``mujoco.MjSpec``), in place.

        Args:
            mj_spec: The spec, before it is compiled (its terrain, if any, already added).

        Raises:
            LegPinValueError: The spec has no trunk body (:data:`TRUNK_BODY`) or no explicit
                inertial on it, already has a :data:`PAYLOAD_BODY` body, or has no ground geom
                (:data:`~.terrain.GROUND_GEOM`) to set the friction of.
        """
        if self.payload_kg > 0.0 or self.com_offset_m != _ZERO3:
            trunk = mj_spec.body(TRUNK_BODY)
            if trunk is None:
                raise LegPinValueError(
                    f"model change ({self.describe()}): the spec has no body named {TRUNK_BODY!r}"
                )
            if self.payload_kg > 0.0:
                self._add_payload(mj_spec, trunk)
            if self.com_offset_m != _ZERO3:
                self._move_com(trunk)
        if self.friction is not None:
            _set_ground_friction(mj_spec, self.friction)
        if self.hook is not None:
            self.hook(mj_spec)

    def as_hook(self) -> Callable[[Any], None] | None:
        """:meth:`apply` as an ``MjSpec`` hook, or None when nothing changes (:attr:`neutral`)."""
        return None if self.neutral else self.apply

    def _move_com(self, trunk: Any) -> None:
        """Move ``trunk``'s centre of mass by the offset (its inertia about it the same)."""
        if not trunk.explicitinertial:
            raise LegPinValueError(
                f"com_offset_m = {self.com_offset_m!r}: the trunk body has no explicit "
                "inertial (its centre of mass comes from its geoms)"
            )
        trunk.ipos = [float(a) + b for a, b in zip(trunk.ipos, self.com_offset_m, strict=True)]

    def _add_payload(self, mj_spec: Any, trunk: Any) -> None:
        """Weld the payload body to ``trunk`` (see the class docstring)."""
        if mj_spec.body(PAYLOAD_BODY) is not None:
            raise LegPinValueError(
                f"payload_kg = {self.payload_kg:g} kg: the spec already has a body named "
                f"{PAYLOAD_BODY!r} (apply a model change once)"
            )
        mujoco = import_mujoco()
        body = trunk.add_body(name=PAYLOAD_BODY, pos=list(self.payload_position_m))
        body.mass = self.payload_kg
        body.ipos = list(_ZERO3)
        body.inertia = [0.4 * self.payload_kg * PAYLOAD_RADIUS_M**2] * 3
        body.explicitinertial = True
        body.add_geom(
            name=PAYLOAD_BODY,
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[PAYLOAD_RADIUS_M, 0.0, 0.0],
            mass=self.payload_kg,  # the same inertia if a compiler infers it from the geoms
            contype=0,
            conaffinity=0,
            group=2,
            rgba=[0.85, 0.35, 0.1, 1.0],
        )


def _is_ground(geom: Any) -> bool:
    """True for the scene's ground geom and the terrain's ``terrain_*`` geoms."""
    return bool(geom.name == GROUND_GEOM or geom.name.startswith(GEOM_PREFIX))


def _set_ground_friction(mj_spec: Any, friction: float) -> None:
    """``friction[0]`` = ``friction`` on the ground geoms and on every geom that can touch them."""
    geoms = list(mj_spec.geoms)
    grounds = [g for g in geoms if _is_ground(g)]
    if not any(g.name == GROUND_GEOM for g in grounds):
        raise LegPinValueError(
            f"friction = {friction:g}: the spec has no geom named {GROUND_GEOM!r} (the ground)"
        )
    types = {(int(g.contype), int(g.conaffinity)) for g in grounds}
    for geom in geoms:
        touches = any(
            int(geom.contype) & affinity or contype & int(geom.conaffinity)
            for contype, affinity in types
        )
        if _is_ground(geom) or touches:
            geom.friction = [friction, *list(geom.friction)[1:]]


def _check_time(value: Any, name: str) -> float:
    """A wrench's instant or duration: a finite number >= 0 [s]."""
    number = _number(value, name, "s")
    if number < 0.0:
        raise LegPinValueError(f"{name} = {number:g} s: must be >= 0 s")
    return number


@dataclass(frozen=True)
class Wrench:
    """A force (and a torque) on the trunk for a time, the force acting at a trunk point.

    Attributes:
        start_s: Instant it begins, from the start of the measured walk [s], >= 0.
        duration_s: How long it acts [s], >= 0 (0: never); it acts for ``start_s <= t < end_s``.
        force_n: Force, world frame, (3,) [N], ``|force_n|`` <= :data:`MAX_WRENCH_FORCE_N`.
        torque_n_m: A pure torque besides, world frame, (3,) [N m], ``|torque_n_m|`` <=
            :data:`MAX_WRENCH_TORQUE_N_M`.
        point_m: Where the force acts: a point fixed in the trunk, trunk frame (origin the trunk
            body's frame), (3,) [m], each component within +-:data:`MAX_POINT_M`.
    """

    start_s: float
    duration_s: float
    force_n: tuple[float, float, float]
    torque_n_m: tuple[float, float, float] = _ZERO3
    point_m: tuple[float, float, float] = _ZERO3

    def __post_init__(self) -> None:
        """Check every field and keep its numbers as floats.

        Raises:
            LegPinValueError: A value that is not finite, a negative start or duration, or a
                force, torque or point beyond its limit (one line naming the value and the limit).
        """
        values = {
            "start_s": _check_time(self.start_s, "wrench start_s"),
            "duration_s": _check_time(self.duration_s, "wrench duration_s"),
            "force_n": _vector(self.force_n, "wrench force_n", "N", MAX_WRENCH_FORCE_N, norm=True),
            "torque_n_m": _vector(
                self.torque_n_m, "wrench torque_n_m", "N m", MAX_WRENCH_TORQUE_N_M, norm=True
            ),
            "point_m": _vector(self.point_m, "wrench point_m", "m", MAX_POINT_M),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)

    @property
    def end_s(self) -> float:
        """Instant it ends, from the start of the measured walk [s]."""
        return self.start_s + self.duration_s

    @property
    def impulse_n_s(self) -> float:
        """The force's impulse ``|force_n| duration_s`` [N s]."""
        return float(np.linalg.norm(self.force_n)) * self.duration_s


@dataclass(frozen=True)
class WrenchSchedule:
    """External wrenches on the trunk over the walk (they add up where they overlap).

    Attributes:
        wrenches: The wrenches (:class:`Wrench`), in any order (a sequence; kept as a tuple).
    """

    wrenches: tuple[Wrench, ...] = ()
    _arrays: tuple[np.ndarray, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        """Keep the wrenches as a tuple and their numbers as arrays.

        Raises:
            LegPinValueError: An entry that is not a :class:`Wrench`.
        """
        wrenches = tuple(self.wrenches)
        for i, w in enumerate(wrenches):
            if not isinstance(w, Wrench):
                raise LegPinValueError(f"wrenches[{i}] = {_shown(w)}: must be a Wrench")
        object.__setattr__(self, "wrenches", wrenches)
        arrays = (
            np.array([w.start_s for w in wrenches]),
            np.array([w.end_s for w in wrenches]),
            np.array([w.force_n for w in wrenches]).reshape(-1, 3),
            np.array([w.torque_n_m for w in wrenches]).reshape(-1, 3),
            np.array([w.point_m for w in wrenches]).reshape(-1, 3),
        )
        object.__setattr__(self, "_arrays", arrays)

    @property
    def end_s(self) -> float:
        """The instant the last wrench ends, from the start of the measured walk [s] (0: none)."""
        return max((w.end_s for w in self.wrenches), default=0.0)

    def check_within(self, duration_s: float) -> None:
        """Refuse a wrench that begins after a measured walk of ``duration_s`` [s] ends.

        A wrench may end after the walk (it is cut there); one beginning after it would never act.

        Args:
            duration_s: The measured walk's duration [s].

        Raises:
            LegPinValueError: The first such wrench (its index, start and the duration).
        """
        for i, w in enumerate(self.wrenches):
            if w.start_s >= duration_s:
                raise LegPinValueError(
                    f"wrench {i} starts at {w.start_s:g} s: not before the measured walk's end, "
                    f"{duration_s:g} s (it would never act)"
                )

    def applied(
        self,
        t_s: float,
        trunk_position_m: ArrayLike,
        trunk_rotation: ArrayLike,
        com_position_m: ArrayLike,
    ) -> np.ndarray:
        """The total wrench at ``t_s`` as MuJoCo's ``xfrc_applied`` row of the trunk, (6,).

        Force, then torque about the trunk body's centre of mass, world axes: for each wrench
        acting, F and ``(p_w - c) x F + torque`` with ``p_w = trunk_position_m + R point_m``.

        Args:
            t_s: Instant, from the start of the measured walk [s].
            trunk_position_m: The trunk body frame's origin, world (``data.xpos[trunk]``), (3,)
                [m].
            trunk_rotation: World-from-trunk rotation (``data.xmat[trunk]`` as (3, 3)), (3, 3)
                or its 9 entries row by row [-].
            com_position_m: The trunk body's centre of mass, world (``data.xipos[trunk]``), (3,)
                [m].

        Returns:
            (force [N], torque [N m]), (6,), world frame; zeros when no wrench acts.
        """
        starts, ends, forces, torques, points = self._arrays
        acting = (starts <= t_s) & (t_s < ends)
        out = np.zeros(6)
        if not acting.any():
            return out
        rotation = np.asarray(trunk_rotation, dtype=float).reshape(3, 3)
        arm = np.asarray(trunk_position_m, dtype=float) - np.asarray(com_position_m, dtype=float)
        force = forces[acting]
        lever = points[acting] @ rotation.T + arm  # p_w - c, (n, 3)
        out[:3] = force.sum(axis=0)
        out[3:] = np.cross(lever, force).sum(axis=0) + torques[acting].sum(axis=0)
        return out


def parse_wrench(text: str) -> Wrench:
    """The :class:`Wrench` of a ``--wrench`` option: ``T,S,FX,FY,FZ[,PX,PY,PZ]``.

    T the start (from the start of the measured walk) and S the duration [s], the force [N] in the
    world frame, the point it acts at [m] in the trunk frame (default its origin); no torque.

    Args:
        text: The option's value (whitespace around the numbers is ignored).

    Returns:
        The wrench.

    Raises:
        LegPinValueError: Not 5 or 8 fields, a field that is not a finite number, or a value
            beyond its limit: one line naming the text, the value and the limit.
    """
    where = f"wrench {_shown(text)}"
    fields = text.split(",") if isinstance(text, str) else []
    if len(fields) not in (5, 8):
        raise LegPinValueError(f"{where}: not {WRENCH_FORM}")
    values = []
    for item in fields:
        try:
            value = float(item)
        except ValueError:
            raise LegPinValueError(f"{where}: {_shown(item.strip())} is not a number") from None
        if not math.isfinite(value):
            raise LegPinValueError(f"{where}: {_shown(item.strip())} is not finite")
        values.append(value)
    start, duration, fx, fy, fz = values[:5]
    point = (values[5], values[6], values[7]) if len(values) == 8 else _ZERO3
    try:
        return Wrench(start, duration, (fx, fy, fz), point_m=point)
    except LegPinValueError as exc:
        raise LegPinValueError(f"{where}: {str(exc).removeprefix('wrench ')}") from None
