"""The library under bad input: how it writes files and what it accepts to read.

Grouped by kind of abuse: replacing files, signals during a write, input files that are not
text, YAML abuse, CSV details, the physics of loaded URDFs, gaps of the parameter API; plus a
property test over mutated parameter files and the guarantees that held before (YAML tags
refused, XML entities inert, concurrent writers leaving one complete file).
"""

from __future__ import annotations

import dataclasses
import math
import os
import random
import re
import shutil
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
from importlib import resources
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from leg_pin._atomic import check_output_writable, write_atomic
from leg_pin.errors import (
    ModelFileError,
    OutputPathError,
    ParameterError,
    ParameterFileError,
    TrajectoryFileError,
)
from leg_pin.loaders import load_pinocchio
from leg_pin.model import loader
from leg_pin.model._loader import build_closed_loop_model, leg_from_parameters
from leg_pin.model.loader import read_sidecar, urdf_dir
from leg_pin.model.params import LegParameters, default_parameters, load_parameters
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.model.urdf_check import check_model_inertias
from leg_pin.motion import trajectory_csv
from leg_pin.motion.trajectory_csv import COLUMNS, read_csv

PARAMS_TEXT = resources.files("leg_pin").joinpath("data", "hybrid_leg.yaml").read_text()
QUADRUPED_TEXT = resources.files("leg_pin").joinpath("data", "quadruped.yaml").read_text()
DESIGN_PROBLEM_TEXT = resources.files("leg_pin").joinpath("data", "design_problem.yaml").read_text()
LEG_URDF = urdf_dir() / "hybrid_leg.urdf"
LEG_SIDECAR = urdf_dir() / "hybrid_leg.loops.yaml"
#: Longest message a refused input may produce [characters].
MAX_MESSAGE_CHARS = 400


def _one_line(exc: BaseException) -> str:
    text = str(exc)
    assert "\n" not in text, f"message spans lines: {text!r}"
    assert len(text) <= MAX_MESSAGE_CHARS, f"message of {len(text)} characters"
    return text


def _temps(folder: Path) -> list[str]:
    return sorted(name for name in os.listdir(folder) if name.endswith(".tmp"))


# ------------------------------------------------------------------------------ class 5: replacing files
def test_devices_and_links_to_them_are_written_not_replaced(tmp_path):
    before = os.stat("/dev/null")
    write_atomic("/dev/null", "x" * 1000)
    link = tmp_path / "null_link"
    link.symlink_to("/dev/null")
    write_atomic(link, b"bytes")
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and (after.st_ino, after.st_rdev) == (before.st_ino, before.st_rdev)
    assert link.is_symlink() and os.readlink(link) == "/dev/null"
    assert _temps(tmp_path) == []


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
    code = "import sys; from leg_pin._atomic import write_atomic; print('before', flush=True); "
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
    assert _temps(tmp_path) == [] and _temps(tmp_path / "real") == []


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
    from leg_pin._atomic import write_atomic
    # this test's dispositions, whatever the child inherited (nohup, a background job: SIGINT ignored)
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
        subprocess.Popen([sys.executable, "-c", _WRITER, str(path), str(n), "8"], stdout=subprocess.DEVNULL)
        for n in sizes
    ]
    for proc in procs:
        assert proc.wait(timeout=120) == 0
    data = path.read_bytes()
    assert len(data) in sizes and data == data[:1] * len(data)
    assert _temps(tmp_path) == []


