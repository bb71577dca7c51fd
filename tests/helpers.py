"""Helpers shared by the tests: the one tolerance helper, seeded reachable samples, process and
browser probes, the documented snippets' runner (README and docs pages), and the bad-input helpers
(packaged input files as text, one-line messages, mutated parameter files).

Imported as ``from helpers import ...`` (``tests/`` is on pytest's ``pythonpath``). Fixtures live in
``conftest.py``; nothing is imported from there.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from hypothesis import strategies as st

from leg_pin.model.kinematics import forward_kinematics, within_limits
from leg_pin.model.params import LegParameters, default_parameters

#: The repository root (tests/ sits directly below it).
REPO = Path(__file__).resolve().parents[1]

#: How closely the exact geometry (the analytic model, from the parameters) and a model read from
#: the committed files agree: the files hold 13 significant digits, no digit below 1e-13 (m, rad),
#: so their loops close to ~6e-13 m and a length or a Jacobian entry differs by up to ~1e-13
#: (relative) from the parameters'. Comparisons of the two allow :data:`FILE_GEOMETRY_RTOL` of each
#: quantity's scale.
FILE_GEOMETRY_RTOL = 2e-12

#: Environment variable naming the chromium executable of the browser tests.
CHROMIUM_ENV = "LEG_PIN_CHROMIUM"
#: Where Debian's chromium lives (what ``.ci/install_browser.sh`` installs).
DEFAULT_CHROMIUM = "/usr/bin/chromium"


def assert_close(
    actual, expected, *, atol: float = 0.0, rtol: float = 0.0, what: str = "value"
) -> None:
    """Assert ``|actual - expected| <= atol + rtol * scale`` elementwise.

    The scale is the largest ``|expected|``, so relative tolerances are relative to the case's
    magnitude, not per entry. The message reports the largest error, where it is, and the tolerance.

    Args:
        actual: The computed value (array-like, any shape).
        expected: The reference value (same shape as ``actual``).
        atol: Absolute tolerance, in the unit of the values.
        rtol: Tolerance relative to the largest ``|expected|`` (dimensionless).
        what: Name of the quantity, for the message.

    Raises:
        AssertionError: If the shapes differ, an entry is not finite, or the error exceeds the
            tolerance.
    """
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} != {expected.shape}"
    assert np.isfinite(actual).all(), f"{what}: non-finite entries"
    scale = float(np.abs(expected).max()) if expected.size else 0.0
    tol = atol + rtol * scale
    err = np.abs(actual - expected)
    worst = float(err.max()) if err.size else 0.0
    if worst > tol:
        idx = np.unravel_index(int(np.argmax(err)), err.shape)
        raise AssertionError(
            f"{what}: largest error {worst:.3e} at {idx} "
            f"(actual {actual[idx]!r}, expected {expected[idx]!r}) "
            f"> tolerance {tol:.3e} (atol {atol:g}, rtol {rtol:g} x scale {scale:.3e})"
        )


def random_reachable_lengths(
    n: int, seed: int, params: LegParameters | None = None, margin: float = 1e-4
) -> np.ndarray:
    """Seeded random cylinder-length triples whose poses are inside the workspace.

    Args:
        n: Number of samples.
        seed: Seed of the random generator.
        params: Leg parameters (default: the packaged ones).
        margin: Distance kept from every stroke and angle limit [m or rad].

    Returns:
        (n, 3) cylinder lengths (upper, lower, swing) [m].
    """
    params = params or default_parameters()
    rng = np.random.default_rng(seed)
    lim = params.limits
    out = []
    while sum(len(o) for o in out) < n:
        lengths = rng.uniform(lim.stroke_min + margin, lim.stroke_max - margin, size=(4 * n, 3))
        pose = forward_kinematics(lengths, params, check=False)
        ok = within_limits(pose, params)
        ok &= (pose.theta > lim.theta_min + margin) & (pose.theta < lim.theta_max - margin)
        ok &= (pose.phi > lim.phi_min + margin) & (pose.phi < lim.phi_max - margin)
        out.append(lengths[ok])
    return np.concatenate(out)[:n]


def random_reachable_feet(n: int, seed: int, params: LegParameters | None = None) -> np.ndarray:
    """Seeded random foot points inside the workspace.

    Args:
        n: Number of samples.
        seed: Seed of the random generator.
        params: Leg parameters (default: the packaged ones).

    Returns:
        (n, 3) foot points in the hip frame [m].
    """
    return forward_kinematics(random_reachable_lengths(n, seed, params), params).foot


def random_motion(
    n: int, seed: int, params: LegParameters | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Seeded random foot motions with ground forces, for the hand model's equality tests.

    Args:
        n: Number of samples.
        seed: Seed of the random generator.
        params: Leg parameters (default: the packaged ones).

    Returns:
        Reachable feet [m], velocities ~ 1 m/s, accelerations ~ 20 m/s^2 and ground forces
        ~ 1 kN upward, each (n, 3).
    """
    rng = np.random.default_rng(seed)
    p = random_reachable_feet(n, seed, params)
    v = rng.normal(scale=1.0, size=(n, 3))
    a = rng.normal(scale=20.0, size=(n, 3))
    f = rng.normal(scale=300.0, size=(n, 3)) + np.array([0.0, 0.0, 1000.0])
    return p, v, a, f


