"""The option groups of the ``leg-pin`` subcommands, each defined once.

* parameters: ``--params PATH`` (every subcommand);
* model: ``--model`` (choices: the dynamics registry's models);
* gait (:func:`add_gait_options`): ``--direction --step --lift --period`` on every command that
  takes a gait, each option defined once (:data:`GAIT_OPTION_DEFINITIONS`); one leg's cycle
  (``gait``, ``simulate``, ``view-motion``) adds ``--swing --stance`` (unequal phases, not with
  ``--period``), and it and the models' trot (``energy``, ``quadruped``, ``view-quadruped``) add
  ``--load --height``. The defaults are one table, :data:`GAIT_DEFAULTS`, one row per kind of gait
  with its reason (:data:`COMMAND_GAITS`: each command's row); ``--height`` defaults to the
  parameter file's nominal stance height;
* counts: ``--instants`` (equally spaced instants per gait period), ``--nodes`` (quadrature nodes
  per period);
* output: ``--out DIR``, ``--csv PATH``, ``--html PATH``, ``--png PATH``, ``--json``;
* progress: ``--quiet`` (no progress bar; a bar is drawn on stderr only when it is a terminal).

Placeholders (the metavars ``--help`` shows, :data:`PLACEHOLDERS`), one style on every command: a
file is ``PATH``, a folder ``DIR``, a whole number (a count, a seed) ``N``; a physical quantity is
its unit in words, ``METRES``, ``SECONDS``, ``NEWTONS`` or ``HZ`` (per second,
:data:`UNIT_PLACEHOLDERS`); a number without a unit ``NUMBER``; a network address ``ADDRESS``; a
value with a small grammar of its own ``SPEC`` (the help gives the grammar); a value of several
parts its parts' symbols with their separators (``X,Y,Z``, ``F,S,T[,DEG]``: upper-case letters and
digits, ``[...]`` optional parts, ``...`` repeats), each symbol explained in the help with its unit;
a choice shows its choices (``{straight,lateral}``); a switch has none.

The value parsers (:mod:`leg_pin.cli._values`) and what the input options load
(:mod:`leg_pin.cli._inputs`) are re-exported here, so a command reads ``opt.number``,
``opt.leg_parameters``.

This module stays light (no Pinocchio): ``leg-pin --help`` imports it.
"""

from __future__ import annotations

import argparse
import re
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..dynamics.registry import available_models
from ..motion.bounds import Bound
from ..motion.gait import DIRECTIONS, GAIT_BOUNDS, MAX_INSTANTS, GaitSpec
from ..motion.quadrature import DEFAULT_NODES, MAX_NODES
from ..motion.trot import STANCE_LOAD_N, TROT_BOUNDS, TrotSpec
from ._inputs import closed_loop_leg as closed_loop_leg  # re-exported: opt.closed_loop_leg(...)
from ._inputs import leg_parameters as leg_parameters
from ._inputs import quadruped_parameters as quadruped_parameters
from ._inputs import quadruped_robot as quadruped_robot
from ._paths import figure_path, file_path
from ._values import Parser
from ._values import bound_range as bound_range
from ._values import count as count
from ._values import number as number

if TYPE_CHECKING:
    from ..model.params import LegParameters

#: Width [characters] a gait group's description is wrapped to in ``--help``.
HELP_WIDTH = 78
#: Equally spaced instants per gait period when --instants is not given.
DEFAULT_INSTANTS = 2001

#: The placeholders of single values -> what they stand for (the style: the module's docstring).
PLACEHOLDERS = {
    "PATH": "a file",
    "DIR": "a folder",
    "N": "a whole number: a count or a seed",
    "METRES": "a length [m]",
    "SECONDS": "a duration or an instant [s]",
    "NEWTONS": "a force [N]",
    "HZ": "a rate [1/s]",
    "NUMBER": "a number without a unit",
    "ADDRESS": "a network address",
    "SPEC": "a value of a small grammar of its own (the help gives it)",
}
#: A :class:`~leg_pin.motion.bounds.Bound`'s unit -> the placeholder of a quantity in it.
UNIT_PLACEHOLDERS = {"m": "METRES", "s": "SECONDS", "N": "NEWTONS", "1/s": "HZ"}


