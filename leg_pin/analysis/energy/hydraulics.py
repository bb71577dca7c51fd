"""Hydraulic view of the cylinder forces (beyond the paper).

Chamber pressure, force margin, flow, and an energy index from the supply power.

Model: each leg cylinder is a single-rod (differential) cylinder driven by a four-way servo
valve from a constant-pressure supply p_s, with the other chamber at the return pressure p_r.

* Areas: cap side A_cap = pi bore^2 / 4, annulus A_ann = pi (bore^2 - rod^2) / 4.
* Force tau > 0 (pushing the cylinder apart, the project's sign convention) is produced by the
  cap chamber: p_cap A_cap - p_r A_ann = tau, so the cap pressure needed is
  p = (tau + p_r A_ann) / A_cap. tau < 0 (pulling) is produced by the annulus:
  p = (-tau + p_r A_cap) / A_ann.
* The largest force the supply can give is F_ext = p_s A_cap - p_r A_ann when pushing and
  F_ret = p_s A_ann - p_r A_cap when pulling. The force margin is 1 - |tau| / F_available in the
  direction needed (1: no load, 0: at the limit, < 0: the supply cannot produce the force).
  The valve's own pressure drop, which a moving cylinder also needs, is not included, so the
  margin is an upper bound.
* Flow drawn from the supply: the chamber that grows is connected to supply (the other one to
  return), so Q = A_cap ldot when extending (ldot > 0) and Q = A_ann |ldot| when retracting;
  leakage and oil compressibility are neglected.
* Supply power p_s Q is what a constant-pressure supply delivers whatever the force: the valve
  throttles the difference, and a cylinder driven backwards by the load (tau ldot < 0) still
  draws supply flow into its growing chamber. The hydraulic energy index is
  eta_hyd = sum over legs and cylinders of int p_s Q dt over one period / (m g L1), beside the
  mechanical eta of :mod:`leg_pin.analysis.energy`. Its ratio to the mechanical index is the
  efficiency lost to throttling at constant supply pressure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import HydraulicsError
from ...hydraulics.spec import CylinderSpec
from ...hydraulics.steady import moving_chamber_pressures as moving_chamber_pressures


def _array(values, what: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if not np.isfinite(array).all():
        raise HydraulicsError(f"{what} has non-finite entries")
    return array


def chamber_pressure(tau, cylinder: CylinderSpec | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Pressure the working chamber needs to produce each force.

    Args:
        tau: Cylinder forces [N], any shape; > 0 pushes apart.
        cylinder: Cylinder and supply data (default: 32 mm bore, 20 mm rod, 21 MPa).

    Returns:
        (pressure [Pa], cap_side): the needed pressure and True where it is the cap chamber
        (tau >= 0), False where it is the annulus (tau < 0); both of tau's shape.
    """
    c = cylinder or CylinderSpec()
    tau = _array(tau, "cylinder force tau")
    cap = tau >= 0.0
    pressure = np.where(
        cap,
        (tau + c.return_pa * c.annulus_area_m2) / c.cap_area_m2,
        (-tau + c.return_pa * c.cap_area_m2) / c.annulus_area_m2,
    )
    return pressure, cap


def force_margin(tau, cylinder: CylinderSpec | None = None) -> np.ndarray:
    """1 - |tau| / (largest force the supply gives in tau's direction), tau's shape [-].

    1 for no force, 0 at the supply's limit, negative where the supply cannot produce the force.
    """
    c = cylinder or CylinderSpec()
    tau = _array(tau, "cylinder force tau")
    available = np.where(tau >= 0.0, c.max_extend_force_n, c.max_retract_force_n)
    return 1.0 - np.abs(tau) / available


def supply_flow(ldot, cylinder: CylinderSpec | None = None) -> np.ndarray:
    """Flow drawn from the supply by each cylinder, ldot's shape [m^3/s] (>= 0).

    A_cap ldot when extending, A_ann |ldot| when retracting.
    """
    c = cylinder or CylinderSpec()
    ldot = _array(ldot, "cylinder rate ldot")
    return np.where(ldot >= 0.0, c.cap_area_m2 * ldot, -c.annulus_area_m2 * ldot)


