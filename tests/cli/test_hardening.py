"""The commands under bad input: every bad input gets one clear line and exit 2, no file is
half-written or wrongly replaced, nothing is left running.

One test (or a few) per class: numbers at the edges, bounds on work, empty results, output paths
(in process, through the wrapper ``main`` that the ``leg-pin`` command calls, in the test's folder),
signals (on the real command, ``python -m leg_pin ...`` in a subprocess); a hypothesis property over
the gait, trot and viewer options (in process too).
:func:`test_a_refusal_through_the_real_command_is_one_line` shows that the real command prints what
``main`` does.
"""

from __future__ import annotations

import json
import math
import os
import random
import re
import signal
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from io import StringIO
from pathlib import Path

import psutil
import pytest
from helpers import caught_signals, default_signals
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from leg_pin.cli import main
from leg_pin.errors import GaitError, OutputPathError, TrotError, ViewerError, WorkspaceError
from leg_pin.model.workspace import MAX_GRID, sample_workspace
from leg_pin.motion.gait import MAX_INSTANTS, GaitSpec, sample_times
from leg_pin.motion.quadrature import MAX_NODES, quadrature
from leg_pin.motion.trajectory_csv import read_csv
from leg_pin.motion.trot import TrotSpec
from leg_pin.viewer.limits import MAX_FPS, MAX_FRAMES, frame_count

REPO = Path(__file__).resolve().parents[1]
#: Any accepted or refused run of these tests finishes well within this [s] (bounded work).
RUN_TIMEOUT_S = 120.0


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _run_process(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    """``python -m leg_pin ARGV`` in ``cwd``, the checkout first on the path."""
    return subprocess.run(
        [sys.executable, "-m", "leg_pin", *argv],
        cwd=cwd,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=RUN_TIMEOUT_S,
    )


def _run(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    """``leg_pin.cli.main(ARGV)`` run in ``cwd`` (relative paths as the command sees them), its
    output captured."""
    out, err = StringIO(), StringIO()
    before = Path.cwd()
    os.chdir(cwd)
    try:
        with redirect_stdout(out), redirect_stderr(err):
            code = main(list(argv))
    finally:
        os.chdir(before)
    return subprocess.CompletedProcess(["leg-pin", *argv], code, out.getvalue(), err.getvalue())


def _one_error(proc: subprocess.CompletedProcess, sub: str) -> str:
    """The single error line of a refused run (exit 2, nothing on stdout, no traceback)."""
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"leg-pin {sub}: error: "), lines[0]
    return lines[0]


def _tmp_files(folder: Path) -> list[Path]:
    return [p for p in folder.rglob(".*") if p.name.endswith(".tmp")]


# -------------------------------------------------------------------------- 1. numbers at the edges
@pytest.mark.parametrize(
    "argv, words",
    [
        (["gait", "--swing", "1e-300"], ["--swing", "1e-300", "0.001 <= swing_s <= 1000 s"]),
        (["gait", "--stance", "1e300"], ["--stance", "0.001 <= stance_s <= 1000 s"]),
        (["energy", "--period", "1e300"], ["--period", "0.002 <= period_s <= 2000 s"]),
        (["energy", "--period", "1e-300"], ["--period", "0.002 <= period_s"]),
        (
            ["quadruped", "--no-sweep", "--no-hyq", "--period", "1e300"],
            ["--period", "period_s <= 2000 s"],
        ),
        (["gait", "--load", "1e308"], ["--load", "0 <= load_n <= 1e+06 N"]),
        (["energy", "--load", "1e308"], ["--load", "0 < load_n <= 1e+06 N"]),
        (["gait", "--step", "1e300"], ["--step", "0 <= step_m <= 10 m"]),
        (
            ["view-motion", "--live", "--live-seconds", "1e19"],
            ["--live-seconds", "0 <= seconds <= 86400 s"],
        ),
    ],
)
def test_numbers_at_the_edges_are_refused_with_the_limit(tmp_path, argv, words):
    line = _one_error(_run(*argv, cwd=tmp_path), argv[0])
    for word in words:
        assert word in line
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "argv",
    [["gait", "--swing", "1e-300"], ["view-quadruped", "--html", "o.html", "--periods", "1000000"]],
)
def test_a_refusal_through_the_real_command_is_one_line(tmp_path, argv):
    """The real command (a fresh interpreter) prints exactly what ``main`` does: one line,
    exit 2."""
    proc = _run_process(*argv, cwd=tmp_path)
    same = _run(*argv, cwd=tmp_path)
    assert (proc.returncode, proc.stdout, proc.stderr) == (
        same.returncode,
        same.stdout,
        same.stderr,
    )
    _one_error(proc, argv[0])
    assert list(tmp_path.iterdir()) == []


