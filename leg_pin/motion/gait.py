"""Foot trajectory of one leg over a gait cycle (paper section 3, eq. 105-106).

With analytic velocity and acceleration, vectorised over sample instants.

One leg cycle of period T0 + Ts is a swing phase (0 <= t < T0) followed by a stance phase
(T0 <= t <= T0 + Ts). The foot path lies in the hip frame, centred on the nominal stance point
(0, 0, -height). Along the *moving coordinate* s (X for straight walking, Y for lateral walking)
the foot goes from -lambda/2 to +lambda/2 during swing and back during stance; the other
horizontal coordinate stays 0.

Swing (paper eq. 105, 106; T0 = swing duration, lambda = step, H = lift):

    s(t) = -lambda/2 + x(t),  x(t) = 2 lambda t^2 / T0^2                                   t <= T0/2
                              x(t) = lambda/2 + 2 lambda (t - T0/2)/T0 - 2 lambda (t - T0/2)^2/T0^2
    z(t) = -height + z_lift(t),
        z_lift(t) = -H/(2 pi) sin(4 pi t/T0) + 2 H t/T0                                    t <= T0/2
        z_lift(t) =  H/(2 pi) sin(2 pi (2 t - T0)/T0) - 2 H t/T0 + 2 H                     t >  T0/2

Eq. 106 is read with sin(4 pi t/T0) in the first half (the printed sin(2 pi t/T0) does not meet
the second half with continuous velocity). Checked joins (derivation in :func:`cycloid_lift`):
z_lift(0) = 0, z_lift(T0/2) = H (apex), z_lift(T0) = 0, and dz_lift/dt = 0 at all three instants;
the vertical acceleration 8 pi H/T0^2 sin(4 pi t/T0) also vanishes there, so the lift is C2.
The printed second half needs no correction: since sin(2 pi (2t - T0)/T0) = sin(4 pi t/T0), it
is the mirror image z_lift(T0 - t) of the first half.

Stance (not given by the paper): the foot stays at z = -height and s goes back from +lambda/2 to
-lambda/2 with the same parabolic profile over Ts, s(t) = lambda/2 - x_Ts(t - T0); the force of
the ground on the foot is (0, 0, +load). An instant exactly at touchdown (t = T0) belongs to
stance, t = T0 + Ts is the end of stance; instants outside [0, T0 + Ts] are taken modulo the
period.

Continuity (what is true, and what the tests check): p is continuous everywhere; v is continuous
everywhere (the parabolic profile starts and ends at rest, the lift is C1). The acceleration of the
moving coordinate jumps at mid-swing (+4 lambda/T0^2 -> -4 lambda/T0^2) and mid-stance
(-4 lambda/Ts^2 -> +4 lambda/Ts^2); at touchdown it goes from -4 lambda/T0^2 to -4 lambda/Ts^2 and
at the period wrap from +4 lambda/Ts^2 to +4 lambda/T0^2, so it is continuous there only when
T0 = Ts. The ground force jumps from 0 to the load at touchdown and back at lift-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import GaitError, GaitWorkspaceError, PoseWorkspaceError, WorkspaceError
from ..model.kinematics import inverse_kinematics, reachable
from ..model.params import LegParameters, resolve_parameters
from .bounds import MAX_DURATION_S, MAX_LENGTH_M, MAX_LOAD_N, MIN_DURATION_S, Bound, checked_number

#: Walking directions and the index of their moving coordinate in the hip frame (X = 0, Y = 1).
DIRECTIONS = {"straight": 0, "lateral": 1}
#: Most instants of one sampled gait cycle (ten times the default 2001: 0.1 ms apart over the
#: validation case's 2 s); bounds the time and memory of every command that samples a gait.
MAX_INSTANTS = 20_001
#: GaitSpec field -> (what it is, its documented range); see :mod:`leg_pin.motion.bounds`.
GAIT_BOUNDS = {
    "step_m": ("step length lambda", Bound(0.0, MAX_LENGTH_M, "m")),
    "lift_m": ("lift height H", Bound(0.0, MAX_LENGTH_M, "m")),
    "swing_s": ("swing duration T0", Bound(MIN_DURATION_S, MAX_DURATION_S, "s")),
    "stance_s": ("stance duration Ts", Bound(MIN_DURATION_S, MAX_DURATION_S, "s")),
    "load_n": ("stance load", Bound(0.0, MAX_LOAD_N, "N")),
    "height_m": ("nominal stance height", Bound(0.0, MAX_LENGTH_M, "m", lo_open=True)),
}


@dataclass(frozen=True)
class GaitSpec:
    """One leg's gait cycle. Defaults: the paper's validation case (section 3.1).

    Attributes:
        direction: "straight" (moving coordinate X) or "lateral" (moving coordinate Y).
        step_m: Step length lambda [m], in [0, 10] (paper's symbol lambda).
        lift_m: Lift height H of the swing foot [m], in [0, 10] (paper's symbol H).
        swing_s: Swing duration T0 [s], in [1e-3, 1e3] (paper's symbol T0).
        stance_s: Stance duration Ts [s], in [1e-3, 1e3].
        load_n: Vertical force of the ground on the foot during stance [N], in [0, 1e6].
        height_m: Nominal stance height [m], in (0, 10]; the foot path is centred on (0, 0,
            -height_m).

    Raises:
        GaitError: A field that is not a finite number inside its range (:data:`GAIT_BOUNDS`), named
            with its value and the limit.
    """

    direction: str = "lateral"
    step_m: float = 0.10
    lift_m: float = 0.20
    swing_s: float = 1.0
    stance_s: float = 1.0
    load_n: float = 1200.0
    height_m: float = 0.80

    def __post_init__(self) -> None:
        """Validate every field, naming the bad value and the limit it breaks.

        Raises:
            GaitError: A field outside its documented range.
        """
        if not isinstance(self.direction, str) or self.direction not in DIRECTIONS:
            raise GaitError(
                f"gait direction must be one of {sorted(DIRECTIONS)}, got {self.direction!r}"
            )
        for field, (what, bound) in GAIT_BOUNDS.items():
            object.__setattr__(
                self, field, checked_number(getattr(self, field), field, what, bound, GaitError)
            )

    @property
    def period_s(self) -> float:
        """Cycle period T0 + Ts [s]."""
        return self.swing_s + self.stance_s

    @property
    def axis(self) -> int:
        """Index (0 = X, 1 = Y) of the moving coordinate in the hip frame."""
        return DIRECTIONS[self.direction]

    @property
    def nominal_foot_m(self) -> np.ndarray:
        """Centre of the foot path, (0, 0, -height) in the hip frame [m]."""
        return np.array([0.0, 0.0, -self.height_m])


@dataclass(frozen=True)
class FootTrajectory:
    """Foot state at N instants of a gait (hip frame, SI units).

    Attributes:
        t: Sample instants, (N,) [s] (as requested, not reduced modulo the period).
        p: Foot position, (N, 3) [m].
        v: Foot velocity, (N, 3) [m/s].
        a: Foot acceleration, (N, 3) [m/s^2].
        f_ground: Force of the ground on the foot, (N, 3) [N]; (0, 0, load) in stance, 0 in swing.
        stance: True where the sample belongs to the stance phase, (N,).
        spec: The gait that produced the samples.
    """

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    f_ground: np.ndarray
    stance: np.ndarray
    spec: GaitSpec

    def __len__(self) -> int:
        """Number of sample instants N."""
        return self.t.shape[0]


def parabolic(
    u: np.ndarray, duration: float, step: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Paper eq. 105: x(u) from 0 to step over [0, duration], at rest at both ends.

    Constant acceleration +4 step/duration^2 in the first half, -4 step/duration^2 in the second;
    x, dx/du are continuous at the half (x = step/2, dx/du = 2 step/duration).

    Args:
        u: Time since the start of the phase, (N,) in [0, duration] [s].
        duration: Phase duration [s].
        step: Travel (the paper's lambda) [m].

    Returns:
        x [m], dx/du [m/s], d2x/du2 [m/s^2], each (N,).
    """
    first = u <= 0.5 * duration
    w = u - 0.5 * duration
    acc = 4.0 * step / duration**2
    x = np.where(first, 0.5 * acc * u**2, 0.5 * step + 2.0 * step * w / duration - 0.5 * acc * w**2)
    xd = np.where(first, acc * u, 2.0 * step / duration - acc * w)
    xdd = np.where(first, acc, -acc)
    return x, xd, xdd


def parabolic_at(u: float, duration: float, step: float) -> tuple[float, float, float]:
    """:func:`parabolic` at one instant, in float arithmetic (a controller's one step).

    Args:
        u: Time since the start of the phase, in [0, duration] [s].
        duration: Phase duration [s].
        step: Travel [m].

    Returns:
        x [m], dx/du [m/s], d2x/du2 [m/s^2].
    """
    acc = 4.0 * step / (duration * duration)
    if u <= 0.5 * duration:
        return 0.5 * acc * (u * u), acc * u, acc
    w = u - 0.5 * duration
    return (
        0.5 * step + 2.0 * step * w / duration - 0.5 * acc * (w * w),
        (2.0 * step / duration - acc * w),
        -acc,
    )


def cycloid_lift(
    u: np.ndarray, duration: float, lift: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Paper eq. 106 (first half read with sin(4 pi t/T0)): lift z(u) over the swing [0, duration].

    With T = duration, H = lift, omega = 4 pi / T:
        first half  z  = -H/(2 pi) sin(omega u) + 2 H u/T,       z'  = (2H/T)(1 - cos(omega u)),
                    z'' = (8 pi H/T^2) sin(omega u);
        second half z  =  H/(2 pi) sin(2 pi (2u - T)/T) - 2 H u/T + 2 H,
                    z'  = (2H/T)(cos(2 pi (2u - T)/T) - 1),
                    z'' = -(8 pi H/T^2) sin(2 pi (2u - T)/T).
    Joins: z(0) = 0, z'(0) = 0; at u = T/2 both halves give z = H, z' = 0, z'' = 0; z(T) = 0,
    z'(T) = 0, z''(T) = 0. The printed second half is consistent as is (it is z(T - u) of the
    first).

    Args:
        u: Time since lift-off, (N,) in [0, duration] [s].
        duration: Swing duration T0 [s].
        lift: Lift height H [m].

    Returns:
        z_lift [m], dz/du [m/s], d2z/du2 [m/s^2], each (N,).
    """
    first = u <= 0.5 * duration
    omega = 4.0 * np.pi / duration
    # Phase of each half's sine: 4 pi u/T in the first half, 2 pi (2u - T)/T in the second (paper's
    # form).
    angle = np.where(first, omega * u, 2.0 * np.pi * (2.0 * u - duration) / duration)
    sin, cos = np.sin(angle), np.cos(angle)
    rate = 2.0 * lift / duration
    z = np.where(
        first,
        -lift / (2.0 * np.pi) * sin + rate * u,
        lift / (2.0 * np.pi) * sin - rate * u + 2.0 * lift,
    )
    zd = np.where(first, rate * (1.0 - cos), rate * (cos - 1.0))
    zdd = np.where(first, 1.0, -1.0) * (8.0 * np.pi * lift / duration**2) * sin
    return z, zd, zdd


def cycloid_lift_at(u: float, duration: float, lift: float) -> tuple[float, float, float]:
    """:func:`cycloid_lift` at one instant, in float arithmetic (a controller's one step).

    Args:
        u: Time since lift-off, in [0, duration] [s].
        duration: Swing duration T0 [s].
        lift: Lift height H [m].

    Returns:
        z_lift [m], dz/du [m/s], d2z/du2 [m/s^2].
    """
    rate = 2.0 * lift / duration
    peak = 8.0 * math.pi * lift / (duration * duration)
    if u <= 0.5 * duration:
        angle = 4.0 * math.pi / duration * u
        sin = math.sin(angle)
        return -lift / (2.0 * math.pi) * sin + rate * u, rate * (1.0 - math.cos(angle)), peak * sin
    angle = 2.0 * math.pi * (2.0 * u - duration) / duration
    sin = math.sin(angle)
    return (
        lift / (2.0 * math.pi) * sin - rate * u + 2.0 * lift,
        rate * (math.cos(angle) - 1.0),
        -peak * sin,
    )


def phase_time(spec: GaitSpec, t) -> tuple[np.ndarray, np.ndarray]:
    """Reduce instants to one cycle and classify them.

    Instants in [0, period] are kept (t = period is the end of stance); others are taken modulo
    the period, into [0, period).

    Args:
        spec: The gait.
        t: Instants, scalar or (N,) [s], finite.

    Returns:
        (tau, stance): time within the cycle (N,) [s] and the stance mask (N,) (tau >= T0).
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1:
        raise GaitError(f"sample instants must be a scalar or a 1-D array, got shape {t.shape}")
    bad = ~np.isfinite(t)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise GaitError(f"sample instant {i} is not finite: {t[i]!r}")
    period = spec.period_s
    inside = (t >= 0.0) & (t <= period)
    tau = np.where(inside, t, np.mod(t, period))
    return tau, tau >= spec.swing_s


def foot_trajectory(spec: GaitSpec, t) -> FootTrajectory:
    """Foot position, velocity, acceleration and ground force at the instants ``t``.

    Velocity and acceleration are the closed-form time derivatives of the position.

    Args:
        spec: The gait.
        t: Instants, scalar or (N,) [s].

    Returns:
        The :class:`FootTrajectory` (arrays with leading dimension N).
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    tau, stance = phase_time(spec, t)
    swing = ~stance
    t0, ts, step = spec.swing_s, spec.stance_s, spec.step_m

    # Swing: s = -lambda/2 + x_T0(tau); stance: s = lambda/2 - x_Ts(tau - T0). Each profile is
    # evaluated on its own phase only (clipped times elsewhere, discarded by np.where).
    x_sw, xd_sw, xdd_sw = parabolic(np.minimum(tau, t0), t0, step)
    x_st, xd_st, xdd_st = parabolic(np.clip(tau - t0, 0.0, ts), ts, step)
    s = np.where(swing, -0.5 * step + x_sw, 0.5 * step - x_st)
    sd = np.where(swing, xd_sw, -xd_st)
    sdd = np.where(swing, xdd_sw, -xdd_st)

    z, zd, zdd = cycloid_lift(np.minimum(tau, t0), t0, spec.lift_m)
    z = np.where(swing, z, 0.0) - spec.height_m
    zd = np.where(swing, zd, 0.0)
    zdd = np.where(swing, zdd, 0.0)

    n = t.shape[0]
    p, v, a = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    k = spec.axis
    p[:, k], v[:, k], a[:, k] = s, sd, sdd
    p[:, 2], v[:, 2], a[:, 2] = z, zd, zdd
    f_ground = np.zeros((n, 3))
    f_ground[:, 2] = np.where(stance, spec.load_n, 0.0)
    return FootTrajectory(t=t, p=p, v=v, a=a, f_ground=f_ground, stance=stance, spec=spec)


def sample_times(spec: GaitSpec, samples: int) -> np.ndarray:
    """``samples`` equally spaced instants over one period, both ends included.

    Computed as i * period / (samples - 1), so instants such as touchdown are hit exactly when
    they fall on the grid (e.g. t = 1 s for the validation case with 2001 samples).

    Args:
        spec: The gait.
        samples: Number of instants N, an integer in [2, MAX_INSTANTS].

    Returns:
        Instants (N,) [s] from 0 to the period.

    Raises:
        GaitError: ``samples`` is not an integer in [2, :data:`MAX_INSTANTS`].
    """
    if (
        isinstance(samples, bool)
        or not isinstance(samples, (int, np.integer))
        or not 2 <= samples <= MAX_INSTANTS
    ):
        raise GaitError(
            f"number of samples must be an integer in [2, {MAX_INSTANTS}], got {samples!r}"
        )
    return np.arange(samples, dtype=float) * spec.period_s / (samples - 1)


def gait_trajectory(spec: GaitSpec | None = None, samples: int = 2001) -> FootTrajectory:
    """The foot trajectory of ``spec`` (default: the validation case) on :func:`sample_times`."""
    spec = spec or GaitSpec()
    return foot_trajectory(spec, sample_times(spec, samples))


def check_workspace(traj: FootTrajectory, params: LegParameters | None = None) -> None:
    """Raise if any sample of the trajectory leaves the leg's workspace or a cylinder stroke.

    Args:
        traj: The trajectory to check.
        params: Leg parameters (default: the packaged ones).

    Raises:
        GaitWorkspaceError: Naming when (time, phase, sample) and where (foot point) the trajectory
            first leaves the workspace, the limit it breaks, and how long it stays out; a
            :class:`~leg_pin.errors.WorkspaceError` whose ``time_s``, ``foot_m``, ``sample`` and
            ``limit`` (and ``outside``, ``last_time_s``, ...) are there for callers that report per
            point.
    """
    params = resolve_parameters(params)
    ok = reachable(traj.p, params)
    if ok.all():
        return
    outside = np.flatnonzero(~ok)
    i = int(outside[0])
    where = f"foot point {np.round(traj.p[i], 6).tolist()} m outside the workspace"
    limit = None
    try:
        inverse_kinematics(traj.p[i], params, check=True)
    except PoseWorkspaceError as exc:  # "foot point [...] m (angles, lengths), violates <limit>"
        where, limit = exc.detail, exc.limit
    except WorkspaceError as exc:
        where = f"{where}: {exc}"
    raise GaitWorkspaceError(
        sample=i,
        samples=len(traj),
        time_s=float(traj.t[i]),
        last_time_s=float(traj.t[int(outside[-1])]),
        outside=len(outside),
        stance=bool(traj.stance[i]),
        where=where,
        foot_m=traj.p[i].copy(),
        limit=limit,
    )
