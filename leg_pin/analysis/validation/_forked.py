"""A helper process forked from the caller, behind the part of ``subprocess.Popen`` a worker uses.

Private helper of :mod:`.fig4`. A forked child starts with the caller's modules already imported
(numpy, leg_pin), so it skips an interpreter's start-up; it runs one function on the read end of a
pipe and always ends with ``os._exit``, never returning into the caller's code. Its standard output
goes to ``/dev/null``, its standard error into a pipe the caller reads (:meth:`communicate`), and
its SIGTERM, SIGHUP and SIGQUIT take their default action again (the caller's handlers are not
its own); Ctrl-C raises KeyboardInterrupt as in a fresh interpreter. The child runs without the
cyclic garbage collector, and the caller's objects are frozen (``gc.freeze``) for the fork: a
collection in the child would touch every object the two share and so copy their pages (about a
tenth of the figure helper's matplotlib import).
"""

from __future__ import annotations

import fcntl
import gc
import os
import select
import signal
import sys
import time
import traceback
from collections.abc import Callable
from typing import BinaryIO, NoReturn

#: Interval of the exit polls of :meth:`ForkedHelper.wait` with a timeout [s].
POLL_INTERVAL_S = 0.002


class HelperTimeout(Exception):
    """The helper did not end within the timeout (it is still running)."""


def _run_child(target: Callable[[BinaryIO], object], data_r: int, err_w: int) -> NoReturn:
    """The child's whole life: ``target(stream)``, then ``os._exit`` (1 on any exception)."""
    code = 1
    try:
        # above the standard streams' numbers, in case the caller had one of them closed
        data_r, err_w = (fcntl.fcntl(fd, fcntl.F_DUPFD, 3) for fd in (data_r, err_w))
        devnull = os.open(os.devnull, os.O_RDWR)
        os.dup2(devnull, 0)
        os.dup2(devnull, 1)
        os.dup2(err_w, 2)
        # the caller's stream objects (perhaps replaced, e.g. by a test runner) are not the child's
        sys.stdout = open(1, "w", closefd=False)  # noqa: SIM115 - lives until os._exit
        sys.stderr = open(2, "w", closefd=False)  # noqa: SIM115
        for signum in (signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT):
            signal.signal(signum, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        with os.fdopen(data_r, "rb") as stream:
            target(stream)
        code = 0
    except BaseException:  # noqa: BLE001 - reported on stderr, the exit code says it failed
        traceback.print_exc()
    finally:
        try:
            sys.stderr.flush()
        finally:
            os._exit(code)


class ForkedHelper:
    """A child process forked from this one, running ``target(stream)`` on data sent to it.

    Args:
        target: Called in the child with the pipe's read end (a binary stream); its exceptions
            are printed on the child's standard error and make it exit 1.

    Attributes:
        pid: The child's process id.
        stdin: The pipe's write end (binary); close it to end the child's input.
        returncode: The exit code once the child was reaped (``-N``: ended by signal N), else
            ``None``.
    """

    def __init__(self, target: Callable[[BinaryIO], object]) -> None:
        """Fork the child (see the class docstring)."""
        data_r, data_w = os.pipe()
        err_r, err_w = os.pipe()
        sys.stdout.flush()  # the child must not write out the caller's buffered output again
        sys.stderr.flush()
        # The caller's objects leave the garbage collector's view for the fork, so that a collection
        # in the child does not touch (and copy) every page they share; the child collects none.
        freeze = gc.get_freeze_count() == 0  # (objects someone else froze stay frozen)
        if freeze:
            gc.freeze()
        pid = os.fork()
        if pid == 0:
            gc.disable()
            os.close(data_w)
            os.close(err_r)
            _run_child(target, data_r, err_w)
        if freeze:
            gc.unfreeze()
        os.close(data_r)
        os.close(err_w)
        self.pid = pid
        self.returncode: int | None = None
        self.stdin: BinaryIO | None = os.fdopen(data_w, "wb")
        self._stderr = os.fdopen(err_r, "rb")

    def _reap(self, flags: int) -> int | None:
        if self.returncode is None:
            pid, status = os.waitpid(self.pid, flags)
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def poll(self) -> int | None:
        """The exit code if the child has ended (it is reaped then), else ``None``."""
        return self._reap(os.WNOHANG)

    def wait(self, timeout: float | None = None) -> int:
        """Wait for the child to end.

        Args:
            timeout: Longest wait [s] (``None``: no limit).

        Returns:
            Its exit code.

        Raises:
            HelperTimeout: Still running after ``timeout``.
        """
        if timeout is None:
            return self._reap(0)  # type: ignore[return-value]  # blocking: never None
        deadline = time.monotonic() + timeout
        while (code := self.poll()) is None:
            if time.monotonic() >= deadline:
                raise HelperTimeout(f"helper process {self.pid} still running after {timeout:g} s")
            time.sleep(POLL_INTERVAL_S)
        return code

    def communicate(self, timeout: float | None = None) -> tuple[None, bytes]:
        """Read the child's standard error to its end, then reap the child.

        Args:
            timeout: Longest wait for both [s] (``None``: no limit).

        Returns:
            ``(None, stderr bytes)``, like ``Popen.communicate`` with only stderr piped.

        Raises:
            HelperTimeout: The child did not end within ``timeout``.
        """
        if self.stdin is not None:
            self.stdin.close()
            self.stdin = None
        deadline = None if timeout is None else time.monotonic() + timeout
        chunks = []
        fd = self._stderr.fileno()
        while True:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            if not select.select([fd], [], [], left)[0]:
                raise HelperTimeout(f"helper process {self.pid} still running after {timeout:g} s")
            chunk = os.read(fd, 65536)
            if not chunk:
                break
            chunks.append(chunk)
        self._stderr.close()
        self.wait(None if deadline is None else max(0.0, deadline - time.monotonic()))
        return None, b"".join(chunks)

    def terminate(self) -> None:
        """Send SIGTERM (a write in progress removes its temporary file first)."""
        self._signal(signal.SIGTERM)

    def kill(self) -> None:
        """Send SIGKILL."""
        self._signal(signal.SIGKILL)

    def _signal(self, signum: int) -> None:
        if self.returncode is None:
            try:
                os.kill(self.pid, signum)
            except ProcessLookupError:  # already ended, not yet reaped
                pass
