"""The quadruped walks in MuJoCo under the trot controller (force control, servos off).

A start-up (standing, then the speed ramped up) and ``--duration`` seconds of trot measured against
the targets: mean speed against the commanded 2 lambda / T, attitude, trunk height, stance-foot
slip, cylinder forces; a ``--push`` sideways on the trunk; the peak forces and the energy index beside
the quasi-static whole-robot inverse dynamics of the same trot. The gait is checked (its limits and
its planned foot paths inside the legs' workspace) before anything is simulated. Exit 0 when the
walk met its targets, 1 when it fell or missed one (the report says which, and a ``--csv`` holds
every sample up to a fall), 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import math

from ..motion._bounds import Bound
from . import _options as opt
from ._paths import check_outputs, file_path

#: Defaults of the walk: straight, step 0.3 m (0.6 m/s), lift 0.15 m, period 1 s, 10 s measured.
WALK_DEFAULTS = {"direction": "straight", "step": 0.3, "lift": 0.15, "period": 1.0, "duration": 10.0}


def parse_push(text: str) -> tuple[float, float, float]:
    """An argparse ``type``: ``N,S,T`` = force [N], duration [s], start [s] (three finite numbers, S and T >= 0).

    Args:
        text: The option's value.
    """
    parts = text.split(",")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"{text!r} is not N,S,T (three finite numbers: newtons, seconds, seconds)")
    force, duration, start = values
    if duration < 0 or start < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: the push's duration S and start T must be >= 0 s")
    return force, duration, start


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the gait, walk and output options.

    Args:
        parser: The subcommand's parser.
    """
    from ..analysis.walk.simulate import MAX_DURATION_S

    d = WALK_DEFAULTS
    opt.add_trot_options(parser, d, load=False, height=False)
    parser.add_argument(
        "--duration",
        type=opt.number(Bound(0.0, MAX_DURATION_S, "s", lo_open=True), "duration_s"),
        default=d["duration"],
        help=f"measured walk after the start-up, (0, {MAX_DURATION_S:g}] s (default %(default)g)",
    )
    parser.add_argument(
        "--push",
        type=parse_push,
        default=None,
        metavar="N,S,T",
        help="a push of N newtons sideways (+Y) on the trunk for S seconds, T seconds into the walk",
    )
    opt.add_csv_option(parser, "write every recorded sample (trunk, feet, contact forces, cylinders) here")
    opt.add_html_option(parser)
    parser.add_argument(
        "--figure",
        type=file_path,
        default=None,
        metavar="PNG",
        help="write the trunk path, attitude and cylinder forces here",
    )
    opt.add_json_option(parser)
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)


def run(args: argparse.Namespace) -> int:
    """Check the inputs, walk, report.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 when the walk met every target, 1 when it fell or missed one.
    """
    from ..analysis.walk.report import report_summary, report_text, walk_report, write_csv, write_figure
    from ..analysis.walk.simulate import Push, WalkSpec, simulate_walk
    from ..motion.trot import TrotSpec
    from ._finite import require_finite

    params = opt.quadruped_parameters(args, opt.leg_parameters(args))
    check_outputs({"--csv": args.csv, "--html": args.html, "--figure": args.figure}, opt.input_files(args))
    trot = TrotSpec(args.direction, args.step, args.lift, args.period, height_m=params.leg.nominal_height)
    push = None if args.push is None else Push(*args.push)
    spec = WalkSpec(trot, args.duration, push)
    check_gait(spec, params)
    result = simulate_walk(spec, params)
    report = walk_report(result, params)
    summary = report_summary(report)
    require_finite(
        summary,
        "walk summary",
        undefined=("recovered_speed_m_s", "eta", "max_roll_deg", "max_pitch_deg", "height_error_m"),
    )
    print(json.dumps(summary, indent=2) if args.json else report_text(report))
    if args.csv is not None:
        write_csv(result, args.csv)
    if args.figure is not None:
        write_figure(report, args.figure)
    if args.html is not None:
        from ..viewer.trot import write_mujoco_trot_page

        write_mujoco_trot_page(report.as_trot_result(), args.html)
    return 0 if report.metrics.met else 1


def check_gait(spec, params) -> None:
    """Refuse a trot whose planned foot paths leave a leg's workspace (before simulating).

    Args:
        spec: The walk.
        params: Quadruped parameters.

    Raises:
        WorkspaceError: A planned foot path outside its leg's workspace (``leg-pin quadruped``'s check).
    """
    import numpy as np

    from ..quadruped.trot import trot_motion

    trot_motion(spec.trot, np.linspace(0.0, spec.trot.period_s, 201), params, trunk="moving")
