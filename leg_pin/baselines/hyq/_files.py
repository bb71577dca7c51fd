"""Find HyQ's URDF (``hyq_no_sensors.urdf``) in installed ``example-robot-data``; load one leg.

``example-robot-data`` 6.x is a cmeel wheel without a Python loader: its robot descriptions are
installed under ``<site-packages>/cmeel.prefix/share/example-robot-data/robots/``. The file is
looked for, in this order:

1. an explicit path given by the caller (a file, or a folder holding ``hyq_no_sensors.urdf``);
2. the environment variable :data:`HYQ_URDF_ENV` (same meaning);
3. the files recorded for the ``example-robot-data`` distribution (``importlib.metadata``);
4. ``cmeel.prefix/share/...`` under every ``sys.path`` and site-packages folder (or under the
   caller's ``search_roots``).

An explicit path or the environment variable is authoritative: if it names no file, nothing else
is searched (a mistyped override must not silently fall back to another copy).

Meshes: the URDF's visuals use ``package://example-robot-data/robots/hyq_description/meshes/...``;
:func:`hyq_package_dir` gives the folder to pass as ``package_dirs`` to
``pin.buildGeomFromUrdf`` (the ``share`` folder that holds ``example-robot-data``). The dynamics
never need them.
"""

from __future__ import annotations

import os
import site
import sys
from collections.abc import Iterable
from importlib import metadata
from pathlib import Path

import pinocchio as pin

from ...errors import ModelFileError

#: File name of HyQ's description without sensor links.
HYQ_URDF_NAME = "hyq_no_sensors.urdf"
#: Path of the file relative to a cmeel prefix.
HYQ_RELATIVE_PATH = Path(
    "share", "example-robot-data", "robots", "hyq_description", "robots", HYQ_URDF_NAME
)
#: Environment variable that overrides the search (a URDF file or a folder containing it).
HYQ_URDF_ENV = "LEG_PIN_HYQ_URDF"
#: Distribution that ships the file.
DISTRIBUTION = "example-robot-data"


def _as_file(path: Path) -> Path:
    """URDF a user-given path designates: the path, or ``path / HYQ_URDF_NAME`` for a folder."""
    return path / HYQ_URDF_NAME if path.is_dir() else path


def _distribution_candidates() -> tuple[list[Path], str]:
    """Candidate files recorded in the distribution's metadata, and a description of the attempt."""
    try:
        dist = metadata.distribution(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return [], f"distribution {DISTRIBUTION!r} (not installed)"
    files = dist.files or []
    suffix = "/".join(HYQ_RELATIVE_PATH.parts[-4:])
    found = [
        Path(str(dist.locate_file(f))) for f in files if str(f).replace("\\", "/").endswith(suffix)
    ]
    where = (
        f"files recorded for distribution {DISTRIBUTION!r} {dist.version} "
        f"(entries ending with {suffix})"
    )
    return found, where


def _default_roots() -> list[Path]:
    """Folders that may hold a ``cmeel.prefix``: sys.path entries, then site-packages folders."""
    roots: list[str] = list(sys.path)
    try:
        roots += site.getsitepackages()
    except AttributeError:  # some virtual environments lack it
        pass
    user = site.getusersitepackages() if hasattr(site, "getusersitepackages") else None
    if user:
        roots.append(user)
    out: list[Path] = []
    for root in roots:
        if root and Path(root) not in out:
            out.append(Path(root))
    return out


def find_hyq_urdf(
    path: str | os.PathLike | None = None, search_roots: Iterable[str | os.PathLike] | None = None
) -> Path:
    """Path of HyQ's ``hyq_no_sensors.urdf``.

    Args:
        path: Explicit location (a file, or a folder holding ``hyq_no_sensors.urdf``); when given,
            it is the only place looked at. None to use the environment variable
            ``LEG_PIN_HYQ_URDF`` (same rule) or, if that is unset, the installed package.
        search_roots: Folders under which ``cmeel.prefix/share/example-robot-data/...`` is looked
            for, replacing the defaults (sys.path and site-packages) and the distribution metadata.
            None for the defaults.

    Returns:
        The resolved path of an existing file.

    Raises:
        ModelFileError: No file found; the message lists every place looked at.
    """
    looked: list[str] = []
    override = None
    if path is not None:
        override = (Path(path), "the path given")
    elif os.environ.get(HYQ_URDF_ENV):
        override = (Path(os.environ[HYQ_URDF_ENV]), f"environment variable {HYQ_URDF_ENV}")
    if override is not None:
        candidate = _as_file(override[0].expanduser())
        if candidate.is_file():
            return candidate.resolve()
        raise ModelFileError(
            f"cannot find HyQ's URDF {HYQ_URDF_NAME}: {override[1]} names {candidate}, "
            "which is not a file "
            "(an explicit location is not combined with the package search)"
        )

    if search_roots is None:
        found, where = _distribution_candidates()
        for candidate in found:
            if candidate.is_file():
                return candidate.resolve()
        looked.append(where + (": " + ", ".join(map(str, found)) if found else ""))
        roots = _default_roots()
    else:
        roots = [Path(r) for r in search_roots]
    for root in roots:
        candidate = root / "cmeel.prefix" / HYQ_RELATIVE_PATH
        if candidate.is_file():
            return candidate.resolve()
        looked.append(str(candidate))
    raise ModelFileError(
        f"cannot find HyQ's URDF {HYQ_URDF_NAME} (package {DISTRIBUTION}); looked in: "
        + "; ".join(looked)
        + f". Install {DISTRIBUTION} (pip install {DISTRIBUTION}) or set {HYQ_URDF_ENV} to the file"
    )


def hyq_package_dir(urdf_path: str | os.PathLike) -> Path:
    """Folder to pass as ``package_dirs`` so ``package://example-robot-data/...`` meshes resolve.

    Args:
        urdf_path: Path of ``hyq_no_sensors.urdf`` inside ``.../share/example-robot-data/robots/
            hyq_description/robots/``.

    Returns:
        The ``share`` folder (parent of ``example-robot-data``).
    """
    return Path(urdf_path).resolve().parents[4]


def reduced_leg_model(path: Path, joint_names: tuple[str, str, str], foot_frame: str) -> pin.Model:
    """HyQ's URDF at ``path`` reduced to one leg's three joints (the others locked at neutral).

    Args:
        path: HyQ's ``hyq_no_sensors.urdf``.
        joint_names: The leg's HAA, HFE and KFE joint names.
        foot_frame: The leg's foot frame name.

    Returns:
        The reduced Pinocchio model (nq = nv = 3), trunk fixed.

    Raises:
        ModelFileError: The URDF unreadable, or without the joints, the foot frame or the trunk.
    """
    try:
        full = pin.buildModelFromUrdf(str(path))
    except (RuntimeError, ValueError) as exc:
        raise ModelFileError(f"cannot load HyQ's URDF {path}: {exc}") from exc
    missing = [n for n in joint_names if not full.existJointName(n)]
    if missing or not full.existFrame(foot_frame) or not full.existFrame("trunk"):
        raise ModelFileError(
            f"HyQ URDF {path} lacks {missing or ''} {foot_frame!r} or 'trunk' "
            "(expected HyQ's names)"
        )
    lock = [j for j in range(1, full.njoints) if full.names[j] not in joint_names]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    if model.nq != 3 or model.nv != 3:
        leg = joint_names[0].split("_")[0]
        raise ModelFileError(
            f"HyQ leg {leg}: reduced model has nq = {model.nq}, nv = {model.nv}, expected 3"
        )
    return model
