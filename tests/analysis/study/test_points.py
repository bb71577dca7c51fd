"""One gait's or trot's sampled forces reduced to a peak point or an energy point, on synthetic
samples."""

from __future__ import annotations

import numpy as np
from helpers import assert_close

from leg_pin.analysis.energy import TrotSpec, quadrature
from leg_pin.analysis.study._points import energy_point, peak_point
from leg_pin.hydraulics import CylinderSpec
from leg_pin.motion.gait import GaitSpec, foot_trajectory, sample_times


def test_peak_point_reads_the_peaks_and_the_touchdown_off_the_samples(params):
    spec = GaitSpec("straight", 0.5, 0.1, 1.0, 1.0, 1200.0, params.nominal_height)
    traj = foot_trajectory(spec, sample_times(spec, 21))
    t = traj.t
    tau = np.stack([100.0 * np.sin(np.pi * t), -50.0 * t, np.zeros_like(t)], axis=1)  # known peaks
    point = peak_point(spec, traj, tau, np.zeros_like(tau), CylinderSpec(), keep_series=True)
    assert_close(point.peak_n, [100.0, 100.0, 0.0], atol=1e-12, what="peaks")
    assert_close(point.peak_time_s, [0.5, 2.0, 0.0], atol=1e-12, what="peak instants")
    itd = int(np.argmin(np.abs(t - 1.0)))
    assert_close(point.touchdown_n, np.abs(tau[itd]), atol=0.0, what="touchdown")
    assert_close(point.liftoff_n, np.abs(tau[-1]), atol=0.0, what="lift-off")
    assert (
        point.peak_event(0) == "swing"
        and point.peak_event(1) == "lift-off"
        and point.peak_event(2) == "no force"
    )
    assert point.series is not None and point.series[0] is t


def test_energy_point_of_a_constant_power(params):
    """tau ldot = P > 0 in every cylinder: |.| and signed integrals agree, P x period, and eta
    follows eq. 107-108."""
    trot = TrotSpec("straight", 0.5, 0.1, 1.0, 1200.0, params.nominal_height)
    t, w = quadrature(trot.gait(), 64)
    traj = foot_trajectory(trot.gait(), t)
    power = np.array([2.0, 3.0, 0.5])
    tau, ldot = np.ones((len(t), 3)) * power, np.ones((len(t), 3))
    point = energy_point(trot, traj, w, tau, ldot, CylinderSpec(), 64)
    assert_close(point.leg_abs_J, power * trot.period_s, rtol=1e-12, what="one leg's energy")
    assert_close(point.leg_signed_J, point.leg_abs_J, rtol=1e-12, what="signed = absolute")
    assert_close(
        point.eta_abs, 4 * power.sum() * trot.period_s / (trot.weight * trot.distance_m), rtol=1e-12
    )
    assert_close(
        point.leg_abs_stance_J, 0.5 * point.leg_abs_J, rtol=1e-9, what="half the period in stance"
    )
    assert point.eta_hydraulic > 0 and point.robot_peak_flow_m3_s > 0 and point.samples == 64
