"""Write the packaged parameter file to start your own robot from (``--init PATH``).

``leg-pin params --init my_leg.yaml`` copies ``leg_pin/data/hybrid_leg.yaml`` byte for byte, its
comments included, ready for ``--params my_leg.yaml`` once edited; ``--quadruped`` copies
``leg_pin/data/quadruped.yaml`` instead (for ``--quadruped-params``). An existing file is left
alone unless ``--force``; missing parent folders are created; the file is written atomically.
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path

from ._paths import file_path, output_file, output_folder

#: The packaged file each choice copies (in ``leg_pin/data``).
LEG_FILE = "hybrid_leg.yaml"
QUADRUPED_FILE = "quadruped.yaml"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the output, robot and overwrite options.

    Args:
        parser: The subcommand's parser.
    """
    parser.add_argument(
        "--init",
        type=file_path,
        required=True,
        metavar="PATH",
        help=f"write the packaged leg parameter file (leg_pin/data/{LEG_FILE}) to PATH, "
        "comments included; missing folders are created",
    )
    parser.add_argument(
        "--quadruped",
        action="store_true",
        help=f"write the packaged quadruped file (leg_pin/data/{QUADRUPED_FILE}) instead",
    )
    parser.add_argument(
        "--force", action="store_true", help="overwrite PATH if it exists (default: refuse)"
    )


def packaged_bytes(quadruped: bool = False) -> bytes:
    """The packaged parameter file's bytes.

    Args:
        quadruped: The quadruped file instead of the leg's.
    """
    name = QUADRUPED_FILE if quadruped else LEG_FILE
    return resources.files("leg_pin").joinpath("data").joinpath(name).read_bytes()


def _check_destination(path: Path, force: bool) -> None:
    """Refuse ``path`` before writing: an existing file without ``force``, or an unwritable path.

    Raises:
        OutputPathError: The path exists and ``force`` is off, or it cannot be written (or its
            missing folders cannot be created); one line naming the path.
    """
    from ..errors import OutputPathError

    if path.parent.exists() or path.parent.is_symlink():
        output_file(path, "--init")  # a folder, a device, a read-only file: refused
    else:
        output_folder(path.parent, "--init")  # creatable under its nearest existing parent
    if not force and (path.exists() or path.is_symlink()):
        raise OutputPathError(
            f"--init {path}: the file exists; give --force to overwrite it, or another path"
        )


def run(args: argparse.Namespace) -> int:
    """Copy the packaged parameter file to ``--init``.

    Args:
        args: Parsed arguments of :func:`add_arguments`.

    Returns:
        0.
    """
    from .._util.atomic import write_atomic
    from ..errors import OutputPathError

    path: Path = args.init
    _check_destination(path, args.force)
    data = packaged_bytes(args.quadruped)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(
            f"cannot write --init {path}: cannot create {path.parent} ({exc.strerror or exc})"
        ) from None
    write_atomic(path, data)
    print(f"wrote {path}")
    return 0
