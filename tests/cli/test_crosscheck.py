"""The crosscheck command: figure and CSVs written, a disagreement exits 1."""

import struct
import subprocess
import sys

from helpers import assert_close

from leg_pin.analysis.validation import crosscheck
from leg_pin.cli import main as leg_pin_main
from leg_pin.dynamics.hand.model import HandModel
from leg_pin.motion.trajectory_csv import read_csv


def main(argv):
    """``leg-pin crosscheck ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["crosscheck", *argv])


def test_main_job_writes_figure_and_csvs(tmp_path, capsys):
    out = tmp_path / "cc"
    assert main(["--out", str(out), "--instants", "101"]) == 0
    text = capsys.readouterr().out
    assert "models agree" in text
    png = (out / "fig4_cylinder_forces.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert width > 800 and height > 800
    for case in crosscheck.DEFAULT_CASES:
        hand, pin_table = (
            read_csv(out / f"{case}_hand.csv"),
            read_csv(out / f"{case}_pinocchio.csv"),
        )
        assert len(hand.t) == 101
        assert_close(hand.tau, pin_table.tau, rtol=1e-9, what=f"{case} tau in the CSVs")
    assert (
        oct((out / "straight_hand.csv").stat().st_mode & 0o777) != "0o600"
    )  # not mkstemp's private mode


def test_disagreement_exits_one(tmp_path, monkeypatch, capsys):
    real = HandModel.inverse_dynamics  # the registry's "hand" model, whatever path it runs

    def off_by_a_newton(self, *args, **kwargs):
        result = real(self, *args, **kwargs)
        result.tau[:, 0] += 1.0  # the same array as result.details.tau
        return result

    monkeypatch.setattr(HandModel, "inverse_dynamics", off_by_a_newton)
    assert main(["--out", str(tmp_path), "--instants", "51"]) == 1
    assert "MODELS DISAGREE" in capsys.readouterr().out


def test_the_main_process_never_imports_matplotlib(tmp_path):
    """The figure is drawn by the helper process (forked on Linux): the command's own process,
    which the helper is forked from, must not have imported matplotlib by then or after."""
    code = (
        "import sys; from leg_pin.cli import main; "
        "code = main(['crosscheck', '--out', sys.argv[1], '--instants', '51']); "
        "print(code, 'matplotlib' in sys.modules)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path / "cc")], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "0 False"
    assert (tmp_path / "cc" / "fig4_cylinder_forces.png").is_file()
