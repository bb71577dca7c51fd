"""MuJoCo from the URDF: the tree via ``MjSpec``, loops as site-to-site ``connect`` equalities."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..model.loader import read_sidecar
from ._files import robot_files

if TYPE_CHECKING:
    import mujoco


def load_mujoco_urdf(robot: str = "leg") -> tuple[mujoco.MjModel, mujoco.MjSpec]:
    """Load a robot into MuJoCo from its URDF and loop sidecar (the README's snippet).

    MuJoCo welds a URDF's root link to the world and merges the massless loop-frame links (fixed
    joints) into their parents, so: the quadruped's trunk gets a free joint (qpos = world position
    [m], quaternion w, x, y, z, then the 60 leg joints; nq 67, nv 66), and a site is put where each
    loop frame sits on its parent body (position from the URDF's ``<frame>_fixed`` joint [m]); each
    loop becomes a site-to-site ``mjEQ_CONNECT`` equality. The leg: nq = nv = 15, 6 equalities,
    16.75 kg; the quadruped: 24 equalities, 244.648 kg. Hinge and slide joints carry the URDF's
    names; a slide (cylinder) coordinate is the cylinder's length [m].

    Args:
        robot: ``"leg"`` or ``"quadruped"``.

    Returns:
        ``(model, spec)``: the compiled ``MjModel`` and the ``MjSpec`` it was compiled from.

    Raises:
        LegPinValueError: Unknown robot name.
        ModelFileError: The sidecar is missing or malformed.
    """
    import mujoco
    import yourdfpy

    urdf_path, sidecar_path = robot_files(robot)
    spec = mujoco.MjSpec.from_file(str(urdf_path))
    if robot == "quadruped":
        spec.worldbody.first_body().add_freejoint()
    urdf = yourdfpy.URDF.load(str(urdf_path), load_meshes=False, build_scene_graph=False)
    loops = read_sidecar(sidecar_path).closed_loop
    for frame in sorted({f for pair in loops for f in pair}):
        joint = urdf.joint_map[f"{frame}_fixed"]
        spec.body(joint.parent).add_site(name=frame, pos=joint.origin[:3, 3])
    for a, b in loops:
        spec.add_equality(type=mujoco.mjtEq.mjEQ_CONNECT, objtype=mujoco.mjtObj.mjOBJ_SITE, name1=a, name2=b)
    return spec.compile(), spec
