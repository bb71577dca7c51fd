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
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import REPO, chromium_path, code_blocks, require_browser, run_snippet, snippet_folder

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


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The site built once with ``mkdocs build --strict`` (Material's end-of-life notice off)."""
    folder = tmp_path_factory.mktemp("site") / "site"
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(folder)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert run.returncode == 0, f"mkdocs build --strict failed:\n{run.stdout}\n{run.stderr}"
    assert "WARNING" not in run.stderr, run.stderr
    return folder


def html_pages(site: Path) -> list[Path]:
    return sorted(site.rglob("*.html"))


@pytest.mark.slow
def test_the_site_builds_strictly(site):
    """Warnings are errors (``strict: true`` in mkdocs.yml and --strict here); no plugin fetches
    anything."""
    api = (site / "api" / "dynamics.html").read_text(encoding="utf-8")
    assert (
        'id="leg_pin.dynamics.get_model"' in api
    )  # the reference is generated from the docstrings
    assert (
        ":class:" not in api and "<code>DynamicsModel</code>" in api
    )  # Sphinx roles shown as code
    assert not (site / "_griffe").exists()  # the griffe extension is not a page
    assert not (site / "_hooks").exists()  # nor the build hook


#: A tag that makes the browser load something: a script, a stylesheet, an image, a frame.
_LOADS = re.compile(
    r"<(?:script|img|iframe|source)\b[^>]*\bsrc=\"(?P<src>[^\"]*)\""
    r"|<link\b[^>]*\bhref=\"(?P<href>[^\"]*)\"[^>]*>",
)


@pytest.mark.slow
def test_the_site_loads_nothing_from_outside_itself(site):
    """Opened from the file system without a network, every page has its scripts, styles, fonts
    and MathJax: nothing a page loads points outside the site (links to other sites are fine)."""
    outside = []
    for page in html_pages(site):
        for match in _LOADS.finditer(page.read_text(encoding="utf-8")):
            tag, url = match.group(0), match.group("src") or match.group("href")
            if match.group("href") is not None and not re.search(r"stylesheet|icon|preload", tag):
                continue  # <link rel="canonical" / "prev" / "next">: not loaded
            if re.match(r"(?:[a-z]+:)?//", url):
                outside.append(f"{page.relative_to(site)}: {url}")
            elif path := url.split("#")[0].split("?")[0]:  # a file of the site: it exists
                base = site if path.startswith("/") else page.parent  # 404.html: from the root
                target = (base / path.lstrip("/")).resolve()
                assert target.is_file(), f"{page.relative_to(site)} loads a missing {url}"
    assert outside == []
    mathjax = site / "javascripts" / "mathjax"
    assert (mathjax / "tex-svg-full.js").stat().st_size > 1e6  # the whole bundle, not a stub
    assert "Apache License" in (mathjax / "LICENSE").read_text(encoding="utf-8")
    assert (site / "search" / "search_index.js").is_file()  # the index inlined for file:// use


#: The paper's equation numbers the model page typesets (\tag{n} in displayed math).
MODEL_TAGS = ("1", "2", "31", "89–90", "91", "102", "103", "104", "105", "106")


@pytest.mark.slow
def test_the_model_equations_are_typeset_with_the_papers_numbers(site):
    """The model page's equations reach MathJax as TeX (arithmatex's generic output), numbered as
    the paper's; the page's source keeps no Unicode-prose formula outside its code."""
    html = (site / "model.html").read_text(encoding="utf-8")
    displayed = re.findall(r'<div class="arithmatex">(.*?)</div>', html, flags=re.S)
    tags = [tag for block in displayed for tag in re.findall(r"\\tag\{([^}]*)\}", block)]
    assert [t for t in MODEL_TAGS if t not in tags] == []
    assert len(re.findall(r'<span class="arithmatex">', html)) >= 30  # inline math too
    prose = re.sub(
        r"```.*?```|`[^`]*`", "", (DOCS / "model.md").read_text(encoding="utf-8"), flags=re.S
    )
    assert re.findall(r"[ᵀ⁻¹²³√∫Σ∂̇]", prose) == []


@pytest.mark.slow
def test_the_api_pages_open_with_their_summary_not_a_repeated_heading(site):
    """One h1 per API page (the package), no second heading of the package itself, and the first
    thing after the introduction is the summary table linking to members on the same page."""
    for source in sorted((DOCS / "api").glob("*.md")):
        if source.stem == "index":
            continue
        html = (site / "api" / f"{source.stem}.html").read_text(encoding="utf-8")
        article = html[html.index('<article class="md-content__inner') :]
        package = re.search(r"^::: (\S+)$", source.read_text(encoding="utf-8"), flags=re.M)
        assert package is not None, source.name
        assert len(re.findall(r"<h1\b", article)) == 1, source.name
        root = re.search(rf'<h[2-6][^>]*id="{re.escape(package.group(1))}"', article)
        assert root is None, f"{source.name}: the package's heading repeated"
        first_table = article.index("<table")
        assert article.index("<h2") > first_table, f"{source.name}: no summary table first"
        links = re.findall(r'href="#([^"]+)"', article[first_table : article.index("</table>")])
        assert links and all(f'id="{anchor}"' in article for anchor in links), source.name


# --------------------------------------------------------------------------------------------
# The built site in a real browser, opened from the file system with the network blocked

#: Headless chromium without background traffic (every request but file:// is aborted anyway).
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    from playwright.sync_api import sync_playwright

    require_browser()
    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")),
            executable_path=chromium_path(),
            headless=True,
            args=CHROMIUM_FLAGS,
            viewport={"width": 1280, "height": 900},
        )
        try:
            yield context
        finally:
            context.close()


