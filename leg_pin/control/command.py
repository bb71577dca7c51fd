"""A piecewise-constant velocity command for the trunk: forward, left and yaw rate over time.

A :class:`VelocityCommand` is a list of segments (T, VX, VY, WZ): from T seconds after the start
of the measured walk until the next segment's T, the trunk is commanded to move at VX forward and
VY to its left [m/s] (trunk frame, horizontal) while turning at WZ [rad/s] (positive
counter-clockwise seen from above). The first segment starts at T = 0; the instants increase
strictly; the last segment holds for ever. Text form (:func:`parse_command`, ``str()`` gives the
canonical one back): ``"T:VX:VY:WZ;T:VX:VY:WZ;..."``, e.g. ``"0:0.5:0:0.25"`` (a circle of 2 m
radius at 0.5 m/s) or ``"0:0:0:0;2:0.3:0:0;8:0:0:0"`` (stand, walk, stop).

The limits on the speeds are the caller's (what its gait table allows): :func:`parse_command` and
:meth:`VelocityCommand.check_limits` take them.
"""

from __future__ import annotations

import math
import re
from bisect import bisect_right
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ..errors import LegPinValueError

#: The command's text form, as a refusal names it.
FORM = "T:VX:VY:WZ;T:VX:VY:WZ;... (seconds, m/s, m/s, rad/s)"

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
_FIELDS = ("T", "VX", "VY", "WZ")


def _format(value: float) -> str:
    """The shortest text that reads back as ``value`` (``2`` for 2.0)."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


class CommandSegment(NamedTuple):
    """One segment of a :class:`VelocityCommand`.

    Attributes:
        start_s: Its start T, from the start of the measured walk [s].
        vx_m_s: Forward speed VX, trunk frame [m/s].
        vy_m_s: Speed to the left VY, trunk frame [m/s].
        wz_rad_s: Yaw rate WZ, positive counter-clockwise [rad/s].
    """

    start_s: float
    vx_m_s: float
    vy_m_s: float
    wz_rad_s: float

    def __str__(self) -> str:
        """The segment's canonical text ``T:VX:VY:WZ``."""
        return ":".join(_format(v) for v in self)


def _limit_problem(
    segment: CommandSegment, max_speed_m_s: float, max_lateral_m_s: float, max_yaw_rate_rad_s: float
) -> str | None:
    """What of a segment breaks a limit (the refusal's text after the segment), or None."""
    checks = (
        ("forward speed |VX|", segment.vx_m_s, max_speed_m_s, "m/s"),
        ("lateral speed |VY|", segment.vy_m_s, max_lateral_m_s, "m/s"),
        ("yaw rate |WZ|", segment.wz_rad_s, max_yaw_rate_rad_s, "rad/s"),
    )
    for what, value, limit, unit in checks:
        if abs(value) > limit:
            return (
                f"{what} = {_format(abs(value))} {unit} beyond the limit of {_format(limit)} {unit}"
            )
    return None


def _check_limits(max_speed_m_s: float, max_lateral_m_s: float, max_yaw_rate_rad_s: float) -> None:
    """Refuse limits that are not finite numbers >= 0 (the caller's mistake)."""
    limits = {
        "max_speed_m_s": max_speed_m_s,
        "max_lateral_m_s": max_lateral_m_s,
        "max_yaw_rate_rad_s": max_yaw_rate_rad_s,
    }
    for name, value in limits.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
            raise LegPinValueError(
                f"velocity command limit {name} = {value!r}: must be a finite number >= 0"
            )


