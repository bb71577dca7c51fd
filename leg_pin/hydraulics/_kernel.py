"""The actuator step compiled (numba): the same arithmetic as the numpy step, element by element.

:meth:`leg_pin.hydraulics.HydraulicActuators.step` is written with numpy on (2, n) arrays; at
n = 12 each of its ~60 calls costs more in call overhead than in arithmetic. This kernel runs the
same operations in the same order on one chamber at a time (no fused multiply-adds: numba's
default), so its results equal the numpy step's (tests/hydraulics/test_kernel.py). It is compiled
on first use in each process (no cache on disk: the package may be installed read-only).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=False)
def _root_and_slope(drop: float, lam: float) -> tuple[float, float]:  # pragma: no cover - jitted
    """signed_root and signed_root_slope of :mod:`leg_pin.hydraulics.valve` for one drop."""
    a = abs(drop)
    if a >= lam:
        r = math.sqrt(a)
        return (r if drop >= 0.0 else -r), 0.5 / r
    x = drop / lam
    return drop / math.sqrt(lam) * (1.25 - 0.25 * x * x), 1.25 / math.sqrt(lam) * (
        1.0 - 0.6 * x * x
    )


@njit(cache=False)
def step_kernel(
    p: np.ndarray,
    spool: np.ndarray,
    rate: np.ndarray,
    command: np.ndarray,
    length: np.ndarray,
    length_next: np.ndarray,
    dt: float,
    consts: np.ndarray,
    vol0: np.ndarray,
    spool_ab: np.ndarray,
    out: np.ndarray,
    events: np.ndarray,
) -> int:  # pragma: no cover - jitted
    """One step of n cylinders; returns -1, or the first cylinder whose pressure is not finite.

    Args:
        p: Chamber pressures (2, n) [Pa] (read).
        spool: Spool positions (n,) (read).
        rate: Spool rates (n,) [1/s] (read).
        command: Spool commands (n,).
        length: Lengths at the step's start (n,) [m].
        length_next: Lengths at its end (n,) [m].
        dt: The step [s].
        consts: (k_v, leak, laminar drop, p_s, p_r, A_cap, A_ann, 1 / beta_oil, V_line / beta_line,
            piston leakage, cavitation, relief).
        vol0: Chamber volumes at zero length (2, n) [m^3].
        spool_ab: (a11, a12, a21, a22, b1, b2) of the spool's exact step.
        out: (15, n), written: new pressures (rows 0, 1), net chamber flows (3, 4), supply and
            return flows (5, 6), compression (7, 8), vented (9, 10), cavitated (11, 12), new
            spool position and rate (13, 14).
        events: (2, 2, n) int, incremented: cavitation (0) and relief (1) events per chamber.
    """
    a11, a12, a21, a22, b1, b2 = spool_ab
    n = p.shape[1]
    for i in range(n):
        x = spool[i]
        cross = consts[9] * (p[0, i] - p[1, i])
        q_supply = 0.0
        q_return = 0.0
        for j in range(2):
            r = _chamber(p[j, i], x, j, cross, vol0[j, i], length[i], length_next[i], dt, consts)
            new, q, supply, back, compression, vented, cavitated, event = r
            if not math.isfinite(new):
                return i
            if event == 1:
                events[0, j, i] += 1
            elif event == 2:
                events[1, j, i] += 1
            q_supply += supply
            q_return += back
            out[j, i] = new
            out[3 + j, i] = q
            out[7 + j, i] = compression
            out[9 + j, i] = vented
            out[11 + j, i] = cavitated
        out[5, i] = q_supply
        out[6, i] = q_return
        xn = a11 * x + a12 * rate[i] + b1 * command[i]
        vn = a21 * x + a22 * rate[i] + b2 * command[i]
        if abs(xn) > 1.0:
            vn = 0.0
            xn = 1.0 if xn > 0.0 else -1.0
        out[13, i] = xn
        out[14, i] = vn
    return -1


@njit(cache=False)
def _chamber(
    pj: float,
    x: float,
    j: int,
    cross: float,
    vol0: float,
    length: float,
    length_next: float,
    dt: float,
    consts: np.ndarray,
) -> tuple[float, float, float, float, float, float, float, int]:  # pragma: no cover - jitted
    """One chamber's step (j = 0 cap, 1 annulus): the numpy step's arithmetic on scalars.

    Returns:
        (new pressure, net inflow, its supply and return flows, compression, vented, cavitated,
        event: 0 none, 1 cavitation began, 2 relief began); a non-finite new pressure is
        returned as it is (the caller raises).
    """
    k_v, leak, lam, ps, pr, a_cap, a_ann, inv_oil, line, cross_leak, cav, relief = consts
    e = x if j == 0 else -x
    drop = ps - pj if e > 0.0 else pj - pr
    root, slope = _root_and_slope(drop, lam)
    open_flow = k_v * e * root
    q = open_flow + (leak * (ps + pr) - 2.0 * leak * pj)
    jac = -k_v * abs(e) * slope - 2.0 * leak
    if cross_leak != 0.0:
        q = q - cross if j == 0 else q + cross
    area = a_cap if j == 0 else -a_ann
    g = 1.0 / ((vol0 + area * length) * inv_oil + line)
    gdt = g * dt
    dp = (gdt * q - g * (area * (length_next - length))) / (1.0 - gdt * jac)
    new = pj + dp
    open_end = open_flow + (jac + 2.0 * leak) * dp
    supply = (open_end if e > 0.0 else 0.0) + leak * (ps - pj - dp)
    back = (0.0 if e > 0.0 else -open_end) + leak * (pj + dp - pr)
    compression, vented, cavitated, event = dp / g, 0.0, 0.0, 0
    if new < cav:
        cavitated = (cav - new) / g
        event = 1 if pj > cav else 0
        new = cav
        compression = (new - pj) / g
    elif new > relief:
        vented = (new - relief) / g
        event = 2 if pj < relief else 0
        new = relief
        compression = (new - pj) / g
    return new, q + jac * dp, supply, back + vented / dt, compression, vented, cavitated, event
