"""make_backend: the back-end the design command's options ask for, and the options it refuses."""

from __future__ import annotations

import pytest

from leg_pin.design.backends import LocalBackend, make_backend
from leg_pin.errors import DesignError


def test_without_a_scheduler_it_is_the_local_pool_of_the_given_workers():
    backend = make_backend(workers=3)
    try:
        assert isinstance(backend, LocalBackend) and backend.workers == 3
    finally:
        backend.close()


@pytest.mark.parametrize(
    ("options", "words"),
    [
        ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"}, "--workers applies to the local pool"),
        ({"connect_timeout_s": 1.0}, "--connect-timeout applies to --scheduler"),
        ({"workers": 0}, "workers = 0 breaks the limit 1 <= workers <= 64"),
        (
            {"scheduler": "tcp://127.0.0.1:8786", "connect_timeout_s": 0.0},
            "connect timeout = 0.0 s breaks the limit",
        ),
    ],
)
def test_options_of_the_other_back_end_or_out_of_range_are_refused(options, words):
    with pytest.raises(DesignError, match=words):
        make_backend(**options)
