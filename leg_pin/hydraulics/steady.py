"""The steady state of a cylinder moving through a four-way valve (the slow limit of the model).

numpy only, below the analyses that use it (:mod:`leg_pin.analysis.energy`).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..errors import HydraulicsError
from .spec import CylinderSpec


def _finite(values: npt.ArrayLike, what: str) -> np.ndarray:
    """``values`` as a float array, or HydraulicsError if an entry is not finite."""
    array = np.asarray(values, dtype=float)
    if not np.isfinite(array).all():
        raise HydraulicsError(f"{what} has non-finite entries")
    return array


def moving_chamber_pressures(
    tau: npt.ArrayLike, ldot: npt.ArrayLike, cylinder: CylinderSpec | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Both chamber pressures of a cylinder moving steadily through a four-way valve.

    :func:`leg_pin.analysis.energy.hydraulics.chamber_pressure` vents the idle chamber to
    return; a four-way valve throttles it instead, through a land of the same opening as the
    working one. With no leakage and no compression (steady motion), each land passes the flow
    A l_dot of its chamber, so the drops across the two open lands are in the ratio of the
    squared areas (Merritt, ch. 5):

    * extending (l_dot >= 0: supply -> cap, annulus -> return):
      p_ann - p_r = r^2 (p_s - p_cap), r = A_ann / A_cap;
    * retracting (annulus from supply, cap to return): p_cap - p_r = (p_s - p_ann) / r^2;

    and the pressure force p_cap A_cap - p_ann A_ann is tau. This is the slow limit of
    :mod:`leg_pin.hydraulics.actuators` (its pressures at a constant rate, friction and leakage
    aside), and the rest state that :meth:`~leg_pin.hydraulics.HydraulicActuators.rest_state`
    takes for a valve without leakage.

    Args:
        tau: Cylinder forces [N], any shape; > 0 pushes apart.
        ldot: Cylinder rates [m/s], tau's shape (its sign picks the open lands).
        cylinder: Cylinder and supply data (default: 32 mm bore, 20 mm rod, 21 MPa).

    Raises:
        HydraulicsError: tau or ldot has non-finite entries.

    Returns:
        (p_cap, p_ann) [Pa], each of tau's shape (beyond the stall forces one falls outside
        [p_r, p_s]: the valve cannot carry the force at that rate).
    """
    c = cylinder or CylinderSpec()
    tau = _finite(tau, "cylinder force tau")
    ldot = _finite(ldot, "cylinder rate ldot")
    a_cap, a_ann, ps, pr = c.cap_area_m2, c.annulus_area_m2, c.supply_pa, c.return_pa
    r2 = (a_ann / a_cap) ** 2
    ext_cap = (tau + a_ann * (pr + r2 * ps)) / (a_cap + r2 * a_ann)
    ret_ann = (pr * a_cap + ps * a_cap / r2 - tau) / (a_cap / r2 + a_ann)
    extending = ldot >= 0.0
    p_cap = np.where(extending, ext_cap, pr + (ps - ret_ann) / r2)
    p_ann = np.where(extending, pr + r2 * (ps - ext_cap), ret_ann)
    return p_cap, p_ann
