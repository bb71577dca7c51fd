"""The velocity command (leg_pin.control.command): parsed and refused as documented, looked up at
and between its changes, and its path integrated in closed form against a fine numerical
integration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import one_line

from leg_pin.control.command import CommandSegment, VelocityCommand, parse_command
from leg_pin.errors import LegPinValueError

#: The limits a caller passes (values of no gait table: the module takes whatever it is given).
LIMITS = {"max_speed_m_s": 1.25, "max_lateral_m_s": 0.5, "max_yaw_rate_rad_s": 0.6}


def parse(text: str) -> VelocityCommand:
    return parse_command(text, **LIMITS)


# ------------------------------------------------------------------------------ parsing
@pytest.mark.parametrize(
    ("text", "segments", "canonical"),
    [
        ("0:0.5:0:0", [(0, 0.5, 0, 0)], "0:0.5:0:0"),
        ("0:0:0:0.3", [(0, 0, 0, 0.3)], "0:0:0:0.3"),  # turning in place
        ("0:0.5:0:0.25", [(0, 0.5, 0, 0.25)], "0:0.5:0:0.25"),  # a circle of 2 m
        ("0:-0.3:0:0", [(0, -0.3, 0, 0)], "0:-0.3:0:0"),  # backward
        ("0:0.3:0.3:0", [(0, 0.3, 0.3, 0)], "0:0.3:0.3:0"),  # diagonal 45 deg
        (
            "0:0:0:0;2:0.6:0:0;8:0:0:0",  # from standing, walk, stop to standing
            [(0, 0, 0, 0), (2, 0.6, 0, 0), (8, 0, 0, 0)],
            "0:0:0:0;2:0.6:0:0;8:0:0:0",
        ),
        (
            "  0 : 1.25 : -0.5 : -0.6 ;  2.5:1e-1:+.5:6E-1 ;",  # whitespace, signs, exponents, ';'
            [(0, 1.25, -0.5, -0.6), (2.5, 0.1, 0.5, 0.6)],
            "0:1.25:-0.5:-0.6;2.5:0.1:0.5:0.6",
        ),
        ("-0:-0:0:0", [(0, 0, 0, 0)], "0:0:0:0"),
    ],
)
def test_every_form_parses_to_its_segments_and_back(text, segments, canonical):
    command = parse(text)
    assert command.segments == tuple(CommandSegment(*map(float, s)) for s in segments)
    assert all(isinstance(s, CommandSegment) for s in command.segments)
    assert str(command) == canonical
    assert parse(str(command)) == command
    assert command.changes_s == tuple(float(s[0]) for s in segments)


def test_a_constant_command_and_its_speed():
    command = VelocityCommand.constant(0.4, -0.3, 0.1)
    assert command == parse("0:0.4:-0.3:0.1")
    assert VelocityCommand.constant(0.5) == parse("0:0.5:0:0")
    assert command.max_speed_m_s == pytest.approx(0.5, abs=1e-15)
    assert parse("0:0.3:0:0;1:-1.2:0.5:0;3:0:0:0.5").max_speed_m_s == math.hypot(1.2, 0.5)
    assert command.check_limits(**LIMITS) is command
    with pytest.raises(LegPinValueError) as info:
        VelocityCommand.constant(2.0).check_limits(**LIMITS)
    assert one_line(info.value) == (
        "velocity command segment '0:2:0:0': forward speed |VX| = 2 m/s beyond the limit of "
        "1.25 m/s"
    )


@pytest.mark.parametrize(
    ("text", "names"),
    [
        ("", ["command ''", "no segment"]),
        (" ; ", ["no segment"]),
        ("0:0:0:0;;1:0:0:0", ["segment 2 is empty"]),
        ("0:0.5:0", ["segment '0:0.5:0'", "four numbers"]),
        ("0:0.5:0:0:1", ["segment '0:0.5:0:0:1'", "four numbers"]),
        ("0,0.5,0,0", ["segment '0,0.5,0,0'", "four numbers"]),
        ("0:fast:0:0", ["segment '0:fast:0:0'", "VX 'fast' is not a number"]),
        ("0:0.5:0:", ["segment '0:0.5:0:'", "WZ '' is not a number"]),
        ("0:nan:0:0", ["segment '0:nan:0:0'", "VX = nan is not finite"]),
        ("0:0:inf:0", ["segment '0:0:inf:0'", "VY = inf is not finite"]),
        ("0:0:0:1e999", ["segment '0:0:0:1e999'", "WZ = inf is not finite"]),
        ("0:0:0:0;nan:0:0:0", ["segment 'nan:0:0:0'", "T = nan is not finite"]),
        ("1:0.5:0:0", ["segment '1:0.5:0:0'", "must start at T = 0 s, not 1 s"]),
        ("-1:0.5:0:0", ["segment '-1:0.5:0:0'", "must start at T = 0 s, not -1 s"]),
        ("0:0:0:0;2:0.5:0:0;2:0:0:0", ["segment '2:0:0:0'", "T = 2 s", "increase strictly"]),
        ("0:0:0:0;3:0.5:0:0;1:0:0:0", ["segment '1:0:0:0'", "after the previous segment's 3 s"]),
        ("0:1.3:0:0", ["segment '0:1.3:0:0'", "|VX| = 1.3 m/s", "limit of 1.25 m/s"]),
        ("0:0:0:0;1:-1.5:0:0", ["segment '1:-1.5:0:0'", "|VX| = 1.5 m/s", "limit of 1.25 m/s"]),
        ("0:0:0.55:0", ["segment '0:0:0.55:0'", "|VY| = 0.55 m/s", "limit of 0.5 m/s"]),
        ("0:0:-0.6:0", ["|VY| = 0.6 m/s", "limit of 0.5 m/s"]),
        ("0:0:0:0.7", ["segment '0:0:0:0.7'", "|WZ| = 0.7 rad/s", "limit of 0.6 rad/s"]),
        ("0:0:0:-0.61", ["|WZ| = 0.61 rad/s", "limit of 0.6 rad/s"]),
    ],
)
def test_every_refusal_is_one_line_naming_the_segment_and_the_limit(text, names):
    with pytest.raises(LegPinValueError) as info:
        parse(text)
    message = one_line(info.value)
    assert message.startswith("velocity command "), message
    for name in names:
        assert name in message, (name, message)


def test_the_limits_themselves_are_accepted_and_must_be_numbers():
    assert parse("0:1.25:0.5:0.6;1:-1.25:-0.5:-0.6").max_speed_m_s == math.hypot(1.25, 0.5)
    for bad in (-1.0, math.nan, math.inf, "1"):
        with pytest.raises(LegPinValueError) as info:
            parse_command("0:0:0:0", **{**LIMITS, "max_lateral_m_s": bad})
        assert f"max_lateral_m_s = {bad!r}" in one_line(info.value)


def test_a_command_built_from_segments_is_checked_alike():
    with pytest.raises(LegPinValueError) as info:
        VelocityCommand(())
    assert "no segment" in one_line(info.value)
    with pytest.raises(LegPinValueError) as info:
        VelocityCommand(((0.0, 0.1, 0.0, 0.0), (0.0, 0.2, 0.0, 0.0)))
    assert "segment '0:0.2:0:0': T = 0 s does not come after" in one_line(info.value)
    with pytest.raises(LegPinValueError) as info:
        VelocityCommand(((0.0, 0.1, 0.0),))
    assert "segment 0 = (0.0, 0.1, 0.0): expected four numbers" in one_line(info.value)
    with pytest.raises(LegPinValueError) as info:
        VelocityCommand.constant(math.nan)
    assert "VX = nan is not finite" in one_line(info.value)
    assert VelocityCommand(((0, 1, 0, 0),)) == VelocityCommand.constant(1.0)


# ------------------------------------------------------------------------------ lookup
def test_at_holds_each_segment_from_its_start_to_the_next():
    command = parse("0:0.1:0:0;1:0.2:0.05:0;2.5:0:0:-0.3")
    assert command.at(-3.0) == (0.1, 0.0, 0.0)  # before the walk: the first segment
    assert command.at(0.0) == (0.1, 0.0, 0.0)
    assert command.at(0.999999) == (0.1, 0.0, 0.0)
    assert command.at(1.0) == (0.2, 0.05, 0.0)  # a change: the new segment
    assert command.at(2.0) == (0.2, 0.05, 0.0)
    assert command.at(math.nextafter(2.5, 0.0)) == (0.2, 0.05, 0.0)
    assert command.at(2.5) == (0.0, 0.0, -0.3)
    assert command.at(1e9) == (0.0, 0.0, -0.3)  # the last segment holds for ever
    assert all(type(v) is float for v in command.at(1.5))


# ------------------------------------------------------------------------------ the path
def rk4_path(
    command: VelocityCommand, end_s: float, step_s: float, heading: float
) -> dict[float, np.ndarray]:
    """(yaw, x, y) integrated with RK4 on a grid holding every change, at every grid instant."""
    ticks = int(round(end_s / step_s))
    state = np.array([heading, 0.0, 0.0])
    out = {0.0: state.copy()}
    for k in range(ticks):
        t = k * step_s
        vx, vy, wz = command.at(t + 0.5 * step_s)  # constant over the step (changes on the grid)

        def rate(s: np.ndarray) -> np.ndarray:
            c, n = math.cos(s[0]), math.sin(s[0])
            return np.array([wz, c * vx - n * vy, n * vx + c * vy])  # noqa: B023

        k1 = rate(state)
        k2 = rate(state + 0.5 * step_s * k1)
        k3 = rate(state + 0.5 * step_s * k2)
        k4 = rate(state + step_s * k3)
        state = state + step_s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[round((k + 1) * step_s, 9)] = state.copy()
    return out


@pytest.mark.parametrize("heading", [0.0, 0.7, -2.0])
def test_the_closed_form_path_is_the_fine_numerical_integration(heading):
    command = parse("0:0.4:0:0;1.5:0.6:0.1:0.5;4:0:0:-0.3;5.25:-0.3:0.2:0;7:0.5:-0.2:-0.6")
    reference = rk4_path(command, 10.0, 1e-3, heading)
    times = np.array([0.0, 0.75, 1.5, 2.0, 3.999, 4.0, 5.25, 6.0, 7.0, 8.5, 10.0])
    yaw, position = command.heading_and_position(times, heading)
    assert yaw.shape == times.shape and position.shape == times.shape + (2,)
    expected = np.array([reference[round(t, 9)] for t in times])
    np.testing.assert_allclose(yaw, expected[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(position, expected[:, 1:], rtol=0, atol=1e-9)
    # scalar instants and any array shape give the same path
    for t, y, p in zip(times, yaw, position, strict=True):
        one_yaw, one = command.heading_and_position(float(t), heading)
        assert one_yaw.shape == () and one.shape == (2,)
        np.testing.assert_allclose((float(one_yaw), *one), (y, *p), rtol=0, atol=1e-14)
    grid_yaw, grid = command.heading_and_position(times[1:].reshape(2, 5), heading)
    np.testing.assert_allclose(grid.reshape(-1, 2), position[1:], rtol=0, atol=1e-14)
    np.testing.assert_allclose(grid_yaw.ravel(), yaw[1:], rtol=0, atol=1e-14)


def test_a_straight_line_and_the_start():
    command = parse("0:0.3:0.3:0")  # diagonal, 45 deg to the left of the trunk
    yaw, position = command.heading_and_position(np.array([-1.0, 0.0, 10.0]), math.pi / 2)
    np.testing.assert_allclose(yaw, math.pi / 2, rtol=0, atol=0)
    np.testing.assert_allclose(position[:2], 0.0, rtol=0, atol=0)  # before and at the start
    np.testing.assert_allclose(position[2], (-3.0, 3.0), rtol=0, atol=1e-14)  # trunk facing +Y


@pytest.mark.parametrize("start", [0.0, 1.0])
def test_a_circle_of_2_m_at_half_a_metre_per_second_comes_back_to_its_start(start):
    command = parse("0:0.5:0:0.25")
    period = 2 * math.pi / 0.25
    yaw, position = command.heading_and_position(np.array([period / 2, period]), start)
    np.testing.assert_allclose(yaw, start + np.array([math.pi, 2 * math.pi]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(position[1], 0.0, rtol=0, atol=1e-9)  # back at the start
    left = np.array([-math.sin(start), math.cos(start)])  # the diameter, 4 m to the left
    np.testing.assert_allclose(position[0], 4.0 * left, rtol=0, atol=1e-12)
    t = np.linspace(0.0, period, 101)
    _, path = command.heading_and_position(t, start)
    np.testing.assert_allclose(np.linalg.norm(path - 2.0 * left, axis=-1), 2.0, atol=1e-12)
    # and turning in place does not move
    _, still = parse("0:0:0:0.3").heading_and_position(t, start)
    np.testing.assert_array_equal(still, 0.0)
