"""A gait's or trot's sampled forces reduced to a :class:`PeakPoint` or an :class:`EnergyPoint`."""

from __future__ import annotations

import numpy as np

from ...hydraulics.spec import CylinderSpec
from ...motion.gait import FootTrajectory, GaitSpec
from ..energy import LEG_COUNT, TrotSpec, abs_integral
from ..energy.hydraulics import summarize, supply_energy, supply_flow
from .results import EnergyPoint, PeakPoint


def peak_point(
    spec: GaitSpec, traj: FootTrajectory, tau, ldot, cylinder, keep_series: bool
) -> PeakPoint:
    mag = np.abs(tau)
    cols = np.arange(3)
    i = np.argmax(mag, axis=0)
    t = traj.t
    itd = int(np.argmin(np.abs(t - spec.swing_s)))
    swing, stance = ~traj.stance, traj.stance
    return PeakPoint(
        spec=spec,
        peak_n=mag[i, cols],
        peak_time_s=t[i],
        peak_in_stance=traj.stance[i],
        peak_stance_fraction=(t[i] - spec.swing_s) / spec.stance_s,
        touchdown_n=mag[itd],
        liftoff_n=mag[-1],
        swing_peak_n=mag[swing].max(axis=0) if swing.any() else np.zeros(3),
        stance_min_n=mag[stance].min(axis=0),
        hydraulics=summarize(t, tau, ldot, cylinder),
        series=(t, tau, ldot) if keep_series else None,
    )


def energy_point(
    trot: TrotSpec, traj: FootTrajectory, w, tau, ldot, cylinder: CylinderSpec, samples
) -> EnergyPoint:
    power = tau * ldot
    leg_abs = abs_integral(power, w)
    stance_power = np.where(traj.stance[:, None], power, 0.0)
    supply = supply_energy(ldot, w, cylinder)
    distance_weight = trot.weight * trot.distance_m
    flow = supply_flow(ldot, cylinder).sum(axis=1)
    # The diagonal pairs are half a period apart; with swing = stance the nodes of the second half
    # of the period are those of the first shifted by T/2 (same segments, same panels).
    half = len(flow) // 2
    robot_flow = 2.0 * (flow + np.roll(flow, half))
    return EnergyPoint(
        trot=trot,
        eta_abs=LEG_COUNT * float(leg_abs.sum()) / distance_weight,
        eta_signed=LEG_COUNT * float((w @ power).sum()) / distance_weight,
        leg_abs_J=leg_abs,
        leg_signed_J=w @ power,
        leg_abs_stance_J=abs_integral(stance_power, w),
        ground_work_J=float(w @ np.einsum("ni,ni->n", traj.f_ground, traj.v)),
        supply_J=supply,
        eta_hydraulic=LEG_COUNT * float(supply.sum()) / distance_weight,
        robot_peak_flow_m3_s=float(robot_flow.max()),
        samples=samples,
    )
