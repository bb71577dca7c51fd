"""A walk simulated in MuJoCo as a viewer page: what was commanded, what was met, the camera on it.

:func:`write_walk_page` replays the walk (:func:`~leg_pin.viewer.trot.mujoco_trot_recording`, the
camera following the trunk) under a caption (:func:`walk_caption`) that says what the controller
was commanded (speed, direction, time, the start-up before it), what the measured walk did against
each target of :mod:`leg_pin.analysis.walk.metrics` (met, MISSED or not measured) and how far the
trunk went beside how far the command takes it. The distance commanded over the whole record is
the controller's (:meth:`leg_pin.control.controller.TrotController.command`): nothing while the
robot stands, then the speed ramped up, so it is shorter than the full speed times the record.

The walk's report belongs to :mod:`leg_pin.analysis.walk` (a sibling layer the viewer does not
import): what is read of it is stated by the protocols :class:`WalkFigures` (its metrics) and
:class:`WalkRecord` (the report), which :class:`~leg_pin.analysis.walk.report.WalkReport`
satisfies.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

from ..model.quadruped import ClosedLoopQuadruped
from ..sim.servo_trot import TrotResult
from ..sim.walk import RAMP_S, START_S, TROT_START_S, WalkResult
from .recording import Recording
from .trot import mujoco_trot_recording


class WalkFigures(Protocol):
    """The measured walk against its targets, as the caption reads it.

    :class:`~leg_pin.analysis.walk.metrics.WalkMetrics` (None: not measured).
    """

    @property
    def duration_s(self) -> float:
        """Time measured, after the start-up [s]."""
        ...

    @property
    def mean_speed_m_s(self) -> float | None:
        """Mean speed along the walking direction [m/s]."""
        ...

    @property
    def commanded_speed_m_s(self) -> float:
        """2 lambda / T [m/s]."""
        ...

    @property
    def speed_error(self) -> float | None:
        """|mean speed / commanded - 1|."""
        ...

    @property
    def max_roll_deg(self) -> float | None:
        """Largest |roll| [deg]."""
        ...

    @property
    def max_pitch_deg(self) -> float | None:
        """Largest |pitch| [deg]."""
        ...

    @property
    def height_error_m(self) -> float | None:
        """Largest |trunk height - nominal| [m]."""
        ...

    @property
    def max_slip_m(self) -> float | None:
        """Largest stance-foot slip [m]."""
        ...

    @property
    def saturated_fraction(self) -> float | None:
        """Fraction of the control steps x cylinders at the hydraulic limit."""
        ...

    @property
    def qp_cap_fraction(self) -> float | None:
        """Fraction of samples x stance cylinders on the stance QP's cap (not a target)."""
        ...

    @property
    def recovered_speed_m_s(self) -> float | None:
        """Mean speed over the period ending 2 s after a push [m/s]."""
        ...

    @property
    def recovery_error(self) -> float | None:
        """|recovered speed / commanded - 1|."""
        ...

    @property
    def targets(self) -> tuple[float, float, float, float, float]:
        """Speed tolerance, attitude [deg], height [m], slip [m], saturated fraction."""
        ...

    def checks(self) -> dict[str, bool | None]:
        """Target name -> met (True), missed (False) or not measured (None)."""
        ...


class WalkRecord(Protocol):
    """A walk and its measured figures: :class:`~leg_pin.analysis.walk.report.WalkReport`."""

    @property
    def result(self) -> WalkResult:
        """The simulated walk."""
        ...

    @property
    def metrics(self) -> WalkFigures:
        """Its figures against the targets."""
        ...

    def as_trot_result(self, fps: float = ...) -> TrotResult:
        """The walk's samples at ``fps`` frames per second [1/s], as a MuJoCo trot."""
        ...


#: Push recovery: speed within this fraction (the targets',
#: :data:`leg_pin.analysis.walk.metrics.PUSH_SPEED_TOLERANCE`).
PUSH_TOLERANCE = 0.05


