"""Serialise the leg's and quadruped's description as MuJoCo MJCF, loops closed by site connects.

The MJCF is written from the same :mod:`leg_pin.model.description` objects as the URDF, with
every number in one canonical form, 12 significant digits and residues below 1e-12 as 0, the same
bytes on any machine (:mod:`leg_pin.model._numbers`; MuJoCo's own writers keep 6 significant digits,
which opens the loops by ~1e-6 m). Conventions:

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
* ``<keyframe>``: ``home`` and ``stance`` (both = ``qpos0``, each servo's ctrl its stance length)
  and, on the quadruped, ``trot_start`` (the default trot's first instant, every foot on the ground,
  servos holding it). Each key gives ``qpos`` and ``ctrl``, as in MuJoCo Menagerie.
* ``solref``/``solimp`` of the loops: time constant 2 timesteps (the smallest MuJoCo allows) and
  impedance d = 0.9999 (MuJoCo's cap): the stiffest soft constraint MuJoCo offers. The loops
  still yield by (1 - d) of the constraint force's share: this is what limits the accuracy of
  forces simulated in MuJoCo (see the README).
* Each cylinder joint has two actuators: ``<joint>_servo``, a stiff position servo with ctrl = the
  target length [m] (as a Menagerie position actuator), force = kp (ctrl - l) - kv ldot within the
  hydraulic force range (:func:`cylinder_force_range_n` of the parameters' ``hydraulics``; by
  default 32 mm bore, 20 mm rod, 21 MPa: pull 10.3 kN, push 16.9 kN), ``ctrlrange`` = the usable
  stroke; and ``<joint>_force``, a force actuator (ctrl = force [N]) in the same range.
  One set acts at a time: the servos are actuator group :data:`SERVO_GROUP`, on by default; the
  force actuators group :data:`FORCE_GROUP`, which the files' ``<option actuatorgroupdisable="1"/>``
  switches off. Pure force control is the other way round:
  ``model.opt.disableactuator = 1 << SERVO_GROUP``
  (``leg_pin.loaders.mujoco.load_mujoco(..., actuation="force")``).
* Geoms are of two default classes, as in MuJoCo Menagerie: ``visual`` (geom group
  :data:`VISUAL_GROUP` = 2, contype = conaffinity = 0) and ``collision`` (group
  :data:`COLLISION_GROUP` = 3, hidden in the viewer by default; contype 1, conaffinity 0). Only the
  feet (a sphere at each foot point I) and the quadruped's trunk box are collision geoms; with the
  ground's contype 0, conaffinity 1 they touch the ground and never each other. Foot contacts:
  friction 1, ``solref`` = (0.004 s, 1), so a standing foot sinks ~0.5 mm; elliptic friction cones
  with ``impratio`` 100 (:data:`FRICTION_CONE`, :data:`IMPRATIO`), so a stance foot does not creep.
* Joint limits are the URDF's: the cylinders' strokes, the hip roll and the foot slide, and
  +-pi on the passive revolute joints (no stop within one turn).

The numbers (timestep, solver, softness, gains, friction) are :mod:`leg_pin.model.mjcf_settings`,
importable from here too.

The quadruped comes in three variants (:data:`MODELS`, :data:`QUADRUPED_FILES`), written from the
same description: ``precise`` (``quadruped.xml``, step 5e-5 s, the files every result was
validated on), ``fast`` (``quadruped_fast.xml``, 1 ms) and ``learning``
(``quadruped_learning.xml``, MuJoCo Menagerie's 2 ms). Only the ``<option>`` (step, Jacobian),
the loop connects' time constant (2 steps) and the servos' gains (the same stability margins at the
step) differ; bodies, inertias, joints, loops, contacts, actuators' ranges, sensors and keyframes
are identical (docs/fast-model.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._util.atomic import write_atomic
from ..errors import LegPinValueError, ModelFileError, MujocoAssemblyError, WorkspaceError
from ._mjcf_xml import (
    TreeWriter,
    actuators,
    cylinder_sensors,
    equalities,
    header,
    key,
    quadruped_sensors,
    quat_from_matrix,
    servo_ctrl,
    servo_ctrlrange_m,
)
from ._numbers import num, same_meaning, vec
from .description import (
    ACTUATED_JOINTS,
    FOOT_FRAME,
    FOOT_RADIUS_M,
    LOOP_CLOSURES,
    ROOT_LINK,
    build_tree,
    cylinder_force_range_n,
    joint_values,
)
from .kinematics import inverse_kinematics
from .mjcf_settings import (
    COLLISION_GROUP,
    CONTACT_SOLREF,
    FOOT_FRICTION,
    FORCE_GROUP,
    FRICTION_CONE,
    IMPRATIO,
    INTEGRATOR,
    LOOP_SOLIMP,
    LOOP_SOLREF,
    MODELS,
    PRECISE,
    SERVO_GROUP,
    SERVO_KP_N_PER_M,
    SERVO_KV_N_S_PER_M,
    TIMESTEP_S,
    TOUCH_MARGIN_M,
    TROT_START_STEP_M,
    VISUAL_GROUP,
    SimulationSettings,
)
from .params import LegParameters, resolve_parameters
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
#: The keyframes of the stance, every loop closed and the servos holding it: ``home`` (MuJoCo
#: Menagerie's name for the pose a model starts from) and ``stance`` (the name the project's code
#: and docs use).
HOME_KEYS = ("home", "stance")
#: The quadruped's variant (:data:`MODELS`) -> its robot file name.
QUADRUPED_FILES = {
    name: MJCF_QUADRUPED_NAME if name == PRECISE.name else f"quadruped_{name}.xml"
    for name in MODELS
}
#: Robot file name -> its scene file name (ground plane and light; includes the robot file).
SCENE_NAMES = {
    MJCF_LEG_NAME: "scene_hybrid_leg.xml",
    **{name: f"scene_{name}" for name in QUADRUPED_FILES.values()},
}


def model_settings(model: object) -> SimulationSettings:
    """The simulation settings of a quadruped variant named ``model``.

    Args:
        model: ``"precise"``, ``"fast"`` or ``"learning"`` (:data:`MODELS`).

    Raises:
        LegPinValueError: Another value.
    """
    if not isinstance(model, str) or model not in MODELS:
        raise LegPinValueError(f"model = {model!r}: must be one of {', '.join(MODELS)}")
    return MODELS[model]


def stance_joint_values(params: LegParameters) -> dict[str, float]:
    """Every moving joint's coordinate with the foot at the stance point (0, 0, -nominal_height).

    Each coordinate [rad or m].

    Raises:
        MujocoAssemblyError: The stance point is outside the leg's workspace: MuJoCo cannot assemble
            the leg there (a :class:`~leg_pin.errors.WorkspaceError`).
    """
    foot = np.array([[0.0, 0.0, -params.nominal_height]])
    try:
        pose = inverse_kinematics(foot, params)
    except WorkspaceError as exc:
        raise MujocoAssemblyError(str(exc), params.nominal_height) from exc
    return {name: float(v[0]) for name, v in joint_values(pose, params).items()}


def build_leg_mjcf(params: LegParameters | None = None) -> str:
    """The leg's MJCF text: hip mount fixed in the world, six loop connects, six actuators."""
    params = resolve_parameters(params)
    links, joints = build_tree(params)
    stance = stance_joint_values(params)
    writer = TreeWriter(links, joints, stance, {FOOT_FRAME})
    lines = header(
        "hybrid_leg",
        "Hybrid leg, hip mount fixed; loops as site connects; qpos0 = stance (foot at (0, 0, "
        f"-{num(params.nominal_height)}) m). "
        "Hip frame: X forward, Z up, Y left, origin at the crank pivot O. "
        f"Ground and light: {SCENE_NAMES[MJCF_LEG_NAME]}.",
        params.gravity,
    )
    body = writer.body(ROOT_LINK, (0.0, 0.0, 0.0), None, "    ")
    cylinders = list(ACTUATED_JOINTS)
    lines += [
        "  <worldbody>",
        *body,
        "  </worldbody>",
        *equalities(LOOP_CLOSURES),
        *actuators(cylinders, params),
        "  <sensor>",
        '    <framepos name="foot_pos" objtype="site" objname="I_on_foot"/>',
        '    <framelinvel name="foot_vel" objtype="site" objname="I_on_foot"/>',
        '    <framelinacc name="foot_acc" objtype="site" objname="I_on_foot"/>',
        f'    <touch name="{FOOT_FRAME}_touch" site="{FOOT_FRAME}_touch"/>',
        *cylinder_sensors(cylinders),
        "  </sensor>",
        "  <keyframe>",
        *(
            key(name, [stance[n] for n in writer.joint_order], servo_ctrl(cylinders, stance))
            for name in HOME_KEYS
        ),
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


def _quadruped_pose(
    params: QuadrupedParameters, feet: dict[str, tuple[float, float, float]]
) -> dict[str, float]:
    """Every leg joint's coordinate with each foot at ``feet[leg]`` in its hip frame [rad or m]."""
    values = {}
    for leg in LEG_NAMES:
        foot = np.array([feet[leg]])
        if is_mirrored(leg):
            foot = foot @ MIRROR_Y  # a right leg is the mirrored single leg
        pose = inverse_kinematics(foot, params.leg)
        values.update(
            {f"{leg}_{name}": float(v[0]) for name, v in joint_values(pose, params.leg).items()}
        )
    return values


def build_quadruped_mjcf(params: QuadrupedParameters | None = None, model: str = "precise") -> str:
    """The quadruped's MJCF text: free trunk (standing at qpos0), 24 loop connects, 24 actuators.

    Args:
        params: Quadruped parameters (default: the packaged ones).
        model: The variant (:data:`MODELS`): its step, Jacobian, loop time constant and servo gains.

    Raises:
        LegPinValueError: An unknown variant.
    """
    settings = model_settings(model)
    params = params or load_quadruped_parameters()
    links, joints = build_quadruped_tree(params)
    leg_stance = stance_joint_values(params.leg)
    stance = {f"{leg}_{name}": value for leg in LEG_NAMES for name, value in leg_stance.items()}
    writer = TreeWriter(links, joints, stance, {f"{leg}_foot" for leg in LEG_NAMES})
    height = quadruped_stance_height_m(params)
    trunk = [
        '<freejoint name="trunk_free"/>',
        '<geom name="trunk_contact" class="collision" type="box" '
        f'size="{vec(0.5 * np.asarray(params.trunk_size))}" material="trunk"/>',
        f'<site name="{TRUNK_LINK}_imu" pos="0 0 0" size="0.01" group="4"/>',
    ]
    body = writer.body(TRUNK_LINK, (0.0, 0.0, height), None, "    ", trunk)
    cylinders = quadruped_actuated_joints()
    trot = _quadruped_pose(params, trot_start_feet(params))
    base = [0.0, 0.0, height, 1.0, 0.0, 0.0, 0.0]
    name = QUADRUPED_FILES[model]
    lines = header(
        "hybrid_quadruped" + ("" if model == PRECISE.name else f"_{model}"),
        "Quadruped on four hybrid legs: free trunk, loops as site connects, feet touching the "
        f"ground z = 0 at qpos0 (stance: feet {num(params.leg.nominal_height)} m below the hips). "
        "Trunk frame: X forward, Z up, Y left. "
        f"Ground and light: {SCENE_NAMES[name]}." + _variant_note(settings),
        params.leg.gravity,
        settings,
    )
    lines += [
        "  <worldbody>",
        *body,
        "  </worldbody>",
        *equalities(quadruped_loops()),
        *actuators(cylinders, params.leg, settings),
        *quadruped_sensors(cylinders),
        "  <keyframe>",
        *(
            key(name, base + [stance[n] for n in writer.joint_order], servo_ctrl(cylinders, stance))
            for name in HOME_KEYS
        ),
        key(
            "trot_start", base + [trot[n] for n in writer.joint_order], servo_ctrl(cylinders, trot)
        ),
        "  </keyframe>",
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def _variant_note(settings: SimulationSettings) -> str:
    """What a fast variant's header comment adds: what differs from ``quadruped.xml``."""
    if settings.name == PRECISE.name:
        return ""
    return (
        f" Variant {settings.name!r} of {MJCF_QUADRUPED_NAME}: the same bodies, inertias, loops, "
        f"contacts, sensors and keyframes; step {num(settings.timestep_s)} s, "
        f"{settings.jacobian} Jacobian, loop time constant 2 steps, servo gains of the same "
        "stability margins (docs/fast-model.md)."
    )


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
        f"<!-- Scene: {robot_file} on a ground plane (contype 0, conaffinity 1: "
        "the robot's contact geoms touch it, never each other). "
        "View it with python -m mujoco.viewer, its mjcf option naming this file. -->",
        f'<mujoco model="{robot_file.removesuffix(".xml")} scene">',
        f'  <statistic center="{center}" extent="{num(extent_m)}"/>',
        "  <asset>",
        '    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" '
        'width="512" height="3072"/>',
        '    <texture name="grid" type="2d" builtin="checker" '
        'rgb1="0.82 0.84 0.86" rgb2="0.72 0.74 0.76" width="512" height="512"/>',
        '    <material name="ground" texture="grid" texrepeat="8 8" reflectance="0.1"/>',
        "  </asset>",
        "  <worldbody>",
        f'    <light pos="{light_pos}" dir="{light_dir}" directional="true"/>',
        f'    <geom name="ground" type="plane" size="0 0 0.05" pos="0 0 {num(ground_z_m)}" '
        f'material="ground" contype="0" conaffinity="1" solref="{vec(CONTACT_SOLREF)}"/>',
        "  </worldbody>",
        f'  <include file="{robot_file}"/>',
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def scene_files(params: LegParameters | None = None) -> dict[str, str]:
    """Scene file name -> text.

    The leg's ground at its stance foot sphere's bottom, the quadruped's at z = 0.

    Args:
        params: Leg parameters (the nominal stance height; default: the packaged ones).
    """
    params = resolve_parameters(params)
    leg_ground = -(params.nominal_height + FOOT_RADIUS_M)
    return {
        SCENE_NAMES[MJCF_LEG_NAME]: build_scene_mjcf(
            MJCF_LEG_NAME, leg_ground, "0 -2 2", "0 1 -1", "0 0 -0.4", 1.0
        ),
        **{
            SCENE_NAMES[name]: build_scene_mjcf(name, 0.0, "0 -3 4", "0 1 -1.2", "0 0 0.45", 1.5)
            for name in QUADRUPED_FILES.values()
        },
    }


def mjcf_files(
    params: LegParameters | None = None, quadruped_params: QuadrupedParameters | None = None
) -> dict[str, str]:
    """File name -> text of the generated MJCF files.

    Single leg and quadruped (its three variants), each robot file and its scene.

    Args:
        params: Leg parameters (default: the packaged ones).
        quadruped_params: Quadruped parameters (default: the packaged ones, with ``params`` as
            legs).
    """
    params = resolve_parameters(params)
    quadruped_params = quadruped_params or load_quadruped_parameters(leg=params)
    return {
        MJCF_LEG_NAME: build_leg_mjcf(params),
        **{
            name: build_quadruped_mjcf(quadruped_params, model)
            for model, name in QUADRUPED_FILES.items()
        },
        **scene_files(params),
    }


def stale_mjcf_files(
    out_dir: str | Path,
    params: LegParameters | None = None,
    quadruped_params: QuadrupedParameters | None = None,
) -> list[str]:
    """Names of the MJCF files in ``out_dir`` that are missing or differ from a fresh generation."""
    out_dir = Path(out_dir)
    return [
        name
        for name, text in mjcf_files(params, quadruped_params).items()
        if not (out_dir / name).is_file() or not same_meaning((out_dir / name).read_text(), text)
    ]


def write_mjcf_files(
    out_dir: str | Path,
    params: LegParameters | None = None,
    quadruped_params: QuadrupedParameters | None = None,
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


#: The module's public names; the settings (:mod:`leg_pin.model.mjcf_settings`), the cylinders'
#: force range and the foot radius (:mod:`leg_pin.model.description`) are importable from here too.
__all__ = [
    "COLLISION_GROUP",
    "CONTACT_SOLREF",
    "FOOT_FRICTION",
    "FOOT_RADIUS_M",
    "FORCE_GROUP",
    "FRICTION_CONE",
    "HOME_KEYS",
    "IMPRATIO",
    "INTEGRATOR",
    "LOOP_SOLIMP",
    "LOOP_SOLREF",
    "MJCF_LEG_NAME",
    "MJCF_QUADRUPED_NAME",
    "MODELS",
    "QUADRUPED_FILES",
    "SCENE_NAMES",
    "SERVO_GROUP",
    "SERVO_KP_N_PER_M",
    "SERVO_KV_N_S_PER_M",
    "TIMESTEP_S",
    "TOUCH_MARGIN_M",
    "TROT_START_STEP_M",
    "VISUAL_GROUP",
    "build_leg_mjcf",
    "build_quadruped_mjcf",
    "build_scene_mjcf",
    "cylinder_force_range_n",
    "mjcf_files",
    "model_settings",
    "quadruped_stance_height_m",
    "quat_from_matrix",
    "scene_files",
    "servo_ctrlrange_m",
    "stale_mjcf_files",
    "stance_joint_values",
    "trot_start_feet",
    "write_mjcf_files",
]
