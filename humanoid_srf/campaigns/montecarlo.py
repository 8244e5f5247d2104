"""The Monte Carlo campaign (``humanoid-srf campaign``, ``docs/campaigns.md``): many short walks
of the robot under random commands, model errors and (optionally) pushes, and how often it falls.

**Cases.**  Case ``i`` of a campaign of seed ``s`` draws everything from
``numpy.random.default_rng(SeedSequence(s, spawn_key=(i,)))``, in this order (:func:`draw_case`):

* a command timeline inside the command envelope (:func:`~humanoid_srf.walking.commands.random_timeline`,
  each command held 3-5 s);
* the model errors (:class:`~humanoid_srf.walking.model_errors.ModelErrors`): a payload of
  U(0, 10) kg on the torso at an offset x, y in U(-0.1, 0.1) m, z in U(0, 0.3) m; link masses
  scaled by U(0.9, 1.1); floor friction U(0.4, 1.0); actuator gains scaled by U(0.8, 1.2); CoM
  velocity noise of standard deviation U(0, 0.03) m/s (its own seed drawn too); one control period of
  latency with probability 1/2;
* with ``pushes``, one push of 0.1 s on the pelvis at a time U(0.5, duration - 0.5) s (at least
  0.5 s), in a direction U(0, 360) deg, of impulse U(0, 30) N s.

A case is therefore the same whatever the number of workers and whichever cases ran before it.

**Rows** (``cases.jsonl``, one JSON object per line, appended and flushed as each case finishes):
``case_id``, ``index``, ``seed``, ``parameters`` (``commands``, ``model_errors``, ``pushes``),
``fell``, ``fall_reason``, ``summary`` (the walk summary), ``seconds``, ``error`` (a case that raised:
not a fall, run again by ``--resume``), ``replay`` (the ``humanoid-srf walk`` command that walks it
again).  The last row of a case id wins.  ``--resume`` keeps every valid row and drops, saying which
line and why, each line that is not one (:func:`read_rows`): its case runs again.

**Summary** (:func:`summarize`): the fall rate over the cases that ran and its 95 % Wilson interval,
the fall rate per factor in :data:`BINS` equal bins of the factor's range (latency: off / on), and the
:data:`WORST` worst cases (falls first, earliest first; then the largest CoM tracking error).
"""

from __future__ import annotations

import json
import math
import os
import shlex
import time
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_srf.atomic_io import atomic_open, atomic_write_text
from humanoid_srf.executor import CaseFailure, Engine, run_cases
from humanoid_srf.input_io import InputFileError, Line, read_lines, read_text, size_text
from humanoid_srf.params import ConfigError, WalkingConfig
from humanoid_srf.walking.commands import CommandTimeline, random_timeline
from humanoid_srf.walking.model_errors import ModelErrors
from humanoid_srf.walking.settings import Push, WalkSettings

#: Ranges the model errors are drawn from (module docstring).
PAYLOAD_KG = (0.0, 10.0)
PAYLOAD_OFFSET_M = ((-0.1, 0.1), (-0.1, 0.1), (0.0, 0.3))
MASS_SCALE = (0.9, 1.1)
FRICTION = (0.4, 1.0)
GAIN_SCALE = (0.8, 1.2)
VELOCITY_NOISE_MPS = (0.0, 0.03)
LATENCY_PROBABILITY = 0.5
PUSH_DURATION_S = 0.1
PUSH_IMPULSE_NS = (0.0, 30.0)
#: Bins per numeric factor, and how many worst cases the summary lists.
BINS = 4
WORST = 5
#: z of the 95 % two-sided normal interval.
Z95 = 1.959963984540054
ROWS = "cases.jsonl"
SUMMARY = "summary.json"
SETTINGS = "campaign.json"
#: Longest line of ``cases.jsonl`` read (a row is a few kB: a walk summary); a longer one is dropped.
MAX_ROW_BYTES = 1 << 20
#: Largest ``campaign.json`` read (it holds six settings).
MAX_SETTINGS_BYTES = 1 << 16


