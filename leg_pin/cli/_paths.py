"""Up-front checks of a command's output paths, before any computing (as Git or SQLite would).

One rule for every command (:func:`check_outputs`), given all of its outputs and inputs at once:

* an output file must be a writable regular file or not exist yet, in an existing folder where
  files can be created (checked by creating and removing a hidden probe file, which also catches
  read-only mounts and root on a read-only folder); a path ending in ``/`` names a folder and is
  refused as a file (:func:`file_path`, the argparse type of every file option);
* an output folder must be a writable folder or be creatable under its nearest existing parent
  (a symbolic-link loop or a file on the way is refused); that is all a folder command needs, since
  its lock and staging folder live inside the folder (:mod:`leg_pin._util.folder`): a mount point, a
  folder on another file system than its parent or ``--out .`` under a read-only parent is fine;
* two outputs never share a file: two file outputs are different files, a file output does not lie
  in what a folder output writes, and two folder outputs write different entries;
* no input is an output or lies in what a folder output writes (the run replaces those entries
  as a whole, :mod:`leg_pin._util.folder`), so a run never overwrites the files it reads.

A new command calls :func:`check_outputs` with its output options (``--csv``, ``--html``,
``--figure``, ``--out``, ...) and :func:`leg_pin.cli._options.input_files`.
"""

from __future__ import annotations

import argparse
import os
import re
import stat
import tempfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from .._util.figures import figure_format
from .._util.folder import reserved
from ..errors import OutputPathError

#: Option name -> input file path (or None when not given).
Inputs = Mapping[str, "Path | None"]


@dataclass(frozen=True)
class FolderOutput:
    """An output folder and the entries a run writes into it (each replacing the previous run's).

    Attributes:
        path: The folder.
        names: Entries (files or folders) every run writes.
        pattern: Regular expression of further entries a run owns (e.g. ``design_[0-9]+``): written
            by a run, and removed by the next one when it does not write them again.
    """

    path: Path
    names: tuple[str, ...] = ()
    pattern: str | None = None

    def owns(self, name: str) -> bool:
        """Whether the entry ``name`` of the folder is one a run writes or removes.

        The lock and staging folders of :func:`leg_pin._util.folder.folder_unit` never are, whatever
        the pattern.

        Args:
            name: An entry name in the folder (no separator).
        """
        if reserved(name):
            return False
        return name in self.names or (
            self.pattern is not None and re.fullmatch(self.pattern, name) is not None
        )


def file_path(text: str) -> Path:
    """An argparse ``type`` for an output file: a path that does not end in a separator.

    Args:
        text: The option's value.

    Returns:
        The path.

    Raises:
        argparse.ArgumentTypeError: The path ends in ``/`` (or is ``.``/``..``): it names a folder.
    """
    if not text:
        raise argparse.ArgumentTypeError("an empty path: give a file path")
    if text.endswith(("/", os.sep)) or Path(text).name in ("", ".", ".."):
        raise argparse.ArgumentTypeError(
            f"{text!r} names a folder (it ends in '/'): give a file path"
        )
    return Path(text)


file_path.__name__ = "path"


def figure_path(text: str) -> Path:
    """An argparse ``type`` for a figure file: :func:`file_path` ending in .png, .pdf or .svg.

    The format follows the extension (:func:`leg_pin._util.figures.figure_format`); a path with
    another one is refused before anything runs.

    Args:
        text: The option's value.

    Returns:
        The path.

    Raises:
        argparse.ArgumentTypeError: A folder's path, or an extension that is not a figure format.
    """
    path = file_path(text)
    try:
        figure_format(path)
    except OutputPathError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return path


figure_path.__name__ = "figure path"


def _refuse(option: str, path: Path, why: str) -> OutputPathError:
    return OutputPathError(f"cannot write {option} {path}: {why}")


def _probe(folder: Path, option: str, path: Path) -> None:
    """Create and remove a hidden file in ``folder``; refuse ``path`` if that fails."""
    try:
        fd, probe = tempfile.mkstemp(prefix=".leg-pin-probe.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise _refuse(
            option, path, f"cannot create files in {folder} ({exc.strerror or exc})"
        ) from None
    os.close(fd)
    os.unlink(probe)


def _real(path: Path) -> Path:
    return Path(os.path.realpath(path))


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
        return _real(a) == _real(b)
    except OSError:
        return False


def _stat_on_the_way(path: Path, option: str) -> None:
    """Refuse a path whose existing part cannot be followed (symbolic-link loop, no permission)."""
    current = Path(os.path.abspath(path))
    for part in [*reversed(current.parents), current]:
        try:
            os.stat(part)
        except (FileNotFoundError, NotADirectoryError):
            return  # the checks below name the missing folder or the file in the way
        except OSError as exc:
            raise _refuse(option, path, f"{part}: {exc.strerror or exc}") from None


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
    check_outputs({option: Path(path)}, inputs)
    return Path(path)


