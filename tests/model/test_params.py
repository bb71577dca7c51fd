"""The parameter file: loading, validation, derived quantities."""

import dataclasses
import math
import tempfile
import time
from importlib import resources as _resources
from pathlib import Path

import pytest
import yaml
from helpers import PARAMS_TEXT, QUADRUPED_TEXT, mutated_parameter_text, one_line
from hypothesis import HealthCheck, given, settings

from leg_pin.errors import (
    ParameterError,
    ParameterFileError,
)
from leg_pin.model import loader
from leg_pin.model.params import (
    LegParameters,
    default_parameters,
    load_parameters,
    parameters_from_dict,
)
from leg_pin.model.quadruped_description import load_quadruped_parameters


def _raw():
    text = _resources.files("leg_pin").joinpath("data", "hybrid_leg.yaml").read_text()
    return yaml.safe_load(text)


def test_paper_values_in_si():
    p = default_parameters()
    g, lim = p.geometry, p.limits
    assert (g.l, g.l1, g.l5, g.l3, g.l6) == (0.26, 0.05, 0.05, 0.155, 0.305)
    assert math.isclose(g.gamma, math.radians(15.0)) and math.isclose(
        g.gamma_prime, math.radians(135.0)
    )
    assert math.isclose(g.theta3, math.radians(75.0))
    assert (lim.stroke_min, lim.stroke_max) == (0.255, 0.34)
    assert math.isclose(lim.theta_min, math.radians(15)) and math.isclose(
        lim.phi_max, math.radians(15)
    )
    assert math.isclose(p.inertia.total_mass(), 16.75, rel_tol=0, abs_tol=1e-12)


def test_file_round_trip(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(_raw()))
    assert load_parameters(path) == default_parameters()


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda r: r["geometry"].pop("l7_m"), "missing key(s) l7_m"),
        (lambda r: r["geometry"].update(l11_m=0.1), "unknown key(s) l11_m"),
        (lambda r: r.update(extra=1), "unknown key(s) extra"),
        (lambda r: r["geometry"].update(l_m=-0.26), "geometry.l = -0.26: must be finite and > 0"),
        (lambda r: r["inertia"]["foot"].update(mass_kg=-0.8), "inertia.foot.mass = -0.8"),
        (lambda r: r["inertia"]["barrel"].update(mass_kg=0.0), "inertia.barrel.mass = 0.0"),
        (lambda r: r["geometry"].update(l1_m=float("nan")), "geometry.l1_m = nan: must be finite"),
        (
            lambda r: r["geometry"].update(l1_m="short"),
            "geometry.l1_m = 'short': expected a number",
        ),
        (lambda r: r["limits"].update(stroke_min_m=0.4), "need stroke_min < stroke_max"),
        (
            lambda r: r["limits"].update(theta_max_deg=95.0),
            "need 0 < theta_min < theta_max < 90 deg",
        ),
        (lambda r: r["inertia"]["crank"].update(i_axial_kg_m2=1.0), "triangle inequality"),
        (
            lambda r: r["inertia"]["leg_frame"].update(com_xyz_m=[0.1, 0.0]),
            "expected a list of 3 numbers",
        ),
        (
            lambda r: r.update(nominal_height_m=1.2),
            "nominal_height = 1.2 m: outside the leg's length range",
        ),
    ],
)
def test_bad_parameter_files_name_the_key(tmp_path, mutate, message):
    raw = _raw()
    mutate(raw)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(ParameterError) as info:
        load_parameters(path)
    assert message in str(info.value)


