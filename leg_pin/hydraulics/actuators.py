"""Hydraulic actuators: servo valve, compressible oil in two chambers, seal friction.

Any number of identical cylinders at once (numpy arrays of shape (n,)). The state of cylinder i is
its spool position and rate and its two chamber pressures; its inputs are the spool command and
its length and rate, which a multibody simulation measures.

Equations (Merritt, *Hydraulic Control Systems*, ch. 5; gauge pressures):

* metering lands of a critical-centre four-way valve, spool x in [-1, 1] (x > 0 connects supply to
  the cap and the annulus to return): Q = K_v x sqrt(dp) per open land
  (:func:`~leg_pin.hydraulics.valve.signed_root`), plus the laminar leakage C dp of every land;
* chambers: dp_cap/dt = beta_cap / V_cap (Q_cap - A_cap dl/dt) and
  dp_ann/dt = beta_ann / V_ann (Q_ann + A_ann dl/dt), V from the length
  (:class:`~leg_pin.hydraulics.spec.CylinderSpec`);
* force on the mechanism: F = p_cap A_cap - p_ann A_ann - F_c tanh(v / v_s) - b v (> 0 pushes the
  cylinder apart, the project's convention).

Integration (:meth:`HydraulicActuators.step`), one multibody step at a time:

1. the force of the current state acts over the multibody step (it is the force the engine
   applies);
2. after the step, the chamber pressures advance with the length change the engine produced,
   dl = l_next - l, and the valve flows of the step, linearly implicit in each chamber's own
   pressure (one Rosenbrock-Euler step: the flow's pressure slope is taken at the start).

The oil volume is therefore conserved exactly by construction over any step: the flow into a
chamber equals its volume change plus its compression (V / beta) dp, which is what
:class:`StepFlows` records. The valve's own pressure stiffness is integrated implicitly (stable at
any step); the oil spring coupled to the mechanism is integrated like a stiff spring in a
symplectic Euler scheme, stable while the step is below 2 / omega_h, omega_h = sqrt(k_oil / m)
(:meth:`HydraulicActuators.oil_stiffness_n_m`; m the mass the cylinder moves). The spool's linear
second-order law is integrated exactly.

The step runs compiled (:mod:`leg_pin.hydraulics._kernel`, numba) with the same arithmetic as
:meth:`HydraulicActuators.step_numpy`, which states it.

Pressures stay in the physical range: below ``cavitation_pa`` a chamber cavitates (held there,
the vapour volume and the event counted), above ``relief_pa`` it vents to return (counted).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import HydraulicRangeError, HydraulicsError
from .spec import CylinderSpec, ValveSpec
from .steady import moving_chamber_pressures
from .valve import signed_root, signed_root_slope, spool_step, spool_transition


@dataclass
class HydraulicState:
    """The state of n cylinders, changed in place by each step.

    Attributes:
        spool: Spool positions x [-], in [-1, 1], (n,).
        spool_rate: Spool rates dx/dt [1/s], (n,).
        pressures_pa: Chamber pressures (cap, annulus) [Pa] (gauge), (2, n).
        cavitation_events: Times each chamber began to cavitate, (2, n) int (cap, annulus).
        relief_events: Times each chamber began to vent through its relief valve, (2, n) int.
    """

    spool: np.ndarray
    spool_rate: np.ndarray
    pressures_pa: np.ndarray
    cavitation_events: np.ndarray = field(default=None)  # type: ignore[arg-type]
    relief_events: np.ndarray = field(default=None)  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        """Make float copies of the arrays and zero the event counters."""
        self.spool = np.array(self.spool, dtype=float)
        self.spool_rate = np.array(self.spool_rate, dtype=float)
        self.pressures_pa = np.array(self.pressures_pa, dtype=float)
        n = self.spool.shape[0]
        if self.pressures_pa.shape != (2, n):
            raise HydraulicsError(
                f"pressures_pa has shape {self.pressures_pa.shape}, expected (2, {n})"
            )
        if self.cavitation_events is None:
            self.cavitation_events = np.zeros((2, n), dtype=int)
        if self.relief_events is None:
            self.relief_events = np.zeros((2, n), dtype=int)

    @property
    def p_cap_pa(self) -> np.ndarray:
        """Cap chamber pressures [Pa], (n,)."""
        return self.pressures_pa[0]

    @property
    def p_ann_pa(self) -> np.ndarray:
        """Annulus chamber pressures [Pa], (n,)."""
        return self.pressures_pa[1]

    def copy(self) -> HydraulicState:
        """An independent copy."""
        return HydraulicState(
            self.spool.copy(),
            self.spool_rate.copy(),
            self.pressures_pa.copy(),
            self.cavitation_events.copy(),
            self.relief_events.copy(),
        )


@dataclass(frozen=True)
class StepFlows:
    """The oil that moved over one step, per cylinder (arrays of shape (n,)), rates over the step.

    Volume balance of each chamber over the step (exact, by construction):
    ``q_* dt = dV + compression + vented - cavitated``.

    Attributes:
        q_cap_m3_s: Net valve flow into the cap chamber [m^3/s].
        q_ann_m3_s: Net valve flow into the annulus chamber [m^3/s].
        q_supply_m3_s: Flow drawn from the supply through the open supply lands and the leaking
            ones [m^3/s] (< 0: pushed back into it).
        q_return_m3_s: Flow sent to return through the return lands [m^3/s] (< 0: sucked from the
            tank), relief flow included.
        compression_m3: (V / beta) dp of (cap, annulus), (2, n) [m^3].
        vented_m3: Oil vented by the relief valves, (2, n) [m^3].
        cavitated_m3: Vapour volume formed by cavitation, (2, n) [m^3].
    """

    q_cap_m3_s: np.ndarray
    q_ann_m3_s: np.ndarray
    q_supply_m3_s: np.ndarray
    q_return_m3_s: np.ndarray
    compression_m3: np.ndarray
    vented_m3: np.ndarray
    cavitated_m3: np.ndarray


class HydraulicActuators:
    """n identical hydraulic cylinders, each with its servo valve.

    Args:
        cylinder: The cylinder, its lines, oil and supply.
        valve: The servo valve.
        stroke_min_m: Shortest cylinder length (pivot to pivot) [m], per cylinder or one for all.
        stroke_max_m: Longest cylinder length [m], > stroke_min_m.
        count: Number of cylinders n, >= 1.

    Raises:
        HydraulicsError: count < 1, or a stroke that is not finite or not increasing.
    """

    def __init__(
        self,
        cylinder: CylinderSpec,
        valve: ValveSpec,
        stroke_min_m: float | np.ndarray,
        stroke_max_m: float | np.ndarray,
        count: int,
    ) -> None:
        """Keep the specifications and precompute the constant terms (see the class docstring)."""
        if count < 1:
            raise HydraulicsError(f"count = {count!r} breaks the limit count >= 1")
        lo = np.broadcast_to(np.asarray(stroke_min_m, dtype=float), (count,)).copy()
        hi = np.broadcast_to(np.asarray(stroke_max_m, dtype=float), (count,)).copy()
        if not (np.isfinite(lo).all() and np.isfinite(hi).all() and (hi > lo).all()):
            raise HydraulicsError(
                f"stroke_min_m = {stroke_min_m!r}, stroke_max_m = {stroke_max_m!r}: "
                "need finite strokes with stroke_max_m > stroke_min_m"
            )
        self.cylinder, self.valve, self.count = cylinder, valve, count
        self.stroke_min_m, self.stroke_max_m = lo, hi
        c = cylinder
        self.a_cap, self.a_ann = c.cap_area_m2, c.annulus_area_m2
        self.k_v, self.leak = valve.flow_gain, valve.leakage_m3_s_pa
        #: Chamber volume V = volume_at_zero + signed_area * l, (2, n) and (2, 1).
        self.volume_at_zero = np.stack(
            (
                c.dead_volume_cap_m3 + c.line_volume_m3 - self.a_cap * lo,
                c.dead_volume_annulus_m3 + c.line_volume_m3 + self.a_ann * hi,
            )
        )
        self.signed_area = np.array([[self.a_cap], [-self.a_ann]])
        # Lands (supply->cap, cap->return, supply->annulus, annulus->return): the drop across land
        # j is sign_j p[chamber_j] + offset_j, its opening max(open_sign_j x, 0).
        self._chamber = np.array([0, 0, 1, 1], dtype=np.intp)
        self._sign = np.array([[-1.0], [1.0], [-1.0], [1.0]])
        self._offset = np.array([[c.supply_pa], [-c.return_pa], [c.supply_pa], [-c.return_pa]])
        self._open_sign = np.array([[1.0], [-1.0], [-1.0], [1.0]])
        self._inv_oil = 1.0 / c.oil_bulk_modulus_pa
        self._line = c.line_volume_m3 / c.line_bulk_modulus_pa
        # Chamber-wise view of step: the cap's opening is +x, the annulus's -x; the leakage of a
        # chamber's two lands sums to C (p_s + p_r - 2 p); piston leakage leaves the cap.
        self._chamber_sign = np.array([[1.0], [-1.0]])
        self._cross_sign = np.array([[-1.0], [1.0]])
        self._leak_sum = self.leak * (c.supply_pa + c.return_pa)
        # The compiled kernel's inputs and work arrays (leg_pin.hydraulics._kernel).
        self.compiled = _numba_available()
        self._kernel_consts = np.array(
            [
                self.k_v,
                self.leak,
                valve.laminar_drop_pa,
                c.supply_pa,
                c.return_pa,
                self.a_cap,
                self.a_ann,
                self._inv_oil,
                self._line,
                c.piston_leakage_m3_s_pa,
                c.cavitation_pa,
                c.relief_pa,
            ]
        )
        self._kernel_out = np.zeros((15, count))
        self._kernel_events = np.zeros((2, 2, count), dtype=np.int64)
        self._spool_ab: tuple[float, np.ndarray] = (math.nan, np.zeros(6))

    # ------------------------------------------------------------------ the chambers
    def chamber_volumes_m3(self, length_m: np.ndarray) -> np.ndarray:
        """Oil volumes of (cap, annulus), lines included, at lengths ``length_m`` [m^3], (2, n)."""
        return self.volume_at_zero + self.signed_area * np.asarray(length_m, dtype=float)

    def stiffness_per_volume(self, volumes_m3: np.ndarray) -> np.ndarray:
        """beta_eff / V of each chamber [Pa/m^3], volumes' shape (oil and line in series)."""
        return 1.0 / (volumes_m3 * self._inv_oil + self._line)

    def oil_stiffness_n_m(self, length_m: np.ndarray) -> np.ndarray:
        """Stiffness of the two oil columns against the piston, sum of beta A^2 / V [N/m], (n,)."""
        g = self.stiffness_per_volume(self.chamber_volumes_m3(length_m))
        return g[0] * self.a_cap**2 + g[1] * self.a_ann**2

    # ------------------------------------------------------------------ forces
    def pressure_force_n(self, state: HydraulicState) -> np.ndarray:
        """p_cap A_cap - p_ann A_ann [N], (n,): the force the chamber pressure sensors give."""
        return state.pressures_pa[0] * self.a_cap - state.pressures_pa[1] * self.a_ann

    def friction_n(self, rate_m_s: np.ndarray) -> np.ndarray:
        """Seal friction F_c tanh(v / v_s) + b v [N] (opposes the rate ``rate_m_s`` [m/s])."""
        c = self.cylinder
        v = np.asarray(rate_m_s, dtype=float)
        return (
            c.coulomb_friction_n * np.tanh(v / c.friction_speed_m_s) + c.viscous_friction_n_s_m * v
        )

    def force_n(self, state: HydraulicState, rate_m_s: np.ndarray) -> np.ndarray:
        """The force on the mechanism: pressure force less seal friction [N], (n,)."""
        return self.pressure_force_n(state) - self.friction_n(rate_m_s)

    # ------------------------------------------------------------------ the valve
    def land_flows(
        self, spool: np.ndarray, pressures_pa: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Flow through each of the four lands and its slope against the land's drop.

        Args:
            spool: Spool positions x [-], (n,).
            pressures_pa: Chamber pressures (cap, annulus) [Pa], (2, n).

        Returns:
            (flows, slopes), each (4, n): the lands supply->cap, cap->return, supply->annulus,
            annulus->return [m^3/s], and d(flow)/d(drop) [m^3/(s Pa)] (> 0).
        """
        drops = self._sign * pressures_pa[self._chamber] + self._offset  # (4, n)
        lam = self.valve.laminar_drop_pa
        a = np.abs(drops)
        r = np.sqrt(np.maximum(a, lam))
        root, slope = np.copysign(r, drops), 0.5 / r
        if a.min() < lam:
            laminar = a < lam
            root = np.where(laminar, signed_root(drops, lam), root)
            slope = np.where(laminar, signed_root_slope(drops, lam), slope)
        ko = self.k_v * np.maximum(self._open_sign * spool, 0.0)
        return ko * root + self.leak * drops, ko * slope + self.leak

    def valve_flows(self, spool: np.ndarray, pressures_pa: np.ndarray) -> np.ndarray:
        """Net valve flows into (cap, annulus) [m^3/s], (2, n)."""
        land, _ = self.land_flows(spool, pressures_pa)
        return land[0::2] - land[1::2]

    # ------------------------------------------------------------------ one step
    def step(
        self,
        state: HydraulicState,
        command: np.ndarray,
        length_m: np.ndarray,
        length_next_m: np.ndarray,
        dt_s: float,
        flows: bool = True,
    ) -> StepFlows | None:
        """Advance ``state`` in place over one multibody step that moved the lengths as given.

        The compiled kernel (:mod:`leg_pin.hydraulics._kernel`) runs it when numba is installed
        (it is a dependency), else :meth:`step_numpy`, the same arithmetic with numpy: see there
        for the equations, the arguments and the returns.

        Raises:
            HydraulicRangeError: A pressure is no longer a finite number.
        """
        if self.compiled:
            return self._step_compiled(state, command, length_m, length_next_m, dt_s, flows)
        return self.step_numpy(state, command, length_m, length_next_m, dt_s, flows)

    def _step_compiled(self, state, command, length_m, length_next_m, dt_s, flows):
        """:meth:`step` through the compiled kernel (the same results as :meth:`step_numpy`)."""
        from ._kernel import step_kernel

        if self._spool_ab[0] != dt_s:  # the spool's exact step, for this step length
            a, b = spool_transition(self.valve, dt_s)
            self._spool_ab = (
                dt_s,
                np.array([a[0, 0], a[0, 1], a[1, 0], a[1, 1], b[0, 0], b[1, 0]]),
            )
        out, events = self._kernel_out, self._kernel_events
        events[:] = 0
        bad = step_kernel(
            state.pressures_pa,
            state.spool,
            state.spool_rate,
            np.asarray(command, dtype=float),
            np.asarray(length_m, dtype=float),
            np.asarray(length_next_m, dtype=float),
            float(dt_s),
            self._kernel_consts,
            self.volume_at_zero,
            self._spool_ab[1],
            out,
            events,
        )
        if bad >= 0:
            raise HydraulicRangeError(
                f"cylinder {bad}: chamber pressure is not finite", cylinder=bad
            )
        state.cavitation_events += events[0]
        state.relief_events += events[1]
        state.pressures_pa = out[0:2].copy()
        state.spool, state.spool_rate = out[13].copy(), out[14].copy()
        if not flows:
            return None
        return StepFlows(
            out[3].copy(),
            out[4].copy(),
            out[5].copy(),
            out[6].copy(),
            out[7:9].copy(),
            out[9:11].copy(),
            out[11:13].copy(),
        )

    def step_numpy(
        self,
        state: HydraulicState,
        command: np.ndarray,
        length_m: np.ndarray,
        length_next_m: np.ndarray,
        dt_s: float,
        flows: bool = True,
    ) -> StepFlows | None:
        """Advance ``state`` in place over one multibody step that moved the lengths as given.

        Chamber by chamber: the land the spool opens to it (supply when its signed opening
        e = +x (cap), -x (annulus) is positive, return otherwise) passes K_v e sqrt(drop), every
        land leaks C dp, so a chamber's net valve flow is K_v e sqrt(drop) + C (p_s + p_r - 2 p).

        Args:
            state: The state at the start of the step (changed in place).
            command: Spool commands u [-] in [-1, 1], held over the step, (n,).
            length_m: Cylinder lengths at the start of the step [m], (n,).
            length_next_m: Cylinder lengths at its end [m], (n,).
            dt_s: The step [s], > 0.
            flows: Return the step's flows (False: None, a little faster).

        Returns:
            The step's flows (None if not asked for).

        Raises:
            HydraulicRangeError: A pressure is no longer a finite number (the state is left as it
                was; the error names the first such cylinder).
        """
        c, p, lam = self.cylinder, state.pressures_pa, self.valve.laminar_drop_pa
        opening = self._chamber_sign * state.spool  # e, (2, n)
        drop = np.where(opening > 0.0, c.supply_pa - p, p - c.return_pa)
        if drop.min() >= lam:  # every open land turbulent (the usual case): the plain root
            root = np.sqrt(drop)
            slope = 0.5 / root
        else:
            root, slope = signed_root(drop, lam), signed_root_slope(drop, lam)
        open_flow = self.k_v * opening * root
        q = open_flow + (self._leak_sum - 2.0 * self.leak * p)
        jac = -self.k_v * np.abs(opening) * slope - 2.0 * self.leak  # d q / d p, per chamber
        if c.piston_leakage_m3_s_pa:
            cross = c.piston_leakage_m3_s_pa * (p[0] - p[1])
            q = q + self._cross_sign * cross
        # beta / V of each chamber (inlined stiffness_per_volume of chamber_volumes_m3: hot path)
        g = 1.0 / ((self.volume_at_zero + self.signed_area * length_m) * self._inv_oil + self._line)
        gdt = g * dt_s
        dp = (gdt * q - g * (self.signed_area * (length_next_m - length_m))) / (1.0 - gdt * jac)
        new = p + dp
        limited = not (new.min() >= c.cavitation_pa and new.max() <= c.relief_pa)  # NaN: True
        if limited and not np.isfinite(new).all():
            bad = int(np.flatnonzero(~np.isfinite(new).all(axis=0))[0])
            raise HydraulicRangeError(
                f"cylinder {bad}: chamber pressure is not finite", cylinder=bad
            )
        if not (flows or limited):
            state.spool, state.spool_rate = spool_step(
                self.valve, state.spool, state.spool_rate, command, dt_s
            )
            state.pressures_pa = new
            return None
        q = q + jac * dp
        q_supply, q_return = self._supply_and_return(opening, open_flow, jac, p, dp)
        compression = dp / g
        vented = cavitated = _NONE
        if limited:
            new, compression, vented, cavitated = self._held_at_limits(state, p, new, g)
            q_return = q_return + vented.sum(axis=0) / dt_s
        state.spool, state.spool_rate = spool_step(
            self.valve, state.spool, state.spool_rate, command, dt_s
        )  # exact, see leg_pin.hydraulics.valve
        state.pressures_pa = new
        return StepFlows(q[0], q[1], q_supply, q_return, compression, vented, cavitated)

    def _supply_and_return(
        self, opening: np.ndarray, open_flow: np.ndarray, jac: np.ndarray, p, dp
    ) -> tuple[np.ndarray, np.ndarray]:
        """The step's flows from the supply and to return [m^3/s], (n,) each.

        Each chamber's open land is a supply land when its opening e > 0, a return land when
        e < 0 (signed: a reversed flow is a backflow into the supply, a suction from the tank),
        its flow at the step's end (the implicit step's slope applied); the leaking lands as well:
        supply lands pass C (p_s - p), return lands C (p - p_r). Their difference is the chambers'
        net inflow exactly.
        """
        c = self.cylinder
        open_end = open_flow + (jac + 2.0 * self.leak) * dp
        to_supply = opening > 0.0
        supply = np.where(to_supply, open_end, 0.0) + self.leak * (c.supply_pa - p - dp)
        back = np.where(to_supply, 0.0, -open_end) + self.leak * (p + dp - c.return_pa)
        return supply[0] + supply[1], back[0] + back[1]

    def _held_at_limits(
        self, state: HydraulicState, p: np.ndarray, new: np.ndarray, g: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Chambers below cavitation or above relief held there, the events counted.

        The vapour volume is counted, not kept as a state: a cavitated chamber recompressed later
        stiffens at once instead of first refilling its void (no walk of the walk table
        cavitates; a run that does should be read with that in mind).

        Args:
            state: The state (its event counters are incremented).
            p: Pressures at the step's start, (2, n) [Pa].
            new: Pressures the step reached, (2, n) [Pa].
            g: beta / V of each chamber, (2, n) [Pa/m^3].

        Returns:
            (pressures, compression, vented, cavitated): the held pressures [Pa], the oil's
            compression (V / beta) dp, the oil the relief valves vented and the vapour volume
            that formed, each (2, n) [m^3].
        """
        c = self.cylinder
        low, high = new < c.cavitation_pa, new > c.relief_pa
        cavitated = np.where(low, (c.cavitation_pa - new) / g, 0.0)
        vented = np.where(high, (new - c.relief_pa) / g, 0.0)
        state.cavitation_events += low & (p > c.cavitation_pa)
        state.relief_events += high & (p < c.relief_pa)
        held = np.clip(new, c.cavitation_pa, c.relief_pa)
        return held, (held - p) / g, vented, cavitated

    # ------------------------------------------------------------------ a state at rest
    def rest_state(self, force_n: np.ndarray) -> HydraulicState:
        """The state at rest that holds the pressure force ``force_n`` [N], (n,).

        At rest the valve flows vanish: with leakage, each chamber settles where its lands' flows
        balance, which sets the spool offset that holds the force (found by bisection). Without
        leakage any pressures that give the force hold; those of the slow limit are taken (the
        lands' drops in the ratio (A_ann / A_cap)^2 of a moving cylinder).

        Args:
            force_n: Pressure forces to hold [N], (n,) or one for all, inside the stall forces.

        Returns:
            A new state: spool at its holding offset, rate 0, the pressures.

        Raises:
            HydraulicsError: A force at or beyond a stall force.
        """
        c = self.cylinder
        force = np.broadcast_to(np.asarray(force_n, dtype=float), (self.count,)).copy()
        bad = ~((force < c.max_extend_force_n) & (force > -c.max_retract_force_n))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise HydraulicsError(
                f"cylinder {i}: force {force[i]!r} N breaks the limit "
                f"-{c.max_retract_force_n:.6g} N < force < {c.max_extend_force_n:.6g} N "
                "(the stall forces)"
            )
        zero = np.zeros(self.count)
        if self.leak <= 0.0:  # the slow limit's extending state
            return HydraulicState(zero, zero, np.stack(moving_chamber_pressures(force, zero, c)))
        lo, hi = -np.ones(self.count), np.ones(self.count)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            p = self._settled_pressures(mid)
            push = p[0] * self.a_cap - p[1] * self.a_ann < force
            lo, hi = np.where(push, mid, lo), np.where(push, hi, mid)
        spool = 0.5 * (lo + hi)
        return HydraulicState(spool, zero, self._settled_pressures(spool))

    def _settled_pressures(self, spool: np.ndarray) -> np.ndarray:
        """Chamber pressures (2, n) where each chamber's net valve flow vanishes (bisection)."""
        c = self.cylinder
        lo = np.full((2, self.count), c.return_pa)
        hi = np.full((2, self.count), c.supply_pa)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            filling = self.valve_flows(spool, mid) > 0.0  # net inflow: the pressure must rise
            lo, hi = np.where(filling, mid, lo), np.where(filling, hi, mid)
        return 0.5 * (lo + hi)


def _numba_available() -> bool:
    """Whether numba imports (the compiled step is used then)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


#: The zero (2, 1) volume of a step with no chamber out of range.
_NONE = np.zeros((2, 1))
