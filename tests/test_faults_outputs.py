"""Outputs that are not plain files, and two runs into one output directory.

Special files (a FIFO, a device) are written in place, never replaced by a regular file, whichever
writer fills them (:func:`~humanoid_srf.atomic_io.atomic_open` or a
:class:`~humanoid_srf.atomic_io.PendingFile`, the recording's); a symbolic link is followed (the file
it points to is the output, the link is kept); a write that fails names its path; an output
directory filled over time is locked, so that a second campaign into it is refused instead of
mixing its rows with the first one's.
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from humanoid_srf import atomic_io
from humanoid_srf.campaigns import montecarlo as mc
from humanoid_srf.cli import main
from humanoid_srf.walking.commands import CommandTimeline

REPO = Path(__file__).resolve().parent.parent
#: The first bytes of a Rerun recording (``RRF2``).
RRD_MAGIC = b"RRF2"


class _Reader(threading.Thread):
    """Reads a FIFO to its end (as ``cat fifo > copy`` would), so that writing it does not block."""

    def __init__(self, fifo: Path) -> None:
        super().__init__(daemon=True)
        self.fifo, self.data = fifo, b""

    def run(self) -> None:
        with open(self.fifo, "rb") as fh:
            self.data = fh.read()


def _fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


def _is_fifo(path: Path) -> bool:
    return stat.S_ISFIFO(os.stat(path).st_mode)


# --------------------------------------------------------------------------------- special files


@pytest.mark.parametrize("through_link", [False, True], ids=["fifo", "link to a fifo"])
def test_a_pending_file_is_copied_into_a_fifo_not_renamed_over_it(tmp_path: Path, through_link: bool) -> None:
    fifo = _fifo(tmp_path / "fifo.rrd")
    target = fifo
    if through_link:
        target = tmp_path / "link.rrd"
        target.symlink_to(fifo)
    reader = _Reader(fifo)
    reader.start()
    pending = atomic_io.PendingFile(target)
    assert pending.path.parent != tmp_path  # the temporary file is not put beside a special file
    pending.path.write_bytes(b"recorded bytes")
    pending.commit()
    reader.join(timeout=30)
    assert reader.data == b"recorded bytes"
    assert _is_fifo(fifo) and target.exists()
    assert target.is_symlink() == through_link
    assert not pending.path.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted({"fifo.rrd", target.name})


def test_atomic_open_writes_into_a_fifo_through_a_link(tmp_path: Path) -> None:
    fifo = _fifo(tmp_path / "fifo.json")
    (tmp_path / "link.json").symlink_to(fifo)
    reader = _Reader(fifo)
    reader.start()
    atomic_io.atomic_write_text(tmp_path / "link.json", '{"ok": true}\n')
    reader.join(timeout=30)
    assert reader.data == b'{"ok": true}\n' and _is_fifo(fifo)


def test_a_symlinked_output_replaces_the_file_it_points_to_and_keeps_the_link(tmp_path: Path) -> None:
    """The documented choice: a link is followed, its regular target replaced atomically (its mode
    kept), the link left a link; a dangling link creates the file it names; a link to a directory is
    refused."""
    real = tmp_path / "data" / "real.rrd"
    real.parent.mkdir()
    real.write_bytes(b"old")
    real.chmod(0o640)
    link, chain = tmp_path / "link.rrd", tmp_path / "chain.rrd"
    link.symlink_to(real)
    chain.symlink_to(link)
    with atomic_io.PendingFile(chain) as pending:
        pending.path.write_bytes(b"new")
    assert chain.is_symlink() and link.is_symlink() and real.read_bytes() == b"new"
    assert stat.S_IMODE(real.stat().st_mode) == 0o640
    assert sorted(p.name for p in real.parent.iterdir()) == ["real.rrd"]  # no temporary file left
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(tmp_path / "data" / "created.json")
    atomic_io.atomic_write_text(dangling, "{}")
    assert dangling.is_symlink() and (tmp_path / "data" / "created.json").read_text() == "{}"
    (tmp_path / "to_dir.json").symlink_to(tmp_path / "data")
    with pytest.raises(atomic_io.OutputPathError, match="is a directory"):
        atomic_io.check_output_file(tmp_path / "to_dir.json")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_full_device_is_named_in_the_error(tmp_path: Path, capsys) -> None:
    """``config --out /dev/full``: exit 1, one line naming the path and the reason; a full device in a
    PendingFile's commit is the same error."""
    assert main(["config", "--out", "/dev/full"]) == 1
    err = capsys.readouterr().err
    assert "cannot write '/dev/full': No space left on device" in err
    assert len(err.strip().splitlines()) == 1 and "internal error" not in err
    (tmp_path / "full.rrd").symlink_to("/dev/full")
    pending = atomic_io.PendingFile(tmp_path / "full.rrd")
    pending.path.write_bytes(b"x" * 100_000)
    with pytest.raises(atomic_io.OutputWriteError, match=r"full\.rrd"):
        pending.commit()
    pending.discard()
    assert not pending.path.exists() and Path("/dev/full").is_char_device()


