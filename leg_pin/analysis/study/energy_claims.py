"""The paper's claims on the energy index eta (4a-4d, Fig. 6 and 7), judged on a study run.

As :mod:`leg_pin.analysis.study.force_claims`: the sweeps of a
:class:`~leg_pin.analysis.study.results.StudyResults`, the criteria of
:mod:`leg_pin.analysis.study.criteria`, the verdict explained with the computed quantities.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ._format import mm_text as _mm
from .criteria import (
    FLAT_RATIO,
    MINIMUM_WINDOW_M,
    combine,
    flattening_ratio,
    monotonic,
    refined_minimum,
)
from .results import EnergyPoint, StudyResults, Sweep
from .verdict import CLAIM_TEXT, ClaimVerdict, too_few_points


def _eta(sweep: Sweep) -> tuple[np.ndarray, np.ndarray, list[EnergyPoint]]:
    x, pts = sweep.ok()
    return x, np.array([p.eta_abs for p in pts]), pts


def _percent_range(values: np.ndarray) -> str:
    lo, hi = f"{100 * values.min():.0f}", f"{100 * values.max():.0f}"
    return f"{lo} %" if lo == hi else f"{lo}-{hi} %"


def _energy_why_straight(pts: Sequence[EnergyPoint]) -> str:
    stance = np.array([p.leg_abs_stance_J.sum() / p.leg_abs_J.sum() for p in pts])
    neg = np.array([p.leg_negative_J.sum() / p.leg_abs_J.sum() for p in pts])
    net = np.array([abs(p.leg_signed_J.sum()) / p.leg_abs_J.sum() for p in pts])
    return (
        f"{_percent_range(stance)} of PE is spent in stance, where the foot moves level under a "
        f"vertical load (net cylinder work {net.max():.1e} of |PE|) while the two planar cylinders "
        f"work against each other: {_percent_range(neg)} of |PE| is work absorbed by a cylinder "
        "driven backwards, which |tau ldot| counts as spent"
    )


def claim_4a(r: StudyResults) -> ClaimVerdict:
    """Claim 4a: Fig. 6a, eta decreasing with the step and flat at 700-900 mm.

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    x, eta, pts = _eta(r.energy_sweeps["6a"])
    if len(pts) < 3:
        return too_few_points("4a", len(pts))
    dec = monotonic(eta, False)
    ratio = flattening_ratio(x, eta, 0.7, 0.9)
    flat = None if ratio is None else abs(ratio) < FLAT_RATIO
    parts = {"eta decreases with the step": dec, "eta flat at 700-900 mm": flat}
    pe = np.array([4 * p.leg_abs_J.sum() for p in pts])
    model = (
        f"eta = {eta[0]:.3f} at {_mm(x[0])} -> {eta[-1]:.3f} at {_mm(x[-1])} "
        f"({'decreasing at every step' if dec else 'not monotonic'}); slope over 700-900 mm / mean "
        "slope = " + ("n/a" if ratio is None else f"{ratio:.2f}")
    )
    growth, span = pe[-1] / pe[0], x[-1] / x[0]
    why = (
        f"PE grows {growth:.2f}x ({pe[0]:.0f} J -> {pe[-1]:.0f} J) while the step grows "
        f"{span:.0f}x, so PE/(m g lambda) {'falls' if growth < span else 'does not fall'}; "
        + _energy_why_straight(pts)
    )
    if flat is False:
        why += "; PE's growth does not level off enough for eta to flatten at the end of the sweep"
    return ClaimVerdict("4a", CLAIM_TEXT["4a"], model, combine(parts), why, parts)


def lift_claim(r: StudyResults, claim: str, sweep_name: str) -> ClaimVerdict:
    """Claims 4b and 4d: eta increasing with the lift at every step of the sweep.

    Args:
        r: The study run.
        claim: "4b" or "4d".
        sweep_name: Its energy sweep ("6b" or "7b").

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    x, eta, pts = _eta(r.energy_sweeps[sweep_name])
    if len(pts) < 3:
        return too_few_points(claim, len(pts))
    inc = monotonic(eta, True)
    parts = {"eta increases with the lift": inc}
    swing = np.array([p.leg_abs_J.sum() - p.leg_abs_stance_J.sum() for p in pts]) * 4
    model = (
        f"eta = {eta[0]:.4f} at {_mm(x[0])} -> {eta[-1]:.4f} at {_mm(x[-1])} lift "
        f"({'+' if eta[-1] >= eta[0] else ''}{100 * (eta[-1] / eta[0] - 1):.1f} %, "
        f"{'increasing at every step' if inc else 'not monotonic'})"
    )
    why = (
        f"only the swing phase depends on the lift: its share of PE (4 legs) goes {swing[0]:.1f} J "
        f"-> {swing[-1]:.1f} J (raising and lowering the leg, both counted since nothing is "
        "recovered)"
    )
    if sweep_name == "6b":
        why += (
            f", beside a lift-independent stance part of {4 * pts[0].leg_abs_stance_J.sum():.0f} J"
        )
    return ClaimVerdict(claim, CLAIM_TEXT[claim], model, combine(parts), why, parts)


def claim_4c(r: StudyResults) -> ClaimVerdict:
    """Claim 4c: Fig. 7a, eta with an interior minimum near 100 mm.

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    x, eta, pts = _eta(r.energy_sweeps["7a"])
    if len(pts) < 3:
        return too_few_points("4c", len(pts))
    k = int(np.argmin(eta))
    interior = 0 < k < len(eta) - 1
    x_min = refined_minimum(x, eta) if interior else float(x[k])
    near = bool(interior and abs(x_min - 0.10) <= MINIMUM_WINDOW_M)
    parts = {"interior minimum": interior, "minimum near 100 mm": near}
    pe = np.array([4 * p.leg_abs_J.sum() for p in pts])
    a, b, c = np.polyfit(x, pe, 2)[::-1]
    model = (
        f"eta = {eta[0]:.4f} at {_mm(x[0])}, smallest sample {eta[k]:.4f} at {_mm(x[k])}"
        + (
            f" (parabola through its neighbours: minimum at {_mm(x_min)})"
            if interior
            else " (sweep end)"
        )
        + f", {eta[-1]:.4f} at {_mm(x[-1])}"
    )
    cyl = np.array([p.leg_abs_J for p in pts])
    swing_share = cyl[:, 2] / cyl.sum(axis=1)
    star = math.sqrt(a / c) if a > 0 and c > 0 else None
    why = (
        f"a quadratic fit PE = A + B lambda + C lambda^2 (A = {a:.2f} J, B = {b:.1f} J/m, C = "
        f"{c:.0f} J/m^2) puts the minimum of PE/lambda at "
        + ("no positive step (A or C <= 0)" if star is None else f"sqrt(A/C) = {_mm(star)}")
        + ": the balance of the step-independent cost A (lifting the leg "
        f"{_mm(r.settings.fig7a_lift_m)} and lowering it, set by the leg's masses) against the "
        "lateral cost growing as lambda^2 (the swing cylinder's share of PE goes "
        f"{100 * swing_share[0]:.0f} % -> {100 * swing_share[-1]:.0f} %) fixes where the minimum "
        "falls"
    )
    return ClaimVerdict("4c", CLAIM_TEXT["4c"], model, combine(parts), why, parts)