def placeholder(bound: Bound) -> str:
    """The placeholder of a number in ``bound``: its unit in words, else ``NUMBER``.

    Args:
        bound: The number's documented range and unit.
    """
    return UNIT_PLACEHOLDERS.get(bound.unit, "NUMBER")


def add_number_option(
    parser: Parser, option: str, bound: Bound, field: str, help_text: str, **kwargs: Any
) -> None:
    """Add ``--option UNIT``: a finite number inside ``bound``, its range appended to the help.

    Args:
        parser: An ``argparse`` parser or argument group.
        option: The option, with its dashes (``--duration``).
        bound: Its documented range and unit (the placeholder is the unit's, :func:`placeholder`).
        field: The quantity's name in a usage error (``duration_s``).
        help_text: What it is; ``, in RANGE`` and what ``kwargs["help_tail"]`` holds follow.
        **kwargs: ``default`` and ``help_tail`` (the text after the range, e.g. ``(default 10)``),
            and any other ``add_argument`` keyword.
    """
    tail = kwargs.pop("help_tail", "")
    parser.add_argument(
        option,
        type=number(bound, field),
        metavar=placeholder(bound),
        help=f"{help_text}, in {bound_range(bound)}{' ' + tail if tail else ''}",
        **kwargs,
    )


#: Options that name a file a command reads (argparse dest -> option), on whichever command has
#: them.
INPUT_OPTIONS = {
    "params": "--params",
    "quadruped_params": "--quadruped-params",
    "problem": "--problem",
}


def input_files(args: argparse.Namespace, **more: Path | None) -> dict[str, Path | None]:
    """The command's input files, option -> path, for the up-front output checks.

    An output may be none of them (:mod:`leg_pin.cli._paths`).

    Args:
        args: Parsed arguments; every option of :data:`INPUT_OPTIONS` the command has is included.
        **more: Further inputs of this command, option name without dashes (``csv=args.csv``).
    """
    found = {
        option: getattr(args, dest) for dest, option in INPUT_OPTIONS.items() if hasattr(args, dest)
    }
    found.update({f"--{name.replace('_', '-')}": path for name, path in more.items()})
    return found


# ------------------------------------------------------------------------------ parameters, model
def add_params_option(parser: Parser) -> None:
    """Add ``--params PATH``: the leg parameter YAML the leg, its URDF and loops are built from.

    Args:
        parser: An ``argparse`` parser or argument group.
    """
    parser.add_argument(
        "--params",
        type=Path,
        default=None,
        metavar="PATH",
        help="leg parameter YAML (a copy of leg_pin/data/hybrid_leg.yaml; "
        "default: the packaged one)",
    )


def add_quadruped_params_option(parser: Parser) -> None:
    """Add ``--quadruped-params PATH``: trunk size, robot weight and hip positions.

    Args:
        parser: An ``argparse`` parser or argument group.
    """
    parser.add_argument(
        "--quadruped-params",
        type=Path,
        default=None,
        metavar="PATH",
        help="quadruped YAML (trunk, weight, hips; "
        "default: the packaged leg_pin/data/quadruped.yaml)",
    )


def add_model_option(parser: Parser, default: str = "hand", timed: bool = True) -> None:
    """Add ``--model``, one of the dynamics registry's models.

    Args:
        parser: An ``argparse`` parser or argument group.
        default: The default model's registry name.
        timed: Offer the models that simulate in time (they need a time series of samples);
            ``False`` for commands that evaluate models on quadrature nodes or scattered samples.
    """
    parser.add_argument(
        "--model",
        choices=available_models(timed=timed),
        default=default,
        help="dynamics model (default %(default)s)",
    )


# ------------------------------------------------------------------------------ counts
def add_instants_option(
    parser: Parser, help_text: str, default: int | None = DEFAULT_INSTANTS
) -> None:
    """Add ``--instants N``: equally spaced instants per gait period.

    Args:
        parser: An ``argparse`` parser or argument group.
        help_text: What the instants are used for (the default is appended).
        default: Default count (``None``: unset, the command decides).
    """
    shown = DEFAULT_INSTANTS if default is None else default
    parser.add_argument(
        "--instants",
        dest="instants",
        type=count(2, MAX_INSTANTS),
        default=default,
        metavar="N",
        help=f"{help_text}, 2..{MAX_INSTANTS} (default {shown})",
    )