def test_the_library_refuses_the_same_edges():
    for changes, field in [
        ({"swing_s": 1e-300}, "swing_s"),
        ({"load_n": 1e308}, "load_n"),
        ({"step_m": 1e300}, "step_m"),
    ]:
        with pytest.raises(GaitError, match=f"{field}.*breaks the limit"):
            GaitSpec(**changes)
    with pytest.raises(GaitError, match="an integer of about 401 digits"):
        GaitSpec(step_m=10**400)
    with pytest.raises(TrotError, match="period_s"):
        TrotSpec("straight", 0.6, 0.1, period_s=1e300)
    with pytest.raises(TrotError, match="weight_n"):
        TrotSpec("straight", 0.6, 0.1, weight_n=1e308)


def test_the_extreme_accepted_gait_gives_finite_forces(tmp_path):
    """The shortest swing and stance with the largest load, a standing foot: exit 0, every CSV value
    finite."""
    out = tmp_path / "edge.csv"
    proc = _run("gait", "--swing", "1e-3", "--stance", "1e-3", "--load", "1e6", "--step", "0",
                "--lift", "0", "--instants", "101", "--csv", str(out), cwd=tmp_path)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    table = read_csv(out)  # refuses non-finite values
    assert len(table) == 101 and table.tau.max() < 1e9


# -------------------------------------------------------------------------- 2. bounds on work
@pytest.mark.parametrize(
    "argv, words",
    [
        (
            ["gait", "--instants", str(MAX_INSTANTS + 1)],
            [f"2 <= N <= {MAX_INSTANTS}", "--instants"],
        ),
        (["energy", "--nodes", str(MAX_NODES + 8)], [f"8 <= N <= {MAX_NODES}", "multiple of 8"]),
        (["workspace", "--grid", "100000"], [f"2 <= N <= {MAX_GRID}", "--grid"]),
        (["view-motion", "--html", "o.html", "--fps", "1e9"], [f"0 < fps <= {MAX_FPS:g}"]),
        (
            ["view-motion", "--html", "o.html", "--swing", "1000", "--stance", "1000"],
            [f"limit of {MAX_FRAMES} frames"],
        ),
        (
            ["view-quadruped", "--html", "o.html", "--periods", "1000000"],
            ["--periods", "1 <= N <= 100"],
        ),
        (
            ["view-quadruped", "--html", "o.html", "--fps", "240", "--periods", "100"],
            [f"limit of {MAX_FRAMES} frames"],
        ),
        (["study", "--peak-instants", "1000000000"], ["--peak-instants", f"N <= {MAX_INSTANTS}"]),
        (["study", "--jobs", "100000"], ["--jobs", "1 <= N <= 64"]),
        (["bench", "--repeats", "1000000"], ["--repeats", "1 <= N <= 100"]),
    ],
)
def test_unbounded_work_is_refused_with_the_limit(tmp_path, argv, words):
    start = time.perf_counter()
    line = _one_error(_run(*argv, cwd=tmp_path), argv[0])
    for word in words:
        assert word in line
    assert list(tmp_path.iterdir()) == []
    assert time.perf_counter() - start < 60.0  # refused before the work, not after


