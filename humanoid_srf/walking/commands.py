"""Command timelines: piecewise-constant CoM velocity commands with a linear ramp between entries.

A timeline is a list of entries ``(time, vx, vy[, yaw_rate])`` -- from ``time`` [s of walking] on,
command ``(vx, vy)`` [m/s, in the frame of the support foot] and ``yaw_rate`` [rad/s, counter-clockwise;
optional, default 0].  The velocity ramps; the yaw rate steps to each entry's value
(:meth:`CommandTimeline.yaw_at`): the yaw schedule already moves the yaw increment of each step by at
most one level of Theta (:mod:`humanoid_srf.yaw`), so a ramp of the command would only delay a turn.

Semantics of :meth:`CommandTimeline.at`: the walk starts from rest (value 0).  At entry ``i`` (time
``t_i``, value ``v_i``) the command ramps linearly from ``p_i``, the value in force at ``t_i`` (the
continuous value: it may be mid-ramp), to ``v_i`` over ``ramp`` seconds::

    at(t) = p_i + min(1, (t - t_i) / ramp) (v_i - p_i)      for t in [t_i, t_{i+1})

``ramp = 0`` means a step.  The command is continuous (``ramp > 0``), and with the first entry at 0 and
``p_0 = 0`` a constant timeline gives exactly the floats ``min(1, t / ramp) * (vx, vy)`` of the constant
command.  Saturated by a :class:`~humanoid_srf.envelope.CommandEnvelope`, every entry lies in the walk
polygon, and so does every ramp value: the polygon is convex and a ramp value is a convex combination
of two of its points.

Files (:meth:`CommandTimeline.load`), by suffix:

* TOML (``.toml``): an array of tables ``[[command]]`` with ``time``, ``vx``, ``vy`` and optionally
  ``yaw_rate``;
* CSV (``.csv``): a header naming the columns ``time,vx,vy[,yaw_rate]`` (any order), one entry per
  line; blank lines and lines starting with ``#`` are skipped.

A file is at most :data:`MAX_TIMELINE_BYTES` (1 MiB) of UTF-8 text (a leading byte-order mark, as
spreadsheet programs write, is dropped) with at most :data:`MAX_TIMELINE_ENTRIES` (10 000) entries.
Times are >= 0 and strictly increasing; all values finite.  A file whose first entry comes after 0 s
stands still until then: the entry ``(0, 0, 0)`` is implied (the walk starts from rest anyway).  Any
other malformed input raises :class:`~humanoid_srf.params.ConfigError` naming the file, the entry (or
line) and the field.

Pure numpy: no MuJoCo, no Pinocchio.
"""

from __future__ import annotations

