"""A folder of outputs written as one unit, the way Git and SQLite treat what they own.

:func:`folder_unit` is a context manager around one run that writes a folder of outputs
(``design --out D``: ``pareto.csv``, ``front.png``, ``report.md``, ``design_NN/``):

* **a lock** first: ``.D.lock`` beside the folder, held with ``flock`` for the whole run, so a
  second run into the same folder is refused at once with a clear "in use" error instead of
  mixing its files with the first one's (the kernel releases the lock when a process dies, even by
  ``kill -9``; the file is removed when the run ends);
* **a staging folder** beside the target (``.D.XXXX.stage``, same file system): the run writes
  every output there, so a full disk, an error or a signal during the run leaves the previous
  folder untouched and the staging folder is removed (one left by a killed run is removed by the
  next run into the same folder);
* **the swap** when the block ends normally: with SIGINT, SIGTERM, SIGHUP and SIGQUIT deferred,
  every entry of the staging folder is renamed into the target (a replaced folder entry is moved
  aside first), and entries the command owns but this run did not write (``design_05/`` of a
  previous, larger front) are moved aside too; renames allocate no space, so the swap cannot run
  out of disk, and a signal during it is delivered once it is complete. A target that does not
  exist yet is the staging folder renamed. Other files in the target are left alone, so
  ``--out .`` is safe.
"""

from __future__ import annotations

import errno
import fcntl
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ._atomic import CLEANUP_SIGNALS, _fsync_folder, redeliver
from .errors import OutputPathError

#: Suffix of staging folders (``.NAME.XXXX.stage``) and name pattern of lock files (``.NAME.lock``).
STAGE_SUFFIX = ".stage"
LOCK_SUFFIX = ".lock"


def _refuse(shown: str, why: str) -> OutputPathError:
    return OutputPathError(f"cannot write {shown}: {why}")


def _acquire(lock_path: Path, shown: str) -> int:
    """Open and ``flock`` the lock file; an "in use" error if another process holds it."""
    for _ in range(10):
        try:
            fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError as exc:
            raise _refuse(shown, f"cannot create the lock {lock_path} ({exc.strerror or exc})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise _refuse(
                    shown,
                    f"the folder is in use by another leg-pin run (pid {holder}, lock {lock_path}); "
                    "wait for it to finish or give another folder",
                ) from None
            raise _refuse(shown, f"cannot lock {lock_path} ({exc.strerror or exc})") from None
        try:
            same = os.fstat(fd).st_ino == os.stat(lock_path).st_ino
        except FileNotFoundError:
            same = False
        if same:  # not a lock file its previous holder removed meanwhile
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            return fd
        os.close(fd)
    raise _refuse(shown, f"cannot lock {lock_path}: it keeps being replaced")


def _folder_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o777 & ~umask


def _swap(stage: Path, target: Path, owns: Callable[[str], bool]) -> None:
    """Move every entry of ``stage`` into ``target``; owned entries not written are moved aside."""
    if not os.path.lexists(target):
        os.rename(stage, target)
        _fsync_folder(target.parent)
        return
    written = sorted(os.listdir(stage))
    aside = Path(tempfile.mkdtemp(prefix=".replaced.", dir=stage))
    for name in written:
        source, destination = stage / name, target / name
        if os.path.lexists(destination) and (destination.is_dir() or source.is_dir()):
            os.rename(destination, aside / name)
        os.replace(source, destination)
    for name in sorted(set(os.listdir(target)) - set(written)):
        if owns(name):
            os.rename(target / name, aside / name)
    _fsync_folder(target)


@contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT, SIGTERM, SIGHUP and SIGQUIT back until the block ends, then deliver the first.

    In the main thread the handlers are replaced by one that only records the signal (blocking
    it with a signal mask would not do: another thread may receive it and the main thread would
    still run the handler); the previous handlers are then restored and the signal handed to them.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    previous: dict[int, Any] = {}
    for signum in CLEANUP_SIGNALS:
        old = signal.getsignal(signum)
        if old is signal.SIG_IGN or old is None:
            continue
        previous[signum] = old
        signal.signal(signum, lambda number, frame: received.append(number))
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        if received:
            redeliver(received[0], previous[received[0]])


@contextmanager
def folder_unit(
    path: str | Path, owns: Callable[[str], bool] = lambda name: False, shown: str | None = None
) -> Iterator[Path]:
    """Write a folder of outputs as one unit: yield a staging folder, swap it in at the end.

    Args:
        path: The output folder (created with its parents if missing; a link to a folder is
            followed).
        owns: Whether an entry name of the folder is one of the command's outputs, removed when a
            run does not write it again (``design_05``); other entries are never touched.
        shown: How to name the folder in messages (e.g. ``"--out out/design"``).

    Yields:
        The staging folder: write every output there.

    Raises:
        OutputPathError: The folder is in use by another run, or its parent cannot be created or
            written (raised before the block runs).
    """
    target = Path(os.path.realpath(path))
    shown = shown or str(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _refuse(shown, f"cannot create {target.parent} ({exc.strerror or exc})") from None
    if os.path.lexists(target) and not target.is_dir():
        raise _refuse(shown, "it exists and is not a folder")
    lock_path = target.parent / f".{target.name}{LOCK_SUFFIX}"
    fd = _acquire(lock_path, shown)
    try:
        for old in target.parent.glob(f".{target.name}.*{STAGE_SUFFIX}"):
            shutil.rmtree(old, ignore_errors=True)  # left by a killed run (the lock is ours)
        try:
            stage = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=STAGE_SUFFIX, dir=target.parent))
        except OSError as exc:
            raise _refuse(shown, f"cannot create files in {target.parent} ({exc.strerror or exc})") from None
        try:
            os.chmod(stage, _folder_mode())  # mkdtemp's 0700 would become the folder's mode
            yield stage
            with _signals_deferred():
                try:
                    _swap(stage, target, owns)
                except OSError as exc:
                    raise _refuse(shown, f"cannot move the outputs into place ({exc.strerror or exc})") from None
                finally:
                    shutil.rmtree(stage, ignore_errors=True)
        finally:
            with _signals_deferred():
                shutil.rmtree(stage, ignore_errors=True)
    finally:
        try:
            os.unlink(lock_path)
        except OSError:
            pass
        os.close(fd)
