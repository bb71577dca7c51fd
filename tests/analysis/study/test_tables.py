"""The report's tables: one row per swept value or claim, failures named with their limit."""

from __future__ import annotations

from dataclasses import replace

from leg_pin.analysis.energy import PointFailure
from leg_pin.analysis.study import judge_claims
from leg_pin.analysis.study.tables import (
    claims_table,
    energy_rows,
    failure_lines,
    grouped_failures,
    key_numbers_table,
    limit_broken,
    peak_rows,
    sensitivity_table,
)


def test_claims_table_has_a_header_and_a_row_per_claim(baseline):
    verdicts = judge_claims(baseline)
    lines = claims_table(verdicts)
    assert lines[0].startswith("| Claim | The paper says") and len(lines) == 2 + len(verdicts)
    assert all(f"**{v.verdict}**" in line for v, line in zip(verdicts, lines[2:], strict=True))


def test_rows_follow_the_sweeps(baseline):
    assert len(peak_rows(baseline, "fig5_straight")) == len(
        baseline.peak_sweeps["fig5_straight"].values
    )
    rows = energy_rows(baseline, "7a")
    assert [r[0] for r in rows] == [f"{1000 * v:.0f}" for v in baseline.energy_sweeps["7a"].values]


def _with_failure(baseline):
    failure = PointFailure(
        1, "workspace", "foot at t = 0.5 s violates phi >= phi_min = -15 deg; more", 0.5
    )
    sweep = baseline.energy_sweeps["7a"]
    points = (sweep.points[0], failure, *sweep.points[2:])
    return replace(
        baseline, energy_sweeps={**baseline.energy_sweeps, "7a": replace(sweep, points=points)}
    ), failure


def test_failures_are_named_with_their_value_and_limit(baseline):
    assert failure_lines(baseline)[0].startswith("* none:")
    broken, failure = _with_failure(baseline)
    (line,) = failure_lines(broken)
    value = baseline.energy_sweeps["7a"].values[1]
    assert line == f"* 7a, value {1000 * value:.0f} mm (point 1): {failure.message}"
    assert limit_broken(failure) == "phi >= phi_min = -15 deg"
    assert limit_broken(PointFailure(0, "singular", "no limit here")) == "no limit here"
    (grouped,) = grouped_failures(broken)
    assert grouped.startswith(
        f"7a, values {1000 * value:.0f} mm (1 points): phi >= phi_min = -15 deg"
    )
    row = peak_rows(baseline, "fig5_lateral")[0]
    assert len(row) == 5


def test_sensitivity_tables_have_a_row_per_variant(sensitivity_rows):
    for lines in (sensitivity_table(sensitivity_rows), key_numbers_table(sensitivity_rows)):
        assert sum(line.startswith(("| baseline |", "| masses x2 |")) for line in lines) == 2
