"""What the quadruped did in MuJoCo, as text: the standing test against its targets, the trot.

The runs and their numbers are :mod:`leg_pin.sim.stand` (:class:`StandResult`) and
:mod:`leg_pin.sim.servo_trot` (:class:`TrotResult`); these functions only write them out.
"""

from __future__ import annotations

import numpy as np

from ...model.description import ACTUATED_JOINTS
from ...model.quadruped_description import LEG_NAMES
from ...sim.servo_trot import TrotResult
from ...sim.stand import StandResult


def stand_report(result: StandResult) -> str:
    """The standing test's numbers against its targets.

    Args:
        result: The standing test (:func:`leg_pin.sim.stand.simulate_stand`).

    Returns:
        Lines of text (no trailing newline): the hold, height change, contact and cylinder forces.
    """
    err = result.cylinder_force_error
    lines = [
        f"quadruped standing in MuJoCo: settle {result.settle_s:g} s, hold {result.t[-1]:g} s, "
        f"wall {result.wall_s:.1f} s",
        f"  trunk height change over the hold: {1e3 * result.height_change_m:.3e} mm (target <= "
        "1 mm)",
        f"  sum of vertical contact forces vs m g = {result.weight_n:.2f} N: largest error "
        f"{100 * result.vertical_force_error:.4f} % (target <= 0.5 %)",
        "  vertical foot loads (MuJoCo vs leg_pin's static balance) [N]: "
        + ", ".join(
            f"{leg} {result.contact_force_n[-1, k, 2]:.2f} vs {result.static_loads_n[k]:.2f}"
            for k, leg in enumerate(LEG_NAMES)
        ),
        "  cylinder forces vs leg_pin's whole-robot static forces (error / leg's largest static "
        "force):",
    ]
    for k, leg in enumerate(LEG_NAMES):
        cells = ", ".join(
            f"{c.split('_')[1]} {result.tau[-1, k, j]:9.2f} N vs {result.static_tau[k, j]:9.2f} N "
            f"({100 * err[k, j]:.3f} %)"
            for j, c in enumerate(ACTUATED_JOINTS)
        )
        lines.append(f"    {leg}: {cells}")
    lines.append(f"  largest cylinder force error: {100 * err.max():.3f} % (target <= 1 %)")
    return "\n".join(lines)


def trot_report(result: TrotResult) -> str:
    """What the MuJoCo trot did: distance, slip, tipping, peak forces against the inverse dynamics.

    Args:
        result: The trot (:func:`leg_pin.sim.servo_trot.simulate_trot`).

    Returns:
        Lines of text (no trailing newline); the first two name the trot and how far the trunk went.
    """
    rpy = np.degrees(result.trunk_rpy_rad)
    s = result.trot
    lines = [
        f"quadruped trot in MuJoCo: {s.direction}, step {s.step_m:g} m, lift {s.lift_m:g} m, "
        f"period {s.period_s:g} s, {result.t[-1]:g} s simulated, wall {result.wall_s:.1f} s",
        f"  trunk travelled {result.distance_m():.4f} m along the walking direction (planned "
        f"{result.planned_distance_m():.4f} m); height "
        f"{result.trunk_position_m[:, 2].min():.4f}..{result.trunk_position_m[:, 2].max():.4f} m",
        f"  trunk roll {rpy[:, 0].min():+.3f}..{rpy[:, 0].max():+.3f} deg, pitch "
        f"{rpy[:, 1].min():+.3f}..{rpy[:, 1].max():+.3f} deg, yaw "
        f"{rpy[:, 2].min():+.3f}..{rpy[:, 2].max():+.3f} deg",
        "  largest stance-foot slip (middle 80 % of each stance): "
        f"{1e3 * result.stance_slip_m():.3f} mm",
        "  peak |servo force| vs peak |tau| of the whole-robot inverse dynamics [N]:",
    ]
    peaks, inv = result.peak_tau_n(), result.peak_inverse_dynamics_n
    for k, leg in enumerate(LEG_NAMES):
        cells = ", ".join(
            f"{c.split('_')[1]} {peaks[k, j]:8.1f} vs {inv[k, j]:8.1f}"
            for j, c in enumerate(ACTUATED_JOINTS)
        )
        lines.append(f"    {leg}: {cells}")
    return "\n".join(lines)
