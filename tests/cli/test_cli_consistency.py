"""One command line: ``--version``, close-match suggestions for a mistyped subcommand or option,
every ``--out`` folder created when missing, and one name (``--workers``) for worker counts."""

from __future__ import annotations

import importlib.metadata
import re

import pytest

from leg_pin.cli import build_parser, main
from leg_pin.model.mjcf import mjcf_files


def _one_line(err: str, prefix: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(prefix) and "Traceback" not in err, err
    return lines[0]


def test_version_prints_the_installed_version_and_exits_0(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code in (0, None)
    assert capsys.readouterr().out == f"leg-pin {importlib.metadata.version('leg_pin')}\n"


def test_a_mistyped_subcommand_suggests_the_closest(capsys):
    assert main(["wlak"]) == 2
    line = _one_line(capsys.readouterr().err, "leg-pin: error: ")
    assert line == "leg-pin: error: unknown subcommand 'wlak' (did you mean walk?)"


def test_a_mistyped_option_suggests_the_closest_option_of_its_subcommand(capsys):
    assert main(["walk", "--stpe", "0.3"]) == 2
    line = _one_line(capsys.readouterr().err, "leg-pin walk: error: ")
    assert line == "leg-pin walk: error: unrecognized arguments: --stpe 0.3 (did you mean --step?)"
    assert main(["walk", "--stpe=0.3", "--lfit", "0.1"]) == 2
    line = _one_line(capsys.readouterr().err, "leg-pin walk: error: ")
    assert line.endswith("(--stpe: did you mean --step?; --lfit: did you mean --lift?)"), line
    assert main(["--verison"]) == 2
    assert _one_line(capsys.readouterr().err, "leg-pin: error: ").endswith(
        "unrecognized arguments: --verison (did you mean --version?)"
    )


def test_no_suggestion_when_nothing_is_close(capsys):
    assert main(["no-such-command"]) == 2
    line = _one_line(capsys.readouterr().err, "leg-pin: error: ")
    assert "invalid choice: 'no-such-command'" in line and "did you mean" not in line
    assert main(["walk", "--no-such-option"]) == 2
    line = _one_line(capsys.readouterr().err, "leg-pin walk: error: ")
    assert line == "leg-pin walk: error: unrecognized arguments: --no-such-option"
    assert main(["study", "--jbos", "2"]) == 2  # the hidden --jobs is never suggested
    assert "did you mean" not in _one_line(capsys.readouterr().err, "leg-pin study: error: ")


def test_generate_urdf_creates_a_missing_nested_out_folder(tmp_path, capsys):
    out = tmp_path / "a" / "b" / "urdf"
    assert main(["generate-urdf", "--out", str(out)]) == 0
    names = ["hybrid_leg.loops.yaml", "hybrid_leg.urdf", "quadruped.loops.yaml", "quadruped.urdf"]
    assert sorted(p.name for p in out.iterdir()) == names
    mjcf = sorted(p.name for p in (tmp_path / "a" / "b" / "mjcf").glob("*.xml"))  # beside it
    assert mjcf == sorted(mjcf_files())  # the leg, the quadruped's three variants, their scenes
    assert main(["generate-urdf", "--check", "--out", str(out)]) == 0
    assert not list(tmp_path.rglob(".*.tmp"))


def test_generate_urdf_refuses_a_file_at_out(tmp_path, capsys):
    plain = tmp_path / "plain"
    plain.write_text("a file\n")
    assert main(["generate-urdf", "--out", str(plain)]) == 2
    line = _one_line(capsys.readouterr().err, "leg-pin generate-urdf: error: ")
    assert line.endswith(f": cannot write --out {plain}: it exists and is not a folder"), line
    assert plain.read_text() == "a file\n" and sorted(tmp_path.iterdir()) == [plain]


def test_study_workers_and_its_former_name_jobs_are_one_option(capsys):
    parser = build_parser("study")
    workers = parser.parse_args(["study", "--workers", "3"])
    jobs = parser.parse_args(["study", "--jobs", "3"])
    assert workers.workers == jobs.workers == 3 and not hasattr(jobs, "jobs")
    assert parser.parse_args(["study"]).workers >= 1  # the default
    with pytest.raises(SystemExit):
        parser.parse_args(["study", "--help"])
    help_text = capsys.readouterr().out
    assert "--workers" in help_text and "--jobs" not in help_text


@pytest.mark.parametrize(
    "argv",
    [
        ["walk", "--figure", "w.jpg"],
        ["simulate", "--figure", "s.jpg"],
        ["workspace", "--png", "ws.jpg"],
    ],
    ids=["walk", "simulate", "workspace"],
)
def test_a_figure_path_of_another_format_is_refused_before_anything_runs(argv, capsys, tmp_path):
    assert main([*argv[:-1], str(tmp_path / argv[-1])]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1  # one line
    assert "'.jpg' is not a figure format; end the path in .png, .pdf or .svg" in err[-1]
    assert not list(tmp_path.iterdir())  # nothing written


def test_help_texts_carry_no_rest_markup(capsys, monkeypatch):
    from leg_pin.cli.commands import COMMANDS

    monkeypatch.setenv("COLUMNS", "200")
    for name in COMMANDS:
        with pytest.raises(SystemExit):
            main([name, "--help"])
        text = capsys.readouterr().out
        assert "``" not in text, name
        assert not re.search(r":(func|class|mod|meth|attr|data|exc|obj):`", text), name


def test_plain_text_drops_roles_and_literal_quotes():
    from leg_pin.cli import plain_text

    doc = "See :func:`~leg_pin.sim.walk.simulate_walk` and :mod:`leg_pin.sim`; ``--duration`` s."
    assert plain_text(doc) == "See simulate_walk and leg_pin.sim; --duration s."
