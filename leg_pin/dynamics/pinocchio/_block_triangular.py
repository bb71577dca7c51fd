"""Batched inverses of the leg's small, sparse foot-coordinate maps.

A private helper of the Pinocchio model.

The foot-coordinate map A = [J_loops; R_leg^T J_foot] of
:class:`~leg_pin.dynamics.pinocchio.LegDynamics` is a 15 x 15 matrix per sample whose rows
and columns can be permuted into block lower-triangular form (blocks of size 1, 2, 8, 2, 2: the hip
roll, the planar cylinder loops, the pantograph with the foot). :class:`BlockTriangular` finds that
form once from the sparsity pattern and then inverts N samples block by block.

The 8 x 8 pantograph block is sparse too: two columns (the joints every pantograph loop involves)
and two rows border a 6 x 6 interior that is itself block-triangular with three 2 x 2 blocks (the
rhombi). :class:`_Bordered` finds such a border once and inverts the block through its Schur
complement, with 2 x 2 closed forms only; a sample whose interior pivots are poorly conditioned is
inverted again with ``numpy.linalg.inv``.

The model needs A^-1 for three foot columns (the map Z), for one acceleration right-hand side and,
transposed, for the loop forces, plus max|A^-1| for the singularity check; the block form does that
for less than one batched dense ``numpy.linalg.solve``.
Measured: docs/results.md#the-block-inverse-of-the-foot-coordinate-map.
"""

from __future__ import annotations

import itertools

import numpy as np

from ...errors import ModelFileError

#: Largest diagonal block inverted by a closed form (adjugate over determinant).
CLOSED_FORM_MAX = 3
#: Largest border tried around a diagonal block too large for a closed form.
MAX_BORDER = 3
#: Pivot condition estimate max|D| max|P^-1| of a bordered inverse above which the sample is
#: inverted again with numpy.linalg.inv, since the Schur complement can lose up to about log10 of it
#: in digits. Over the workspace the pantograph's interior pivots give at most ~7.
PIVOT_CONDITION_LIMIT = 1e3


