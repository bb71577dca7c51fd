"""Energy index of a trotting quadruped with four of these legs (paper section 3.3, eq. 107-108).

The paper's index is

    eta = PE / (m g L1)                                                              (eq. 107)
    PE  = sum_{legs i = 1..4} sum_{cylinders j = 1..3} int_0^T |tau_ij ldot_ij| dt    (eq. 108)

with tau the cylinder force [N], ldot the cylinder rate [m/s], m g the weight of robot and
payload [N] and L1 the distance the body travels in the time T [m].

Trot bookkeeping (the paper gives only "walking period 1 s"):

* One leg cycle of period T is a swing of T/2 followed by a stance of T/2 (duty factor 1/2; the
  paper's 1 s trot: swing 0.5 s, stance 0.5 s). During stance the foot moves back by the step
  lambda relative to the hip, so the body advances one step per period: L1 = lambda over one
  period. eta is evaluated as PE over one period divided by m g lambda; since both PE and the
  distance scale with the time span, this equals the paper's "PE in 1 s over m g times the
  distance in 1 s" for any period.
* m g = 2 x 1200 N by default: in a trot two legs are in stance at every instant, each carrying
  the paper's stance load of 1200 N, so vertical balance gives m g = 2 x load
  (:data:`STANCE_LEGS_TROT` x :attr:`TrotSpec.load_n`; override with ``weight_n``).
* The four legs are identical and execute the same foot path in their own hip frames, the two
  diagonal pairs half a period apart. The power of every leg is then the same T-periodic
  function of time, shifted by 0 or T/2, and the integral of a T-periodic function over any
  window of length T is the same. So each leg contributes the same integral and PE is 4 times
  the integral of one leg over [0, T] (``tests/analysis/energy/test_index.py`` checks this by
  evaluating the legs at phase-shifted instants). A real robot's right legs are mirror images of the
  left ones; in lateral walking they would run the mirrored path, which this index does not model.
* By default the integrand is |tau ldot| per cylinder: a valve-controlled hydraulic cylinder
  that is driven backwards (negative power) throttles the oil to tank and recovers nothing.
  ``signed=True`` integrates tau ldot instead; over a periodic cycle that equals minus the work
  of the ground force on the foot (power balance sum tau ldot + F_ground . v = d(T + U)/dt
  with T + U periodic), i.e. about 0 for a vertical force and a level stance path.

Integration rule. The power is piecewise smooth: the gait's acceleration jumps at mid-swing,
touchdown, mid-stance and lift-off, so tau (and the power) jumps there, and |tau ldot| has
kinks where tau or ldot change sign. The period is split at those four instants into four
smooth segments, each integrated with the composite two-point Gauss-Legendre rule (order 4 on
smooth panels; no node ever sits on a jump, so the one-sided value at a discontinuity never
matters). For |tau ldot| a panel whose two node values have opposite signs is integrated as the
exact integral of |linear interpolant| (:func:`abs_integral`), which brings the error of that
kink's panel from O(h^2) to O(h^3). ``samples`` = 8 x panels per segment
(4 segments x panels x 2 nodes).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ...dynamics.base import DynamicsModel
from ...dynamics.registry import get_model
from ...errors import EnergyError
from ...model.kinematics import CYLINDERS
from ...model.params import LegParameters
from ...model.quadruped_description import LEG_NAMES
from ...motion.gait import FootTrajectory, check_workspace, foot_trajectory
from ...motion.quadrature import DEFAULT_NODES, abs_integral, quadrature
from ...motion.trot import PERIOD_S, STANCE_LEGS_TROT, STANCE_LOAD_N, TrotSpec
from .batch import PointFailure, batched_dynamics, foot_forces

#: Number of legs of the robot (paper eq. 108 sums over i = 1..4).
LEG_COUNT = len(LEG_NAMES)


@dataclass(frozen=True)
class LegCycle:
    """One leg's cylinder forces and rates at the quadrature nodes of one period.

    Attributes:
        traj: Foot trajectory at the nodes (hip frame).
        weights: Quadrature weights (N,) [s].
        tau: Cylinder forces (upper, lower, swing), (N, 3) [N]; > 0 pushes apart.
        ldot: Cylinder rates, (N, 3) [m/s].
    """

    traj: FootTrajectory
    weights: np.ndarray
    tau: np.ndarray
    ldot: np.ndarray

    @property
    def power(self) -> np.ndarray:
        """Mechanical power delivered by each cylinder, tau ldot, (N, 3) [W]."""
        return self.tau * self.ldot

    def energy_abs_J(self) -> np.ndarray:
        """Energy of each cylinder over the period, int |tau ldot| dt, (3,) [J].

        Returns:
            The integral by the kink-aware rule of :func:`abs_integral`, (3,) [J].
        """
        return abs_integral(self.power, self.weights)

    def energy_signed_J(self) -> np.ndarray:
        """Net work of each cylinder over the period, int tau ldot dt, (3,) [J]."""
        return self.weights @ self.power

    def ground_work_J(self) -> float:
        """Work of the ground force on the foot over the period, int F_ground . v dt [J]."""
        return float(self.weights @ np.einsum("ni,ni->n", self.traj.f_ground, self.traj.v))


@dataclass(frozen=True)
class EnergyResult:
    """Energy index of one trot.

    Attributes:
        trot: The trot.
        model: Dynamics model used ("hand" or "pinocchio").
        samples: Quadrature nodes per period.
        signed: True if ``energy_J`` and ``eta`` integrate tau ldot, False for |tau ldot| (default).
        leg_abs_J: One leg's int |tau ldot| dt per cylinder over one period, (3,) [J].
        leg_signed_J: One leg's int tau ldot dt per cylinder over one period, (3,) [J].
        ground_work_J: Work of the ground force on one foot over one period [J].
        cycle: One leg's forces and rates at the nodes (for further analysis, e.g. hydraulics).
    """

    trot: TrotSpec
    model: str
    samples: int
    signed: bool
    leg_abs_J: np.ndarray
    leg_signed_J: np.ndarray
    ground_work_J: float
    cycle: LegCycle = field(repr=False)

    @property
    def energy_abs_J(self) -> float:
        """PE with |tau ldot|: all legs and cylinders, one period [J] (eq. 108, no recovery)."""
        return LEG_COUNT * float(self.leg_abs_J.sum())

    @property
    def energy_signed_J(self) -> float:
        """PE with tau ldot: all legs and cylinders, one period [J]."""
        return LEG_COUNT * float(self.leg_signed_J.sum())

    @property
    def energy_J(self) -> float:
        """PE as selected by ``signed`` [J]."""
        return self.energy_signed_J if self.signed else self.energy_abs_J

    @property
    def eta_abs(self) -> float:
        """Energy index eta from |tau ldot| [-]."""
        return self.energy_abs_J / (self.trot.weight * self.trot.distance_m)

    @property
    def eta_signed(self) -> float:
        """Energy index eta from tau ldot [-]."""
        return self.energy_signed_J / (self.trot.weight * self.trot.distance_m)

    @property
    def eta(self) -> float:
        """Energy index eta = PE / (m g L1) (eq. 107) as selected by ``signed`` [-]."""
        return self.eta_signed if self.signed else self.eta_abs

    def as_dict(self) -> dict:
        """JSON-ready summary (SI units)."""
        t = self.trot
        return {
            "direction": t.direction,
            "step_m": t.step_m,
            "lift_m": t.lift_m,
            "period_s": t.period_s,
            "swing_s": 0.5 * t.period_s,
            "stance_s": 0.5 * t.period_s,
            "load_n": t.load_n,
            "height_m": t.height_m,
            "weight_n": t.weight,
            "distance_m": t.distance_m,
            "legs": LEG_COUNT,
            "model": self.model,
            "samples": self.samples,
            "signed": self.signed,
            "eta": self.eta,
            "energy_J": self.energy_J,
            "eta_abs": self.eta_abs,
            "eta_signed": self.eta_signed,
            "energy_abs_J": self.energy_abs_J,
            "energy_signed_J": self.energy_signed_J,
            "leg_energy_abs_J": dict(zip(CYLINDERS, map(float, self.leg_abs_J), strict=True)),
            "leg_energy_signed_J": dict(zip(CYLINDERS, map(float, self.leg_signed_J), strict=True)),
            "ground_work_per_leg_J": self.ground_work_J,
        }


def leg_cycle(
    trot: TrotSpec,
    params: LegParameters | None = None,
    model: str = "hand",
    samples: int = DEFAULT_NODES,
    dynamics: DynamicsModel | None = None,
    phase_s: float = 0.0,
) -> LegCycle:
    """One leg's forces and rates at the quadrature nodes, optionally phase-shifted.

    Args:
        trot: The trot.
        params: Leg parameters (default: the packaged ones).
        model: Dynamics model, used when ``dynamics`` is None.
        samples: Quadrature nodes per period (multiple of 8).
        dynamics: A model of the registry to reuse (``get_model(model, params)``, e.g. one Pinocchio
            model for a sweep).
        phase_s: Time shift of this leg's cycle [s]: the leg is evaluated at t + phase_s (a
            diagonal pair half a period later uses phase_s = T/2).

    Raises:
        WorkspaceError: The foot path leaves the workspace (time, foot point, limit).
    """
    spec = trot.gait()
    t, w = quadrature(spec, samples)
    traj = foot_trajectory(spec, t + float(phase_s))
    check_workspace(traj, params)
    dynamics = dynamics or get_model(model, params)
    tau, ldot = foot_forces(dynamics, traj.p, traj.v, traj.a, traj.f_ground)
    return LegCycle(traj=traj, weights=w, tau=tau, ldot=ldot)


def _result(trot, cycle: LegCycle, model: str, samples: int, signed: bool) -> EnergyResult:
    return EnergyResult(
        trot=trot,
        model=model,
        samples=samples,
        signed=bool(signed),
        leg_abs_J=cycle.energy_abs_J(),
        leg_signed_J=cycle.energy_signed_J(),
        ground_work_J=cycle.ground_work_J(),
        cycle=cycle,
    )


def trot_energy(
    trot: TrotSpec,
    params: LegParameters | None = None,
    model: str = "hand",
    samples: int = DEFAULT_NODES,
    signed: bool = False,
    dynamics: DynamicsModel | None = None,
) -> EnergyResult:
    """Energy index eta = PE / (m g L1) of one trot (eq. 107-108).

    Args:
        trot: The trot (period, step, lift, load, weight).
        params: Leg parameters (default: the packaged ones).
        model: "hand" or "pinocchio" (ignored if ``dynamics`` is given).
        samples: Quadrature nodes per period (multiple of 8).
        signed: Integrate tau ldot instead of |tau ldot|.
        dynamics: A model of the registry to reuse (``get_model(model, params)``).

    Raises:
        WorkspaceError: The foot path leaves the workspace.
        SingularityError: A sample at a singular configuration.
    """
    cycle = leg_cycle(trot, params, model, samples, dynamics)
    return _result(trot, cycle, model, samples, signed)


def trot_energies(
    trots: Sequence[TrotSpec],
    params: LegParameters | None = None,
    model: str = "hand",
    samples: int = DEFAULT_NODES,
    signed: bool = False,
    dynamics: DynamicsModel | None = None,
) -> list[EnergyResult | PointFailure]:
    """:func:`trot_energy` of many trots with one batched dynamics call (a sweep).

    Returns:
        Per trot, its :class:`EnergyResult` or a :class:`PointFailure` (foot path outside the
        workspace, or a singular sample), so that the rest of the sweep still completes.
    """
    dynamics = dynamics or get_model(model, params)
    trajs, weights = [], []
    for trot in trots:
        spec = trot.gait()
        t, w = quadrature(spec, samples)
        trajs.append(foot_trajectory(spec, t))
        weights.append(w)
    results: list[EnergyResult | PointFailure] = []
    for trot, traj, w, out in zip(
        trots, trajs, weights, batched_dynamics(trajs, params, dynamics), strict=True
    ):
        if isinstance(out, PointFailure):
            results.append(out)
            continue
        cycle = LegCycle(traj=traj, weights=w, tau=out[0], ldot=out[1])
        results.append(_result(trot, cycle, model, samples, signed))
    return results


__all__ = [
    "CYLINDERS",
    "DEFAULT_NODES",
    "LEG_COUNT",
    "PERIOD_S",
    "STANCE_LEGS_TROT",
    "STANCE_LOAD_N",
    "EnergyError",
    "EnergyResult",
    "LegCycle",
    "TrotSpec",
    "abs_integral",
    "leg_cycle",
    "quadrature",
    "trot_energies",
    "trot_energy",
]
