"""The claims of the paper's section 3 judged on a study run: one :class:`ClaimVerdict` per claim.

Each claim function reads the sweeps it needs from a :class:`~leg_pin.analysis.study.results.StudyResults`,
applies the criteria of :mod:`leg_pin.analysis.study.criteria` and explains the verdict with the
computed quantities (no verdict is written by hand).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ...dynamics.base import CYLINDERS
from ...motion.gait import foot_trajectory
from ._format import mm_text as _mm
from .criteria import (
    FAILS,
    FLAT_RATIO,
    LIFT_RTOL,
    LINEAR_R2,
    MINIMUM_WINDOW_M,
    NEGLIGIBLE_RTOL,
    PARTLY,
    TOUCHDOWN_RTOL,
    UNTESTED,
    ZERO_FORCE_RTOL,
    combine,
    flattening_ratio,
    linear_r2,
    monotonic,
    refined_minimum,
)
from .results import StudyResults, Sweep


@dataclass(frozen=True)
class ClaimVerdict:
    """The verdict on one claim of the paper.

    Attributes:
        claim: Identifier ("1", "2", "3", "4a" ... "4d").
        paper: What the paper says.
        model: What this model gives, with numbers.
        verdict: HOLDS, PARTLY, FAILS or UNTESTED.
        why: The reason, from the computed quantities.
        parts: Name -> True/False of each tested part (None: it could not be tested).
    """

    claim: str
    paper: str
    model: str
    verdict: str
    why: str
    parts: Mapping[str, bool | None]


#: What the paper says, per claim (section 3, as restated in the project's paper notes).
CLAIM_TEXT = {
    "1": "All three cylinders reach their maximum force at the instant of touchdown, independent of the lift height "
    "(Fig. 5).",
    "2": "Straight walking (lift 150 mm, step up to 900 mm): swing cylinder force 0; both planar cylinders' peak "
    "forces increase with the step; the upper one flattens at 700-900 mm.",
    "3": "Lateral walking (lift 200 mm, step up to 250 mm): the swing cylinder's peak force grows almost linearly "
    "with the step and is the largest of the three.",
    "4a": "Fig. 6a, straight, lift 100 mm, step 100-900 mm: eta decreases, flat at 700-900 mm.",
    "4b": "Fig. 6b, straight, step 600 mm, lift 50-300 mm: eta increases with the lift.",
    "4c": "Fig. 7a, lateral, lift 50 mm, step 50-250 mm: eta falls to a minimum near 100 mm, then rises.",
    "4d": "Fig. 7b, lateral, fixed step (100 mm here), lift 50-250 mm: eta increases with the lift.",
}


def claim_1(r: StudyResults) -> ClaimVerdict:
    """Claim 1: every peak at touchdown, independent of the lift (Fig. 5 and the lift sweeps).

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    events, at_td, total = [], 0, 0
    for name in ("fig5_straight", "fig5_lateral"):
        sweep = r.peak_sweeps[name]
        _, pts = sweep.ok()
        for j, cyl in enumerate(CYLINDERS):
            kinds: dict[str, int] = {}
            for p in pts:
                if not p.carries_force[j]:
                    continue
                total += 1
                at_td += int(p.at_touchdown[j])
                kinds[p.peak_event(j)] = kinds.get(p.peak_event(j), 0) + 1
            if kinds:
                where = ", ".join(f"{k} {n}/{sum(kinds.values())}" for k, n in sorted(kinds.items()))
                events.append(f"{sweep.direction} {cyl} {where}")
    spread, swing_ratio = [], []
    for name, sweep in r.peak_sweeps.items():
        if not name.startswith("lift_"):
            continue
        _, pts = sweep.ok()
        if len(pts) < 2:
            continue
        peaks = np.array([p.peak_n for p in pts])
        scale = peaks.max(axis=0)
        force = scale > ZERO_FORCE_RTOL * r.settings.load_n
        spread.append(np.where(force, (peaks.max(axis=0) - peaks.min(axis=0)) / np.where(force, scale, 1.0), 0.0))
        swing_ratio.append(max(float((p.swing_peak_n / np.where(force, p.peak_n, 1.0))[force].max()) for p in pts))
    td = None if total == 0 else at_td == total
    part_td = None if total == 0 else at_td > 0
    max_spread = float(np.max(spread)) if spread else None
    lift_ok = None if max_spread is None else max_spread <= LIFT_RTOL
    parts = {"all peaks at touchdown": td, "independent of the lift": lift_ok}
    verdict = combine(parts)
    if verdict == FAILS and part_td:
        verdict = PARTLY
    model = (
        f"touchdown force within {100 * TOUCHDOWN_RTOL:g} % of the cycle's peak in {at_td} of {total} (cylinder, "
        "step) cases of the Fig. 5 sweeps; instant of the peak sample: "
        + "; ".join(events)
        + (
            f". Over lifts {_mm(min(r.settings.lift_test_lifts_m))}-{_mm(max(r.settings.lift_test_lifts_m))} "
            f"the peaks vary by at most {100 * max_spread:.3g} %; the swing-phase peak is at most "
            f"{100 * max(swing_ratio):.3g} % of the cycle peak"
            if max_spread is not None
            else ""
        )
    )
    lev = r.levers
    why = (
        "the stance load dominates every force and the stance path is level, so each peak sits where the "
        "load's lever ratio is largest along the stance path, which is a pose property, not the touchdown event"
    )
    if "straight_front" in lev and "straight_rear" in lev:
        why += (
            f": in straight walking the lower cylinder's lever (force per N of load) is {lev['straight_front'][1]:.2f} "
            f"at the front end (touchdown) vs {lev['straight_rear'][1]:.2f} at the rear (lift-off), the upper "
            f"cylinder's {lev['straight_front'][0]:.2f} vs {lev['straight_rear'][0]:.2f}"
        )
    if "nominal" in lev and "lateral_side" in lev:
        why += (
            f"; in lateral walking the planar levers are {lev['nominal'][0]:.2f}/{lev['nominal'][1]:.2f} under the "
            f"hip (mid-stance) vs {lev['lateral_side'][0]:.2f}/{lev['lateral_side'][1]:.2f} at the stance ends, and "
            f"the swing cylinder's lever grows with |y| (0 at mid-stance, {abs(lev['lateral_side'][2]):.3f} at "
            f"y = {_mm(0.5 * max(r.settings.fig5_lateral_steps_m))}), equal at touchdown and lift-off"
        )
    why += (
        ". The lift only shapes the unloaded swing phase, whose forces (leg inertia and weight) stay below the "
        "stance forces, so the peaks do not depend on it"
        if lift_ok
        else ". The peaks change with the lift, so the swing phase matters"
    )
    return ClaimVerdict("1", CLAIM_TEXT["1"], model, verdict, why, parts)


