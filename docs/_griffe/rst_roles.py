"""A griffe extension for the API reference: the docstrings' Sphinx roles shown as code.

The docstrings are Google style with Sphinx cross-reference roles (``:class:`~leg_pin.x.Y```,
``:func:`f```, ``:mod:`leg_pin.x```), which Markdown would show as literal text. Each role becomes a
code span of the name it shows (``~`` keeps the last component, as in Sphinx). mkdocs.yml loads it
as ``docs/_griffe/rst_roles.py:SphinxRoles``; ``exclude_docs`` keeps the file out of the site.
"""

from __future__ import annotations

import re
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


class SphinxRoles(griffe.Extension):
    """Rewrite the Sphinx roles of every docstring griffe loads."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        """Rewrite the docstring of one loaded object.

        Args:
            obj: The module, class, function or attribute just loaded.
            **kwargs: The rest of griffe's hook arguments (unused).
        """
        if obj.docstring is not None:
            obj.docstring.value = sphinx_roles_as_code(obj.docstring.value)
