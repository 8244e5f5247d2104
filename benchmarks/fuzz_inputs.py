"""Fuzz the timeline and campaign-file readers through ``humanoid-srf``.

Half the files are command timelines: a seeded random timeline written as TOML or CSV, then one to
three mutations (a weird cell or value, a column or key dropped, unknown, duplicated or reordered,
a row dropped, duplicated, swapped or cut, a negative, repeated or unsorted time, comments and blank
lines, a byte-order mark, CRLF or CR line ends, UTF-16, a NUL or a non-UTF-8 byte, a file cut short,
empty, binary junk, an integer of 5000 digits, deep nesting, more entries or more bytes than the
caps, a 2 MiB line), each through ``humanoid-srf walk --commands F --duration 0.3``.

The other half are damaged copies of a finished campaign (3 cases of 0.3 s): ``cases.jsonl`` with a
line replaced by junk, cut short, not UTF-8, not an object, nested deeply or longer than a row may
be, a field dropped, of the wrong type or not finite, another seed's or index's row, lines
duplicated, swapped, dropped or appended, CRLF ends, a byte-order mark, the file empty or a
directory; ``campaign.json`` cut short, junk, not UTF-8, not an object, a setting changed, dropped
or added, larger than its cap, a directory, or deleted; each through ``humanoid-srf campaign
--resume``.  A resumed campaign must end with a summary of its 3 cases; no command may leave a
temporary file.

Commands run in this process through :func:`humanoid_srf.cli.main` (``benchmarks/fuzz_config.py``'s
runner: a *traceback* is an exception escaping ``main``, an *internal error* its last-resort line, a
*timeout* a run longer than ``--timeout``; all must be zero).

    python3 benchmarks/fuzz_inputs.py --files 500 --seed 0 [--keep DIR]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from fuzz_config import Report, print_report, run

from humanoid_srf.atomic_io import PARTIAL_SUFFIX
from humanoid_srf.campaigns import montecarlo as mc
from humanoid_srf.walking.commands import MAX_TIMELINE_ENTRIES

#: The campaign every damaged copy resumes (``--out`` added).
CAMPAIGN = ["campaign", "--cases", "3", "--duration", "0.3", "--seed", "1", "--workers", "1"]
_CELLS = ["", " ", "abc", "nan", "inf", "-inf", "1e400", "-1", "1_000", "0x10", "\u0661", '"0.1"', "1e-400"]
_CELLS += ["0.1\x00", "+0.2", ".5", "5.", "1e308", "-0", "true", "0.1 0.2", "\u00a00.1", "1/2"]
_TOML_VALUES = [
    '"0.1"',
    "true",
    "[0.1]",
    "{x = 1}",
    "1979-05-27",
    "nan",
    "inf",
    "-1",
    "1e400",
    "1" + "0" * 5000,
]

# ------------------------------------------------------------------------------------------ timelines


def _entries(rng: np.random.Generator) -> list[dict[str, float]]:
    """A valid timeline: 1-7 entries at increasing times, commands inside the walk's range."""
    t = 0.0 if rng.random() < 0.8 else float(rng.uniform(0.1, 1.0))
    entries = []
    for _ in range(int(rng.integers(1, 8))):
        entry = {"time": round(t, 3), "vx": round(float(rng.uniform(-0.2, 0.4)), 3)}
        entry["vy"] = round(float(rng.uniform(-0.15, 0.15)), 3)
        if rng.random() < 0.15:
            entry["yaw_rate"] = round(float(rng.uniform(-0.5, 0.5)), 3)
        entries.append(entry)
        t += float(rng.uniform(0.1, 1.0))
    return entries


def _csv_rows(entries: list[dict[str, float]]) -> list[list[str]]:
    header = ["time", "vx", "vy"] + (["yaw_rate"] if any("yaw_rate" in e for e in entries) else [])
    return [header] + [[repr(e.get(name, 0.0)) for name in header] for e in entries]


