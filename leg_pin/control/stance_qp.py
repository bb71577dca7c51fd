"""Force distribution over the stance feet: a quadratic programme.

As in MIT Cheetah 3's balance controller.

Given the trunk wrench w = (force, moment about the centre of mass) the controller wants from the
ground, find the ground forces f_i on the n stance feet (world frame) that

    minimise   1/2 (A f - w)^T W (A f - w) + 1/2 alpha |f|^2,     A = [I ... I; [r_1]x ... [r_n]x]

(r_i: foot i from the centre of mass, W the wrench weights, alpha a small regularisation that also
fixes the internal force a pair of feet could squeeze with), subject to, per foot,

* the friction pyramid |f_x| <= mu f_z, |f_y| <= mu f_z (in the ground frame, its z the ground's
  normal: world axes on flat ground), mu below the
  simulated ground's friction coefficient (1.0) so that the feet stay off the edge of the cone;
* the normal force f_z in [f_min, f_max];
* the cylinder force limits: tau = tau_0 + B f inside the hydraulic range (scaled by a margin),
  with B the leg's closed-loop statics map rotated to the world (:mod:`leg_pin.control.leg_maps`);
  the range is the legs' (:attr:`~leg_pin.control.leg_maps.LegMaps.tau_range_n`, from their
  parameters' ``hydraulics``), given to :class:`StanceQP` and :func:`build_stance_qp`.

Solved by DAQP (``QPSettings.solver``, the default), a dual active-set solver for small dense
QPs (as in embedded MPC), or by ProxQP (proxsuite, dense back-end, warm-started). On a walk's QPs
(two to four feet) DAQP takes some 6 us a solve against ProxQP's 18 us at its 1e-5 tolerance, and
its solution is the exact optimum of the active set (within 1e-3 N of ProxQP's at 1e-9, where
ProxQP's at 1e-5 is within 3 N): each QP is solved cold, from the problem alone, so a step's forces
do not depend on the steps before. If the solver does not report the problem solved (infeasible
constraints, e.g. a leg whose own dynamics already need more than a cylinder gives, or the iteration
limit), the **fallback** is the static share: every stance foot carries m g / n vertically, no
tangential force. Every fallback is counted (:attr:`StanceQP.fallbacks`). ProxQP's portable build is
the one loaded (:func:`_proxsuite`): the same QP gives the same bits in every process.

Built apart from solved: :func:`build_stance_qp` gives the :class:`StanceProblem`,
:func:`solve_stance_qp` its :class:`StanceSolution` (forces, solver status, iterations, fallback).
"""

from __future__ import annotations

import functools
import math
import sys
import types
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import LegPinValueError


@dataclass(frozen=True)
class QPSettings:
    """Weights and bounds of the force-distribution QP.

    Attributes:
        friction: Friction coefficient of the pyramids mu [-] (the ground's is 1.0).
        fz_min_n: Smallest normal force of a stance foot [N].
        fz_max_n: Largest normal force of a stance foot [N].
        force_weight: Weight of the force rows of the wrench error [1/N^2].
        moment_weight: Weight of the moment rows [1/(N m)^2].
        regularisation: alpha, weight of |f|^2 [1/N^2].
        tau_margin: Fraction of the hydraulic range the QP may use [-].
        solver: ``"daqp"`` (the default) or ``"proxqp"`` (:data:`SOLVERS`). DAQP solves to its
            own tolerances (primal 1e-6 N) and is given ``max_iter``; ``eps_abs`` is ProxQP's.
        eps_abs: ProxQP's absolute tolerance [N]. At 1e-5 the stacked forces give the wanted wrench
            to 3e-6 N and 3e-7 N m (measured on a walk's QPs against 1e-9) in about 2 warm-started
            iterations; 1e-7 takes 6 on average (up to 35) for no change a walk can feel. What a
            looser tolerance leaves is the feet's internal (squeeze) force, fixed only by the tiny
            regularisation: within 3 N of the 1e-9 solution.
        max_iter: The solver's iteration limit.
    """

    friction: float = 0.6
    fz_min_n: float = 10.0
    fz_max_n: float = 5000.0
    force_weight: float = 1.0
    moment_weight: float = 20.0
    regularisation: float = 1e-6
    tau_margin: float = 0.95
    solver: str = "daqp"
    eps_abs: float = 1e-5
    max_iter: int = 1000

    def __post_init__(self) -> None:
        """Refuse a solver that is not one of :data:`SOLVERS`."""
        if self.solver not in SOLVERS:
            raise LegPinValueError(f"solver = {self.solver!r}: must be one of {', '.join(SOLVERS)}")


