"""The certificate gate: the robot walks only with parameters whose MPC is certified.

:func:`walking_certificate` runs the exact verifier (:func:`humanoid_srf.feasibility.certify`) on the
walking configuration, or reads a cached verdict keyed by the SHA-256 of the parameters that decide
it (:meth:`~humanoid_srf.params.WalkingConfig.certificate_hash`: all but the cost weights) *and* a
fingerprint of the code that defines the certified sets and decides the verdict
(:func:`code_fingerprint`).  Both are in the entry's file name (:func:`cache_entry_name`), so verdicts of
two versions of the code live side by side, and both are re-checked on reading: a cache entry is only
ever used for the exact parameters and code it was computed for.

Cache entries are authenticated: each carries an HMAC-SHA256 of its fields (canonical JSON) keyed by
a per-user secret, ``<cache_dir>/.key`` (32 random bytes, created once with mode 0600, trusted only
when it is a regular file owned by the user and not readable by others).  An entry whose HMAC does not
verify (edited, forged, copied from another key), that is not a JSON object, lacks a field or
contradicts its own summary is a cache miss: the configuration is certified again, never trusted.

:func:`certified_walk` refuses to walk (:class:`CertificateRefusedError`) when the certificate does not hold.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import hmac
import importlib.metadata
import inspect
import json
import os
import secrets
import stat
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

from humanoid_srf import (
    constraint_groups,
    constraints,
    disturbance,
    lipm,
    params,
    schedule,
    tightening,
    tolerances,
    yaw,
)
from humanoid_srf.atomic_io import atomic_write_text
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.executor import Engine
from humanoid_srf.feasibility import certify, summary_table
from humanoid_srf.feasibility.turning import TurningCertificate, certify_turning, turning_schedule
from humanoid_srf.input_io import InputFileError, InputTooLargeError, read_text
from humanoid_srf.params import WalkingConfig, YawParameters, check_walkable
from humanoid_srf.progress import Progress
from humanoid_srf.schedule import cycle_phases, stopping_phases
from humanoid_srf.walking.loop import Sink, WalkSettings, WalkSummary, walk


class CertificateRefusedError(HumanoidSRFError, RuntimeError):
    """The MPC of this configuration is not certified: the robot must not walk with it."""

    def __init__(self, verdict: WalkingCertificate) -> None:
        super().__init__(
            f"refusing to walk: strong recursive feasibility does not hold for {verdict.robot} "
            f"(certificate hash {verdict.certificate_hash[:12]})\n{verdict.summary}"
        )
        self.verdict = verdict


@dataclass(frozen=True)
class WalkingCertificate:
    """The verdict the gate decides on, with the human summary of the certificate."""

    robot: str
    certificate_hash: str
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
            "certificate_hash": self.certificate_hash,
            "holds": self.holds,
            "summary": self.summary,
            "version": self.version,
        }


#: Packages whose versions decide the verdict (the LP solver and the arrays around it, the QP solver).
SOLVER_PACKAGES = ("numpy", "scipy", "highspy", "proxsuite", "python-flint")
#: Name of the per-user HMAC key inside the cache directory.
KEY_NAME = ".key"
KEY_BYTES = 32


def code_fingerprint() -> str:
    """SHA-256 of the sources of this gate, the parameters, LIPM, schedule, yaw schedule, disturbance
    box, shared tolerances, constraint groups, constraint tightening, constraint builder and verifier,
    and of the solver versions
    (:data:`SOLVER_PACKAGES`): a cached verdict is stale as soon as any of them changes."""
    digest = hashlib.sha256()
    feasibility = Path(__file__).resolve().parent.parent / "feasibility"
    modules = (lipm, schedule, yaw, disturbance, tolerances, constraint_groups, tightening, constraints)
    files = [Path(__file__).resolve(), *(Path(inspect.getfile(m)) for m in modules)]
    packages = (Path(params.__file__).parent, feasibility)  # every file of each
    for path in [*files, *(p for package in packages for p in sorted(package.glob("*.py")))]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    for name in SOLVER_PACKAGES:
        try:
            version = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            version = "absent"
        digest.update(f"{name}=={version}".encode())
    return digest.hexdigest()


def cache_entry_name(digest: str, version: str, prefix: str = "") -> str:
    """File name of the cache entry of the certificate ``digest`` computed by the code ``version``
    (:func:`code_fingerprint`): ``<prefix><digest>-<first 16 hex digits of version>.json``."""
    return f"{prefix}{digest}-{version[:16]}.json"


def cache_key(cache_dir: Path, create: bool = True) -> bytes | None:
    """The per-user HMAC key ``<cache_dir>/.key``, created (mode 0600, exclusively) when missing and
    ``create``; ``None`` (the cache is not used) when it cannot be created or read, or is not a regular
    file of this user with no group/other permissions (someone else could have chosen it).  Why the
    cache is not used, and the fix, is said once on stderr (:func:`_say_once`); a key that does not
    exist yet with ``create`` False is no problem (nothing was cached)."""
    key, problem = _load_key(Path(cache_dir), create)
    if problem:
        _say_once(f"certificate cache {str(cache_dir)!r} not used (every walk certifies again): {problem}")
    return key


#: The fix of a key that is not trusted: a new key, and the entries it signed certified again once.
_NEW_KEY = "delete it: a new key is made (the cached verdicts are certified again, once)"
#: The fix of a cache directory that cannot be used.
_OTHER_DIR = "give --cache-dir DIR (or --no-cache)"


def _load_key(cache_dir: Path, create: bool) -> tuple[bytes | None, str]:
    """``(key, "")`` or ``(None, why the cache cannot be used and the fix)`` (``(None, "")``: no key
    yet and ``create`` False); see :func:`cache_key`."""
    path = cache_dir / KEY_NAME
    if os.path.lexists(cache_dir) and not cache_dir.is_dir():
        return None, f"it is not a directory; remove it, or {_OTHER_DIR}"
    if not os.path.lexists(path):
        if not create:
            return None, ""
        try:
            cache_dir.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            return None, f"cannot create it: {error.strerror or error}; {_OTHER_DIR}"
        try:
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o600)
            with os.fdopen(fd, "wb") as fh:
                fh.write(secrets.token_bytes(KEY_BYTES))
        except FileExistsError:
            pass  # created concurrently: read it below
        except OSError as error:
            reason = error.strerror or error
            fix = f"make {str(cache_dir)!r} writable, or {_OTHER_DIR}"
            return None, f"cannot create its key {str(path)!r}: {reason}; {fix}"
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
        with os.fdopen(fd, "rb") as fh:
            info = os.fstat(fh.fileno())
            key = fh.read(KEY_BYTES + 1)
    except OSError as error:
        link = " (a symbolic link is not trusted)" if os.path.islink(path) else ""
        return None, f"cannot read its key {str(path)!r}: {error.strerror or error}{link}; {_NEW_KEY}"
    if not stat.S_ISREG(info.st_mode):
        return None, f"its key {str(path)!r} is not a regular file; {_NEW_KEY}"
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        return None, f"its key {str(path)!r} belongs to another user (uid {info.st_uid}); {_NEW_KEY}"
    if info.st_mode & 0o077:
        mode = f"mode {stat.S_IMODE(info.st_mode):04o}: others could read it and sign entries"
        return None, f"its key {str(path)!r} has {mode}; {_NEW_KEY}"
    if len(key) != KEY_BYTES:
        return None, f"its key {str(path)!r} is not a {KEY_BYTES}-byte key; {_NEW_KEY}"
    return key, ""


#: What :func:`_say_once` said in this process.
_SAID: set[str] = set()


def _say_once(message: str) -> None:
    """``message`` on stderr, once per process (a campaign asks the cache for every run of it)."""
    if message not in _SAID:
        _SAID.add(message)
        print(f"humanoid-srf: warning: {message}", file=sys.stderr, flush=True)


def entry_mac(key: bytes, fields: dict[str, object]) -> str:
    """HMAC-SHA256 (hex) of the canonical JSON of a cache entry's fields (without ``"hmac"``)."""
    message = json.dumps(fields, sort_keys=True, separators=(",", ":"), ensure_ascii=True).encode()
    return hmac.new(key, message, hashlib.sha256).hexdigest()


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/humanoid_srf/certificates`` (``~/.cache/...`` by default)."""
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "humanoid_srf" / "certificates"


#: The summary line of a certificate that holds (:func:`~humanoid_srf.feasibility.summary_table`).
HOLDS_LINE = "strong recursive feasibility (6): HOLDS;"
#: The robust verdict line of the summary (with a disturbance box), and its holding form.
ROBUST_LINE = "robust strong recursive feasibility for D:"
ROBUST_HOLDS_LINE = "robust strong recursive feasibility for D: HOLDS;"
#: The verdict line of a certificate of turning (:meth:`TurningCertificate.table`), and its holding form.
TURNING_LINE = "strong recursive feasibility (6) while turning:"
TURNING_HOLDS_LINE = "strong recursive feasibility (6) while turning: HOLDS;"


#: Largest cache entry read (an entry is a verdict and its summary table: a few kB); a larger one is a
#: miss, read no further than this.
MAX_CACHE_ENTRY_BYTES = 1 << 20


def _read_cache(
    path: Path, certificate_hash: str, version: str, key: bytes | None
) -> WalkingCertificate | None:
    """The cached verdict at ``path``, or ``None`` (a cache miss: certify again) when there is no key,
    the entry cannot be read or is larger than :data:`MAX_CACHE_ENTRY_BYTES` (not read further: said
    once on stderr), is not a JSON object with the fields of
    :meth:`WalkingCertificate.to_json_dict` and their types plus a valid ``"hmac"`` (:func:`entry_mac`),
    was computed for other parameters or another code version, or its verdict contradicts its summary."""
    if key is None:
        return None
    try:
        data = json.loads(read_text(path, MAX_CACHE_ENTRY_BYTES))
    except InputTooLargeError as error:  # read no further than the cap
        _say_once(f"certificate cache entry not read: {error.reason} (MAX_CACHE_ENTRY_BYTES)")
        return None
    except InputFileError:  # unreadable, not UTF-8
        return None
    except (ValueError, RecursionError):  # not JSON, nested too deep
        return None
    if not isinstance(data, dict):
        return None
    mac = data.pop("hmac", None)
    if not (isinstance(mac, str) and hmac.compare_digest(mac, entry_mac(key, data))):
        return None  # edited, forged or written with another key: never trusted
    if data.get("certificate_hash") != certificate_hash or data.get("version") != version:
        return None  # never reuse a verdict for other parameters or another constraint builder
    robot, holds, summary = data.get("robot"), data.get("holds"), data.get("summary")
    if not (isinstance(robot, str) and isinstance(holds, bool) and isinstance(summary, str)):
        return None
    if holds != _summary_holds(summary):
        return None  # the verdict contradicts its own summary
    return WalkingCertificate(robot, certificate_hash, holds, summary, version, True)


def _summary_holds(summary: str) -> bool:
    """The verdict a summary states: the nominal line, the robust one when present, the turning one
    for a certificate of turning."""
    if TURNING_LINE in summary:
        return TURNING_HOLDS_LINE in summary
    return HOLDS_LINE in summary and (ROBUST_LINE not in summary or ROBUST_HOLDS_LINE in summary)


def _write_cache(
    path: Path, verdict: WalkingCertificate, key: bytes, progress: Callable[[str], None] | None
) -> None:
    """Store ``verdict`` with its HMAC (atomically); an unwritable cache only costs a re-certification,
    said through ``progress`` (else once on stderr) with the fix."""
    fields = verdict.to_json_dict()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, json.dumps({**fields, "hmac": entry_mac(key, fields)}, indent=2))
    except OSError as error:
        reason = error.strerror or str(error)
        say = progress or _say_once
        say(
            f"could not cache the certificate in {str(path)!r} (the next walk certifies again): {reason}; "
            f"make {str(path.parent)!r} writable, or {_OTHER_DIR}"
        )


def _cache_entry(cache_dir: Path | None, name: str, create: bool = True) -> tuple[Path | None, bytes | None]:
    """``(path, key)`` of the cache entry ``name`` (both None when the cache is off or its key is not
    trusted; ``create``: make the key when missing, see :func:`cache_key`)."""
    if cache_dir is None:
        return None, None
    key = cache_key(Path(cache_dir), create)
    return (None, None) if key is None else (Path(cache_dir) / name, key)


def _cached_verdict(
    path: Path | None,
    key: bytes | None,
    digest: str,
    version: str,
    progress: Callable[[str], None] | None,
    what: str,
) -> WalkingCertificate | None:
    """The trusted verdict at ``path`` (None: no entry, or a cache miss of :func:`_read_cache`)."""
    if path is None or not path.is_file():
        return None
    cached = _read_cache(path, digest, version, key)
    if cached is not None and progress:
        progress(f"{what} {digest[:12]} read from {path}")
    return cached


#: A progress bar for ``total`` units of work described by the string (e.g. the command's
#: :func:`~humanoid_srf.cli.common.progress_bar`): the gate counts the transitions it certifies on it.
Meter = Callable[[int, str], Progress]


@contextlib.contextmanager
def _metered(
    meter: Meter | None, total: int, what: str, progress: Callable[[str], None] | None
) -> Iterator[tuple[Callable[[], None] | None, Callable[[str], None] | None]]:
    """``(tick, messages)`` for certifying ``total`` transitions: a bar's count and notes (messages
    printed above it) when there is a meter, else no count and ``progress`` itself."""
    if meter is None:
        yield None, progress
        return
    with meter(total, what) as bar:
        yield bar.update, (None if progress is None else bar.note)


def walking_certificate(
    config: WalkingConfig,
    cache_dir: Path | None = None,
    progress: Callable[[str], None] | None = None,
    meter: Meter | None = None,
) -> WalkingCertificate:
    """Certify ``config`` with the exact method, or reuse the cached verdict.

    Certified: every transition of the walking cycle (both sides) and of a stop commanded at any phase
    (:func:`~humanoid_srf.schedule.stopping_phases`), since ``walk`` may be told to stop; when the
    configuration has a disturbance box D (its MPC is then tightened for it), robust SRF against D at
    every one of them too (the verdict holds only when both do).

    ``cache_dir=None`` disables the cache; so does a key (:func:`cache_key`) that cannot be created
    or is not trusted.  Entries are authenticated by their HMAC (module docstring).
    """
    digest = config.certificate_hash()
    version = code_fingerprint()
    path, key = _cache_entry(cache_dir, cache_entry_name(digest, version))
    cached = _cached_verdict(path, key, digest, version, progress, "certificate of")
    if cached is not None:
        return cached
    if progress:
        progress(f"certifying {config.robot.name} (certificate hash {digest[:12]}) with the exact method")
    box = None if config.disturbance.is_zero else config.disturbance
    total = len(cycle_phases(config.mpc)) + len(stopping_phases(config.mpc))
    with _metered(meter, total, "certificate", progress) as (tick, _):
        certificate = certify(config, method="exact", stopping=True, disturbance=box, tick=tick)
    holds = certificate.holds and certificate.robust_holds is not False
    verdict = WalkingCertificate(config.robot.name, digest, holds, summary_table(certificate), version)
    if path is not None and key is not None:
        _write_cache(path, verdict, key, progress)
    return verdict


def turning_digest(config: WalkingConfig, yaw_parameters: YawParameters) -> str:
    """The cache key of a certificate of turning: the parameters that decide a certificate
    (:meth:`~humanoid_srf.params.WalkingConfig.certificate_hash`) and the yaw schedule's Theta and limits."""
    fields = {"config": config.certificate_hash(), "yaw": dataclasses.asdict(yaw_parameters)}
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()


