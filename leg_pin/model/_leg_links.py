"""The parts of the leg's spanning tree, built at the reference pose.

See :func:`~leg_pin.model.description.build_tree`.

The reference pose seen from each planar body's frame, the revolute and prismatic joints, the
massless frames on the mechanism points, and the links with their inertia and visuals: the frame
and cranks, the three cylinders (barrel and piston rod), the pantograph and the foot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._tree import (
    BARREL_RADIUS_M,
    FOOT_RADIUS_M,
    LINK_RADIUS_M,
    PISTON_RADIUS_M,
    PLANAR_JOINTS,
    Inertial,
    Joint,
    Link,
    Visual,
    body_angles,
    in_plane_rotation,
    reference_pose,
    xyz_tuple,
)
from .params import AxialBody, LegParameters


def _rot_x(roll: float) -> np.ndarray:
    """Rotation about +x by ``roll`` [rad]."""
    c, s = math.cos(roll), math.sin(roll)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(yaw: float) -> np.ndarray:
    """Rotation about +z by ``yaw`` [rad]."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


#: The three cylinders: (name, barrel link, rod link), in the order of ACTUATED_JOINTS.
CYLINDER_LINKS = (
    ("upper", "barrel_upper", "rod_upper"),
    ("lower", "barrel_lower", "rod_lower"),
    ("swing", "barrel_swing", "rod_swing"),
)


@dataclass(frozen=True)
class _ReferenceFrames:
    """The reference pose seen from the planar bodies' frames.

    Attributes:
        points: Mechanism point -> its position at the reference pose, hip frame = leg frame, (3,)
            [m].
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
        return xyz_tuple(in_plane_rotation(self.angles[body]).T @ (point - self.origins[body]))


def reference_frames(params: LegParameters) -> _ReferenceFrames:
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


def revolute_joints(params: LegParameters, ref: _ReferenceFrames) -> list[Joint]:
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
    swing_rotation = _rot_x(ref.angles["barrel_swing"]) @ _rot_z(
        0.5 * math.pi
    )  # x along N->K, -y along +X
    joints.append(
        Joint(
            "barrel_swing_joint",
            "revolute",
            "hip_mount",
            "barrel_swing",
            xyz_tuple(ref.points["N"]),
            rotation=swing_rotation,
            lower=-math.pi,
            upper=math.pi,
        )
    )
    return joints


def prismatic_joints(params: LegParameters) -> list[Joint]:
    """The three cylinders and the foot's slide.

    Cylinders: barrel -> rod, coordinate = pivot-to-pivot length.
    """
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


def massless_frames(
    params: LegParameters, ref: _ReferenceFrames
) -> dict[str, tuple[str, tuple[float, float, float]]]:
    """Massless frames on fixed joints, loop ends and named mechanism points.

    name -> (parent link, origin [m]).
    """
    g, pts, local = params.geometry, ref.points, ref.local
    return {
        "point_O": ("leg_frame", (0.0, 0.0, 0.0)),
        "point_B": ("leg_frame", xyz_tuple(pts["B"])),
        "point_C": ("leg_frame", xyz_tuple(pts["C"])),
        "point_M": ("leg_frame", xyz_tuple(pts["M"])),
        "K_on_leg_frame": ("leg_frame", xyz_tuple(pts["K"])),
        "point_N": ("hip_mount", xyz_tuple(pts["N"])),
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


def _axial(body: AxialBody, x_com: float) -> Inertial:
    """Inertia of a slender body along its frame's x-axis, centre of mass at x_com [m]."""
    return Inertial(body.mass, (x_com, 0.0, 0.0), (body.i_axial, body.i_t, body.i_t))


def frame_links(params: LegParameters, ref: _ReferenceFrames) -> list[Link]:
    """The hip mount, the leg frame and the two cranks (AOF, ODE)."""
    g, m = params.geometry, params.inertia
    pts = ref.points
    crank_aof_f = ref.local("crank_aof", pts["F"])
    crank_ode_e = ref.local("crank_ode", pts["E"])

    def crank(arm_xyz: tuple[float, float, float]) -> Inertial:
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
                Visual("sphere", (0.03,), xyz_tuple(pts["C"]), "frame"),
                Visual("sphere", (0.03,), xyz_tuple(pts["B"]), "frame"),
                Visual(
                    "cylinder_x", (0.015, 0.0, g.l7), xyz_tuple(pts["M"]), "frame", 0.5 * math.pi
                ),
                Visual(
                    "cylinder_x",
                    (0.015, 0.0, g.l3),
                    xyz_tuple(pts["C"]),
                    "frame",
                    math.pi - g.theta3,
                ),
            ),
        ),
        Link(
            "crank_aof",
            crank(crank_aof_f),
            (
                Visual("cylinder_x", (r_link, 0.0, g.l1), material="crank"),
                Visual(
                    "cylinder_x",
                    (r_link, 0.0, g.l),
                    material="crank",
                    angle=math.atan2(crank_aof_f[2], crank_aof_f[0]),
                ),
            ),
        ),
        Link(
            "crank_ode",
            crank(crank_ode_e),
            (
                Visual("cylinder_x", (r_link, 0.0, g.l5), material="crank"),
                Visual(
                    "cylinder_x",
                    (r_link, 0.0, g.l),
                    material="crank",
                    angle=math.atan2(crank_ode_e[2], crank_ode_e[0]),
                ),
            ),
        ),
    ]


def cylinder_links(params: LegParameters) -> list[Link]:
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


def pantograph_links(params: LegParameters) -> list[Link]:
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
        Link(
            "guide_collar",
            _axial(m.collar, 0.0),
            (Visual("cylinder_x", (0.022, -0.03, 0.03), material="collar"),),
        ),
        Link(
            "foot",
            _axial(m.foot, 0.0),
            (
                Visual(
                    "cylinder_x", (0.01, -2 * g.l * math.cos(lim.theta_max), 0.0), material="piston"
                ),
                Visual("sphere", (FOOT_RADIUS_M,), material="foot"),
            ),
            # The foot is the only link of the leg that touches anything: the mechanism's own links
            # never reach each other outside the assembly mode, and would collide at every shared
            # pin.
            (Visual("sphere", (FOOT_RADIUS_M,), material="foot"),),
        ),
    ]
