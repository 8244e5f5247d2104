"""Signals and hangs of the many-case commands: SIGTERM is reported as SIGTERM (143) whichever code
re-raised it, an interrupted campaign stops its workers at once and keeps what finished, a signal while
the models load still gives the walk's summary, and ``--ray`` at an address where nothing answers is
one line and exit 2 (a timeout in the code; the tests' timeouts are hang guards only)."""

from __future__ import annotations

import os
import signal
import time
from types import SimpleNamespace

import pytest

from humanoid_srf.cli import main

#: Seconds a child process may take to end once signalled before the test calls it a hang.
HANG_GUARD = 120


def _interrupted_walk(*args, **kwargs) -> SimpleNamespace:
    """A walk that receives SIGTERM mid-way and stops, as :func:`humanoid_srf.walking.loop.walk`
    does: it catches the interrupt and returns a summary marked interrupted."""
    try:
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(HANG_GUARD)  # the handler raises here
    except KeyboardInterrupt:
        return SimpleNamespace(interrupted=True, fell=False)
    raise AssertionError("SIGTERM did not interrupt the walk")


@pytest.mark.parametrize(
    "args",
    [
        ["pushes", "--directions", "1", "--phases", "1", "--workers", "1"],
        ["campaign", "--cases", "1", "--duration", "1", "--workers", "1"],
    ],
    ids=["pushes", "campaign"],
)
def test_sigterm_in_a_serial_case_exits_143(args, tmp_path, talos_cache, monkeypatch, capsys) -> None:
    """The walk turns the signal into its summary's ``interrupted``, the case re-raises a bare
    ``KeyboardInterrupt``: still 143 and "terminated", not SIGINT's 130."""
    monkeypatch.setattr("humanoid_srf.walking.loop.walk", _interrupted_walk)
    code = main([*args, "--out", str(tmp_path / "out"), "--cache-dir", str(talos_cache)])
    err = capsys.readouterr().err
    assert code == 143, err
    assert err.strip().splitlines()[-1] == "humanoid-srf: terminated"
