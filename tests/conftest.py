"""Fixtures shared by the test modules."""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable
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


@pytest.fixture
def walk_tuning_refused() -> Callable[[str, object], None]:
    """``check(name, value)``: asserts that ``value`` for the walk tuning ``name`` is refused, naming
    ``walk.<name>``, both as a ``WalkSettings`` field and in Talos's robot spec."""
    from humanoid_srf.params import ConfigError, builtin_spec, talos
    from humanoid_srf.walking.settings import WalkSettings

    def check(name: str, value: object) -> None:
        field = re.escape(f"walk.{name}")
        with pytest.raises(ConfigError, match=field):
            WalkSettings(**{name: value}).validate(talos())  # type: ignore[arg-type]
        spec = builtin_spec("talos")
        bad = dataclasses.replace(spec, walk=dataclasses.replace(spec.walk, **{name: value}))
        with pytest.raises(ConfigError, match=field):
            bad.validate()

    return check
