"""Reading small input files as text, and showing user-supplied values in error messages.

:func:`read_text_file` reads at most a given number of bytes and refuses binary or non-UTF-8
content with a clear message (a UTF-8 byte-order mark is accepted and dropped).
:func:`short_repr` shows a value in an error message in bounded space, however large the value.
"""

from __future__ import annotations

import reprlib
from pathlib import Path

from ..errors import LegPinFileError

#: Longest text :func:`short_repr` returns [characters].
SHORT_REPR_CHARS = 60

_REPR = reprlib.Repr()
_REPR.maxstring = SHORT_REPR_CHARS
_REPR.maxother = SHORT_REPR_CHARS
_REPR.maxlong = 40
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 4
_REPR.maxlevel = 2


def short_repr(value: object, limit: int = SHORT_REPR_CHARS) -> str:
    """``repr(value)`` cut to about ``limit`` characters, without walking all of a large value.

    Args:
        value: Any value (a huge integer, a deep list, a long string, ...).
        limit: Longest result [characters].

    Returns:
        The shortened representation (``...`` marks a cut).
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        return f"<integer of about {int((value.bit_length() - 1) * 0.30103) + 1} digits>"
    try:
        text = _REPR.repr(value)
    except Exception:  # a repr that fails must not hide the error being reported
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def shorten(text: str, limit: int = SHORT_REPR_CHARS) -> str:
    """``text`` cut to at most ``limit`` characters (``...`` marks a cut).

    Args:
        text: Any text (a key name, a message).
        limit: Longest result [characters].

    Returns:
        The text, shortened if needed.
    """
    return text if len(text) <= limit else text[: limit - 3] + "..."


def read_text_file(
    path: str | Path, what: str, error: type[LegPinFileError], max_bytes: int
) -> str:
    """Read a UTF-8 text file of at most ``max_bytes`` bytes.

    Args:
        path: The file.
        what: What the file is, for messages (e.g. ``"parameter file"``).
        error: Exception class raised on every problem.
        max_bytes: Largest accepted file size [bytes]; only that much (+1) is ever read.

    Returns:
        The text, without a leading byte-order mark.

    Raises:
        LegPinFileError: (of class ``error``) the file cannot be read, is larger than
            ``max_bytes``, holds a NUL byte (binary) or is not valid UTF-8; the message names the
            file and the offset of the first bad byte.
    """
    path = Path(path)
    try:
        with path.open("rb") as handle:
            data = handle.read(max_bytes + 1)
    except OSError as exc:
        raise error(f"cannot read {what} {path}: {exc.strerror or exc}") from exc
    if len(data) > max_bytes:
        raise error(f"{what} {path} is larger than the limit of {max_bytes} bytes")
    nul = data.find(b"\0")
    if nul >= 0:
        raise error(f"{what} {path} is binary, not text (NUL byte at offset {nul})")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error(
            f"{what} {path} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})"
        ) from None
