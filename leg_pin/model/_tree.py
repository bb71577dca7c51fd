"""The records of the leg's spanning tree and the reference pose its parts are built at.

The link and joint records (:class:`Joint`, :class:`Link`, :class:`Inertial`, :class:`Visual`), the
revolute joints of the leg plane (:data:`PLANAR_JOINTS`), each body's angle in a pose
(:func:`body_angles`), the reference pose (:func:`reference_pose`) and the drawn radii [m]. Both
:mod:`leg_pin.model.description` (which re-exports every name here) and the part builders of the
private ``_leg_links`` use them, so they sit below both; the frame conventions are the
description's.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from .kinematics import LegPose, pose_from_angles
from .params import LegParameters

#: Radius of the foot's contact sphere at the foot point I [m] (the foot's visual sphere).
FOOT_RADIUS_M = 0.035


@dataclass(frozen=True)
class Joint:
    """One joint of the spanning tree.

    Attributes:
        name: Joint name.
        kind: ``revolute``, ``prismatic`` or ``fixed``.
        parent: Parent link.
        child: Child link.
        xyz: Origin of the child frame in the parent frame at zero joint value [m].
        rotation: Orientation of that origin (3x3 rotation matrix, parent <- joint frame).
        axis: Joint axis in the joint frame.
        lower: Lower limit [rad or m] (moving joints).
        upper: Upper limit [rad or m].
    """

    name: str
    kind: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    axis: tuple[float, float, float] = (0.0, -1.0, 0.0)
    lower: float = 0.0
    upper: float = 0.0


@dataclass(frozen=True)
class Visual:
    """Primitive visual geometry in a link frame (cylinder along local x, box, sphere)."""

    shape: str  # "cylinder_x" | "box" | "sphere"
    size: tuple[float, ...]  # cylinder_x: (radius, x0, x1); box: (sx, sy, sz); sphere: (radius,)
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    material: str = "frame"
    angle: float = 0.0  # cylinder_x: direction in the local (x, z) plane, from +x toward +z [rad]


@dataclass(frozen=True)
class Inertial:
    """Mass, centre of mass and principal inertia of a link, in its frame."""

    mass: float
    com: tuple[float, float, float]
    principal: tuple[float, float, float]
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))


@dataclass(frozen=True)
class Link:
    """A link: inertial data (None for massless frames), visuals, contact geometry (collisions)."""

    name: str
    inertial: Inertial | None = None
    visuals: tuple[Visual, ...] = ()
    collisions: tuple[Visual, ...] = ()


def reference_pose(params: LegParameters) -> LegPose:
    """The pose at which every revolute joint angle is zero: theta midway, psi = phi = 0."""
    lim = params.limits
    return pose_from_angles(0.5 * (lim.theta_min + lim.theta_max), 0.0, 0.0, params, check=True)


def _rot_y(pitch: float) -> np.ndarray:
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def in_plane_rotation(angle: float) -> np.ndarray:
    """Rotation about -y by ``angle``: takes +x toward +z (the paper's in-plane angles)."""
    return _rot_y(-angle)


def body_angles(pose: LegPose) -> dict[str, np.ndarray]:
    """Absolute angle of each body for every sample [rad].

    Each planar body's x-axis is measured in the leg plane, from the leg frame's +x toward its +z;
    the swing barrel's in the lateral plane, from +Y toward +Z about +X.

    Args:
        pose: Analytic pose of N samples.

    Returns:
        Body name -> its angle, (N,) [rad].
    """
    p = pose.points
    upper = p["A"] - p["B"]
    lower = p["D"] - p["C"]
    swing = p["K"] - p["N"]
    # Planar vectors expressed in the rolled leg plane: in-plane z = (y, z) . (-sin phi, cos phi).
    s, c = np.sin(pose.phi), np.cos(pose.phi)

    def plane_angle(v: np.ndarray) -> np.ndarray:
        return np.arctan2(-v[:, 1] * s + v[:, 2] * c, v[:, 0])

    return {
        "crank_aof": pose.theta1,
        "crank_ode": pose.theta5,
        "barrel_upper": plane_angle(upper),
        "barrel_lower": plane_angle(lower),
        "rod_fgj": pose.alpha,  # FGJ is parallel to OE (rhombus OFGE)
        "rod_egh": pose.beta,  # EGH is parallel to OF
        "rod_hi": pose.alpha,  # HI is parallel to OE (rhombus GHIJ)
        "rod_ji": pose.beta,
        "guide_collar": 1.5 * np.pi - pose.psi,  # along the leg axis OI
        "barrel_swing": np.arctan2(swing[:, 2], swing[:, 1]),
    }


#: Revolute joints of the tree: (joint name, parent body, child body); parent "leg_frame" is
#: the in-plane angle 0; the swing barrel's parent is the hip mount.
PLANAR_JOINTS = (
    ("crank_aof_joint", "leg_frame", "crank_aof"),
    ("crank_ode_joint", "leg_frame", "crank_ode"),
    ("barrel_upper_joint", "leg_frame", "barrel_upper"),
    ("barrel_lower_joint", "leg_frame", "barrel_lower"),
    ("rod_fgj_joint", "crank_aof", "rod_fgj"),
    ("rod_egh_joint", "crank_ode", "rod_egh"),
    ("rod_hi_joint", "rod_egh", "rod_hi"),
    ("rod_ji_joint", "rod_fgj", "rod_ji"),
    ("guide_collar_joint", "rod_fgj", "guide_collar"),
)


#: Radii of the drawn barrels, piston rods and links [m] (visuals only).
BARREL_RADIUS_M, PISTON_RADIUS_M, LINK_RADIUS_M = 0.028, 0.012, 0.012


def xyz_tuple(v: Iterable[float]) -> tuple[float, float, float]:
    """A 3-vector as a tuple of three floats (the trees' coordinates) [m or unitless]."""
    x, y, z = (float(a) for a in v)
    return (x, y, z)
