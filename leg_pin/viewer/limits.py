"""Documented limits of a recording, so every accepted request finishes in bounded time and memory.

A page stores every moving body's pose at every frame: about 2.4 kB per frame for the leg and
11 kB for the quadruped (measured), so :data:`MAX_FRAMES` frames make at most ~5 MB (leg) or
~22 MB (quadruped) in about a second. This module is light (no Pinocchio) so the command line can
show and check the limits before loading a model.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ViewerError

#: Most frames of one recording.
MAX_FRAMES = 2000
#: Highest frame rate [frames/s] (four times a 60 Hz display).
MAX_FPS = 240.0
#: Longest --live-seconds [s] (one day; time.sleep overflows near 1e10 s).
MAX_LIVE_SECONDS = 86_400.0
#: Most trot periods of one quadruped recording.
MAX_PERIODS = 100


def check_fps(fps: object) -> float:
    """``fps`` as a float if it is a finite number in (0, :data:`MAX_FPS`].

    Args:
        fps: Frames per second [1/s].

    Returns:
        The frame rate [1/s].

    Raises:
        ViewerError: Not a number, not finite or outside (0, MAX_FPS] (value and limit named).
    """
    if isinstance(fps, bool) or not isinstance(fps, (int, float, np.integer, np.floating)):
        raise ViewerError(f"frames per second must be a number, got {fps!r}")
    rate = float(fps)
    if not (math.isfinite(rate) and 0.0 < rate <= MAX_FPS):
        raise ViewerError(f"frames per second = {rate!r} breaks the limit 0 < fps <= {MAX_FPS:g}")
    return rate


def frame_count(duration_s: float, fps: float) -> int:
    """Frames of a recording of ``duration_s`` at ``fps``, both ends included.

    Refused above :data:`MAX_FRAMES`.

    Args:
        duration_s: Recorded time span [s], finite and >= 0.
        fps: Frames per second [1/s] (checked by :func:`check_fps`).

    Returns:
        The number of frames, ``max(2, round(duration_s * fps) + 1)``.

    Raises:
        ViewerError: Bad fps, a non-finite or negative span, or more than MAX_FRAMES frames (the
            span, the rate and the limit named).
    """
    rate = check_fps(fps)
    span = float(duration_s)
    if not (math.isfinite(span) and span >= 0.0):
        raise ViewerError(f"recorded time span must be finite and >= 0 s, got {span!r}")
    frames = span * rate + 1.0
    if frames > MAX_FRAMES + 0.5:
        raise ViewerError(
            f"{span:g} s at {rate:g} fps is {frames:.6g} frames, "
            f"over the limit of {MAX_FRAMES} frames per recording "
            f"(lower --fps to at most {max(MAX_FRAMES - 1, 1) / span:.4g} "
            "or record a shorter span)"
        )
    return max(2, round(span * rate) + 1)


def check_frames(n: int) -> None:
    """Refuse a recording of more than :data:`MAX_FRAMES` frames.

    Args:
        n: Number of frames.

    Raises:
        ViewerError: ``n`` > MAX_FRAMES.
    """
    if n > MAX_FRAMES:
        raise ViewerError(f"a recording of {n} frames is over the limit of {MAX_FRAMES} frames")
