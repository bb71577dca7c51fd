"""The parameter file's ``hydraulics`` section: the actuator's numbers, their defaults and limits,
and the one force range the MJCF, the URDF and the controller derive from them."""

from __future__ import annotations

import dataclasses
import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from importlib import resources

import pytest
import yaml
from helpers import REPO, one_line

from leg_pin.cli import main
from leg_pin.errors import ParameterError
from leg_pin.hydraulics.spec import CylinderSpec, ValveSpec
from leg_pin.model import schema
from leg_pin.model.description import cylinder_force_range_n
from leg_pin.model.mjcf import build_leg_mjcf, build_quadruped_mjcf
from leg_pin.model.params import (
    Hydraulics,
    default_parameters,
    load_parameters,
    parameters_dict,
    parameters_from_dict,
    parameters_yaml,
)
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.model.urdf import build_quadruped_urdf, build_urdf


def _packaged_raw() -> dict:
    text = resources.files("leg_pin").joinpath("data", "hybrid_leg.yaml").read_text()
    return yaml.safe_load(text)


def _write(tmp_path, raw, name="bad.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


# ------------------------------------------------------------------------------ the section
def test_the_packaged_file_holds_the_dataclass_defaults():
    raw = _packaged_raw()["hydraulics"]
    assert list(raw) == ["cylinder", "valve"]
    for name, cls in (("cylinder", CylinderSpec), ("valve", ValveSpec)):
        names = [f.name for f in dataclasses.fields(cls)]
        assert list(raw[name]) == names  # every field, in the dataclass's order, as its key
        assert [f.key for f in schema.HYDRAULICS[name]] == names
        assert all(isinstance(v, float) for v in raw[name].values()), raw[name]  # no YAML strings
    params = default_parameters()
    assert params.hydraulics == Hydraulics(CylinderSpec(), ValveSpec()) == Hydraulics()


def test_every_key_of_the_section_has_a_comment():
    text = (REPO / "leg_pin" / "data" / "hybrid_leg.yaml").read_text()
    section = text[text.index("\nhydraulics:") :].splitlines()[1:]
    values = [line for line in section if re.match(r"\s+\w+:\s*\S", line)]
    assert len(values) == len(schema.CYLINDER) + len(schema.VALVE)
    for line in values:
        assert re.search(r"#\s*(assumed|Moog)", line), line  # its meaning and its source


def test_a_file_without_the_section_loads_the_defaults(tmp_path):
    raw = _packaged_raw()
    del raw["hydraulics"]
    params = load_parameters(_write(tmp_path, raw, "old.yaml"))
    assert params == default_parameters()
    assert params.hydraulics == Hydraulics()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda h: h.pop("valve"), r"t\.yaml: hydraulics: missing key\(s\) valve$"),
        (lambda h: h.update(pump={}), r"t\.yaml: hydraulics: unknown key\(s\) pump$"),
        (
            lambda h: h["cylinder"].pop("bore_m"),
            r"t\.yaml: hydraulics\.cylinder: missing key\(s\) bore_m$",
        ),
        (
            lambda h: h["valve"].update(gain=1.0),
            r"t\.yaml: hydraulics\.valve: unknown key\(s\) gain$",
        ),
        (
            lambda h: h["cylinder"].update(bore_m="wide"),
            r"t\.yaml: hydraulics\.cylinder\.bore_m = 'wide': expected a number$",
        ),
        (
            lambda h: h["valve"].update(bandwidth_hz=math.inf),
            r"t\.yaml: hydraulics\.valve\.bandwidth_hz = inf: must be finite$",
        ),
    ],
)
def test_a_present_section_must_hold_exactly_its_keys(edit, message):
    raw = parameters_dict(default_parameters())
    edit(raw["hydraulics"])
    with pytest.raises(ParameterError, match=message):
        parameters_from_dict(raw, "t.yaml")


def test_an_empty_section_is_refused():
    raw = parameters_dict(default_parameters())
    raw["hydraulics"] = None
    with pytest.raises(ParameterError, match=r"t\.yaml: hydraulics: expected a mapping"):
        parameters_from_dict(raw, "t.yaml")


