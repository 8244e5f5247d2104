"""Run many independent cases, serially, in a process pool or on a Ray cluster, and stream their
results as they finish.

The one executor of the many-case commands (``campaign``, ``sweep``, ``pushes``).  Its contract:

* a **case** is a plain, picklable description (a frozen dataclass) with a stable ``case_id`` (str),
  unique within a run; everything the computation needs is in it (seeds included), so that
* a case's result does not depend on the number of workers nor on the order cases finish in: the
  function must be a pure function of its case (no shared RNG, no state carried between cases
  other than caches that do not change results);
* results are **yielded as they finish** (``(case, result)`` pairs, completion order); a caller that
  needs the input order sorts by ``case_id`` or by position;
* an exception raised by one case becomes that case's result, a :class:`CaseFailure` carrying the
  message and the traceback: the run goes on with the other cases.

``workers=1`` runs in this process, serially, without a pool (what tests and debuggers want).
``workers > 1`` uses :class:`concurrent.futures.ProcessPoolExecutor` with the ``forkserver`` start
method where the platform has it (else ``spawn``): a worker never inherits the parent's threads,
open MuJoCo/Pinocchio/HiGHS handles or half-initialised state, as a ``fork`` would.  Each worker is a
fresh interpreter that imports the function's module on its first case and keeps it (and any
module-level cache of that module, e.g. loaded models) for the cases that follow.

A :class:`RayEngine` in place of the number of workers runs each case as a Ray task (``ray`` is the
optional extra ``cluster``: ``pip install -e ".[cluster]"``; it is imported only then).  The function
and the cases travel by pickle: a module-level function is pickled *by reference*, so every node of
the cluster must have the same package installed (the workers of a local Ray started by
:func:`ray.init` inherit this process's environment, ``PYTHONPATH`` included).  Results are gathered
with :func:`ray.wait` as they finish; closing the iterator early cancels the tasks not finished
(``ray.cancel(force=True)``).  Ray's own connection is process-wide: :func:`connect_ray` attaches this
process to a cluster (kept for the next runs), and when it already is attached (a test that started a
local Ray) that connection is used whatever the engine's address.  A local Ray started by
:func:`run_cases` itself (``RayEngine(address=None)``) is shut down when the run ends.

This module is generic: it imports nothing of :mod:`humanoid_srf`.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import signal
import socket
import sys
import tempfile
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from types import ModuleType
from typing import Any, Protocol, TypeVar

#: Start method of the worker processes (``fork`` is never used: see the module docstring).
START_METHOD = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"


class Case(Protocol):
    """What the executor reads of a case: its stable id."""

    @property
    def case_id(self) -> str: ...


C = TypeVar("C", bound=Case)
R = TypeVar("R")


@dataclass(frozen=True)
class CaseFailure:
    """The result of a case whose function raised (or whose worker died).

    Attributes:
        case_id: the case.
        error: ``"ExceptionType: message"``.
        traceback: the formatted traceback, from the process that ran the case ("" when unknown).
    """

    case_id: str
    error: str
    traceback: str = ""

    def __str__(self) -> str:
        return f"case {self.case_id} failed: {self.error}"


@dataclass(frozen=True)
class RayEngine:
    """Run the cases as Ray tasks (one CPU each).

    Attributes:
        address: ``"auto"`` (the cluster started on this machine by ``ray start``), ``"HOST:PORT"``
            (its head), or ``None``: start a local Ray in this process for the run (tests, benchmarks).
        num_cpus: CPUs of that local Ray (``None``: all); ignored with an address.
    """

    address: str | None = None
    num_cpus: int | None = None

    def __str__(self) -> str:
        return f"Ray at {self.address}" if self.address else "a local Ray"


#: What runs the cases: a number of local worker processes, or a Ray cluster.
Engine = int | RayEngine

#: Niceness of the workers of a local Ray started here (Ray's default is 15: see :func:`connect_ray`);
#: on a cluster, ``RAY_worker_niceness=0 ray start ...`` sets it (``docs/campaigns.md``).
WORKER_NICENESS = 0

#: The extra that installs Ray, named in :class:`EngineError` messages.
RAY_EXTRA = 'pip install -e ".[cluster]"'


class EngineError(RuntimeError):
    """Ray is not installed, the address is malformed, or no cluster answers there (raised before any
    case runs)."""


#: Seconds a Ray head has to accept a TCP connection (:func:`connect_ray`): nothing listening is
#: refused at once, an unreachable host after this.
RAY_PROBE_TIMEOUT_S = 5.0
#: Seconds ``ray.init`` has to attach to a head that accepted the connection.
RAY_CONNECT_TIMEOUT_S = 30.0
#: What the no-cluster errors suggest.
_START_HINT = "start one with `ray start --head`, or give the head's HOST:PORT"


#: ``progress(done, total, case, outcome)``, called in the parent after each finished case.
Progress = Callable[[int, int, Any, Any], None]


def _failure(case_id: str, error: BaseException) -> CaseFailure:
    text = "".join(traceback.format_exception(type(error), error, error.__traceback__))
    return CaseFailure(case_id, f"{type(error).__name__}: {error}", text)


def _call(function: Callable[[C], R], case: C) -> R | CaseFailure:
    """Run one case where it is scheduled, turning an exception into a :class:`CaseFailure`."""
    try:
        return function(case)
    except Exception as error:
        return _failure(case.case_id, error)


def _check(cases: Iterable[C], workers: Engine) -> list[C]:
    if isinstance(workers, RayEngine):
        if workers.num_cpus is not None and workers.num_cpus < 1:
            raise ValueError(f"num_cpus must be >= 1, got {workers.num_cpus!r}")
    elif isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1 or a RayEngine, got {workers!r}")
    cases = list(cases)
    seen: set[str] = set()
    for case in cases:
        case_id = getattr(case, "case_id", None)
        if not isinstance(case_id, str):
            raise TypeError(f"a case needs a str case_id, got {case_id!r} on {case!r}")
        if case_id in seen:
            raise ValueError(f"duplicate case_id {case_id!r}: ids must be unique within a run")
        seen.add(case_id)
    return cases


def run_cases(
    function: Callable[[C], R],
    cases: Iterable[C],
    workers: Engine = 1,
    progress: Progress | None = None,
) -> Iterator[tuple[C, R | CaseFailure]]:
    """Run ``function`` on every case and yield ``(case, result)`` as each finishes.

    ``workers`` is a number of local processes or a :class:`RayEngine`.  ``function`` must be
    importable by name (a module-level function) when ``workers > 1`` or on Ray, and the cases and
    results picklable.  ``progress(done, total, case, result)`` is called in this process
    before each pair is yielded.  Every case is yielded exactly once, its result being a
    :class:`CaseFailure` when it raised.  Closing the iterator early (``break``, an interrupt)
    cancels the cases not started yet and stops the running ones (their worker processes are
    terminated; on Ray their tasks cancelled) without waiting for them.

    Raises:
        ValueError: ``workers < 1``, or two cases with the same ``case_id``.
        TypeError: a case without a str ``case_id``.
        EngineError: on Ray, ``ray`` is not installed or the cluster does not answer.
    """
    cases = _check(cases, workers)
    total = len(cases)
    if isinstance(workers, RayEngine):
        stream = _ray(function, cases, workers)
    elif workers == 1 or total <= 1:
        stream = _serial(function, cases)
    else:
        stream = _pool(function, cases, workers)
    for done, (case, outcome) in enumerate(stream, start=1):
        if progress is not None:
            progress(done, total, case, outcome)
        yield case, outcome


def _serial(function: Callable[[C], R], cases: list[C]) -> Iterator[tuple[C, R | CaseFailure]]:
    for case in cases:
        yield case, _call(function, case)


def _pool(function: Callable[[C], R], cases: list[C], workers: int) -> Iterator[tuple[C, R | CaseFailure]]:
    context = multiprocessing.get_context(START_METHOD)
    pool = ProcessPoolExecutor(max_workers=min(workers, len(cases)), mp_context=context)
    try:
        pending: dict[Future[Any], int] = {pool.submit(_call, function, c): i for i, c in enumerate(cases)}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in sorted(finished, key=pending.__getitem__):  # ties in input order
                case = cases[pending.pop(future)]
                error = future.exception()  # a worker that died, a result that does not pickle, ...
                yield case, _failure(case.case_id, error) if error is not None else future.result()
    finally:
        if pending:  # closed early (an interrupt, a break): the running cases are abandoned, not awaited
            _terminate_workers(pool)
        pool.shutdown(wait=True, cancel_futures=True)


def _terminate_workers(pool: ProcessPoolExecutor) -> None:
    """Terminate (SIGTERM) the worker processes of ``pool`` now: a case they run is not waited for
    (``ProcessPoolExecutor`` has ``terminate_workers`` from Python 3.14 only)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        with contextlib.suppress(Exception):  # already gone
            process.terminate()