# ------------------------------------------------------------------------------ class 6: signals
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP])
def test_signal_during_a_long_write_leaves_no_temporary_file_and_the_old_output(tmp_path, signum):
    path = tmp_path / "out.bin"
    path.write_bytes(b"previous output")
    size = 40_000_000
    rng = random.Random(11 + signum)
    for _ in range(4):
        proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(path), str(size), "1000"], stdout=subprocess.PIPE)
        assert proc.stdout is not None and proc.stdout.readline() == b"ready\n"
        time.sleep(rng.uniform(0.0, 0.5))
        proc.send_signal(signum)
        code = proc.wait(timeout=60)
        proc.stdout.close()
        # SIGTERM, SIGHUP: the default action, delivered after the cleanup; SIGINT: KeyboardInterrupt
        # reached the top and Python exits by SIGINT
        assert code == -signum
        assert _temps(tmp_path) == []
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
        from leg_pin import _atomic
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
    result = subprocess.run([sys.executable, "-c", script, str(path)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"[{int(signal.SIGTERM)}] ['out.txt']"
    assert path.read_text() == "old"  # the write was abandoned, the previous output kept


# ------------------------------------------------------------------------------ class 7: files that are not text
BINARY = bytes(range(256)) * 4


def test_binary_and_non_utf8_input_files_give_clear_errors(tmp_path):
    binary = tmp_path / "binary.bin"
    binary.write_bytes(BINARY)
    latin = tmp_path / "latin.yaml"
    latin.write_bytes("name: caf\xe9\n".encode("latin-1"))
    for path, expect in ((binary, "binary, not text"), (latin, "not UTF-8 text")):
        with pytest.raises(ParameterFileError, match=expect) as info:
            load_parameters(path)
        _one_line(info.value)
        with pytest.raises(ParameterFileError, match=expect):
            load_quadruped_parameters(path)
        with pytest.raises(ModelFileError, match=expect):
            read_sidecar(path)
    with pytest.raises(TrajectoryFileError, match="binary, not text"):
        read_csv(binary)
    latin_csv = tmp_path / "latin.csv"
    latin_csv.write_bytes(",".join(COLUMNS).encode() + b"\n\xe9\n")
    with pytest.raises(TrajectoryFileError, match="not UTF-8 text"):
        read_csv(latin_csv)
    urdf = tmp_path / "leg.urdf"
    urdf.write_bytes(LEG_URDF.read_bytes() + b"\0\0")
    with pytest.raises(ModelFileError, match="binary, not text"):
        build_closed_loop_model(urdf, LEG_SIDECAR)


# ------------------------------------------------------------------------------ class 8: YAML abuse
@pytest.mark.parametrize(
    "text, message",
    [
        ("a: &x [1, 2]\nb: *x\n", "anchors (&name) are not allowed (line 1"),
        ("b: *x\n", "aliases (*name) are not allowed"),
        ("a:\n  <<: {b: 1}\n", "merge keys (<<) are not allowed (line 2"),
        ("geometry: {}\ngeometry: {}\n", "duplicate key 'geometry' (line 2, column 1)"),
        ("1: 2\n", "key 1 is not a string"),
        ("[" * 100_000 + "]" * 100_000, "nesting deeper than 16 levels"),
        ("a: " + "9" * 5000 + "\n", "integer with too many digits"),
        ("!!python/object/apply:os.system ['true']\n", "could not determine a constructor"),
    ],
)
def test_yaml_constructs_parameter_files_do_not_need_are_refused(tmp_path, text, message):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    for load in (load_parameters, load_quadruped_parameters):
        started = time.perf_counter()
        with pytest.raises(ParameterFileError) as info:
            load(path)
        assert time.perf_counter() - started < 5.0
        assert message in _one_line(info.value)
    with pytest.raises(ModelFileError, match=re.escape(message)):
        read_sidecar(path)


def test_alias_bomb_is_refused_at_once(tmp_path):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, 10)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ParameterFileError, match="anchors") as refused:
        load_parameters(path)
    # refused at the first anchor, on line 1: nothing was expanded (a bomb of 9^10 nodes)
    assert "(line 1, " in str(refused.value), str(refused.value)


def test_size_cap_and_many_unknown_keys(tmp_path):
    huge = tmp_path / "huge.yaml"
    huge.write_text("".join(f"k{i}: {i}\n" for i in range(150_000)))
    with pytest.raises(ParameterFileError, match="larger than the limit of 262144 bytes") as info:
        load_parameters(huge)
    _one_line(info.value)
    raw = yaml.safe_load(PARAMS_TEXT)
    raw.update({f"unknown_{i}": i for i in range(10_000)})
    many = tmp_path / "many.yaml"
    many.write_text(yaml.safe_dump(raw))
    with pytest.raises(ParameterError, match=r"unknown key\(s\) unknown_0, unknown_1, .* and 9995 more") as info:
        load_parameters(many)
    _one_line(info.value)