@dataclass(frozen=True)
class HydraulicSummary:
    """Hydraulic demands of one leg along a gait cycle (per cylinder: upper, lower, swing).

    Attributes:
        peak_pressure_pa: Largest chamber pressure needed, (3,) [Pa].
        peak_pressure_time_s: When it is needed, (3,) [s].
        peak_pressure_cap_side: Whether that chamber is the cap side, (3,).
        min_margin: Smallest force margin, (3,) [-] (< 0: the supply cannot deliver the force).
        min_margin_time_s: When it occurs, (3,) [s].
        peak_flow_m3_s: Largest supply flow, (3,) [m^3/s].
        peak_leg_flow_m3_s: Largest supply flow of the whole leg (sum of its cylinders) [m^3/s].
        supply_energy_J: One leg's int p_s Q dt over the cycle, (3,) [J] (needs quadrature weights).
        cylinder: The cylinder and supply data used.
    """

    peak_pressure_pa: np.ndarray
    peak_pressure_time_s: np.ndarray
    peak_pressure_cap_side: np.ndarray
    min_margin: np.ndarray
    min_margin_time_s: np.ndarray
    peak_flow_m3_s: np.ndarray
    peak_leg_flow_m3_s: float
    supply_energy_J: np.ndarray | None
    cylinder: CylinderSpec

    @property
    def supply_can_deliver(self) -> bool:
        """True if every force along the cycle is within the supply's reach (margin >= 0)."""
        return bool((self.min_margin >= 0.0).all())


def supply_energy(ldot, weights, cylinder: CylinderSpec | None = None) -> np.ndarray:
    """Energy the supply delivers to each cylinder, int p_s Q dt, with quadrature weights [J].

    Args:
        ldot: Cylinder rates at the quadrature nodes, (N, 3) [m/s].
        weights: Quadrature weights, (N,) [s].
        cylinder: Cylinder and supply data.

    Returns:
        (3,) [J]. Q = A ldot is linear on each side of ldot = 0, so its kinks are mild; the rule's
        accuracy is that of :func:`leg_pin.motion.quadrature.abs_integral`.
    """
    from ...motion.quadrature import abs_integral

    c = cylinder or CylinderSpec()
    ldot = _array(ldot, "cylinder rate ldot")
    w = _array(weights, "quadrature weights")
    # Q = A_cap max(ldot, 0) + A_ann max(-ldot, 0) = (A_cap + A_ann)/2 |ldot| + (A_cap - A_ann)/2
    # ldot.
    mean_area = 0.5 * (c.cap_area_m2 + c.annulus_area_m2)
    diff_area = 0.5 * (c.cap_area_m2 - c.annulus_area_m2)
    volume = mean_area * abs_integral(ldot, w) + diff_area * (w @ ldot)
    return c.supply_pa * volume


def summarize(t, tau, ldot, cylinder: CylinderSpec | None = None, weights=None) -> HydraulicSummary:
    """Pressures, margins and flows of one leg along a cycle.

    Args:
        t: Sample instants, (N,) [s].
        tau: Cylinder forces, (N, 3) [N].
        ldot: Cylinder rates, (N, 3) [m/s].
        cylinder: Cylinder and supply data (default: 32 mm bore, 20 mm rod, 21 MPa).
        weights: Quadrature weights (N,) [s] for the supply energy (None: not computed).
    """
    c = cylinder or CylinderSpec()
    t = _array(t, "sample instants t")
    tau = _array(tau, "cylinder force tau")
    ldot = _array(ldot, "cylinder rate ldot")
    if tau.ndim != 2 or tau.shape[1] != 3 or tau.shape != ldot.shape or t.shape != (tau.shape[0],):
        raise HydraulicsError(
            f"need t (N,), tau and ldot (N, 3); got {t.shape}, {tau.shape}, {ldot.shape}"
        )
    pressure, cap = chamber_pressure(tau, c)
    margin = force_margin(tau, c)
    flow = supply_flow(ldot, c)
    ip = np.argmax(pressure, axis=0)
    im = np.argmin(margin, axis=0)
    cols = np.arange(3)
    return HydraulicSummary(
        peak_pressure_pa=pressure[ip, cols],
        peak_pressure_time_s=t[ip],
        peak_pressure_cap_side=cap[ip, cols],
        min_margin=margin[im, cols],
        min_margin_time_s=t[im],
        peak_flow_m3_s=flow.max(axis=0),
        peak_leg_flow_m3_s=float(flow.sum(axis=1).max()),
        supply_energy_J=None if weights is None else supply_energy(ldot, weights, c),
        cylinder=c,
    )
