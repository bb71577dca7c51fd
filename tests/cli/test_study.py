"""``leg-pin study`` (leg_pin/cli/study.py): figures and report written; bad input is one line,
exit 2, no file."""

from __future__ import annotations

import re

import pytest

import leg_pin.analysis.study.figures as figures
from leg_pin.analysis.study import FIGURES, REPORT_NAME
from leg_pin.cli import main as leg_pin_main


def study_main(argv):
    """``leg-pin study ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["study", *argv])


@pytest.mark.slow
def test_study_cli_writes_labelled_figures_and_the_report(tmp_path, monkeypatch, capsys):
    labels = []
    save = figures.save_figure

    def recording_save(fig, path):
        for ax in fig.axes:
            labels.append((path.name, ax.get_xlabel(), ax.get_ylabel()))
        save(fig, path)

    monkeypatch.setattr(figures, "save_figure", recording_save)
    out = tmp_path / "study"
    args = ["--out", str(out), "--no-sensitivity", "--no-convergence", "--peak-instants", "101"]
    assert study_main([*args, "--nodes", "64", "--quiet"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([*FIGURES.values(), REPORT_NAME])
    assert labels and all(
        re.search(r"\[.+\]", x) and re.search(r"\[.+\]", y) for _, x, y in labels
    ), labels
    assert "claim 4a:" in capsys.readouterr().out
    # Bad input: clear error, nothing written.
    bad = tmp_path / "bad"
    assert study_main(["--out", str(bad), "--nodes", "60", "--quiet"]) == 2
    assert "multiple of 8" in capsys.readouterr().err
    assert not bad.exists()
