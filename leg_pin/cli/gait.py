"""One leg's gait cycle (paper eq. 105-106) through a dynamics model: forces as a CSV or a summary.

--csv writes t, p, v, a, ground force, cylinder lengths, rates and forces (SI units); without it
a short summary is printed, then the supply the cycle asks for, quasi-static, with the parameter
file's cylinder and valve (:func:`leg_pin.analysis.energy.supply_figures`: supply flow, power and
throttling loss, chamber pressures, valve saturation, cavitation, the pump, and the one-leg
eta_hyd beside eta over m g = the stance load and L1 = the step). --json prints the summary and
the supply figures (``"supply"``) as one JSON object instead.

Defaults: the paper's validation case (lateral, step 0.10 m, lift 0.20 m, swing 1 s, stance 1 s:
--period 2, load 1200 N, height = the parameter file's nominal height, 0.80 m), 2001 instants,
hand-derived Lagrangian model, the packaged leg (--params: your own leg parameter file).
"""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING, Any

import numpy as np

from ..dynamics.base import DynamicsResult
from ..dynamics.registry import get_model
from ..model.kinematics import CYLINDERS
from ..model.params import LegParameters
from ..motion.gait import FootTrajectory, GaitSpec, check_workspace, gait_trajectory
from ..motion.trajectory_csv import write_csv
from . import _options as opt
from ._finite import require_finite
from ._paths import output_file

