"""Fixtures shared by the test modules."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def certificate_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A certificate cache (``--cache-dir``) shared by the campaign tests of one test run: the certificate
    of ``talos`` (tens of seconds) is computed by the first campaign and read by the others."""
    return tmp_path_factory.mktemp("certificates")


@pytest.fixture(scope="session")
def talos_cache(certificate_cache: Path) -> Path:
    """:func:`certificate_cache` holding the certificate of ``talos_nominal`` (computed here when no test did
    it before), for the tests that walk it."""
    from humanoid_srf.params import talos_nominal
    from humanoid_srf.walking.gate import walking_certificate

    assert walking_certificate(talos_nominal(), certificate_cache).holds
    return certificate_cache