def test_write_then_read_gives_the_same_hydraulics(tmp_path):
    params = default_parameters()
    assert parameters_from_dict(parameters_dict(params)) == params
    varied = params.replace(
        hydraulics__cylinder__bore_m=0.036,
        hydraulics__cylinder__return_pa=0.3e6,
        hydraulics__cylinder__piston_leakage_m3_s_pa=1e-14,
        hydraulics__valve__rated_flow_m3_s=3.0e-4,
        hydraulics__valve__bandwidth_hz=150.0,
    )
    raw = parameters_dict(varied)
    assert raw["hydraulics"]["cylinder"]["bore_m"] == 0.036
    assert raw["hydraulics"]["valve"]["rated_flow_m3_s"] == 3.0e-4
    assert parameters_from_dict(raw) == varied
    path = tmp_path / "varied.yaml"
    path.write_text(parameters_yaml(varied))
    assert load_parameters(path) == varied


def test_replace_validates_the_hydraulic_numbers():
    params = default_parameters()
    wider = params.replace(hydraulics__cylinder__bore_m=0.036)
    assert wider.hydraulics.cylinder.bore_m == 0.036
    assert wider.hydraulics.cylinder.rod_m == params.hydraulics.cylinder.rod_m
    assert wider.hydraulics.valve == params.hydraulics.valve
    with pytest.raises(
        ParameterError,
        match=r"^parameters: hydraulics\.cylinder: rod_m = 0\.02 breaks the limit "
        r"0 < rod_m < bore_m = 0\.02 m$",
    ):
        params.replace(hydraulics__cylinder__bore_m=0.02)
    with pytest.raises(ParameterError, match=r"hydraulics\.valve: rated_flow_m3_s = 0\.0 breaks"):
        params.replace(hydraulics__valve__rated_flow_m3_s=0.0)
    with pytest.raises(ParameterError, match=r"unknown parameter hydraulics\.cylinder\.stroke_m"):
        params.replace(hydraulics__cylinder__stroke_m=0.1)
    with pytest.raises(ParameterError, match=r"hydraulics\.cylinder = 5: expected CylinderSpec"):
        params.replace(hydraulics__cylinder=5)
    with pytest.raises(ParameterError, match=r"bore_m = 1e\+200: too large"):
        params.replace(hydraulics__cylinder__bore_m=1e200)  # its square overflows


def test_mass_scale_leaves_the_hydraulics_alone():
    params = default_parameters()
    assert all(f.unit not in ("kg", "kg m^2") for fs in schema.HYDRAULICS.values() for f in fs)
    varied = params.replace(hydraulics__cylinder__bore_m=0.036)
    assert varied.with_mass_scale(3.0).hydraulics == varied.hydraulics


# ---------------------------------------------------------------------- the bad values of the issue
#: (subsection, key, value, the limit the message names).
BAD = [
    ("cylinder", "rod_m", 0.032, "0 < rod_m < bore_m = 0.032 m"),  # bore <= rod
    ("cylinder", "bore_m", 0.015, "0 < rod_m < bore_m = 0.015 m"),  # bore <= rod
    ("cylinder", "supply_pa", 0.0, "supply_pa > return_pa = 0.0 Pa"),  # supply <= return
    ("cylinder", "return_pa", 21.0e6, "supply_pa > return_pa = 21000000.0 Pa"),
    ("cylinder", "oil_bulk_modulus_pa", 0.0, "oil_bulk_modulus_pa > 0"),  # beta <= 0
    ("cylinder", "oil_bulk_modulus_pa", -1.4e9, "oil_bulk_modulus_pa > 0"),
    ("cylinder", "line_bulk_modulus_pa", 0.0, "line_bulk_modulus_pa > 0"),
    ("valve", "rated_flow_m3_s", 0.0, "rated_flow_m3_s > 0"),  # a valve with no rated flow
    ("cylinder", "dead_volume_cap_m3", 0.0, "dead_volume_cap_m3 > 0 m^3"),  # dead volume <= 0
    ("cylinder", "dead_volume_annulus_m3", -1e-6, "dead_volume_annulus_m3 > 0 m^3"),
]


def _bad_raw(section, key, value):
    raw = _packaged_raw()
    raw["hydraulics"][section][key] = value
    return raw


def _named(section, key, value):
    """The name and value a message starts with: the value the limit checks (the rod, when the bore
    is narrowed; the supply, when the return is raised)."""
    named = {"bore_m": ("rod_m", 0.02), "return_pa": ("supply_pa", 21.0e6)}
    return named.get(key, (key, value))


