"""The documentation site (``mkdocs.yml``, ``docs/``) builds with warnings as errors, and its pages
are true.

* ``mkdocs build --strict`` into a temporary folder: a broken link or anchor, a page missing from
  the navigation, or a docstring the API reference cannot render (a parameter documented that the
  function does not have, say) fails the build.
* Every ```python block of a page runs: the blocks of one page in order, in one fresh interpreter
  (a tutorial's later blocks use what its earlier ones made), from a temporary folder holding a copy
  of the repository's ``urdf/`` and ``mjcf/``; a ``# prints: TEXT`` comment is checked against the
  output, in order.
* Every ``leg-pin ...`` command of a page's ```bash blocks is parsed by the command line's own
  parser: it names a real subcommand and real options with valid values.
"""

from __future__ import annotations

import importlib.util
import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import REPO, code_blocks, run_snippet, snippet_folder

from leg_pin.cli import build_parser

DOCS = REPO / "docs"
PAGES = sorted(DOCS.rglob("*.md"))
PYTHON_PAGES = [page for page in PAGES if code_blocks(page, "python")]


def commands(page: Path) -> list[tuple[int, list[str]]]:
    """The ``leg-pin`` command lines of the page's bash blocks (line number, words after
    ``leg-pin``)."""
    found = []
    for line, body in code_blocks(page, "bash"):
        for offset, text in enumerate(body.splitlines()):
            words = shlex.split(text, comments=True)
            if words[:1] == ["leg-pin"]:
                found.append((line + 1 + offset, words[1:]))
    return found


@pytest.mark.slow
def test_the_site_builds_strictly(tmp_path):
    """Warnings are errors (``strict: true`` in mkdocs.yml and --strict here); no plugin fetches
    anything."""
    start = time.perf_counter()
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, f"mkdocs build --strict failed:\n{run.stdout}\n{run.stderr}"
    assert "WARNING" not in run.stderr, run.stderr
    api = (tmp_path / "site" / "api" / "dynamics" / "index.html").read_text(encoding="utf-8")
    assert (
        'id="leg_pin.dynamics.get_model"' in api
    )  # the reference is generated from the docstrings
    assert (
        ":class:" not in api and "<code>DynamicsModel</code>" in api
    )  # Sphinx roles shown as code
    assert not (tmp_path / "site" / "_griffe").exists()  # the griffe extension is not a page
    assert time.perf_counter() - start < 120  # a generous bound: the build takes a few seconds


def test_every_page_is_in_the_navigation():
    nav = (REPO / "mkdocs.yml").read_text(encoding="utf-8")
    assert [p for p in PAGES if str(p.relative_to(DOCS)) not in nav] == []


def test_the_api_reference_covers_every_public_package():
    """Each package of the layers (and the top level) has its page, referenced by package, not
    module."""
    api = {p.stem: p.read_text(encoding="utf-8") for p in (DOCS / "api").glob("*.md")}
    referenced = {m for text in api.values() for m in re.findall(r"^::: (\S+)$", text, flags=re.M)}
    packages = {"leg_pin", "leg_pin.errors"} | {
        f"leg_pin.{p.name}"
        for p in (REPO / "leg_pin").iterdir()
        if (p / "__init__.py").exists() and p.name not in ("cli", "_util")
    }  # not the command line (its page is Commands), nor the private helper folder
    assert packages <= referenced
    for (
        name
    ) in referenced:  # every reference names a package or module that has an __all__ or is errors
        path = REPO / Path(*name.split("."))
        assert (path / "__init__.py").exists() or path.with_suffix(".py").exists(), name


def test_sphinx_roles_become_code_spans():
    spec = importlib.util.spec_from_file_location("rst_roles", DOCS / "_griffe" / "rst_roles.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    text = (
        ":class:`~leg_pin.dynamics.base.DynamicsModel`, :func:`get_model`, :mod:`leg_pin.model`, "
        ":data:`x <a.b>`"
    )
    assert module.sphinx_roles_as_code(text) == "`DynamicsModel`, `get_model`, `leg_pin.model`, `x`"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return snippet_folder(tmp_path_factory.mktemp("docs"))


@pytest.mark.parametrize("page", PYTHON_PAGES, ids=[str(p.relative_to(REPO)) for p in PYTHON_PAGES])
def test_the_python_blocks_of_a_page_run(page, workdir):
    found = code_blocks(page, "python")
    script = workdir / f"{page.stem}.py"
    # Each block keeps its line numbers in tracebacks: padded to start where it starts on the page.
    source, lines = "", 0
    for line, code in found:
        source += "\n" * (line - lines) + code
        lines = line + code.count("\n")
    script.write_text(source, encoding="utf-8")
    run_snippet(script, page.name)


def test_the_tutorial_runs_commands_and_code():
    tutorial = DOCS / "tutorial.md"
    assert len(commands(tutorial)) >= 5 and len(code_blocks(tutorial, "python")) >= 3
    named = {words[0] for _, words in commands(tutorial)}
    assert {"crosscheck", "design", "simulate", "view-motion"} <= named
    assert all("--params" in words for _, words in commands(tutorial))


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(REPO)) for p in PAGES])
def test_the_documented_commands_parse(page):
    for line, words in commands(page):
        assert words and not words[0].startswith("-"), f"{page.name}:{line}: no subcommand"
        try:
            build_parser(words[0]).parse_args(words)
        except (Exception, SystemExit) as error:  # a UsageError, or argparse's own exit
            pytest.fail(f"{page.name}:{line}: leg-pin {shlex.join(words)}: {error}")


def test_the_docs_tools_are_pinned_exactly_in_the_test_extra():
    """The Quick start's set-up installs them; a new release arrives only through
    .ci/upgrade_dev_tools.py."""
    pyproject = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    extra = pyproject[
        pyproject.index("\ntest = [") : pyproject.index("]", pyproject.index("\ntest = ["))
    ]
    for tool in ("mkdocs", "mkdocstrings", "mkdocstrings-python", "mkdocs-autorefs", "griffelib"):
        assert f'"{tool}==' in extra, tool
