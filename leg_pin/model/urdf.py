"""Serialise the leg's description as URDF plus its loop-closure sidecar (YAML).

The sidecar follows the convention of Gepetto's example-parallel-robots: ``closed_loop`` (list
of frame-name pairs), ``type`` (``3d`` or ``6d`` per pair) and ``name_mot`` (actuated joints).

What ROS, Drake and PyBullet users expect beside the tree:

* ``<collision>``: the foot's contact sphere (radius 0.035 m at the foot point I) and the
  quadruped's trunk box, the MJCF's contact geometry; no other link collides (the mechanism's
  links share pins, so their shapes overlap by construction, and never reach each other otherwise).
* effort limits: a cylinder's ``effort`` is its largest force
  (:func:`~leg_pin.model.description.cylinder_force_range_n` of the parameters' ``hydraulics``), by
  default the push of 16.89 kN (21 MPa on the 32 mm bore); the pull is only 10.29 kN (annulus side,
  20 mm rod), which a URDF ``<limit>`` cannot say: the ``<ros2_control>`` block's effort command
  interface carries min -10.29 kN / max +16.89 kN (ros2_control's current parser, which builds joint
  limits from these, keeps the smaller magnitude: a symmetric 10.29 kN). Passive joints have effort
  0.
* a ``<ros2_control>`` system (``mock_components/GenericSystem``), in the form ros2_control's
  URDF parser (``hardware_interface``'s ``component_parser.cpp``) reads: per cylinder an effort
  command interface and position / velocity / effort state interfaces, each state with its
  ``initial_value`` (the position: the cylinder's length at the stance pose, the foot at
  (0, 0, -nominal_height) in the hip frame, so the mock system starts inside the stroke; velocity
  and effort 0), and one ROS 2 ``<transmission>`` per cylinder inside the block
  (``<plugin>transmission_interface/SimpleTransmission</plugin>``, an actuator and the joint with
  ``<mechanical_reduction>`` 1). A stroke end is not repeated on the position state: ros2_control
  takes a joint's position limits from its URDF ``<limit>`` and its command interfaces only.
* one top-level ``<transmission>`` per cylinder joint in the ROS 1 format (``<type>``,
  ``hardware_interface/EffortJointInterface``, ``<mechanicalReduction>`` 1), which ros2_control
  ignores: it is what Drake's URDF parser turns into a joint actuator (Drake reads only these), and
  what ROS 1 and Gazebo Classic read.

A closed-loop robot's ``robot_state_publisher`` needs every joint's position, not only the
cylinders' that ros2_control reports: :mod:`leg_pin.model.joint_states` gives them from the
cylinder lengths (``leg-pin joint-states``).

Files are written atomically (temporary file, then rename) and the ``--check`` mode of
``scripts/generate_urdf.py`` compares the committed files with a fresh generation.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._util.atomic import write_atomic
from ..errors import OutputPathError
from ._numbers import ZERO_BELOW, num, same_meaning, vec
from .description import (
    ACTUATED_JOINTS,
    LOOP_CLOSURES,
    MATERIALS,
    Inertial,
    Joint,
    Link,
    Visual,
    build_tree,
    cylinder_force_range_n,
)
from .joint_states import stance_cylinder_lengths
from .params import LegParameters, resolve_parameters
from .quadruped_description import (
    QUADRUPED_SIDECAR_NAME,
    QUADRUPED_URDF_NAME,
    QuadrupedParameters,
    build_quadruped_tree,
    load_quadruped_parameters,
    quadruped_actuated_joints,
    quadruped_loops,
)

#: The inertial written for a massless frame (link without inertial data).
_MASSLESS = Inertial(0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))

URDF_NAME = "hybrid_leg.urdf"
SIDECAR_NAME = "hybrid_leg.loops.yaml"


def rpy_from_matrix(rotation: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix [rad].

    Two choices keep a planar chain exactly planar once the numbers are rounded to the files' 13
    digits: a rotation about Y alone is written as a pitch alone, of any size (a pitch beyond
    +-pi/2 would otherwise come out as roll = yaw = pi, and a rounded pi tilts the body out of its
    plane by 2e-13 rad); and an angle within 1e-12 of a multiple of pi/2 is that multiple exactly
    (:func:`~leg_pin.model._numbers.num` writes those in full), so a half-turn is +pi on every
    machine, whichever sign a residue gave atan2.
    """
    r = np.asarray(rotation)
    if max(abs(r[0, 1]), abs(r[1, 0]), abs(r[1, 2]), abs(r[2, 1])) < ZERO_BELOW:  # about Y alone
        return 0.0, _snapped(math.atan2(r[0, 2], r[0, 0])), 0.0
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    if abs(r[2, 0]) < 1.0 - 1e-12:
        roll = math.atan2(r[2, 1], r[2, 2])
        yaw = math.atan2(r[1, 0], r[0, 0])
    else:  # gimbal lock: put everything in yaw
        roll = 0.0
        yaw = math.atan2(-r[0, 1], r[1, 1])
    return _snapped(roll), _snapped(pitch), _snapped(yaw)