# -------------------------------------------------------------------------------------------- Ray


def _import_ray() -> ModuleType:
    try:
        import ray
    except ImportError:
        raise EngineError(f"ray is not installed: {RAY_EXTRA}") from None
    return ray


def parse_ray_address(address: str) -> tuple[str, int] | None:
    """``None`` for ``"auto"`` (Ray's own lookup), else the ``(host, port)`` of ``"HOST:PORT"`` (an
    IPv6 host in brackets, ``"[::1]:6379"``).

    Raises:
        EngineError: anything else, naming what is wrong (no port, a port that is not a number or
            outside 1-65535, no host).
    """
    if address == "auto":
        return None
    expected = f"must be 'auto' or the head's HOST:PORT, got {address!r}"
    host, colon, port = address.rpartition(":")
    if not colon:
        raise EngineError(f"{expected} (no ':PORT')")
    if host.startswith("[") and host.endswith("]"):
        host = host[1:-1]
    if not host or any(c.isspace() or c in "/[]" for c in host):
        raise EngineError(f"{expected} (no host)" if not host else f"{expected} (a bad host {host!r})")
    if not (port.isascii() and port.isdigit()):
        raise EngineError(f"{expected} (the port {port!r} is not a number)")
    if not 1 <= int(port) <= 65535:
        raise EngineError(f"{expected} (the port {int(port)} is not in 1-65535)")
    return host, int(port)


