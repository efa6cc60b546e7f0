"""Shared test options: `--update-golden` rewrites expected outputs so a reviewed diff reviews a change."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-golden", action="store_true", help="rewrite golden files")


@pytest.fixture
def update_golden(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-golden"))


# `--embodiments DIR` adds to MPC_EMBODIMENTS in the environment (so a campaign's worker processes
# see it); a CLI test run in-process must not leave it behind for the next test on that worker.
_SEARCH_PATHS = ("MPC_EMBODIMENTS", "MPC_MODEL_PATH")


@pytest.fixture(autouse=True)
def _restore_search_paths() -> object:
    import os

    saved = {k: os.environ.get(k) for k in _SEARCH_PATHS}
    yield
    for key, value in saved.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value
