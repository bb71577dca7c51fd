"""Side-by-side timing of both ways to solve the foot-coordinate systems A of the Pinocchio model.

Run ``python -m leg_pin.dynamics.pinocchio._solver_comparison [--samples N] [--repeats R]``. Both
ways get the same (N, 15, 15) systems, at N feet on a closed path like the validation gait's (a
lateral step of 0.10 m and a lift of 0.10 m around the nominal foot point), and produce what
:class:`~leg_pin.dynamics.pinocchio.LegDynamics` needs per sample: Z's three columns A^-1[:, foot
rows], one solve A^-1 r (the joint accelerations), one transposed solve A^-T r (the
loop forces) and the singularity estimate max|A| max|A^-1|:

* ``block``: :class:`~leg_pin.dynamics.pinocchio._block_triangular.BlockTriangular` inverse (block
  forward substitution; the model's choice), then three batched products;
* ``dense_solve``: three batched ``numpy.linalg.solve`` calls on the stacked systems (3, 1 and 1
  right-hand sides) and ``numpy.linalg.inv`` for the estimate (which needs A^-1 anyway); the three
  solves are also timed alone, as a lower bound for any dense variant.

The two answers are compared, and each timing is the best of several interleaved repeats
(wall clock, so a loaded machine inflates both alike).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from .leg_dynamics import LegDynamics


def compare(samples: int = 2001, repeats: int = 15) -> dict[str, float]:
    """Time both solvers on the same systems.

    Args:
        samples: Foot points on the path [1].
        repeats: Interleaved repeats; the best of each is kept [1].

    Returns:
        ``block_ms``, ``dense_solve_ms`` (per call of all N samples) [ms], their ratio and the
        largest relative difference of the answers [1].
    """
    dyn = LegDynamics()
    s = np.linspace(0.0, 1.0, samples)
    h = dyn.params.nominal_height
    feet = np.stack(
        [np.zeros(samples), 0.05 * np.sin(2 * np.pi * s), -h + 0.05 * (1 - np.cos(2 * np.pi * s))],
        axis=1,
    )
    fm = dyn._foot_map(feet)
    blocks, foot_rows = dyn._foot_index.blocks, dyn._foot_index.foot_t_rows
    t = fm.t
    rng = np.random.default_rng(0)
    r1, r2 = rng.normal(size=(samples, 15)), rng.normal(size=(samples, 15))
    eye_foot = np.zeros((samples, 15, 3))
    eye_foot[:, foot_rows, np.arange(3)] = 1.0
    scale = np.abs(t.reshape(samples, -1)).max(axis=1)

    def block() -> tuple[np.ndarray, ...]:
        t_inv = blocks.inverse(t)
        cond = scale * np.abs(t_inv.reshape(samples, -1)).max(axis=1)
        return (
            t_inv[:, :, foot_rows],
            (t_inv @ r1[:, :, None])[:, :, 0],
            (r2[:, None, :] @ t_inv)[:, 0],
            cond,
        )

    def dense_solve() -> tuple[np.ndarray, ...]:
        z = np.linalg.solve(t, eye_foot)
        x = np.linalg.solve(t, r1[:, :, None])[:, :, 0]
        y = np.linalg.solve(np.swapaxes(t, 1, 2), r2[:, :, None])[:, :, 0]
        cond = scale * np.abs(np.linalg.inv(t).reshape(samples, -1)).max(axis=1)
        return z, x, y, cond

    def dense_solve_only() -> tuple[
        np.ndarray, ...
    ]:  # the three solves alone, no singularity estimate
        return dense_solve_parts()

    def dense_solve_parts() -> tuple[np.ndarray, ...]:
        z = np.linalg.solve(t, eye_foot)
        x = np.linalg.solve(t, r1[:, :, None])[:, :, 0]
        y = np.linalg.solve(np.swapaxes(t, 1, 2), r2[:, :, None])[:, :, 0]
        return z, x, y

    candidates: dict[str, Callable[[], tuple[np.ndarray, ...]]] = {
        "block": block,
        "dense_solve": dense_solve,
        "dense_solve_only": dense_solve_only,
    }
    best = dict.fromkeys(candidates, float("inf"))
    for _ in range(repeats):
        for name, fn in candidates.items():
            t0 = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - t0)
    diff = max(
        float(np.abs(a - b).max() / np.abs(b).max())
        for a, b in zip(block(), dense_solve(), strict=True)
    )
    return {
        "samples": float(samples),
        "block_ms": 1e3 * best["block"],
        "dense_solve_ms": 1e3 * best["dense_solve"],
        "dense_over_block": best["dense_solve"] / best["block"],
        "dense_solve_only_ms": 1e3 * best["dense_solve_only"],
        "max_rel_difference": diff,
    }


def main(argv: list[str] | None = None) -> int:
    """Print the comparison.

    Args:
        argv: Command-line arguments (``None``: ``sys.argv``).

    Returns:
        Exit code 0.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--samples", type=int, default=2001, help="foot points on the path (default 2001)"
    )
    parser.add_argument(
        "--repeats", type=int, default=15, help="interleaved repeats, best kept (default 15)"
    )
    args = parser.parse_args(argv)
    m = compare(args.samples, args.repeats)
    print(
        f"{int(m['samples'])} foot-coordinate systems (15 x 15), "
        f"best of {args.repeats} interleaved runs"
    )
    print(f"block-triangular inverse + products   {m['block_ms']:8.2f} ms")
    print(
        f"batched numpy.linalg.solve (3 calls)  {m['dense_solve_ms']:8.2f} ms   "
        f"({m['dense_over_block']:.2f} x)"
    )
    print(f"  the three solves alone (no estimate) {m['dense_solve_only_ms']:8.2f} ms")
    print(f"largest relative difference           {m['max_rel_difference']:.2e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
