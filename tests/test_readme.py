"""Every ```python block of README.md runs, in a fresh interpreter, from a temporary folder holding
a copy of the repository's ``urdf/`` and ``mjcf/``; a ``# prints: TEXT`` comment is checked against
the output.

A block that does not mention leg_pin must run without importing it (the plain-Pinocchio snippet
needs only pinocchio and pyyaml). The README stays a front page (at most 250 lines: what it is,
its pictures, Quick start, the commands, loading in other tools, architecture, links); the rest
lives in ``docs/``, whose pages tests/test_docs.py builds and runs.
"""

from __future__ import annotations

import re

import pytest
from helpers import REPO, code_blocks, printed_lines, run_snippet, snippet_folder

#: Appended to a block that does not mention leg_pin: fails if it imported leg_pin anyway.
_NO_LEG_PIN = (
    "\nimport sys as _sys\n"
    "assert 'leg_pin' not in _sys.modules, 'this snippet must not need leg_pin'\n"
)


BLOCKS = code_blocks(REPO / "README.md", "python")
README = (REPO / "README.md").read_text(encoding="utf-8")


def test_the_readme_is_a_front_page():
    assert len(README.splitlines()) <= 250
    headings = [line[3:] for line in README.splitlines() if line.startswith("## ")]
    assert headings == [
        "Quick start",
        "Commands",
        "Load it in your tool",
        "Architecture",
        "Documentation",
    ]


def test_the_readme_opens_with_the_models_pictures_and_a_bare_quick_start():
    """Who it is for, the leg and the quadruped as MuJoCo draws them, then three commands alone."""
    opening, rest = README.split("\n## Quick start\n", 1)
    pictures = re.findall(r'<img src="([^"]+)"[^>]* alt="([^"]+)">', opening)
    assert [src for src, _ in pictures] == ["mjcf/quadruped.png", "mjcf/hybrid_leg.png"]
    assert all((REPO / src).is_file() and len(alt.split()) >= 5 for src, alt in pictures)
    assert "for robotics researchers" in opening.lower()
    section = rest.split("\n## ", 1)[0].strip()
    assert section.startswith("```bash\n") and section.endswith("```") and section.count("```") == 2


def test_the_commands_table_lists_every_subcommand():
    from leg_pin.cli.commands import COMMANDS

    rows = [line for line in README.splitlines() if line.startswith("| `")]
    assert [
        name for name in COMMANDS if not any(row.startswith(f"| `{name}") for row in rows)
    ] == []


def test_the_architecture_names_every_package():
    packages = [p.name for p in (REPO / "leg_pin").iterdir() if (p / "__init__.py").exists()]
    # the layers by name; the private helper folder (leg_pin/_util/) in the sentence beside them
    assert [
        p for p in packages if f"leg_pin.{p} " not in README and f"leg_pin/{p}/" not in README
    ] == []


def test_the_links_point_at_pages_that_exist():
    links = re.findall(r"\]\((?!https?:)([^)#]+)(?:#[^)]*)?\)", README)
    assert links and [link for link in links if not (REPO / link).is_file()] == []


def test_the_loading_snippets_are_there():
    """The extraction finds the documented loaders (a broken fence would otherwise test nothing)."""
    codes = [code for _, code in BLOCKS]
    assert any(
        "load_mujoco_urdf" in c and "load_pinocchio" in c and "load_yourdfpy" in c for c in codes
    )
    assert any("buildModelFromUrdf" in c and "leg_pin" not in c for c in codes)
    assert any("MjSpec.from_file" in c and "leg_pin" not in c for c in codes)
    assert any("yourdfpy.URDF.load" in c and "leg_pin" not in c for c in codes)
    # the "load it in your tool" table: one plain snippet per tool
    assert any("buildModelAndLegacyConstraintsFromMJCF" in c and "leg_pin" not in c for c in codes)
    assert any("scene_quadruped.xml" in c and "leg_pin" not in c for c in codes)
    assert any("JOINT_POINT2POINT" in c and "leg_pin" not in c for c in codes)
    assert any("AddBallConstraint" in c and "leg_pin" not in c for c in codes)
    assert all(printed_lines(c) for c in codes if "leg_pin" not in c)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return snippet_folder(tmp_path_factory.mktemp("readme"))


@pytest.mark.parametrize(("line", "code"), BLOCKS, ids=[f"README.md:{line}" for line, _ in BLOCKS])
def test_readme_block_runs(line, code, workdir):
    script = workdir / f"block_{line}.py"
    script.write_text(code + ("" if "leg_pin" in code else _NO_LEG_PIN), encoding="utf-8")
    run_snippet(script, f"README.md:{line}")
