"""The pipeline's small dense algebra as straight-line programs over rows of samples (private).

The batched numpy forms of the pipeline (``BlockTriangular.inverse`` of :mod:`._block_triangular`,
the drift terms) run products of N small matrices, whose cost is mostly per matrix (~0.1 µs a
product at this size), and views whose strides cross the samples. A :class:`RowProgram` is the
same algebra written out once, entry by entry, with the structural zeros left out, each scalar
operation run on a contiguous row of all N samples: one numpy call per operation, whatever N,
on few rows (registers are reused once their value is no longer needed).

* :class:`RowInverse`: the foot-coordinate map's inverse (the closed-form diagonal blocks, the
  bordered block through its Schur complement, the couplings; ~700 operations for the leg's
  15 x 15 map) and the foot-velocity map Z. Samples whose bordered block has poorly conditioned
  interior pivots are inverted again by the batched form, which falls back to
  ``numpy.linalg.inv`` for them. The results agree with the batched form to round-off (sums may
  be ordered differently).
* :class:`DriftProgram`: the acceleration level's right-hand side (the tracked points' drift),
  the same operations in the same order as the batched form it replaced: the same numbers.

Measured: docs/results.md#pinocchio-inverse-dynamics-per-sample.
"""

from __future__ import annotations

import numpy as np

from ._block_triangular import (
    CLOSED_FORM_MAX,
    PIVOT_CONDITION_LIMIT,
    BlockTriangular,
    _Bordered,
)
from ._constraint_index import EntryIndex

#: The register of every program that holds the constant 0 (0 holds 1, 1 holds -1).
_ZERO = 2
#: A sparse matrix of the program: (row, column) -> the register holding that entry.
Sparse = dict[tuple[int, int], int]


class _Builder:
    """Emits the operations of a program (SSA: every result in a new register)."""

    def __init__(self) -> None:
        self.ops: list[tuple[np.ufunc, int, int, int]] = []
        self.size = 3  # registers 0, 1 and 2 hold the constants 1, -1 and 0
        self.growth: list[int] = []  # the interior inverses of bordered blocks (pivot check)

    def new(self) -> int:
        self.size += 1
        return self.size - 1

    def op(self, ufunc: np.ufunc, a: int, b: int) -> int:
        out = self.new()
        self.ops.append((ufunc, a, b, out))
        return out

    def neg(self, a: int) -> int:
        return self.op(np.multiply, a, 1)  # x * -1 = -x exactly (signed zeros too)

    def product(self, a: Sparse, b: Sparse) -> Sparse:
        """The product of two sparse matrices, each sum in the order of the inner index."""
        columns_of: dict[int, list[tuple[int, int]]] = {}
        for (j, k), reg in sorted(b.items()):
            columns_of.setdefault(j, []).append((k, reg))
        out: Sparse = {}
        for (i, j), reg_a in sorted(a.items()):
            for k, reg_b in columns_of.get(j, []):
                term = self.op(np.multiply, reg_a, reg_b)
                out[i, k] = term if (i, k) not in out else self.op(np.add, out[i, k], term)
        return out

    def negated(self, a: Sparse) -> Sparse:
        return {ij: self.neg(reg) for ij, reg in a.items()}

    def plus(self, a: Sparse, b: Sparse) -> Sparse:
        out = dict(a)
        for ij, reg in b.items():
            out[ij] = reg if ij not in out else self.op(np.add, out[ij], reg)
        return out

    def minus(self, a: Sparse, b: Sparse) -> Sparse:
        out = dict(a)
        for ij, reg in b.items():
            out[ij] = self.neg(reg) if ij not in out else self.op(np.subtract, out[ij], reg)
        return out

    def closed_form(self, d: Sparse, k: int) -> Sparse:
        """Adjugate over determinant, as ``_closed_form_inverse`` computes it (k = 1 or 2)."""
        if k == 1:
            return {(0, 0): self.op(np.divide, 0, d[0, 0])}
        if k != 2 or (0, 0) not in d or (1, 1) not in d:
            raise NotImplementedError(f"closed form of a {k} x {k} block with this pattern")
        det = self.op(np.multiply, d[0, 0], d[1, 1])
        if (0, 1) in d and (1, 0) in d:
            det = self.op(np.subtract, det, self.op(np.multiply, d[0, 1], d[1, 0]))
        out = {(0, 0): self.op(np.divide, d[1, 1], det), (1, 1): self.op(np.divide, d[0, 0], det)}
        for ij in ((0, 1), (1, 0)):
            if ij in d:
                out[ij] = self.neg(self.op(np.divide, d[ij], det))
        return out


