"""The back-end a command line's options ask for (:func:`make_backend`)."""

from __future__ import annotations

from ...errors import DesignError
from .cluster import CONNECT_TIMEOUT_S, DaskBackend
from .local import LocalBackend


def check_backend_options(
    workers: int | None = None, scheduler: str | None = None, connect_timeout_s: float | None = None
) -> None:
    """Refuse options that belong to the other back-end (they would be ignored silently).

    Args:
        workers: Local worker processes (``--workers``); only without ``scheduler``.
        scheduler: Dask scheduler address (``--scheduler``).
        connect_timeout_s: Seconds allowed to reach the scheduler (``--connect-timeout``) [s]; only
            with ``scheduler``.

    Raises:
        DesignError: ``workers`` with a scheduler, or ``connect_timeout_s`` without one.
    """
    if scheduler is not None and workers is not None:
        raise DesignError(
            "--workers applies to the local pool; with --scheduler the cluster's workers are used"
        )
    if scheduler is None and connect_timeout_s is not None:
        raise DesignError(
            "--connect-timeout applies to --scheduler; the local pool has no connection to time out"
        )


def make_backend(
    workers: int | None = None, scheduler: str | None = None, connect_timeout_s: float | None = None
) -> LocalBackend | DaskBackend:
    """The command line's back-end: a Dask scheduler if ``scheduler`` is given, else a local pool.

    Args:
        workers: Local worker processes, 1..MAX_WORKERS (default: every core).
        scheduler: Dask scheduler address (``tcp://host:8786``); None: the local pool.
        connect_timeout_s: Seconds allowed to reach the scheduler [s] (default
            :data:`CONNECT_TIMEOUT_S`).

    Returns:
        The back-end; the caller closes it.

    Raises:
        DesignError: Options of the other back-end (:func:`check_backend_options`), a bad number of
            workers, a malformed address or no scheduler answering in time.
    """
    check_backend_options(workers, scheduler, connect_timeout_s)
    if scheduler is not None:
        return DaskBackend(
            scheduler,
            timeout_s=CONNECT_TIMEOUT_S if connect_timeout_s is None else connect_timeout_s,
        )
    return LocalBackend(workers)
