"""The generated URDF: every moving link carries a positive inertial."""

import numpy as np


def test_every_moving_link_has_positive_inertial(leg):
    model = leg.model
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        assert inertia.mass > 0, model.names[joint_id]
        assert np.linalg.eigvalsh(inertia.inertia).min() > 0, model.names[joint_id]
