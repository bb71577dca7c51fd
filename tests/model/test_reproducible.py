"""The generated model files are the same bytes on every machine: canonical numbers, noise-proof.

Another CPU's BLAS kernel or libm changes a result's last bits. These tests make that noise
visible on one machine: every parameter of the generator perturbed by 1 and 2 ulps gives the same
bytes, every number in the committed files is already canonical, and ``--check`` compares what the
numbers mean.
"""

import dataclasses
import math
import re

import numpy as np
import pytest
from helpers import REPO

from leg_pin.cli import main as leg_pin_main
from leg_pin.errors import ModelFileError
from leg_pin.model._numbers import (
    _NUMBER,
    DECIMALS,
    SIGNIFICANT_DIGITS,
    ZERO_BELOW,
    num,
    same_meaning,
)
from leg_pin.model.mjcf import mjcf_files
from leg_pin.model.params import default_parameters
from leg_pin.model.urdf import generated_files

GENERATED = {**generated_files(), **mjcf_files()}


def _folder(name: str) -> str:
    return "mjcf" if name.endswith(".xml") else "urdf"


def _ulps(x: float, n: int) -> float:
    for _ in range(abs(n)):
        x = float(np.nextafter(x, math.inf if n > 0 else -math.inf))
    return x


def _perturbed(obj, rng: np.random.Generator, ulps: int):
    """Every float of a parameter tree moved by a random whole number of ulps in [-ulps, ulps].

    A zero stays (it is exact, no computed value, and may sit on a bound: ``return_pa >= 0``).
    """
    if isinstance(obj, float):
        return obj if obj == 0.0 else _ulps(obj, int(rng.integers(-ulps, ulps + 1)))
    if isinstance(obj, tuple):
        return tuple(_perturbed(v, rng, ulps) for v in obj)
    if dataclasses.is_dataclass(obj):
        fields = {
            f.name: _perturbed(getattr(obj, f.name), rng, ulps)
            for f in dataclasses.fields(obj)
            if f.init
        }
        return dataclasses.replace(obj, **fields)
    return obj


@pytest.mark.parametrize("ulps", [1, 2])
def test_parameters_moved_by_a_few_ulps_give_the_same_bytes(ulps):
    rng = np.random.default_rng(20261225)
    base = default_parameters()
    moved_any = False
    for _ in range(30):
        params = _perturbed(base, rng, ulps)
        moved_any |= params != base
        files = {**generated_files(params), **mjcf_files(params)}
        changed = [name for name, text in files.items() if text != GENERATED[name]]
        assert changed == [], f"{ulps}-ulp noise in the parameters changed {changed}"
    assert moved_any


def test_the_committed_files_are_the_generators_bytes():
    for name, text in GENERATED.items():
        assert (REPO / _folder(name) / name).read_text() == text, name


@pytest.mark.parametrize("name", sorted(name for name in GENERATED if not name.endswith(".yaml")))
def test_every_number_written_is_canonical(name):
    numbers = _NUMBER.findall(GENERATED[name].removeprefix('<?xml version="1.0"?>'))
    assert len(numbers) > 20
    for token in numbers:
        assert num(float(token)) == token, f"{name}: {token} is not canonical"
        assert token not in ("-0", "-0.0") and not (0.0 < abs(float(token)) < ZERO_BELOW), token


def test_canonical_numbers():
    assert [num(x) for x in (0.0, -0.0, 5.184020211134801e-17, -1.5879488629882514e-35)] == [
        "0"
    ] * 4
    assert num(0.5200000000000001) == "0.52" and num(4.0) == "4" and num(-1.0) == "-1"
    assert (
        num(1e9) == "1000000000"
        and num(5e-05) == "5e-05"
        and num(0.0004545517328095638) == "0.0004545517328"
    )
    assert num(287419945.98519904) == "287419945.9852"  # 13 significant digits
    assert num(0.09223825582069445) == "0.0922382558207"  # no digit below the 13th decimal place
    assert (SIGNIFICANT_DIGITS, DECIMALS, ZERO_BELOW) == (13, 13, 1e-12)
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ModelFileError, match="not finite"):
            num(bad)


def test_same_meaning_accepts_a_flipped_last_digit_and_nothing_more():
    text = '<origin xyz="0.2648830480091 0 0.1497185030748" rpy="0 1.308996938996 0"/> 32 mm'
    assert same_meaning(text, text)
    assert same_meaning(
        text, text.replace("0.2648830480091", "0.2648830480092")
    )  # one unit of the last place
    assert same_meaning(
        text, text.replace('xyz="0.2648830480091 0', 'xyz="0.2648830480091 0.0')
    )  # 0 and 0.0
    assert not same_meaning(text, text.replace("0.2648830480091", "0.2648830480093"))
    assert not same_meaning(text, text.replace("1.308996938996", "1.308996938999"))
    assert not same_meaning(text, text.replace("32 mm", "32 cm"))
    assert not same_meaning(text, text.replace("rpy", "xyz"))


def test_check_accepts_a_last_digit_flip_and_refuses_drift(tmp_path, capsys):
    urdf, mjcf = tmp_path / "urdf", tmp_path / "mjcf"
    urdf.mkdir()
    assert leg_pin_main(["generate-urdf", "--out", str(urdf)]) == 0
    leg = mjcf / "hybrid_leg.xml"
    text = leg.read_text()
    token = re.search(r'ref="(0\.\d{13})"', text).group(1)
    flipped = f"{float(token) + 1e-13:.13f}"
    leg.write_text(text.replace(token, flipped))
    assert leg_pin_main(["generate-urdf", "--check", "--out", str(urdf)]) == 0
    leg.write_text(text.replace(token, f"{float(token) + 1e-11:.13f}"))
    assert leg_pin_main(["generate-urdf", "--check", "--out", str(urdf)]) == 1
    assert "hybrid_leg.xml" in capsys.readouterr().err
