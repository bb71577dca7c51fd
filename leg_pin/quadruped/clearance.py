"""Geometric interference check of the quadruped: legs against the trunk box and against each other.

The check is deliberately simple and conservative only in what it documents:

Parts. Every leg is reduced to the centre lines of its links, segments between mechanism points
(:data:`LEG_PARTS`, hip frame of the single leg, mirrored for the right legs, then placed at the
leg's hip in the trunk frame): the leg frame (M-C, C-B, M-K), the cranks (O-A, O-F; O-D, O-E), the
three cylinders (A-B, C-D, K-N), the pantograph rods (F-J, E-H, H-I, J-I) and the foot guide
(G-I). The hip mount that carries the swing cylinder's base N (N down to the hip-axis height, then
along X to the hip) is part of the body: it is checked against the other legs, not against the
trunk. Link thickness is not modelled except through ``link_radius_m``.

Legs against the trunk. The trunk is the box of ``trunk_size`` centred on the trunk origin. A part
interferes when its centre line enters the box deeper than ``TRUNK_TOLERANCE_M - link_radius_m``:
the depth of a point is its distance to the nearest face, measured inward (negative outside), and
the deepest point of a segment is found exactly (the depth along a segment is the minimum of six
linear functions; its maximum is at an end or where two of them cross). With the default
``link_radius_m = 0`` a part may touch a face but not enter the box. Note that the packaged hips
sit on the trunk's side faces (hip y = half the trunk width), so every leg plane lies in a side
face: any positive link radius reports contact there.

Legs against each other. Two parts of different legs interfere when their centre lines come
closer than ``2 link_radius_m + min_gap_m`` (exact segment-segment distance). The default gap,
:data:`LEG_GAP_M` = 0.056 m, is twice the largest link radius drawn in the URDF visuals (the
cylinder barrels, 0.028 m): barrels of two legs would touch at that distance.

Where. By default at the nominal stance, every foot at (0, 0, -height) in its hip frame;
:func:`leg_clearance` accepts any foot points (N, 3) per leg, e.g. the samples of a trot.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ClearanceError, WorkspaceError
from ..model.description import ROOT_LINK
from ..model.kinematics import inverse_kinematics
from ..model.quadruped_description import LEG_NAMES, MIRROR_Y, QuadrupedParameters, is_mirrored

#: Link centre lines of one leg: part name -> segments between mechanism points.
LEG_PARTS: dict[str, tuple[tuple[str, str], ...]] = {
    "leg_frame": (("M", "C"), ("C", "B"), ("M", "K")),
    "crank_aof": (("O", "A"), ("O", "F")),
    "crank_ode": (("O", "D"), ("O", "E")),
    "cylinder_upper": (("A", "B"),),
    "cylinder_lower": (("C", "D"),),
    "cylinder_swing": (("K", "N"),),
    "rod_fgj": (("F", "J"),),
    "rod_egh": (("E", "H"),),
    "rod_hi": (("H", "I"),),
    "rod_ji": (("J", "I"),),
    "foot_guide": (("G", "I"),),
}
#: Name of the body-fixed bracket carrying N (checked against other legs only).
HIP_MOUNT = ROOT_LINK  # the part name is the URDF link name
#: Round-off allowance on the trunk depth: a centre line lying in a face is not inside [m].
TRUNK_TOLERANCE_M = 1e-9
#: Default smallest allowed distance between the centre lines of two legs' links [m].
LEG_GAP_M = 0.056
#: Most collisions listed in an error message.
MAX_LISTED = 2


@dataclass(frozen=True)
class Interference:
    """One interfering pair of parts.

    Attributes:
        leg: Leg of the first part.
        part: The first part (a key of :data:`LEG_PARTS` or :data:`HIP_MOUNT`).
        other: "trunk", or "<leg> <part>" of the second part.
        amount_m: For the trunk, the depth of the part's centre line inside the box plus the link
            radius; for two legs, the distance between their centre lines [m].
        sample: Index of the foot-point sample where it is worst.
    """

    leg: str
    part: str
    other: str
    amount_m: float
    sample: int

    def describe(self) -> str:
        """One line naming the leg, the part and the penetration or gap [m]."""
        if self.other == "trunk":
            return f"{self.leg} {self.part} enters the trunk by {self.amount_m:.4f} m"
        return f"{self.leg} {self.part} and {self.other} are {self.amount_m:.4f} m apart"


@dataclass(frozen=True)
class ClearanceReport:
    """Result of :func:`leg_clearance`.

    Attributes:
        trunk_depth_m: Leg -> part -> deepest point of its centre line in the trunk box over the
            samples, plus the link radius [m] (> TRUNK_TOLERANCE_M: interference; <= 0: clear).
        leg_distance_m: (leg, leg) -> (smallest centre-line distance over the samples [m], part
            of the first leg, part of the second leg), for every pair of legs.
        link_radius_m: Link radius used [m].
        min_gap_m: Gap required between two legs' links beyond twice the radius [m].
        interferences: Every interfering pair, worst first within each kind.
    """

    trunk_depth_m: dict[str, dict[str, float]]
    leg_distance_m: dict[tuple[str, str], tuple[float, str, str]]
    link_radius_m: float
    min_gap_m: float
    interferences: tuple[Interference, ...]

    @property
    def clear(self) -> bool:
        """No interference."""
        return not self.interferences

    @property
    def max_trunk_depth_m(self) -> float:
        """Deepest any leg part gets into the trunk (plus the link radius) [m]."""
        return max(d for parts in self.trunk_depth_m.values() for d in parts.values())

    @property
    def min_leg_distance_m(self) -> float:
        """Smallest centre-line distance between parts of two different legs [m]."""
        return min(d for d, _, _ in self.leg_distance_m.values())


def _finite_nonnegative(value, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ClearanceError(f"{what} must be a number, got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and value >= 0.0):
        raise ClearanceError(f"{what} = {value!r} must be a finite number >= 0 m")
    return value


def box_depth(p0: np.ndarray, p1: np.ndarray, half_size: np.ndarray) -> np.ndarray:
    """Largest inward depth of segments p0-p1 in the box |x_i| <= half_size_i.

    depth(x) = min_i (half_i - |x_i|), positive inside, zero on a face, negative outside (there it
    is minus the distance to the nearest face plane, not the Euclidean distance to the box).

    Args:
        p0: Segment starts, (..., 3) [m], box frame.
        p1: Segment ends, (..., 3) [m].
        half_size: Half sizes of the box, (3,) [m].

    Returns:
        Depth of the deepest point of each segment, (...) [m].
    """
    d = p1 - p0
    # The six face functions f_k(s) = a_k + b_k s along x(s) = p0 + s d, s in [0, 1].
    a = np.concatenate([half_size - p0, half_size + p0], axis=-1)
    b = np.concatenate([-d, d], axis=-1)
    cands = [np.zeros(a.shape[:-1]), np.ones(a.shape[:-1])]
    with np.errstate(divide="ignore", invalid="ignore"):
        for j, k in itertools.combinations(range(6), 2):
            s = (a[..., j] - a[..., k]) / (b[..., k] - b[..., j])
            cands.append(np.where(np.isfinite(s), np.clip(s, 0.0, 1.0), 0.0))
    s = np.stack(cands, axis=-1)  # (..., 17)
    values = a[..., None, :] + s[..., :, None] * b[..., None, :]  # (..., 17, 6)
    return values.min(axis=-1).max(axis=-1)


def segment_distance(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Smallest distance between segments p0-p1 and q0-q1 (broadcast over leading dimensions).

    Closest points by the clamped parametric method (parallel and degenerate segments included).

    Args:
        p0: First segments' start points, (..., 3) [m].
        p1: First segments' end points, (..., 3) [m].
        q0: Second segments' start points, (..., 3) [m].
        q1: Second segments' end points, (..., 3) [m].

    Returns:
        Distances, (...) [m].
    """
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("...i,...i->...", d1, d1)
    e = np.einsum("...i,...i->...", d2, d2)
    f = np.einsum("...i,...i->...", d2, r)
    c = np.einsum("...i,...i->...", d1, r)
    b = np.einsum("...i,...i->...", d1, d2)
    tiny = 1e-18
    denom = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(
            denom > tiny * np.maximum(a * e, tiny), np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0
        )
        s = np.where(a > tiny, s, 0.0)
        t = np.where(e > tiny, (b * s + f) / e, 0.0)
        # t outside [0, 1]: clamp it and recompute s for the clamped t
        t_clamped = np.clip(t, 0.0, 1.0)
        s = np.where(
            (t != t_clamped) & (a > tiny),
            np.clip((b * t_clamped - c) / np.where(a > tiny, a, 1.0), 0.0, 1.0),
            s,
        )
        t = t_clamped
    gap = (p0 + s[..., None] * d1) - (q0 + t[..., None] * d2)
    return np.sqrt(np.einsum("...i,...i->...", gap, gap))


