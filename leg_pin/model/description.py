"""The leg's kinematic tree: bodies, joints, frames and loop closures, derived from parameters.

This module is the single place that fixes how the closed-loop leg is cut into a spanning
tree. The URDF writer serialises it; :mod:`leg_pin.model.configuration` uses it to turn an analytic
:class:`~leg_pin.model.kinematics.LegPose` into joint coordinates. Both therefore agree by
construction, and the tests check them against each other through Pinocchio.

Frame conventions:

* Every planar body's frame has its x-axis along the body's axis (crank: along OA or OD;
  cylinder: base pivot -> rod end; rod: from its first pin to its last) and its y-axis along the
  leg plane's normal, so in-plane coordinates are local (x, z). Every revolute joint of the leg
  plane turns about local -y: a positive joint angle turns +x toward +z, like the paper's
  in-plane angles.
* The swing cylinder lies in the lateral plane x = x_M; its barrel frame has x along N -> K and
  its joint axis (local -y) along the hip axis +X.
* Revolute joint angles are zero at the *reference pose* (theta midway between its limits,
  psi = phi = 0). Prismatic joint coordinates are lengths: the cylinders' pivot-to-pivot
  lengths (l2, l4, l8) and the foot's slide |GI|.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .kinematics import LegPose, pose_from_angles
from .params import LegParameters

#: Actuated joints, in the order (upper = AB, lower = CD, swing = KN).
ACTUATED_JOINTS = ("cylinder_upper", "cylinder_lower", "cylinder_swing")
#: Hydraulic cylinder: bore, rod diameter [m], supply pressure [Pa] (leg_pin.analysis.energy.hydraulics).
BORE_M, ROD_M, SUPPLY_PA = 0.032, 0.020, 21.0e6
#: Largest push (cap side) and pull (annulus side) force of a cylinder [N].
PUSH_FORCE_N = SUPPLY_PA * 0.25 * math.pi * BORE_M**2
PULL_FORCE_N = SUPPLY_PA * 0.25 * math.pi * (BORE_M**2 - ROD_M**2)
#: Radius of the foot's contact sphere at the foot point I [m] (the foot's visual sphere).
FOOT_RADIUS_M = 0.035
ROOT_LINK = "hip_mount"
FOOT_FRAME = "foot"

#: Mechanism point -> name of the URDF frame (link) that sits on it.
POINT_FRAMES = {
    "O": "point_O",
    "A": "A_on_crank_aof",
    "B": "point_B",
    "C": "point_C",
    "D": "D_on_crank_ode",
    "E": "point_E",
    "F": "point_F",
    "G": "G_on_rod_egh",
    "H": "point_H",
    "I": FOOT_FRAME,
    "J": "point_J",
    "K": "K_on_leg_frame",
    "M": "point_M",
    "N": "point_N",
}

#: Loop closures: (frame on one body, frame on the other) of the same physical pin.
LOOP_CLOSURES = (
    ("A_on_crank_aof", "A_on_rod_upper"),
    ("D_on_crank_ode", "D_on_rod_lower"),
    ("K_on_leg_frame", "K_on_rod_swing"),
    ("G_on_rod_egh", "G_on_rod_fgj"),
    ("I_on_rod_hi", "I_on_rod_ji"),
    ("I_on_foot", "I_on_rod_hi"),
)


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
    """One link: inertial data (None for massless frames), visuals and contact geometry (collisions)."""

    name: str
    inertial: Inertial | None = None
    visuals: tuple[Visual, ...] = ()
    collisions: tuple[Visual, ...] = ()


#: RGBA of each material.
MATERIALS = {
    "frame": (0.55, 0.57, 0.60, 1.0),
    "mount": (0.30, 0.30, 0.33, 1.0),
    "crank": (0.95, 0.55, 0.10, 1.0),
    "barrel": (0.15, 0.35, 0.80, 1.0),
    "piston": (0.85, 0.85, 0.88, 1.0),
    "rod_a": (0.10, 0.65, 0.30, 1.0),
    "rod_b": (0.80, 0.15, 0.20, 1.0),
    "collar": (0.55, 0.25, 0.70, 1.0),
    "foot": (0.10, 0.10, 0.10, 1.0),
    "trunk": (0.75, 0.72, 0.62, 1.0),
}


def reference_pose(params: LegParameters) -> LegPose:
    """The pose at which every revolute joint angle is zero: theta midway, psi = phi = 0."""
    lim = params.limits
    return pose_from_angles(0.5 * (lim.theta_min + lim.theta_max), 0.0, 0.0, params, check=True)


def _rot_y(pitch: float) -> np.ndarray:
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_x(roll: float) -> np.ndarray:
    c, s = math.cos(roll), math.sin(roll)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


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


def relative_angles(pose: LegPose) -> dict[str, np.ndarray]:
    """Child-minus-parent angle of every revolute joint of the leg plane and of the swing barrel [rad].

    The angles are not yet offset by the reference pose.

    Args:
        pose: Analytic pose of N samples.

    Returns:
        Joint name -> its angle, (N,) [rad].
    """
    absolute = body_angles(pose)
    absolute["leg_frame"] = np.zeros_like(pose.theta)
    out = {name: absolute[child] - absolute[parent] for name, parent, child in PLANAR_JOINTS}
    out["barrel_swing_joint"] = absolute["barrel_swing"]
    return out


def reference_angles(params: LegParameters) -> dict[str, float]:
    """The relative angle of every revolute joint at the reference pose (where its coordinate is 0) [rad].

    Args:
        params: Leg parameters.
    """
    return {name: float(value[0]) for name, value in relative_angles(reference_pose(params)).items()}


def joint_values(
    pose: LegPose, params: LegParameters, reference: dict[str, float] | None = None
) -> dict[str, np.ndarray]:
    """Every moving joint's coordinate for every sample of ``pose`` [rad or m].

    Args:
        pose: Analytic pose of N samples.
        params: The parameters of the tree the coordinates are for.
        reference: :func:`reference_angles` of ``params``, when the caller keeps them (computed
            here otherwise).

    Returns:
        Joint name -> coordinates, (N,) each.
    """
    ref = reference_angles(params) if reference is None else reference
    rel = relative_angles(pose)
    values = {name: (rel[name] - ref[name] + np.pi) % (2 * np.pi) - np.pi for name in rel}
    values["hip_roll"] = pose.phi
    values["cylinder_upper"] = pose.lengths[:, 0]
    values["cylinder_lower"] = pose.lengths[:, 1]
    values["cylinder_swing"] = pose.lengths[:, 2]
    values["foot_slide"] = np.linalg.norm(pose.points["I"] - pose.points["G"], axis=1)
    return values


#: Radii of the drawn barrels, piston rods and links [m] (visuals only).
BARREL_RADIUS_M, PISTON_RADIUS_M, LINK_RADIUS_M = 0.028, 0.012, 0.012
#: The three cylinders: (name, barrel link, rod link), in the order of ACTUATED_JOINTS.
CYLINDER_LINKS = (
    ("upper", "barrel_upper", "rod_upper"),
    ("lower", "barrel_lower", "rod_lower"),
    ("swing", "barrel_swing", "rod_swing"),
)


def _xyz(v) -> tuple[float, float, float]:
    x, y, z = (float(a) for a in v)
    return (x, y, z)


@dataclass(frozen=True)
class _ReferenceFrames:
    """The reference pose seen from the planar bodies' frames.

    Attributes:
        points: Mechanism point -> its position at the reference pose, hip frame = leg frame, (3,) [m].
        angles: Planar body -> its in-plane angle at the reference pose [rad] (leg frame: 0).
        origins: Planar body -> its frame origin (its joint's pin), (3,) [m].
    """

    points: dict[str, np.ndarray]
    angles: dict[str, float]
    origins: dict[str, np.ndarray]

    def local(self, body: str, point: np.ndarray) -> tuple[float, float, float]:
        """A reference-pose point in a planar body's frame.

        Args:
            body: The planar body.
            point: The point in the leg frame, (3,) [m].

        Returns:
            Its coordinates in the body's frame [m].
        """
        return _xyz(in_plane_rotation(self.angles[body]).T @ (point - self.origins[body]))


def _reference_frames(params: LegParameters) -> _ReferenceFrames:
    """The points, body angles and body frame origins of the reference pose."""
    ref = reference_pose(params)
    pts = {name: v[0] for name, v in ref.points.items()}
    angles = {name: float(v[0]) for name, v in body_angles(ref).items()}
    angles["leg_frame"] = 0.0
    origins = {
        "leg_frame": pts["O"],
        "crank_aof": pts["O"],
        "crank_ode": pts["O"],
        "barrel_upper": pts["B"],
        "barrel_lower": pts["C"],
        "rod_fgj": pts["F"],
        "rod_egh": pts["E"],
        "rod_hi": pts["H"],
        "rod_ji": pts["J"],
        "guide_collar": pts["G"],
    }
    return _ReferenceFrames(pts, angles, origins)


def _revolute_joints(params: LegParameters, ref: _ReferenceFrames) -> list[Joint]:
    """The hip roll, the leg plane's revolute joints and the swing barrel's pivot."""
    lim = params.limits
    joints = [
        Joint(
            "hip_roll",
            "revolute",
            "hip_mount",
            "leg_frame",
            (0.0, 0.0, 0.0),
            axis=(1.0, 0.0, 0.0),
            lower=lim.phi_min,
            upper=lim.phi_max,
        ),
    ]
    for name, parent, child in PLANAR_JOINTS:
        joints.append(
            Joint(
                name,
                "revolute",
                parent,
                child,
                ref.local(parent, ref.origins[child]),
                rotation=in_plane_rotation(ref.angles[child] - ref.angles[parent]),
                lower=-math.pi,
                upper=math.pi,
            )
        )
    swing_rotation = _rot_x(ref.angles["barrel_swing"]) @ _rot_z(0.5 * math.pi)  # x along N->K, -y along +X
    joints.append(
        Joint(
            "barrel_swing_joint",
            "revolute",
            "hip_mount",
            "barrel_swing",
            _xyz(ref.points["N"]),
            rotation=swing_rotation,
            lower=-math.pi,
            upper=math.pi,
        )
    )
    return joints


def _prismatic_joints(params: LegParameters) -> list[Joint]:
    """The three cylinders (barrel -> rod, coordinate = pivot-to-pivot length) and the foot's slide."""
    g, lim = params.geometry, params.limits
    joints = [
        Joint(
            f"cylinder_{cylinder}",
            "prismatic",
            barrel,
            rod,
            (0.0, 0.0, 0.0),
            axis=(1.0, 0.0, 0.0),
            lower=lim.stroke_min,
            upper=lim.stroke_max,
        )
        for cylinder, barrel, rod in CYLINDER_LINKS
    ]
    joints.append(
        Joint(
            "foot_slide",
            "prismatic",
            "guide_collar",
            "foot",
            (0.0, 0.0, 0.0),
            axis=(1.0, 0.0, 0.0),
            lower=2 * g.l * math.cos(lim.theta_max),
            upper=2 * g.l * math.cos(lim.theta_min),
        )
    )
    return joints


def _massless_frames(params: LegParameters, ref: _ReferenceFrames) -> dict[str, tuple[str, tuple[float, float, float]]]:
    """Massless frames on fixed joints, loop ends and named mechanism points: name -> (parent link, origin [m])."""
    g, pts, local = params.geometry, ref.points, ref.local
    return {
        "point_O": ("leg_frame", (0.0, 0.0, 0.0)),
        "point_B": ("leg_frame", _xyz(pts["B"])),
        "point_C": ("leg_frame", _xyz(pts["C"])),
        "point_M": ("leg_frame", _xyz(pts["M"])),
        "K_on_leg_frame": ("leg_frame", _xyz(pts["K"])),
        "point_N": ("hip_mount", _xyz(pts["N"])),
        "A_on_crank_aof": ("crank_aof", local("crank_aof", pts["A"])),
        "point_F": ("crank_aof", local("crank_aof", pts["F"])),
        "D_on_crank_ode": ("crank_ode", local("crank_ode", pts["D"])),
        "point_E": ("crank_ode", local("crank_ode", pts["E"])),
        "A_on_rod_upper": ("rod_upper", (0.0, 0.0, 0.0)),
        "D_on_rod_lower": ("rod_lower", (0.0, 0.0, 0.0)),
        "K_on_rod_swing": ("rod_swing", (0.0, 0.0, 0.0)),
        "G_on_rod_fgj": ("rod_fgj", (g.l, 0.0, 0.0)),
        "point_J": ("rod_fgj", (2 * g.l, 0.0, 0.0)),
        "G_on_rod_egh": ("rod_egh", (g.l, 0.0, 0.0)),
        "point_H": ("rod_egh", (2 * g.l, 0.0, 0.0)),
        "I_on_rod_hi": ("rod_hi", (g.l, 0.0, 0.0)),
        "I_on_rod_ji": ("rod_ji", (g.l, 0.0, 0.0)),
        "I_on_foot": ("foot", (0.0, 0.0, 0.0)),
    }


def _axial(body, x_com: float) -> Inertial:
    """Inertia of a slender body along its frame's x-axis, centre of mass at x_com [m]."""
    return Inertial(body.mass, (x_com, 0.0, 0.0), (body.i_axial, body.i_t, body.i_t))


def _frame_links(params: LegParameters, ref: _ReferenceFrames) -> list[Link]:
    """The hip mount, the leg frame and the two cranks (AOF, ODE)."""
    g, m = params.geometry, params.inertia
    pts = ref.points
    crank_aof_f = ref.local("crank_aof", pts["F"])
    crank_ode_e = ref.local("crank_ode", pts["E"])

    def crank(arm_xyz) -> Inertial:
        angle = math.atan2(arm_xyz[2], arm_xyz[0])  # direction of OF (OE) in the crank frame
        u = m.crank.com_from_pivot_m / g.l
        return Inertial(
            m.crank.mass,
            (arm_xyz[0] * u, 0.0, arm_xyz[2] * u),
            (m.crank.i_axial, m.crank.i_t, m.crank.i_t),
            in_plane_rotation(angle),
        )

    r_link = LINK_RADIUS_M
    lf = m.leg_frame
    return [
        Link(
            "hip_mount",
            None,
            (
                Visual("box", (0.08, 0.08, 0.08), (0.0, 0.0, 0.0), "mount"),
                Visual("box", (0.04, 0.04, g.l9 + 0.04), (g.x_m, g.l10, 0.5 * g.l9), "mount"),
                Visual("box", (abs(g.x_m) + 0.04, 0.04, 0.04), (0.5 * g.x_m, g.l10, 0.0), "mount"),
            ),
        ),
        Link(
            "leg_frame",
            Inertial(lf.mass, lf.com_xyz, lf.inertia_diag),
            (
                Visual("cylinder_x", (0.02, g.x_m, g.l6), (0.0, 0.0, 0.0), "frame"),
                Visual("sphere", (0.03,), _xyz(pts["C"]), "frame"),
                Visual("sphere", (0.03,), _xyz(pts["B"]), "frame"),
                Visual("cylinder_x", (0.015, 0.0, g.l7), _xyz(pts["M"]), "frame", 0.5 * math.pi),
                Visual("cylinder_x", (0.015, 0.0, g.l3), _xyz(pts["C"]), "frame", math.pi - g.theta3),
            ),
        ),
        Link(
            "crank_aof",
            crank(crank_aof_f),
            (
                Visual("cylinder_x", (r_link, 0.0, g.l1), material="crank"),
                Visual(
                    "cylinder_x", (r_link, 0.0, g.l), material="crank", angle=math.atan2(crank_aof_f[2], crank_aof_f[0])
                ),
            ),
        ),
        Link(
            "crank_ode",
            crank(crank_ode_e),
            (
                Visual("cylinder_x", (r_link, 0.0, g.l5), material="crank"),
                Visual(
                    "cylinder_x", (r_link, 0.0, g.l), material="crank", angle=math.atan2(crank_ode_e[2], crank_ode_e[0])
                ),
            ),
        ),
    ]


def _cylinder_links(params: LegParameters) -> list[Link]:
    """Barrel and piston rod of each cylinder, in the order of ACTUATED_JOINTS."""
    m = params.inertia
    barrel_len = 0.9 * params.limits.stroke_min
    rod_len = 0.9 * params.limits.stroke_min
    links = []
    for _, barrel, rod in CYLINDER_LINKS:
        links.append(
            Link(
                barrel,
                _axial(m.barrel, m.barrel.com_from_pivot_m),
                (Visual("cylinder_x", (BARREL_RADIUS_M, 0.0, barrel_len), material="barrel"),),
            )
        )
        links.append(
            Link(
                rod,
                _axial(m.piston_rod, -m.piston_rod.com_from_pivot_m),
                (Visual("cylinder_x", (PISTON_RADIUS_M, -rod_len, 0.0), material="piston"),),
            )
        )
    return links


def _pantograph_links(params: LegParameters) -> list[Link]:
    """The pantograph's rods (FGJ, EGH, HI, JI), the guide collar at G and the foot."""
    g, lim, m = params.geometry, params.limits, params.inertia
    r_link = LINK_RADIUS_M
    return [
        Link(
            "rod_fgj",
            _axial(m.cross_rod, g.l),
            (Visual("cylinder_x", (r_link, 0.0, 2 * g.l), (0.0, 0.02, 0.0), "rod_a"),),
        ),
        Link(
            "rod_egh",
            _axial(m.cross_rod, g.l),
            (Visual("cylinder_x", (r_link, 0.0, 2 * g.l), (0.0, -0.02, 0.0), "rod_b"),),
        ),
        Link(
            "rod_hi",
            _axial(m.end_rod, 0.5 * g.l),
            (Visual("cylinder_x", (r_link, 0.0, g.l), (0.0, 0.02, 0.0), "rod_a"),),
        ),
        Link(
            "rod_ji",
            _axial(m.end_rod, 0.5 * g.l),
            (Visual("cylinder_x", (r_link, 0.0, g.l), (0.0, -0.02, 0.0), "rod_b"),),
        ),
        Link("guide_collar", _axial(m.collar, 0.0), (Visual("cylinder_x", (0.022, -0.03, 0.03), material="collar"),)),
        Link(
            "foot",
            _axial(m.foot, 0.0),
            (
                Visual("cylinder_x", (0.01, -2 * g.l * math.cos(lim.theta_max), 0.0), material="piston"),
                Visual("sphere", (FOOT_RADIUS_M,), material="foot"),
            ),
            # The foot is the only link of the leg that touches anything: the mechanism's own links
            # never reach each other outside the assembly mode, and would collide at every shared pin.
            (Visual("sphere", (FOOT_RADIUS_M,), material="foot"),),
        ),
    ]


def build_tree(params: LegParameters) -> tuple[list[Link], list[Joint]]:
    """Links and joints of the leg's spanning tree (root: the hip mount).

    Args:
        params: Leg parameters (geometry, limits, inertia).

    Returns:
        (links, joints): the frame links, cylinders and pantograph, then the massless frames;
        the revolute joints, the prismatic ones, then the fixed joints of the massless frames.
    """
    ref = _reference_frames(params)
    frames = _massless_frames(params, ref)
    joints = [
        *_revolute_joints(params, ref),
        *_prismatic_joints(params),
        *(Joint(f"{frame}_fixed", "fixed", parent, frame, xyz) for frame, (parent, xyz) in frames.items()),
    ]
    links = [
        *_frame_links(params, ref),
        *_cylinder_links(params),
        *_pantograph_links(params),
        *(Link(frame) for frame in frames),
    ]
    return links, joints


# --------------------------------------------------------------------------------------------
# Tree transforms used to place several legs on one trunk

_MIRROR_Y = np.diag([1.0, -1.0, 1.0])


def mirror_tree(links: list[Link], joints: list[Joint]) -> tuple[list[Link], list[Joint]]:
    """Mirror a tree in its root frame's XZ plane (y -> -y), keeping right-handed frames.

    Every transform T becomes S T S with S = diag(1, -1, 1): positions y -> -y, rotations
    R -> S R S. A revolute axis a becomes -S a (an axial vector), a prismatic axis S a, so the
    same joint values give the mirror image of the original configuration.
    """
    s = _MIRROR_Y

    def point(v) -> tuple[float, float, float]:
        return _xyz(s @ np.asarray(v, dtype=float))

    new_joints = []
    for j in joints:
        axis = np.asarray(j.axis, dtype=float)
        axis = -(s @ axis) if j.kind == "revolute" else s @ axis
        new_joints.append(
            Joint(
                j.name, j.kind, j.parent, j.child, point(j.xyz), s @ j.rotation @ s, _xyz(axis + 0.0), j.lower, j.upper
            )
        )
    new_links = []
    for link in links:
        inertial = None
        if link.inertial is not None:
            i = link.inertial
            inertial = Inertial(i.mass, point(i.com), i.principal, s @ i.rotation @ s)
        visuals = tuple(Visual(v.shape, v.size, point(v.xyz), v.material, v.angle) for v in link.visuals)
        collisions = tuple(Visual(v.shape, v.size, point(v.xyz), v.material, v.angle) for v in link.collisions)
        new_links.append(Link(link.name, inertial, visuals, collisions))
    return new_links, new_joints


def prefix_tree(links: list[Link], joints: list[Joint], prefix: str) -> tuple[list[Link], list[Joint]]:
    """Prefix every link and joint name with ``prefix`` (e.g. ``"lf_"``)."""
    new_links = [Link(prefix + link.name, link.inertial, link.visuals, link.collisions) for link in links]
    new_joints = [
        Joint(prefix + j.name, j.kind, prefix + j.parent, prefix + j.child, j.xyz, j.rotation, j.axis, j.lower, j.upper)
        for j in joints
    ]
    return new_links, new_joints
