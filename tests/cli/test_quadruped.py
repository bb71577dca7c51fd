"""The quadruped command's report: its numbers are the computation's, and the moving trunk changes
them."""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import assert_close

from leg_pin.analysis.energy import TrotSpec
from leg_pin.analysis.quadruped.trunk import compare_trunk_motion
from leg_pin.cli import main as leg_pin_main
from leg_pin.quadruped.dynamics import QuadrupedDynamics


def quadruped_main(argv):
    """``leg-pin quadruped ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["quadruped", *argv])


STRAIGHT = TrotSpec("straight", 0.6, 0.10)


@pytest.fixture(scope="module")
def dyn():
    return QuadrupedDynamics()


def test_moving_trunk_changes_peaks_and_eta_as_the_report_shows(dyn, tmp_path):
    out = tmp_path / "report"
    args = ["--out", str(out), "--no-sweep", "--no-hyq", "--nodes", "256", "--peak-instants", "400"]
    assert quadruped_main(args) == 0
    summary = json.loads((out / "quadruped_summary.json").read_text())["main"]
    text = (out / "quadruped_report.md").read_text()
    c = compare_trunk_motion(STRAIGHT, dyn, energy_samples=256, peak_samples=400)
    # the report's numbers are the computation's
    assert_close(summary["fixed"]["eta"], c.fixed.eta, rtol=1e-12, what="reported eta, fixed")
    assert_close(summary["moving"]["eta"], c.moving.eta, rtol=1e-12, what="reported eta, moving")
    assert_close(
        summary["moving"]["base_force_peak_n"],
        c.moving.base_force_peak_n,
        rtol=1e-12,
        what="wrench",
    )
    assert_close(
        summary["peak_change"][:2], c.peak_change[:2], rtol=1e-12, what="reported peak change"
    )
    assert f"fixed {c.fixed.eta:.4f}, moving {c.moving.eta:.4f}" in text
    assert f"{c.moving.peak_tau_n[0, 0]:.0f}" in text and f"{c.fixed.peak_tau_n[0, 0]:.0f}" in text
    # ... and they differ: the trunk's stop-and-go acceleration changes peaks and eta
    assert np.abs(c.peak_change[:2]).min() > 0.01
    assert c.eta_change > 0.01
    # the unbalanced horizontal force is about the trunk's mass x its acceleration 4 lambda /
    # (T/2)^2
    m = dyn.params.total_mass
    assert_close(
        c.moving.base_wrench_peak[0],
        m * 4 * 0.6 / 0.25,
        rtol=0.01,
        what="unbalanced Fx ~ m a_trunk",
    )
