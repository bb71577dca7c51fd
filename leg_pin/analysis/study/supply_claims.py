"""The paper's energy claims 4a-4d judged again with the supply-power index eta_hyd (beyond it).

The paper's eta counts the cylinders' mechanical power |tau ldot|. A valve-controlled cylinder fed
from a constant-pressure supply draws p_s Q instead, Q = A_cap ldot when extending and A_ann |ldot|
when retracting (:mod:`leg_pin.analysis.energy.hydraulics`), whatever its force: the flow follows
the cylinder speeds, not the forces, and the valve throttles the difference p_s Q - tau ldot. Over
a period the net stroke is 0, so the supply energy is p_s V with V = (A_cap + A_ann) / 2 x the
stroke travelled, the oil volume the cylinders sweep. eta_hyd = p_s V / (m g L1) tracks the stroke
rates; a lightly loaded cylinder that moves far (the swing cylinder in lateral walking) costs as
much per stroke as a loaded one, and its throttling, not |tau ldot|, is most of what it draws. A
trend of eta that comes from forces growing along the sweep can therefore flip with eta_hyd.

Each claim is judged with the criteria of the mechanical one
(:mod:`leg_pin.analysis.study.energy_claims`, :mod:`leg_pin.analysis.study.criteria`) applied to
eta_hyd; :func:`judge_supply_claims` gives one :class:`SupplyVerdict` per claim, beside the
mechanical verdict (which it recomputes, unchanged).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._format import mm_text as _mm
from .criteria import (
    FLAT_RATIO,
    MINIMUM_WINDOW_M,
    UNTESTED,
    combine,
    flattening_ratio,
    monotonic,
    refined_minimum,
)
from .energy_claims import claim_4a, claim_4c, lift_claim
from .results import EnergyPoint, StudyResults
from .verdict import CLAIM_TEXT, ClaimVerdict

#: The energy claims and their sweeps.
SUPPLY_CLAIMS = {"4a": "6a", "4b": "6b", "4c": "7a", "4d": "7b"}


@dataclass(frozen=True)
class SupplyVerdict:
    """The verdict on one energy-trend claim with the supply-power index eta_hyd.

    Attributes:
        claim: "4a" ... "4d" (the mechanical claim it repeats).
        paper: What the paper says (:data:`~leg_pin.analysis.study.verdict.CLAIM_TEXT`).
        sweep: The energy sweep ("6a", "6b", "7a", "7b").
        ends_m: The swept value at the sweep's first and last evaluated points [m].
        eta_hyd_ends: eta_hyd there [-].
        eta_ends: The mechanical eta (|tau ldot|) there [-].
        trend: Sign of eta_hyd's change from the first to the last point: +1, -1 or 0.
        eta_trend: The same for the mechanical eta.
        mechanical: The mechanical claim's verdict (as in the claims table).
        verdict: HOLDS, PARTLY, FAILS or UNTESTED with eta_hyd.
        model: What eta_hyd gives, with numbers.
        why: The reason, from the computed supply volumes.
        parts: Name -> True/False of each tested part (None: not testable).
    """

    claim: str
    paper: str
    sweep: str
    ends_m: tuple[float, float]
    eta_hyd_ends: tuple[float, float]
    eta_ends: tuple[float, float]
    trend: int
    eta_trend: int
    mechanical: str
    verdict: str
    model: str
    why: str
    parts: Mapping[str, bool | None]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready record (SI units; keys as the attributes)."""
        return {
            "claim": self.claim,
            "paper": self.paper,
            "sweep": self.sweep,
            "ends_m": list(self.ends_m),
            "eta_hyd_ends": list(self.eta_hyd_ends),
            "eta_ends": list(self.eta_ends),
            "trend": self.trend,
            "eta_trend": self.eta_trend,
            "mechanical": self.mechanical,
            "verdict": self.verdict,
            "model": self.model,
            "why": self.why,
            "parts": dict(self.parts),
        }


def _sign(a: float, b: float) -> int:
    """+1 if b > a, -1 if b < a, 0 if equal (or not comparable)."""
    return int(np.sign(b - a)) if math.isfinite(b - a) else 0


def _signed_percent(a: float, b: float) -> str:
    return f"{'+' if b >= a else ''}{100 * (b / a - 1):.1f} %"


def _volume_cm3(r: StudyResults, pts: list[EnergyPoint]) -> np.ndarray:
    """Per point, the oil volume the four legs' cylinders draw per period, by cylinder [cm^3]."""
    ps = r.settings.cylinder_for(r.params).supply_pa
    return np.array([4e6 * p.supply_J / ps for p in pts])


