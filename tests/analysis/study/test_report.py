"""The study report: every table generated from the runs, written atomically, refused without its
folder."""

from __future__ import annotations

import re

import pytest

from leg_pin.analysis.study import FIGURES, REPORT_NAME, judge_claims, report_markdown, write_report
from leg_pin.errors import LegPinError


@pytest.fixture(scope="module")
def text(baseline, sensitivity_rows):
    return report_markdown(
        baseline, judge_claims(baseline), sensitivity_rows, FIGURES, {"all": 1.0}
    )


def test_report_has_one_row_per_claim_and_the_sensitivity(text):
    table = [line for line in text.splitlines() if re.match(r"\| (1|2|3|4[a-d]) \|", line)]
    assert len(table) == 7  # one row per claim
    assert "| masses x2 |" in text and "Robust (same verdict in every row)" in text
    assert "* Wall time, measured: all 1.00 s." in text
    for key, name in FIGURES.items():
        assert f"[{key}]({name})" in text


def test_report_numbers_are_those_of_the_run(text, baseline):
    _, points = baseline.energy_sweeps["6a"].ok()
    assert f"{points[0].eta_abs:.3f}" in text
    assert f"{baseline.settings.peak_samples} equally spaced instants per cycle" in text


def test_report_without_optional_parts(baseline):
    text = report_markdown(baseline, judge_claims(baseline))
    assert "## Sensitivity" not in text and "Wall time" not in text and "Figures:" not in text
    assert "## Sweep points not evaluated" in text


def test_write_report_is_atomic_and_ends_with_a_newline(tmp_path, text):
    path = tmp_path / REPORT_NAME
    write_report(path, text.rstrip("\n"))
    assert path.read_text() == text.rstrip("\n") + "\n"
    assert [p.name for p in tmp_path.iterdir()] == [REPORT_NAME]  # no temporary file left


def test_write_report_refuses_a_missing_folder(tmp_path):
    with pytest.raises(LegPinError, match="does not exist"):
        write_report(tmp_path / "missing" / REPORT_NAME, "x")
    assert not (tmp_path / "missing").exists()
