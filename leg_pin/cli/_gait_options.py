"""The gait options shared by the command-line tools that run one leg's gait cycle."""

from __future__ import annotations

import argparse

from ..motion.gait import DIRECTIONS, GaitSpec

#: Command-line option -> GaitSpec field.
GAIT_OPTIONS = {
    "direction": "direction",
    "step": "step_m",
    "lift": "lift_m",
    "swing": "swing_s",
    "stance": "stance_s",
    "load": "load_n",
    "height": "height_m",
}
#: Gait instants over one period when --samples is not given.
DEFAULT_SAMPLES = 2001


def add_gait_options(parser, with_defaults: bool = True) -> None:
    """Add --direction, --step, --lift, --swing, --stance, --load, --height and --samples.

    Args:
        parser: An ``argparse`` parser or argument group.
        with_defaults: Store the paper's validation case as defaults; otherwise leave unset
            options at ``None`` (for tools where the gait options exclude another input).
    """
    d = GaitSpec()

    def default(value):
        return value if with_defaults else None

    parser.add_argument(
        "--direction",
        choices=sorted(DIRECTIONS),
        default=default(d.direction),
        help=f"straight: step along X; lateral: along Y (default {d.direction})",
    )
    parser.add_argument(
        "--step", type=float, default=default(d.step_m), help=f"step length lambda [m] (default {d.step_m:g})"
    )
    parser.add_argument(
        "--lift", type=float, default=default(d.lift_m), help=f"lift height H [m] (default {d.lift_m:g})"
    )
    parser.add_argument(
        "--swing", type=float, default=default(d.swing_s), help=f"swing duration T0 [s] (default {d.swing_s:g})"
    )
    parser.add_argument(
        "--stance", type=float, default=default(d.stance_s), help=f"stance duration [s] (default {d.stance_s:g})"
    )
    parser.add_argument(
        "--load",
        type=float,
        default=default(d.load_n),
        help=f"vertical ground force on the foot in stance [N] (default {d.load_n:g})",
    )
    parser.add_argument(
        "--height",
        type=float,
        default=default(d.height_m),
        help=f"nominal stance height: path centred on (0, 0, -height) [m] (default {d.height_m:g})",
    )
    parser.add_argument(
        "--samples",
        type=int,
        default=default(DEFAULT_SAMPLES),
        help=f"equally spaced instants over one period, both ends included (default {DEFAULT_SAMPLES})",
    )


def given_gait_options(args: argparse.Namespace) -> dict:
    """GaitSpec fields of the gait options that were given (not ``None``)."""
    return {field: getattr(args, opt) for opt, field in GAIT_OPTIONS.items() if getattr(args, opt) is not None}


def gait_spec(args: argparse.Namespace) -> GaitSpec:
    """The GaitSpec of the given options (the validation case for the others); validated."""
    return GaitSpec(**given_gait_options(args))
