"""The design report: the paper against the chosen designs, every violated constraint named per
cylinder."""

from __future__ import annotations

import dataclasses
import re

from leg_pin.design.outputs import REPORT_NAME, chosen_designs
from leg_pin.design.report import design_report_markdown


def _report(written):
    out, _ = written
    return (out / REPORT_NAME).read_text()


def test_report_names_both_cylinders_that_break_the_paper_design(written, paper):
    text = _report(written)
    assert "The paper's design breaks:" in text
    listed = [
        line[2:] for line in text.splitlines() if line.startswith("* dead_point_transmission_angle")
    ]
    assert listed == list(paper.violations)
    assert any("upper cylinder" in line and "10.74 deg" in line for line in listed)
    assert any("lower cylinder reaches its dead point at stroke_min" in line for line in listed)


def test_report_table_has_the_paper_and_each_chosen_design(written, small_run):
    text = _report(written)
    rows = [
        line for line in text.splitlines() if line.startswith("| paper |") or "([design_" in line
    ]
    chosen = chosen_designs(small_run)
    assert len(rows) == 1 + len(chosen)
    # per-cylinder transmission angles of the paper: upper 10.74, lower 0.00 (its dead point), swing
    assert re.search(r"\| 10\.74 / 0\.00 / \d+\.\d\d deg \|", rows[0]), rows[0]
    assert "no (dead_point_transmission_angle)" in rows[0]
    assert all("| yes |" in row for row in rows[1:])  # the chosen designs are feasible


def test_report_sections_and_cross_check_rows(written, small_run):
    text = _report(written)
    for heading in (
        "# Design of the hybrid leg",
        "## The paper's design against the chosen Pareto designs",
        "## Variables",
        "## Cross-check of each chosen design",
        "## The MuJoCo virtual prototype",
        "## Files",
        "## Timings",
    ):
        assert heading in text
    assert "Not run (`--no-virtual-prototype`)." in text
    checks = [line for line in text.splitlines() if re.match(r"\| .+ \| pinocchio \| \d+ \|", line)]
    assert len(checks) == len(chosen_designs(small_run)) and all(
        line.endswith("| yes |") for line in checks
    )
    variables = [
        line
        for line in text.splitlines()
        if line.startswith("| geometry.") or line.startswith("| nominal")
    ]
    assert len(variables) == len(small_run.problem.variables)


def test_report_of_a_feasible_baseline_says_so(small_run):
    best = small_run.pareto()[0]
    text = design_report_markdown(small_run, best, [], [], {}, {"optimisation": 1.0})
    assert "The paper's design meets every constraint." in text and text.endswith("\n")
    assert "* optimisation: 1.00 s" in text


def test_a_run_from_the_users_own_leg_does_not_call_it_the_paper(small_run, params):
    """With ``--params`` the starting leg is the user's: the report names it so, never "paper"."""
    other = params.replace(geometry__l6=params.geometry.l6 - 0.005)
    run = dataclasses.replace(small_run, problem=dataclasses.replace(small_run.problem, base=other))
    text = design_report_markdown(run, small_run.pareto()[0], [], [], {}, {"optimisation": 1.0})
    assert "## The starting design (your --params leg) against the chosen Pareto designs" in text
    assert "The starting design (your --params leg) meets every constraint." in text
    assert "| variable | bounds | start |" in text and "paper's design" not in text