def inverse_small(m: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Inverses of a batch of small square matrices.

    Sizes 1 to 3 use closed forms (adjugate over determinant); larger ones ``numpy.linalg.inv``.

    Args:
        m: Matrices, (..., k, k) [any unit] (any leading batch dimensions).
        out: Array to write into, of m's shape or a view of it (``None``: a new one).

    Returns:
        Their inverses, (..., k, k) [inverse unit]; exactly singular samples give inf or nan
        entries.
    """
    if m.shape[-1] > CLOSED_FORM_MAX:
        if out is None:
            return _dense_inverse(m)
        out[...] = _dense_inverse(m)
        return out
    with np.errstate(divide="ignore", invalid="ignore"):
        return _closed_form_inverse(m, out)


def _closed_form_inverse(m: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Adjugate over determinant of a batch (..., k, k), k <= 3.

    Floating-point warnings are not silenced.
    """
    k = m.shape[-1]
    if out is None:
        out = np.empty(m.shape)
    if k == 1:
        return np.divide(1.0, m, out=out)
    if k == 2:
        det = m[..., 0, 0] * m[..., 1, 1]
        det -= m[..., 0, 1] * m[..., 1, 0]
        np.divide(m[..., 1, 1], det, out=out[..., 0, 0])
        np.divide(m[..., 0, 1], det, out=out[..., 0, 1])
        np.divide(m[..., 1, 0], det, out=out[..., 1, 0])
        np.divide(m[..., 0, 0], det, out=out[..., 1, 1])
        np.negative(out[..., 0, 1], out=out[..., 0, 1])  # (-b) / det = -(b / det) exactly
        np.negative(out[..., 1, 0], out=out[..., 1, 0])
        return out
    a, b, c = m[..., 0, 0], m[..., 0, 1], m[..., 0, 2]
    d, e, f = m[..., 1, 0], m[..., 1, 1], m[..., 1, 2]
    g, h, i = m[..., 2, 0], m[..., 2, 1], m[..., 2, 2]
    adj = np.stack(
        [e * i - f * h, c * h - b * i, b * f - c * e]
        + [f * g - d * i, a * i - c * g, c * d - a * f]
        + [d * h - e * g, b * g - a * h, a * e - b * d],
        axis=-1,
    ).reshape(m.shape)
    det = a * adj[..., 0, 0] + b * adj[..., 1, 0] + c * adj[..., 2, 0]
    return np.divide(adj, det[..., None, None], out=out)


def _dense_inverse(m: np.ndarray) -> np.ndarray:
    """``numpy.linalg.inv`` of a batch (N, k, k); exactly singular samples give inf entries."""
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
    with np.errstate(invalid="ignore"):
        return matrix_abs_max(a) * matrix_abs_max(a_inv)


def matrix_abs_max(x: np.ndarray) -> np.ndarray:
    """Largest |x_ij| of each matrix of a batch: one |x| temporary and one reduction per sample.

    Args:
        x: Matrices, (N, a, b) (or rows, (N, a)).

    Returns:
        The maxima, (N,); nan where a matrix holds a nan.
    """
    return np.abs(x).reshape(x.shape[0], -1).max(axis=1)


class BlockTriangular:
    """Block lower-triangular form of a square sparsity pattern, and batched inversion in that form.

    The permutations come from a maximum matching of rows to columns followed by the strongly
    connected components of the column dependencies (Tarjan), i.e. the Dulmage-Mendelsohn fine
    decomposition. Diagonal blocks larger than :data:`CLOSED_FORM_MAX` are inverted through a
    small border when their pattern has one (:class:`_Bordered`; the rows and columns of such a
    block are then ordered interior first, border last), else with ``numpy.linalg.inv``.

    Args:
        pattern: (n, n) boolean sparsity pattern, structurally nonsingular.
        border: Look for bordered forms of the large diagonal blocks (``False``: closed forms and
            ``numpy.linalg.inv`` only).

    Attributes:
        rows: Row permutation: T = A[rows][:, cols] is block lower-triangular.
        cols: Column permutation, see ``rows``.
        blocks: (offset, size) of each diagonal block of T, in solving order.
        pattern: (n, n) pattern of T (the permuted input pattern).
        couplings: Per block, the earlier columns of T its rows involve.
        bordered: Per block, its :class:`_Bordered` form, or ``None`` (closed form or dense
            inverse).

    Raises:
        ModelFileError: The pattern is structurally singular.
    """

    def __init__(self, pattern: np.ndarray, *, border: bool = True) -> None:
        """Find the form (see the class docstring)."""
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
        self.bordered: list[_Bordered | None] = []
        for o, k in self.blocks:
            found = (
                _Bordered.find(pattern[self.rows[o : o + k]][:, self.cols[o : o + k]])
                if border
                else None
            )
            if (
                found is not None
            ):  # order the block's rows and columns as the border form wants them
                self.rows[o : o + k] = self.rows[o : o + k][found.row_order]
                self.cols[o : o + k] = self.cols[o : o + k][found.col_order]
            self.bordered.append(found)
        self.pattern = pattern[self.rows][:, self.cols]
        for o, k in self.blocks:
            if self.pattern[o : o + k, o + k :].any():
                raise AssertionError(
                    "block decomposition is not triangular"
                )  # cannot happen (Tarjan order)
        self.couplings = [
            np.flatnonzero(self.pattern[o : o + k, :o].any(axis=0)) for o, k in self.blocks
        ]
        # The small diagonal blocks of each size are inverted together: gather indices (rows
        # (blocks, k, 1), cols (blocks, 1, k)) that broadcast to the (blocks, k, k) diagonal blocks.
        self._small: list[tuple[np.ndarray, np.ndarray]] = []
        for size in range(1, CLOSED_FORM_MAX + 1):
            offsets_k = np.array([o for o, k in self.blocks if k == size], dtype=int)
            if offsets_k.size:
                local = np.arange(size)
                self._small.append(
                    (offsets_k[:, None, None] + local[:, None], offsets_k[:, None, None] + local)
                )

    def inverse(self, t: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
        """Inverses of a batch of permuted matrices with T's pattern, by block forward substitution.

        T^-1 is block lower-triangular too: block row i is D_i^-1 on the diagonal and
        -D_i^-1 T_i,dep X_dep to its left (X_dep: the earlier block rows it couples to).

        Args:
            t: Matrices, (N, n, n), already permuted (``a[:, rows][:, :, cols]``).
            scale: An upper bound of max|t_ij| per sample, (N,), for the pivot checks of the
                bordered blocks (``None``: computed).

        Returns:
            T^-1, (N, n, n); singular diagonal blocks give inf or nan entries.
        """
        x = np.zeros(t.shape)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for rows, cols in self._small:  # the diagonal blocks of one size in one pass
                x[:, rows, cols] = _closed_form_inverse(t[:, rows, cols])
            for (o, k), bordered in zip(self.blocks, self.bordered, strict=True):
                if k > CLOSED_FORM_MAX:
                    d = t[:, o : o + k, o : o + k]
                    if bordered is None:
                        x[:, o : o + k, o : o + k] = _dense_inverse(d)
                    else:
                        bordered.inverse(
                            d,
                            matrix_abs_max(d) if scale is None else scale,
                            out=x[:, o : o + k, o : o + k],
                        )
            for (o, k), dep in zip(self.blocks, self.couplings, strict=True):
                if dep.size:  # the rows dep of X vanish right of column o (earlier blocks)
                    d_inv = x[:, o : o + k, o : o + k]
                    coupled = t[:, o : o + k, dep] @ x[:, dep, :o]
                    np.negative(coupled, out=coupled)
                    np.matmul(d_inv, coupled, out=x[:, o : o + k, :o])
        return x


class _Bordered:
    """Inverse of a sparse square block through a small border around a block-triangular interior.

    The block's rows and columns are split into an interior and a border of s rows and s columns
    such that the interior P is block lower-triangular with diagonal blocks of at most
    :data:`CLOSED_FORM_MAX` (closed-form inverses). Ordered interior first, D = [[P, Q], [R, W]]
    and, with X = P^-1 Q, Y = R P^-1 and the Schur complement S = W - R X (s x s, closed form),

        D^-1 = [[P^-1 + X S^-1 Y, -X S^-1], [-S^-1 Y, S^-1]].

    This uses P's blocks as pivots without row exchanges: a sample whose pivots are poorly
    conditioned (max|D| max|P^-1| > :data:`PIVOT_CONDITION_LIMIT`, max|D| or a bound of it given by
    the caller) is inverted again with ``numpy.linalg.inv`` (partial pivoting), so the result is
    accurate wherever D is regular.

    Args:
        interior: Block-triangular form of the interior, in the order of
            ``row_order``/``col_order``.
        row_order: The block's rows in the order [interior (permuted by ``interior.rows``), border].
        col_order: The block's columns in the order [interior (permuted by ``interior.cols``),
            border].
    """

    def __init__(
        self, interior: BlockTriangular, row_order: np.ndarray, col_order: np.ndarray
    ) -> None:
        """Store the form (see the class docstring)."""
        self.interior = interior
        self.row_order = row_order
        self.col_order = col_order
        self.interior_size = len(interior.rows)

    @classmethod
    def find(cls, pattern: np.ndarray) -> _Bordered | None:
        """The bordered form of a block's pattern with the smallest border, or ``None``.

        The border columns are the densest ones; every choice of as many border rows is tried, and
        the smallest border (1 to :data:`MAX_BORDER`) whose interior is structurally regular and
        splits into blocks of at most :data:`CLOSED_FORM_MAX` wins (then the smallest largest
        interior block, then the first found).

        Args:
            pattern: (k, k) boolean pattern of a strongly connected diagonal block.

        Returns:
            The :class:`_Bordered` form (orders relative to ``pattern``), or ``None`` if the block
            is small enough for a closed form or no border of at most :data:`MAX_BORDER` works.
        """
        k = pattern.shape[0]
        if k <= CLOSED_FORM_MAX:
            return None
        everything = np.arange(k)
        by_density = np.argsort(-pattern.sum(axis=0), kind="stable")
        for size in range(1, min(MAX_BORDER, k - 1) + 1):
            cols_s = np.sort(by_density[:size])
            cols_n = np.setdiff1d(everything, cols_s)
            best: tuple[int, np.ndarray, np.ndarray, BlockTriangular] | None = None
            for rows in itertools.combinations(range(k), size):
                rows_s = np.array(rows)
                rows_n = np.setdiff1d(everything, rows_s)
                try:
                    interior = BlockTriangular(pattern[rows_n][:, cols_n], border=False)
                except ModelFileError:  # structurally singular interior
                    continue
                largest = max(b for _, b in interior.blocks)
                if largest <= CLOSED_FORM_MAX and (best is None or largest < best[0]):
                    best = (largest, rows_s, rows_n, interior)
            if best is not None:
                _, rows_s, rows_n, interior = best
                row_order = np.concatenate([rows_n[interior.rows], rows_s])
                col_order = np.concatenate([cols_n[interior.cols], cols_s])
                return cls(interior, row_order, col_order)
        return None

    def inverse(
        self, d: np.ndarray, scale: np.ndarray, out: np.ndarray | None = None
    ) -> np.ndarray:
        """Inverses of a batch of blocks, rows and columns in ``row_order`` and ``col_order``.

        Args:
            d: Blocks, (N, k, k) [any unit], already ordered.
            scale: max|d_ij| per sample or an upper bound of it, (N,) [unit of d].
            out: Array to write into, (N, k, k) or a view of that shape (``None``: a new one).

        Returns:
            D^-1, (N, k, k) [inverse unit]; exactly singular samples give inf or nan entries.
        """
        m = self.interior_size
        if out is None:
            out = np.empty(d.shape)
        dc = np.ascontiguousarray(d)
        q, r, w = dc[:, :m, m:], dc[:, m:, :m], dc[:, m:, m:]
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            p_inv = self.interior.inverse(dc[:, :m, :m])
            x = p_inv @ q
            y = r @ p_inv
            schur = r @ x
            np.subtract(w, schur, out=schur)
            s_inv = _closed_form_inverse(
                schur, out=out[:, m:, m:]
            )  # border size <= MAX_BORDER = CLOSED_FORM_MAX
            np.matmul(s_inv, y, out=out[:, m:, :m])  # S^-1 Y
            np.matmul(x, out[:, m:, :m], out=out[:, :m, :m])
            out[:, :m, :m] += p_inv
            np.matmul(x, s_inv, out=out[:, :m, m:])
            np.negative(out[:, :m, m:], out=out[:, :m, m:])
            np.negative(out[:, m:, :m], out=out[:, m:, :m])
            growth = matrix_abs_max(p_inv) * scale
        redo = ~(growth <= PIVOT_CONDITION_LIMIT)
        if redo.any():
            out[redo] = _dense_inverse(d[redo])
        return out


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
            raise ModelFileError(
                f"the foot-coordinate map has a structurally singular pattern (row {r})"
            )
    return row_of_col


def _strong_components(deps: list[np.ndarray]) -> list[list[int]]:
    """Strongly connected components of a dependency graph (Tarjan).

    Each comes after those it depends on.
    """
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