def cached_turning_certificate(
    config: WalkingConfig,
    yaw_parameters: YawParameters,
    cache_dir: Path | None,
    progress: Callable[[str], None] | None = None,
) -> WalkingCertificate | None:
    """The cached certificate of turning for ``config`` and ``yaw_parameters`` (None: not computed,
    or not trusted: see :func:`_read_cache`)."""
    digest, version = turning_digest(config, yaw_parameters), code_fingerprint()
    path, key = _cache_entry(cache_dir, cache_entry_name(digest, version, "turning-"), create=False)
    return _cached_verdict(path, key, digest, version, progress, "certificate of turning")


def certified_turning(
    config: WalkingConfig,
    settings: WalkSettings,
    cache_dir: Path | None,
    progress: Callable[[str], None] | None = None,
    uncertified: bool = False,
    workers: Engine = 1,
    meter: Meter | None = None,
) -> tuple[float, ...] | None:
    """Theta when the walk turns and its certificate of turning holds (what ``walk``'s
    ``turning_certified`` takes): read from the cache, or computed there on first use
    (:func:`turning_walk_certificate`, on ``workers``).  None when it walks straight, or, with
    ``uncertified``, when it turns without a cached certificate (said through ``progress``; the summary
    then says the turned steps are not covered).  Raises :class:`CertificateRefusedError` when the
    certificate does not hold."""
    if not settings.turns():
        return None
    yaw_parameters = settings.yaw_parameters(config)
    if uncertified and cached_turning_certificate(config, yaw_parameters, cache_dir, progress) is None:
        if progress:
            progress("--uncertified-turning: walking with turned steps the certificate does not cover")
        return None
    verdict = turning_walk_certificate(config, yaw_parameters, cache_dir, progress, workers, meter)
    if not verdict.holds:
        raise CertificateRefusedError(verdict)
    return yaw_parameters.levels