@pytest.mark.parametrize(("section", "key", "value", "limit"), BAD)
def test_a_bad_value_is_one_line_naming_it_and_its_limit(tmp_path, section, key, value, limit):
    path = _write(tmp_path, _bad_raw(section, key, value))
    with pytest.raises(ParameterError) as caught:
        load_parameters(path)
    text = one_line(caught.value)
    name, named_value = _named(section, key, value)
    assert text == (
        f"{path}: hydraulics.{section}: {name} = {float(named_value)!r} breaks the limit {limit}"
    )
    assert key in text


@pytest.mark.parametrize(("section", "key", "value", "limit"), BAD[::2])
def test_the_cli_exits_2_with_one_line(tmp_path, capsys, section, key, value, limit):
    path = _write(tmp_path, _bad_raw(section, key, value))
    assert main(["energy", "--params", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "Traceback" not in captured.err
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith(f"leg-pin energy: error: {path}: hydraulics.{section}: ")
    assert lines[0].endswith(f"breaks the limit {limit}")


def test_the_installed_command_exits_2(tmp_path):
    path = _write(tmp_path, _bad_raw("valve", "rated_flow_m3_s", 0.0))
    run = subprocess.run(
        [sys.executable, "-m", "leg_pin", "generate-urdf", "--params", str(path), "--check"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.splitlines() == [
        f"leg-pin generate-urdf: error: {path}: hydraulics.valve: rated_flow_m3_s = 0.0 breaks "
        "the limit rated_flow_m3_s > 0"
    ]


# -------------------------------------------------------------------- one force range everywhere
def _mjcf_ranges(text: str) -> set[tuple[str, tuple[float, float]]]:
    """Every actuator's force range, and each force actuator's control range, of an MJCF text."""
    out = set()
    for actuator in ET.fromstring(text).find("actuator"):
        out.add(("forcerange", tuple(float(v) for v in actuator.get("forcerange").split())))
        if actuator.tag == "motor":
            out.add(("ctrlrange", tuple(float(v) for v in actuator.get("ctrlrange").split())))
    return out


def _urdf_ranges(text: str) -> set[tuple[str, float]]:
    """The cylinders' effort limits and ros2_control min / max of a URDF text."""
    root = ET.fromstring(text)
    cylinders = {t.find("joint").get("name") for t in root.findall("transmission")}
    out = {
        ("effort", float(j.find("limit").get("effort")))
        for j in root.findall("joint")
        if j.get("name") in cylinders
    }
    for joint in root.find("ros2_control").findall("joint"):
        for param in joint.find("command_interface").findall("param"):
            out.add((param.get("name"), float(param.text)))
    return out


def test_a_changed_bore_changes_every_force_limit_alike():
    from leg_pin.control.controller import TrotController
    from leg_pin.motion.trot import TrotSpec

    default = default_parameters()
    wider = default.replace(hydraulics__cylinder__bore_m=0.036)
    pull, push = cylinder_force_range_n(wider)
    cylinder = wider.hydraulics.cylinder
    assert (pull, push) == (cylinder.max_retract_force_n, cylinder.max_extend_force_n)
    assert math.isclose(push, 21.0e6 * math.pi * 0.036**2 / 4, rel_tol=1e-15)
    assert math.isclose(pull, 21.0e6 * math.pi * (0.036**2 - 0.020**2) / 4, rel_tol=1e-15)
    old_pull, old_push = cylinder_force_range_n(default)
    assert push > old_push * 1.2 and pull > old_pull * 1.2

    def close(a, b):
        return math.isclose(a, b, rel_tol=1e-12)

    quadruped = load_quadruped_parameters(leg=wider)
    for text in (build_leg_mjcf(wider), build_quadruped_mjcf(quadruped)):
        ranges = _mjcf_ranges(text)
        assert {kind for kind, _ in ranges} == {"forcerange", "ctrlrange"}
        assert all(close(lo, -pull) and close(hi, push) for _, (lo, hi) in ranges), ranges
        assert "36 mm bore, 20 mm rod, 21 MPa" in text  # the comment says which cylinder
    for text in (build_urdf(wider), build_quadruped_urdf(quadruped)):
        values = dict(_urdf_ranges(text))
        assert set(values) == {"effort", "min", "max"}, values  # one value each
        assert close(values["effort"], push) and close(values["max"], push)
        assert close(values["min"], -pull)

    controller = TrotController(quadruped, TrotSpec("straight", 0.3, 0.15))
    assert controller.maps.tau_range_n == (-pull, push)
    assert controller.qp.tau_range_n == (-pull, push)
    assert TrotController(
        load_quadruped_parameters(), TrotSpec("straight", 0.3, 0.15)
    ).maps.tau_range_n == (-old_pull, old_push)
