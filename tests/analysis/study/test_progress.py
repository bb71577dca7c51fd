"""Progress of a long stage: silent for short ones, one line per interval, a closing line when cut
short."""

from __future__ import annotations

import io

from leg_pin.analysis.study._progress import Progress


def test_progress_is_shown_only_for_long_stages():
    quiet, shown = io.StringIO(), io.StringIO()
    p = Progress("short", 3, quiet, delay_s=60.0)
    for _ in range(3):
        p.advance()
    p.finish()
    assert quiet.getvalue() == ""
    p = Progress("long", 3, shown, delay_s=0.0, interval_s=0.0)
    for _ in range(3):
        p.advance(note="x")
    assert shown.getvalue().splitlines()[-1].startswith("long: 3/3 (x)")


def test_finish_reports_done_only_for_a_shown_unfinished_stage():
    shown = io.StringIO()
    p = Progress("cut", 5, shown, delay_s=0.0, interval_s=0.0)
    p.advance()
    p.finish()
    assert shown.getvalue().splitlines()[-1].startswith("cut: done, ")
    silent = Progress("none", 5, None, delay_s=0.0)
    silent.advance(5)
    silent.finish()  # no stream: nothing to write, no error


def test_interval_limits_the_lines_but_the_last_unit_is_always_shown():
    shown = io.StringIO()
    p = Progress("many", 100, shown, delay_s=0.0, interval_s=3600.0)
    for _ in range(100):
        p.advance()
    lines = shown.getvalue().splitlines()
    assert (
        len(lines) == 2
        and lines[0].startswith("many: 1/100")
        and lines[-1].startswith("many: 100/100")
    )
