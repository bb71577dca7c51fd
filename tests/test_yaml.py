"""The readers of input files under abuse (leg_pin._util.yaml, the one YAML reader, and the text
checks before it).

Files that are not text (binary, not UTF-8) for every reader; YAML constructs the parameter files
do not need (anchors, aliases, merge keys, duplicate keys, deep nesting, huge integers, tags), size
caps, and messages that do not repeat huge values.
"""

from __future__ import annotations

import re
import time

import pytest
import yaml
from helpers import PARAMS_TEXT, one_line

from leg_pin.errors import (
    ModelFileError,
    ParameterError,
    ParameterFileError,
    TrajectoryFileError,
)
from leg_pin.model.builders import build_closed_loop_model
from leg_pin.model.loader import read_sidecar, urdf_dir
from leg_pin.model.params import load_parameters
from leg_pin.model.quadruped_description import load_quadruped_parameters
from leg_pin.motion.trajectory_csv import COLUMNS, read_csv

LEG_URDF = urdf_dir() / "hybrid_leg.urdf"
LEG_SIDECAR = urdf_dir() / "hybrid_leg.loops.yaml"


# ----------------------------------------------------------------- class 7: files that are not text
BINARY = bytes(range(256)) * 4


def test_binary_and_non_utf8_input_files_give_clear_errors(tmp_path):
    binary = tmp_path / "binary.bin"
    binary.write_bytes(BINARY)
    latin = tmp_path / "latin.yaml"
    latin.write_bytes("name: caf\xe9\n".encode("latin-1"))
    for path, expect in ((binary, "binary, not text"), (latin, "not UTF-8 text")):
        with pytest.raises(ParameterFileError, match=expect) as info:
            load_parameters(path)
        one_line(info.value)
        with pytest.raises(ParameterFileError, match=expect):
            load_quadruped_parameters(path)
        with pytest.raises(ModelFileError, match=expect):
            read_sidecar(path)
    with pytest.raises(TrajectoryFileError, match="binary, not text"):
        read_csv(binary)
    latin_csv = tmp_path / "latin.csv"
    latin_csv.write_bytes(",".join(COLUMNS).encode() + b"\n\xe9\n")
    with pytest.raises(TrajectoryFileError, match="not UTF-8 text"):
        read_csv(latin_csv)
    urdf = tmp_path / "leg.urdf"
    urdf.write_bytes(LEG_URDF.read_bytes() + b"\0\0")
    with pytest.raises(ModelFileError, match="binary, not text"):
        build_closed_loop_model(urdf, LEG_SIDECAR)


# ----------------------------------------------------------------- class 8: YAML abuse
@pytest.mark.parametrize(
    "text, message",
    [
        ("a: &x [1, 2]\nb: *x\n", "anchors (&name) are not allowed (line 1"),
        ("b: *x\n", "aliases (*name) are not allowed"),
        ("a:\n  <<: {b: 1}\n", "merge keys (<<) are not allowed (line 2"),
        ("geometry: {}\ngeometry: {}\n", "duplicate key 'geometry' (line 2, column 1)"),
        ("1: 2\n", "key 1 is not a string"),
        ("[" * 100_000 + "]" * 100_000, "nesting deeper than 16 levels"),
        ("a: " + "9" * 5000 + "\n", "integer with too many digits"),
        ("!!python/object/apply:os.system ['true']\n", "could not determine a constructor"),
    ],
)
def test_yaml_constructs_parameter_files_do_not_need_are_refused(tmp_path, text, message):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    for load in (load_parameters, load_quadruped_parameters):
        started = time.perf_counter()
        with pytest.raises(ParameterFileError) as info:
            load(path)
        assert time.perf_counter() - started < 5.0
        assert message in one_line(info.value)
    with pytest.raises(ModelFileError, match=re.escape(message)):
        read_sidecar(path)


def test_alias_bomb_is_refused_at_once(tmp_path):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, 10)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ParameterFileError, match="anchors") as refused:
        load_parameters(path)
    # refused at the first anchor, on line 1: nothing was expanded (a bomb of 9^10 nodes)
    assert "(line 1, " in str(refused.value), str(refused.value)


def test_size_cap_and_many_unknown_keys(tmp_path):
    huge = tmp_path / "huge.yaml"
    huge.write_text("".join(f"k{i}: {i}\n" for i in range(150_000)))
    with pytest.raises(ParameterFileError, match="larger than the limit of 262144 bytes") as info:
        load_parameters(huge)
    one_line(info.value)
    raw = yaml.safe_load(PARAMS_TEXT)
    raw.update({f"unknown_{i}": i for i in range(10_000)})
    many = tmp_path / "many.yaml"
    many.write_text(yaml.safe_dump(raw))
    with pytest.raises(
        ParameterError, match=r"unknown key\(s\) unknown_0, unknown_1, .* and 9995 more"
    ) as info:
        load_parameters(many)
    one_line(info.value)


def test_integer_beyond_float_range_names_the_key(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(re.sub(r"l7_m: [^\s#]+", "l7_m: " + "9" * 400, PARAMS_TEXT))
    with pytest.raises(
        ParameterError, match=r"geometry\.l7_m = <integer of about 400 digits>: beyond the range"
    ):
        load_parameters(path)


def test_huge_values_are_not_repeated_in_messages(tmp_path):
    raw = yaml.safe_load(PARAMS_TEXT)
    raw["geometry"]["l_m"] = list(range(20_000))
    raw["inertia"]["leg_frame"]["com_xyz_m"] = "x" * 50_000
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(raw, width=1_000_000))
    assert (
        path.stat().st_size < 256 * 1024
    )  # under the size cap: the values themselves reach the checks
    with pytest.raises(
        ParameterError, match=r"geometry\.l_m = \[0, 1, 2, 3, \.\.\.\]: expected a number"
    ) as info:
        load_parameters(path)
    one_line(info.value)
