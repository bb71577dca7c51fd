"""The gait schedule: diagonal pairs alternating, swing T/2 then stance T/2, every leg standing
before the start."""

from __future__ import annotations

import numpy as np
import pytest

from leg_pin.control.schedule import PAIRS, TrotSchedule
from leg_pin.errors import LegPinValueError
from leg_pin.model.quadruped_description import LEG_NAMES


def test_pairs_alternate_with_half_period_swings():
    s = TrotSchedule(period_s=1.0, start_s=0.3)
    first = [LEG_NAMES.index(leg) for leg in PAIRS[0]]
    second = [LEG_NAMES.index(leg) for leg in PAIRS[1]]
    assert s.phase(0.1).stance.all()  # standing before the start
    for t in np.linspace(0.31, 3.29, 200):
        p = s.phase(t)
        assert (
            p.stance[first].all() != p.stance[second].all() or t < 0.8
        )  # one pair stands, the other swings
        assert (p.stance[first] == p.stance[first][0]).all() and (
            p.stance[second] == p.stance[second][0]
        ).all()
    u = s.phase(0.3 + 0.2)
    assert not u.stance[first].any() and u.stance[second].all()
    assert u.phase_time_s[first] == pytest.approx(0.2) and u.phase_duration_s[
        first
    ] == pytest.approx(0.5)
    v = s.phase(0.3 + 1.0 + 0.7)  # pair 0: stance since 0.2 s; pair 1: swing since 0.2 s
    assert v.stance[first].all() and not v.stance[second].any()
    assert v.phase_time_s == pytest.approx(np.full(4, 0.2))


@pytest.mark.parametrize("period", [0.0, -1.0, float("nan")])
def test_bad_period_is_refused(period):
    with pytest.raises(LegPinValueError, match="period"):
        TrotSchedule(period)


def test_a_stop_at_a_touchdown_stands_every_leg_and_a_stop_elsewhere_is_refused():
    trot = TrotSchedule(1.0, 0.3)
    assert trot.boundary_after(1.05) == pytest.approx(1.3) and trot.boundary_after(0.0) == 0.3
    stopped = TrotSchedule(1.0, 0.3, stop_s=trot.boundary_after(1.05))
    before, after = stopped.phase(1.29), stopped.phase(1.31)
    assert not before.stance.all()  # a pair still swings until its touchdown
    assert after.stance.all() and np.all(np.isinf(after.phase_duration_s))
    with pytest.raises(LegPinValueError, match="half-period boundary"):
        TrotSchedule(1.0, 0.3, stop_s=1.1)
    assert np.isinf(TrotSchedule(1.0).stop_s)
