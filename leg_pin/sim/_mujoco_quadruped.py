"""Index bookkeeping and span checks shared by the MuJoCo standing test and trot."""

from __future__ import annotations

import math

import numpy as np

from ..dynamics.mujoco import MAX_LOOP_GAP_M
from ..errors import SimulationError
from ..loaders.mujoco import MujocoRobot, geom_contact_forces
from ..model.description import ACTUATED_JOINTS
from ..model.quadruped_description import LEG_NAMES

#: Interval between recorded samples [s].
SAMPLE_S = 0.005


class MujocoQuadruped:
    """Index bookkeeping of the MuJoCo quadruped: servos, cylinder joints, feet, servo gains.

    Args:
        robot: The loaded MuJoCo quadruped (``*_servo`` actuators, ``*_foot_contact`` geoms).
    """

    def __init__(self, robot: MujocoRobot) -> None:
        m = robot.model
        self.robot = robot
        self.servo = np.array(
            [[m.actuator(f"{leg}_{c}_servo").id for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        )
        self.qadr = np.array(
            [[m.joint(f"{leg}_{c}").qposadr[0] for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        )
        self.feet_geom = np.array([m.geom(f"{leg}_foot_contact").id for leg in LEG_NAMES])
        self.feet_body = np.array([m.body(f"{leg}_foot").id for leg in LEG_NAMES])
        self.kp = m.actuator_gainprm[self.servo, 0]
        self.kv = -m.actuator_biasprm[self.servo, 2]
        self.l_stance = m.qpos0[self.qadr]  # qpos0 is the stance
        self.weight_n = float(m.body_mass.sum() * -m.opt.gravity[2])

    def contact_forces(self) -> np.ndarray:
        """World force of the ground on each foot, (4, 3) [N]."""
        return geom_contact_forces(self.robot.model, self.robot.data, self.feet_geom)

    def check(self, t_s: float) -> None:
        """Raise if the simulation has diverged by ``t_s`` [s].

        A diverged simulation has a non-finite state, or loops open beyond the limit.
        """
        d = self.robot.data
        gaps = self.robot.loop_gaps()
        if not (np.isfinite(d.qpos).all() and gaps.max() <= MAX_LOOP_GAP_M):
            raise SimulationError(
                f"MuJoCo quadruped diverged by t = {t_s:.4g} s: "
                f"largest loop gap {gaps.max():.3e} m "
                f"(limit {MAX_LOOP_GAP_M:g} m)"
            )


def check_span(
    value: float, lo: float, hi: float, what: str, unit: str, lo_open: bool = False
) -> float:
    """Check one simulated span; a bad value raises naming the value and its range.

    Args:
        value: The span [unit].
        lo: Lower bound [unit].
        hi: Upper bound (inclusive) [unit].
        what: Name of the span in the message.
        unit: Its unit.
        lo_open: Whether ``lo`` itself is excluded.

    Returns:
        ``value`` as a float.
    """
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (lo < value if lo_open else lo <= value) and value <= hi
    if not ok:
        left = "(" if lo_open else "["
        raise SimulationError(
            f"{what} = {value!r} {unit}: must be a finite number in {left}{lo:g}, {hi:g}] {unit}"
        )
    return float(value)