def test_integer_beyond_float_range_names_the_key(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(re.sub(r"l7_m: [^\s#]+", "l7_m: " + "9" * 400, PARAMS_TEXT))
    with pytest.raises(ParameterError, match=r"geometry\.l7_m = <integer of about 400 digits>: beyond the range"):
        load_parameters(path)


def test_huge_values_are_not_repeated_in_messages(tmp_path):
    raw = yaml.safe_load(PARAMS_TEXT)
    raw["geometry"]["l_m"] = list(range(20_000))
    raw["inertia"]["leg_frame"]["com_xyz_m"] = "x" * 50_000
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(raw, width=1_000_000))
    assert path.stat().st_size < 256 * 1024  # under the size cap: the values themselves reach the checks
    with pytest.raises(ParameterError, match=r"geometry\.l_m = \[0, 1, 2, 3, \.\.\.\]: expected a number") as info:
        load_parameters(path)
    _one_line(info.value)


# ------------------------------------------------------------------------------ class 9: CSV details
def _write_gait_csv(path: Path, n: int = 5, dt: float = 0.01, bom: bool = False, times=None) -> None:
    rows = [",".join(COLUMNS)]
    for t in times if times is not None else [i * dt for i in range(n)]:
        rows.append(",".join([repr(t)] + [repr(0.1 * (j + 1)) for j in range(len(COLUMNS) - 1)]))
    data = ("\n".join(rows) + "\n").encode()
    path.write_bytes((b"\xef\xbb\xbf" if bom else b"") + data)


def test_csv_with_utf8_bom_reads_like_without(tmp_path):
    plain, marked = tmp_path / "plain.csv", tmp_path / "bom.csv"
    _write_gait_csv(plain)
    _write_gait_csv(marked, bom=True)
    a, b = read_csv(plain), read_csv(marked)
    for name, column in a.columns().items():
        assert np.array_equal(column, b.columns()[name])


def test_csv_huge_field_is_a_clear_error(tmp_path):
    path = tmp_path / "huge.csv"
    _write_gait_csv(path, n=2)
    with path.open("a") as handle:
        handle.write('"' + "9" * 200_000 + '"' + ",0" * (len(COLUMNS) - 1) + "\n")
    with pytest.raises(TrajectoryFileError, match=r"line 4: field larger than field limit") as info:
        read_csv(path)
    _one_line(info.value)
    wide = tmp_path / "wide.csv"
    _write_gait_csv(wide, n=2)
    with wide.open("a") as handle:
        handle.write("x" * 100_000 + ",0" * (len(COLUMNS) - 1) + "\n")
    with pytest.raises(TrajectoryFileError, match=r"line 4, column 't': 'xxxx.*' is not a number") as info:
        read_csv(wide)
    _one_line(info.value)


def test_csv_rows_and_time_span_are_bounded(tmp_path, monkeypatch):
    span = tmp_path / "span.csv"
    _write_gait_csv(span, n=3, dt=2000.0)  # 4000 s
    with pytest.raises(TrajectoryFileError, match="time spans 4000 s .* more than the limit of 3600 s"):
        read_csv(span)
    overflow = tmp_path / "overflow.csv"
    _write_gait_csv(overflow, times=[-1.5e308, 1.5e308])  # the difference overflows
    with pytest.raises(TrajectoryFileError, match="time spans inf s"):
        read_csv(overflow)
    monkeypatch.setattr(trajectory_csv, "MAX_ROWS", 10)
    ok, rows = tmp_path / "ok.csv", tmp_path / "rows.csv"
    _write_gait_csv(ok, n=10)
    assert len(read_csv(ok)) == 10
    _write_gait_csv(rows, n=11)
    with pytest.raises(TrajectoryFileError, match="more than the limit of 10 samples"):
        read_csv(rows)