def commanded_distance_m(speed_m_s: float, t_s: float) -> float:
    """Distance the walk's command takes the robot from t = 0 to ``t_s`` [m].

    The controller's commanded displacement (:meth:`~leg_pin.control.controller.TrotController.
    command` with the walk's start-up, :data:`~leg_pin.sim.walk.TROT_START_S` and
    :data:`~leg_pin.sim.walk.RAMP_S`): nothing while standing, the speed ramped linearly from 0 to
    ``speed_m_s`` over the ramp, then the full speed.

    Args:
        speed_m_s: Commanded speed 2 lambda / T [m/s].
        t_s: Instant since the start of the walk's record [s].
    """
    u = t_s - TROT_START_S
    if u <= 0.0:
        return 0.0
    if u < RAMP_S:
        return speed_m_s * u * u / (2.0 * RAMP_S)
    return speed_m_s * (u - 0.5 * RAMP_S)


def _judged(figure: str, target: str, verdict: bool | None) -> str:
    """``figure (target ...)``, with ``: MISSED`` when the target was missed."""
    return f"{figure} (target {target}{': MISSED' if verdict is False else ''})"


def _figure_items(m: WalkFigures) -> list[str]:
    """One item per target: the measured figure and its target, or "not measured"."""
    speed, tilt, height, slip, saturated = m.targets
    checks = m.checks()
    items = []
    if m.mean_speed_m_s is not None and m.speed_error is not None:
        figure = f"walked {m.mean_speed_m_s:.3f} m/s, {100 * m.speed_error:.1f} % off"
        if "speed" in checks:
            items.append(_judged(figure, f"within {100 * speed:g} %", checks["speed"]))
        else:  # under a velocity command: judged change by change
            items.append(f"{figure} (a velocity command: judged after each change)")
    if m.max_roll_deg is not None and m.max_pitch_deg is not None:
        figure = f"|roll| <= {m.max_roll_deg:.2f} deg, |pitch| <= {m.max_pitch_deg:.2f} deg"
        items.append(_judged(figure, f"{tilt:g} deg", checks["attitude"]))
    if m.height_error_m is not None:
        figure = f"trunk height within {1e3 * m.height_error_m:.1f} mm"
        if "height" in checks:
            items.append(_judged(figure, f"{1e3 * height:g} mm", checks["height"]))
        else:
            items.append(f"{figure} above the ground (off flat ground: reported, not a target)")
    if m.max_slip_m is not None:
        figure = f"stance-foot slip <= {1e3 * m.max_slip_m:.2f} mm"
        items.append(_judged(figure, f"{1e3 * slip:g} mm", checks["slip"]))
    if m.saturated_fraction is not None:
        figure = f"cylinders at their limit {100 * m.saturated_fraction:.2f} % of the time"
        items.append(_judged(figure, f"<= {100 * saturated:g} %", checks["forces"]))
    if m.qp_cap_fraction is not None:
        items.append(
            f"stance cylinders on the QP's cap {100 * m.qp_cap_fraction:.2f} % "
            "(reported, not a target)"
        )
    if m.recovered_speed_m_s is not None and m.recovery_error is not None:
        figure = (
            f"speed after the push {m.recovered_speed_m_s:.3f} m/s, "
            f"{100 * m.recovery_error:.1f} % off"
        )
        items.append(_judged(figure, f"within {100 * PUSH_TOLERANCE:g} %", checks["push recovery"]))
    return items


def _verdict(result: WalkResult, m: WalkFigures) -> str:
    """Every target met; or which were missed, not measured; and a fall, when and why."""
    checks = m.checks()
    missed = [k for k, v in checks.items() if v is False]
    unmeasured = [k for k, v in checks.items() if v is None]
    parts = [] if missed or unmeasured else ["every target met"]
    if result.fell_at_s is not None:
        parts.append(f"FELL at t = {result.fell_at_s:.2f} s ({result.fall_reason})")
        missed = [k for k in missed if k != "no fall"]
    if missed:
        parts.append("MISSED: " + ", ".join(missed))
    if unmeasured:
        parts.append("not measured: " + ", ".join(unmeasured))
    return "; ".join(parts)


