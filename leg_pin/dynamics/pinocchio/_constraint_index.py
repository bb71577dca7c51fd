"""Index bookkeeping of the Pinocchio leg model's loop and foot Jacobians (private helper).

:class:`~leg_pin.dynamics.pinocchio.LegDynamics` never builds the dense (18 + 3) x 15
Jacobians of the loops and the foot sample by sample: it computes only their structurally non-zero
entries, (3, N, E) arrays, and scatters them where they are needed. This module holds the integer
indices that do that, worked out once from the model's topology (:func:`entry_index`), from the
Jacobians at reference configurations (:func:`kept_loop_rows`: which loop rows are not identically
zero) and from the sparsity of the foot-coordinate map (:func:`foot_map_index`: where each entry
lands in the block-triangular form of A).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ...errors import ModelFileError
from ._block_triangular import BlockTriangular

#: Entries of the loop/foot Jacobians below this fraction of the largest one are structural
#: zeros (exact zeros or round-off), both for the plane-normal rows and for the block structure.
STRUCTURAL_ZERO_RTOL = 1e-12


@dataclass(frozen=True)
class EntryIndex:
    """Where the non-zero entries of the loop and foot point Jacobians sit.

    The tracked frames are the first frames of the L loops, then their second frames, then the
    foot frame (F = 2 L + 1). Entry e is column ``entry_col[e]`` of the point Jacobian of tracked
    frame ``entry_frame[e]`` (for a loop: its first frame's Jacobian minus its second frame's);
    entry values are stored component-major, flattened as ``r * E + e`` (r = x, y, z).

    Attributes:
        n_loops: Number of loops L.
        nv: Number of joint velocities.
        support: (njoints, nv), 1 where column c moves body j.
        parent_of_column: (nv,), parent body of the joint of each column.
        tree: Per joint j = 1 .. njoints-1 in Pinocchio's order (parents first): (j, parent, idx_v,
            nv_j).
        frame_joints: (F,), body (joint id) carrying each tracked frame.
        entry_frame: (E,), loop index (0 .. L-1) or L for the foot.
        entry_col: (E,), joint column of each entry.
        entry_sign: (E,), +1 or -1 (the second frame's body moves with the column).
        entry_point: (E,), index into the tracked points (loop k: its first frame k; foot: 2 L).
        entry_row: (3E,), row among the 3 L loop rows and 3 foot rows of each flat entry.
        entry_flat_col: (3E,), column of each flat entry.
        jc_src: Flat entries belonging to the loop rows.
        jc_dst: Their flat indices in a (3 L, nv) matrix.
        jc_rows: Their rows among the 3 L loop rows.
        jc_by_column: Loop entries (indices into ``jc_src``) sorted by their joint column.
        jc_column_starts: Start of each column's run in ``jc_by_column`` (for
            ``numpy.add.reduceat``).
        jc_columns: The joint column of each run.
        jfoot_src: Flat entries belonging to the foot rows.
        jfoot_dst: Their flat indices in a (3, nv) matrix.
    """

    n_loops: int
    nv: int
    support: np.ndarray
    parent_of_column: np.ndarray
    tree: tuple[tuple[int, int, int, int], ...]
    frame_joints: np.ndarray
    entry_frame: np.ndarray
    entry_col: np.ndarray
    entry_sign: np.ndarray
    entry_point: np.ndarray
    entry_row: np.ndarray
    entry_flat_col: np.ndarray
    jc_src: np.ndarray
    jc_dst: np.ndarray
    jc_rows: np.ndarray
    jc_by_column: np.ndarray
    jc_column_starts: np.ndarray
    jc_columns: np.ndarray
    jfoot_src: np.ndarray
    jfoot_dst: np.ndarray


@dataclass(frozen=True)
class FootMapIndex:
    """Scatter indices from the flat Jacobian entries into the block-triangular form T of A.

    A = [J_c[kept_rows]; R_leg^T J_foot] (15 x 15); T = A[blocks.rows][:, blocks.cols].

    Attributes:
        blocks: The :class:`~leg_pin.dynamics.pinocchio._block_triangular.BlockTriangular` form of
            A.
        t_src: Flat entries (leg-frame axes) that go into T.
        t_dst: Their flat indices in an (nv, nv) T.
        roundoff_src: The other flat entries (plane-normal rows, round-off), checked to be ~0.
        foot_t_rows: Rows of T holding A's three foot rows.
    """

    blocks: BlockTriangular
    t_src: np.ndarray
    t_dst: np.ndarray
    roundoff_src: np.ndarray
    foot_t_rows: np.ndarray


def _support(model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """(support (njoints, nv), parent_of_column (nv,)) of a Pinocchio model's tree."""
    nv, nj = model.nv, model.njoints
    support = np.zeros((nj, nv))
    parent_of_column = np.zeros(nv, dtype=int)
    for j in range(1, nj):
        jm = model.joints[j]
        parent_of_column[jm.idx_v : jm.idx_v + jm.nv] = model.parents[j]
        for s in model.supports[j]:
            if s > 0:
                sm = model.joints[s]
                support[j, sm.idx_v : sm.idx_v + sm.nv] = 1.0
    return support, parent_of_column


