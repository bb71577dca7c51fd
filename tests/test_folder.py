"""A folder of outputs needs nothing beside it (``leg_pin._util.folder.folder_unit``): its lock and
staging folder live inside it, so ``--out`` may be a mount point (another file system than its
parent) or a folder whose parent is read-only, and a run that could not put its outputs in place is
refused before computing. Each case on ``folder_unit`` directly and on the cheapest folder command
(``quadruped --no-sweep --no-hyq``, under a second).

A read-only parent is tested in a child process that is root without CAP_DAC_OVERRIDE,
CAP_DAC_READ_SEARCH and CAP_FOWNER (dropped from its bounding set before ``exec``), so permission
bits apply to it as to any user: ``setuid`` to ``nobody`` would not do here, the interpreter and
its packages may lie under ``/root`` (mode 0700). Run as an ordinary user the child needs nothing.
"""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from leg_pin._util.folder import LOCK_NAME, folder_unit, reserved
from leg_pin.cli import main
from leg_pin.errors import OutputPathError

REPO = Path(__file__).resolve().parents[1]
QUADRUPED = ["quadruped", "--no-sweep", "--no-hyq", "--nodes", "8", "--peak-instants", "2"]
OUTPUTS = ["quadruped_report.md", "quadruped_summary.json"]


def _names(folder: Path) -> list[str]:
    return sorted(os.listdir(folder))


@pytest.fixture
def mount(tmp_path):
    """Mount a 64 MiB tmpfs on a new folder; unmounted at teardown (skips where mounting is
    refused)."""
    points: list[Path] = []

    def make(point: Path) -> Path:
        point.mkdir(parents=True, exist_ok=True)
        done = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=64m", "tmpfs", str(point)], capture_output=True
        )
        if done.returncode != 0:
            pytest.skip(f"mounting a tmpfs is not permitted here: {done.stderr.decode().strip()}")
        points.append(point)
        assert os.stat(point).st_dev != os.stat(point.parent).st_dev
        return point

    yield make
    for point in reversed(points):
        subprocess.run(["umount", "-l", str(point)], check=True)