def _snapped(angle: float) -> float:
    """An angle in (-pi, pi], exactly a multiple of pi/2 if it is one to 1e-12 [rad]."""
    quarter = round(angle / (0.5 * math.pi))
    if abs(angle - quarter * 0.5 * math.pi) < ZERO_BELOW:
        quarter = 2 if quarter == -2 else quarter  # a half-turn is +pi
        return quarter * (0.5 * math.pi)
    return angle


def _origin(xyz, rotation=None, indent: str = "    ") -> str:
    rpy = (0.0, 0.0, 0.0) if rotation is None else rpy_from_matrix(rotation)
    return f'{indent}<origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>'


def _visual(v: Visual, element: str = "visual") -> list[str]:
    if v.shape == "cylinder_x":
        radius, x0, x1 = v.size
        mid = 0.5 * (x0 + x1)
        c, s = math.cos(v.angle), math.sin(v.angle)
        xyz = (v.xyz[0] + mid * c, v.xyz[1], v.xyz[2] + mid * s)
        # URDF cylinders lie along local z; pitch pi/2 - angle turns z onto the direction (c, 0, s).
        geometry = f'<cylinder radius="{num(radius)}" length="{num(abs(x1 - x0))}"/>'
        rpy = (0.0, 0.5 * math.pi - v.angle, 0.0)
    elif v.shape == "box":
        xyz, rpy = v.xyz, (0.0, 0.0, 0.0)
        geometry = f'<box size="{vec(v.size)}"/>'
    elif v.shape == "sphere":
        xyz, rpy = v.xyz, (0.0, 0.0, 0.0)
        geometry = f'<sphere radius="{num(v.size[0])}"/>'
    else:  # pragma: no cover - guarded by the description module
        raise ValueError(f"unknown visual shape {v.shape!r}")
    material = [f'      <material name="{v.material}"/>'] if element == "visual" else []
    return [
        f"    <{element}>",
        f'      <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>',
        f"      <geometry>{geometry}</geometry>",
        *material,
        f"    </{element}>",
    ]


def _link(link: Link) -> list[str]:
    lines = [f'  <link name="{link.name}">']
    # Every link carries an explicit <inertial>: a massless frame gets mass 0 and zero inertia,
    # which Pinocchio, MuJoCo, yourdfpy and check_urdf read as massless, and which keeps PyBullet
    # from giving it its default of 1 kg and unit inertia.
    i = link.inertial if link.inertial is not None else _MASSLESS
    tensor = i.rotation @ np.diag(i.principal) @ i.rotation.T
    lines += [
        "    <inertial>",
        _origin(i.com, None, "      "),
        f'      <mass value="{num(i.mass)}"/>',
        f'      <inertia ixx="{num(tensor[0, 0])}" ixy="{num(tensor[0, 1])}" '
        f'ixz="{num(tensor[0, 2])}" iyy="{num(tensor[1, 1])}" iyz="{num(tensor[1, 2])}" '
        f'izz="{num(tensor[2, 2])}"/>',
        "    </inertial>",
    ]
    for visual in link.visuals:
        lines += _visual(visual)
    for collision in link.collisions:
        lines += _visual(collision, "collision")
    lines.append("  </link>")
    return lines


def _joint(joint: Joint, cylinders: set[str], push_n: float) -> list[str]:
    lines = [
        f'  <joint name="{joint.name}" type="{joint.kind}">',
        f'    <parent link="{joint.parent}"/>',
        f'    <child link="{joint.child}"/>',
        _origin(joint.xyz, joint.rotation),
    ]
    if joint.kind != "fixed":
        effort = push_n if joint.name in cylinders else 0.0
        lines += [
            f'    <axis xyz="{vec(joint.axis)}"/>',
            f'    <limit lower="{num(joint.lower)}" upper="{num(joint.upper)}" '
            f'effort="{num(effort)}" velocity="10"/>',
        ]
    lines.append("  </joint>")
    return lines


def _transmissions(cylinders: list[str]) -> list[str]:
    lines = [
        "  <!-- ROS 1 / Drake transmissions (Drake's parser makes each a joint actuator); "
        "ros2_control ignores these and reads the ones inside <ros2_control>. -->"
    ]
    for name in cylinders:
        lines += [
            f'  <transmission name="{name}_transmission">',
            "    <type>transmission_interface/SimpleTransmission</type>",
            f'    <joint name="{name}">',
            "      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>",
            "    </joint>",
            f'    <actuator name="{name}_actuator">',
            "      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>",
            "      <mechanicalReduction>1</mechanicalReduction>",
            "    </actuator>",
            "  </transmission>",
        ]
    return lines


