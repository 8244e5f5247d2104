"""The campaign on every engine of the executor: the same 20 cases through 1 and 2 local
workers and through a local Ray give the same summary; a campaign interrupted by SIGINT keeps every
finished case (whole JSON lines) and ``--resume`` runs only the missing ones, to the same summary."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

import humanoid_srf
from humanoid_srf.campaigns import montecarlo as mc
from humanoid_srf.cli import main

#: 20 cases of 1 s with a push each (short walks: the engines are under test, not the walking).
CASES = 20
ARGS = ["--cases", str(CASES), "--duration", "1", "--seed", "5", "--pushes"]
#: Floating figures of a summary compared to this (the walk repeats to ~1e-9 m between processes).
ABS = 1e-6
#: The repository root: the subprocess imports this checkout's package.
ROOT = Path(humanoid_srf.__file__).resolve().parents[1]


def _summary(out: Path) -> dict[str, Any]:
    return json.loads((out / mc.SUMMARY).read_text())


def _same(a: Any, b: Any, out_a: Path, out_b: Path, where: str = "summary") -> None:
    """``a`` == ``b`` but floats to :data:`ABS` and the output directory in the replay commands."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for key in a:
            _same(a[key], b[key], out_a, out_b, f"{where}.{key}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, out_a, out_b, f"{where}[{i}]")
    elif isinstance(a, float) and not isinstance(b, bool):
        assert a == pytest.approx(b, abs=ABS), where
    elif isinstance(a, str):
        assert a.replace(str(out_a), "OUT") == b.replace(str(out_b), "OUT"), where
    else:
        assert a == b, where


@pytest.fixture(scope="module")
def pooled(tmp_path_factory, certificate_cache):
    """The 20 cases through 1 and 2 local workers (one certificate, cached for the other tests)."""
    root = tmp_path_factory.mktemp("engines")
    cache = ["--cache-dir", str(certificate_cache)]
    for workers in (1, 2):
        out = root / f"w{workers}"
        assert main(["campaign", *ARGS, "--workers", str(workers), "--out", str(out), *cache]) == 0
    return root, cache


def test_one_and_two_workers_and_ray_give_the_same_summary(pooled):
    root, cache = pooled
    _same(_summary(root / "w1"), _summary(root / "w2"), (root / "w1").resolve(), (root / "w2").resolve())
    ray = pytest.importorskip("ray", reason='ray is not installed (pip install -e ".[cluster]")')
    from humanoid_srf.executor import RayEngine, connect_ray

    assert connect_ray(RayEngine(num_cpus=2))  # a local Ray started by the test; --ray auto uses it
    try:
        assert main(["campaign", *ARGS, "--ray", "auto", "--out", str(root / "ray"), *cache]) == 0
    finally:
        ray.shutdown()
    _same(_summary(root / "w1"), _summary(root / "ray"), (root / "w1").resolve(), (root / "ray").resolve())
    assert _summary(root / "ray")["cases"] == CASES


def _default_signals() -> None:
    """In the child: SIGINT as a terminal gives it (a test run in the background of a non-interactive
    shell inherits SIGINT ignored, which the CLI respects)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _lines(path: Path) -> int:
    return path.read_bytes().count(b"\n") if path.exists() else 0


def test_sigint_keeps_every_finished_case_and_resume_runs_only_the_rest(pooled, tmp_path, capsys):
    root, cache = pooled
    out = tmp_path / "interrupted"
    rows = out / mc.ROWS
    command = [sys.executable, "-m", "humanoid_srf.cli", "campaign", *ARGS, "--workers", "2"]
    env = os.environ | {
        "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
    }
    with open(tmp_path / "stderr.txt", "w") as stderr:
        process = subprocess.Popen(
            [*command, "--out", str(out), *cache],
            stdout=subprocess.DEVNULL,
            stderr=stderr,
            env=env,
            preexec_fn=_default_signals,
        )
        deadline = time.monotonic() + 240
        while _lines(rows) < 3 and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        process.send_signal(signal.SIGINT)
        code = process.wait(timeout=120)
    assert code == 130, (tmp_path / "stderr.txt").read_text()
    text = rows.read_text()
    assert text.endswith("\n")  # no half line
    kept = [json.loads(line) for line in text.splitlines()]
    ids = [row["case_id"] for row in kept]
    assert 3 <= len(ids) < CASES and len(set(ids)) == len(ids)
    assert not any(row["error"] for row in kept)  # an interrupted case is not a result

    capsys.readouterr()
    assert main(["campaign", *ARGS, "--workers", "2", "--out", str(out), "--resume", *cache]) == 0
    assert f"{CASES - len(ids)} to run" in capsys.readouterr().err
    after = rows.read_text()
    assert after.startswith(text)  # the finished rows untouched
    final = [json.loads(line)["case_id"] for line in after.splitlines()]
    assert sorted(final) == [mc.case_id(i) for i in range(CASES)]  # none lost, none run twice
    _same(_summary(root / "w2"), _summary(out), (root / "w2").resolve(), out.resolve())
