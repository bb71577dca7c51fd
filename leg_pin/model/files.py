"""Where the generated description files are: inside an installed wheel, or in a source checkout."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import ModelFileError


def generated_dir(folder: str, probe_file: str) -> Path:
    """Folder holding a kind of generated description file (``urdf``, ``mjcf``).

    In an installed wheel the files ship inside the package (``leg_pin/<folder>``); in a source
    checkout (editable install) they are the repository's ``<folder>/``.

    Args:
        folder: The folder's name, e.g. ``"urdf"``.
        probe_file: A file that must be in it, e.g. ``"hybrid_leg.urdf"``.

    Raises:
        ModelFileError: Neither place holds ``probe_file`` (naming both).
    """
    packaged = resources.files("leg_pin").joinpath(folder)
    if packaged.is_dir() and packaged.joinpath(probe_file).is_file():
        return Path(str(packaged))
    checkout = Path(__file__).resolve().parents[2] / folder
    if checkout.joinpath(probe_file).is_file():
        return checkout
    raise ModelFileError(f"cannot find {probe_file}: looked in {packaged} and {checkout}")
