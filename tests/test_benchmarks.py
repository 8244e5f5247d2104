"""Every script of ``benchmarks/`` runs on a tiny case and exits 0: a benchmark nobody runs rots.

The figures themselves are not checked (they are timings, on a shared machine); each script must run
through, end to end, on the code as it is.  The runs are marked ``benchmarks`` (about 2 min in all:
excluded from the default suite, run by CI with ``python3 -m pytest -m benchmarks``); a script added to
``benchmarks/`` without a case here fails :func:`test_every_benchmark_has_a_smoke_case`, which the
default suite runs.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BENCHMARKS = ROOT / "benchmarks"

#: The tiny case of each script: its arguments.
CASES: dict[str, tuple[str, ...]] = {
    "bench_coupled.py": ("--config", "tests/data/talos_rotated.toml", "--phases", "0"),
    "bench_double_description.py": ("--timeout", "5", "--horizons", "4"),
    "bench_loop.py": ("--repeat", "1", "--duration", "0.5"),
    "bench_executor.py": ("--repeat", "1", "--cases", "1", "--duration", "0.5", "--trivial", "4"),
    "bench_mpc.py": ("--duration", "2", "--repeats", "1", "--walk-duration", "0.5"),
    "bench_random_vertices.py": ("--lps", "1e3", "--seed", "0"),
    "bench_recording.py": ("--duration", "0.5", "--bodies", "4", "--vertices", "50"),
    "bench_turning.py": ("--duration", "1", "--repeats", "1"),
    "bench_verifier.py": ("--preset", "hrp2", "--repeat", "1", "--random-lps", "200"),
    "bench_walk.py": ("--repeat", "1", "--duration", "0.5"),
    "fuzz_config.py": ("--files", "2", "--seed", "0", "--walks", "1", "--timeout", "120"),
    "fuzz_inputs.py": ("--files", "4", "--seed", "0", "--timeout", "120"),
    "outward_yaw.py": ("sample", "0"),
    "paired_loop_settings.py": ("--cases", "1", "--duration", "0.5", "--a", "project_every_sample=true"),
}


def test_every_benchmark_has_a_smoke_case() -> None:
    assert sorted(p.name for p in BENCHMARKS.glob("*.py")) == sorted(CASES)


@pytest.mark.benchmarks
@pytest.mark.parametrize("script", sorted(CASES))
def test_the_benchmark_runs_on_a_tiny_case(script: str, tmp_path: Path) -> None:
    arguments = CASES[script]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "XDG_CACHE_HOME": str(tmp_path / "cache")}
    result = subprocess.run(
        [sys.executable, str(BENCHMARKS / script), *arguments],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, f"{script} exited {result.returncode}:\n{result.stdout}\n{result.stderr}"
    assert result.stdout.strip(), f"{script} printed nothing"
    assert "Traceback" not in result.stderr
