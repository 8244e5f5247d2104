"""Inputs read with a bound, and a cache that says why it is not used.

A cache entry and a command timeline are read no further than their caps (:data:`MAX_CACHE_ENTRY_BYTES`,
:data:`MAX_TIMELINE_BYTES` and :data:`MAX_TIMELINE_ENTRIES`, each named in the refusal); a timeline
written with a byte-order mark reads as without; a certificate cache that cannot be used says so
once on stderr, with the fix, instead of certifying again without a word.
"""

from __future__ import annotations

import tracemalloc
from pathlib import Path

import pytest

from humanoid_srf.cli import main
from humanoid_srf.walking import gate
from humanoid_srf.walking.commands import MAX_TIMELINE_BYTES, MAX_TIMELINE_ENTRIES, CommandTimeline

LINUX_PROC = Path("/proc/self").is_dir()
TIMELINE = "time,vx,vy\n0,0.1,0\n2,0.2,0.05\n"

# ------------------------------------------------------------------------------------- bounded reads


def test_a_huge_cache_entry_is_a_miss_read_no_further_than_the_cap(tmp_path: Path, capsys) -> None:
    """A 200 MB entry (sparse: no disk used) cost 260 MB of memory before it was rejected."""
    entry = tmp_path / "H.json"
    with open(entry, "wb") as fh:
        fh.truncate(200 << 20)
    tracemalloc.start()
    try:
        assert gate._read_cache(entry, "H", "V", bytes(range(32))) is None
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 4 * gate.MAX_CACHE_ENTRY_BYTES
    err = capsys.readouterr().err
    assert "larger than 1 MiB" in err and "MAX_CACHE_ENTRY_BYTES" in err and str(entry) in err


def _big_timeline(path: Path, rows: int) -> Path:
    path.write_text("time,vx,vy\n" + "".join(f"{i * 0.01:.2f},0.1,0\n" for i in range(rows)))
    return path


@pytest.mark.parametrize(
    ("rows", "fragment"),
    [
        (MAX_TIMELINE_ENTRIES + 1, f"may have (MAX_TIMELINE_ENTRIES = {MAX_TIMELINE_ENTRIES})"),
        (MAX_TIMELINE_BYTES // 8, "is larger than 1 MiB"),
    ],
    ids=["entries", "bytes"],
)
def test_a_timeline_beyond_its_caps_is_refused_naming_the_cap(rows, fragment, tmp_path, capsys) -> None:
    """``walk --commands`` of 1e6 rows took 41 s and 1.4 GB: now one line, exit 2, before certifying."""
    path = _big_timeline(tmp_path / "big.csv", rows)
    assert main(["walk", "--commands", str(path), "--no-cache", "--duration", "1"]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1, err


def test_a_timeline_at_its_entry_cap_is_read(tmp_path: Path) -> None:
    timeline = CommandTimeline.load(_big_timeline(tmp_path / "full.csv", MAX_TIMELINE_ENTRIES))
    assert len(timeline.entries) == MAX_TIMELINE_ENTRIES


def test_a_timeline_with_a_byte_order_mark_reads_as_without(tmp_path: Path) -> None:
    """What spreadsheet programs write: the BOM made the first column ``'\\ufefftime'``, unknown."""
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(TIMELINE)
    marked.write_bytes(b"\xef\xbb\xbf" + TIMELINE.encode())
    assert CommandTimeline.load(marked) == CommandTimeline.load(plain)
    toml = tmp_path / "marked.toml"
    toml.write_bytes(b"\xef\xbb\xbf" + CommandTimeline.load(plain).to_toml().encode())
    assert CommandTimeline.load(toml) == CommandTimeline.load(plain)


@pytest.mark.parametrize(
    ("name", "raw", "fragment"),
    [
        ("utf16.csv", TIMELINE.encode("utf-16"), "is not UTF-8 text (byte 0xff at offset 0)"),
        ("digits.toml", b"[[command]]\ntime = 0\nvx = 1" + b"0" * 5000 + b"\nvy = 0\n", "is not valid TOML"),
        ("deep.toml", b"x = " + b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
        ("adir.csv", None, "is a directory"),
    ],
)
def test_an_unreadable_timeline_is_one_line(name, raw, fragment, tmp_path: Path, capsys) -> None:
    path = tmp_path / name
    if raw is None:
        path.mkdir()
    else:
        path.write_bytes(raw)
    assert main(["walk", "--commands", str(path), "--no-cache", "--duration", "1"]) == 2
    err = capsys.readouterr().err
    assert fragment in err and "internal error" not in err and len(err.strip().splitlines()) == 1, err


# -------------------------------------------------------------------------------- the cache says why


def _key_problems(tmp_path: Path) -> dict[str, tuple[Path, str]]:
    """Cache directories the cache cannot use, and what the warning must say of each."""
    a_file = tmp_path / "a_file"
    a_file.write_text("not a directory")
    shared = tmp_path / "shared"
    shared.mkdir()
    (shared / gate.KEY_NAME).write_bytes(bytes(range(32)))
    (shared / gate.KEY_NAME).chmod(0o644)
    short = tmp_path / "short"
    short.mkdir()
    (short / gate.KEY_NAME).write_bytes(b"12")
    (short / gate.KEY_NAME).chmod(0o600)
    linked = tmp_path / "linked"
    linked.mkdir()
    (linked / gate.KEY_NAME).symlink_to(shared / gate.KEY_NAME)
    problems = {
        "a file": (a_file, "it is not a directory; remove it, or give --cache-dir DIR (or --no-cache)"),
        "mode 0644": (shared, "has mode 0644: others could read it and sign entries; delete it: a new key"),
        "short key": (short, "is not a 32-byte key; delete it"),
        "a link": (linked, "(a symbolic link is not trusted); delete it"),
    }
    if LINUX_PROC and Path("/sys").is_dir():  # where no one, root included, creates a file
        problems["unwritable"] = (Path("/sys"), "cannot create its key '/sys/.key'")
    return problems


@pytest.mark.parametrize("problem", ["a file", "mode 0644", "short key", "a link", "unwritable"])
def test_a_cache_that_cannot_be_used_says_why_once(problem: str, tmp_path: Path, capsys) -> None:
    problems = _key_problems(tmp_path)
    if problem not in problems:
        pytest.skip("no unwritable directory here")
    directory, fragment = problems[problem]
    assert gate.cache_key(directory) is None
    assert gate.cache_key(directory) is None  # asked again (every walk of a campaign): said once
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"humanoid-srf: warning: certificate cache {str(directory)!r} not used")
    assert fragment in lines[0] and "every walk certifies again" in lines[0]


def test_a_missing_key_is_no_problem_when_not_creating(tmp_path: Path, capsys) -> None:
    assert gate.cache_key(tmp_path / "none", create=False) is None
    assert capsys.readouterr().err == ""
    assert gate.cache_key(tmp_path / "fresh") is not None  # created, mode 0600
    assert capsys.readouterr().err == ""


def test_an_entry_that_cannot_be_written_says_why(tmp_path: Path, monkeypatch, capsys) -> None:
    def full(path, text):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(gate, "atomic_write_text", full)
    verdict = gate.WalkingCertificate("talos", "H", True, gate.HOLDS_LINE, "V")
    gate._write_cache(tmp_path / "H.json", verdict, bytes(32), None)
    err = capsys.readouterr().err
    assert "could not cache the certificate in" in err and "No space left on device" in err
    assert f"make {str(tmp_path)!r} writable" in err
    assert not (tmp_path / "H.json").exists()