def _block(m: Sparse, rows: range, cols: list[int]) -> Sparse:
    """The entries of m in ``rows`` x ``cols``, renumbered from 0."""
    where = {c: n for n, c in enumerate(cols)}
    return {
        (i - rows.start, where[j]): reg for (i, j), reg in m.items() if i in rows and j in where
    }


def _placed(m: Sparse, row: int, col: int) -> Sparse:
    return {(i + row, j + col): reg for (i, j), reg in m.items()}


def _inverse(b: _Builder, t: Sparse, form: BlockTriangular) -> Sparse:
    """T^-1 of a permuted matrix T with ``form``'s pattern (BlockTriangular.inverse's algebra)."""
    x: Sparse = {}
    for (o, k), bordered in zip(form.blocks, form.bordered, strict=True):
        d = _block(t, range(o, o + k), list(range(o, o + k)))
        if k <= CLOSED_FORM_MAX:
            x.update(_placed(b.closed_form(d, k), o, o))
        elif bordered is not None:
            x.update(_placed(_bordered_inverse(b, d, k, bordered), o, o))
        else:
            raise NotImplementedError(f"a {k} x {k} block without a bordered form")
    for (o, k), dep in zip(form.blocks, form.couplings, strict=True):
        if dep.size:  # X[block, :o] = D^-1 (-T[block, dep] X[dep, :o]); X[dep] is 0 right of o
            deps = dep.tolist()
            x_dep = {(deps.index(i), j): reg for (i, j), reg in x.items() if i in deps and j < o}
            coupled = b.negated(b.product(_block(t, range(o, o + k), deps), x_dep))
            d_inv = _block(x, range(o, o + k), list(range(o, o + k)))
            x.update(_placed(b.product(d_inv, coupled), o, 0))
    return x


def _bordered_inverse(b: _Builder, d: Sparse, k: int, form: _Bordered) -> Sparse:
    """D^-1 through the Schur complement of its interior (_Bordered.inverse's algebra)."""
    m = form.interior_size
    inner, border = list(range(m)), list(range(m, k))
    p_inv = _inverse(b, _block(d, range(0, m), inner), form.interior)
    b.growth.extend(p_inv.values())
    x = b.product(p_inv, _block(d, range(0, m), border))
    y = b.product(_block(d, range(m, k), inner), p_inv)
    schur = b.minus(_block(d, range(m, k), border), b.product(_block(d, range(m, k), inner), x))
    s_inv = b.closed_form(schur, k - m)
    s_inv_y = b.product(s_inv, y)
    out = _placed(b.plus(b.product(x, s_inv_y), p_inv), 0, 0)
    out.update(_placed(b.negated(b.product(x, s_inv)), 0, m))
    out.update(_placed(b.negated(s_inv_y), m, 0))
    out.update(_placed(s_inv, m, m))
    return out


def _allocate(
    ops: list[tuple[np.ufunc, int, int, int]], size: int, keep: list[int]
) -> tuple[list[tuple[np.ufunc, int, int, int]], dict[int, int], int]:
    """Reuse the registers of results no longer needed (fewer rows: the program stays in cache).

    Args:
        ops: The program, one new register per result.
        size: Registers it uses (0, 1, 2: constants; then its inputs and results).
        keep: Registers read after the program (its outputs).

    Returns:
        The program on the reused registers, the old -> new register map, and how many it uses.
    """
    last = {reg: len(ops) for reg in keep}
    for n, (_, a, b, _) in enumerate(ops):
        for reg in (a, b):
            last[reg] = max(last.get(reg, -1), n)
    written = {out for *_, out in ops}
    place = {reg: reg for reg in range(size) if reg not in written}  # constants and inputs
    free: list[int] = []
    top = size - len(written)
    out_ops = []
    for n, (ufunc, a, b, out) in enumerate(ops):
        args = (place[a], place[b])
        for reg in {a, b}:  # inputs read for the last time here: their rows may take the result
            if reg > 2 and last[reg] == n:
                free.append(place[reg])
        if free:
            place[out] = free.pop()
        else:
            place[out], top = top, top + 1
        out_ops.append((ufunc, *args, place[out]))
    return out_ops, place, top


