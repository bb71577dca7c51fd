"""Record one leg's gait cycle, off-screen, into one self-contained HTML page (--html).

The Pinocchio model drawn with meshcat; the page plays the cycle in a loop. Optionally the scene
is served live from a meshcat server on 127.0.0.1 (--live): its page opens with the title, caption
and camera of the HTML page.

The motion is the gait of leg-pin gait (same options and defaults: the paper's validation case)
or a gait CSV written by it (--csv). Frames are sampled at --fps over one cycle (both ends
included, so the loop is seamless); every frame is an exact closed-loop configuration of the foot
point. --instants is the number of gait instants of the drawn foot path and of
the workspace check (default 2001, as leg-pin gait). --params: your own leg, built in memory.
Prints the page size and the time taken to record and to write it.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

import numpy as np

from ..errors import LegPinValueError, ViewerError
from ..model.params import LegParameters
from ..motion.bounds import Bound
from ..motion.gait import (
    MAX_INSTANTS,
    check_workspace,
    foot_trajectory,
    gait_trajectory,
    sample_times,
)
from ..motion.trajectory_csv import read_csv
from ..viewer.limits import MAX_FPS, MAX_FRAMES, MAX_LIVE_SECONDS, frame_count
from . import _options as opt
from ._paths import output_file


def frame_times(t_start_s: float, t_end_s: float, fps: float) -> np.ndarray:
    """Instants every 1/fps from ``t_start_s``, plus ``t_end_s`` if it is not on that grid [s].

    Args:
        t_start_s: First instant [s].
        t_end_s: Last instant [s], after the first.
        fps: Frames per second [1/s].

    Returns:
        The instants [s], at most :data:`~leg_pin.viewer.limits.MAX_FRAMES` + 1 of them.

    Raises:
        ViewerError: Bad fps or more frames than the limit (checked before any array is made).
    """
    frame_count(t_end_s - t_start_s, fps)
    count = math.floor((t_end_s - t_start_s) * fps + 1e-9)
    times = t_start_s + np.arange(count + 1) / fps
    if t_end_s - times[-1] > 1e-9:
        times = np.append(times, t_end_s)
    return times


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the gait, input, output, recording and parameter options.

    Args:
        parser: The subcommand's parser.
    """
    gait = opt.add_gait_options(
        parser,
        "view-motion",
        note="; the gait of leg-pin gait, not with --csv",
        with_defaults=False,
    )
    opt.add_instants_option(
        gait, "gait instants of the drawn foot path and of the workspace check", default=None
    )
    opt.add_csv_option(parser, "record the motion of this gait CSV (written by leg-pin gait)")
    opt.add_html_option(parser)
    opt.add_number_option(
        parser,
        "--fps",
        Bound(0.0, MAX_FPS, "1/s", lo_open=True),
        "fps",
        "recorded frames per second",
        default=50.0,
        help_tail=f"(at most {MAX_FRAMES} frames over the cycle; default %(default)g)",
    )
    parser.add_argument(
        "--live", action="store_true", help="serve the scene from a meshcat server on 127.0.0.1"
    )
    opt.add_number_option(
        parser,
        "--live-seconds",
        Bound(0.0, MAX_LIVE_SECONDS, "s"),
        "seconds",
        "with --live: stop the server after this many seconds",
        help_tail="(default: Ctrl-C)",
    )
    opt.add_params_option(parser)


def _gait_motion(args: argparse.Namespace, params: LegParameters) -> tuple[dict, str]:
    spec = opt.gait_spec(args, params)
    instants = opt.DEFAULT_INSTANTS if args.instants is None else args.instants
    path = gait_trajectory(spec, instants)
    check_workspace(path, params)
    frames = foot_trajectory(spec, sample_times(spec, frame_count(spec.period_s, args.fps)))
    check_workspace(frames, params)
    caption = (
        f"hybrid leg, {spec.direction} gait: step {spec.step_m:g} m, lift {spec.lift_m:g} m, "
        f"swing {spec.swing_s:g} s, "
        f"stance {spec.stance_s:g} s, load {spec.load_n:g} N, height {spec.height_m:g} m"
    )
    motion = {
        "times_s": frames.t,
        "foot_m": frames.p,
        "ground_force_n": frames.f_ground,
        "foot_path_m": path.p,
        "ground_z_m": -spec.height_m,
    }
    return motion, caption


