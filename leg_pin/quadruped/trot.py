"""Quadruped trot: the four feet on the leg gait, the trunk carried so that stance feet do not slip.

Gait. The trot is an :class:`~leg_pin.motion.trot.TrotSpec` (period T, swing T/2 then stance T/2,
step lambda, lift H, stance load, nominal height): the leg cycle of
:func:`leg_pin.motion.gait.foot_trajectory` (paper eq. 105-106; stance: the foot goes back by lambda
relative to the hip with the same parabolic profile). The diagonal pairs alternate: lf + rh run the
cycle from t = 0, rf + lh half a period later (their cycle time is t + T/2), so at every instant
exactly one pair is in stance. Every foot follows the same path in its own hip frame (the hip frames
are parallel to the trunk frame; a right leg is the mirror image of the single leg, so it realises
the path p with the single leg's joint values for the mirrored point S p, S = diag(1, -1, 1)).

Trunk. Level (no rotation), at constant height, the hips' plane at ``height_m - hip_z`` above the
ground z = 0 (so stance feet touch z = 0), moving along the walking direction (+X straight, +Y
lateral). A stance foot is fixed in the world if and only if the trunk's velocity is minus the
stance foot's velocity relative to its hip, so the trunk's motion follows from the stance pair:

    trunk velocity = -v_stance(t),  trunk acceleration = -a_stance(t)   (hip-frame foot velocity
                                                                         and acceleration)

and its position advances by lambda during each stance. Consequences of the paper's parabolic
stance profile (which starts and ends at rest):

* the trunk advances **stop-and-go**: its speed rises from 0 to 2 lambda/(T/2) at mid-stance and
  falls back to 0 at every touchdown of the other pair, twice per period; its acceleration is
  +-4 lambda/(T/2)^2, jumping at every touchdown and mid-stance;
* the trunk travels **2 lambda per period** (two stances of lambda each), and each foot moves 2
  lambda in the world per cycle (lambda relative to the hip during swing plus lambda of trunk
  travel). The energy index of :mod:`leg_pin.analysis.energy` divides by L1 = lambda per period, the
  distance of the single-leg bookkeeping; the distance this trot actually travels is 2 lambda
  (:attr:`TrotMotion.distance_per_period_m`).

With ``trunk="fixed"`` the trunk stays at rest (the paper's fixed-hip single-leg analysis, feet
sliding back on the ground in stance): each leg then is the single leg on the gait.

Instants on a switch. At t = k T/2 one pair touches down while the other lifts off; the trunk's
acceleration and the loads jump there. By default an instant is the state just after it
(right limit): cycle times in [0, T), the landing pair in stance and loaded, the lifting pair at
the start of its swing. With ``left_limit`` the state just before it: cycle times in (0, T], the
lifting pair at the end of its stance (loaded, trunk decelerating), the landing pair at the end of
its swing (unloaded). Both are consistent states of the whole robot; peak searches use both at the
switch instants (:func:`peak_instants`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..errors import TrotError, WorkspaceError
from ..model.quadruped_description import (
    LEG_NAMES,
    MIRROR_Y,
    QuadrupedParameters,
    is_mirrored,
    load_quadruped_parameters,
)
from ..motion.gait import FootTrajectory, GaitSpec, check_workspace, foot_trajectory
from ..motion.trot import TrotSpec
from .clearance import check_clearance

#: Diagonal pairs: pair 0 starts its cycle at t = 0, pair 1 half a period later.
PAIRS = (("lf", "rh"), ("rf", "lh"))
#: Leg -> its pair.
LEG_PAIR = {leg: k for k, pair in enumerate(PAIRS) for leg in pair}
#: Trunk modes: carried without slipping ("moving") or held at rest ("fixed", hips fixed).
TRUNK_MODES = ("moving", "fixed")


@dataclass(frozen=True)
class TrotMotion:
    """The trot at N instants: trunk motion (world) and every foot's motion in its hip frame.

    World frame: Z up, ground at z = 0, origin below the trunk's starting position. The trunk is
    level, so hip-frame and world axes coincide and the ground forces are the same in both.

    Attributes:
        t: Instants, (N,) [s].
        trot: The trot.
        trunk: "moving" or "fixed".
        left_limit: Per instant, True for the state just before it (see the module docstring), (N,).
        trunk_position_m: Trunk origin in the world, (N, 3) [m].
        trunk_velocity_m_s: Its velocity, (N, 3) [m/s].
        trunk_acceleration_m_s2: Its acceleration, (N, 3) [m/s^2].
        feet: Leg -> foot trajectory in its hip frame (``t`` holds the leg's cycle time; f_ground is
            the force of the ground on the foot, (0, 0, load) in stance).
        hips_m: Leg -> hip position in the trunk frame, (3,) [m].
    """

    t: np.ndarray
    trot: TrotSpec
    trunk: str
    left_limit: np.ndarray
    trunk_position_m: np.ndarray
    trunk_velocity_m_s: np.ndarray
    trunk_acceleration_m_s2: np.ndarray
    feet: dict[str, FootTrajectory]
    hips_m: dict[str, np.ndarray]

    def __len__(self) -> int:
        """Number of samples N of the motion."""
        return self.t.shape[0]

    @property
    def distance_per_period_m(self) -> float:
        """Distance the trunk travels per period: 2 lambda when moving, 0 when fixed [m]."""
        return 2.0 * self.trot.step_m if self.trunk == "moving" else 0.0

    def foot_world_m(self, leg: str) -> np.ndarray:
        """Foot position in the world, (N, 3) [m]."""
        return self.trunk_position_m + self.hips_m[leg] + self.feet[leg].p

    def foot_world_velocity_m_s(self, leg: str) -> np.ndarray:
        """Foot velocity in the world, (N, 3) [m/s].

        Level trunk: trunk velocity + hip-frame velocity.
        """
        return self.trunk_velocity_m_s + self.feet[leg].v

    def stance(self) -> np.ndarray:
        """Stance mask per leg, (N, 4) in :data:`LEG_NAMES` order."""
        return np.stack([self.feet[leg].stance for leg in LEG_NAMES], axis=1)


def _instants(t) -> np.ndarray:
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or t.shape[0] == 0:
        raise TrotError(
            f"trot instants must be a scalar or a non-empty 1-D array, got shape {t.shape}"
        )
    bad = ~np.isfinite(t)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise TrotError(f"trot instant {i} is not finite: {float(t[i])!r}")
    return t


def mirrored_trajectory(leg: str, traj: FootTrajectory) -> FootTrajectory:
    """The single leg's foot trajectory realising ``traj`` on ``leg``.

    Args:
        leg: Leg name (one of :data:`~leg_pin.model.quadruped_description.LEG_NAMES`).
        traj: The foot trajectory of that leg in its hip frame.

    Returns:
        ``traj`` itself for a left leg; for a right leg, ``traj`` mirrored in the XZ plane
        (p, v, a, f_ground -> S x, S = diag(1, -1, 1)).
    """
    if not is_mirrored(leg):
        return traj
    return dataclasses.replace(
        traj,
        p=traj.p @ MIRROR_Y,
        v=traj.v @ MIRROR_Y,
        a=traj.a @ MIRROR_Y,
        f_ground=traj.f_ground @ MIRROR_Y,
    )


def check_leg_workspace(leg: str, traj: FootTrajectory, params: QuadrupedParameters) -> None:
    """Raise :class:`WorkspaceError` naming the leg if it cannot follow ``traj`` (hip frame)."""
    try:
        check_workspace(mirrored_trajectory(leg, traj), params.leg)
    except WorkspaceError as exc:
        raise WorkspaceError(
            f"{leg} leg: {exc}",
            sample=exc.sample,
            time_s=exc.time_s,
            foot_m=exc.foot_m,
            limit=exc.limit,
        ) from exc


def _check_nominal_clearance(trot: TrotSpec, params: QuadrupedParameters) -> None:
    """:func:`check_clearance` with every foot at (0, 0, -trot height) in its hip frame."""
    nominal = np.array([[0.0, 0.0, -trot.height_m]])
    check_clearance(
        params,
        {leg: nominal for leg in LEG_NAMES},
        where=(
            f"at the trot's nominal stance (feet at (0, 0, -{trot.height_m:g}) m in their "
            "hip frames)"
        ),
    )


def _leg_foot_trajectory(spec: GaitSpec, tau: np.ndarray, left: np.ndarray) -> FootTrajectory:
    """One leg's foot trajectory at its cycle times ``tau`` [s], left limits where ``left``.

    Args:
        spec: The leg gait of the trot.
        tau: The leg's cycle times, (N,) [s].
        left: Per instant, whether it is the state just before it, (N,).

    Returns:
        :func:`~leg_pin.motion.gait.foot_trajectory`, unloaded and in swing at the left limit of
        the touchdown.
    """
    traj = foot_trajectory(spec, tau)
    # Left limit at tau = T0: the end of the swing. Its p, v, a equal the stance start's (T0 =
    # Ts, see leg_pin.motion.gait); only the load and the phase differ.
    swing_end = left & (tau == spec.swing_s)
    if swing_end.any():
        f = traj.f_ground.copy()
        f[swing_end] = 0.0
        traj = dataclasses.replace(traj, f_ground=f, stance=traj.stance & ~swing_end)
    return traj


def _trunk_motion(
    trot: TrotSpec,
    spec: GaitSpec,
    feet: dict[str, FootTrajectory],
    stance0: np.ndarray,
    cycles: np.ndarray,
    base_z: float,
    moving: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trunk position, velocity and acceleration in the world, each (N, 3) [m, m/s, m/s^2].

    Args:
        trot: The trot.
        spec: Its leg gait.
        feet: Leg -> foot trajectory in its hip frame.
        stance0: Per instant, whether pair 0 is the stance pair, (N,).
        cycles: Whole periods of pair 0 completed before each instant, (N,).
        base_z: Height of the trunk origin above the ground [m].
        moving: Carry the trunk so that stance feet do not slip (else it stays at rest).
    """
    n = stance0.shape[0]
    position = np.zeros((n, 3))
    position[:, 2] = base_z
    velocity = np.zeros((n, 3))
    acceleration = np.zeros((n, 3))
    if moving:
        lead = feet[PAIRS[0][0]]
        other = feet[PAIRS[1][0]]
        stance_foot = {
            name: np.where(stance0[:, None], getattr(lead, name), getattr(other, name))
            for name in "pva"
        }
        velocity = -stance_foot["v"]
        acceleration = -stance_foot["a"]
        # Stances completed before this one: 2 per cycle, plus pair 0's if it is the stance pair
        # now.
        stances = 2.0 * cycles + stance0
        axis = spec.axis
        position[:, axis] = stances * trot.step_m + 0.5 * trot.step_m - stance_foot["p"][:, axis]
    return position, velocity, acceleration


