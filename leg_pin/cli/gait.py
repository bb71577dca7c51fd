"""``scripts/gait.py``: one leg's gait cycle (paper eq. 105-106) through a dynamics model; the
cylinder forces as a CSV (--csv) or a short summary.

Defaults: the paper's validation case (lateral, step 0.10 m, lift 0.20 m, swing 1 s, stance 1 s,
load 1200 N, height 0.80 m), 2001 samples, hand-derived Lagrangian model.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ..dynamics.base import DynamicsResult
from ..dynamics.registry import available_models, get_model
from ..errors import LegPinError
from ..model.params import LegParameters, default_parameters
from ..motion.gait import FootTrajectory, GaitSpec, check_workspace, gait_trajectory
from ..motion.trajectory_csv import CYLINDER_NAMES, check_output_path, write_csv
from ._gait_options import add_gait_options, gait_spec


def run_dynamics(model: str, traj: FootTrajectory, params: LegParameters) -> DynamicsResult:
    """Cylinder lengths, rates and forces along ``traj`` with a model of the registry.

    Args:
        model: A registered dynamics model ("hand", "pinocchio", ...).
        traj: The foot trajectory.
        params: Leg parameters.

    Returns:
        The :class:`~leg_pin.dynamics.base.DynamicsResult` (tau, lengths, ldot, each (N, 3)).
    """
    return get_model(model, params).inverse_dynamics(traj.p, traj.v, traj.a, traj.f_ground, t=traj.t)


def _summary(spec: GaitSpec, traj: FootTrajectory, result, model: str) -> str:
    tau, lengths, ldot = (np.asarray(getattr(result, name)) for name in ("tau", "lengths", "ldot"))
    lines = [
        f"{spec.direction} gait: step {spec.step_m:g} m, lift {spec.lift_m:g} m, swing {spec.swing_s:g} s, "
        f"stance {spec.stance_s:g} s, load {spec.load_n:g} N, height {spec.height_m:g} m; "
        f"{len(traj)} samples, model {model}",
        f"{'cylinder':<9} {'peak |tau| [N]':>14} {'at t [s]':>9} {'phase':>7} {'stroke [m]':>19} {'ldot [m/s]':>19}",
    ]
    for j, name in enumerate(CYLINDER_NAMES):
        i = int(np.argmax(np.abs(tau[:, j])))
        phase = "stance" if traj.stance[i] else "swing"
        lines.append(
            f"{name:<9} {abs(tau[i, j]):14.2f} {traj.t[i]:9.4f} {phase:>7} "
            f"{lengths[:, j].min():9.5f}..{lengths[:, j].max():.5f} {ldot[:, j].min():+9.5f}..{ldot[:, j].max():+.5f}"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_gait_options(parser)
    parser.add_argument(
        "--model", choices=available_models(), default="hand", help="dynamics model (default %(default)s)"
    )
    parser.add_argument("--csv", type=Path, default=None, help="write the samples to this CSV file")
    args = parser.parse_args(argv)
    try:
        if args.csv is not None:
            check_output_path(args.csv)
        spec = gait_spec(args)
        params = default_parameters()
        traj = gait_trajectory(spec, args.samples)
        check_workspace(traj, params)
        result = run_dynamics(args.model, traj, params)
        if args.csv is not None:
            write_csv(args.csv, traj, result.lengths, result.ldot, result.tau)
    except LegPinError as exc:
        message = " ".join(str(exc).split())
        print(f"gait: error: {message}", file=sys.stderr)
        return 2
    if args.csv is not None:
        print(f"wrote {args.csv} ({len(traj)} samples, model {args.model})")
    else:
        print(_summary(spec, traj, result, args.model))
    return 0