def _shares(pts: list[EnergyPoint], volume: np.ndarray, j: int) -> tuple[str, str]:
    """Cylinder j's share of the supply volume and of |PE|, first -> last point [%]."""
    v = volume[:, j] / volume.sum(axis=1)
    pe = np.array([p.leg_abs_J[j] / p.leg_abs_J.sum() for p in pts])
    return (
        f"{100 * v[0]:.0f} % -> {100 * v[-1]:.0f} %",
        f"{100 * pe[0]:.0f} % -> {100 * pe[-1]:.0f} %",
    )


def _throttled(hyd: np.ndarray, mech: np.ndarray) -> str:
    """1 - eta / eta_hyd at the sweep's ends: the share of the supply energy the valves throttle."""
    lost = 1.0 - mech / hyd
    return (
        f"the valves throttle {100 * lost[0]:.0f} % -> {100 * lost[-1]:.0f} % of the supply energy "
        "(1 - eta/eta_hyd)"
    )


def _least_per_step(x: np.ndarray, y: np.ndarray) -> tuple[tuple[float, float, float], str]:
    """Quadratic fit y = A + B lambda + C lambda^2 and where y/lambda is least (sqrt(A/C))."""
    a, b, c = (float(v) for v in np.polyfit(x, y, 2)[::-1])
    star = math.sqrt(a / c) if a > 0 and c > 0 else None
    where = (
        "no positive step (A or C <= 0)"
        if star is None
        else f"sqrt(A/C) = {_mm(star)}" + (" (beyond the sweep)" if star > x[-1] else "")
    )
    return (a, b, c), where


def _why_step(r: StudyResults, x, hyd, mech, pts, swing_cylinder: bool) -> str:
    volume = _volume_cm3(r, pts)
    total = volume.sum(axis=1)
    growth, span = total[-1] / total[0], x[-1] / x[0]
    (a, b, c), where = _least_per_step(x, total)
    # "About linear": the quadratic term adds under a tenth of the linear one at the sweep's end.
    shape = "about linearly" if abs(c) * x[-1] < 0.1 * abs(b) else "faster than linearly"
    why = (
        f"the supply energy is p_s V whatever the force: the oil volume V (4 legs, one period) "
        f"grows {growth:.2f}x ({total[0]:.0f} cm^3 -> {total[-1]:.0f} cm^3) while the step grows "
        f"{span:.0f}x, so p_s V/(m g lambda) {'falls' if growth < span else 'does not fall'}; "
        f"a quadratic fit V = A + B lambda + C lambda^2 (A = {a:.0f} cm^3, B = {b:.0f} cm^3/m, "
        f"C = {c:.0f} cm^3/m^2: the stroke grows {shape} with the step, eta_hyd ~ "
        f"p_s (A/lambda + B + C lambda)/(m g)) puts the least V/lambda at {where}"
    )
    if swing_cylinder:
        v_share, pe_share = _shares(pts, volume, 2)
        _, pe_where = _least_per_step(x, np.array([4 * p.leg_abs_J.sum() for p in pts]))
        why += (
            f", while the same fit of PE gives {pe_where}: PE's lambda^2 term is the swing "
            "cylinder's force growing with the step times its speed, and the supply sees only the "
            f"speed; the lightly loaded swing cylinder's share of V goes {v_share}, of |PE| "
            f"{pe_share}"
        )
    return why + "; " + _throttled(hyd, mech)


def _why_lift(r: StudyResults, hyd, mech, pts, swing_cylinder: bool) -> str:
    volume = _volume_cm3(r, pts)
    total = volume.sum(axis=1)
    why = (
        "only the swing phase depends on the lift: raising and lowering the leg adds stroke to the "
        f"planar cylinders, V (4 legs, one period) goes {total[0]:.0f} cm^3 -> {total[-1]:.0f} "
        f"cm^3 ({_signed_percent(total[0], total[-1])}) whatever the force"
    )
    if swing_cylinder:
        v_share, pe_share = _shares(pts, volume, 2)
        why += (
            f"; the lightly loaded swing cylinder's share of V goes {v_share}, of |PE| {pe_share}"
        )
    return why + "; " + _throttled(hyd, mech)


