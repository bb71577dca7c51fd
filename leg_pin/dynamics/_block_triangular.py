"""Batched inverses of the leg's small, sparse foot-coordinate maps (private helper of the Pinocchio model).

The foot-coordinate map A = [J_loops; R_leg^T J_foot] of
:class:`~leg_pin.dynamics.pinocchio_model.LegDynamics` is a 15 x 15 matrix per sample whose rows
and columns can be permuted into block lower-triangular form (blocks of size 1, 2, 8, 2, 2: the hip
roll, the planar cylinder loops, the pantograph with the foot). :class:`BlockTriangular` finds that
form once from the sparsity pattern and then inverts N samples block by block.

Why not one batched ``numpy.linalg.solve`` on the stacked (N, 15, 15) systems? The model needs
A^-1 for three foot columns (the map Z), for one acceleration right-hand side and, transposed, for
the loop forces, plus max|A^-1| for the singularity check. Measured side by side on the 2001
foot points (``python -m leg_pin.dynamics._solver_comparison``), the block
inverse with its three products costs about a third of the three dense batched solves plus the
inverse the condition estimate needs, and less than the three solves alone, so the block form is kept.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelFileError


def inverse_small(m: np.ndarray) -> np.ndarray:
    """Inverses of a batch of small square matrices.

    Sizes 1 to 3 use closed forms (adjugate over determinant); larger ones ``numpy.linalg.inv``.

    Args:
        m: Matrices, (N, k, k) [any unit].

    Returns:
        Their inverses, (N, k, k) [inverse unit]; exactly singular samples give inf or nan entries.
    """
    k = m.shape[-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        if k == 1:
            return 1.0 / m
        if k == 2:
            det = m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]
            adj = np.stack([m[:, 1, 1], -m[:, 0, 1], -m[:, 1, 0], m[:, 0, 0]], axis=-1).reshape(m.shape)
            return adj / det[:, None, None]
        if k == 3:
            a, b, c = m[:, 0, 0], m[:, 0, 1], m[:, 0, 2]
            d, e, f = m[:, 1, 0], m[:, 1, 1], m[:, 1, 2]
            g, h, i = m[:, 2, 0], m[:, 2, 1], m[:, 2, 2]
            adj = np.stack(
                [e * i - f * h, c * h - b * i, b * f - c * e]
                + [f * g - d * i, a * i - c * g, c * d - a * f]
                + [d * h - e * g, b * g - a * h, a * e - b * d],
                axis=-1,
            ).reshape(m.shape)
            det = a * adj[:, 0, 0] + b * adj[:, 1, 0] + c * adj[:, 2, 0]
            return adj / det[:, None, None]
    try:
        return np.linalg.inv(m)
    except np.linalg.LinAlgError:  # exactly singular samples: mark them, invert the others
        out = np.full_like(m, np.inf)
        for sample in range(m.shape[0]):
            try:
                out[sample] = np.linalg.inv(m[sample])
            except np.linalg.LinAlgError:
                pass
        return out


def condition_estimate(a: np.ndarray, a_inv: np.ndarray) -> np.ndarray:
    """Condition estimate max|a_ij| max|(a^-1)_ij| of a batch of matrices.

    It lies between cond_inf / n^2 and cond_inf.

    Args:
        a: Matrices, (N, n, n).
        a_inv: Their inverses, (N, n, n).

    Returns:
        The estimates, (N,) [1]; nan where a sample is singular.
    """
    n = a.shape[0]
    with np.errstate(invalid="ignore"):
        return np.abs(a.reshape(n, -1)).max(axis=1) * np.abs(a_inv.reshape(n, -1)).max(axis=1)


class BlockTriangular:
    """Block lower-triangular form of a square sparsity pattern, and batched inversion in that form.

    The permutations come from a maximum matching of rows to columns followed by the strongly
    connected components of the column dependencies (Tarjan), i.e. the Dulmage-Mendelsohn fine
    decomposition.

    Args:
        pattern: (n, n) boolean sparsity pattern, structurally nonsingular.

    Attributes:
        rows: Row permutation: T = A[rows][:, cols] is block lower-triangular.
        cols: Column permutation, see ``rows``.
        blocks: (offset, size) of each diagonal block of T, in solving order.
        pattern: (n, n) pattern of T (the permuted input pattern).
        couplings: Per block, the earlier columns of T its rows involve.

    Raises:
        ModelFileError: The pattern is structurally singular.
    """

    def __init__(self, pattern: np.ndarray) -> None:
        n = pattern.shape[0]
        row_of_col = _maximum_matching(pattern)
        # Column c is solved from row row_of_col[c], which also involves the columns deps[c].
        deps = [np.flatnonzero(pattern[row_of_col[c]]) for c in range(n)]
        blocks = _strong_components(deps)
        self.cols = np.concatenate([np.array(b, dtype=int) for b in blocks])
        self.rows = row_of_col[self.cols]
        sizes = [len(b) for b in blocks]
        offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int)
        self.blocks = [(int(o), int(k)) for o, k in zip(offsets, sizes, strict=True)]
        self.pattern = pattern[self.rows][:, self.cols]
        for o, k in self.blocks:
            if self.pattern[o : o + k, o + k :].any():
                raise AssertionError("block decomposition is not triangular")  # cannot happen (Tarjan order)
        self.couplings = [np.flatnonzero(self.pattern[o : o + k, :o].any(axis=0)) for o, k in self.blocks]

    def inverse(self, t: np.ndarray) -> np.ndarray:
        """Inverses of a batch of permuted matrices with T's pattern, by block forward substitution.

        T^-1 is block lower-triangular too.

        Args:
            t: Matrices, (N, n, n), already permuted (``a[:, rows][:, :, cols]``).

        Returns:
            T^-1, (N, n, n); singular diagonal blocks give inf or nan entries.
        """
        x = np.zeros_like(t)
        eye = np.eye(t.shape[1])
        with np.errstate(invalid="ignore", over="ignore"):
            for (o, k), dep in zip(self.blocks, self.couplings, strict=True):
                d_inv = inverse_small(t[:, o : o + k, o : o + k])
                if dep.size:
                    rhs = eye[o : o + k, : o + k] - t[:, o : o + k, dep] @ x[:, dep, : o + k]
                    x[:, o : o + k, : o + k] = d_inv @ rhs
                else:
                    x[:, o : o + k, o : o + k] = d_inv
        return x


def _maximum_matching(pattern: np.ndarray) -> np.ndarray:
    """Row matched to each column by augmenting paths (Kuhn's algorithm), (n,).

    Raises:
        ModelFileError: No perfect matching: the pattern is structurally singular.
    """
    n = pattern.shape[0]
    row_of_col = np.full(n, -1)

    def augment(r: int, seen: np.ndarray) -> bool:
        for c in np.flatnonzero(pattern[r]):
            if not seen[c]:
                seen[c] = True
                if row_of_col[c] < 0 or augment(int(row_of_col[c]), seen):
                    row_of_col[c] = r
                    return True
        return False

    for r in range(n):
        if not augment(r, np.zeros(n, dtype=bool)):
            raise ModelFileError(f"the foot-coordinate map has a structurally singular pattern (row {r})")
    return row_of_col


def _strong_components(deps: list[np.ndarray]) -> list[list[int]]:
    """Strongly connected components of a dependency graph (Tarjan), each after those it depends on."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    stack: list[int] = []
    blocks: list[list[int]] = []

    def visit(c: int) -> None:
        index[c] = low[c] = len(index)
        stack.append(c)
        for d in deps[c]:
            d = int(d)
            if d not in index:
                visit(d)
                low[c] = min(low[c], low[d])
            elif d in stack:
                low[c] = min(low[c], index[d])
        if low[c] == index[c]:
            block = []
            while True:
                x = stack.pop()
                block.append(x)
                if x == c:
                    break
            blocks.append(sorted(block))

    for c in range(len(deps)):
        if c not in index:
            visit(c)
    return blocks
