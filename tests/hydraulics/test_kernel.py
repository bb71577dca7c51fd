"""The compiled actuator step gives the numpy step's results (the model is written in numpy)."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.hydraulics import CylinderSpec, HydraulicActuators, ValveSpec

pytest.importorskip("numba")


@pytest.mark.parametrize("seed", range(4))
def test_compiled_step_equals_the_numpy_step(seed):
    """Random states and commands, chambers near cavitation and relief, piston leakage on."""
    rng = np.random.default_rng(seed)
    act = HydraulicActuators(
        CylinderSpec(piston_leakage_m3_s_pa=1e-14), ValveSpec(), 0.255, 0.340, 12
    )
    assert act.compiled
    for trial in range(20):
        a = act.rest_state(rng.uniform(-5000.0, 12000.0, 12))
        a.spool, a.spool_rate = rng.uniform(-1.0, 1.0, 12), rng.uniform(-100.0, 100.0, 12)
        if trial % 3 == 0:  # one chamber each cavitating, venting, in the laminar region
            a.pressures_pa[0, :3] = [-0.9e5, 24.9e6, 50.0]
        b = a.copy()
        l0 = rng.uniform(0.26, 0.33, 12)
        l1 = l0 + rng.uniform(-1e-4, 1e-4, 12)
        u = rng.uniform(-1.0, 1.0, 12)
        fa = act.step(a, u, l0, l1, 5e-5)
        fb = act.step_numpy(b, u, l0, l1, 5e-5)
        pairs = [
            (a.pressures_pa, b.pressures_pa),
            (a.spool, b.spool),
            (a.spool_rate, b.spool_rate),
            (fa.q_cap_m3_s, fb.q_cap_m3_s),
            (fa.q_ann_m3_s, fb.q_ann_m3_s),
            (fa.q_supply_m3_s, fb.q_supply_m3_s),
            (fa.q_return_m3_s, fb.q_return_m3_s),
            (fa.compression_m3, fb.compression_m3),
            (fa.vented_m3 + 0.0 * fb.vented_m3, fb.vented_m3 + 0.0 * fa.vented_m3),
            (fa.cavitated_m3 + 0.0 * fb.cavitated_m3, fb.cavitated_m3 + 0.0 * fa.cavitated_m3),
        ]
        for x, y in pairs:
            assert np.allclose(x, y, rtol=1e-12, atol=1e-12 * max(np.abs(y).max(), 1e-30))
        assert (a.cavitation_events == b.cavitation_events).all()
        assert (a.relief_events == b.relief_events).all()
