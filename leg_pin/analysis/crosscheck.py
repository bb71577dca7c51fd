"""Cross-check of the hand-derived Lagrangian model against Pinocchio's constrained dynamics.

Both models get the same foot trajectory (a gait of :mod:`leg_pin.motion.gait`) and are compared at
every level the paper's method produces: the velocity map GV, the generalised inertia D, the
kinetic and potential energies, the cylinder forces tau, and, in the forward direction, the
foot acceleration that ``pin.constraintDynamics`` returns when driven by the *hand model's*
forces. The paper's own check (theory against an ADAMS prototype) agreed within
-17.31 ... 17.74 N.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..dynamics import lagrangian
from ..dynamics.lagrangian import HandDynamics
from ..dynamics.pinocchio_model import InverseDynamicsResult, LegDynamics
from ..loaders import load_pinocchio
from ..model.loader import ClosedLoopLeg
from ..model.params import LegParameters, default_parameters
from ..motion.gait import FootTrajectory, GaitSpec, check_workspace, gait_trajectory
from ..motion.trajectory_csv import write_csv
from .fig4 import FigureWorker, force_case, plot_cylinder_forces

#: Relative tolerance (to the largest |value| of the case) for every static quantity and tau.
TOLERANCE_REL = 1e-9
#: Relative tolerance of the foot acceleration returned by pin.constraintDynamics.
FORWARD_TOLERANCE_REL = 1e-8
#: The paper's theory-vs-ADAMS force error range (section 3.1) [N].
PAPER_FORCE_ERROR_N = (-17.31, 17.74)

#: The cases of the main job: the paper's validation gait and a straight gait.
DEFAULT_CASES = {
    "validation_lateral": GaitSpec(),
    "straight": GaitSpec(direction="straight", step_m=0.50, lift_m=0.15),
}


@dataclass(frozen=True)
class QuantityCheck:
    """Agreement of one quantity between the two models over one case.

    Attributes:
        quantity: Name (with its symbol).
        unit: SI unit of the quantity.
        max_abs: Largest |hand - pinocchio| over the case.
        scale: Largest |pinocchio| over the case (the scale of the relative error).
        tolerance_rel: Allowed max_abs / scale.
    """

    quantity: str
    unit: str
    max_abs: float
    scale: float
    tolerance_rel: float

    @property
    def max_rel(self) -> float:
        """Largest difference relative to the case's scale."""
        return self.max_abs / self.scale if self.scale > 0 else self.max_abs

    @property
    def passed(self) -> bool:
        """Whether the difference is within tolerance."""
        return bool(np.isfinite(self.max_abs) and self.max_rel <= self.tolerance_rel)


@dataclass
class CaseResult:
    """Both models along one gait, and their comparison.

    Attributes:
        name: Case name.
        trajectory: The foot trajectory.
        hand: Hand model result (:class:`leg_pin.dynamics.lagrangian.HandDynamics`).
        pinocchio: Pinocchio result (:class:`leg_pin.dynamics.pinocchio_model.InverseDynamicsResult`).
        checks: One :class:`QuantityCheck` per compared quantity.
    """

    name: str
    trajectory: FootTrajectory
    hand: HandDynamics
    pinocchio: InverseDynamicsResult
    checks: list[QuantityCheck]

    @property
    def passed(self) -> bool:
        """Whether every quantity agrees within its tolerance."""
        return all(c.passed for c in self.checks)


def _check(quantity: str, unit: str, hand: np.ndarray, pin_value: np.ndarray, tol: float) -> QuantityCheck:
    hand, pin_value = np.asarray(hand, dtype=float), np.asarray(pin_value, dtype=float)
    diff = np.abs(hand - pin_value)
    max_abs = float(diff.max()) if np.isfinite(diff).all() else float("inf")
    return QuantityCheck(quantity, unit, max_abs, float(np.abs(pin_value).max()), tol)


