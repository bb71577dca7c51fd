"""CITATION.cff describes this release of leg_pin, and its entry for the paper is the one that
docs/paper.md ("Source") explains: the devised title, and no fact the paper's text does not give.
"""

from __future__ import annotations

import sys

import yaml
from helpers import REPO

if sys.version_info >= (3, 11):
    import tomllib
else:  # hatchling (the test extra) brings tomli on Python 3.10
    import tomli as tomllib

CITATION = yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def test_the_citation_file_describes_this_release():
    assert CITATION["cff-version"] == "1.2.0"
    assert CITATION["title"] == "leg_pin"
    assert CITATION["type"] == "software"
    assert CITATION["message"]
    assert CITATION["version"] == PROJECT["version"]
    assert CITATION["license"] == PROJECT["license"]["text"]
    assert CITATION["authors"] == [{"name": "leg_pin developers"}]


def test_the_papers_entry_is_the_one_docs_paper_md_explains():
    paper_md = (REPO / "docs" / "paper.md").read_text(encoding="utf-8")
    [paper] = CITATION["references"]
    assert paper["type"] in {"article", "generic"}
    assert paper["title"] in paper_md
    # The text gives none of these; an entry for one would be invented.
    assert not {"doi", "journal", "year", "volume", "issue", "pages", "start", "end"} & set(paper)


def test_the_sdist_ships_the_citation_file():
    from hatchling.builders.sdist import SdistBuilder

    shipped = {f.distribution_path for f in SdistBuilder(str(REPO)).recurse_included_files()}
    assert "README.md" in shipped  # the listing works
    assert "CITATION.cff" in shipped
