"""Progress of the long commands: a tqdm bar on stderr in ``design``'s style when stderr is a
terminal, none when it is not and none with ``--quiet``; every file written named on stdout.

One run on a real pseudo-terminal (the bar a user sees, after its one-second delay); the others in
this process, stderr a stream that says it is a terminal and the delay set to 0 s, so that a short
run draws its bar too.
"""

from __future__ import annotations

import io
import re
import sys

import pytest
from helpers import pty_run

import leg_pin._util.progress as progress
from leg_pin.analysis.study import FIGURES, REPORT_NAME
from leg_pin.analysis.study._progress import Progress
from leg_pin.cli import main as leg_pin_main

#: Seconds allowed for a run on the pseudo-terminal [s].
TIMEOUT_S = 120.0
#: A drawn bar of simulated seconds: ``walk:  41%|████      | 1.65/4.00 [00:01<00:01, 2.51s/s]``.
SECONDS_BAR = r"{desc}: +(\d+)%\|[^|]*\| ([\d.]+)/([\d.]+) \[\d\d:\d\d<\d\d:\d\d, +[\d.]+s/s\]"


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal, and keeps what is drawn on it."""

    def isatty(self) -> bool:
        return True


def _terminal(monkeypatch) -> _Terminal:
    """stderr a terminal (:class:`_Terminal`), the bars' delay 0 s.

    Called in the test itself: capsys installs its own stderr once the fixtures are set up.
    """
    stream = _Terminal()
    monkeypatch.setattr(sys, "stderr", stream)
    monkeypatch.setattr(progress, "DELAY_S", 0.0)
    return stream


def _last_bar(text: str, desc: str) -> tuple[float, float, float]:
    """(percentage, count, total) of the last bar ``desc`` drew in ``text``."""
    found = re.findall(SECONDS_BAR.format(desc=re.escape(desc)), text)
    assert found, f"no {desc} bar in {text!r}"
    return tuple(float(x) for x in found[-1])


def _wrote(out: str) -> list[str]:
    return [line[len("wrote ") :] for line in out.splitlines() if line.startswith("wrote ")]


def test_a_walk_on_a_terminal_draws_its_bar_to_the_end_and_names_its_files(
    capsys, monkeypatch, tmp_path
):
    terminal = _terminal(monkeypatch)
    table, figure = tmp_path / "w.csv", tmp_path / "w.png"
    argv = ["walk", "--model", "fast", "--duration", "0.1", "--csv", str(table)]
    assert leg_pin_main([*argv, "--figure", str(figure)]) in (0, 1)
    drawn = terminal.getvalue()
    # 2 s of start-up and 0.1 s measured, every simulated second counted; the line ended
    assert _last_bar(drawn, "walk") == (100.0, 2.10, 2.10) and drawn.endswith("\n")
    out = capsys.readouterr().out
    assert "mean speed" in out and _wrote(out) == [str(table), str(figure)]
    assert out.splitlines()[-2:] == [f"wrote {table}", f"wrote {figure}"]


@pytest.mark.parametrize("terminal_stderr", [True, False], ids=["quiet", "not-a-terminal"])
def test_no_bar_with_quiet_or_when_stderr_is_not_a_terminal(terminal_stderr, capsys, monkeypatch):
    stream = _terminal(monkeypatch)
    if not terminal_stderr:
        stream = io.StringIO()
        monkeypatch.setattr(sys, "stderr", stream)
    quiet = ["--quiet"] if terminal_stderr else []
    assert leg_pin_main(["walk", "--model", "fast", "--duration", "0.05", *quiet]) in (0, 1)
    assert stream.getvalue() == ""
    assert "mean speed" in capsys.readouterr().out


def test_mujoco_quadruped_counts_the_stand_and_the_trot_in_simulated_seconds(capsys, monkeypatch):
    terminal = _terminal(monkeypatch)
    argv = ["mujoco-quadruped", "--settle", "0", "--hold", "0.05", "--periods", "0.1"]
    assert leg_pin_main(argv) in (0, 1)
    percent, count, total = _last_bar(terminal.getvalue(), "mujoco-quadruped")
    assert (percent, count, total) == (100.0, 0.15, 0.15)  # the hold, then 0.1 period of 1 s
    out = capsys.readouterr().out
    assert out.index("quadruped standing in MuJoCo") < out.index("quadruped trot in MuJoCo")


def test_quadruped_counts_its_stages_and_writes_one_line_per_file(capsys, monkeypatch, tmp_path):
    terminal = _terminal(monkeypatch)
    out_dir = tmp_path / "q"
    argv = ["quadruped", "--out", str(out_dir), "--no-hyq", "--nodes", "8", "--peak-instants", "10"]
    assert leg_pin_main(argv) == 0
    # the main case and the 14 trots of the Fig. 6a / 7a sweeps
    assert re.findall(r"quadruped: +(\d+)%\|[^|]*\| (\d+)/(\d+) ", terminal.getvalue())[-1] == (
        "100",
        "15",
        "15",
    )
    out = capsys.readouterr().out
    assert "sweep" not in out  # the stages are on the bar, no longer lines on stdout
    assert _wrote(out) == [
        str(out_dir / "quadruped_report.md"),
        str(out_dir / "quadruped_summary.json"),
    ]


def test_study_counts_its_cases_and_writes_one_line_per_file(capsys, monkeypatch, tmp_path):
    terminal = _terminal(monkeypatch)
    out_dir = tmp_path / "study"
    argv = ["study", "--out", str(out_dir), "--no-sensitivity", "--no-convergence"]
    assert leg_pin_main([*argv, "--peak-instants", "11", "--nodes", "8"]) == 0
    bars = re.findall(
        r"study \[baseline, hand\]: +(\d+)%\|[^|]*\| (\d+)/(\d+) ", terminal.getvalue()
    )
    assert bars and bars[-1][0] == "100" and bars[-1][1] == bars[-1][2]
    names = [REPORT_NAME, *FIGURES.values()]
    assert _wrote(capsys.readouterr().out) == [str(out_dir / name) for name in names]
    assert sorted(p.name for p in out_dir.iterdir()) == sorted(names)


def test_a_stage_s_bar_goes_to_a_terminal_and_lines_to_any_other_stream(monkeypatch):
    monkeypatch.setattr(progress, "DELAY_S", 0.0)
    shown, logged = _Terminal(), io.StringIO()
    for stream in (shown, logged):
        p = Progress("stage", 4, stream, delay_s=0.0, interval_s=0.0)
        for k in range(4):
            p.advance(1, f"case {k}")
        p.finish()
    assert re.search(r"stage: 100%\|[^|]*\| 4/4 \[.*case 3\]\n$", shown.getvalue())
    assert logged.getvalue().splitlines()[-1].startswith("stage: 4/4 (case 3)")


def _pty_run(argv: list[str], cwd) -> tuple[int, str, str]:
    """``python -m leg_pin ARGV``, stderr a pseudo-terminal of 24 x 100: (exit, stdout, stderr)."""
    code, out, drawn, _ = pty_run(argv, cwd, TIMEOUT_S)
    return code, out, drawn


def test_a_walk_on_a_pseudo_terminal_shows_the_bar_a_user_sees(tmp_path):
    """The real command: the bar once the walk has stepped a second, then to its end."""
    code, out, drawn = _pty_run(["walk", "--model", "fast", "--duration", "2"], tmp_path)
    assert code in (0, 1), drawn
    assert _last_bar(drawn, "walk") == (100.0, 4.00, 4.00)
    assert drawn.endswith("\r\n") and "mean speed" in out and "walk:" not in out


@pytest.mark.parametrize("quiet", [False, True], ids=["bar", "quiet"])
def test_crosscheck_counts_each_gait_s_forces_and_checks(quiet, capsys, monkeypatch, tmp_path):
    terminal = _terminal(monkeypatch)
    out_dir = tmp_path / "cc"
    argv = ["crosscheck", "--out", str(out_dir), "--instants", "201"]
    assert leg_pin_main(argv + (["--quiet"] if quiet else [])) == 0
    bars = re.findall(r"crosscheck: +(\d+)%\|[^|]*\| (\d+)/(\d+) ", terminal.getvalue())
    if quiet:
        assert terminal.getvalue() == ""
    else:  # two gaits: their forces, then their checks
        assert bars[-1] == ("100", "4", "4")
    wrote = _wrote(capsys.readouterr().out)
    assert sorted(wrote) == sorted(str(p) for p in out_dir.iterdir())  # one line per file
