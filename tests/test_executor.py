"""The executor (humanoid_srf.executor): every case once, the same results with 1 and 2 workers,
results streamed as they finish, a failing case reported (not raised), and the sweep on top of it."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass

import numpy as np
import pytest

from humanoid_srf.executor import CaseFailure, run_cases


@dataclass(frozen=True)
class Case:
    case_id: str
    seed: int
    sleep: float = 0.0
    fail: bool = False


def seeded(case: Case) -> tuple[int, float]:
    """A pure function of the case: its own RNG, seeded by the case."""
    time.sleep(case.sleep)
    if case.fail:
        raise ValueError(f"case {case.case_id} was told to fail")
    return os.getpid(), float(np.random.default_rng(case.seed).normal(size=100).sum())


def dies(case: Case) -> int:
    if case.fail:
        os._exit(3)  # a worker that dies (a segfault in a C extension looks the same to the pool)
    return case.seed


CASES = [Case(f"c{i}", seed=1000 + i) for i in range(6)]


def _values(pairs) -> dict[str, float]:
    return {case.case_id: result[1] for case, result in pairs}


def test_every_case_once_and_the_same_results_with_1_and_2_workers():
    serial = list(run_cases(seeded, CASES, workers=1))
    pooled = list(run_cases(seeded, CASES, workers=2))
    for pairs in (serial, pooled):
        assert sorted(case.case_id for case, _ in pairs) == sorted(c.case_id for c in CASES)
    assert _values(serial) == _values(pooled)
    assert {pid for _, (pid, _) in serial} == {os.getpid()}  # workers=1: in this process, no pool
    assert os.getpid() not in {pid for _, (pid, _) in pooled}


def test_results_stream_as_they_finish_and_progress_counts():
    cases = [Case("slow", 1, sleep=1.5), Case("fast", 2)]
    seen = []
    order = [
        case.case_id
        for case, _ in run_cases(seeded, cases, workers=2, progress=lambda *a: seen.append(a[:3]))
    ]
    assert order == ["fast", "slow"]
    assert [(done, total) for done, total, _ in seen] == [(1, 2), (2, 2)]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failing_case_is_reported_not_raised(workers):
    cases = [Case("ok", 1), Case("bad", 2, fail=True), Case("ok2", 3)]
    results = dict((case.case_id, result) for case, result in run_cases(seeded, cases, workers=workers))
    assert set(results) == {"ok", "bad", "ok2"}
    failure = results["bad"]
    assert isinstance(failure, CaseFailure) and failure.case_id == "bad"
    assert failure.error == "ValueError: case bad was told to fail"
    assert "seeded" in failure.traceback  # the traceback from where it ran
    assert not isinstance(results["ok"], CaseFailure) and not isinstance(results["ok2"], CaseFailure)


def test_a_dead_worker_is_a_failure_and_the_run_ends():
    cases = [Case("dies", 0, fail=True), Case("a", 1), Case("b", 2)]
    results = dict((case.case_id, result) for case, result in run_cases(dies, cases, workers=2))
    assert set(results) == {"dies", "a", "b"}
    assert isinstance(results["dies"], CaseFailure)
    assert "BrokenProcessPool" in results["dies"].error


def test_bad_arguments_are_refused_before_running():
    with pytest.raises(ValueError, match="duplicate case_id"):
        list(run_cases(seeded, [Case("x", 1), Case("x", 2)]))
    with pytest.raises(ValueError, match="workers"):
        list(run_cases(seeded, CASES, workers=0))
    with pytest.raises(TypeError, match="case_id"):
        list(run_cases(seeded, [object()]))


def test_sweep_gives_the_same_rows_with_1_and_2_workers():
    """The sweep runs on the executor: same rows, in grid order, whatever the number of workers."""
    from humanoid_srf.feasibility.sweep import rows_to_json, sweep
    from humanoid_srf.params import hrp2

    grid = dict(horizons=[8], steps=[1, 2], step_durations=[0.8], samplings=[0.1])
    rows = [sweep(hrp2(), **grid, workers=w) for w in (1, 2)]
    same = [[{**row, "seconds": 0.0} for row in rows_to_json(rs)] for rs in rows]  # NaN as None
    assert same[0] == same[1]
    assert [(r.horizon, r.steps) for r in rows[0]] == [(8, 1), (8, 2)]
    assert [r.status for r in rows[0]] == ["fails", "invalid"]
