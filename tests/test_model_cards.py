"""The model folders are what robot_descriptions.py and MuJoCo Menagerie expect: a licence, a README
beside the files naming each of them, and snippets that run from the folder itself."""

from __future__ import annotations

import re

import pytest
from helpers import REPO, code_blocks, printed_lines, run_snippet, snippet_folder

FOLDERS = ("urdf", "mjcf")
BLOCKS = [
    (folder, line, code)
    for folder in FOLDERS
    for line, code in code_blocks(REPO / folder / "README.md", "python")
]


def test_the_licence_is_the_packages():
    declared = re.search(
        r'^license = \{ text = "([^"]+)" \}$', (REPO / "pyproject.toml").read_text(), re.M
    ).group(1)
    licence = (REPO / "LICENSE").read_text()
    assert declared == "BSD-3-Clause" and licence.startswith("BSD 3-Clause License\n")
    assert "Redistribution and use in source and binary forms" in licence


@pytest.mark.parametrize("folder", FOLDERS)
def test_each_model_folder_has_a_card_naming_its_files(folder):
    card = (REPO / folder / "README.md").read_text(encoding="utf-8")
    files = sorted(p.name for p in (REPO / folder).iterdir() if p.name != "README.md")
    assert files and [name for name in files if f"`{name}`" not in card and name not in card] == []
    for words in ("Frames and units", "Licence", "How the files are made", "../LICENSE"):
        assert words in card, f"{folder}/README.md: no {words!r}"
    assert ".png" in card  # a picture rendered from the model


def test_the_cards_have_snippets():
    assert {folder for folder, _, _ in BLOCKS} == set(FOLDERS)
    assert all(printed_lines(code) for _, _, code in BLOCKS)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return snippet_folder(tmp_path_factory.mktemp("cards"))


@pytest.mark.parametrize(
    ("folder", "line", "code"), BLOCKS, ids=[f"{f}/README.md:{n}" for f, n, _ in BLOCKS]
)
def test_card_block_runs_from_its_folder(folder, line, code, workdir):
    script = workdir / folder / f"block_{line}.py"
    script.write_text(code, encoding="utf-8")
    run_snippet(script, f"{folder}/README.md:{line}")