def open_offline(browser, url: str):
    """Open ``url`` with every request outside file:// aborted; the page and its log."""
    page = browser.new_page()
    log: dict[str, list[str]] = {"errors": [], "blocked": []}
    page.on("pageerror", lambda exc: log["errors"].append(str(exc)))
    page.on("console", lambda m: log["errors"].append(m.text) if m.type == "error" else None)

    def route(r):
        if r.request.url.startswith("file://"):
            r.continue_()
        else:
            log["blocked"].append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.goto(url)
    return page, log


#: Every piece of math of the page typeset (MathJax adds an mjx-container to each).
ALL_TYPESET = "() => !document.querySelector('.arithmatex:not(:has(mjx-container))')"


@pytest.mark.slow
@pytest.mark.browser
def test_mathjax_typesets_every_equation_offline(site, browser):
    page, log = open_offline(browser, (site / "model.html").as_uri())
    page.wait_for_function(ALL_TYPESET, timeout=30_000)
    counts = page.evaluate(
        """() => ({math: document.querySelectorAll('.arithmatex').length,
                   errors: document.querySelectorAll('mjx-merror').length,
                   numbered: document.querySelectorAll('[data-mml-node="mlabeledtr"]').length})"""
    )
    page.close()
    assert counts["math"] >= 40 and counts["errors"] == 0, counts
    assert counts["numbered"] >= len(MODEL_TAGS), counts  # the \tag{n} equations, numbered
    assert log == {"errors": [], "blocked": []}


@pytest.mark.slow
@pytest.mark.browser
def test_search_and_copy_buttons_work_offline(site, browser):
    page, log = open_offline(browser, (site / "model.html").as_uri())
    page.fill(".md-search__input", "pantograph")
    page.wait_for_selector(".md-search-result__item", timeout=30_000)
    found = page.evaluate("() => document.querySelectorAll('.md-search-result__item').length")
    blocks = page.evaluate("() => document.querySelectorAll('.md-typeset .highlight').length")
    copy = ".highlight button.md-code__button[title='Copy to clipboard']"
    buttons = page.evaluate(f"() => document.querySelectorAll({copy!r}).length")
    page.close()
    assert found >= 1
    assert blocks >= 1 and buttons == blocks
    assert log == {"errors": [], "blocked": []}


@pytest.mark.slow
@pytest.mark.browser
def test_a_phone_wide_page_never_scrolls_sideways(site, browser):
    """At 390 px every page fits its width, its math typeset: a wide table, code block or equation
    scrolls inside its own box, not the page."""
    page, log = open_offline(browser, "about:blank")
    page.set_viewport_size({"width": 390, "height": 844})
    wide = []
    for path in html_pages(site):
        page.goto(path.as_uri(), wait_until="domcontentloaded")
        page.wait_for_function(ALL_TYPESET, timeout=30_000)
        width = page.evaluate(
            "() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]"
        )
        if width[0] > width[1]:
            wide.append(f"{path.relative_to(site)}: {width[0]} > {width[1]} px")
    page.close()
    assert wide == []
    assert log["blocked"] == []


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


def test_literal_blocks_become_fenced_code():
    """A reST ``::`` block becomes a fence (Python when it parses as Python), inside a list item
    too, and the text after it stays text."""
    spec = importlib.util.spec_from_file_location("rst_roles", DOCS / "_griffe" / "rst_roles.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    text = "Usage::\n\n    x = f(1)\n\n    y = 2\n\nAfter.\n"
    assert module.literal_blocks_fenced(text) == (
        "Usage:\n\n```python\nx = f(1)\n\ny = 2\n```\n\nAfter.\n"
    )
    item = "1. Do::\n\n        a, b\n\n    More.\n"
    assert (
        module.literal_blocks_fenced(item)
        == "1. Do:\n\n    ```text\n    a, b\n    ```\n\n    More.\n"
    )
    assert (
        module.literal_blocks_fenced("No block:: here\n\n    x\n") == "No block:: here\n\n    x\n"
    )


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
    tools = (
        "mkdocs",
        "mkdocs-material",
        "pymdown-extensions",
        "django-static-mathjax",
        "mkdocstrings",
        "mkdocstrings-python",
        "mkdocs-autorefs",
        "griffelib",
    )
    for tool in tools:
        assert f'"{tool}==' in extra, tool