@dataclass(frozen=True)
class MonteCarloCase:
    """One walk of a campaign: everything it needs (a case of :func:`humanoid_srf.executor.run_cases`)."""

    case_id: str
    index: int
    seed: int
    config: WalkingConfig
    duration: float
    commands: CommandTimeline
    model_errors: ModelErrors
    pushes: tuple[Push, ...] = ()

    def settings(self, **overrides: Any) -> WalkSettings:
        """The walk settings of this case (its duration, commands, pushes and model errors), with
        ``overrides`` of other :class:`~humanoid_srf.walking.settings.WalkSettings` fields."""
        return WalkSettings(
            duration=self.duration,
            commands=self.commands,
            pushes=self.pushes,
            model_errors=self.model_errors,
            **overrides,
        )

    def parameters(self) -> dict[str, Any]:
        return {
            "commands": [[e.time, e.vx, e.vy] for e in self.commands.entries],
            "model_errors": asdict(self.model_errors),
            "pushes": [
                {"time_s": p.time, "force_N": list(p.force), "duration_s": p.duration} for p in self.pushes
            ],
        }


def case_id(index: int) -> str:
    return f"c{index:05d}"


def draw_case(
    config: WalkingConfig, envelope: Any, seed: int, index: int, duration: float, pushes: bool
) -> MonteCarloCase:
    """Case ``index`` of the campaign of ``seed`` (module docstring: what is drawn, in which order)."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))
    commands = random_timeline(envelope, duration, rng)
    offset = tuple(round(float(rng.uniform(*bounds)), 6) for bounds in PAYLOAD_OFFSET_M)
    errors = ModelErrors(
        payload_mass=round(float(rng.uniform(*PAYLOAD_KG)), 6),
        payload_offset=offset,  # type: ignore[arg-type]
        mass_scale=round(float(rng.uniform(*MASS_SCALE)), 6),
        friction=round(float(rng.uniform(*FRICTION)), 6),
        gain_scale=round(float(rng.uniform(*GAIN_SCALE)), 6),
        velocity_noise=round(float(rng.uniform(*VELOCITY_NOISE_MPS)), 6),
        noise_seed=int(rng.integers(2**31)),
        latency=bool(rng.random() < LATENCY_PROBABILITY),
    )
    drawn: tuple[Push, ...] = ()
    if pushes:
        at = round(float(rng.uniform(0.5, max(0.5, duration - 0.5))), 2)
        angle = float(rng.uniform(0.0, 2 * math.pi))
        force = float(rng.uniform(*PUSH_IMPULSE_NS)) / PUSH_DURATION_S
        drawn = (
            Push(at, (round(force * math.cos(angle), 3), round(force * math.sin(angle), 3)), PUSH_DURATION_S),
        )
    return MonteCarloCase(case_id(index), index, seed, config, duration, commands, errors, drawn)


def draw_cases(
    config: WalkingConfig, cases: int, seed: int, duration: float, pushes: bool
) -> list[MonteCarloCase]:
    from humanoid_srf.envelope import command_envelope

    envelope = command_envelope(config)
    return [draw_case(config, envelope, seed, i, duration, pushes) for i in range(cases)]


def run_case(case: MonteCarloCase) -> dict[str, Any]:
    """Walk one case (no certificate gate: the campaign certifies once); returns its row fields."""
    from humanoid_srf.walking.loop import walk

    started = time.perf_counter()
    summary = walk(case.config, case.settings())
    if summary.interrupted:  # stopped mid-walk: not a result (``--resume`` runs it again)
        raise KeyboardInterrupt("interrupted")
    return {
        "fell": summary.fell,
        "fall_reason": summary.fall_reason,
        "summary": summary.to_dict(),
        "seconds": round(time.perf_counter() - started, 3),
    }


# ---------------------------------------------------------------------------------------- replays


def timeline_path(out: Path, case: MonteCarloCase) -> Path:
    return out / "timelines" / f"{case.case_id}.toml"


def replay_command(case: MonteCarloCase, config_path: Path, timeline: Path) -> str:
    """The ``humanoid-srf walk`` command that walks ``case`` again (same outcome)."""
    e = case.model_errors
    words = ["humanoid-srf", "walk", "--config", str(config_path), "--duration", f"{case.duration!r}"]
    words += ["--commands", str(timeline), "--payload", repr(e.payload_mass)]
    offset = ",".join(map(repr, e.payload_offset))  # ``=``: a value may start with "-"
    words += [f"--payload-offset={offset}", "--payload-body", e.payload_body]
    words += ["--mass-scale", repr(e.mass_scale), "--gain-scale", repr(e.gain_scale)]
    if e.friction is not None:
        words += ["--friction", repr(e.friction)]
    words += ["--velocity-noise", repr(e.velocity_noise), "--noise-seed", str(e.noise_seed)]
    if e.latency:
        words.append("--latency")
    for p in case.pushes:
        words.append(f"--push={p.time!r},{p.force[0]!r},{p.force[1]!r},{p.duration!r}")
    return shlex.join(words)


# --------------------------------------------------------------------------------------- the rows


@dataclass
class Rows:
    """The rows of ``cases.jsonl`` as :func:`read_rows` found them.

    Attributes:
        by_id: the valid rows by case id (the last one of an id wins).
        lines: the valid lines, in the file's order (each with its end of line).
        dropped: one ``"line N: why"`` per line that is not a valid row of this campaign.
        rewrite: the file must be rewritten with :attr:`lines` before rows are appended (a line
            was dropped, or the last one lacks its end of line).
    """

    by_id: dict[str, dict[str, Any]]
    lines: list[bytes]
    dropped: list[str]
    rewrite: bool = False


def read_rows(path: Path, cases: Iterable[MonteCarloCase] = ()) -> Rows:
    """The rows of ``cases.jsonl``, read one line at a time (each at most :data:`MAX_ROW_BYTES`).

    A line is dropped, and said in :attr:`Rows.dropped`, when it is not UTF-8, not JSON, not a row
    (:func:`row_problem`) or, for the case ids of ``cases``, the row of another campaign's case (its
    seed, index or parameters differ); every valid line is kept, wherever the bad ones are.  A last
    line cut short (an interrupted write) is dropped the same way unless it is a whole row.

    Raises:
        InputFileError: ``path`` is a directory or cannot be read.
    """
    expected = {c.case_id: c for c in cases}
    rows = Rows({}, [], [])
    for line in read_lines(path, MAX_ROW_BYTES):
        row, problem = _parse_row(line)
        if not problem:
            problem = row_problem(row, expected.get(row["case_id"]))
        rows.rewrite |= bool(problem) or not line.ended
        if problem or line.data is None:  # a line without data has a problem (_parse_row)
            rows.dropped.append(f"line {line.number}: {problem}")
            continue
        rows.by_id[row["case_id"]] = row
        rows.lines.append(line.data if line.ended else line.data + b"\n")
    return rows


def _parse_row(line: Line) -> tuple[Any, str]:
    """The JSON value of one line of ``cases.jsonl``, or why it has none."""
    if line.data is None:
        return None, f"longer than {size_text(MAX_ROW_BYTES)} (MAX_ROW_BYTES)"
    try:
        text = line.data.decode("utf-8")
    except UnicodeDecodeError as error:
        return None, f"not UTF-8 (byte 0x{line.data[error.start]:02x} at column {error.start + 1})"
    try:
        row = json.loads(text)
    except json.JSONDecodeError as error:
        cut = "" if line.ended else "; cut short"
        return None, f"not JSON (column {error.colno}: {error.msg}){cut}"
    except RecursionError:
        return None, "not JSON (nested too deeply)"
    if not isinstance(row, dict) or not isinstance(row.get("case_id"), str):
        return None, "not a row (a JSON object with a case_id)"
    return row, ""


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def row_problem(row: dict[str, Any], case: MonteCarloCase | None = None) -> str:
    """Why ``row`` is not a row the campaign can use ("" when it is): a field missing or of the wrong
    type (``error``; for a result ``fell``, ``fall_reason``, ``replay``, ``parameters`` and the
    ``summary`` figures the summary reads), or, given the ``case`` of its id, another campaign's row."""
    cid = row["case_id"]
    if not isinstance(row.get("error"), str):
        return f"{cid}: no error field"
    if case is not None:
        if row.get("seed") != case.seed or row.get("index") != case.index:
            return f"{cid}: the row of seed {row.get('seed')!r}, this campaign's is {case.seed}"
        if row.get("parameters") != json.loads(json.dumps(case.parameters())):
            return f"{cid}: its parameters are not those of this campaign's case {cid}"
    if row["error"]:
        return ""  # a case that raised: kept, and run again
    for field, kind in (("fell", bool), ("fall_reason", str), ("replay", str), ("parameters", dict)):
        if not isinstance(row.get(field), kind):
            return f"{cid}: {field} missing or not a {kind.__name__}"
    summary = row.get("summary")
    for field in ("duration_s", "max_com_error_m"):
        if not (isinstance(summary, dict) and _is_number(summary.get(field))):
            return f"{cid}: summary.{field} missing or not a finite number"
    return ""


