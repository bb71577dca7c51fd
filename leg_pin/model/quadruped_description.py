"""The whole quadruped's description: a box trunk carrying four hybrid legs, and its loop closures.

Left legs are the single leg, right legs the single leg mirrored in the trunk's XZ plane.

Parameters come from ``leg_pin/data/quadruped.yaml`` (trunk, hips) plus the leg's own file. The
trunk mass is what makes the robot's total weight equal ``robot_weight_n`` (m g of the energy
index). Joint and frame names are the single leg's, prefixed per leg (``lf_``, ``rf_``, ``lh_``,
``rh_``). The URDF has no floating joint; :func:`leg_pin.loaders.load_pinocchio` adds
Pinocchio's free flyer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .._util.text import short_repr
from .._util.yaml import load_strict_yaml, parse_strict_yaml
from ..errors import LegPinError, ParameterError, ParameterFileError
from .description import (
    ACTUATED_JOINTS,
    LOOP_CLOSURES,
    ROOT_LINK,
    Inertial,
    Joint,
    Link,
    Visual,
    build_tree,
    mirror_tree,
    prefix_tree,
)
from .params import LegParameters, resolve_parameters
from .schema import _check_keys, _number, _positive, _triple

#: Leg names: left front, right front, left hind, right hind.
LEG_NAMES = ("lf", "rf", "lh", "rh")
TRUNK_LINK = "trunk"
QUADRUPED_URDF_NAME = "quadruped.urdf"
QUADRUPED_SIDECAR_NAME = "quadruped.loops.yaml"
#: The mirror of the trunk's XZ plane (y -> -y); a right leg reaches S p with the joint values
#: that put the single leg at p.
MIRROR_Y = np.diag([1.0, -1.0, 1.0])


@dataclass(frozen=True)
class QuadrupedParameters:
    """Trunk and hip placement of the quadruped.

    Attributes:
        trunk_size: Trunk box (length X, width Y, height Z) [m].
        robot_weight: Total weight of robot + payload, m g [N].
        hip_x: Hip x coordinate, front +hip_x, hind -hip_x [m].
        hip_y: Hip y coordinate, left +hip_y, right -hip_y [m].
        hip_z: Hip z coordinate [m].
        leg: Parameters of each (identical) leg.
    """

    trunk_size: tuple[float, float, float]
    robot_weight: float
    hip_x: float
    hip_y: float
    hip_z: float
    leg: LegParameters

    @property
    def total_mass(self) -> float:
        """Robot + payload mass, robot_weight / g [kg]."""
        return self.robot_weight / self.leg.gravity

    @property
    def trunk_mass(self) -> float:
        """Trunk (+ payload) mass: the total less four legs [kg]."""
        return self.total_mass - 4.0 * self.leg.inertia.total_mass()

    def hip_position(self, leg: str) -> np.ndarray:
        """Origin of a leg's hip frame in the trunk frame [m]."""
        check_leg_name(leg)
        return np.array(
            [
                self.hip_x if leg[1] == "f" else -self.hip_x,
                self.hip_y if leg[0] == "l" else -self.hip_y,
                self.hip_z,
            ]
        )


def check_leg_name(leg: str) -> None:
    """Raise :class:`LegPinError` unless ``leg`` is one of :data:`LEG_NAMES`."""
    if leg not in LEG_NAMES:
        raise LegPinError(f"unknown leg name {leg!r}: expected one of {', '.join(LEG_NAMES)}")


def is_mirrored(leg: str) -> bool:
    """Right legs are the single leg mirrored in the trunk's XZ plane."""
    check_leg_name(leg)
    return leg[0] == "r"


def load_quadruped_parameters(
    path: str | Path | None = None, leg: LegParameters | None = None
) -> QuadrupedParameters:
    """Load and validate the quadruped's parameters.

    Args:
        path: YAML file (default: the packaged ``quadruped.yaml``).
        leg: Leg parameters (default: the packaged ones).

    Raises:
        ParameterFileError: The file is missing, unreadable, too large, binary or not UTF-8, or not
            valid strict YAML (see :mod:`leg_pin._util.yaml`).
        ParameterError: Missing/unknown key, non-physical value, or a trunk lighter than zero.
    """
    if leg is not None and not isinstance(leg, LegParameters):
        raise ParameterError(f"leg parameters: expected LegParameters, got {type(leg).__name__}")
    if path is None:
        source = "quadruped.yaml"
        raw = parse_strict_yaml(
            resources.files("leg_pin").joinpath("data").joinpath(source).read_text(),
            source,
            ParameterFileError,
        )
    else:
        source = str(path)
        raw = load_strict_yaml(Path(path), "parameter file", ParameterFileError)
    _check_keys(source, raw, {"trunk", "hips"})
    _check_keys(f"{source}: trunk", raw["trunk"], {"size_m", "robot_weight_n"})
    _check_keys(f"{source}: hips", raw["hips"], {"x_m", "y_m", "z_m"})
    params = QuadrupedParameters(
        trunk_size=_triple(f"{source}: trunk.size_m", raw["trunk"]["size_m"]),
        robot_weight=_number(f"{source}: trunk.robot_weight_n", raw["trunk"]["robot_weight_n"]),
        hip_x=_number(f"{source}: hips.x_m", raw["hips"]["x_m"]),
        hip_y=_number(f"{source}: hips.y_m", raw["hips"]["y_m"]),
        hip_z=_number(f"{source}: hips.z_m", raw["hips"]["z_m"]),
        leg=resolve_parameters(leg),
    )
    validate_quadruped(params, source)
    return params