def trot_motion(
    trot: TrotSpec,
    t: npt.ArrayLike,
    params: QuadrupedParameters | None = None,
    trunk: str = "moving",
    left_limit: npt.ArrayLike = False,
    check: bool = True,
) -> TrotMotion:
    """The trot's trunk and foot motion at instants ``t``.

    Args:
        trot: The trot (period, step, lift, load, height).
        t: Instants, scalar or (N,) [s] (any real values; the motion is periodic apart from the
            trunk's advance).
        params: Quadruped parameters, legs included (library default, when omitted: the packaged
            ``quadruped.yaml`` with the packaged leg; a robot of your own must be passed).
        trunk: "moving" (carried so that stance feet do not slip) or "fixed" (at rest).
        left_limit: Bool or (N,) bools: take the state just before the instant instead of just after
            (matters only at switch instants t = k T/2).
        check: Check the legs' clearance at the nominal stance and every foot path against its
            leg's workspace.

    Raises:
        TrotError: Unknown trunk mode, non-finite instants, a non-TrotSpec trot.
        ClearanceError: Legs interfering with the trunk or each other at the nominal stance.
        WorkspaceError: A foot path outside its leg's workspace (leg, time, point, limit).
    """
    if not isinstance(trot, TrotSpec):
        raise TrotError(f"trot must be a leg_pin.motion.trot.TrotSpec, got {trot!r}")
    if trunk not in TRUNK_MODES:
        raise TrotError(f"trunk mode must be one of {TRUNK_MODES}, got {trunk!r}")
    params = params or load_quadruped_parameters()
    t = _instants(t)
    n = t.shape[0]
    left = np.broadcast_to(np.asarray(left_limit, dtype=bool), (n,)).copy()
    if check:
        _check_nominal_clearance(trot, params)
    spec = trot.gait()
    period, half = trot.period_s, spec.swing_s  # swing = stance = T/2
    # Cycle time of pair 0: [0, T) for right limits, (0, T] for left limits.
    tau0 = np.where(left, period - np.mod(-t, period), np.mod(t, period))
    cycles = np.rint((t - tau0) / period)
    stance0 = np.where(left, tau0 > half, tau0 >= half)
    # Pair 1 is in stance exactly when pair 0 is not.
    tau1 = np.where(stance0, tau0 - half, tau0 + half)
    feet = {}
    for leg in LEG_NAMES:
        feet[leg] = _leg_foot_trajectory(spec, tau0 if LEG_PAIR[leg] == 0 else tau1, left)
        if check:
            check_leg_workspace(leg, feet[leg], params)
    position, velocity, acceleration = _trunk_motion(
        trot, spec, feet, stance0, cycles, trot.height_m - params.hip_z, trunk == "moving"
    )
    hips = {leg: params.hip_position(leg) for leg in LEG_NAMES}
    return TrotMotion(t, trot, trunk, left, position, velocity, acceleration, feet, hips)