def keep_valid_rows(path: Path, rows: Rows) -> None:
    """Rewrite ``path`` (atomically) with the valid lines of ``rows`` alone when some were dropped or
    the last one lacks its end of line (:attr:`Rows.rewrite`), so that the rows appended next follow
    whole lines."""
    if rows.rewrite:
        with atomic_open(path, "wb") as fh:
            fh.writelines(rows.lines)


def finished(rows: dict[str, dict[str, Any]]) -> set[str]:
    """Case ids with a result (not an error)."""
    return {cid for cid, row in rows.items() if not row.get("error")}


def _row(case: MonteCarloCase, outcome: dict[str, Any] | CaseFailure, replay: str) -> dict[str, Any]:
    row: dict[str, Any] = {"case_id": case.case_id, "index": case.index, "seed": case.seed}
    row["parameters"] = case.parameters()
    if isinstance(outcome, CaseFailure):
        row |= {"fell": None, "fall_reason": "", "summary": None, "seconds": 0.0, "error": outcome.error}
    else:
        row |= outcome | {"error": ""}
    row["replay"] = replay
    return row


def run_campaign(
    cases: list[MonteCarloCase],
    out: Path,
    config_path: Path,
    workers: Engine = 1,
    progress: Callable[[int, int, dict[str, Any]], None] | None = None,
    existing: Rows | None = None,
) -> dict[str, dict[str, Any]]:
    """Run the cases not yet finished in ``out/cases.jsonl`` (``existing``: its rows as read by
    :func:`read_rows` for these cases, else read here; the invalid lines are removed from the file),
    appending one flushed row per case as it finishes (in completion order: :func:`summarize`
    sorts); returns every row of the file by case id.  ``workers``: local processes or a
    :class:`~humanoid_srf.executor.RayEngine`.  The caller certifies first (the gate)."""
    path = out / ROWS
    existing = existing if existing is not None else read_rows(path, cases)
    keep_valid_rows(path, existing)
    rows = dict(existing.by_id)
    done = finished(rows)
    todo = [c for c in cases if c.case_id not in done]
    for case in todo:
        timeline = timeline_path(out, case)
        timeline.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(timeline, case.commands.to_toml())
    with open(path, "a") as fh:
        for count, (case, outcome) in enumerate(run_cases(run_case, todo, workers), start=1):
            row = _row(case, outcome, replay_command(case, config_path, timeline_path(out, case)))
            fh.write(json.dumps(row) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
            rows[case.case_id] = row
            if progress is not None:
                progress(count, len(todo), row)
    return rows


# ------------------------------------------------------------------------------------- statistics


def wilson(falls: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a proportion ``falls / n`` ((0, 1) when n = 0)."""
    if n == 0:
        return 0.0, 1.0
    p = falls / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def _rate(fell: list[bool]) -> dict[str, Any]:
    low, high = wilson(sum(fell), len(fell))
    rate = sum(fell) / len(fell) if fell else None
    return {"cases": len(fell), "falls": sum(fell), "fall_rate": rate, "wilson95": [low, high]}


def _speed(params: dict[str, Any]) -> float:
    return max(math.hypot(vx, vy) for _, vx, vy in params["commands"])


def _impulse(params: dict[str, Any]) -> float:
    return sum(math.hypot(*p["force_N"]) * p["duration_s"] for p in params["pushes"])


#: Numeric factors: name -> (value of a row's parameters, range binned).
FACTORS: dict[str, tuple[Callable[[dict[str, Any]], float], tuple[float, float]]] = {
    "payload_kg": (lambda p: p["model_errors"]["payload_mass"], PAYLOAD_KG),
    "mass_scale": (lambda p: p["model_errors"]["mass_scale"], MASS_SCALE),
    "friction": (lambda p: p["model_errors"]["friction"], FRICTION),
    "gain_scale": (lambda p: p["model_errors"]["gain_scale"], GAIN_SCALE),
    "velocity_noise_mps": (lambda p: p["model_errors"]["velocity_noise"], VELOCITY_NOISE_MPS),
    "command_speed_mps": (_speed, (0.0, 0.5)),
    "push_impulse_Ns": (_impulse, PUSH_IMPULSE_NS),
}


def per_factor(rows: list[dict[str, Any]], bins: int = BINS) -> dict[str, list[dict[str, Any]]]:
    """The fall rate per factor: ``bins`` equal bins of its range (values past it go to the end bins)."""
    table: dict[str, list[dict[str, Any]]] = {}
    for name, (value, (low, high)) in FACTORS.items():
        edges = np.linspace(low, high, bins + 1)
        groups: list[list[bool]] = [[] for _ in range(bins)]
        for row in rows:
            x = value(row["parameters"])
            groups[min(bins - 1, max(0, int(np.searchsorted(edges, x, side="right")) - 1))].append(
                row["fell"]
            )
        table[name] = [
            {"range": [float(edges[i]), float(edges[i + 1])]} | _rate(g) for i, g in enumerate(groups)
        ]
    latency = [
        [r["fell"] for r in rows if r["parameters"]["model_errors"]["latency"] is on] for on in (False, True)
    ]
    table["latency"] = [{"value": on} | _rate(g) for on, g in zip((False, True), latency, strict=True)]
    return table


def _severity(row: dict[str, Any]) -> tuple[Any, ...]:
    summary = row["summary"]
    return (
        not row["fell"],
        summary["duration_s"] if row["fell"] else 0.0,
        -summary["max_com_error_m"],
        row["case_id"],
    )


def coverage_summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """How many cases the robust certificate covered: the cases (falls included) whose every walking
    sample's one-step error stayed inside D, their share with its 95 % Wilson interval, the samples
    outside per coordinate summed over the cases, and the coordinate most often outside
    (:mod:`humanoid_srf.walking.coverage`)."""
    inside = [r["summary"].get("samples_outside_disturbance", 0) == 0 for r in rows]
    low, high = wilson(sum(inside), len(inside))
    by_coordinate: dict[str, int] = {}
    for row in rows:
        for name, n in row["summary"].get("outside_by_coordinate", {}).items():
            by_coordinate[name] = by_coordinate.get(name, 0) + n
    samples = sum(r["summary"].get("samples", 0) for r in rows)
    outside = sum(r["summary"].get("samples_outside_disturbance", 0) for r in rows)
    worst = max(by_coordinate, key=lambda name: by_coordinate[name]) if outside else ""
    return {
        "cases_inside": sum(inside),
        "share_inside": sum(inside) / len(inside) if inside else None,
        "wilson95": [low, high],
        "samples": samples,
        "samples_outside": outside,
        "outside_by_coordinate": by_coordinate,
        "worst_coordinate": worst,
    }


def summarize(rows: Iterable[dict[str, Any]], settings: dict[str, Any]) -> dict[str, Any]:
    """The campaign summary (``summary.json``) of the rows that have a result."""
    rows = sorted(rows, key=lambda r: r["case_id"])
    ran = [r for r in rows if not r.get("error")]
    worst = sorted(ran, key=_severity)[:WORST]
    return {
        "settings": settings,
        "errors": len(rows) - len(ran),
        **_rate([r["fell"] for r in ran]),
        "coverage": coverage_summary(ran),
        "per_factor": per_factor(ran),
        "worst": [
            {
                "case_id": r["case_id"],
                "fell": r["fell"],
                "fall_reason": r["fall_reason"],
                "duration_s": r["summary"]["duration_s"],
                "max_com_error_m": r["summary"]["max_com_error_m"],
                "parameters": r["parameters"],
                "replay": r["replay"],
            }
            for r in worst
        ],
    }


def check_settings(out: Path, settings: dict[str, Any], resume: bool) -> None:
    """Refuse to mix campaigns in one directory: without ``resume`` the directory must hold no row;
    with it, the stored settings (but ``cases``) must be these.  A ``campaign.json`` that cannot be
    read (not UTF-8, not JSON: cut short, not an object, too large) is refused too, naming it: it is
    what tells whose rows the directory holds.

    Raises:
        ConfigError: ``--out`` holds rows without ``resume``; ``--resume`` with other settings or an
            unreadable ``campaign.json`` (exit 2).
    """
    stored = out / SETTINGS
    rows = out / ROWS
    if not resume:
        if rows.exists() and (rows.is_dir() or rows.stat().st_size > 0):
            raise ConfigError(
                "--out", f"{str(out)!r} already holds {ROWS}: pass --resume or another directory"
            )
        return
    if not stored.exists():
        return
    previous = _read_settings(stored)
    for key, value in settings.items():
        if key != "cases" and previous.get(key) != value:
            raise ConfigError(
                "--resume",
                f"{key} was {previous.get(key)!r} in {str(stored)!r}, now {value!r}: another campaign",
            )


def _read_settings(stored: Path) -> dict[str, Any]:
    """The settings in ``campaign.json`` (``ConfigError`` naming the file and the fix otherwise)."""
    fix = "restore it, or run the campaign in another directory"
    try:
        data = json.loads(read_text(stored, MAX_SETTINGS_BYTES))
    except InputFileError as error:
        raise ConfigError("--resume", f"{error.reason}; it records the campaign's settings: {fix}") from None
    except json.JSONDecodeError as error:
        raise ConfigError(
            "--resume", f"{str(stored)!r} is not valid JSON ({error.msg}: cut short?); {fix}"
        ) from None
    except RecursionError:
        raise ConfigError(
            "--resume", f"{str(stored)!r} is not valid JSON (nested too deeply); {fix}"
        ) from None
    if not isinstance(data, dict):
        raise ConfigError("--resume", f"{str(stored)!r} is not a JSON object of settings; {fix}")
    return data


__all__ = [
    "BINS",
    "FACTORS",
    "MAX_ROW_BYTES",
    "MAX_SETTINGS_BYTES",
    "WORST",
    "MonteCarloCase",
    "Rows",
    "check_settings",
    "draw_case",
    "draw_cases",
    "finished",
    "keep_valid_rows",
    "per_factor",
    "read_rows",
    "replay_command",
    "row_problem",
    "run_campaign",
    "run_case",
    "summarize",
    "wilson",
]
