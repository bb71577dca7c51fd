"""The gait options: one definition, the same on every command that takes a gait, and one table of
defaults (``leg_pin.cli._options.GAIT_DEFAULTS``) that each command's parsed defaults are."""

from __future__ import annotations

import argparse
import inspect

import pytest

from leg_pin.cli import _options as opt
from leg_pin.cli import build_parser, main
from leg_pin.cli.commands import COMMANDS
from leg_pin.model.params import load_parameters
from leg_pin.motion.gait import GaitSpec
from leg_pin.motion.trot import PERIOD_S, STANCE_LOAD_N

#: Options a command needs besides the gait to parse at all.
REQUIRED = {"view-quadruped": ["--html", "x.html"]}
#: The commands of one leg's cycle and of a trot.
ONE_LEG = sorted(c for c, row in opt.COMMAND_GAITS.items() if opt.GAIT_DEFAULTS[row].kind == "leg")
TROTS = sorted(set(opt.COMMAND_GAITS) - set(ONE_LEG))
PARAMS = load_parameters()


def _subparser(name: str) -> argparse.ArgumentParser:
    (subs,) = [a for a in build_parser(name)._actions if isinstance(a, argparse._SubParsersAction)]
    return subs.choices[name]


def _parse(name: str, argv: list[str]) -> argparse.Namespace:
    return build_parser(name).parse_args([name, *REQUIRED.get(name, []), *argv])


def _gait(name: str, argv: list[str]) -> tuple[str, float, float, float, float]:
    """(direction, step [m], lift [m], swing [s], stance [s]) of ``argv`` on command ``name``."""
    args = _parse(name, argv)
    if name in ONE_LEG:
        s = opt.gait_spec(args, PARAMS)
        return s.direction, s.step_m, s.lift_m, s.swing_s, s.stance_s
    t = opt.trot_spec(args, PARAMS)
    return t.direction, t.step_m, t.lift_m, t.period_s / 2, t.period_s / 2


def _gait_actions(name: str) -> dict[str, argparse.Action]:
    names = {f"--{o}" for o in opt.KIND_OPTIONS["leg"]}
    return {
        a.option_strings[0]: a for a in _subparser(name)._actions if a.option_strings[0] in names
    }


def _bound(action: argparse.Action):
    return inspect.getclosurevars(action.type).nonlocals["bound"]


def test_every_command_with_a_gait_has_a_row_and_no_other_has_gait_options():
    with_step = {name for name in COMMANDS if "--step" in _gait_actions(name)}
    assert with_step == set(opt.COMMAND_GAITS)
    assert set(opt.COMMAND_GAITS.values()) == set(opt.GAIT_DEFAULTS)  # every row is used


@pytest.mark.parametrize("name", sorted(opt.COMMAND_GAITS))
def test_each_command_takes_its_kind_s_options_defined_once(name):
    kind = opt.GAIT_DEFAULTS[opt.COMMAND_GAITS[name]].kind
    actions = _gait_actions(name)
    assert list(actions) == [f"--{o}" for o in opt.KIND_OPTIONS[kind]]  # all of them, in order
    for option, action in actions.items():
        if option == "--direction":
            assert action.choices == ["lateral", "straight"] and action.metavar is None
            assert action.help.startswith("straight: step along X; lateral: along Y (default ")
            continue
        spec = opt.GAIT_OPTION_DEFINITIONS[option[2:]]
        bound = _bound(action)
        assert action.metavar == spec.metavar == opt.placeholder(bound), option
        assert action.help.startswith(f"{spec.what}, in {opt.bound_range(bound)} ("), option
        assert bound == spec.bound(kind), option
    assert "--period" in actions  # every gait-taking command takes the period


def test_an_option_s_range_is_the_same_everywhere_but_a_trot_s_step_and_load_above_0():
    ranges: dict[str, set[str]] = {}
    for name in opt.COMMAND_GAITS:
        for option, action in _gait_actions(name).items():
            if option != "--direction":
                ranges.setdefault(option, set()).add(opt.bound_range(_bound(action)))
    assert ranges == {
        "--step": {"[0, 10]", "(0, 10]"},  # one leg may stand still; a trot's eta divides by it
        "--lift": {"[0, 10]"},
        "--period": {"[0.002, 2000]"},  # its halves within a phase's [0.001, 1000] s
        "--swing": {"[0.001, 1000]"},
        "--stance": {"[0.001, 1000]"},
        "--load": {"[0, 1e+06]", "(0, 1e+06]"},  # a trot's m g = 2 x load is a divisor too
        "--height": {"(0, 10]"},
    }
    for name in TROTS:
        assert _bound(_gait_actions(name)["--step"]).lo_open, name