def test_csv_writer_refuses_what_the_reader_would(tmp_path):
    from leg_pin.motion.gait import FootTrajectory

    n = 3
    t = np.array([0.0, 2000.0, 4000.0])
    zeros = np.zeros((n, 3))
    fields = {f.name for f in dataclasses.fields(FootTrajectory)}
    traj = FootTrajectory(**{name: (t if name == "t" else zeros) for name in fields})
    path = tmp_path / "g.csv"
    with pytest.raises(TrajectoryFileError, match="more than the limit of 3600 s"):
        trajectory_csv.write_csv(path, traj, zeros, zeros, zeros)
    assert not path.exists() and _temps(tmp_path) == []


# ------------------------------------------------------------------------------ class 10: physics of loaded URDFs
def _mutated_leg(tmp_path: Path, link: str, mass: str | None = None, inertia: str | None = None) -> Path:
    text = LEG_URDF.read_text()
    block = re.search(rf'<link name="{link}">.*?</inertial>', text, re.S)
    assert block is not None, link
    part = block.group(0)
    if mass is not None:
        part = re.sub(r'<mass value="[^"]*"/>', f'<mass value="{mass}"/>', part)
    if inertia is not None:
        part = re.sub(r"<inertia [^>]*/>", inertia, part)
    path = tmp_path / "hybrid_leg.urdf"
    path.write_text(text[: block.start()] + part + text[block.end() :])
    shutil.copy(LEG_SIDECAR, tmp_path / "hybrid_leg.loops.yaml")
    return path


@pytest.mark.parametrize(
    "mass, inertia, message",
    [
        ("-1.0", None, "link leg_frame: mass -1.0 kg must be finite and >= 0"),
        ("nan", None, "link leg_frame: <mass value> = 'nan' is not finite"),
        ("heavy", None, "link leg_frame: <mass value> = 'heavy' is not a number"),
        ("1e999", None, "is not finite"),
        (None, '<inertia ixx="-0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>', "not positive definite"),
        (None, '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.1"/>', "triangle inequality"),
        (None, '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="inf"/>', "<inertia izz> = 'inf'"),
        (None, '<inertia ixx="0.1" ixy="0" iyy="0.1" iyz="0" izz="0.1"/>', "<inertia ixz> is missing"),
        ("0", None, "mass 0 with a non-zero inertia"),
    ],
)
def test_non_physical_inertials_are_refused_naming_the_link(tmp_path, mass, inertia, message):
    path = _mutated_leg(tmp_path, "leg_frame", mass, inertia)
    with pytest.raises(ModelFileError) as info:
        load_pinocchio("leg", urdf_path=path)
    assert message in _one_line(info.value)


def test_massless_frame_is_accepted(tmp_path):
    zero = '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
    path = _mutated_leg(tmp_path, "foot", "0.0", zero)
    leg = load_pinocchio("leg", urdf_path=path)
    assert math.isclose(sum(i.mass for i in leg.model.inertias), 16.75 - 0.8, rel_tol=1e-12)


def test_an_inertial_the_parser_dropped_is_noticed_by_the_model_check(tmp_path):
    # Independent of the file check: urdfdom drops the <inertial> with mass "heavy" (12.75 kg load)
    path = _mutated_leg(tmp_path, "leg_frame", "heavy")
    model = pin.buildModelFromXML(path.read_text())
    assert math.isclose(sum(i.mass for i in model.inertias), 12.75, rel_tol=1e-12)
    with pytest.raises(ModelFileError, match="weighs 12.75 kg but the file's links total 16.75 kg"):
        check_model_inertias(model, "URDF x", 16.75)
    check_model_inertias(pin.buildModelFromUrdf(str(LEG_URDF)), "URDF leg", 16.75)


def test_packaged_models_pass_the_check(leg, robot):
    check_model_inertias(leg.model, "leg", 16.75)
    check_model_inertias(robot.model, "quadruped", None)


def test_xml_entities_stay_inert(tmp_path):
    text = LEG_URDF.read_text()
    declared = text.replace("<robot", '<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n<robot', 1)
    bomb = '<!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>'
    for doc in (declared, text.replace("<robot", bomb + "\n<robot", 1)):
        path = tmp_path / "hybrid_leg.urdf"
        path.write_text(doc)
        shutil.copy(LEG_SIDECAR, tmp_path / "hybrid_leg.loops.yaml")
        started = time.perf_counter()
        with pytest.raises(ModelFileError, match="DTDs and entities are not allowed"):
            load_pinocchio("leg", urdf_path=path)
        assert time.perf_counter() - started < 5.0


