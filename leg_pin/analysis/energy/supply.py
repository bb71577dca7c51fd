"""What a planned motion asks of its supply, quasi-static: flow, power, throttling, the pump.

From the cylinder forces tau and rates l_dot of a planned motion (inverse dynamics along the
gait; no simulation), with the cylinder and valve of the leg's parameters
(:class:`~leg_pin.hydraulics.CylinderSpec`, :class:`~leg_pin.hydraulics.ValveSpec`):

* supply flow Q: each cylinder fills its growing chamber from the supply
  (:func:`~leg_pin.analysis.energy.hydraulics.supply_flow`: A_cap l_dot extending,
  A_ann |l_dot| retracting), summed over the cylinders (and the legs); mean and peak [L/min],
  and the peak of one cylinder;
* supply power p_s Q, mean and peak [kW], and the throttling loss: the mean supply power less
  the net power the pistons take, the mean of sum tau l_dot (signed). In the four-way valve's
  steady state the two open lands throttle (p_s - p_cap) A_cap l_dot + (p_ann - p_r) A_ann l_dot
  = p_s Q - tau l_dot exactly, whatever tau's sign: a cylinder driven backwards (tau l_dot < 0)
  throttles its supply power and the power the load pushes in as well. Over a level periodic
  gait the net piston power is about 0, so nearly all the supply power is throttled. A negative
  loss means forces beyond the supply's reach (see
  :func:`~leg_pin.analysis.energy.hydraulics.force_margin`); the mean of sum |tau l_dot|, the
  power the cylinders exchange with the mechanism (the paper's eta), is reported beside it;
* the chamber pressures of the four-way valve's steady state
  (:func:`~leg_pin.analysis.energy.hydraulics.moving_chamber_pressures`), lowest and highest
  over the cycle, both chambers of every cylinder (outside [p_r, p_s] where the valve cannot
  carry the force at that rate);
* valve saturation: the fraction of the cycle during which a cylinder needs more flow than its
  valve passes at full travel at the quasi-static land drops, land by land. Extending, the
  cap fills through K_v sqrt(p_s - p_cap) and the annulus empties through
  K_v sqrt(p_ann - p_r); retracting, the annulus fills through K_v sqrt(p_s - p_ann) and the
  cap empties through K_v sqrt(p_cap - p_r) (K_v = :attr:`ValveSpec.flow_gain`; the laminar
  regime below :attr:`ValveSpec.laminar_drop_pa` is left out). The land of the smaller
  capacity for its flow binds: the valve saturates when either land's flow (A_cap |l_dot| or
  A_ann |l_dot|, the chamber it serves) exceeds that land's capacity. In the four-way steady
  state both lands need the same opening (their drops are in the ratio of the squared areas);
* cavitation: the samples (of every cylinder, every leg) at which a chamber's steady-state
  pressure lies below :attr:`CylinderSpec.cavitation_pa`. Under an overrunning load
  (tau l_dot < 0 beyond what the metering can hold) it is the filling (meter-in) chamber that
  is starved; beyond the stall force it is the emptying (meter-out) one; both are counted;
* the pump that carries the motion: the mean flow at p_s, with an accumulator that swings the
  volume the flow's excess over the mean draws (the range of int (Q - Q_mean) dt over the
  cycle), or the peak flow without one;
* eta_hyd = p_s int Q dt / (m g L1) beside the mechanical eta = int sum |tau l_dot| dt /
  (m g L1) (paper eq. 107-108).

Samples. Either quadrature nodes with their weights (:func:`leg_pin.motion.quadrature.quadrature`,
the energy index's), where the means follow the index's own rule
(:func:`~leg_pin.motion.quadrature.abs_integral` for |.|, so that p_s times the mean flow is
:func:`~leg_pin.analysis.energy.hydraulics.supply_energy` over the period); or instants over one
period with both ends included (the gait command's), where the means are the exact integrals of
the piecewise-linear interpolants of l_dot and tau l_dot. A fraction of the cycle is the
weighted share of the samples (the quadrature weights, or the trapezoid's). The accumulator's
swing integrates the interpolated flow over the samples closed into one period (quadrature nodes
wrapped around), with that rule's own mean, so that it returns to its start.

The trot (:func:`trot_supply`): four identical legs, the diagonal pairs half a period apart
(:mod:`leg_pin.analysis.energy.index`); the second pair's samples are the first pair's rolled by
half the nodes (the quadrature's node set repeats after half a period when swing = stance).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ...errors import HydraulicsError
from ...hydraulics.spec import L_PER_MIN, CylinderSpec, ValveSpec
from ...model.kinematics import CYLINDERS
from ...motion.quadrature import abs_integral
from .hydraulics import moving_chamber_pressures, supply_flow
from .index import LEG_COUNT

if TYPE_CHECKING:
    from .index import EnergyResult


@dataclass(frozen=True)
class SupplyFigures:
    """The supply side of a planned motion, quasi-static (SI units; flows in L/min, powers in kW).

    Attributes:
        supply_pa: Supply pressure p_s [Pa].
        period_s: The cycle's period [s].
        legs: Legs summed (1: one leg's cycle; 4: the trot).
        mean_flow_l_min: Mean supply flow, all legs and cylinders [L/min]; the pump's flow.
        peak_flow_l_min: Peak supply flow, all legs and cylinders [L/min]; the pump's flow without
            an accumulator.
        peak_cylinder_flow_l_min: Peak supply flow of one cylinder [L/min].
        mean_power_kw: Mean supply power p_s Q [kW].
        peak_power_kw: Peak supply power p_s Q [kW].
        mechanical_power_kw: Mean of sum |tau l_dot|, the power the cylinders exchange with the
            mechanism [kW] (the paper's eta counts it).
        piston_power_kw: Mean of sum tau l_dot (signed), the net power the pistons take [kW].
        throttling_loss_kw: mean_power_kw - piston_power_kw, throttled by the valves [kW]
            (< 0: forces beyond the supply's reach).
        pressure_min_pa: Lowest steady-state chamber pressure, both chambers [Pa].
        pressure_max_pa: Highest steady-state chamber pressure, both chambers [Pa].
        valve_saturated_fraction: Per cylinder (upper, lower, swing), the largest over the legs,
            the fraction of the cycle its valve would need more than full travel [-].
        cavitation_instants: Samples x cylinders x legs with a chamber below the cavitation
            pressure.
        accumulator_m3: Range of int (Q - Q_mean) dt over the cycle [m^3]: the oil an accumulator
            swings so that a pump of the mean flow carries the motion.
        eta_hyd: p_s int Q dt / (m g L1) [-] (None: no weight or no distance given).
        eta: int sum |tau l_dot| dt / (m g L1) [-] (None likewise).
    """

    supply_pa: float
    period_s: float
    legs: int
    mean_flow_l_min: float
    peak_flow_l_min: float
    peak_cylinder_flow_l_min: float
    mean_power_kw: float
    peak_power_kw: float
    mechanical_power_kw: float
    piston_power_kw: float
    throttling_loss_kw: float
    pressure_min_pa: float
    pressure_max_pa: float
    valve_saturated_fraction: tuple[float, ...]
    cavitation_instants: int
    accumulator_m3: float
    eta_hyd: float | None
    eta: float | None

    @property
    def valve_saturated_s(self) -> float:
        """Longest time per cycle one valve would need more than full travel [s]."""
        return max(self.valve_saturated_fraction, default=0.0) * self.period_s

    def summary(self) -> dict[str, Any]:
        """The figures as a JSON-ready dictionary (the saturation per cylinder by name)."""
        out = dict(self.__dict__)
        fractions = self.valve_saturated_fraction
        out["valve_saturated_fraction"] = (
            dict(zip(CYLINDERS, fractions, strict=True))
            if len(fractions) == len(CYLINDERS)
            else list(fractions)
        )
        out["valve_saturated_s"] = self.valve_saturated_s
        return out

    def lines(self) -> list[str]:
        """The figures as report lines (the first a heading, the others indented)."""
        legs = "one leg" if self.legs == 1 else f"{self.legs} legs"
        p_s = f"{self.supply_pa / 1e6:g} MPa"
        fractions = self.valve_saturated_fraction
        worst = max(fractions, default=0.0)
        which = ""
        if worst > 0.0:
            k = fractions.index(worst)
            which = f", {CYLINDERS[k] if len(fractions) == len(CYLINDERS) else f'cylinder {k}'}"
        eta = (
            "not defined (no load or no step)"
            if self.eta_hyd is None or self.eta is None
            else f"{self.eta_hyd:.4g} (supply power) vs eta {self.eta:.4g} (|tau ldot|)"
        )
        return [
            f"supply, quasi-static ({p_s}, {legs}):",
            f"  flow mean {self.mean_flow_l_min:.2f} L/min, peak {self.peak_flow_l_min:.2f} L/min "
            f"(one cylinder {self.peak_cylinder_flow_l_min:.2f} L/min)",
            f"  power p_s Q mean {self.mean_power_kw:.3f} kW, peak {self.peak_power_kw:.3f} kW; "
            f"throttled {self.throttling_loss_kw:.3f} kW",
            f"  pistons: net {_no_negative_zero(self.piston_power_kw, 3)} kW, |tau ldot| "
            f"{self.mechanical_power_kw:.3f} kW",
            f"  chambers {self.pressure_min_pa / 1e6:.2f} to {self.pressure_max_pa / 1e6:.2f} MPa; "
            f"valves at full travel {100.0 * worst:.1f} % of the cycle "
            f"({self.valve_saturated_s:.3f} s{which})",
            f"  cavitation at {self.cavitation_instants} samples",
            f"  pump: {self.mean_flow_l_min:.2f} L/min at {p_s} with a "
            f"{self.accumulator_m3 * 1e6:.1f} cm^3 accumulator swing, or "
            f"{self.peak_flow_l_min:.2f} L/min without",
            f"  eta_hyd {eta}",
        ]


def _array(values, what: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if not np.isfinite(array).all():
        raise HydraulicsError(f"{what} has non-finite entries")
    return array


def _column(h: np.ndarray, like: np.ndarray) -> np.ndarray:
    """``h`` (M,) shaped to broadcast against ``like`` (M, ...)."""
    return h.reshape((-1,) + (1,) * (like.ndim - 1))


def _interval_abs(f: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Exact int |L| dt of the linear interpolant L on each interval, (M, ...) [f x s].

    Args:
        f: Values at the M + 1 interval ends, (M + 1, ...).
        h: Interval widths, (M,) [s].
    """
    a, b = f[:-1], f[1:]
    abs_a, abs_b = np.abs(a), np.abs(b)
    same = a * b >= 0.0
    # A sign change: L is zero at the fraction |a| / (|a| + |b|) of the interval.
    crossing = 0.5 * (a * a + b * b) / np.where(same, 1.0, abs_a + abs_b)
    return _column(h, f) * np.where(same, 0.5 * (abs_a + abs_b), crossing)


def _interval_flow(ldot: np.ndarray, h: np.ndarray, c: CylinderSpec) -> np.ndarray:
    """Exact int Q dt of the interpolated rates on each interval, summed over cylinders, (M,)."""
    # Q = A_cap max(v, 0) + A_ann max(-v, 0) = (A_cap + A_ann)/2 |v| + (A_cap - A_ann)/2 v
    mean_area = 0.5 * (c.cap_area_m2 + c.annulus_area_m2)
    diff_area = 0.5 * (c.cap_area_m2 - c.annulus_area_m2)
    signed = 0.5 * _column(h, ldot) * (ldot[:-1] + ldot[1:])
    volume = mean_area * _interval_abs(ldot, h) + diff_area * signed
    return volume.reshape(volume.shape[0], -1).sum(axis=1)


def _saturated(
    ldot: np.ndarray, p_cap: np.ndarray, p_ann: np.ndarray, c: CylinderSpec, valve: ValveSpec
) -> np.ndarray:
    """Where either open land's flow exceeds its capacity K_v sqrt(drop) at full travel."""
    speed = np.abs(ldot)
    extending = ldot >= 0.0
    k_v = valve.flow_gain
    # The land filling the growing chamber (from supply) and the one emptying the other (to
    # return): their flows and drops.
    fill_flow = np.where(extending, c.cap_area_m2, c.annulus_area_m2) * speed
    drain_flow = np.where(extending, c.annulus_area_m2, c.cap_area_m2) * speed
    fill_drop = c.supply_pa - np.where(extending, p_cap, p_ann)
    drain_drop = np.where(extending, p_ann, p_cap) - c.return_pa
    fill_capacity = k_v * np.sqrt(np.maximum(fill_drop, 0.0))
    drain_capacity = k_v * np.sqrt(np.maximum(drain_drop, 0.0))
    return (fill_flow > fill_capacity) | (drain_flow > drain_capacity)


def _no_negative_zero(value: float, digits: int) -> str:
    """``value`` with ``digits`` decimals, a value that rounds to zero written 0 (never -0)."""
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _checked_motion(t, tau, ldot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """T (N,), tau and ldot (N, C) or (N, L, C) as checked arrays (HydraulicsError)."""
    t = _array(t, "sample instants t")
    tau = _array(tau, "cylinder force tau")
    ldot = _array(ldot, "cylinder rate ldot")
    if tau.ndim not in (2, 3) or tau.shape != ldot.shape or t.shape != (tau.shape[0],):
        raise HydraulicsError(
            "need t (N,), tau and ldot (N, C) or (N, L, C); got "
            f"{t.shape}, {tau.shape}, {ldot.shape}"
        )
    if t.size < 2 or (np.diff(t) <= 0.0).any():
        raise HydraulicsError("the sample instants t must be at least two, increasing")
    return t, tau, ldot


def _cycle_integrals(t, tau, ldot, weights, c: CylinderSpec):
    """(period, weights, supply volume, int |tau l_dot|, int tau l_dot, closed t, closed l_dot).

    Units: s, s (N,), m^3, J, J, s, m/s.

    With quadrature weights the nodes close into one period (the last interval wraps around to
    the first node); without, the instants' own piecewise-linear rule over both ends.
    """
    power = tau * ldot  # signed: the |.| rules handle its sign changes
    if weights is not None:
        w = _array(weights, "quadrature weights")
        if w.shape != t.shape or (w <= 0.0).any():
            raise HydraulicsError(f"need positive weights of t's shape {t.shape}, got {w.shape}")
        period = float(w.sum())
        mean_area = 0.5 * (c.cap_area_m2 + c.annulus_area_m2)
        diff_area = 0.5 * (c.cap_area_m2 - c.annulus_area_m2)
        volume = (
            mean_area * abs_integral(ldot, w).sum() + diff_area * np.tensordot(w, ldot, 1).sum()
        )
        work = float(abs_integral(power, w).sum())
        net = float(np.tensordot(w, power, 1).sum())
        # The nodes closed into one period: the last interval wraps around to the first node.
        t_closed = np.append(t, t[0] + period)
        ldot_closed = np.concatenate((ldot, ldot[:1]))
    else:
        period = float(t[-1] - t[0])
        h = np.diff(t)
        w = np.zeros_like(t)
        w[:-1] += 0.5 * h
        w[1:] += 0.5 * h
        volume = _interval_flow(ldot, h, c).sum()
        work = float(_interval_abs(power, h).sum())
        net = float(
            (0.5 * (power[1:] + power[:-1]) * h.reshape((-1,) + (1,) * (power.ndim - 1))).sum()
        )
        t_closed, ldot_closed = t, ldot
    return period, w, float(volume), work, net, t_closed, ldot_closed


def accumulator_swing_m3(interval_m3: np.ndarray, h_s: np.ndarray) -> float:
    """The oil an accumulator swings so that a pump of the mean flow carries the flow [m^3].

    The range of int (Q - Q_mean) dt, Q_mean the mean of the same intervals (a mean taken
    elsewhere would add a trend that grows with the record).

    Args:
        interval_m3: Supply volume int Q dt of each interval, (M,) [m^3].
        h_s: The intervals' widths, (M,) [s].
    """
    excess = interval_m3 - h_s * (interval_m3.sum() / h_s.sum())
    swing = np.concatenate(([0.0], np.cumsum(excess)))
    return float(swing.max() - swing.min())


def supply_figures(
    t,
    tau,
    ldot,
    cylinder: CylinderSpec | None = None,
    valve: ValveSpec | None = None,
    weights=None,
    weight_n: float | None = None,
    distance_m: float | None = None,
) -> SupplyFigures:
    """The quasi-static supply figures of one cycle of a planned motion.

    Args:
        t: Sample instants, (N,) [s], increasing: quadrature nodes inside one period (with
            ``weights``), or instants over one period with both ends included (without).
        tau: Cylinder forces, (N, C) for one leg or (N, L, C) for L legs [N]; > 0 pushes apart.
        ldot: Cylinder rates, tau's shape [m/s].
        cylinder: Cylinder and supply data (default: the project's, :class:`CylinderSpec`).
        valve: Servo valve of every cylinder (default: the project's, :class:`ValveSpec`).
        weights: Quadrature weights (N,) [s] summing to the period (None: the instants' own
            piecewise-linear rule).
        weight_n: Weight m g the motion carries [N], for eta and eta_hyd.
        distance_m: Distance L1 the body travels in one period [m], for eta and eta_hyd.

    Returns:
        The :class:`SupplyFigures`.

    Raises:
        HydraulicsError: Shapes that do not match, non-finite entries, or instants that do not
            increase.
    """
    c = cylinder or CylinderSpec()
    v = valve or ValveSpec()
    t, tau, ldot = _checked_motion(t, tau, ldot)
    legs = 1 if tau.ndim == 2 else tau.shape[1]
    cycle = _cycle_integrals(t, tau, ldot, weights, c)
    period, w, volume, work, net, t_closed, ldot_closed = cycle
    flow = supply_flow(ldot, c)
    robot_flow = flow.reshape(flow.shape[0], -1).sum(axis=1)
    mean_flow = float(volume) / period
    mean_power = c.supply_pa * mean_flow
    mechanical_power = work / period

    p_cap, p_ann = moving_chamber_pressures(tau, ldot, c)
    pressures = np.concatenate((p_cap.ravel(), p_ann.ravel()))
    saturated = _saturated(ldot, p_cap, p_ann, c, v)
    fractions = np.tensordot(w, saturated.astype(float), 1) / period  # (C,) or (L, C)
    per_cylinder = fractions if fractions.ndim == 1 else fractions.max(axis=0)
    cavitating = np.minimum(p_cap, p_ann) < c.cavitation_pa

    eta_hyd = eta = None
    if weight_n is not None and distance_m is not None and weight_n * distance_m > 0.0:
        eta_hyd = c.supply_pa * float(volume) / (weight_n * distance_m)
        eta = work / (weight_n * distance_m)
    return SupplyFigures(
        supply_pa=c.supply_pa,
        period_s=period,
        legs=legs,
        mean_flow_l_min=mean_flow / L_PER_MIN,
        peak_flow_l_min=float(robot_flow.max()) / L_PER_MIN,
        peak_cylinder_flow_l_min=float(flow.max()) / L_PER_MIN,
        mean_power_kw=mean_power / 1e3,
        peak_power_kw=c.supply_pa * float(robot_flow.max()) / 1e3,
        mechanical_power_kw=mechanical_power / 1e3,
        piston_power_kw=net / period / 1e3,
        throttling_loss_kw=(mean_power - net / period) / 1e3,
        pressure_min_pa=float(pressures.min()),
        pressure_max_pa=float(pressures.max()),
        valve_saturated_fraction=tuple(float(f) for f in per_cylinder),
        cavitation_instants=int(cavitating.sum()),
        accumulator_m3=accumulator_swing_m3(
            _interval_flow(ldot_closed, np.diff(t_closed), c), np.diff(t_closed)
        ),
        eta_hyd=eta_hyd,
        eta=eta,
    )


def trot_legs(values, t, period_s: float) -> np.ndarray:
    """One leg's samples as the trot's four legs, the diagonal pairs half a period apart.

    Args:
        values: One leg's values at the quadrature nodes, (N, ...).
        t: The nodes, (N,) [s], whose set repeats after half a period (swing = stance).
        period_s: The period [s].

    Returns:
        (N, 4, ...): legs 0 and 1 as given, legs 2 and 3 at t + period/2 (the nodes rolled by
        N/2).

    Raises:
        HydraulicsError: The nodes do not repeat after half a period.
    """
    values = np.asarray(values, dtype=float)
    t = np.asarray(t, dtype=float)
    half = t.shape[0] // 2
    if t.shape[0] % 2 or not np.allclose(
        t[half:], t[:half] + 0.5 * period_s, rtol=0.0, atol=1e-9 * period_s
    ):
        raise HydraulicsError("the trot's nodes do not repeat after half a period")
    later = np.roll(values, -half, axis=0)
    pair = LEG_COUNT // 2
    return np.stack([values] * pair + [later] * (LEG_COUNT - pair), axis=1)


def trot_supply(
    result: EnergyResult, cylinder: CylinderSpec | None = None, valve: ValveSpec | None = None
) -> SupplyFigures:
    """The supply figures of the trot of :func:`~leg_pin.analysis.energy.trot_energy`: 4 legs.

    Args:
        result: The trot's :class:`~leg_pin.analysis.energy.EnergyResult` (one leg's cycle at
            the quadrature nodes).
        cylinder: Cylinder and supply data (the leg parameters' ``hydraulics.cylinder``).
        valve: Servo valve (the leg parameters' ``hydraulics.valve``).

    Returns:
        The :class:`SupplyFigures` of the robot, eta and eta_hyd over m g and the step.
    """
    cycle, trot = result.cycle, result.trot
    t = cycle.traj.t
    return supply_figures(
        t,
        trot_legs(cycle.tau, t, trot.period_s),
        trot_legs(cycle.ldot, t, trot.period_s),
        cylinder,
        valve,
        weights=cycle.weights,
        weight_n=trot.weight,
        distance_m=trot.distance_m,
    )


__all__ = [
    "SupplyFigures",
    "accumulator_swing_m3",
    "supply_figures",
    "trot_legs",
    "trot_supply",
]
