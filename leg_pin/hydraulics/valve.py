"""The servo valve: orifice flow through a metering land and the spool's second-order motion.

Both work on numpy arrays of any shape (one entry per cylinder).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .spec import ValveSpec


def signed_root(dp_pa: np.ndarray, laminar_drop_pa: float) -> np.ndarray:
    """The orifice law's sign(dp) sqrt(|dp|), made laminar (linear) below ``laminar_drop_pa``.

    Below the transition drop d_t the root is replaced by the odd cubic
    (dp / sqrt(d_t)) (5/4 - dp^2 / (4 d_t^2)), which meets sign(dp) sqrt(|dp|) with the same value
    and slope at |dp| = d_t and has the finite slope 5 / (4 sqrt(d_t)) at zero.

    Args:
        dp_pa: Pressure drops across the land [Pa], any shape.
        laminar_drop_pa: Transition drop d_t [Pa], > 0.

    Returns:
        The root [sqrt(Pa)], dp's shape.
    """
    dp = np.asarray(dp_pa, dtype=float)
    a = np.abs(dp)
    root = np.sqrt(np.maximum(a, laminar_drop_pa))
    cubic = dp / math.sqrt(laminar_drop_pa) * (1.25 - 0.25 * (dp / laminar_drop_pa) ** 2)
    return np.where(a >= laminar_drop_pa, np.sign(dp) * root, cubic)


def signed_root_slope(dp_pa: np.ndarray, laminar_drop_pa: float) -> np.ndarray:
    """d/d(dp) of :func:`signed_root` [1/sqrt(Pa)], dp's shape (> 0 everywhere)."""
    dp = np.asarray(dp_pa, dtype=float)
    a = np.abs(dp)
    turbulent = 0.5 / np.sqrt(np.maximum(a, laminar_drop_pa))
    laminar = 1.25 / math.sqrt(laminar_drop_pa) * (1.0 - 0.6 * (dp / laminar_drop_pa) ** 2)
    return np.where(a >= laminar_drop_pa, turbulent, laminar)


@lru_cache(maxsize=32)
def _spool_transition(omega: float, zeta: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation of x'' = w^2 (u - x) - 2 z w x' over ``dt``.

    Returns:
        (a, b): (2, 2) and (2, 1), so that [x, x']_next = a [x, x'] + b u.
    """
    a = np.array([[0.0, 1.0], [-(omega**2), -2.0 * zeta * omega]])
    b = np.array([0.0, omega**2])
    # expm of the augmented matrix [[A, b], [0, 0]] by scaling and squaring of a Taylor series.
    m = np.zeros((3, 3))
    m[:2, :2], m[:2, 2] = a * dt, b * dt
    squarings = max(0, math.ceil(math.log2(max(np.abs(m).sum(axis=1).max(), 1e-300) * 2.0)))
    m = m / 2.0**squarings
    e, term = np.eye(3), np.eye(3)
    for k in range(1, 16):
        term = term @ m / k
        e = e + term
    for _ in range(squarings):
        e = e @ e
    return e[:2, :2].copy(), e[:2, 2:].copy()


def spool_transition(valve: ValveSpec, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(a (2, 2), b (2, 1)) of the spool's exact step over ``dt_s``: [x, x']' = a [x, x'] + b u."""
    return _spool_transition(valve.omega_rad_s, valve.damping_ratio, dt_s)


def spool_step(
    valve: ValveSpec,
    spool: np.ndarray,
    spool_rate: np.ndarray,
    command: np.ndarray,
    dt_s: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Advance the spool over ``dt_s`` under a held command, exactly (the spool law is linear).

    The spool stops at its travel, |x| <= 1 (its rate is zeroed there).

    Args:
        valve: The valve.
        spool: Spool positions x [-], in [-1, 1].
        spool_rate: Spool rates x' [1/s].
        command: Commanded spool positions u [-], in [-1, 1] (held over the step).
        dt_s: Step [s], > 0.

    Returns:
        (spool, spool_rate) at the end of the step.
    """
    a, b = _spool_transition(valve.omega_rad_s, valve.damping_ratio, dt_s)
    xv = a @ np.stack((spool, spool_rate)) + b * command
    x, v = xv[0], xv[1]
    if x.max() > 1.0 or x.min() < -1.0:
        v = np.where(np.abs(x) > 1.0, 0.0, v)
        x = np.clip(x, -1.0, 1.0)
    return x, v
