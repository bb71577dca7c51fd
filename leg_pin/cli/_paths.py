"""Up-front checks of a command's output paths, before any computing (as Git or SQLite would).

An output file must be a writable regular file or not exist yet, in an existing folder where files
can be created (checked by creating and removing a hidden probe file, which also catches read-only
mounts and root on a read-only folder), and must not be one of the command's input files. An output
folder must be a writable folder or be creatable under its nearest existing parent.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path

from ..errors import OutputPathError

#: Option name -> input file path (or None when not given).
Inputs = Mapping[str, "Path | None"]


def _refuse(option: str, path: Path, why: str) -> OutputPathError:
    return OutputPathError(f"cannot write {option} {path}: {why}")


def _probe(folder: Path, option: str, path: Path) -> None:
    """Create and remove a hidden file in ``folder``; refuse ``path`` if that fails."""
    try:
        fd, probe = tempfile.mkstemp(prefix=".leg-pin-probe.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise _refuse(option, path, f"cannot create files in {folder} ({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(probe)


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
        return a.resolve() == b.resolve()
    except OSError:
        return False


def output_file(path: Path, option: str, inputs: Inputs | None = None) -> Path:
    """Check that ``path`` can be written as a new version of itself; return it.

    Args:
        path: The output file.
        option: The option that named it (e.g. ``--csv``), for the message.
        inputs: The command's input files, option -> path (None: not given); the output must be
            none of them.

    Returns:
        ``path``.

    Raises:
        OutputPathError: A missing folder, a folder or non-regular file (device, pipe, broken
            link) at ``path``, a read-only file, a folder where files cannot be created, or one of
            the inputs (the path and the reason named).
    """
    path = Path(path)
    if path.is_dir():
        raise _refuse(option, path, "it is a folder (give a file path)")
    if path.is_symlink() and not path.exists():
        raise _refuse(option, path, "it is a broken symbolic link")
    if path.exists():
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            raise _refuse(option, path, "it is not a regular file (a device, pipe or socket); refusing to replace it")
        if not mode & stat.S_IWUSR or not os.access(path, os.W_OK):
            raise _refuse(option, path, "the file is read-only; refusing to replace it")
    for name, given in (inputs or {}).items():
        if given is not None and _same(path, Path(given)):
            raise _refuse(option, path, f"it is the input {name} {given}; refusing to overwrite an input")
    folder = path.parent
    if not folder.exists():
        raise _refuse(option, path, f"output folder {folder} does not exist")
    if not folder.is_dir():
        raise _refuse(option, path, f"{folder} is not a folder")
    _probe(folder, option, path)
    return path


def output_folder(path: Path, option: str, files: Iterable[str] = (), inputs: Inputs | None = None) -> Path:
    """Check that ``path`` is (or can be created as) a folder where the named files can be written.

    Nothing is created: the command creates the folder when it writes.

    Args:
        path: The output folder.
        option: The option that named it (e.g. ``--out``), for the message.
        files: Names of the files the command writes into it (each checked as :func:`output_file`
            when the folder exists).
        inputs: The command's input files, option -> path (None: not given).

    Returns:
        ``path``.

    Raises:
        OutputPathError: A file at ``path`` or in the way of creating it, a folder where files
            cannot be created, or an output file that cannot be replaced (named).
    """
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise _refuse(option, path, "it exists and is not a folder")
        _probe(path, option, path)
        for name in files:
            output_file(path / name, option, inputs)
        return path
    if path.is_symlink():
        raise _refuse(option, path, "it is a broken symbolic link")
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise _refuse(option, path, f"{ancestor} is a file, not a folder")
    _probe(ancestor, option, path)
    return path