def test_unreadable_and_invalid_yaml(tmp_path):
    # file problems are OSErrors of leg_pin's hierarchy, never ValueErrors
    assert issubclass(ParameterFileError, OSError) and not issubclass(
        ParameterFileError, ValueError
    )
    with pytest.raises(ParameterFileError, match="cannot read parameter file"):
        load_parameters(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("geometry: [1, 2\n")
    with pytest.raises(ParameterFileError, match="not valid YAML"):
        load_parameters(bad)
    bad.write_text("!!python/object/apply:os.system ['true']\n")
    with pytest.raises(
        ParameterFileError, match="not valid YAML"
    ):  # safe_load refuses arbitrary objects
        load_parameters(bad)


def test_replace_and_mass_scale_revalidate():
    p = default_parameters()
    q = p.replace(geometry__l7=0.12, nominal_height=0.75)
    assert q.geometry.l7 == 0.12 and q.nominal_height == 0.75 and q.geometry.l == p.geometry.l
    with pytest.raises(ParameterError, match="geometry.l9"):
        p.replace(geometry__l9=-1.0)
    with pytest.raises(ParameterError, match="unknown parameter geometry.l99"):
        p.replace(geometry__l99=1.0)
    heavy = p.with_mass_scale(2.0)
    assert math.isclose(heavy.inertia.total_mass(), 2 * 16.75)
    assert heavy.inertia.leg_frame.inertia_diag == (0.06, 0.1, 0.1)
    with pytest.raises(ParameterError, match="mass scale factor"):
        p.with_mass_scale(0.0)


def test_parameters_from_dict_rejects_non_mapping():
    with pytest.raises(ParameterError, match="expected a mapping"):
        parameters_from_dict([1, 2, 3])


def test_com_from_pivot_is_the_com_of_the_bodies_that_have_one():
    inertia = default_parameters().inertia
    for name in ("barrel", "piston_rod", "crank"):
        body = getattr(inertia, name)
        assert body.com is not None and body.com_from_pivot_m == body.com
    for name in ("cross_rod", "end_rod", "foot", "collar"):
        with pytest.raises(ParameterError, match="has no com"):
            _ = getattr(inertia, name).com_from_pivot_m


# ------------------------------------------------------------------------------ class 11: API gaps
def test_replace_with_a_bad_field_names_it():
    p = default_parameters()
    with pytest.raises(
        ParameterError, match=r"unknown parameter gravty \(known here: geometry, limits"
    ):
        p.replace(gravty=9.8)
    with pytest.raises(
        ParameterError, match=r"unknown parameter inertia\.foot\.masss \(known here: mass"
    ):
        p.replace(inertia__foot__masss=1.0)
    with pytest.raises(
        ParameterError, match=r"unknown parameter gravity\.x: gravity has no fields"
    ):
        p.replace(gravity__x=1.0)
    with pytest.raises(ParameterError, match=r"geometry\.l = 'long': expected a number"):
        p.replace(geometry__l="long")
    with pytest.raises(ParameterError, match=r"geometry = 5: expected Geometry"):
        p.replace(geometry=5)
    q = p.replace(inertia__foot__mass=0.9)
    assert q.inertia.foot.mass == 0.9 and math.isclose(q.inertia.total_mass(), 16.85, rel_tol=1e-12)


def test_mass_scale_must_give_finite_masses():
    p = default_parameters()
    with pytest.raises(ParameterError, match=r"mass scale factor 1e\+308: .* must be finite"):
        p.with_mass_scale(1e308)
    with pytest.raises(ParameterError, match="mass scale factor 1e-320"):
        p.with_mass_scale(1e-320)
    with pytest.raises(ParameterError, match="mass scale factor must be finite and > 0, got True"):
        p.with_mass_scale(True)  # type: ignore[arg-type]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=mutated_parameter_text())
def test_mutated_parameter_files_load_or_fail_with_one_line(data):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.yaml"
        path.write_bytes(data)
        started = time.perf_counter()
        try:
            params = load_parameters(path)
        except (ParameterError, ParameterFileError) as exc:
            text = one_line(exc)
            assert text.strip(), "empty message"
        else:
            assert isinstance(params, LegParameters)
            values = [
                v
                for f in dataclasses.fields(params.geometry)
                for v in [getattr(params.geometry, f.name)]
            ]
            assert all(math.isfinite(v) for v in values) and math.isfinite(
                params.inertia.total_mass()
            )
            assert (
                0 < params.inertia.crank.com <= params.geometry.l
            )  # the centre of mass on the crank's arm
        assert time.perf_counter() - started < 5.0


def test_default_loaders_still_agree_with_the_packaged_files():
    raw = yaml.safe_load(PARAMS_TEXT)
    assert load_parameters() == default_parameters()
    assert raw["geometry"]["l_m"] == default_parameters().geometry.l
    assert (
        load_quadruped_parameters().robot_weight
        == yaml.safe_load(QUADRUPED_TEXT)["trunk"]["robot_weight_n"]
    )
    assert loader.MAX_URDF_BYTES > (loader.urdf_dir() / "hybrid_leg.urdf").stat().st_size
