"""The paper's ADAMS check redone with the MuJoCo virtual prototype.

The paper compared its theoretical cylinder forces with an ADAMS virtual prototype and found them
within -17.31 .. 17.74 N. Here the MuJoCo prototype (:mod:`leg_pin.dynamics.mujoco`: the
cylinders position-servoed along the gait, the stance load on the foot) plays ADAMS, and the
hand-derived Lagrangian model plays the theory. The comparison leaves out 20 ms after each jump of
the gait (lift-off, mid-swing, touchdown, mid-stance), where the gait's acceleration or load jumps
and a servoed leg cannot follow a step in zero time.

Targets: per cylinder, largest |tau_MuJoCo - tau_hand| <= 17 N away from the jumps, and the
simulated foot within 1 mm of its path.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...dynamics.base import CYLINDERS, DynamicsModel, DynamicsResult
from ...dynamics.mujoco import SimulationResult, path_error
from ...dynamics.registry import get_model
from ...model.params import LegParameters
from ...motion.gait import FootTrajectory, GaitSpec
from .compare import ModelComparison, compare_on_gait
from .fig4 import force_case, plot_cylinder_forces

#: The paper's ADAMS-vs-theory force difference range [N].
PAPER_ADAMS_RANGE_N = (-17.31, 17.74)
#: Target: largest |tau_MuJoCo - tau_hand| per cylinder away from the jumps [N].
TARGET_FORCE_N = 17.0
#: Target: largest distance of the simulated foot from its path [m].
TARGET_PATH_M = 1e-3
#: Time left out after each jump of the gait [s].
JUMP_WINDOW_S = 0.02
#: The straight gait of the check (step 0.6 m, lift 0.15 m; other fields the validation case's).
STRAIGHT_GAIT = GaitSpec(direction="straight", step_m=0.6, lift_m=0.15)


def jump_instants(spec: GaitSpec) -> np.ndarray:
    """Instants of one cycle where the gait's acceleration or load jumps [s].

    Lift-off, mid-swing, touchdown and mid-stance: (0, T0/2, T0, T0 + Ts/2).

    Args:
        spec: The gait.
    """
    return np.array([0.0, 0.5 * spec.swing_s, spec.swing_s, spec.swing_s + 0.5 * spec.stance_s])


def away_from_jumps(t, spec: GaitSpec, window_s: float = JUMP_WINDOW_S) -> np.ndarray:
    """Mask of the instants not within ``window_s`` after a jump of the gait.

    Times are taken modulo the period.
    """
    u = np.mod(np.asarray(t, dtype=float), spec.period_s)
    mask = np.ones(u.shape, dtype=bool)
    for jump in jump_instants(spec):
        mask &= ~((u >= jump - 1e-12) & (u < jump + window_s - 1e-12))
    return mask


@dataclass(frozen=True)
class VirtualPrototypeCheck:
    """The comparison on one gait.

    Attributes:
        name: Case name.
        spec: The gait.
        trajectory: The commanded foot trajectory.
        mujoco: The MuJoCo prototype's result (``details`` is its :class:`SimulationResult`).
        hand: The hand-derived model's result.
        away: Mask of the samples away from the gait's jumps.
    """

    name: str
    spec: GaitSpec
    trajectory: FootTrajectory
    mujoco: DynamicsResult
    hand: DynamicsResult
    away: np.ndarray

    @property
    def simulation(self) -> SimulationResult:
        """The MuJoCo simulation record."""
        return self.mujoco.details

    @property
    def max_force_difference_n(self) -> np.ndarray:
        """Per cylinder, largest |tau_MuJoCo - tau_hand| away from the jumps, (3,) [N]."""
        return ModelComparison(self.hand, self.mujoco).max_force_difference_n(self.away)

    @property
    def max_path_error_m(self) -> float:
        """Largest distance of the simulated foot from its path, over every sample [m]."""
        return float(path_error(self.simulation, self.trajectory.p).max())

    @property
    def meets_targets(self) -> bool:
        """Forces within 17 N per cylinder and foot within 1 mm of its path."""
        return bool(
            self.max_force_difference_n.max() <= TARGET_FORCE_N
            and self.max_path_error_m <= TARGET_PATH_M
        )

    def title(self) -> str:
        """The gait in one line."""
        s = self.spec
        return f"{s.direction}, step {s.step_m:g} m, lift {s.lift_m:g} m, load {s.load_n:g} N"


def mujoco_model(params: LegParameters | None, actuation: str = "ideal") -> DynamicsModel:
    """The registry's MuJoCo model of ``params``, or its hydraulic variant.

    Args:
        params: Leg parameters (default: the packaged ones).
        actuation: ``"ideal"`` or ``"hydraulic"``.
    """
    if actuation == "ideal":
        return get_model("mujoco", params)
    from ...dynamics.mujoco import MujocoModel

    return MujocoModel(params, actuation=actuation)


def run_check(
    name: str,
    spec: GaitSpec,
    samples: int = 2001,
    params: LegParameters | None = None,
    model: DynamicsModel | None = None,
) -> VirtualPrototypeCheck:
    """Simulate one gait in MuJoCo and compare its servo forces with the hand-derived model's.

    Args:
        name: Case name.
        spec: The gait.
        samples: Instants over one period (both ends included).
        params: Leg parameters (default: the packaged ones).
        model: A MuJoCo model to reuse (default: a new one for ``params``).

    Raises:
        WorkspaceError: The gait leaves the workspace or the strokes.
        SimulationError: The simulation diverged.
    """
    both = compare_on_gait(spec, samples, params, other=model or "mujoco")
    return VirtualPrototypeCheck(
        name,
        spec,
        both.trajectory,
        both.other,
        both.reference,
        away_from_jumps(both.trajectory.t, spec),
    )


def standard_checks(
    samples: int = 2001, params: LegParameters | None = None, actuation: str = "ideal"
) -> list[VirtualPrototypeCheck]:
    """The validation gait and the straight gait (step 0.6 m, lift 0.15 m).

    Args:
        samples: Instants over one period (both ends included).
        params: Leg parameters (default: the packaged ones).
        actuation: ``"ideal"`` (stiff position servos) or ``"hydraulic"`` (valve-driven
            cylinders, :mod:`leg_pin.dynamics.mujoco.hydraulic_servo`).
    """
    model = mujoco_model(params, actuation)
    return [
        run_check("validation", GaitSpec(), samples, params, model),
        run_check("straight", STRAIGHT_GAIT, samples, params, model),
    ]


def report(checks: list[VirtualPrototypeCheck]) -> str:
    """Table per gait and cylinder: the largest force difference beside the paper's ADAMS range."""
    lo, hi = PAPER_ADAMS_RANGE_N
    lines = [
        f"MuJoCo virtual prototype vs hand-derived model (away from {1e3 * JUMP_WINDOW_S:g} ms "
        f"after each jump); paper's ADAMS vs theory: {lo:+.2f} .. {hi:+.2f} N; targets <= "
        f"{TARGET_FORCE_N:g} N, foot <= {1e3 * TARGET_PATH_M:g} mm",
        f"{'gait':<11} {'cylinder':<8} {'max |dtau| [N]':>14} {'dtau range [N]':>19} "
        f"{'foot error [mm]':>15} {'sim [s]':>8} {'ok':>4}",
    ]
    for c in checks:
        diff = (c.mujoco.tau - c.hand.tau)[c.away]
        for j, cyl in enumerate(CYLINDERS):
            lines.append(
                f"{c.name:<11} {cyl:<8} {c.max_force_difference_n[j]:14.2f} "
                f"{diff[:, j].min():+9.2f}..{diff[:, j].max():+.2f} "
                f"{1e3 * c.max_path_error_m:15.3f} {c.simulation.wall_s:8.2f} "
                f"{'yes' if c.meets_targets else 'NO':>4}"
            )
    return "\n".join(lines)