class RowProgram:
    """A straight-line program over rows of N samples: one numpy call per scalar operation.

    Args:
        builder: The program written out (one new register per result).
        inputs: The registers the caller fills, in the order of the rows it hands in.
        outputs: The registers read afterwards, in the order of the rows returned.
    """

    def __init__(self, builder: _Builder, inputs: list[int], outputs: list[int]) -> None:
        """Reuse registers and keep the program (see the class docstring)."""
        self.ops, place, self.registers = _allocate(builder.ops, builder.size, outputs)
        self._inputs = np.array([place[reg] for reg in inputs], dtype=np.intp)
        self._outputs = np.array([place[reg] for reg in outputs], dtype=np.intp)

    def __call__(self, *inputs: np.ndarray) -> np.ndarray:
        """Run the program on N samples.

        Args:
            *inputs: The input rows, in order, in blocks of (rows, N) (views are fine).

        Returns:
            The output rows, (outputs, N).
        """
        regs = np.empty((self.registers, inputs[0].shape[-1]))
        regs[:3] = np.array([1.0, -1.0, 0.0])[:, None]
        start = 0
        for block in inputs:
            regs[self._inputs[start : start + len(block)]] = block
            start += len(block)
        rows = list(regs)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for ufunc, a, b, out in self.ops:
                ufunc(rows[a], rows[b], rows[out])
        return regs[self._outputs]


