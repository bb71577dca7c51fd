"""``scripts/view_motion.py``: record one leg's gait cycle through the Pinocchio model with meshcat,
off-screen, into one self-contained HTML page (--html) that plays it in a loop; optionally serve
it live from a meshcat server on 127.0.0.1 (--live).

The motion is the gait of scripts/gait.py (same options and defaults: the paper's validation
case) or a gait CSV written by it (--csv). Frames are sampled at --fps over one cycle (both ends
included, so the loop is seamless); every frame is an exact closed-loop configuration of the
foot point. --samples is the number of gait instants of the drawn foot path and of the workspace
check (default 2001, as scripts/gait.py). Prints the page size and the time taken to record and
to write it.
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np

from ..errors import LegPinError, ViewerError
from ..model.loader import load_leg
from ..motion.gait import check_workspace, foot_trajectory, gait_trajectory, sample_times
from ..motion.trajectory_csv import read_csv
from ..viewer.live import LiveServer
from ..viewer.recording import Recording, check_output_path, record_foot_motion
from ._gait_options import DEFAULT_SAMPLES, GAIT_OPTIONS, add_gait_options, gait_spec

#: Gait options and the GaitSpec field each sets.


def frame_times(t_start_s: float, t_end_s: float, fps: float) -> np.ndarray:
    """Instants every 1/fps from ``t_start_s``, plus ``t_end_s`` if it is not on that grid [s]."""
    count = math.floor((t_end_s - t_start_s) * fps + 1e-9)
    times = t_start_s + np.arange(count + 1) / fps
    if t_end_s - times[-1] > 1e-9:
        times = np.append(times, t_end_s)
    return times


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    gait = parser.add_argument_group("gait (as scripts/gait.py; not with --csv)")
    add_gait_options(gait, with_defaults=False)
    parser.add_argument("--csv", type=Path, help="record the motion of this gait CSV (written by scripts/gait.py)")
    parser.add_argument("--html", type=Path, help="write the self-contained page here")
    parser.add_argument("--fps", type=float, default=50.0, help="recorded frames per second (default %(default)g)")
    parser.add_argument("--live", action="store_true", help="serve the scene from a meshcat server on 127.0.0.1")
    parser.add_argument(
        "--live-seconds", type=float, help="with --live: stop the server after this many seconds (default: Ctrl-C)"
    )
    return parser


def _gait_motion(args) -> tuple[dict, str]:
    spec = gait_spec(args)
    samples = DEFAULT_SAMPLES if args.samples is None else args.samples
    path = gait_trajectory(spec, samples)
    check_workspace(path)
    frames = foot_trajectory(spec, sample_times(spec, max(2, round(spec.period_s * args.fps) + 1)))
    check_workspace(frames)
    caption = (
        f"hybrid leg, {spec.direction} gait: step {spec.step_m:g} m, lift {spec.lift_m:g} m, swing {spec.swing_s:g} s, "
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


def _csv_motion(args) -> tuple[dict, str]:
    table = read_csv(args.csv)
    if len(table) < 2:
        raise ViewerError(f"{args.csv}: a motion needs at least 2 samples, the file has {len(table)}")
    times = frame_times(float(table.t[0]), float(table.t[-1]), args.fps)
    foot = np.column_stack([np.interp(times, table.t, table.p[:, j]) for j in range(3)])
    force = np.column_stack([np.interp(times, table.t, table.f_ground[:, j]) for j in range(3)])
    stance = np.linalg.norm(table.f_ground, axis=1) > 0.0
    ground_z = float(np.median(table.p[stance, 2])) if stance.any() else float(table.p[:, 2].min())
    caption = f"hybrid leg, gait CSV {args.csv.name}: {len(table)} samples over {table.t[-1] - table.t[0]:g} s"
    motion = {
        "times_s": times,
        "foot_m": foot,
        "ground_force_n": force,
        "foot_path_m": table.p,
        "ground_z_m": ground_z,
    }
    return motion, caption


def _serve(recording: Recording, seconds: float | None) -> None:
    """Serve ``recording`` live until Ctrl-C, SIGTERM or ``seconds`` elapse; the server is always stopped."""
    previous = None
    if threading.current_thread() is threading.main_thread():

        def terminate(signum, frame):  # SIGTERM: unwind through the finally blocks below
            raise SystemExit(128 + signum)

        previous = signal.signal(signal.SIGTERM, terminate)
    started = False
    try:
        with LiveServer() as server:
            started = True
            server.show(recording)
            until = "Ctrl-C to stop" if seconds is None else f"stopping after {seconds:g} s"
            print(f"live: {server.web_url} (meshcat server pid {server.pid}, 127.0.0.1 only); {until}", flush=True)
            if seconds is None:
                while True:
                    time.sleep(3600.0)
            time.sleep(seconds)
    except KeyboardInterrupt:
        pass
    finally:
        if started:  # the with block has stopped it
            print("live: server stopped", flush=True)
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if args.html is None and not args.live:
        parser.error("nothing to do: give --html PATH and/or --live")
    if args.csv is not None:
        clash = [f"--{option}" for option in [*GAIT_OPTIONS, "samples"] if getattr(args, option) is not None]
        if clash:
            parser.error(f"--csv replaces the gait options; drop {', '.join(clash)}")
    if not (math.isfinite(args.fps) and args.fps > 0.0):
        parser.error(f"--fps must be a finite number > 0, got {args.fps!r}")
    if args.live_seconds is not None and not (
        args.live and math.isfinite(args.live_seconds) and args.live_seconds >= 0
    ):
        parser.error("--live-seconds needs --live and a finite number of seconds >= 0")
    try:
        if args.html is not None:
            check_output_path(args.html)
        motion, caption = _csv_motion(args) if args.csv is not None else _gait_motion(args)
        leg = load_leg()
        start = time.perf_counter()
        frames = len(motion["times_s"])
        duration = motion["times_s"][-1] - motion["times_s"][0]
        caption += (
            f"\n{frames} frames at {args.fps:g} fps over {duration:g} s, looping; hip frame axes X red, Y green, Z blue"
        )
        recording = record_foot_motion(leg, title=f"leg_pin: {caption.splitlines()[0]}", caption=caption, **motion)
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
                f"; wrote {args.html} ({size / 1e6:.2f} MB) in {written - recorded:.3f} s; "
                f"record + write {written - start:.3f} s (targets: <= 2 MB, <= 1 s)"
            )
        print(summary, flush=True)
        if args.live:
            _serve(recording, args.live_seconds)
    except LegPinError as exc:
        message = " ".join(str(exc).split())
        print(f"view_motion: error: {message}", file=sys.stderr)
        return 2
    return 0
