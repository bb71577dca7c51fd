"""The sensitivity study: the variants, the same verdicts in parallel as in one process, robust
claims."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from leg_pin.analysis.study import StudySettings, light_settings, robust_claims, sensitivity_study
from leg_pin.analysis.study.sensitivity import (
    GEOMETRY_FACTORS,
    HEIGHTS_M,
    MASS_FACTORS,
    sensitivity_variants,
)

CLAIMS = {"1", "2", "3", "4a", "4b", "4c", "4d"}


def test_variants_change_one_thing_at_a_time(params):
    variants = sensitivity_variants(params)
    assert variants[0] == ("baseline", params)
    assert len(variants) == 1 + 3 * len(GEOMETRY_FACTORS) + len(MASS_FACTORS) + len(HEIGHTS_M)
    assert len({label for label, _ in variants}) == len(variants)
    for label, leg in variants[1:]:
        if label.startswith("height"):
            assert leg.geometry == params.geometry and leg.nominal_height != params.nominal_height
        elif label.startswith("masses"):
            assert leg.geometry == params.geometry and leg.inertia != params.inertia
        else:
            name = label.split(" ")[0]
            changed = [
                k
                for k in ("l7", "l9", "l10")
                if getattr(leg.geometry, k) != getattr(params.geometry, k)
            ]
            assert changed == [name] and leg.inertia == params.inertia


def test_parallel_rows_equal_the_serial_ones(params, small, sensitivity_rows):
    variants = [("baseline", params), ("masses x2", params.with_mass_scale(2.0))]
    parallel = sensitivity_study(params, small, "hand", jobs=2, stream=None, variants=variants)
    assert (
        [r.label for r in parallel]
        == [r.label for r in sensitivity_rows]
        == ["baseline", "masses x2"]
    )
    for a, b in zip(parallel, sensitivity_rows, strict=True):
        assert [v.verdict for v in a.verdicts] == [v.verdict for v in b.verdicts]
        x, pa = a.results.energy_sweeps["6a"].ok()
        _, pb = b.results.energy_sweeps["6a"].ok()
        assert np.array_equal([p.eta_abs for p in pa], [p.eta_abs for p in pb])
        assert all(
            p.series is None for s in a.results.peak_sweeps.values() for p in s.ok()[1]
        )  # light rows


def test_robust_claims_compare_every_row_with_the_first(sensitivity_rows):
    robust = robust_claims(sensitivity_rows)
    assert set(robust) == CLAIMS
    base = {v.claim: v.verdict for v in sensitivity_rows[0].verdicts}
    other = {v.claim: v.verdict for v in sensitivity_rows[1].verdicts}
    assert robust == {claim: base[claim] == other[claim] for claim in CLAIMS}
    # one row alone is robust in every claim
    assert all(robust_claims(sensitivity_rows[:1]).values())
    changed = replace(
        sensitivity_rows[1],
        verdicts=[replace(v, verdict=v.verdict + "!") for v in sensitivity_rows[1].verdicts],
    )
    assert not any(robust_claims([sensitivity_rows[0], changed]).values())


def test_light_settings_keep_the_sweeps_at_a_lower_resolution():
    full = StudySettings()
    light = light_settings(full)
    assert (light.peak_samples, light.energy_samples, light.convergence) == (401, 256, False)
    assert (
        light.fig6a_steps_m == full.fig6a_steps_m
        and light.fig5_lateral_steps_m == full.fig5_lateral_steps_m
    )


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_single_variant_runs_in_this_process(params, small, jobs):
    (row,) = sensitivity_study(
        params, small, "hand", jobs=jobs, stream=None, variants=[("only", params)]
    )
    assert (
        row.label == "only"
        and row.results.label == "only"
        and {v.claim for v in row.verdicts} == CLAIMS
    )
