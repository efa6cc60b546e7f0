"""Shared test options: `--update-golden` rewrites expected outputs so a reviewed diff reviews a change.

The whole session (and every mpc it starts as a subprocess) caches rewritten robot models under a
temporary XDG_CACHE_HOME, never in the user's real ~/.cache/mpc; a test that needs another cache
sets XDG_CACHE_HOME itself (monkeypatch)."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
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


_MPC_ENVIRONMENT = ("MPC_EMBODIMENTS", "MPC_MODEL_PATH", "XDG_CACHE_HOME")


@pytest.fixture(autouse=True)
def _restore_mpc_environment() -> Iterator[None]:
    """Put mpc's environment variables back after every test: `--embodiments DIR` adds DIR to
    MPC_EMBODIMENTS in the process, and an in-process `main([...])` call must not leave a test's
    robots visible to the tests after it (they saw an extra target in their hints)."""
    saved = {name: os.environ.get(name) for name in _MPC_ENVIRONMENT}
    yield
    for name, value in saved.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