def test_a_csv_time_span_beyond_the_frame_limit_is_refused(tmp_path):
    csv_path = tmp_path / "slow.csv"
    assert _run("gait", "--swing", "500", "--stance", "500", "--step", "0.1", "--instants", "11",
                "--csv", str(csv_path), cwd=tmp_path).returncode == 0  # fmt: skip
    line = _one_error(
        _run("view-motion", "--csv", str(csv_path), "--html", "o.html", cwd=tmp_path), "view-motion"
    )
    assert "1000 s at 50 fps" in line and f"limit of {MAX_FRAMES} frames" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slow.csv"]


def test_the_library_bounds_match_the_command_line():
    spec = GaitSpec()
    assert len(sample_times(spec, MAX_INSTANTS)) == MAX_INSTANTS
    with pytest.raises(GaitError, match=str(MAX_INSTANTS)):
        sample_times(spec, MAX_INSTANTS + 1)
    assert len(quadrature(spec, MAX_NODES)[0]) == MAX_NODES
    with pytest.raises(Exception, match=str(MAX_NODES)):
        quadrature(spec, MAX_NODES + 8)
    with pytest.raises(WorkspaceError, match=str(MAX_GRID)):
        sample_workspace(MAX_GRID + 1)
    assert frame_count((MAX_FRAMES - 1) / 50.0, 50.0) == MAX_FRAMES
    with pytest.raises(ViewerError, match="frames"):
        frame_count(MAX_FRAMES / 50.0, 50.0)


# -------------------------------------------------------------------------- 3. empty results
def test_an_empty_workspace_is_a_clear_message(tmp_path):
    line = _one_error(
        _run("workspace", "--grid", "2", "--png", "ws.png", "--json", cwd=tmp_path), "workspace"
    )
    assert "no reachable foot point on the 2^3 stroke grid" in line
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(WorkspaceError, match="no reachable foot point"):
        sample_workspace(2).extent()


# -------------------------------------------------------------------------- 4. output paths
@pytest.mark.slow
def test_output_paths_are_checked_before_computing(tmp_path):
    (tmp_path / "folder.png").mkdir()
    (tmp_path / "plain").write_text("a file\n")
    readonly = tmp_path / "readonly.csv"
    readonly.write_text("keep me\n")
    readonly.chmod(0o444)
    cases = [
        (["workspace", "--png", "folder.png"], "it is a folder"),
        (["workspace", "--png", "missing/ws.png"], "output folder missing does not exist"),
        (["workspace", "--png", "plain/ws.png"], "plain is not a folder"),
        (["gait", "--csv", "readonly.csv"], "read-only"),
        (["gait", "--csv", "/dev/null"], "not a regular file"),
        (["quadruped", "--out", "plain"], "exists and is not a folder"),
        (["study", "--out", "plain/sub"], "plain is a file, not a folder"),
        (["crosscheck", "--out", "plain"], "exists and is not a folder"),
        (["generate-urdf", "--out", "plain/urdf"], "plain is a file, not a folder"),
        (["view-quadruped", "--html", "folder.png"], "it is a folder"),
        (
            ["workspace", "--png", "/proc/ws.png"],
            "cannot create files in /proc",
        ),  # unwritable even for root
    ]
    for argv, words in cases:
        proc = _run(*argv, cwd=tmp_path)
        line = _one_error(proc, argv[0])
        assert words in line and "cannot write" in line, line
        assert proc.stdout == ""  # refused before any progress or result
    assert readonly.read_text() == "keep me\n" and oct(readonly.stat().st_mode & 0o777) == "0o444"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.png", "plain", "readonly.csv"]


@pytest.mark.slow
def test_view_motion_refuses_to_overwrite_its_own_input(tmp_path):
    csv_path = tmp_path / "gait.csv"
    assert _run("gait", "--instants", "101", "--csv", str(csv_path), cwd=tmp_path).returncode == 0
    before = csv_path.read_bytes()
    (tmp_path / "sub").mkdir()
    link = tmp_path / "link.csv"
    link.symlink_to(csv_path)
    for html in ["gait.csv", "./sub/../gait.csv", str(csv_path), "link.csv"]:
        line = _one_error(
            _run("view-motion", "--csv", "gait.csv", "--html", html, cwd=tmp_path), "view-motion"
        )
        assert "it is the input --csv gait.csv; refusing to overwrite an input" in line
    assert csv_path.read_bytes() == before
    line = _one_error(
        _run("gait", "--params", "gait.csv", "--csv", "gait.csv", cwd=tmp_path), "gait"
    )
    assert "it is the input --params" in line
    assert csv_path.read_bytes() == before


