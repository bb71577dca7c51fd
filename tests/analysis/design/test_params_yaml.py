"""The parameter file a design writes: read back by the one reader, the design's exact values kept."""

from __future__ import annotations

from leg_pin.analysis.design._params_yaml import parameters_yaml
from leg_pin.model.params import load_parameters


def test_parameter_yaml_round_trip(tmp_path, params):
    path = tmp_path / "leg.yaml"
    path.write_text(parameters_yaml(params, header="round trip"))
    assert load_parameters(path) == params


def test_header_lines_are_comments(params):
    text = parameters_yaml(params, header="line one\nline two")
    assert text.startswith("# line one\n# line two\n")


def test_a_design_leg_round_trips_exactly(tmp_path, problem):
    """A design vector of odd values (not the packaged ones) reads back bit for bit."""
    x = problem.baseline_x() * (1.0 + 1e-3 / 3.0)
    leg = problem.parameters(x)
    exact = {v.key: float(value) for v, value in zip(problem.variables, x, strict=True)}
    path = tmp_path / "design.yaml"
    path.write_text(parameters_yaml(leg, exact, "design"))
    assert load_parameters(path) == leg
