"""The MuJoCo runs' text reports print the results' own numbers (synthetic results: no
simulation)."""

from __future__ import annotations

import numpy as np

from leg_pin.analysis.quadruped import stand_report, trot_report
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.servo_trot import TrotResult
from leg_pin.sim.stand import StandResult


def _stand(error: float) -> StandResult:
    """A hold of 3 samples whose servo forces are off the static ones by ``error`` x the leg's
    largest force."""
    static_tau = np.array([[4000.0, 3900.0, 0.0]] * 2 + [[3700.0, 3750.0, 0.0]] * 2)
    tau = np.repeat(static_tau[None], 3, axis=0)
    tau[1, 2, 1] += error * 3750.0  # lh lower cylinder, at the middle sample
    contact = np.zeros((3, 4, 3))
    contact[:, :, 2] = 600.0
    return StandResult(
        t=np.array([0.0, 0.005, 0.01]),
        trunk_height_m=np.array([0.8, 0.8002, 0.8001]),
        contact_force_n=contact,
        tau=tau,
        static_tau=static_tau,
        static_loads_n=np.array([620.0, 620.0, 580.0, 580.0]),
        weight_n=2400.0,
        settle_s=1.0,
        wall_s=0.5,
    )


def test_stand_report_prints_the_errors_the_result_computes():
    result = _stand(0.02)
    text = stand_report(result)
    assert "trunk height change over the hold: 2.000e-01 mm" in text
    assert "largest error 0.0000 %" in text  # 4 x 600 N = m g
    assert "lh 600.00 vs 580.00" in text
    assert "largest cylinder force error: 2.000 % (target <= 1 %)" in text
    assert not result.meets_targets and _stand(0.005).meets_targets


def test_trot_report_prints_distance_against_the_plan_and_peaks():
    n = 201
    t = np.linspace(0.0, 1.0, n)
    trunk = np.zeros((n, 3))
    trunk[:, 0], trunk[:, 2] = 0.15 * t, 0.83
    tau = np.zeros((n, 4, 3))
    tau[100, 3, 0] = -1234.5
    result = TrotResult(
        trot=TrotSpec("straight", 0.1, 0.05, 1.0),
        t=t,
        trunk_position_m=trunk,
        trunk_rpy_rad=np.zeros((n, 3)),
        foot_position_m=np.zeros((n, 4, 3)),
        contact_force_n=np.zeros((n, 4, 3)),
        stance=np.ones((n, 4), dtype=bool),
        tau=tau,
        qpos=np.zeros((n, 7)),
        peak_inverse_dynamics_n=np.full((4, 3), 1000.0),
        wall_s=2.0,
    )
    lines = trot_report(result).splitlines()
    assert lines[0].startswith(
        "quadruped trot in MuJoCo: straight, step 0.1 m, lift 0.05 m, period 1 s, 1 s simulated"
    )
    assert "trunk travelled 0.1500 m along the walking direction (planned 0.2000 m)" in lines[1]
    assert lines[-1] == (
        "    rh: upper   1234.5 vs   1000.0, lower      0.0 vs   1000.0, swing      0.0 vs   1000.0"
    )