#: The QP solvers a :class:`QPSettings` may name.
SOLVERS = ("daqp", "proxqp")


@dataclass(frozen=True)
class StanceProblem:
    """The force-distribution QP of a control step, built (:func:`build_stance_qp`) but not solved.

    minimise 1/2 f^T H f + g^T f subject to l <= C f <= u, f the stacked ground forces (3 n,) [N].

    Attributes:
        wrench_matrix: A, wrench of the stacked forces, (6, 3 n) [-, m].
        hessian: H, (3 n, 3 n) [1/N^2].
        gradient: g, (3 n,) [1/N].
        constraints: C, (8 n, 3 n) [-, N/N] (friction pyramids, normal force, cylinder limits).
        lower: l, (8 n,) [N].
        upper: u, (8 n,) [N].
        weight_n: The robot's weight m g [N] (the fallback's static share, the feasibility scale).
    """

    wrench_matrix: np.ndarray
    hessian: np.ndarray
    gradient: np.ndarray
    constraints: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    weight_n: float

    @property
    def feet(self) -> int:
        """n, the number of stance feet."""
        return self.wrench_matrix.shape[1] // 3


@dataclass(frozen=True)
class StanceSolution:
    """The ground forces chosen for the stance feet, and how the solver got them.

    Attributes:
        forces_n: Ground force on each stance foot, world frame, (n, 3) [N].
        status: ProxQP's status name (e.g. ``"PROXQP_SOLVED"``).
        iterations: ProxQP's iterations.
        fallback: True when the static share was used (solver status, non-finite or infeasible
            result).
        wrench: The wrench the forces produce, (6,) [N, N m].
    """

    forces_n: np.ndarray
    status: str
    iterations: int
    fallback: bool
    wrench: np.ndarray

    @property
    def solved(self) -> bool:
        """True when ProxQP solved the QP (no fallback)."""
        return not self.fallback


#: The former name of :class:`StanceSolution`.
QPResult = StanceSolution


def wrench_matrix(feet_from_com_m: np.ndarray) -> np.ndarray:
    """A: the trunk wrench (force, moment about the centre of mass) of the feet's forces, (6, 3 n).

    Args:
        feet_from_com_m: Stance feet relative to the centre of mass, world frame, (n, 3) [m].
    """
    r = np.asarray(feet_from_com_m, dtype=float)
    n = r.shape[0]
    a = np.zeros((6, n, 3))
    a[0, :, 0] = a[1, :, 1] = a[2, :, 2] = 1.0
    x, y, z = r.T
    # moment rows: r x f = [[0, -z, y], [z, 0, -x], [-y, x, 0]] f
    a[3, :, 1], a[3, :, 2] = -z, y
    a[4, :, 0], a[4, :, 2] = z, -x
    a[5, :, 0], a[5, :, 1] = -y, x
    return a.reshape(6, 3 * n)


