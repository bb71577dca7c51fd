"""Serialise the leg's and the quadruped's description as MuJoCo MJCF, loops closed by site connects.

The MJCF is written from the same :mod:`leg_pin.model.description` objects as the URDF, with
every number as Python's ``repr`` (MuJoCo's own writers keep 6 significant digits, which opens
the loops by ~1e-6 m). Conventions:

* Joint names are the URDF's; joint coordinates are the URDF's (and Pinocchio's) too: revolute
  angles from the reference pose, prismatic coordinates as lengths. Each joint's ``ref`` is its
  value in the *stance pose* (foot at (0, 0, -nominal_height) in the hip frame) and the bodies
  are placed at that pose, so ``qpos0`` is the stance pose with every loop closed.
* Massless frames of the URDF (loop ends, mechanism points) are sites of their parent body, named
  as the URDF's frame links; each loop is one ``<equality><connect site1 site2>``.
* Each robot file (``hybrid_leg.xml``, ``quadruped.xml``) holds the robot alone, as in MuJoCo
  Menagerie; ``scene_hybrid_leg.xml`` / ``scene_quadruped.xml`` include it and add the ground plane
  and a light. Every body carries an explicit ``<inertial>`` (massless ones mass 0), so
  Pinocchio's MJCF parser reads the files too.
* ``<keyframe>``: ``stance`` (= ``qpos0``, every servo ctrl 0) and, on the quadruped,
  ``trot_start`` (the default trot's first instant, every foot on the ground, servos holding it).
* ``solref``/``solimp`` of the loops: time constant 2 timesteps (the smallest MuJoCo allows) and
  impedance d = 0.9999 (MuJoCo's cap): the stiffest soft constraint MuJoCo offers. The loops
  still yield by (1 - d) of the constraint force's share: this is what limits the accuracy of
  forces simulated in MuJoCo (see the README).
* Each cylinder joint has two actuators: ``<joint>_force``, a force actuator (ctrl = force [N])
  within the hydraulic force range (32 mm bore, 20 mm rod, 21 MPa: pull 10.3 kN, push 16.9 kN),
  and ``<joint>_servo``, a stiff position servo with ctrl = target length minus the stance length
  [m] (so ctrl = 0 holds the stance), force = kp (ctrl + l_stance - l) - kv ldot, same force range,
  ``ctrlrange`` = the usable stroke (stroke_min - l_stance .. stroke_max - l_stance). The force
  actuators are actuator group :data:`FORCE_GROUP`, the servos :data:`SERVO_GROUP`: MuJoCo's
  ``<option actuatorgroupdisable="2"/>`` (``model.opt.disableactuator = 1 << SERVO_GROUP``;
  ``leg_pin.loaders.mujoco.load_mujoco(..., actuation="force")``) switches the servos off.
* Only the feet (a sphere at each foot point I) and the quadruped's trunk touch the ground
  plane; the other links never collide with each other or the ground (visual geoms have
  contype = conaffinity = 0; contact geoms contype 1, conaffinity 0, the ground contype 0,
  conaffinity 1, so robot geoms never collide with each other). Foot contacts: friction 1,
  ``solref`` = (0.004 s, 1), so a standing foot sinks ~0.5 mm; elliptic friction cones with
  ``impratio`` 100 (:data:`FRICTION_CONE`, :data:`IMPRATIO`), so a stance foot does not creep.
* Joint limits are the URDF's: the cylinders' strokes, the hip roll and the foot slide, and
  +-pi on the passive revolute joints (no stop within one turn).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._atomic import write_atomic
from ..errors import ModelFileError, WorkspaceError
from .description import (
    ACTUATED_JOINTS,
    FOOT_FRAME,
    FOOT_RADIUS_M,
    LOOP_CLOSURES,
    MATERIALS,
    PULL_FORCE_N,
    PUSH_FORCE_N,
    ROOT_LINK,
    Inertial,
    Joint,
    Link,
    Visual,
    build_tree,
    joint_values,
)
from .kinematics import inverse_kinematics
from .params import LegParameters, default_parameters
from .quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    TRUNK_LINK,
    QuadrupedParameters,
    build_quadruped_tree,
    is_mirrored,
    load_quadruped_parameters,
    quadruped_actuated_joints,
    quadruped_loops,
)

MJCF_LEG_NAME = "hybrid_leg.xml"
MJCF_QUADRUPED_NAME = "quadruped.xml"
#: Robot file name -> its scene file name (ground plane and light; includes the robot file).
SCENE_NAMES = {MJCF_LEG_NAME: "scene_hybrid_leg.xml", MJCF_QUADRUPED_NAME: "scene_quadruped.xml"}
#: Actuator groups: the force actuators and the position servos (``actuatorgroupdisable`` bits).
FORCE_GROUP, SERVO_GROUP = 1, 2
#: Simulation timestep [s] and integrator (semi-implicit Euler). The servos below are stable at this
#: step with a margin of 2 in kv dt (kv = 2e6 N s/m diverged on the swing cylinder at 5e-5 s);
#: ``implicitfast`` diverged with stiff servos at 1e-4 s and 5e-5 s.
TIMESTEP_S = 5.0e-5
INTEGRATOR = "Euler"
#: Loop-connect solref (time constant [s], damping ratio): 2 timesteps, critically damped.
LOOP_SOLREF = (2.0 * TIMESTEP_S, 1.0)
#: Loop-connect solimp (d0, d_width, width [m], midpoint, power): d = 0.9999 everywhere.
LOOP_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
#: Position-servo stiffness [N/m] and damping [N s/m] of every cylinder. The stiffness is what limits
#: the virtual prototype's accuracy: under a force F a cylinder lags its target by F / kp (8 kN in
#: stance: 8 um, ~0.1 mm at the foot); the loops' softness changes the forces by far less.
SERVO_KP_N_PER_M = 1.0e9
SERVO_KV_N_S_PER_M = 1.0e6
#: The foot's touch-sensor site reaches this far beyond its contact sphere [m].
TOUCH_MARGIN_M = 0.005
#: Foot-ground friction coefficient (rubber on concrete).
FOOT_FRICTION = 1.0
#: Friction cone and the frictional-to-normal impedance ratio of every contact. With MuJoCo's default
#: pyramidal cone and impratio 1 a foot's friction acts like a damper: its contact point creeps in
#: proportion to the tangential force (18 mm/s at 120 N, measured on a force-controlled stance foot),
#: which no rubber foot on concrete does. An elliptic cone with impratio 100 (the setting of MuJoCo
#: Menagerie's legged robots) makes friction nearly rigid: the walk's stance-foot slip fell from
#: 6.5 mm to 0.14 mm (straight, step 0.3 m), measured side by side.
FRICTION_CONE = "elliptic"
IMPRATIO = 100.0
#: Foot-ground contact solref (time constant [s], damping ratio): MuJoCo's default 0.02 s lets a
#: foot sink ~12 mm under its 600 N; 0.004 s, ~0.5 mm.
CONTACT_SOLREF = (0.004, 1.0)
#: Step of the trot whose first instant is the quadruped's ``trot_start`` keyframe [m]: the default
#: trot's of the ``quadruped`` and ``energy`` commands (straight, the paper's Fig. 6b).
TROT_START_STEP_M = 0.6


#: The inertial written on a massless body (MuJoCo refuses a zero ``fullinertia``, not a zero diagonal).
_MASSLESS = '<inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>'


def _num(value: float) -> str:
    text = repr(float(value))
    return "0" if text in ("-0.0", "0.0") else text


def _vec(values) -> str:
    return " ".join(_num(v) for v in values)


def quat_from_matrix(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0 (Shepperd's method)."""
    r = np.asarray(rotation, dtype=float)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = np.array([0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s])
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = np.array([(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s])
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = np.array([(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s])
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = np.array([(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s])
    q /= np.linalg.norm(q)
    return -q if q[0] < 0.0 else q


def _axis_rotation(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` [rad] about the unit vector ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def _pose_attrs(pos, rotation: np.ndarray | None) -> str:
    text = f'pos="{_vec(pos)}"'
    if rotation is not None and not np.array_equal(rotation, np.eye(3)):
        text += f' quat="{_vec(quat_from_matrix(rotation))}"'
    return text


def _geom(v: Visual) -> str:
    common = f'material="{v.material}" contype="0" conaffinity="0" group="1"'
    if v.shape == "cylinder_x":
        radius, x0, x1 = v.size
        c, s = math.cos(v.angle), math.sin(v.angle)
        a = (v.xyz[0] + x0 * c, v.xyz[1], v.xyz[2] + x0 * s)
        b = (v.xyz[0] + x1 * c, v.xyz[1], v.xyz[2] + x1 * s)
        return f'<geom type="cylinder" size="{_num(radius)}" fromto="{_vec(a)} {_vec(b)}" {common}/>'
    if v.shape == "box":
        return f'<geom type="box" size="{_vec(0.5 * np.asarray(v.size))}" pos="{_vec(v.xyz)}" {common}/>'
    if v.shape == "sphere":
        return f'<geom type="sphere" size="{_num(v.size[0])}" pos="{_vec(v.xyz)}" {common}/>'
    raise ModelFileError(f"unknown visual shape {v.shape!r}")  # pragma: no cover - guarded by the description


def _inertial(i: Inertial) -> str:
    tensor = i.rotation @ np.diag(i.principal) @ i.rotation.T
    full = (tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2])
    return f'<inertial pos="{_vec(i.com)}" mass="{_num(i.mass)}" fullinertia="{_vec(full)}"/>'


def _is_frame(link: Link, joint: Joint) -> bool:
    """A massless, geometry-free link on a fixed joint: a site of its parent body."""
    return joint.kind == "fixed" and link.inertial is None and not link.visuals


class _TreeWriter:
    """Nested ``<body>`` elements of a spanning tree, the bodies placed at given joint values."""

    def __init__(self, links: list[Link], joints: list[Joint], values: dict[str, float], foot_links: set[str]):
        self.links = {link.name: link for link in links}
        self.children: dict[str, list[Joint]] = {}
        for joint in joints:
            self.children.setdefault(joint.parent, []).append(joint)
        self.values = values
        self.foot_links = foot_links
        #: Moving joints in the order MuJoCo numbers their qpos (the order they are written).
        self.joint_order: list[str] = []

    def body(self, link_name: str, pos, rotation, indent: str, extra: list[str] | None = None) -> list[str]:
        link = self.links[link_name]
        inner = indent + "  "
        lines = [f'{indent}<body name="{link_name}" {_pose_attrs(pos, rotation)}>']
        lines += [inner + line for line in extra or []]
        # A massless body gets an explicit zero <inertial>: Pinocchio's MJCF parser needs one on every
        # body when inertiafromgeom="false"; MuJoCo reads it as the massless body it is.
        lines.append(inner + (_inertial(link.inertial) if link.inertial else _MASSLESS))
        lines += [inner + _geom(v) for v in link.visuals]
        if link_name in self.foot_links:
            lines += [
                f'{inner}<geom name="{link_name}_contact" type="sphere" size="{_num(FOOT_RADIUS_M)}" '
                f'material="foot" contype="1" conaffinity="0" condim="3" solref="{_vec(CONTACT_SOLREF)}" '
                f'friction="{_num(FOOT_FRICTION)} 0.005 0.0001"/>',
                f'{inner}<site name="{link_name}_touch" type="sphere" size="{_num(FOOT_RADIUS_M + TOUCH_MARGIN_M)}" '
                'group="4"/>',
            ]
        for joint in self.children.get(link_name, []):
            child = self.links[joint.child]
            if _is_frame(child, joint):
                lines.append(f'{inner}<site name="{child.name}" pos="{_vec(joint.xyz)}" size="0.008" group="3"/>')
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
            placed_rotation, placed_pos = rotation @ _axis_rotation(axis, value), pos
            kind = "hinge"
        else:
            placed_rotation, placed_pos = rotation, pos + rotation @ (axis * value)
            kind = "slide"
        self.joint_order.append(joint.name)
        limit = f'limited="true" range="{_num(joint.lower)} {_num(joint.upper)}"'
        element = f'<joint name="{joint.name}" type="{kind}" axis="{_vec(axis)}" ref="{_num(value)}" {limit}/>'
        return self.body(joint.child, placed_pos, placed_rotation, indent, [element])


def stance_joint_values(params: LegParameters) -> dict[str, float]:
    """Every moving joint's coordinate with the foot at the stance point (0, 0, -nominal_height) [rad or m].

    Raises:
        WorkspaceError: The stance point is outside the leg's workspace: MuJoCo cannot assemble the leg there.
    """
    foot = np.array([[0.0, 0.0, -params.nominal_height]])
    try:
        pose = inverse_kinematics(foot, params)
    except WorkspaceError as exc:
        raise WorkspaceError(
            f"cannot assemble the leg for MuJoCo at its stance pose (foot at (0, 0, {-params.nominal_height!r}) m): "
            f"{exc}"
        ) from exc
    return {name: float(v[0]) for name, v in joint_values(pose, params).items()}


def _header(model: str, comment: str, gravity: float) -> list[str]:
    lines = [
        "<!-- Generated by scripts/generate_urdf.py from leg_pin/data/*.yaml: do not edit. -->",
        f"<!-- {comment} -->",
        f'<mujoco model="{model}">',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="{_num(TIMESTEP_S)}" integrator="{INTEGRATOR}" gravity="0 0 {_num(-gravity)}" '
        f'solver="Newton" iterations="100" tolerance="1e-12" cone="{FRICTION_CONE}" impratio="{_num(IMPRATIO)}"/>',
        '  <visual><global offwidth="1280" offheight="960"/></visual>',
        "  <default>",
        f'    <equality solref="{_vec(LOOP_SOLREF)}" solimp="{_vec(LOOP_SOLIMP)}"/>',
        "  </default>",
        "  <asset>",
    ]
    lines += [f'    <material name="{name}" rgba="{_vec(rgba)}"/>' for name, rgba in MATERIALS.items()]
    lines.append("  </asset>")
    return lines


def _equalities(loops) -> list[str]:
    lines = [
        "  <!-- One site-to-site connect per loop (both sites on the same physical pin). solref/solimp in <default>: "
        "time constant 2 timesteps, impedance d = 0.9999 (MuJoCo's cap): the stiffest soft constraint. -->",
        "  <equality>",
    ]
    lines += [f'    <connect name="{a}__{b}" site1="{a}" site2="{b}"/>' for a, b in loops]
    lines.append("  </equality>")
    return lines


def servo_ctrlrange_m(params: LegParameters, stance_length_m: float) -> tuple[float, float]:
    """A servo's control range: the usable stroke relative to the stance length [m].

    Args:
        params: Leg parameters (the stroke limits).
        stance_length_m: The cylinder's length at the stance [m].
    """
    return params.limits.stroke_min - stance_length_m, params.limits.stroke_max - stance_length_m


def _actuators(cylinders: list[str], stance: dict[str, float], params: LegParameters) -> list[str]:
    force = f'forcerange="{_num(-PULL_FORCE_N)} {_num(PUSH_FORCE_N)}"'
    lines = [
        f"  <!-- Per cylinder: <joint>_force (group {FORCE_GROUP}), ctrl = force [N]; <joint>_servo (group "
        f"{SERVO_GROUP}), ctrl = target length - stance length [m] within the usable stroke, force = kp (ctrl + "
        f"l_stance - l) - kv ldot, kp = {_num(SERVO_KP_N_PER_M)} N/m, kv = {_num(SERVO_KV_N_S_PER_M)} N s/m. "
        "Force range: the hydraulic cylinder (32 mm bore, 20 mm rod, 21 MPa). Pure force control: "
        f'<option actuatorgroupdisable="{SERVO_GROUP}"/> switches the servos off. -->',
        "  <actuator>",
    ]
    for name in cylinders:
        lines.append(
            f'    <motor name="{name}_force" joint="{name}" group="{FORCE_GROUP}" gear="1" '
            f'ctrlrange="{_num(-PULL_FORCE_N)} {_num(PUSH_FORCE_N)}" {force}/>'
        )
    for name in cylinders:
        l0 = stance[name]
        lines.append(
            f'    <general name="{name}_servo" joint="{name}" group="{SERVO_GROUP}" gaintype="fixed" biastype="affine" '
            f'gainprm="{_num(SERVO_KP_N_PER_M)}" biasprm="{_num(SERVO_KP_N_PER_M * l0)} {_num(-SERVO_KP_N_PER_M)} '
            f'{_num(-SERVO_KV_N_S_PER_M)}" ctrlrange="{_vec(servo_ctrlrange_m(params, l0))}" {force}/>'
        )
    lines.append("  </actuator>")
    return lines


def _cylinder_sensors(cylinders: list[str]) -> list[str]:
    lines = []
    for name in cylinders:
        lines += [
            f'    <jointpos name="{name}_jointpos" joint="{name}"/>',
            f'    <jointvel name="{name}_jointvel" joint="{name}"/>',
            f'    <jointactuatorfrc name="{name}_actuatorfrc" joint="{name}"/>',
        ]
    return lines


def _key(name: str, qpos: list[float], ctrl: list[float]) -> str:
    return f'    <key name="{name}" qpos="{_vec(qpos)}" ctrl="{_vec(ctrl)}"/>'


def _servo_ctrl(cylinders: list[str], stance: dict[str, float], pose: dict[str, float]) -> list[float]:
    """The ``ctrl`` of every actuator (force actuators first, then servos) holding ``pose``."""
    return [0.0] * len(cylinders) + [pose[name] - stance[name] for name in cylinders]


def build_leg_mjcf(params: LegParameters | None = None) -> str:
    """The single leg's MJCF text: hip mount fixed in the world, six loop connects, six actuators."""
    params = params or default_parameters()
    links, joints = build_tree(params)
    stance = stance_joint_values(params)
    writer = _TreeWriter(links, joints, stance, {FOOT_FRAME})
    lines = _header(
        "hybrid_leg",
        "Hybrid leg, hip mount fixed; loops as site connects; qpos0 = stance (foot at (0, 0, "
        f"-{_num(params.nominal_height)}) m). Hip frame: X forward, Z up, Y left, origin at the crank pivot O. "
        f"Ground and light: {SCENE_NAMES[MJCF_LEG_NAME]}.",
        params.gravity,
    )
    body = writer.body(ROOT_LINK, (0.0, 0.0, 0.0), None, "    ")
    cylinders = list(ACTUATED_JOINTS)
    lines += [
        "  <worldbody>",
        *body,
        "  </worldbody>",
        *_equalities(LOOP_CLOSURES),
        *_actuators(cylinders, stance, params),
        "  <sensor>",
        '    <framepos name="foot_pos" objtype="site" objname="I_on_foot"/>',
        '    <framelinvel name="foot_vel" objtype="site" objname="I_on_foot"/>',
        '    <framelinacc name="foot_acc" objtype="site" objname="I_on_foot"/>',
        f'    <touch name="{FOOT_FRAME}_touch" site="{FOOT_FRAME}_touch"/>',
        *_cylinder_sensors(cylinders),
        "  </sensor>",
        "  <keyframe>",
        _key("stance", [stance[name] for name in writer.joint_order], _servo_ctrl(cylinders, stance, stance)),
        "  </keyframe>",
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def quadruped_stance_height_m(params: QuadrupedParameters) -> float:
    """Trunk-centre height above the ground with every foot sphere touching it at the stance [m]."""
    return params.leg.nominal_height - params.hip_z + FOOT_RADIUS_M


def trot_start_feet(params: QuadrupedParameters) -> dict[str, tuple[float, float, float]]:
    """Each leg's foot in its hip frame at the default trot's first instant [m].

    The trot of :mod:`leg_pin.quadruped.trot` (straight, step :data:`TROT_START_STEP_M`) starts with
    lf + rh lifting off at the back of their stride and rf + lh touching down at its front; every
    foot is on the ground (z = -nominal height) and the trunk at rest.
    """
    half = 0.5 * TROT_START_STEP_M
    z = -params.leg.nominal_height
    return {leg: ((-half if leg in ("lf", "rh") else half), 0.0, z) for leg in LEG_NAMES}


def _quadruped_pose(params: QuadrupedParameters, feet: dict[str, tuple[float, float, float]]) -> dict[str, float]:
    """Every leg joint's coordinate with each foot at ``feet[leg]`` in its hip frame [rad or m]."""
    values = {}
    for leg in LEG_NAMES:
        foot = np.array([feet[leg]])
        if is_mirrored(leg):
            foot = foot @ MIRROR_Y  # a right leg is the mirrored single leg
        pose = inverse_kinematics(foot, params.leg)
        values.update({f"{leg}_{name}": float(v[0]) for name, v in joint_values(pose, params.leg).items()})
    return values


def _quadruped_sensors(cylinders: list[str]) -> list[str]:
    return [
        "  <sensor>",
        f'    <framequat name="{TRUNK_LINK}_framequat" objtype="site" objname="{TRUNK_LINK}_imu"/>',
        f'    <gyro name="{TRUNK_LINK}_gyro" site="{TRUNK_LINK}_imu"/>',
        f'    <accelerometer name="{TRUNK_LINK}_accelerometer" site="{TRUNK_LINK}_imu"/>',
        f'    <velocimeter name="{TRUNK_LINK}_velocimeter" site="{TRUNK_LINK}_imu"/>',
        *(f'    <touch name="{leg}_foot_touch" site="{leg}_foot_touch"/>' for leg in LEG_NAMES),
        *_cylinder_sensors(cylinders),
        "  </sensor>",
    ]


def build_quadruped_mjcf(params: QuadrupedParameters | None = None) -> str:
    """The quadruped's MJCF text: free trunk (standing at qpos0), 24 loop connects, 24 actuators."""
    params = params or load_quadruped_parameters()
    links, joints = build_quadruped_tree(params)
    leg_stance = stance_joint_values(params.leg)
    stance = {f"{leg}_{name}": value for leg in LEG_NAMES for name, value in leg_stance.items()}
    writer = _TreeWriter(links, joints, stance, {f"{leg}_foot" for leg in LEG_NAMES})
    height = quadruped_stance_height_m(params)
    trunk = [
        '<freejoint name="trunk_free"/>',
        f'<geom name="trunk_contact" type="box" size="{_vec(0.5 * np.asarray(params.trunk_size))}" '
        'material="trunk" contype="1" conaffinity="0" group="2"/>',
        f'<site name="{TRUNK_LINK}_imu" pos="0 0 0" size="0.01" group="4"/>',
    ]
    body = writer.body(TRUNK_LINK, (0.0, 0.0, height), None, "    ", trunk)
    cylinders = quadruped_actuated_joints()
    trot = _quadruped_pose(params, trot_start_feet(params))
    base = [0.0, 0.0, height, 1.0, 0.0, 0.0, 0.0]
    lines = _header(
        "hybrid_quadruped",
        "Quadruped on four hybrid legs: free trunk, loops as site connects, feet touching the ground z = 0 at qpos0 "
        f"(stance: feet {_num(params.leg.nominal_height)} m below the hips). Trunk frame: X forward, Z up, Y left. "
        f"Ground and light: {SCENE_NAMES[MJCF_QUADRUPED_NAME]}.",
        params.leg.gravity,
    )
    lines += [
        "  <worldbody>",
        *body,
        "  </worldbody>",
        *_equalities(quadruped_loops()),
        *_actuators(cylinders, stance, params.leg),
        *_quadruped_sensors(cylinders),
        "  <keyframe>",
        _key("stance", base + [stance[n] for n in writer.joint_order], _servo_ctrl(cylinders, stance, stance)),
        _key("trot_start", base + [trot[n] for n in writer.joint_order], _servo_ctrl(cylinders, stance, trot)),
        "  </keyframe>",
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def build_scene_mjcf(
    robot_file: str, ground_z_m: float, light_pos: str, light_dir: str, center: str, extent_m: float
) -> str:
    """A MuJoCo Menagerie style scene: the ground plane and a light, then the robot file included.

    Args:
        robot_file: The robot's MJCF file name (in the same folder).
        ground_z_m: Height of the ground plane in the world [m].
        light_pos: The directional light's position (``"x y z"`` [m]).
        light_dir: Its direction (``"x y z"``).
        center: Centre of the viewer's initial view (``"x y z"`` [m], ``<statistic center>``).
        extent_m: Size of the viewer's initial view [m] (``<statistic extent>``).
    """
    lines = [
        "<!-- Generated by scripts/generate_urdf.py from leg_pin/data/*.yaml: do not edit. -->",
        f"<!-- Scene: {robot_file} on a ground plane (contype 0, conaffinity 1: the robot's contact geoms touch it, "
        "never each other). View it with python -m mujoco.viewer, its mjcf option naming this file. -->",
        f'<mujoco model="{robot_file.removesuffix(".xml")} scene">',
        f'  <statistic center="{center}" extent="{_num(extent_m)}"/>',
        "  <asset>",
        '    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.72 0.74 0.76" '
        'width="512" height="512"/>',
        '    <material name="ground" texture="grid" texrepeat="8 8" reflectance="0.1"/>',
        "  </asset>",
        "  <worldbody>",
        f'    <light pos="{light_pos}" dir="{light_dir}" directional="true"/>',
        f'    <geom name="ground" type="plane" size="0 0 0.05" pos="0 0 {_num(ground_z_m)}" material="ground" '
        f'contype="0" conaffinity="1" solref="{_vec(CONTACT_SOLREF)}"/>',
        "  </worldbody>",
        f'  <include file="{robot_file}"/>',
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def scene_files(params: LegParameters | None = None) -> dict[str, str]:
    """Scene file name -> text: the leg's ground at its stance foot sphere's bottom, the quadruped's at z = 0.

    Args:
        params: Leg parameters (the nominal stance height; default: the packaged ones).
    """
    params = params or default_parameters()
    leg_ground = -(params.nominal_height + FOOT_RADIUS_M)
    return {
        SCENE_NAMES[MJCF_LEG_NAME]: build_scene_mjcf(MJCF_LEG_NAME, leg_ground, "0 -2 2", "0 1 -1", "0 0 -0.4", 1.0),
        SCENE_NAMES[MJCF_QUADRUPED_NAME]: build_scene_mjcf(
            MJCF_QUADRUPED_NAME, 0.0, "0 -3 4", "0 1 -1.2", "0 0 0.45", 1.5
        ),
    }


def mjcf_files(
    params: LegParameters | None = None, quadruped_params: QuadrupedParameters | None = None
) -> dict[str, str]:
    """File name -> text of the generated MJCF files (single leg and quadruped, each robot file and its scene).

    Args:
        params: Leg parameters (default: the packaged ones).
        quadruped_params: Quadruped parameters (default: the packaged ones, with ``params`` as legs).
    """
    params = params or default_parameters()
    quadruped_params = quadruped_params or load_quadruped_parameters(leg=params)
    return {
        MJCF_LEG_NAME: build_leg_mjcf(params),
        MJCF_QUADRUPED_NAME: build_quadruped_mjcf(quadruped_params),
        **scene_files(params),
    }


def stale_mjcf_files(
    out_dir: str | Path, params: LegParameters | None = None, quadruped_params: QuadrupedParameters | None = None
) -> list[str]:
    """Names of the MJCF files in ``out_dir`` that are missing or differ from a fresh generation."""
    out_dir = Path(out_dir)
    return [
        name
        for name, text in mjcf_files(params, quadruped_params).items()
        if not (out_dir / name).is_file() or (out_dir / name).read_text() != text
    ]


def write_mjcf_files(
    out_dir: str | Path, params: LegParameters | None = None, quadruped_params: QuadrupedParameters | None = None
) -> list[Path]:
    """Generate the MJCF files into ``out_dir`` (which must exist), each written atomically.

    Raises:
        ModelFileError: ``out_dir`` is not an existing folder.
    """
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise ModelFileError(f"MJCF output folder {out_dir} does not exist")
    written = []
    for name, text in mjcf_files(params, quadruped_params).items():
        write_atomic(out_dir / name, text)
        written.append(out_dir / name)
    return written
