"""What an MJCF file expands to, bounded before MuJoCo or Pinocchio reads it (private helper).

MuJoCo's compile is C code that cannot be interrupted from Python, and a small file can ask it
for unbounded work: a 16 kB file with ``<replicate count="200000000">`` kept it compiling for
over 240 s. :func:`check_mjcf` reads the file (and, for MuJoCo, every file it ``<include>``-s,
as MuJoCo resolves them: relative to the main file's folder, each at most once) with the safe
XML reader (:mod:`leg_pin._util.xml`: no DOCTYPE, no entities, no network) and counts what the
compile would build, each element weighted by the product of the ``<replicate>`` counts around
it. It refuses, with one line naming the limit and the value, a file that goes over any of:

* the include depth :data:`MAX_INCLUDE_DEPTH`, the files :data:`MAX_MJCF_FILES`, their bytes
  together ``max_bytes`` (``MAX_MJCF_BYTES`` of :mod:`leg_pin.loaders.mujoco`);
* the element nesting :data:`MAX_NESTING` (MuJoCo's XML reader stops at 500; Pinocchio's parser
  takes 1.3 s on a chain of 400 bodies, 19 s on 600);
* the product of nested replicate counts :data:`MAX_REPLICATE`, and once expanded (replicates,
  ``<composite>`` and ``<flexcomp>`` grids) the elements :data:`MAX_ELEMENTS`, bodies
  :data:`MAX_BODIES` (MuJoCo compiles 2 000 bodies in 0.1 s, 20 000 in 6.2 s) and geoms
  :data:`MAX_GEOMS`;
* a texture's or height field's cells :data:`MAX_CELLS`, and each ``<size>`` attribute
  :data:`SIZE_LIMITS` (``nuserdata`` or ``nkey`` of 1e9 also kept MuJoCo busy without end).

``<model>`` assets (MJCF files that ``<attach>`` copies in) are refused: their copies would
escape the count. Asset files (meshes, textures, height fields) are not read here: decoding them
is bounded by the compile's time limit (:mod:`leg_pin.loaders._mjcf_compile`).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from .._util.text import read_text_file, shorten
from .._util.xml import parse_xml
from ..errors import ModelFileError

#: Deepest chain of ``<include>`` below the main file.
MAX_INCLUDE_DEPTH = 8
#: Most MJCF files read for one model (the main file and every file it includes).
MAX_MJCF_FILES = 64
#: Deepest element nesting, through includes.
MAX_NESTING = 100
#: Largest product of the counts of nested ``<replicate>`` elements (copies of the innermost
#: content).
MAX_REPLICATE = 2_000
#: Most elements once replicates and generated grids are expanded (the quadruped's scene: 514).
MAX_ELEMENTS = 50_000
#: Most bodies once expanded (the quadruped: 65).
MAX_BODIES = 2_000
#: Most geoms once expanded (the quadruped: 108).
MAX_GEOMS = 5_000
#: Most cells of one texture (width x height, 6 width^2 for a cube) or height field (nrow x ncol).
MAX_CELLS = 2**24
#: Largest value of each ``<size>`` attribute (``memory`` in bytes; ``nuser_*``: each prefix).
SIZE_LIMITS: dict[str, int] = {
    "memory": 2**30,
    "njmax": 100_000,
    "nconmax": 100_000,
    "nstack": 2**27,
    "nuserdata": 2**20,
    "nkey": 10_000,
    "nuser_": 1_000,
}
#: MuJoCo's suffixes of ``<size memory>`` (powers of 1024).
_MEMORY_UNITS = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40, "P": 2**50, "E": 2**60}
_MEMORY = re.compile(r"\s*(\d+(?:\.\d*)?)\s*([KMGTPE]?)\s*", re.IGNORECASE)
_WHOLE = re.compile(r"\s*\+?\d{1,30}\s*")


@dataclass
class MjcfTally:
    """What an MJCF model expands to (see the module docstring).

    Attributes:
        files: MJCF files read (the main file and its includes).
        bytes: Their bytes together.
        elements: Elements once replicates and generated grids are expanded.
        bodies: Bodies once expanded.
        geoms: Geoms once expanded.
    """

    files: int = 0
    bytes: int = 0
    elements: int = 0
    bodies: int = 0
    geoms: int = 0
    seen: set[Path] = field(default_factory=set, repr=False)


def _refuse(where: str, what: str, limit: object) -> ModelFileError:
    """One line: the file, what it asks for (with the value), the limit."""
    return ModelFileError(f"{where}: {what}, over the limit of {limit}")


def _whole(where: str, tag: str, name: str, text: str) -> int:
    """An attribute that must be a whole number >= 0 (or a ModelFileError naming it)."""
    if not _WHOLE.fullmatch(text):
        raise ModelFileError(f"{where}: <{tag} {name}={shorten(text)!r}> is not a whole number")
    return int(text)


def _product(where: str, tag: str, name: str, text: str) -> int:
    """The product of a list of whole numbers (``count="10 10 1"``)."""
    parts = text.split() or [text]
    return math.prod(_whole(where, tag, name, part) for part in parts)


def _memory_bytes(where: str, text: str) -> float:
    """``<size memory>`` in bytes (a number with an optional K, M, G, T, P or E suffix)."""
    match = _MEMORY.fullmatch(text)
    if not match:
        raise ModelFileError(
            f"{where}: <size memory={shorten(text)!r}> is not a number of bytes (K, M, G, ...)"
        )
    return float(match[1]) * _MEMORY_UNITS[match[2].upper()]


def _check_size(where: str, attrs: dict[str, str]) -> None:
    """Each ``<size>`` attribute within :data:`SIZE_LIMITS` (-1: MuJoCo's default, computed)."""
    for name, text in attrs.items():
        key = "nuser_" if name.startswith("nuser_") else name
        if key not in SIZE_LIMITS or text.strip() == "-1":
            continue  # MuJoCo refuses an attribute it does not know
        value = _memory_bytes(where, text) if key == "memory" else _whole(where, "size", name, text)
        if value > SIZE_LIMITS[key]:
            raise _refuse(where, f"<size {name}={shorten(text.strip())!r}>", SIZE_LIMITS[key])


def _check_cells(where: str, tag: str, attrs: dict[str, str]) -> None:
    """A texture's or height field's cells within :data:`MAX_CELLS`."""
    if tag == "texture":
        width = _whole(where, tag, "width", attrs.get("width", "0"))
        height = _whole(where, tag, "height", attrs.get("height", "0"))
        cells = max(
            width * height, 6 * width * width if attrs.get("type") in ("cube", "skybox") else 0
        )
    else:
        cells = _whole(where, tag, "nrow", attrs.get("nrow", "0")) * _whole(
            where, tag, "ncol", attrs.get("ncol", "0")
        )
    if cells > MAX_CELLS:
        raise _refuse(where, f"a <{tag}> of {cells} cells", MAX_CELLS)


class _Walk:
    """One model's files walked in MuJoCo's order, counting into a :class:`MjcfTally`."""

    def __init__(self, main: Path, max_bytes: int, follow_includes: bool) -> None:
        self.folder = main.parent
        self.max_bytes = max_bytes
        self.follow = follow_includes
        self.tally = MjcfTally()

    def file(self, path: Path, text: str, depth: int, factor: int, nesting: int) -> None:
        """Count one file's elements.

        ``factor``: copies of it, ``nesting``: depth of its root element.
        """
        where = str(path)
        tally = self.tally
        tally.files += 1
        tally.bytes += len(text.encode())
        if tally.bytes > self.max_bytes:
            raise _refuse(
                where,
                f"the MJCF files hold {tally.bytes} bytes together",
                f"{self.max_bytes} bytes",
            )
        tally.seen.add(path.resolve())
        stack: list[tuple[str, int]] = []  # (tag, copies) of the open elements

        def start(tag: str, attrs: dict[str, str]) -> None:
            copies = stack[-1][1] if stack else factor
            parent = stack[-1][0] if stack else ""
            if nesting + len(stack) > MAX_NESTING:
                raise _refuse(
                    where, f"<{tag}> is nested {nesting + len(stack)} elements deep", MAX_NESTING
                )
            self.element(where, tag, parent, attrs, copies)
            if tag == "replicate":
                copies *= _whole(where, tag, "count", attrs.get("count", "1"))
                if copies > MAX_REPLICATE:
                    raise _refuse(
                        where, f"<replicate> counts multiply to {copies} copies", MAX_REPLICATE
                    )
            stack.append((tag, copies))
            if tag == "include" and self.follow:
                self.include(where, attrs.get("file"), depth + 1, copies, nesting + len(stack) - 1)

        def end(tag: str) -> None:
            stack.pop()

        parse_xml(text, where, "an MJCF file", start, end)

    def element(
        self, where: str, tag: str, parent: str, attrs: dict[str, str], copies: int
    ) -> None:
        """Count one element (``copies`` times) and check what it asks MuJoCo to build."""
        tally = self.tally
        grid = (
            _product(where, tag, "count", attrs.get("count", "1"))
            if tag in ("composite", "flexcomp")
            else 0
        )
        tally.elements += copies * (1 + grid)
        tally.bodies += copies * ((tag == "body") + grid)
        tally.geoms += copies * ((tag == "geom") + grid)
        for what, value, limit in (
            ("elements", tally.elements, MAX_ELEMENTS),
            ("bodies", tally.bodies, MAX_BODIES),
            ("geoms", tally.geoms, MAX_GEOMS),
        ):
            if value > limit:
                raise _refuse(where, f"the model expands to {value} {what}", limit)
        if tag in ("texture", "hfield"):
            _check_cells(where, tag, attrs)
        elif tag == "size":
            _check_size(where, attrs)
        elif tag == "model" and parent == "asset":
            raise ModelFileError(
                f"{where}: has a <model> asset ({shorten(attrs.get('file', '?'))!r}): "
                "leg_pin does not load models "
                "that <attach> other MJCF files: merge them into one file or <include> it"
            )

    def include(self, where: str, name: str | None, depth: int, copies: int, nesting: int) -> None:
        """Walk an included file (resolved as MuJoCo does: from the main file's folder)."""
        if name is None:
            return  # MuJoCo refuses an include without a file
        if depth > MAX_INCLUDE_DEPTH:
            raise _refuse(where, f"includes {shorten(name)!r} at depth {depth}", MAX_INCLUDE_DEPTH)
        path = self.folder / name
        if path.resolve() in self.tally.seen:
            raise ModelFileError(
                f"{where}: includes {shorten(name)!r} again (MuJoCo includes a file once)"
            )
        if self.tally.files + 1 > MAX_MJCF_FILES:
            raise _refuse(
                where,
                f"includes {shorten(name)!r}, MJCF file number {self.tally.files + 1}",
                MAX_MJCF_FILES,
            )
        text = read_text_file(path, "included MJCF file", ModelFileError, self.max_bytes)
        self.file(path, text, depth, copies, nesting)


def check_mjcf(path: Path, text: str, max_bytes: int, *, follow_includes: bool = True) -> MjcfTally:
    """Refuse an MJCF model that expands beyond the limits of the module docstring.

    Args:
        path: The main MJCF file (includes are resolved from its folder).
        text: Its text, already read (at most ``max_bytes`` bytes).
        max_bytes: Most bytes of the main file and its includes together [bytes].
        follow_includes: Read and count the included files (MuJoCo); False: count the
            ``<include>`` elements only (Pinocchio's parser, which does not follow them).

    Returns:
        What the model expands to.

    Raises:
        ModelFileError: A limit is broken (one line naming it and the value), an included file
            is missing, included twice or not text, or a file is not well-formed XML.
    """
    walk = _Walk(Path(path), max_bytes, follow_includes)
    walk.file(Path(path), text, 0, 1, 1)
    return walk.tally