def _mutate_csv(rows: list[list[str]], rng: np.random.Generator) -> str:
    """One edit of the CSV's cells, header or rows (in place); its description."""
    op = int(rng.integers(9))
    body = rows[1:]
    if op == 0 and body:
        row = body[int(rng.integers(len(body)))]
        column = int(rng.integers(len(row)))
        row[column] = str(rng.choice(_CELLS))
        return f"cell {row[column]!r}"
    if op == 1:
        del rows[0][int(rng.integers(len(rows[0])))]
        return "a column dropped from the header"
    if op == 2:
        rows[0].append(str(rng.choice(["speed", "Time", "vx", " time ", "yaw_rate"])))
        return f"header column {rows[0][-1]!r} added"
    if op == 3:
        order = rng.permutation(len(rows[0]))
        for row in rows:
            row[:] = [row[i] for i in order if i < len(row)]
        return "columns reordered"
    if op == 4 and body:
        row = body[int(rng.integers(len(body)))]
        if rng.random() < 0.5:
            row.pop()
            return "a row with a cell less"
        row.append("1")
        return "a row with a cell more"
    if op == 5 and body:
        rows.insert(int(rng.integers(1, len(rows) + 1)), list(body[int(rng.integers(len(body)))]))
        return "a row duplicated (a repeated time)"
    if op == 6 and len(body) > 1:
        i, j = rng.choice(np.arange(1, len(rows)), size=2, replace=False)
        rows[i], rows[j] = rows[j], rows[i]
        return "two rows swapped (unsorted)"
    if op == 7 and body:
        body[0][0] = str(rng.choice(["-1", "-0.5", "1e9"]))
        return f"first time {body[0][0]}"
    rows.insert(int(rng.integers(len(rows) + 1)), [str(rng.choice(["# a comment", "", "   "]))])
    return "a comment or blank line"


def _toml_text(entries: list[dict[str, Any]]) -> str:
    lines = []
    for entry in entries:
        lines += ["[[command]]", *(f"{key} = {value}" for key, value in entry.items()), ""]
    return "\n".join(lines)


def _mutate_toml(entries: list[dict[str, Any]], rng: np.random.Generator) -> str:
    """One edit of the TOML entries (values already TOML text; in place); its description."""
    entry = entries[int(rng.integers(len(entries)))]
    op = int(rng.integers(6))
    key = str(rng.choice(sorted(entry)))
    if op == 0:
        entry[key] = str(rng.choice(_TOML_VALUES))
        return f"{key} = {entry[key][:20]}"
    if op == 1:
        del entry[key]
        return f"{key} dropped"
    if op == 2:
        entry[str(rng.choice(["speed", "Time", "vz", '"time "']))] = "1"
        return "an unknown key"
    if op == 3 and len(entries) > 1:
        entries[1]["time"] = entries[0].get("time", "0")
        return "a repeated time"
    if op == 4:
        entry["time"] = str(rng.choice(["-1", "-0.0", "1e9"]))
        return f"time = {entry['time']}"
    entries.insert(int(rng.integers(len(entries) + 1)), dict(entry))
    return "an entry duplicated"


def _damage_bytes(raw: bytes, rng: np.random.Generator, suffix: str) -> tuple[bytes, str]:
    """A whole-file damage: encodings, line ends, bytes, size; its description."""
    kind = int(rng.integers(14))
    if kind == 0:
        return b"\xef\xbb\xbf" + raw, "a byte-order mark"
    if kind == 1:
        return raw.replace(b"\n", b"\r\n"), "CRLF line ends"
    if kind == 2:
        return raw.replace(b"\n", b"\r"), "CR line ends"
    if kind == 3:
        return raw.decode().encode("utf-16"), "UTF-16"
    if kind in (4, 5) and raw:
        at = int(rng.integers(len(raw)))
        byte = b"\x00" if kind == 4 else b"\xff"
        return raw[:at] + byte + raw[at:], f"byte {byte!r} inserted"
    if kind == 6 and raw:
        return raw[: int(rng.integers(len(raw)))], "cut short"
    if kind == 7:
        return b"", "empty"
    if kind == 8:
        return bytes(rng.integers(0, 256, size=int(rng.integers(1, 300)), dtype=np.uint8)), "binary junk"
    if kind == 9:
        return raw + b"#" * (2 << 20) + b"\n", "over 1 MiB"
    if kind == 10 and suffix == ".csv":
        rows = b"".join(f"{i * 0.01:.2f},0.1,0\n".encode() for i in range(MAX_TIMELINE_ENTRIES + 5))
        return b"time,vx,vy\n" + rows, "more entries than the cap"
    if kind == 11 and suffix == ".toml":
        return raw + b"x = " + b"[" * 50_000 + b"]" * 50_000 + b"\n", "deep nesting"
    if kind == 12:
        return raw.split(b"\n", 1)[0] + b"\n", "the first line only"
    return raw, "as written"


