"""backends.chunks: the guided split of a batch over the workers."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from leg_pin.design.backends import (
    CHUNKS_PER_WORKER,
    chunk_bounds,
)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(n=st.integers(0, 5000), workers=st.integers(1, 16))
def test_chunks_cover_the_batch_in_falling_sizes(n, workers):
    """Properties of the guided split, not its formula: an exact ordered cover, falling sizes, no
    chunk over a fair share, single designs at the tail, every worker busy, and O(K log n) chunks (K
    chunks per round)."""
    bounds = chunk_bounds(n, workers)
    assert [i for lo, hi in bounds for i in range(lo, hi)] == list(
        range(n)
    )  # every design once, in order
    sizes = [hi - lo for lo, hi in bounds]
    assert all(size >= 1 for size in sizes) and sizes == sorted(sizes, reverse=True)
    k = CHUNKS_PER_WORKER * workers
    assert all(
        size <= math.ceil(n / k) for size in sizes
    )  # no chunk larger than a 1/K share of the batch
    # The last min(n, K - 1) chunks hold one design each: no worker waits long for a large last
    # chunk.
    tail = min(n, k - 1)
    assert sizes[len(sizes) - tail :] == [1] * tail
    assert len(bounds) >= min(n, workers)  # every worker gets a chunk when there are enough designs
    # Each chunk takes at least 1/K of what is left, so the designs left fall by (1 - 1/K) per chunk
    # down to K.
    assert len(bounds) <= k * math.log(max(n / k, 1.0)) + k + 1