def peak_instants(trot: TrotSpec, samples: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """Instants for peak searches over one period.

    A uniform grid of right limits plus the left limits at the two switch instants.

    Args:
        trot: The trot.
        samples: Grid instants per period (even, so that the switch t = T/2 is on the grid), >= 2.

    Returns:
        (t [s], left_limit): ``samples`` instants k T/samples (k = 0 .. samples-1, right limits)
        followed by T/2 and T as left limits; each leg's cycle is then sampled on the closed grid
        [0, T] of its own cycle time, touchdown (stance side) and lift-off (stance side) included.

    Raises:
        TrotError: ``samples`` is not an even integer >= 2.
    """
    if (
        isinstance(samples, bool)
        or not isinstance(samples, (int, np.integer))
        or samples < 2
        or samples % 2
    ):
        raise TrotError(f"peak samples per period must be an even integer >= 2, got {samples!r}")
    period = trot.period_s
    grid = np.arange(samples) * (period / samples)
    grid[samples // 2] = 0.5 * period  # exactly the switch instant
    t = np.concatenate([grid, [0.5 * period, period]])
    left = np.zeros(t.shape, dtype=bool)
    left[-2:] = True
    return t, left


def trot_configurations(robot, motion: TrotMotion) -> np.ndarray:
    """Configurations q (N, nq) of the quadruped model along a trot, every loop closed.

    Args:
        robot: The loaded :class:`~leg_pin.model.quadruped.ClosedLoopQuadruped`.
        motion: The trot.
    """
    from ..model.quadruped import quadruped_configuration

    q = quadruped_configuration(robot, {leg: motion.feet[leg].p for leg in LEG_NAMES})
    q = np.atleast_2d(q)
    q[:, :3] = motion.trunk_position_m
    return q