def process_running(pid: int) -> bool:
    """Tell whether a process is alive and not a zombie.

    Args:
        pid: Process id.

    Returns:
        True while ``pid`` runs (state neither Z nor X in ``/proc/PID/stat``).
    """
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")


def wait_gone(pid: int, seconds: float) -> bool:
    """Wait until a process has ended.

    Args:
        pid: Process id.
        seconds: Longest wait [s].

    Returns:
        True if the process ended within ``seconds``.
    """
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if not process_running(pid):
            return True
        time.sleep(0.05)
    return not process_running(pid)


def chromium_path() -> str:
    """The chromium executable of the browser tests: ``$LEG_PIN_CHROMIUM``, default
    ``/usr/bin/chromium``."""
    return os.environ.get(CHROMIUM_ENV, DEFAULT_CHROMIUM)


def missing_browser_message() -> str | None:
    """One line saying the browser tests' chromium is missing and how to install it, or None if
    present."""
    path = chromium_path()
    if os.path.isfile(path) and os.access(path, os.X_OK):
        return None
    return (
        f"chromium not found at {path} (${CHROMIUM_ENV}): "
        "install it with `bash .ci/install_browser.sh`"
    )


def require_browser() -> None:
    """Skip the current test if chromium is missing, or fail it when the environment has
    ``CI=true``."""
    message = missing_browser_message()
    if message is None:
        return
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI=true: {message}", pytrace=False)
    pytest.skip(message)


def default_signals() -> None:
    """A ``preexec_fn`` giving a child the default SIGINT, SIGTERM, SIGHUP and SIGQUIT.

    Signal tests set what they need in the child, whatever pytest inherited: under ``nohup`` or as
    a background job SIGHUP or SIGINT and SIGQUIT are ignored, and a command keeps an inherited
    ignored signal ignored.
    """

    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT):
        signal.signal(sig, signal.SIG_DFL)


def caught_signals(pid: int) -> set[int]:
    """The signals process ``pid`` catches (has a handler for), from the kernel's ``SigCgt`` mask;
    empty once it is gone. CPython itself catches only SIGINT at start-up, so leg_pin's handlers
    in place mark the end of the interpreter's start-up."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return set()
    mask = next(
        (int(line.split()[1], 16) for line in status.splitlines() if line.startswith("SigCgt:")), 0
    )
    return {sig for sig in range(1, 65) if mask & (1 << (sig - 1))}


# ------------------------------------------------------------------------------ documented snippets
_FENCE = r"^(?P<indent>[ \t]*)```{lang}[ \t]*\n(?P<body>.*?)^(?P=indent)```[ \t]*$"
_PRINTS = re.compile(r"#\s*prints:\s*(?P<text>.+?)\s*$", re.M)


def code_blocks(page: Path, lang: str) -> list[tuple[int, str]]:
    """The Markdown page's fenced code blocks in ``lang``, dedented, with their first line
    number."""
    text = page.read_text(encoding="utf-8")
    fence = re.compile(_FENCE.format(lang=lang), re.M | re.S)
    return [
        (text.count("\n", 0, m.start()) + 1, textwrap.dedent(m.group("body")))
        for m in fence.finditer(text)
    ]


def printed_lines(code: str) -> list[str]:
    """The ``# prints: TEXT`` comments of a snippet, in order."""
    return _PRINTS.findall(code)