def _stance_initial_lengths(params: LegParameters) -> tuple[dict[str, float], str]:
    """Each cylinder's ros2_control initial length [m].

    Its length at the stance pose, within the stroke.

    The stance pose puts the foot at (0, 0, -nominal_height) in the hip frame. A leg whose stance
    needs a length outside the stroke (a varied design, say) starts that cylinder at the nearer
    stroke end instead, and the file says so (the returned note goes into its comment); the
    packaged leg's stance lies inside the stroke.

    Args:
        params: Leg parameters.

    Returns:
        Cylinder joint name (``cylinder_upper``, ``cylinder_lower``, ``cylinder_swing``) -> length
        [m], and a note naming every cylinder moved to a stroke end (empty if none).
    """
    lim = params.limits
    needed = list(stance_cylinder_lengths(params, check=False).values())
    lengths = np.clip(needed, lim.stroke_min, lim.stroke_max)
    moved = [
        f"{name} needs {num(want)} m, beyond the stroke "
        f"{num(lim.stroke_min)}..{num(lim.stroke_max)} m, and starts at {num(have)} m"
        for name, want, have in zip(ACTUATED_JOINTS, needed, lengths, strict=True)
        if want != have
    ]
    note = f" (at the stance {'; '.join(moved)})" if moved else ""
    return {
        name: float(length) for name, length in zip(ACTUATED_JOINTS, lengths, strict=True)
    }, note


def _ros2_joint(joint: str, initial_length: float, force_range_n: tuple[float, float]) -> list[str]:
    pull, push = force_range_n
    return [
        f'    <joint name="{joint}">',
        '      <command_interface name="effort">',
        f'        <param name="min">{num(-pull)}</param>',
        f'        <param name="max">{num(push)}</param>',
        "      </command_interface>",
        '      <state_interface name="position">',
        f'        <param name="initial_value">{num(initial_length)}</param>',
        "      </state_interface>",
        '      <state_interface name="velocity">',
        '        <param name="initial_value">0</param>',
        "      </state_interface>",
        '      <state_interface name="effort">',
        '        <param name="initial_value">0</param>',
        "      </state_interface>",
        "    </joint>",
    ]


def _ros2_transmission(joint: str) -> list[str]:
    return [
        f'    <transmission name="{joint}_ros2_transmission">',
        "      <plugin>transmission_interface/SimpleTransmission</plugin>",
        f'      <actuator name="{joint}_actuator" role="actuator1"/>',
        f'      <joint name="{joint}" role="joint1">',
        "        <mechanical_reduction>1</mechanical_reduction>",
        "      </joint>",
        "    </transmission>",
    ]


def _ros2_control(
    name: str,
    initial_lengths: dict[str, float],
    note: str,
    force_range_n: tuple[float, float],
) -> list[str]:
    """The ``<ros2_control>`` block: one joint and one ROS 2 transmission per cylinder.

    Args:
        name: The system's name (the robot's).
        initial_lengths: Cylinder joint name -> its initial length [m], in the URDF's cylinder
            order.
        note: Said after "each cylinder starts at its stance length" (a cylinder moved to a stroke
            end).
        force_range_n: The cylinders' (pull, push) [N] (:func:`cylinder_force_range_n`).
    """
    pull, push = force_range_n
    lines = [
        f"  <!-- ros2_control: the hydraulic force range, push {num(push)} N, "
        f"pull {num(pull)} N (a <limit> effort is symmetric: it carries the push); "
        f"each cylinder starts at its stance length{note}; "
        "the ROS 2 transmissions are inside this block. -->",
        f'  <ros2_control name="{name}" type="system">',
        "    <hardware>",
        "      <plugin>mock_components/GenericSystem</plugin>",
        "    </hardware>",
    ]
    for joint, length in initial_lengths.items():
        lines += _ros2_joint(joint, length, force_range_n)
    for joint in initial_lengths:
        lines += _ros2_transmission(joint)
    lines.append("  </ros2_control>")
    return lines


