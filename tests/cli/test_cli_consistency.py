"""One command line: ``--version``, close-match suggestions for a mistyped subcommand or option,
every ``--out`` folder created when missing, one name (``--workers``) for worker counts, and one
placeholder style (``leg_pin.cli._options``' docstring) in every ``--help``."""

from __future__ import annotations

import argparse
import importlib.metadata
import inspect
import re
from pathlib import Path

import pytest

from leg_pin.cli import build_parser, main
from leg_pin.cli.commands import COMMANDS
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


#: A value of several parts: its parts' symbols with their separators (``X,Y,Z``,
#: ``F,S,T[,DEG]``, ``T:VX:VY:WZ;...``), ``[...]`` an optional part, ``;...`` repeats.
_PARTS = re.compile(r"[A-Z][A-Z0-9]*(?:\[?[,:;@][A-Z][A-Z0-9]*\]?)+(?:;\.\.\.)?")


def _subparser(name: str) -> argparse.ArgumentParser:
    (subs,) = [a for a in build_parser(name)._actions if isinstance(a, argparse._SubParsersAction)]
    return subs.choices[name]


def _placeholder_problem(action: argparse.Action) -> str | None:
    """What is wrong with the option's placeholder (None: it is of the documented style)."""
    from leg_pin.cli import _options as opt
    from leg_pin.cli._paths import figure_path, file_path

    option, metavar = max(action.option_strings, key=len), action.metavar
    if metavar is None:
        return None if action.choices else f"{option}: no placeholder (argparse shows its dest)"
    if not (metavar in opt.PLACEHOLDERS or _PARTS.fullmatch(metavar)):
        return f"{option} {metavar}: neither a placeholder nor a value of several parts"
    held = {}
    if inspect.isfunction(action.type) and action.type.__closure__:
        held = inspect.getclosurevars(action.type).nonlocals
    wanted = None
    if "bound" in held:  # a number in a range: its unit in words
        wanted = opt.placeholder(held["bound"])
    elif {"lo", "hi", "multiple"} <= held.keys() or action.type is int:
        wanted = "N"
    elif action.type is float:
        wanted = "NUMBER"
    elif action.type in (Path, file_path, figure_path):
        wanted = "DIR" if option.endswith("out") else "PATH"
    if wanted is not None and metavar != wanted:
        return f"{option} {metavar}: should be {wanted}"
    return None


def test_every_placeholder_is_of_the_documented_style():
    """Files PATH, folders DIR, whole numbers N, quantities their unit, parts their symbols."""
    problems, seen = [], set()
    for name in COMMANDS:
        for action in _subparser(name)._actions:
            if not action.option_strings or action.nargs == 0 or action.help == argparse.SUPPRESS:
                continue
            seen.add(action.metavar)
            problem = _placeholder_problem(action)
            if problem is not None:
                problems.append(f"{name} {problem}")
    assert not problems, problems
    assert {"PATH", "DIR", "N", "METRES", "SECONDS", "NEWTONS", "HZ", "NUMBER"} <= seen
    assert {"F,S,T[,DEG]", "KG[@X,Y,Z]", "T:VX:VY:WZ;...", "L1,L2,L3"} <= seen


def test_the_placeholder_check_finds_a_metavar_out_of_style():
    parser = argparse.ArgumentParser()
    from leg_pin.cli import _options as opt
    from leg_pin.motion.bounds import Bound

    bad = [
        parser.add_argument("--step", type=opt.number(Bound(0, 1, "m"), "step_m")),  # STEP
        parser.add_argument("--lift", type=opt.number(Bound(0, 1, "m"), "lift_m"), metavar="M"),
        parser.add_argument("--load", type=opt.number(Bound(0, 1, "N"), "load_n"), metavar="N"),
        parser.add_argument("--count", type=opt.count(1, 3), metavar="COUNT"),
        parser.add_argument("--out", type=Path, metavar="PATH"),
    ]
    assert [_placeholder_problem(action) for action in bad] == [
        "--step: no placeholder (argparse shows its dest)",
        "--lift M: neither a placeholder nor a value of several parts",
        "--load N: should be NEWTONS",
        "--count COUNT: neither a placeholder nor a value of several parts",
        "--out PATH: should be DIR",
    ]
