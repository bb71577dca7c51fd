"""Load the leg or the quadruped into PyBullet, with the loops closed by point-to-point constraints.

PyBullet reads the URDF's spanning tree only; each loop of the sidecar becomes one
``JOINT_POINT2POINT`` user constraint between the two loop frames (massless links on fixed
joints, so a link's frame is its URDF frame). Every URDF link carries an explicit ``<inertial>``
(mass 0 on the frames): PyBullet would otherwise give each frame 1 kg and unit inertia.

The default velocity motors PyBullet puts on every joint are switched off, so the model moves
under gravity and the forces the caller applies (``TORQUE_CONTROL``) only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import LegPinError, ModelFileError
from ..model.loader import read_sidecar
from ._files import check_robot, robot_files

#: Largest force a loop constraint may apply [N]: far above any pin force of the leg. PyBullet's
#: default of 500 N is enough for the leg hanging under gravity (pin forces up to 221 N) but not
#: under the stance load: with 1200 N on the foot the pin forces reach 8.06 kN and the 500 N limit
#: let the loops open by 61 mm within 20 ms (1e7 N: 1.7e-5 m).
LOOP_MAX_FORCE_N = 1.0e7


@dataclass
class PyBulletRobot:
    """A robot loaded into a PyBullet client.

    Attributes:
        client: PyBullet physics client id.
        body_id: The multibody's id.
        constraint_ids: One user-constraint id per loop, in sidecar order.
        loop_frames: The frame-name pair of each loop.
        joint_index: Joint name -> PyBullet joint index (moving and fixed joints).
        link_index: Link name -> PyBullet link index (-1 for the root link).
        actuated_joints: The cylinder joints (sidecar ``name_mot`` order).
        urdf_path: The URDF loaded.
        owns_client: True when :func:`load_pybullet` connected the client itself.
    """

    client: int
    body_id: int
    constraint_ids: list[int]
    loop_frames: list[tuple[str, str]]
    joint_index: dict[str, int]
    link_index: dict[str, int]
    actuated_joints: list[str]
    urdf_path: Path
    owns_client: bool = field(default=False)

    def total_mass(self) -> float:
        """Sum of the masses PyBullet gives the root and every link [kg]."""
        import pybullet as p

        n = p.getNumJoints(self.body_id, physicsClientId=self.client)
        return float(sum(p.getDynamicsInfo(self.body_id, k, physicsClientId=self.client)[0] for k in range(-1, n)))

    def set_joint_positions(self, positions: dict[str, float]) -> None:
        """Reset joints to the given coordinates [rad or m] with zero velocity."""
        import pybullet as p

        for name, value in positions.items():
            p.resetJointState(self.body_id, self.joint_index[name], float(value), 0.0, physicsClientId=self.client)

    def apply_joint_forces(self, forces: dict[str, float]) -> None:
        """Apply generalised forces [N or N m] on joints for the next step (``TORQUE_CONTROL``)."""
        import pybullet as p

        for name, value in forces.items():
            p.setJointMotorControl2(
                self.body_id, self.joint_index[name], p.TORQUE_CONTROL, force=float(value), physicsClientId=self.client
            )

    def link_position(self, link: str) -> np.ndarray:
        """World position of a link's frame origin [m] (for the massless frames: the frame point)."""
        import pybullet as p

        index = self.link_index[link]
        if index < 0:
            return np.array(p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)[0])
        state = p.getLinkState(self.body_id, index, computeForwardKinematics=True, physicsClientId=self.client)
        return np.array(state[4])

    def loop_gaps(self) -> np.ndarray:
        """Distance between the two frames of every loop [m]."""
        return np.array([np.linalg.norm(self.link_position(a) - self.link_position(b)) for a, b in self.loop_frames])

    def disconnect(self) -> None:
        """Disconnect the client if :func:`load_pybullet` created it."""
        import pybullet as p

        if self.owns_client:
            p.disconnect(physicsClientId=self.client)


