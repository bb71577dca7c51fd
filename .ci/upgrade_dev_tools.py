#!/usr/bin/env python3
"""Move every exactly pinned dev tool of pyproject.toml's ``test`` extra to its newest release.

The linters, the type checker, the layer checker and the stub packages are pinned with ``==`` so
that a release of one of them cannot break the suite on its own. This is the one command that
upgrades them: it asks pip for each pinned package's newest version, rewrites the pins in
``pyproject.toml`` (only the version numbers change) and prints what moved. Then reinstall
(``python -m pip install -e ".[test]"``), run the suite, fix what the new rules report and
commit the result as one change.

Usage: ``python .ci/upgrade_dev_tools.py [--dry-run]``.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

PYPROJECT = Path(__file__).resolve().parent.parent / "pyproject.toml"
#: ``"name==version"`` inside the test extra's list.
PIN = re.compile(r'"(?P<name>[A-Za-z0-9_.\-]+)==(?P<version>[^"]+)"')


def _test_extra(text: str) -> tuple[int, int]:
    """Start and end offsets of the ``test = [...]`` list in pyproject.toml's text."""
    start = text.index("\ntest = [")
    return start, text.index("]", start)


def newest_version(name: str) -> str:
    """The newest release of ``name`` on the configured index (``pip index versions``)."""
    out = subprocess.run(
        [sys.executable, "-m", "pip", "index", "versions", name],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    match = re.match(rf"{re.escape(name)} \(([^)]+)\)", out.strip(), flags=re.IGNORECASE)
    if match is None:
        raise SystemExit(
            f"upgrade_dev_tools: cannot read the newest version of {name} from pip: {out!r}"
        )
    return match.group(1)


def upgrade(text: str, newest: Callable[[str], str]) -> tuple[str, list[tuple[str, str, str]]]:
    """Rewrite the test extra's ``==`` pins to ``newest(name)``.

    Args:
        text: pyproject.toml's text.
        newest: Returns the newest version of a package name.

    Returns:
        The new text and the (name, old, new) triples of the pins that moved.
    """
    start, end = _test_extra(text)
    moved: list[tuple[str, str, str]] = []

    def repin(match: re.Match[str]) -> str:
        name, old = match.group("name"), match.group("version")
        new = newest(name)
        if new != old:
            moved.append((name, old, new))
        return f'"{name}=={new}"'

    return text[:start] + PIN.sub(repin, text[start:end]) + text[end:], moved


def main() -> int:
    """Upgrade the pins in place (or, with ``--dry-run``, only print what would move)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--dry-run", action="store_true", help="print the moves, do not rewrite pyproject.toml"
    )
    args = parser.parse_args()
    text, moved = upgrade(PYPROJECT.read_text(encoding="utf-8"), newest_version)
    for name, old, new in moved:
        print(f"{name}: {old} -> {new}")
    if not moved:
        print("every pinned dev tool is at its newest release")
    elif not args.dry_run:
        PYPROJECT.write_text(text, encoding="utf-8")
        print('now: python -m pip install -e ".[test]" && python -m pytest -q, then commit')
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
