"""A strict YAML reader for the project's small configuration files (parameters, loop sidecars).

PyYAML's safe loader (no ``!!python`` tags, no code run), narrowed further: such files need no
anchors, aliases or merge keys, so they are refused (no alias bomb can be built); a duplicated key
is refused instead of the last one winning; keys must be strings; nesting is limited to
:data:`MAX_DEPTH` levels and the file to :data:`MAX_BYTES` bytes. Every problem becomes one line
naming the file, the problem and its line and column.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Hashable
from pathlib import Path
from typing import Any

import yaml
from yaml.constructor import ConstructorError
from yaml.events import AliasEvent, CollectionStartEvent, ScalarEvent
from yaml.nodes import MappingNode, Node, ScalarNode

from ..errors import LegPinFileError
from .text import read_text_file, short_repr

#: Largest YAML file read [bytes] (the packaged parameter file has about 4 kB).
MAX_BYTES = 256 * 1024
#: Deepest nesting of mappings and lists accepted (the parameter file uses 3).
MAX_DEPTH = 16
_MERGE_TAG = "tag:yaml.org,2002:merge"


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader without anchors, aliases, merge keys, duplicate/non-string keys, deep nesting."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Node | None, index: Any) -> Node | None:
        event: Any = self.peek_event()
        mark: Any = event.start_mark
        if isinstance(event, AliasEvent):
            raise ConstructorError(None, None, "aliases (*name) are not allowed", mark)
        if isinstance(event, (ScalarEvent, CollectionStartEvent)) and event.anchor is not None:
            raise ConstructorError(None, None, "anchors (&name) are not allowed", mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise ConstructorError(None, None, f"nesting deeper than {MAX_DEPTH} levels", mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Hashable, Any]:
        if not isinstance(node, MappingNode):
            raise ConstructorError(None, None, "expected a mapping", node.start_mark)
        mapping: dict[Hashable, Any] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE_TAG:
                raise ConstructorError(
                    None, None, "merge keys (<<) are not allowed", key_node.start_mark
                )
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, str):
                raise ConstructorError(
                    None, None, f"key {short_repr(key)} is not a string", key_node.start_mark
                )
            if key in mapping:
                raise ConstructorError(
                    None, None, f"duplicate key {short_repr(key)}", key_node.start_mark
                )
            mapping[key] = self.construct_object(value_node, deep=deep)
        return mapping

    def construct_yaml_int(self, node: ScalarNode) -> int:
        try:
            return super().construct_yaml_int(node)
        except ValueError:
            # more digits than Python converts (4300), or a malformed one (``!!int 1_0x``)
            problem = (
                "integer with too many digits"
                if _too_many_digits(node.value)
                else f"not an integer: {short_repr(node.value)}"
            )
            raise ConstructorError(None, None, problem, node.start_mark) from None


_StrictLoader.add_constructor("tag:yaml.org,2002:int", _StrictLoader.construct_yaml_int)


def _too_many_digits(text: str) -> bool:
    """Whether ``text`` holds a run of more decimal digits than ``int()`` converts.

    The limit is ``sys.get_int_max_str_digits``.

    The condition itself, so that the error need not be told by its message; 0 (or a Python
    without the limit) means no limit.
    """
    limit = getattr(sys, "get_int_max_str_digits", lambda: 0)()
    return bool(limit) and re.search(rf"\d{{{limit + 1},}}", text.replace("_", "")) is not None


def _one_line(exc: yaml.YAMLError) -> str:
    """A YAML error as one short line: what went wrong and where (1-based line and column)."""
    if isinstance(exc, yaml.MarkedYAMLError):
        parts = [p for p in (exc.context, exc.problem) if p]
        text = ": ".join(" ".join(p.split()) for p in parts) or type(exc).__name__
        mark = exc.problem_mark or exc.context_mark
        if mark is not None:
            text += f" (line {mark.line + 1}, column {mark.column + 1})"
    else:
        text = " ".join(str(exc).split())
    return text if len(text) <= 200 else text[:197] + "..."


def parse_strict_yaml(text: str, source: str, error: type[LegPinFileError]) -> Any:
    """Parse YAML text with the strict rules of this module.

    Args:
        text: The YAML text.
        source: Name of the file, for messages.
        error: Exception class raised on every problem.

    Returns:
        The document: mappings, lists, strings, numbers, booleans, ``None``.

    Raises:
        LegPinFileError: (of class ``error``) one line
            ``<source>: not valid YAML: <problem> (line L, column C)``.
    """
    loader = None
    try:
        loader = _StrictLoader(text)
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        raise error(f"{source}: not valid YAML: {_one_line(exc)}") from None
    except RecursionError:  # not expected with the depth limit; never let it escape
        raise error(f"{source}: not valid YAML: nesting too deep") from None
    except (ValueError, TypeError, OverflowError) as exc:
        # a scalar PyYAML's safe constructors cannot convert (``2001-02-30``, ``!!float abc``)
        raise error(
            f"{source}: not valid YAML: a value cannot be read ({short_repr(str(exc))})"
        ) from None
    finally:
        if loader is not None:
            loader.dispose()


def load_strict_yaml(path: str | Path, what: str, error: type[LegPinFileError]) -> Any:
    """Read a YAML file (at most :data:`MAX_BYTES`, UTF-8 text) and parse it strictly.

    Args:
        path: The file.
        what: What the file is, for messages (e.g. ``"loop sidecar"``).
        error: Exception class raised on every problem.

    Returns:
        The document (see :func:`parse_strict_yaml`).

    Raises:
        LegPinFileError: (of class ``error``) unreadable, too large, binary or not UTF-8, or not
            valid strict YAML.
    """
    text = read_text_file(path, what, error, MAX_BYTES)
    return parse_strict_yaml(text, str(path), error)
