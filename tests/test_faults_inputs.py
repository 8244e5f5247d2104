"""Inputs read with a bound, a cache that says why it is not used, and a campaign resumed from
damaged files.

A cache entry and a command timeline are read no further than their caps (:data:`MAX_CACHE_ENTRY_BYTES`,
:data:`MAX_TIMELINE_BYTES` and :data:`MAX_TIMELINE_ENTRIES`, each named in the refusal); a timeline
written with a byte-order mark reads as without; a certificate cache that cannot be used says so
once on stderr, with the fix, instead of certifying again without a word; ``campaign --resume``
keeps every valid row of ``cases.jsonl`` and says which lines it dropped, and refuses an unreadable
``campaign.json`` naming it.
"""

from __future__ import annotations

import json
import shutil
import sys
import tracemalloc
from pathlib import Path

import pytest

from humanoid_srf.campaigns import montecarlo as mc
from humanoid_srf.cli import main
from humanoid_srf.walking import gate
from humanoid_srf.walking.commands import MAX_TIMELINE_BYTES, MAX_TIMELINE_ENTRIES, CommandTimeline

LINUX_PROC = Path("/proc/self").is_dir()
REPO = Path(__file__).resolve().parent.parent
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


def test_a_timeline_with_a_byte_order_mark_reads_as_without(tmp_path: Path, talos_cache, capsys) -> None:
    """What spreadsheet programs write: the BOM made the first column ``'\\ufefftime'``, unknown."""
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(TIMELINE)
    marked.write_bytes(b"\xef\xbb\xbf" + TIMELINE.encode())
    assert CommandTimeline.load(marked) == CommandTimeline.load(plain)
    args = ["walk", "--commands", str(marked), "--duration", "0.2", "--summary", str(tmp_path / "s.json")]
    assert main([*args, "--cache-dir", str(talos_cache)]) == 0, capsys.readouterr().err
    assert json.loads((tmp_path / "s.json").read_text())["duration_s"] > 0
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


# ------------------------------------------------------------------------------ the campaign's files

CAMPAIGN = ["campaign", "--cases", "4", "--duration", "0.5", "--seed", "3", "--workers", "1"]


@pytest.fixture(scope="module")
def finished_campaign(tmp_path_factory, talos_cache) -> Path:
    """A finished campaign of 4 short cases, copied by each test before it edits the files."""
    out = tmp_path_factory.mktemp("campaign") / "M"
    assert main([*CAMPAIGN, "--out", str(out), "--cache-dir", str(talos_cache)]) == 0
    return out


def _copy(source: Path, tmp_path: Path) -> Path:
    out = tmp_path / "M"
    shutil.copytree(source, out)
    return out