def turning_walk_certificate(
    config: WalkingConfig,
    yaw_parameters: YawParameters,
    cache_dir: Path | None = None,
    progress: Callable[[str], None] | None = None,
    workers: Engine = 1,
    meter: Meter | None = None,
) -> WalkingCertificate:
    """Certify turning (every transition of Theta, walking and stopping,
    :func:`~humanoid_srf.feasibility.turning.certify_turning`, on ``workers``; robust SRF too for the
    configuration's box D when it has one), or reuse the cached verdict (same cache, key
    :func:`turning_digest`)."""
    digest, version = turning_digest(config, yaw_parameters), code_fingerprint()
    path, key = _cache_entry(cache_dir, cache_entry_name(digest, version, "turning-"))
    cached = _cached_verdict(path, key, digest, version, progress, "certificate of turning")
    if cached is not None:
        return cached
    if progress:
        progress(
            f"certifying turning for {config.robot.name}, Theta = {list(yaw_parameters.levels)} rad per step "
            f"({len(turning_schedule(config, yaw_parameters))} transitions of the cycle and of a stop; "
            "cached once computed)"
        )
    box = None if config.disturbance.is_zero else config.disturbance
    total = len(turning_schedule(config, yaw_parameters))
    with _metered(meter, total, "turning", progress) as (tick, say):
        certificate = certify_turning(
            config, yaw_parameters, progress=say, workers=workers, disturbance=box, tick=tick
        )
    return store_turning_certificate(config, yaw_parameters, certificate, cache_dir, progress)