def _resolve_auto(ray: ModuleType) -> tuple[str, int] | None:
    """Where ``auto`` points (``RAY_ADDRESS``, else the latest ``ray start`` on this machine), as Ray
    itself resolves it; None when this Ray has no such lookup (then only the connection timeout
    bounds the wait)."""
    try:
        lookup = ray._private.services.canonicalize_bootstrap_address
    except AttributeError:
        return None
    try:
        found = lookup("auto")
    except ConnectionError as error:
        raise EngineError(f"no Ray cluster at 'auto' ({error}); {_START_HINT}") from None
    except ValueError as error:  # RAY_ADDRESS holds something that is not an address
        raise EngineError(f"no Ray cluster at 'auto' (RAY_ADDRESS: {error}); {_START_HINT}") from None
    return None if found is None else parse_ray_address(found)


def _probe_head(address: str, head: tuple[str, int]) -> None:
    """Refuse, within :data:`RAY_PROBE_TIMEOUT_S`, a head that does not accept a TCP connection
    (nothing listening, an unreachable host): ``ray.init`` would retry for minutes."""
    try:
        with socket.create_connection(head, timeout=RAY_PROBE_TIMEOUT_S):
            return
    except OSError as error:
        reason = "timed out" if isinstance(error, TimeoutError) else (error.strerror or str(error))
    host, port = head
    where = f"[{host}]:{port}" if ":" in host else f"{host}:{port}"
    shown = address if where == address else f"{address} = {where}"
    raise EngineError(f"no Ray cluster at {shown!r} ({reason}); {_START_HINT}")


def _init_in_time(ray: ModuleType, address: str, options: dict[str, Any]) -> None:
    """``ray.init(address, **options)`` in a helper thread, waited for at most
    :data:`RAY_CONNECT_TIMEOUT_S` and in short slices, so that a signal acts at once (a thread blocked
    in Ray's C++ client would hold it back) and a head that accepts connections but never answers
    costs seconds, not Ray's minutes of retries."""
    outcome: dict[str, BaseException | None] = {}

    def attach() -> None:
        try:
            ray.init(address=address, **options)
            outcome["error"] = None
        except BaseException as error:  # handed to the main thread
            outcome["error"] = error

    worker = threading.Thread(target=attach, name="ray-connect", daemon=True)
    quiet = logging.getLogger("ray._private.worker")  # "SIGTERM handler is not set ..." in a thread
    level = quiet.level
    quiet.setLevel(logging.ERROR)
    try:
        with _stderr_held() as held:
            worker.start()
            deadline = time.monotonic() + RAY_CONNECT_TIMEOUT_S
            while worker.is_alive() and time.monotonic() < deadline:
                worker.join(0.1)
            held.release = "error" in outcome and outcome["error"] is None  # attached: what Ray said
    finally:
        quiet.setLevel(level)
    if "error" not in outcome:
        raise EngineError(
            f"no Ray cluster at {address!r} (it accepts connections but did not answer within "
            f"{RAY_CONNECT_TIMEOUT_S:g} s); {_START_HINT}"
        )
    error = outcome["error"]
    if isinstance(error, ConnectionError | RuntimeError | ValueError):
        raise EngineError(f"no Ray cluster at {address!r} ({_first_line(error)}); {_START_HINT}") from None
    if error is not None:
        raise error


