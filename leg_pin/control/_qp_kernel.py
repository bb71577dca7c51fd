"""The stance QP's matrices built in one compiled call (private helper, imported lazily).

:func:`~leg_pin.control.stance_qp.build_stance_qp` builds them with numpy, some twenty calls whose
per-call cost, not their arithmetic, is what a control step pays at two to four feet;
:meth:`~leg_pin.control.stance_qp.StanceQP.build` calls :func:`build_arrays` here instead, one
numba call with the same formulas (the tests hold the two equal to 1e-12). Importing this module
imports numba; the function compiles on its first call, or loads from numba's cache (``cache=True``:
the package's ``__pycache__``, or numba's user-wide folder when that is read only; with neither
writable, it compiles in each process). No fast-math: the arithmetic rounds as written.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


def _build(
    r: np.ndarray,
    wrench: np.ndarray,
    tau0: np.ndarray,
    statics_world: np.ndarray,
    ground: np.ndarray,
    pyramid: np.ndarray,
    bounds: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A, H, g, C, l, u of the stance QP (the formulas of ``build_stance_qp``).

    Args:
        r: Stance feet from the centre of mass, world, (n, 3) [m].
        wrench: Desired wrench (force [N], moment [N m]), (6,).
        tau0: Cylinder forces at zero ground force, (n, 3) [N].
        statics_world: d(tau)/d(f), world-frame force, (n, 3, 3) [N/N].
        ground: World-from-ground rotation of the friction pyramids, (3, 3).
        pyramid: A foot's friction-pyramid and normal-force rows, ground frame, (5, 3).
        bounds: fz_min [N], fz_max [N], force weight, moment weight, alpha, tau margin,
            tau_min [N], tau_max [N].
    """
    fz_min, fz_max, w_force, w_moment, alpha, margin, tau_min, tau_max = bounds
    n = r.shape[0]
    m = 3 * n
    a = np.zeros((6, m))
    for k in range(n):
        x, y, z = r[k, 0], r[k, 1], r[k, 2]
        j = 3 * k
        a[0, j] = a[1, j + 1] = a[2, j + 2] = 1.0
        a[3, j + 1], a[3, j + 2] = -z, y  # r x f
        a[4, j], a[4, j + 2] = z, -x
        a[5, j], a[5, j + 1] = -y, x
    w = np.array([w_force, w_force, w_force, w_moment, w_moment, w_moment])
    h = np.zeros((m, m))
    g = np.zeros(m)
    for i in range(m):
        for q in range(6):
            g[i] -= a[q, i] * (w[q] * wrench[q])
        for j in range(m):
            s = 0.0
            for q in range(6):
                s += a[q, i] * (w[q] * a[q, j])
            h[i, j] = s
        h[i, i] += alpha
    c = np.zeros((8 * n, m))
    lo = np.empty(8 * n)
    hi = np.empty(8 * n)
    for k in range(n):
        row, col = 8 * k, 3 * k
        for i in range(5):  # rows on the ground-frame force R^T f
            for j in range(3):
                c[row + i, col + j] = (
                    pyramid[i, 0] * ground[j, 0]
                    + pyramid[i, 1] * ground[j, 1]
                    + pyramid[i, 2] * ground[j, 2]
                )
            lo[row + i], hi[row + i] = -np.inf, 0.0
        lo[row + 4], hi[row + 4] = fz_min, fz_max
        for i in range(3):  # the cylinder rows: the leg's statics
            for j in range(3):
                c[row + 5 + i, col + j] = statics_world[k, i, j]
            lo[row + 5 + i] = margin * tau_min - tau0[k, i]
            hi[row + 5 + i] = margin * tau_max - tau0[k, i]
    return a, h, g, c, lo, hi


def _compiled() -> Any:
    """:func:`_build` compiled, cached on disk where numba finds a writable folder."""
    jit: Any = njit  # its options are numba's, beyond its type stubs
    try:
        return jit(cache=True, error_model="numpy")(_build)
    except RuntimeError:  # no writable cache folder: compile in each process
        return jit(cache=False, error_model="numpy")(_build)


build_arrays = _compiled()
