"""Read a Rerun ``.rrd`` file back into a small summary, for tests and sanity checks.

Uses ``rerun.chunk.RrdReader`` (Rerun 0.41): :func:`read_recording` summarises the recording store,
:func:`read_blueprint` the views of the blueprint store; :func:`verify_recording` runs
``rerun rrd verify``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import pyarrow as pa
import pyarrow.compute as pc
from rerun.chunk import RrdReader

# Columns of a chunk's record batch that are neither components nor timelines.
_CONTROL_PREFIX = "rerun.controls."


@dataclass(frozen=True)
class EntityContents:
    """What one entity holds.

    Attributes:
        path: entity path without the leading ``/`` (e.g. ``world/com``).
        static_components: components logged as static (e.g. ``Mesh3D:vertex_positions``).
        temporal_components: components logged on a timeline (e.g. ``Transform3D:translation``).
        rows: number of temporal rows per timeline (summed over chunks).
        times: number of distinct time points per timeline.
    """

    path: str
    static_components: frozenset[str]
    temporal_components: frozenset[str]
    rows: dict[str, int] = field(default_factory=dict)
    times: dict[str, int] = field(default_factory=dict)

    def archetypes(self) -> frozenset[str]:
        """Archetype names present (the part before ``:`` of the component names)."""
        return frozenset(c.split(":")[0] for c in self.static_components | self.temporal_components)


@dataclass(frozen=True)
class RecordingContents:
    """Summary of a recording file.

    Attributes:
        application_ids: application ids of the recording stores in the file.
        num_blueprints: number of blueprint stores in the file.
        entities: ``path -> EntityContents`` for every entity of the (first) recording store.
    """

    application_ids: tuple[str, ...]
    num_blueprints: int
    entities: dict[str, EntityContents]

    def times(self, path: str, timeline: str = "sim_time") -> int:
        """Distinct time points of ``path`` on ``timeline`` (0 if the entity or timeline is missing)."""
        entity = self.entities.get(path)
        return entity.times.get(timeline, 0) if entity else 0

    def under(self, prefix: str) -> list[str]:
        """Entity paths strictly below ``prefix``."""
        return sorted(p for p in self.entities if p.startswith(prefix.rstrip("/") + "/"))


@dataclass
class _Accumulator:
    static: set[str] = field(default_factory=set)
    temporal: set[str] = field(default_factory=set)
    rows: dict[str, int] = field(default_factory=lambda: defaultdict(int))
    time_values: dict[str, list[pa.Array]] = field(default_factory=lambda: defaultdict(list))


def _add_chunk(acc: _Accumulator, batch: pa.RecordBatch, timelines: list[str], static: bool) -> None:
    """Fold one chunk's record batch into the entity accumulator."""
    components = {n for n in batch.schema.names if not n.startswith(_CONTROL_PREFIX) and n not in timelines}
    (acc.static if static else acc.temporal).update(components)
    for timeline in timelines:
        acc.rows[timeline] += batch.num_rows
        acc.time_values[timeline].append(batch.column(timeline))


def _distinct(arrays: list[pa.Array]) -> int:
    """Number of distinct non-null values over several arrays."""
    merged = pa.chunked_array(arrays) if arrays else pa.chunked_array([], type=pa.int64())
    return len(pc.unique(merged.drop_null())) if len(merged) else 0


def read_recording(path: str | Path) -> RecordingContents:
    """Summarise the entities, components and time points of the recording stored at ``path``."""
    reader = RrdReader(Path(path))
    recordings = reader.recordings()
    if not recordings:
        raise ValueError(f"{path}: no recording store")
    accumulators: dict[str, _Accumulator] = defaultdict(_Accumulator)
    for chunk in reader.stream(store=recordings[0]).to_chunks():
        entity = str(chunk.entity_path).lstrip("/")
        _add_chunk(accumulators[entity], chunk.to_record_batch(), list(chunk.timeline_names), chunk.is_static)
    entities = {
        name: EntityContents(
            path=name,
            static_components=frozenset(acc.static),
            temporal_components=frozenset(acc.temporal),
            rows=dict(acc.rows),
            times={t: _distinct(v) for t, v in acc.time_values.items()},
        )
        for name, acc in accumulators.items()
    }
    return RecordingContents(
        application_ids=tuple(r.application_id for r in recordings),
        num_blueprints=len(reader.blueprints()),
        entities=entities,
    )


@dataclass(frozen=True)
class BlueprintView:
    """One view of a blueprint.

    Attributes:
        kind: the view class (``"3D"``, ``"2D"``, ``"TimeSeries"``, ``"TextDocument"``, ...).
        name: its display name.
        origin: its space origin (entity path, no leading ``/``).
        contents: its entity-path queries (e.g. ``("$origin/**",)``).
        properties: ``archetype -> component -> value`` of its view properties (e.g.
            ``properties["EyeControls3D"]["EyeControls3D:tracking_entity"] == "world/follow_target"``);
            a one-element value is unwrapped.
    """

    kind: str
    name: str
    origin: str
    contents: tuple[str, ...]
    properties: dict[str, dict[str, object]]


def _last_values(batch: pa.RecordBatch, timelines: list[str]) -> dict[str, object]:
    """Component -> its value in the last row of ``batch`` (one-element lists unwrapped)."""
    values: dict[str, object] = {}
    for name in batch.schema.names:
        if name.startswith(_CONTROL_PREFIX) or name in timelines:
            continue
        value = batch.column(name).to_pylist()[-1]
        values[name] = value[0] if isinstance(value, list) and len(value) == 1 else value
    return values


def read_blueprint(path: str | Path) -> list[BlueprintView]:
    """The views of the (first) blueprint stored at ``path``, in no particular order."""
    reader = RrdReader(Path(path))
    blueprints = reader.blueprints()
    if not blueprints:
        return []
    views: dict[str, dict[str, object]] = defaultdict(dict)
    properties: dict[str, dict[str, dict[str, object]]] = defaultdict(dict)
    for chunk in reader.stream(store=blueprints[0]).to_chunks():
        parts = str(chunk.entity_path).strip("/").split("/")
        if parts[0] != "view" or len(parts) < 2:
            continue
        values = _last_values(chunk.to_record_batch(), list(chunk.timeline_names))
        if len(parts) == 2:
            views[parts[1]].update(values)
        else:
            properties[parts[1]].setdefault(parts[2], {}).update(values)
    result = []
    for view_id, fields in views.items():
        contents = properties[view_id].pop("ViewContents", {}).get("ViewContents:query", ())
        result.append(
            BlueprintView(
                kind=str(fields.get("ViewBlueprint:class_identifier", "")),
                name=str(fields.get("ViewBlueprint:display_name", "")),
                origin=str(fields.get("ViewBlueprint:space_origin", "")).lstrip("/"),
                contents=(contents,) if isinstance(contents, str) else tuple(cast("Iterable[str]", contents)),
                properties=properties[view_id],
            )
        )
    return result


def rerun_executable() -> str:
    """The ``rerun`` CLI installed with rerun-sdk: next to the Python executable, else on ``PATH``."""
    beside = Path(sys.executable).parent / "rerun"
    if beside.exists():
        return str(beside)
    found = shutil.which("rerun")
    if found is None:
        raise FileNotFoundError("the rerun executable (from rerun-sdk) is neither next to python nor on PATH")
    return found


def verify_recording(path: str | Path, timeout: float = 60.0) -> subprocess.CompletedProcess[str]:
    """Run ``rerun rrd verify path``; the caller checks ``returncode`` (0 when the file loads cleanly)."""
    return subprocess.run(
        [rerun_executable(), "rrd", "verify", str(path)],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
