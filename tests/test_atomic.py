"""leg_pin._util.atomic under abuse: what it refuses to replace, how it writes in place, signals
during a write.

Replacing files: devices, FIFOs, redirected stdout, read-only and linked targets, concurrent writers
(one complete file); signals: a signal during a long write leaves the old output and no temporary
file, handlers restored after, a previous Python handler still called.
"""

from __future__ import annotations

import os
import random
import signal
import socket
import stat
import subprocess
import sys
import textwrap
import threading
import time

import pytest
from helpers import temporary_files

from leg_pin._util.atomic import check_output_writable, write_atomic
from leg_pin.errors import (
    OutputPathError,
    TrajectoryFileError,
)
from leg_pin.motion import trajectory_csv


# ------------------------------------------------------------------------- class 5: replacing files
def test_devices_and_links_to_them_are_written_not_replaced(tmp_path):
    before = os.stat("/dev/null")
    write_atomic("/dev/null", "x" * 1000)
    link = tmp_path / "null_link"
    link.symlink_to("/dev/null")
    write_atomic(link, b"bytes")
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and (after.st_ino, after.st_rdev) == (
        before.st_ino,
        before.st_rdev,
    )
    assert link.is_symlink() and os.readlink(link) == "/dev/null"
    assert temporary_files(tmp_path) == []


def test_fifo_is_written_in_place(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    write_atomic(fifo, "through the pipe\n")
    reader.join(timeout=10)
    assert received == [b"through the pipe\n"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_dev_stdout_redirected_to_a_file_is_appended_not_replaced(tmp_path):
    out = tmp_path / "out.txt"
    code = (
        "import sys; from leg_pin._util.atomic import write_atomic; print('before', flush=True); "
    )
    code += "write_atomic('/dev/stdout', 'payload\\n')"
    with out.open("w") as handle:
        inode = os.fstat(handle.fileno()).st_ino
        subprocess.run([sys.executable, "-c", code], stdout=handle, check=True, timeout=60)
    assert out.stat().st_ino == inode  # the shell's file, not a new one renamed over it
    assert out.read_text() == "before\npayload\n"


def test_read_only_file_is_refused_even_as_root(tmp_path):
    path = tmp_path / "kept.csv"
    path.write_text("previous\n")
    path.chmod(0o444)
    with pytest.raises(OutputPathError, match=r"read-only \(mode 0444\)"):
        write_atomic(path, "new\n")
    with pytest.raises(OutputPathError, match="read-only"):
        check_output_writable(path)
    assert path.read_text() == "previous\n" and stat.S_IMODE(path.stat().st_mode) == 0o444


def test_existing_mode_is_kept_and_new_files_get_the_umask_default(tmp_path):
    path = tmp_path / "private.csv"
    path.write_text("old")
    path.chmod(0o600)
    write_atomic(path, "new")
    assert stat.S_IMODE(path.stat().st_mode) == 0o600 and path.read_text() == "new"
    umask = os.umask(0o022)
    try:
        write_atomic(tmp_path / "fresh.csv", "x")
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "fresh.csv").stat().st_mode) == 0o644


def test_link_to_a_regular_file_is_followed(tmp_path):
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "data.csv"
    target.write_text("old")
    link = tmp_path / "data.csv"
    link.symlink_to(target)
    write_atomic(link, "new")
    assert link.is_symlink() and target.read_text() == "new"
    assert temporary_files(tmp_path) == [] and temporary_files(tmp_path / "real") == []


def test_unwritable_targets_are_refused_up_front(tmp_path):
    with pytest.raises(OutputPathError, match="it is a folder"):
        check_output_writable(tmp_path)
    with pytest.raises(OutputPathError, match="does not exist"):
        check_output_writable(tmp_path / "missing" / "x.csv")
    (tmp_path / "file").write_text("")
    with pytest.raises(OutputPathError):
        check_output_writable(tmp_path / "file" / "x.csv")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        with pytest.raises(OutputPathError, match="not writable"):
            check_output_writable(locked / "x.csv")
        with pytest.raises(OutputPathError, match="not writable"):
            write_atomic(locked / "x.csv", "x")
        assert os.listdir(locked) == []
    finally:
        locked.chmod(0o755)
    sock_path = tmp_path / "s.sock"
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(sock_path))
    try:
        with pytest.raises(OutputPathError, match="socket"):
            write_atomic(sock_path, "x")
    finally:
        server.close()
    assert check_output_writable(tmp_path / "ok.csv") == tmp_path / "ok.csv"