def _csv_motion(args: argparse.Namespace) -> tuple[dict, str]:
    table = read_csv(args.csv)
    if not 2 <= len(table) <= MAX_INSTANTS:
        raise ViewerError(
            f"{args.csv}: a motion needs 2 to {MAX_INSTANTS} samples (as leg-pin gait writes), "
            f"the file has {len(table)}"
        )
    times = frame_times(float(table.t[0]), float(table.t[-1]), args.fps)
    foot = np.column_stack([np.interp(times, table.t, table.p[:, j]) for j in range(3)])
    force = np.column_stack([np.interp(times, table.t, table.f_ground[:, j]) for j in range(3)])
    stance = np.linalg.norm(table.f_ground, axis=1) > 0.0
    ground_z = float(np.median(table.p[stance, 2])) if stance.any() else float(table.p[:, 2].min())
    caption = (
        f"hybrid leg, gait CSV {args.csv.name}: {len(table)} samples "
        f"over {table.t[-1] - table.t[0]:g} s"
    )
    motion = {
        "times_s": times,
        "foot_m": foot,
        "ground_force_n": force,
        "foot_path_m": table.p,
        "ground_z_m": ground_z,
    }
    return motion, caption


def _serve(recording: Any, seconds: float | None) -> None:
    """Serve ``recording`` live until Ctrl-C, SIGTERM or ``seconds`` elapse.

    The server is always stopped.

    SIGTERM unwinds through the ``with`` block like Ctrl-C (the command line's handler,
    :mod:`leg_pin.cli._signals`), so the server is stopped either way.
    """
    from ..viewer.live import LiveServer

    started = False
    try:
        with LiveServer() as server:
            started = True
            server.show(recording)
            until = "Ctrl-C to stop" if seconds is None else f"stopping after {seconds:g} s"
            print(
                f"live: {server.web_url} (meshcat server pid {server.pid}, 127.0.0.1 only); "
                f"{until}",
                flush=True,
            )
            if seconds is None:
                while True:
                    time.sleep(3600.0)
            time.sleep(seconds)
    except KeyboardInterrupt:
        pass
    finally:
        if started:  # the with block has stopped it
            print("live: server stopped", flush=True)


def run(args: argparse.Namespace) -> int:
    """Record the motion; write the page and/or serve it live.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.

    Raises:
        LegPinValueError: Nothing to do, --csv with gait options, a bad --fps or --live-seconds.
    """
    from ..viewer.recording import record_foot_motion

    if args.html is None and not args.live:
        raise LegPinValueError("nothing to do: give --html PATH and/or --live")
    if args.csv is not None:
        clash = opt.given_gait_option_names(args)
        if args.instants is not None:
            clash.append("--instants")
        if clash:
            raise LegPinValueError(f"--csv replaces the gait options; drop {', '.join(clash)}")
    if args.live_seconds is not None and not args.live:
        raise LegPinValueError("--live-seconds needs --live")
    if args.html is not None:
        output_file(args.html, "--html", opt.input_files(args, csv=args.csv))
    params = opt.leg_parameters(args)
    motion, caption = _csv_motion(args) if args.csv is not None else _gait_motion(args, params)
    leg = opt.closed_loop_leg(args, params)
    start = time.perf_counter()
    frames = len(motion["times_s"])
    duration = motion["times_s"][-1] - motion["times_s"][0]
    caption += (
        f"\n{frames} frames at {args.fps:g} fps over {duration:g} s, looping; "
        "hip frame axes X red, Y green, Z blue"
    )
    title = f"leg_pin: {caption.splitlines()[0]}"
    recording = record_foot_motion(leg, params=params, title=title, caption=caption, **motion)
    recorded = time.perf_counter()
    summary = (
        f"recorded {recording.frame_count} frames ({len(recording.moving_bodies)} moving bodies) "
        f"in {recorded - start:.3f} s"
    )
    if args.html is not None:
        recording.write_html(args.html)
        written = time.perf_counter()
        size = args.html.stat().st_size
        summary += (
            f"; page of {size / 1e6:.2f} MB written in {written - recorded:.3f} s; "
            f"record + write {written - start:.3f} s\nwrote {args.html}"
        )
    print(summary, flush=True)
    if args.live:
        _serve(recording, args.live_seconds)
    return 0
