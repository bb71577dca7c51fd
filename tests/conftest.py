"""Shared fixtures, the ``browser`` marker's rule (skip without chromium, fail under ``CI=true``),
and the order of the run: ``slow`` tests first.

Helpers (``assert_close``, seeded reachable samples, ...) live in ``helpers.py``.
"""

from __future__ import annotations

import pytest
from helpers import require_browser

from leg_pin.loaders import load_pinocchio
from leg_pin.model.params import default_parameters
from leg_pin.model.quadruped_description import load_quadruped_parameters


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Run the ``slow`` tests first, each group in its collected order.

    With ``-n auto`` pytest-xdist splits the tests in this order and a worker that runs out takes
    half of another's queue (``--dist=worksteal`` in pyproject.toml): the long ones started first
    overlap the many short ones, instead of one of them starting last and running on one core alone.
    """
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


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
    return load_pinocchio("leg")


@pytest.fixture(scope="session")
def robot():
    """The quadruped (free-flyer base, 24 loops)."""
    return load_pinocchio("quadruped")


@pytest.fixture(scope="session")
def quadruped_params():
    return load_quadruped_parameters()