def test_an_oserror_at_write_time_is_one_line(tmp_path, capsys, monkeypatch):
    """A disk that fills up after the up-front check: exit 2, one line, no traceback, nothing
    left."""
    import leg_pin.motion.trajectory_csv as trajectory_csv

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(trajectory_csv, "write_atomic", full)
    assert main(["gait", "--instants", "101", "--csv", str(tmp_path / "g.csv")]) == 2
    err = capsys.readouterr().err
    assert (
        err.count("\n") == 1
        and err.startswith("leg-pin gait: error: ")
        and "No space left on device" in err
    )
    assert list(tmp_path.iterdir()) == []


def test_output_path_errors_are_file_errors():
    assert issubclass(OutputPathError, OSError)


# -------------------------------------------------------------------------- 5. signals
def _descendants(proc: psutil.Process) -> list[psutil.Process]:
    try:
        return proc.children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _catches_sigterm(pid: int) -> bool:
    """leg_pin's handlers are installed (SIGTERM caught): the interpreter's start-up is over (the
    ~20 ms before any project code runs, where no program can answer a signal)."""
    return signal.SIGTERM in caught_signals(pid)


def _start(argv: list[str], cwd: Path) -> subprocess.Popen:
    """``python -m leg_pin argv`` in ``cwd``, output piped, with the default signal dispositions."""
    return subprocess.Popen(
        [sys.executable, "-m", "leg_pin", *argv],
        cwd=cwd,
        env=_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=default_signals,  # whatever pytest inherited (nohup, a background job)
    )


def _timed_run(argv: list[str], cwd: Path) -> tuple[str, float]:
    """Run ``leg-pin argv`` to its end; (stdout, seconds from leg_pin's handlers in place to its
    exit)."""
    popen = _start(argv, cwd)
    while popen.poll() is None and not _catches_sigterm(popen.pid):
        time.sleep(0.002)
    start = time.monotonic()
    out, err = popen.communicate(timeout=RUN_TIMEOUT_S)
    assert popen.returncode == 0, err.decode()
    return out.decode(), time.monotonic() - start


def _signal_during(argv: list[str], cwd: Path, sig: int, wait_for_children: int, delay_s: float):
    """Start ``leg-pin argv``, wait until its signal handlers are installed and it has
    ``wait_for_children`` descendants (0: none needed), then ``delay_s`` more, send ``sig``; return
    (exit code, stderr, every descendant seen)."""
    popen = _start(argv, cwd)
    seen: dict[int, psutil.Process] = {}
    try:
        parent = psutil.Process(popen.pid)
        deadline = time.monotonic() + 60.0
        while (
            time.monotonic() < deadline and popen.poll() is None and not _catches_sigterm(popen.pid)
        ):
            time.sleep(0.002)
        while time.monotonic() < deadline and popen.poll() is None:
            for child in _descendants(parent):
                seen[child.pid] = child
            if len(seen) >= wait_for_children:
                break
            time.sleep(0.01)
        stop = time.monotonic() + delay_s
        while time.monotonic() < stop and popen.poll() is None:
            for child in _descendants(parent):
                seen[child.pid] = child
            time.sleep(0.01)
        if popen.poll() is None:
            popen.send_signal(sig)
        _, err = popen.communicate(timeout=60)
    finally:
        if popen.poll() is None:
            popen.kill()
            popen.wait()
    return popen.returncode, err.decode(), list(seen.values())


def _assert_clean_exit(
    code: int, err: str, sub: str, sig: int, children: list[psutil.Process]
) -> None:
    expected = {signal.SIGTERM: (143, "terminated"), signal.SIGINT: (130, "interrupted")}[sig]
    assert "Traceback" not in err, err
    if code != 0:  # the run may have finished before the signal came
        assert (code, err.strip()) == (expected[0], f"leg-pin {sub}: {expected[1]}"), (code, err)
    _, alive = psutil.wait_procs(children, timeout=10)
    assert not alive, f"left running after {sig!r}: {[p.pid for p in alive]}"


