"""A griffe extension for the API reference: the docstrings' reST markup shown as Markdown.

The docstrings are Google style with Sphinx cross-reference roles (``:class:`~leg_pin.x.Y```,
``:func:`f```, ``:mod:`leg_pin.x```), which Markdown would show as literal text. Each role becomes a
code span of the name it shows (``~`` keeps the last component, as in Sphinx). A reST literal block
(a paragraph ending in ``::``, then an indented block) becomes a fenced code block, Python
highlighted where it parses as Python, and the ``::`` a colon. mkdocs.yml loads it as
``docs/_griffe/rst_roles.py:SphinxRoles``; ``exclude_docs`` keeps the file out of the site.
"""

from __future__ import annotations

import ast
import re
import textwrap
from typing import Any

import griffe

#: ``:role:`target``` (optionally ``~target`` or ``text <target>``).
_ROLE = re.compile(
    r":(?:py:)?(?:class|func|meth|mod|data|attr|exc|obj|const|type):`(?P<target>[^`]+)`"
)


def _shown(match: re.Match[str]) -> str:
    target = match.group("target").strip()
    explicit = re.fullmatch(r"(?P<text>.+?)\s*<[^>]+>", target)
    if explicit:
        return f"`{explicit.group('text')}`"
    if target.startswith("~"):
        target = target[1:].rsplit(".", 1)[-1]
    return f"`{target}`"


def sphinx_roles_as_code(text: str) -> str:
    """The docstring text with every Sphinx role replaced by a code span.

    Args:
        text: A docstring.

    Returns:
        The same text, ``:class:`~a.b.C``` written as `` `C` ``.
    """
    return _ROLE.sub(_shown, text)


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def _fence(lines: list[str], indent: int) -> list[str]:
    """A dedented block as a fence at ``indent`` spaces, Python if it parses as Python."""
    body = textwrap.dedent("\n".join(lines)).strip("\n")
    try:
        ast.parse(body)
        language = "python" if re.search(r"[(=]|\bimport\b", body) else "text"
    except SyntaxError:
        language = "text"
    pad = " " * indent
    code = [f"{pad}{line}" if line else "" for line in body.splitlines()]
    return [f"{pad}```{language}", *code, f"{pad}```"]


def literal_blocks_fenced(text: str) -> str:
    """The docstring text with every reST literal block (``::``) as a fenced code block.

    The block is the run of lines indented as deep as its first line (blank lines inside it
    kept). Its fence is indented as the paragraph's text (past a list marker), rounded up to a
    multiple of four spaces (a list item's content in Python-Markdown), so a block inside a list
    item stays in the item.

    Args:
        text: A docstring.

    Returns:
        The same text, ``Usage::`` and its indented block written as ``Usage:`` and a fence.
    """
    lines, out, i = text.split("\n"), [], 0
    while i < len(lines):
        line = lines[i]
        j = i + 2  # the block's first line, after one blank line
        opens = line.rstrip().endswith("::") and i + 2 < len(lines) and not lines[i + 1].strip()
        if not opens or _indent(lines[j]) <= _indent(line) or not lines[j].strip():
            out.append(line)
            i += 1
            continue
        depth, k = _indent(lines[j]), j
        while k < len(lines) and (not lines[k].strip() or _indent(lines[k]) >= depth):
            k += 1
        while not lines[k - 1].strip():  # trailing blank lines stay outside the block
            k -= 1
        text_part = line.rstrip()[:-2].rstrip()
        out += [f"{text_part}:", ""] if text_part.strip() else []
        content = re.match(r" *(?:(?:\d+\.|[*+-]) +)?", line).end()  # a list item's text
        out += _fence(lines[j:k], -(-content // 4) * 4)
        i = k
    return "\n".join(out)


class SphinxRoles(griffe.Extension):
    """Rewrite the reST markup (roles, literal blocks) of every docstring griffe loads."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        """Rewrite the docstring of one loaded object.

        Args:
            obj: The module, class, function or attribute just loaded.
            **kwargs: The rest of griffe's hook arguments (unused).
        """
        if obj.docstring is not None:
            obj.docstring.value = literal_blocks_fenced(sphinx_roles_as_code(obj.docstring.value))
