"""The energy claims 4a-4d judged with the supply-power index eta_hyd: the numbers are those of an
independent computation, the trend follows them, the study uses the leg parameters' cylinder."""

from __future__ import annotations

import json
import re
from dataclasses import replace

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import LEG_COUNT, TrotSpec, trot_energy
from leg_pin.analysis.energy.hydraulics import supply_energy
from leg_pin.analysis.study import (
    EnergyPoint,
    StudyResults,
    StudySettings,
    Sweep,
    judge_claims,
    judge_supply_claims,
    report_markdown,
    run_study,
)
from leg_pin.analysis.study.criteria import FAILS, HOLDS, PARTLY, UNTESTED
from leg_pin.analysis.study.supply_claims import (
    SUPPLY_CLAIMS,
    supply_claim_4a,
    supply_claim_4c,
    supply_lift_claim,
)
from leg_pin.analysis.study.tables import claims_table, supply_claims_table
from leg_pin.hydraulics import CylinderSpec

#: Per claim: the walking direction, and whether the sweep is over the step (else over the lift).
_SWEEPS = {"4a": ("straight", True), "4b": ("straight", False), "4c": ("lateral", True)}
_SWEEPS["4d"] = ("lateral", False)


def _independent_eta_hyd(params, settings: StudySettings, claim: str, value: float) -> float:
    """eta_hyd of one sweep point straight from the energy module: one leg's cylinder rates at the
    quadrature nodes (:func:`trot_energy`), the supply energy with the parameters' cylinder, 4 legs,
    over m g L1."""
    direction, over_step = _SWEEPS[claim]
    fixed = {
        "4a": settings.fig6a_lift_m,
        "4b": settings.fig6b_step_m,
        "4c": settings.fig7a_lift_m,
        "4d": settings.fig7b_step_m,
    }[claim]
    step, lift = (value, fixed) if over_step else (fixed, value)
    trot = TrotSpec(
        direction, step, lift, settings.period_s, settings.load_n, params.nominal_height
    )
    cycle = trot_energy(trot, params, "hand", settings.energy_samples).cycle
    supply = supply_energy(cycle.ldot, cycle.weights, params.hydraulics.cylinder)
    return LEG_COUNT * float(supply.sum()) / (trot.weight * trot.distance_m)


def _grid(settings: StudySettings, claim: str) -> tuple[float, ...]:
    return {
        "4a": settings.fig6a_steps_m,
        "4b": settings.fig6b_lifts_m,
        "4c": settings.fig7a_steps_m,
        "4d": settings.fig7b_lifts_m,
    }[claim]


@pytest.mark.parametrize("claim", ["4a", "4b", "4c", "4d"])
def test_supply_rows_are_the_independent_eta_hyd_at_the_sweep_ends(params, baseline, small, claim):
    row = next(v for v in judge_supply_claims(baseline) if v.claim == claim)
    grid = _grid(small, claim)
    first, last = (_independent_eta_hyd(params, small, claim, x) for x in (grid[0], grid[-1]))
    assert row.ends_m == (grid[0], grid[-1])
    assert_close(row.eta_hyd_ends, [first, last], rtol=1e-9, what=f"eta_hyd at the ends ({claim})")
    # The trend reported is the sign of those numbers' change, and the text shows them.
    assert row.trend == int(np.sign(last - first)) != 0
    assert f"eta_hyd = {first:.3f} at {1000 * grid[0]:.0f} mm" in row.model
    assert f"{last:.3f} at {1000 * grid[-1]:.0f} mm" in row.model
    table = "\n".join(supply_claims_table([row]))
    assert f"end to end {'+ (rises)' if last > first else '- (falls)'}: eta_hyd" in table
    # eta_hyd rising (4b, 4d) cannot hold on a falling curve, nor 4a (falling) on a rising one.
    if claim in ("4b", "4d") and row.verdict == HOLDS:
        assert last > first
    if claim == "4a" and row.verdict in (HOLDS, PARTLY):
        assert last < first
    # The mechanical verdict beside it is the claims table's, unchanged.
    mechanical = next(v for v in judge_claims(baseline) if v.claim == claim)
    assert row.mechanical == mechanical.verdict and row.paper == mechanical.paper
    x, pts = baseline.energy_sweeps[SUPPLY_CLAIMS[claim]].ok()
    assert row.eta_ends == (pts[0].eta_abs, pts[-1].eta_abs)
    assert row.eta_trend == int(np.sign(pts[-1].eta_abs - pts[0].eta_abs))


