"""The leg's kinematic tree: bodies, joints, frames and loop closures, derived from parameters.

This module is the single place that fixes how the closed-loop leg is cut into a spanning
tree: its names and joint coordinates here, its records and the reference pose in the private
``_tree`` (re-exported here), the links and joints built at the reference pose by
:func:`build_tree` (its parts in the private ``_leg_links``). The URDF writer serialises
it; :mod:`leg_pin.model.configuration` uses it to turn an analytic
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

import numpy as np
import numpy.typing as npt

from ._leg_links import (
    cylinder_links,
    frame_links,
    massless_frames,
    pantograph_links,
    prismatic_joints,
    reference_frames,
    revolute_joints,
)
from ._tree import BARREL_RADIUS_M as BARREL_RADIUS_M  # the tree's records, re-exported
from ._tree import FOOT_RADIUS_M as FOOT_RADIUS_M
from ._tree import LINK_RADIUS_M as LINK_RADIUS_M
from ._tree import PISTON_RADIUS_M as PISTON_RADIUS_M
from ._tree import (
    PLANAR_JOINTS,
    Inertial,
    Joint,
    Link,
    Visual,
    body_angles,
    reference_pose,
    xyz_tuple,
)
from ._tree import in_plane_rotation as in_plane_rotation
from .kinematics import LegPose
from .params import LegParameters

#: Actuated joints, in the order (upper = AB, lower = CD, swing = KN).
ACTUATED_JOINTS = ("cylinder_upper", "cylinder_lower", "cylinder_swing")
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


def cylinder_force_range_n(params: LegParameters) -> tuple[float, float]:
    """The hydraulic force range of every cylinder: its largest pull and push [N].

    The one source of the cylinders' force limits: the MJCF's ``forcerange`` (and the force
    actuators' ``ctrlrange``), the URDF's ``effort`` and ros2_control range, and the trot
    controller's caps all come from here. Friction and the valve's drop aside (stall forces).

    Args:
        params: Leg parameters (their ``hydraulics.cylinder``: bore, rod, supply and return
            pressure).

    Returns:
        (pull, push), both > 0: p_s A_ann - p_r A_cap (annulus side, the force is -pull) and
        p_s A_cap - p_r A_ann (cap side, +push) [N]. For the defaults (32 mm bore, 20 mm rod,
        21 MPa) 10.29 kN and 16.89 kN.
    """
    cylinder = params.hydraulics.cylinder
    return cylinder.max_retract_force_n, cylinder.max_extend_force_n


def relative_angles(pose: LegPose) -> dict[str, np.ndarray]:
    """Child-minus-parent angle of every revolute joint of the leg plane and the swing barrel [rad].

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
    """The relative angle of every revolute joint at the reference pose [rad].

    The reference pose is where each joint's coordinate is 0.

    Args:
        params: Leg parameters.
    """
    return {
        name: float(value[0]) for name, value in relative_angles(reference_pose(params)).items()
    }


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


def build_tree(params: LegParameters) -> tuple[list[Link], list[Joint]]:
    """Links and joints of the leg's spanning tree (root: the hip mount).

    Args:
        params: Leg parameters (geometry, limits, inertia).

    Returns:
        (links, joints): the frame links, cylinders and pantograph, then the massless frames;
        the revolute joints, the prismatic ones, then the fixed joints of the massless frames.
    """
    ref = reference_frames(params)
    frames = massless_frames(params, ref)
    joints = [
        *revolute_joints(params, ref),
        *prismatic_joints(params),
        *(
            Joint(f"{frame}_fixed", "fixed", parent, frame, xyz)
            for frame, (parent, xyz) in frames.items()
        ),
    ]
    links = [
        *frame_links(params, ref),
        *cylinder_links(params),
        *pantograph_links(params),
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

    def point(v: npt.ArrayLike) -> tuple[float, float, float]:
        return xyz_tuple(s @ np.asarray(v, dtype=float))

    new_joints = []
    for j in joints:
        axis = np.asarray(j.axis, dtype=float)
        axis = -(s @ axis) if j.kind == "revolute" else s @ axis
        new_joints.append(
            Joint(
                j.name,
                j.kind,
                j.parent,
                j.child,
                point(j.xyz),
                s @ j.rotation @ s,
                xyz_tuple(axis + 0.0),
                j.lower,
                j.upper,
            )
        )
    new_links = []
    for link in links:
        inertial = None
        if link.inertial is not None:
            i = link.inertial
            inertial = Inertial(i.mass, point(i.com), i.principal, s @ i.rotation @ s)
        visuals = tuple(
            Visual(v.shape, v.size, point(v.xyz), v.material, v.angle) for v in link.visuals
        )
        collisions = tuple(
            Visual(v.shape, v.size, point(v.xyz), v.material, v.angle) for v in link.collisions
        )
        new_links.append(Link(link.name, inertial, visuals, collisions))
    return new_links, new_joints


def prefix_tree(
    links: list[Link], joints: list[Joint], prefix: str
) -> tuple[list[Link], list[Joint]]:
    """Prefix every link and joint name with ``prefix`` (e.g. ``"lf_"``)."""
    new_links = [
        Link(prefix + link.name, link.inertial, link.visuals, link.collisions) for link in links
    ]
    new_joints = [
        Joint(
            prefix + j.name,
            j.kind,
            prefix + j.parent,
            prefix + j.child,
            j.xyz,
            j.rotation,
            j.axis,
            j.lower,
            j.upper,
        )
        for j in joints
    ]
    return new_links, new_joints
