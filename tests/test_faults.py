"""Bad input and faults: every failure exits with its documented code and one line, without
a traceback, before any work when the input is at fault, and leaves no partial file; an interrupted
walk keeps a valid recording and its summary.

The table :data:`CASES` runs each failure as (arguments, exit code, message fragment, files that must
not exist afterwards); ``{tmp}`` in an argument is the test's temporary directory, which is also the
working directory (so that a file named ``-`` would show).
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from humanoid_srf import atomic_io
from humanoid_srf.cli import main
from humanoid_srf.feasibility.lp import LPFailedError
from humanoid_srf.params import talos_nominal, to_toml
from humanoid_srf.walking.gate import cache_entry_name, code_fingerprint

REPO = Path(__file__).resolve().parent.parent
LINUX_PROC = Path("/proc/self").is_dir()


@dataclass(frozen=True)
class Case:
    name: str
    args: tuple[str, ...]
    code: int
    fragment: str
    absent: tuple[str, ...] = ()


def _talos_text(drop: tuple[str, ...] = (), replace: dict[str, str] | None = None) -> str:
    """The talos TOML without the lines (or ``[table]`` sections) in ``drop``, with lines replaced."""
    lines, skipping = [], False
    for line in to_toml(talos_nominal()).splitlines():
        if line.startswith("["):
            skipping = line in drop
        key = line.split(" = ")[0]
        if skipping or key in drop:
            continue
        lines.append((replace or {}).get(key, line))
    return "\n".join(lines) + "\n"


def _inputs(tmp: Path) -> None:
    """The files the cases read: bad configurations, a directory, a plain file, a non-empty folder."""
    (tmp / "binary.toml").write_bytes(b"\xff\xfe\x00\x01binary")
    (tmp / "empty.toml").write_bytes(b"")
    (tmp / "adir").mkdir()
    (tmp / "adir.json").mkdir()
    (tmp / "adir.rrd").mkdir()
    (tmp / "afile").write_text("not a directory\n")
    (tmp / "no_weights.toml").write_text(_talos_text(drop=("[mpc.weights]",)))
    (tmp / "no_terminal.toml").write_text(_talos_text(drop=("terminal",)))
    (tmp / "name42.toml").write_text(_talos_text(replace={"name": "name = 42"}))
    (tmp / "name_escape.toml").write_text(_talos_text(replace={"name": 'name = "\\u001b[31mred"'}))
    (tmp / "huge_horizon.toml").write_text(_talos_text(replace={"horizon": "horizon = 100000000000"}))
    (tmp / "bad_base.toml").write_text('base = "asimo"\n')
    (tmp / "existing.json").write_text('{"keep": true}\n')


_NOT_WALKING = ("--no-cache", "--duration", "1")
CASES = [
    # reading a configuration
    Case("config not UTF-8", ("verify", "--config", "binary.toml"), 2, "not UTF-8 text"),
    Case("config empty", ("verify", "--config", "empty.toml"), 2, "is an empty file"),
    Case("config a directory", ("verify", "--config", "adir"), 2, "is a directory"),
    Case("config /dev/null", ("walk", "--config", "/dev/null"), 2, "empty special file"),
    Case("config missing", ("verify", "--config", "nope.toml"), 2, "does not exist"),
    # what a configuration says
    Case("no [mpc.weights]", ("verify", "--config", "no_weights.toml"), 2, "mpc.weights: missing table"),
    Case("no terminal", ("walk", "--config", "no_terminal.toml"), 2, "mpc.terminal: missing"),
    Case("name = 42", ("config", "--config", "name42.toml"), 2, "robot.name: must be a string"),
    Case("control characters", ("config", "--config", "name_escape.toml"), 2, "control character U+001B"),
    Case("unknown base", ("config", "--config", "bad_base.toml"), 2, "base: must name a preset"),
    Case("horizon 1e11", ("verify", "--config", "huge_horizon.toml"), 2, "more than the 500"),
    Case("--horizon 600", ("verify", "--horizon", "600"), 2, "mpc.horizon: N = 600"),
    # walk outputs, refused before certifying
    Case("--summary a dir", ("walk", "--summary", "adir.json", *_NOT_WALKING), 2, "is a directory"),
    Case("--summary no dir", ("walk", "--summary", "nodir/s.json", *_NOT_WALKING), 2, "does not exist"),
    Case("--summary in a file", ("walk", "--summary", "afile/s.json", *_NOT_WALKING), 2, "not a directory"),
    Case("--out a dir", ("walk", "--out", "adir.rrd", *_NOT_WALKING), 2, "is a directory"),
    Case("--out in a file", ("walk", "--out", "afile/w.rrd", *_NOT_WALKING), 2, "not a directory"),
    Case("--out -", ("walk", "--out", "-", *_NOT_WALKING), 2, "cannot write to standard output", ("-",)),
    Case("--out .txt", ("walk", "--out", "w.txt", *_NOT_WALKING), 2, "must name a .rrd file", ("w.txt",)),
    # verify outputs, refused before certifying
    Case("--export a file", ("verify", "--export", "afile"), 2, "exists and is not a directory"),
    Case("--export in a file", ("verify", "--export", "afile/npz"), 2, "is not a directory"),
    Case("--export -", ("verify", "--export", "-"), 2, "needs a directory", ("-",)),
    Case("--json no dir", ("verify", "--json", "nodir/c.json"), 2, "does not exist", ("nodir",)),
    Case("--json a dir", ("verify", "--json", "adir"), 2, "is a directory"),
    # config and sweep outputs
    Case("config --out a dir", ("config", "--out", "adir"), 2, "is a directory"),
    Case("config --out in a file", ("config", "--out", "afile/c.toml"), 2, "not a directory"),
    Case("sweep --out a file", ("sweep", "--out", "afile"), 2, "exists and is not a directory"),
    # bad values of options
    Case("simulate --duration 0", ("simulate", "--duration", "0"), 2, "--duration: must be a time"),
    Case("simulate --duration nan", ("simulate", "--duration", "nan"), 2, "--duration"),
    Case("verify --tol nan", ("verify", "--tol", "nan"), 2, "--tol"),
    Case("verify --seed -1", ("verify", "--seed", "-1"), 2, "--seed"),
    Case("sweep --workers 0", ("sweep", "--workers", "0"), 2, "--workers"),
]
if LINUX_PROC:  # places no one (root included) can write or read
    CASES += [
        Case("config unreadable", ("verify", "--config", "/proc/self/mem"), 2, "cannot read"),
        Case("--summary unwritable", ("walk", "--summary", "/proc/s.json", *_NOT_WALKING), 2, "cannot write"),
        Case("--out unwritable", ("walk", "--out", "/proc/w.rrd", *_NOT_WALKING), 2, "cannot write"),
        Case("--export unwritable", ("verify", "--export", "/proc/npz"), 2, "cannot write"),
        Case("config --out unwritable", ("config", "--out", "/proc/c.toml"), 2, "cannot write"),
        Case("sweep --out unwritable", ("sweep", "--out", "/proc/sweep"), 2, "cannot write"),
    ]


def _no_partial_files(tmp: Path) -> list[Path]:
    return [p for p in tmp.rglob("*") if atomic_io.PARTIAL_SUFFIX in p.name]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_failure_table(case: Case, tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    _inputs(tmp_path)
    before = {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*") if p.is_file()}
    code = main(list(case.args))
    out, err = capsys.readouterr()
    assert code == case.code, err
    assert case.fragment in err
    assert "Traceback" not in err and "internal error" not in err
    assert len(err.strip().splitlines()) == 1, err  # one line, nothing started before it
    for name in case.absent:
        assert not (tmp_path / name).exists(), name
    assert {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*") if p.is_file()} == before  # untouched
    assert not _no_partial_files(tmp_path)
    assert out == ""


# ------------------------------------------------------------------------------------- atomic outputs


def test_atomic_write_leaves_the_old_file_on_failure(tmp_path: Path) -> None:
    target = tmp_path / "out.json"
    target.write_text("old")
    target.chmod(0o640)
    with pytest.raises(RuntimeError), atomic_io.atomic_open(target) as fh:
        fh.write("half")
        raise RuntimeError("failed mid-write")
    with pytest.raises(KeyboardInterrupt), atomic_io.atomic_open(target) as fh:
        fh.write("half")
        raise KeyboardInterrupt
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]
    atomic_io.atomic_write_text(target, "new")
    assert target.read_text() == "new"
    assert target.stat().st_mode & 0o777 == 0o640  # the replaced file's permissions are kept
    fresh = tmp_path / "fresh.json"
    atomic_io.atomic_write_text(fresh, "{}")
    mask = os.umask(0)
    os.umask(mask)
    assert fresh.stat().st_mode & 0o777 == 0o666 & ~mask  # as open() would create it, not 0o600


def test_atomic_directory_appears_complete_or_not_at_all(tmp_path: Path) -> None:
    target = tmp_path / "deep" / "npz"
    with pytest.raises(RuntimeError), atomic_io.atomic_directory(target) as staging:
        (staging / "a.npz").write_bytes(b"1")
        raise RuntimeError
    assert not target.exists() and not _no_partial_files(tmp_path)
    with atomic_io.atomic_directory(target) as staging:
        (staging / "a.npz").write_bytes(b"1")
        assert not target.exists()
    assert sorted(p.name for p in target.iterdir()) == ["a.npz"]


def test_special_files_and_symlinks(tmp_path: Path) -> None:
    atomic_io.check_output_file("/dev/null")
    atomic_io.atomic_write_text("/dev/null", "discarded")  # written, not replaced by a regular file
    assert Path("/dev/null").is_char_device()
    real = tmp_path / "real.json"
    real.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    atomic_io.atomic_write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


def test_verify_writes_nothing_when_refused_and_json_to_stdout(tmp_path: Path, monkeypatch, capsys) -> None:
    """``--json -`` puts the JSON alone on stdout (the table goes to stderr); no file named ``-``."""
    monkeypatch.chdir(tmp_path)
    code = main(["verify", "--preset", "hrp2", "--terminal", "rest", "--json", "-"])
    out, err = capsys.readouterr()
    assert code == 0
    data = json.loads(out)
    assert data["holds"] and len(data["transitions"]) == 16
    assert "HOLDS" in err
    assert not (tmp_path / "-").exists()
    assert main(["config", "--preset", "hrp2", "--out", "-"]) == 0
    assert 'base = "hrp2"' in capsys.readouterr().out
    assert list(tmp_path.iterdir()) == []


def test_an_lp_failure_is_a_refused_verdict(tmp_path: Path, monkeypatch, capsys) -> None:
    """An LP over W that fails is the verdict ``error`` of its transition ("refused: ... failed at
    transition ..."), exit 1, the outputs complete; never a RuntimeError."""
    from humanoid_srf.feasibility import lifted

    def failing(self, c):
        raise LPFailedError("LP over W failed (error)")

    monkeypatch.setattr(lifted.LiftedSet, "_maximum", failing)
    out_json = tmp_path / "c.json"
    code = main(["verify", "--preset", "hrp2", "--json", str(out_json), "--export", str(tmp_path / "npz")])
    out, err = capsys.readouterr()
    assert code == 1
    assert "refused: LP over W failed (error) at transition right:0/2" in out
    assert "DOES NOT HOLD" in out and "Traceback" not in err
    data = json.loads(out_json.read_text())
    assert {t["verdict"] for t in data["transitions"]} == {"error"}
    assert len(list((tmp_path / "npz").glob("*.npz"))) == 16


@pytest.mark.slow
def test_a_long_horizon_with_stops_is_decided_or_refused(capsys) -> None:
    """N = 128 with stops makes HiGHS fail a margin LP: the transition is refused, one line, exit 1."""
    code = main(["verify", "--preset", "talos_nominal", "--stopping", "--horizon", "128"])
    out = capsys.readouterr().out
    assert code == 1
    assert "refused: margin LP failed" in out


# ------------------------------------------------------------------------------------ certificate cache


@pytest.mark.parametrize(
    "entry",
    [
        b"[1, 2, 3]",
        b"null",
        b"42",
        b'"text"',
        b"{}",
        b"\xff\xfe",
        b"{" * 100_000,
        b"[" * 100_000 + b"]" * 100_000,
        b'{"certificate_hash": "H", "version": "V", "holds": true, "summary": "s"}',  # no robot
        b'{"certificate_hash": "H", "version": "V", "holds": "yes", "summary": "s", "robot": "r"}',
        b'{"certificate_hash": "H", "version": "V", "holds": true, "summary": 5, "robot": "r"}',
        b'{"certificate_hash": "H", "version": "V", "holds": true, "summary": "s", "robot": 7}',
        b'{"certificate_hash": "other", "version": "V", "holds": true, "summary": "s", "robot": "r"}',
    ],
)
def test_a_bad_cache_entry_is_a_cache_miss(entry: bytes, tmp_path: Path) -> None:
    from humanoid_srf.walking.gate import HOLDS_LINE, _read_cache, entry_mac

    key = bytes(range(32))
    path = tmp_path / "H.json"
    path.write_bytes(entry)
    assert _read_cache(path, "H", "V", key) is None
    assert _read_cache(tmp_path, "H", "V", key) is None  # a directory
    try:
        fields = json.loads(entry)
    except (ValueError, RecursionError):
        fields = None
    if isinstance(fields, dict):  # even correctly signed, a malformed entry is a miss
        path.write_text(json.dumps({**fields, "hmac": entry_mac(key, fields)}))
        assert _read_cache(path, "H", "V", key) is None
    good = {"certificate_hash": "H", "version": "V", "holds": True, "summary": HOLDS_LINE, "robot": "r"}
    path.write_text(json.dumps({**good, "hmac": entry_mac(key, good)}))
    assert _read_cache(path, "H", "V", key).holds
    assert _read_cache(path, "H", "V", bytes(32)) is None  # another key
    assert _read_cache(path, "H", "V", None) is None
    path.write_text(json.dumps(good))  # unsigned
    assert _read_cache(path, "H", "V", key) is None
    contradiction = {**good, "summary": "strong recursive feasibility (6): DOES NOT HOLD"}
    path.write_text(json.dumps({**contradiction, "hmac": entry_mac(key, contradiction)}))
    assert _read_cache(path, "H", "V", key) is None


def _failing_talos():
    """``talos`` with C = +-0.15 m sideways and a narrow step region: (6) fails at new_step
    (``tests/test_feasibility.py::test_wide_lateral_com_region_fails_at_new_step``)."""
    from humanoid_srf.params import Polygon, WalkingConfig

    base = talos_nominal()
    robot = dataclasses.replace(
        base.robot,
        com_region=Polygon.centred_rectangle(0.36, 0.3),
        step_region=Polygon.rectangle(-0.2, 0.35, 0.1344 + 0.02, 0.4 - 0.1344 - 0.02),
    )
    return WalkingConfig(robot, base.mpc).validate()


def test_a_forged_cache_entry_is_not_trusted(tmp_path: Path) -> None:
    """Editing ``"holds": true`` into the cached verdict of a failing configuration does not make it
    walk: the HMAC does not verify, the gate certifies again and refuses."""
    from humanoid_srf.walking.gate import (
        KEY_NAME,
        CertificateRefusedError,
        require_certificate,
        walking_certificate,
    )

    config = _failing_talos()
    first = walking_certificate(config, tmp_path)
    assert not first.holds and not first.cached
    assert (tmp_path / KEY_NAME).stat().st_mode & 0o777 == 0o600
    entry = tmp_path / cache_entry_name(config.certificate_hash(), code_fingerprint())
    data = json.loads(entry.read_text())
    assert walking_certificate(config, tmp_path).cached  # the genuine entry is reused
    forged = {**data, "holds": True, "summary": data["summary"].replace("DOES NOT HOLD", "HOLDS")}
    entry.write_text(json.dumps(forged))
    with pytest.raises(CertificateRefusedError):
        require_certificate(config, tmp_path)
    again = json.loads(entry.read_text())
    assert again["holds"] is False  # re-certified and re-signed
    (tmp_path / KEY_NAME).chmod(0o644)  # a key others can read is not trusted: no cache at all
    assert not walking_certificate(config, tmp_path).cached


@pytest.fixture(scope="module")
def shared_cache(tmp_path_factory) -> Path:
    """The certificate cache of this module's walks, filled by certifying over a bad entry."""
    from humanoid_srf.walking.gate import walking_certificate

    cache = tmp_path_factory.mktemp("certificates")
    entry = cache / cache_entry_name(talos_nominal().certificate_hash(), code_fingerprint())
    entry.write_text("[1, 2, 3]")  # valid JSON, not an object: a miss, not a block
    verdict = walking_certificate(talos_nominal(), cache)
    assert verdict.holds and not verdict.cached
    return cache


def test_a_walk_is_never_blocked_by_a_bad_cache_entry(shared_cache: Path) -> None:
    from humanoid_srf.walking.gate import walking_certificate

    entry = shared_cache / cache_entry_name(talos_nominal().certificate_hash(), code_fingerprint())
    assert json.loads(entry.read_text())["holds"] is True  # the bad entry was replaced, atomically
    assert walking_certificate(talos_nominal(), shared_cache).cached
    assert not _no_partial_files(shared_cache)


# ------------------------------------------------------------------------------- processes and signals


def _command(*args: str) -> list[str]:
    return [sys.executable, "-m", "humanoid_srf.cli", *args]


def _default_signals() -> None:
    """In the child: SIGINT and SIGTERM as a terminal gives them.  A test run started in the background
    of a non-interactive shell inherits SIGINT *ignored*, which the CLI rightly respects (like nohup)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _start_walk(tmp: Path, cache: Path, extra: tuple[str, ...] = ()) -> subprocess.Popen[str]:
    args = ["walk", "--duration", "30", "--out", str(tmp / "w.rrd"), "--summary", str(tmp / "w.json")]
    return subprocess.Popen(
        _command(*args, "--cache-dir", str(cache), *extra),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp,
        preexec_fn=_default_signals,
    )


def _wait_for(process: subprocess.Popen[str], text: str, timeout: float = 120.0) -> list[str]:
    """Read stderr lines until one contains ``text``; returns the lines read."""
    lines, deadline = [], time.monotonic() + timeout
    assert process.stderr is not None
    for line in process.stderr:
        lines.append(line)
        if text in line or time.monotonic() > deadline:
            break
    assert any(text in line for line in lines), "".join(lines)
    return lines


@pytest.mark.parametrize(("signum", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupted_walk_keeps_its_recording_and_summary(
    signum: int, code: int, tmp_path: Path, shared_cache: Path
) -> None:
    from humanoid_srf.recording.readback import verify_recording

    process = _start_walk(tmp_path, shared_cache)
    _wait_for(process, "weight shifted")
    time.sleep(0.3)
    process.send_signal(signum)
    out, err = process.communicate(timeout=60)
    assert process.returncode == code, err
    assert "Traceback" not in err
    summary = json.loads((tmp_path / "w.json").read_text())
    assert summary["interrupted"] is True
    assert 0.0 < summary["duration_s"] < 30.0
    assert "interrupted at" in out  # the summary line is printed
    result = verify_recording(tmp_path / "w.rrd")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.json", "w.rrd"]  # no temporary file left


def test_an_interrupted_verify_leaves_no_output(tmp_path: Path) -> None:
    """SIGTERM while certifying: exit 143, neither the JSON nor the export directory exists."""
    args = ["verify", "--stopping", "--verbose", "--json", "c.json", "--export", "npz"]
    process = subprocess.Popen(
        _command(*args),
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
        preexec_fn=_default_signals,
    )
    _wait_for(process, "block")  # the first progress line of the certification
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 143, err
    assert "terminated" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_a_closed_stdout_is_not_a_traceback() -> None:
    """``humanoid-srf config | head -0``: the reader is gone before the output is written."""
    process = subprocess.Popen(_command("config"), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert process.stdout is not None and process.stderr is not None
    process.stdout.close()
    err = process.stderr.read().decode()
    process.wait(timeout=60)
    assert process.returncode == 141, err
    assert "Traceback" not in err and "Exception ignored" not in err


def test_walk_summary_to_stdout(tmp_path: Path, shared_cache: Path, monkeypatch, capsys) -> None:
    """``walk --summary -``: the JSON alone on stdout, the summary lines on stderr, no file ``-``."""
    monkeypatch.chdir(tmp_path)
    assert main(["walk", "--duration", "0.2", "--summary", "-", "--cache-dir", str(shared_cache)]) == 0
    out, err = capsys.readouterr()
    summary = json.loads(out)
    assert summary["interrupted"] is False and not summary["fell"]
    assert "talos: walked" in err
    assert list(tmp_path.iterdir()) == []


# -------------------------------------------------------------------------------------------- the fuzz


def test_a_small_fuzz_run_has_no_traceback(tmp_path: Path) -> None:
    """30 seeded mutations of a preset through ``config`` and ``verify`` (the full 500-file run with
    walks is ``benchmarks/fuzz_config.py``)."""
    sys.path.insert(0, str(REPO / "benchmarks"))
    try:
        import fuzz_config
    finally:
        sys.path.pop(0)
    rng = np.random.default_rng(0)
    report = fuzz_config.Report()
    verified = 0
    for index in range(30):
        raw, what = fuzz_config.make_file(rng)
        path = tmp_path / f"fuzz_{index:02d}.toml"
        path.write_bytes(raw)
        checked = fuzz_config.run(["config", "--config", str(path)], 60)
        report.add("config", index, what, checked)
        if checked.code != 0 or verified < 1:  # invalid files are refused at once; verify 1 valid one
            verified += checked.code == 0
            report.add("verify", index, what, fuzz_config.run(["verify", "--config", str(path)], 60))
    assert not report.problems, report.problems
    assert report.codes["config"]["0"] >= 1 and report.codes["config"]["2"] >= 10