def test_resume_keeps_every_valid_row_and_says_which_lines_it_dropped(
    finished_campaign, talos_cache, tmp_path, capsys
) -> None:
    """Bad lines in the middle of ``cases.jsonl`` (not JSON, a non-UTF-8 byte, a row missing its
    summary, another seed's row) are dropped one by one, each said, and their cases run again; the
    valid rows after them are kept, byte for byte (the file used to be cut at the first bad line)."""
    out = _copy(finished_campaign, tmp_path)
    lines = (out / mc.ROWS).read_bytes().splitlines(keepends=True)
    rows = {json.loads(line)["case_id"]: json.loads(line) for line in lines}
    no_summary = {k: v for k, v in rows["c00002"].items() if k != "summary"}
    other_seed = rows["c00002"] | {"seed": 9}
    edited = [
        lines[0],
        b'{"case_id": "c00001", "fell": fal\n',
        lines[1].replace(b'"fall_reason": ""', b'"fall_reason": "\xff"'),
        json.dumps(no_summary).encode() + b"\n",
        lines[3],
        json.dumps(other_seed).encode() + b"\n",
    ]
    (out / mc.ROWS).write_bytes(b"".join(edited))
    capsys.readouterr()
    assert main([*CAMPAIGN, "--out", str(out), "--resume", "--cache-dir", str(talos_cache)]) == 0
    err = capsys.readouterr().err
    assert "2 to run" in err, err
    for fragment in (
        "dropped line 2: not JSON",
        "dropped line 3: not UTF-8 (byte 0xff",
        "dropped line 4: c00002: summary.duration_s missing",
        "dropped line 6: c00002: the row of seed 9, this campaign's is 3",
    ):
        assert fragment in err, err
    after = (out / mc.ROWS).read_bytes()
    assert after.startswith(lines[0] + lines[3])  # the valid rows, in their order
    assert sorted(json.loads(line)["case_id"] for line in after.splitlines()) == [
        mc.case_id(i) for i in range(4)
    ]
    assert json.loads((out / mc.SUMMARY).read_text())["cases"] == 4


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b'{"robot": "talos", "seed": 3, "cases"', "is not valid JSON"),
        (b'{"robot": "tal\xffos"}', "is not UTF-8 text (byte 0xff"),
        (b"[3, 4]", "is not a JSON object"),
    ],
    ids=["truncated", "not UTF-8", "not an object"],
)
def test_resume_refuses_an_unreadable_campaign_json(
    content, fragment, finished_campaign, talos_cache, tmp_path, capsys
) -> None:
    """The settings file tells whose rows the directory holds: unreadable, it is exit 2 naming it
    (an internal error before), and nothing in the directory changes."""
    out = _copy(finished_campaign, tmp_path)
    (out / mc.SETTINGS).write_bytes(content)
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert main([*CAMPAIGN, "--out", str(out), "--resume", "--cache-dir", str(talos_cache)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("humanoid-srf: error: --resume: ") and fragment in err and mc.SETTINGS in err
    assert len(err.strip().splitlines()) == 1 and "internal error" not in err
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before


# ------------------------------------------------------------------------------------- hostile values


def test_a_giant_push_is_a_fall_of_a_diverged_simulation(tmp_path, talos_cache, monkeypatch, capsys) -> None:
    """``--push 2,1e9,0``: MuJoCo's accelerations blow up.  It used to print its own warning (and write
    ``MUJOCO_LOG.TXT`` here) and reset the robot, so the summary said 0.0025 m walked; now the walk
    falls with the reason, from the last state before the divergence."""
    monkeypatch.chdir(tmp_path)
    args = [
        "walk",
        "--duration",
        "3",
        "--push",
        "2,1e9,0",
        "--summary",
        "s.json",
        "--cache-dir",
        str(talos_cache),
    ]
    assert main(args) == 1
    out, err = capsys.readouterr()
    summary = json.loads((tmp_path / "s.json").read_text())
    assert summary["fell"] and summary["fall_reason"].startswith("the simulation diverged, MuJoCo: ")
    assert summary["distance_m"] > 0.08  # about 0.13 m walked before the push (0.1 m/s^2 from rest)
    assert 2.0 <= summary["duration_s"] <= 2.1
    assert "WARNING" not in err and "WARNING" not in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.json"]  # no MUJOCO_LOG.TXT


# -------------------------------------------------------------------------------------------- the fuzz


def test_a_small_fuzz_run_of_the_input_readers_has_no_traceback(tmp_path, talos_cache) -> None:
    """20 seeded timelines and damaged campaign copies through ``walk`` and ``campaign --resume``
    (the full run is ``benchmarks/fuzz_inputs.py --files 500``)."""
    sys.path.insert(0, str(REPO / "benchmarks"))
    try:
        import fuzz_inputs
    finally:
        sys.path.pop(0)
    report = fuzz_inputs.fuzz(20, 0, 120, tmp_path, talos_cache)
    assert not report.problems, report.problems
    assert report.codes["timeline"]["2"] >= 3 and report.codes["campaign"]["0"] >= 3
