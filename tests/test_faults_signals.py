"""Signals and hangs of the many-case commands: SIGTERM is reported as SIGTERM (143) whichever code
re-raised it, an interrupted campaign stops its workers at once and keeps what finished, a signal while
the models load still gives the walk's summary, and ``--ray`` at an address where nothing answers is
one line and exit 2 (a timeout in the code; the tests' timeouts are hang guards only)."""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from humanoid_srf import atomic_io
from humanoid_srf.cli import main

REPO = Path(__file__).resolve().parent.parent
#: Seconds a child process may take to end once signalled before the test calls it a hang.
HANG_GUARD = 120
needs_ray = pytest.mark.skipif(
    importlib.util.find_spec("ray") is None, reason='ray is not installed (pip install -e ".[cluster]")'
)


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


def _environment() -> dict[str, str]:
    path = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    return os.environ | {"PYTHONPATH": path}


def _default_signals() -> None:
    """In the child: SIGINT and SIGTERM as a terminal gives them (see tests/test_faults.py)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _start(python_args: list[str], cwd: Path) -> subprocess.Popen[str]:
    """``python PYTHON_ARGS`` in ``cwd``, with this checkout on the path and the default signals."""
    return subprocess.Popen(
        [sys.executable, *python_args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=cwd,
        env=_environment(),
        preexec_fn=_default_signals,
    )


def _read_until(process: subprocess.Popen[str], text: str) -> list[str]:
    lines = []
    assert process.stderr is not None
    for line in process.stderr:
        lines.append(line)
        if text in line:
            return lines
    raise AssertionError("".join(lines))


#: A cheap push campaign: 3 directions, few walks per case (a coarse bisection, 0.5 s after the push).
_CHEAP_PUSHES = [
    "pushes",
    "--directions",
    "3",
    "--phases",
    "1",
    "--steady-cycles",
    "1",
    "--survive",
    "0.5",
    "--resolution",
    "64",
    "--max-impulse",
    "32",
]


def _check_interrupted_pushes(process: subprocess.Popen[str], out: Path) -> None:
    """SIGTERM once a case finished: exit 143 without waiting for the running cases, ``pushes.json``
    holding the finished cases with ``"interrupted": true`` and the others listed as not run, the
    table printed, no temporary file left."""
    _read_until(process, "[1/3]")
    process.send_signal(signal.SIGTERM)
    stdout, stderr = process.communicate(timeout=HANG_GUARD)
    assert process.returncode == 143, stderr
    assert stderr.strip().splitlines()[-1] == "humanoid-srf: terminated"
    assert "interrupted:" in stdout and "not run" in stdout  # the table of what finished
    data = json.loads((out / "pushes.json").read_text())
    assert data["interrupted"] is True
    assert 1 <= len(data["cases"]) < 3 and len(data["cases"]) + len(data["not_run"]) == 3
    assert all(case["max_impulse_Ns"] is not None for case in data["cases"])
    assert (out / "pushes.csv").is_file()
    assert not [p for p in out.parent.rglob("*") if atomic_io.PARTIAL_SUFFIX in p.name]


def test_an_interrupt_keeps_the_push_cases_that_finished(tmp_path, talos_cache, monkeypatch, capsys) -> None:
    """SIGTERM while the second of three cases runs: the first is kept (table, ``pushes.json`` with
    ``"interrupted": true``, the others listed as not run), exit 143.  In this process, with walks of
    no physics; the same with real walks on two workers and on Ray below (slow)."""
    from humanoid_srf.campaigns import pushes

    def run(case):
        if case.case_id.startswith("d0:"):
            return pushes.PushResult(
                case.case_id, case.direction_deg, case.phase, case.push_time_s, 20.0, 21.0, "x", 2
            )
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(HANG_GUARD)  # the handler raises here
        raise AssertionError("SIGTERM did not interrupt the case")

    monkeypatch.setattr(pushes, "survives", lambda case, impulse: (True, ""))  # the baseline walk
    monkeypatch.setattr(pushes, "run_push_case", run)
    out = tmp_path / "out"
    args = ["pushes", "--directions", "3", "--phases", "1", "--workers", "1", "--out", str(out)]
    assert main([*args, "--cache-dir", str(talos_cache)]) == 143
    captured = capsys.readouterr()
    assert captured.err.strip().splitlines()[-1] == "humanoid-srf: terminated"
    assert "interrupted: 2 case(s) not run, 1 finished and kept" in captured.out
    data = json.loads((out / "pushes.json").read_text())
    assert data["interrupted"] is True and [c["max_impulse_Ns"] for c in data["cases"]] == [20.0]
    assert [n["direction_deg"] for n in data["not_run"]] == [120.0, 240.0]
    assert (out / "pushes.csv").is_file()
    assert not [p for p in tmp_path.rglob("*") if atomic_io.PARTIAL_SUFFIX in p.name]


@pytest.mark.slow
def test_sigterm_with_two_workers_stops_them_and_keeps_the_finished_cases(tmp_path, talos_cache) -> None:
    """``pushes --workers 2`` with real walks (it took 34-41 s after SIGTERM and wrote nothing)."""
    out = tmp_path / "out"
    args = [*_CHEAP_PUSHES, "--workers", "2", "--out", str(out), "--cache-dir", str(talos_cache)]
    _check_interrupted_pushes(_start(["-m", "humanoid_srf.cli", *args], tmp_path), out)


@needs_ray
@pytest.mark.slow
def test_sigterm_on_ray_cancels_the_tasks_and_keeps_the_finished_cases(tmp_path, talos_cache) -> None:
    """The same on a local Ray of two CPUs (``--ray auto``): the running task is cancelled."""
    out = tmp_path / "out"
    args = [*_CHEAP_PUSHES, "--ray", "auto", "--out", str(out), "--cache-dir", str(talos_cache)]
    script = (
        "import sys\nfrom humanoid_srf.cli import main\nfrom humanoid_srf.executor import RayEngine, "
        f"connect_ray\nconnect_ray(RayEngine(num_cpus=2))\nsys.exit(main({args!r}))"
    )
    _check_interrupted_pushes(_start(["-c", script], tmp_path), out)


# ------------------------------------------------------------------------------- --ray, nothing there

#: The start of the one line of a malformed ``--ray``.
MALFORMED = "humanoid-srf: error: --ray: must be 'auto' or the head's HOST:PORT, got"


@needs_ray
@pytest.mark.parametrize(
    ("address", "reason"),
    [
        ("not-an-address", "no ':PORT'"),
        ("host:notaport", "the port 'notaport' is not a number"),
        (":6379", "no host"),
        ("127.0.0.1:99999", "the port 99999 is not in 1-65535"),
        ("ray://head:10001", "a bad host 'ray://head'"),
    ],
)
def test_a_malformed_ray_address_is_one_line(address, reason, tmp_path, capsys) -> None:
    out = tmp_path / "M"
    code = main(["campaign", "--ray", address, "--cases", "2", "--duration", "1", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert (
        err.strip()
        == f"humanoid-srf: error: --ray: must be 'auto' or the head's HOST:PORT, got {address!r} ({reason})"
    )
    assert not out.exists()


def _run_with_guard(script: str, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=_environment(),
        timeout=HANG_GUARD,
    )


@needs_ray
def test_nothing_listening_at_the_ray_address_is_exit_2(tmp_path) -> None:
    """``127.0.0.1:1`` and ``[::1]:1``: Ray itself retries for minutes (a signal took 23-26 s to act);
    refused, exit 2, one line each, nothing written (both in one child process: Ray imports once)."""
    addresses = ["127.0.0.1:1", "[::1]:1"]
    script = (
        "import sys\nfrom humanoid_srf.cli import main\n"
        f"for address in {addresses!r}:\n"
        "    args = ['campaign', '--ray', address, '--cases', '2', '--duration', '1', '--out', 'M']\n"
        "    print(main(args), flush=True)\n"
    )
    done = _run_with_guard(script, tmp_path)
    assert done.stdout.split() == ["2", "2"], done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 2, done.stderr
    for address, line in zip(addresses, lines, strict=True):
        assert line.startswith(f"humanoid-srf: error: --ray: no Ray cluster at {address!r} (")
    assert not (tmp_path / "M").exists()


@needs_ray
@pytest.mark.slow
def test_a_head_that_accepts_but_never_answers_times_out(tmp_path) -> None:
    """A port that accepts connections and says nothing (not a Ray head): Ray's retries are cut at
    ``RAY_CONNECT_TIMEOUT_S`` (1 s here), one line, exit 2; Ray's own retry lines are not shown."""
    import socket

    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen(16)
        address = f"127.0.0.1:{silent.getsockname()[1]}"
        args = ["campaign", "--ray", address, "--cases", "2", "--duration", "1", "--out", "M"]
        script = (
            "import sys\nfrom humanoid_srf import executor\nfrom humanoid_srf.cli import main\n"
            f"executor.RAY_CONNECT_TIMEOUT_S = 1.0\nsys.exit(main({args!r}))"
        )
        done = _run_with_guard(script, tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == (
        f"humanoid-srf: error: --ray: no Ray cluster at {address!r} (it accepts connections but did not "
        "answer within 1 s); start one with `ray start --head`, or give the head's HOST:PORT"
    )


# ----------------------------------------------------------------------- a signal while models load


def _interrupted_load(*args, **kwargs):
    """Model loading that receives SIGTERM (a signal acts once MuJoCo's compiler returns)."""
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(HANG_GUARD)  # the handler raises here
    raise AssertionError("SIGTERM did not interrupt the loading")


@pytest.mark.parametrize(
    ("target", "recorded"),
    [
        ("humanoid_srf.walking.plant.RobotPlant.load", True),
        ("humanoid_srf.recording.mujoco_meshes.robot_recorder", False),
    ],
    ids=["the robot", "the recording's meshes"],
)
def test_a_signal_while_the_models_load_still_writes_the_summary(
    target, recorded, tmp_path, talos_cache, monkeypatch, capsys
) -> None:
    """The same summary shape as any interrupted walk: ``"interrupted": true``, 0 s walked; exit 143;
    the recording, when it was started, closed and complete; no temporary file."""
    monkeypatch.setattr(target, _interrupted_load)
    args = [
        "walk",
        "--duration",
        "1",
        "--out",
        str(tmp_path / "w.rrd"),
        "--summary",
        str(tmp_path / "w.json"),
    ]
    code = main([*args, "--cache-dir", str(talos_cache)])
    out, err = capsys.readouterr()
    assert code == 143, err
    assert err.strip().splitlines()[-1] == "humanoid-srf: terminated"
    summary = json.loads((tmp_path / "w.json").read_text())
    assert summary["interrupted"] is True and summary["duration_s"] == 0.0 and summary["steps"] == 0
    assert "interrupted at 0.0 s" in out
    assert (tmp_path / "w.rrd").exists() == recorded
    if recorded:
        assert (tmp_path / "w.rrd").read_bytes().startswith(b"RRF2")
    assert not [p for p in tmp_path.iterdir() if atomic_io.PARTIAL_SUFFIX in p.name]
