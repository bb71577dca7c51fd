"""Drake: a ``MultibodyPlant`` of the leg or the quadruped, loops closed by ball constraints.

:func:`load_drake` parses the URDF with Drake's parser (``pip install "leg_pin[drake]"``; Drake is
imported only here, when first used) and builds, in a ``DiagramBuilder`` with a ``SceneGraph``:

* ``"leg"``: the hip mount welded to the world (frame ``hip_mount`` = the paper's OXYZ, Z up);
  15 positions; ``"quadruped"``: the trunk floating (Drake's quaternion floating joint: positions
  w, x, y, z then x, y, z [m]; 67 positions, 66 velocities) above a ground half space z <= 0 with
  friction :data:`GROUND_FRICTION`. The URDF's ``<collision>`` geometry gives the contacts: the
  foot spheres and the trunk box.
* one ``AddBallConstraint`` per sidecar loop between the two loop-frame links (each at its link
  origin), which needs Drake's SAP discrete solver (set here; the plant is discrete, time step
  ``time_step_s``);
* one joint actuator per cylinder from the URDF's ``<transmission>`` elements, effort limit
  16.89 kN (the URDF's ``effort``: the push; Drake's limits are symmetric, so the 10.29 kN pull
  limit is not enforced by Drake). Actuation input: cylinder forces [N], in actuator order
  (:attr:`DrakeRobot.actuated_joints`).

Joint names and coordinates are the URDF's (cylinder lengths [m], angles [rad]); Drake orders
its positions its own way: map a configuration joint by joint by name
(:meth:`DrakeRobot.set_joint_positions`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import LegPinError, LegPinValueError
from ..model.description import ROOT_LINK
from ..model.loader import read_sidecar
from ..model.quadruped_description import TRUNK_LINK
from ._files import check_robot, robot_files

#: The command that installs Drake for leg_pin.
INSTALL_HINT = 'pip install "leg_pin[drake]"'
#: Ground friction coefficient (static = dynamic), as the MJCF's foot contacts.
GROUND_FRICTION = 1.0
#: Default discrete time step [s].
TIME_STEP_S = 1e-3


class DrakeMissingError(LegPinError):
    """Drake (``pydrake``) is not installed."""


def import_pydrake() -> Any:
    """Import ``pydrake.all``.

    Raises:
        DrakeMissingError: Drake is not installed (one line naming the install command).
    """
    try:
        import pydrake.all as drake
    except ImportError as exc:
        raise DrakeMissingError(
            f"Drake is not installed (no module pydrake): {INSTALL_HINT}"
        ) from exc
    return drake


@dataclass
class DrakeRobot:
    """A Drake diagram holding the robot's plant and scene graph, and a context of it.

    Attributes:
        diagram: The built ``Diagram``.
        plant: Its ``MultibodyPlant`` (finalised, discrete, SAP).
        context: A diagram context (default state: every joint at 0, trunk at the origin).
        actuated_joints: Cylinder joint names in actuator order (the actuation input's order).
        loops: The sidecar's loop-frame pairs, one ball constraint each.
    """

    diagram: Any
    plant: Any
    context: Any
    actuated_joints: list[str]
    loops: list[tuple[str, str]]
    servo: bool = False

    @property
    def plant_context(self) -> Any:
        """The plant's context inside :attr:`context`."""
        return self.plant.GetMyMutableContextFromRoot(self.context)

    def total_mass(self) -> float:
        """Sum of every body's mass [kg]."""
        plant = self.plant
        drake = import_pydrake()
        return float(
            sum(
                plant.get_body(drake.BodyIndex(i)).default_mass()
                for i in range(1, plant.num_bodies())
            )
        )

    def set_joint_positions(self, positions: dict[str, float]) -> None:
        """Set one-coordinate joints by URDF name [rad or m]; the others keep their values.

        Raises:
            LegPinValueError: A name that is not a one-coordinate joint of the plant, or a value
                that is not a finite number.
        """
        q = self.plant.GetPositions(self.plant_context)
        for name, value in positions.items():
            if (
                not self.plant.HasJointNamed(name)
                or self.plant.GetJointByName(name).num_positions() != 1
            ):
                raise LegPinValueError(
                    f"joint {name!r} is not a one-coordinate joint of this Drake plant"
                )
            q[self.plant.GetJointByName(name).position_start()] = _finite_vector(
                value, 1, f"joint {name}"
            )[0]
        self.plant.SetPositions(self.plant_context, q)

    def set_base_pose(self, position_m, quaternion_wxyz=(1.0, 0.0, 0.0, 0.0)) -> None:
        """Place the quadruped's trunk in the world (position [m], unit quaternion w, x, y, z)."""
        drake = import_pydrake()
        pose = drake.RigidTransform(
            drake.Quaternion(np.asarray(quaternion_wxyz, dtype=float)), position_m
        )
        self.plant.SetFreeBodyPose(self.plant_context, self.plant.GetBodyByName(TRUNK_LINK), pose)

    def set_cylinder_forces(self, forces_n) -> None:
        """Fix the actuation input: one force per cylinder [N], in :attr:`actuated_joints` order.

        Raises:
            LegPinValueError: Not one finite force per cylinder.
        """
        forces = _finite_vector(forces_n, len(self.actuated_joints), "cylinder forces [N]")
        self.plant.get_actuation_input_port().FixValue(self.plant_context, forces)

    def set_servo_targets(self, lengths_m, rates_m_s=None) -> None:
        """Fix the servos' desired state: cylinder lengths [m] and rates [m/s] (default 0).

        In actuator order.

        Raises:
            LegPinValueError: The plant was built without servos (``servo_gains=None``), or not one
                finite length (rate) per cylinder.
        """
        if not self.servo:
            raise LegPinValueError(
                "this Drake plant has no servos: "
                "build it with load_drake(..., servo_gains=(kp, kv))"
            )
        n = len(self.actuated_joints)
        lengths = _finite_vector(lengths_m, n, "servo target lengths [m]")
        rates = (
            np.zeros(n)
            if rates_m_s is None
            else _finite_vector(rates_m_s, n, "servo target rates [m/s]")
        )
        instance = self.plant.get_joint_actuator(
            self.plant.GetJointActuatorIndices()[0]
        ).model_instance()
        port = self.plant.get_desired_state_input_port(instance)
        port.FixValue(self.plant_context, np.concatenate([lengths, rates]))

    def body_position(self, body: str) -> np.ndarray:
        """World position of a body's (URDF link's) origin [m]."""
        return np.array(
            self.plant.GetBodyByName(body).EvalPoseInWorld(self.plant_context).translation()
        )

    def loop_gaps(self) -> np.ndarray:
        """Distance between the two frames of every loop [m]."""
        return np.array(
            [np.linalg.norm(self.body_position(a) - self.body_position(b)) for a, b in self.loops]
        )

    def simulate(self, seconds: float) -> None:
        """Advance the state by ``seconds`` [s] (``Simulator`` on :attr:`context`)."""
        drake = import_pydrake()
        simulator = drake.Simulator(self.diagram, self.context)
        simulator.AdvanceTo(self.context.get_time() + seconds)


class _DropMessage(logging.Filter):
    """Drops the log records whose message contains a given text."""

    def __init__(self, text: str) -> None:
        super().__init__()
        self.text = text

    def filter(self, record: logging.LogRecord) -> bool:
        """Keep the record unless it carries :attr:`text`."""
        return self.text not in record.getMessage()


def _finite_vector(values: Any, size: int, what: str) -> np.ndarray:
    """``values`` as a float vector of ``size`` finite numbers, else a one-line LegPinValueError."""
    try:
        vector = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise LegPinValueError(f"{what} = {values!r}: not numbers") from None
    if vector.size != size:
        raise LegPinValueError(f"{what}: {vector.size} values given, the plant needs {size}")
    if not np.isfinite(vector).all():
        raise LegPinValueError(f"{what} = {vector.tolist()}: must be finite")
    return vector


def _check_gains(servo_gains: Any) -> tuple[float, float] | None:
    """``None``, or ``(kp, kv)`` as two finite numbers >= 0 (Drake aborts the process on others)."""
    if servo_gains is None:
        return None
    try:
        kp, kv = (float(g) for g in servo_gains)
    except (TypeError, ValueError):
        raise LegPinValueError(
            f"servo_gains = {servo_gains!r}: must be None or (kp [N/m], kv [N s/m])"
        ) from None
    if not (np.isfinite([kp, kv]).all() and kp >= 0.0 and kv >= 0.0):
        raise LegPinValueError(
            f"servo_gains = ({kp!r}, {kv!r}): kp and kv must be finite numbers >= 0"
        )
    return kp, kv


def _actuator_order(plant: Any) -> list[str]:
    return [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()]


def load_drake(
    robot: str = "leg",
    time_step_s: float = TIME_STEP_S,
    *,
    servo_gains: tuple[float, float] | None = None,
) -> DrakeRobot:
    """Build the leg (hip welded) or the quadruped (floating, on the ground) as a Drake plant.

    The plant includes the robot's loops.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.
        time_step_s: The discrete plant's time step [s], > 0.
        servo_gains: ``None`` (default): pure force control, the actuation input is the cylinder
            forces. ``(kp [N/m], kv [N s/m])``: every cylinder actuator is also a PD servo (SAP's
            implicit PD, stable at any gain; e.g. the MJCF servos' 1e9, 1e6) on the desired state
            of :meth:`DrakeRobot.set_servo_targets`, the actuation input its feed-forward force.

    Returns:
        The :class:`DrakeRobot`; the leg: 15 positions, 6 ball constraints, 3 actuators, 16.75 kg;
        the quadruped: 67 positions, 66 velocities, 24 constraints, 12 actuators, 244.648 kg.

    Raises:
        DrakeMissingError: Drake is not installed.
        LegPinValueError: Unknown robot, a time step that is not a positive number, or servo
            gains that are not two finite numbers >= 0.
        ModelFileError: The URDF or the sidecar is missing or malformed.
        LegPinError: Drake refuses the model (the message names Drake and its reason).
    """
    check_robot(robot)
    number = isinstance(time_step_s, (int, float)) and not isinstance(time_step_s, bool)
    if not number or not 0.0 < time_step_s < float("inf"):
        raise LegPinValueError(f"time_step_s = {time_step_s!r} s must be a positive finite number")
    gains = _check_gains(servo_gains)
    # Drake warns that a rigid half space takes no part in *deformable* contact (there is none):
    # that one message is dropped, every other one passes.
    quiet = _DropMessage("half spaces are not currently supported for deformable contact")
    logging.getLogger("drake").addFilter(quiet)
    try:
        return _build(robot, float(time_step_s), gains)
    finally:
        logging.getLogger("drake").removeFilter(quiet)


def _build(robot: str, time_step_s: float, servo_gains: tuple[float, float] | None) -> DrakeRobot:
    drake = import_pydrake()
    urdf_path, sidecar_path = robot_files(robot)
    loops = read_sidecar(sidecar_path).closed_loop
    builder = drake.DiagramBuilder()
    plant, _ = drake.AddMultibodyPlantSceneGraph(builder, time_step_s)
    try:
        drake.Parser(plant).AddModels(str(urdf_path))
        if robot == "leg":
            plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(ROOT_LINK))
        else:
            friction = drake.CoulombFriction(GROUND_FRICTION, GROUND_FRICTION)
            plant.RegisterCollisionGeometry(
                plant.world_body(), drake.RigidTransform(), drake.HalfSpace(), "ground", friction
            )
        plant.set_discrete_contact_approximation(drake.DiscreteContactApproximation.kSap)
        for a, b in loops:
            plant.AddBallConstraint(
                plant.GetBodyByName(a), np.zeros(3), plant.GetBodyByName(b), np.zeros(3)
            )
        if servo_gains is not None:
            kp, kv = servo_gains
            for index in plant.GetJointActuatorIndices():
                plant.get_joint_actuator(index).set_controller_gains(
                    drake.PdControllerGains(p=kp, d=kv)
                )
        plant.Finalize()
    except RuntimeError as exc:
        raise LegPinError(
            f"Drake cannot build the {robot} from {urdf_path}: {' '.join(str(exc).split())}"
        ) from exc
    diagram = builder.Build()
    robot_ = DrakeRobot(
        diagram,
        plant,
        diagram.CreateDefaultContext(),
        _actuator_order(plant),
        list(loops),
        servo_gains is not None,
    )
    robot_.set_cylinder_forces(np.zeros(plant.num_actuators()))
    if robot_.servo:
        robot_.set_servo_targets(np.zeros(plant.num_actuators()))
    return robot_