def constraints(
    tau0_n: np.ndarray,
    statics_world: np.ndarray,
    settings: QPSettings,
    tau_range_n: tuple[float, float],
    ground_rotation: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C, l, u of l <= C f <= u: friction pyramids, normal force, cylinder limits (8 rows per foot).

    Args:
        tau0_n: Cylinder forces at zero ground force of each stance leg, (n, 3) [N].
        statics_world: d(tau)/d(f) of each stance leg, world-frame force, (n, 3, 3) [N/N].
        settings: Bounds of the QP.
        tau_range_n: Every cylinder's hydraulic force range (tau_min < 0, tau_max > 0) [N]
            (:attr:`~leg_pin.control.leg_maps.LegMaps.tau_range_n`); the QP uses
            ``settings.tau_margin`` of it.
        ground_rotation: World-from-ground rotation, (3, 3): the pyramids and the normal force
            in the ground frame (z the ground's normal); None: flat ground (world axes).

    Returns:
        C (8 n, 3 n) [-, N/N], l and u (8 n,) [N].
    """
    s, n = settings, tau0_n.shape[0]
    feet = _diagonal(n)
    blocks = np.zeros((n, 8, n, 3))  # foot k's rows act on foot k's force only
    pyramid = _pyramid_rows(s.friction)
    blocks[feet, :5, feet, :] = pyramid if ground_rotation is None else pyramid @ ground_rotation.T
    blocks[feet, 5:, feet, :] = statics_world  # the cylinder rows: each leg's statics
    tau_min_n, tau_max_n = tau_range_n
    lo, hi = np.empty((n, 8)), np.empty((n, 8))
    lo[:, :5] = (-np.inf,) * 4 + (s.fz_min_n,)
    hi[:, :5] = (0.0,) * 4 + (s.fz_max_n,)
    lo[:, 5:] = s.tau_margin * tau_min_n - tau0_n
    hi[:, 5:] = s.tau_margin * tau_max_n - tau0_n
    return blocks.reshape(8 * n, 3 * n), lo.ravel(), hi.ravel()


@functools.lru_cache(maxsize=8)
def _diagonal(n: int) -> np.ndarray:
    """0 .. n-1, the feet's indices into their own blocks (read only)."""
    feet = np.arange(n)
    feet.flags.writeable = False
    return feet


@functools.lru_cache(maxsize=8)
def _pyramid_rows(friction: float) -> np.ndarray:
    """A foot's friction-pyramid and normal-force rows on its force, ground frame, (5, 3)."""
    rows = np.array(
        [
            [1.0, 0.0, -friction],
            [-1.0, 0.0, -friction],
            [0.0, 1.0, -friction],
            [0.0, -1.0, -friction],
            [0.0, 0.0, 1.0],
        ]
    )
    rows.flags.writeable = False
    return rows


def build_stance_qp(
    feet_from_com_m: np.ndarray,
    wrench: np.ndarray,
    tau0_n: np.ndarray,
    statics_world: np.ndarray,
    weight_n: float,
    settings: QPSettings,
    tau_range_n: tuple[float, float],
    ground_rotation: np.ndarray | None = None,
) -> StanceProblem:
    """The force-distribution QP for a desired wrench (see the module docstring), not solved.

    Args:
        feet_from_com_m: Stance feet relative to the centre of mass, world frame, (n, 3) [m].
        wrench: Desired wrench from the ground (force [N], moment about the centre of mass [N m]),
            (6,).
        tau0_n: Cylinder forces of each stance leg at zero ground force, (n, 3) [N].
        statics_world: d(tau)/d(f) of each stance leg for a world-frame ground force, (n, 3, 3)
            [N/N].
        weight_n: The robot's weight m g [N].
        settings: Weights and bounds.
        tau_range_n: Every cylinder's hydraulic force range (tau_min, tau_max) [N] (see
            :func:`constraints`).

        ground_rotation: World-from-ground rotation for the friction pyramids (see
            :func:`constraints`; None: flat ground).

    Returns:
        The :class:`StanceProblem`.
    """
    s, n = settings, feet_from_com_m.shape[0]
    a = wrench_matrix(feet_from_com_m)
    w = _wrench_weights(s.force_weight, s.moment_weight)
    h = a.T @ (w[:, None] * a)
    h.flat[:: 3 * n + 1] += s.regularisation  # + alpha 1
    g = -a.T @ (w * wrench)
    c, lo, hi = constraints(tau0_n, statics_world, s, tau_range_n, ground_rotation)
    return StanceProblem(a, h, g, c, lo, hi, float(weight_n))


@functools.lru_cache(maxsize=8)
def _wrench_weights(force_weight: float, moment_weight: float) -> np.ndarray:
    """W's diagonal, (6,): the force rows' weight, then the moment rows' (read only)."""
    w = np.array([force_weight] * 3 + [moment_weight] * 3)
    w.flags.writeable = False
    return w


def _proxsuite() -> Any:
    """proxsuite, its portable build loaded if this process has not imported proxsuite yet.

    On a CPU with AVX2 or AVX-512, ``import proxsuite`` picks the build vectorised for it, whose
    dense solver rounds according to where its work buffers fall in memory (their alignment to the
    vector width): the same QP, solved in another process or by a new solver, can come out different
    in the last bits, and a walk then drifts apart (a different PYTHONHASHSEED alone moves the
    heap). The portable build's vectors (SSE2, 16 bytes) are aligned wherever the heap puts the
    buffers: same QP, same bits. proxsuite imported before keeps its build (one build per process).
    """
    if "proxsuite" not in sys.modules:
        portable = types.ModuleType("proxsuite.instructionset")  # asked by proxsuite at import
        portable.has_AVX512F = portable.has_AVX2 = lambda: False  # type: ignore[attr-defined]
        sys.modules[portable.__name__] = portable
        try:
            import proxsuite  # noqa: F401
        finally:
            del sys.modules[portable.__name__]
    import proxsuite

    return proxsuite


def solve_stance_qp(
    problem: StanceProblem, settings: QPSettings, solvers: dict[int, Any] | None = None
) -> StanceSolution:
    """Solve a :class:`StanceProblem` with the settings' solver, or fall back to the static share.

    Args:
        problem: The QP.
        settings: The solver, its tolerance and iteration limit.
        solvers: ProxQP solvers per number of feet, reused (warm-started from their previous result)
            and filled in; None: a fresh solver (DAQP keeps none: each QP is solved cold).

    Returns:
        The :class:`StanceSolution` (``fallback`` True: every foot carries m g / n vertically).
    """
    p = problem
    if settings.solver == "daqp":
        x, status, iterations = _solve_daqp(p, settings)
    else:
        x, status, iterations = _solve_proxqp(p, settings, {} if solvers is None else solvers)
    solved = status in SOLVED and math.isfinite(float(x.sum()))
    if solved:  # inside its bounds, to the feasibility scale
        cx = p.constraints @ x
        slack = float(np.maximum(cx - p.upper, p.lower - cx).max())
        solved = slack <= 1e-6 * max(1.0, p.weight_n)
    if not solved:
        x = np.zeros(3 * p.feet)
        x[2::3] = p.weight_n / p.feet
    return StanceSolution(x.reshape(p.feet, 3), status, iterations, not solved, p.wrench_matrix @ x)


#: The statuses of a solved QP (DAQP's soft optimum, with soft constraints violated, is not one).
SOLVED = frozenset({"DAQP_SOLVED", "PROXQP_SOLVED"})
#: DAQP's exit flags (its documentation) -> the status reported.
_DAQP_STATUS = {
    1: "DAQP_SOLVED",
    2: "DAQP_SOFT_OPTIMAL",
    -1: "DAQP_INFEASIBLE",
    -2: "DAQP_CYCLING",
    -3: "DAQP_UNBOUNDED",
    -4: "DAQP_ITERATION_LIMIT",
    -5: "DAQP_NONCONVEX",
    -6: "DAQP_OVERDETERMINED_INITIAL",
}


def _solve_daqp(p: StanceProblem, s: QPSettings) -> tuple[np.ndarray, str, int]:
    """DAQP on the QP, cold: (x, status, iterations); its own tolerances, the iteration limit's."""
    import daqp

    sense = np.zeros(len(p.upper), dtype=np.intc)  # every row an inequality, none active at start
    x, _, flag, info = daqp.solve(
        p.hessian, p.gradient, p.constraints, p.upper, p.lower, sense, iter_limit=s.max_iter
    )
    return (
        np.asarray(x, dtype=float),
        _DAQP_STATUS.get(int(flag), f"DAQP_{flag}"),
        info["iterations"],
    )


def _solve_proxqp(
    p: StanceProblem, s: QPSettings, solvers: dict[int, Any]
) -> tuple[np.ndarray, str, int]:
    """ProxQP on the QP, warm-started from its solver's previous result: (x, status, iterations)."""
    proxsuite = _proxsuite()
    n = p.feet
    qp = solvers.get(n)
    if qp is None:
        qp = proxsuite.proxqp.dense.QP(3 * n, 0, 8 * n)
        qp.settings.eps_abs = s.eps_abs
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = s.max_iter
        qp.settings.verbose = False
        qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        qp.init(p.hessian, p.gradient, None, None, p.constraints, p.lower, p.upper)
        solvers[n] = qp
    else:
        qp.update(p.hessian, p.gradient, None, None, p.constraints, p.lower, p.upper)
    qp.solve()
    results = qp.results
    status = str(results.info.status.name)  # PROXQP_SOLVED, PROXQP_MAX_ITER_REACHED, ...
    return np.array(results.x), status, int(results.info.iter)


class StanceQP:
    """ProxQP force distribution (see the module docstring); one solver per number of stance feet.

    Args:
        weight_n: The robot's weight m g [N] (the fallback's static share).
        settings: Weights and bounds (default :class:`QPSettings`).
        tau_range_n: Every cylinder's hydraulic force range (tau_min, tau_max) [N], the legs'
            (:attr:`~leg_pin.control.leg_maps.LegMaps.tau_range_n`); required, by keyword.
    """

    def __init__(
        self,
        weight_n: float,
        settings: QPSettings | None = None,
        *,
        tau_range_n: tuple[float, float],
    ) -> None:
        """Keep the settings (see the class docstring)."""
        self.weight_n = float(weight_n)
        self.settings = settings or QPSettings()
        tau_min_n, tau_max_n = (float(v) for v in tau_range_n)
        self.tau_range_n = (tau_min_n, tau_max_n)
        self.solves = 0
        self.fallbacks = 0
        self._solvers: dict[int, Any] = {}
        from ._qp_kernel import build_arrays  # numba: compiled, or loaded from its cache, now

        self._build = build_arrays
        feet = np.array([[0.5, 0.2, -0.8], [-0.5, -0.2, -0.8]])
        self.build(feet, np.zeros(6), np.zeros((2, 3)), np.zeros((2, 3, 3)))  # not in a step

    def constraints(
        self, tau0_n: np.ndarray, statics_world: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """C, l, u of l <= C f <= u with these settings (:func:`constraints`).

        Args:
            tau0_n: Cylinder forces at zero ground force of each stance leg, (n, 3) [N].
            statics_world: d(tau)/d(f) of each stance leg, world-frame force, (n, 3, 3) [N/N].
        """
        return constraints(tau0_n, statics_world, self.settings, self.tau_range_n)

    def build(
        self,
        feet_from_com_m: np.ndarray,
        wrench: np.ndarray,
        tau0_n: np.ndarray,
        statics_world: np.ndarray,
        ground_rotation: np.ndarray | None = None,
    ) -> StanceProblem:
        """The QP with these settings and weight: :func:`build_stance_qp`, in one compiled call.

        Same arguments, same units; the same matrices as :func:`build_stance_qp` to round-off.
        """
        s, (tau_min_n, tau_max_n) = self.settings, self.tau_range_n
        bounds = np.array(  # read now: settings or range set after construction count
            [
                s.fz_min_n,
                s.fz_max_n,
                s.force_weight,
                s.moment_weight,
                s.regularisation,
                s.tau_margin,
                tau_min_n,
                tau_max_n,
            ]
        )
        # every input a writable C-contiguous float array: one compiled signature for all
        ground = np.eye(3) if ground_rotation is None else np.array(ground_rotation, dtype=float)
        a, h, g, c, lo, hi = self._build(
            np.array(feet_from_com_m, dtype=float),
            np.array(wrench, dtype=float),
            np.array(tau0_n, dtype=float),
            np.array(statics_world, dtype=float),
            ground,
            np.array(_pyramid_rows(s.friction)),
            bounds,
        )
        return StanceProblem(a, h, g, c, lo, hi, self.weight_n)

    def solve_problem(self, problem: StanceProblem) -> StanceSolution:
        """Solve a built QP (DAQP cold, or ProxQP's solvers warm-started), counting fallbacks too.

        Args:
            problem: The QP (:meth:`build`).

        Returns:
            The :class:`StanceSolution`.
        """
        solution = solve_stance_qp(problem, self.settings, self._solvers)
        self.solves += 1
        self.fallbacks += int(solution.fallback)
        return solution

    def solve(
        self,
        feet_from_com_m: np.ndarray,
        wrench: np.ndarray,
        tau0_n: np.ndarray,
        statics_world: np.ndarray,
    ) -> StanceSolution:
        """Ground forces of the stance feet for a desired wrench.

        Runs :meth:`build` then :meth:`solve_problem`.

        Args:
            feet_from_com_m: Stance feet relative to the centre of mass, world frame, (n, 3) [m].
            wrench: Desired wrench from the ground (force [N], moment about the centre of mass [N
                m]), (6,).
            tau0_n: Cylinder forces of each stance leg at zero ground force, (n, 3) [N].
            statics_world: d(tau)/d(f) of each stance leg for a world-frame ground force, (n, 3, 3)
                [N/N].

        Returns:
            The :class:`StanceSolution` (the fallback's when the QP is not solved: counted in
            ``fallbacks``).
        """
        return self.solve_problem(self.build(feet_from_com_m, wrench, tau0_n, statics_world))
