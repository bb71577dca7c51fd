"""The energy index eta = PE / (m g L1) of one trot (paper eq. 107-108).

Trot of four identical legs, the diagonal pairs half a period apart; every leg cycle is a swing of
period/2 then a stance of period/2; the body advances one step per period (L1 = step); m g = 2 x the
stance load (two stance legs). PE sums |tau ldot| over 4 legs and 3 cylinders by default (hydraulic
cylinders recover nothing); ``--signed`` integrates tau ldot. The hydraulic index (supply power
p_s Q, bore 32 mm, rod 20 mm, supply 21 MPa) is printed beside it. Default trot: straight, step
0.6 m, lift 0.10 m, period 1 s, 1200 N, the parameter file's nominal height.

Then the supply the trot asks for, quasi-static, with the parameter file's cylinder and valve
(:func:`leg_pin.analysis.energy.trot_supply`): the four legs' supply flow (mean, peak, one
cylinder's peak), supply power and throttling loss, chamber pressures, valve saturation,
cavitation, the pump and its accumulator, eta_hyd beside eta (``"supply"`` in --json).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..dynamics.base import CYLINDERS
from . import _options as opt
from ._finite import require_finite


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the trot, model, count, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_gait_options(parser, "energy")
    parser.add_argument(
        "--signed", action="store_true", help="integrate tau ldot instead of |tau ldot|"
    )
    opt.add_model_option(parser, timed=False)  # the energy quadrature evaluates scattered nodes
    opt.add_nodes_option(parser)
    opt.add_params_option(parser)
    opt.add_json_option(parser)


def energy_summary(result: Any, cylinder: Any) -> dict[str, Any]:
    """The energy result as a JSON-ready dict, with the hydraulic view of the same cycle.

    Args:
        result: An :class:`~leg_pin.analysis.energy.EnergyResult`.
        cylinder: The :class:`~leg_pin.hydraulics.CylinderSpec` of every cylinder.

    Returns:
        ``result.as_dict()`` plus hydraulic energy [J], eta_hydraulic, peak pressures [MPa], force
        margins, whether the supply can deliver, and the cylinder.
    """
    from ..analysis.energy.hydraulics import summarize

    out = result.as_dict()
    cycle = result.cycle
    hyd = summarize(cycle.traj.t, cycle.tau, cycle.ldot, cylinder, cycle.weights)
    assert (
        hyd.supply_energy_J is not None
    )  # given the quadrature weights, summarize integrates the supply energy
    supply_leg = float(hyd.supply_energy_J.sum())
    trot = result.trot
    out.update(
        {
            "hydraulic_energy_J": 4.0 * supply_leg,
            "eta_hydraulic": 4.0 * supply_leg / (trot.weight * trot.distance_m),
            "peak_pressure_MPa": dict(
                zip(CYLINDERS, (float(p) / 1e6 for p in hyd.peak_pressure_pa), strict=True)
            ),
            "min_force_margin": dict(zip(CYLINDERS, map(float, hyd.min_margin), strict=True)),
            "supply_can_deliver": hyd.supply_can_deliver,
            "cylinder": {
                "bore_m": cylinder.bore_m,
                "rod_m": cylinder.rod_m,
                "supply_pa": cylinder.supply_pa,
                "return_pa": cylinder.return_pa,
            },
        }
    )
    return out


def run(args: argparse.Namespace) -> int:
    """Compute the energy index and print it (or its JSON object).

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from ..analysis.energy import trot_energy, trot_supply

    params = opt.leg_parameters(args)
    trot = opt.trot_spec(args, params)
    if trot.height_m != params.nominal_height:
        params = params.replace(nominal_height=trot.height_m)
    result = trot_energy(trot, params, args.model, args.nodes, args.signed)
    summary = energy_summary(result, params.hydraulics.cylinder)
    supply = trot_supply(result, params.hydraulics.cylinder, params.hydraulics.valve)
    summary["supply"] = supply.summary()
    require_finite(summary, "energy summary")
    if args.json:
        print(json.dumps(summary))
        return 0
    kind = "signed tau ldot" if args.signed else "|tau ldot|"
    print(
        f"{trot.direction} trot: step {trot.step_m:g} m, lift {trot.lift_m:g} m, "
        f"period {trot.period_s:g} s, "
        f"m g = {trot.weight:g} N, model {args.model}, {args.nodes} nodes per period"
    )
    print(
        f"eta = {summary['eta']:.6g} ({kind}); "
        f"PE = {summary['energy_J']:.6g} J over one period, four legs"
    )
    print(
        "one leg, |tau ldot| per cylinder [J]: "
        + ", ".join(f"{k} {v:.4g}" for k, v in summary["leg_energy_abs_J"].items())
    )
    print(f"hydraulic index (supply power) eta_hyd = {summary['eta_hydraulic']:.6g}")
    for line in supply.lines():
        print(line)
    return 0