def validate_quadruped(params: QuadrupedParameters, source: str = "quadruped parameters") -> None:
    """Check the trunk and hips describe a buildable robot (positive sizes, positive trunk mass).

    Args:
        params: The quadruped parameters.
        source: Name used in error messages (e.g. the file path).

    Raises:
        ParameterError: Naming the offending parameter, its value and the violated limit.
    """
    if not isinstance(params.leg, LegParameters):
        raise ParameterError(f"{source}: leg = {short_repr(params.leg)}: expected LegParameters")
    if not isinstance(params.trunk_size, tuple) or len(params.trunk_size) != 3:
        raise ParameterError(
            f"{source}: trunk.size_m = {short_repr(params.trunk_size)}: expected 3 numbers"
        )
    for i, value in enumerate(params.trunk_size):
        _number(f"{source}: trunk.size_m[{i}]", value)
    for name, value in (
        ("trunk.robot_weight_n", params.robot_weight),
        ("hips.x_m", params.hip_x),
        ("hips.y_m", params.hip_y),
        ("hips.z_m", params.hip_z),
    ):
        _number(f"{source}: {name}", value)
    for i, axis in enumerate("xyz"):
        _positive(f"{source}: trunk.size_m[{i}] ({axis})", params.trunk_size[i])
    _positive(f"{source}: trunk.robot_weight_n", params.robot_weight)
    _positive(f"{source}: hips.x_m", params.hip_x)
    _positive(f"{source}: hips.y_m", params.hip_y)
    if not math.isfinite(params.hip_z):
        raise ParameterError(f"{source}: hips.z_m = {params.hip_z!r}: must be finite")
    if params.trunk_mass <= 0.0:
        raise ParameterError(
            f"{source}: trunk.robot_weight_n = {params.robot_weight!r} N gives a trunk mass of "
            f"{params.trunk_mass:.3f} kg: must exceed the weight of four legs "
            f"({4 * params.leg.inertia.total_mass() * params.leg.gravity:.1f} N)"
        )
    sx, sy, sz = params.trunk_size
    largest = max(sx, sy, sz)
    if not math.isfinite(
        params.trunk_mass * largest * largest
    ):  # float ** would raise OverflowError
        raise ParameterError(
            f"{source}: trunk.size_m = {params.trunk_size!r} m "
            f"with a trunk mass of {params.trunk_mass:g} kg: "
            "the trunk's inertia overflows the float range"
        )


def build_quadruped_tree(params: QuadrupedParameters) -> tuple[list[Link], list[Joint]]:
    """Links and joints of the quadruped's spanning tree (root: the trunk)."""
    sx, sy, sz = params.trunk_size
    m = params.trunk_mass
    trunk = Link(
        TRUNK_LINK,
        Inertial(
            m,
            (0.0, 0.0, 0.0),
            (m * (sy**2 + sz**2) / 12, m * (sx**2 + sz**2) / 12, m * (sx**2 + sy**2) / 12),
        ),
        (Visual("box", (sx, sy, sz), material="trunk"),),
        (Visual("box", (sx, sy, sz), material="trunk"),),
    )
    links, joints = [trunk], []
    leg_links, leg_joints = build_tree(params.leg)
    for leg in LEG_NAMES:
        tree = mirror_tree(leg_links, leg_joints) if is_mirrored(leg) else (leg_links, leg_joints)
        prefixed_links, prefixed_joints = prefix_tree(*tree, f"{leg}_")
        links += prefixed_links
        hip_x_m, hip_y_m, hip_z_m = (float(v) for v in params.hip_position(leg))
        joints.append(
            Joint(
                f"{leg}_{ROOT_LINK}_fixed",
                "fixed",
                TRUNK_LINK,
                f"{leg}_{ROOT_LINK}",
                (hip_x_m, hip_y_m, hip_z_m),
            )
        )
        joints += prefixed_joints
    return links, joints


def quadruped_loops() -> list[tuple[str, str]]:
    """Loop-closure frame pairs of all four legs."""
    return [(f"{leg}_{a}", f"{leg}_{b}") for leg in LEG_NAMES for a, b in LOOP_CLOSURES]


def quadruped_actuated_joints() -> list[str]:
    """The twelve cylinder joints, leg by leg (upper, lower, swing)."""
    return [f"{leg}_{name}" for leg in LEG_NAMES for name in ACTUATED_JOINTS]
