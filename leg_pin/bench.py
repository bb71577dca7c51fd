"""Benchmarks measured side by side in one run (never asserted by tests).

* the hand-derived Lagrangian inverse dynamics, vectorised over the samples of a gait;
* Pinocchio's constrained inverse dynamics (:class:`~leg_pin.dynamics.pinocchio_model.LegDynamics`) on the
  same samples;
* one bare ``pin.rnea`` call on the same model, the unit the constrained pipeline is priced in;
* optionally the main job (``python -m leg_pin crosscheck``) end to end, imports included.

Each timing is the best of several repeats (wall clock, ``time.perf_counter``); the CPU time of
the same best run is reported beside it, since a loaded machine inflates wall time.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pinocchio as pin

from .dynamics import lagrangian
from .dynamics.pinocchio_model import LegDynamics
from .model.loader import leg_from_parameters, load_leg
from .model.params import LegParameters
from .motion.gait import GaitSpec, gait_trajectory


def _best(fn, repeats: int) -> tuple[float, float]:
    """(wall, cpu) seconds of the fastest of ``repeats`` calls of ``fn``."""
    best = (float("inf"), float("inf"))
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        w, c = time.perf_counter() - w0, time.process_time() - c0
        if w < best[0]:
            best = (w, c)
    return best


def run(
    samples: int = 2001, repeats: int = 7, crosscheck: bool = True, params: LegParameters | None = None
) -> dict[str, float]:
    """Measure every benchmark once, side by side.

    Args:
        samples: Gait samples per call (the validation gait).
        repeats: Repeats per timing (the best is kept).
        crosscheck: Also time ``python -m leg_pin crosscheck`` end to end in a fresh interpreter
            (the packaged leg; its outputs go to a temporary folder).
        params: Leg parameters of the models (default: the packaged leg and its files).

    Returns:
        A flat dict of the measurements (times in seconds or microseconds, rates per second,
        and the ratios).
    """
    traj = gait_trajectory(GaitSpec(), samples)
    p, v, a, f = traj.p, traj.v, traj.a, traj.f_ground
    leg = load_leg() if params is None else leg_from_parameters(params)
    dyn = LegDynamics(leg, params)
    lagrangian.inverse_dynamics(p, v, a, f, params)  # warm-up (imports, caches)
    dyn.inverse_dynamics(p, v, a, f)
    hand_wall, hand_cpu = _best(lambda: lagrangian.inverse_dynamics(p, v, a, f, params), repeats)
    pin_wall, pin_cpu = _best(lambda: dyn.inverse_dynamics(p, v, a, f), repeats)

    result = dyn.inverse_dynamics(p, v, a, f)
    model, data = leg.model, leg.create_data()
    q, qd, qdd = result.q, result.qdot, result.qddot

    def bare_rnea() -> None:
        for i in range(samples):
            pin.rnea(model, data, q[i], qd[i], qdd[i])

    rnea_wall, rnea_cpu = _best(bare_rnea, repeats)
    out = {
        "samples": float(samples),
        "hand_s": hand_wall,
        "hand_cpu_s": hand_cpu,
        "hand_samples_per_s": samples / hand_wall,
        "pinocchio_s": pin_wall,
        "pinocchio_cpu_s": pin_cpu,
        "pinocchio_samples_per_s": samples / pin_wall,
        "pinocchio_us_per_sample": 1e6 * pin_wall / samples,
        "rnea_us": 1e6 * rnea_wall / samples,
        "rnea_cpu_us": 1e6 * rnea_cpu / samples,
        "pinocchio_over_rnea": pin_wall / rnea_wall,
        "pinocchio_over_rnea_cpu": pin_cpu / rnea_cpu if rnea_cpu > 0 else float("nan"),
        "hand_over_pinocchio_speedup": pin_wall / hand_wall,
    }
    if crosscheck:
        with tempfile.TemporaryDirectory(prefix="leg_pin_bench_") as tmp:

            def job() -> None:
                subprocess.run(
                    [sys.executable, "-m", "leg_pin", "crosscheck", "--out", str(Path(tmp) / "crosscheck")],
                    check=True,
                    capture_output=True,
                    cwd=tmp,
                )

            out["crosscheck_s"], _ = _best(job, max(1, repeats // 3))
    return out


def format_report(m: dict[str, float]) -> str:
    """Human-readable lines of :func:`run`'s measurements, with the project's targets."""
    lines = [
        f"validation gait, {int(m['samples'])} samples per call, best of several runs (wall clock; CPU in brackets)",
        f"hand model (vectorised)          {m['hand_samples_per_s']:12,.0f} samples/s   "
        f"({1e6 * m['hand_s'] / m['samples']:.2f} us/sample; target >= 200,000 samples/s)",
        f"Pinocchio constrained inv. dyn.  {m['pinocchio_samples_per_s']:12,.0f} samples/s   "
        f"({m['pinocchio_us_per_sample']:.2f} us/sample)",
        f"bare pin.rnea call               {m['rnea_us']:12.2f} us        (CPU {m['rnea_cpu_us']:.2f} us)",
        f"Pinocchio inv. dyn. / bare rnea  {m['pinocchio_over_rnea']:12.2f} x         "
        f"(CPU {m['pinocchio_over_rnea_cpu']:.2f} x; target <= 5 x)",
        f"hand model / Pinocchio speed-up  {m['hand_over_pinocchio_speedup']:12.1f} x",
    ]
    if "crosscheck_s" in m:
        lines.append(
            f"leg-pin crosscheck end to end    {m['crosscheck_s']:12.2f} s         (imports included; target <= 2 s)"
        )
    return "\n".join(lines)
