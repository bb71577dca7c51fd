"""The verdict criteria of the study: named tolerances and pure functions of sampled curves.

* at touchdown: |tau| at the touchdown instant >= (1 - TOUCHDOWN_RTOL) x the cycle's peak;
* a force "is 0": its peak is below NEGLIGIBLE_RTOL x the largest cylinder's peak;
* independent of the lift: the peak varies by <= LIFT_RTOL (relative) over the lifts tested;
* increases / decreases (:func:`monotonic`): every step of the sweep changes the quantity in that
  direction;
* flattens at 700-900 mm (:func:`flattening_ratio`): |slope over 0.7-0.9 m| < FLAT_RATIO x |mean
  slope over the sweep|;
* almost linear (:func:`linear_r2`): coefficient of determination of a straight-line fit >=
  LINEAR_R2;
* minimum near 100 mm (:func:`refined_minimum`): an interior minimum whose location (vertex of the
  parabola through the smallest sample and its neighbours) is within MINIMUM_WINDOW_M = 25 mm of
  0.10 m, i.e. the minimum the paper's 50 mm grid would have shown at 100 mm;
* a claim with several parts holds if all parts hold, partly if some do, does not hold if none
  (:func:`combine`).

All tolerances are dimensionless unless stated.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..energy import EnergyError

#: The touchdown value counts as the peak if it is within this fraction of it.
TOUCHDOWN_RTOL = 0.01


#: A peak counts as independent of the lift if it varies by at most this fraction over the lifts.
LIFT_RTOL = 0.01


#: "Flattens": end-segment slope below this fraction of the mean slope.
FLAT_RATIO = 0.5


#: "Almost linear": R^2 of a straight-line fit at least this.
LINEAR_R2 = 0.99


#: "Minimum near 100 mm": the refined minimum within this distance of 0.10 m [m] (half the paper's
#: 50 mm grid).
MINIMUM_WINDOW_M = 0.025


#: A cylinder whose |tau| stays below this fraction of the stance load carries no force.
ZERO_FORCE_RTOL = 1e-9


#: "Force 0" in the paper's sense: below this fraction of the largest cylinder's peak.
NEGLIGIBLE_RTOL = 0.01


#: Verdict words.
HOLDS, PARTLY, FAILS, UNTESTED = "holds", "partly", "does not hold", "not evaluated"


def combine(parts: Mapping[str, bool | None]) -> str:
    """HOLDS / PARTLY / FAILS over the tested parts.

    A part that could not be tested (None, e.g. its sweep points left the workspace) is flagged in
    the verdict; no part tested gives UNTESTED.

    Args:
        parts: Part name -> True, False or None.

    Returns:
        The verdict word.
    """
    tested = [v for v in parts.values() if v is not None]
    if not tested:
        return UNTESTED
    verdict = HOLDS if all(tested) else PARTLY if any(tested) else FAILS
    return (
        verdict
        if len(tested) == len(parts)
        else f"{verdict} ({len(parts) - len(tested)} part not evaluated)"
    )


def monotonic(y: np.ndarray, increasing: bool) -> bool:
    """Whether every step of a sampled curve goes strictly in one direction.

    Args:
        y: The samples, in the order of the sweep.
        increasing: True for increasing, False for decreasing.

    Returns:
        False for fewer than 2 samples or any step that is level or goes the other way.
    """
    d = np.diff(y)
    return bool(len(d) > 0 and (np.all(d > 0) if increasing else np.all(d < 0)))


def flattening_ratio(x: np.ndarray, y: np.ndarray, start: float, end: float) -> float | None:
    """Slope over [start, end] divided by the mean slope over the whole sweep.

    None if not computable.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    ia = np.flatnonzero(np.isclose(x, start))
    ib = np.flatnonzero(np.isclose(x, end))
    if len(x) < 3 or not len(ia) or not len(ib) or x[-1] == x[0]:
        return None
    mean = (y[-1] - y[0]) / (x[-1] - x[0])
    if mean == 0.0:
        return None
    return float((y[ib[0]] - y[ia[0]]) / (end - start) / mean)


def refined_minimum(x: np.ndarray, y: np.ndarray) -> float:
    """Abscissa of the vertex of the parabola through the smallest sample and its two neighbours.

    Needs an interior smallest sample; returns that sample's abscissa if the three points are
    collinear.
    """
    k = int(np.argmin(y))
    if not 0 < k < len(y) - 1:
        raise EnergyError("refined_minimum needs an interior minimum")
    coef = np.polyfit(x[k - 1 : k + 2], y[k - 1 : k + 2], 2)
    return float(-coef[1] / (2.0 * coef[0])) if coef[0] > 0 else float(x[k])


def linear_r2(x: np.ndarray, y: np.ndarray) -> float:
    """Coefficient of determination of the least-squares straight line through (x, y)."""
    coef = np.polyfit(x, y, 1)
    residual = y - np.polyval(coef, x)
    total = ((y - y.mean()) ** 2).sum()
    return float(1.0 - (residual**2).sum() / total) if total > 0 else 1.0
