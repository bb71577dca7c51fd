"""The registry's "pinocchio" model: its foot-coordinate maps (FootCoordinateModel) on changing
samples."""

from __future__ import annotations

import numpy as np
from helpers import assert_close

from leg_pin.dynamics import FootCoordinateModel, get_model

FEET_A = np.array([[0.0, 0.0, -0.8], [0.06, 0.04, -0.75]])  # [m]
FEET_B = np.array([[-0.08, -0.05, -0.85], [0.1, 0.0, -0.9], [0.02, 0.03, -0.7]])  # [m]


def test_foot_coordinate_maps_follow_their_samples():
    """Alternating sample sets (the model shares one foot-map pass per set) never return another
    set's maps."""
    model = get_model("pinocchio")
    assert isinstance(model, FootCoordinateModel)
    dyn = model.dynamics
    v = np.full((3, 3), 0.2)  # [m/s]
    for feet in (FEET_A, FEET_B, FEET_A, FEET_B):
        n = len(feet)
        assert_close(model.velocity_map(feet), dyn.velocity_map(feet), rtol=1e-14, what="GV")
        assert_close(model.foot_mass_matrix(feet), dyn.foot_mass_matrix(feet), rtol=1e-14, what="D")
        z, q = dyn.foot_maps(feet)
        expected_t = dyn.kinetic_energy(q, np.einsum("nqj,nj->nq", z, v[:n]))
        assert_close(model.kinetic_energy(feet, v[:n]), expected_t, rtol=1e-12, what="T")
        assert_close(model.potential_energy(feet), dyn.potential_energy(q), rtol=1e-14, what="U")
