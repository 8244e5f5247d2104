"""Inputs read with a bound.

A command timeline is read no further than its caps (:data:`MAX_TIMELINE_BYTES` and
:data:`MAX_TIMELINE_ENTRIES`, each named in the refusal); a timeline written with a byte-order mark
reads as without.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from humanoid_srf.cli import main
from humanoid_srf.walking.commands import MAX_TIMELINE_BYTES, MAX_TIMELINE_ENTRIES, CommandTimeline

TIMELINE = "time,vx,vy\n0,0.1,0\n2,0.2,0.05\n"

# ------------------------------------------------------------------------------------- bounded reads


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