def run_case(
    name: str,
    spec: GaitSpec,
    samples: int = 2001,
    leg: ClosedLoopLeg | None = None,
    params: LegParameters | None = None,
) -> CaseResult:
    """Run one gait through both models and compare them.

    Args:
        name: Case name (used in tables and file names).
        spec: The gait.
        samples: Instants over one period, both ends included.
        leg: The Pinocchio model (default: the packaged one).
        params: Parameters of both models (default: the packaged ones).

    Raises:
        WorkspaceError: The gait leaves the workspace (when and where), before any computation.
    """
    params = params or default_parameters()
    leg = leg or load_pinocchio("leg")
    traj = gait_trajectory(spec, samples)
    check_workspace(traj, params)
    p, v, a, f = traj.p, traj.v, traj.a, traj.f_ground
    hand = lagrangian.inverse_dynamics(p, v, a, f, params)
    dyn = LegDynamics(leg, params)
    pin_result = dyn.inverse_dynamics(p, v, a, f)
    z = pin_result.trajectory.z_map  # foot velocity -> qdot, (N, 15, 3)
    gv_pin = z[:, leg.actuated_idx_v, :]
    d_pin = np.swapaxes(z, -1, -2) @ dyn.mass_matrix(pin_result.q) @ z
    forward = dyn.forward_dynamics(pin_result.q, pin_result.qdot, hand.tau, f)
    checks = [
        _check("GV (l_dot = GV v)", "m/m", lagrangian.velocity_model(p, params).GV, gv_pin, TOLERANCE_REL),
        _check("D (foot-coordinate inertia)", "kg", lagrangian.mass_matrix(p, params), d_pin, TOLERANCE_REL),
        _check(
            "T (kinetic energy)",
            "J",
            lagrangian.kinetic_energy(p, v, params),
            dyn.kinetic_energy(pin_result.q, pin_result.qdot),
            TOLERANCE_REL,
        ),
        _check(
            "U (potential energy)",
            "J",
            lagrangian.potential_energy(p, params),
            dyn.potential_energy(pin_result.q),
            TOLERANCE_REL,
        ),
        _check("l_dot (cylinder rates)", "m/s", hand.ldot, pin_result.ldot, TOLERANCE_REL),
        _check("tau (cylinder forces)", "N", hand.tau, pin_result.tau, TOLERANCE_REL),
        _check(
            "foot accel. from constraintDynamics(tau_hand)",
            "m/s^2",
            forward.foot_acceleration,
            a,
            FORWARD_TOLERANCE_REL,
        ),
    ]
    return CaseResult(name, traj, hand, pin_result, checks)


def format_table(results: list[CaseResult]) -> str:
    """The comparison as a fixed-width text table, with the paper's force error for scale."""
    header = f"{'case':<20} {'quantity':<54} {'max |diff|':>11} {'scale':>10} {'rel.':>9} {'tol.':>7}  ok"
    lines = [header, "-" * len(header)]
    for r in results:
        for c in r.checks:
            lines.append(
                f"{r.name:<20} {c.quantity + ' [' + c.unit + ']':<54} {c.max_abs:11.3e} {c.scale:10.3e} "
                f"{c.max_rel:9.2e} {c.tolerance_rel:7.0e}  {'yes' if c.passed else 'NO'}"
            )
    worst = max(next(c for c in r.checks if c.quantity.startswith("tau")).max_abs for r in results)
    lo, hi = PAPER_FORCE_ERROR_N
    lines.append(
        f"largest cylinder-force difference {worst:.3e} N; the paper's theory vs ADAMS: {lo:+.2f} ... {hi:+.2f} N"
    )
    return "\n".join(lines)


def force_cases(results: list[CaseResult]) -> list[dict]:
    """The Fig. 4 columns (:func:`leg_pin.analysis.fig4.force_case`) of the results."""
    cases = []
    for r in results:
        spec = r.trajectory.spec
        title = (
            f"{spec.direction}, step {spec.step_m:g} m, lift {spec.lift_m:g} m\n"
            f"(shaded: stance, {spec.load_n:g} N ground force on the foot)"
        )
        cases.append(force_case(r.name, title, r.trajectory.t, r.trajectory.stance, r.pinocchio.tau, r.hand.tau))
    return cases


def write_outputs(results: list[CaseResult], out_dir: Path, worker: FigureWorker | None = None) -> list[Path]:
    """Write Fig. 4 (``fig4_cylinder_forces.png``) and both models' gait CSVs into ``out_dir``.

    Args:
        results: The compared cases.
        out_dir: Output folder (created).
        worker: A running :class:`~leg_pin.analysis.fig4.FigureWorker` to draw the figure while the CSVs
            are written; ``None`` draws it in this process.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figure = out_dir / "fig4_cylinder_forces.png"
    if worker is not None:
        worker.submit(force_cases(results), figure)
    written = []
    for r in results:
        for model, res in (("hand", r.hand), ("pinocchio", r.pinocchio)):
            path = out_dir / f"{r.name}_{model}.csv"
            write_csv(path, r.trajectory, res.lengths, res.ldot, res.tau)
            written.append(path)
    if worker is not None:
        worker.wait()
    else:
        plot_cylinder_forces(force_cases(results), figure)
    return [*written, figure]
