"""The design constraints of :mod:`~leg_pin.design.evaluate`, one function each.

Each function returns the constraint value G (<= 0 where met, normalised by its own scale), puts
its physical measures into ``metrics`` and appends one sentence per violated constraint *and
cylinder* to ``violations``, each starting with the constraint's name and naming the value and
the limit it breaks (so a design that breaks the 15 deg rule on two cylinders names both).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..analysis.energy.hydraulics import force_margin
from ..hydraulics.spec import CylinderSpec
from ..model.kinematics import (
    LegPose,
    forward_kinematics,
    frame_points_in_plane,
    inverse_kinematics,
    within_limits,
)
from ..model.params import LegParameters
from .problem import Constraints

#: The cylinders in the order of tau's columns.
CYLINDERS = ("upper", "lower", "swing")
#: Transmission sines below this are treated as a dead point: no force is computed there [-].
DEAD_SINE = 1e-4
#: Names of the two stroke ends, in the columns of :func:`stroke_transmission`.
_STROKE_ENDS = ("stroke_min", "stroke_max")


def _cylinder_geometry(params: LegParameters) -> tuple[np.ndarray, np.ndarray]:
    """(crank arm r, pivot-to-base distance d) of the upper, lower and swing cylinders [m]."""
    g = params.geometry
    bx, bz = frame_points_in_plane(params)["B"]
    return np.array([g.l1, g.l5, g.l7]), np.array(
        [math.hypot(bx, bz), g.l6, math.hypot(g.l9, g.l10)]
    )


def stroke_transmission(params: LegParameters) -> np.ndarray:
    """The transmission cosine cos mu at both stroke ends of each cylinder, (3, 2).

    Rows are the upper, lower and swing cylinders; columns stroke_min and stroke_max.
    |cos mu| = 1 is a dead point; |cos mu| > 1 means the mechanism cannot assemble at that length
    (the dead point lies inside the stroke).

    Args:
        params: Leg parameters (geometry and strokes).
    """
    r, d = _cylinder_geometry(params)
    lengths = np.array([params.limits.stroke_min, params.limits.stroke_max])
    return (r[:, None] ** 2 + lengths[None, :] ** 2 - d[:, None] ** 2) / (
        2.0 * r[:, None] * lengths[None, :]
    )


def transmission_sines(pose: LegPose) -> np.ndarray:
    """|sin mu| of the three cylinders at each sample of a pose, (N, 3).

    |sin mu| = |arm x rod| / (|arm| |rod|), written out per component (one pass over the columns,
    no temporaries of ``np.cross`` and ``np.linalg.norm``: a third of their time on a gait set).

    Args:
        pose: Poses of N samples (their mechanism points [m]).
    """
    pts = pose.points
    out = np.empty((len(pose.theta), 3))
    for j, (pivot, crank, base) in enumerate((("O", "A", "B"), ("O", "D", "C"), ("M", "K", "N"))):
        arm = pts[crank] - pts[pivot]
        rod = pts[base] - pts[crank]
        ax, ay, az = arm.T
        rx, ry, rz = rod.T
        cross_sq = (ay * rz - az * ry) ** 2 + (az * rx - ax * rz) ** 2 + (ax * ry - ay * rx) ** 2
        out[:, j] = np.sqrt(
            cross_sq / (np.einsum("ij,ij->i", arm, arm) * np.einsum("ij,ij->i", rod, rod))
        )
    return out


def workspace_extent(params: LegParameters, grid: int) -> tuple[float, float, float]:
    """(X extent, Z extent [m], reachable fraction) of a ``grid``^3 sampling of the stroke cube.

    Lengths at which a crank cannot assemble (a dead point inside the stroke) are left out.

    Args:
        params: Leg parameters.
        grid: Lengths per cylinder (grid^3 samples).
    """
    lim = params.limits
    axis = np.linspace(lim.stroke_min, lim.stroke_max, grid)
    lengths = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    r, d = _cylinder_geometry(params)
    # cosine of the angle at the crank pivot, |.| <= 1 where that cylinder length assembles
    cos_pivot = (d**2 + r**2 - lengths**2) / (2.0 * r * d)
    ok = (np.abs(cos_pivot) <= 1.0).all(axis=1)
    if not ok.any():
        return 0.0, 0.0, 0.0
    pose = forward_kinematics(lengths[ok], params, check=False)
    inside = within_limits(pose, params)
    if not inside.any():
        return 0.0, 0.0, 0.0
    foot = pose.foot[inside]
    span = foot.max(axis=0) - foot.min(axis=0)
    return float(span[0]), float(span[2]), float(inside.sum() / len(lengths))


def _dead_point_text(cylinder: str, end: str, abs_cos: float, angle_deg: float) -> str:
    if abs_cos > 1.0 + 1e-12:
        return (
            f"the {cylinder} cylinder's dead point lies inside its stroke "
            f"(the crank cannot reach {end}: "
            f"|cos mu| = {abs_cos:.4f} > 1)"
        )
    if abs_cos >= 1.0 - 1e-12:
        return f"the {cylinder} cylinder reaches its dead point at {end} (|cos mu| = {abs_cos:.6f})"
    return f"the {cylinder} cylinder's transmission angle at {end} is {angle_deg:.2f} deg"


def transmission_constraint(
    params: LegParameters, c: Constraints, metrics: dict[str, float], violations: list[str]
) -> float:
    """``dead_point_transmission_angle``: every cylinder's transmission angle over its whole stroke.

    Args:
        params: The design's leg.
        c: The constraints (``min_transmission_angle_deg`` [deg]).
        metrics: Receives ``min_transmission_angle_deg`` and
            ``min_transmission_angle_<cylinder>_deg`` [deg] (0 where the dead point lies inside the
            stroke).
        violations: Receives one sentence per cylinder below the limit (its worst stroke end named).

    Returns:
        G = (max |cos mu| - cos mu_min) / (1 - cos mu_min) [-].
    """
    abs_cos = np.abs(stroke_transmission(params))
    angles = np.degrees(np.arccos(np.minimum(abs_cos, 1.0)))
    cos_limit = math.cos(math.radians(c.min_transmission_angle_deg))
    metrics["min_transmission_angle_deg"] = math.degrees(math.acos(min(float(abs_cos.max()), 1.0)))
    for j, cylinder in enumerate(CYLINDERS):
        metrics[f"min_transmission_angle_{cylinder}_deg"] = float(angles[j].min())
        end = int(np.argmax(abs_cos[j]))
        if abs_cos[j, end] > cos_limit:
            what = _dead_point_text(
                cylinder, _STROKE_ENDS[end], float(abs_cos[j, end]), float(angles[j, end])
            )
            violations.append(
                f"dead_point_transmission_angle: {what}; every transmission angle must be >= "
                f"{c.min_transmission_angle_deg:g} deg"
            )
    return float((abs_cos.max() - cos_limit) / (1.0 - cos_limit))


@dataclass(frozen=True)
class GaitKinematics:
    """The gait samples' kinematics against the limits of one design.

    Attributes:
        ok: Samples that can be given forces (in reach, inside the limits, off the dead points),
            (N,).
        g_stroke: ``gait_stroke_margin`` G [-].
        g_joint: ``gait_joint_limits`` G [-].
    """

    ok: np.ndarray
    g_stroke: float
    g_joint: float


def gait_kinematics(
    p: npt.NDArray[np.float64],
    params: LegParameters,
    c: Constraints,
    metrics: dict[str, float],
    violations: list[str],
) -> GaitKinematics:
    """``gait_stroke_margin`` and ``gait_joint_limits`` of every gait sample.

    It also tells which samples can have forces.

    Args:
        p: Foot points of every gait sample, (N, 3) [m], hip frame.
        params: The design's leg.
        c: The constraints (``stroke_margin_m`` [m]).
        metrics: Receives ``min_stroke_distance_m`` [m], ``min_angle_distance_deg`` and
            ``gait_min_transmission_angle_deg`` [deg].
        violations: Receives one sentence per cylinder inside the stroke margin, and one for the
            joint limits.
    """
    lim = params.limits
    in_reach = (np.linalg.norm(p, axis=1) < 4.0 * params.geometry.l) & (p[:, 2] < 0.0)
    ok = np.zeros(len(p), dtype=bool)
    stroke = np.full(3, -lim.stroke_max)
    min_angle, min_mode, min_sine = -math.pi, -1.0, 0.0
    if in_reach.any():
        pose = inverse_kinematics(p[in_reach], params, check=False)
        stroke = np.minimum(pose.lengths - lim.stroke_min, lim.stroke_max - pose.lengths).min(
            axis=0
        )
        min_angle = float(
            np.minimum.reduce(
                [
                    pose.theta - lim.theta_min,
                    lim.theta_max - pose.theta,
                    pose.phi - lim.phi_min,
                    lim.phi_max - pose.phi,
                ]
            ).min()
        )
        bx, bz = frame_points_in_plane(params)["B"]
        min_mode = float(
            np.minimum(np.sin(pose.theta1 - math.atan2(bz, bx)), -np.sin(pose.theta5)).min()
        )
        sines = transmission_sines(pose)
        ok[in_reach] = within_limits(pose, params) & (sines.min(axis=1) > DEAD_SINE)
        min_sine = min(float(sines.min()), 1.0)
    metrics["gait_min_transmission_angle_deg"] = math.degrees(math.asin(min_sine))
    metrics["min_stroke_distance_m"] = float(stroke.min())
    metrics["min_angle_distance_deg"] = math.degrees(min_angle)
    for cylinder, distance in zip(CYLINDERS, stroke, strict=True):
        if distance < c.stroke_margin_m:
            where = (
                f"{distance * 1e3:.2f} mm from"
                if distance >= 0.0
                else f"{-distance * 1e3:.2f} mm beyond"
            )
            violations.append(
                f"gait_stroke_margin: the {cylinder} cylinder's length at a gait sample is {where} "
                f"a stroke end (margin >= {c.stroke_margin_m * 1e3:g} mm inside the stroke "
                f"{lim.stroke_min:g}-{lim.stroke_max:g} m)"
            )
    g_joint = max(-min_angle / math.radians(1.0), -min_mode)
    if not in_reach.all():
        g_joint = max(g_joint, 1.0)
        violations.append(
            f"gait_joint_limits: {int((~in_reach).sum())} gait sample(s) "
            f"beyond the pantograph's reach 4 l = {4.0 * params.geometry.l:g} m"
        )
    elif g_joint > 0.0:
        violations.append(
            f"gait_joint_limits: a gait sample is {math.degrees(min_angle):.3f} deg "
            f"from a theta/phi limit or in the wrong assembly mode (mode sine {min_mode:.4f}); "
            "both must be >= 0"
        )
    g_stroke = (c.stroke_margin_m - float(stroke.min())) / max(c.stroke_margin_m, 1e-3)
    return GaitKinematics(ok, g_stroke, g_joint)


def workspace_constraints(
    params: LegParameters, c: Constraints, metrics: dict[str, float], violations: list[str]
) -> tuple[float, float]:
    """``workspace_x_extent`` and ``workspace_z_extent``: the reachable foot points' extents.

    Args:
        params: The design's leg.
        c: The constraints (required extents [m], ``workspace_grid``).
        metrics: Receives ``workspace_x_extent_m``, ``workspace_z_extent_m`` [m] and
            ``workspace_fraction`` [-].
        violations: Receives one sentence per extent below its requirement.

    Returns:
        (G of X, G of Z) = (required - extent) / required [-].
    """
    x_extent, z_extent, fraction = workspace_extent(params, c.workspace_grid)
    metrics.update(
        workspace_x_extent_m=x_extent, workspace_z_extent_m=z_extent, workspace_fraction=fraction
    )
    g_x = (c.workspace_x_extent_m - x_extent) / max(c.workspace_x_extent_m, 1e-3)
    g_z = (c.workspace_z_extent_m - z_extent) / max(c.workspace_z_extent_m, 1e-3)
    if g_x > 0.0:
        violations.append(
            f"workspace_x_extent: {x_extent * 1e3:.1f} mm < {c.workspace_x_extent_m * 1e3:g} mm"
        )
    if g_z > 0.0:
        violations.append(
            f"workspace_z_extent: {z_extent * 1e3:.1f} mm < {c.workspace_z_extent_m * 1e3:g} mm"
        )
    return g_x, g_z


def hydraulic_constraint(
    tau: npt.NDArray[np.float64],
    cylinder: CylinderSpec,
    c: Constraints,
    metrics: dict[str, float],
    violations: list[str],
) -> float:
    """``hydraulic_margin``: the supply delivers every force of the samples that have forces.

    Args:
        tau: Cylinder forces of those samples, (N, 3) [N] (N = 0: no sample has forces, margin -1).
        cylinder: Bore, rod and supply pressure.
        c: The constraints (``min_hydraulic_margin`` [-]).
        metrics: Receives ``min_hydraulic_margin`` [-].
        violations: Receives one sentence per cylinder below the margin.

    Returns:
        G = min_hydraulic_margin - smallest force margin [-].
    """
    supply = (
        f"supply {cylinder.supply_pa / 1e6:g} MPa, bore {cylinder.bore_m * 1e3:g} mm, "
        f"rod {cylinder.rod_m * 1e3:g} mm"
    )
    if not len(tau):
        metrics["min_hydraulic_margin"] = -1.0
        violations.append(
            f"hydraulic_margin: no gait sample can be given forces (margin taken as -1; {supply})"
        )
        return c.min_hydraulic_margin + 1.0
    margins = force_margin(tau, cylinder).min(axis=0)
    margin = float(margins.min())
    metrics["min_hydraulic_margin"] = margin
    for name, value in zip(CYLINDERS, margins, strict=True):
        if value < c.min_hydraulic_margin:
            violations.append(
                f"hydraulic_margin: the {name} cylinder's smallest force margin is {value:.4f} < "
                f"{c.min_hydraulic_margin:g} ({supply})"
            )
    return c.min_hydraulic_margin - margin
