"""Fixtures shared by the test modules."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def certificate_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A certificate cache (``--cache-dir``) shared by the campaign tests of one test run: the certificate
    of ``talos`` (tens of seconds) is computed by the first campaign and read by the others."""
    return tmp_path_factory.mktemp("certificates")
