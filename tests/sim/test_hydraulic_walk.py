"""The walk under hydraulic actuation: targets met, oil volume balanced, the record complete."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.analysis.walk.report import csv_text, report_summary, walk_report
from leg_pin.errors import LegPinValueError
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.motion.trot import TrotSpec
from leg_pin.sim.walk import WalkSpec, simulate_walk

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def walk():
    params = load_quadruped_parameters()
    trot = TrotSpec("straight", 0.3, 0.15, 1.0, height_m=params.leg.nominal_height)
    result = simulate_walk(WalkSpec(trot, duration_s=3.0, actuation="hydraulic"), params)
    return walk_report(result, quasi_static=False)


def test_a_hydraulic_walk_meets_its_targets(walk):
    checks = walk.metrics.checks()
    for name in ("no fall", "speed", "attitude", "height", "slip", "forces"):
        assert checks[name] is True, (name, checks)


def test_the_oil_volume_balances_over_the_trot(walk):
    """Per chamber, over the measured walk: int Q dt = volume change + compression, to 1e-6 of the
    oil the chamber passed (int |Q| dt)."""
    totals = walk.result.hydraulics.totals
    inflow = totals.chamber_inflow_m3
    residual = inflow - totals.chamber_volume_change_m3 - totals.chamber_compression_m3
    passed = totals.chamber_throughput_m3
    assert passed.min() > 1e-6  # m^3: every chamber's oil did move
    assert (np.abs(residual) < 1e-6 * passed).all(), np.abs(residual / passed).max()


def test_the_record_holds_pressures_spools_and_supply_flows(walk):
    r = walk.result
    h = r.hydraulics
    n = r.t.size
    assert h.pressures_pa.shape == (n, 2, 4, 3) and h.spool.shape == (n, 4, 3)
    c = r.params.leg.hydraulics.cylinder
    assert h.pressures_pa.min() >= c.cavitation_pa and h.pressures_pa.max() <= c.relief_pa
    assert np.abs(h.spool).max() <= 1.0
    header = csv_text(r).splitlines()[0].split(",")
    for name in ("p_cap_lf_upper", "p_ann_rh_swing", "valve_lh_lower", "q_supply_rf_upper"):
        assert name in header
    summary = report_summary(walk)
    assert summary["actuation"] == "hydraulic"
    hyd = summary["hydraulics"]
    assert 0 < hyd["mean_flow_l_min"] <= hyd["peak_flow_l_min"]
    assert hyd["throttling_loss_kw"] <= hyd["mean_power_kw"]
    assert hyd["cavitation_events"] == 0


def test_an_unknown_actuation_is_refused():
    trot = TrotSpec("straight", 0.3, 0.15, 1.0)
    with pytest.raises(LegPinValueError, match="actuation = 'pneumatic': must be one of"):
        WalkSpec(trot, actuation="pneumatic")


# The NaN is planted in the state, so MuJoCo sees it once (and warns) before the drive refuses it.
@pytest.mark.filterwarnings("ignore::leg_pin.errors.MujocoWarning")
def test_a_pressure_out_of_the_finite_range_stops_the_drive_naming_cylinder_and_instant():
    import mujoco

    from leg_pin.errors import HydraulicRangeError
    from leg_pin.loaders.mujoco import mujoco_from_parameters
    from leg_pin.sim._walk_model import WalkModel
    from leg_pin.sim.hydraulic_drive import HydraulicDrive

    params = load_quadruped_parameters()
    robot = mujoco_from_parameters(params.leg, params, "quadruped", actuation="force")
    walk = WalkModel(robot.model)
    leg = params.leg
    drive = HydraulicDrive(
        mujoco,
        robot.model,
        robot.data,
        walk.force,
        walk.qadr,
        walk.dofadr,
        (leg.limits.stroke_min, leg.limits.stroke_max),
        leg.hydraulics.cylinder,
        leg.hydraulics.valve,
    )
    drive.start(np.full((4, 3), 1000.0))
    drive.step(2, 0.0)
    drive.state.pressures_pa[1, 7] = np.nan
    with pytest.raises(HydraulicRangeError, match=r"cylinder 7: .* at t = 0\.000150 s") as info:
        drive.step(2, 1e-4)
    assert info.value.cylinder == 7 and info.value.time_s == pytest.approx(1.5e-4)
