"""Cross-check of the hand-derived Lagrangian model against Pinocchio's constrained dynamics.

Both models get the same foot trajectory (a gait of :mod:`leg_pin.motion.gait`) and are compared at
every level the paper's method produces: the velocity map GV, the generalised inertia D, the
kinetic and potential energies, the cylinder forces tau, and, in the forward direction, the
foot acceleration that ``pin.constraintDynamics`` returns when driven by the *hand model's*
forces. The paper's own check (theory against an ADAMS prototype) agreed within
-17.31 ... 17.74 N. Both models come from the registry; the comparison is :mod:`.compare`'s.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import cast

from ...dynamics import get_model
from ...dynamics.hand import HandDynamics
from ...dynamics.pinocchio import InverseDynamicsResult, PinocchioModel
from ...model.loader import ClosedLoopLeg
from ...model.params import LegParameters
from ...motion.gait import FootTrajectory, GaitSpec
from ...motion.trajectory_csv import write_csv
from .compare import QuantityCheck, check_quantity, compare_on_gait, foot_coordinate_checks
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


@dataclass
class CaseResult:
    """Both models along one gait, and their comparison.

    Attributes:
        name: Case name.
        trajectory: The foot trajectory.
        hand: Hand model result (:class:`leg_pin.dynamics.hand.HandDynamics`).
        pinocchio: Pinocchio result (:class:`leg_pin.dynamics.pinocchio.InverseDynamicsResult`).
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
    hand_model = get_model("hand", params)
    other = (
        cast(PinocchioModel, get_model("pinocchio", params))
        if leg is None
        else PinocchioModel(params, leg)
    )
    both = compare_on_gait(spec, samples, params, other=other, reference=hand_model)
    traj = both.trajectory
    hand, pin_result = both.reference.details, both.other.details
    forward = other.dynamics.forward_dynamics(
        pin_result.q, pin_result.qdot, hand.tau, traj.f_ground
    )
    checks = [
        *foot_coordinate_checks(hand_model, other, traj.p, traj.v, TOLERANCE_REL),
        *both.checks(TOLERANCE_REL),
        check_quantity(
            "foot accel. from constraintDynamics(tau_hand)",
            "m/s^2",
            forward.foot_acceleration,
            traj.a,
            FORWARD_TOLERANCE_REL,
        ),
    ]
    return CaseResult(name, traj, hand, pin_result, checks)


def format_table(results: list[CaseResult]) -> str:
    """The comparison as a fixed-width text table, with the paper's force error for scale."""
    header = (
        f"{'case':<20} {'quantity':<54} {'max |diff|':>11} {'scale':>10} {'rel.':>9} "
        f"{'tol.':>7}  ok"
    )
    lines = [header, "-" * len(header)]
    for r in results:
        for c in r.checks:
            lines.append(
                f"{r.name:<20} {c.quantity + ' [' + c.unit + ']':<54} {c.max_abs:11.3e} "
                f"{c.scale:10.3e} {c.max_rel:9.2e} {c.tolerance_rel:7.0e}  "
                f"{'yes' if c.passed else 'NO'}"
            )
    worst = max(next(c for c in r.checks if c.quantity.startswith("tau")).max_abs for r in results)
    lo, hi = PAPER_FORCE_ERROR_N
    lines.append(
        f"largest cylinder-force difference {worst:.3e} N; the paper's theory vs ADAMS: {lo:+.2f} "
        f"... {hi:+.2f} N"
    )
    return "\n".join(lines)


def force_cases(results: list[CaseResult]) -> list[dict]:
    """The Fig. 4 columns (:func:`leg_pin.analysis.validation.fig4.force_case`) of the results."""
    cases = []
    for r in results:
        spec = r.trajectory.spec
        title = (
            f"{spec.direction}, step {spec.step_m:g} m, lift {spec.lift_m:g} m\n"
            f"(shaded: stance, {spec.load_n:g} N ground force on the foot)"
        )
        cases.append(
            force_case(
                r.name, title, r.trajectory.t, r.trajectory.stance, r.pinocchio.tau, r.hand.tau
            )
        )
    return cases


def write_crosscheck_outputs(
    results: list[CaseResult], out_dir: Path, worker: FigureWorker | None = None
) -> list[Path]:
    """Write Fig. 4 (``fig4_cylinder_forces.png``) and both models' gait CSVs into ``out_dir``.

    Args:
        results: The compared cases.
        out_dir: Output folder (created).
        worker: A running :class:`~leg_pin.analysis.validation.fig4.FigureWorker` to draw the figure
            while the CSVs are written; ``None`` draws it in this process.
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