def _check_file(path: Path, option: str) -> None:
    _stat_on_the_way(path, option)
    if path.is_dir():
        raise _refuse(option, path, "it is a folder (give a file path)")
    if path.is_symlink() and not path.exists():
        raise _refuse(option, path, "it is a broken symbolic link")
    if path.exists():
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            raise _refuse(
                option,
                path,
                "it is not a regular file (a device, pipe or socket); refusing to replace it",
            )
        if not mode & stat.S_IWUSR or not os.access(path, os.W_OK):
            raise _refuse(option, path, "the file is read-only; refusing to replace it")
    folder = path.parent
    if not folder.exists():
        raise _refuse(option, path, f"output folder {folder} does not exist")
    if not folder.is_dir():
        raise _refuse(option, path, f"{folder} is not a folder")
    _probe(folder, option, path)


def output_folder(
    path: Path, option: str, files: Iterable[str] = (), inputs: Inputs | None = None
) -> Path:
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
    check_outputs({option: FolderOutput(Path(path), tuple(files))}, inputs)
    return Path(path)


def _check_folder(folder: FolderOutput, option: str) -> None:
    path = folder.path
    _stat_on_the_way(path, option)
    if path.exists():
        if not path.is_dir():
            raise _refuse(option, path, "it exists and is not a folder")
        _probe(path, option, path)
        for name in folder.names:
            entry = path / name
            if entry.is_dir() and not entry.is_symlink():
                continue  # a folder entry (design_00/) is replaced as a whole
            _check_file(entry, option)
        return
    if path.is_symlink():
        raise _refuse(option, path, "it is a broken symbolic link")
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise _refuse(option, path, f"{ancestor} is a file, not a folder")
    _probe(ancestor, option, path)


def _owned_entry(folder: FolderOutput, path: Path) -> str | None:
    """The entry of ``folder`` that ``path`` is or lies in, if the run writes that entry."""
    base, target = _real(folder.path), _real(path)
    if target == base or not target.is_relative_to(base):
        return None
    entry = target.relative_to(base).parts[0]
    return entry if folder.owns(entry) else None


def _check_shared(outputs: Mapping[str, Path | FolderOutput]) -> None:
    """Two outputs of one command never share a file (see the module docstring)."""
    items = list(outputs.items())
    for k, (option_a, a) in enumerate(items):
        for option_b, b in items[k + 1 :]:
            if isinstance(a, Path) and isinstance(b, Path):
                if _same(a, b):
                    raise _refuse(
                        option_b,
                        b,
                        f"{option_a} {a} is the same file; give each output its own path",
                    )
                continue
            if isinstance(a, FolderOutput) and isinstance(b, FolderOutput):
                if _same(a.path, b.path):
                    shared = sorted(
                        name for name in (*a.names, *b.names) if a.owns(name) and b.owns(name)
                    )
                    if shared:
                        raise _refuse(
                            option_b, b.path, f"{option_a} writes {shared[0]} into the same folder"
                        )
                    continue
                for (opt_x, x), (_opt_y, y) in (
                    ((option_a, a), (option_b, b)),
                    ((option_b, b), (option_a, a)),
                ):
                    entry = _owned_entry(x, y.path)
                    if entry is not None:
                        raise _refuse(
                            opt_x,
                            x.path,
                            f"it would replace {entry}, which holds {_opt_y} {y.path}",
                        )
                continue
            (file_option, file), (folder_option, folder) = (
                ((option_a, a), (option_b, b))
                if isinstance(a, Path)
                else ((option_b, b), (option_a, a))
            )
            assert isinstance(file, Path) and isinstance(folder, FolderOutput)
            entry = _owned_entry(folder, file)
            if entry is not None or _same(file, folder.path):
                raise _refuse(
                    file_option, file, f"{folder_option} {folder.path} writes {entry or 'there'}"
                )


def check_outputs(
    outputs: Mapping[str, Path | FolderOutput | None], inputs: Inputs | None = None
) -> None:
    """Check every output of a command together, before any computing; the one rule of this module.

    Args:
        outputs: Output option (``--csv``, ``--out``) -> its file path, its :class:`FolderOutput`,
            or None when not given.
        inputs: The command's input files, option -> path (None: not given)
            (:func:`leg_pin.cli._options.input_files`).

    Raises:
        OutputPathError: One line naming the option, the path and why: a file output that cannot
            be written or replaced, a folder that cannot be created or written, two outputs that
            share a file, an input that is an output or lies in what a folder output replaces.
    """
    given = {option: value for option, value in outputs.items() if value is not None}
    for option, value in given.items():
        if isinstance(value, FolderOutput):
            _check_folder(value, option)
        else:
            _check_file(Path(value), option)
    _check_shared({o: (v if isinstance(v, FolderOutput) else Path(v)) for o, v in given.items()})
    for name, source in (inputs or {}).items():
        if source is None:
            continue
        source = Path(source)
        for option, value in given.items():
            if isinstance(value, FolderOutput):
                entry = _owned_entry(value, source)
                if entry is not None and _same(value.path / entry, source):
                    raise _refuse(
                        option, value.path, f"it would overwrite {entry}, the input {name} {source}"
                    )
                if entry is not None:
                    raise _refuse(
                        option,
                        value.path,
                        f"the input {name} {source} lies in {entry}, which this run replaces; "
                        "copy it elsewhere first",
                    )
            elif _same(Path(value), source):
                raise _refuse(
                    option,
                    Path(value),
                    f"it is the input {name} {source}; refusing to overwrite an input",
                )