# ------------------------------------------------------------------------------ class 11: API gaps
def test_replace_with_a_bad_field_names_it():
    p = default_parameters()
    with pytest.raises(ParameterError, match=r"unknown parameter gravty \(known here: geometry, limits"):
        p.replace(gravty=9.8)
    with pytest.raises(ParameterError, match=r"unknown parameter inertia\.foot\.masss \(known here: mass"):
        p.replace(inertia__foot__masss=1.0)
    with pytest.raises(ParameterError, match=r"unknown parameter gravity\.x: gravity has no fields"):
        p.replace(gravity__x=1.0)
    with pytest.raises(ParameterError, match=r"geometry\.l = 'long': expected a number"):
        p.replace(geometry__l="long")
    with pytest.raises(ParameterError, match=r"geometry = 5: expected Geometry"):
        p.replace(geometry=5)
    q = p.replace(inertia__foot__mass=0.9)
    assert q.inertia.foot.mass == 0.9 and math.isclose(q.inertia.total_mass(), 16.85, rel_tol=1e-12)


def test_mass_scale_must_give_finite_masses():
    p = default_parameters()
    with pytest.raises(ParameterError, match=r"mass scale factor 1e\+308: .* must be finite"):
        p.with_mass_scale(1e308)
    with pytest.raises(ParameterError, match="mass scale factor 1e-320"):
        p.with_mass_scale(1e-320)
    with pytest.raises(ParameterError, match="mass scale factor must be finite and > 0, got True"):
        p.with_mass_scale(True)  # type: ignore[arg-type]


def test_leg_from_parameters_validates():
    with pytest.raises(ParameterError, match="expected LegParameters, got dict"):
        leg_from_parameters({})  # type: ignore[arg-type]
    p = default_parameters()
    broken = dataclasses.replace(
        p, inertia=dataclasses.replace(p.inertia, foot=dataclasses.replace(p.inertia.foot, mass=-1.0))
    )
    with pytest.raises(ParameterError, match=r"leg_from_parameters: inertia\.foot\.mass = -1.0"):
        leg_from_parameters(broken)
    assert isinstance(leg_from_parameters(p).model, pin.Model)


# ------------------------------------------------------------------------------ property: mutated parameter files
NASTY = [
    "9" * 400,
    "-" + "9" * 5000,
    ".nan",
    "-.inf",
    "1e400",
    "0",
    "-1",
    "true",
    "null",
    "~",
    "'text'",
    "[1, 2, 3]",
    "{a: 1}",
    "&anchor 1",
    "*alias",
    "<<: {x: 1}",
    "!!python/name:os.system",
    "!!binary aGVsbG8=",
    "!!set {a, b}",
    "2001-12-14",
    "[" * 40,
    "'" + "x" * 10_000 + "'",
    "\t",
    "- - -",
]


@st.composite
def mutated_parameter_text(draw, source: str = PARAMS_TEXT):
    lines = source.splitlines()
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "delete", "duplicate", "insert", "indent"]))
        value_lines = [i for i, line in enumerate(lines) if re.match(r"\s*\w+:\s*[^\s#]", line)]
        if kind == "value" and value_lines:
            i = draw(st.sampled_from(value_lines))
            key, _, _ = lines[i].partition(":")
            lines[i] = f"{key}: {draw(st.sampled_from(NASTY) | st.text(max_size=20))}"
            continue
        i = draw(st.integers(0, len(lines) - 1))
        if kind == "delete":
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "insert":
            lines.insert(i, draw(st.sampled_from(NASTY) | st.text(max_size=40)))
        else:
            lines[i] = " " * draw(st.integers(1, 4)) + lines[i]
        if not lines:
            break
    text = "\n".join(lines) + "\n"
    data = text.encode("utf-8", "surrogatepass")
    if draw(st.booleans()):
        cut = draw(st.integers(0, len(data)))
        data = data[:cut] + draw(st.binary(max_size=16)) + data[cut:]
    return data


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=mutated_parameter_text())
def test_mutated_parameter_files_load_or_fail_with_one_line(data):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.yaml"
        path.write_bytes(data)
        started = time.perf_counter()
        try:
            params = load_parameters(path)
        except (ParameterError, ParameterFileError) as exc:
            text = _one_line(exc)
            assert text.strip(), "empty message"
        else:
            assert isinstance(params, LegParameters)
            values = [v for f in dataclasses.fields(params.geometry) for v in [getattr(params.geometry, f.name)]]
            assert all(math.isfinite(v) for v in values) and math.isfinite(params.inertia.total_mass())
            assert 0 < params.inertia.crank.com <= params.geometry.l  # the centre of mass on the crank's arm
        assert time.perf_counter() - started < 5.0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=mutated_parameter_text(QUADRUPED_TEXT))
