"""One XML reader for the model files: expat with DTDs and entities refused, no external access.

A DOCTYPE (the door to entity expansion and external entities) is refused outright, parameter
entities are never parsed, and malformed XML is a :class:`~leg_pin.errors.ModelFileError` naming
the file and expat's position.
"""

from __future__ import annotations

import xml.parsers.expat
from collections.abc import Callable
from typing import Any

from ..errors import ModelFileError


def parse_xml(
    text: str | bytes,
    where: str,
    kind: str,
    start: Callable[[str, dict[str, str]], None],
    end: Callable[[str], None] | None = None,
) -> None:
    """Parse ``text`` with expat, calling ``start`` (and ``end``) for every element.

    Args:
        text: The XML text (or its bytes).
        where: The file, for messages.
        kind: What the file is, for the DOCTYPE message (e.g. ``"a URDF"``, ``"an MJCF file"``).
        start: Called with each element's tag and attributes.
        end: Called with each element's tag at its end, if given.

    Raises:
        ModelFileError: The text has a DOCTYPE, or is not well-formed XML.
    """

    def refuse_dtd(*args: Any) -> None:
        raise ModelFileError(f"{where}: has a DOCTYPE: DTDs and entities are not allowed in {kind}")

    parser = xml.parsers.expat.ParserCreate()
    parser.StartElementHandler = start
    if end is not None:
        parser.EndElementHandler = end
    parser.StartDoctypeDeclHandler = refuse_dtd
    parser.EntityDeclHandler = refuse_dtd
    parser.SetParamEntityParsing(xml.parsers.expat.XML_PARAM_ENTITY_PARSING_NEVER)
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise ModelFileError(f"{where}: not well-formed XML: {exc}") from None