@pytest.fixture
def signals_not_ignored():
    """The in-process signal tests need leg_pin's handlers in place, whatever pytest inherited:
    under ``nohup`` SIGHUP is ignored, in a background job SIGINT and SIGQUIT, and the command line
    leaves an ignored signal ignored. An ignored one gets a do-nothing handler for the test."""
    previous = {
        sig: signal.getsignal(sig)
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT)
    }
    for sig, old in previous.items():
        if old is signal.SIG_IGN:
            signal.signal(sig, lambda signum, frame: None)
    yield
    for sig, old in previous.items():
        signal.signal(sig, old)


@pytest.mark.parametrize(
    "sig, swallowed, code, line",
    [
        (signal.SIGTERM, False, 143, "leg-pin gait: terminated\n"),
        (signal.SIGTERM, True, 143, "leg-pin gait: terminated\n"),
        (signal.SIGHUP, True, 129, "leg-pin gait: hung up\n"),
        (signal.SIGINT, False, 130, "leg-pin gait: interrupted\n"),
        (signal.SIGINT, True, 0, ""),  # Ctrl-C handled by the command: its own exit code stands
    ],
    ids=[
        "sigterm-replaced",
        "sigterm-swallowed",
        "sighup-swallowed",
        "sigint-replaced",
        "sigint-handled",
    ],
)
def test_a_signal_whose_exception_c_code_replaced_or_swallowed_is_still_the_signal(
    monkeypatch, capsys, signals_not_ignored, sig, swallowed, code, line
):
    """A signal landing in an import's C code (numpy's) surfaces as an ImportError, or not at
    all."""
    import leg_pin.cli.gait as gait_command

    def run(args) -> int:
        try:
            os.kill(os.getpid(), sig)
            time.sleep(5.0)  # the handler raises here
        except BaseException:
            if not swallowed:
                raise ImportError('PyCapsule_Import could not import module "datetime"') from None
        return 0

    monkeypatch.setattr(gait_command, "run", run)
    assert main(["gait"]) == code
    assert capsys.readouterr().err == line


@pytest.mark.parametrize(
    "sig, code, word", [(signal.SIGTERM, 143, "terminated"), (signal.SIGINT, 130, "interrupted")]
)
def test_a_signal_inside_a_callback_that_cannot_raise_is_delivered_again(
    monkeypatch, capsys, signals_not_ignored, sig, code, word
):
    """The handler can run inside a weakref callback (the import system's module-lock one): its
    exception cannot leave it. No "Exception ignored ... Traceback" is printed, and the signal,
    delivered again, stops the command where it is (here a 5 s sleep), not at its end."""
    import weakref

    import leg_pin.cli.gait as gait_command

    class Lock:
        pass

    def run(args) -> int:
        lock = Lock()
        ref = weakref.ref(lock, lambda _: os.kill(os.getpid(), sig))  # noqa: F841 (kept alive until del)
        del lock  # the callback runs here and the handler raises inside it
        time.sleep(5.0)
        return 0

    monkeypatch.setattr(gait_command, "run", run)
    start = time.monotonic()
    assert main(["gait"]) == code
    assert time.monotonic() - start < 4.0  # stopped in the sleep
    assert capsys.readouterr().err == f"leg-pin gait: {word}\n"