def leg_segments(
    params: QuadrupedParameters, leg: str, foot_hip_m: np.ndarray
) -> dict[str, np.ndarray]:
    """Centre-line segments of one leg's parts in the trunk frame.

    Args:
        params: Quadruped parameters.
        leg: Leg name.
        foot_hip_m: Foot points in the leg's hip frame, (N, 3) [m].

    Returns:
        Part name -> (N, S, 2, 3) segment ends [m] (S segments of the part), including
        :data:`HIP_MOUNT`.

    Raises:
        WorkspaceError: A foot point the leg cannot reach (naming the leg).
    """
    mirror = MIRROR_Y if is_mirrored(leg) else np.eye(3)
    foot = np.atleast_2d(np.asarray(foot_hip_m, dtype=float))
    try:
        pose = inverse_kinematics(foot @ mirror, params.leg)
    except WorkspaceError as exc:
        raise WorkspaceError(f"{leg} leg: {exc}") from exc
    hip = params.hip_position(leg)
    pts = {name: p @ mirror + hip for name, p in pose.points.items()}
    n = foot.shape[0]
    g = params.leg.geometry
    mount_low = np.array([g.x_m, g.l10, 0.0]) @ mirror + hip
    mount_hip = np.array([0.0, g.l10, 0.0]) @ mirror + hip
    out = {
        part: np.stack([np.stack([pts[a], pts[b]], axis=1) for a, b in segs], axis=1)
        for part, segs in LEG_PARTS.items()
    }
    low, to_hip = np.tile(mount_low, (n, 1)), np.tile(mount_hip, (n, 1))
    out[HIP_MOUNT] = np.stack(
        [np.stack([pts["N"], low], axis=1), np.stack([low, to_hip], axis=1)], axis=1
    )
    return out