def add_nodes_option(parser: Parser, default: int = DEFAULT_NODES) -> None:
    """Add ``--nodes N``: Gauss quadrature nodes per trot period, a multiple of 8.

    Args:
        parser: An ``argparse`` parser or argument group.
        default: Default node count.
    """
    parser.add_argument(
        "--nodes",
        dest="nodes",
        type=count(8, MAX_NODES, multiple=8),
        default=default,
        metavar="N",
        help=f"quadrature nodes per period, a multiple of 8 in 8..{MAX_NODES} (default {default})",
    )


# ------------------------------------------------------------------------------ gait
@dataclass(frozen=True)
class DefaultGait:
    """A command's gait when no gait option is given: one row of :data:`GAIT_DEFAULTS`.

    Attributes:
        kind: ``"leg"``: one leg's cycle (``--period`` or ``--swing``/``--stance``, ``--load``,
            ``--height``); ``"trot"``: the four legs' trot of the models (``--period``,
            ``--load``, ``--height``); ``"robot"``: the MuJoCo quadruped trotting (``--period``;
            its weight bears on the feet and its stance height is the parameter file's).
        direction: ``"straight"`` or ``"lateral"``.
        step: Step length lambda [m].
        lift: Lift height H [m].
        swing: Swing duration [s] (a trot's: half its period).
        stance: Stance duration [s] (a trot's: half its period).
        load: Vertical ground force on a stance foot [N] (None: no ``--load``).
        why: Why it is the default: the phrase each command's ``--help`` shows.
    """

    kind: str
    direction: str
    step: float
    lift: float
    swing: float
    stance: float
    load: float | None
    why: str

    @property
    def period(self) -> float:
        """The gait period, swing + stance [s]."""
        return self.swing + self.stance

    def text(self) -> str:
        """The gait in words, e.g. ``straight, step 0.6 m, lift 0.1 m, period 1 s, load 1200 N``.

        One leg's: its swing and stance (``swing 1 s + stance 1 s``) instead of the period.
        """
        if self.kind == "leg":
            timing = f"swing {self.swing:g} s + stance {self.stance:g} s"
        else:
            timing = f"period {self.period:g} s"
        words = f"{self.direction}, step {self.step:g} m, lift {self.lift:g} m, {timing}"
        return words if self.load is None else f"{words}, load {self.load:g} N"


#: The default gaits, one row per kind of gait, each with its reason. The validation case and the
#: Fig. 6b trot are the paper's (their results are documented across docs/); the walk's trot
#: (0.6 m/s) is the one docs/walking.md measures; the servoed trot (no balance control) keeps a
#: short step: at the walk's trot (step 0.3 m, lift 0.15 m) it turns the robot over (roll +-180
#: deg, trunk down to 0.12 m within 3 periods; at 0.1 m, 0.05 m: 0.27 m walked, roll within 12.3
#: deg).
# fmt: off
GAIT_DEFAULTS: dict[str, DefaultGait] = {
    #                         kind     direction   step  lift  swing stance load [N]
    "validation": DefaultGait("leg",   "lateral",  0.10, 0.20, 1.0,  1.0,  STANCE_LOAD_N,
                              "the paper's validation case"),
    "fig6b":      DefaultGait("trot",  "straight", 0.60, 0.10, 0.5,  0.5,  STANCE_LOAD_N,
                              "the paper's Fig. 6b trot"),
    "walk":       DefaultGait("robot", "straight", 0.30, 0.15, 0.5,  0.5,  None,
                              "the walk's trot, 0.6 m/s, the one its measurements are of"),
    "servoed":    DefaultGait("robot", "straight", 0.10, 0.05, 0.5,  0.5,  None,
                              "a short servoed trot, as the walk's trot turns the robot over "
                              "without balance control"),
}
# fmt: on
#: Each gait-taking command's row of :data:`GAIT_DEFAULTS`.
COMMAND_GAITS = {
    "gait": "validation",
    "simulate": "validation",
    "view-motion": "validation",
    "energy": "fig6b",
    "quadruped": "fig6b",
    "view-quadruped": "fig6b",
    "walk": "walk",
    "mujoco-quadruped": "servoed",
}


