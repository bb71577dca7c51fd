"""MJCF files that expand without bound are refused before MuJoCo or Pinocchio reads them, at once.

A 16 kB file with ``<replicate count="200000000">`` kept MuJoCo compiling past 240 s; nested
replicates, includes (their depth, their bytes, a file included twice) and ``<size>`` counts are
other ways to the same end. What the XML cannot show (an actuator length range found by a
simulation of 1e5 s) ends with the compile's time limit, in a child process. The committed files
still load, from their own folder and given as a path.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from leg_pin.errors import ModelFileError
from leg_pin.loaders import _mjcf_compile, _mjcf_limits
from leg_pin.loaders.mujoco import MAX_MJCF_BYTES, load_mujoco, mjcf_dir
from leg_pin.loaders.pinocchio_mjcf import load_pinocchio_mjcf

#: A refusal by the static check takes well under this, whatever the file asks for [s].
FAST_S = 2.0
BODY = '<body><geom type="sphere" size="0.01"/></body>'


def _mjcf(folder: Path, name: str, body: str) -> Path:
    path = folder / name
    path.write_text(f'<mujoco model="{name}">\n{body}\n</mujoco>\n')
    return path


def _one_line_refusal(call, *words: str) -> str:
    start = time.monotonic()
    with pytest.raises(ModelFileError) as info:
        call()
    elapsed = time.monotonic() - start
    message = str(info.value)
    assert "\n" not in message and all(w in message for w in words), message
    assert elapsed < FAST_S, f"refused after {elapsed:.2f} s: {message}"
    return message


def _replicate_bomb(folder: Path) -> Path:
    """The audit's file: 16 kB, one replicate of 2e8 copies (padded with comments as a real file
    is)."""
    padding = "\n".join(
        f"<!-- padding line {i:05d} of an ordinary looking model file -->" for i in range(250)
    )
    path = _mjcf(
        folder,
        "bomb.xml",
        f'{padding}\n<worldbody><replicate count="200000000" offset="0.01 0 0">{BODY}'
        "</replicate></worldbody>",
    )
    assert 15_000 < path.stat().st_size < 17_000
    return path


def test_the_replicate_bomb_is_refused_at_once_by_mujoco_and_pinocchio(tmp_path):
    bomb = _replicate_bomb(tmp_path)
    words = (str(bomb), "200000000 copies", f"limit of {_mjcf_limits.MAX_REPLICATE}")
    _one_line_refusal(lambda: load_mujoco("leg", bomb), *words)
    _one_line_refusal(lambda: load_pinocchio_mjcf("leg", bomb), *words)


def test_nested_replicates_multiply_also_through_an_include(tmp_path):
    _mjcf(tmp_path, "row.xml", f'<replicate count="50" offset="0.01 0 0">{BODY}</replicate>')
    main = _mjcf(tmp_path, "grid.xml", '<worldbody><replicate count="50" offset="0 0.01 0">'
                 '<include file="row.xml"/></replicate></worldbody>')  # fmt: skip
    _one_line_refusal(lambda: load_mujoco("leg", main), "row.xml", "2500 copies", "limit of 2000")
    # within the limit it loads: 40 x 40 bodies
    _mjcf(tmp_path, "row40.xml", f'<replicate count="40" offset="0.01 0 0">{BODY}</replicate>')
    ok = _mjcf(tmp_path, "grid40.xml", '<worldbody><replicate count="40" offset="0 0.01 0">'
               '<include file="row40.xml"/></replicate></worldbody>')  # fmt: skip
    assert load_mujoco("leg", ok).model.nbody == 1 + 40 * 40


def test_bodies_geoms_and_elements_are_counted_once_expanded(tmp_path):
    many = _mjcf(
        tmp_path, "many.xml", f'<worldbody><replicate count="2001">{BODY}</replicate></worldbody>'
    )
    _one_line_refusal(lambda: load_mujoco("leg", many), "2001 copies")
    bodies = _mjcf(
        tmp_path,
        "bodies.xml",
        f'<worldbody><replicate count="1001">{BODY * 2}</replicate></worldbody>',
    )
    _one_line_refusal(lambda: load_mujoco("leg", bodies), "expands to 2002 bodies", "limit of 2000")
    grid = _mjcf(
        tmp_path,
        "grid.xml",
        '<worldbody><flexcomp name="f" type="grid" count="100 100 1"/></worldbody>',
    )
    _one_line_refusal(lambda: load_mujoco("leg", grid), "bodies", "limit of 2000")
    sites = "".join(f'<site name="s{i}"/>' for i in range(_mjcf_limits.MAX_ELEMENTS))
    wide = _mjcf(tmp_path, "sites.xml", f"<worldbody>{sites}</worldbody>")
    _one_line_refusal(
        lambda: load_pinocchio_mjcf("leg", wide),
        "elements",
        f"limit of {_mjcf_limits.MAX_ELEMENTS}",
    )


def test_deep_nesting_is_refused_before_pinocchio_parses_it(tmp_path):
    # Pinocchio's parser takes 19 s on a chain of 600 bodies (MuJoCo's XML reader stops at 500)
    chain = '<body><geom size="0.01"/>' * 600 + "</body>" * 600
    deep = _mjcf(tmp_path, "deep.xml", f"<worldbody>{chain}</worldbody>")
    _one_line_refusal(
        lambda: load_pinocchio_mjcf("leg", deep), "nested 101 elements deep", "limit of 100"
    )
    _one_line_refusal(lambda: load_mujoco("leg", deep), "nested 101 elements deep")


def test_includes_are_bounded_in_depth_bytes_and_repetition(tmp_path):
    # a chain of includes one deeper than the limit, each file including the next
    depth = _mjcf_limits.MAX_INCLUDE_DEPTH + 1
    for k in range(1, depth + 1):
        below = (
            f'<include file="level{k + 1}.xml"/>' if k < depth else f"<worldbody>{BODY}</worldbody>"
        )
        _mjcf(tmp_path, f"level{k}.xml", below)
    main = _mjcf(tmp_path, "main.xml", '<include file="level1.xml"/>')
    _one_line_refusal(
        lambda: load_mujoco("leg", main), f"at depth {depth}", f"limit of {depth - 1}"
    )
    # the limit itself loads
    chain = _mjcf(tmp_path, "chain.xml", '<include file="level2.xml"/>')
    assert load_mujoco("leg", chain).model.nbody == 2
    # an included file counts against the bytes of the whole model
    (tmp_path / "big.xml").write_text("<mujoco>" + " " * (MAX_MJCF_BYTES - 300) + "</mujoco>")
    _mjcf(tmp_path, "big2.xml", "<!--" + " " * 400 + "-->")
    two = _mjcf(tmp_path, "two.xml", '<include file="big.xml"/><include file="big2.xml"/>')
    _one_line_refusal(
        lambda: load_mujoco("leg", two),
        "big2.xml",
        "bytes together",
        f"limit of {MAX_MJCF_BYTES} bytes",
    )
    # a file included twice (MuJoCo refuses it too), itself, or a missing one
    twice = _mjcf(tmp_path, "twice.xml", '<include file="level9.xml"/><include file="level9.xml"/>')
    _one_line_refusal(lambda: load_mujoco("leg", twice), "level9.xml", "again")
    loop = _mjcf(tmp_path, "loop.xml", '<include file="loop.xml"/>')
    _one_line_refusal(lambda: load_mujoco("leg", loop), "again")
    missing = _mjcf(tmp_path, "missing.xml", '<include file="nowhere.xml"/>')
    _one_line_refusal(lambda: load_mujoco("leg", missing), "nowhere.xml")


def test_an_included_file_is_read_safely(tmp_path):
    (tmp_path / "entity.xml").write_text('<!DOCTYPE m [<!ENTITY a "aaaa">]><mujoco>&a;</mujoco>')
    main = _mjcf(tmp_path, "main.xml", '<include file="entity.xml"/>')
    _one_line_refusal(lambda: load_mujoco("leg", main), "entity.xml", "DOCTYPE")
    attach = _mjcf(tmp_path, "attach.xml", '<asset><model name="m" file="main.xml"/></asset>')
    _one_line_refusal(lambda: load_mujoco("leg", attach), "<model> asset")


@pytest.mark.parametrize(
    ("element", "words"),
    [
        ('<size nkey="100000000"/>', ["<size nkey='100000000'>", "limit of 10000"]),
        ('<size nuserdata="1000000000"/>', ["nuserdata", "limit of 1048576"]),
        ('<size memory="64G"/>', ["memory='64G'", "limit of 1073741824"]),
        ('<size nuser_geom="5000"/>', ["nuser_geom", "limit of 1000"]),
        (
            '<asset><texture name="t" builtin="flat" width="100000" height="100000"/></asset>',
            ["10000000000 cells"],
        ),
        (
            '<asset><hfield name="h" nrow="100000" ncol="100000" size="1 1 1 1"/></asset>',
            ["<hfield>"],
        ),
        (
            '<worldbody><replicate count="1e9">' + BODY + "</replicate></worldbody>",
            ["'1e9'", "whole number"],
        ),
    ],
)
def test_other_counts_are_bounded(tmp_path, element, words):
    path = _mjcf(tmp_path, "model.xml", element)
    _one_line_refusal(lambda: load_mujoco("leg", path), *words)


def test_a_compile_that_runs_too_long_ends_with_one_line(tmp_path, monkeypatch):
    """Within every count, MuJoCo would simulate 1e5 s (1e10 steps) to find an actuator's length
    range."""
    slow = _mjcf(
        tmp_path,
        "slow.xml",
        '<compiler><lengthrange mode="all" useexisting="false" inttotal="100000" interval="100000" '
        'timestep="0.00001"/></compiler><worldbody><site name="w" pos="0 0 1"/>'
        '<body><joint type="slide"/>'
        '<geom size="0.1" mass="1"/><site name="s"/></body></worldbody>'
        '<tendon><spatial name="t"><site site="w"/><site site="s"/></spatial></tendon>'
        '<actuator><general tendon="t"/></actuator>',
    )
    monkeypatch.setattr(_mjcf_compile, "COMPILE_TIMEOUT_S", 2.0)
    start = time.monotonic()
    with pytest.raises(ModelFileError) as info:
        load_mujoco("leg", slow)
    assert time.monotonic() - start < 2.0 + 10.0  # the child started, compiled for 2 s, was killed
    assert (
        str(info.value)
        == f"MuJoCo cannot compile {slow}: the compile took longer than the limit of 2 s"
    )


def test_mujocos_own_refusal_is_still_one_line_naming_mujoco(tmp_path):
    bad = _mjcf(
        tmp_path,
        "bad.xml",
        '<worldbody><body><geom type="sphere"/><joint type="warp"/></body></worldbody>',
    )
    with pytest.raises(ModelFileError, match=r"^MuJoCo cannot compile .*bad\.xml: .*warp") as info:
        load_mujoco("leg", bad)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("robot", ["leg", "quadruped"])
def test_the_committed_files_still_load_by_default_and_given_as_a_path(robot):
    default = load_mujoco(robot, scene=True)
    name = "scene_hybrid_leg.xml" if robot == "leg" else "scene_quadruped.xml"
    given = load_mujoco(robot, mjcf_dir() / name)  # a path: compiled in the child process
    sizes = [(m.model.nbody, m.model.nq, m.model.neq, m.model.nkey) for m in (given, default)]
    assert sizes[0] == sizes[1]
    assert given.model.geom(0).name == "ground" and given.loop_gaps().max() <= 1e-9
    for path in mjcf_dir().glob("*.xml"):  # every committed file is well within the limits
        tally = _mjcf_limits.check_mjcf(path, path.read_text(), MAX_MJCF_BYTES)
        assert (
            tally.bodies <= _mjcf_limits.MAX_BODIES // 20
            and tally.elements <= _mjcf_limits.MAX_ELEMENTS // 50
        )
    assert load_pinocchio_mjcf(robot).model.njoints > 1