def make_timeline(rng: np.random.Generator) -> tuple[bytes, str, str]:
    """One fuzzed timeline: its bytes, suffix (``.toml`` or ``.csv``) and what was done to it."""
    entries = _entries(rng)
    suffix = ".csv" if rng.random() < 0.5 else ".toml"
    steps = []
    if suffix == ".csv":
        rows = _csv_rows(entries)
        steps = [_mutate_csv(rows, rng) for _ in range(int(rng.integers(0, 3)))]
        raw = ("\n".join(",".join(row) for row in rows) + "\n").encode()
    else:
        texts = [{k: repr(v) for k, v in e.items()} for e in entries]
        steps = [_mutate_toml(texts, rng) for _ in range(int(rng.integers(0, 3)))]
        raw = _toml_text(texts).encode()
    if rng.random() < 0.45:
        raw, damage = _damage_bytes(raw, rng, suffix)
        steps.append(damage)
    return raw, suffix, f"{suffix[1:]}, {len(entries)} entries: " + ("; ".join(steps) or "valid")


# ------------------------------------------------------------------------------------ campaign files


def _pick(rng: np.random.Generator, values: list[Any]) -> Any:
    """One of ``values`` (of mixed types, which ``rng.choice`` would turn into an array)."""
    return values[int(rng.integers(len(values)))]


def _bad_line(rng: np.random.Generator, line: bytes) -> tuple[bytes, str]:
    kind = int(rng.integers(8))
    if kind == 0:
        return bytes(rng.integers(0, 256, size=40, dtype=np.uint8)) + b"\n", "junk"
    if kind == 1:
        return line[: int(rng.integers(1, len(line) - 1))] + b"\n", "cut short"
    if kind == 2:
        at = int(rng.integers(len(line) - 1))
        return line[:at] + b"\xff" + line[at:], "a non-UTF-8 byte"
    if kind == 3:
        return str(rng.choice(["[1, 2]", "null", "42", '"row"', "{}", ""])).encode() + b"\n", "not a row"
    if kind == 4:
        return b"[" * 100_000 + b"]" * 100_000 + b"\n", "nested deeply"
    if kind == 5:
        return b'{"case_id": "c00000", "pad": "' + b"x" * (2 << 20) + b'"}\n', "longer than a row may be"
    if kind == 6:
        return line.rstrip(b"\n"), "no end of line"
    return b"   \n", "blank"


def _bad_row(rng: np.random.Generator, row: dict[str, Any]) -> tuple[dict[str, Any], str]:
    key = str(rng.choice(sorted(row)))
    kind = int(rng.integers(5))
    if kind == 0:
        return {k: v for k, v in row.items() if k != key}, f"{key} dropped"
    if kind == 1:
        return row | {key: _pick(rng, ["yes", 5, None, [], {}, True])}, f"{key} of a wrong type"
    if kind == 2 and isinstance(row.get("summary"), dict):
        figure = str(rng.choice(["duration_s", "max_com_error_m"]))
        value = float(rng.choice([float("nan"), float("inf"), -1.0]))
        return row | {"summary": row["summary"] | {figure: value}}, f"summary.{figure} = {value}"
    if kind == 3:
        return row | {"seed": int(rng.integers(2, 9)), "index": int(rng.integers(0, 9))}, "another seed/index"
    return row | {"case_id": str(rng.choice(["c99999", "", "../x", "c0000\u0661"])), "extra": 1}, "another id"


def _damage_rows(lines: list[bytes], rng: np.random.Generator) -> tuple[bytes | None, str]:
    """Damaged ``cases.jsonl`` content (``None``: make it a directory); its description."""
    lines = list(lines)
    kind = int(rng.integers(10))
    at = int(rng.integers(len(lines)))
    if kind < 3:
        lines[at], what = _bad_line(rng, lines[at])
    elif kind < 6:
        row, what = _bad_row(rng, json.loads(lines[at]))
        lines[at] = json.dumps(row).encode() + b"\n"
    elif kind == 6:
        lines.insert(at, lines[int(rng.integers(len(lines)))])
        what = "a row duplicated"
    elif kind == 7:
        del lines[at]
        what = "a row dropped"
    elif kind == 8:
        return b"".join(lines).replace(b"\n", b"\r\n"), "CRLF line ends"
    else:
        choice = int(rng.integers(4))
        return [b"\xef\xbb\xbf" + b"".join(lines), b"", b"\n\n\n", None][choice], "the whole file"
    return b"".join(lines), what


