"""The API reference's pages (``docs/api/*.md``) document each package completely and open with what
a user calls first.

* Each ``::: package`` block of a package that declares ``__all__`` lists its members in the order
  shown (``options: members:``): exactly the names of ``__all__``, each once, so a new public name
  cannot be left out of the reference, and the order is the page's, not the alphabet's (which puts
  error classes and result dataclasses first).
* The first member shown is a function or a class that is neither an exception nor a dataclass.
* The page opens with a short summary table (2 to 8 rows: a linked name, one line), every name of it
  documented on the same page.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import re
from pathlib import Path

import pytest
import yaml
from helpers import REPO

API = REPO / "docs" / "api"
PAGES = sorted(p for p in API.glob("*.md") if p.stem != "index")

#: ``::: name`` and its indented options (a YAML block).
_BLOCK = re.compile(r"^::: (?P<name>\S+)\n(?P<options>(?:[ ]{4}.*\n?)*)", flags=re.M)
#: A summary table row: ``| [`name`][target], ... | what |``.
_ROW = re.compile(r"^\| (?P<names>\[`[^|]+) \| (?P<what>[^|]+) \|$", flags=re.M)


def blocks(page: Path) -> list[tuple[str, dict]]:
    """The page's ``:::`` blocks: (object path, options)."""
    found = []
    for match in _BLOCK.finditer(page.read_text(encoding="utf-8")):
        options = yaml.safe_load(match.group("options")) if match.group("options").strip() else {}
        found.append((match.group("name"), (options or {}).get("options", {})))
    return found


def ids(pages: list[Path]) -> list[str]:
    return [p.name for p in pages]


@pytest.mark.parametrize("page", PAGES, ids=ids(PAGES))
def test_each_block_lists_exactly_the_public_names(page):
    for name, options in blocks(page):
        module = importlib.import_module(name)
        public = getattr(module, "__all__", None)
        if public is None:  # leg_pin.errors: every class of the module, in source order
            assert "members" not in options, name
            continue
        members = options.get("members")
        assert isinstance(members, list), f"{page.name}: {name} lists no members"
        assert len(members) == len(set(members)), f"{page.name}: {name} lists a name twice"
        assert sorted(members) == sorted(public), (
            f"{page.name}: {name}: missing {sorted(set(public) - set(members))}, "
            f"not public {sorted(set(members) - set(public))}"
        )


@pytest.mark.parametrize("page", PAGES, ids=ids(PAGES))
def test_the_first_member_is_something_to_call(page):
    for name, options in blocks(page):
        if "members" not in options:
            continue
        first = getattr(importlib.import_module(name), options["members"][0])
        assert inspect.isfunction(first) or (
            inspect.isclass(first)
            and not issubclass(first, BaseException)
            and not dataclasses.is_dataclass(first)
        ), f"{page.name}: {name} opens with {options['members'][0]}"


@pytest.mark.parametrize("page", PAGES, ids=ids(PAGES))
def test_the_page_opens_with_a_summary_table(page):
    text = page.read_text(encoding="utf-8")
    head = text[: text.index("\n::: ")]
    rows = _ROW.findall(head)
    assert 2 <= len(rows) <= 8, f"{page.name}: {len(rows)} summary rows"
    documented = {
        f"{name}.{member}"
        for name, options in blocks(page)
        for member in options.get("members") or dir(importlib.import_module(name))
    }
    for names, what in rows:
        targets = re.findall(r"\]\[([\w.]+)\]", names)
        assert targets, f"{page.name}: a summary row links nothing: {names}"
        assert set(targets) <= documented, f"{page.name}: {targets} not on the page"
        assert what.strip() and "\n" not in what, f"{page.name}: {names}"
