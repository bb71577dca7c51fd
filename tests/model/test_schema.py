"""leg_pin.model.schema: the parameter file's one table of keys, fields, units and checks."""

import dataclasses
import math

import pytest

from leg_pin.errors import ParameterError
from leg_pin.model import schema
from leg_pin.model.params import (
    default_parameters,
    load_parameters,
    parameters_dict,
    parameters_from_dict,
    parameters_yaml,
    resolve_parameters,
)


def _leaves(tree, prefix=""):
    """Dotted path -> value of every leaf of a nested mapping."""
    out = {}
    for key, value in tree.items():
        path = f"{prefix}{key}"
        out.update(_leaves(value, path + ".") if isinstance(value, dict) else {path: value})
    return out


def _schema_keys():
    return {
        f"{section}.{f.key}" if section else f.key
        for section, fields in schema.sections()
        for f in fields
    }


def _perturbed(params):
    """Every value of the leg changed a little (lengths +1 %, angles +0.5 deg, masses +3 %, a zero
    hydraulic value to a tiny one), still physical."""
    changes = {}
    for section, fields in schema.sections():
        node = params
        for part in filter(None, section.split(".")):
            node = getattr(node, part)
        for f in fields:
            value = getattr(node, f.name)
            if f.size == 3:
                changes[schema.replace_key(section, f)] = tuple(
                    v * 1.03 + (1e-3 if v == 0 else 0) for v in value
                )
            elif f.degrees:
                changes[schema.replace_key(section, f)] = value + math.radians(0.5)
            elif value == 0.0:  # return_pa, piston_leakage_m3_s_pa
                changes[schema.replace_key(section, f)] = 1e-15
            else:
                changes[schema.replace_key(section, f)] = value * 1.01
    return params.replace(**changes)


@pytest.mark.parametrize("which", ["packaged", "perturbed"])
def test_write_then_read_gives_the_same_parameters(which, params, tmp_path):
    leg = params if which == "packaged" else _perturbed(params)
    if which == "perturbed":
        assert all(  # every leaf moved, so a field the writer or reader dropped would show
            a != b
            for a, b in zip(
                _leaves(parameters_dict(leg)).values(),
                _leaves(parameters_dict(params)).values(),
                strict=True,
            )
        )
    path = tmp_path / "leg.yaml"
    path.write_text(parameters_yaml(leg, header="round trip\n\nsecond line"))
    assert load_parameters(path) == leg
    assert path.read_text().startswith("# round trip\n#\n# second line\n")


def test_the_packaged_file_holds_exactly_the_schema_keys(params):
    from importlib import resources

    import yaml

    raw = yaml.safe_load(resources.files("leg_pin").joinpath("data", "hybrid_leg.yaml").read_text())
    assert set(_leaves(raw)) == _schema_keys() == set(_leaves(parameters_dict(params)))
    assert parameters_from_dict(raw, "packaged") == params


def test_every_schema_key_is_read(params):
    """Dropping any one key is refused, naming it: the reader reads every key of the table."""
    for path in sorted(_schema_keys()):
        raw = parameters_dict(params)
        *parents, key = path.split(".")
        node = raw
        for part in parents:
            node = node[part]
        del node[key]
        with pytest.raises(ParameterError, match=rf"missing key\(s\) {key}$"):
            parameters_from_dict(raw, "t.yaml")


def test_each_value_is_converted_by_its_unit(params):
    raw = parameters_dict(params)
    assert raw["geometry"]["theta3_deg"] == pytest.approx(75.0, abs=1e-12)
    assert params.geometry.theta3 == pytest.approx(math.radians(75.0), abs=1e-15)
    assert raw["geometry"]["l_m"] == params.geometry.l == 0.26
    suffixes = {
        "m": "_m",
        "deg": "_deg",
        "kg": "_kg",
        "kg m^2": "_kg_m2",
        "m/s^2": "_m_s2",
        "Pa": "_pa",
        "m^3": "_m3",
        "m^3/s": "_m3_s",
        "m^3/(s Pa)": "_m3_s_pa",
        "N": "_n",
        "N s/m": "_n_s_m",
        "m/s": "_m_s",
        "Hz": "_hz",
        "1": "_ratio",
    }
    units = {f.unit for _, fields in schema.sections() for f in fields}
    assert units == set(suffixes)
    for section, fields in schema.sections():
        for f in fields:
            assert f.key.endswith(suffixes[f.unit]), f.key  # the key names its unit
            assert f.degrees == (f.unit == "deg")  # only degrees are converted
            if section.startswith("hydraulics"):
                assert f.name == f.key  # the dataclass field is the key


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        ("geometry.l7_m", -0.1, r"t\.yaml: geometry\.l7 = -0\.1: must be finite and > 0"),
        (
            "inertia.leg_frame.inertia_diag_kg_m2",
            [0.03, 0.0, 0.05],
            r"inertia\.leg_frame\.inertia_diag\[1\] = 0\.0",
        ),
        ("gravity_m_s2", 0.0, r"t\.yaml: gravity = 0\.0: must be finite and > 0"),
        ("inertia.crank.com_m", -0.01, r"t\.yaml: inertia\.crank\.com = -0\.01"),
    ],
)
def test_the_positive_checks_come_from_the_table(params, path, value, message):
    raw = parameters_dict(params)
    *parents, key = path.split(".")
    node = raw
    for part in parents:
        node = node[part]
    node[key] = value
    with pytest.raises(ParameterError, match=message):
        parameters_from_dict(raw, "t.yaml")


def test_design_variables_are_the_geometry_but_l_the_stance_height_and_the_cylinder(params):
    names = list(schema.DESIGN_VARIABLES)
    assert names == [f"geometry.{f.key}" for f in schema.GEOMETRY if f.key != "l_m"] + [
        "nominal_height_m",
        "hydraulics.cylinder.bore_m",
        "hydraulics.cylinder.rod_m",
        "hydraulics.cylinder.supply_pa",
    ]
    theta3 = schema.DESIGN_VARIABLES["geometry.theta3_deg"]
    assert theta3.field.unit == "deg" and theta3.replace_key == "geometry__theta3"
    assert theta3.value_of(params) == pytest.approx(75.0, abs=1e-12)
    assert schema.DESIGN_VARIABLES["nominal_height_m"].value_of(params) == params.nominal_height


def test_mass_scale_scales_every_kg_value_of_the_table(params):
    scaled = params.with_mass_scale(2.5)
    before, after = _leaves(parameters_dict(params)), _leaves(parameters_dict(scaled))
    for path, value in before.items():
        is_mass = path.endswith(("_kg", "_kg_m2"))
        expected = [v * 2.5 for v in value] if isinstance(value, list) and is_mass else value
        expected = value * 2.5 if is_mass and not isinstance(value, list) else expected
        assert after[path] == pytest.approx(expected, rel=1e-15), path
    assert scaled.inertia.total_mass() == pytest.approx(
        2.5 * params.inertia.total_mass(), rel=1e-14
    )


def test_resolve_parameters_is_the_default_only_for_none(params):
    assert resolve_parameters(None) is default_parameters()
    varied = params.replace(geometry__l7=0.12)
    assert resolve_parameters(varied) is varied
    assert dataclasses.is_dataclass(resolve_parameters(None))
