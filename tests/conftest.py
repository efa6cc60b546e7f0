"""Shared test options: `--update-golden` rewrites expected outputs so a reviewed diff reviews a change.

The whole session (and every mpc it starts as a subprocess) caches rewritten robot models under a
temporary XDG_CACHE_HOME, never in the user's real ~/.cache/mpc; a test that needs another cache
sets XDG_CACHE_HOME itself (monkeypatch)."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_CACHE_HOME = pytest.StashKey[str]()


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-golden", action="store_true", help="rewrite golden files")


def pytest_configure(config: pytest.Config) -> None:
    """Point XDG_CACHE_HOME at a private temporary directory for the session (each xdist
    worker gets its own)."""
    config.stash[_CACHE_HOME] = tempfile.mkdtemp(prefix="mpc-test-cache-")
    os.environ["XDG_CACHE_HOME"] = config.stash[_CACHE_HOME]


def pytest_unconfigure(config: pytest.Config) -> None:
    if _CACHE_HOME in config.stash:
        shutil.rmtree(config.stash[_CACHE_HOME], ignore_errors=True)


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
