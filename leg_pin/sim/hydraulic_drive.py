"""The twelve cylinders of the MuJoCo quadruped driven through their servo valves.

Under hydraulic actuation the controller's cylinder forces are references, not forces: at each
control step the force loop (:class:`~leg_pin.hydraulics.ForceLoop`, the pressures measured as
the robot's pressure sensors give them) turns them into spool commands, held over the control
period; at every MuJoCo step the actuator model (:class:`~leg_pin.hydraulics.HydraulicActuators`)
gives the force MuJoCo applies, and after it advances its valves and pressures with the cylinder
lengths the step produced. The force actuators of the MJCF carry that force unclipped (their
``forcerange``, the stall forces, is lifted: the pressures between cavitation and relief bound it).

Energy bookkeeping over the measured walk, per cylinder: the supply volume and energy
p_s int Q_s dt, the hydraulic power into the pistons int F_p l_dot dt, the time each valve spends
at its travel (a saturated command) and the cavitation and relief events.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import HydraulicRangeError, LegPinError
from ..hydraulics import (
    CylinderSpec,
    ForceLoop,
    ForceLoopGains,
    HydraulicActuators,
    HydraulicState,
    ValveSpec,
)

#: Actuation choices of the simulations: the controller's forces applied as they are, or
#: through the valves and oil of :mod:`leg_pin.hydraulics`.
ACTUATIONS = ("ideal", "hydraulic")


@dataclass(frozen=True)
class HydraulicTotals:
    """What the supply delivered over the measured walk, per cylinder (arrays of shape (4, 3)).

    Attributes:
        duration_s: Measured time [s].
        supply_volume_m3: int Q_s dt [m^3].
        supply_energy_j: p_s int Q_s dt - p_r int Q_r dt [J].
        piston_energy_j: int F_p l_dot dt, the hydraulic work on the pistons [J] (F_p the pressure
            force).
        peak_supply_flow_m3_s: Largest Q_s of each cylinder [m^3/s].
        peak_robot_flow_m3_s: Largest total supply flow of the robot [m^3/s].
        peak_robot_power_w: Largest total supply power p_s Q_s of the robot [W].
        pressure_range_pa: Lowest and highest (cap, annulus) pressures, (4, 3, 2, 2) [Pa]:
            [..., chamber, (min, max)].
        valve_saturated_s: Time each valve command spent clipped at its travel [s].
        cavitation_events: Chambers entering cavitation, per cylinder (cap + annulus).
        relief_events: Chambers venting through their relief valve, per cylinder.
        chamber_inflow_m3: int Q dt into each chamber (cap, annulus), (4, 3, 2) [m^3].
        chamber_throughput_m3: int |Q| dt of each chamber, (4, 3, 2) [m^3] (the oil it passed).
        chamber_volume_change_m3: Its volume change, (4, 3, 2) [m^3].
        chamber_compression_m3: Its oil's compression (V / beta) dp summed, vented oil added and
            vapour volume taken away, (4, 3, 2) [m^3]: inflow = volume change + compression.
    """

    duration_s: float
    supply_volume_m3: np.ndarray
    supply_energy_j: np.ndarray
    piston_energy_j: np.ndarray
    peak_supply_flow_m3_s: np.ndarray
    peak_robot_flow_m3_s: float
    peak_robot_power_w: float
    pressure_range_pa: np.ndarray
    valve_saturated_s: np.ndarray
    cavitation_events: np.ndarray
    relief_events: np.ndarray
    chamber_inflow_m3: np.ndarray
    chamber_throughput_m3: np.ndarray
    chamber_volume_change_m3: np.ndarray
    chamber_compression_m3: np.ndarray

    @property
    def mean_robot_flow_m3_s(self) -> float:
        """Mean total supply flow [m^3/s]."""
        return float(self.supply_volume_m3.sum() / self.duration_s)

    @property
    def mean_robot_power_w(self) -> float:
        """Mean total supply power [W]."""
        return float(self.supply_energy_j.sum() / self.duration_s)

    @property
    def throttling_loss_w(self) -> float:
        """Mean supply power not delivered to the pistons [W] (lost across the valves' lands)."""
        return float((self.supply_energy_j.sum() - self.piston_energy_j.sum()) / self.duration_s)


class HydraulicDrive:
    """The quadruped's twelve valve-driven cylinders inside a MuJoCo simulation.

    Args:
        mujoco: The ``mujoco`` module.
        model: ``mujoco.MjModel`` with the twelve force actuators switched on.
        data: Its ``mujoco.MjData``.
        force_ids: Force-actuator ids, (4, 3) leg-major (the walk's
            :class:`~leg_pin.sim._walk_model.WalkModel` ``force``).
        qadr: qpos addresses of the cylinder joints, (4, 3) (their positions are the lengths).
        dofadr: qvel addresses of the cylinder joints, (4, 3).
        stroke_m: (shortest, longest) cylinder length [m].
        cylinder: Cylinder, oil and supply numbers.
        valve: Servo valve numbers.
        gains: Force-loop gains.
    """

    def __init__(
        self,
        mujoco,
        model,
        data,
        force_ids: np.ndarray,
        qadr: np.ndarray,
        dofadr: np.ndarray,
        stroke_m: tuple[float, float],
        cylinder: CylinderSpec,
        valve: ValveSpec,
        gains: ForceLoopGains | None = None,
    ) -> None:
        """Build the actuators and the loop; the state is set by :meth:`start`."""
        self.mujoco, self.model, self.data = mujoco, model, data
        self.ids = np.asarray(force_ids).ravel()
        self.qadr, self.dofadr = np.asarray(qadr).ravel(), np.asarray(dofadr).ravel()
        self.actuators = HydraulicActuators(cylinder, valve, *stroke_m, 12)
        # MuJoCo applies the model's force as it is: its pressures, held between cavitation and
        # relief, bound it (a forcerange at the stall force would clip a compressed chamber's).
        model.actuator_forcelimited[self.ids] = 0
        model.actuator_ctrllimited[self.ids] = 0
        self.loop = ForceLoop(self.actuators, gains)
        self.dt = float(model.opt.timestep)
        self.state: HydraulicState | None = None
        self.command = np.zeros(12)
        self._totals = _Totals()
        self.measuring = False

    def start(self, force_n: np.ndarray) -> None:
        """Set the valves and pressures at rest holding the first forces ``force_n`` [N], (12,)."""
        self.state = self.actuators.rest_state(np.ravel(force_n))
        self.command = self.state.spool.copy()

    def control(self, force_n: np.ndarray, control_dt_s: float) -> None:
        """One control step: the spool commands for the wanted forces ``force_n`` [N], (4, 3)."""
        state = self._state()
        d = self.data
        self.command = self.loop.command(
            np.ravel(force_n), state, d.qpos[self.qadr], d.qvel[self.dofadr], control_dt_s
        )
        if self.measuring:
            self._totals.saturated_steps += self.loop.saturated
            self._totals.control_dt = control_dt_s

    def step(self, nstep: int, t_s: float) -> None:
        """``nstep`` MuJoCo steps, the hydraulics advanced after each (from instant ``t_s`` [s]).

        Raises:
            HydraulicRangeError: A pressure left the finite range (its cylinder and instant).
        """
        state, act, d, m = self._state(), self.actuators, self.data, self.model
        ps, pr = act.cylinder.supply_pa, act.cylinder.return_pa
        length, measuring, step, qadr = d.qpos[self.qadr], self.measuring, act.step, self.qadr
        for k in range(nstep):
            pressure_force = act.pressure_force_n(state)  # over the step; the piston work's too
            d.ctrl[self.ids] = pressure_force - act.friction_n(d.qvel[self.dofadr])
            self.mujoco.mj_step(m, d)
            new = d.qpos[qadr]  # a copy (fancy indexing)
            try:
                flows = step(state, self.command, length, new, self.dt, flows=measuring)
            except HydraulicRangeError as exc:
                t = t_s + (k + 1) * self.dt
                raise HydraulicRangeError(
                    f"{exc} at t = {t:.6f} s (the walk is stopped, nothing is written)",
                    cylinder=exc.cylinder,
                    time_s=t,
                ) from None
            if measuring:
                self._totals.add(state, flows, pressure_force, length, new, (act, ps, pr, self.dt))
            length = new

    def totals(self) -> HydraulicTotals | None:
        """What the supply delivered over the measured steps (None before any)."""
        return self._totals.result()

    def sample(self) -> dict[str, np.ndarray]:
        """The recorded quantities now, each leg-major.

        Returns:
            ``pressures`` (2, 4, 3) [Pa], ``spool`` (4, 3), ``q_supply`` (4, 3) [m^3/s] and
            ``force`` (4, 3) [N], the force MuJoCo applies at the current rates.
        """
        state = self._state()
        land, _ = self.actuators.land_flows(state.spool, state.pressures_pa)
        force = self.actuators.force_n(state, self.data.qvel[self.dofadr])
        return {
            "pressures": state.pressures_pa.reshape(2, 4, 3).copy(),
            "spool": state.spool.reshape(4, 3).copy(),
            "q_supply": (land[0] + land[2]).reshape(4, 3),
            "force": force.reshape(4, 3),
        }

    def _state(self) -> HydraulicState:
        if self.state is None:
            raise LegPinError("HydraulicDrive.start must be called before the drive is used")
        return self.state


class _Totals:
    """Running sums of :class:`HydraulicTotals` (per cylinder, (12,)), a few ufuncs per step."""

    def __init__(self) -> None:
        self.steps = 0
        self.dt = 0.0
        self.ps = self.pr = 0.0
        self.q_supply = np.zeros(12)  # sums of the step rates; times dt at the end
        self.q_return = np.zeros(12)
        self.inflow = np.zeros((2, 12))
        self.throughput = np.zeros((2, 12))
        self.piston = np.zeros(12)
        self.compression = np.zeros((2, 12))
        self.peak = np.zeros(12)
        self.peak_robot = 0.0
        self.p_min = np.full((2, 12), np.inf)
        self.p_max = np.full((2, 12), -np.inf)
        self.saturated_steps = np.zeros(12)
        self.control_dt = 0.0
        self.state: HydraulicState | None = None
        self.events0 = (np.zeros((2, 12)), np.zeros((2, 12)))
        self.v_first = np.zeros((2, 12))
        self.last_length = np.zeros(12)
        self.act: HydraulicActuators | None = None

    def add(self, state, flows, pressure_force, length, new, setup) -> None:
        act, ps, pr, dt = setup
        if self.act is None:
            self.act, self.state, self.ps, self.pr, self.dt = act, state, ps, pr, dt
            self.events0 = (state.cavitation_events.copy(), state.relief_events.copy())
            self.v_first = act.chamber_volumes_m3(length)
        self.steps += 1
        self.last_length = new
        q = flows.q_supply_m3_s
        self.q_supply += q
        self.q_return += flows.q_return_m3_s
        self.inflow[0] += flows.q_cap_m3_s
        self.inflow[1] += flows.q_ann_m3_s
        self.throughput[0] += np.abs(flows.q_cap_m3_s)
        self.throughput[1] += np.abs(flows.q_ann_m3_s)
        self.compression += flows.compression_m3
        if flows.vented_m3.shape[1] > 1:  # a chamber was held at a pressure limit
            self.compression += flows.vented_m3 - flows.cavitated_m3
        self.piston += pressure_force * (new - length)
        np.maximum(self.peak, q, out=self.peak)
        self.peak_robot = max(self.peak_robot, float(q.sum()))
        np.minimum(self.p_min, state.pressures_pa, out=self.p_min)
        np.maximum(self.p_max, state.pressures_pa, out=self.p_max)

    def result(self) -> HydraulicTotals | None:
        if not self.steps or self.act is None or self.state is None:
            return None
        s, dt = (4, 3), self.dt
        ranges = np.stack((self.p_min, self.p_max), axis=-1)  # (2, 12, 2)
        volume = self.q_supply * dt
        cavitation = (self.state.cavitation_events - self.events0[0]).sum(axis=0)
        relief = (self.state.relief_events - self.events0[1]).sum(axis=0)
        v_last = self.act.chamber_volumes_m3(self.last_length)
        return HydraulicTotals(
            duration_s=self.steps * dt,
            supply_volume_m3=volume.reshape(s),
            supply_energy_j=(self.ps * volume - self.pr * self.q_return * dt).reshape(s),
            piston_energy_j=self.piston.reshape(s),
            peak_supply_flow_m3_s=self.peak.reshape(s),
            peak_robot_flow_m3_s=self.peak_robot,
            peak_robot_power_w=self.ps * self.peak_robot,
            pressure_range_pa=np.moveaxis(ranges, 0, 1).reshape(4, 3, 2, 2),
            valve_saturated_s=(self.saturated_steps * self.control_dt).reshape(s),
            cavitation_events=cavitation.reshape(s),
            relief_events=relief.reshape(s),
            chamber_inflow_m3=(self.inflow * dt).T.reshape(4, 3, 2),
            chamber_throughput_m3=(self.throughput * dt).T.reshape(4, 3, 2),
            chamber_volume_change_m3=(v_last - self.v_first).T.reshape(4, 3, 2),
            chamber_compression_m3=self.compression.T.reshape(4, 3, 2),
        )