@dataclass(frozen=True)
class GaitOption:
    """One gait option: the same placeholder, unit and wording on every command that takes it.

    Attributes:
        metavar: Its placeholder (:data:`PLACEHOLDERS`).
        what: What it is, with its unit (the help's start).
        leg_field: The :class:`~leg_pin.motion.gait.GaitSpec` field it sets (None: none).
        trot_field: The :class:`~leg_pin.motion.trot.TrotSpec` field it sets (None: none).
    """

    metavar: str
    what: str
    leg_field: str | None
    trot_field: str | None

    def bound(self, kind: str) -> Bound:
        """Its range on a gait of ``kind`` (the spec's: a trot's step and load must be > 0).

        Args:
            kind: :attr:`DefaultGait.kind`.
        """
        if kind == "leg" and self.leg_field is not None:
            return GAIT_BOUNDS[self.leg_field][1]
        assert self.trot_field is not None  # --period on one leg: the trot's range, T/2 each
        return TROT_BOUNDS[self.trot_field][1]


#: The gait options (besides ``--direction``), each defined once.
GAIT_OPTION_DEFINITIONS = {
    "step": GaitOption("METRES", "step length lambda [m]", "step_m", "step_m"),
    "lift": GaitOption("METRES", "lift height H of the swing foot [m]", "lift_m", "lift_m"),
    "period": GaitOption(
        "SECONDS", "gait period T: a swing of T/2, then a stance of T/2 [s]", None, "period_s"
    ),
    "swing": GaitOption("SECONDS", "swing duration T0 [s]", "swing_s", None),
    "stance": GaitOption("SECONDS", "stance duration Ts [s]", "stance_s", None),
    "load": GaitOption("NEWTONS", "vertical ground force on a stance foot [N]", "load_n", "load_n"),
    "height": GaitOption(
        "METRES",
        "nominal stance height: the foot path centred on (0, 0, -height) [m]",
        "height_m",
        "height_m",
    ),
}
#: The gait options each kind of gait takes, in their order in ``--help``.
KIND_OPTIONS = {
    "leg": ("direction", "step", "lift", "period", "swing", "stance", "load", "height"),
    "trot": ("direction", "step", "lift", "period", "load", "height"),
    "robot": ("direction", "step", "lift", "period"),
}
#: Gait option -> GaitSpec field (one leg's options that set a field; ``--period`` sets two).
GAIT_OPTIONS = {
    "direction": "direction",
    **{name: o.leg_field for name, o in GAIT_OPTION_DEFINITIONS.items() if o.leg_field is not None},
}


class _Phases(argparse.Action):
    """One leg's phases: ``--period T`` (swing = stance = T/2) or ``--swing``/``--stance``.

    Never both: the second given is a usage error naming the first, as argparse names the other
    option of a mutually exclusive group.
    """

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        given = getattr(namespace, "phase_options", ())
        clash = [o for o in given if (o == "--period") != (option_string == "--period")]
        if clash:
            raise argparse.ArgumentError(
                self,
                f"not allowed with argument {clash[0]} "
                "(--period T is swing T/2 + stance T/2; other phases: --swing and --stance)",
            )
        namespace.phase_options = (*given, option_string)
        setattr(namespace, self.dest, values)
        if self.dest == "period":
            namespace.swing = namespace.stance = 0.5 * values


