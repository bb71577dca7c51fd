"""The committed URDF files: generated from the parameters, loadable by other URDF tools."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import yourdfpy
from conftest import assert_close, random_reachable_feet

from leg_pin.cli.generate_urdf import main as generate_main
from leg_pin.model.configuration import configuration_from_foot
from leg_pin.model.loader import urdf_dir
from leg_pin.model.urdf import generated_files, stale_files

REPO = Path(__file__).resolve().parents[1]


def test_committed_files_match_the_generator(capsys):
    assert stale_files(REPO / "urdf") == []
    assert generate_main(["--check", "--out", str(REPO / "urdf")]) == 0


def test_check_mode_detects_drift(tmp_path, params, capsys):
    assert generate_main(["--out", str(tmp_path)]) == 0
    assert generate_main(["--check", "--out", str(tmp_path)]) == 0
    urdf = tmp_path / "hybrid_leg.urdf"
    urdf.write_text(urdf.read_text().replace('value="4.0"', 'value="4.5"'))
    assert generate_main(["--check", "--out", str(tmp_path)]) == 1
    assert "hybrid_leg.urdf" in capsys.readouterr().err
    # a changed parameter changes the generated URDF
    assert (
        generated_files(params.replace(geometry__l7=0.12))["hybrid_leg.urdf"]
        != generated_files(params)["hybrid_leg.urdf"]
    )
    assert generate_main(["--out", str(tmp_path / "missing")]) == 2
    assert not list(tmp_path.glob(".*.tmp"))


def test_every_moving_link_has_positive_inertial(leg):
    model = leg.model
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        assert inertia.mass > 0, model.names[joint_id]
        assert np.linalg.eigvalsh(inertia.inertia).min() > 0, model.names[joint_id]


def _tree_cfg(leg, q):
    return {leg.model.names[j]: float(q[leg.model.joints[j].idx_q]) for j in range(1, leg.model.njoints)}


def test_yourdfpy_loads_and_agrees_with_pinocchio(leg):
    robot = yourdfpy.URDF.load(
        str(urdf_dir() / "hybrid_leg.urdf"),
        build_scene_graph=True,
        load_meshes=False,
        build_collision_scene_graph=False,
    )
    assert robot.validate()
    assert sorted(robot.actuated_joint_names) == sorted(leg.model.names[1:])
    data = leg.create_data()
    for q in configuration_from_foot(leg, random_reachable_feet(20, seed=21)):
        robot.update_cfg(_tree_cfg(leg, q))
        pin.framesForwardKinematics(leg.model, data, q)
        for frame in leg.model.frames:
            if frame.type != pin.FrameType.BODY:
                continue
            transform = robot.get_transform(frame.name, "hip_mount")
            placement = data.oMf[leg.model.getFrameId(frame.name)]
            assert_close(transform[:3, 3], placement.translation, atol=1e-12, what=f"{frame.name} position")
            assert_close(transform[:3, :3], placement.rotation, atol=1e-12, what=f"{frame.name} rotation")


def test_mujoco_imports_the_urdf():
    model = mujoco.MjModel.from_xml_path(str(urdf_dir() / "hybrid_leg.urdf"))
    assert model.njnt == 15 and model.nq == 15
    assert_close(model.body_mass.sum(), 16.75, atol=1e-9, what="MuJoCo total mass")
    assert (model.body_mass[1:] > 0).all()


def test_wheel_ships_the_urdf_files(tmp_path):
    """A plain (non-editable) wheel must carry the URDF files and find them when installed."""
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            str(REPO),
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert build.returncode == 0, build.stderr
    (wheel,) = tmp_path.glob("leg_pin-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    for needed in (
        "leg_pin/urdf/hybrid_leg.urdf",
        "leg_pin/urdf/hybrid_leg.loops.yaml",
        "leg_pin/data/hybrid_leg.yaml",
    ):
        assert needed in names
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    probe = "import leg_pin.model.loader as m; leg = m.load_leg(); print(m.urdf_dir()); print(leg.model.nq)"
    env = dict(os.environ, PYTHONPATH=str(site))
    run = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, cwd=tmp_path, env=env, timeout=120
    )
    assert run.returncode == 0, run.stderr
    found, nq = run.stdout.split()
    assert Path(found) == site / "leg_pin" / "urdf" and nq == "15"
