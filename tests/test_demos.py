"""The demos a newcomer runs (``demos/*.py``) run: each walks briefly, exits 0 and writes its ``.rrd``.

Each demo runs as a subprocess, as a newcomer would start it, shortened with ``--duration``; the three
share one certificate cache (``--cache-dir``), so the certificate of ``talos`` is computed once.
"""

from __future__ import annotations

import importlib
import subprocess
import sys
from pathlib import Path

import pytest

DEMOS_DIR = Path(__file__).resolve().parents[1] / "demos"
DEMOS = ("short_walk", "start_walk_stop", "lateral_walk", "g1_walk")
#: Walking time of each run [s] (the demos' own are 8 to 12 s); start_walk_stop still stops within it.
DURATION = 1.5
TIMEOUT = 300.0


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One certificate cache for all the demos of this module."""
    return tmp_path_factory.mktemp("certificates")


def test_the_demo_scripts_are_the_ones_tested() -> None:
    """A new demo in ``demos/`` must be added to :data:`DEMOS`."""
    assert sorted(p.stem for p in DEMOS_DIR.glob("[!_]*.py")) == sorted(DEMOS)


@pytest.mark.parametrize("demo", DEMOS)
def test_demo_walks_and_writes_its_recording(demo: str, cache_dir: Path, tmp_path: Path) -> None:
    """``python demos/<demo>.py --duration 1.5 --out X.rrd --cache-dir D`` exits 0 and writes X.rrd."""
    out = tmp_path / f"{demo}.rrd"
    command = [
        sys.executable,
        str(DEMOS_DIR / f"{demo}.py"),
        "--duration",
        str(DURATION),
        "--out",
        str(out),
        "--cache-dir",
        str(cache_dir),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT, check=False)
    assert result.returncode == 0, f"{demo} exited {result.returncode}:\n{result.stdout}\n{result.stderr}"
    assert out.is_file() and out.stat().st_size > 0
    assert f"wrote {out}" in result.stdout
    assert list(cache_dir.glob("*.json")), "the certificate verdict was not cached for the next demo"


def test_a_shortened_start_walk_stop_is_still_told_to_stop(monkeypatch: pytest.MonkeyPatch) -> None:
    """12 s with a stop at 7 s by default; ``--duration S`` moves the stop to ``7 S / 12``."""
    monkeypatch.syspath_prepend(str(DEMOS_DIR))
    demo = importlib.import_module("start_walk_stop")
    default = demo.settings(demo.DURATION)
    assert (default.duration, default.stop_at, default.speed) == (12.0, 7.0, 0.3)
    short = demo.settings(DURATION)
    assert short.stop_at is not None and 0.0 < short.stop_at < DURATION