def _damage_settings(text: str, rng: np.random.Generator) -> tuple[bytes | None, str]:
    """Damaged ``campaign.json`` content (``None``: make it a directory, ``b"-"``: delete it)."""
    kind = int(rng.integers(9))
    data = json.loads(text)
    if kind == 0:
        return text.encode()[: int(rng.integers(len(text)))], "cut short"
    if kind == 1:
        return bytes(rng.integers(0, 256, size=50, dtype=np.uint8)), "junk"
    if kind == 2:
        return text.encode().replace(b"talos", b"tal\xffos"), "not UTF-8"
    if kind == 3:
        return json.dumps([data]).encode(), "not an object"
    if kind == 4:
        key = str(rng.choice(sorted(data)))
        return json.dumps(data | {key: _pick(rng, ["x", 2, None])}).encode(), f"{key} changed"
    if kind == 5:
        key = str(rng.choice(sorted(data)))
        return json.dumps({k: v for k, v in data.items() if k != key}).encode(), f"{key} dropped"
    if kind == 6:
        return json.dumps(data | {"pad": "x" * (1 << 17)}).encode(), "over its cap"
    if kind == 7:
        return None, "a directory"
    return b"-", "deleted"


def _write(path: Path, content: bytes | None) -> None:
    if path.is_dir():
        shutil.rmtree(path)
    else:
        path.unlink(missing_ok=True)
    if content is None:
        path.mkdir()
    elif content != b"-":
        path.write_bytes(content)


def make_campaign(rng: np.random.Generator, base: Path, out: Path) -> str:
    """A damaged copy ``out`` of the finished campaign ``base``; what was done to it."""
    shutil.copytree(base, out)
    steps = []
    if rng.random() < 0.8:
        content, what = _damage_rows((base / mc.ROWS).read_bytes().splitlines(keepends=True), rng)
        _write(out / mc.ROWS, content)
        steps.append(f"{mc.ROWS}: {what}")
    if rng.random() < 0.3 or not steps:
        content, what = _damage_settings((base / mc.SETTINGS).read_text(), rng)
        _write(out / mc.SETTINGS, content)
        steps.append(f"{mc.SETTINGS}: {what}")
    return "; ".join(steps)


# -------------------------------------------------------------------------------------------- runner


def _check_campaign(report: Report, index: int, what: str, code: int | None, out: Path) -> None:
    """A resumed campaign ends with the summary of its cases; no command leaves a temporary file."""
    if code == 0:
        summary = json.loads((out / mc.SUMMARY).read_text())
        if summary["cases"] != 3:
            report.problems.append(f"campaign file {index:04d} ({what}): summary of {summary['cases']} cases")
    if [p for p in out.rglob("*") if PARTIAL_SUFFIX in p.name]:
        report.problems.append(f"campaign file {index:04d} ({what}): a temporary file left")


def fuzz(files: int, seed: int, timeout: float, keep: Path | None, cache_dir: Path | None = None) -> Report:
    """Run ``files`` fuzzed inputs (even indices timelines, odd ones campaign copies) in ``keep`` (else
    a temporary directory), certifying into ``cache_dir`` (else one of its own)."""
    rng = np.random.default_rng(seed)
    report = Report()
    with tempfile.TemporaryDirectory() as scratch:
        folder = keep or Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        cache = ["--cache-dir", str(cache_dir or folder / "cache")]
        base = folder / "campaign"
        made = run([*CAMPAIGN, "--out", str(base), *cache], timeout * 10)
        if made.code != 0:
            raise SystemExit(f"the campaign to damage did not run: {made.last_line or made.traceback}")
        for index in range(files):
            if index % 2 == 0:
                raw, suffix, what = make_timeline(rng)
                path = folder / f"timeline_{index:04d}{suffix}"
                path.write_bytes(raw)
                argv = ["walk", "--commands", str(path), "--duration", "0.3", "--uncertified-turning", *cache]
                outcome = run(argv, timeout)
                report.add("timeline", index, what, outcome)
            else:
                out = folder / f"campaign_{index:04d}"
                what = make_campaign(rng, base, out)
                outcome = run([*CAMPAIGN, "--out", str(out), "--resume", *cache], timeout)
                report.add("campaign", index, what, outcome)
                _check_campaign(report, index, what, outcome.code, out)
                if keep is None:
                    shutil.rmtree(out, ignore_errors=True)
            print(
                f"{index:04d} {what} -> {outcome.code}: {outcome.last_line[:120]}",
                file=sys.stderr,
                flush=True,
            )
    return report


def main_cli() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--files", type=int, default=500, help="files in all, half of each kind")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per command run")
    parser.add_argument("--keep", type=Path, help="keep the fuzzed files in this directory")
    args = parser.parse_args()
    start = time.perf_counter()
    report = fuzz(args.files, args.seed, args.timeout, args.keep)
    print(
        f"{args.files} files ({args.files - args.files // 2} timelines, {args.files // 2} campaigns), "
        f"seed {args.seed}, {time.perf_counter() - start:.0f} s"
    )
    return print_report(report)


if __name__ == "__main__":
    sys.exit(main_cli())
