"""Load the leg or the quadruped into PyBullet, with the loops closed by point-to-point constraints.

PyBullet reads the URDF's spanning tree only; each loop of the sidecar becomes one
``JOINT_POINT2POINT`` user constraint between the two loop frames. Every URDF link carries an
explicit ``<inertial>`` (mass 0 on the frames): PyBullet would otherwise give each frame 1 kg and
unit inertia.

PyBullet (3.2) reports no state at all of a body with more than :data:`MAX_PYBULLET_LINKS` links
(``getLinkState``, ``getJointState`` and ``getBasePositionAndOrientation`` fail), and the
quadruped's URDF has 144. Such a URDF is loaded with ``URDF_MERGE_FIXED_LINKS``: the massless frame
links (loop ends, mechanism points, hip mounts) are merged into the moving link that carries them
(the quadruped: 60 links), and each loop constraint's pivots are the frames' points in those links.
Merging costs PyBullet's link poses precision: at the quadruped's closed configurations the links
lie within 1e-7 m of Pinocchio's and the loops read up to 1e-7 m open (unmerged: ~1e-16 m); the leg
(35 links) is loaded unmerged.

The default velocity motors PyBullet puts on every joint are switched off, so the model moves
under gravity and the forces the caller applies (``TORQUE_CONTROL``) only, or the position servos
of :meth:`PyBulletRobot.hold_joint_positions` (``POSITION_CONTROL``, force up to the URDF's effort
limit). The quadruped needs both the servos and a small step (5e-4 s, 100 solver iterations,
``erp`` 1) to stand. Tuning: docs/results.md#pybullets-step-solver-iterations-and-servos.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import LegPinError, ModelFileError
from ..model.loader import read_sidecar
from ._files import check_robot, robot_files

#: Largest force a loop constraint may apply [N]: far above any pin force of the leg. PyBullet's
#: default of 500 N is enough for the leg hanging under gravity (pin forces up to 221 N) but not
#: under the stance load: with 1200 N on the foot the pin forces reach 8.06 kN and the 500 N limit
#: let the loops open by 61 mm within 20 ms (1e7 N: 1.7e-5 m).
LOOP_MAX_FORCE_N = 1.0e7
#: Most links (beside the base) of a body whose state PyBullet reports; a URDF with more is merged.
MAX_PYBULLET_LINKS = 128


@dataclass
class PyBulletRobot:
    """A robot loaded into a PyBullet client.

    Attributes:
        client: PyBullet physics client id.
        body_id: The multibody's id.
        constraint_ids: One user-constraint id per loop, in sidecar order.
        loop_frames: The frame-name pair of each loop.
        joint_index: Joint name -> PyBullet joint index (moving and fixed joints; a merged URDF's
            fixed joints are gone).
        link_index: URDF link name -> index of the PyBullet link that carries it (-1: the root
            link); a merged frame link maps to the moving link it was merged into.
        frame_offsets: URDF link name -> position of its origin in the frame of the PyBullet link
            that carries it [m] (zero for the links themselves and for an unmerged URDF).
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
    frame_offsets: dict[str, np.ndarray] = field(default_factory=dict)

    def total_mass(self) -> float:
        """Sum of the masses PyBullet gives the root and every link [kg]."""
        import pybullet as p

        n = p.getNumJoints(self.body_id, physicsClientId=self.client)
        return float(
            sum(
                p.getDynamicsInfo(self.body_id, k, physicsClientId=self.client)[0]
                for k in range(-1, n)
            )
        )

    def set_joint_positions(self, positions: dict[str, float]) -> None:
        """Reset joints to the given coordinates [rad or m] with zero velocity."""
        import pybullet as p

        for name, value in positions.items():
            p.resetJointState(
                self.body_id, self.joint_index[name], float(value), 0.0, physicsClientId=self.client
            )

    def apply_joint_forces(self, forces: dict[str, float]) -> None:
        """Apply generalised forces [N or N m] on joints for the next step (``TORQUE_CONTROL``)."""
        import pybullet as p

        for name, value in forces.items():
            p.setJointMotorControl2(
                self.body_id,
                self.joint_index[name],
                p.TORQUE_CONTROL,
                force=float(value),
                physicsClientId=self.client,
            )

    def hold_joint_positions(
        self, positions: dict[str, float], max_force_n: float | None = None
    ) -> None:
        """Servo joints to target coordinates [rad or m] with PyBullet's ``POSITION_CONTROL``.

        Args:
            positions: Joint name -> target coordinate [rad or m].
            max_force_n: Largest servo force [N or N m]; default each joint's URDF effort limit (a
                cylinder: its 16.89 kN push, applied both ways).
        """
        import pybullet as p

        for name, value in positions.items():
            index = self.joint_index[name]
            force = (
                p.getJointInfo(self.body_id, index, physicsClientId=self.client)[10]
                if max_force_n is None
                else max_force_n
            )
            p.setJointMotorControl2(
                self.body_id,
                index,
                p.POSITION_CONTROL,
                targetPosition=float(value),
                force=float(force),
                physicsClientId=self.client,
            )

    def link_position(self, link: str) -> np.ndarray:
        """World position of a URDF link's frame origin [m].

        For the massless frames: the frame point.
        """
        import pybullet as p

        index = self.link_index[link]
        offset = self.frame_offsets.get(link, np.zeros(3))
        if index < 0:  # the base: PyBullet gives its inertial frame's pose
            com, com_quat = p.getBasePositionAndOrientation(
                self.body_id, physicsClientId=self.client
            )
            local, local_quat = p.getDynamicsInfo(self.body_id, -1, physicsClientId=self.client)[
                3:5
            ]
            pos, quat = p.multiplyTransforms(com, com_quat, *p.invertTransform(local, local_quat))
        else:
            state = p.getLinkState(
                self.body_id, index, computeForwardKinematics=True, physicsClientId=self.client
            )
            pos, quat = state[4], state[5]
        rotation = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return np.asarray(pos) + rotation @ offset

    def loop_gaps(self) -> np.ndarray:
        """Distance between the two frames of every loop [m]."""
        return np.array(
            [
                np.linalg.norm(self.link_position(a) - self.link_position(b))
                for a, b in self.loop_frames
            ]
        )

    def disconnect(self) -> None:
        """Disconnect the client if :func:`load_pybullet` created it."""
        import pybullet as p

        if self.owns_client:
            p.disconnect(physicsClientId=self.client)


