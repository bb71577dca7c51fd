"""``scripts/energy.py``: the energy index eta = PE / (m g L1) of one trot (paper eq. 107-108).

Trot of four identical legs, the diagonal pairs half a period apart; every leg cycle is a swing of
period/2 then a stance of period/2; the body advances one step per period (L1 = step); m g = 2 x the
stance load (two stance legs). PE sums |tau ldot| over 4 legs and 3 cylinders by default (hydraulic
cylinders recover nothing); ``--signed`` integrates tau ldot. The hydraulic index (supply power
p_s Q, bore 32 mm, rod 20 mm, supply 21 MPa) is printed beside it.
"""

from __future__ import annotations

import argparse
import json
import sys

from ..analysis.energy import DEFAULT_SAMPLES, MODELS, PERIOD_S, STANCE_LOAD_N, TrotSpec, trot_energy
from ..analysis.hydraulics import CylinderSpec, summarize
from ..errors import LegPinError
from ..model.params import default_parameters
from ..motion.gait import DIRECTIONS

CYLINDERS = ("upper", "lower", "swing")


def energy_summary(result, cylinder: CylinderSpec) -> dict:
    """The energy result as a JSON-ready dict, with the hydraulic view of the same cycle."""
    out = result.as_dict()
    cycle = result.cycle
    hyd = summarize(cycle.traj.t, cycle.tau, cycle.ldot, cylinder, cycle.weights)
    supply_leg = float(hyd.supply_energy_J.sum())
    trot = result.trot
    out.update(
        {
            "hydraulic_energy_J": 4.0 * supply_leg,
            "eta_hydraulic": 4.0 * supply_leg / (trot.weight * trot.distance_m),
            "peak_pressure_MPa": dict(zip(CYLINDERS, (float(p) / 1e6 for p in hyd.peak_pressure_pa), strict=True)),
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--direction", choices=sorted(DIRECTIONS), required=True, help="straight (X) or lateral (Y)")
    parser.add_argument("--step", type=float, required=True, help="step length lambda [m] (> 0)")
    parser.add_argument("--lift", type=float, required=True, help="lift height H [m] (>= 0)")
    parser.add_argument("--period", type=float, default=PERIOD_S, help="trot period [s] (default %(default)s)")
    parser.add_argument(
        "--load", type=float, default=STANCE_LOAD_N, help="stance load per leg [N] (default %(default)s)"
    )
    parser.add_argument(
        "--height", type=float, default=None, help="nominal stance height [m] (default: the parameters')"
    )
    parser.add_argument("--signed", action="store_true", help="integrate tau ldot instead of |tau ldot|")
    parser.add_argument("--model", choices=MODELS, default="hand", help="dynamics model (default %(default)s)")
    parser.add_argument(
        "--samples",
        type=int,
        default=DEFAULT_SAMPLES,
        help="quadrature nodes per period, multiple of 8 (default %(default)s)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    try:
        params = default_parameters()
        height = params.nominal_height if args.height is None else args.height
        if args.height is not None:
            params = params.replace(nominal_height=height)
        trot = TrotSpec(args.direction, args.step, args.lift, args.period, args.load, height)
        result = trot_energy(trot, None if args.height is None else params, args.model, args.samples, args.signed)
        summary = energy_summary(result, CylinderSpec())
    except LegPinError as exc:
        print(f"energy: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(summary))
        return 0
    kind = "signed tau ldot" if args.signed else "|tau ldot|"
    print(
        f"{trot.direction} trot: step {trot.step_m:g} m, lift {trot.lift_m:g} m, period {trot.period_s:g} s, "
        f"m g = {trot.weight:g} N, model {args.model}, {args.samples} nodes per period"
    )
    print(f"eta = {summary['eta']:.6g} ({kind}); PE = {summary['energy_J']:.6g} J over one period, four legs")
    print(
        "one leg, |tau ldot| per cylinder [J]: "
        + ", ".join(f"{k} {v:.4g}" for k, v in summary["leg_energy_abs_J"].items())
    )
    print(f"hydraulic index (supply power) eta_hyd = {summary['eta_hydraulic']:.6g}")
    return 0
