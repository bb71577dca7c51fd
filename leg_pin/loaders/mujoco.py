"""Load the leg or the quadruped into MuJoCo, with its loops as site-to-site connects.

* :func:`load_mujoco` reads the generated MJCF (``mjcf/*.xml`` or the packaged copy) and
  :func:`mujoco_from_parameters` builds the same model in memory from (possibly varied)
  parameters; both check that the loops are closed at ``qpos0`` (the stance pose) and raise a
  leg_pin error if MuJoCo cannot assemble the leg. The quadruped comes in its scene (the robot
  file included by ``scene_quadruped.xml``: ground plane and light), the leg alone (hip fixed in
  the air; ``scene=True`` adds its ground). ``actuation="servo"`` (default) is the files' own
  setting: the position servos act (ctrl = target length [m]) and the force actuators' group is
  disabled; ``actuation="force"`` turns it round (``model.opt.disableactuator``, MuJoCo's
  ``actuatorgroupdisable``), so only the force actuators act, ctrl = cylinder force [N].
  ``model`` picks the quadruped's variant (:data:`~leg_pin.model.mjcf.MODELS`): ``"precise"``
  (default, ``quadruped.xml``), ``"fast"`` (``quadruped_fast.xml``, 1 ms step) or ``"learning"``
  (``quadruped_learning.xml``, 2 ms); the leg has the precise model only.
* :func:`load_mujoco_urdf` goes the other way a user without the MJCF would: the URDF through
  ``MjSpec``, a free joint for the quadruped, a site at every loop frame and one connect per loop,
  with the generated MJCF's timestep, solver options and connect ``solref``/``solimp``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._util.mujoco import import_mujoco
from .._util.text import read_text_file
from ..errors import LegPinValueError, ModelFileError, MujocoAssemblyError, WorkspaceError
from ..model.files import generated_dir
from ..model.loader import read_sidecar
from ..model.mjcf import (
    FORCE_GROUP,
    MJCF_LEG_NAME,
    MJCF_QUADRUPED_NAME,
    MODELS,
    QUADRUPED_FILES,
    SCENE_NAMES,
    SERVO_GROUP,
    build_leg_mjcf,
    build_quadruped_mjcf,
    model_settings,
    scene_files,
)
from ..model.mjcf_settings import (
    FRICTION_CONE,
    IMPRATIO,
    INTEGRATOR,
    LOOP_SOLIMP,
    SOLVER,
    SOLVER_ITERATIONS,
    SOLVER_TOLERANCE,
    TIMESTEP_S,
)
from ..model.params import LegParameters
from ..model.quadruped_description import QuadrupedParameters
from ._files import check_robot, robot_files
from ._mjcf_compile import compile_in_child
from ._mjcf_limits import check_mjcf

#: Robot name -> MJCF file name.
MJCF_ROBOTS = {"leg": MJCF_LEG_NAME, "quadruped": MJCF_QUADRUPED_NAME}
#: Largest MJCF file read [bytes] (the quadruped's is about 0.2 MB).
MAX_MJCF_BYTES = 32 * 1024 * 1024
#: Largest loop gap accepted at ``qpos0`` [m].
ASSEMBLY_TOLERANCE_M = 1e-9
#: Actuation modes: ``"servo"`` the servos act (the files' default); ``"force"`` the force actuators
#: act.
ACTUATIONS = ("servo", "force")


def mjcf_dir() -> Path:
    """Folder of the generated MJCF files (``leg_pin/mjcf`` in a wheel, ``mjcf/`` in a checkout).

    Raises:
        ModelFileError: Neither folder holds the files.
    """
    return generated_dir("mjcf", MJCF_LEG_NAME)


@dataclass
class MujocoRobot:
    """A MuJoCo model of the leg or the quadruped and its data.

    Attributes:
        model: The ``mujoco.MjModel``.
        data: A ``mujoco.MjData`` at ``qpos0`` (the stance pose).
        source: The file read, or ``"<generated>"``.
    """

    model: Any
    data: Any
    source: str

    def qpos_index(self, joint: str) -> int:
        """Index in ``qpos`` of a one-coordinate joint (URDF joint name)."""
        return int(self.model.joint(joint).qposadr[0])

    def loop_gaps(self) -> np.ndarray:
        """Distance between the two sites of every loop connect at the current ``qpos`` [m]."""
        mujoco = import_mujoco()

        mujoco.mj_kinematics(self.model, self.data)
        one, two = self.model.eq_obj1id, self.model.eq_obj2id
        return np.linalg.norm(self.data.site_xpos[one] - self.data.site_xpos[two], axis=1)


def _check_actuation(actuation: object) -> str:
    if not isinstance(actuation, str) or actuation not in ACTUATIONS:
        raise LegPinValueError(f"actuation {actuation!r} is not one of {list(ACTUATIONS)}")
    return actuation


def _robot_file(robot: str, model: object) -> str:
    """The MJCF file name of ``robot`` in variant ``model``.

    Raises:
        LegPinValueError: An unknown variant, or a variant other than the precise one for the leg.
    """
    settings = model_settings(model)
    if robot == "leg" and settings.name != "precise":
        raise LegPinValueError(
            f"model = {model!r}: the leg has the 'precise' model only "
            f"(the quadruped's variants: {', '.join(MODELS)})"
        )
    return MJCF_LEG_NAME if robot == "leg" else QUADRUPED_FILES[settings.name]


def _compile(
    xml: str, source: str, assets: dict[str, bytes] | None = None, path: Path | None = None
) -> Any:
    mujoco = import_mujoco()

    try:
        if path is not None:
            return mujoco.MjModel.from_xml_path(str(path))
        return mujoco.MjModel.from_xml_string(xml, assets or {})
    except ValueError as exc:
        raise ModelFileError(
            f"MuJoCo cannot compile {source}: {' '.join(str(exc).split())}"
        ) from exc


def _assemble(model: Any, source: str, actuation: str) -> MujocoRobot:
    mujoco = import_mujoco()

    if actuation == "force":  # the files' default is the other way round: servos on, forces off
        model.opt.disableactuator = (model.opt.disableactuator & ~(1 << FORCE_GROUP)) | (
            1 << SERVO_GROUP
        )
    robot = MujocoRobot(model, mujoco.MjData(model), source)
    gaps = robot.loop_gaps()
    if gaps.size and not gaps.max() <= ASSEMBLY_TOLERANCE_M:
        k = int(np.nanargmax(gaps))
        raise ModelFileError(
            f"{source}: MuJoCo cannot assemble the leg: loop {model.eq(k).name} is open by "
            f"{gaps[k]:.3e} m at qpos0 (limit {ASSEMBLY_TOLERANCE_M:g} m)"
        )
    return robot


def _with_scene(robot: str, scene: bool | None) -> bool:
    if scene is not None and not isinstance(scene, bool):
        raise LegPinValueError(f"scene {scene!r} is not True, False or None")
    return robot == "quadruped" if scene is None else scene


def load_mujoco(
    robot: str = "leg",
    path: str | Path | None = None,
    *,
    actuation: str = "servo",
    scene: bool | None = None,
    model: str = "precise",
) -> MujocoRobot:
    """Load the leg (hip fixed) or the quadruped (free trunk on a ground plane) from its MJCF.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.
        path: MJCF file (default: the committed/packaged file of ``robot``, or its scene); files it
            includes are read from its folder. What it and its includes expand to is bounded
            before MuJoCo reads them (:mod:`leg_pin.loaders._mjcf_limits`: replicate counts,
            bodies, geoms, elements, include depth, bytes), and MuJoCo compiles it in a child
            process stopped after ``COMPILE_TIMEOUT_S`` (:mod:`leg_pin.loaders._mjcf_compile`;
            about 0.4 s more); the packaged files compile in this process.
        actuation: ``"servo"`` (the files' default: the servos act, ctrl of ``<joint>_servo`` =
            target length [m]; the force actuators' group disabled) or ``"force"`` (the servo group
            disabled: ctrl of ``<joint>_force`` = cylinder force [N], the servos apply nothing).
        scene: Load the robot's scene file (ground plane, light) instead of the robot file; default
            ``None``: the quadruped in its scene, the leg alone. Ignored with ``path``.
        model: The quadruped's variant: ``"precise"`` (``quadruped.xml``), ``"fast"``
            (``quadruped_fast.xml``) or ``"learning"`` (``quadruped_learning.xml``); the leg's is
            ``"precise"``. Ignored with ``path``.

    Raises:
        LegPinValueError: Unknown robot name, actuation, scene value or model.
        ModelFileError: A missing file, one that expands beyond a limit, one MuJoCo cannot compile
            (or not within the time limit), or loops open at ``qpos0``.
    """
    check_robot(robot)
    _check_actuation(actuation)
    name = _robot_file(robot, model)
    if path is not None:
        file = Path(path)
    else:
        file = mjcf_dir() / (SCENE_NAMES[name] if _with_scene(robot, scene) else name)
    text = read_text_file(
        file, "MJCF file", ModelFileError, MAX_MJCF_BYTES
    )  # exists, is text, is not huge
    check_mjcf(file, text, MAX_MJCF_BYTES)  # what it and its includes expand to
    if (
        path is None
    ):  # the committed/packaged file: generated, compiled by the tests in milliseconds
        return _assemble(_compile("", str(file), path=file), str(file), actuation)
    return _assemble(compile_in_child(file, str(file)), str(file), actuation)


def mujoco_from_parameters(
    params: LegParameters | None = None,
    quadruped: QuadrupedParameters | None = None,
    robot: str = "leg",
    *,
    actuation: str = "servo",
    scene: bool | None = None,
    model: str = "precise",
    spec_hook: Callable[[Any], None] | None = None,
) -> MujocoRobot:
    """Build the leg or quadruped MuJoCo model in memory from parameters.

    Args:
        params: Leg parameters (default: the packaged ones); used for ``robot="leg"``.
        quadruped: Quadruped parameters (default: the packaged ones); used for
            ``robot="quadruped"``.
        robot: ``"leg"`` or ``"quadruped"``.
        actuation: ``"servo"`` or ``"force"``, as in :func:`load_mujoco`.
        scene: With the robot's ground plane and light, as in :func:`load_mujoco` (default: the
            quadruped yes, the leg no).
        model: The quadruped's variant, as in :func:`load_mujoco` (``"precise"``, ``"fast"``,
            ``"learning"``).
        spec_hook: Called with the ``mujoco.MjSpec`` of the model (its scene included) before it is
            compiled, to edit it (a terrain, a payload, another friction); None: compiled as
            generated.

    Raises:
        LegPinValueError: Unknown robot name, actuation, scene value or model.
        MujocoAssemblyError: A pose the model is built at (the stance pose, with its height in the
            error) is outside the leg's workspace: the leg cannot be assembled (a
            :class:`~leg_pin.errors.WorkspaceError`).
        ModelFileError: MuJoCo cannot compile the model, or its loops are open at ``qpos0``.
    """
    check_robot(robot)
    _check_actuation(actuation)
    name = _robot_file(robot, model)
    with_scene = _with_scene(robot, scene)
    try:
        xml = build_leg_mjcf(params) if robot == "leg" else build_quadruped_mjcf(quadruped, model)
    except MujocoAssemblyError:  # the stance pose: the error says so already
        raise
    except (
        WorkspaceError
    ) as exc:  # another pose the model is built at (the reference pose, the trot's start)
        raise MujocoAssemblyError(str(exc)) from exc
    source = f"<generated {robot}>" if model == "precise" else f"<generated {robot}, {model}>"
    if with_scene:
        xml, assets = scene_files(params)[SCENE_NAMES[name]], {name: xml.encode()}
    else:
        assets = {}
    if spec_hook is None:
        return _assemble(_compile(xml, source, assets), source, actuation)
    return _assemble(_compile_edited(xml, source, assets, spec_hook), source, actuation)


def _compile_edited(
    xml: str, source: str, assets: dict[str, bytes], hook: Callable[[Any], None]
) -> Any:
    """Compile ``xml`` through a ``mujoco.MjSpec`` that ``hook`` edits first."""
    mujoco = import_mujoco()

    spec = mujoco.MjSpec.from_string(xml, include=assets)  # the generated files parse
    hook(spec)  # its own errors are its own
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelFileError(
            f"MuJoCo cannot compile {source} as edited: {' '.join(str(exc).split())}"
        ) from exc


def _simulation_settings(spec: Any, timestep_s: float) -> None:
    """Give ``spec`` the generated MJCF's ``<option>``.

    Its step [s], integrator, solver and friction cone.
    """
    mujoco = import_mujoco()

    if not (isinstance(timestep_s, int | float) and np.isfinite(timestep_s) and timestep_s > 0):
        raise LegPinValueError(f"timestep_s {timestep_s!r} is not a positive number of seconds")
    spec.option.timestep = float(timestep_s)
    spec.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{INTEGRATOR.upper()}")
    spec.option.solver = getattr(mujoco.mjtSolver, f"mjSOL_{SOLVER.upper()}")
    spec.option.iterations = SOLVER_ITERATIONS
    spec.option.tolerance = SOLVER_TOLERANCE
    spec.option.cone = getattr(mujoco.mjtCone, f"mjCONE_{FRICTION_CONE.upper()}")
    spec.option.impratio = IMPRATIO


def _numbers(values: Sequence[float], count: int, name: str) -> list[float]:
    """``values`` as ``count`` finite floats, or a :class:`LegPinValueError` naming ``name``."""
    try:
        out = [float(v) for v in values]
    except (TypeError, ValueError):
        out = []
    if len(out) != count or not np.isfinite(out).all():
        raise LegPinValueError(f"{name} = {values!r}: expected {count} finite numbers")
    return out


def load_mujoco_urdf(
    robot: str = "leg",
    *,
    timestep_s: float = TIMESTEP_S,
    loop_solref: Sequence[float] | None = None,
    loop_solimp: Sequence[float] = LOOP_SOLIMP,
) -> tuple[Any, Any]:
    """Load a robot into MuJoCo from its URDF and loop sidecar (the README's snippet).

    MuJoCo welds a URDF's root link to the world and merges the massless loop-frame links (fixed
    joints) into their parents, so: the quadruped's trunk gets a free joint (qpos = world position
    [m], quaternion w, x, y, z, then the 60 leg joints; nq 67, nv 66), and a site is put where each
    loop frame sits on its parent body (position from the URDF's ``<frame>_fixed`` joint [m]); each
    loop becomes a site-to-site ``mjEQ_CONNECT`` equality. The leg: nq = nv = 15, 6 equalities,
    16.75 kg; the quadruped: 24 equalities, 244.648 kg. Hinge and slide joints carry the URDF's
    names; a slide (cylinder) coordinate is the cylinder's length [m].

    The model simulates with the generated MJCF's settings (:mod:`leg_pin.model.mjcf_settings`):
    step 5e-5 s, semi-implicit Euler, Newton solver (100 iterations, tolerance 1e-12), elliptic
    friction cone, impratio 100, and on every connect ``solref`` (1e-4 s, 1) and ``solimp`` d =
    0.9999. The connects' softness is what matters: hanging under gravity for 1 s (hip fixed, no
    actuation) the leg's loops open up to 5.3e-3 m with MuJoCo's defaults (step 2e-3 s, ``solref``
    (0.02 s, 1), ``solimp`` d = 0.9..0.95; 4.7e-3 m at the 5e-5 s step alone), 1.2e-7 m with these.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.
        timestep_s: Simulation step [s] (default: the MJCF's, 5e-5 s).
        loop_solref: Every connect's ``solref`` (time constant [s], damping ratio); default
            ``None``: (2 ``timestep_s``, 1), MuJoCo's stiffest (it raises a time constant below two
            steps to two steps).
        loop_solimp: Every connect's ``solimp`` (d0, d_width, width [m], midpoint, power); default
            the MJCF's, d = 0.9999 (MuJoCo's cap).

    Returns:
        ``(model, spec)``: the compiled ``MjModel`` and the ``MjSpec`` it was compiled from.

    Raises:
        LegPinValueError: Unknown robot name, a timestep that is not a positive number, or a
            ``solref`` / ``solimp`` of the wrong length.
        ModelFileError: The sidecar is missing or malformed.
    """
    mujoco = import_mujoco()
    import yourdfpy

    urdf_path, sidecar_path = robot_files(robot)
    spec = mujoco.MjSpec.from_file(str(urdf_path))
    _simulation_settings(spec, timestep_s)
    solref = (
        [2.0 * float(timestep_s), 1.0]
        if loop_solref is None
        else _numbers(loop_solref, 2, "loop_solref")
    )
    solimp = _numbers(loop_solimp, 5, "loop_solimp")
    if robot == "quadruped":
        spec.worldbody.first_body().add_freejoint()
    urdf = yourdfpy.URDF.load(str(urdf_path), load_meshes=False, build_scene_graph=False)
    loops = read_sidecar(sidecar_path).closed_loop
    for frame in sorted({f for pair in loops for f in pair}):
        joint = urdf.joint_map[f"{frame}_fixed"]
        spec.body(joint.parent).add_site(name=frame, pos=joint.origin[:3, 3])
    for a, b in loops:
        spec.add_equality(
            type=mujoco.mjtEq.mjEQ_CONNECT,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            name1=a,
            name2=b,
            solref=solref,
            solimp=solimp,
        )
    return spec.compile(), spec


def geom_contact_forces(model: Any, data: Any, geoms: Sequence[int] | np.ndarray) -> np.ndarray:
    """World force that the rest of the scene exerts on each of ``geoms`` through its contacts.

    Args:
        model: The ``mujoco.MjModel``.
        data: Its ``mujoco.MjData`` after a step (or ``mj_forward``).
        geoms: Geometry ids, e.g. the four foot spheres.

    Returns:
        (len(geoms), 3) forces [N], world axes, summed over each geom's active contacts.
    """
    out = np.zeros((len(geoms), 3))
    ncon = data.ncon
    if not ncon:
        return out
    force_of, wrench = import_mujoco().mj_contactForce, np.zeros(6)
    contacts = data.contact  # the contacts' ids and frames read at once
    frames, ids = contacts.frame, [int(g) for g in geoms]
    for i, (one, two) in enumerate(contacts.geom[:ncon].tolist()):
        for k, geom in enumerate(ids):
            if geom in (one, two):
                force_of(model, data, i, wrench)
                force = frames[i].reshape(3, 3).T @ wrench[:3]  # on geom2, along normal 1 -> 2
                out[k] += force if two == geom else -force
    return out
