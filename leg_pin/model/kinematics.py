"""Analytic position kinematics of the hybrid leg (paper eq. 1-10), vectorised over samples.

Conventions (hip frame = the paper's OXYZ): origin O at the crank pivot, X forward along OC,
Z up, Y left. The planar mechanism lies in the *leg plane*, the XZ plane rolled by phi about X.
In-plane angles (theta1, theta5, alpha, beta, ...) are measured from +X toward the rolled +Z,
as in the paper; psi rotates the leg axis about +Y, so the foot is

    p = R_x(phi) R_y(psi) (0, 0, -4 l cos(theta))                                   (eq. 1)

and psi = 0, phi = 0 points the leg straight down.

Assembly modes: the design puts crank point A on the far side of line OB from C
(sin(theta1 - angle(OB)) > 0) and crank point D below OC (sin(theta5) < 0). Foot points that
would need the other mode (a cylinder past its dead point) are outside the workspace.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._util.samples import sample_array
from ..errors import PoseWorkspaceError, WorkspaceError
from .params import LegParameters, resolve_parameters

#: Names of the mechanism points, as used in :attr:`LegPose.points` and in the URDF frames.
POINT_NAMES = ("O", "A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "M", "N")
#: Cylinder names in the order of the length vector (l2, l4, l8).
CYLINDERS = ("upper", "lower", "swing")
#: Round-off allowance on every limit [m or rad]: a pose computed exactly at a limit (e.g. the
#: inverse kinematics of a stroke end) is still accepted. Far below any physical tolerance.
LIMIT_TOL = 1e-12


@dataclass(frozen=True)
class LegPose:
    """The leg's full position state for N samples (arrays with leading dimension N).

    Attributes:
        foot: Foot point I in the hip frame, shape (N, 3) [m].
        theta: Pantograph half-angle, (N,) [rad].
        psi: Fore/aft swing of the leg axis about +Y, (N,) [rad].
        phi: Hip roll about +X, (N,) [rad].
        theta1: In-plane angle of OA, (N,) [rad].
        theta5: In-plane angle of OD, (N,) [rad].
        theta6: Angle of MK from +Y in the lateral plane (theta6 = phi + pi/2, eq. 9), (N,) [rad].
        lengths: Cylinder lengths (l2, l4, l8) = (AB, CD, KN), shape (N, 3) [m].
        points: Mechanism points O, A, ..., N in the hip frame, each (N, 3) [m].
    """

    foot: npt.NDArray[np.float64]
    theta: npt.NDArray[np.float64]
    psi: npt.NDArray[np.float64]
    phi: npt.NDArray[np.float64]
    theta1: npt.NDArray[np.float64]
    theta5: npt.NDArray[np.float64]
    theta6: npt.NDArray[np.float64]
    lengths: npt.NDArray[np.float64]
    points: dict[str, npt.NDArray[np.float64]]

    @property
    def alpha(self) -> npt.NDArray[np.float64]:
        """In-plane angle of OE (and of rods FGJ, HI), (N,) [rad] (eq. 5)."""
        return 1.5 * np.pi - self.psi + self.theta

    @property
    def beta(self) -> npt.NDArray[np.float64]:
        """In-plane angle of OF (and of rods EGH, JI), (N,) [rad] (eq. 5)."""
        return 1.5 * np.pi - self.psi - self.theta

    def __len__(self) -> int:
        """Number of samples N of the pose."""
        return self.foot.shape[0]


def wrap_angle(angle: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Wrap angles to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def frame_points_in_plane(params: LegParameters) -> dict[str, tuple[float, float]]:
    """Leg-frame points B and C as in-plane (x, z) coordinates [m]."""
    g = params.geometry
    return {
        "B": (g.l6 - g.l3 * np.cos(g.theta3), g.l3 * np.sin(g.theta3)),
        "C": (g.l6, 0.0),
    }


def lateral_points(params: LegParameters, phi: npt.ArrayLike) -> dict[str, npt.NDArray[np.float64]]:
    """Points M (on the hip axis), K (leg frame) and N (body) in the hip frame, each (N, 3) [m]."""
    g = params.geometry
    phi = np.asarray(phi, dtype=float)
    ones = np.ones_like(phi)
    return {
        "M": np.stack([g.x_m * ones, 0.0 * phi, 0.0 * phi], axis=-1),
        "K": np.stack([g.x_m * ones, -g.l7 * np.sin(phi), g.l7 * np.cos(phi)], axis=-1),
        "N": np.stack([g.x_m * ones, g.l10 * ones, g.l9 * ones], axis=-1),
    }


def _plane_to_hip(
    x: npt.NDArray[np.float64], z: npt.NDArray[np.float64], phi: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """Map in-plane (x, z) coordinates to the hip frame: (x, -z sin(phi), z cos(phi))."""
    return np.stack([x, -z * np.sin(phi), z * np.cos(phi)], axis=-1)


def _violations(
    params: LegParameters, pose: LegPose, b_angle: float
) -> list[tuple[npt.NDArray[np.bool_], str]]:
    """Boolean masks (True = violated) with a description of each limit."""
    lim = params.limits
    deg = np.degrees
    t = LIMIT_TOL
    out = [
        (pose.theta < lim.theta_min - t, f"theta >= theta_min = {deg(lim.theta_min):g} deg"),
        (pose.theta > lim.theta_max + t, f"theta <= theta_max = {deg(lim.theta_max):g} deg"),
        (pose.phi < lim.phi_min - t, f"phi >= phi_min = {deg(lim.phi_min):g} deg"),
        (pose.phi > lim.phi_max + t, f"phi <= phi_max = {deg(lim.phi_max):g} deg"),
    ]
    for j, (name, symbol) in enumerate(zip(CYLINDERS, ("l2", "l4", "l8"), strict=True)):
        length = pose.lengths[:, j]
        out.append(
            (
                length < lim.stroke_min - t,
                f"{symbol} ({name} cylinder) >= stroke_min = {lim.stroke_min:g} m",
            )
        )
        out.append(
            (
                length > lim.stroke_max + t,
                f"{symbol} ({name} cylinder) <= stroke_max = {lim.stroke_max:g} m",
            )
        )
    out.append(
        (
            np.sin(pose.theta1 - b_angle) <= 0.0,
            "crank point A on the design side of OB (cylinder AB past its dead point)",
        )
    )
    out.append(
        (np.sin(pose.theta5) >= 0.0, "crank point D below OC (cylinder CD past its dead point)")
    )
    return out


def _describe(pose: LegPose, i: int) -> str:
    deg = np.degrees
    return (
        f"foot point {np.round(pose.foot[i], 6).tolist()} m (theta = {deg(pose.theta[i]):.4f} deg, "
        f"psi = {deg(pose.psi[i]):.4f} deg, phi = {deg(pose.phi[i]):.4f} deg, "
        f"lengths = {np.round(pose.lengths[i], 6).tolist()} m)"
    )


def _raise_first(
    params: LegParameters, pose: LegPose, what: str, labels: Callable[[int], str] | None = None
) -> None:
    b = frame_points_in_plane(params)["B"]
    for mask, limit in _violations(params, pose, float(np.arctan2(b[1], b[0]))):
        if mask.any():
            i = int(np.flatnonzero(mask)[0])
            where = f"sample {i}" if labels is None else labels(i)
            raise PoseWorkspaceError(
                what,
                where,
                f"{_describe(pose, i)}, violates {limit}",
                sample=i,
                foot_m=pose.foot[i].copy(),
                limit=limit,
            )


def pose_from_angles(
    theta: npt.ArrayLike,
    psi: npt.ArrayLike,
    phi: npt.ArrayLike,
    params: LegParameters | None = None,
    check: bool = True,
) -> LegPose:
    """All mechanism points and cylinder lengths from the leg angles (eq. 1, 3-10).

    Args:
        theta: Pantograph half-angle, scalar or (N,) [rad].
        psi: Swing of the leg axis about +Y, scalar or (N,) [rad].
        phi: Hip roll about +X, scalar or (N,) [rad].
        params: Leg parameters (default: the packaged ones).
        check: Raise :class:`WorkspaceError` if any sample breaks a limit.

    Returns:
        The :class:`LegPose` of the N samples.
    """
    params = resolve_parameters(params)
    theta, psi, phi = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(a, dtype=float)) for a in (theta, psi, phi))
    )
    stacked = np.stack([theta, psi, phi], axis=-1)
    sample_array(stacked, 3, "leg angles (theta, psi, phi)")
    g = params.geometry
    alpha = 1.5 * np.pi - psi + theta  # angle of OE (eq. 5)
    beta = 1.5 * np.pi - psi - theta  # angle of OF
    theta5 = wrap_angle(alpha - g.gamma)  # eq. 3
    theta1 = wrap_angle(beta - g.gamma_prime)
    a = (g.l1 * np.cos(theta1), g.l1 * np.sin(theta1))
    d = (g.l5 * np.cos(theta5), g.l5 * np.sin(theta5))
    e = (g.l * np.cos(alpha), g.l * np.sin(alpha))
    f = (g.l * np.cos(beta), g.l * np.sin(beta))
    gx, gz = e[0] + f[0], e[1] + f[1]  # rhombus OFGE
    plane = {
        "O": (0.0 * theta, 0.0 * theta),
        "A": a,
        "D": d,
        "E": e,
        "F": f,
        "G": (gx, gz),
        "H": (2 * gx - e[0], 2 * gz - e[1]),  # EGH straight, |GH| = l
        "J": (2 * gx - f[0], 2 * gz - f[1]),  # FGJ straight, |GJ| = l
        "I": (2 * gx, 2 * gz),  # rhombus GHIJ
    }
    for name, (x, z) in frame_points_in_plane(params).items():
        plane[name] = (x + 0.0 * theta, z + 0.0 * theta)
    names = list(plane)
    hip = _plane_to_hip(
        np.stack([np.asarray(plane[name][0]) for name in names]),
        np.stack([np.asarray(plane[name][1]) for name in names]),
        phi,
    )  # every in-plane point at once: (points, N, 3)
    points = {name: hip[k] for k, name in enumerate(names)}
    points.update(lateral_points(params, phi))
    points = {name: points[name] for name in POINT_NAMES}
    lengths = np.stack(
        [
            np.linalg.norm(points["B"] - points["A"], axis=-1),
            np.linalg.norm(points["C"] - points["D"], axis=-1),
            np.linalg.norm(points["N"] - points["K"], axis=-1),
        ],
        axis=-1,
    )
    pose = LegPose(
        foot=points["I"],
        theta=theta,
        psi=psi,
        phi=phi,
        theta1=theta1,
        theta5=theta5,
        theta6=phi + 0.5 * np.pi,
        lengths=lengths,
        points=points,
    )
    if check:
        _raise_first(params, pose, "leg angles outside the workspace")
    return pose


def inverse_kinematics(
    foot: npt.ArrayLike, params: LegParameters | None = None, check: bool = True
) -> LegPose:
    """Foot point(s) -> leg angles, every mechanism point and the cylinder lengths (eq. 2-10).

    Args:
        foot: Foot point I in the hip frame, shape (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).
        check: Raise :class:`WorkspaceError` naming the first sample that leaves the workspace
            and the limit it breaks. With ``check=False`` out-of-workspace samples are returned
            as computed (use :func:`reachable` to mask them); points with no real solution
            (|p| > 4 l) still raise.

    Returns:
        The :class:`LegPose` (always with a leading sample dimension).
    """
    params = resolve_parameters(params)
    p = sample_array(foot, 3, "foot point")
    reach = 4.0 * params.geometry.l
    r = np.linalg.norm(p, axis=1)
    rho = np.hypot(p[:, 1], p[:, 2])  # = r cos(psi), the leg length projected on YZ
    bad = (r >= reach) | (rho <= 0.0) | (p[:, 2] >= 0.0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        limit = f"0 < |p| < 4 l = {reach:g} m and the foot below the hip (p_z < 0)"
        raise PoseWorkspaceError(
            "foot point outside the workspace",
            f"sample {i}",
            f"foot point {p[i].tolist()} m, needs {limit}",
            sample=i,
            foot_m=p[i].copy(),
            limit=limit,
        )
    theta = np.arccos(r / reach)
    phi = np.arctan2(p[:, 1], -p[:, 2])
    psi = np.arctan2(-p[:, 0], rho)
    pose = pose_from_angles(theta, psi, phi, params, check=False)
    if check:
        _raise_first(params, pose, "foot point outside the workspace")
    return pose


def reachable(foot: npt.ArrayLike, params: LegParameters | None = None) -> npt.NDArray[np.bool_]:
    """Boolean mask (N,) of the foot points inside the workspace (every limit, both modes)."""
    params = resolve_parameters(params)
    p = sample_array(foot, 3, "foot point")
    r = np.linalg.norm(p, axis=1)
    ok = (r < 4.0 * params.geometry.l) & (p[:, 2] < 0.0)
    out = np.zeros(len(p), dtype=bool)
    if ok.any():
        out[ok] = within_limits(inverse_kinematics(p[ok], params, check=False), params)
    return out


def forward_kinematics(
    lengths: npt.ArrayLike, params: LegParameters | None = None, check: bool = True
) -> LegPose:
    """Cylinder lengths (l2, l4, l8) -> foot point and the whole pose.

    Solves the lateral four-bar (eq. 10) for phi and the two crank circles (eq. 7-8) for
    theta1 and theta5 in the design's assembly modes, then eq. 3-5 and 1.

    Args:
        lengths: (l2, l4, l8) = (AB, CD, KN), shape (3,) or (N, 3) [m].
        params: Leg parameters (default: the packaged ones).
        check: Raise if a resulting theta or phi breaks its limit. Lengths outside the stroke
            or that cannot assemble the mechanism always raise.

    Raises:
        WorkspaceError: A length outside the stroke, or a resulting theta or phi outside its
            limits (naming the sample, the value and the limit).
    """
    params = resolve_parameters(params)
    g, lim = params.geometry, params.limits
    lengths = sample_array(lengths, 3, "cylinder lengths (l2, l4, l8)")
    for j, symbol in enumerate(("l2", "l4", "l8")):
        for mask, limit in (
            (lengths[:, j] < lim.stroke_min - LIMIT_TOL, f"stroke_min = {lim.stroke_min:g} m"),
            (lengths[:, j] > lim.stroke_max + LIMIT_TOL, f"stroke_max = {lim.stroke_max:g} m"),
        ):
            if mask.any():
                i = int(np.flatnonzero(mask)[0])
                raise WorkspaceError(
                    f"cylinder length outside its stroke: sample {i}, {symbol} "
                    f"({CYLINDERS[j]} cylinder) = {float(lengths[i, j])!r} m breaks {limit}"
                )
    l2, l4, l8 = lengths.T
    # Lateral four-bar: |N - K(phi)| = l8
    #   <=>  2 l7 (l10 sin(phi) - l9 cos(phi)) = l8^2 - l7^2 - l9^2 - l10^2.
    rho_n = np.hypot(g.l10, g.l9)
    delta = np.arctan2(g.l9, g.l10)
    s = (l8**2 - g.l7**2 - g.l9**2 - g.l10**2) / (2.0 * g.l7 * rho_n)
    # Crank circles: |B - A| = l2 with |OA| = l1; |C - D| = l4 with |OD| = l5.
    bx, bz = frame_points_in_plane(params)["B"]
    ob = np.hypot(bx, bz)
    c1 = (ob**2 + g.l1**2 - l2**2) / (2.0 * g.l1 * ob)
    c5 = (g.l6**2 + g.l5**2 - l4**2) / (2.0 * g.l5 * g.l6)
    for values, what in (
        (s, "lateral four-bar MKNQ"),
        (c1, "crank AOF / cylinder AB"),
        (c5, "crank ODE / cylinder CD"),
    ):
        bad = np.abs(values) > 1.0
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise WorkspaceError(
                f"cylinder lengths {lengths[i].tolist()} m (sample {i}) cannot assemble the {what}"
            )
    phi = delta + np.arcsin(s)
    theta1 = np.arctan2(bz, bx) + np.arccos(c1)
    theta5 = -np.arccos(c5)
    alpha = theta5 + g.gamma
    beta = theta1 + g.gamma_prime
    theta = 0.5 * wrap_angle(alpha - beta)
    psi = wrap_angle(1.5 * np.pi - (beta + theta))
    pose = pose_from_angles(theta, psi, phi, params, check=False)
    if check:
        _raise_first(params, pose, "cylinder lengths outside the workspace")
    return pose


def within_limits(pose: LegPose, params: LegParameters | None = None) -> npt.NDArray[np.bool_]:
    """Boolean mask (N,) of the samples of ``pose`` that respect every limit and mode."""
    params = resolve_parameters(params)
    b = frame_points_in_plane(params)["B"]
    ok = np.ones(len(pose), dtype=bool)
    for mask, _ in _violations(params, pose, float(np.arctan2(b[1], b[0]))):
        ok &= ~mask
    return ok