@dataclass(frozen=True)
class VelocityCommand:
    """A piecewise-constant trunk velocity command (the module's docstring gives its meaning).

    Build one with :func:`parse_command`, :meth:`constant`, or from its segments.

    Attributes:
        segments: The segments in time order, each (start T [s], VX [m/s], VY [m/s], WZ [rad/s]):
            the first starts at 0 s, the starts increase strictly, every value finite.

    Raises:
        LegPinValueError: No segment, a segment that is not four finite numbers, a first start
            other than 0 s, or starts that do not increase strictly (one line naming the segment).
    """

    segments: tuple[CommandSegment, ...]
    _starts: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _values: tuple[tuple[float, float, float], ...] = field(init=False, repr=False, compare=False)
    _origins: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        """Check the segments, keep them as :class:`CommandSegment` and tabulate the path."""
        segments: list[CommandSegment] = []
        for k, raw in enumerate(tuple(self.segments)):
            try:
                segment = CommandSegment(*(float(v) + 0.0 for v in raw))
            except (TypeError, ValueError):
                raise LegPinValueError(
                    f"velocity command segment {k} = {raw!r}: expected four numbers T, VX, VY, WZ"
                ) from None
            problem = _order_problem(segment, segments[-1] if segments else None)
            if problem is not None:
                raise LegPinValueError(f"velocity command segment {str(segment)!r}: {problem}")
            segments.append(segment)
        if not segments:
            raise LegPinValueError(f"velocity command: no segment ({FORM})")
        object.__setattr__(self, "segments", tuple(segments))
        object.__setattr__(self, "_starts", tuple(s.start_s for s in segments))
        object.__setattr__(self, "_values", tuple(tuple(s[1:]) for s in segments))
        object.__setattr__(self, "_origins", _segment_origins(segments))

    @classmethod
    def constant(cls, vx_m_s: float, vy_m_s: float = 0.0, wz_rad_s: float = 0.0) -> VelocityCommand:
        """One segment from 0 s on.

        Args:
            vx_m_s: Forward speed, trunk frame [m/s].
            vy_m_s: Speed to the left, trunk frame [m/s].
            wz_rad_s: Yaw rate, positive counter-clockwise [rad/s].
        """
        return cls((CommandSegment(0.0, vx_m_s, vy_m_s, wz_rad_s),))

    def __str__(self) -> str:
        """The canonical text ``T:VX:VY:WZ;...``: :func:`parse_command` reads it back equal."""
        return ";".join(str(s) for s in self.segments)

    @property
    def changes_s(self) -> tuple[float, ...]:
        """The instants the command changes, i.e. every segment's start, 0 s first [s]."""
        return self._starts

    @property
    def max_speed_m_s(self) -> float:
        """The largest commanded horizontal speed |(VX, VY)| over the segments [m/s]."""
        return max(math.hypot(s.vx_m_s, s.vy_m_s) for s in self.segments)

    def at(self, t_s: float) -> tuple[float, float, float]:
        """The command at an instant (a bisection over the starts: cheap at 1 kHz).

        Args:
            t_s: Time from the start of the measured walk [s]; before 0 s, the first segment.

        Returns:
            (VX [m/s], VY [m/s], WZ [rad/s]) of the segment holding at ``t_s`` (a segment holds
            from its start, included, to the next one's, excluded).
        """
        k = bisect_right(self._starts, t_s) - 1
        return self._values[k if k > 0 else 0]

    def check_limits(
        self, *, max_speed_m_s: float, max_lateral_m_s: float, max_yaw_rate_rad_s: float
    ) -> VelocityCommand:
        """Refuse a segment beyond the caller's limits.

        Args:
            max_speed_m_s: Largest |VX| allowed [m/s].
            max_lateral_m_s: Largest |VY| allowed [m/s].
            max_yaw_rate_rad_s: Largest |WZ| allowed [rad/s].

        Returns:
            This command, unchanged.

        Raises:
            LegPinValueError: A limit that is not a finite number >= 0, or the first segment
                beyond one (one line naming the segment, the value and the limit).
        """
        _check_limits(max_speed_m_s, max_lateral_m_s, max_yaw_rate_rad_s)
        for segment in self.segments:
            problem = _limit_problem(segment, max_speed_m_s, max_lateral_m_s, max_yaw_rate_rad_s)
            if problem is not None:
                raise LegPinValueError(f"velocity command segment {str(segment)!r}: {problem}")
        return self

    def heading_and_position(
        self, t_s: ArrayLike, start_heading_rad: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """The commanded path: the trunk's yaw and its displacement in the world at instants.

        The trunk-frame velocity integrated exactly with the commanded yaw: over a segment of
        yaw rate w and velocity v (trunk frame), from yaw psi, after tau seconds the yaw is
        psi + w tau and the displacement tau sinc(w tau / 2) R(psi + w tau / 2) v (an arc; a
        straight line for w = 0), R the rotation about z.

        Args:
            t_s: Instants from the start of the measured walk [s], any shape (before 0 s: the
                start).
            start_heading_rad: The trunk's yaw at 0 s, world frame [rad].

        Returns:
            (yaw [rad], shape of ``t_s``; displacement from the start (x, y) [m], world axes,
            shape of ``t_s`` + (2,)).
        """
        t = np.maximum(np.asarray(t_s, dtype=float), 0.0)
        k = np.searchsorted(np.asarray(self._starts), t, side="right") - 1
        origin = self._origins[k]  # (yaw, x, y) at each segment's start, start yaw 0
        values = np.asarray(self._values)[k]
        tau = t - np.asarray(self._starts)[k]
        yaw, offset = _arc(origin[..., 0], values, tau)
        heading = np.asarray(start_heading_rad + yaw)
        c, s = math.cos(start_heading_rad), math.sin(start_heading_rad)
        x, y = origin[..., 1] + offset[..., 0], origin[..., 2] + offset[..., 1]
        return heading, np.stack((c * x - s * y, s * x + c * y), axis=-1)


def _order_problem(segment: CommandSegment, previous: CommandSegment | None) -> str | None:
    """What breaks the segments' form (finite values, first start 0, starts increasing)."""
    for name, value in zip(_FIELDS, segment, strict=True):
        if not math.isfinite(value):
            return f"{name} = {value!r} is not finite"
    if previous is None and segment.start_s != 0.0:
        return f"the first segment must start at T = 0 s, not {_format(segment.start_s)} s"
    if previous is not None and not segment.start_s > previous.start_s:
        return (
            f"T = {_format(segment.start_s)} s does not come after the previous segment's "
            f"{_format(previous.start_s)} s (the starts must increase strictly)"
        )
    return None


def _arc(
    yaw_rad: np.ndarray, values: np.ndarray, tau_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The yaw and the world displacement after ``tau_s`` of constant (VX, VY, WZ), from a yaw.

    Args:
        yaw_rad: The yaw at the segment's start [rad], shape S.
        values: (VX [m/s], VY [m/s], WZ [rad/s]), shape S + (3,).
        tau_s: Time into the segment [s], shape S.

    Returns:
        (the yaw at the end [rad], S; the displacement (x, y) [m], S + (2,)).
    """
    vx, vy, wz = values[..., 0], values[..., 1], values[..., 2]
    half = 0.5 * wz * tau_s
    middle = yaw_rad + half
    length = tau_s * np.sinc(half / np.pi)  # the chord of the arc per unit speed: numpy's sinc
    c, s = np.cos(middle), np.sin(middle)  # is sin(pi x) / (pi x)
    return yaw_rad + wz * tau_s, np.stack(
        (length * (c * vx - s * vy), length * (s * vx + c * vy)), axis=-1
    )


def _segment_origins(segments: list[CommandSegment]) -> np.ndarray:
    """(yaw [rad], x [m], y [m]) at each segment's start, from yaw 0 at the origin, (N, 3)."""
    origins = np.zeros((len(segments), 3))
    for k in range(1, len(segments)):
        previous = segments[k - 1]
        tau = np.asarray(segments[k].start_s - previous.start_s)
        yaw, offset = _arc(np.asarray(origins[k - 1, 0]), np.asarray(previous[1:]), tau)
        origins[k] = (yaw, origins[k - 1, 1] + offset[0], origins[k - 1, 2] + offset[1])
    origins.setflags(write=False)
    return origins


def _number(text: str, name: str, where: str) -> float:
    """A field of a segment as a number (``name`` names it, ``where`` the segment)."""
    text = text.strip()
    if _NUMBER.fullmatch(text) is None:
        try:
            value = float(text)
        except ValueError:
            raise LegPinValueError(f"{where}: {name} {text!r} is not a number ({FORM})") from None
        raise LegPinValueError(f"{where}: {name} = {value!r} is not finite")
    return float(text)


def parse_command(
    text: str, *, max_speed_m_s: float, max_lateral_m_s: float, max_yaw_rate_rad_s: float
) -> VelocityCommand:
    """The velocity command of a text ``"T:VX:VY:WZ;T:VX:VY:WZ;..."``.

    Whitespace around the segments and their numbers is ignored, and a trailing ``;`` allowed.

    Args:
        text: The command, e.g. ``"0:0:0:0;2:0.5:0:0.25"``.
        max_speed_m_s: Largest |VX| allowed [m/s] (the caller's gait table).
        max_lateral_m_s: Largest |VY| allowed [m/s].
        max_yaw_rate_rad_s: Largest |WZ| allowed [rad/s].

    Returns:
        The :class:`VelocityCommand`; ``str()`` of it is the canonical text.

    Raises:
        LegPinValueError: One line naming the segment's text and the rule or limit it breaks: no
            segment, an empty one, not four numbers, a value that is not finite, a first T other
            than 0, a T not after the previous one, or |VX|, |VY|, |WZ| beyond its limit (a limit
            that is not a finite number >= 0 is refused too).
    """
    _check_limits(max_speed_m_s, max_lateral_m_s, max_yaw_rate_rad_s)
    items = [item.strip() for item in text.split(";")]
    if len(items) > 1 and not items[-1]:
        items.pop()  # a trailing ';'
    if items == [""]:
        raise LegPinValueError(f"velocity command {text!r}: no segment ({FORM})")
    segments: list[CommandSegment] = []
    for k, item in enumerate(items):
        if not item:
            raise LegPinValueError(f"velocity command {text!r}: segment {k + 1} is empty ({FORM})")
        where = f"velocity command segment {item!r}"
        fields = item.split(":")
        if len(fields) != 4:
            raise LegPinValueError(f"{where}: expected T:VX:VY:WZ (four numbers)")
        segment = CommandSegment(
            *(_number(f, n, where) + 0.0 for f, n in zip(fields, _FIELDS, strict=True))
        )
        problem = _order_problem(segment, segments[-1] if segments else None) or _limit_problem(
            segment, max_speed_m_s, max_lateral_m_s, max_yaw_rate_rad_s
        )
        if problem is not None:
            raise LegPinValueError(f"{where}: {problem}")
        segments.append(segment)
    return VelocityCommand(tuple(segments))