class RowInverse:
    """T^-1 of N matrices with a :class:`BlockTriangular` pattern, one numpy call per entry step.

    With ``foot_rows`` it also writes out Z = A^-1[:, foot rows] R_leg^T, the foot-velocity map of
    :class:`~leg_pin.dynamics.pinocchio.kinematics.LegKinematics` (:meth:`foot_map`).

    Args:
        form: The block-triangular form of the pattern (its bordered blocks' interiors made of
            1 x 1 and 2 x 2 blocks, the diagonal blocks of at most 2 x 2 or bordered).
        entries: Flat indices (row * n + column) into the permuted n x n matrix T of the entries
            handed to :meth:`__call__`, in that order; T's other entries are zero.
        foot_rows: The rows of T holding the foot rows (x, y, z of the leg frame), (3,).

    Raises:
        NotImplementedError: A block the program does not write out (the caller then keeps the
            batched form).
    """

    def __init__(
        self, form: BlockTriangular, entries: np.ndarray, foot_rows: np.ndarray | None = None
    ) -> None:
        """Write the program out (see the class docstring)."""
        self.form = form
        self.n = form.pattern.shape[0]
        b = _Builder()
        t: Sparse = {}
        self._in_flat = np.asarray(entries, dtype=np.intp)
        for flat in self._in_flat.tolist():
            t[divmod(int(flat), self.n)] = b.new()
        c, s = b.new(), b.new()
        x = _inverse(b, t, form)
        self._out_flat = np.array([i * self.n + j for i, j in x], dtype=np.intp)
        #: The (row, column) of T^-1 of each row :meth:`foot_map` returns.
        self.entries = list(x)
        z = {} if foot_rows is None else _foot_velocity_map(b, x, self.n, foot_rows, c, s)
        self._z_flat = np.array([int(form.cols[i]) * 3 + k for i, k in z], dtype=np.intp)
        #: The (joint column, foot component) of Z of each Z row :meth:`foot_map` returns.
        self.z_entries = [(int(form.cols[i]), k) for i, k in z]
        self._foot_rows = None if foot_rows is None else np.asarray(foot_rows)
        self._counts = (len(b.growth), len(x))
        outputs = [*b.growth, *x.values(), *z.values()]
        self.program = RowProgram(b, [*t.values(), c, s], outputs)

    def __call__(self, values: np.ndarray, scale: np.ndarray) -> np.ndarray:
        """T^-1 of N samples, T's entries given as (N, E) (see :meth:`foot_map`)."""
        ones = np.ones(values.shape[0])
        return self.foot_map(values.T, scale, ones, ones)[0]

    def dense(self, values: np.ndarray) -> np.ndarray:
        """T of N samples, dense, (N, n, n), from its entries as rows (E, N)."""
        t = np.zeros((values.shape[1], self.n * self.n))
        t[:, self._in_flat] = values.T
        return t.reshape(-1, self.n, self.n)

    def foot_map(
        self, values: np.ndarray, scale: np.ndarray, c: np.ndarray, s: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """T^-1, Z and max|T^-1| of N samples.

        Args:
            values: T's entries (in the order given at construction) as rows, (E, N).
            scale: An upper bound of max|T_ij| per sample, (N,) (the pivot check).
            c: cos of the hip roll, (N,).
            s: sin of the hip roll, (N,).

        Returns:
            T^-1 (N, n, n), Z (N, n, 3) (zeros without ``foot_rows``), max|T^-1_ij| (N,), and
            T^-1's and Z's entries as rows (in the order of :attr:`entries`, :attr:`z_entries`);
            singular diagonal blocks give inf or nan entries.
        """
        n_samples = values.shape[1]
        rows = self.program(values, c[None], s[None])
        growth, inverse = self._counts
        x_rows = np.ascontiguousarray(rows[growth : growth + inverse])
        out = np.zeros((n_samples, self.n * self.n))
        out[:, self._out_flat] = x_rows.T
        z = np.zeros((n_samples, self.n * 3))
        z_rows = np.ascontiguousarray(rows[growth + inverse :])
        z[:, self._z_flat] = z_rows.T
        with np.errstate(invalid="ignore"):
            inverse_max = np.abs(x_rows).max(axis=0)
            pivots = np.abs(rows[:growth]).max(axis=0) * scale if growth else None
        x, z = out.reshape(n_samples, self.n, self.n), z.reshape(n_samples, self.n, 3)
        redo = np.zeros(n_samples, dtype=bool)
        if pivots is not None:
            redo = ~(pivots <= PIVOT_CONDITION_LIMIT)
        if redo.any():  # the batched form, which inverts these samples with numpy.linalg.inv
            x[redo] = self.form.inverse(self.dense(values[:, redo]), scale[redo])
            inverse_max[redo] = np.abs(x[redo]).reshape(int(redo.sum()), -1).max(axis=1)
            x_rows[:, redo] = x[redo].reshape(int(redo.sum()), -1)[:, self._out_flat].T
            if self._foot_rows is not None:
                z[redo] = _z_from_inverse(
                    x[redo], self.form.cols, self._foot_rows, c[redo], s[redo]
                )
                z_rows[:, redo] = z[redo].reshape(int(redo.sum()), -1)[:, self._z_flat].T
        return x, z, inverse_max, x_rows, z_rows


def _foot_velocity_map(
    b: _Builder, x: Sparse, n: int, foot_rows: np.ndarray, c: int, s: int
) -> Sparse:
    """Z[i] = X[i, foot rows] R_leg^T, R_leg^T = [[1, 0, 0], [0, c, s], [0, -s, c]].

    Returns:
        (row i of X, component k) -> the register of Z's entry.
    """
    f0, f1, f2 = (int(r) for r in foot_rows)
    z: Sparse = {}
    for i in range(n):
        x0, x1, x2 = x.get((i, f0)), x.get((i, f1)), x.get((i, f2))
        if x0 is not None:
            z[i, 0] = x0
        if x1 is None and x2 is None:
            continue
        terms1 = [] if x1 is None else [b.op(np.multiply, x1, c)]
        terms2 = [] if x1 is None else [b.op(np.multiply, x1, s)]
        if x2 is not None:
            terms1.append(b.neg(b.op(np.multiply, x2, s)))
            terms2.append(b.op(np.multiply, x2, c))
        z[i, 1] = terms1[0] if len(terms1) == 1 else b.op(np.add, *terms1)
        z[i, 2] = terms2[0] if len(terms2) == 1 else b.op(np.add, *terms2)
    return z


def _z_from_inverse(
    x: np.ndarray, cols: np.ndarray, foot_rows: np.ndarray, c: np.ndarray, s: np.ndarray
) -> np.ndarray:
    """Z of samples whose inverse was computed densely, (k, n, 3)."""
    rot_t = np.zeros((x.shape[0], 3, 3))
    rot_t[:, 0, 0] = 1.0
    rot_t[:, 1, 1], rot_t[:, 1, 2], rot_t[:, 2, 1], rot_t[:, 2, 2] = c, s, -s, c
    z = np.empty((x.shape[0], x.shape[1], 3))
    z[:, cols] = x[:, :, foot_rows]
    return z @ rot_t


def _cross(b: _Builder, u: list[int], w: list[int]) -> list[int]:
    """U x w as ``_batch.cross`` computes it: (u x w)_k = u_i w_j - u_j w_i."""
    out = []
    for i, j in ((1, 2), (2, 0), (0, 1)):
        out.append(b.op(np.subtract, b.op(np.multiply, u[i], w[j]), b.op(np.multiply, u[j], w[i])))
    return out


def _plus(b: _Builder, u: list[int], w: list[int]) -> list[int]:
    return [b.op(np.add, x, y) for x, y in zip(u, w, strict=True)]


def _minus(b: _Builder, u: list[int], w: list[int]) -> list[int]:
    return [b.op(np.subtract, x, y) for x, y in zip(u, w, strict=True)]


def _to_leg_axes(b: _Builder, x: list[int], c: int, s: int) -> list[int]:
    """R_x(phi)^T x as ``_batch.to_leg_axes`` computes it."""
    y = b.op(np.add, b.op(np.multiply, c, x[1]), b.op(np.multiply, s, x[2]))
    z = b.op(np.subtract, b.op(np.multiply, c, x[2]), b.op(np.multiply, s, x[1]))
    return [x[0], y, z]


class DriftProgram:
    """The right-hand side of the acceleration solve of N samples, as a :class:`RowProgram`.

    For the kept loop rows and the foot rows of A qddot = rhs: -R_leg^T (gamma_1 - gamma_2) of each
    loop and R_leg^T (a - gamma_foot), gamma the tracked points' drift (their acceleration at
    qddot = 0) computed from the world-frame joint Jacobians J and qdot like
    :meth:`~leg_pin.dynamics.pinocchio.kinematics.LegKinematics.jacobian_time_variation`: the
    bodies' velocities V and drifts as sums over their supporting columns of J_k qdot_k and of
    V_parent(k) x (J_k qdot_k), then a + al x P + w x (v + w x P) at each point P. The same
    operations in the same order as the batched numpy form it replaced, so the same numbers.

    Args:
        index: The entry bookkeeping of the model (its tree and tracked frames).
        kept_rows: The loop rows kept in A, (2 L,).
    """

    def __init__(self, index: EntryIndex, kept_rows: np.ndarray) -> None:
        """Write the program out (see the class docstring)."""
        b = _Builder()
        zero = 2
        nv, n_frames, n_loops = index.nv, len(index.frame_joints), index.n_loops
        jac = [[b.new() for _ in range(nv)] for _ in range(6)]
        qdot = [b.new() for _ in range(nv)]
        pts = [[b.new() for _ in range(n_frames)] for _ in range(3)]
        c, s = b.new(), b.new()
        acc = [b.new() for _ in range(3)]
        u = [[b.op(np.multiply, jac[r][k], qdot[k]) for r in range(6)] for k in range(nv)]
        vel, drift = {0: [zero] * 6}, {0: [zero] * 6}
        for j, parent, idx_v, nv_j in index.tree:
            if nv_j != 1:
                raise NotImplementedError(f"joint {j} has {nv_j} velocities")
            vel[j] = [b.op(np.add, vel[parent][r], u[idx_v][r]) for r in range(6)]
        for j, parent, idx_v, _ in index.tree:
            vp, uk = vel[parent], u[idx_v]
            lin = [
                b.op(np.add, x, y)
                for x, y in zip(_cross(b, vp[3:], uk[:3]), _cross(b, vp[:3], uk[3:]), strict=True)
            ]
            bias = lin + _cross(b, vp[3:], uk[3:])
            drift[j] = [b.op(np.add, drift[parent][r], bias[r]) for r in range(6)]
        gamma = []
        for f, joint in enumerate(index.frame_joints.tolist()):
            v, al, point = vel[joint], drift[joint], [pts[r][f] for r in range(3)]
            v_pt = _plus(b, v[:3], _cross(b, v[3:], point))
            g = _plus(b, al[:3], _cross(b, al[3:], point))
            gamma.append(_plus(b, g, _cross(b, v[3:], v_pt)))
        loops = []
        for k in range(n_loops):
            rel = _minus(b, gamma[k], gamma[n_loops + k])
            loops += [b.neg(x) for x in _to_leg_axes(b, rel, c, s)]
        foot = _minus(b, acc, gamma[-1])
        outputs = [loops[r] for r in np.asarray(kept_rows).tolist()] + _to_leg_axes(b, foot, c, s)
        self.n_inputs = b.size - 3 - len(b.ops)  # registers 3, 4, ...: the inputs, in order
        self.program = RowProgram(b, list(range(3, 3 + self.n_inputs)), outputs)

    def __call__(
        self,
        jw: np.ndarray,
        qdot: np.ndarray,
        pts: np.ndarray,
        c: np.ndarray,
        s: np.ndarray,
        a: np.ndarray,
    ) -> np.ndarray:
        """The right-hand side [-R^T (gamma_1 - gamma_2) (kept rows); R^T (a - gamma_foot)].

        Args:
            jw: World-frame joint Jacobians as rows, (6, nv, N).
            qdot: Joint velocities, (N, nv).
            pts: Tracked points, (3, N, F) [m].
            c: cos of the hip roll, (N,).
            s: sin of the hip roll, (N,).
            a: Foot accelerations, hip axes, (N, 3) [m/s^2].

        Returns:
            The right-hand side, (N, 2 L + 3).
        """
        return self.program(
            jw.reshape(-1, jw.shape[-1]),
            qdot.T,
            pts.transpose(0, 2, 1).reshape(-1, pts.shape[1]),
            c[None],
            s[None],
            a.T,
        ).T


def _inverse_3x3(b: _Builder, m: list[list[int]]) -> list[list[int]]:
    """Adjugate over determinant of a 3 x 3 block, as ``_closed_form_inverse`` computes it."""
    (a, b_, c), (d, e, f), (g, h, i) = m

    def minor(p: int, q: int, r: int, t: int) -> int:  # p q - r t
        return b.op(np.subtract, b.op(np.multiply, p, q), b.op(np.multiply, r, t))

    adj = [
        [minor(e, i, f, h), minor(c, h, b_, i), minor(b_, f, c, e)],
        [minor(f, g, d, i), minor(a, i, c, g), minor(c, d, a, f)],
        [minor(d, h, e, g), minor(b_, g, a, h), minor(a, e, b_, d)],
    ]
    det = b.op(
        np.add,
        b.op(np.add, b.op(np.multiply, a, adj[0][0]), b.op(np.multiply, b_, adj[1][0])),
        b.op(np.multiply, c, adj[2][0]),
    )
    return [[b.op(np.divide, x, det) for x in row] for row in adj]


def _dot(b: _Builder, pairs: list[tuple[int, int]]) -> int:
    """sum_k x_k y_k in the order given, structural zeros (the constant 0) left out."""
    pairs = [(x, y) for x, y in pairs if _ZERO not in (x, y)]
    if not pairs:
        return _ZERO
    total = b.op(np.multiply, *pairs[0])
    for x, y in pairs[1:]:
        total = b.op(np.add, total, b.op(np.multiply, x, y))
    return total


class ForceProgram:
    """Cylinder forces, loop forces and the residual of N samples from rnea, as a RowProgram.

    With b = rnea(q, qdot, qddot) - J_foot^T f_ground: tau = GV^-T Z^T b (GV = S Z, its inverse in
    closed form as ``actuation.actuation_forces`` does), the loop forces of the kept rows
    y = A^-T (b - S^T tau) and the residual S^T tau + J_c^T lam - b
    (:meth:`~leg_pin.dynamics.pinocchio.LegDynamics.inverse_dynamics`).

    Args:
        nv: Joint velocities.
        actuated: Velocity indices of the cylinder coordinates, (3,).
        form: The block-triangular form of A (its row and column permutations).
        inverse_entries: The (row, column) of T^-1 of each T^-1 row handed in
            (:attr:`RowInverse.entries`).
        z_entries: The (joint column, component) of Z of each Z row handed in
            (:attr:`RowInverse.z_entries`); Z's other entries are zero.
        foot_entries: The (row, joint column) of J_foot of each J_foot row handed in; its other
            entries are zero.
        kept_rows: The loop rows kept in A, (2 L,).
        loop_rows: Row among the 3 L loop rows of each loop-Jacobian entry handed in, (E_c,).
        loop_cols: Its joint column, (E_c,).
    """

    def __init__(
        self,
        nv: int,
        actuated: np.ndarray,
        form: BlockTriangular,
        inverse_entries: list[tuple[int, int]],
        z_entries: list[tuple[int, int]],
        foot_entries: list[tuple[int, int]],
        kept_rows: np.ndarray,
        loop_rows: np.ndarray,
        loop_cols: np.ndarray,
    ) -> None:
        """Write the program out (see the class docstring)."""
        b = _Builder()
        b0, f = [b.new() for _ in range(nv)], [b.new() for _ in range(3)]
        jf = [[_ZERO] * nv for _ in range(3)]
        z = [[_ZERO] * 3 for _ in range(nv)]
        inputs = [*b0, *f]
        for r, col in foot_entries:
            jf[r][col] = b.new()
            inputs.append(jf[r][col])
        for j, k in z_entries:
            z[j][k] = b.new()
            inputs.append(z[j][k])
        x = {ij: b.new() for ij in inverse_entries}
        loops = [b.new() for _ in range(len(loop_rows))]
        inputs += [*x.values(), *loops]
        force = [
            b.op(np.subtract, b0[j], _dot(b, [(f[r], jf[r][j]) for r in range(3)]))
            for j in range(nv)
        ]
        w = [_dot(b, [(force[j], z[j][k]) for j in range(nv)]) for k in range(3)]
        idx = [int(j) for j in actuated]
        gv = [z[j] for j in idx]
        gv_inv = _inverse_3x3(b, gv)
        tau = [_dot(b, [(w[k], gv_inv[k][m]) for k in range(3)]) for m in range(3)]
        rhs = list(force)
        for m, j in enumerate(idx):
            rhs[j] = b.op(np.subtract, force[j], tau[m])
        rows, cols = form.rows.tolist(), form.cols.tolist()
        position = {a_row: jj for jj, a_row in enumerate(rows)}  # A row -> column of T^-1
        lam = {}
        for a_row in range(len(kept_rows)):
            jj = position[a_row]
            lam[int(kept_rows[a_row])] = _dot(
                b, [(rhs[cols[i]], reg) for (i, j), reg in sorted(x.items()) if j == jj]
            )
        residual = [b.neg(force[j]) for j in range(nv)]
        for m, j in enumerate(idx):
            residual[j] = b.op(np.subtract, tau[m], force[j])
        for j in range(nv):
            terms = [
                (loops[e], lam[int(r)])
                for e, (r, c) in enumerate(zip(loop_rows, loop_cols, strict=True))
                if c == j and int(r) in lam
            ]
            if terms:
                residual[j] = b.op(np.add, residual[j], _dot(b, terms))
        self.n_loop_rows = 3 * (len(kept_rows) // 2)
        self.kept_rows = np.asarray(kept_rows)
        outputs = [*tau, *(r for row in gv for r in row), *(r for row in gv_inv for r in row)]
        self.program = RowProgram(
            b, inputs, [*outputs, *(lam[int(r)] for r in kept_rows), *residual]
        )
        self.nv = nv

    def __call__(
        self,
        rnea: np.ndarray,
        f: np.ndarray,
        foot_rows: np.ndarray,
        z_rows: np.ndarray,
        inverse_rows: np.ndarray,
        loop_entries: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """tau, the condition estimate of GV, lam and the residual of N samples.

        Args:
            rnea: rnea(q, qdot, qddot), (N, nv) [N or N m].
            f: Ground forces on the foot, (N, 3) [N].
            foot_rows: J_foot's entries (hip axes) as rows, in the order of ``foot_entries``.
            z_rows: Z's entries as rows, in the order of ``z_entries``.
            inverse_rows: T^-1's entries as rows, in the order of ``inverse_entries``.
            loop_entries: The loop Jacobian's entries, (N, E_c).

        Returns:
            tau (N, 3) [N], max|GV| max|GV^-1| (N,), lam (N, 3 L) [N] and the residual (N, nv).
        """
        n = rnea.shape[0]
        rows = self.program(rnea.T, f.T, foot_rows, z_rows, inverse_rows, loop_entries.T)
        with np.errstate(invalid="ignore"):
            cond = np.abs(rows[3:12]).max(axis=0) * np.abs(rows[12:21]).max(axis=0)
        lam = np.zeros((n, self.n_loop_rows))
        lam[:, self.kept_rows] = rows[21 : 21 + len(self.kept_rows)].T
        return rows[:3].T, cond, lam, rows[21 + len(self.kept_rows) :].T


class EntryProgram:
    """The non-zero entries of the loop and foot point Jacobians of N samples, as a RowProgram.

    Entry e is sign_e (J_lin + J_ang x P) of joint column ``entry_col[e]`` at tracked point
    ``entry_point[e]``, in hip axes and rotated into leg-frame axes, as ``_entry_values`` of
    :class:`~leg_pin.dynamics.pinocchio.kinematics.LegKinematics` computes it (the same numbers).

    Args:
        index: The entry bookkeeping of the model.
        hip_entries: Flat entries (r * E + e) wanted in hip axes too (the foot's).
    """

    def __init__(self, index: EntryIndex, hip_entries: np.ndarray) -> None:
        """Write the program out (see the class docstring)."""
        b = _Builder()
        nv, n_frames = index.nv, len(index.frame_joints)
        jac = [[b.new() for _ in range(nv)] for _ in range(6)]
        pts = [[b.new() for _ in range(n_frames)] for _ in range(3)]
        c, s = b.new(), b.new()
        inputs = [*(r for row in jac for r in row), *(r for row in pts for r in row), c, s]
        hip: list[list[int]] = [[], [], []]
        for col, point, sign in zip(
            index.entry_col.tolist(),
            index.entry_point.tolist(),
            index.entry_sign.tolist(),
            strict=True,
        ):
            ang, at = [jac[3 + r][col] for r in range(3)], [pts[r][point] for r in range(3)]
            values = _plus(b, _cross(b, ang, at), [jac[r][col] for r in range(3)])
            if sign != 1.0:  # numpy multiplies by the sign: x * 1 = x, x * -1 = -x exactly
                values = [b.op(np.multiply, x, _constant(sign)) for x in values]
            for r in range(3):
                hip[r].append(values[r])
        rotated = [_to_leg_axes(b, list(x), c, s) for x in zip(*hip, strict=True)]
        leg = [[entry[r] for entry in rotated] for r in range(3)]
        flat_hip = [reg for row in hip for reg in row]
        outputs = [reg for row in leg for reg in row]
        outputs += [flat_hip[e] for e in np.asarray(hip_entries).tolist()]
        self.n_entries = len(flat_hip)
        self.program = RowProgram(b, inputs, outputs)

    def __call__(
        self, jac: np.ndarray, pts: np.ndarray, c: np.ndarray, s: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The entries of N samples.

        Args:
            jac: World-frame joint Jacobians as rows, (6, nv, N).
            pts: Tracked points, (3, N, F) [m].
            c: cos of the hip roll, (N,).
            s: sin of the hip roll, (N,).

        Returns:
            The entries in leg-frame axes as rows (3E, N), index r * E + e, and the
            ``hip_entries`` in hip axes as rows [m or 1].
        """
        rows = self.program(
            jac.reshape(-1, jac.shape[-1]),
            pts.transpose(0, 2, 1).reshape(-1, pts.shape[1]),
            c[None],
            s[None],
        )
        return rows[: self.n_entries], rows[self.n_entries :]


def _constant(value: float) -> int:
    """The register of a constant of every program (0: 1, 1: -1, 2: 0)."""
    return {1.0: 0, -1.0: 1, 0.0: 2}[float(value)]
