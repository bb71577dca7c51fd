"""Cross-check of the hand-derived Lagrangian model against Pinocchio's constrained dynamics.

Both models get the same foot trajectory (a gait of :mod:`leg_pin.motion.gait`) and are compared at
every level the paper's method produces: the velocity map GV, the generalised inertia D, the
kinetic and potential energies, the cylinder forces tau, and, in the forward direction, the
foot acceleration that ``pin.constraintDynamics`` returns when driven by the *hand model's*
forces. The paper's own check (theory against an ADAMS prototype) agreed within
-17.31 ... 17.74 N. Both models come from the registry; the comparison is :mod:`.compare`'s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy.typing as npt

from ...dynamics import get_model
from ...dynamics.base import DynamicsModel
from ...dynamics.hand import HandDynamics
from ...dynamics.pinocchio import InverseDynamicsResult, PinocchioModel
from ...model.loader import ClosedLoopLeg
from ...model.params import LegParameters
from ...motion.gait import FootTrajectory, GaitSpec
from ...motion.trajectory_csv import write_csv
from .compare import (
    GaitComparison,
    QuantityCheck,
    check_quantity,
    compare_on_gait,
    foot_coordinate_checks,
)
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
    *,
    model: PinocchioModel | None = None,
) -> CaseResult:
    """Run one gait through both models and compare them.

    Args:
        name: Case name (used in tables and file names).
        spec: The gait.
        samples: Instants over one period, both ends included.
        leg: The Pinocchio model (default: the packaged one).
        params: Parameters of both models (default: the packaged ones).
        model: An already built Pinocchio model of ``params`` to reuse (default: one built from
            ``leg`` and ``params``; :func:`run_cases` builds one for all its cases).

    Raises:
        WorkspaceError: The gait leaves the workspace (when and where), before any computation.
    """
    hand_model = get_model("hand", params)
    if model is not None:
        other = model
    elif leg is None:
        other = cast(PinocchioModel, get_model("pinocchio", params))
    else:
        other = PinocchioModel(params, leg)
    both = compare_on_gait(spec, samples, params, other=other, reference=hand_model)
    return _checked(name, both, hand_model, other)


def _checked(
    name: str, both: GaitComparison, hand_model: DynamicsModel, other: PinocchioModel
) -> CaseResult:
    """Every level of one gait compared: the foot-coordinate maps, the forces, the forward check."""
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


def run_cases(
    cases: dict[str, GaitSpec],
    samples: int = 2001,
    leg: ClosedLoopLeg | None = None,
    params: LegParameters | None = None,
    *,
    forces_done: Callable[[list[dict]], object] | None = None,
    step_done: Callable[[], object] | None = None,
) -> list[CaseResult]:
    """:func:`run_case` of every gait, with one Pinocchio model built for all of them.

    Args:
        cases: Case name -> gait.
        samples: Instants over one period, both ends included.
        leg: The Pinocchio model (default: the packaged one, or one built from ``params``).
        params: Parameters of both models (default: the packaged ones).
        forces_done: Called with the Fig. 4 columns (:func:`figure_column`) once both models'
            forces along every gait are known, before the other levels are compared (the
            ``crosscheck`` command hands them to its figure helper there).
        step_done: Called after each gait's forces and after each gait's other levels (two calls
            per gait: a progress bar's steps).

    Raises:
        WorkspaceError: A gait leaves the workspace (when and where), before its computation.
    """
    model = PinocchioModel(params, leg)
    hand_model = get_model("hand", params)
    step = step_done or (lambda: None)
    compared = {}
    for name, spec in cases.items():
        compared[name] = compare_on_gait(spec, samples, params, other=model, reference=hand_model)
        step()
    if forces_done is not None:
        forces_done(
            [
                figure_column(name, both.trajectory, both.other.tau, both.reference.tau)
                for name, both in compared.items()
            ]
        )
    results = []
    for name, both in compared.items():
        results.append(_checked(name, both, hand_model, model))
        step()
    return results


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


def figure_column(
    name: str, trajectory: FootTrajectory, tau_pinocchio: npt.ArrayLike, tau_hand: npt.ArrayLike
) -> dict:
    """One Fig. 4 column (:func:`leg_pin.analysis.validation.fig4.force_case`) of a gait.

    Args:
        name: Case name.
        trajectory: The gait's foot trajectory (its spec gives the column's title).
        tau_pinocchio: Pinocchio's cylinder forces, (N, 3) [N].
        tau_hand: The hand-derived model's cylinder forces, (N, 3) [N].
    """
    spec = trajectory.spec
    title = (
        f"{spec.direction}, step {spec.step_m:g} m, lift {spec.lift_m:g} m\n"
        f"(shaded: stance, {spec.load_n:g} N ground force on the foot)"
    )
    return force_case(name, title, trajectory.t, trajectory.stance, tau_pinocchio, tau_hand)


def force_cases(results: list[CaseResult]) -> list[dict]:
    """The Fig. 4 columns (:func:`figure_column`) of the results."""
    return [figure_column(r.name, r.trajectory, r.pinocchio.tau, r.hand.tau) for r in results]


def write_crosscheck_outputs(
    results: list[CaseResult], out_dir: Path, worker: FigureWorker | None = None
) -> list[Path]:
    """Write Fig. 4 (``fig4_cylinder_forces.png``) and both models' gait CSVs into ``out_dir``.

    Args:
        results: The compared cases.
        out_dir: Output folder (created).
        worker: A running :class:`~leg_pin.analysis.validation.fig4.FigureWorker` to draw the figure
            while the CSVs are written (its cases are handed to it here unless they already were,
            for ``out_dir / "fig4_cylinder_forces.png"``); ``None`` draws it in this process.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figure = out_dir / "fig4_cylinder_forces.png"
    if worker is not None and not worker.submitted:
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
