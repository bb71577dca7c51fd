"""Cylinders as hydraulic position servos inside a MuJoCo simulation (``actuation="hydraulic"``).

What the servoed simulations (the leg's virtual prototype, the quadruped's standing test and
servoed trot) run under hydraulic actuation, in place of the MJCF's stiff position servos. At
every MuJoCo step the spool commands are set for the target length and rate at the step's end,
MuJoCo applies the actuator model's force through the force actuators, and the valves and
pressures then advance with the lengths the step produced. Two laws set the spools:

* without a force feed-forward, the valve-flow position loop (:class:`~leg_pin.hydraulics.
  PositionLoop`): the cylinder integrates the flow, so a steady load leaves no length error;
* with one (the planned forces of a model), hydraulic impedance control as HyQ's (Boaventura et
  al., T-RO 2015): the force loop (:class:`~leg_pin.hydraulics.ForceLoop`) tracks
  F_ff + k (l_ref - l) + b (l_dot_ref - l_dot), at the walk's control rate
  (:data:`CONTROL_PERIOD_S`, its command held in between), as a robot's computer runs it.

The position loop runs at every step (an analogue servo amplifier's rate).
"""

from __future__ import annotations

import numpy as np

from ...hydraulics import ForceLoop, HydraulicActuators, PositionLoop
from ...model.params import LegParameters

#: Period of the impedance's force loop [s] (1 kHz, the walk's control rate).
CONTROL_PERIOD_S = 1.0e-3


class HydraulicServo:
    """n valve-driven cylinders following planned lengths.

    Args:
        params: The leg's parameters (its ``hydraulics`` section and strokes).
        model: ``mujoco.MjModel`` with the force actuators ``force_ids`` switched on; their force
            and control limits are lifted (the pressures, held between cavitation and relief,
            bound the force).
        data: Its ``mujoco.MjData``.
        force_ids: Force-actuator ids, (n,).
        qadr: qpos addresses of the cylinder joints (their positions are the lengths), (n,).
        dadr: qvel addresses of the cylinder joints, (n,).
        stiffness_n_m: Impedance stiffness k [N/m] (with a feed-forward).
        damping_n_s_m: Impedance damping b [N s/m] (with a feed-forward). The defaults: of
            k x b in {1e6, 3e6, 1e7, 3e7} x {1e4, 3e4, 5e4, 1e5}, (1e7, 5e4) kept the servoed
            trot (step 0.1 m) closest to its plan (0.367 of 0.4 m, roll <= 4.1 deg) with the
            standing test within its targets; 3e6 and below let the trot roll over.
    """

    def __init__(
        self,
        params: LegParameters,
        model,
        data,
        force_ids: np.ndarray,
        qadr: np.ndarray,
        dadr: np.ndarray,
        stiffness_n_m: float = 1.0e7,
        damping_n_s_m: float = 5.0e4,
    ) -> None:
        """Build the actuators and the loops, lift the force actuators' limits."""
        self.ids = np.asarray(force_ids).ravel()
        self.qadr, self.dadr = np.asarray(qadr).ravel(), np.asarray(dadr).ravel()
        hyd, lim = params.hydraulics, params.limits
        n = self.ids.size
        self.actuators = HydraulicActuators(
            hyd.cylinder, hyd.valve, lim.stroke_min, lim.stroke_max, n
        )
        self.loop = PositionLoop(self.actuators)
        self.force_loop = ForceLoop(self.actuators)
        self.stiffness_n_m, self.damping_n_s_m = stiffness_n_m, damping_n_s_m
        self.reference_n = np.zeros(n)
        self.state = self.actuators.rest_state(np.zeros(n))
        self.command = self.state.spool.copy()
        self._since_control_s = np.inf  # the first step computes a command
        self.model, self.data = model, data
        model.actuator_forcelimited[self.ids] = 0
        model.actuator_ctrllimited[self.ids] = 0

    def start(self, force_n: np.ndarray) -> None:
        """Set the valves and pressures at rest holding the pressure forces ``force_n`` [N]."""
        self.state = self.actuators.rest_state(np.ravel(force_n))
        self.command = self.state.spool.copy()
        self._since_control_s = np.inf

    def force_n(self) -> np.ndarray:
        """The force the cylinders apply now [N], (n,)."""
        return self.actuators.force_n(self.state, self.data.qvel[self.dadr])

    def step(
        self,
        mujoco,
        length_m: np.ndarray,
        rate_m_s: np.ndarray,
        feedforward_n: np.ndarray | None = None,
        probe_n: np.ndarray | float = 0.0,
    ) -> None:
        """One MuJoCo step towards the lengths ``length_m`` [m] and rates ``rate_m_s`` [m/s].

        Args:
            mujoco: The ``mujoco`` module.
            length_m: Target lengths at the step's end [m], (n,).
            rate_m_s: Target rates [m/s], (n,).
            feedforward_n: Planned cylinder forces [N], (n,) (None: the position loop).
            probe_n: Force added to the impedance's reference [N], (n,) (a test signal, as
                :func:`leg_pin.sim.force_response.stance_force_response` uses); the reference
                is kept in ``reference_n``.
        """
        d, m, act = self.data, self.model, self.actuators
        dt = m.opt.timestep
        length, rate = d.qpos[self.qadr], d.qvel[self.dadr]
        target, target_rate = np.ravel(length_m), np.ravel(rate_m_s)
        if feedforward_n is None:
            self.command = self.loop.command(target, target_rate, self.state, length, dt)
        elif self._since_control_s >= CONTROL_PERIOD_S - 1e-12:
            self._since_control_s = 0.0
            wanted = (
                np.ravel(feedforward_n)
                + self.stiffness_n_m * (target - length)
                + self.damping_n_s_m * (target_rate - rate)
                + probe_n
            )
            self.reference_n = wanted
            self.command = self.force_loop.command(
                wanted, self.state, length, rate, CONTROL_PERIOD_S
            )
        if feedforward_n is not None:
            self._since_control_s += dt
        d.ctrl[self.ids] = self.force_n()
        mujoco.mj_step(m, d)
        act.step(self.state, self.command, length, d.qpos[self.qadr], dt, flows=False)

    def sample(self) -> dict[str, np.ndarray]:
        """Pressures (2, n) [Pa] and spool positions (n,) now."""
        return {"pressures": self.state.pressures_pa.copy(), "spool": self.state.spool.copy()}