def test_walk_out_into_a_fifo_streams_the_recording(tmp_path: Path, talos_cache: Path, capsys) -> None:
    """``mkfifo fifo.rrd; walk --out fifo.rrd``: the recording goes through the FIFO, which stays one."""
    fifo = _fifo(tmp_path / "fifo.rrd")
    reader = _Reader(fifo)
    reader.start()
    args = ["walk", "--duration", "0.2", "--out", str(fifo), "--cache-dir", str(talos_cache)]
    assert main(args) == 0, capsys.readouterr().err
    reader.join(timeout=60)
    assert _is_fifo(fifo) and reader.data.startswith(RRD_MAGIC)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.rrd"]


# ---------------------------------------------------------------------------- the output directory


def test_a_locked_directory_refuses_a_second_holder(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with atomic_io.locked_directory(out):
        assert (out / atomic_io.LOCK_NAME).read_text().strip() == str(os.getpid())
        script = f"from humanoid_srf import atomic_io\nwith atomic_io.locked_directory({str(out)!r}): pass\n"
        other = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
        assert other.returncode == 1 and f"in use by another run (process {os.getpid()})" in other.stderr
        (out / "row").write_text("1")
    with atomic_io.locked_directory(out):  # free again once the holder left
        pass
    fresh = tmp_path / "fresh"
    with atomic_io.locked_directory(fresh):
        pass
    assert not fresh.exists()  # created, left empty: removed


def _environment() -> dict[str, str]:
    """This process's environment, with this checkout first on the path (for a child process)."""
    path = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    return os.environ | {"PYTHONPATH": path}


def _campaign(out: Path, seed: int, cache: Path) -> list[str]:
    args = ["--cases", "3", "--duration", "1", "--seed", str(seed), "--workers", "1"]
    return ["campaign", *args, "--out", str(out), "--cache-dir", str(cache)]


_SMALL_RUNS = {  # (sweep reads no certificate cache)
    "campaign": ["--cases", "3", "--no-cache"],
    "pushes": ["--directions", "1", "--phases", "1", "--no-cache"],
    "sweep": ["--preset", "hrp2", "--horizon", "16", "--steps", "2", "--step-duration", "0.8"],
}


@pytest.mark.parametrize("command", sorted(_SMALL_RUNS))
def test_a_directory_in_use_is_refused_before_any_work(command, tmp_path: Path, capsys) -> None:
    """Another run holds ``--out``: exit 2, one line naming ``--out`` and the holder, nothing written
    (in this process; two real campaigns below)."""
    out = tmp_path / "M"
    args = _SMALL_RUNS[command]
    with atomic_io.locked_directory(out):
        assert main([command, *args, "--workers", "1", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == (
        f"humanoid-srf: error: --out: {str(out)!r} is in use by another run (process {os.getpid()}): wait "
        "for it to end, or choose another directory"
    )
    assert not out.exists()  # the holder created it, left it empty: removed


@pytest.mark.slow
def test_two_campaigns_into_one_directory_do_not_mix(tmp_path: Path, talos_cache: Path, capsys) -> None:
    """While a campaign runs in ``M`` (certified, its three cases to walk), another one into ``M``
    exits 2 at once with one line naming ``--out`` and the lock, and writes nothing; the first one's
    rows, settings, summary and replay commands are all of its own seed."""
    out = tmp_path / "M"
    env = _environment()
    command = [sys.executable, "-m", "humanoid_srf.cli", *_campaign(out, 1, talos_cache)]
    first = subprocess.Popen(command, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)
    assert first.stderr is not None
    for line in first.stderr:  # until it is certified, about to walk its first case
        if "to run" in line:
            break
    assert main(_campaign(out, 2, talos_cache)) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "in use by another run" in err and len(err.strip().splitlines()) == 1
    _, first_err = first.communicate(timeout=240)
    assert first.returncode == 0, first_err
    rows = [json.loads(line) for line in (out / mc.ROWS).read_text().splitlines()]
    assert sorted(r["case_id"] for r in rows) == ["c00000", "c00001", "c00002"]
    assert {r["seed"] for r in rows} == {1}
    assert json.loads((out / mc.SETTINGS).read_text())["seed"] == 1
    summary = json.loads((out / mc.SUMMARY).read_text())
    assert summary["settings"]["seed"] == 1
    for row in rows:
        timeline = (out / "timelines" / f"{row['case_id']}.toml").resolve()
        assert str(timeline) in row["replay"]
        entries = [[e.time, e.vx, e.vy] for e in CommandTimeline.load(timeline).entries]
        assert entries == row["parameters"]["commands"]  # the timeline of this seed's case