def snippet_folder(folder: Path) -> Path:
    """``folder`` with a copy of the repository's ``urdf/`` and ``mjcf/``: where the snippets
    run."""
    shutil.copytree(REPO / "urdf", folder / "urdf")
    shutil.copytree(REPO / "mjcf", folder / "mjcf")
    return folder


def run_snippet(script: Path, where: str) -> None:
    """Run ``script`` in its folder in a fresh interpreter: it exits 0 and prints each of its
    ``# prints:`` lines, in order (``where`` names it in the messages)."""
    run = subprocess.run(
        [sys.executable, script.name],
        cwd=script.parent,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, f"{where} failed:\n{run.stdout}\n{run.stderr}"
    printed = run.stdout.splitlines()
    for expected in printed_lines(script.read_text(encoding="utf-8")):
        assert expected in printed, f"{where}: expected a line {expected!r}, got {printed}"
        printed = printed[printed.index(expected) + 1 :]  # in order


# ------------------------------------------------------------------------------ bad input files
#: Every packaged input file, as text.
PARAMS_TEXT = resources.files("leg_pin").joinpath("data", "hybrid_leg.yaml").read_text()
QUADRUPED_TEXT = resources.files("leg_pin").joinpath("data", "quadruped.yaml").read_text()
DESIGN_PROBLEM_TEXT = resources.files("leg_pin").joinpath("data", "design_problem.yaml").read_text()

#: Longest message a refused input may produce [characters].
MAX_MESSAGE_CHARS = 400


def one_line(exc: BaseException) -> str:
    """The message of a refused input, checked to be one line of at most MAX_MESSAGE_CHARS
    characters."""
    text = str(exc)
    assert "\n" not in text, f"message spans lines: {text!r}"
    assert len(text) <= MAX_MESSAGE_CHARS, f"message of {len(text)} characters"
    return text


def temporary_files(folder: Path) -> list[str]:
    """Names of the temporary files (``*.tmp``) a writer left in ``folder``."""
    return sorted(name for name in os.listdir(folder) if name.endswith(".tmp"))


#: Values a mutated parameter file puts in place of a value: edges of YAML, numbers and types.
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


def pty_run(argv: list[str], cwd, timeout_s: float, on_drawn=None) -> tuple[int, str, str, bool]:
    """``python -m leg_pin ARGV`` with stderr a pseudo-terminal of 24 x 100 rows and columns.

    Args:
        argv: The command's arguments.
        cwd: Its working folder.
        timeout_s: Longest wait for its output, and then for its end [s].
        on_drawn: Called with (what the terminal shows so far, the process) after each read
            until it returns True (e.g. to send a signal once a bar is drawn); None: never.

    Returns:
        (exit code, stdout, what the terminal showed, whether ``on_drawn`` returned True).
    """
    import fcntl
    import select
    import struct
    import termios

    main_fd, child_fd = os.openpty()
    fcntl.ioctl(child_fd, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    popen = subprocess.Popen(
        [sys.executable, "-m", "leg_pin", *argv],
        cwd=cwd,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=child_fd,
        preexec_fn=default_signals,
    )
    os.close(child_fd)
    drawn, done = bytearray(), on_drawn is None
    deadline = time.monotonic() + timeout_s
    try:
        while time.monotonic() < deadline:
            ready, _, _ = select.select([main_fd], [], [], 0.05)
            if ready:
                try:
                    chunk = os.read(main_fd, 65536)
                except OSError:  # EIO: the child's side is closed
                    break
                if not chunk:
                    break
                drawn += chunk
            elif popen.poll() is not None:
                break
            if not done:
                done = bool(on_drawn(bytes(drawn), popen))
        out, _ = popen.communicate(timeout=timeout_s)
    finally:
        os.close(main_fd)
        if popen.poll() is None:
            popen.kill()
            popen.wait()
    fired = on_drawn is not None and done
    return popen.returncode, out.decode(), drawn.decode(errors="replace"), fired
