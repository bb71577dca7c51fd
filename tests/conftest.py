"""Shared fixtures, and the ``browser`` marker's rule: skip without chromium, fail under ``CI=true``.

Helpers (``assert_close``, seeded reachable samples, ...) live in ``helpers.py``.
"""

from __future__ import annotations

import pytest
from helpers import require_browser

from leg_pin.model.loader import load_leg
from leg_pin.model.params import default_parameters
from leg_pin.model.quadruped import load_quadruped
from leg_pin.model.quadruped_description import load_quadruped_parameters


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item: pytest.Item) -> None:
    """Apply the browser rule before any fixture of a ``browser``-marked test is built."""
    if item.get_closest_marker("browser") is not None:
        require_browser()


@pytest.fixture(scope="session")
def params():
    return default_parameters()


@pytest.fixture(scope="session")
def leg():
    return load_leg()


@pytest.fixture(scope="session")
def robot():
    """The quadruped (free-flyer base, 24 loops)."""
    return load_quadruped()


@pytest.fixture(scope="session")
def quadruped_params():
    return load_quadruped_parameters()
