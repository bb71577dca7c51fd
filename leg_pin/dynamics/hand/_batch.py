"""The vectorised fast path of the hand model's inverse dynamics (numpy, private helper).

:meth:`leg_pin.dynamics.hand.HandModel.inverse_dynamics` runs the flat formulas of
:mod:`._formulas` on (N,) arrays: the same equations as the reference,
:func:`leg_pin.dynamics.hand.lagrangian.inverse_dynamics`, without its dictionaries of tracks and
bodies and without the full pose (:attr:`~leg_pin.dynamics.hand.HandDynamics.pose` is computed on
first read). Any call the fast path does not take as it is (inputs not plain finite (N, 3) arrays,
a sample near or past a border of the workspace or near a singularity, see :mod:`._formulas`)
goes to the reference, which raises its own error or answers.
"""

from __future__ import annotations

import functools

import numpy as np
import numpy.typing as npt

from ...model.params import LegParameters
from . import _formulas as fm
from .lagrangian import HandDynamics, inverse_dynamics

#: Size of the block :func:`_prime_heap` allocates and frees once [bytes]: above all the
#: temporaries of a call of a few thousand samples (~2 MB for 2001).
_HEAP_PRIMER_BYTES = 16 << 20


@functools.cache
def _prime_heap() -> None:
    """Once per process: let the C allocator keep the temporaries' pages mapped between calls.

    glibc's malloc returns a free heap top above its trim threshold (128 KiB at start) to the
    system, so the ~2 MB of (N,) temporaries of each call came back as fresh pages on the next one
    (page faults: ~40 % of a 2001-sample call). Freeing one ``mmap``-ed block raises the mmap and
    trim thresholds to its size and twice it for the process (mallopt(3), "dynamic mmap
    threshold"), as any program that once frees a 16 MB array does; other allocators ignore it.
    The same priming as the Pinocchio model's batched kinematics.
    """
    np.empty(_HEAP_PRIMER_BYTES, dtype=np.uint8)  # never touched, freed at once


def _plain_inputs(p, v, a, f_ground) -> list[np.ndarray] | None:
    """The inputs as finite float (N, 3) arrays (f_ground may be None), or None if they are not."""
    arrays = [np.asarray(x, dtype=float) for x in (p, v, a)]
    if f_ground is not None:
        arrays.append(np.asarray(f_ground, dtype=float))
    shape = arrays[0].shape
    if len(shape) != 2 or shape[1] != 3 or any(x.shape != shape for x in arrays):
        return None
    if not all(np.isfinite(x).all() for x in arrays):
        return None
    return arrays


def fast_inverse_dynamics(
    p: npt.ArrayLike,
    v: npt.ArrayLike,
    a: npt.ArrayLike,
    f_ground: npt.ArrayLike | None,
    params: LegParameters,
) -> HandDynamics:
    """:func:`~leg_pin.dynamics.hand.lagrangian.inverse_dynamics`, through the flat formulas.

    Args:
        p: Foot points, (N, 3) [m].
        v: Foot velocities, (N, 3) [m/s].
        a: Foot accelerations, (N, 3) [m/s^2].
        f_ground: Force of the ground on the foot, (N, 3) [N], or None (zero).
        params: Leg parameters.

    Returns:
        The :class:`~leg_pin.dynamics.hand.HandDynamics` (its pose computed on first read).

    Raises:
        WorkspaceError, SingularityError, LegPinError: The reference's, for the same inputs.
    """
    arrays = _plain_inputs(p, v, a, f_ground)
    if arrays is None:
        return inverse_dynamics(p, v, a, f_ground, params)
    _prime_heap()
    geo, lim, mass, _ = fm.pack_constants(params)
    pt, vt, at = (np.ascontiguousarray(x.T) for x in arrays[:3])
    r2, r, rho2, rho = fm.radial_terms(pt[0], pt[1], pt[2])
    inside = (r < 4.0 * geo[0] - fm.GUARD) & (rho > fm.GUARD) & (pt[2] < -fm.GUARD)
    if not inside.all():
        return inverse_dynamics(p, v, a, f_ground, params)
    pos, cyl = fm.position_terms(pt[0], pt[1], pt[2], r, rho, geo)
    near_limit, near_singular = fm.border_flags(pos, cyl, geo, lim)
    if (near_limit | near_singular).any():
        return inverse_dynamics(p, v, a, f_ground, params)
    return _dynamics(arrays, (pt, vt, at), (r2, r, rho2, rho), pos, cyl, (geo, mass), params)


def _dynamics(arrays, columns, radial, pos, cyl, constants, params) -> HandDynamics:
    """The :class:`HandDynamics` of accepted samples (see :func:`fast_inverse_dynamics`)."""
    geo, mass = constants
    pt, vt, at = columns
    r2, r, rho2, rho = radial
    l = geo[0]
    u = fm.driver_rates(tuple(pt), tuple(vt), tuple(at), r2, r, rho2, rho, pos[3], l)
    tracks, cylinders = fm.moving_tracks(pos, cyl, u)
    f_u = fm.crank_forces(pos, cyl, u, tracks, cylinders, geo, mass)
    gradients = fm.driver_gradients(tuple(pt), r2, r, rho2, rho, pos[3], l)
    rows = fm.statics_rows(tuple(pt), pos, cyl, l)
    k2, k4, k8 = cyl[3], cyl[8], cyl[13]
    tau = [f_u[1] / k2, f_u[0] / k4, f_u[2] / k8]
    if len(arrays) == 4:  # tau = tau0 + (d tau / d f_ground) f_ground
        fx, fy, fz = np.ascontiguousarray(arrays[3].T)
        for j in range(3):
            tau[j] = tau[j] + (rows[3 * j] * fx + rows[3 * j + 1] * fy + rows[3 * j + 2] * fz)
        f_ground = arrays[3].copy()
    else:
        f_ground = np.zeros_like(arrays[0])
    stack = np.column_stack
    return HandDynamics(
        tau=stack(tau),
        lengths=stack((cyl[0], cyl[5], cyl[10])),
        ldot=stack((k2 * u[1], k4 * u[0], k8 * u[2])),
        lddot=stack((cylinders[0][2], cylinders[1][2], cylinders[2][2])),
        f=stack(fm.foot_force(gradients, f_u)),
        Wg=stack(fm.foot_force(gradients, fm.gravity_forces(pos, cyl, geo, mass))),
        f_ground=f_ground,
        foot=arrays[0].copy(),
        params=params,
    )