import bisect
import csv
import functools
import io
import itertools
import math
import numbers
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_srf.envelope import CommandEnvelope
from humanoid_srf.input_io import InputFileError, read_text
from humanoid_srf.params import ConfigError
from humanoid_srf.tolerances import TIME_TOL

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: Largest timeline file read, and most entries in it (a command every 0.1 s for 1000 s; a timeline
#: of 1e6 rows took 41 s and 1.4 GB to load).
MAX_TIMELINE_BYTES = 1 << 20
MAX_TIMELINE_ENTRIES = 10_000
#: The columns / keys of an entry: required ones, then the optional one.
REQUIRED_FIELDS = ("time", "vx", "vy")
OPTIONAL_FIELDS = ("yaw_rate",)


@dataclass(frozen=True)
class CommandEntry:
    """From ``time`` [s of walking] on, command ``(vx, vy)`` [m/s] and ``yaw_rate`` [rad/s]."""

    time: float
    vx: float
    vy: float
    yaw_rate: float = 0.0

    @property
    def velocity(self) -> np.ndarray:
        return np.array([self.vx, self.vy])


@dataclass(frozen=True)
class CommandTimeline:
    """A piecewise-constant velocity command with a linear ramp between entries (module docstring).

    Attributes:
        entries: sorted by strictly increasing time, the first at time 0.
        ramp: duration [s] of the linear ramp from the value in force to each new entry's value
            (0: steps).
    """

    entries: tuple[CommandEntry, ...]
    ramp: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "entries", tuple(self.entries))
        _check_timeline(self.entries, self.ramp, "commands")

    @functools.cached_property
    def _starts(self) -> tuple[np.ndarray, ...]:
        """``p_i``: the velocity (vx, vy) in force when entry i arrives (computed once)."""
        starts = [np.zeros(2)]
        for previous, entry in itertools.pairwise(self.entries):
            starts.append(_ramped(starts[-1], previous, entry.time, self.ramp))
        return tuple(starts)

    @functools.cached_property
    def _times(self) -> list[float]:
        """The entries' times, for the bisection of :meth:`index` (computed once)."""
        return [e.time for e in self.entries]

    @classmethod
    def constant(cls, vx: float, vy: float, ramp: float = 1.0, yaw_rate: float = 0.0) -> CommandTimeline:
        """One entry at 0: the constant command ``(vx, vy, yaw_rate)``, reached after ``ramp`` seconds."""
        return cls((CommandEntry(0.0, float(vx), float(vy), float(yaw_rate)),), ramp)

    @classmethod
    def load(cls, path: Path, ramp: float = 1.0) -> CommandTimeline:
        """Read a TOML (``.toml``) or CSV (``.csv``) timeline; ``ConfigError`` naming the file, entry
        and field on bad input (module docstring)."""
        path = Path(path)
        if path.suffix not in (".toml", ".csv"):
            raise ConfigError(f"{path}", "a command timeline is a .toml or .csv file")
        try:
            text = read_text(path, MAX_TIMELINE_BYTES)
        except InputFileError as error:
            raise ConfigError("commands", error.reason) from None
        entries = _parse_toml(text, path) if path.suffix == ".toml" else _parse_csv(text, path)
        if not entries:
            raise ConfigError(f"{path}", "no command entry (an empty timeline)")
        for (where, entry), (later_where, later) in itertools.pairwise(entries):
            if later.time <= entry.time:
                kind = "duplicate" if later.time == entry.time else "unsorted"
                before = where.rsplit(": ", 1)[-1]
                raise ConfigError(
                    f"{later_where}, time",
                    f"{kind} time {later.time} s after {entry.time} s ({before}): "
                    "times must increase strictly",
                )
        timeline = [entry for _, entry in entries]
        if timeline[0].time > 0.0:
            timeline.insert(0, CommandEntry(0.0, 0.0, 0.0))  # stand still until the first entry
        return cls(tuple(timeline), ramp)

    def at(self, t: float) -> np.ndarray:
        """The command ``(vx, vy)`` [m/s] at walking time ``t`` [s] (zero before 0)."""
        i = self._index(t)
        return np.zeros(2) if i < 0 else _ramped(self._starts[i], self.entries[i], t, self.ramp)

    def yaw_at(self, t: float) -> float:
        """The yaw-rate command [rad/s] at walking time ``t`` [s] (zero before 0): the value of the
        entry in force, not ramped (module docstring)."""
        i = self._index(t)
        return 0.0 if i < 0 else self.entries[i].yaw_rate

    def _index(self, t: float) -> int:
        """The entry in force at ``t`` (-1 before the first)."""
        return bisect.bisect_right(self._times, t + TIME_TOL) - 1

    def saturated(self, envelope: CommandEnvelope) -> tuple[CommandTimeline, bool]:
        """Every entry saturated by ``envelope.saturate`` (its ``yaw_rate`` kept); ``True`` when any
        entry was clipped."""
        entries, clipped = [], False
        for entry in self.entries:
            v, was = envelope.saturate(entry.velocity)
            clipped |= was
            entries.append(CommandEntry(entry.time, float(v[0]), float(v[1]), entry.yaw_rate))
        return CommandTimeline(tuple(entries), self.ramp), clipped

    def yaw_limited(self, max_rate: float) -> tuple[CommandTimeline, bool]:
        """Every entry's ``yaw_rate`` clipped to ``+-max_rate`` [rad/s] (the largest rate the yaw
        schedule walks); ``True`` when any entry was clipped.  The velocities are left alone."""
        entries, clipped = [], False
        for entry in self.entries:
            rate = min(max(entry.yaw_rate, -max_rate), max_rate)
            clipped |= rate != entry.yaw_rate
            entries.append(CommandEntry(entry.time, entry.vx, entry.vy, rate))
        return CommandTimeline(tuple(entries), self.ramp), clipped

    def yaw_rates(self) -> list[float]:
        """The yaw rates [rad/s] of the entries."""
        return [e.yaw_rate for e in self.entries]

    def changes(self) -> list[float]:
        """The entry times [s]."""
        return list(self._times)

    def to_toml(self) -> str:
        """The timeline as a TOML document :meth:`load` reads back (the ramp is not part of it)."""
        lines = [
            "# humanoid_srf command timeline: from `time` [s] on, command (vx, vy) [m/s], yaw_rate [rad/s]"
        ]
        for e in self.entries:
            lines += ["", "[[command]]", f"time = {e.time!r}", f"vx = {e.vx!r}", f"vy = {e.vy!r}"]
            if e.yaw_rate != 0.0:
                lines.append(f"yaw_rate = {e.yaw_rate!r}")
        return "\n".join(lines) + "\n"

    def to_csv(self) -> str:
        """The timeline as CSV (header ``time,vx,vy,yaw_rate``) that :meth:`load` reads back."""
        rows = ["time,vx,vy,yaw_rate"]
        rows += [f"{e.time!r},{e.vx!r},{e.vy!r},{e.yaw_rate!r}" for e in self.entries]
        return "\n".join(rows) + "\n"


