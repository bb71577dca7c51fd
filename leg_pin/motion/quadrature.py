"""Quadrature over one gait period: Gauss nodes on the smooth phase segments, and |f| integrals.

The power along a gait is piecewise smooth: the gait's acceleration jumps at mid-swing,
touchdown, mid-stance and lift-off. :func:`quadrature` splits the period at those instants
into four smooth segments, each integrated with the composite two-point Gauss-Legendre rule
(no node ever sits on a jump); :func:`abs_integral` integrates |f| with the kinks of |f| handled
panel by panel.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import EnergyError
from .gait import GaitSpec

#: Default number of quadrature nodes per period (4 segments x 128 panels x 2 nodes). Doubling it
#: changes eta by < 1e-5 relative over the paper's sweeps (measured in the study report and in
#: the energy tests).
DEFAULT_NODES = 1024
#: Most quadrature nodes per period (16 x the default): bounds the time and memory of an energy
#: evaluation (doubling the default already changes eta by < 1e-5).
MAX_NODES = 16_384

# Gauss-Legendre two-point rule on [-1, 1]: nodes -+1/sqrt(3), weights 1.
_GAUSS_NODE = 1.0 / math.sqrt(3.0)


def _check_samples(samples) -> int:
    if (
        isinstance(samples, bool)
        or not isinstance(samples, (int, np.integer))
        or not 8 <= samples <= MAX_NODES
        or samples % 8
    ):
        raise EnergyError(
            "number of quadrature samples must be a positive multiple of 8 (4 segments x panels x "
            f"2 Gauss nodes) up to {MAX_NODES}, got {samples!r}"
        )
    return int(samples)


def quadrature(spec: GaitSpec, samples: int = DEFAULT_NODES) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights integrating a function of time over one gait period.

    The period is split at mid-swing, touchdown and mid-stance into four smooth segments, each
    integrated with the composite two-point Gauss-Legendre rule on samples/8 equal panels.

    Args:
        spec: The gait (swing and stance durations [s]).
        samples: Total number of nodes, a positive multiple of 8 up to :data:`MAX_NODES`.

    Returns:
        (t, w): nodes (samples,) [s] strictly inside the segments, increasing; weights (samples,)
            [s], summing to the period.
    """
    samples = _check_samples(samples)
    panels = samples // 8
    t0, ts = spec.swing_s, spec.stance_s
    edges = [(0.0, 0.5 * t0), (0.5 * t0, t0), (t0, t0 + 0.5 * ts), (t0 + 0.5 * ts, t0 + ts)]
    nodes, weights = [], []
    for start, end in edges:
        h = (end - start) / panels
        centre = start + h * (np.arange(panels) + 0.5)
        offset = 0.5 * h * _GAUSS_NODE
        nodes.append(np.stack([centre - offset, centre + offset], axis=-1).ravel())
        weights.append(np.full(2 * panels, 0.5 * h))
    return np.concatenate(nodes), np.concatenate(weights)


def abs_integral(values: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Int |f| dt with the two-point Gauss nodes of :func:`quadrature`, kinks included.

    On each panel (nodes 2k, 2k + 1; weight h/2 each, so the panel width h is twice the
    weight) with node values f1, f2 of the same sign the plain Gauss value (h/2)(|f1| + |f2|) is
    used (fourth order on smooth panels). If f1 and f2 have opposite signs, f crosses zero
    between the nodes: the panel contributes the exact integral of |L|, L(x) = m + s x the linear
    interpolant through the nodes over the panel x in [-1, 1] (nodes at x = -+1/sqrt(3),
    m = (f1 + f2)/2, s = sqrt(3) (f2 - f1)/2), (h/2)(m^2 + s^2)/|s|; this makes such a panel's
    error O(h^3) instead of O(h^2). (A crossing between a node and the panel edge is left to the
    plain rule, O(h^2) on that panel: extrapolating L there would misjudge zeros of even order,
    such as a power that touches zero.)

    Args:
        values: f at the nodes, (N,) or (N, K), N even, node pairs consecutive.
        weights: Node weights (N,) [s]; both nodes of a panel have the same weight h/2.

    Returns:
        The integral, () or (K,) [units of f x s].
    """
    f = np.asarray(values, dtype=float)
    w = np.asarray(weights, dtype=float)
    if f.shape[0] % 2 or w.shape != (f.shape[0],):
        raise EnergyError(f"abs_integral needs node pairs: values {f.shape}, weights {w.shape}")
    f1, f2 = f[0::2], f[1::2]
    half_h = w[0::2].reshape((-1,) + (1,) * (f.ndim - 1))
    m = 0.5 * (f1 + f2)
    s = 0.5 * math.sqrt(3.0) * (f2 - f1)
    keeps_sign = f1 * f2 >= 0.0
    safe_s = np.where(keeps_sign, 1.0, np.abs(s))
    panel = np.where(keeps_sign, 2.0 * np.abs(m), (m * m + s * s) / safe_s)
    return (half_h * panel).sum(axis=0)
