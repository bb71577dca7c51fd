"""The study of the paper's Fig. 5-7: sweeps, per-point failures, verdicts computed from the runs, report."""

from __future__ import annotations

import io
import re
from dataclasses import replace

import numpy as np
import pytest
from conftest import assert_close

import leg_pin.analysis.report as report
from leg_pin.analysis.energy import PointFailure, dynamics_function
from leg_pin.analysis.studies import (
    FAILS,
    HOLDS,
    PARTLY,
    Progress,
    StudySettings,
    energy_sweeps,
    judge_claims,
    peak_sweeps,
    refined_minimum,
    robust_claims,
    run_study,
    sensitivity_study,
)
from leg_pin.cli.study import main as study_main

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
    sweeps = energy_sweeps(params, settings, dynamics_function("hand", params))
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
    text = "\n".join(report._failure_lines(run_study(params, settings, stream=None)))
    assert "6a, value 1600 mm (point 1)" in text and "7a, value 600 mm (point 1)" in text


def test_sweeps_agree_between_hand_and_pinocchio_models(params):
    settings = replace(SMALL, fig6a_steps_m=(0.5,), fig6b_lifts_m=(0.2,), fig7a_steps_m=(0.15,), fig7b_lifts_m=(0.15,))
    hand = energy_sweeps(params, settings, dynamics_function("hand", params))
    pin = energy_sweeps(params, settings, dynamics_function("pinocchio", params), per_point=True)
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
    dyn = dynamics_function("hand", params)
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
    assert all(v.verdict in (HOLDS, PARTLY, FAILS) for v in verdicts)
    # The numbers in the table are those of the runs.
    x, pts = baseline.energy_sweeps["6a"].ok()
    row = _row(verdicts, "4a")
    assert f"eta = {pts[0].eta_abs:.3f} at 100 mm -> {pts[-1].eta_abs:.3f} at 900 mm" in row.model
    # The verdict of 4c follows its criterion applied to the run's eta.
    x7, pts7 = baseline.energy_sweeps["7a"].ok()
    eta7 = np.array([p.eta_abs for p in pts7])
    k = int(np.argmin(eta7))
    interior = 0 < k < len(eta7) - 1
    near = interior and abs(refined_minimum(x7, eta7) - 0.10) <= 0.025
    assert _row(verdicts, "4c").verdict == (HOLDS if near else PARTLY if interior else FAILS)
    # Changing a parameter changes the table.
    heavier = run_study(params.with_mass_scale(2.0), SMALL, stream=None)
    other = judge_claims(heavier)
    assert report.claims_table(other) != report.claims_table(verdicts)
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
    text = report.report_markdown(results, judge_claims(results), rows, report.FIGURES, {"all": 1.0})
    table = [line for line in text.splitlines() if re.match(r"\| (1|2|3|4[a-d]) \|", line)]
    assert len(table) == 7  # one row per claim
    assert "| masses x2 |" in text and "Robust (same verdict in every row)" in text
    path = tmp_path / "report.md"
    report.write_report(path, text)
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
    save = report.save_figure

    def recording_save(fig, path):
        for ax in fig.axes:
            labels.append((path.name, ax.get_xlabel(), ax.get_ylabel()))
        save(fig, path)

    monkeypatch.setattr(report, "save_figure", recording_save)
    out = tmp_path / "study"
    args = ["--out", str(out), "--no-sensitivity", "--no-convergence", "--peak-samples", "101"]
    assert study_main([*args, "--energy-samples", "64", "--quiet"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([*report.FIGURES.values(), report.REPORT_NAME])
    assert labels and all(re.search(r"\[.+\]", x) and re.search(r"\[.+\]", y) for _, x, y in labels), labels
    assert "claim 4a:" in capsys.readouterr().out
    # Bad input: clear error, nothing written.
    bad = tmp_path / "bad"
    assert study_main(["--out", str(bad), "--energy-samples", "60", "--quiet"]) == 2
    assert "multiple of 8" in capsys.readouterr().err
    assert not bad.exists()
