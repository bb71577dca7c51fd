"""Index bookkeeping and span checks shared by the MuJoCo standing test and trot."""

from __future__ import annotations

import math

import numpy as np

from .._util.mujoco import import_mujoco
from .._util.progress import simulated_time
from ..dynamics.mujoco import MAX_LOOP_GAP_M
from ..dynamics.mujoco.hydraulic_servo import HydraulicServo
from ..errors import LegPinValueError, SimulationError
from ..loaders.mujoco import MujocoRobot, geom_contact_forces
from ..model.description import ACTUATED_JOINTS
from ..model.params import LegParameters
from ..model.quadruped_description import LEG_NAMES

#: Interval between recorded samples [s].
SAMPLE_S = 0.005


class MujocoQuadruped:
    """Index bookkeeping of the MuJoCo quadruped, and how its cylinders follow their targets.

    Args:
        robot: The loaded MuJoCo quadruped (``*_servo`` and ``*_force`` actuators,
            ``*_foot_contact`` geoms); under hydraulic actuation loaded with
            ``actuation="force"``.
        leg_params: The leg's parameters (its ``hydraulics`` section; for hydraulic actuation).
        actuation: ``"ideal"``: the MJCF's stiff position servos; ``"hydraulic"``: valve-driven
            cylinders as position servos (:class:`~leg_pin.dynamics.mujoco.hydraulic_servo.
            HydraulicServo`).
    """

    def __init__(
        self, robot: MujocoRobot, leg_params: LegParameters | None = None, actuation: str = "ideal"
    ) -> None:
        """Look the indices up; build the hydraulic servos if asked for."""
        m = robot.model
        self.robot = robot
        self.servo = np.array(
            [[m.actuator(f"{leg}_{c}_servo").id for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        )
        self.force = np.array(
            [[m.actuator(f"{leg}_{c}_force").id for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        )
        self.qadr = np.array(
            [[m.joint(f"{leg}_{c}").qposadr[0] for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        )
        self.dofadr = np.array(
            [[m.joint(f"{leg}_{c}").dofadr[0] for c in ACTUATED_JOINTS] for leg in LEG_NAMES]
        )
        self.feet_geom = np.array([m.geom(f"{leg}_foot_contact").id for leg in LEG_NAMES])
        self.feet_body = np.array([m.body(f"{leg}_foot").id for leg in LEG_NAMES])
        self.kp = m.actuator_gainprm[self.servo, 0]
        self.kv = -m.actuator_biasprm[self.servo, 2]
        self.l_stance = m.qpos0[self.qadr]  # qpos0 is the stance
        self.weight_n = float(m.body_mass.sum() * -m.opt.gravity[2])
        self.hydraulic: HydraulicServo | None = None
        if actuation == "hydraulic":
            if leg_params is None:
                raise LegPinValueError("hydraulic actuation needs the leg's parameters")
            self.hydraulic = HydraulicServo(
                leg_params, m, robot.data, self.force, self.qadr, self.dofadr
            )
        elif actuation != "ideal":
            raise LegPinValueError(f"actuation = {actuation!r}: must be one of ideal, hydraulic")

    def follow(
        self,
        nstep: int,
        ctrl: np.ndarray,
        length_m: np.ndarray,
        rate_m_s: np.ndarray,
        feedforward_n: np.ndarray,
    ) -> None:
        """``nstep`` MuJoCo steps towards the targets.

        Args:
            nstep: Steps.
            ctrl: Ideal servos' controls, (nstep, 4, 3) or (4, 3) for all [m].
            length_m: Target lengths [m], same shape (the hydraulic servos' targets).
            rate_m_s: Target rates [m/s], same shape.
            feedforward_n: Planned cylinder forces [N], same shape (the hydraulic impedance's
                feed-forward).
        """
        mujoco = import_mujoco()
        m, d = self.robot.model, self.robot.data
        ctrl, length_m, rate_m_s, feedforward_n = (
            np.asarray(a) for a in (ctrl, length_m, rate_m_s, feedforward_n)
        )
        if self.hydraulic is None and ctrl.ndim == 2:
            d.ctrl[self.servo] = ctrl
            mujoco.mj_step(m, d, nstep=nstep)
            return
        for j in range(nstep):
            if self.hydraulic is None:
                d.ctrl[self.servo] = ctrl[j]
                mujoco.mj_step(m, d)
            else:
                one = length_m.ndim == 2
                self.hydraulic.step(
                    mujoco,
                    length_m if one else length_m[j],
                    rate_m_s if one else rate_m_s[j],
                    feedforward_n if one else feedforward_n[j],
                )

    def cylinder_forces(self) -> np.ndarray:
        """The cylinders' forces now, (4, 3) [N] (after ``mj_forward``: the servos' forces)."""
        if self.hydraulic is None:
            return self.robot.data.actuator_force[self.servo].copy()
        return self.hydraulic.force_n().reshape(4, 3)

    def contact_forces(self) -> np.ndarray:
        """World force of the ground on each foot, (4, 3) [N]."""
        return geom_contact_forces(self.robot.model, self.robot.data, self.feet_geom)

    def check(self, t_s: float) -> None:
        """Raise if the simulation has diverged by ``t_s`` [s].

        A diverged simulation has a non-finite state, or loops open beyond the limit. ``t_s`` is
        also reported as the simulated time reached (:func:`leg_pin._util.progress.simulated_time`:
        a progress bar, when one listens).
        """
        simulated_time(t_s)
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