def test_mutated_quadruped_files_load_clear_of_collisions_or_fail_with_one_line(data):
    from leg_pin.errors import LegPinError
    from leg_pin.quadruped.clearance import check_clearance

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.yaml"
        path.write_bytes(data)
        try:
            params = load_quadruped_parameters(path)
            check_clearance(params)  # what every command checks after loading (legs clear at the stance)
        except LegPinError as exc:
            text = _one_line(exc)
            assert text.strip() and "\n" not in text
        else:
            assert math.isfinite(params.robot_weight) and params.robot_weight > 0
            assert all(math.isfinite(v) and v > 0 for v in params.trunk_size)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=mutated_parameter_text(DESIGN_PROBLEM_TEXT))
def test_mutated_design_problem_files_load_with_bounded_work_or_fail_with_one_line(data):
    from leg_pin.analysis.design.problem import MAX_POP_SIZE, MAX_SAMPLES_PER_DESIGN, load_problem
    from leg_pin.errors import LegPinError
    from leg_pin.model.workspace import MAX_GRID

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.yaml"
        path.write_bytes(data)
        started = time.perf_counter()
        try:
            problem = load_problem(path)
        except LegPinError as exc:
            assert _one_line(exc).strip()
        else:
            gaits = problem.peak_gaits
            per_design = (len(gaits.straight_steps_m) + len(gaits.lateral_steps_m)) * gaits.samples
            per_design += len(problem.trots.cases) * problem.trots.samples
            assert per_design <= MAX_SAMPLES_PER_DESIGN
            assert 2 <= problem.constraints.workspace_grid <= MAX_GRID and 4 <= problem.pop_size <= MAX_POP_SIZE
        assert time.perf_counter() - started < 5.0


def test_default_loaders_still_agree_with_the_packaged_files():
    raw = yaml.safe_load(PARAMS_TEXT)
    assert load_parameters() == default_parameters()
    assert raw["geometry"]["l_m"] == default_parameters().geometry.l
    assert load_quadruped_parameters().robot_weight == yaml.safe_load(QUADRUPED_TEXT)["trunk"]["robot_weight_n"]
    assert loader.MAX_URDF_BYTES > LEG_URDF.stat().st_size


@pytest.mark.parametrize(
    "old, new, message",
    [
        (
            "robot_weight_n: ",
            "robot_weight_n: " + "9" * 400 + " #",
            "trunk.robot_weight_n = <integer of about 400 digits>",
        ),
        ("size_m: ", "size_m: [1.0e+200, 0.4, 0.2] #", "the trunk's inertia overflows the float range"),
        ("x_m: ", "x_m: .nan #", "hips.x_m = nan: must be finite"),
    ],
)
def test_quadruped_file_values_at_the_edges_name_the_key(tmp_path, old, new, message):
    lines = QUADRUPED_TEXT.splitlines()
    i = next(k for k, line in enumerate(lines) if line.strip().startswith(old))
    indent = lines[i][: len(lines[i]) - len(lines[i].lstrip())]
    lines[i] = indent + new
    path = tmp_path / "q.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ParameterError) as info:
        load_quadruped_parameters(path)
    assert message in _one_line(info.value)
    with pytest.raises(ParameterError, match="expected LegParameters, got str"):
        load_quadruped_parameters(None, leg="leg")  # type: ignore[arg-type]
