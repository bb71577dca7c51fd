"""Serialise the leg's description as URDF plus its loop-closure sidecar (YAML).

The sidecar follows the convention of Gepetto's example-parallel-robots: ``closed_loop`` (list
of frame-name pairs), ``type`` (``3d`` or ``6d`` per pair) and ``name_mot`` (actuated joints).

What ROS, Drake and PyBullet users expect beside the tree:

* ``<collision>``: the foot's contact sphere (radius 0.035 m at the foot point I) and the
  quadruped's trunk box, the MJCF's contact geometry; no other link collides (the mechanism's
  links share pins, so their shapes overlap by construction, and never reach each other otherwise).
* effort limits: a cylinder's ``effort`` is its largest force, the push of 16.89 kN (21 MPa on the
  32 mm bore); the pull is only 10.29 kN (annulus side, 20 mm rod), which a URDF ``<limit>`` cannot
  say: the ``<ros2_control>`` block's effort command interface carries min -10.29 kN / max +16.89 kN.
  Passive joints have effort 0.
* one ``<transmission>`` per cylinder joint (``transmission_interface/SimpleTransmission``,
  ``EffortJointInterface``, reduction 1): what Drake turns into a joint actuator, and the ROS 1 /
  Gazebo convention; plus a ``<ros2_control>`` system (``mock_components/GenericSystem``) with an
  effort command interface and position / velocity / effort state interfaces per cylinder.
Files are written atomically (temporary file, then rename) and the ``--check`` mode of
``scripts/generate_urdf.py`` compares the committed files with a fresh generation.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._atomic import write_atomic
from ..errors import OutputPathError
from .description import (
    ACTUATED_JOINTS,
    LOOP_CLOSURES,
    MATERIALS,
    PULL_FORCE_N,
    PUSH_FORCE_N,
    Inertial,
    Joint,
    Link,
    Visual,
    build_tree,
)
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


def _num(value: float) -> str:
    text = repr(float(value))
    return "0" if text in ("-0", "0") else text


def _vec(values) -> str:
    return " ".join(_num(v) for v in values)


def rpy_from_matrix(rotation: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix [rad]."""
    r = np.asarray(rotation)
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    if abs(r[2, 0]) < 1.0 - 1e-12:
        roll = math.atan2(r[2, 1], r[2, 2])
        yaw = math.atan2(r[1, 0], r[0, 0])
    else:  # gimbal lock: put everything in yaw
        roll = 0.0
        yaw = math.atan2(-r[0, 1], r[1, 1])
    return roll, pitch, yaw


def _origin(xyz, rotation=None, indent: str = "    ") -> str:
    rpy = (0.0, 0.0, 0.0) if rotation is None else rpy_from_matrix(rotation)
    return f'{indent}<origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>'


def _visual(v: Visual, element: str = "visual") -> list[str]:
    if v.shape == "cylinder_x":
        radius, x0, x1 = v.size
        mid = 0.5 * (x0 + x1)
        c, s = math.cos(v.angle), math.sin(v.angle)
        xyz = (v.xyz[0] + mid * c, v.xyz[1], v.xyz[2] + mid * s)
        # URDF cylinders lie along local z; pitch pi/2 - angle turns z onto the direction (c, 0, s).
        geometry = f'<cylinder radius="{_num(radius)}" length="{_num(abs(x1 - x0))}"/>'
        rpy = (0.0, 0.5 * math.pi - v.angle, 0.0)
    elif v.shape == "box":
        xyz, rpy = v.xyz, (0.0, 0.0, 0.0)
        geometry = f'<box size="{_vec(v.size)}"/>'
    elif v.shape == "sphere":
        xyz, rpy = v.xyz, (0.0, 0.0, 0.0)
        geometry = f'<sphere radius="{_num(v.size[0])}"/>'
    else:  # pragma: no cover - guarded by the description module
        raise ValueError(f"unknown visual shape {v.shape!r}")
    material = [f'      <material name="{v.material}"/>'] if element == "visual" else []
    return [
        f"    <{element}>",
        f'      <origin xyz="{_vec(xyz)}" rpy="{_vec(rpy)}"/>',
        f"      <geometry>{geometry}</geometry>",
        *material,
        f"    </{element}>",
    ]


def _link(link: Link) -> list[str]:
    lines = [f'  <link name="{link.name}">']
    # Every link carries an explicit <inertial>: a massless frame gets mass 0 and zero inertia, which
    # Pinocchio, MuJoCo, yourdfpy and check_urdf read as massless, and which keeps PyBullet from giving
    # it its default of 1 kg and unit inertia.
    i = link.inertial if link.inertial is not None else _MASSLESS
    tensor = i.rotation @ np.diag(i.principal) @ i.rotation.T
    lines += [
        "    <inertial>",
        _origin(i.com, None, "      "),
        f'      <mass value="{_num(i.mass)}"/>',
        f'      <inertia ixx="{_num(tensor[0, 0])}" ixy="{_num(tensor[0, 1])}" ixz="{_num(tensor[0, 2])}" '
        f'iyy="{_num(tensor[1, 1])}" iyz="{_num(tensor[1, 2])}" izz="{_num(tensor[2, 2])}"/>',
        "    </inertial>",
    ]
    for visual in link.visuals:
        lines += _visual(visual)
    for collision in link.collisions:
        lines += _visual(collision, "collision")
    lines.append("  </link>")
    return lines


