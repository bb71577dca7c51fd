"""Load the leg in every tool leg_pin knows: Pinocchio, MuJoCo, yourdfpy, PyBullet and Drake.

Each loader of ``leg_pin.loaders`` is one line and gives the tool's own objects with the leg's
loops closed (yourdfpy: the spanning tree only, it has no loops). A tool whose package is not
installed is skipped with one printed line. Writes ``tools.csv`` (tool, positions, loops,
mass [kg]) into the output folder.

Run: ``python examples/load_in_each_tool.py [OUT]`` (OUT: output folder, default a new temporary
folder).
"""

from __future__ import annotations

import csv
import importlib.util
import sys
import tempfile
from pathlib import Path

from leg_pin.loaders import load_drake, load_mujoco, load_pinocchio, load_pybullet, load_yourdfpy


def row(tool: str) -> tuple[int, int, float]:
    """Positions, loops and mass [kg] of the leg as ``tool`` loads it."""
    if tool == "pinocchio":
        leg = load_pinocchio("leg")  # hip fixed, one RigidConstraintModel per loop
        return leg.model.nq, len(leg.constraint_models), sum(i.mass for i in leg.model.inertias)
    if tool == "mujoco":
        m = load_mujoco("leg").model  # mjcf/hybrid_leg.xml: the loops as connects
        return m.nq, m.neq, float(m.body_mass.sum())
    if tool == "yourdfpy":
        urdf = load_yourdfpy("leg")  # the tree only
        links = urdf.robot.links
        return len(urdf.actuated_joint_names), 0, sum(k.inertial.mass for k in links if k.inertial)
    if tool == "pybullet":
        import pybullet

        bullet = load_pybullet("leg")  # one JOINT_POINT2POINT per loop
        kinds = [
            pybullet.getJointInfo(bullet.body_id, j, physicsClientId=bullet.client)[2]
            for j in bullet.joint_index.values()
        ]
        moving = sum(kind != pybullet.JOINT_FIXED for kind in kinds)
        return moving, len(bullet.constraint_ids), bullet.total_mass()
    drake = load_drake("leg")  # ball constraints, SAP solver
    plant = drake.plant
    return plant.num_positions(), plant.num_constraints(), drake.total_mass()


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="leg_pin_"))
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for tool in ("pinocchio", "mujoco", "yourdfpy", "pybullet", "drake"):
        package = "pydrake" if tool == "drake" else tool
        if importlib.util.find_spec(package) is None:
            print(f"{tool:10s} skipped: {package} is not installed")
            continue
        positions, loops, mass = row(tool)
        print(f"{tool:10s} {positions:3d} positions {loops:2d} loops {mass:8.3f} kg")
        rows.append((tool, positions, loops, round(mass, 6)))
    with open(out / "tools.csv", "w", newline="", encoding="utf-8") as f:
        csv.writer(f).writerows([("tool", "positions", "loops", "mass_kg"), *rows])
    print(f"wrote {out / 'tools.csv'}")
