#!/usr/bin/env python3
"""Print the README's Quick start commands, one per line, without their comments.

``.ci/run`` runs them as a newcomer would: the Quick start is the first ``bash`` block after the
``## Quick start`` heading, and holds exactly three commands: set up, main job, tests (in that
order). Exit 1 with one line if the README no longer has that shape.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"
STEPS = ("set up", "main job", "tests")


def quickstart_commands(text: str) -> list[str]:
    """The Quick start block's commands (comments after two spaces and ``#`` removed)."""
    section = text.split("\n## Quick start", 1)
    block = re.search(r"```bash\n(.*?)```", section[1], flags=re.S) if len(section) == 2 else None
    if block is None:
        raise SystemExit("quickstart.py: README.md has no ```bash block under '## Quick start'")
    commands = [re.split(r"\s{2,}#", line)[0].strip() for line in block.group(1).splitlines()]
    commands = [c for c in commands if c and not c.startswith("#")]
    if len(commands) != len(STEPS):
        raise SystemExit(f"quickstart.py: the Quick start must hold {len(STEPS)} commands "
                         f"({', '.join(STEPS)}), found {len(commands)}")  # fmt: skip
    return commands


if __name__ == "__main__":
    sys.stdout.write(
        "".join(c + "\n" for c in quickstart_commands(README.read_text(encoding="utf-8")))
    )
