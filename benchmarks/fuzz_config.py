"""Fuzz the configuration input: seeded random mutations of a preset's TOML through ``humanoid-srf``.

Each file is a preset (``talos`` or ``hrp2``) with one to three mutations: a key or table dropped, a
value of the wrong type, out-of-range, ``nan``/``inf``, huge (integers beyond a float too), a scaled
number (plausible edits that often still validate), a bad polygon, unicode and control characters
in names and keys, an unknown key, a ``base`` preset named or misnamed, or the whole file replaced by
an empty file, binary junk, truncated or invalid UTF-8 text, duplicated keys, deep nesting.

Every file goes through ``humanoid-srf config --config F`` (validation only) and ``humanoid-srf
verify --config F``; the files that validate also through ``humanoid-srf walk --config F --duration
0.5 --no-cache`` (``--walks K`` keeps the first K of them).  Commands run in this process through
:func:`humanoid_srf.cli.main` with stdout/stderr captured; a *traceback* is an exception escaping
``main`` (other than ``SystemExit``), an *internal error* is ``main``'s last-resort line for an
unexpected exception; both must be zero.  A run longer than ``--timeout`` seconds is stopped (SIGALRM)
and counted apart.

    python3 benchmarks/fuzz_config.py --files 500 --seed 0 [--walks 60] [--keep DIR]
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import copy
import io
import json
import math
import re
import signal
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_srf.cli import main
from humanoid_srf.params import preset

# ------------------------------------------------------------------------------------------ mutations

_WEIRD_STRINGS = [
    "",
    " ",
    "タロス",
    "robot 🤖",
    "\u202eevil",  # right-to-left override
    "\x1b[31mred\x1b[0m",
    "line\nbreak",
    "tab\there",
    "nul\x00byte",
    "\u2028sep",
    "x" * 500,
    "é" * 50,
    "capture_point",
    "rest",
    "0..N",
    "1..N",
    "talos",
]
_WEIRD_NUMBERS = [
    0,
    -1,
    1,
    2,
    -0.0,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    float("nan"),
    float("inf"),
    float("-inf"),
    2**63 - 1,
    -(2**63),
    10**30,
    10**400,
    0.5,
    3,
    1000,
    600,
    17,
    7,
    1e-9,
]


def _leaves(data: dict[str, Any], prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    out: list[tuple[str, ...]] = []
    for key, value in data.items():
        path = (*prefix, key)
        out.append(path)
        if isinstance(value, dict):
            out.extend(_leaves(value, path))
    return out


def _get_parent(data: dict[str, Any], path: tuple[str, ...]) -> dict[str, Any]:
    for key in path[:-1]:
        data = data[key]
    return data


def _weird_value(rng: np.random.Generator) -> Any:
    kind = rng.integers(7)
    if kind == 0:
        return _WEIRD_STRINGS[rng.integers(len(_WEIRD_STRINGS))]
    if kind == 1:
        return bool(rng.integers(2))
    if kind == 2:
        return [_WEIRD_NUMBERS[rng.integers(len(_WEIRD_NUMBERS))] for _ in range(rng.integers(0, 5))]
    if kind == 3:
        return {"x": 1}
    return _WEIRD_NUMBERS[rng.integers(len(_WEIRD_NUMBERS))]


def _bad_polygon(rng: np.random.Generator) -> dict[str, Any]:
    n = int(rng.integers(0, 7))
    choice = rng.integers(8)
    if choice == 0:  # random rows
        return {"A": rng.normal(size=(n, 2)).tolist(), "b": rng.normal(size=n).tolist()}
    if choice == 1:  # mismatched lengths
        return {"A": [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]], "b": [0.1, 0.1, 0.1]}
    if choice == 2:  # empty
        return {"A": [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]], "b": [-0.1, -0.1, 0.1, 0.1]}
    if choice == 3:  # unbounded
        return {"A": [[1.0, 0.0], [0.0, 1.0], [0.0, -1.0]], "b": [0.1, 0.1, 0.1]}
    if choice == 4:  # rows of 3
        return {"A": [[1.0, 0.0, 0.0]] * 4, "b": [0.1] * 4}
    if choice == 5:  # many edges (a fine polygon)
        k = int(rng.choice([8, 63, 64, 65, 200]))
        angles = np.linspace(0, 2 * np.pi, k, endpoint=False)
        return {"A": np.c_[np.cos(angles), np.sin(angles)].tolist(), "b": [0.1] * k}
    if choice == 6:  # strings and nan
        return {"A": [["1", 0], [-1, "nan"], [0, 1], [0, -1]], "b": [0.1, 0.1, float("nan"), 0.1]}
    return {"A": [[1e300, 0.0], [-1e300, 0.0], [0.0, 1e-300], [0.0, -1e-300]], "b": [1e300, 1e300, 1, 1]}


def _mutate(data: dict[str, Any], rng: np.random.Generator) -> str:
    """Apply one mutation to ``data`` in place; returns its description."""
    paths = _leaves(data)
    path = paths[rng.integers(len(paths))]
    parent, key = _get_parent(data, path), path[-1]
    value = parent[key]
    # drop, scale, list edit, polygon/unknown key, base, name, other weird values (x4)
    op = rng.choice(10, p=[0.12, 0.3, 0.08, 0.1, 0.1, 0.06, 0.06, 0.06, 0.06, 0.06])
    where = ".".join(path)
    if op == 0:
        del parent[key]
        return f"drop {where}"
    if op == 1 and isinstance(value, (int, float)) and not isinstance(value, bool):
        factor = float(rng.choice([0.5, 0.9, 0.95, 1.05, 1.1, 1.25, 2.0, -1.0, 0.0, 10.0]))
        parent[key] = type(value)(value * factor) if math.isfinite(value * factor) else value
        return f"scale {where} x{factor}"
    if op == 2 and isinstance(value, list):
        if value and rng.integers(2):
            del value[rng.integers(len(value))]
            return f"shorten {where}"
        value.append(_WEIRD_NUMBERS[rng.integers(len(_WEIRD_NUMBERS))])
        return f"extend {where}"
    if op == 3:
        if path[0] == "robot" and isinstance(data.get("robot"), dict):
            name = str(rng.choice(["sole", "com_region", "step_region"]))
            data["robot"][name] = _bad_polygon(rng)
            return f"bad polygon robot.{name}"
        table, names = data, []
        for part in path:
            if not isinstance(table.get(part), dict):
                break
            table, names = table[part], [*names, part]
        table[str(rng.choice(["colour", "Horizon", "horizon ", "ホライズン"]))] = 1
        return f"unknown key under {'.'.join(names) or 'the top'}"
    if op == 4:
        data["base"] = str(rng.choice(["talos", "hrp2", "asimo", "", "TALOS"])) if rng.integers(4) else 42
        return f"base = {data['base']!r}"
    if op == 5 and "robot" in data and isinstance(data["robot"], dict):
        data["robot"]["name"] = _WEIRD_STRINGS[rng.integers(len(_WEIRD_STRINGS))]
        return "weird robot.name"
    parent[key] = _weird_value(rng)
    return f"weird value {where} = {parent[key]!r:.40}"


# ---------------------------------------------------------------------------------- a tiny TOML writer


def _toml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        return ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=bool(len(value) % 2))  # escaped or raw unicode
    if isinstance(value, list):
        return "[" + ", ".join(_toml_scalar(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {_toml_scalar(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


def to_toml_text(data: dict[str, Any]) -> str:
    lines: list[str] = []

    def emit(table: str, body: dict[str, Any]) -> None:
        if table:
            lines.append(f"\n[{table}]")
        for k, v in body.items():
            if not isinstance(v, dict):
                lines.append(f"{json.dumps(k)} = {_toml_scalar(v)}")
        for k, v in body.items():
            if isinstance(v, dict):
                emit(f"{table}.{json.dumps(k)}" if table else json.dumps(k), v)

    emit("", data)
    return "\n".join(lines) + "\n"


def _junk(rng: np.random.Generator, text: str) -> bytes:
    kind = rng.integers(7)
    if kind == 0:
        return b""
    if kind == 1:
        return bytes(rng.integers(0, 256, size=int(rng.integers(1, 400)), dtype=np.uint8))
    if kind == 2:
        return text[: int(rng.integers(len(text)))].encode()
    if kind == 3:
        raw = bytearray(text.encode())
        raw[int(rng.integers(len(raw)))] = 0xFF
        return bytes(raw)
    if kind == 4:
        return (text + "\n[mpc]\nhorizon = 16\n").encode()  # duplicated table
    if kind == 5:
        depth = int(rng.choice([10, 1000, 100000]))
        return (text + "\nx = " + "[" * depth + "]" * depth + "\n").encode()
    return "\ufeff".encode() + text.encode()  # a byte-order mark


def make_file(rng: np.random.Generator) -> tuple[bytes, str]:
    """One fuzzed configuration file: its bytes and a description of the mutations."""
    name = str(rng.choice(["talos", "hrp2"]))
    data = copy.deepcopy(preset(name).to_dict())
    if rng.random() < 0.12:
        return _junk(rng, to_toml_text(data)), f"{name}: junk"
    if rng.random() < 0.2:  # plausible edits: a base preset, some keys left to it, a number nudged
        data["base"] = name
        steps = [f"base = {name!r}"]
        for _ in range(int(rng.integers(1, 4))):
            paths = [p for p in _leaves(data) if p != ("base",)]
            path = paths[rng.integers(len(paths))]
            del _get_parent(data, path)[path[-1]]
            steps.append(f"drop {'.'.join(path)}")
        if "robot" in data and "com_height" in data["robot"]:
            data["robot"]["com_height"] *= float(rng.uniform(0.9, 1.1))
            steps.append("nudge robot.com_height")
        return to_toml_text(data).encode(), f"{name}: " + "; ".join(steps)
    steps = [_mutate(data, rng) for _ in range(int(rng.integers(1, 4)))]
    return to_toml_text(data).encode(), f"{name}: " + "; ".join(steps)


# -------------------------------------------------------------------------------------------- runner


class FuzzTimeout(BaseException):
    """Raised by SIGALRM when a run exceeds its time limit (a BaseException: main does not catch it)."""


@dataclass
class Outcome:
    code: int | None
    seconds: float
    traceback: str = ""
    internal_error: str = ""
    timeout: bool = False
    last_line: str = ""
    why: str = ""  # for exit 1: refused / fell / fails / error ... (see _why)


def run(argv: list[str], timeout: float) -> Outcome:
    """``main(argv)`` with its output captured; an exception escaping it is a traceback."""
    out, err = io.StringIO(), io.StringIO()

    def alarm(signum: int, frame: Any) -> None:
        raise FuzzTimeout

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, timeout)
    start = time.perf_counter()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
        result = Outcome(code, time.perf_counter() - start)
    except SystemExit as exit_:
        result = Outcome(int(exit_.code or 0), time.perf_counter() - start)
    except FuzzTimeout:
        result = Outcome(None, time.perf_counter() - start, timeout=True)
    except BaseException:
        result = Outcome(None, time.perf_counter() - start, traceback=traceback.format_exc())
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    lines = err.getvalue().strip().splitlines()
    result.last_line = lines[-1] if lines else ""
    if result.code == 1:
        result.why = _why(out.getvalue(), err.getvalue())
    if "internal error" in err.getvalue():
        result.internal_error = result.last_line
    return result


def _why(out: str, err: str) -> str:
    """Why a command exited 1: the walk refused, fell, hit an infeasible MPC; the certificate's first
    failing verdict (``fails``, ``refused``, ``error``, ``unbounded``, ``empty``)."""
    if "refusing to walk" in err:
        return "refused"
    if "fell: True" in out or "fell: True" in err:
        return "fell"
    if "MPC infeasible" in err:
        return "MPC infeasible"
    verdict = re.search(r"first failure: \S+ \S+: (\w+)", out)
    if verdict:
        return verdict.group(1)
    return "other: " + (err.strip().splitlines() or [""])[-1][:80]


@dataclass
class Report:
    codes: dict[str, collections.Counter] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)
    reasons: dict[str, collections.Counter] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)

    def add(self, command: str, index: int, what: str, outcome: Outcome) -> None:
        key = "timeout" if outcome.timeout else ("traceback" if outcome.traceback else str(outcome.code))
        self.codes.setdefault(command, collections.Counter())[key] += 1
        if outcome.why:
            self.reasons.setdefault(command, collections.Counter())[outcome.why] += 1
        self.seconds[command] = self.seconds.get(command, 0.0) + outcome.seconds
        if outcome.traceback or outcome.internal_error or outcome.timeout:
            detail = outcome.traceback.strip().splitlines()[-1] if outcome.traceback else outcome.last_line
            self.problems.append(f"{command} file {index:04d} ({what}): {key}: {detail}")
        elif outcome.code == 2 and not outcome.last_line.startswith("humanoid-srf: error:"):
            self.problems.append(f"{command} file {index:04d} ({what}): exit 2 without a one-line error")


def fuzz(files: int, seed: int, walks: int | None, timeout: float, keep: Path | None) -> Report:
    rng = np.random.default_rng(seed)
    report = Report()
    walked = 0
    with tempfile.TemporaryDirectory() as scratch:
        folder = keep or Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        for index in range(files):
            raw, what = make_file(rng)
            path = folder / f"fuzz_{index:04d}.toml"
            path.write_bytes(raw)
            checked = run(["config", "--config", str(path)], timeout)
            report.add("config", index, what, checked)
            report.add("verify", index, what, run(["verify", "--config", str(path)], timeout))
            if checked.code == 0 and (walks is None or walked < walks):
                walked += 1
                argv = ["walk", "--config", str(path), "--duration", "0.5", "--no-cache"]
                report.add("walk", index, what, run(argv, timeout))
            print(f"{index:04d} {what} -> {checked.code}: {checked.last_line}", file=sys.stderr, flush=True)
    return report


def main_cli() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--files", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--walks", type=int, help="walk at most this many of the valid files (default all)")
    parser.add_argument("--timeout", type=float, default=180.0, help="seconds per command run")
    parser.add_argument("--keep", type=Path, help="keep the fuzzed files in this directory")
    args = parser.parse_args()
    start = time.perf_counter()
    report = fuzz(args.files, args.seed, args.walks, args.timeout, args.keep)
    print(f"{args.files} files, seed {args.seed}, {time.perf_counter() - start:.0f} s")
    return print_report(report)


def print_report(report: Report) -> int:
    """The table of a fuzz run (runs and exit codes per command, the reasons of exit 1, every
    problem); returns the exit code of the run: 1 when there was a problem."""
    for command, counts in report.codes.items():
        runs = sum(counts.values())
        by_code = ", ".join(f"exit {k}: {v}" for k, v in sorted(counts.items()))
        print(f"  {command:<9} {runs:4d} runs ({report.seconds[command]:.0f} s): {by_code}")
        if command in report.reasons:
            why = ", ".join(f"{k} {v}" for k, v in report.reasons[command].most_common())
            print(f"            exit 1: {why}")
    print(
        f"  problems (tracebacks, internal errors, timeouts, exit 2 without one line): {len(report.problems)}"
    )
    for line in report.problems:
        print(f"    {line}")
    return 1 if report.problems else 0


if __name__ == "__main__":
    sys.exit(main_cli())
