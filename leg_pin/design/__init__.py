"""Multi-objective design of the leg's geometry and cylinder (pymoo NSGA-II), locally or on Dask.

* :mod:`.problem`: the design problem (variables, bounds, gait set, constraints) from
  ``leg_pin/data/design_problem.yaml``;
* :mod:`.evaluate`: the pure evaluation of one design (objectives, constraints, measures);
* :mod:`.backends`: this process, a local process pool, or a ``dask.distributed`` cluster;
* :mod:`.nsga2`: :func:`optimise`, the seeded NSGA-II ask-and-tell loop, progress bar and Ctrl-C
  handling (a module named apart from the function, so that importing it never rebinds
  ``leg_pin.design.optimise`` to a module);
* :mod:`.outputs`: Pareto CSV, front figure, parameter YAML / URDF per design, JSON;
* :mod:`.report`: the Markdown report (every violated constraint named per cylinder);
* :mod:`.bench`: evaluations per second and the scaling over workers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._util.lazy import lazy_exports

if TYPE_CHECKING:
    from .evaluate import DesignEvaluation, evaluate_design
    from .nsga2 import DesignRun, optimise
    from .problem import DesignProblem, load_problem

#: Public name -> submodule that defines it.
_EXPORTS = {
    "DesignEvaluation": "evaluate",
    "evaluate_design": "evaluate",
    "DesignRun": "nsga2",
    "optimise": "nsga2",
    "DesignProblem": "problem",
    "load_problem": "problem",
}

__all__ = [
    "DesignEvaluation",
    "DesignProblem",
    "DesignRun",
    "evaluate_design",
    "load_problem",
    "optimise",
]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