def load_pybullet(
    robot: str = "leg",
    client: int | None = None,
    urdf_path: str | Path | None = None,
    base_position_m=(0.0, 0.0, 0.0),
) -> PyBulletRobot:
    """Load the leg (hip fixed) or the quadruped (free trunk) into PyBullet and close its loops.

    Args:
        robot: ``"leg"`` or ``"quadruped"``.
        client: A connected PyBullet client id; ``None`` connects a new ``DIRECT`` client.
        urdf_path: URDF to load (default: the packaged file of ``robot``); its sidecar
            ``*.loops.yaml`` must lie beside it.
        base_position_m: World position of the root link (hip mount or trunk) [m].

    Returns:
        The :class:`PyBulletRobot` with its body id and one constraint id per loop.

    Raises:
        LegPinValueError: Unknown robot name.
        ModelFileError: A missing file, or a sidecar naming a frame or joint the URDF lacks.
        LegPinError: PyBullet is not installed (it is the optional extra ``leg_pin[pybullet]``).
    """
    try:
        import pybullet as p
    except ImportError as exc:
        raise LegPinError(f"PyBullet is not installed ({exc}): pip install 'leg_pin[pybullet]'") from None

    check_robot(robot)
    path = Path(urdf_path) if urdf_path is not None else robot_files(robot)[0]
    if not path.is_file():
        raise ModelFileError(f"URDF file {path} does not exist")
    sidecar = read_sidecar(path.with_suffix(".loops.yaml"))
    for (a, b), kind in zip(sidecar.closed_loop, sidecar.types, strict=True):
        if kind != "3d":
            raise ModelFileError(
                f"loop sidecar of {path}: loop {a} -- {b} is of type {kind!r}; PyBullet's point-to-point "
                "constraint closes 3d (point) loops only"
            )
    owns = client is None
    if client is None:
        client = p.connect(p.DIRECT)
    try:
        return _load(p, client, owns, robot, path, sidecar, base_position_m)
    except BaseException:
        if owns:  # never leave a client this call connected behind
            p.disconnect(physicsClientId=client)
        raise


def _load(p, client: int, owns: bool, robot: str, path: Path, sidecar, base_position_m) -> PyBulletRobot:
    """Load the URDF into ``client``, switch off the default motors and close the loops."""
    body = p.loadURDF(
        str(path),
        basePosition=[float(v) for v in base_position_m],
        useFixedBase=robot == "leg",
        flags=p.URDF_USE_INERTIA_FROM_FILE,
        physicsClientId=client,
    )
    if body < 0:  # pragma: no cover - PyBullet raises on a file it cannot parse
        raise ModelFileError(f"PyBullet could not load {path}")
    joint_index: dict[str, int] = {}
    link_index: dict[str, int] = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
    for k in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, k, physicsClientId=client)
        joint_index[info[1].decode()] = k
        link_index[info[12].decode()] = k
        if info[2] != p.JOINT_FIXED:  # switch off the default velocity motor
            p.setJointMotorControl2(body, k, p.VELOCITY_CONTROL, force=0.0, physicsClientId=client)
    for name in sidecar.name_mot:
        if name not in joint_index:
            raise ModelFileError(f"loop sidecar of {path}: actuated joint {name!r} is not in the URDF")
    constraints = []
    for a, b in sidecar.closed_loop:
        for frame in (a, b):
            if frame not in link_index:
                raise ModelFileError(f"loop sidecar of {path}: frame {frame!r} is not a link of the URDF")
        cid = p.createConstraint(
            body,
            link_index[a],
            body,
            link_index[b],
            p.JOINT_POINT2POINT,
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            physicsClientId=client,
        )
        p.changeConstraint(cid, maxForce=LOOP_MAX_FORCE_N, physicsClientId=client)
        constraints.append(cid)
    return PyBulletRobot(
        client,
        body,
        constraints,
        list(sidecar.closed_loop),
        joint_index,
        link_index,
        list(sidecar.name_mot),
        path,
        owns,
    )