def _trunk_interference(
    segments: dict[str, dict[str, np.ndarray]], half: np.ndarray, radius: float
) -> tuple[dict[str, dict[str, float]], list[Interference]]:
    """Deepest point in the trunk box of every leg part (HIP_MOUNT excluded), and its interferences.

    Args:
        segments: Leg -> :func:`leg_segments` of that leg.
        half: Half sizes of the trunk box, (3,) [m].
        radius: Link radius added to every depth [m].

    Returns:
        (leg -> part -> depth plus radius [m], the parts deeper than :data:`TRUNK_TOLERANCE_M`).
    """
    found: list[Interference] = []
    trunk_depth: dict[str, dict[str, float]] = {}
    for leg in LEG_NAMES:
        trunk_depth[leg] = {}
        for part, seg in segments[leg].items():
            if part == HIP_MOUNT:
                continue
            depth = box_depth(seg[..., 0, :], seg[..., 1, :], half).max(axis=1) + radius  # (N,)
            worst = int(np.argmax(depth))
            trunk_depth[leg][part] = float(depth[worst])
            if depth[worst] > TRUNK_TOLERANCE_M:
                found.append(Interference(leg, part, "trunk", float(depth[worst]), worst))
    return trunk_depth, found


def _leg_interference(
    segments: dict[str, dict[str, np.ndarray]], limit: float
) -> tuple[dict[tuple[str, str], tuple[float, str, str]], list[Interference]]:
    """Closest parts of every pair of legs, and the pairs of parts closer than ``limit``.

    Args:
        segments: Leg -> :func:`leg_segments` of that leg.
        limit: Smallest allowed centre-line distance between two legs' parts [m].

    Returns:
        ((leg, leg) -> (smallest distance [m], part of the first leg, part of the second), the
        interfering pairs of parts).
    """
    leg_distance: dict[tuple[str, str], tuple[float, str, str]] = {}
    leg_found: list[Interference] = []
    stacked = {}
    for leg in LEG_NAMES:  # all segments of a leg, (N, S, 2, 3), with the part of each segment
        parts = list(segments[leg])
        stacked[leg] = (
            np.concatenate([segments[leg][p] for p in parts], axis=1),
            np.concatenate([np.full(segments[leg][p].shape[1], k) for k, p in enumerate(parts)]),
            parts,
        )
    for leg_a, leg_b in itertools.combinations(LEG_NAMES, 2):
        (sa, pa, names_a), (sb, pb, names_b) = stacked[leg_a], stacked[leg_b]
        dist = segment_distance(
            sa[:, :, None, 0], sa[:, :, None, 1], sb[:, None, :, 0], sb[:, None, :, 1]
        )
        worst_sample = dist.argmin(axis=0)  # (Sa, Sb)
        closest = dist.min(axis=0)
        best = (math.inf, "", "")
        for ka, part_a in enumerate(names_a):
            for kb, part_b in enumerate(names_b):
                block = closest[np.ix_(pa == ka, pb == kb)]
                i, j = np.unravel_index(int(np.argmin(block)), block.shape)
                value = float(block[i, j])
                if value < best[0]:
                    best = (value, part_a, part_b)
                if value < limit:
                    sample = int(
                        worst_sample[np.flatnonzero(pa == ka)[i], np.flatnonzero(pb == kb)[j]]
                    )
                    leg_found.append(
                        Interference(leg_a, part_a, f"{leg_b} {part_b}", value, sample)
                    )
        leg_distance[leg_a, leg_b] = best
    return leg_distance, leg_found


