"""The bench command prints its measurements as one JSON object (smoke test: its figures' arithmetic
is tested in tests/test_bench.py with injected clocks)."""

import json

from leg_pin import bench
from leg_pin.cli import main as leg_pin_main


def main(argv):
    """``leg-pin bench ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["bench", *argv])


def test_bench_json_has_the_promised_keys(capsys):
    assert (
        main(
            [
                "--instants",
                "51",
                "--repeats",
                "1",
                "--no-crosscheck",
                "--no-design",
                "--no-simulate",
                "--no-walk",
                "--json",
            ]
        )
        == 0
    )
    m = json.loads(capsys.readouterr().out)
    assert m["samples"] == 51
    for key in ("hand_samples_per_s", "pinocchio_samples_per_s", "rnea_us", "pinocchio_over_rnea"):
        assert m[key] > 0, key
    assert "crosscheck_s" not in m and "crosscheck_error" not in m
    assert not any(key.startswith(("design", "simulate")) for key in m)


def test_bench_runs_the_design_benchmark_unless_told_not_to(capsys, monkeypatch):
    asked = []

    def fake_default(repeats, params=None):
        asked.append(repeats)
        return lambda: {"design_evals_per_s": 123.0}

    monkeypatch.setattr(bench, "default_design_measure", fake_default)
    assert (
        main(
            [
                "--instants",
                "21",
                "--repeats",
                "6",
                "--no-crosscheck",
                "--no-simulate",
                "--no-walk",
                "--json",
            ]
        )
        == 0
    )
    m = json.loads(capsys.readouterr().out)
    assert (
        asked == [2] and m["design_evals_per_s"] == 123.0
    )  # repeats // 3 repeats per design timing
