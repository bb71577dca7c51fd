"""The benchmark script runs and reports what it promises (its timings are never asserted)."""

import json

from leg_pin.cli import main as leg_pin_main


def main(argv):
    """``leg-pin bench ARGV``: the subcommand through the command line's one error wrapper."""
    return leg_pin_main(["bench", *argv])


def test_bench_json_has_the_promised_keys(capsys):
    assert main(["--samples", "51", "--repeats", "1", "--no-crosscheck", "--json"]) == 0
    m = json.loads(capsys.readouterr().out)
    for key in ("hand_samples_per_s", "pinocchio_samples_per_s", "rnea_us", "pinocchio_over_rnea"):
        assert m[key] > 0, key
    # the ratio is the two measured costs of the same run, not a separate number
    per_sample_pin_us = 1e6 / m["pinocchio_samples_per_s"]
    assert abs(m["pinocchio_over_rnea"] - per_sample_pin_us / m["rnea_us"]) <= 1e-9 * m["pinocchio_over_rnea"]
