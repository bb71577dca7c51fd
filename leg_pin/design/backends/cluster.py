"""The Dask back-end: the same chunks on a ``dask.distributed`` scheduler.

:class:`DaskBackend` submits the chunks of :mod:`.chunks` to a scheduler (its workers need
``leg_pin`` importable; the problem is scattered to them once). The address is checked before
connecting (:func:`check_scheduler_address`), the endpoint is probed for a Dask handshake
(:func:`probe_scheduler`) and the connection has a timeout, so a typo or an unreachable
scheduler fails within seconds with a :class:`~leg_pin.errors.DesignError`.
"""

from __future__ import annotations

import time
from concurrent.futures import Future
from typing import Any

import numpy as np

from ...errors import DesignError
from ..evaluate import DesignEvaluation
from ..problem import DesignProblem
from .chunks import ProgressCallback, WorkerId, chunk_bounds, collect_chunks, timed_chunk

#: Seconds allowed to reach a Dask scheduler.
CONNECT_TIMEOUT_S = 5.0
#: Longest accepted time to reach a Dask scheduler [s].
MAX_CONNECT_TIMEOUT_S = 300.0


def check_scheduler_address(address: str) -> str:
    """The address normalised to ``scheme://host:port``.

    Raises:
        DesignError: Not a string, an unknown scheme, or no host.
    """
    from distributed.comm import get_address_host, parse_address
    from distributed.comm.registry import backends

    if not isinstance(address, str) or not address.strip():
        raise DesignError(
            f"scheduler address must be a non-empty string like tcp://host:8786, got {address!r}"
        )
    address = address.strip()
    text = address if "://" in address else f"tcp://{address}"
    try:
        scheme, _ = parse_address(text, strict=True)
        if scheme not in backends:
            raise ValueError(f"unknown scheme {scheme!r}")
        if not get_address_host(text):
            raise ValueError("no host")
    except (ValueError, TypeError) as exc:
        raise DesignError(
            f"scheduler address {address!r} is not a Dask address ({exc}); "
            "expected scheme://host:port with scheme "
            f"one of {', '.join(sorted(backends))}"
        ) from None
    return text


#: The websocket upgrade request of :func:`probe_scheduler` (RFC 6455; the key is the RFC's
#: example).
_WS_UPGRADE = (
    "GET / HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
)


def probe_scheduler(address: str, timeout_s: float) -> None:
    """Check within ``timeout_s`` that a Dask endpoint at a ``tcp://`` address starts its handshake.

    A Dask comm writes its handshake as soon as it accepts a connection, so a listener that
    accepts and stays silent (a stalled process, an HTTP server waiting for a request) is found
    here, within the time limit, instead of hanging the client; a ``ws://`` endpoint must answer a
    websocket upgrade (an HTTP server does not). The whole probe (connect and first bytes) shares
    one deadline. Other schemes (``tls://``, ``wss://``) are left to the client's own timeout.

    Args:
        address: A normalised address (:func:`check_scheduler_address`).
        timeout_s: Seconds allowed [s].

    Raises:
        DesignError: Nothing listens there, or it sent nothing, or it sent an HTTP answer.
    """
    import socket

    from distributed.comm import get_address_host_port, parse_address

    scheme, _ = parse_address(address)
    if scheme not in ("tcp", "ws"):
        return
    host, port = get_address_host_port(address)
    deadline = time.monotonic() + timeout_s
    try:
        with socket.create_connection((host, port), timeout=timeout_s) as sock:
            sock.settimeout(max(1e-3, deadline - time.monotonic()))
            if scheme == "ws":  # a websocket endpoint answers an upgrade request with 101
                sock.sendall(_WS_UPGRADE.format(host=host, port=port).encode())
                status = sock.recv(64).split(b"\r\n", 1)[0]
                if not status.startswith(b"HTTP/1.1 101"):
                    shown = status.decode(errors="replace")[:60] or "nothing"
                    raise DesignError(
                        f"no Dask scheduler at {address}: the server answered a websocket upgrade "
                        f"with {shown!r} "
                        "(an HTTP server, not a Dask websocket endpoint)"
                    )
                return
            first = sock.recv(8)
    except TimeoutError:
        raise DesignError(
            f"no Dask scheduler answered at {address} within {timeout_s:g} s "
            "(nothing answered the connection, or "
            "the listener sent no Dask handshake)"
        ) from None
    except OSError as exc:
        raise DesignError(
            f"cannot reach a Dask scheduler at {address} within {timeout_s:g} s: "
            f"{exc.strerror or exc}"
        ) from None
    if not first or first.startswith(b"HTTP/"):
        what = "closed the connection" if not first else "is an HTTP server"
        raise DesignError(
            f"no Dask scheduler at {address}: the listener {what} instead of a Dask handshake"
        )


