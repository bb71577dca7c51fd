"""The paper's claims 1-3 on peak cylinder forces (Fig. 5, the lift sweeps), judged on a study run.

Each claim function reads the sweeps it needs from a
:class:`~leg_pin.analysis.study.results.StudyResults`, applies the criteria of
:mod:`leg_pin.analysis.study.criteria` and explains the verdict with the computed quantities (no
verdict is written by hand).
"""

from __future__ import annotations

import numpy as np

from ...dynamics.base import CYLINDERS
from ...motion.gait import foot_trajectory
from ._format import mm_text as _mm
from .criteria import (
    FAILS,
    FLAT_RATIO,
    LIFT_RTOL,
    LINEAR_R2,
    NEGLIGIBLE_RTOL,
    PARTLY,
    TOUCHDOWN_RTOL,
    ZERO_FORCE_RTOL,
    combine,
    flattening_ratio,
    linear_r2,
    monotonic,
)
from .results import StudyResults
from .verdict import CLAIM_TEXT, ClaimVerdict, too_few_points


def _touchdown_tally(r: StudyResults) -> tuple[int, int, list[str]]:
    """Claim 1's first part over the Fig. 5 sweeps: the cases peaking at touchdown.

    A case is a force-carrying (cylinder, step) pair.

    Returns:
        (cases at touchdown, cases, one line per sweep and cylinder naming where its peak samples
        lie).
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
                where = ", ".join(
                    f"{k} {n}/{sum(kinds.values())}" for k, n in sorted(kinds.items())
                )
                events.append(f"{sweep.direction} {cyl} {where}")
    return at_td, total, events


def _lift_spread(r: StudyResults) -> tuple[float | None, list[float]]:
    """Claim 1's second part over the lift sweeps: how much the peaks vary with the lift.

    Returns:
        (largest relative spread of a force-carrying cylinder's peak, None without a sweep of 2
        points; per sweep, the largest swing-phase peak relative to the cycle peak).
    """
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
        spread.append(
            np.where(
                force, (peaks.max(axis=0) - peaks.min(axis=0)) / np.where(force, scale, 1.0), 0.0
            )
        )
        swing_ratio.append(
            max(float((p.swing_peak_n / np.where(force, p.peak_n, 1.0))[force].max()) for p in pts)
        )
    return (float(np.max(spread)) if spread else None), swing_ratio


def _claim_1_why(r: StudyResults, lift_ok: bool | None) -> str:
    """Why the peaks sit where they do: the load's lever ratios along the stance path.

    It also states the lift's role.
    """
    lev = r.levers
    why = (
        "the stance load dominates every force and the stance path is level, so each peak sits "
        "where the load's lever ratio is largest along the stance path, which is a pose property, "
        "not the touchdown event"
    )
    if "straight_front" in lev and "straight_rear" in lev:
        why += (
            ": in straight walking the lower cylinder's lever (force per N of load) is "
            f"{lev['straight_front'][1]:.2f} at the front end (touchdown) vs "
            f"{lev['straight_rear'][1]:.2f} at the rear (lift-off), the upper cylinder's "
            f"{lev['straight_front'][0]:.2f} vs {lev['straight_rear'][0]:.2f}"
        )
    if "nominal" in lev and "lateral_side" in lev:
        why += (
            "; in lateral walking the planar levers are "
            f"{lev['nominal'][0]:.2f}/{lev['nominal'][1]:.2f} under the hip (mid-stance) vs "
            f"{lev['lateral_side'][0]:.2f}/{lev['lateral_side'][1]:.2f} at the stance ends, and "
            "the swing cylinder's lever grows with |y| (0 at mid-stance, "
            f"{abs(lev['lateral_side'][2]):.3f} at y = "
            f"{_mm(0.5 * max(r.settings.fig5_lateral_steps_m))}), equal at touchdown and lift-off"
        )
    return why + (
        ". The lift only shapes the unloaded swing phase, whose forces (leg inertia and weight) "
        "stay below the stance forces, so the peaks do not depend on it"
        if lift_ok
        else ". The peaks change with the lift, so the swing phase matters"
    )


def claim_1(r: StudyResults) -> ClaimVerdict:
    """Claim 1: every peak at touchdown, independent of the lift (Fig. 5 and the lift sweeps).

    Args:
        r: The study run.

    Returns:
        The verdict (UNTESTED if fewer than 3 points of the sweep were evaluated).
    """
    at_td, total, events = _touchdown_tally(r)
    max_spread, swing_ratio = _lift_spread(r)
    td = None if total == 0 else at_td == total
    part_td = None if total == 0 else at_td > 0
    lift_ok = None if max_spread is None else max_spread <= LIFT_RTOL
    parts = {"all peaks at touchdown": td, "independent of the lift": lift_ok}
    verdict = combine(parts)
    if verdict == FAILS and part_td:
        verdict = PARTLY
    model = (
        f"touchdown force within {100 * TOUCHDOWN_RTOL:g} % of the cycle's peak in {at_td} of "
        f"{total} (cylinder, step) cases of the Fig. 5 sweeps; instant of the peak sample: "
        + "; ".join(events)
        + (
            ". Over lifts "
            f"{_mm(min(r.settings.lift_test_lifts_m))}-{_mm(max(r.settings.lift_test_lifts_m))} "
            f"the peaks vary by at most {100 * max_spread:.3g} %; the swing-phase peak is at most "
            f"{100 * max(swing_ratio):.3g} % of the cycle peak"
            if max_spread is not None
            else ""
        )
    )
    return ClaimVerdict("1", CLAIM_TEXT["1"], model, verdict, _claim_1_why(r, lift_ok), parts)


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
        return too_few_points("2", len(pts))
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
        f"max |tau_swing| = {peaks[:, 2].max():.3g} N "
        f"({100 * (peaks[:, 2] / peaks[:, :2].max(axis=1)).max():.2g} % of the planar peak); upper "
        f"peak {peaks[0, 0]:.0f} -> {peaks[-1, 0]:.0f} N, lower {peaks[0, 1]:.0f} -> "
        f"{peaks[-1, 1]:.0f} N over {_mm(x[0])}-{_mm(x[-1])} "
        f"({'increasing' if inc[0] else 'not monotonic'} / "
        f"{'increasing' if inc[1] else 'not monotonic'}); slope over 700-900 mm / mean slope: "
        f"upper {fr[0]}, lower {fr[1]}"
    )
    lower_flat = flat[1] is not None and abs(flat[1]) < FLAT_RATIO
    if swing_zero:
        why = (
            "with phi = 0 the load acts in the leg plane through the hip axis, so the swing "
            f"cylinder carries (almost) nothing (at most {peaks[:, 2].max():.2g} N)"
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
                f"{CYLINDERS[j]} peak lies {100 * last.peak_stance_fraction[j]:.0f} % into the "
                f"stance (foot at x = {_mm(xp)})"
                for j, xp in zip(inside, x_peak, strict=True)
            )
            + ": the load's lever ratio along the level stance path has its maximum there, so "
            "longer steps add little to the peak"
        )
    else:
        why += (
            "; the planar peaks sit at the stance ends, where the load's lever ratio grows with "
            "the foot's offset"
        )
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
        return too_few_points("3", len(pts))
    peaks = np.array([p.peak_n for p in pts])
    r2 = linear_r2(x, peaks[:, 2])
    linear = monotonic(peaks[:, 2], True) and r2 >= LINEAR_R2
    planar = peaks[:, :2].max(axis=1)
    largest = bool(np.all(peaks[:, 2] > planar))
    parts = {"swing peak almost linear in the step": linear, "swing force the largest": largest}
    ratio = planar / peaks[:, 2]
    model = (
        f"swing peak {peaks[0, 2]:.0f} -> {peaks[-1, 2]:.0f} N over {_mm(x[0])}-{_mm(x[-1])} "
        f"(R^2 of a line {r2:.5f}); planar peaks {planar.min():.0f}-{planar.max():.0f} N, "
        f"{ratio.min():.1f}-{ratio.max():.1f} times the swing peak"
    )
    lev = r.levers
    why = (
        "the swing cylinder only balances the lateral moment of the load about the hip axis, "
        "which grows with |y|"
    )
    if "nominal" in lev and "lateral_side" in lev:
        why += (
            f" (lever {abs(lev['lateral_side'][2]):.3f} N/N at y = "
            f"{_mm(0.5 * max(r.settings.fig5_lateral_steps_m))}, from the crank l7 = "
            f"{_mm(r.params.geometry.l7)}), while the planar cylinders carry the full vertical "
            f"load through the stroke amplifier, whose force lever is {lev['nominal'][0]:.2f} "
            f"(upper) and {lev['nominal'][1]:.2f} (lower) N/N under the hip: the amplifier that "
            "multiplies the cylinder stroke divides its force"
        )
    return ClaimVerdict("3", CLAIM_TEXT["3"], model, combine(parts), why, parts)
