"""MuJoCo's compile of a user's MJCF file in a child process, with time and memory limits.

A private helper.

:mod:`leg_pin.loaders._mjcf_limits` bounds what a file expands to, but not every cost of
MuJoCo's compile can be read off the XML: decoding a mesh or PNG file, a builtin mesh's
resolution, the actuator length ranges it finds by simulating (``<lengthrange timeall>``), what a
future MuJoCo release adds. The compile is C code that cannot be interrupted in this process, so
:func:`compile_in_child` runs it in a fresh interpreter that ignores Ctrl-C (this process handles
it and stops the child), dies with this process, and may use at most :data:`COMPILE_MEMORY_BYTES`
of address space; it is stopped after :data:`COMPILE_TIMEOUT_S`. The model comes back as MuJoCo's
own binary format (MJB, ``mj_saveModel``), which loads without compiling again. The child's
standard output is its standard error from the start, so nothing the compile prints can mix with
the model's bytes.

The cost is a fresh interpreter importing MuJoCo, about 0.4 s per file; the committed or packaged
files, which the test suite compiles every run, are compiled in this process.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

from .._util.mujoco import import_mujoco
from ..errors import ModelFileError, MujocoWarning

#: Longest MuJoCo compile of a user's MJCF file [s] (the quadruped's scene takes 0.02 s).
COMPILE_TIMEOUT_S = 60.0
#: Address space the compiling process may use [bytes] (it uses about 0.3 GB for the quadruped).
COMPILE_MEMORY_BYTES = 8 * 2**30
#: Exit code of the child when MuJoCo refused the file (its message is the last line of stderr).
_REFUSED = 3
#: Marks a line of the child's stderr that is a warning of the compile, issued again here.
_WARNING = "leg_pin compile warning: "
#: What the child runs: argv = [file, memory limit, parent pid, JSON of the parent's sys.path,
#: warning mark].
_CHILD = """
import json, os, resource, signal, sys
signal.signal(signal.SIGINT, signal.SIG_IGN)
sys.path[:] = json.loads(sys.argv[4])
result = os.fdopen(os.dup(1), "wb")
os.dup2(2, 1)
limit = int(sys.argv[2])
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
from leg_pin._util.children import die_with_parent
die_with_parent(int(sys.argv[3]), signal.SIGKILL)
import warnings
from leg_pin._util.mujoco import import_mujoco
mujoco = import_mujoco()
with warnings.catch_warnings(record=True) as said:
    warnings.simplefilter("always")
    try:
        model = mujoco.MjModel.from_xml_path(sys.argv[1])
    except Exception as exc:
        print(" ".join(str(exc).split()) or type(exc).__name__, file=sys.stderr)
        sys.exit(3)
for warning in said:
    print("%s%s" % (sys.argv[5], " ".join(str(warning.message).split())), file=sys.stderr)
import numpy as np
buffer = np.empty(mujoco.mj_sizeModel(model), dtype=np.uint8)
mujoco.mj_saveModel(model, None, buffer)
result.write(buffer.tobytes())
result.close()
"""


def compile_in_child(path: Path, source: str, timeout_s: float | None = None) -> Any:
    """Compile an MJCF file with MuJoCo in a child process and load the result here.

    Args:
        path: The MJCF file (its includes and assets are read relative to it, as MuJoCo does).
        source: The file as messages name it.
        timeout_s: Longest compile [s] (default :data:`COMPILE_TIMEOUT_S`).

    Returns:
        The ``mujoco.MjModel``.

    Raises:
        ModelFileError: MuJoCo refused the file (its words), the compile took longer than the
            limit, or the child ended otherwise (out of memory, killed); one line each.
    """
    mujoco = import_mujoco()
    limit_s = COMPILE_TIMEOUT_S if timeout_s is None else timeout_s
    paths = [
        p for p in sys.path if p
    ]  # no "" (the working folder): a stray mujoco.py there is not imported
    limits = [str(COMPILE_MEMORY_BYTES), str(os.getpid()), json.dumps(paths), _WARNING]
    argv = [sys.executable, "-c", _CHILD, str(path), *limits]
    env = dict(
        os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1"
    )  # numpy's import reserves less memory
    try:
        run = subprocess.run(
            argv, capture_output=True, timeout=limit_s, env=env, stdin=subprocess.DEVNULL
        )
    except subprocess.TimeoutExpired:  # subprocess.run has killed the child
        raise ModelFileError(
            f"MuJoCo cannot compile {source}: the compile took longer than the limit "
            f"of {limit_s:g} s"
        ) from None
    said = run.stderr.decode(errors="replace").strip().splitlines()
    if run.returncode == _REFUSED:
        raise ModelFileError(
            f"MuJoCo cannot compile {source}: {said[-1] if said else 'no reason given'}"
        )
    if run.returncode != 0 or not run.stdout:
        how = f"signal {-run.returncode}" if run.returncode < 0 else f"exit code {run.returncode}"
        reason = " ".join(said[-1].split())[:200] if said else "nothing said"
        raise ModelFileError(
            f"MuJoCo cannot compile {source}: its compiling process ended with {how} "
            f"(memory limit {COMPILE_MEMORY_BYTES / 2**30:g} GiB): {reason}"
        )
    for (
        line
    ) in said:  # what MuJoCo warned about while compiling, as it would here (a MujocoWarning)
        if line.startswith(_WARNING):
            warnings.warn(line[len(_WARNING) :], MujocoWarning, stacklevel=2)
    return mujoco.MjModel.from_binary_path("model.mjb", {"model.mjb": run.stdout})
