"""The walk's targets: speed, attitude, height, stance-foot slip, cylinder forces, push recovery.

The targets are those of the issue table.

Every figure is measured over the walk after the start-up (t >= START_S), on the recorded samples:

* mean speed: the trunk centre's displacement along the walking direction over the measured time,
  against the commanded 2 lambda / T;
* attitude: the largest |roll| and |pitch| (off flat ground, relative to the local ground:
  :func:`local_attitude_rad`);
* height: the largest deviation of the trunk centre's height from its nominal standing height (the
  MJCF's stance: hips ``nominal_height`` above the ground plus the foot sphere's radius), above the
  ground under it along its normal (judged on flat ground only);
* a velocity command: each change's mean velocity over its settled window (:func:`command_errors`)
  in place of the mean speed;
* slip: per physical stance (a run of samples in which the ground's force on the foot exceeds
  :data:`CONTACT_THRESHOLD_N`, what a touch sensor flags; not the controller's stance flag), the
  largest horizontal sliding of the foot's contact point from :data:`IMPACT_S` after touchdown to
  lift-off, the hand-over included (:func:`worst_contact_slip`; the foot sphere's centre also
  rolls, reported beside it; the former measure, over the middle 80 % of the controller's stance
  flags, too: :func:`flagged_slip_m`); with it the early touchdowns (contact while the leg is
  still flagged swing, :func:`touchdowns`);
* forces: the largest |tau| and the fraction of control steps x cylinders limited to the hydraulic
  range (a target); beside it, reported only, the fraction of samples x stance cylinders on the
  stance QP's cap (:func:`qp_cap_fraction`);
* a push: no fall, and the mean speed over the period that ends 2 s after the push ends within 5 %
  (:class:`~.simulate.WalkSpec` refuses a push whose period is not inside the measured walk).

A figure the record cannot give is None, "not measured", never NaN or a stand-in number: after a
fall in the start-up nothing is recorded after it (every figure), a walk shorter than one recorded
interval has no speed, one in which no physical stance of two samples or more begins after the
start-up no slip (nor early touchdowns nor a QP-cap fraction after a fall in the start-up), a fall
before the push's recovery period ends no recovery. Its target is then neither met nor missed
(None in :meth:`WalkMetrics.checks`), and the walk has not met its targets
(:attr:`WalkMetrics.met`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...control.stance_qp import QPSettings
from ...errors import LegPinValueError
from ...model.description import cylinder_force_range_n
from ...model.mjcf import FOOT_RADIUS_M, quadruped_stance_height_m
from ...model.quadruped_description import LEG_NAMES
from ...motion.gait import DIRECTIONS
from ...sim.walk import PUSH_RECOVERY_S as PUSH_RECOVERY_S  # re-exported: the targets are here
from ...sim.walk import START_S, WalkResult

#: Targets per gait class: (speed tolerance, attitude [deg], height [m], slip [m], saturated
#: fraction).
TARGETS = {"nominal": (0.05, 1.0, 0.010, 0.005, 0.01), "fast": (0.10, 3.0, 0.040, 0.010, 0.01)}
#: Off flat ground (:class:`~leg_pin.sim.terrain.Terrain`), per kind: (speed tolerance, attitude
#: relative to the local ground [deg], slip [m], saturated fraction); the height is reported, not
#: judged (over a kerb or tiles the ideal height is a matter of definition).
TERRAIN_TARGETS = {
    "ramp": (0.05, 2.0, 0.005, 0.01),
    "cross": (0.05, 2.0, 0.005, 0.01),
    "step": (0.05, 3.0, 0.005, 0.01),
    "tiles": (0.05, 3.0, 0.005, 0.01),
}
#: A stance that touches down with the foot sphere's centre within its radius plus this of an edge
#: of the ground (a kerb's, a tile's side) is an edge stance: its slip is reported, not judged [m].
EDGE_MARGIN_M = 0.005
#: A velocity command's tracking: each change's mean velocity from this long after it to the next
#: change [s] (a window of at least one trot period) within COMMAND_SPEED_TOLERANCE of the command
#: (of 0.1 m/s for a command slower than that) and its yaw rate within COMMAND_YAW_RATE_TOLERANCE.
COMMAND_SETTLE_S = 1.0
COMMAND_SPEED_TOLERANCE = 0.05
COMMAND_YAW_RATE_TOLERANCE = 0.03
#: Steps from which a walk is judged against the "fast" row (the energy study's 0.6 m step).
FAST_STEP_M = 0.6
#: Push recovery: speed within this fraction, PUSH_RECOVERY_S after the push ends.
PUSH_SPEED_TOLERANCE = 0.05
#: A foot touches the ground when the ground's force on it is larger than this [N]: what a foot's
#: touch sensor (a load cell or MuJoCo's touch sensor, the normal force in its zone) flags, 3 % of
#: a quarter of the robot's weight (600 N). The force's norm, not its z: a foot on a ramp
#: or pressed against a kerb's riser carries its normal force off the vertical (on a riser the z
#: is its friction only), and the record holds the summed world force of the foot's contacts, not
#: their normals. The norm is the normal force and its friction together, at most sqrt(1 + mu^2)
#: = 1.41 times the normal force on the walk's ground (mu = 1): 20 N of norm is >= 14 N normal.
CONTACT_THRESHOLD_N = 20.0
#: The impact left out of each physical stance's slip [s]: the foot touches down still moving
#: (0.2-0.9 m/s horizontally at the first sample in contact, <= 25 mm/s at the next, 5 ms later,
#: <= 1 mm/s at 10 ms: fast model, step 0.3 m, flat ground, a push, a 5 cm kerb); at the 200 Hz
#: record the trapezoid rule turns that deceleration, which lasts a few ms, into 1-2.5 mm of a
#: whole sample's travel. From 5 to 20 ms after touchdown the slip of those walks changes by
#: <= 0.15 mm. The slip is measured from IMPACT_S after touchdown to lift-off
#: (:func:`worst_contact_slip`); the travel over the impact is reported beside it
#: (:attr:`WalkMetrics.touchdown_slide_m`).
IMPACT_S = 0.010
#: An early touchdown: a foot in contact while its leg is still flagged swing for longer than this
#: from its touchdown [s] (two record intervals).
EARLY_TOUCHDOWN_S = 0.010
#: A stance cylinder's force is at the QP's cap from 1 - QP_CAP_RTOL of it (:func:`qp_cap_fraction`;
#: the QP puts it there to 1e-12 relative).
QP_CAP_RTOL = 1e-6


def _within(value: float | None, limit: float) -> bool | None:
    """Whether value <= limit; None when the value was not measured."""
    return None if value is None else value <= limit


@dataclass(frozen=True)
class WalkMetrics:
    """The measured walk against its targets (None: not measured, see the module docstring).

    Attributes:
        duration_s: Time measured (after the start-up; up to a fall; 0 after a fall in the start-up)
            [s].
        mean_speed_m_s: Mean speed along the walking direction [m/s]. commanded_speed_m_s: 2 lambda
            / T.
        max_roll_deg, max_pitch_deg: Largest |roll|, |pitch| [deg].
        height_error_m: Largest |trunk height - nominal| [m].
        max_slip_m: Largest stance-foot slip: sliding of the contact point over a physical stance,
            from IMPACT_S after touchdown to lift-off [m] (:func:`worst_contact_slip`).
        max_foot_travel_m: Largest travel of a foot's sphere centre over the same windows, rolling
            included [m].
        peak_tau_n: Largest |tau| per leg and cylinder, (4, 3) [N] (under hydraulic actuation, of
            the forces applied).
        saturated_fraction: Fraction of the measured control steps x cylinders at the hydraulic
            limit.
        recovered_speed_m_s: Mean speed over the period ending PUSH_RECOVERY_S after the push [m/s]
            (None: no push, or not measured).
        fell: Whether the robot fell. targets: The row judged against (speed tol, deg, m, m,
            fraction).
        pushed: Whether the walk had a push (its recovery is a target, measured or not).
        terrain: The terrain's kind; off flat ground the attitude is relative to the local ground
            (:func:`local_attitude_rad`), the height above it, and the targets those of
            :data:`TERRAIN_TARGETS` (the height not judged).
        command_errors: Under a velocity command, per change measured (:func:`command_errors`):
            (instant [s], speed error [-], yaw-rate error [rad/s]); None: no command.
        max_slip_at: The stance of ``max_slip_m``: its leg's name and touchdown instant (from
            t = 0, the start-up included) [s] (None: not measured).
        flagged_slip_m: The former measure (:func:`flagged_slip_m`, over the middle 80 % of the
            controller's stance flags) [m], not a target (None: not measured).
        touchdown_slide_m: Largest travel of a contact point over the first IMPACT_S of a
            physical stance, from its first sample in contact [m], not a target (None: not
            measured).
        contact_stances: Physical stances begun in the measured walk (None: nothing measured).
        early_touchdowns: Those whose foot touched while flagged swing for longer than
            EARLY_TOUCHDOWN_S (None: nothing measured).
        early_touchdown_lead_s: Their mean lead, touchdown to stance flag [s] (None: none).
        early_touchdown_force_n: The largest ground force a foot carried then [N] (None: none).
        qp_cap_fraction: Fraction of the measured samples x stance cylinders on the QP's cap
            (:func:`qp_cap_fraction`), reported, not a target (None: not measured).
        edge_stances: Stances that touched down at an edge of the ground (:data:`EDGE_MARGIN_M`),
            left out of ``max_slip_m``; edge_slip_m, edge_slip_at: their largest slip [m], its
            leg and touchdown instant (None: no such stance).
    """

    duration_s: float
    mean_speed_m_s: float | None
    commanded_speed_m_s: float
    max_roll_deg: float | None
    max_pitch_deg: float | None
    height_error_m: float | None
    max_slip_m: float | None
    max_foot_travel_m: float | None
    peak_tau_n: np.ndarray | None
    saturated_fraction: float | None
    recovered_speed_m_s: float | None
    fell: bool
    targets: tuple[float, float, float, float, float]
    pushed: bool = False
    terrain: str = "flat"
    command_errors: tuple[tuple[float, float, float], ...] | None = None
    max_slip_at: tuple[str, float] | None = None
    flagged_slip_m: float | None = None
    touchdown_slide_m: float | None = None
    contact_stances: int | None = None
    early_touchdowns: int | None = None
    early_touchdown_lead_s: float | None = None
    early_touchdown_force_n: float | None = None
    qp_cap_fraction: float | None = None
    edge_stances: int | None = None
    edge_slip_m: float | None = None
    edge_slip_at: tuple[str, float] | None = None

    @property
    def speed_error(self) -> float | None:
        """|mean speed / commanded - 1| (None: not measured, or a command at rest)."""
        if self.mean_speed_m_s is None or self.commanded_speed_m_s <= 0.0:
            return None
        return abs(self.mean_speed_m_s / self.commanded_speed_m_s - 1.0)

    @property
    def recovery_error(self) -> float | None:
        """|recovered speed / commanded - 1| (None: no push, or not measured)."""
        r = self.recovered_speed_m_s
        if r is None or self.commanded_speed_m_s <= 0.0:
            return None
        return abs(r / self.commanded_speed_m_s - 1.0)

    def checks(self) -> dict[str, bool | None]:
        """Target name -> met (True), missed (False) or not measured (None)."""
        speed, tilt, height, slip, saturation = self.targets
        tilted = (
            None
            if self.max_roll_deg is None or self.max_pitch_deg is None
            else max(self.max_roll_deg, self.max_pitch_deg)
        )
        out = {
            "no fall": not self.fell,
            "speed": _within(self.speed_error, speed),
            "attitude": _within(tilted, tilt),
            "height": _within(self.height_error_m, height),
            "slip": _within(self.max_slip_m, slip),
            "forces": _within(self.saturated_fraction, saturation),
        }
        if self.terrain != "flat":
            del out["height"]
        if self.command_errors is not None:
            del out["speed"]
            out["command"] = (
                None
                if not self.command_errors
                else all(
                    e <= COMMAND_SPEED_TOLERANCE and w <= COMMAND_YAW_RATE_TOLERANCE
                    for _, e, w in self.command_errors
                )
            )
        if self.pushed or self.recovered_speed_m_s is not None:
            out["push recovery"] = _within(self.recovery_error, PUSH_SPEED_TOLERANCE)
        return out

    @property
    def missed(self) -> list[str]:
        """The targets missed."""
        return [k for k, v in self.checks().items() if v is False]

    @property
    def not_measured(self) -> list[str]:
        """The targets not measured."""
        return [k for k, v in self.checks().items() if v is None]

    @property
    def met(self) -> bool:
        """Every target measured and met."""
        return all(v is True for v in self.checks().values())


@dataclass(frozen=True)
class Windows:
    """Runs of samples of the four legs: a leg's stance (contact or flags), as sample indices.

    Attributes:
        leg: The leg of each run, (M,) (0 .. 3, the order of
            :data:`~leg_pin.model.quadruped_description.LEG_NAMES`).
        first: Its first sample, (M,).
        stop: One past its last sample, (M,).
    """

    leg: np.ndarray
    first: np.ndarray
    stop: np.ndarray


@dataclass(frozen=True)
class WorstTravel:
    """The largest horizontal travel of a point over the windows measured, and where it was.

    Attributes:
        travel_m: The travel [m]: the largest distance from where the window's measured part
            begins.
        leg: Its leg (0 .. 3).
        t_s: The instant its window begins (a physical stance: the touchdown) [s].
    """

    travel_m: float
    leg: int
    t_s: float


def foot_contact(
    contact_force_n: np.ndarray, threshold_n: float = CONTACT_THRESHOLD_N
) -> np.ndarray:
    """Physical contact of each foot: the ground's force on it larger than ``threshold_n``.

    The norm of the force (:data:`CONTACT_THRESHOLD_N` says why the norm and not its z).

    Args:
        contact_force_n: The ground's force on each foot, world, (N, 4, 3) [N].
        threshold_n: The touch threshold [N], finite and > 0.

    Returns:
        (N, 4) flags.

    Raises:
        LegPinValueError: A threshold that is not a finite positive number.
    """
    if not (math.isfinite(threshold_n) and threshold_n > 0.0):
        raise LegPinValueError(
            f"contact threshold = {threshold_n!r} N: must be a finite number > 0 N"
        )
    return np.linalg.norm(contact_force_n, axis=-1) > threshold_n


def windows(flags: np.ndarray) -> Windows:
    """The runs of True of each leg's flags, leg by leg, each in time order.

    Args:
        flags: (N, 4) flags (stance or contact).
    """
    padded = np.zeros((flags.shape[1], flags.shape[0] + 2), dtype=np.int8)
    padded[:, 1:-1] = flags.T
    edges = np.diff(padded, axis=1)
    leg, first = np.nonzero(edges == 1)
    stop = np.nonzero(edges == -1)[1]  # per leg as many stops as starts, in the same order
    return Windows(leg, first, stop)


def window_travel(
    t: np.ndarray, points_m: np.ndarray, runs: Windows, skip: np.ndarray | int = 0
) -> WorstTravel | None:
    """The largest horizontal travel of the points within any window, from its sample ``skip``.

    Over a window's samples first + skip .. stop - 1: the largest horizontal distance from the
    point at its first of them (a window with fewer than two such samples gives none).

    Args:
        t: Instants, (N,) [s].
        points_m: Points per leg, world, (N, 4, 3) [m].
        runs: The windows.
        skip: Samples left out at each window's beginning, one per window or one for all.

    Returns:
        The worst window's travel, leg and beginning (``t[first]``); None when no window has two
        samples measured.
    """
    first = runs.first + np.broadcast_to(skip, runs.first.shape)
    keep = runs.stop - first >= 2
    first, stop, leg, begun = first[keep], runs.stop[keep], runs.leg[keep], runs.first[keep]
    if first.size == 0:
        return None
    lengths = stop - first
    offsets = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    window = np.repeat(np.arange(first.size), lengths)
    sample = first[window] + np.arange(lengths.sum()) - offsets[window]
    xy = points_m[sample, leg[window], :2] - points_m[first[window], leg[window], :2]
    travel = np.maximum.reduceat(np.linalg.norm(xy, axis=1), offsets)
    worst = int(np.argmax(travel))
    return WorstTravel(float(travel[worst]), int(leg[worst]), float(t[begun[worst]]))


def _select(runs: Windows, keep: np.ndarray) -> Windows:
    """The windows where ``keep`` is True."""
    return Windows(runs.leg[keep], runs.first[keep], runs.stop[keep])


def _since(t: np.ndarray, runs: Windows, t_from_s: float) -> Windows:
    """The windows that begin at or after t_from_s [s]."""
    return _select(runs, t[runs.first] >= t_from_s - 1e-9)


def stance_slip_m(
    t: np.ndarray, feet_m: np.ndarray, stance: np.ndarray, t_from_s: float
) -> float | None:
    """Largest horizontal travel of a point over the middle 80 % of a flagged stance [m].

    The former measure, over the controller's stance flags (:func:`flagged_slip_m`): stances that
    begin at or after t_from_s with three samples or more, less round(10 %) of their samples (at
    least one) at either end. None when no such stance was recorded.

    Args:
        t: Instants, (N,) [s].
        feet_m: Foot points, world, (N, 4, 3) [m].
        stance: Stance flags, (N, 4).
        t_from_s: First instant considered [s].
    """
    runs = _since(t, windows(stance), t_from_s)
    n = runs.stop - runs.first
    long_enough = n >= 3
    margin = np.maximum(1, np.round(0.1 * n).astype(int))[long_enough]
    trimmed = Windows(
        runs.leg[long_enough], runs.first[long_enough], runs.stop[long_enough] - margin
    )
    worst = window_travel(t, feet_m, trimmed, margin)
    return None if worst is None else worst.travel_m


def contact_point_path_m(
    t: np.ndarray, velocity_m_s: np.ndarray, omega_rad_s: np.ndarray
) -> np.ndarray:
    """The path of each foot's contact point: the integral of its velocity, (N, 4, 3) [m].

    The foot is a sphere of radius r fixed to the foot body, which turns with the leg's axis (the
    foot points along OI): over a stance it rolls, so its centre travels r times the leg's swing
    angle (13 mm at step 0.3 m) without sliding. The material point in contact (the sphere's
    lowest point) moves at v + omega x (0, 0, -r); integrated by the trapezoid rule on the
    recorded samples, from 0 at the first.

    Args:
        t: Instants, (N,) [s].
        velocity_m_s: Foot sphere centre velocities, world, (N, 4, 3) [m/s].
        omega_rad_s: Foot angular velocities, world, (N, 4, 3) [rad/s].
    """
    contact = velocity_m_s + np.cross(omega_rad_s, np.array([0.0, 0.0, -FOOT_RADIUS_M]))
    steps = 0.5 * (contact[1:] + contact[:-1]) * np.diff(t)[:, None, None]
    return np.concatenate([np.zeros((1,) + contact.shape[1:]), np.cumsum(steps, axis=0)])


def impact_samples(t: np.ndarray, runs: Windows, impact_s: float = IMPACT_S) -> np.ndarray:
    """Samples of each window within ``impact_s`` of its first: those the slip leaves out, (M,).

    Args:
        t: Instants, (N,) [s].
        runs: The windows.
        impact_s: The impact's duration [s].
    """
    if runs.first.size == 0:
        return np.zeros(0, dtype=int)
    after = np.searchsorted(t, t[runs.first] + impact_s - 1e-9)  # first sample at or after
    return after - runs.first


def worst_contact_slip(
    t: np.ndarray,
    velocity_m_s: np.ndarray,
    omega_rad_s: np.ndarray,
    contact: np.ndarray,
    t_from_s: float,
    impact_s: float = IMPACT_S,
) -> WorstTravel | None:
    """The largest sliding of a foot's contact point over a physical stance, and where.

    A physical stance: a run of samples in contact (:func:`foot_contact`) beginning at or after
    t_from_s, measured from ``impact_s`` after its touchdown (:data:`IMPACT_S`) to its last sample
    in contact (lift-off, the hand-over included); its slip: the contact point's largest
    horizontal distance from where it was then (:func:`contact_point_path_m`).

    Args:
        t: Instants, (N,) [s].
        velocity_m_s: Foot sphere centre velocities, world, (N, 4, 3) [m/s].
        omega_rad_s: Foot angular velocities, world, (N, 4, 3) [rad/s].
        contact: Contact flags, (N, 4).
        t_from_s: First instant considered [s].
        impact_s: The impact left out at each touchdown [s].

    Returns:
        The slip, its leg and touchdown instant; None when no physical stance has two samples
        measured.
    """
    if t.size < 2:
        return None
    runs = _since(t, windows(contact), t_from_s)
    path = contact_point_path_m(t, velocity_m_s, omega_rad_s)
    return window_travel(t, path, runs, impact_samples(t, runs, impact_s))


def contact_slip_m(
    t: np.ndarray,
    velocity_m_s: np.ndarray,
    omega_rad_s: np.ndarray,
    contact: np.ndarray,
    t_from_s: float,
    impact_s: float = IMPACT_S,
) -> float | None:
    """Largest sliding of a foot's contact point over a physical stance [m].

    :func:`worst_contact_slip`'s figure (its arguments); None when not measured.
    """
    worst = worst_contact_slip(t, velocity_m_s, omega_rad_s, contact, t_from_s, impact_s)
    return None if worst is None else worst.travel_m


def flagged_slip_m(
    t: np.ndarray,
    velocity_m_s: np.ndarray,
    omega_rad_s: np.ndarray,
    stance: np.ndarray,
    t_from_s: float,
) -> float | None:
    """The former slip measure: the contact point over the middle 80 % of a flagged stance [m].

    Over the controller's stance flags (:func:`stance_slip_m`), kept beside the physical measure
    for comparison; not a target. Arguments as :func:`worst_contact_slip`'s, ``stance`` the
    controller's flags, (N, 4).
    """
    if t.size < 2:
        return None
    return stance_slip_m(t, contact_point_path_m(t, velocity_m_s, omega_rad_s), stance, t_from_s)


@dataclass(frozen=True)
class Touchdowns:
    """The physical stances of a walk and their early touchdowns.

    An early touchdown: a foot in contact (:func:`foot_contact`) while the controller still flags
    its leg as swing, from the touchdown on, for longer than :data:`EARLY_TOUCHDOWN_S`.

    Attributes:
        stances: Physical stances (runs of contact) that begin at or after the first instant.
        early: Early touchdowns among them.
        mean_lead_s: Their mean lead: from the touchdown to the first sample flagged stance (or
            the end of the contact) [s] (None: no early touchdown).
        max_force_n: The largest ground force a foot carried in contact while flagged swing
            there [N] (None: no early touchdown).
    """

    stances: int
    early: int
    mean_lead_s: float | None
    max_force_n: float | None


def touchdowns(
    t: np.ndarray,
    contact_force_n: np.ndarray,
    stance: np.ndarray,
    t_from_s: float,
    threshold_n: float = CONTACT_THRESHOLD_N,
) -> Touchdowns:
    """Count the physical stances beginning at or after t_from_s and their early touchdowns.

    Args:
        t: Instants, (N,) [s].
        contact_force_n: The ground's force on each foot, world, (N, 4, 3) [N].
        stance: The controller's stance flags, (N, 4).
        t_from_s: First instant considered [s].
        threshold_n: The touch threshold [N].
    """
    contact = foot_contact(contact_force_n, threshold_n)
    runs = _since(t, windows(contact), t_from_s)
    if runs.first.size == 0:
        return Touchdowns(0, 0, None, None)
    n = t.size
    step = float(t[-1] - t[-2]) if n > 1 else 0.0
    t_end = np.append(t, t[-1] + step)  # the instant after the last sample
    flagged = np.where(stance, np.arange(n)[:, None], n)
    next_flag = np.minimum.accumulate(flagged[::-1], axis=0)[::-1]  # next sample flagged stance
    until = np.minimum(next_flag[runs.first, runs.leg], runs.stop)
    lead = t_end[until] - t[runs.first]
    early = lead > EARLY_TOUCHDOWN_S + 1e-9
    if not early.any():
        return Touchdowns(int(runs.first.size), 0, None, None)
    marks = np.zeros((n + 1, stance.shape[1]), dtype=int)  # +1 at a lead's first sample, -1 after
    np.add.at(marks, (runs.first[early], runs.leg[early]), 1)
    np.add.at(marks, (until[early], runs.leg[early]), -1)
    leading = np.cumsum(marks, axis=0)[:-1] > 0
    peak = float(np.linalg.norm(contact_force_n, axis=-1)[leading].max())
    return Touchdowns(int(runs.first.size), int(early.sum()), float(lead[early].mean()), peak)


def qp_cap_fraction(result: WalkResult, tau_margin: float | None = None) -> float | None:
    """Fraction of the measured samples x stance cylinders at the stance QP's cap.

    The cap: ``tau_margin`` of the cylinder's hydraulic range on the side its force is on
    (tau_margin tau_max pushing, tau_margin |tau_min| pulling,
    :func:`~leg_pin.model.description.cylinder_force_range_n`); a force counts from
    1 - :data:`QP_CAP_RTOL` of it (the QP's solution on its bound, to its tolerance). Over the
    recorded samples after the start-up (t >= START_S) and the cylinders of the legs the
    controller flags stance (the QP's), of its forces ``tau_n`` (also under hydraulic actuation,
    where they are what the controller asked). Reported, not a target: a force on the cap is
    within the hydraulic range, but the QP has no margin left on it.

    Args:
        result: The simulated walk.
        tau_margin: The QP's fraction of the range (default: the default controller's,
            :class:`~leg_pin.control.stance_qp.QPSettings`).

    Returns:
        The fraction; None when no stance leg was recorded after the start-up.

    Raises:
        LegPinValueError: A tau_margin outside (0, 1].
    """
    margin = QPSettings().tau_margin if tau_margin is None else tau_margin
    if not (math.isfinite(margin) and 0.0 < margin <= 1.0):
        raise LegPinValueError(f"tau_margin = {margin!r}: must be a number in (0, 1]")
    pull, push = cylinder_force_range_n(result.params.leg)
    w = result.t >= START_S - 1e-9
    tau, stance = result.tau_n[w], result.stance[w]
    if not stance.any():
        return None
    cap = margin * np.where(tau > 0.0, push, pull) * (1.0 - QP_CAP_RTOL)
    at_cap = np.abs(tau) >= cap
    return float(at_cap[stance].sum() / (3.0 * stance.sum()))


def recovered_speed_m_s(result: WalkResult) -> float | None:
    """Mean speed along the walking direction after the push [m/s].

    Over the period that ends PUSH_RECOVERY_S after the push ends.

    Args:
        result: The simulated walk.

    Returns:
        The speed; None without a push, or when the record ends before that period does (a fall).
    """
    push, trot = result.spec.push, result.spec.trot
    if push is None:
        return None
    first, last = (START_S + x for x in push.recovery_window_s(trot.period_s))
    if result.t.size == 0 or result.t[-1] < last - 1e-6:
        return None
    win = (result.t >= first - 1e-9) & (result.t <= last + 1e-9)
    tt, pp = result.t[win], result.trunk_position_m[win, DIRECTIONS[trot.direction]]
    return float((pp[-1] - pp[0]) / (tt[-1] - tt[0])) if tt.size > 1 and tt[-1] > tt[0] else None


def local_attitude_rad(result: WalkResult) -> np.ndarray:
    """Roll and pitch of the trunk relative to the local ground, (N, 2) [rad].

    The local ground: the least-squares plane through the terrain where the four feet stand, or
    last stood (a swinging foot's last contact, :func:`foot_contact`): what the robot stands on,
    on a ramp its surface; over a ramp's foot, a kerb or tiles the plane of the ground under its
    feet. Its frame: the trunk's heading on that plane, level across it (what the controller aims
    at: pitched with a ramp, level across a cross slope). On flat ground, the trunk's roll and
    pitch.

    Args:
        result: The simulated walk.
    """
    spec, rpy = result.spec, result.trunk_rpy_rad
    if spec.terrain.kind == "flat" or rpy.shape[0] == 0:
        return rpy[:, :2].copy()
    c, s = np.cos(rpy[:, 2]), np.sin(rpy[:, 2])
    contact = foot_contact(result.contact_force_n)  # (N, 4)
    contact[0] = True  # the start: every foot stands
    index = np.where(contact, np.arange(len(contact))[:, None], 0)
    last = np.maximum.accumulate(index, axis=0)  # each foot's last sample in contact
    feet = result.foot_position_m[last, np.arange(4)]
    x, y = feet[..., 0], feet[..., 1]  # (N, 4)
    z = spec.terrain.height_m(x, y, spec.heading_rad)
    dx, dy, dz = (a - a.mean(axis=1, keepdims=True) for a in (x, y, z))
    sxx, sxy, syy = (dx * dx).sum(1), (dx * dy).sum(1), (dy * dy).sum(1)
    sxz, syz = (dx * dz).sum(1), (dy * dz).sum(1)
    det = sxx * syy - sxy * sxy
    slope_x, slope_y = (sxz * syy - syz * sxy) / det, (syz * sxx - sxz * sxy) / det
    ground_pitch = -np.arctan(slope_x * c + slope_y * s)  # ZYX pitch of a trunk lying on it
    return np.stack([rpy[:, 0], rpy[:, 1] - ground_pitch], axis=-1)


def _height_above_ground(result: WalkResult, mask: np.ndarray) -> np.ndarray:
    """The trunk centre's height above the ground under it, along the ground's normal [m]."""
    spec, pos = result.spec, result.trunk_position_m[mask]
    ground = spec.terrain.height_m(pos[:, 0], pos[:, 1], spec.heading_rad)
    normal_z = spec.terrain.normal(pos[:, 0], pos[:, 1], spec.heading_rad)[..., 2]
    return (pos[:, 2] - ground) * normal_z


def command_errors(result: WalkResult) -> tuple[tuple[float, float, float], ...] | None:
    """Each command change's tracking: mean velocity over its settled window against the command.

    The window: from COMMAND_SETTLE_S after the change to the next change (or the end of the
    walk), if it lasts at least one trot period; the velocity in the trunk's heading frame.

    Returns:
        (instant [s], |v - v_cmd| / max(|v_cmd|, 0.1 m/s), |wz - wz_cmd| [rad/s]) per change
        measured; None without a command.
    """
    command = result.spec.command
    if command is None:
        return None
    out = []
    t, period = result.t - START_S, result.spec.trot.period_s
    changes = (*command.changes_s, math.inf)
    for start, end in zip(changes[:-1], changes[1:], strict=True):
        win = (t >= start + COMMAND_SETTLE_S - 1e-9) & (t <= min(end, t[-1] if t.size else 0.0))
        if win.sum() < 2 or t[win][-1] - t[win][0] < period - 1e-6:
            continue
        yaw = np.unwrap(result.trunk_rpy_rad[win, 2])
        v = result.trunk_velocity_m_s[win, :2]
        c, s = np.cos(yaw), np.sin(yaw)  # each sample in its own heading frame (a turn's arc)
        v_heading = np.array(
            [(c * v[:, 0] + s * v[:, 1]).mean(), (c * v[:, 1] - s * v[:, 0]).mean()]
        )
        vx, vy, wz = command.at(start)
        speed_error = float(np.hypot(*(v_heading - (vx, vy)))) / max(math.hypot(vx, vy), 0.1)
        tt = result.t[win]
        yaw_rate = float((yaw[-1] - yaw[0]) / (tt[-1] - tt[0]))
        out.append((float(start), speed_error, abs(yaw_rate - wz)))
    return tuple(out)


def _acting_forces(result: WalkResult) -> np.ndarray:
    """The cylinder forces on the robot, (N, 4, 3) [N].

    The controller's under ideal actuation, the ones MuJoCo applied under hydraulic actuation.
    """
    return result.tau_n if result.hydraulics is None else result.hydraulics.force_n


def walk_metrics(result: WalkResult) -> WalkMetrics:
    """Measure a walk against the targets of its gait class.

    None where the record cannot give a figure.

    Args:
        result: The simulated walk.
    """
    params = result.params  # the robot that walked (its nominal height)
    spec = result.spec
    axis = DIRECTIONS[spec.trot.direction]
    w = result.t >= START_S - 1e-9
    measured = bool(w.any())  # False: a fall in the start-up
    t, pos = result.t[w], result.trunk_position_m[w]
    duration = float(t[-1] - t[0]) if t.size > 1 else 0.0
    rpy = np.degrees(np.abs(local_attitude_rad(result)[w]))
    row = "fast" if spec.trot.step_m >= FAST_STEP_M - 1e-12 else "nominal"
    targets = TARGETS[row]
    if spec.terrain.kind != "flat":
        speed, tilt, slip, saturation = TERRAIN_TARGETS[spec.terrain.kind]
        targets = (speed, tilt, targets[2], slip, saturation)
    return WalkMetrics(
        duration_s=duration,
        mean_speed_m_s=float((pos[-1, axis] - pos[0, axis]) / duration) if duration > 0 else None,
        commanded_speed_m_s=spec.commanded_speed_m_s,
        max_roll_deg=float(rpy[:, 0].max()) if measured else None,
        max_pitch_deg=float(rpy[:, 1].max()) if measured else None,
        height_error_m=float(
            np.abs(_height_above_ground(result, w) - quadruped_stance_height_m(params)).max()
        )
        if measured
        else None,
        peak_tau_n=np.abs(_acting_forces(result)[w]).max(axis=0) if measured else None,
        saturated_fraction=result.saturated_fraction,
        recovered_speed_m_s=recovered_speed_m_s(result),
        fell=result.fell_at_s is not None,
        targets=targets,
        pushed=spec.push is not None,
        terrain=spec.terrain.kind,
        command_errors=command_errors(result),
        **_contact_figures(result, measured),
    )


def _at_edge(result: WalkResult, runs: Windows) -> np.ndarray:
    """Which stances touched down at an edge of the ground, (M,) bool.

    The foot sphere's centre within its radius plus EDGE_MARGIN_M of a kerb's or a tile's side
    (:meth:`~leg_pin.sim.terrain.Terrain.edge_distance_m`) at touchdown: the foot rests on the
    edge or against the riser, a stance the issue's slip target leaves out (reported apart).
    """
    if runs.first.size == 0:
        return np.zeros(0, dtype=bool)
    feet = result.foot_position_m[runs.first, runs.leg]
    spec = result.spec
    distance = spec.terrain.edge_distance_m(feet[:, 0], feet[:, 1], spec.heading_rad)
    return np.asarray(distance < FOOT_RADIUS_M + EDGE_MARGIN_M)


def _contact_figures(result: WalkResult, measured: bool) -> dict[str, Any]:
    """The :class:`WalkMetrics` fields of the physical stances and the QP's cap.

    Args:
        result: The simulated walk.
        measured: Whether anything was recorded after the start-up.
    """
    t = result.t
    runs = _since(t, windows(foot_contact(result.contact_force_n)), START_S)
    skip = impact_samples(t, runs)
    slip = impact = edge = None
    at_edge = _at_edge(result, runs)
    if t.size >= 2:
        path = contact_point_path_m(t, result.foot_velocity_m_s, result.foot_angular_velocity_rad_s)
        slip = window_travel(t, path, _select(runs, ~at_edge), skip[~at_edge])
        if at_edge.any():
            edge = window_travel(t, path, _select(runs, at_edge), skip[at_edge])
        first_ms = Windows(runs.leg, runs.first, np.minimum(runs.first + skip + 1, runs.stop))
        impact = window_travel(t, path, first_ms)
    travel = window_travel(t, result.foot_position_m, runs, skip)
    early = touchdowns(t, result.contact_force_n, result.stance, START_S)
    return {
        "max_slip_m": None if slip is None else slip.travel_m,
        "max_slip_at": None if slip is None else (LEG_NAMES[slip.leg], slip.t_s),
        "edge_stances": int(at_edge.sum()) if measured else None,
        "edge_slip_m": None if edge is None else edge.travel_m,
        "edge_slip_at": None if edge is None else (LEG_NAMES[edge.leg], edge.t_s),
        "max_foot_travel_m": None if travel is None else travel.travel_m,
        "flagged_slip_m": flagged_slip_m(
            t, result.foot_velocity_m_s, result.foot_angular_velocity_rad_s, result.stance, START_S
        ),
        "touchdown_slide_m": None if impact is None else impact.travel_m,
        "contact_stances": early.stances if measured else None,
        "early_touchdowns": early.early if measured else None,
        "early_touchdown_lead_s": early.mean_lead_s,
        "early_touchdown_force_n": early.max_force_n,
        "qp_cap_fraction": qp_cap_fraction(result),
    }