def load_pybullet(
    robot: str = "leg",
    client: int | None = None,
    urdf_path: str | Path | None = None,
    base_position_m: npt.ArrayLike = (0.0, 0.0, 0.0),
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
        raise LegPinError(
            f"PyBullet is not installed ({exc}): pip install 'leg_pin[pybullet]'"
        ) from None

    check_robot(robot)
    path = Path(urdf_path) if urdf_path is not None else robot_files(robot)[0]
    if not path.is_file():
        raise ModelFileError(f"URDF file {path} does not exist")
    sidecar = read_sidecar(path.with_suffix(".loops.yaml"))
    for (a, b), kind in zip(sidecar.closed_loop, sidecar.types, strict=True):
        if kind != "3d":
            raise ModelFileError(
                f"loop sidecar of {path}: loop {a} -- {b} is of type {kind!r}; "
                "PyBullet's point-to-point "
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


@contextmanager
def _quiet_stdout() -> Iterator[None]:
    """Silence the process's standard output (file descriptor 1).

    PyBullet's C++ prints every merge.
    """
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _frames_in_moving_links(path: Path) -> dict[str, tuple[str | None, np.ndarray]]:
    """URDF link -> (moving joint, None for the root; its origin in that joint's link frame [m])."""
    import pinocchio as pin

    try:
        model = pin.buildModelFromUrdf(str(path))
    except (RuntimeError, ValueError) as exc:
        raise ModelFileError(f"Pinocchio cannot read {path}: {' '.join(str(exc).split())}") from exc
    return {
        frame.name: (
            model.names[frame.parentJoint] if frame.parentJoint > 0 else None,
            frame.placement.translation,
        )
        for frame in model.frames
        if frame.type == pin.FrameType.BODY
    }


def _com_point(p, client: int, body: int, index: int, point_m: np.ndarray) -> list[float]:
    """A point given in a PyBullet link's frame, in that link's inertial frame [m].

    For the constraint pivots.
    """
    local, local_quat = p.getDynamicsInfo(body, index, physicsClientId=client)[3:5]
    return list(
        p.multiplyTransforms(*p.invertTransform(local, local_quat), point_m.tolist(), [0, 0, 0, 1])[
            0
        ]
    )


def _load(
    p, client: int, owns: bool, robot: str, path: Path, sidecar, base_position_m
) -> PyBulletRobot:
    """Load the URDF into ``client``, switch off the motors, close the loops.

    Fixed links are merged if it has too many.
    """
    frames = _frames_in_moving_links(path)
    merge = len(frames) - 1 > MAX_PYBULLET_LINKS
    flags = p.URDF_USE_INERTIA_FROM_FILE | (p.URDF_MERGE_FIXED_LINKS if merge else 0)
    with _quiet_stdout() if merge else nullcontext():  # PyBullet's C++ prints every merged link
        body = p.loadURDF(
            str(path),
            basePosition=[float(v) for v in base_position_m],
            useFixedBase=robot == "leg",
            flags=flags,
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
    offsets = {name: np.zeros(3) for name in link_index}
    if merge:
        link_index = {
            name: -1 if joint is None else joint_index[joint] for name, (joint, _) in frames.items()
        }
        offsets = {name: np.array(origin) for name, (_, origin) in frames.items()}
    for name in sidecar.name_mot:
        if name not in joint_index:
            raise ModelFileError(
                f"loop sidecar of {path}: actuated joint {name!r} is not in the URDF"
            )
    constraints = []
    for a, b in sidecar.closed_loop:
        for frame in (a, b):
            if frame not in link_index:
                raise ModelFileError(
                    f"loop sidecar of {path}: frame {frame!r} is not a link of the URDF"
                )
        cid = p.createConstraint(
            body,
            link_index[a],
            body,
            link_index[b],
            p.JOINT_POINT2POINT,
            [0.0, 0.0, 0.0],
            _com_point(p, client, body, link_index[a], offsets[a]),
            _com_point(p, client, body, link_index[b], offsets[b]),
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
        offsets,
    )
