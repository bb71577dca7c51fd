"""The quadruped walks in MuJoCo under the trot controller (force control, servos off).

A start-up (standing, then the speed ramped up) and ``--duration`` seconds of trot measured against
the targets: mean speed against the commanded 2 lambda / T (or each change of a ``--command``),
attitude (relative to the local ground on a ``--terrain``), trunk height, stance-foot slip,
cylinder forces; a ``--push`` on the trunk; the peak forces and the energy index beside the
quasi-static whole-robot inverse dynamics of the same trot. The controller reads the robot's
sensors through its state estimator (``--state perfect``: MuJoCo's exact state); ``--payload``,
``--com-offset``, ``--friction`` and ``--wrench`` make the walked robot differ from the modelled
one. The gait is checked (its
limits and its planned foot paths inside the legs' workspace) and a ``--push`` whose recovery the
walk could not measure is refused, before anything is simulated. ``--model`` picks the MuJoCo
quadruped: ``precise`` (``mjcf/quadruped.xml``, 5e-5 s step, the default), ``fast``
(``quadruped_fast.xml``, 1 ms: faster than real time) or ``learning`` (``quadruped_learning.xml``,
2 ms, control at 500 Hz); docs/fast-model.md says what they change and what that costs. Exit 0
when the walk met its targets, 1 when it fell (at whatever instant, start-up included) or missed
one or could not measure one (the report says which, "not measured" where the record cannot give a
figure, and a ``--csv`` holds every sample up to a fall), 2 on bad input.

On a terminal a progress bar on stderr counts the simulated seconds (start-up included; none with
``--quiet``). Ctrl-C during the walk writes the ``--csv`` (its first line says where the walk was
stopped) and the ``--figure`` of the walk up to then, no ``--html`` page (a page shows a whole
walk), prints one line on stderr and exits 130 (SIGTERM: 143). Each file written is named on
stdout, ``wrote PATH`` (with ``--json`` stdout is the JSON alone).

``--viewer`` shows the walk in MuJoCo's interactive viewer as it runs (a copy of the model and its
state, synced at every control step: the results are the same, bit for bit, only the wall time
grows), held back to real time when the simulation runs faster (the fast and learning models); the
camera follows the trunk. Without a display (Linux: neither DISPLAY nor WAYLAND_DISPLAY set) or
where no window opens it exits 2, one line on stderr, before anything is simulated. Closing the
window stops the walk as Ctrl-C does (the files of the walk up to then, exit 130, ``leg-pin walk:
viewer closed at t = ...``); the window closes when the walk ends.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

from ..motion.bounds import Bound
from . import _options as opt
from ._paths import check_outputs, figure_path
from ._values import finite_numbers

if TYPE_CHECKING:
    from pathlib import Path

    from ..control.command import VelocityCommand
    from ..model.quadruped_description import QuadrupedParameters
    from ..sim.experiment import ModelChange, Wrench, WrenchSchedule
    from ..sim.terrain import Terrain
    from ..sim.walk import Push, WalkInterrupted, WalkResult, WalkSpec

#: Defaults of the walk: its trot (:data:`~leg_pin.cli._options.GAIT_DEFAULTS`' ``walk`` row:
#: straight, step 0.3 m (0.6 m/s), lift 0.15 m, period 1 s), 10 s measured.
WALK_DEFAULTS = {
    "direction": opt.GAIT_DEFAULTS["walk"].direction,
    "step": opt.GAIT_DEFAULTS["walk"].step,
    "lift": opt.GAIT_DEFAULTS["walk"].lift,
    "period": opt.GAIT_DEFAULTS["walk"].period,
    "duration": 10.0,
}


def parse_push(text: str) -> tuple[float, ...]:
    """An argparse ``type``: ``F,S,T[,DEG]`` = force [N], duration [s], start [s], direction [deg].

    Three or four finite numbers, S and T >= 0, |DEG| <= 360 (0 forward, 90 left, the default).

    Args:
        text: The option's value.
    """
    values = finite_numbers(text)
    if len(values) not in (3, 4):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not F,S,T[,DEG] (three or four finite numbers: newtons, seconds, "
            "seconds, degrees)"
        )
    force, duration, start = values[:3]
    if duration < 0 or start < 0:
        raise argparse.ArgumentTypeError(
            f"{text!r}: the push's duration S and start T must be >= 0 s"
        )
    if len(values) == 4 and abs(values[3]) > 360.0:
        raise argparse.ArgumentTypeError(
            f"{text!r}: the push's direction DEG = {values[3]:g} deg is beyond +-360 deg"
        )
    return values


def parse_terrain_option(text: str) -> Terrain:
    """An argparse ``type``: a ``--terrain`` spec (:func:`~leg_pin.sim.terrain.parse_terrain`)."""
    from ..errors import LegPinValueError
    from ..sim.terrain import parse_terrain

    try:
        return parse_terrain(text)
    except LegPinValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def parse_command_option(text: str) -> VelocityCommand:
    """An argparse ``type``: a ``--command`` (:func:`~leg_pin.control.command.parse_command`).

    Within the walk's command limits (:data:`~leg_pin.sim.walk.COMMAND_LIMITS`).
    """
    from ..control.command import parse_command
    from ..errors import LegPinValueError
    from ..sim.walk import COMMAND_LIMITS

    try:
        return parse_command(text, **COMMAND_LIMITS)
    except LegPinValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _numbers(text: str, count: int, what: str) -> tuple[float, ...]:
    """``count`` finite comma-separated numbers, or an argparse error naming ``what``."""
    values = finite_numbers(text)
    if len(values) != count:
        raise argparse.ArgumentTypeError(f"{text!r} is not {what}")
    return values


def parse_payload(text: str) -> tuple[float, tuple[float, ...]]:
    """An argparse ``type``: ``KG[@X,Y,Z]``, a payload [kg] at a trunk-frame point [m]."""
    mass, _, point = text.partition("@")
    (kg,) = _numbers(mass, 1, "KG[@X,Y,Z] (kilograms, a point in metres)")
    where = _numbers(point, 3, "KG[@X,Y,Z] (kilograms, a point in metres)") if point else (0.0,) * 3
    return kg, where


def parse_point(text: str) -> tuple[float, ...]:
    """An argparse ``type``: ``X,Y,Z`` [m]."""
    return _numbers(text, 3, "X,Y,Z (three finite numbers of metres)")


def parse_wrench_option(text: str) -> Wrench:
    """An argparse ``type``: ``--wrench`` (:func:`~leg_pin.sim.experiment.parse_wrench`)."""
    from ..errors import LegPinValueError
    from ..sim.experiment import parse_wrench

    try:
        return parse_wrench(text)
    except LegPinValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _add_experiment_arguments(parser: argparse.ArgumentParser) -> None:
    """The sensing option and what the walked robot differs in from the modelled one."""
    from ..sim.walk import STATES

    parser.add_argument(
        "--state",
        choices=STATES,
        default="estimated",
        help="what the controller reads: estimated (the robot's IMU, cylinder and touch sensors "
        "with noise, 1 ms late, through its state estimator; docs/estimation.md) or perfect "
        "(MuJoCo's exact state) (default %(default)s)",
    )
    parser.add_argument(
        "--payload",
        type=parse_payload,
        default=None,
        metavar="KG[@X,Y,Z]",
        help="an unmodelled payload of KG kilograms fixed to the trunk at X,Y,Z m (trunk frame; "
        "default its centre)",
    )
    parser.add_argument(
        "--com-offset",
        type=parse_point,
        default=None,
        metavar="X,Y,Z",
        help="the trunk's centre of mass moved by X,Y,Z m (trunk frame), unknown to the controller",
    )
    parser.add_argument(
        "--friction",
        type=float,
        default=None,
        metavar="NUMBER",
        help="the ground's friction coefficient (default 1)",
    )
    parser.add_argument(
        "--wrench",
        type=parse_wrench_option,
        action="append",
        default=None,
        metavar="T,S,FX,FY,FZ[,PX,PY,PZ]",
        help="an external force on the trunk: from T s into the measured walk for S s, FX,FY,FZ N "
        "(world), at PX,PY,PZ m (trunk frame; default its origin); repeat for more",
    )


def _experiment(args: argparse.Namespace) -> tuple[ModelChange, WrenchSchedule]:
    """The ``--payload``, ``--com-offset``, ``--friction`` and ``--wrench`` options as objects.

    Raises:
        LegPinValueError: A value beyond its limit (the library's message).
    """
    from ..sim.experiment import ModelChange, WrenchSchedule

    kg, where = args.payload if args.payload is not None else (0.0, (0.0, 0.0, 0.0))
    change = ModelChange(
        payload_kg=kg,
        payload_position_m=where,
        com_offset_m=args.com_offset or (0.0, 0.0, 0.0),
        friction=args.friction,
    )
    return change, WrenchSchedule(tuple(args.wrench or ()))


def _add_viewer_argument(parser: argparse.ArgumentParser) -> None:
    """``--viewer``: MuJoCo's interactive viewer on the running walk (:mod:`._viewer`)."""
    parser.add_argument(
        "--viewer",
        action="store_true",
        help="show the walk in MuJoCo's interactive viewer as it runs, held back to real time "
        "when it runs faster; closing the window stops the walk as Ctrl-C does (needs a display; "
        "the results are the same)",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the gait, walk and output options.

    Args:
        parser: The subcommand's parser.
    """
    from ..model.mjcf_settings import MODELS
    from ..sim.walk import MAX_DURATION_S, PUSH_RECOVERY_S

    opt.add_gait_options(parser, "walk")
    opt.add_number_option(
        parser,
        "--duration",
        Bound(0.0, MAX_DURATION_S, "s", lo_open=True),
        "duration_s",
        "measured walk after the start-up [s]",
        default=WALK_DEFAULTS["duration"],
        help_tail="(default %(default)g)",
    )
    parser.add_argument(
        "--push",
        type=parse_push,
        default=None,
        metavar="F,S,T[,DEG]",
        help="a push of F newtons on the trunk for S seconds, T seconds into the measured walk, "
        "horizontal at DEG degrees from the trunk's heading (0 forward, 90 left: the default); "
        f"its recovery is the speed over the period ending {PUSH_RECOVERY_S:g} s "
        "after the push, so "
        f"T + S + {PUSH_RECOVERY_S:g} <= --duration and T + S + {PUSH_RECOVERY_S:g} >= --period",
    )
    parser.add_argument(
        "--terrain",
        type=parse_terrain_option,
        default=None,
        metavar="SPEC",
        help="the ground: flat (default), ramp:DEG[@X] (rising DEG deg along the walking "
        "direction from X m ahead, default 1; negative descends), cross:DEG (tilted DEG deg "
        "about the walking direction), step:H[@X] (a kerb of H m at X m; negative: down), "
        "tiles:H[:SEED] (0.25 m tiles of random height 0..H m from 1 m ahead); docs/terrain.md",
    )
    parser.add_argument(
        "--command",
        type=parse_command_option,
        default=None,
        dest="velocity_command",  # "command" names the subcommand
        metavar="T:VX:VY:WZ;...",
        help="a velocity command instead of the trot's 2 lambda / T: from T s into the measured "
        "walk, VX forward and VY left [m/s] in the trunk's heading frame, WZ the yaw rate "
        "[rad/s] (the first T is 0; the start-up brings the robot to it); the step follows the "
        "speed",
    )
    opt.add_csv_option(
        parser, "write every recorded sample (trunk, feet, contact forces, cylinders) here"
    )
    opt.add_html_option(parser)
    parser.add_argument(
        "--figure",
        type=figure_path,
        default=None,
        metavar="PATH",
        help="write the trunk path, attitude and cylinder forces here (.png, .pdf or .svg)",
    )
    opt.add_actuation_option(parser)
    parser.add_argument(
        "--model",
        choices=tuple(MODELS),
        default="precise",
        help="the MuJoCo quadruped walked on: precise (quadruped.xml, step 5e-5 s), fast "
        "(quadruped_fast.xml, 1 ms) or learning (quadruped_learning.xml, 2 ms, control at "
        "500 Hz); hydraulic actuation needs the precise one (default %(default)s)",
    )
    _add_experiment_arguments(parser)
    _add_viewer_argument(parser)
    opt.add_json_option(parser)
    opt.add_quiet_option(parser)
    opt.add_params_option(parser)
    opt.add_quadruped_params_option(parser)


def run(args: argparse.Namespace) -> int:
    """Check the inputs, walk, report.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0 when the walk met every target, 1 when it fell, missed one or could not measure one;
        130 (143) when Ctrl-C (SIGTERM) stopped it, the files written with the walk up to then.
    """
    from ..analysis.walk.report import (
        report_summary,
        report_text,
        walk_report,
        write_figure,
        write_walk_csv,
    )
    from ..sim.terrain import Terrain
    from ..sim.walk import Push, WalkInterrupted, WalkSpec
    from ._finite import require_finite

    if args.viewer:  # before anything else: no display, no walk
        from ._viewer import check_display, check_window

        check_display()
        check_window()
    params = opt.quadruped_parameters(args, opt.leg_parameters(args))
    check_outputs(
        {"--csv": args.csv, "--html": args.html, "--figure": args.figure}, opt.input_files(args)
    )
    trot = opt.trot_spec(args, params.leg)
    push = None if args.push is None else Push(*args.push)
    if push is not None:
        check_push(push, args.period, args.duration)
    change, wrenches = _experiment(args)
    spec = WalkSpec(
        trot,
        args.duration,
        push,
        actuation=args.actuation,
        model=args.model,
        terrain=args.terrain or Terrain(),
        command=args.velocity_command,
        state=args.state,
        change=change,
        wrenches=wrenches,
    )
    try:
        # checks the gait first
        result = _simulate(spec, params, opt.show_progress(args), args.viewer)
    except WalkInterrupted as stop:
        return _write_interrupted(stop, args)
    report = walk_report(result)
    summary = report_summary(report)
    require_finite(
        summary, "walk summary"
    )  # a figure the walk could not measure is None, never NaN
    print(json.dumps(summary, indent=2) if args.json else report_text(report))
    written: list[Path] = []
    if args.csv is not None:
        written.append(write_walk_csv(result, args.csv))
    if args.figure is not None:
        written.append(write_figure(report, args.figure))
    if args.html is not None:
        from ..viewer.walk import write_walk_page

        written.append(write_walk_page(report, args.html, opt.quadruped_robot(args, params.leg)))
    _say_written(written, args.json)
    return 0 if report.metrics.met else 1


def _simulate(
    spec: WalkSpec, params: QuadrupedParameters, show: bool, viewer: bool = False
) -> WalkResult:
    """The walk, under a progress bar of simulated seconds when ``show``, in a viewer if asked.

    Raises:
        WalkInterrupted: Ctrl-C, a signal or the viewer's window closed stopped it (the walk up to
            then).
    """
    from .._util.progress import progress_bar, seconds_reporter
    from ..sim.walk import START_S, simulate_walk

    live = None
    if viewer:
        from ._viewer import LiveViewer

        live = LiveViewer()
    total = START_S + spec.duration_s
    try:
        with progress_bar(total, "s", "walk", show=show, seconds=True) as bar:
            progress = seconds_reporter(bar) if show else None
            return simulate_walk(spec, params, progress=progress, keep_partial=True, step_hook=live)
    finally:
        if live is not None:
            live.close()


def _say_written(paths: list[Path], json_output: bool) -> None:
    """One ``wrote PATH`` line per file on stdout (none under ``--json``: the JSON is stdout)."""
    if not json_output:
        for path in paths:
            print(f"wrote {path}")


def _write_interrupted(stop: WalkInterrupted, args: argparse.Namespace) -> int:
    """Write the ``--csv`` and ``--figure`` of the walk up to the interruption; 128 + the signal.

    The viewer's window closed (``--viewer``) is a stop like Ctrl-C (130), said as such.

    Args:
        stop: The interruption, with the walk up to then.
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        130 (Ctrl-C, or the viewer's window closed) or 128 + the signal's number.
    """
    import signal

    from ..analysis.walk.report import walk_report, write_figure, write_walk_csv
    from ..sim.walk import START_S
    from ._signals import SIGNAL_WORDS, Terminated
    from ._viewer import ViewerClosed

    cause = stop.cause
    if isinstance(cause, KeyboardInterrupt):  # Ctrl-C, or the viewer's window closed
        signum = int(signal.SIGINT)
    elif isinstance(cause, Terminated):
        signum = cause.signum
    else:  # nothing the command line turned a signal into: not a stop this command handles
        raise cause
    closed = isinstance(cause, ViewerClosed)
    by = "Ctrl-C" if signum == signal.SIGINT else signal.Signals(signum).name
    by = "viewer closed" if closed else by
    written: list[Path] = []
    if args.csv is not None:
        written.append(
            write_walk_csv(stop.result, args.csv, interrupted_at_s=stop.at_s, interrupted_by=by)
        )
    if args.figure is not None:  # the figure needs the walk's record only, not its targets
        written.append(write_figure(walk_report(stop.result, quasi_static=False), args.figure))
    _say_written(written, args.json)
    word = "viewer closed" if closed else SIGNAL_WORDS.get(signum, "terminated")
    line = f"leg-pin walk: {word} at t = {stop.at_s:.3f} s of {START_S + args.duration:g} s"
    if written:
        line += ": wrote the walk up to then"
    if args.html is not None:
        line += "; no --html page (a page shows a whole walk)"
    print(line, file=sys.stderr)
    return 128 + signum


def check_push(push: Push, period_s: float, duration_s: float) -> None:
    """Refuse a ``--push`` whose recovery the walk cannot measure (before simulating).

    The recovery is the mean speed over the period T ending PUSH_RECOVERY_S after the push ends;
    that period must lie inside the measured walk (:meth:`~leg_pin.sim.walk.Push.recovery_window_s`,
    the rule :class:`~leg_pin.sim.walk.WalkSpec` enforces too), said here with the options' names.

    Args:
        push: The push.
        period_s: ``--period`` [s].
        duration_s: ``--duration`` [s].

    Raises:
        LegPinValueError: The walk ends before the recovery is measured, or the period begins in the
            start-up.
    """
    from ..errors import LegPinValueError
    from ..sim.walk import PUSH_RECOVERY_S

    first, last = push.recovery_window_s(period_s)
    at = f"--push at {push.start_s:g} s for {push.duration_s:g} s"
    if last > duration_s + 1e-9:
        raise LegPinValueError(
            f"{at} needs --duration >= {last:g} s to measure the recovery "
            f"{PUSH_RECOVERY_S:g} s after it "
            f"(--duration is {duration_s:g} s)"
        )
    if first < -1e-9:
        raise LegPinValueError(
            f"{at}: the recovery is the speed over the period ({period_s:g} s) "
            f"ending {PUSH_RECOVERY_S:g} s after the push, which would begin in the start-up; "
            f"the push must end >= {period_s - PUSH_RECOVERY_S:g} s "
            "into the walk"
        )
