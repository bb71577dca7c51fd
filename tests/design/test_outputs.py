"""What a design run writes: Pareto CSV (unique columns), the designs' YAML that reproduces them,
JSON, checks."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.design.evaluate import evaluate_design
from leg_pin.design.outputs import (
    CROSSCHECK_RTOL,
    PARETO_CSV,
    chosen_designs,
    crosscheck,
    make_output_folder,
    pareto_columns,
    write_outputs,
)
from leg_pin.design.problem import OBJECTIVE_NAMES, load_problem
from leg_pin.errors import OutputPathError
from leg_pin.model.params import load_parameters


def _pareto_rows(out):
    """The header and data rows of pareto.csv, after checking its leading units line."""
    with (out / PARETO_CSV).open(newline="") as handle:
        units, *rows = handle.read().splitlines()
    header = next(csv.reader(rows[:1]))
    assert units.startswith("# units: ")
    unit = dict(zip(header, units.removeprefix("# units: ").split(","), strict=True))
    assert (unit["evaluation"], unit["peak_force_n"], unit["eta"]) == ("-", "N", "1")
    return list(csv.reader(rows))


def test_pareto_csv_columns_are_unique_and_documented(written, small_run):
    out, _ = written
    header, *rows = _pareto_rows(out)
    assert len(header) == len(set(header)), [c for c in header if header.count(c) > 1]
    assert header == pareto_columns(small_run)
    assert header[0] == "evaluation" and header[-1] == "params_file"
    names = list(small_run.problem.names)
    assert header[1 : 1 + len(names)] == names and header[1 + len(names) : 3 + len(names)] == list(
        OBJECTIVE_NAMES
    )
    # every measure of an evaluation is a column, once
    assert set(small_run.pareto()[0].metrics) <= set(header)
    assert len(rows) == len(small_run.pareto_indices())


def test_pareto_csv_values_are_the_evaluations(written, small_run):
    out, _ = written
    header, *rows = _pareto_rows(out)
    for row, i in zip(rows, small_run.pareto_indices(), strict=True):
        e = small_run.evaluations[i]
        values = dict(zip(header, row, strict=True))
        assert int(values["evaluation"]) == i
        assert [float(values[n]) for n in small_run.problem.names] == list(
            e.x
        )  # repr: exact round trip
        assert float(values["peak_force_n"]) == e.F[0] == e.metrics["peak_force_n"]
        assert float(values["eta"]) == e.F[1] == e.metrics["eta"]
        assert (out / values["params_file"]).is_file()


def test_written_yaml_reproduces_its_design(written, small_run):
    out, summary = written
    json.dumps(summary)  # JSON-ready (no NaN, no numpy types)
    best = small_run.pareto()[0]
    first = summary["pareto"][0]
    assert first["peak_force_n"] == best.F[0] and summary["evaluations"] == len(
        small_run.evaluations
    )
    loaded = load_parameters(first["params_file"])
    assert loaded == small_run.problem.parameters(best.x)
    again = load_problem(base=loaded)
    assert_close(
        evaluate_design(again, again.baseline_x()).F,
        best.F,
        rtol=1e-12,
        what="objectives from the YAML",
    )
    assert (out / "front.png").stat().st_size > 0


def test_summary_names_every_violation_of_the_paper(written, paper):
    _, summary = written
    base = summary["baseline"]
    assert base["violated"] == ["dead_point_transmission_angle"]
    assert base["violations"] == list(paper.violations) and len(base["violations"]) == 2
    assert_close(
        base["min_transmission_angle_upper_deg"], 10.74, atol=0.005, what="upper angle in the JSON"
    )
    assert all(math.isfinite(p["peak_force_n"]) and p["params_file"] for p in summary["pareto"])


def test_crosscheck_of_every_chosen_design_passes(written):
    _, summary = written
    assert summary["crosscheck"]
    for checks in summary["crosscheck"].values():
        assert all(c["passed"] and c["max_rel_error"] <= CROSSCHECK_RTOL for c in checks)


def test_crosscheck_measures_the_difference(problem, paper):
    check = crosscheck(
        problem, paper.x, "hand"
    )  # the hand model against itself: no difference at all
    assert check.max_rel_error == 0.0 and check.passed and check.samples > 0


def test_chosen_designs_are_distinct_pareto_designs(small_run):
    chosen = chosen_designs(small_run)
    front = small_run.pareto_indices()
    assert 1 <= len(chosen) <= 3 and chosen[0] == ("least peak force", front[0])
    indices = [i for _, i in chosen]
    assert len(set(indices)) == len(indices) and set(indices) <= set(front)
    labels = dict(chosen)
    if "least eta" in labels:
        assert small_run.evaluations[labels["least eta"]].F[1] == min(
            small_run.evaluations[i].F[1] for i in front
        )


@pytest.mark.slow
def test_chosen_designs_pass_the_virtual_prototype(small_run, tmp_path):
    """Each chosen design's validation and straight gaits through MuJoCo: the report's table and the
    JSON agree."""
    summary = write_outputs(small_run, tmp_path / "out", virtual_prototype=True)
    rows = summary["virtual_prototype"]
    assert rows and all(len(r) == 2 for r in rows.values())
    for label, checks in rows.items():
        for check in checks:
            # the prototype's servo forces follow the hand model within the paper's ADAMS band
            assert check["meets_targets"], (label, check)
            assert (
                max(check["max_force_difference_n"]) <= 17.0 and check["max_path_error_m"] <= 1e-3
            )
    report = (tmp_path / "out" / "report.md").read_text()
    assert "## The MuJoCo virtual prototype" in report and "| NO |" not in report


def test_make_output_folder_refuses_a_file(tmp_path):
    path = tmp_path / "a_file"
    path.write_text("x")
    with pytest.raises(OutputPathError, match="exists and is not a folder"):
        make_output_folder(path)
    with pytest.raises(OutputPathError, match="cannot create output folder"):
        make_output_folder(path / "below")
    assert make_output_folder(tmp_path / "new").is_dir()


def test_no_pareto_design_writes_a_header_only_csv(tmp_path, small_run):
    import dataclasses

    none_feasible = dataclasses.replace(
        small_run, evaluations=tuple(e for e in small_run.evaluations if not e.feasible)
    )
    summary = write_outputs(none_feasible, tmp_path / "out", crosscheck_models=())
    header, *rows = _pareto_rows(tmp_path / "out")
    assert rows == [] and summary["pareto"] == [] and len(header) == len(set(header))
    assert np.isfinite(summary["baseline"]["peak_force_n"])


@pytest.mark.parametrize(
    ("name", "unit"),
    [
        ("geometry.l3_m", "m"),
        ("geometry.theta3_deg", "deg"),
        ("peak_force_upper_n", "N"),
        ("mean_hydraulic_power_w", "W"),
        ("peak_supply_flow_m3_s", "m^3/s"),
        ("min_stroke_distance_m", "m"),
        ("eta", "1"),
        ("min_hydraulic_margin", "1"),
        ("params_file", "-"),
    ],
)
def test_pareto_column_units_follow_the_names(name, unit):
    from leg_pin.design.outputs import column_unit

    assert column_unit(name) == unit
