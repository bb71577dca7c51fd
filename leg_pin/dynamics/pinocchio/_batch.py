"""Batched vector helpers and the batched rnea of the Pinocchio model (component-major arrays).

Private helper of :mod:`leg_pin.dynamics.pinocchio` (``rnea_batch`` is re-exported there).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

#: Size of the block :func:`keep_heap_pages` allocates and frees once [bytes]: above every
#: temporary of a chunk of :data:`~leg_pin.dynamics.pinocchio.kinematics.CHUNK_SAMPLES` samples.
HEAP_PRIMER_BYTES = 16 << 20


def keep_heap_pages() -> None:
    """Let the C allocator keep the batched pipeline's temporaries mapped between chunks and calls.

    glibc's malloc serves blocks above a threshold (128 KiB at start) with fresh ``mmap`` pages and
    returns a free heap top above twice that threshold to the system; both thresholds follow the
    largest ``mmap``-ed block freed so far (mallopt(3), "dynamic mmap threshold"). A chunk's
    temporaries (0.1-1 MB each, ~10 MB in all) thus came back as new pages every chunk, and
    touching them (~1700 page faults per 2001 samples) cost 10-15 % of the pipeline. Allocating
    and freeing one block of :data:`HEAP_PRIMER_BYTES` (never touched) raises both thresholds once
    for the process, as any program that once frees a 16 MB array does; other allocators ignore it.
    Measured: docs/results.md#pinocchio-inverse-dynamics-per-sample.
    """
    np.empty(HEAP_PRIMER_BYTES, dtype=np.uint8)  # freed at once: only the threshold moves


def cross(
    a: npt.NDArray[np.float64],
    b: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64] | None = None,
) -> npt.NDArray[np.float64]:
    """Cross product of component-major vectors (3, ...), broadcasting over the rest.

    Args:
        a: First factors, (3, ...).
        b: Second factors, (3, ...).
        out: Array to write into, (3, ...) of the broadcast shape (``None``: a new one).

    Returns:
        a x b, (3, ...); ``out`` if given.
    """
    if out is None:
        out = np.empty((3,) + np.broadcast_shapes(a.shape[1:], b.shape[1:]))
    tmp = np.empty(out.shape[1:])
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):  # (a x b)_k = a_i b_j - a_j b_i
        np.multiply(a[i], b[j], out=out[k])
        np.multiply(a[j], b[i], out=tmp)
        out[k] -= tmp
    return out


def to_leg_axes(
    x: npt.NDArray[np.float64],
    c: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64] | None = None,
) -> npt.NDArray[np.float64]:
    """R_x(phi)^T x of component-major vectors (3, N, ...).

    Args:
        x: Vectors in hip axes, (3, N, ...).
        c: cos phi, broadcast to (N, ...).
        s: sin phi, broadcast to (N, ...).
        out: Array to write into, (3, N, ...) or a view of that shape (``None``: a new one).

    Returns:
        The vectors in leg-frame axes, (3, N, ...); ``out`` if given.
    """
    if out is None:
        out = np.empty(x.shape)
    tmp = np.empty(x.shape[1:])
    out[0] = x[0]
    np.multiply(c, x[1], out=out[1])
    np.multiply(s, x[2], out=tmp)
    out[1] += tmp
    np.multiply(c, x[2], out=out[2])
    np.multiply(s, x[1], out=tmp)
    out[2] -= tmp
    return out


def rnea_batch(
    pool: pin.ModelPool,
    q: npt.NDArray[np.float64],
    qdot: npt.NDArray[np.float64],
    qddot: npt.NDArray[np.float64],
    num_threads: int = 1,
) -> npt.NDArray[np.float64]:
    """rnea(q, qdot, qddot) of every sample in one ``pin.rneaInParallel`` call, (N, nv).

    Args:
        pool: A ``pin.ModelPool`` of the model.
        q: Joint coordinates, (N, nq).
        qdot: Joint velocities, (N, nv).
        qddot: Joint accelerations, (N, nv).
        num_threads: Threads of the parallel call.
    """
    out = np.empty((qdot.shape[1], q.shape[0]), order="F")
    pin.rneaInParallel(
        num_threads,
        pool,
        np.asfortranarray(q.T),
        np.asfortranarray(qdot.T),
        np.asfortranarray(qddot.T),
        out,
    )
    return out.T
