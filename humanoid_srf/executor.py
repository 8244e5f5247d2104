"""Run many independent cases, serially or in a process pool, and stream their results as they finish.

The one executor of the many-case commands (``sweep``, ``pushes``; issue 12 adds Ray behind the same
call).  Its contract:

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

This module is generic: it imports nothing of :mod:`humanoid_srf`.
"""

from __future__ import annotations

import multiprocessing
import traceback
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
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


def _check(cases: Iterable[C], workers: int) -> list[C]:
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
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
    workers: int = 1,
    progress: Progress | None = None,
) -> Iterator[tuple[C, R | CaseFailure]]:
    """Run ``function`` on every case and yield ``(case, result)`` as each finishes.

    ``function`` must be importable by name (a module-level function) when ``workers > 1``, and the
    cases and results picklable.  ``progress(done, total, case, result)`` is called in this process
    before each pair is yielded.  Every case is yielded exactly once, its result being a
    :class:`CaseFailure` when it raised.  Closing the iterator early (``break``, an interrupt)
    cancels the cases not started yet and waits for the running ones.

    Raises:
        ValueError: ``workers < 1``, or two cases with the same ``case_id``.
        TypeError: a case without a str ``case_id``.
    """
    cases = _check(cases, workers)
    total = len(cases)
    stream = _serial(function, cases) if workers == 1 or total <= 1 else _pool(function, cases, workers)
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
        pool.shutdown(wait=True, cancel_futures=True)


__all__ = ["START_METHOD", "Case", "CaseFailure", "Progress", "run_cases"]
