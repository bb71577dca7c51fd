"""The study of the paper's Fig. 5-7: sweeps, per-point failures, verdicts computed from the runs, report."""

from __future__ import annotations

import io
import re
from dataclasses import replace

import numpy as np
import pytest
from helpers import assert_close

import leg_pin.analysis.study.figures as figures
from leg_pin.analysis.energy import PointFailure, TrotSpec
from leg_pin.analysis.study import (
    FIGURES,
    REPORT_NAME,
    EnergyPoint,
    PeakPoint,
    StudyResults,
    StudySettings,
    Sweep,
    energy_sweeps,
    judge_claims,
    peak_sweeps,
    report_markdown,
    robust_claims,
    run_study,
    sensitivity_study,
    write_report,
)
from leg_pin.analysis.study._progress import Progress
from leg_pin.analysis.study.claims import claim_3, claim_4a, claim_4c, lift_claim
from leg_pin.analysis.study.criteria import (
    FAILS,
    FLAT_RATIO,
    HOLDS,
    LINEAR_R2,
    PARTLY,
    UNTESTED,
    combine,
    flattening_ratio,
    linear_r2,
    refined_minimum,
)
from leg_pin.analysis.study.tables import claims_table, failure_lines
from leg_pin.cli import main as leg_pin_main
from leg_pin.dynamics import get_model
from leg_pin.motion.gait import GaitSpec


