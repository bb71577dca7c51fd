"""The XML pieces of the generated MJCF: numbers, poses, bodies, actuators, sensors.

The MJCF is the one :mod:`leg_pin.model.mjcf` writes.

Every number is written in one canonical form (:func:`~leg_pin.model._numbers.num`);
:class:`TreeWriter` nests a spanning tree's ``<body>`` elements placed at given joint values,
massless frames as sites.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from ..errors import ModelFileError
from ._numbers import ZERO_BELOW, num, vec
from .description import (
    FOOT_RADIUS_M,
    MATERIALS,
    Inertial,
    Joint,
    Link,
    Visual,
    cylinder_force_range_n,
)
from .mjcf_settings import (
    COLLISION_GROUP,
    CONTACT_SOLREF,
    FOOT_FRICTION,
    FORCE_GROUP,
    FRICTION_CONE,
    IMPRATIO,
    LOOP_SOLIMP,
    PRECISE,
    SERVO_GROUP,
    TOUCH_MARGIN_M,
    VISUAL_GROUP,
    SimulationSettings,
)
from .params import LegParameters
from .quadruped_description import LEG_NAMES, TRUNK_LINK

#: The inertial written on a massless body (MuJoCo refuses a zero ``fullinertia``, not a zero
#: diagonal).
_MASSLESS = '<inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>'


def quat_from_matrix(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd).

    Its first component over 1e-12 is positive.
    """
    r = np.asarray(rotation, dtype=float)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = np.array(
            [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
        )
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = np.array(
            [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
        )
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = np.array(
            [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
        )
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = np.array(
            [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
        )
    q /= np.linalg.norm(q)
    # q and -q are the same rotation: the first component that is not a residue is made positive (a
    # half-turn has w = 0 up to a residue whose sign differs between machines).
    lead = next((c for c in q if abs(c) >= ZERO_BELOW), 1.0)
    return -q if lead < 0.0 else q


def axis_rotation(axis: npt.ArrayLike, angle: float) -> np.ndarray:
    """Rotation by ``angle`` [rad] about the unit vector ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def pose_attrs(pos: Iterable[float], rotation: np.ndarray | None) -> str:
    text = f'pos="{vec(pos)}"'
    if rotation is not None and not np.array_equal(rotation, np.eye(3)):
        text += f' quat="{vec(quat_from_matrix(rotation))}"'
    return text


def geom(v: Visual) -> str:
    common = f'class="visual" material="{v.material}"'
    if v.shape == "cylinder_x":
        radius, x0, x1 = v.size
        c, s = math.cos(v.angle), math.sin(v.angle)
        a = (v.xyz[0] + x0 * c, v.xyz[1], v.xyz[2] + x0 * s)
        b = (v.xyz[0] + x1 * c, v.xyz[1], v.xyz[2] + x1 * s)
        return f'<geom type="cylinder" size="{num(radius)}" fromto="{vec(a)} {vec(b)}" {common}/>'
    if v.shape == "box":
        return (
            f'<geom type="box" size="{vec(0.5 * np.asarray(v.size))}" pos="{vec(v.xyz)}" {common}/>'
        )
    if v.shape == "sphere":
        return f'<geom type="sphere" size="{num(v.size[0])}" pos="{vec(v.xyz)}" {common}/>'
    raise ModelFileError(
        f"unknown visual shape {v.shape!r}"
    )  # pragma: no cover - guarded by the description


def inertial(i: Inertial) -> str:
    tensor = i.rotation @ np.diag(i.principal) @ i.rotation.T
    full = (tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2])
    return f'<inertial pos="{vec(i.com)}" mass="{num(i.mass)}" fullinertia="{vec(full)}"/>'


def is_frame(link: Link, joint: Joint) -> bool:
    """A massless, geometry-free link on a fixed joint: a site of its parent body."""
    return joint.kind == "fixed" and link.inertial is None and not link.visuals


class TreeWriter:
    """Nested ``<body>`` elements of a spanning tree, the bodies placed at given joint values."""

    def __init__(
        self, links: list[Link], joints: list[Joint], values: dict[str, float], foot_links: set[str]
    ):
        self.links = {link.name: link for link in links}
        self.children: dict[str, list[Joint]] = {}
        for joint in joints:
            self.children.setdefault(joint.parent, []).append(joint)
        self.values = values
        self.foot_links = foot_links
        #: Moving joints in the order MuJoCo numbers their qpos (the order they are written).
        self.joint_order: list[str] = []

    def body(
        self,
        link_name: str,
        pos: Iterable[float],
        rotation: np.ndarray | None,
        indent: str,
        extra: list[str] | None = None,
    ) -> list[str]:
        link = self.links[link_name]
        inner = indent + "  "
        lines = [f'{indent}<body name="{link_name}" {pose_attrs(pos, rotation)}>']
        lines += [inner + line for line in extra or []]
        # A massless body gets an explicit zero <inertial>: Pinocchio's MJCF parser needs one on
        # every body when inertiafromgeom="false"; MuJoCo reads it as the massless body it is.
        lines.append(inner + (inertial(link.inertial) if link.inertial else _MASSLESS))
        lines += [inner + geom(v) for v in link.visuals]
        if link_name in self.foot_links:
            lines += [
                f'{inner}<geom name="{link_name}_contact" class="collision" type="sphere" '
                f'size="{num(FOOT_RADIUS_M)}" '
                f'material="foot" condim="3" solref="{vec(CONTACT_SOLREF)}" '
                f'friction="{num(FOOT_FRICTION)} 0.005 0.0001"/>',
                f'{inner}<site name="{link_name}_touch" type="sphere" '
                f'size="{num(FOOT_RADIUS_M + TOUCH_MARGIN_M)}" group="4"/>',
            ]
        for joint in self.children.get(link_name, []):
            child = self.links[joint.child]
            if is_frame(child, joint):
                lines.append(
                    f'{inner}<site name="{child.name}" pos="{vec(joint.xyz)}" '
                    'size="0.008" group="3"/>'
                )
                continue
            lines += self._child(joint, inner)
        lines.append(f"{indent}</body>")
        return lines

    def _child(self, joint: Joint, indent: str) -> list[str]:
        rotation, pos = np.asarray(joint.rotation, dtype=float), np.asarray(joint.xyz, dtype=float)
        if joint.kind == "fixed":
            return self.body(joint.child, pos, rotation, indent)
        value = float(self.values[joint.name])
        axis = np.asarray(joint.axis, dtype=float)
        if joint.kind == "revolute":
            placed_rotation, placed_pos = rotation @ axis_rotation(axis, value), pos
            kind = "hinge"
        else:
            placed_rotation, placed_pos = rotation, pos + rotation @ (axis * value)
            kind = "slide"
        self.joint_order.append(joint.name)
        limit = f'limited="true" range="{num(joint.lower)} {num(joint.upper)}"'
        element = (
            f'<joint name="{joint.name}" type="{kind}" axis="{vec(axis)}" '
            f'ref="{num(value)}" {limit}/>'
        )
        return self.body(joint.child, placed_pos, placed_rotation, indent, [element])


def option(gravity: float, settings: SimulationSettings = PRECISE) -> str:
    """The ``<option>`` element of a variant (``jacobian`` written only when not MuJoCo's auto).

    Args:
        gravity: Gravitational acceleration [m/s^2].
        settings: The variant's step, integrator, Jacobian and solver.
    """
    s = settings
    jacobian = "" if s.jacobian == "auto" else f'jacobian="{s.jacobian}" '
    return (
        f'  <option timestep="{num(s.timestep_s)}" integrator="{s.integrator}" '
        f'gravity="0 0 {num(-gravity)}" {jacobian}'
        f'solver="{s.solver}" iterations="{s.iterations}" tolerance="{num(s.tolerance)}" '
        f'cone="{FRICTION_CONE}" impratio="{num(IMPRATIO)}" '
        f'actuatorgroupdisable="{FORCE_GROUP}"/>'
    )


def header(
    model: str, comment: str, gravity: float, settings: SimulationSettings = PRECISE
) -> list[str]:
    lines = [
        "<!-- Generated by scripts/generate_urdf.py from leg_pin/data/*.yaml: do not edit. -->",
        f"<!-- {comment} -->",
        f'<mujoco model="{model}">',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        option(gravity, settings),
        '  <visual><global offwidth="1280" offheight="960"/></visual>',
        "  <default>",
        f'    <equality solref="{vec(settings.loop_solref)}" solimp="{vec(LOOP_SOLIMP)}"/>',
        '    <default class="visual"><geom contype="0" conaffinity="0" '
        f'group="{VISUAL_GROUP}"/></default>',
        '    <default class="collision"><geom contype="1" conaffinity="0" '
        f'group="{COLLISION_GROUP}"/></default>',
        "  </default>",
        "  <asset>",
    ]
    lines += [
        f'    <material name="{name}" rgba="{vec(rgba)}"/>' for name, rgba in MATERIALS.items()
    ]
    lines.append("  </asset>")
    return lines


def equalities(loops: Iterable[tuple[str, str]]) -> list[str]:
    lines = [
        "  <!-- One site-to-site connect per loop (both sites on the same physical pin). "
        "solref/solimp in <default>: time constant 2 timesteps, impedance d = 0.9999 "
        "(MuJoCo's cap): the stiffest soft constraint. -->",
        "  <equality>",
    ]
    lines += [f'    <connect name="{a}__{b}" site1="{a}" site2="{b}"/>' for a, b in loops]
    lines.append("  </equality>")
    return lines


def servo_ctrlrange_m(params: LegParameters) -> tuple[float, float]:
    """A servo's control range: the usable stroke, ``(stroke_min, stroke_max)`` [m].

    ctrl = target length.

    Args:
        params: Leg parameters (the stroke limits).
    """
    return params.limits.stroke_min, params.limits.stroke_max


def actuators(
    cylinders: list[str], params: LegParameters, settings: SimulationSettings = PRECISE
) -> list[str]:
    kp, kv = settings.servo_kp_n_per_m, settings.servo_kv_n_s_per_m
    pull, push = cylinder_force_range_n(params)
    force_range = f"{num(-pull)} {num(push)}"
    force = f'forcerange="{force_range}"'
    c = params.hydraulics.cylinder
    pressures = f"{c.supply_pa / 1e6:g} MPa" + (
        f" supply, {c.return_pa / 1e6:g} MPa return" if c.return_pa else ""
    )
    lines = [
        f"  <!-- Per cylinder: <joint>_servo (group {SERVO_GROUP}, on by default), ctrl = target "
        "length [m] within the usable stroke, force = kp (ctrl - l) - kv ldot, "
        f"kp = {num(kp)} N/m, kv = {num(kv)} N s/m; "
        f"<joint>_force (group {FORCE_GROUP}, off by default), ctrl = force [N]. Force range: the "
        f"hydraulic cylinder ({c.bore_m * 1e3:g} mm bore, {c.rod_m * 1e3:g} mm rod, "
        f"{pressures}). Pure force control instead: "
        f'<option actuatorgroupdisable="{SERVO_GROUP}"/> '
        f"(model.opt.disableactuator = 1 << {SERVO_GROUP}). -->",
        "  <actuator>",
    ]
    for name in cylinders:
        lines.append(
            f'    <motor name="{name}_force" joint="{name}" group="{FORCE_GROUP}" gear="1" '
            f'ctrlrange="{force_range}" {force}/>'
        )
    for name in cylinders:
        lines.append(
            f'    <general name="{name}_servo" joint="{name}" group="{SERVO_GROUP}" '
            f'gaintype="fixed" biastype="affine" gainprm="{num(kp)}" '
            f'biasprm="0 {num(-kp)} {num(-kv)}" '
            f'ctrlrange="{vec(servo_ctrlrange_m(params))}" {force}/>'
        )
    lines.append("  </actuator>")
    return lines


def cylinder_sensors(cylinders: list[str]) -> list[str]:
    lines = []
    for name in cylinders:
        lines += [
            f'    <jointpos name="{name}_jointpos" joint="{name}"/>',
            f'    <jointvel name="{name}_jointvel" joint="{name}"/>',
            f'    <jointactuatorfrc name="{name}_actuatorfrc" joint="{name}"/>',
        ]
    return lines


def key(name: str, qpos: list[float], ctrl: list[float]) -> str:
    return f'    <key name="{name}" qpos="{vec(qpos)}" ctrl="{vec(ctrl)}"/>'


def servo_ctrl(cylinders: list[str], pose: dict[str, float]) -> list[float]:
    """The ``ctrl`` of every actuator holding ``pose``.

    The force actuators' 0 [N], then the servos' lengths [m].
    """
    return [0.0] * len(cylinders) + [pose[name] for name in cylinders]


def quadruped_sensors(cylinders: list[str]) -> list[str]:
    return [
        "  <sensor>",
        f'    <framequat name="{TRUNK_LINK}_framequat" objtype="site" objname="{TRUNK_LINK}_imu"/>',
        f'    <gyro name="{TRUNK_LINK}_gyro" site="{TRUNK_LINK}_imu"/>',
        f'    <accelerometer name="{TRUNK_LINK}_accelerometer" site="{TRUNK_LINK}_imu"/>',
        f'    <velocimeter name="{TRUNK_LINK}_velocimeter" site="{TRUNK_LINK}_imu"/>',
        *(f'    <touch name="{leg}_foot_touch" site="{leg}_foot_touch"/>' for leg in LEG_NAMES),
        *cylinder_sensors(cylinders),
        "  </sensor>",
    ]
