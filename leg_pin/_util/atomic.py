"""Atomic file writes, done the way Git writes a file it owns.

:func:`write_atomic` writes a temporary file in the destination's folder and renames it into place,
so a reader never sees a half-written file and a failed or interrupted write leaves the previous
file (or nothing) behind. Around that:

* a symbolic link is followed: the file it points to is replaced, the link stays;
* a character device or a FIFO (``/dev/null``, a pipe, links to them) and a process's open file
  reached through /proc (``/dev/stdout`` redirected to a file: appended to) are written in place,
  never replaced by a regular file; a block device, a socket or a folder is refused;
* a read-only file (no write bit in its mode, checked for root too) or a file the process may not
  write is refused, never silently replaced;
* an existing file keeps its permission bits; a new one gets the umask's default (0666 & ~umask);
* the new content is flushed to disk (``fsync``) before the rename, and the folder after it, as
  SQLite and Git do, so a crash or power loss leaves either the old file or the new one;
* SIGINT, SIGTERM, SIGHUP or SIGQUIT during the write removes the temporary file, restores the
  previous handler and then delivers the signal to it (default action: the process ends by that
  signal); a signal that arrives while the temporary file is being removed is delivered after, the
  same way.

:func:`check_output_writable` runs the same checks up front, so a command can refuse a bad output
path before it computes anything.
"""

from __future__ import annotations

import io
import os
import signal
import stat
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any

from ..errors import OutputPathError

#: Signals that abort a write cleanly (the temporary file is removed before they take effect):
#: Ctrl-C, a termination request, the terminal closing, Ctrl-backslash.
CLEANUP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT)


def _file_mode() -> int:
    """Permissions of a newly created file under the process umask (mkstemp would give 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _is_read_only(st: os.stat_result, target: Path) -> bool:
    """No write bit at all in the mode (root too), or the process may not write the file."""
    return not (st.st_mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH)) or not os.access(
        target, os.W_OK
    )


def _reaches_proc(path: Path) -> bool:
    """Whether the path, or a link on its way, lies under /proc.

    Such a path is an open file of a process (``/dev/stdout``, ``/dev/fd/N``, ``/proc/self/fd/N``):
    a stream to write to, not a file to replace.
    """
    current = Path(os.path.abspath(path))
    for _ in range(40):
        if current.parts[1:2] == ("proc",):
            return True
        if not current.is_symlink():
            return False
        current = Path(os.path.abspath(current.parent / os.readlink(current)))
    return False


def _classify(path: str | Path) -> tuple[Path, str, os.stat_result | None]:
    """Where a write to ``path`` goes and how.

    Returns:
        (target, kind, stat of the existing target or None). kind ``"replace"``: a regular file or
        nothing yet, written through a temporary file renamed onto ``target`` (the file a link
        points to). kind ``"direct"``: a character device, a FIFO, or a process's open file reached
        through /proc (``/dev/stdout``), written in place (appended to, if a regular file).

    Raises:
        OutputPathError: The target is a folder, a block device, a socket, a read-only file, or
            its folder is missing, not a folder or not writable.
    """
    path = Path(path)
    try:
        st: os.stat_result | None = os.stat(path)  # follows links, /proc/self/fd ones too
    except FileNotFoundError:
        st = None
    except OSError as exc:  # a link loop, a file used as a folder, no permission on the way
        raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from exc
    if st is not None:
        mode = st.st_mode
        if stat.S_ISDIR(mode):
            raise OutputPathError(f"cannot write {path}: it is a folder")
        if not (stat.S_ISREG(mode) or stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)):
            kind = (
                "block device"
                if stat.S_ISBLK(mode)
                else "socket"
                if stat.S_ISSOCK(mode)
                else "special file"
            )
            raise OutputPathError(f"cannot write {path}: it is a {kind}, not a regular file")
        if _is_read_only(st, path):
            raise OutputPathError(
                f"cannot write {path}: it is read-only (mode {stat.S_IMODE(mode):04o}); "
                "remove it or make it writable first"
            )
        if not stat.S_ISREG(mode) or _reaches_proc(path):
            return path, "direct", st
    elif _reaches_proc(path):
        raise OutputPathError(f"cannot write {path}: no such open file")
    # a regular file (or none yet): replace the file a link points to, never the link itself
    target = Path(os.path.realpath(path))
    shown = str(path) if target == Path(os.path.abspath(path)) else f"{path} (-> {target})"
    folder = target.parent
    if not folder.exists():
        raise OutputPathError(f"cannot write {shown}: output folder {folder} does not exist")
    if not folder.is_dir():
        raise OutputPathError(f"cannot write {shown}: {folder} is not a folder")
    folder_mode = folder.stat().st_mode
    if not (folder_mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH)) or not os.access(
        folder, os.W_OK | os.X_OK
    ):
        raise OutputPathError(f"cannot write {shown}: output folder {folder} is not writable")
    return target, "replace", st


def check_output_writable(path: str | Path) -> Path:
    """Check up front that :func:`write_atomic` could write ``path``; call it before computing.

    Args:
        path: The output file the command will write.

    Returns:
        ``path`` as a :class:`~pathlib.Path` (links are not resolved in the returned value).

    Raises:
        OutputPathError: The path is a folder, a block device or socket, a read-only file, or its
            folder is missing, not a folder or not writable; the message names the path and why.
    """
    _classify(path)
    return Path(path)


class WriteInterrupted(BaseException):
    """Raised inside a write by a cleanup signal; turned back into that signal after cleanup."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