def test_the_packaged_leg_s_supply_verdicts(baseline):
    """The packaged leg: eta_hyd falls with the step and flattens (4a holds), rises with the lift
    (4b, 4d hold), and falls over the whole lateral sweep: no interior minimum (4c fails)."""
    verdicts = {v.claim: v for v in judge_supply_claims(baseline)}
    assert {k: v.verdict for k, v in verdicts.items()} == {
        "4a": HOLDS,
        "4b": HOLDS,
        "4c": FAILS,
        "4d": HOLDS,
    }
    assert verdicts["4c"].trend == -1 and verdicts["4c"].eta_trend == 1  # the trend flips
    assert json.loads(json.dumps(verdicts["4c"].as_dict()))["eta_hyd_ends"] == list(
        verdicts["4c"].eta_hyd_ends
    )


def test_eta_hyd_follows_the_strokes_not_the_forces(baseline, sensitivity_rows):
    """Doubling every mass changes the forces and eta, not the cylinder rates: nor eta_hyd."""
    heavy = sensitivity_rows[1].results
    for name, sweep in baseline.energy_sweeps.items():
        _, light_pts = sweep.ok()
        _, heavy_pts = heavy.energy_sweeps[name].ok()
        assert_close(
            [p.eta_hydraulic for p in heavy_pts],
            [p.eta_hydraulic for p in light_pts],
            rtol=1e-12,
            what=f"eta_hyd, masses x2 ({name})",
        )
        assert not np.allclose([p.eta_abs for p in heavy_pts], [p.eta_abs for p in light_pts])


def _areas(c: CylinderSpec) -> float:
    return c.cap_area_m2 + c.annulus_area_m2


def test_the_study_uses_the_parameters_cylinder(params, baseline, small):
    wider = params.replace(hydraulics__cylinder__bore_m=0.036)
    cylinder = wider.hydraulics.cylinder
    assert small.cylinder is None and baseline.settings.cylinder == params.hydraulics.cylinder
    settings = replace(small, fig5_straight_steps_m=(0.5,), fig5_lateral_steps_m=(0.15,))
    run = run_study(wider, settings, stream=None)
    assert run.settings.cylinder == cylinder
    # Over a period the net stroke is 0: the supply energy scales with A_cap + A_ann (up to the
    # quadrature's net stroke, whose error weighs the bore-independent A_cap - A_ann: ~1e-9).
    ratio = _areas(cylinder) / _areas(params.hydraulics.cylinder)
    for name, sweep in run.energy_sweeps.items():
        _, pts = sweep.ok()
        _, base = baseline.energy_sweeps[name].ok()
        assert_close(
            [p.eta_hydraulic for p in pts],
            [ratio * p.eta_hydraulic for p in base],
            rtol=1e-7,
            what=f"eta_hyd with a 36 mm bore ({name})",
        )
        assert [p.eta_abs for p in pts] == [p.eta_abs for p in base]  # the mechanical eta is not
    first = run.energy_sweeps["6a"].points[0]
    assert_close(
        first.eta_hydraulic,
        _independent_eta_hyd(wider, settings, "4a", settings.fig6a_steps_m[0]),
        rtol=1e-9,
        what="eta_hyd with the parameters' bore",
    )
    assert "bore 36 mm" in report_markdown(run, judge_claims(run))
    # Settings that name a cylinder override the parameters'.
    named = run_study(wider, replace(settings, cylinder=CylinderSpec()), stream=None)
    assert named.settings.cylinder == CylinderSpec()
    assert_close(
        named.energy_sweeps["6a"].points[0].eta_hydraulic,
        baseline.energy_sweeps["6a"].points[0].eta_hydraulic,
        rtol=1e-12,
        what="eta_hyd with the settings' cylinder",
    )