class DaskBackend:
    """A ``dask.distributed`` scheduler (an address, or a client already connected).

    Args:
        address: Scheduler address (``tcp://host:8786``; ``host:port`` means tcp), or None with
            ``client``.
        client: An existing ``distributed.Client`` (e.g. of a ``LocalCluster``); not closed by
            :meth:`close`.
        timeout_s: Seconds allowed to connect [s].

    Raises:
        DesignError: A malformed address, or no scheduler answering there within ``timeout_s``.
    """

    def __init__(
        self, address: str | None = None, client: Any = None, timeout_s: float = CONNECT_TIMEOUT_S
    ) -> None:
        """Connect to the scheduler (see the class docstring)."""
        if (
            isinstance(timeout_s, bool)
            or not isinstance(timeout_s, (int, float))
            or not 0 < timeout_s <= MAX_CONNECT_TIMEOUT_S
        ):
            raise DesignError(
                f"connect timeout = {timeout_s!r} s breaks the limit "
                f"0 < timeout <= {MAX_CONNECT_TIMEOUT_S:g} s"
            )
        from distributed import Client

        self._owns = client is None
        if client is None:
            address = check_scheduler_address(address)  # type: ignore[arg-type]
            probe_scheduler(address, timeout_s)
            try:
                client = Client(address, timeout=f"{timeout_s}s", set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - any failure to connect (OSError, a websocket error, ...)
                reason = " ".join(str(exc).split()) or type(exc).__name__
                raise DesignError(
                    f"cannot reach a Dask scheduler at {address} within {timeout_s:g} s: "
                    f"{type(exc).__name__}: "
                    f"{reason[:200]}"
                ) from None
        self.client = client
        self.address = client.scheduler.address
        self.workers = max(1, len(client.scheduler_info().get("workers", {})))
        self.last_worker_cpu_s: dict[WorkerId, float] = {}
        self._problem: tuple[DesignProblem, Any] | None = None

    @property
    def description(self) -> str:
        """What runs the evaluations."""
        return f"Dask scheduler {self.address}, {self.workers} workers"

    def map(
        self, problem: DesignProblem, xs: np.ndarray, progress: ProgressCallback | None = None
    ) -> list[DesignEvaluation]:
        """Evaluations of the rows of ``xs``, in order."""
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        if self._problem is None or self._problem[0] is not problem:
            self._problem = (problem, self.client.scatter(problem, broadcast=True))
        shared = self._problem[1]
        bounds = chunk_bounds(len(xs), self.workers)
        dask_futures = [
            self.client.submit(timed_chunk, shared, xs[lo:hi], pure=False) for lo, hi in bounds
        ]
        bridged = {_bridge(f): b for f, b in zip(dask_futures, bounds, strict=True)}
        self.last_worker_cpu_s = {}
        return collect_chunks(
            bridged,
            len(xs),
            progress,
            lambda _: self.client.cancel(dask_futures),
            self.last_worker_cpu_s,
        )

    def close(self) -> None:
        """Disconnect (only a client this back-end opened)."""
        if self._owns:
            self.client.close()


def _bridge(dask_future: Any) -> Future:
    """A ``concurrent.futures.Future`` completed by a Dask future (one waiting loop serves both)."""
    future: Future = Future()

    def done(f: Any) -> None:
        try:
            future.set_result(f.result())
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread as is
            future.set_exception(exc)

    dask_future.add_done_callback(done)
    return future