def study_main(argv):
    """``leg-pin study ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["study", *argv])


#: A small version of the study (coarse sweeps, few samples) to keep the tests fast.
SMALL = StudySettings(
    peak_samples=201,
    energy_samples=128,
    fig5_straight_steps_m=(0.1, 0.3, 0.5, 0.7, 0.9),
    fig5_lateral_steps_m=(0.05, 0.15, 0.25),
    lift_test_lifts_m=(0.05, 0.20),
    lift_test_straight_steps_m=(0.5,),
    lift_test_lateral_steps_m=(0.15,),
    fig6a_steps_m=(0.1, 0.3, 0.5, 0.7, 0.9),
    fig6b_lifts_m=(0.05, 0.15, 0.30),
    fig7a_steps_m=(0.05, 0.075, 0.10, 0.15, 0.25),
    fig7b_lifts_m=(0.05, 0.15, 0.25),
    convergence=False,
)


@pytest.fixture(scope="module")
def baseline(params):
    return run_study(params, SMALL, stream=None)


def test_out_of_workspace_points_are_reported_per_point_and_the_sweep_completes(params):
    settings = replace(SMALL, fig6a_steps_m=(0.3, 1.6, 0.6), fig7a_steps_m=(0.05, 0.6, 0.10))
    sweeps = energy_sweeps(params, settings, get_model("hand", params))
    # 1.6 m straight: beyond the leg's reach 4 l; 0.6 m lateral: hip roll beyond its 15 deg limit.
    for name, bad_index, limit in (("6a", 1, "< 4 l = 1.04 m"), ("7a", 1, "violates phi >= phi_min = -15 deg")):
        points = sweeps[name].points
        failure = points[bad_index]
        assert isinstance(failure, PointFailure)
        assert failure.index == bad_index and failure.reason == "workspace"
        assert limit in failure.message, failure.message
        assert failure.time_s is not None and failure.foot_m is not None
        assert [isinstance(p, PointFailure) for p in points] == [i == bad_index for i in range(3)]
        assert all(p.eta_abs > 0 for p in points if not isinstance(p, PointFailure))
    listed = run_study(params, replace(settings, fig5_lateral_steps_m=(0.05, 0.9, 0.25)), stream=None).failures()
    assert {(name, value) for name, value, _ in listed} == {("fig5_lateral", 0.9), ("6a", 1.6), ("7a", 0.6)}
    text = "\n".join(failure_lines(run_study(params, settings, stream=None)))
    assert "6a, value 1600 mm (point 1)" in text and "7a, value 600 mm (point 1)" in text


def test_sweeps_agree_between_hand_and_pinocchio_models(params):
    settings = replace(SMALL, fig6a_steps_m=(0.5,), fig6b_lifts_m=(0.2,), fig7a_steps_m=(0.15,), fig7b_lifts_m=(0.15,))
    hand = energy_sweeps(params, settings, get_model("hand", params))
    pin = energy_sweeps(params, settings, get_model("pinocchio", params), per_point=True)
    for name in ("6a", "6b", "7a", "7b"):
        (a,), (b,) = hand[name].points, pin[name].points
        assert_close(b.eta_abs, a.eta_abs, rtol=1e-6, what=f"eta {name}")
        assert_close(b.eta_hydraulic, a.eta_hydraulic, rtol=1e-6, what=f"eta_hyd {name}")


def test_lift_height_only_changes_the_swing_phase(baseline):
    """The stance path does not depend on H, so stance forces (touchdown, lift-off) must not either."""
    for name, sweep in baseline.peak_sweeps.items():
        if not name.startswith("lift_"):
            continue
        _, points = sweep.ok()
        assert len(points) == len(SMALL.lift_test_lifts_m)
        for p in points[1:]:
            assert_close(p.touchdown_n, points[0].touchdown_n, rtol=1e-12, what=f"{name} touchdown force")
            assert_close(p.liftoff_n, points[0].liftoff_n, rtol=1e-12, what=f"{name} lift-off force")
            assert_close(p.stance_min_n, points[0].stance_min_n, rtol=1e-12, what=f"{name} stance minimum")
        swing = [p.swing_peak_n.max() for p in points]
        assert swing[-1] > swing[0]  # but the swing phase does feel the lift


def test_peak_points_are_consistent_with_the_samples(params):
    dyn = get_model("hand", params)
    sweeps = peak_sweeps(params, replace(SMALL, fig5_straight_steps_m=(0.5,), fig5_lateral_steps_m=(0.2,)), dyn)
    for name in ("fig5_straight", "fig5_lateral"):
        (point,) = sweeps[name].points
        t, tau, _ = point.series
        mag = np.abs(tau)
        assert_close(point.peak_n, mag.max(axis=0), rtol=0.0, what="peak")
        itd = int(np.flatnonzero(np.isclose(t, point.spec.swing_s))[0])
        assert_close(point.touchdown_n, mag[itd], rtol=0.0, what="touchdown")
        for j in range(3):
            if point.carries_force[j]:
                assert point.at_touchdown[j] == (mag[itd, j] >= 0.99 * mag[:, j].max())


def _row(verdicts, claim):
    return next(v for v in verdicts if v.claim == claim)


def test_claims_table_is_computed_from_the_runs(params, baseline):
    verdicts = judge_claims(baseline)
    assert [v.claim for v in verdicts] == ["1", "2", "3", "4a", "4b", "4c", "4d"]
    # The numbers in the table are those of the runs.
    x, pts = baseline.energy_sweeps["6a"].ok()
    row = _row(verdicts, "4a")
    assert f"eta = {pts[0].eta_abs:.3f} at 100 mm -> {pts[-1].eta_abs:.3f} at 900 mm" in row.model
    # Changing a parameter changes the table.
    heavier = run_study(params.with_mass_scale(2.0), SMALL, stream=None)
    other = judge_claims(heavier)
    assert claims_table(other) != claims_table(verdicts)
    assert _row(other, "4a").model != row.model
    # Changing a criterion's input changes the verdict: a lateral sweep whose smallest eta is at the
    # first step has no interior minimum.
    narrow = run_study(params, replace(SMALL, fig7a_steps_m=(0.15, 0.2, 0.25)), stream=None)
    assert _row(judge_claims(narrow), "4c").verdict == FAILS


def test_sensitivity_rows_and_report(params, tmp_path):
    variants = [("baseline", params), ("masses x2", params.with_mass_scale(2.0))]
    rows = sensitivity_study(params, SMALL, "hand", jobs=2, stream=None, variants=variants)
    assert [r.label for r in rows] == ["baseline", "masses x2"]
    same = sensitivity_study(params, SMALL, "hand", jobs=1, stream=None, variants=variants[:1])
    assert [v.verdict for v in same[0].verdicts] == [v.verdict for v in rows[0].verdicts]
    robust = robust_claims(rows)
    assert set(robust) == {"1", "2", "3", "4a", "4b", "4c", "4d"}
    results = run_study(params, SMALL, stream=None)
    text = report_markdown(results, judge_claims(results), rows, FIGURES, {"all": 1.0})
    table = [line for line in text.splitlines() if re.match(r"\| (1|2|3|4[a-d]) \|", line)]
    assert len(table) == 7  # one row per claim
    assert "| masses x2 |" in text and "Robust (same verdict in every row)" in text
    path = tmp_path / "report.md"
    write_report(path, text)
    assert path.read_text().rstrip("\n") == text.rstrip("\n")
    assert not [p for p in tmp_path.iterdir() if p.name != "report.md"]  # no temporary file left


def test_progress_is_shown_only_for_long_stages():
    quiet, shown = io.StringIO(), io.StringIO()
    p = Progress("short", 3, quiet, delay_s=60.0)
    for _ in range(3):
        p.advance()
    p.finish()
    assert quiet.getvalue() == ""
    p = Progress("long", 3, shown, delay_s=0.0, interval_s=0.0)
    for _ in range(3):
        p.advance(note="x")
    assert shown.getvalue().splitlines()[-1].startswith("long: 3/3 (x)")


def test_study_cli_writes_labelled_figures_and_the_report(tmp_path, monkeypatch, capsys):
    labels = []
    save = figures.save_figure

    def recording_save(fig, path):
        for ax in fig.axes:
            labels.append((path.name, ax.get_xlabel(), ax.get_ylabel()))
        save(fig, path)

    monkeypatch.setattr(figures, "save_figure", recording_save)
    out = tmp_path / "study"
    args = ["--out", str(out), "--no-sensitivity", "--no-convergence", "--peak-samples", "101"]
    assert study_main([*args, "--energy-samples", "64", "--quiet"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([*FIGURES.values(), REPORT_NAME])
    assert labels and all(re.search(r"\[.+\]", x) and re.search(r"\[.+\]", y) for _, x, y in labels), labels
    assert "claim 4a:" in capsys.readouterr().out
    # Bad input: clear error, nothing written.
    bad = tmp_path / "bad"
    assert study_main(["--out", str(bad), "--energy-samples", "60", "--quiet"]) == 2
    assert "multiple of 8" in capsys.readouterr().err
    assert not bad.exists()


# Verdicts on synthetic curves whose answer is known by construction. Each builder puts one curve
# into an otherwise minimal StudyResults; the claim functions read only the sweep they judge.

#: The grid of Fig. 7a (lateral steps 50-250 mm every 25 mm) and of Fig. 6a (100-900 mm every 100 mm) [m].
STEPS_7A = np.round(np.arange(0.05, 0.2501, 0.025), 6)
STEPS_6A = np.round(np.arange(0.1, 0.9001, 0.1), 6)


def _energy_results(params, name: str, x, eta) -> StudyResults:
    """A study whose energy sweep ``name`` has the index ``eta`` at the values ``x`` (one leg's cylinders
    share PE equally, a quarter of it in stance)."""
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
    return StudyResults("synthetic", params, StudySettings(), "hand", {}, {name: sweep}, None, {}, 0.0)


def _lateral_peak_results(params, x, swing_n, planar_n: float) -> StudyResults:
    """A study whose Fig. 5 lateral sweep has swing-cylinder peaks ``swing_n`` and planar peaks ``planar_n``."""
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
    sweep = Sweep("fig5_lateral", "lateral", "step_m", tuple(float(v) for v in x), 0.2, tuple(points))
    return StudyResults("synthetic", params, StudySettings(), "hand", {"fig5_lateral": sweep}, {}, None, {}, 0.0)


@pytest.mark.parametrize(
    ("minimum_m", "verdict", "near"),
    [(0.10, HOLDS, True), (0.124, HOLDS, True), (0.126, PARTLY, False), (0.065, PARTLY, False)],
)
def test_claim_4c_on_parabolas_with_a_known_minimum(params, minimum_m, verdict, near):
    """eta = 0.2 + 3 (lambda - lambda*)^2: the refined minimum is lambda* exactly; near: within 25 mm of 100 mm."""
    eta = 0.2 + 3.0 * (STEPS_7A - minimum_m) ** 2
    assert_close(refined_minimum(STEPS_7A, eta), minimum_m, atol=1e-12, what="vertex of the parabola")
    result = claim_4c(_energy_results(params, "7a", STEPS_7A, eta))
    assert result.verdict == verdict
    assert result.parts == {"interior minimum": True, "minimum near 100 mm": near}


@pytest.mark.parametrize("eta", [0.2 + STEPS_7A, 0.2 + 3.0 * (STEPS_7A - 0.055) ** 2])
def test_claim_4c_fails_without_an_interior_minimum(params, eta):
    """A rising curve, and a parabola whose smallest sample is the first one (vertex at 55 mm, grid 50, 75 mm)."""
    result = claim_4c(_energy_results(params, "7a", STEPS_7A, eta))
    assert result.verdict == FAILS and result.parts == {"interior minimum": False, "minimum near 100 mm": False}


def test_linear_r2_of_a_line_is_one_and_of_a_curve_is_the_squared_correlation():
    x = STEPS_7A
    assert_close(linear_r2(x, 200.0 + 4000.0 * x), 1.0, atol=1e-12, what="R^2 of a line")
    curved = np.exp(20.0 * x)
    # For a least-squares line, R^2 equals the squared Pearson correlation (an independent formula).
    assert_close(linear_r2(x, curved), np.corrcoef(x, curved)[0, 1] ** 2, atol=1e-12, what="R^2 of exp")
    assert linear_r2(x, curved) < LINEAR_R2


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


def test_flattening_ratio_of_a_flat_end_is_zero_and_of_a_line_is_one():
    assert_close(flattening_ratio(STEPS_6A, np.minimum(STEPS_6A, 0.7), 0.7, 0.9), 0.0, atol=1e-12, what="flat end")
    assert_close(flattening_ratio(STEPS_6A, 3.0 * STEPS_6A, 0.7, 0.9), 1.0, atol=1e-12, what="line")
    assert flattening_ratio(STEPS_6A[:-1], STEPS_6A[:-1], 0.7, 0.9) is None  # 900 mm not in the sweep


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


def test_combine_counts_parts_that_could_not_be_evaluated():
    assert combine({"a": True, "b": True}) == HOLDS
    assert combine({"a": True, "b": False}) == PARTLY
    assert combine({"a": False, "b": False}) == FAILS
    assert combine({"a": True, "b": None}) == f"{HOLDS} (1 part not evaluated)"
    assert combine({"a": None}) == UNTESTED