def _joint(joint: Joint, cylinders: set[str]) -> list[str]:
    lines = [
        f'  <joint name="{joint.name}" type="{joint.kind}">',
        f'    <parent link="{joint.parent}"/>',
        f'    <child link="{joint.child}"/>',
        _origin(joint.xyz, joint.rotation),
    ]
    if joint.kind != "fixed":
        effort = PUSH_FORCE_N if joint.name in cylinders else 0.0
        lines += [
            f'    <axis xyz="{_vec(joint.axis)}"/>',
            f'    <limit lower="{_num(joint.lower)}" upper="{_num(joint.upper)}" '
            f'effort="{_num(effort)}" velocity="10"/>',
        ]
    lines.append("  </joint>")
    return lines


def _transmissions(cylinders: list[str]) -> list[str]:
    lines = []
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


def _ros2_control(name: str, cylinders: list[str]) -> list[str]:
    lines = [
        f"  <!-- The hydraulic force range: push {_num(PUSH_FORCE_N)} N, pull {_num(PULL_FORCE_N)} N (a <limit> effort "
        "is symmetric: it carries the push). -->",
        f'  <ros2_control name="{name}" type="system">',
        "    <hardware>",
        "      <plugin>mock_components/GenericSystem</plugin>",
        "    </hardware>",
    ]
    for joint in cylinders:
        lines += [
            f'    <joint name="{joint}">',
            '      <command_interface name="effort">',
            f'        <param name="min">{_num(-PULL_FORCE_N)}</param>',
            f'        <param name="max">{_num(PUSH_FORCE_N)}</param>',
            "      </command_interface>",
            '      <state_interface name="position"/>',
            '      <state_interface name="velocity"/>',
            '      <state_interface name="effort"/>',
            "    </joint>",
        ]
    lines.append("  </ros2_control>")
    return lines


def _robot_urdf(name: str, links: list[Link], joints: list[Joint], comment: str, cylinders: list[str]) -> str:
    lines = [
        '<?xml version="1.0"?>',
        "<!-- Generated by scripts/generate_urdf.py from leg_pin/data/*.yaml: do not edit. -->",
        f"<!-- {comment} -->",
        f'<robot name="{name}">',
    ]
    for material, rgba in MATERIALS.items():
        lines += [f'  <material name="{material}">', f'    <color rgba="{_vec(rgba)}"/>', "  </material>"]
    for link in links:
        lines += _link(link)
    for joint in joints:
        lines += _joint(joint, set(cylinders))
    lines += _transmissions(cylinders)
    lines += _ros2_control(name, cylinders)
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def build_urdf(params: LegParameters | None = None) -> str:
    """The single leg's URDF text (the spanning tree; loops are in the sidecar)."""
    links, joints = build_tree(resolve_parameters(params))
    comment = (
        f"Spanning tree of the hybrid leg; loop closures in {SIDECAR_NAME}. Hip frame: X forward, Z up, Y left, "
        "origin at the crank pivot O."
    )
    return _robot_urdf("hybrid_leg", links, joints, comment, list(ACTUATED_JOINTS))


def build_quadruped_urdf(params: QuadrupedParameters | None = None) -> str:
    """The quadruped's URDF text (trunk + four legs; loops in its sidecar; no floating joint)."""
    links, joints = build_quadruped_tree(params or load_quadruped_parameters())
    comment = (
        f"Spanning tree of the quadruped; loop closures in {QUADRUPED_SIDECAR_NAME}. Trunk frame: X forward, Z up, "
        "Y left; right legs are the left leg mirrored in the XZ plane. Load with a free-flyer root joint."
    )
    return _robot_urdf("hybrid_quadruped", links, joints, comment, quadruped_actuated_joints())


def build_sidecar(loops=LOOP_CLOSURES, motors=ACTUATED_JOINTS, urdf_name: str = URDF_NAME) -> str:
    """A loop-closure sidecar text (example-parallel-robots convention)."""
    lines = [
        f"# Loop closures of {urdf_name} (generated by scripts/generate_urdf.py: do not edit).",
        "# Each pair names two frames on two bodies that share one physical pin; 3d = point contact.",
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
        QUADRUPED_SIDECAR_NAME: build_sidecar(quadruped_loops(), quadruped_actuated_joints(), QUADRUPED_URDF_NAME),
    }


def stale_files(
    out_dir: Path, params: LegParameters | None = None, quadruped: QuadrupedParameters | None = None
) -> list[str]:
    """Names of the generated files in ``out_dir`` that are missing or differ from a fresh generation.

    Args:
        out_dir: Folder holding the files.
        params: Leg parameters (default: the packaged ones).
        quadruped: Quadruped parameters (default: the packaged ones, with ``params`` as legs).
    """
    out_dir = Path(out_dir)
    stale = []
    for name, text in generated_files(params, quadruped).items():
        path = out_dir / name
        if not path.is_file() or path.read_text() != text:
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