if TYPE_CHECKING:
    from ..analysis.energy.supply import SupplyFigures


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the gait, count, model, parameter and output options.

    Args:
        parser: The subcommand's parser.
    """
    opt.add_gait_options(parser, "gait")
    opt.add_instants_option(parser, "equally spaced instants over one period, both ends included")
    opt.add_model_option(parser)
    opt.add_params_option(parser)
    opt.add_csv_option(parser, "write the samples to this CSV file")
    opt.add_json_option(parser)


def run_dynamics(model: str, traj: FootTrajectory, params: LegParameters) -> DynamicsResult:
    """Cylinder lengths, rates and forces along ``traj`` with a model of the registry.

    Args:
        model: A registered dynamics model ("hand", "pinocchio", ...).
        traj: The foot trajectory [m, m/s, m/s^2, N].
        params: Leg parameters.

    Returns:
        The :class:`~leg_pin.dynamics.base.DynamicsResult` (tau, lengths, ldot, each (N, 3)).
    """
    return get_model(model, params).inverse_dynamics(
        traj.p, traj.v, traj.a, traj.f_ground, t=traj.t
    )


def summary(spec: GaitSpec, traj: FootTrajectory, result: DynamicsResult, model: str) -> str:
    """Peak force, its instant and phase, stroke and rate range per cylinder, as text.

    Args:
        spec: The gait.
        traj: Its trajectory.
        result: The model's forces [N], lengths [m] and rates [m/s] along it.
        model: The model's registry name.
    """
    tau, lengths, ldot = (np.asarray(getattr(result, name)) for name in ("tau", "lengths", "ldot"))
    lines = [
        f"{spec.direction} gait: step {spec.step_m:g} m, lift {spec.lift_m:g} m, "
        f"swing {spec.swing_s:g} s, "
        f"stance {spec.stance_s:g} s, load {spec.load_n:g} N, height {spec.height_m:g} m; "
        f"{len(traj)} samples, model {model}",
        f"{'cylinder':<9} {'peak |tau| [N]':>14} {'at t [s]':>9} {'phase':>7} "
        f"{'stroke [m]':>19} {'ldot [m/s]':>19}",
    ]
    for j, name in enumerate(CYLINDERS):
        i = int(np.argmax(np.abs(tau[:, j])))
        phase = "stance" if traj.stance[i] else "swing"
        lines.append(
            f"{name:<9} {abs(tau[i, j]):14.2f} {traj.t[i]:9.4f} {phase:>7} "
            f"{lengths[:, j].min():9.5f}..{lengths[:, j].max():.5f} "
            f"{ldot[:, j].min():+9.5f}..{ldot[:, j].max():+.5f}"
        )
    return "\n".join(lines)


def gait_supply(
    spec: GaitSpec, traj: FootTrajectory, result: DynamicsResult, params: LegParameters
) -> SupplyFigures:
    """The supply figures of one leg's cycle, quasi-static, with the parameters' cylinder and valve.

    Args:
        spec: The gait.
        traj: Its trajectory (instants over one period, both ends included).
        result: The model's forces [N] and rates [m/s] along it.
        params: Leg parameters (``hydraulics.cylinder``, ``hydraulics.valve``).

    Returns:
        The :class:`~leg_pin.analysis.energy.SupplyFigures` of the leg; eta and eta_hyd over
        m g = the stance load and L1 = the step (None when either is 0).
    """
    from ..analysis.energy.supply import supply_figures

    return supply_figures(
        traj.t,
        np.asarray(result.tau),
        np.asarray(result.ldot),
        params.hydraulics.cylinder,
        params.hydraulics.valve,
        weight_n=spec.load_n,
        distance_m=spec.step_m,
    )


def gait_json(
    spec: GaitSpec,
    traj: FootTrajectory,
    result: DynamicsResult,
    model: str,
    supply: SupplyFigures,
) -> dict[str, Any]:
    """The summary's figures and the supply figures as a JSON-ready dict (SI units).

    Args:
        spec: The gait.
        traj: Its trajectory.
        result: The model's forces [N], lengths [m] and rates [m/s] along it.
        model: The model's registry name.
        supply: The :class:`~leg_pin.analysis.energy.SupplyFigures` of :func:`gait_supply`.

    Returns:
        The gait, the samples and model, per cylinder its peak |tau| [N] with instant [s] and
        phase, stroke [m] and rate range [m/s], and ``"supply"``.
    """
    tau, lengths, ldot = (np.asarray(getattr(result, name)) for name in ("tau", "lengths", "ldot"))
    cylinders = {}
    for j, name in enumerate(CYLINDERS):
        i = int(np.argmax(np.abs(tau[:, j])))
        cylinders[name] = {
            "peak_abs_tau_n": float(abs(tau[i, j])),
            "peak_t_s": float(traj.t[i]),
            "peak_phase": "stance" if traj.stance[i] else "swing",
            "stroke_m": [float(lengths[:, j].min()), float(lengths[:, j].max())],
            "ldot_m_s": [float(ldot[:, j].min()), float(ldot[:, j].max())],
        }
    return {
        "direction": spec.direction,
        "step_m": spec.step_m,
        "lift_m": spec.lift_m,
        "swing_s": spec.swing_s,
        "stance_s": spec.stance_s,
        "load_n": spec.load_n,
        "height_m": spec.height_m,
        "samples": len(traj),
        "model": model,
        "cylinders": cylinders,
        "supply": supply.summary(),
    }


def run(args: argparse.Namespace) -> int:
    """Run the gait through the model; write the CSV, print the summary or its JSON object.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    if args.csv is not None:
        output_file(args.csv, "--csv", opt.input_files(args))
    params = opt.leg_parameters(args)
    spec = opt.gait_spec(args, params)
    traj = gait_trajectory(spec, args.instants)
    check_workspace(traj, params)
    result = run_dynamics(args.model, traj, params)
    require_finite(
        {name: np.asarray(getattr(result, name)) for name in ("tau", "lengths", "ldot")},
        "gait result",
    )
    supply = gait_supply(spec, traj, result, params) if args.json or args.csv is None else None
    if supply is not None:
        require_finite(supply.summary(), "gait supply figures")
    if args.csv is not None:
        write_csv(args.csv, traj, result.lengths, result.ldot, result.tau)
    if supply is None:
        print(f"wrote {args.csv} ({len(traj)} samples, model {args.model})")
    elif args.json:
        print(json.dumps(gait_json(spec, traj, result, args.model, supply)))
    else:
        print(summary(spec, traj, result, args.model))
        for line in supply.lines():
            print(line)
    return 0
