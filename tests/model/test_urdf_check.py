"""leg_pin.model.urdf_check: the inertials of a loaded URDF are physical, checked twice (the file,
the model)."""

from __future__ import annotations

import math
import re
import shutil
import time
from pathlib import Path

import pinocchio as pin
import pytest
from helpers import one_line

from leg_pin.errors import (
    ModelFileError,
)
from leg_pin.loaders import load_pinocchio
from leg_pin.model.loader import urdf_dir
from leg_pin.model.urdf_check import check_model_inertias

LEG_URDF = urdf_dir() / "hybrid_leg.urdf"
LEG_SIDECAR = urdf_dir() / "hybrid_leg.loops.yaml"


# ---------------------------------------------------------------- class 10: physics of loaded URDFs
def _mutated_leg(
    tmp_path: Path, link: str, mass: str | None = None, inertia: str | None = None
) -> Path:
    text = LEG_URDF.read_text()
    block = re.search(rf'<link name="{link}">.*?</inertial>', text, re.S)
    assert block is not None, link
    part = block.group(0)
    if mass is not None:
        part = re.sub(r'<mass value="[^"]*"/>', f'<mass value="{mass}"/>', part)
    if inertia is not None:
        part = re.sub(r"<inertia [^>]*/>", inertia, part)
    path = tmp_path / "hybrid_leg.urdf"
    path.write_text(text[: block.start()] + part + text[block.end() :])
    shutil.copy(LEG_SIDECAR, tmp_path / "hybrid_leg.loops.yaml")
    return path


@pytest.mark.parametrize(
    "mass, inertia, message",
    [
        ("-1.0", None, "link leg_frame: mass -1.0 kg must be finite and >= 0"),
        ("nan", None, "link leg_frame: <mass value> = 'nan' is not finite"),
        ("heavy", None, "link leg_frame: <mass value> = 'heavy' is not a number"),
        ("1e999", None, "is not finite"),
        (
            None,
            '<inertia ixx="-0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>',
            "not positive definite",
        ),
        (
            None,
            '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.1"/>',
            "triangle inequality",
        ),
        (
            None,
            '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="inf"/>',
            "<inertia izz> = 'inf'",
        ),
        (
            None,
            '<inertia ixx="0.1" ixy="0" iyy="0.1" iyz="0" izz="0.1"/>',
            "<inertia ixz> is missing",
        ),
        ("0", None, "mass 0 with a non-zero inertia"),
    ],
)
def test_non_physical_inertials_are_refused_naming_the_link(tmp_path, mass, inertia, message):
    path = _mutated_leg(tmp_path, "leg_frame", mass, inertia)
    with pytest.raises(ModelFileError) as info:
        load_pinocchio("leg", urdf_path=path)
    assert message in one_line(info.value)


def test_massless_frame_is_accepted(tmp_path):
    zero = '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
    path = _mutated_leg(tmp_path, "foot", "0.0", zero)
    leg = load_pinocchio("leg", urdf_path=path)
    assert math.isclose(sum(i.mass for i in leg.model.inertias), 16.75 - 0.8, rel_tol=1e-12)


def test_an_inertial_the_parser_dropped_is_noticed_by_the_model_check(tmp_path):
    # Independent of the file check: urdfdom drops the <inertial> with mass "heavy" (12.75 kg load)
    path = _mutated_leg(tmp_path, "leg_frame", "heavy")
    model = pin.buildModelFromXML(path.read_text())
    assert math.isclose(sum(i.mass for i in model.inertias), 12.75, rel_tol=1e-12)
    with pytest.raises(ModelFileError, match="weighs 12.75 kg but the file's links total 16.75 kg"):
        check_model_inertias(model, "URDF x", 16.75)
    check_model_inertias(pin.buildModelFromUrdf(str(LEG_URDF)), "URDF leg", 16.75)


def test_packaged_models_pass_the_check(leg, robot):
    check_model_inertias(leg.model, "leg", 16.75)
    check_model_inertias(robot.model, "quadruped", None)


def test_xml_entities_stay_inert(tmp_path):
    text = LEG_URDF.read_text()
    declared = text.replace(
        "<robot", '<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n<robot', 1
    )
    bomb = '<!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>'
    for doc in (declared, text.replace("<robot", bomb + "\n<robot", 1)):
        path = tmp_path / "hybrid_leg.urdf"
        path.write_text(doc)
        shutil.copy(LEG_SIDECAR, tmp_path / "hybrid_leg.loops.yaml")
        started = time.perf_counter()
        with pytest.raises(ModelFileError, match="DTDs and entities are not allowed"):
            load_pinocchio("leg", urdf_path=path)
        assert time.perf_counter() - started < 5.0