def body_sums(index: EntryIndex, x: np.ndarray) -> np.ndarray:
    """Sum of per-column quantities over each body's supporting columns, x @ support.T.

    Walks the tree once (a body's sum is its parent's plus its own joint's columns), so each sum
    adds the columns in increasing order, like the matrix product with the 0/1 support matrix,
    but without a large BLAS call (which would start BLAS threads).

    Args:
        index: The :class:`EntryIndex`.
        x: Per-column quantities, (6, N, nv) (e.g. J_k qdot_k, spatial, at the origin).

    Returns:
        The per-body sums, (njoints, 6, N); body 0 (the universe) is zero.
    """
    columns = np.ascontiguousarray(
        np.moveaxis(x, -1, 0)
    )  # (nv, 6, N): one contiguous slab per column
    out = np.empty((len(index.tree) + 1,) + x.shape[:-1])
    out[0] = 0.0
    for j, parent, idx_v, nv_j in index.tree:
        np.add(out[parent], columns[idx_v], out=out[j])
        for c in range(idx_v + 1, idx_v + nv_j):
            out[j] += columns[c]
    return out


def entry_index(model: pin.Model, constraint_models: Sequence, foot_joint: int) -> EntryIndex:
    """The entry bookkeeping of the loop and foot point Jacobians, from the model's topology.

    Args:
        model: The Pinocchio tree model of the leg.
        constraint_models: The loops (``pin.RigidConstraintModel``, 3-D point contacts).
        foot_joint: Joint id of the body carrying the foot frame.

    Returns:
        The :class:`EntryIndex`.

    Raises:
        ModelFileError: A loop is not a 3-D point loop.
    """
    for cm in constraint_models:
        if cm.type != pin.ContactType.CONTACT_3D:
            raise ModelFileError(f"constraint {cm.name}: expected a 3-D point loop, got {cm.type}")
    nv, n_loops = model.nv, len(constraint_models)
    support, parent_of_column = _support(model)
    frame_joints = np.array(
        [cm.joint1_id for cm in constraint_models]
        + [cm.joint2_id for cm in constraint_models]
        + [foot_joint]
    )
    # Point Jacobians needed: each loop (mask = support difference of its two bodies), the foot.
    masks = np.vstack(
        [support[frame_joints[:n_loops]] - support[frame_joints[n_loops:-1]]]
        + [support[foot_joint][None]]
    )
    entry_frame, entry_col = np.nonzero(masks)
    n_entries = len(entry_col)
    comp = np.repeat(np.arange(3), n_entries)
    frame = np.tile(entry_frame, 3)
    col = np.tile(entry_col, 3)
    entry_row = 3 * frame + comp  # row among the 3 L loop rows + 3 foot rows
    loop = frame < n_loops
    jc_src = np.flatnonzero(loop)
    jc_by_column = np.argsort(col[loop], kind="stable")
    jc_columns, jc_column_starts = np.unique(col[loop][jc_by_column], return_index=True)
    return EntryIndex(
        n_loops=n_loops,
        nv=nv,
        support=support,
        parent_of_column=parent_of_column,
        tree=tuple(
            (j, int(model.parents[j]), int(model.joints[j].idx_v), int(model.joints[j].nv))
            for j in range(1, model.njoints)
        ),
        frame_joints=frame_joints,
        entry_frame=entry_frame,
        entry_col=entry_col,
        entry_sign=masks[entry_frame, entry_col],
        entry_point=np.where(entry_frame < n_loops, entry_frame, 2 * n_loops),
        entry_row=entry_row,
        entry_flat_col=col,
        jc_src=jc_src,
        jc_dst=(entry_row * nv + col)[loop],
        jc_rows=entry_row[loop],
        jc_by_column=jc_by_column,
        jc_column_starts=jc_column_starts,
        jc_columns=jc_columns,
        jfoot_src=np.flatnonzero(~loop),
        jfoot_dst=(comp * nv + col)[~loop],
    )


