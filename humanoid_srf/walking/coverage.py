"""How much of a walk the robust certificate covers: its one-step errors against the box D.

The robust certificate (:mod:`humanoid_srf.feasibility.robust`) covers a transition whose one-step
error ``w`` lies in the box of that transition (:meth:`~humanoid_srf.disturbance.DisturbanceBox.
at_sample`).  :func:`disturbance_coverage` counts, over the walking samples, those outside it, per
state coordinate and per sample of the step (the errors are phase-locked), and the smallest scale ``r``
of D that would have held every error (``r <= 1``: the walk stayed inside D).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_srf.disturbance import AXES, COORDINATES, DisturbanceBox

__all__ = ["COORDINATE_NAMES", "DisturbanceCoverage", "disturbance_coverage"]

#: The names of the 6 coordinates of ``w`` in the order of x (16): ``x.c, x.v, x.a, y.c, y.v, y.a``.
COORDINATE_NAMES = tuple(f"{axis}.{name}" for axis in AXES for name in COORDINATES)


@dataclass(frozen=True)
class DisturbanceCoverage:
    """The one-step errors of a walk against D.

    Attributes:
        samples: walking samples with a one-step error.
        outside: those whose error left the box of their transition (some ``|w_i| > h_i``).
        outside_by_coordinate: for each of :data:`COORDINATE_NAMES`, the samples whose ``|w_i| > h_i``.
        outside_by_sample: per sample of the step (0: right after a foot switch), the samples outside.
        scale_needed: the smallest ``r`` with every ``|w_i| <= r h_i`` (None when an error is non-zero
            on a coordinate whose half-width is 0: no scale of D holds it, e.g. every error for D = 0).
        worst_coordinate: the coordinate of the largest ``|w_i| / h_i`` ("" without a sample).
    """

    samples: int
    outside: int
    outside_by_coordinate: dict[str, int]
    outside_by_sample: list[int]
    scale_needed: float | None
    worst_coordinate: str

    @property
    def inside(self) -> bool:
        """Every sample's error inside the box of its transition."""
        return self.outside == 0

    def describe(self) -> str:
        """One line: the samples outside, by coordinate and by sample of the step, and the scale."""
        if self.samples == 0:
            return "no one-step error"
        text = f"{self.outside} of {self.samples} walking samples outside D"
        if self.outside:
            coordinates = ", ".join(f"{n} {k}" for k, n in self.outside_by_coordinate.items() if n)
            phases = ", ".join(f"{s}: {n}" for s, n in enumerate(self.outside_by_sample) if n)
            text += f" ({coordinates}; by sample of the step {phases})"
        if self.scale_needed is None:
            return text + f"; no scale of D holds them ({self.worst_coordinate} has half-width 0)"
        return text + f"; {self.scale_needed:.2f} D would hold them all (worst {self.worst_coordinate})"


def disturbance_coverage(
    errors: Sequence[np.ndarray], switches: Sequence[bool], samples: Sequence[int], box: DisturbanceBox
) -> DisturbanceCoverage:
    """The coverage of the one-step errors ``errors`` (|w|, (6,) each) of walking samples,
    ``switches[i]`` whether the transition of error ``i`` was a foot switch and ``samples[i]`` the
    sample of the step it led into, by ``box`` (:meth:`~humanoid_srf.disturbance.DisturbanceBox.
    at_sample`)."""
    if not errors:
        return DisturbanceCoverage(0, 0, dict.fromkeys(COORDINATE_NAMES, 0), [], 0.0, "")
    w = np.abs(np.array(errors, dtype=float))
    widths = np.array([box.at_sample(k, bool(s)).vector for s, k in zip(switches, samples, strict=True)])
    beyond = w > widths
    by_sample = [0] * (max(samples) + 1)
    for sample, out in zip(samples, beyond.any(axis=1), strict=True):
        by_sample[sample] += int(out)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = np.where(w > 0.0, w / widths, 0.0)  # 0/0 is inside; w/0 is inf
    worst = int(np.argmax(ratios.max(axis=0)))
    scale = float(ratios.max())
    return DisturbanceCoverage(
        samples=len(w),
        outside=int(beyond.any(axis=1).sum()),
        outside_by_coordinate={n: int(k) for n, k in zip(COORDINATE_NAMES, beyond.sum(axis=0), strict=True)},
        outside_by_sample=by_sample,
        scale_needed=scale if math.isfinite(scale) else None,
        worst_coordinate=COORDINATE_NAMES[worst],
    )