def test_gait_csv_output_check_refuses_a_read_only_file(tmp_path):
    path = tmp_path / "gait.csv"
    path.write_text("keep")
    path.chmod(0o400)
    with pytest.raises(TrajectoryFileError, match="read-only"):
        trajectory_csv.check_output_path(path)


_WRITER = textwrap.dedent(
    """
    import signal, sys
    from leg_pin._util.atomic import write_atomic
    # this test's dispositions, whatever the child inherited (nohup, a background job: SIGINT
    # ignored)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGHUP, signal.SIG_DFL)
    path, size, repeats = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    print("ready", flush=True)
    for k in range(repeats):
        write_atomic(path, bytes([65 + k % 26]) * size)
    """
)


def test_two_concurrent_writers_leave_one_complete_file(tmp_path):
    path = tmp_path / "shared.bin"
    sizes = (3_000_000, 5_000_000)
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _WRITER, str(path), str(n), "8"], stdout=subprocess.DEVNULL
        )
        for n in sizes
    ]
    for proc in procs:
        assert proc.wait(timeout=120) == 0
    data = path.read_bytes()
    assert len(data) in sizes and data == data[:1] * len(data)
    assert temporary_files(tmp_path) == []


# ------------------------------------------------------------------------- class 6: signals
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP])
def test_signal_during_a_long_write_leaves_no_temporary_file_and_the_old_output(tmp_path, signum):
    path = tmp_path / "out.bin"
    path.write_bytes(b"previous output")
    size = 40_000_000
    rng = random.Random(11 + signum)
    for _ in range(4):
        proc = subprocess.Popen(
            [sys.executable, "-c", _WRITER, str(path), str(size), "1000"], stdout=subprocess.PIPE
        )
        assert proc.stdout is not None and proc.stdout.readline() == b"ready\n"
        time.sleep(rng.uniform(0.0, 0.5))
        proc.send_signal(signum)
        code = proc.wait(timeout=60)
        proc.stdout.close()
        # SIGTERM, SIGHUP: the default action, delivered after the cleanup; SIGINT:
        # KeyboardInterrupt reached the top and Python exits by SIGINT
        assert code == -signum
        assert temporary_files(tmp_path) == []
        data = path.read_bytes()
        assert data == b"previous output" or (len(data) == size and data == data[:1] * size)


def test_handlers_are_restored_after_a_write(tmp_path):
    seen: list[int] = []

    def mine(signum, frame):
        seen.append(signum)

    # set what the test needs: pytest may have inherited SIGINT ignored (nohup, a background job)
    old = signal.signal(signal.SIGTERM, mine)
    old_int = signal.signal(signal.SIGINT, signal.default_int_handler)
    old_hup = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        write_atomic(tmp_path / "x", "x")
        assert signal.getsignal(signal.SIGTERM) is mine
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN  # an ignored signal stays ignored
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.05)
        assert seen == [signal.SIGTERM]
    finally:
        signal.signal(signal.SIGTERM, old)
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGHUP, old_hup)


def test_previous_python_handler_gets_the_signal_caught_mid_write(tmp_path):
    script = textwrap.dedent(
        """
        import os, signal, sys
        from leg_pin._util import atomic as _atomic
        seen = []
        signal.signal(signal.SIGTERM, lambda s, f: seen.append(s))
        real = os.replace
        def replace_after_signal(a, b):
            os.kill(os.getpid(), signal.SIGTERM)  # arrives while the temporary file exists
            real(a, b)
        _atomic.os.replace = replace_after_signal
        _atomic.write_atomic(sys.argv[1], "new")
        print(seen, sorted(os.listdir(os.path.dirname(sys.argv[1]))))
        """
    )
    path = tmp_path / "out.txt"
    path.write_text("old")
    result = subprocess.run(
        [sys.executable, "-c", script, str(path)], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"[{int(signal.SIGTERM)}] ['out.txt']"
    assert path.read_text() == "old"  # the write was abandoned, the previous output kept