def test_the_same_argv_gives_the_same_gait_on_every_command():
    argv = ["--direction", "straight", "--step", "0.2", "--lift", "0.1", "--period", "1.5"]
    gaits = {name: _gait(name, argv) for name in opt.COMMAND_GAITS}
    assert set(gaits.values()) == {("straight", 0.2, 0.1, 0.75, 0.75)}, gaits
    argv = ["--direction", "lateral", "--step", "0.05", "--lift", "0.02", "--period", "0.8"]
    assert {_gait(name, argv) for name in opt.COMMAND_GAITS} == {("lateral", 0.05, 0.02, 0.4, 0.4)}


@pytest.mark.parametrize("name", ONE_LEG)
def test_period_on_one_leg_is_swing_and_stance_of_half_of_it(name):
    for period in ("2", "0.7", "1e-2"):
        half = repr(float(period) / 2)
        by_period = _gait(name, ["--period", period])
        assert by_period == _gait(name, ["--swing", half, "--stance", half])
        assert by_period[3] == by_period[4] == float(period) / 2
    assert _gait(name, ["--swing", "0.3", "--stance", "0.9"])[3:] == (0.3, 0.9)  # unequal phases


@pytest.mark.parametrize("name", ONE_LEG)
@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--period", "1", "--swing", "0.5"],
            "argument --swing: not allowed with argument --period",
        ),
        (
            ["--stance", "0.5", "--period", "1"],
            "argument --period: not allowed with argument --stance",
        ),
    ],
    ids=["period-then-swing", "stance-then-period"],
)
def test_period_and_the_phases_exclude_each_other(name, argv, message, capsys, tmp_path):
    out = tmp_path / "o.html" if name == "view-motion" else None
    extra = ["--html", str(out)] if out else []
    assert main([name, *argv, *extra]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(f"leg-pin {name}: error: {message} ("), err
    assert "--period T is swing T/2 + stance T/2" in err[0]
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("name", sorted(opt.COMMAND_GAITS))
def test_the_defaults_table_is_each_command_s_parsed_default(name):
    row = opt.GAIT_DEFAULTS[opt.COMMAND_GAITS[name]]
    assert _gait(name, []) == (row.direction, row.step, row.lift, row.swing, row.stance)
    args = _parse(name, [])
    if row.load is not None:
        spec = opt.gait_spec(args, PARAMS) if name in ONE_LEG else opt.trot_spec(args, PARAMS)
        assert spec.load_n == row.load
        assert args.load == (None if name == "view-motion" else row.load)  # view-motion: --csv
    else:
        assert not hasattr(args, "load")  # the robot's weight bears on its feet
    if row.kind != "robot":
        assert args.height is None  # the parameter file's nominal height


def test_the_table_s_rows_are_the_paper_s_and_the_walk_s():
    validation = opt.GAIT_DEFAULTS["validation"]
    paper = GaitSpec()
    assert (validation.direction, validation.step, validation.lift) == (
        paper.direction,
        paper.step_m,
        paper.lift_m,
    )
    assert (validation.swing, validation.stance, validation.load) == (
        paper.swing_s,
        paper.stance_s,
        paper.load_n,
    )
    fig6b = opt.GAIT_DEFAULTS["fig6b"]
    assert (fig6b.direction, fig6b.step, fig6b.lift, fig6b.period, fig6b.load) == (
        "straight",
        0.6,
        0.10,
        PERIOD_S,
        STANCE_LOAD_N,
    )
    walk = opt.GAIT_DEFAULTS["walk"]
    assert (walk.direction, walk.step, walk.lift, walk.period) == ("straight", 0.3, 0.15, 1.0)
    assert all(r.swing == r.stance for r in opt.GAIT_DEFAULTS.values() if r.kind != "leg")


@pytest.mark.parametrize("name", sorted(opt.COMMAND_GAITS))
def test_each_help_says_its_default_gait_and_why(name, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "100")
    row = opt.GAIT_DEFAULTS[opt.COMMAND_GAITS[name]]
    with pytest.raises(SystemExit):
        main([name, "--help"])
    flat = " ".join(capsys.readouterr().out.split())
    assert f"gait: default: {row.why}: {row.text()}" in flat
    assert f"period {row.period:g} s" in row.text() or row.kind == "leg"
