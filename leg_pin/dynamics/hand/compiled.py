"""The single leg's maps compiled (numba), for a controller that evaluates a few samples often.

:class:`CompiledLegMaps` evaluates, for n samples in one call (n = 4: one per leg of the
quadruped), the hand-derived model's forward kinematics and its inverse dynamics in the affine form
tau = tau0 + (d tau / d f_ground) f_ground, with no numpy call per quantity: at such sizes numpy's
per-call overhead, not the arithmetic, is the cost. The equations are the flat formulas of the
private ``_formulas`` module, compiled by numba one sample at a time; they equal the reference
(:func:`leg_pin.dynamics.hand.lagrangian.inverse_dynamics`,
:func:`leg_pin.model.kinematics.forward_kinematics`) to round-off (the tests bound the difference
by 1e-12 relative).

numba is imported, and the kernels compiled or loaded from numba's cache, on the first call only
(:meth:`CompiledLegMaps.warm_up` does it ahead of time): ``import leg_pin.dynamics.hand`` never
loads numba.

Errors are the reference's. Each kernel returns the first sample it could not accept as computed
(a non-finite input, a point out of reach, a sample within ``GUARD`` = 1e-9 of a limit, a mode
border or the singularity threshold, lengths that do not assemble); the call is then handed to the
reference with the same inputs, which raises its :class:`~leg_pin.errors.WorkspaceError`,
:class:`~leg_pin.errors.SingularityError` or :class:`~leg_pin.errors.LegPinError` (same type, same
message), or accepts the samples (then its answer stands). No NaN is ever returned.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..._util.samples import sample_array
from ...errors import LegPinError
from ...model.kinematics import forward_kinematics
from ...model.params import LegParameters, resolve_parameters
from . import _formulas
from .lagrangian import inverse_dynamics

__all__ = ["AffineLegForces", "CompiledLegMaps"]


@dataclass(frozen=True)
class AffineLegForces:
    """Cylinder forces of n samples as affine functions of their ground forces (single leg).

    tau_k = tau0_n[k] + statics[k] @ f_k, with f_k the force of the ground on foot k in the hip
    frame (the leg's own, un-mirrored frame).

    Attributes:
        tau0_n: Cylinder forces (upper, lower, swing) with no ground force, (n, 3) [N].
        statics: d(tau)/d(f_ground), (n, 3, 3) [N/N] (= -GV^-T, GV = d(lengths)/d(foot)).
        lengths_m: Cylinder lengths (l2, l4, l8), (n, 3) [m].
        rates_m_s: Cylinder rates, (n, 3) [m/s].
    """

    tau0_n: np.ndarray
    statics: np.ndarray
    lengths_m: np.ndarray
    rates_m_s: np.ndarray

    def tau_n(self, f_ground_n: npt.ArrayLike) -> np.ndarray:
        """Cylinder forces under given ground forces, tau0 + statics f, (n, 3) [N].

        Args:
            f_ground_n: Force of the ground on each foot, (n, 3) [N].
        """
        return self.tau0_n + np.einsum(
            "kij,kj->ki", self.statics, np.asarray(f_ground_n, dtype=float)
        )


class CompiledLegMaps:
    """Forward kinematics and affine inverse dynamics of the single leg, compiled.

    Every method takes and returns (n, 3) arrays in the single leg's hip frame (SI units), exactly
    what :func:`~leg_pin.dynamics.hand.lagrangian.inverse_dynamics` and
    :func:`~leg_pin.model.kinematics.forward_kinematics` take; a right leg's mirroring is the
    caller's.

    Args:
        params: Leg parameters (``None``: the packaged ones). Their constants are packed once.

    Attributes:
        params: The leg parameters.
    """

    def __init__(self, params: LegParameters | None = None) -> None:
        """Pack the constants (see the class docstring); nothing is compiled yet."""
        self.params = resolve_parameters(params)
        self._geo, self._lim, self._mass, self._fk = _formulas.pack_constants(self.params)
        self._affine: Callable | None = None
        self._forward: Callable | None = None

    def __getstate__(self) -> dict:
        """The state to pickle: the kernels are loaded again on first use in the new process."""
        return {**self.__dict__, "_affine": None, "_forward": None}

    def _load(self) -> None:
        """Import numba and the kernels (compiled on their first call, or loaded from cache)."""
        from ._kernels import kernels

        compiled = kernels()
        self._affine, self._forward = compiled.affine_loop, compiled.forward_loop

    def warm_up(self) -> None:
        """Compile (or load from numba's cache) both kernels now, on the stance point."""
        foot = np.array([[0.0, 0.0, -self.params.nominal_height]])
        self.forward_kinematics(
            self.affine_inverse_dynamics(foot, 0.0 * foot, 0.0 * foot).lengths_m
        )

    def allocate(self, n: int) -> AffineLegForces:
        """Zeroed arrays for n samples, to pass as ``out`` (no allocation per call then).

        Args:
            n: Number of samples.
        """
        return AffineLegForces(
            np.zeros((n, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        )

    def affine_inverse_dynamics(
        self,
        foot_m: npt.ArrayLike,
        velocity_m_s: npt.ArrayLike,
        acceleration_m_s2: npt.ArrayLike,
        out: AffineLegForces | None = None,
    ) -> AffineLegForces:
        """Cylinder forces along foot motions, affine in the ground forces, with lengths and rates.

        Args:
            foot_m: Foot points, (n, 3) [m].
            velocity_m_s: Foot velocities, (n, 3) [m/s].
            acceleration_m_s2: Foot accelerations, (n, 3) [m/s^2].
            out: Arrays to write into (:meth:`allocate`), or ``None`` for new ones.

        Returns:
            The :class:`AffineLegForces` (``out`` when given): tau0 equals the reference's tau
            with no ground force, and tau0 + statics f its tau with ground force f.

        Raises:
            WorkspaceError: A foot outside the workspace, or non-finite or mis-shaped foot points.
            SingularityError: A singular sample.
            LegPinError: Non-finite or mis-shaped velocities or accelerations, or ``out`` arrays
                of the wrong shape.
        """
        p = np.ascontiguousarray(foot_m, dtype=float)
        v = np.ascontiguousarray(velocity_m_s, dtype=float)
        a = np.ascontiguousarray(acceleration_m_s2, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3 or v.shape != p.shape or a.shape != p.shape:
            p, v, a = self._reference_shapes(foot_m, velocity_m_s, acceleration_m_s2)
        n = p.shape[0]
        if out is None:
            out = self.allocate(n)
        elif not (
            out.tau0_n.shape == out.lengths_m.shape == out.rates_m_s.shape == (n, 3)
            and out.statics.shape == (n, 3, 3)
        ):
            raise LegPinError(f"out: arrays for {len(out.tau0_n)} samples, the call has {n}")
        if self._affine is None:
            self._load()
        assert self._affine is not None
        first, code = self._affine(p, v, a, self._geo, self._lim, self._mass, *_arrays(out))
        if first >= 0:
            inverse_dynamics(p, v, a, None, self.params)  # raises the reference's error, or accepts
            _check_finite(_arrays(out), first, code)
        return out

    def _reference_shapes(self, foot_m, velocity_m_s, acceleration_m_s2):
        """Inputs of other shapes: the reference's errors, or its broadcasting to (n, 3)."""
        inverse_dynamics(foot_m, velocity_m_s, acceleration_m_s2, None, self.params)
        p = sample_array(foot_m, 3, "foot point")
        n = p.shape[0]
        v, a = (
            np.ascontiguousarray(sample_array(x, 3, what, n, broadcast=True, error=LegPinError))
            for x, what in (
                (velocity_m_s, "foot velocity v"),
                (acceleration_m_s2, "foot acceleration a"),
            )
        )
        return np.ascontiguousarray(p), v, a

    def forward_kinematics(
        self, lengths_m: npt.ArrayLike, out: np.ndarray | None = None
    ) -> np.ndarray:
        """Foot points from cylinder lengths, as ``forward_kinematics(lengths_m, check=False)``.

        Lengths outside the stroke (by more than :data:`~leg_pin.model.kinematics.LIMIT_TOL`) or
        that cannot assemble the mechanism raise; the theta and phi limits are not enforced (what
        a controller reading its cylinders' lengths needs, as ``LegMaps.feet`` of
        :mod:`leg_pin.control.leg_maps`).

        Args:
            lengths_m: Cylinder lengths (l2, l4, l8), (n, 3) [m].
            out: A (n, 3) float array to write into, or ``None`` for a new one.

        Returns:
            The foot points in the hip frame, (n, 3) [m] (``out`` when given).

        Raises:
            WorkspaceError: Non-finite or mis-shaped lengths, a length outside the stroke, or
                lengths that cannot assemble the mechanism (the reference's message).
        """
        lengths = np.ascontiguousarray(lengths_m, dtype=float)
        if lengths.ndim != 2 or lengths.shape[1] != 3:  # the reference's shape check and error
            lengths = np.ascontiguousarray(
                sample_array(lengths_m, 3, "cylinder lengths (l2, l4, l8)")
            )
        foot = np.empty_like(lengths) if out is None else out
        if foot.shape != lengths.shape:
            raise LegPinError(f"out: shape {foot.shape}, the lengths' is {lengths.shape}")
        if self._forward is None:
            self._load()
        assert self._forward is not None
        first, _ = self._forward(lengths, self._geo, self._lim, self._fk, foot)
        if first >= 0:  # the reference raises, or accepts: its answer stands
            foot[:] = forward_kinematics(lengths, self.params, check=False).foot
        return foot


def _arrays(out: AffineLegForces) -> tuple[np.ndarray, ...]:
    return out.tau0_n, out.statics, out.lengths_m, out.rates_m_s


def _check_finite(arrays: tuple[np.ndarray, ...], first: int, code: int) -> None:
    """After the reference accepted a sample the kernel flagged: its values must be numbers."""
    if not all(np.isfinite(x).all() for x in arrays):
        raise LegPinError(
            f"compiled leg maps: sample {first} (status {code}) was accepted by the reference but "
            "did not evaluate to finite numbers"
        )
