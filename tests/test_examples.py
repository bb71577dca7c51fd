"""Every script of ``examples/`` runs as its docstring says, writes only what it announces, and uses
only leg_pin's public names; the committed model pictures are what its picture example renders.

Each ``examples/NAME.py`` (a new one is picked up by the glob) runs in a fresh interpreter as
``python examples/NAME.py OUT`` from an empty folder, with ``MPLBACKEND=Agg`` and a timeout: it
exits 0, prints one ``wrote PATH`` line per file, and OUT then holds exactly those files, none
empty; nothing lands in the current folder. Without OUT it writes into a new temporary folder
(under ``TMPDIR``), never into the repository.
"""

from __future__ import annotations

import ast
import importlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import REPO

FOLDER = REPO / "examples"
EXAMPLES = sorted(FOLDER.glob("*.py"))
#: Longest run of one example [s] (the walk example takes about 10 s on one free core).
TIMEOUT_S = 300
#: The committed pictures are current when at most this fraction of their pixels differ from a
#: fresh render by more than PIXEL_LEVELS (of 255) in some channel. Measured: a fresh render on
#: the development machine is byte-identical; the frame segment l6 shortened by 1 / 5 / 20 mm
#: changes 0.13 / 0.44 / 1.1 % of the leg picture's pixels by more than 8 levels.
PICTURE_FRACTION = 1e-3
PIXEL_LEVELS = 8


def _run(script: Path, base: Path, *args: str) -> tuple[subprocess.CompletedProcess, Path, Path]:
    """Run one example from an empty folder ``base/cwd`` with ``TMPDIR=base/tmp``.

    Returns:
        The finished process, the current folder and the temporary folder.
    """
    cwd, tmp = base / "cwd", base / "tmp"
    cwd.mkdir()
    tmp.mkdir()
    run = subprocess.run(
        [sys.executable, str(script), *args],
        cwd=cwd,
        env={**os.environ, "MPLBACKEND": "Agg", "TMPDIR": str(tmp)},
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    assert run.returncode == 0, f"{script.name} failed:\n{run.stdout}\n{run.stderr}"
    return run, cwd, tmp


def _written(run: subprocess.CompletedProcess) -> list[Path]:
    return [Path(line[len("wrote ") :]) for line in run.stdout.splitlines() if line[:6] == "wrote "]


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """Example name -> (its process, its output folder), each example run once per worker."""
    done: dict[str, tuple[subprocess.CompletedProcess, Path]] = {}

    def run(script: Path):
        if script.name not in done:
            base = tmp_path_factory.mktemp(script.stem)
            process, cwd, _ = _run(script, base, str(base / "out"))
            assert list(cwd.iterdir()) == [], f"{script.name} wrote into its current folder"
            done[script.name] = (process, base / "out")
        return done[script.name]

    return run


def test_there_are_examples():
    assert {"load_in_each_tool.py", "your_own_leg.py", "walk_and_plot.py"} <= {
        p.name for p in EXAMPLES
    }


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_the_example_runs_and_writes_what_it_says(script, outputs):
    run, out = outputs(script)
    written = _written(run)
    assert written, f"{script.name} announced no file"
    assert sorted(written) == sorted(p for p in out.rglob("*") if p.is_file()), run.stdout
    assert [p.name for p in written if p.stat().st_size == 0] == []


@pytest.mark.slow
def test_without_a_folder_an_example_writes_into_a_new_temporary_one(tmp_path):
    run, cwd, tmp = _run(FOLDER / "hand_vs_pinocchio.py", tmp_path)
    written = _written(run)
    assert written and all(p.is_relative_to(tmp) and p.stat().st_size > 0 for p in written)
    assert list(cwd.iterdir()) == []


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_the_example_says_what_it_shows_and_how_to_run_it(script):
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
    assert doc and f"Run: ``python examples/{script.name}" in doc
    assert f"python examples/{script.name}" in (FOLDER / "README.md").read_text(encoding="utf-8")
    assert len(script.read_text(encoding="utf-8").splitlines()) <= 70


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_the_example_imports_only_public_names(script):
    """No ``_private`` module or name; a module's ``__all__``, where it has one, lists the name."""
    tree = ast.parse(script.read_text(encoding="utf-8"))
    imports = [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    for node in (n for n in imports if n.module and n.module.split(".")[0] == "leg_pin"):
        module = importlib.import_module(node.module)
        for alias in node.names:
            assert not any(part.startswith("_") for part in [*node.module.split("."), alias.name])
            assert alias.name in getattr(module, "__all__", [alias.name]), (node.module, alias.name)


@pytest.mark.slow
def test_the_committed_model_pictures_are_current(outputs):
    """``mjcf/*.png`` are what ``python examples/model_pictures.py mjcf`` renders now."""
    from PIL import Image

    run, _ = outputs(FOLDER / "model_pictures.py")
    for fresh in _written(run):
        with Image.open(fresh) as new, Image.open(REPO / "mjcf" / fresh.name) as old:
            assert new.size == old.size == (640, 480)
            a, b = (np.asarray(i.convert("RGB"), dtype=int) for i in (new, old))
        changed = float((np.abs(a - b).max(axis=2) > PIXEL_LEVELS).mean())
        assert changed <= PICTURE_FRACTION, (
            f"mjcf/{fresh.name}: {100 * changed:.2f} % of its pixels changed: "
            "regenerate it with python examples/model_pictures.py mjcf"
        )
