"""The certificate gate: the robot walks only with parameters whose MPC is certified.

:func:`walking_certificate` runs the exact verifier (:func:`humanoid_srf.feasibility.certify`) on the
walking configuration, or reads a cached verdict keyed by the SHA-256 of the parameters
(:meth:`~humanoid_srf.params.WalkingConfig.parameter_hash`) *and* a fingerprint of the code that
defines the certified sets and decides the verdict (:func:`code_fingerprint`).  A cache entry is only
ever used for the exact parameters it was computed for: its stored hash is re-checked on reading.

:func:`certified_walk` refuses to walk (:class:`CertificateRefusedError`) when the certificate does not hold.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from humanoid_srf import constraints, lipm, params, schedule
from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.feasibility import certify, summary_table
from humanoid_srf.params import WalkingConfig
from humanoid_srf.walking.loop import Sink, WalkSettings, WalkSummary, walk


class CertificateRefusedError(HumanoidSRFError, RuntimeError):
    """The MPC of this configuration is not certified: the robot must not walk with it."""

    def __init__(self, verdict: WalkingCertificate) -> None:
        super().__init__(
            f"refusing to walk: strong recursive feasibility does not hold for {verdict.robot} "
            f"(parameter hash {verdict.parameter_hash[:12]})\n{verdict.summary}"
        )
        self.verdict = verdict


@dataclass(frozen=True)
class WalkingCertificate:
    """The verdict the gate decides on, with the human summary of the certificate."""

    robot: str
    parameter_hash: str
    holds: bool
    summary: str
    version: str
    cached: bool = False

    def markdown(self) -> str:
        """The verdict and the summary table, as the recording's certificate text."""
        return f"certificate holds: {self.holds}\n\n```\n{self.summary}\n```"

    def to_json_dict(self) -> dict[str, object]:
        return {
            "robot": self.robot,
            "parameter_hash": self.parameter_hash,
            "holds": self.holds,
            "summary": self.summary,
            "version": self.version,
        }


def code_fingerprint() -> str:
    """SHA-256 of the sources of the parameters, LIPM, schedule, constraint builder and verifier:
    a cached verdict is stale as soon as any of them changes."""
    digest = hashlib.sha256()
    feasibility = Path(__file__).resolve().parent.parent / "feasibility"
    files = [Path(m.__file__) for m in (params, lipm, schedule, constraints)]
    for path in [*files, *sorted(feasibility.glob("*.py"))]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/humanoid_srf/certificates`` (``~/.cache/...`` by default)."""
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "humanoid_srf" / "certificates"


def _read_cache(path: Path, parameter_hash: str, version: str) -> WalkingCertificate | None:
    """The cached verdict at ``path``, or ``None`` (a cache miss: certify again) when the entry cannot be
    read, is not a JSON object with the fields of :meth:`WalkingCertificate.to_json_dict` and their
    types, or was computed for other parameters or another code version."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):  # unreadable, not UTF-8, not JSON, nested too deep
        return None
    if not isinstance(data, dict):
        return None
    if data.get("parameter_hash") != parameter_hash or data.get("version") != version:
        return None  # never reuse a verdict for other parameters or another constraint builder
    robot, holds, summary = data.get("robot"), data.get("holds"), data.get("summary")
    if not (isinstance(robot, str) and isinstance(holds, bool) and isinstance(summary, str)):
        return None
    return WalkingCertificate(robot, parameter_hash, holds, summary, version, True)


def walking_certificate(
    config: WalkingConfig,
    cache_dir: Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> WalkingCertificate:
    """Certify ``config`` with the exact method, or reuse the cached verdict.

    Certified: every transition of the walking cycle (both sides) and of a stop commanded at any phase
    (:func:`~humanoid_srf.schedule.stopping_phases`), since ``walk`` may be told to stop.

    ``cache_dir=None`` disables the cache.
    """
    digest = config.parameter_hash()
    version = code_fingerprint()
    path = None if cache_dir is None else Path(cache_dir) / f"{digest}.json"
    if path is not None and path.is_file():
        cached = _read_cache(path, digest, version)
        if cached is not None:
            if progress:
                progress(f"certificate of {digest[:12]} read from {path}")
            return cached
    if progress:
        progress(f"certifying {config.robot.name} (parameter hash {digest[:12]}) with the exact method")
    certificate = certify(config, method="exact", stopping=True)
    verdict = WalkingCertificate(
        config.robot.name, digest, certificate.holds, summary_table(certificate), version
    )
    if path is not None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_text(path, json.dumps(verdict.to_json_dict(), indent=2))
        except OSError as error:  # an unwritable cache only costs a re-certification next time
            if progress:
                progress(f"could not cache the certificate in {path}: {error}")
    return verdict


def require_certificate(
    config: WalkingConfig,
    cache_dir: Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> WalkingCertificate:
    """:func:`walking_certificate`, raising :class:`CertificateRefusedError` unless it holds."""
    verdict = walking_certificate(config, cache_dir, progress)
    if not verdict.holds:
        raise CertificateRefusedError(verdict)
    if progress:
        progress("certificate holds at every transition of the step cycle and of a stop: walking")
    return verdict


def certified_walk(
    config: WalkingConfig,
    settings: WalkSettings,
    sink: Sink | None = None,
    progress: Callable[[str], None] | None = None,
    cache_dir: Path | None = None,
) -> tuple[WalkSummary, WalkingCertificate]:
    """Certify, then walk.  Raises :class:`CertificateRefusedError` (before any physics) when (6) fails."""
    settings.validate(config)
    verdict = require_certificate(config, cache_dir, progress)
    return walk(config, settings, sink=sink, progress=progress, certificate=verdict), verdict