def claim_2(r: StudyResults) -> ClaimVerdict:
    """Claim 2: straight walking, swing force 0, planar peaks increasing, the upper one flattening.

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    sweep = r.peak_sweeps["fig5_straight"]
    x, pts = sweep.ok()
    if len(pts) < 3:
        return ClaimVerdict("2", CLAIM_TEXT["2"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    peaks = np.array([p.peak_n for p in pts])
    swing_zero = bool(np.all(peaks[:, 2] <= NEGLIGIBLE_RTOL * peaks[:, :2].max(axis=1)))
    inc = [monotonic(peaks[:, j], True) for j in (0, 1)]
    flat = [flattening_ratio(x, peaks[:, j], 0.7, 0.9) for j in (0, 1)]
    upper_flat = None if flat[0] is None else abs(flat[0]) < FLAT_RATIO
    parts = {
        "swing cylinder force 0": swing_zero,
        "both planar peaks increase with the step": inc[0] and inc[1],
        "upper peak flattens at 700-900 mm": upper_flat,
    }
    fr = ["n/a" if f is None else f"{f:.2f}" for f in flat]
    model = (
        f"max |tau_swing| = {peaks[:, 2].max():.3g} N ({100 * (peaks[:, 2] / peaks[:, :2].max(axis=1)).max():.2g} % of "
        f"the planar peak); upper peak {peaks[0, 0]:.0f} -> {peaks[-1, 0]:.0f} N, lower "
        f"{peaks[0, 1]:.0f} -> {peaks[-1, 1]:.0f} N over {_mm(x[0])}-{_mm(x[-1])} "
        f"({'increasing' if inc[0] else 'not monotonic'} / {'increasing' if inc[1] else 'not monotonic'}); "
        f"slope over 700-900 mm / mean slope: upper {fr[0]}, lower {fr[1]}"
    )
    lower_flat = flat[1] is not None and abs(flat[1]) < FLAT_RATIO
    if swing_zero:
        why = (
            "with phi = 0 the load acts in the leg plane through the hip axis, so the swing cylinder carries "
            f"(almost) nothing (at most {peaks[:, 2].max():.2g} N)"
        )
    else:
        why = f"the swing cylinder carries up to {peaks[:, 2].max():.0f} N"
    last = pts[-1]
    inside = [j for j in (0, 1) if 0.0 < last.peak_stance_fraction[j] < 1.0]
    if inside:
        t_peak = np.array([last.peak_time_s[j] for j in inside])
        x_peak = foot_trajectory(last.spec, t_peak).p[:, last.spec.axis]
        why += (
            f"; at the largest step ({_mm(x[-1])}) the "
            + " and the ".join(
                f"{CYLINDERS[j]} peak lies {100 * last.peak_stance_fraction[j]:.0f} % into the stance (foot at "
                f"x = {_mm(xp)})"
                for j, xp in zip(inside, x_peak, strict=True)
            )
            + ": the load's lever ratio along the level stance path has its maximum there, so longer steps add "
            "little to the peak"
        )
    else:
        why += "; the planar peaks sit at the stance ends, where the load's lever ratio grows with the foot's offset"
    if upper_flat and lower_flat:
        why += "; both planar cylinders flatten alike (the paper singles out the upper one)"
    elif upper_flat is False:
        why += "; the upper peak still grows at the end of the sweep"
    return ClaimVerdict("2", CLAIM_TEXT["2"], model, combine(parts), why, parts)


def claim_3(r: StudyResults) -> ClaimVerdict:
    """Claim 3: lateral walking, swing peak almost linear in the step and the largest.

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    sweep = r.peak_sweeps["fig5_lateral"]
    x, pts = sweep.ok()
    if len(pts) < 3:
        return ClaimVerdict("3", CLAIM_TEXT["3"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    peaks = np.array([p.peak_n for p in pts])
    r2 = linear_r2(x, peaks[:, 2])
    linear = monotonic(peaks[:, 2], True) and r2 >= LINEAR_R2
    planar = peaks[:, :2].max(axis=1)
    largest = bool(np.all(peaks[:, 2] > planar))
    parts = {"swing peak almost linear in the step": linear, "swing force the largest": largest}
    ratio = planar / peaks[:, 2]
    model = (
        f"swing peak {peaks[0, 2]:.0f} -> {peaks[-1, 2]:.0f} N over {_mm(x[0])}-{_mm(x[-1])} (R^2 of a line "
        f"{r2:.5f}); planar peaks {planar.min():.0f}-{planar.max():.0f} N, {ratio.min():.1f}-{ratio.max():.1f} "
        "times the swing peak"
    )
    lev = r.levers
    why = "the swing cylinder only balances the lateral moment of the load about the hip axis, which grows with |y|"
    if "nominal" in lev and "lateral_side" in lev:
        why += (
            f" (lever {abs(lev['lateral_side'][2]):.3f} N/N at y = {_mm(0.5 * max(r.settings.fig5_lateral_steps_m))}, "
            f"from the crank l7 = {_mm(r.params.geometry.l7)})"
            f", while the planar cylinders carry the full vertical load through the stroke amplifier, "
            f"whose force lever is {lev['nominal'][0]:.2f} (upper) and {lev['nominal'][1]:.2f} (lower) N/N under the "
            "hip: the amplifier that multiplies the cylinder stroke divides its force"
        )
    return ClaimVerdict("3", CLAIM_TEXT["3"], model, combine(parts), why, parts)


def _eta(sweep: Sweep):
    x, pts = sweep.ok()
    return x, np.array([p.eta_abs for p in pts]), pts


def _percent_range(values: np.ndarray) -> str:
    lo, hi = f"{100 * values.min():.0f}", f"{100 * values.max():.0f}"
    return f"{lo} %" if lo == hi else f"{lo}-{hi} %"


def _energy_why_straight(pts) -> str:
    stance = np.array([p.leg_abs_stance_J.sum() / p.leg_abs_J.sum() for p in pts])
    neg = np.array([p.leg_negative_J.sum() / p.leg_abs_J.sum() for p in pts])
    net = np.array([abs(p.leg_signed_J.sum()) / p.leg_abs_J.sum() for p in pts])
    return (
        f"{_percent_range(stance)} of PE is spent in stance, where the foot moves level under a vertical load "
        f"(net cylinder work {net.max():.1e} of |PE|) while the two planar cylinders work against each other: "
        f"{_percent_range(neg)} of |PE| is work absorbed by a cylinder driven backwards, which |tau ldot| counts "
        "as spent"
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
        return ClaimVerdict("4a", CLAIM_TEXT["4a"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    dec = monotonic(eta, False)
    ratio = flattening_ratio(x, eta, 0.7, 0.9)
    flat = None if ratio is None else abs(ratio) < FLAT_RATIO
    parts = {"eta decreases with the step": dec, "eta flat at 700-900 mm": flat}
    pe = np.array([4 * p.leg_abs_J.sum() for p in pts])
    model = (
        f"eta = {eta[0]:.3f} at {_mm(x[0])} -> {eta[-1]:.3f} at {_mm(x[-1])} "
        f"({'decreasing at every step' if dec else 'not monotonic'}); slope over 700-900 mm / mean slope = "
        + ("n/a" if ratio is None else f"{ratio:.2f}")
    )
    growth, span = pe[-1] / pe[0], x[-1] / x[0]
    why = (
        f"PE grows {growth:.2f}x ({pe[0]:.0f} J -> {pe[-1]:.0f} J) while the step grows {span:.0f}x, so "
        f"PE/(m g lambda) {'falls' if growth < span else 'does not fall'}; " + _energy_why_straight(pts)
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
        return ClaimVerdict(claim, CLAIM_TEXT[claim], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    inc = monotonic(eta, True)
    parts = {"eta increases with the lift": inc}
    swing = np.array([p.leg_abs_J.sum() - p.leg_abs_stance_J.sum() for p in pts]) * 4
    model = (
        f"eta = {eta[0]:.4f} at {_mm(x[0])} -> {eta[-1]:.4f} at {_mm(x[-1])} lift "
        f"({'+' if eta[-1] >= eta[0] else ''}{100 * (eta[-1] / eta[0] - 1):.1f} %, "
        f"{'increasing at every step' if inc else 'not monotonic'})"
    )
    why = (
        f"only the swing phase depends on the lift: its share of PE (4 legs) goes {swing[0]:.1f} J -> "
        f"{swing[-1]:.1f} J (raising and lowering the leg, both counted since nothing is recovered)"
    )
    if sweep_name == "6b":
        why += f", beside a lift-independent stance part of {4 * pts[0].leg_abs_stance_J.sum():.0f} J"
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
        return ClaimVerdict("4c", CLAIM_TEXT["4c"], f"only {len(pts)} points evaluated", UNTESTED, "", {})
    k = int(np.argmin(eta))
    interior = 0 < k < len(eta) - 1
    x_min = refined_minimum(x, eta) if interior else float(x[k])
    near = bool(interior and abs(x_min - 0.10) <= MINIMUM_WINDOW_M)
    parts = {"interior minimum": interior, "minimum near 100 mm": near}
    pe = np.array([4 * p.leg_abs_J.sum() for p in pts])
    a, b, c = np.polyfit(x, pe, 2)[::-1]
    model = (
        f"eta = {eta[0]:.4f} at {_mm(x[0])}, smallest sample {eta[k]:.4f} at {_mm(x[k])}"
        + (f" (parabola through its neighbours: minimum at {_mm(x_min)})" if interior else " (sweep end)")
        + f", {eta[-1]:.4f} at {_mm(x[-1])}"
    )
    cyl = np.array([p.leg_abs_J for p in pts])
    swing_share = cyl[:, 2] / cyl.sum(axis=1)
    star = math.sqrt(a / c) if a > 0 and c > 0 else None
    why = (
        f"a quadratic fit PE = A + B lambda + C lambda^2 (A = {a:.2f} J, B = {b:.1f} J/m, C = {c:.0f} J/m^2) puts the "
        "minimum of PE/lambda at "
        + ("no positive step (A or C <= 0)" if star is None else f"sqrt(A/C) = {_mm(star)}")
        + f": the balance of the step-independent cost A (lifting the leg {_mm(r.settings.fig7a_lift_m)} and "
        "lowering it, set by the leg's masses) against the lateral cost growing as lambda^2 (the swing cylinder's "
        f"share of PE goes {100 * swing_share[0]:.0f} % -> {100 * swing_share[-1]:.0f} %) fixes where the minimum falls"
    )
    return ClaimVerdict("4c", CLAIM_TEXT["4c"], model, combine(parts), why, parts)


def judge_claims(results: StudyResults) -> list[ClaimVerdict]:
    """One verdict per claim of the paper, computed from the runs."""
    return [
        claim_1(results),
        claim_2(results),
        claim_3(results),
        claim_4a(results),
        lift_claim(results, "4b", "6b"),
        claim_4c(results),
        lift_claim(results, "4d", "7b"),
    ]