def _ramped(start: np.ndarray, entry: CommandEntry, t: float, ramp: float) -> np.ndarray:
    """``p + r (v - p)`` with ``r = min(1, (t - t_i) / ramp)`` clipped at 0 (1 when ``ramp == 0``).

    Written so that with ``p = 0`` and ``t_i = 0`` it gives the very floats of ``r * v`` (``0 + x`` and
    ``v - 0`` are exact in IEEE arithmetic): a constant timeline reproduces the constant command."""
    rise = 1.0 if ramp == 0.0 else max(0.0, min(1.0, (t - entry.time) / ramp))
    return start + rise * (entry.velocity - start)


def _check_timeline(entries: tuple[CommandEntry, ...], ramp: float, name: str) -> None:
    if (
        isinstance(ramp, bool)
        or not isinstance(ramp, numbers.Real)
        or not (math.isfinite(ramp) and ramp >= 0)
    ):
        raise ConfigError(f"{name}.ramp", f"must be a finite number of seconds >= 0, got {ramp!r}")
    if not entries:
        raise ConfigError(f"{name}.entries", "no command entry (an empty timeline)")
    for i, e in enumerate(entries):
        if not isinstance(e, CommandEntry):
            raise ConfigError(f"{name}.entries[{i}]", f"must be a CommandEntry, got {e!r}")
        for field in (*REQUIRED_FIELDS, *OPTIONAL_FIELDS):
            value = getattr(e, field)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
                raise ConfigError(f"{name}.entries[{i}].{field}", f"must be a finite number, got {value!r}")
        if i > 0 and e.time <= entries[i - 1].time:
            raise ConfigError(
                f"{name}.entries[{i}].time",
                f"{e.time} s is not after {entries[i - 1].time} s: times must increase strictly",
            )
    if entries[0].time != 0.0:
        raise ConfigError(f"{name}.entries[0].time", f"the first entry must be at 0 s, got {entries[0].time}")


