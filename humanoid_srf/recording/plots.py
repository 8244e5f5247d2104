"""The time-series plots under ``plots``, each a ``Scalars`` entity with a static ``SeriesLines`` style:

* ``plots/velocity/{command_x,actual_x,command_y,actual_y}`` [m/s];
* ``plots/cop/{x,x_min,x_max,y,y_min,y_max}`` -- measured CoP and the bounds of the support polygon [m];
* ``plots/dcm/{x,y}/{reference,measured}`` -- DCM (capture point (14)) of the reference state and
  the measured one [m];
* ``plots/zmp/{x,y}/{reference,desired,measured}`` -- ZMP of the plan (9), asked for by the
  stabilizer, and measured (the CoP) [m];
* ``plots/timing/{mpc_ms,ik_ms}`` [ms].

A series whose field is ``None`` in every frame is not logged at all (no style either); one that is
``None`` in some frames has points only in the others.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import rerun as rr

from humanoid_srf.recording.columns import frame_times, sparse, stacked, time_index
from humanoid_srf.recording.style import COLORS
from humanoid_srf.records import FrameRecord

_GREY_DARK = (120, 120, 120, 255)
_GREY_LIGHT = (170, 170, 170, 255)

# Time-series entities: path -> (display name, colour).
SERIES: dict[str, tuple[str, tuple[int, int, int, int]]] = {
    "plots/velocity/command_x": ("command vx", _GREY_DARK),
    "plots/velocity/actual_x": ("CoM vx", COLORS["com"]),
    "plots/velocity/command_y": ("command vy", _GREY_LIGHT),
    "plots/velocity/actual_y": ("CoM vy", COLORS["cop"]),
    "plots/cop/x": ("CoP x", COLORS["com"]),
    "plots/cop/x_min": ("x min", (240, 160, 150, 255)),
    "plots/cop/x_max": ("x max", (240, 160, 150, 255)),
    "plots/cop/y": ("CoP y", COLORS["cop"]),
    "plots/cop/y_min": ("y min", (150, 180, 240, 255)),
    "plots/cop/y_max": ("y max", (150, 180, 240, 255)),
    "plots/timing/mpc_ms": ("MPC [ms]", COLORS["com"]),
    "plots/timing/ik_ms": ("IK [ms]", COLORS["cop"]),
}
for _axis in ("x", "y"):
    SERIES[f"plots/dcm/{_axis}/reference"] = (f"DCM reference {_axis}", COLORS["reference"])
    SERIES[f"plots/dcm/{_axis}/measured"] = (f"DCM measured {_axis}", COLORS["capture_point"])
    SERIES[f"plots/zmp/{_axis}/reference"] = (f"ZMP reference {_axis}", COLORS["reference"])
    SERIES[f"plots/zmp/{_axis}/desired"] = (f"ZMP desired {_axis}", COLORS["zmp_desired"])
    SERIES[f"plots/zmp/{_axis}/measured"] = (f"ZMP measured {_axis}", COLORS["cop"])

Series = dict[str, tuple[np.ndarray, np.ndarray]]


def _per_axis(series: Series, prefix: str, times: np.ndarray, values: np.ndarray) -> None:
    """``prefix.format(axis=...)`` -> the x and y columns of ``values`` ``(n, 2+)``."""
    for i, axis in enumerate("xy"):
        series[prefix.format(axis=axis)] = (times, values[:, i])


def _optional_per_axis(series: Series, frames: Sequence[FrameRecord], field: str, prefix: str) -> None:
    column = sparse(frames, field)
    if column is not None:
        _per_axis(series, prefix, column.times, column.values)


def scalar_series(frames: Sequence[FrameRecord]) -> Series:
    """Every plotted series present in ``frames`` as ``path -> (times, values)``."""
    times = frame_times(frames)
    bounds = stacked(frames, "cop_bounds")  # (n, 2, 2)
    series: Series = {}
    _per_axis(series, "plots/velocity/command_{axis}", times, stacked(frames, "velocity_command"))
    _per_axis(series, "plots/velocity/actual_{axis}", times, stacked(frames, "com_velocity"))
    _per_axis(series, "plots/cop/{axis}_min", times, bounds[:, :, 0])
    _per_axis(series, "plots/cop/{axis}_max", times, bounds[:, :, 1])
    series["plots/timing/mpc_ms"] = (times, np.array([f.mpc_ms for f in frames]))
    series["plots/timing/ik_ms"] = (times, np.array([f.ik_ms for f in frames]))
    _optional_per_axis(series, frames, "cop_measured", "plots/cop/{axis}")
    _per_axis(series, "plots/dcm/{axis}/measured", times, stacked(frames, "capture_point"))
    _optional_per_axis(series, frames, "dcm_reference", "plots/dcm/{axis}/reference")
    _optional_per_axis(series, frames, "zmp_reference", "plots/zmp/{axis}/reference")
    _optional_per_axis(series, frames, "zmp_desired", "plots/zmp/{axis}/desired")
    _optional_per_axis(series, frames, "cop_measured", "plots/zmp/{axis}/measured")
    return series


def send_scalars(rec: rr.RecordingStream, frames: Sequence[FrameRecord]) -> None:
    """Each series present in ``frames``, with its style (nothing when there are no frames)."""
    if not frames:
        return
    for path, (times, values) in scalar_series(frames).items():
        label, color = SERIES[path]
        rec.log(path, rr.SeriesLines(names=label, colors=color), static=True)
        rec.send_columns(path, indexes=time_index(times), columns=rr.Scalars.columns(scalars=values))
