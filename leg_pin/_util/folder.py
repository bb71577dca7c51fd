"""A folder of outputs written as one unit, the way Git and SQLite treat what they own.

:func:`folder_unit` is a context manager around one run that writes a folder of outputs
(``design --out D``: ``pareto.csv``, ``front.png``, ``report.md``, ``design_NN/``). Everything it
needs lives inside ``D`` itself, so a run works wherever ``D`` can be written: ``D`` a mount point
(a container volume, a USB disk, a tmpfs), ``--out .`` in a folder whose parent is not writable,
``D`` on another file system than its parent. ``D`` is created first if missing (and removed again
if the run fails while it is still empty), then:

* **a lock**: ``D/.leg-pin.lock``, held with ``flock`` for the whole run, so a second run into
  the same folder is refused at once with a clear "in use" error instead of mixing its files with
  the first one's (the kernel releases the lock when a process dies, even by ``kill -9``; the file
  is removed when the run ends);
* **a staging folder** ``D/.leg-pin.XXXXXXXX.stage`` (a fresh name, never an existing entry): the
  run writes every output there, so a full disk, an error or a signal during the run leaves the
  previous folder untouched and the staging folder is removed (one left by a killed run is removed
  by the next run into the same folder);
* **the swap** when the block ends normally: with SIGINT, SIGTERM, SIGHUP and SIGQUIT deferred,
  every entry of the staging folder is renamed into ``D`` (a replaced folder entry is moved aside
  first), and entries the command owns but this run did not write (``design_05/`` of a previous,
  larger front) are moved aside too; these renames stay inside ``D``, one file system, allocate no
  space, so the swap cannot run out of disk or cross devices, and a signal during it is delivered
  once it is complete. Other files in ``D`` are left alone, so ``--out .`` is safe.

Everything a swap needs is checked before the block runs, that is before any computing: ``D`` can
be created and written (the lock and the staging folder are created there), and no owned entry of
``D`` is a mount point, a read-only folder or, in a sticky folder such as ``/tmp``, another user's
(such an entry could not be renamed). The two names are reserved (as ``.git`` is): they are never
an output (:func:`reserved`), and a ``.leg-pin.lock`` that is not a leg-pin lock is refused, never
overwritten.
"""

from __future__ import annotations

import errno
import fcntl
import os
import re
import secrets
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..errors import OutputPathError
from .atomic import CLEANUP_SIGNALS, _fsync_folder, redeliver

#: The lock file inside the output folder.
LOCK_NAME = ".leg-pin.lock"
#: Suffix of staging folders (``.leg-pin.XXXXXXXX.stage`` inside the output folder).
STAGE_SUFFIX = ".stage"
_STAGE_NAME = re.compile(r"\.leg-pin\.[0-9a-f]{8}\.stage")
_LOCK_MARK = b"leg-pin lock, pid "


def reserved(name: str) -> bool:
    """Whether an entry name of an output folder is :func:`folder_unit`'s lock or staging folder.

    Args:
        name: An entry name in the folder (no separator).

    Returns:
        True for ``.leg-pin.lock`` and ``.leg-pin.XXXXXXXX.stage``: never an output of a command.
    """
    return name == LOCK_NAME or _STAGE_NAME.fullmatch(name) is not None


def _refuse(shown: str, why: str) -> OutputPathError:
    return OutputPathError(f"cannot write {shown}: {why}")


def _why(exc: OSError) -> str:
    return str(exc.strerror or exc)


def _make_folder(target: Path, shown: str) -> bool:
    """Create the output folder (and its parents) if missing; whether this call created it."""
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        os.mkdir(target)
        return True
    except FileExistsError:
        if not target.is_dir():
            raise _refuse(shown, "it exists and is not a folder") from None
        return False
    except OSError as exc:
        raise _refuse(shown, f"cannot create {exc.filename or target} ({_why(exc)})") from None


def _open_lock(lock_path: Path, shown: str) -> int | None:
    """Open (create) the lock file, never through a link; None if its folder vanished meanwhile."""
    try:
        fd = os.open(lock_path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666)
    except FileNotFoundError:
        return None  # the folder was removed by a run that had created it and failed
    except OSError as exc:
        if exc.errno in (errno.ELOOP, errno.EISDIR):
            raise _refuse(
                shown, f"{lock_path} is not a leg-pin lock; rename it (leg-pin uses that name)"
            ) from None
        raise _refuse(shown, f"cannot create the lock {lock_path} ({_why(exc)})") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise _refuse(
            shown, f"{lock_path} is not a leg-pin lock; rename it (leg-pin uses that name)"
        )
    return fd