def leg_clearance(
    params: QuadrupedParameters,
    feet_in_hips: dict[str, np.ndarray] | None = None,
    link_radius_m: float = 0.0,
    min_gap_m: float = LEG_GAP_M,
) -> ClearanceReport:
    """Interference of the legs with the trunk and with each other.

    Args:
        params: Quadruped parameters.
        feet_in_hips: Leg -> foot points in its hip frame, (3,) or (N, 3) [m]; None: the nominal
            stance (0, 0, -nominal height) for every leg.
        link_radius_m: Radius given to every link's centre line [m], >= 0.
        min_gap_m: Required gap between two legs' links beyond twice the radius [m], >= 0.

    Returns:
        The :class:`ClearanceReport` (nothing raised for interference; see :func:`check_clearance`).

    Raises:
        ClearanceError: Bad radius or gap, unknown or missing legs.
        WorkspaceError: A foot point a leg cannot reach.
    """
    radius = _finite_nonnegative(link_radius_m, "link radius link_radius_m")
    gap = _finite_nonnegative(min_gap_m, "leg gap min_gap_m")
    if feet_in_hips is None:
        nominal = np.array([[0.0, 0.0, -params.leg.nominal_height]])
        feet_in_hips = {leg: nominal for leg in LEG_NAMES}
    unknown = sorted(set(feet_in_hips) - set(LEG_NAMES))
    missing = sorted(set(LEG_NAMES) - set(feet_in_hips))
    if unknown or missing:
        raise ClearanceError(
            f"feet_in_hips: unknown leg(s) {unknown}, missing leg(s) {missing}; expected "
            f"{LEG_NAMES}"
        )
    segments = {leg: leg_segments(params, leg, feet_in_hips[leg]) for leg in LEG_NAMES}
    half = 0.5 * np.asarray(params.trunk_size, dtype=float)
    trunk_depth, found = _trunk_interference(segments, half, radius)
    leg_distance, leg_found = _leg_interference(segments, 2.0 * radius + gap)
    found.sort(key=lambda i: -i.amount_m)
    leg_found.sort(key=lambda i: i.amount_m)
    return ClearanceReport(trunk_depth, leg_distance, radius, gap, tuple(found + leg_found))


def check_clearance(
    params: QuadrupedParameters,
    feet_in_hips: dict[str, np.ndarray] | None = None,
    link_radius_m: float = 0.0,
    min_gap_m: float = LEG_GAP_M,
    where: str | None = None,
) -> ClearanceReport:
    """:func:`leg_clearance`, raising :class:`ClearanceError` on any interference.

    Args:
        params: Quadruped parameters.
        feet_in_hips: As for :func:`leg_clearance` (default: the nominal stance).
        link_radius_m: Link radius [m].
        min_gap_m: Required gap between legs [m].
        where: Description of the foot points for the message (default: the nominal stance).

    Raises:
        ClearanceError: Naming the trunk and hip parameters, the interfering parts and by how much.
    """
    report = leg_clearance(params, feet_in_hips, link_radius_m, min_gap_m)
    if report.clear:
        return report
    if where is None:
        where = (
            f"at the nominal stance (feet at (0, 0, -{params.leg.nominal_height:g}) m in their hip "
            "frames)"
            if feet_in_hips is None
            else "at the given foot points"
        )
    items = report.interferences
    listed = "; ".join(i.describe() for i in items[:MAX_LISTED])
    more = f"; and {len(items) - MAX_LISTED} more" if len(items) > MAX_LISTED else ""
    sx, sy, sz = params.trunk_size
    leg_limit = 2 * report.link_radius_m + report.min_gap_m
    raise ClearanceError(
        f"legs collide {where} with trunk size ({sx:g}, {sy:g}, {sz:g}) m and hips at "
        f"(+-{params.hip_x:g}, +-{params.hip_y:g}, {params.hip_z:g}) m: {listed}{more} (limits: no "
        f"centre line inside the trunk box beyond {TRUNK_TOLERANCE_M:g} m with link radius "
        f"{report.link_radius_m:g} m; centre lines of two legs at least {leg_limit:g} m apart)"
    )
