"""Atomic file writes: a temporary file in the destination folder, then a rename, so a reader
never sees a half-written file and a failed write leaves the old file (or nothing) behind."""

from __future__ import annotations

import io
import os
import tempfile
from pathlib import Path

from .errors import LegPinError


def _file_mode() -> int:
    """Permissions of a newly created file under the process umask (mkstemp would give 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` (text or bytes) to ``path`` through a temporary file, then rename.

    Args:
        path: Destination file; its folder must exist.
        data: File content; ``str`` is written as UTF-8 text.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, _file_mode())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_figure(figure, path: str | Path, dpi: int = 100) -> None:
    """Save a matplotlib figure as PNG atomically (rendered in memory, then written and renamed).

    Args:
        figure: A matplotlib figure.
        path: Destination PNG; its folder must exist.
        dpi: Resolution [dots per inch].

    Raises:
        LegPinError: The destination folder does not exist.
    """
    path = Path(path)
    if not path.parent.is_dir():
        raise LegPinError(f"output folder {path.parent} does not exist")
    buffer = io.BytesIO()
    # zlib level 1: files ~20 % larger than the default level 6, encoded several times faster
    figure.savefig(buffer, dpi=dpi, format="png", pil_kwargs={"compress_level": 1})
    write_atomic(path, buffer.getvalue())