def _verdict(
    r: StudyResults,
    claim: str,
    mechanical: ClaimVerdict,
    judge: Callable[[np.ndarray, np.ndarray, np.ndarray, list[EnergyPoint]], tuple],
) -> SupplyVerdict:
    """The common part: read the sweep, judge eta_hyd with ``judge``, record the ends and signs.

    ``judge(x, hyd, mech, pts)`` returns (parts, model, why).
    """
    name = SUPPLY_CLAIMS[claim]
    x, pts = r.energy_sweeps[name].ok()
    hyd = np.array([p.eta_hydraulic for p in pts])
    mech = np.array([p.eta_abs for p in pts])
    nan = (math.nan, math.nan)
    ends = (float(x[0]), float(x[-1])) if len(pts) else nan
    hyd_ends = (float(hyd[0]), float(hyd[-1])) if len(pts) else nan
    mech_ends = (float(mech[0]), float(mech[-1])) if len(pts) else nan
    if len(pts) < 3:
        parts: Mapping[str, bool | None] = {}
        verdict, model, why = UNTESTED, f"only {len(pts)} points evaluated", ""
    else:
        parts, model, why = judge(x, hyd, mech, pts)
        verdict = combine(parts)
    return SupplyVerdict(
        claim=claim,
        paper=CLAIM_TEXT[claim],
        sweep=name,
        ends_m=ends,
        eta_hyd_ends=hyd_ends,
        eta_ends=mech_ends,
        trend=_sign(*hyd_ends),
        eta_trend=_sign(*mech_ends),
        mechanical=mechanical.verdict,
        verdict=verdict,
        model=model,
        why=why,
        parts=parts,
    )


def supply_claim_4a(r: StudyResults) -> SupplyVerdict:
    """Claim 4a with eta_hyd: decreasing with the step, flat at 700-900 mm (Fig. 6a's sweep).

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """

    def judge(x, hyd, mech, pts):
        dec = monotonic(hyd, False)
        ratio = flattening_ratio(x, hyd, 0.7, 0.9)
        flat = None if ratio is None else abs(ratio) < FLAT_RATIO
        parts = {"eta_hyd decreases with the step": dec, "eta_hyd flat at 700-900 mm": flat}
        model = (
            f"eta_hyd = {hyd[0]:.3f} at {_mm(x[0])} -> {hyd[-1]:.3f} at {_mm(x[-1])} "
            f"({_signed_percent(hyd[0], hyd[-1])}, "
            f"{'decreasing at every step' if dec else 'not monotonic'}); slope over 700-900 mm / "
            "mean slope = " + ("n/a" if ratio is None else f"{ratio:.2f}")
        )
        return parts, model, _why_step(r, x, hyd, mech, pts, swing_cylinder=False)

    return _verdict(r, "4a", claim_4a(r), judge)


def supply_lift_claim(r: StudyResults, claim: str) -> SupplyVerdict:
    """Claims 4b and 4d with eta_hyd: increasing with the lift at every step of the sweep.

    Args:
        r: The study run.
        claim: "4b" (Fig. 6b's sweep) or "4d" (Fig. 7b's).

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """

    def judge(x, hyd, mech, pts):
        inc = monotonic(hyd, True)
        parts = {"eta_hyd increases with the lift": inc}
        model = (
            f"eta_hyd = {hyd[0]:.3f} at {_mm(x[0])} -> {hyd[-1]:.3f} at {_mm(x[-1])} lift "
            f"({_signed_percent(hyd[0], hyd[-1])}, "
            f"{'increasing at every step' if inc else 'not monotonic'})"
        )
        return parts, model, _why_lift(r, hyd, mech, pts, swing_cylinder=claim == "4d")

    return _verdict(r, claim, lift_claim(r, claim, SUPPLY_CLAIMS[claim]), judge)


def supply_claim_4c(r: StudyResults) -> SupplyVerdict:
    """Claim 4c with eta_hyd: an interior minimum near 100 mm (Fig. 7a's sweep).

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """

    def judge(x, hyd, mech, pts):
        k = int(np.argmin(hyd))
        interior = 0 < k < len(hyd) - 1
        x_min = refined_minimum(x, hyd) if interior else float(x[k])
        near = bool(interior and abs(x_min - 0.10) <= MINIMUM_WINDOW_M)
        parts = {"interior minimum": interior, "minimum near 100 mm": near}
        model = (
            f"eta_hyd = {hyd[0]:.3f} at {_mm(x[0])}, smallest sample {hyd[k]:.3f} at {_mm(x[k])}"
            + (
                f" (parabola through its neighbours: minimum at {_mm(x_min)})"
                if interior
                else " (sweep end)"
            )
            + f", {hyd[-1]:.3f} at {_mm(x[-1])} ({_signed_percent(hyd[0], hyd[-1])} end to end)"
        )
        return parts, model, _why_step(r, x, hyd, mech, pts, swing_cylinder=True)

    return _verdict(r, "4c", claim_4c(r), judge)


def judge_supply_claims(results: StudyResults) -> list[SupplyVerdict]:
    """The energy claims 4a-4d judged with eta_hyd, in the order of the claims table."""
    return [
        supply_claim_4a(results),
        supply_lift_claim(results, "4b"),
        supply_claim_4c(results),
        supply_lift_claim(results, "4d"),
    ]