def _distance_line(result: WalkResult, m: WalkFigures) -> str:
    """How far the trunk went, beside how far the command takes it (measured walk, whole record)."""
    axis = 0 if result.spec.trot.direction == "straight" else 1
    t, x = result.t, result.trunk_position_m[:, axis]
    v = m.commanded_speed_m_s
    commanded = commanded_distance_m(v, float(t[-1])) - commanded_distance_m(v, float(t[0]))
    whole = (
        f"whole record ({t[-1] - t[0]:g} s, start-up included): trunk travelled "
        f"{x[-1] - x[0]:.2f} m, commanded {commanded:.2f} m "
        f"(standing {TROT_START_S:g} s, then the speed ramped up over {RAMP_S:g} s)"
    )
    if m.mean_speed_m_s is None:
        return whole
    walked = m.mean_speed_m_s * m.duration_s
    return (
        f"distance: {walked:.2f} m in the measured {m.duration_s:.2f} s "
        f"(commanded {v * m.duration_s:.2f} m); {whole}"
    )


def walk_caption(result: WalkResult, metrics: WalkFigures, frames: int, fps: float) -> str:
    """The caption of a walk's page: commanded, measured against the targets, distance, frames.

    Args:
        result: The simulated walk.
        metrics: Its figures against the targets (a report's ``metrics``).
        frames: Frames on the page.
        fps: Their rate [1/s].

    Returns:
        Four lines: what was commanded (speed, direction, time after the start-up, the gait, a
        push); each target's figure and the verdict; the distance travelled beside the distance
        commanded; the frames.
    """
    s = result.spec
    trot = s.trot
    extras = "".join(
        [
            "" if s.actuation == "ideal" else f", {s.actuation} actuation",
            "" if s.model == "precise" else f", {s.model} model",
        ]
    )
    commanded = (
        f"quadruped walk in MuJoCo: commanded {metrics.commanded_speed_m_s:.2f} m/s "
        f"{trot.direction} for {s.duration_s:g} s (step {trot.step_m:g} m, lift {trot.lift_m:g} m, "
        f"period {trot.period_s:g} s{extras}) after a {START_S:g} s start-up"
    )
    if s.push is not None:
        way = (
            "sideways"
            if s.push.direction_deg % 180.0 == 90.0
            else f"at {s.push.direction_deg:g} deg from the walking direction"
        )
        commanded += (
            f"; pushed {s.push.force_n:g} N {way} for {s.push.duration_s:g} s "
            f"at {s.push.start_s:g} s"
        )
    items = _figure_items(metrics)
    measured = (
        f"measured {metrics.duration_s:.2f} s: " + ", ".join(items) if items else "nothing measured"
    )
    return "\n".join(
        [
            commanded,
            f"{measured}: {_verdict(result, metrics)}",
            _distance_line(result, metrics),
            f"{frames} frames at {fps:g} fps, looping; the camera follows the trunk",
        ]
    )


def walk_recording(report: WalkRecord, robot: ClosedLoopQuadruped, fps: float = 25.0) -> Recording:
    """The walk replayed through the Pinocchio model, camera on the trunk, :func:`walk_caption`.

    Args:
        report: The walk and its figures (a :class:`~leg_pin.analysis.walk.report.WalkReport`).
        robot: The Pinocchio model of the robot that walked, ``load_pinocchio("quadruped",
            params)`` of its parameters.
        fps: Frames per second kept [1/s].

    Raises:
        QuadrupedMotionError: ``robot`` is not the robot that walked.
    """
    r = report.result
    trot = report.as_trot_result(fps)
    title = (
        f"leg_pin: quadruped walk in MuJoCo, {r.spec.trot.direction}, "
        f"{report.metrics.commanded_speed_m_s:.2f} m/s commanded"
    )
    caption = walk_caption(r, report.metrics, len(trot.t), fps)
    return mujoco_trot_recording(trot, robot, title=title, caption=caption)


def write_walk_page(
    report: WalkRecord, path: str | Path, robot: ClosedLoopQuadruped, fps: float = 25.0
) -> Path:
    """Write a walk as a self-contained HTML page (:func:`walk_recording`).

    Args:
        report: The walk and its figures (a :class:`~leg_pin.analysis.walk.report.WalkReport`).
        path: Destination HTML file; its folder must exist.
        robot: The Pinocchio model of the robot that walked.
        fps: Frames per second kept [1/s].

    Returns:
        The path written.

    Raises:
        QuadrupedMotionError: ``robot`` is not the robot that walked.
        ViewerError: The path cannot be written.
    """
    return walk_recording(report, robot, fps).write_html(path)