def _entry(values: dict[str, Any], where: str) -> CommandEntry:
    """An entry from a key -> value mapping (one TOML table or CSV row), checked field by field."""
    numbers = {}
    for field in (*REQUIRED_FIELDS, *OPTIONAL_FIELDS):
        if field not in values:
            if field in REQUIRED_FIELDS:
                raise ConfigError(f"{where}, {field}", "missing")
            continue
        value = values[field]
        if isinstance(value, str):
            try:
                value = float(value.strip())
            except ValueError:
                raise ConfigError(f"{where}, {field}", f"must be a number, got {value!r}") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}, {field}", f"must be a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{where}, {field}", f"must be finite, got {value}")
        numbers[field] = float(value)
    if numbers["time"] < 0.0:
        raise ConfigError(f"{where}, time", f"must be >= 0 s, got {numbers['time']}")
    return CommandEntry(**numbers)


def _check_count(entries: int, path: Path) -> None:
    """Refuse more than :data:`MAX_TIMELINE_ENTRIES` entries before parsing any of them."""
    if entries > MAX_TIMELINE_ENTRIES:
        limit = f"MAX_TIMELINE_ENTRIES = {MAX_TIMELINE_ENTRIES}"
        raise ConfigError(f"{path}", f"has {entries} entries, more than a timeline may have ({limit})")


def _parse_toml(text: str, path: Path) -> list[tuple[str, CommandEntry]]:
    try:
        data = tomllib.loads(text)
    except ValueError as error:  # TOMLDecodeError, or an integer of more digits than Python converts
        raise ConfigError(f"{path}", f"is not valid TOML: {error}") from None
    except RecursionError:
        raise ConfigError(f"{path}", "is not valid TOML: nested too deeply") from None
    unknown = sorted(set(data) - {"command"})
    if unknown:
        raise ConfigError(f"{path}: {unknown[0]}", "unknown key (a timeline is a list of [[command]] tables)")
    tables = data.get("command", [])
    if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
        raise ConfigError(f"{path}: command", "must be an array of tables, written [[command]]")
    _check_count(len(tables), path)
    entries = []
    for n, table in enumerate(tables, start=1):
        where = f"{path}: [[command]] #{n}"
        extra = sorted(set(table) - set(REQUIRED_FIELDS) - set(OPTIONAL_FIELDS))
        if extra:
            known = ", ".join((*REQUIRED_FIELDS, *OPTIONAL_FIELDS))
            raise ConfigError(f"{where}, {extra[0]}", f"unknown key (known keys: {known})")
        entries.append((where, _entry(table, where)))
    return entries


def _parse_csv(text: str, path: Path) -> list[tuple[str, CommandEntry]]:
    lines = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise ConfigError(f"{path}", "no header and no command entry (an empty timeline)")
    (header_line, header_text), rows = lines[0], lines[1:]
    _check_count(len(rows), path)
    header = [name.strip() for name in next(csv.reader(io.StringIO(header_text)))]
    known = (*REQUIRED_FIELDS, *OPTIONAL_FIELDS)
    for name in header:
        if name not in known:
            raise ConfigError(
                f"{path}: line {header_line}, column {name!r}", f"unknown (known: {', '.join(known)})"
            )
    if len(set(header)) != len(header):
        raise ConfigError(f"{path}: line {header_line}", f"a column appears twice in the header {header}")
    missing = [name for name in REQUIRED_FIELDS if name not in header]
    if missing:
        raise ConfigError(f"{path}: line {header_line}, column {missing[0]!r}", "missing from the header")
    entries = []
    for n, line in rows:
        cells = next(csv.reader(io.StringIO(line)))
        where = f"{path}: line {n}"
        if len(cells) != len(header):
            raise ConfigError(
                where, f"has {len(cells)} fields, the header {len(header)} ({','.join(header)})"
            )
        entries.append((where, _entry(dict(zip(header, cells, strict=True)), where)))
    return entries