@pytest.mark.parametrize(
    "write_fails, code, line",
    [
        (False, 130, "leg-pin gait: interrupted: wrote the results that finished\n"),
        (True, 2, "leg-pin gait: error: [Errno 28] No space left on device\n"),
    ],
    ids=["own-line", "then-an-error"],
)
def test_a_command_that_handles_ctrl_c_has_the_last_word(
    monkeypatch, capsys, signals_not_ignored, write_fails, code, line
):
    """design catches Ctrl-C and writes what finished: its own one line and 130 (no second line from
    the command line), or, if that write fails, the error's line and 2."""
    import leg_pin.cli.gait as gait_command

    def run(args) -> int:
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5.0)
        except KeyboardInterrupt:
            if write_fails:
                raise OSError(28, "No space left on device") from None
            print("leg-pin gait: interrupted: wrote the results that finished", file=sys.stderr)
        return 130

    monkeypatch.setattr(gait_command, "run", run)
    assert main(["gait"]) == code
    assert capsys.readouterr().err == line


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["sigterm", "sigint"])
def test_a_signal_during_a_long_write_leaves_the_previous_output_intact(tmp_path, sig):
    """A 5 MB page: the signal at random points after leg_pin's handlers are in place, one in the
    recording and two in the page's packing and write, as the reference run measured them."""
    rng = random.Random(11 + int(sig))
    page = tmp_path / "trot.html"
    argv = ["view-quadruped", "--html", str(page), "--fps", "240", "--periods", "2"]
    out, after_handlers_s = _timed_run(argv, tmp_path)
    # "recorded ... in R s; page of 5.15 MB written in W s": the page is packed and written in the
    # last W s
    write_s = float(re.search(r"; page of .* written in ([0-9.]+) s", out).group(1))
    write_start_s = after_handlers_s - write_s
    previous = page.read_bytes()
    interrupted = 0
    delays = (
        rng.uniform(0.25, 0.6) * write_start_s,
        *(write_start_s + rng.uniform(0.0, 0.8) * write_s for _ in "ab"),
    )
    for delay in delays:
        code, err, children = _signal_during(argv, tmp_path, sig, 0, delay)
        _assert_clean_exit(code, err, "view-quadruped", sig, children)
        interrupted += code != 0
        assert _tmp_files(tmp_path) == []
        assert page.read_bytes() == previous  # the same page (rewritten whole, or left as it was)
        assert sorted(p.name for p in tmp_path.iterdir()) == ["trot.html"]
    assert interrupted >= 1


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["sigterm", "sigint"])
def test_a_signal_during_the_study_stops_its_workers(tmp_path, sig):
    rng = random.Random(7 + int(sig))
    out = tmp_path / "study"
    out.mkdir()
    (out / "report.md").write_text("previous report\n")
    argv = ["study", "--out", str(out), "--no-convergence", "--peak-instants", "101", "--nodes",
            "64", "--jobs", "2", "--quiet"]  # fmt: skip
    interrupted = 0
    for delay in (rng.uniform(0.0, 0.5), rng.uniform(0.5, 1.5)):
        # wait for the pool's two workers, then a random moment
        code, err, children = _signal_during(argv, tmp_path, sig, 2, delay)
        assert len(children) >= 2, "the study's pool never started"
        _assert_clean_exit(code, err, "study", sig, children)
        interrupted += code != 0
        assert _tmp_files(tmp_path) == []
        report = (out / "report.md").read_text()
        # as it was, or the new one (whole: written to a temporary file, then renamed); a signal
        # after the rename ends the run with the new report in place
        assert report == "previous report\n" or (report.startswith("# ") and "claim" in report), (
            report
        )
    assert interrupted >= 1


# -------------------------------------------------------------------------- property: every option
_EDGES = [
    0.0,
    -1.0,
    1e-300,
    1e-3,
    5e-4,
    0.002,
    1e3,
    2e3,
    1e6,
    1e300,
    1e308,
    math.nan,
    math.inf,
    -math.inf,
]
_edge = st.sampled_from(_EDGES)