def _robot_urdf(
    name: str,
    links: list[Link],
    joints: list[Joint],
    comment: str,
    initial: tuple[dict[str, float], str],
    force_range_n: tuple[float, float],
) -> str:
    """The URDF text of a tree.

    Args:
        name: The robot's name.
        links: Its links.
        joints: Its joints.
        comment: The file's description comment.
        initial: Cylinder joint name -> its ros2_control initial length [m], in the URDF's cylinder
            order (the actuated joints), and the note of :func:`_stance_initial_lengths`.
        force_range_n: Every cylinder's (pull, push) [N] (:func:`cylinder_force_range_n` of the
            leg's parameters): the ``effort`` (the push) and the ros2_control range.
    """
    cylinders = list(initial[0])
    lines = [
        '<?xml version="1.0"?>',
        "<!-- Generated by scripts/generate_urdf.py from leg_pin/data/*.yaml: do not edit. -->",
        f"<!-- {comment} -->",
        f'<robot name="{name}">',
    ]
    for material, rgba in MATERIALS.items():
        lines += [
            f'  <material name="{material}">',
            f'    <color rgba="{vec(rgba)}"/>',
            "  </material>",
        ]
    for link in links:
        lines += _link(link)
    for joint in joints:
        lines += _joint(joint, set(cylinders), force_range_n[1])
    lines += _transmissions(cylinders)
    lines += _ros2_control(name, *initial, force_range_n)
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def build_urdf(params: LegParameters | None = None) -> str:
    """The single leg's URDF text (the spanning tree; loops are in the sidecar)."""
    params = resolve_parameters(params)
    links, joints = build_tree(params)
    comment = (
        f"Spanning tree of the hybrid leg; loop closures in {SIDECAR_NAME}. "
        "Hip frame: X forward, Z up, Y left, origin at the crank pivot O."
    )
    return _robot_urdf(
        "hybrid_leg",
        links,
        joints,
        comment,
        _stance_initial_lengths(params),
        cylinder_force_range_n(params),
    )


def build_quadruped_urdf(params: QuadrupedParameters | None = None) -> str:
    """The quadruped's URDF text (trunk + four legs; loops in its sidecar; no floating joint)."""
    params = params or load_quadruped_parameters()
    links, joints = build_quadruped_tree(params)
    comment = (
        f"Spanning tree of the quadruped; loop closures in {QUADRUPED_SIDECAR_NAME}. "
        "Trunk frame: X forward, Z up, Y left; "
        "right legs are the left leg mirrored in the XZ plane. Load with a free-flyer root joint."
    )
    stance, note = _stance_initial_lengths(
        params.leg
    )  # a right leg is the left one mirrored: the same lengths
    initial = {joint: stance[joint.split("_", 1)[1]] for joint in quadruped_actuated_joints()}
    return _robot_urdf(
        "hybrid_quadruped",
        links,
        joints,
        comment,
        (initial, note),
        cylinder_force_range_n(params.leg),
    )


def build_sidecar(loops=LOOP_CLOSURES, motors=ACTUATED_JOINTS, urdf_name: str = URDF_NAME) -> str:
    """A loop-closure sidecar text (example-parallel-robots convention)."""
    lines = [
        f"# Loop closures of {urdf_name} (generated by scripts/generate_urdf.py: do not edit).",
        "# Each pair names two frames on two bodies that share one physical pin; "
        "3d = point contact.",
        "closed_loop:",
    ]
    lines += [f"  - [{a}, {b}]" for a, b in loops]
    lines.append("type:")
    lines += ["  - 3d" for _ in loops]
    lines.append("name_mot:")
    lines += [f"  - {name}" for name in motors]
    return "\n".join(lines) + "\n"


def generated_files(
    params: LegParameters | None = None, quadruped: QuadrupedParameters | None = None
) -> dict[str, str]:
    """File name -> text of every generated description file (single leg and quadruped).

    Args:
        params: Leg parameters (default: the packaged ones).
        quadruped: Quadruped parameters (default: the packaged ones, with ``params`` as legs).
    """
    params = resolve_parameters(params)
    quadruped = quadruped or load_quadruped_parameters(leg=params)
    return {
        URDF_NAME: build_urdf(params),
        SIDECAR_NAME: build_sidecar(),
        QUADRUPED_URDF_NAME: build_quadruped_urdf(quadruped),
        QUADRUPED_SIDECAR_NAME: build_sidecar(
            quadruped_loops(), quadruped_actuated_joints(), QUADRUPED_URDF_NAME
        ),
    }


def stale_files(
    out_dir: Path, params: LegParameters | None = None, quadruped: QuadrupedParameters | None = None
) -> list[str]:
    """Names of generated files in ``out_dir`` that are missing or differ from a fresh generation.

    Args:
        out_dir: Folder holding the files.
        params: Leg parameters (default: the packaged ones).
        quadruped: Quadruped parameters (default: the packaged ones, with ``params`` as legs).
    """
    out_dir = Path(out_dir)
    stale = []
    for name, text in generated_files(params, quadruped).items():
        path = out_dir / name
        if not path.is_file() or not same_meaning(path.read_text(), text):
            stale.append(name)
    return stale


def write_files(
    out_dir: Path, params: LegParameters | None = None, quadruped: QuadrupedParameters | None = None
) -> list[Path]:
    """Generate every description file into ``out_dir`` (which must exist)."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise OutputPathError(f"output folder {out_dir} does not exist")
    written = []
    for name, text in generated_files(params, quadruped).items():
        write_atomic(out_dir / name, text)
        written.append(out_dir / name)
    return written