def _acquire(target: Path, shown: str) -> tuple[int, bool]:
    """Create the folder if needed and ``flock`` its lock file.

    An "in use" error if another run holds it.

    Returns:
        (lock file descriptor, whether this run created the folder).
    """
    lock_path = target / LOCK_NAME
    created = False
    for _ in range(10):
        created = _make_folder(target, shown) or created
        fd = _open_lock(lock_path, shown)
        if fd is None:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            holder = (
                os.pread(fd, 64, 0).removeprefix(_LOCK_MARK).decode(errors="replace").strip()
                or "unknown"
            )
            os.close(fd)
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise _refuse(
                    shown,
                    f"the folder is in use by another leg-pin run (pid {holder}, "
                    f"lock {lock_path}); "
                    "wait for it to finish or give another folder",
                ) from None
            raise _refuse(shown, f"cannot lock {lock_path} ({_why(exc)})") from None
        content = os.pread(fd, 64, 0)
        if content and not content.startswith(
            _LOCK_MARK
        ):  # a file of the user's: not ours to truncate
            os.close(fd)
            raise _refuse(
                shown, f"{lock_path} is not a leg-pin lock; rename it (leg-pin uses that name)"
            )
        try:
            same = os.fstat(fd).st_ino == os.stat(lock_path, follow_symlinks=False).st_ino
        except FileNotFoundError:
            same = False
        if same:  # not a lock file its previous holder removed meanwhile
            os.ftruncate(fd, 0)
            os.pwrite(fd, _LOCK_MARK + f"{os.getpid()}\n".encode(), 0)
            return fd, created
        os.close(fd)
    raise _refuse(shown, f"cannot lock {lock_path}: it keeps being replaced")


def _check_swappable(target: Path, owns: Callable[[str], bool], shown: str) -> None:
    """Refuse, before any computing, an owned entry of ``target`` that the swap could not rename."""
    folder = os.stat(target)
    sticky = bool(folder.st_mode & stat.S_ISVTX)
    for name in sorted(os.listdir(target)):
        if reserved(name) or not owns(name):
            continue
        entry = target / name
        st = os.lstat(entry)
        if st.st_dev != folder.st_dev:
            raise _refuse(
                shown, f"{name} is a mount point (another file system); it cannot be replaced"
            )
        if stat.S_ISDIR(st.st_mode) and not os.access(entry, os.W_OK):
            raise _refuse(
                shown, f"{name}/ is a read-only folder; it cannot be replaced (make it writable)"
            )
        if sticky and os.geteuid() not in (0, folder.st_uid, st.st_uid):
            raise _refuse(
                shown, f"{name} belongs to another user in a sticky folder; it cannot be replaced"
            )


def _new_stage(target: Path, shown: str) -> Path:
    """Remove staging folders left by killed runs (the lock is ours) and create a fresh one."""
    for name in os.listdir(target):
        if _STAGE_NAME.fullmatch(name):
            shutil.rmtree(target / name, ignore_errors=True)
    for _ in range(100):
        stage = target / f".leg-pin.{secrets.token_hex(4)}{STAGE_SUFFIX}"
        try:
            os.mkdir(stage, 0o700)
            return stage
        except FileExistsError:
            continue  # never an existing entry, a user's or another one's
        except OSError as exc:
            raise _refuse(shown, f"cannot create files in {target} ({_why(exc)})") from None
    raise _refuse(shown, f"cannot create a staging folder in {target}")


def _swap(stage: Path, target: Path, owns: Callable[[str], bool]) -> None:
    """Move every entry of ``stage`` into ``target``; owned entries not written are moved aside."""
    written = sorted(os.listdir(stage))
    aside = Path(tempfile.mkdtemp(prefix=".replaced.", dir=stage))
    for name in written:
        source, destination = stage / name, target / name
        if os.path.lexists(destination) and (destination.is_dir() or source.is_dir()):
            os.rename(destination, aside / name)
        os.replace(source, destination)
    for name in sorted(set(os.listdir(target)) - set(written)):
        if not reserved(name) and owns(name):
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


def _release(target: Path, stage: Path | None, fd: int, remove_folder: bool) -> None:
    """Remove the staging folder and the lock; remove the folder too if asked and it is empty."""
    with _signals_deferred():
        if stage is not None:
            shutil.rmtree(stage, ignore_errors=True)
        try:
            os.unlink(target / LOCK_NAME)
        except OSError:
            pass
        os.close(fd)
        if remove_folder:
            try:
                os.rmdir(target)  # only if empty: nothing of a user's or of another run is removed
            except OSError:
                pass


@contextmanager
def folder_unit(
    path: str | Path, owns: Callable[[str], bool] = lambda name: False, shown: str | None = None
) -> Iterator[Path]:
    """Write a folder of outputs as one unit: yield a staging folder, swap it in at the end.

    Args:
        path: The output folder (created with its parents if missing; a link to a folder is
            followed).
        owns: Whether an entry name of the folder is one of the command's outputs, removed when a
            run does not write it again (``design_05``); other entries are never touched, nor are
            the lock and staging folders (:func:`reserved`) whatever ``owns`` says.
        shown: How to name the folder in messages (e.g. ``"--out out/design"``).

    Yields:
        The staging folder (inside the output folder): write every output there.

    Raises:
        OutputPathError: The folder is in use by another run, cannot be created or written, or
            holds an owned entry the swap could not replace (all raised before the block runs); or
            a rename of the swap failed (not expected once those checks passed; the message names
            the error).
    """
    target = Path(os.path.realpath(path))
    shown = shown or str(path)
    fd, created = _acquire(target, shown)
    stage: Path | None = None
    done = False
    try:
        _check_swappable(target, owns, shown)
        stage = _new_stage(target, shown)
        yield stage
        with _signals_deferred():
            try:
                _swap(stage, target, owns)
            except OSError as exc:
                raise _refuse(shown, f"cannot move the outputs into place ({_why(exc)})") from None
            done = True  # before a deferred signal is delivered: the folder now holds the outputs
        if created:
            _fsync_folder(target.parent)
    finally:
        _release(target, stage, fd, remove_folder=created and not done)