def _mostly(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Mostly a usable value in [lo, hi], sometimes an edge of floating point or of a limit."""
    usable = st.floats(lo, hi, allow_nan=False)
    return st.one_of(usable, usable, usable, _edge)


_counts = st.one_of(
    st.integers(2, 3000), st.sampled_from([-1, 0, 1, 2, 8, 101, 16384, 20001, 20002, 10**9])
)
_node_counts = st.one_of(
    st.integers(1, 200).map(lambda k: 8 * k), st.sampled_from([-8, 0, 7, 16392, 10**9])
)
_TOKEN = re.compile(r"\b(nan|inf|infinity)\b", re.IGNORECASE)


def _options(draw, names: dict[str, st.SearchStrategy]) -> list[str]:
    argv: list[str] = []
    for name, strategy in names.items():
        if draw(st.booleans()):
            argv += [f"--{name}", repr(draw(strategy))]
    return argv


def _check_run(folder: Path, sub: str, argv: list[str], output: Path | None) -> None:
    start = time.perf_counter()
    run = _run(*argv, cwd=folder)
    seconds = time.perf_counter() - start
    code, out, err = run.returncode, run.stdout, run.stderr
    event(f"{sub} exit {code}")  # pytest --hypothesis-show-statistics: both outcomes are exercised
    assert seconds < RUN_TIMEOUT_S
    assert code in (0, 2), (argv, code, err)
    assert _tmp_files(folder) == []
    if code == 2:
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"leg-pin {sub}: error: "), (argv, err)
        assert out == "" and (output is None or not output.exists()), argv
        return
    assert not _TOKEN.search(out), (argv, out)
    if output is not None:
        if output.suffix == ".csv":
            read_csv(output)  # complete and finite
        else:
            assert output.read_text().rstrip().endswith("</html>")
        output.unlink()
    assert list(folder.iterdir()) == []


_GAIT = {"step": _mostly(0.0, 0.3), "lift": _mostly(0.0, 0.25), "swing": _mostly(0.2, 3.0),
         "stance": _mostly(0.2, 3.0), "load": _mostly(0.0, 5000.0), "height": _mostly(0.6, 0.9),
         "instants": _counts}  # fmt: skip
_TROT = {"step": _mostly(0.01, 0.8), "lift": _mostly(0.0, 0.2), "period": _mostly(0.4, 4.0),
         "load": _mostly(1.0, 5000.0), "height": _mostly(0.6, 0.9)}  # fmt: skip


@pytest.mark.slow
@settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_property_gait_and_trot_options(tmp_path_factory, data):
    folder = tmp_path_factory.mktemp("prop")
    if data.draw(st.booleans()):
        csv_path = folder / "gait.csv"
        argv = [
            "gait",
            *_options(data.draw, _GAIT),
            "--direction",
            data.draw(st.sampled_from(["straight", "lateral"])),
        ]
        _check_run(folder, "gait", [*argv, "--csv", str(csv_path)], csv_path)
    else:
        nodes = ["--nodes", str(data.draw(_node_counts))] if data.draw(st.booleans()) else []
        _check_run(
            folder, "energy", ["energy", *_options(data.draw, _TROT), *nodes, "--json"], None
        )


_fps = st.one_of(
    st.floats(1.0, 60.0),
    st.floats(1.0, 60.0),
    st.sampled_from([0.0, 1e-9, 240.0, 241.0, 1e9, math.nan]),
)


@pytest.mark.slow
@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_property_viewer_options(tmp_path_factory, data):
    folder = tmp_path_factory.mktemp("view")
    page = folder / "page.html"
    if data.draw(st.booleans()):
        gait = {key: _GAIT[key] for key in ("step", "lift", "swing", "stance")}
        argv = ["view-motion", *_options(data.draw, gait), "--fps", repr(data.draw(_fps))]
        _check_run(folder, "view-motion", [*argv, "--instants", "101", "--html", str(page)], page)
    else:
        periods = str(data.draw(st.sampled_from([0, 1, 1, 2, 101])))
        trot = {"step": _TROT["step"], "period": _TROT["period"]}
        argv = ["view-quadruped", *_options(data.draw, trot), "--periods", periods]
        _check_run(
            folder,
            "view-quadruped",
            [*argv, "--fps", repr(data.draw(_fps)), "--html", str(page)],
            page,
        )


def test_json_outputs_are_strict_json(tmp_path):
    """--json prints standard JSON: no NaN or Infinity tokens."""
    proc = _run("energy", "--json", "--nodes", "64", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr

    def refuse(token: str) -> None:
        raise AssertionError(f"non-finite JSON token {token}")

    json.loads(proc.stdout, parse_constant=refuse)