def add_gait_options(
    parser: argparse.ArgumentParser, command: str, *, note: str = "", with_defaults: bool = True
) -> argparse._ArgumentGroup:
    """Add the command's gait options in a group of its own, with its default gait and why.

    One leg (``gait``, ``simulate``, ``view-motion``): ``--direction --step --lift --period
    --swing --stance --load --height`` (``--period`` or ``--swing``/``--stance``); a trot
    (``energy``, ``quadruped``, ``view-quadruped``): ``--direction --step --lift --period --load
    --height``; the MuJoCo robot's trot (``walk``, ``mujoco-quadruped``): ``--direction --step
    --lift --period``. Each option is :data:`GAIT_OPTION_DEFINITIONS`' and its default the
    command's row of :data:`GAIT_DEFAULTS` (:data:`COMMAND_GAITS`).

    Args:
        parser: The subcommand's parser.
        command: The subcommand's name (a key of :data:`COMMAND_GAITS`).
        note: Appended to the group's description (``"; not with --csv"``).
        with_defaults: Store the defaults; otherwise leave unset options at ``None`` (for commands
            where the gait options exclude another input; :func:`gait_spec` fills them in).

    Returns:
        The group (a command may add more of its gait's options to it).
    """
    row = GAIT_DEFAULTS[COMMAND_GAITS[command]]
    height = ", height the parameter file's nominal_height_m" if row.kind != "robot" else ""
    about = f"default: {row.why}: {row.text()}{height}{note}"
    # the subcommands' help keeps descriptions as written (RawDescriptionHelpFormatter)
    group = parser.add_argument_group("gait", _wrapped(about))
    group.set_defaults(default_gait=COMMAND_GAITS[command])
    for name in KIND_OPTIONS[row.kind]:
        stored = _default_value(row, name) if with_defaults else None
        if name == "direction":
            group.add_argument(
                "--direction",
                choices=sorted(DIRECTIONS),
                default=stored,
                help=f"straight: step along X; lateral: along Y (default {row.direction})",
            )
            continue
        option = GAIT_OPTION_DEFINITIONS[name]
        bound = option.bound(row.kind)
        field = option.leg_field if row.kind == "leg" and option.leg_field else option.trot_field
        phases = row.kind == "leg" and name in ("period", "swing", "stance")
        extra: dict[str, Any] = {"action": _Phases} if phases else {}
        group.add_argument(
            f"--{name}",
            type=number(bound, str(field)),
            default=stored,
            metavar=option.metavar,
            help=f"{option.what}, in {bound_range(bound)} ({_default_text(row, name)})",
            **extra,
        )
    return group


def _wrapped(text: str) -> str:
    """``text`` wrapped to :data:`HELP_WIDTH`, never between a number and its unit (``1 s``)."""
    kept = re.sub(r"(\d) (m|s|N)\b", "\\1\N{NO-BREAK SPACE}\\2", text)
    wrapped = textwrap.fill(kept, HELP_WIDTH, break_on_hyphens=False)
    return wrapped.replace("\N{NO-BREAK SPACE}", " ")


def _default_value(row: DefaultGait, name: str) -> Any:
    """The value option ``name`` stores when not given (one leg's ``--period``: None)."""
    if name == "period":
        return None if row.kind == "leg" else row.period
    return None if name == "height" else getattr(row, name)


def _default_text(row: DefaultGait, name: str) -> str:
    """The help's ``default ...`` of option ``name`` on a command whose default gait is ``row``."""
    if name == "height":
        return "default: the parameter file's nominal_height_m"
    if row.kind == "leg" and name == "period":
        return (
            f"default {row.period:g}: swing {row.swing:g} + stance {row.stance:g}; "
            "not with --swing/--stance"
        )
    text = f"default {getattr(row, name):g}"
    return (
        f"{text}; not with --period" if row.kind == "leg" and name in ("swing", "stance") else text
    )


def given_gait_options(args: argparse.Namespace) -> dict[str, Any]:
    """GaitSpec fields of the one-leg gait options that were given (not ``None``).

    Args:
        args: Parsed arguments of :func:`add_gait_options` (one leg).
    """
    return {
        field: getattr(args, opt)
        for opt, field in GAIT_OPTIONS.items()
        if getattr(args, opt) is not None
    }


def given_gait_option_names(args: argparse.Namespace) -> list[str]:
    """The one-leg gait options given on the command line (``--period``, not the phases it set).

    Args:
        args: Parsed arguments of :func:`add_gait_options` (one leg, ``with_defaults=False``).
    """
    by_period = "--period" in getattr(args, "phase_options", ())
    return [
        f"--{name}"
        for name in [*GAIT_OPTIONS, "period"]
        if getattr(args, name) is not None and not (by_period and name in ("swing", "stance"))
    ]


def gait_spec(args: argparse.Namespace, params: LegParameters) -> GaitSpec:
    """The GaitSpec of one leg's gait options: the command's default gait for those not given.

    Args:
        args: Parsed arguments of :func:`add_gait_options` (one leg).
        params: Leg parameters; their nominal height [m] is the default ``--height``.

    Raises:
        GaitError: A value outside its limit (named).
    """
    row = GAIT_DEFAULTS[args.default_gait]
    fields = {
        "direction": row.direction,
        "step_m": row.step,
        "lift_m": row.lift,
        "swing_s": row.swing,
        "stance_s": row.stance,
        "load_n": row.load,
        "height_m": params.nominal_height,
        **given_gait_options(args),
    }
    return GaitSpec(**fields)