@dataclass
class _Held:
    """What :func:`_stderr_held` does with the bytes it held: write them out (``release``) or drop."""

    release: bool = False


@contextlib.contextmanager
def _stderr_held() -> Iterator[_Held]:
    """Hold what is written to file descriptor 2 meanwhile (Ray's C++ client logs its retries there,
    a line every few seconds), then write it out if ``release`` was set, else drop it: a failed
    connection is one line, the caller's."""
    held = _Held()
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no usable stderr: nothing to hold
        yield held
        return
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield held
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            if held.release:
                sink.seek(0)
                _write_stderr(sink.read())


def _write_stderr(data: bytes) -> None:
    """``data`` to ``sys.stderr`` (its bytes, or decoded when it is a text stream without any)."""
    buffer = getattr(sys.stderr, "buffer", None)
    if buffer is not None:
        buffer.write(data)
    else:
        sys.stderr.write(data.decode(errors="replace"))
    sys.stderr.flush()


def _first_line(error: BaseException) -> str:
    text = str(error).strip()
    return text.splitlines()[0] if text else type(error).__name__


def connect_ray(engine: RayEngine) -> bool:
    """Attach this process to the engine's Ray (start a local one when ``address`` is None); returns
    whether this call did (False: it already was attached, that connection is kept).

    An address is checked first (:func:`parse_ray_address`), its head must accept a TCP connection
    within :data:`RAY_PROBE_TIMEOUT_S` and Ray attach within :data:`RAY_CONNECT_TIMEOUT_S`: no cluster
    there is an :class:`EngineError` in seconds, never Ray's minutes of retries.  The SIGTERM handler
    this process had is restored afterwards (``ray.init`` replaces it).

    Raises:
        EngineError: ``ray`` is not installed, the address is malformed, or no cluster answers there
            (``auto``: none started on this machine).
    """
    head = None if engine.address is None else parse_ray_address(engine.address)
    ray = _import_ray()
    if ray.is_initialized():
        return False
    handler = signal.getsignal(signal.SIGTERM)
    options: dict[str, Any] = {"log_to_driver": False}  # a case's failure comes back as a CaseFailure
    try:
        if engine.address is None:
            # Ray runs its workers at nice 15 by default (RayConfig ``worker_niceness``): on a machine
            # shared with other work that starves the cases, which are this run's main work.
            system = {"worker_niceness": WORKER_NICENESS}
            options |= {"num_cpus": engine.num_cpus, "include_dashboard": False, "_system_config": system}
            ray.init(**options)
            return True
        head = head or _resolve_auto(ray)
        if head is not None:
            _probe_head(engine.address, head)
        _init_in_time(ray, engine.address, options)
    finally:
        if handler is not None:
            signal.signal(signal.SIGTERM, handler)
    return True


def _ray(
    function: Callable[[C], R], cases: list[C], engine: RayEngine
) -> Iterator[tuple[C, R | CaseFailure]]:
    ray = _import_ray()
    started = connect_ray(engine) and engine.address is None  # a local Ray of this run only
    task = ray.remote(num_cpus=1, max_retries=0)(_call)  # a dead worker is a failure, as in the pool
    pending: dict[Any, int] = {task.remote(function, c): i for i, c in enumerate(cases)}
    try:
        while pending:
            # In slices: a signal then acts within one (Ray's wait holds it back while it blocks).
            finished, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
            for ref in finished:
                case = cases[pending.pop(ref)]
                try:
                    outcome = ray.get(ref)
                except Exception as error:  # a worker that died, a result that does not unpickle, ...
                    outcome = _failure(case.case_id, error)
                yield case, outcome
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()


__all__ = [
    "RAY_CONNECT_TIMEOUT_S",
    "RAY_EXTRA",
    "RAY_PROBE_TIMEOUT_S",
    "START_METHOD",
    "WORKER_NICENESS",
    "Case",
    "CaseFailure",
    "Engine",
    "EngineError",
    "Progress",
    "RayEngine",
    "connect_ray",
    "parse_ray_address",
    "run_cases",
]
