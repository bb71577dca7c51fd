"""Where the designs are evaluated: in this process, a local process pool, or a Dask cluster.

Every back-end maps the pure :func:`~leg_pin.design.evaluate.evaluate_design` over a
batch of design vectors and returns the evaluations in the batch's order, whatever order the
workers finish in, so the optimiser sees the same numbers from every back-end.

* :mod:`.local`: :class:`LocalBackend`, this process or a pool of spawned worker processes;
* :mod:`.cluster`: :class:`DaskBackend`, a ``dask.distributed`` scheduler (address checked and
  probed, connection timed out);
* :mod:`.chunks`: what both share: batches cut into chunks (:func:`chunk_bounds`, guided
  self-scheduling), evaluated (:func:`evaluate_chunk`) and collected in batch order, Ctrl-C as
  :class:`BatchInterrupted` with the finished evaluations;
* :mod:`.factory`: :func:`make_backend`, the back-end a command line's options ask for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .chunks import CHUNKS_PER_WORKER, BatchInterrupted, chunk_bounds, evaluate_chunk
    from .cluster import DaskBackend, check_scheduler_address, probe_scheduler
    from .factory import make_backend
    from .local import LocalBackend

#: Public name -> submodule that defines it.
_EXPORTS = {
    "CHUNKS_PER_WORKER": "chunks",
    "BatchInterrupted": "chunks",
    "chunk_bounds": "chunks",
    "evaluate_chunk": "chunks",
    "DaskBackend": "cluster",
    "check_scheduler_address": "cluster",
    "probe_scheduler": "cluster",
    "make_backend": "factory",
    "LocalBackend": "local",
}

__all__ = [
    "CHUNKS_PER_WORKER",
    "BatchInterrupted",
    "DaskBackend",
    "LocalBackend",
    "check_scheduler_address",
    "chunk_bounds",
    "evaluate_chunk",
    "make_backend",
    "probe_scheduler",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
