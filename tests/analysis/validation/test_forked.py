"""The forked helper process: its input, its error report and exit code, its own signal handling,
and waits that time out instead of hanging."""

import signal
import sys
import time

import pytest

from leg_pin.analysis.validation._forked import ForkedHelper, HelperTimeout


def test_the_child_gets_the_data_and_exits_zero(tmp_path):
    out = tmp_path / "echo.bin"
    helper = ForkedHelper(lambda stream: out.write_bytes(stream.read()[::-1]))
    data = bytes(range(256)) * 1000  # larger than a pipe's buffer
    helper.stdin.write(data)
    _, err = helper.communicate(timeout=30)
    assert helper.returncode == 0 and err == b""
    assert out.read_bytes() == data[::-1]


def test_an_exception_is_reported_on_stderr_with_exit_code_one(capfd):
    def fail(stream):
        print("not for the caller's output")
        raise ValueError("bad input 42")

    helper = ForkedHelper(fail)
    _, err = helper.communicate(timeout=30)
    assert helper.returncode == 1
    assert err.decode().strip().splitlines()[-1] == "ValueError: bad input 42"
    assert "not for the caller" not in capfd.readouterr().out  # the child's stdout is /dev/null


def test_buffered_output_of_the_caller_is_written_once(capfd):
    sys.stdout.write("written once")  # no newline: still in the buffer when the child is forked
    helper = ForkedHelper(lambda stream: None)
    helper.communicate(timeout=30)
    sys.stdout.flush()
    assert capfd.readouterr().out.count("written once") == 1


def test_waits_time_out_and_sigterm_takes_its_default_action():
    previous = signal.signal(signal.SIGTERM, lambda *args: None)  # the caller's own handler
    try:
        helper = ForkedHelper(lambda stream: time.sleep(60))
    finally:
        signal.signal(signal.SIGTERM, previous)
    start = time.monotonic()
    with pytest.raises(HelperTimeout):
        helper.communicate(timeout=0.2)
    with pytest.raises(HelperTimeout):
        helper.wait(timeout=0.1)
    assert time.monotonic() - start < 10.0
    assert helper.poll() is None
    helper.terminate()
    assert helper.wait(timeout=30) == -signal.SIGTERM
    helper.kill()  # ended and reaped: nothing to signal, no error