def kept_loop_rows(jc: np.ndarray, jfoot: np.ndarray, loop_names: Sequence[str]) -> np.ndarray:
    """Indices (into the 3 L stacked loop rows) of the rows that are not identically zero.

    Every loop is planar, so exactly one of its three rows (along the plane normal, in leg-frame
    axes) must vanish at every reference configuration; the remaining rows and the foot rows must
    form a regular square system.

    Args:
        jc: Loop rows at reference configurations, leg-frame axes, (K, 3 L, nv) [m or 1].
        jfoot: Foot Jacobian at the same configurations, (K, 3, nv) [m or 1].
        loop_names: Names of the L loops (for error messages).

    Returns:
        The kept row indices, (2 L,).

    Raises:
        ModelFileError: A loop without exactly one vanishing row, or a singular system.
    """
    n_loops = len(loop_names)
    scale = np.abs(jc).max()
    rows_max = np.abs(jc).max(axis=(0, 2)).reshape(n_loops, 3)
    kept: list[int] = []
    for k in range(n_loops):
        zero = np.flatnonzero(rows_max[k] <= STRUCTURAL_ZERO_RTOL * scale)
        if len(zero) != 1:
            raise ModelFileError(
                f"loop {loop_names[k]}: expected exactly one identically zero row "
                f"(plane normal) in leg-frame axes, row maxima {rows_max[k].tolist()}"
            )
        kept += [3 * k + r for r in range(3) if r != zero[0]]
    kept_rows = np.array(kept)
    sv = np.linalg.svd(np.concatenate([jc[:, kept_rows], jfoot], axis=1), compute_uv=False)
    if (sv[:, -1] <= 1e-6 * sv[:, 0]).any():
        raise ModelFileError(
            "the independent loop rows and the foot Jacobian do not form a regular system"
        )
    return kept_rows


def foot_map_index(index: EntryIndex, kept_rows: np.ndarray, flat_leg: np.ndarray) -> FootMapIndex:
    """Block-triangular structure of A = [J_sel; R_leg^T J_foot] and the scatter indices into it.

    Args:
        index: The :class:`EntryIndex`.
        kept_rows: The loop rows kept in A (:func:`kept_loop_rows`).
        flat_leg: Flat entry values in leg-frame axes at reference configurations, (K, 3E).

    Returns:
        The :class:`FootMapIndex`.

    Raises:
        ModelFileError: A does not have a structurally regular pattern.
    """
    nv, n_loops = index.nv, index.n_loops
    n, n_rows = flat_leg.shape[0], 3 * (n_loops + 1)
    full = np.zeros((n, n_rows * nv))
    full[:, index.entry_row * nv + index.entry_flat_col] = flat_leg
    a_rows = np.concatenate([kept_rows, 3 * n_loops + np.arange(3)])
    a = full.reshape(n, n_rows, nv)[:, a_rows]
    blocks = BlockTriangular((np.abs(a) > STRUCTURAL_ZERO_RTOL * np.abs(a).max()).any(axis=0))
    t_row = np.full(n_rows, -1)
    t_row[a_rows[blocks.rows]] = np.arange(nv)
    t_col = np.empty(nv, dtype=int)
    t_col[blocks.cols] = np.arange(nv)
    rows, cols = t_row[index.entry_row], t_col[index.entry_flat_col]
    used = rows >= 0  # False on the plane-normal rows
    structural = np.zeros(rows.shape, dtype=bool)
    structural[used] = blocks.pattern[rows[used], cols[used]]
    t_src = np.flatnonzero(structural)
    return FootMapIndex(
        blocks=blocks,
        t_src=t_src,
        t_dst=(rows * nv + cols)[t_src],
        roundoff_src=np.flatnonzero(~structural),
        foot_t_rows=t_row[3 * n_loops + np.arange(3)],
    )