def store_turning_certificate(
    config: WalkingConfig,
    yaw_parameters: YawParameters,
    certificate: TurningCertificate,
    cache_dir: Path | None,
    progress: Callable[[str], None] | None = None,
) -> WalkingCertificate:
    """The verdict of a computed certificate of turning, written to the cache (key
    :func:`turning_digest`) for the walks that follow."""
    digest, version = turning_digest(config, yaw_parameters), code_fingerprint()
    verdict = WalkingCertificate(config.robot.name, digest, certificate.holds, certificate.table(), version)
    if progress:
        state = "holds" if verdict.holds else "DOES NOT HOLD"
        progress(f"certificate of turning: {state}, {certificate.seconds:.1f} s")
    path, key = _cache_entry(cache_dir, cache_entry_name(digest, version, "turning-"))
    if path is not None and key is not None:
        _write_cache(path, verdict, key, progress)
    return verdict


def require_certificate(
    config: WalkingConfig,
    cache_dir: Path | None = None,
    progress: Callable[[str], None] | None = None,
    meter: Meter | None = None,
) -> WalkingCertificate:
    """:func:`walking_certificate`, raising :class:`CertificateRefusedError` unless it holds."""
    verdict = walking_certificate(config, cache_dir, progress, meter)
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
    workers: Engine = 1,
) -> tuple[WalkSummary, WalkingCertificate]:
    """Certify, then walk.  Raises :class:`~humanoid_srf.params.ConfigError` (before any work) when the
    configuration is not its robot's (:func:`~humanoid_srf.params.spec.check_walkable`), and
    :class:`CertificateRefusedError` (before any physics) when (6) fails; a walk commanded to turn (a
    yaw rate anywhere in its timeline) also needs the certificate of turning for its Theta, read from
    the cache or computed on ``workers`` (:func:`certified_turning`)."""
    check_walkable(config)
    settings.validate(config)
    verdict = require_certificate(config, cache_dir, progress)
    theta = certified_turning(config, settings, cache_dir, progress, workers=workers)
    summary = walk(
        config, settings, sink=sink, progress=progress, certificate=verdict, turning_certified=theta
    )
    return summary, verdict
