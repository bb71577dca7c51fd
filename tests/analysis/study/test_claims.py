"""The verdicts of the paper's claims: computed from the runs, and right on synthetic curves of
known answer."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import TrotSpec
from leg_pin.analysis.study import (
    EnergyPoint,
    PeakPoint,
    StudyResults,
    StudySettings,
    Sweep,
    judge_claims,
    run_study,
)
from leg_pin.analysis.study.claims import claim_3, claim_4a, claim_4c, lift_claim
from leg_pin.analysis.study.criteria import (
    FAILS,
    FLAT_RATIO,
    HOLDS,
    PARTLY,
    flattening_ratio,
    refined_minimum,
)
from leg_pin.analysis.study.tables import claims_table
from leg_pin.motion.gait import GaitSpec


def _row(verdicts, claim):
    return next(v for v in verdicts if v.claim == claim)


def test_claims_table_is_computed_from_the_runs(params, baseline, small):
    verdicts = judge_claims(baseline)
    assert [v.claim for v in verdicts] == ["1", "2", "3", "4a", "4b", "4c", "4d"]
    # The numbers in the table are those of the runs.
    x, pts = baseline.energy_sweeps["6a"].ok()
    row = _row(verdicts, "4a")
    assert f"eta = {pts[0].eta_abs:.3f} at 100 mm -> {pts[-1].eta_abs:.3f} at 900 mm" in row.model
    # Changing a parameter changes the table.
    heavier = run_study(params.with_mass_scale(2.0), small, stream=None)
    other = judge_claims(heavier)
    assert claims_table(other) != claims_table(verdicts)
    assert _row(other, "4a").model != row.model
    # Changing a criterion's input changes the verdict: a lateral sweep whose smallest eta is at the
    # first step has no interior minimum.
    narrow = run_study(params, replace(small, fig7a_steps_m=(0.15, 0.2, 0.25)), stream=None)
    assert _row(judge_claims(narrow), "4c").verdict == FAILS


#: The grid of Fig. 7a (lateral steps 50-250 mm every 25 mm) and of Fig. 6a (100-900 mm every 100
#: mm) [m].
STEPS_7A = np.round(np.arange(0.05, 0.2501, 0.025), 6)
STEPS_6A = np.round(np.arange(0.1, 0.9001, 0.1), 6)


def _energy_results(params, name: str, x, eta) -> StudyResults:
    """A study whose energy sweep ``name`` has the index ``eta`` at the values ``x`` (one leg's
    cylinders share PE equally, a quarter of it in stance)."""
    direction = "lateral" if name.startswith("7") else "straight"
    trot = TrotSpec(direction, 0.5, 0.1)
    points = tuple(
        EnergyPoint(
            trot=trot,
            eta_abs=float(e),
            eta_signed=0.0,
            leg_abs_J=np.full(3, float(e)),
            leg_signed_J=np.zeros(3),
            leg_abs_stance_J=np.full(3, 0.25 * float(e)),
            ground_work_J=0.0,
            supply_J=np.zeros(3),
            eta_hydraulic=0.0,
            robot_peak_flow_m3_s=0.0,
            samples=8,
        )
        for e in eta
    )
    variable = "lift_m" if name in ("6b", "7b") else "step_m"
    sweep = Sweep(name, direction, variable, tuple(float(v) for v in x), 0.1, points)
    return StudyResults(
        "synthetic", params, StudySettings(), "hand", {}, {name: sweep}, None, {}, 0.0
    )


def _lateral_peak_results(params, x, swing_n, planar_n: float) -> StudyResults:
    """A study whose Fig. 5 lateral sweep has swing-cylinder peaks ``swing_n`` and planar peaks
    ``planar_n``."""
    points = []
    for step, swing in zip(x, swing_n, strict=True):
        peak = np.array([planar_n, planar_n, float(swing)])
        points.append(
            PeakPoint(
                spec=GaitSpec("lateral", float(step), 0.2, 1.0, 1.0, 1200.0, params.nominal_height),
                peak_n=peak,
                peak_time_s=np.ones(3),
                peak_in_stance=np.ones(3, bool),
                peak_stance_fraction=np.zeros(3),
                touchdown_n=peak,
                liftoff_n=peak,
                swing_peak_n=np.zeros(3),
                stance_min_n=np.zeros(3),
                hydraulics=None,
            )
        )
    sweep = Sweep(
        "fig5_lateral", "lateral", "step_m", tuple(float(v) for v in x), 0.2, tuple(points)
    )
    return StudyResults(
        "synthetic", params, StudySettings(), "hand", {"fig5_lateral": sweep}, {}, None, {}, 0.0
    )


@pytest.mark.parametrize(
    ("minimum_m", "verdict", "near"),
    [(0.10, HOLDS, True), (0.124, HOLDS, True), (0.126, PARTLY, False), (0.065, PARTLY, False)],
)
def test_claim_4c_on_parabolas_with_a_known_minimum(params, minimum_m, verdict, near):
    """eta = 0.2 + 3 (lambda - lambda*)^2: the refined minimum is lambda* exactly; near: within
    25 mm of 100 mm."""
    eta = 0.2 + 3.0 * (STEPS_7A - minimum_m) ** 2
    assert_close(
        refined_minimum(STEPS_7A, eta), minimum_m, atol=1e-12, what="vertex of the parabola"
    )
    result = claim_4c(_energy_results(params, "7a", STEPS_7A, eta))
    assert result.verdict == verdict
    assert result.parts == {"interior minimum": True, "minimum near 100 mm": near}


@pytest.mark.parametrize("eta", [0.2 + STEPS_7A, 0.2 + 3.0 * (STEPS_7A - 0.055) ** 2])
def test_claim_4c_fails_without_an_interior_minimum(params, eta):
    """A rising curve, and a parabola whose smallest sample is the first one (vertex at 55 mm, grid
    50, 75 mm)."""
    result = claim_4c(_energy_results(params, "7a", STEPS_7A, eta))
    assert result.verdict == FAILS and result.parts == {
        "interior minimum": False,
        "minimum near 100 mm": False,
    }


@pytest.mark.parametrize(
    ("swing", "planar_n", "verdict"),
    [
        (lambda x: 200.0 + 4000.0 * x, 8000.0, PARTLY),  # linear, but the planar peaks are larger
        (lambda x: 9000.0 + 4000.0 * x, 8000.0, HOLDS),  # linear and the largest
        (lambda x: 9000.0 + np.exp(40.0 * x), 8000.0, PARTLY),  # the largest, but far from a line
        (lambda x: 200.0 + np.exp(40.0 * x), 1e6, FAILS),  # neither
    ],
)
def test_claim_3_on_synthetic_swing_force_curves(params, swing, planar_n, verdict):
    x = STEPS_7A
    result = claim_3(_lateral_peak_results(params, x, swing(x), planar_n))
    assert result.verdict == verdict, result.parts


@pytest.mark.parametrize(
    ("eta", "verdict", "parts"),
    [
        # Decreasing and levelling off: end slope / mean slope = 0.13 < FLAT_RATIO.
        (lambda x: 1.0 + np.exp(-5.0 * x), HOLDS, (True, True)),
        # Decreasing at a constant rate: the ratio is 1.
        (lambda x: 2.0 - x, PARTLY, (True, False)),
        # Rising: neither part.
        (lambda x: 1.0 + x, FAILS, (False, False)),
    ],
)
def test_claim_4a_on_synthetic_eta_curves(params, eta, verdict, parts):
    ratio = flattening_ratio(STEPS_6A, eta(STEPS_6A), 0.7, 0.9)
    assert (abs(ratio) < FLAT_RATIO) == parts[1]
    result = claim_4a(_energy_results(params, "6a", STEPS_6A, eta(STEPS_6A)))
    assert result.verdict == verdict
    assert tuple(result.parts.values()) == parts


@pytest.mark.parametrize(("claim", "sweep"), [("4b", "6b"), ("4d", "7b")])
def test_lift_claims_need_eta_to_increase_at_every_step(params, claim, sweep):
    lifts = np.round(np.arange(0.05, 0.2501, 0.025), 6)
    rising = 1.0 + lifts**2
    dip = rising.copy()
    dip[4] = dip[3] - 1e-6  # one step down
    assert lift_claim(_energy_results(params, sweep, lifts, rising), claim, sweep).verdict == HOLDS
    assert lift_claim(_energy_results(params, sweep, lifts, dip), claim, sweep).verdict == FAILS
    plateau = rising.copy()
    plateau[4] = plateau[3]  # one step level: not "increasing at every step"
    assert lift_claim(_energy_results(params, sweep, lifts, plateau), claim, sweep).verdict == FAILS


def test_every_verdict_names_the_paper_and_the_model(baseline):
    verdicts = judge_claims(baseline)
    for v in verdicts:
        assert v.paper and v.model and v.why, v
        assert v.verdict.split(" (")[0] in (HOLDS, PARTLY, FAILS, "not evaluated")