def _unprivileged() -> None:
    """A ``preexec_fn``: a root child loses the capabilities that bypass permission bits."""
    if os.geteuid() == 0:
        libc = ctypes.CDLL(None, use_errno=True)
        for capability in (1, 2, 3):  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER
            if libc.prctl(24, capability, 0, 0, 0) != 0:  # PR_CAPBSET_DROP
                raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def _run_unprivileged(cwd: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    try:
        return subprocess.run(
            [sys.executable, *argv],
            cwd=cwd,
            env=env,
            preexec_fn=_unprivileged,
            capture_output=True,
            text=True,
        )
    except subprocess.SubprocessError as exc:  # prctl refused (no CAP_SETPCAP)
        pytest.skip(f"cannot drop root's permission capabilities: {exc}")


@pytest.fixture
def read_only_parent(tmp_path):
    """``home/user``: a folder of the user's in a folder the user cannot write (``cd ~`` with
    ``/home`` root's)."""
    user = tmp_path / "home" / "user"
    user.mkdir(parents=True)
    (user / "notes.txt").write_text("mine\n")
    user.parent.chmod(0o555)
    yield user
    user.parent.chmod(0o755)


def _write(stage: Path) -> None:
    (stage / "a.txt").write_text("new\n")
    (stage / "design_00").mkdir()
    (stage / "design_00" / "params.yaml").write_text("new\n")


def _owns(name: str) -> bool:
    return name == "a.txt" or name.startswith("design_")


def test_folder_unit_on_a_mount_point(mount, tmp_path):
    out = mount(tmp_path / "volume")
    (out / "notes.txt").write_text("mine\n")
    (out / "design_07").mkdir()  # a previous run's, owned: moved aside
    with folder_unit(out, _owns) as stage:
        assert stage.parent == out and reserved(stage.name) and (out / LOCK_NAME).is_file()
        with pytest.raises(OutputPathError, match="in use by another leg-pin run"):
            with folder_unit(out, _owns):
                pass
        _write(stage)
    assert _names(out) == ["a.txt", "design_00", "notes.txt"]  # no lock, no staging folder left
    assert (out / "design_00" / "params.yaml").read_text() == "new\n"
    assert _names(tmp_path) == ["volume"]  # nothing beside the mount point either


def test_a_command_into_a_mount_point(mount, tmp_path, capsys):
    out = mount(tmp_path / "volume")
    assert main([*QUADRUPED, "--out", str(out)]) == 0, capsys.readouterr().err
    assert _names(out) == OUTPUTS and _names(tmp_path) == ["volume"]


def test_folder_unit_and_a_command_under_a_read_only_parent(read_only_parent):
    user = read_only_parent
    script = """
        import os
        from leg_pin._util.folder import folder_unit
        try:
            open("../probe", "w")
        except PermissionError:
            pass
        else:
            raise SystemExit("the parent is writable: the test would prove nothing")
        with folder_unit(".", lambda name: name == "a.txt") as stage:
            (stage / "a.txt").write_text("new\\n")
        print(sorted(os.listdir(".")))
    """
    done = _run_unprivileged(user, "-c", textwrap.dedent(script))
    assert done.returncode == 0 and done.stdout.strip() == "['a.txt', 'notes.txt']", done.stderr
    done = _run_unprivileged(user, "-m", "leg_pin", *QUADRUPED, "--out", ".")
    assert done.returncode == 0, done.stderr
    assert _names(user) == ["a.txt", "notes.txt", *OUTPUTS] and _names(user.parent) == ["user"]


def test_a_run_that_could_not_swap_is_refused_before_the_block(mount, tmp_path, capsys):
    out = tmp_path / "D"
    mount(out / "design_03")  # an owned entry on another file system: it could not be moved aside
    with pytest.raises(OutputPathError, match="design_03 is a mount point"):
        with folder_unit(out, _owns):
            pytest.fail("the block ran")
    assert _names(out) == ["design_03"]
    mount(tmp_path / "Q" / OUTPUTS[0])
    assert main([*QUADRUPED, "--out", str(tmp_path / "Q")]) == 2
    assert f"{OUTPUTS[0]} is a mount point" in capsys.readouterr().err


def test_the_lock_and_staging_names_never_collide_with_the_users_files(tmp_path):
    out = tmp_path / "D"
    out.mkdir()
    (out / LOCK_NAME).write_text("my notes\n")
    with pytest.raises(OutputPathError, match="is not a leg-pin lock"):
        with folder_unit(out):
            pytest.fail("the block ran")
    assert (out / LOCK_NAME).read_text() == "my notes\n"
    (out / LOCK_NAME).unlink()
    (out / ".leg-pin.mine.stage").mkdir()  # not a staging folder's name: kept
    (out / ".leg-pin.0123abcd.stage").mkdir()  # a killed run's, with its lock: both cleaned
    (out / LOCK_NAME).write_text("leg-pin lock, pid 999999\n")
    with folder_unit(out) as stage:
        assert _names(out) == sorted([".leg-pin.mine.stage", LOCK_NAME, stage.name])
    assert _names(out) == [".leg-pin.mine.stage"]
    with folder_unit(out, lambda name: True) as stage:  # even a command owning every name...
        (stage / "a.txt").write_text("new\n")
    assert _names(out) == ["a.txt"]  # ...moves its own stage into place, never aside or into itself


def test_a_failed_run_leaves_the_old_state(tmp_path):
    new, old = tmp_path / "new", tmp_path / "old"
    old.mkdir()
    (old / "a.txt").write_text("old\n")
    for out in (new, old):
        with pytest.raises(RuntimeError):
            with folder_unit(out, _owns) as stage:
                _write(stage)
                raise RuntimeError("a failure mid-run")
    assert (
        _names(tmp_path) == ["old"]
        and _names(old) == ["a.txt"]
        and (old / "a.txt").read_text() == "old\n"
    )
