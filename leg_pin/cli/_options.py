"""The option groups of the ``leg-pin`` subcommands, each defined once.

Defaults are per command where they differ.

* parameters: ``--params PATH`` (every subcommand);
* model: ``--model`` (choices: the dynamics registry's models);
* gait: ``--direction --step --lift --swing --stance --load --height`` (one leg's gait cycle);
* trot: ``--direction --step --lift --period --load --height`` (the four-leg trot; ``walk`` takes
  the group with its own defaults and without ``--load`` and ``--height``);
* counts: ``--instants`` (equally spaced instants per gait period), ``--nodes`` (quadrature nodes
  per period);
* output: ``--out DIR``, ``--csv PATH``, ``--html PATH``, ``--png PATH``, ``--json``;
* progress: ``--quiet`` (no progress bar; a bar is drawn on stderr only when it is a terminal).

The value parsers (:mod:`leg_pin.cli._values`) and what the input options load
(:mod:`leg_pin.cli._inputs`) are re-exported here, so a command reads ``opt.number``,
``opt.leg_parameters``.

``--height`` defaults to the parameter file's nominal stance height in both the gait and the trot.
This module stays light (no Pinocchio): ``leg-pin --help`` imports it.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..dynamics.registry import available_models
from ..motion.gait import DIRECTIONS, GAIT_BOUNDS, MAX_INSTANTS, GaitSpec
from ..motion.quadrature import DEFAULT_NODES, MAX_NODES
from ..motion.trot import PERIOD_S, STANCE_LOAD_N, TROT_BOUNDS, TrotSpec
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

#: Gait option -> GaitSpec field.
GAIT_OPTIONS = {
    "direction": "direction",
    "step": "step_m",
    "lift": "lift_m",
    "swing": "swing_s",
    "stance": "stance_s",
    "load": "load_n",
    "height": "height_m",
}
#: Equally spaced instants per gait period when --instants is not given.
DEFAULT_INSTANTS = 2001
#: The trot every trot subcommand (energy, quadruped, view-quadruped) runs by default: straight,
#: the paper's Fig. 6b step lambda = 0.6 m, lift H = 0.10 m, period 1 s, 1200 N per stance leg.
TROT_DEFAULTS = {
    "direction": "straight",
    "step": 0.6,
    "lift": 0.10,
    "period": PERIOD_S,
    "load": STANCE_LOAD_N,
}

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
def add_gait_options(parser: Parser, with_defaults: bool = True) -> None:
    """Add ``--direction --step --lift --swing --stance --load --height`` (one leg's gait cycle).

    Args:
        parser: An ``argparse`` parser or argument group.
        with_defaults: Store the paper's validation case as defaults; otherwise leave unset options
            at ``None`` (for commands where the gait options exclude another input).
    """
    d = GaitSpec()

    def default(value: Any) -> Any:
        return value if with_defaults else None

    parser.add_argument(
        "--direction",
        choices=sorted(DIRECTIONS),
        default=default(d.direction),
        help=f"straight: step along X; lateral: along Y (default {d.direction})",
    )
    for option, help_text in (
        ("step", "step length lambda [m]"),
        ("lift", "lift height H [m]"),
        ("swing", "swing duration T0 [s]"),
        ("stance", "stance duration [s]"),
        ("load", "vertical ground force on the foot in stance [N]"),
    ):
        field = GAIT_OPTIONS[option]
        bound = GAIT_BOUNDS[field][1]
        parser.add_argument(
            f"--{option}",
            type=number(bound, field),
            default=default(getattr(d, field)),
            help=f"{help_text}, in {bound_range(bound)} (default {getattr(d, field):g})",
        )
    _add_height(parser)


def _add_height(parser: Parser) -> None:
    bound = GAIT_BOUNDS["height_m"][1]
    parser.add_argument(
        "--height",
        type=number(bound, "height_m"),
        default=None,
        help="nominal stance height: path centred on (0, 0, -height) [m], "
        f"in {bound_range(bound)} (default: the "
        "parameter file's nominal_height_m)",
    )


def given_gait_options(args: argparse.Namespace) -> dict[str, Any]:
    """GaitSpec fields of the gait options that were given (not ``None``).

    Args:
        args: Parsed arguments of :func:`add_gait_options`.
    """
    return {
        field: getattr(args, opt)
        for opt, field in GAIT_OPTIONS.items()
        if getattr(args, opt) is not None
    }


def gait_spec(args: argparse.Namespace, params: LegParameters) -> GaitSpec:
    """The GaitSpec of the given options (validation case for the others, the parameters' height).

    Args:
        args: Parsed arguments of :func:`add_gait_options`.
        params: Leg parameters; their nominal height [m] is the default ``--height``.

    Raises:
        GaitError: A value outside its limit (named).
    """
    fields = {"height_m": params.nominal_height, **given_gait_options(args)}
    return GaitSpec(**fields)


# ------------------------------------------------------------------------------ trot
def add_trot_options(
    parser: Parser,
    defaults: dict[str, Any] | None = None,
    *,
    load: bool = True,
    height: bool = True,
) -> None:
    """Add ``--direction --step --lift --period [--load] [--height]`` (the four-leg trot).

    Args:
        parser: An ``argparse`` parser or argument group.
        defaults: Option -> default (``direction``, ``step`` [m], ``lift`` [m], ``period`` [s],
            ``load`` [N]); missing ones are :data:`TROT_DEFAULTS`' (the paper's Fig. 6b trot).
        load: Offer ``--load`` (the vertical ground force per stance leg [N]).
        height: Offer ``--height`` (default: the parameter file's nominal stance height [m]).
    """
    d = {**TROT_DEFAULTS, **(defaults or {})}
    parser.add_argument(
        "--direction",
        choices=sorted(DIRECTIONS),
        default=d["direction"],
        help="straight: step along X; lateral: along Y (default %(default)s)",
    )
    for option, field, help_text in (
        ("step", "step_m", "step length lambda [m]"),
        ("lift", "lift_m", "lift height H [m]"),
        ("period", "period_s", "trot period T, swing T/2 + stance T/2 [s]"),
        ("load", "load_n", "vertical ground force per stance leg [N]"),
    ):
        if option == "load" and not load:
            continue
        bound = TROT_BOUNDS[field][1]
        parser.add_argument(
            f"--{option}",
            type=number(bound, field),
            default=d[option],
            help=f"{help_text}, in {bound_range(bound)} (default {d[option]:g})",
        )
    if height:
        _add_height(parser)


def trot_spec(args: argparse.Namespace, params: LegParameters) -> TrotSpec:
    """The TrotSpec of the trot options (``--height`` defaulting to the parameters' nominal height).

    Args:
        args: Parsed arguments of :func:`add_trot_options`.
        params: Leg parameters; their nominal height [m] is the default ``--height``.

    Raises:
        TrotError: A value outside its limit (named).
    """
    height = params.nominal_height if args.height is None else args.height
    return TrotSpec(args.direction, args.step, args.lift, args.period, args.load, height)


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