def random_timeline(
    envelope: CommandEnvelope,
    duration: float,
    rng: np.random.Generator,
    hold: tuple[float, float] = (3.0, 5.0),
    ramp: float = 1.0,
    yaw_rate: float = 0.0,
) -> CommandTimeline:
    """A seeded random timeline over ``duration`` [s]: commands drawn uniformly inside the walk polygon
    (``envelope.walk_fraction`` times the border, by rejection in its bounding box), each held for a
    time drawn uniformly in ``hold`` [s]; the first entry at 0.  ``yaw_rate`` > 0 [rad/s]: each entry
    also turns at a rate drawn uniformly in ``[-yaw_rate, yaw_rate]`` (after its velocity; nothing is
    drawn for 0, so a seed's timeline without turning does not depend on the option)."""
    if not (math.isfinite(duration) and duration > 0.0):
        raise ConfigError("duration", f"must be a finite time > 0 s, got {duration}")
    if not (math.isfinite(yaw_rate) and yaw_rate >= 0.0):
        raise ConfigError("yaw_rate", f"must be a finite rate >= 0 rad/s, got {yaw_rate}")
    low, high = (float(h) for h in hold)
    if not (math.isfinite(high) and 0.0 < low <= high):
        raise ConfigError("hold", f"must be (low, high) with 0 < low <= high, got {hold}")
    polygon = envelope.walk_vertices()
    lower, upper = polygon.min(axis=0), polygon.max(axis=0)
    entries, t = [], 0.0
    while t < duration:
        while True:
            v = rng.uniform(lower, upper)
            if envelope.contains(v, envelope.walk_fraction):
                break
        turn = float(rng.uniform(-yaw_rate, yaw_rate)) if yaw_rate > 0.0 else 0.0
        entries.append(CommandEntry(t, float(v[0]), float(v[1]), turn))
        t += float(rng.uniform(low, high))
    return CommandTimeline(tuple(entries), ramp)


class RateLimitedCommand:
    """A timeline's velocity command followed at a bounded acceleration, on the grid of control periods.

    The value at tick ``i`` (walking time ``i * period``) moves from the value at tick ``i - 1``
    towards the timeline's by at most ``acceleration * period`` (the norm of the move), from rest
    before tick 0 (as the timeline, which is zero before 0).  Each value is a convex combination of the
    one before and the timeline's, so a timeline inside a convex command polygon (the envelope, which
    holds 0) stays inside it.  It bounds the velocity only: the yaw rate is the timeline's (module
    docstring: a turn is quantised per step).  With ``acceleration = inf`` the values are the
    timeline's.  Only the last value is kept: a query before it starts again from rest (a walk asks in
    order).

    Args:
        timeline: the command timeline.
        acceleration: [m/s^2], > 0 (``inf``: no bound).
        period: the control period [s], > 0.
    """

    def __init__(self, timeline: CommandTimeline, acceleration: float, period: float) -> None:
        if not acceleration > 0.0:
            raise ValueError(f"the command acceleration must be > 0 m/s^2, got {acceleration}")
        if not (math.isfinite(period) and period > 0.0):
            raise ValueError(f"the control period must be a finite number > 0 s, got {period}")
        self.timeline = timeline
        self.acceleration = float(acceleration)
        self.period = float(period)
        self._tick = -1
        self._value = np.zeros(2)

    def at(self, t: float) -> np.ndarray:
        """The command ``(vx, vy)`` [m/s] at walking time ``t`` [s] (rounded to its tick; without a bound,
        the timeline's at ``t`` itself)."""
        if math.isinf(self.acceleration):
            return self.timeline.at(t)
        tick = round(t / self.period)
        if tick < 0:
            return np.zeros(2)
        if tick < self._tick:
            self._tick, self._value = -1, np.zeros(2)
        largest = self.acceleration * self.period
        while self._tick < tick:
            self._tick += 1
            move = self.timeline.at(self._tick * self.period) - self._value
            norm = float(np.hypot(move[0], move[1]))
            self._value = self._value + (move * (largest / norm) if norm > largest else move)
        return self._value.copy()


__all__ = [
    "MAX_TIMELINE_BYTES",
    "MAX_TIMELINE_ENTRIES",
    "CommandEntry",
    "CommandTimeline",
    "RateLimitedCommand",
    "random_timeline",
]
