"""The executor (humanoid_srf.executor): every case once, the same results with 1 and 2 workers and on
a local Ray, results streamed as they finish, a failing case reported (not raised), the sweep on top of
it, and the ``--ray`` flag's errors."""

from __future__ import annotations

import os
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from humanoid_srf.cli import main
from humanoid_srf.executor import CaseFailure, EngineError, RayEngine, connect_ray, run_cases

RAY_MISSING = 'ray is not installed (pip install -e ".[cluster]"): the Ray engine is not tested'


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


@dataclass(frozen=True)
class Slow:
    """A case that writes its worker's pid into ``folder``, then sleeps ``sleep`` seconds."""

    case_id: str
    folder: str
    sleep: float


def pid_then_sleep(case: Slow) -> int:
    Path(case.folder, f"{case.case_id}.pid").write_text(str(os.getpid()))
    time.sleep(case.sleep)
    return os.getpid()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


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


def test_closing_the_stream_early_stops_the_running_workers(tmp_path):
    """An interrupt (or a ``break``) while a case runs in a worker: the worker is terminated, not
    waited for (SIGTERM to ``pushes --workers 2`` took 34-41 s to act); the timeouts are hang guards."""
    cases = [Slow("fast", str(tmp_path), 0.0), Slow("slow", str(tmp_path), 600.0)]
    stream = run_cases(pid_then_sleep, cases, workers=2)
    case, _ = next(stream)
    assert case.case_id == "fast"
    deadline = time.monotonic() + 60
    while not (tmp_path / "slow.pid").exists():
        assert time.monotonic() < deadline, "the slow case never started"
        time.sleep(0.05)
    closer = threading.Thread(target=stream.close, daemon=True)
    closer.start()
    closer.join(60)
    assert not closer.is_alive(), "closing waited for the running case"
    pid = int((tmp_path / "slow.pid").read_text())
    while _alive(pid):
        assert time.monotonic() < deadline + 60, f"worker {pid} still runs"
        time.sleep(0.05)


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


# ------------------------------------------------------------------------------------------------ Ray


def dies_or_seeded(case: Case) -> tuple[int, float]:
    """``seeded``, but a negative seed kills the worker (a crash in a C extension looks the same)."""
    if case.seed < 0:
        os._exit(3)
    return seeded(case)


def test_without_ray_the_engine_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # ``import ray`` raises ImportError
    with pytest.raises(EngineError, match=r'ray is not installed: pip install -e "\.\[cluster\]"'):
        list(run_cases(seeded, CASES, workers=RayEngine("auto")))
    assert main(["sweep", "--ray", "auto", "--horizon", "8", "--steps", "1"]) == 2
    assert main(["campaign", "--cases", "1", "--ray", "auto"]) == 2


def test_no_cluster_for_auto_is_one_clear_line(monkeypatch, tmp_path, capsys):
    ray = pytest.importorskip("ray", reason=RAY_MISSING)
    if ray.is_initialized():
        pytest.skip("this process is attached to a Ray already")
    monkeypatch.setenv("RAY_TMPDIR", str(tmp_path))  # where ``auto`` looks for a cluster: none there
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    with pytest.raises(EngineError, match=r"no Ray cluster at 'auto'.*ray start --head"):
        connect_ray(RayEngine("auto"))
    assert main(["pushes", "--ray", "auto", "--directions", "1", "--phases", "1"]) == 2
    err = capsys.readouterr().err
    assert "--ray" in err and "ray start --head" in err and "Traceback" not in err


def test_workers_and_ray_are_exclusive(capsys):
    with pytest.raises(SystemExit) as exited:
        main(["campaign", "--cases", "1", "--workers", "2", "--ray", "auto"])
    assert exited.value.code == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_a_local_ray_gives_the_serial_results_and_reports_failures(monkeypatch):
    """The executor's own local Ray (started and shut down by the run): the same values as in this
    process, every case once, a raising case and a dead worker as failures, the others unharmed."""
    ray = pytest.importorskip("ray", reason=RAY_MISSING)
    if ray.is_initialized():
        pytest.skip("this process is attached to a Ray already")
    # The workers import this module by name (the function is pickled by reference): put it on the
    # path they inherit from the local Ray this run starts.
    here = os.path.dirname(__file__)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [here, os.environ.get("PYTHONPATH")])))
    cases = [*CASES, Case("bad", 2, fail=True), Case("dies", -1)]
    seen = []
    pairs = list(
        run_cases(dies_or_seeded, cases, RayEngine(num_cpus=2), progress=lambda *a: seen.append(a[:2]))
    )
    assert not ray.is_initialized()  # the run's own Ray is shut down
    results = {case.case_id: result for case, result in pairs}
    assert sorted(results) == sorted(c.case_id for c in cases)
    assert [done for done, _ in seen] == list(range(1, len(cases) + 1))
    serial = _values(run_cases(seeded, CASES, workers=1))
    assert {c.case_id: results[c.case_id][1] for c in CASES} == serial
    assert os.getpid() not in {results[c.case_id][0] for c in CASES}
    assert isinstance(results["bad"], CaseFailure)
    assert results["bad"].error == "ValueError: case bad was told to fail"
    assert "seeded" in results["bad"].traceback
    assert isinstance(results["dies"], CaseFailure) and results["dies"].case_id == "dies"