def trot_spec(args: argparse.Namespace, params: LegParameters) -> TrotSpec:
    """The TrotSpec of a trot's gait options (``--height``: the parameters' nominal height).

    A command without ``--load`` (the MuJoCo robot's trot) gets the spec's default load, which
    nothing of such a command reads: the robot's weight bears on its feet.

    Args:
        args: Parsed arguments of :func:`add_gait_options` (a trot).
        params: Leg parameters; their nominal height [m] is the default ``--height``.

    Raises:
        TrotError: A value outside its limit (named).
    """
    height = getattr(args, "height", None)
    load = getattr(args, "load", None)
    return TrotSpec(
        args.direction,
        args.step,
        args.lift,
        args.period,
        STANCE_LOAD_N if load is None else load,
        params.nominal_height if height is None else height,
    )


# ------------------------------------------------------------------------------ output
def add_out_option(parser: Parser, default: str | None, what: str) -> None:
    """Add ``--out DIR``: an output folder (created), relative to the current directory.

    Args:
        parser: An ``argparse`` parser or argument group.
        default: Default folder (``None``: required).
        what: What goes into it.
    """
    if default is None:
        parser.add_argument(
            "--out", type=Path, required=True, metavar="DIR", help=f"output folder: {what}"
        )
    else:
        parser.add_argument(
            "--out",
            type=Path,
            default=Path(default),
            metavar="DIR",
            help=f"output folder: {what} (default {default})",
        )


def add_csv_option(parser: Parser, help_text: str) -> None:
    """Add ``--csv PATH``.

    Args:
        parser: An ``argparse`` parser or argument group.
        help_text: What the file holds.
    """
    parser.add_argument("--csv", type=file_path, default=None, metavar="PATH", help=help_text)


def add_html_option(parser: Parser, required: bool = False) -> None:
    """Add ``--html PATH``: the self-contained page of a recording.

    Args:
        parser: An ``argparse`` parser or argument group.
        required: Whether the page is the command's only output.
    """
    parser.add_argument(
        "--html",
        type=file_path,
        default=None,
        required=required,
        metavar="PATH",
        help="write the self-contained page here",
    )


def add_png_option(parser: Parser) -> None:
    """Add ``--png PATH``: write the figure here.

    Args:
        parser: An ``argparse`` parser or argument group.
    """
    parser.add_argument(
        "--png",
        type=figure_path,
        default=None,
        metavar="PATH",
        help="write the figure here (.png, .pdf or .svg)",
    )


def add_json_option(parser: Parser) -> None:
    """Add ``--json``: print one JSON object instead of text.

    Args:
        parser: An ``argparse`` parser or argument group.
    """
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def add_quiet_option(parser: Parser) -> None:
    """Add ``--quiet``: no progress bar (one is drawn on stderr only when it is a terminal).

    The name ``design`` gave it; :func:`show_progress` reads it (``args.quiet``).

    Args:
        parser: An ``argparse`` parser or argument group.
    """
    parser.add_argument("--quiet", action="store_true", help="no progress bar on stderr")


def show_progress(args: argparse.Namespace) -> bool:
    """Whether the command draws its progress bar: no ``--quiet`` and stderr is a terminal.

    Args:
        args: Parsed arguments of a command with :func:`add_quiet_option`.
    """
    from .._util.progress import is_terminal

    return not getattr(args, "quiet", False) and is_terminal()


def add_actuation_option(parser: Parser) -> None:
    """Add ``--actuation {ideal,hydraulic}``: how the cylinders produce their forces.

    Args:
        parser: An ``argparse`` parser or argument group.
    """
    parser.add_argument(
        "--actuation",
        choices=("ideal", "hydraulic"),
        default="ideal",
        help="ideal: the cylinders give the forces asked of them; hydraulic: through each "
        "cylinder's force loop, servo valve and compressible oil from the parameter file's "
        "hydraulics section (default %(default)s)",
    )