def _supply_results(params, name: str, x, eta_hyd) -> StudyResults:
    """A study whose energy sweep ``name`` has the supply index ``eta_hyd`` at the values ``x`` (and
    a mechanical eta a tenth of it)."""
    direction = "lateral" if name.startswith("7") else "straight"
    trot = TrotSpec(direction, 0.5, 0.1)
    points = tuple(
        EnergyPoint(
            trot=trot,
            eta_abs=0.1 * float(e),
            eta_signed=0.0,
            leg_abs_J=np.full(3, float(e)),
            leg_signed_J=np.zeros(3),
            leg_abs_stance_J=np.full(3, 0.25 * float(e)),
            ground_work_J=0.0,
            supply_J=np.full(3, 10.0 * float(e)),
            eta_hydraulic=float(e),
            robot_peak_flow_m3_s=0.0,
            samples=8,
        )
        for e in eta_hyd
    )
    variable = "lift_m" if name in ("6b", "7b") else "step_m"
    sweep = Sweep(name, direction, variable, tuple(float(v) for v in x), 0.1, points)
    return StudyResults(
        "synthetic", params, StudySettings(), "hand", {}, {name: sweep}, None, {}, 0.0
    )


STEPS_6A = np.round(np.arange(0.1, 0.9001, 0.1), 6)
STEPS_7A = np.round(np.arange(0.05, 0.2501, 0.025), 6)
LIFTS = np.round(np.arange(0.05, 0.2501, 0.025), 6)


@pytest.mark.parametrize(
    ("eta_hyd", "verdict", "trend"),
    [
        (lambda x: 1.0 + np.exp(-5.0 * x), HOLDS, -1),  # falls and levels off
        (lambda x: 2.0 - x, PARTLY, -1),  # falls at a constant rate: not flat at the end
        (lambda x: 1.0 + x, FAILS, 1),
    ],
)
def test_supply_claim_4a_on_synthetic_curves(params, eta_hyd, verdict, trend):
    row = supply_claim_4a(_supply_results(params, "6a", STEPS_6A, eta_hyd(STEPS_6A)))
    assert (row.verdict, row.trend) == (verdict, trend)
    assert row.eta_hyd_ends == (eta_hyd(STEPS_6A)[0], eta_hyd(STEPS_6A)[-1])


@pytest.mark.parametrize(
    ("eta_hyd", "verdict"),
    [
        (lambda x: 0.2 + 3.0 * (x - 0.10) ** 2, HOLDS),
        (lambda x: 0.2 + 3.0 * (x - 0.175) ** 2, PARTLY),  # interior, but not near 100 mm
        (lambda x: 0.2 + 0.01 / x, FAILS),  # falling: the smallest sample is the last
    ],
)
def test_supply_claim_4c_on_synthetic_curves(params, eta_hyd, verdict):
    assert supply_claim_4c(_supply_results(params, "7a", STEPS_7A, eta_hyd(STEPS_7A))).verdict == (
        verdict
    )


@pytest.mark.parametrize(("claim", "sweep"), [("4b", "6b"), ("4d", "7b")])
def test_supply_lift_claims_need_eta_hyd_to_rise_at_every_step(params, claim, sweep):
    rising = 1.0 + LIFTS**2
    dip = rising.copy()
    dip[4] = dip[3] - 1e-6
    assert supply_lift_claim(_supply_results(params, sweep, LIFTS, rising), claim).verdict == HOLDS
    row = supply_lift_claim(_supply_results(params, sweep, LIFTS, dip), claim)
    assert row.verdict == FAILS and row.trend == 1  # rises end to end, but not at every step
    short = supply_lift_claim(_supply_results(params, sweep, LIFTS[:2], rising[:2]), claim)
    assert short.verdict == UNTESTED and short.eta_hyd_ends == (rising[0], rising[1])


def test_report_adds_the_supply_rows_and_keeps_the_claims_table(baseline):
    verdicts = judge_claims(baseline)
    text = report_markdown(baseline, verdicts)
    assert "\n".join(claims_table(verdicts)) in text  # the mechanical table, unchanged
    assert len([ln for ln in text.splitlines() if re.match(r"\| (1|2|3|4[a-d]) \|", ln)]) == 7
    assert "### The energy claims with supply power (beyond the paper)" in text
    assert "\n".join(supply_claims_table(judge_supply_claims(baseline))) in text
    for claim in SUPPLY_CLAIMS:
        assert f"| {claim} (supply power) |" in text
    assert "changed: claim 4a (partly -> holds), claim 4c (partly -> does not hold)." in text


def test_sensitivity_lists_the_supply_verdicts(baseline, sensitivity_rows):
    text = report_markdown(baseline, judge_claims(baseline), sensitivity_rows)
    assert "With supply power (eta_hyd), per row: baseline 4a holds" in text
    assert "masses x2 4a holds, 4b holds, 4c does not hold, 4d holds" in text
