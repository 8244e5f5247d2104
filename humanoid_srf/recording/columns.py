"""The timeline and the per-frame columns gathered from the records, ready for ``send_columns``: the
one place that decides what an optional (``None``) field becomes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pyarrow as pa
import rerun as rr

from humanoid_srf.recording.geometry import moving_average, topdown
from humanoid_srf.records import FrameRecord

TIMELINE = "sim_time"

#: Window of the moving average of the CoM that the 3-D eye and the top view follow [s]: about one
#: gait cycle (two steps), so the views do not sway with the CoM from one foot to the other.
FOLLOW_WINDOW_S = 1.6


def time_index(times: np.ndarray) -> list[rr.TimeColumn]:
    """The ``sim_time`` index column for ``times`` [s]."""
    return [rr.TimeColumn(TIMELINE, duration=np.asarray(times, dtype=float))]


def frame_times(frames: Sequence[FrameRecord]) -> np.ndarray:
    """The time of each frame [s]."""
    return np.array([f.time for f in frames])


def stacked(frames: Sequence[FrameRecord], name: str) -> np.ndarray:
    """A field that every frame has, stacked over the frames ``(n, ...)``."""
    return np.stack([getattr(f, name) for f in frames])


@dataclass(frozen=True)
class Sparse:
    """An optional field over the frames that have it.

    Attributes:
        times: times of the frames that have the field [s], ``(k,)``.
        values: its values in those frames, ``(k, d)``.
        mask: which of all the frames have it, ``(n,)`` booleans.
    """

    times: np.ndarray
    values: np.ndarray
    mask: np.ndarray

    def lengths(self) -> np.ndarray:
        """One instance per frame that has the field, none in the others (a partition of ``values``
        over every frame: an empty row clears what the previous row drew)."""
        return self.mask.astype(np.int64)


def sparse(frames: Sequence[FrameRecord], name: str) -> Sparse | None:
    """The frames whose field ``name`` is not ``None``; ``None`` when no frame has it (log nothing)."""
    mask = np.array([getattr(f, name) is not None for f in frames], dtype=bool)
    if not mask.any():
        return None
    kept = [f for f, m in zip(frames, mask, strict=True) if m]
    return Sparse(frame_times(kept), np.stack([getattr(f, name) for f in kept]), mask)


def active_rows(mask: np.ndarray) -> np.ndarray:
    """Indices of the rows to log for something drawn only while ``mask`` holds: every frame where it
    holds and the first frame after each run (an empty row there makes it disappear)."""
    ends = np.flatnonzero(~mask[1:] & mask[:-1]) + 1
    return np.union1d(np.flatnonzero(mask), ends)


def follow_track(frames: Sequence[FrameRecord]) -> np.ndarray:
    """The point the views follow in each frame ``(n, 3)``: the measured CoM averaged over
    :data:`FOLLOW_WINDOW_S` (centred)."""
    return moving_average(frame_times(frames), stacked(frames, "com"), FOLLOW_WINDOW_S)


def strips(vertices: np.ndarray, lengths: np.ndarray, dim: int, *, from_above: bool = False) -> pa.Array:
    """Line strips as the Arrow array Rerun's ``LineStrip2D`` / ``LineStrip3D`` components take, built
    in one go (Rerun converts a Python list of strips one strip at a time): ``vertices`` ``(K, >=dim)``
    the strips' points one after the other, ``lengths`` the number of points of each strip.  With
    ``from_above`` the points are mapped to the top view (:func:`.geometry.topdown`)."""
    batch = rr.components.LineStrip2DBatch if dim == 2 else rr.components.LineStrip3DBatch
    data_type = batch._ARROW_DATATYPE
    points = topdown(vertices) if from_above else np.asarray(vertices)[:, :dim]
    flat = pa.array(np.ascontiguousarray(points, dtype=np.float32).reshape(-1))
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
    inner = pa.FixedSizeListArray.from_arrays(flat, type=data_type.value_type)
    return pa.ListArray.from_arrays(pa.array(offsets), inner, type=data_type)


def closed_polygons(polygons: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Polygons ``(k_i, d)`` as closed strips (first vertex repeated at the end; an empty polygon stays
    empty): their points one after the other and the length of each."""
    sizes = np.fromiter((len(p) for p in polygons), dtype=np.int64, count=len(polygons))
    if not sizes.any():
        return np.zeros((0, 3)), np.zeros(len(polygons), dtype=np.int64)
    vertices = np.concatenate([p for p in polygons if len(p)])
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    nonempty = sizes > 0
    closed = np.insert(vertices, (starts + sizes)[nonempty], vertices[starts[nonempty]], axis=0)
    return closed, sizes + nonempty