def excluded_label(window_s: float = JUMP_WINDOW_S) -> str:
    """Legend label of the samples the check leaves out (:func:`away_from_jumps`).

    Args:
        window_s: Time left out after each jump [s].
    """
    return (
        f"left out of the check: {1e3 * window_s:g} ms after lift-off, mid-swing, touchdown "
        "and mid-stance"
    )


def plot_checks(checks: list[VirtualPrototypeCheck], path: str | Path) -> None:
    """Draw the checks like the paper's Fig. 4 (MuJoCo and hand-derived forces, the difference).

    The samples the check leaves out (20 ms after each jump of the gait) are shaded, and the
    difference panels' y-limits frame the compared samples (the spikes inside the shaded windows
    are clipped, the panel says how far they reach).

    Args:
        checks: The checks, one column each.
        path: Destination ``.png``, ``.pdf`` or ``.svg`` (by its extension); its folder must exist.
    """
    cases = [
        force_case(
            c.name,
            c.title(),
            c.trajectory.t,
            c.trajectory.stance,
            c.mujoco.tau,
            c.hand.tau,
            label="MuJoCo (servoed virtual prototype)",
            excluded=~c.away,
            excluded_label=excluded_label(),
        )
        for c in checks
    ]
    plot_cylinder_forces(cases, path)