@contextmanager
def _cleanup_on_signals() -> Iterator[list[str]]:
    """Turn the cleanup signals into an exception inside the block; clean up, then re-deliver them.

    Yields a registry: temporary files the block appends are removed when the block ends, unless
    the block removed or renamed them itself. A signal received inside the block interrupts it (the
    first one; later ones are only recorded), the registered files are removed, the previous
    handlers are restored and the signal is handed to the previous handler (default action: the
    process ends by that signal). In a thread other than the main one (where Python cannot install
    handlers) only the registry works. A signal the process ignores stays ignored.
    """
    registry: list[str] = []
    received: list[int] = []
    previous: dict[int, Any] = {}
    interrupting = [
        True
    ]  # False once the block has ended: a signal during clean-up is only recorded

    def handler(signum: int, frame: FrameType | None) -> None:
        received.append(signum)
        if len(received) == 1 and interrupting[0]:
            raise WriteInterrupted(signum)

    try:
        if threading.current_thread() is threading.main_thread():
            for signum in CLEANUP_SIGNALS:
                old = signal.getsignal(signum)
                if (
                    old is signal.SIG_IGN or old is None
                ):  # ignored, or installed outside Python: leave it
                    continue
                previous[signum] = old
                signal.signal(signum, handler)
        yield registry
    except WriteInterrupted:
        pass  # re-delivered below, once the temporary files are gone and the handlers restored
    finally:
        interrupting[0] = False
        for name in registry:
            try:
                os.unlink(name)
            except FileNotFoundError:
                pass
        for number, old in previous.items():
            signal.signal(number, old)
    if received:
        redeliver(received[0], previous[received[0]])


def redeliver(signum: int, old: Any) -> None:
    """Hand a signal caught during a write to the handler that was in place before.

    Args:
        signum: The signal.
        old: The handler in place before (a Python callable, or SIG_DFL: the default action).
    """
    if callable(old):
        old(signum, None)  # e.g. signal.default_int_handler raises KeyboardInterrupt
        return
    os.kill(os.getpid(), signum)  # SIG_DFL: the default action ends the process by this signal


def _fsync_folder(folder: Path) -> None:
    """Flush a folder's entries to disk (after a rename into it).

    A no-op where folders cannot be opened.
    """
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass  # some file systems do not sync folders; the rename itself is already atomic
    finally:
        os.close(fd)


def _write_direct(path: Path, payload: bytes, append: bool) -> None:
    """Write into a device, FIFO or open file in place (no temporary file, nothing replaced)."""
    with open(path, "ab" if append else "wb", buffering=0) as handle:
        view = memoryview(payload)
        while view:
            written = handle.write(view)
            view = view[written or 0 :]


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` (text or bytes) to ``path`` through a temporary file, then rename.

    See the module docstring for links, devices, read-only files, modes and signals.

    Args:
        path: Destination file; its folder must exist.
        data: File content; ``str`` is written as UTF-8 text.

    Raises:
        OutputPathError: The destination cannot be written (see :func:`check_output_writable`),
            or the write itself failed (disk full, I/O error); the previous file is then intact.
    """
    target, kind, st = _classify(path)
    payload = data.encode() if isinstance(data, str) else bytes(data)
    if kind == "direct":
        try:
            _write_direct(target, payload, append=st is not None and stat.S_ISREG(st.st_mode))
        except OSError as exc:
            raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from exc
        return
    mode = stat.S_IMODE(st.st_mode) if st is not None else _file_mode()
    with _cleanup_on_signals() as registry:
        try:
            # signals held back while the file is created, so its name is registered before one acts
            blocked = signal.pthread_sigmask(signal.SIG_BLOCK, CLEANUP_SIGNALS)
            try:
                fd, tmp = tempfile.mkstemp(
                    prefix=f".{target.name}.", suffix=".tmp", dir=target.parent
                )
                registry.append(tmp)
                handle = os.fdopen(fd, "wb")
            finally:
                signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
            with handle:
                handle.write(payload)
                handle.flush()
                os.fchmod(handle.fileno(), mode)
                os.fsync(handle.fileno())  # the new content is on disk before it replaces the old
            os.replace(tmp, target)
            _fsync_folder(target.parent)  # and so is the rename (as SQLite and Git do)
            registry.clear()
        except OSError as exc:
            raise OutputPathError(f"cannot write {path}: {exc.strerror or exc}") from exc


def save_figure(figure: Any, path: str | Path, dpi: int = 100) -> None:
    """Save a matplotlib figure atomically, as PNG, PDF or SVG by the path's extension.

    Rendered in memory, then written and renamed (:func:`write_atomic`). The PDF and SVG files
    carry no date and the SVG's element ids a fixed salt, so the same figure gives the same bytes.

    Args:
        figure: A matplotlib figure.
        path: Destination ``.png``, ``.pdf`` or ``.svg`` (case-insensitive); its folder must exist.
        dpi: Resolution [dots per inch] of the PNG (and of any raster part of a PDF or SVG).

    Raises:
        OutputPathError: Another extension (the message names it and the three allowed), or the
            destination cannot be written (both checked before rendering).
    """
    from .figures import figure_format

    fmt = figure_format(path)
    check_output_writable(path)
    buffer = io.BytesIO()
    if fmt == "png":
        # zlib level 1: files ~20 % larger than the default level 6, encoded several times faster
        figure.savefig(buffer, dpi=dpi, format="png", pil_kwargs={"compress_level": 1})
    else:
        import matplotlib

        date = {"pdf": "CreationDate", "svg": "Date"}[fmt]
        with matplotlib.rc_context({"svg.hashsalt": "leg_pin"}):
            figure.savefig(buffer, dpi=dpi, format=fmt, metadata={date: None})
    write_atomic(path, buffer.getvalue())
