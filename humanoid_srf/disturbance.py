"""The disturbance set ``D`` of robust strong recursive feasibility: a box on the one-step error.

The robot's state one MPC sample after a plan is not the LIPM successor (1) but that plus an error
``w`` (measured by the walk: ``w_t = x_measured(t+1) - (A x(t) + B kappa(t))``).  ``D`` bounds it by a
half-width per axis and per state coordinate ``(c, c', c'')`` of (16), optionally with a box of its
own for the transitions at a foot switch (:attr:`DisturbanceBox.switch`), or with a box for each
sample of the step a walking transition leads into (:attr:`DisturbanceBox.by_sample`: the errors are
phase-locked, and a box sized per phase leaves the tightening room where the errors are large).  It
is part of the configuration (:class:`~humanoid_srf.params.WalkingConfig`, TOML table
``[disturbance]``): the MPC's constraints are tightened for it (:mod:`humanoid_srf.tightening`) and
the verifier certifies robust SRF against it (:mod:`humanoid_srf.feasibility.robust`).  ``D = 0``
is the paper's nominal formulation.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "AXES",
    "COORDINATES",
    "DESIGN_FACTOR",
    "UNIT_HALF_WIDTHS",
    "DisturbanceBox",
    "SampleBoxes",
    "half_widths",
]

#: Spec keys of the state coordinates of one axis, in the order of x (16): position, velocity, acceleration.
COORDINATES = ("c", "v", "a")
AXES = ("x", "y")
#: The default design factor [-] of each axis: the tightening pays ``1.01 D``, so that a certificate at
#: the solver's tolerance still holds for D itself (``docs/robust.md``, The design margin).
DESIGN_FACTOR = 1.01
#: The reference box of ``--disturbance unit``: 1 mm, 1 cm/s, 10 cm/s^2 on both axes.
UNIT_HALF_WIDTHS = (1e-3, 1e-2, 1e-1)


def half_widths(values: Iterable[float]) -> tuple[float, float, float]:
    """The three half-widths ``(c, v, a)`` of one axis as floats (raises ``ValueError`` unless there
    are exactly three)."""
    c, v, a = (float(value) for value in values)
    return c, v, a


@dataclass(frozen=True)
class SampleBoxes:
    """The boxes of the walking transitions by the sample of the step they lead into: row ``s`` of
    :attr:`x` and :attr:`y` holds the half-widths ``[c, v, a]`` of the transitions into sample ``s``
    (``s = 0``: the foot switch, the landing error in it; ``P - 1``: the last sample before the next
    switch), one row per sample of the step (``P`` rows, checked against the MPC by
    :meth:`~humanoid_srf.params.WalkingConfig.validate`).

    Attributes:
        x: half-widths ``[c, v, a]`` of the error on the x axis, per sample [m, m/s, m/s^2].
        y: half-widths ``[c, v, a]`` of the error on the y axis, per sample [m, m/s, m/s^2].
    """

    x: tuple[tuple[float, float, float], ...]
    y: tuple[tuple[float, float, float], ...]

    def __post_init__(self) -> None:
        if len(self.x) != len(self.y) or not self.x:
            raise ValueError(f"x and y need one row per sample each, got {len(self.x)} and {len(self.y)}")
        for s in range(len(self.x)):
            DisturbanceBox(self.x[s], self.y[s])  # each row checked as a box

    def __len__(self) -> int:
        return len(self.x)

    def box(self, sample: int) -> DisturbanceBox:
        """The box of the transitions into ``sample`` (0 <= sample < :func:`len`)."""
        return DisturbanceBox(self.x[sample], self.y[sample])

    def boxes(self) -> tuple[DisturbanceBox, ...]:
        """The box of every sample of the step, in order (:meth:`box` of ``0 .. len - 1``)."""
        return tuple(map(self.box, range(len(self))))

    def scaled(self, fx: float, fy: float) -> SampleBoxes:
        """Every row's x half-widths times ``fx``, its y half-widths times ``fy``."""
        x = tuple(tuple(fx * h for h in row) for row in self.x)
        y = tuple(tuple(fy * h for h in row) for row in self.y)
        return SampleBoxes(x, y)  # type: ignore[arg-type]

    @property
    def is_zero(self) -> bool:
        return not any(any(row) for row in (*self.x, *self.y))


@dataclass(frozen=True)
class DisturbanceBox:
    """The box ``D = {w : |w[3 a + k]| <= half_widths[a][k]}`` for axis ``a`` (x, y) and coordinate
    ``k`` (c, c', c'') in the units of x (16): m, m/s, m/s^2.  ``D = 0`` is the nominal certificate.

    ``switch``: the box of the transitions at a foot switch, when it differs (None: ``D`` at every
    transition).  The one-step error of a switch also holds the *landing error*: the MPC's new frame is
    the measured sole, not the planned footstep (:meth:`~humanoid_srf.walking.planner_step.PlannerStep.
    land`), so the CoM position relative to the new foot moves by the foot's miss; it happens once a
    step, and a box of its own keeps it from being paid at every sample.

    Attributes:
        x: half-widths ``[c, v, a]`` of the error on the x axis [m, m/s, m/s^2].
        y: half-widths ``[c, v, a]`` of the error on the y axis [m, m/s, m/s^2].
        switch: the box at a foot switch (TOML sub-table ``[disturbance.switch]``, optional: without
            it, the box above holds at every transition).
        by_sample: a box per sample of the step (TOML sub-table ``[disturbance.by_sample]``, optional,
            not with ``switch``): a walking transition into sample ``s`` has box ``s``; ``x`` and ``y``
            above are then the box of a robot standing still.
        design: the factor on each axis (x, y) of the box the MPC's constraints are tightened for, the
            box being certified [-] (optional key, default 1.01 each, :data:`DESIGN_FACTOR`): a factor
            above that buys the robust proof slack the tightening's design argument does not give,
            where a step entering the horizon turns (``docs/robust.md``, Turning).
    """

    x: tuple[float, float, float] = (0.0, 0.0, 0.0)
    y: tuple[float, float, float] = (0.0, 0.0, 0.0)
    switch: DisturbanceBox | None = None
    design: tuple[float, float] = (DESIGN_FACTOR, DESIGN_FACTOR)
    by_sample: SampleBoxes | None = field(default=None, metadata={"outermost": True})

    def __post_init__(self) -> None:
        if self.by_sample is not None:
            if not isinstance(self.by_sample, SampleBoxes):
                raise ValueError(f"by_sample must be SampleBoxes or None, got {self.by_sample!r:.60}")
            if self.switch is not None:
                raise ValueError("a box per sample holds the switch's (sample 0): no switch box beside it")
        if self.switch is not None:
            if not isinstance(self.switch, DisturbanceBox):
                raise ValueError(f"switch must be a DisturbanceBox or None, got {self.switch!r:.60}")
            if self.switch.switch is not None or self.switch.by_sample is not None:
                raise ValueError("the switch box cannot have a switch box of its own, nor boxes per sample")
        if len(self.design) != 2 or not all(
            isinstance(f, int | float) and math.isfinite(f) and f >= 1.0 for f in self.design
        ):
            raise ValueError(f"design must be two finite factors >= 1 (x, y), got {self.design!r:.60}")
        for axis, widths in zip(AXES, (self.x, self.y), strict=True):
            if len(widths) != 3:
                raise ValueError(f"axis {axis}: 3 half-widths (c, v, a) expected, got {len(widths)}")
            for name, h in zip(COORDINATES, widths, strict=True):
                if not (isinstance(h, int | float) and math.isfinite(h) and h >= 0.0):
                    raise ValueError(f"{axis}.{name} must be a finite number >= 0, got {h!r}")

    @classmethod
    def uniform(cls, c: float, v: float, a: float) -> DisturbanceBox:
        """The same half-widths on both axes."""
        return cls((c, v, a), (c, v, a))

    @classmethod
    def unit(cls) -> DisturbanceBox:
        """The reference box :data:`UNIT_HALF_WIDTHS` (``--disturbance unit``)."""
        return cls.uniform(*UNIT_HALF_WIDTHS)

    @classmethod
    def parse(cls, spec: str) -> DisturbanceBox:
        """A box from ``"unit"`` or comma-separated ``KEY=VALUE`` items, ``KEY`` one of ``c, v, a``
        (both axes) or ``x.c, y.a, ...`` (one axis, overriding a both-axes item), values in SI units;
        unnamed coordinates are 0.  Raises ``ValueError`` on a malformed spec."""
        text = spec.strip()
        if text == "unit":
            return cls.unit()
        widths = {axis: [0.0, 0.0, 0.0] for axis in AXES}
        items = [item.strip() for item in text.split(",")]
        if not text or any(not item for item in items):
            raise ValueError(f"empty item in {spec!r} (expected e.g. 'c=0.001,v=0.01,a=0.1' or 'unit')")
        both, single = _parse_items(items)
        for name, value in both.items():
            for axis in AXES:
                widths[axis][COORDINATES.index(name)] = value
        for (axis, name), value in single.items():
            widths[axis][COORDINATES.index(name)] = value
        return cls(tuple(widths["x"]), tuple(widths["y"]))  # type: ignore[arg-type]

    @property
    def vector(self) -> np.ndarray:
        """Half-widths in the order of x (16): ``(c_x, c'_x, c''_x, c_y, c'_y, c''_y)``."""
        return np.array([*self.x, *self.y], dtype=float)

    @property
    def is_zero(self) -> bool:
        """No error at any transition (the switch box and the boxes per sample included)."""
        if self.by_sample is not None and not self.by_sample.is_zero:
            return False
        return not np.any(self.vector) and (self.switch is None or self.switch.is_zero)

    def at_transition(self, switch: bool) -> DisturbanceBox:
        """The box of one transition (without a switch box of its own): :attr:`switch` at a foot switch
        when there is one, else the ordinary box."""
        if switch and self.switch is not None:
            return self.switch
        return DisturbanceBox(self.x, self.y)

    def at_sample(self, sample: int | None, switch: bool) -> DisturbanceBox:
        """The box of one transition: with :attr:`by_sample`, that of the sample of the step it leads
        into (``sample``; None for a robot standing still, whose box is the ordinary one); without,
        :meth:`at_transition` of ``switch``.  (``sample`` and ``switch`` of a transition:
        :func:`humanoid_srf.schedule.transition_sample`.)"""
        if self.by_sample is not None and sample is not None:
            return self.by_sample.box(sample)
        return self.at_transition(switch)

    @property
    def boxes(self) -> tuple[DisturbanceBox, ...]:
        """Every box a transition can have: the ordinary one, the switch box, the boxes per sample."""
        extra = () if self.by_sample is None else self.by_sample.boxes()
        return (self.at_transition(False), self.at_transition(True), *extra)

    def scaled(self, r: float) -> DisturbanceBox:
        """``r D`` (the switch box scaled too)."""
        switch = None if self.switch is None else self.switch.scaled(r)
        by_sample = None if self.by_sample is None else self.by_sample.scaled(r, r)
        x, y = tuple(r * h for h in self.x), tuple(r * h for h in self.y)
        return DisturbanceBox(x, y, switch, self.design, by_sample)  # type: ignore[arg-type]

    @property
    def default_design(self) -> bool:
        """This box's :attr:`design` is :data:`DESIGN_FACTOR` on both axes (then it is neither written
        nor hashed)."""
        return self.design == (DESIGN_FACTOR, DESIGN_FACTOR)

    def designed(self) -> DisturbanceBox:
        """The box the tightening is designed for: each axis scaled by its :attr:`design` factor (the
        switch box by its own), with the default design."""
        fx, fy = self.design
        switch = None if self.switch is None else self.switch.designed()
        by_sample = None if self.by_sample is None else self.by_sample.scaled(fx, fy)
        x = tuple(fx * h for h in self.x)
        y = tuple(fy * h for h in self.y)
        return DisturbanceBox(x, y, switch, by_sample=by_sample)  # type: ignore[arg-type]

    def corners(self, state_cols: np.ndarray) -> np.ndarray:
        """Corners of D restricted to the coordinates ``state_cols`` (rows, in that order): every sign
        pattern of the non-zero half-widths (zero half-widths are 0 in every corner); one zero row when
        all are zero."""
        h = self.vector[np.asarray(state_cols, dtype=int)]
        free = np.flatnonzero(h > 0.0)
        rows = []
        for signs in itertools.product((-1.0, 1.0), repeat=len(free)):
            w = np.zeros(len(h))
            w[free] = np.array(signs) * h[free]
            rows.append(w)
        return np.array(rows)

    def to_json_dict(self) -> dict[str, Any]:
        """``{"x": {"c": .., "v": .., "a": ..}, "y": {...}}`` (m, m/s, m/s^2), plus ``"switch"`` (the same
        form) when there is a switch box."""
        out: dict[str, Any] = {
            axis: dict(zip(COORDINATES, w, strict=True))
            for axis, w in zip(AXES, (self.x, self.y), strict=True)
        }
        if self.switch is not None:
            out["switch"] = self.switch.to_json_dict()
        if self.by_sample is not None:
            out["by_sample"] = [box.to_json_dict() for box in self.by_sample.boxes()]
        if not self.default_design:
            out["design"] = list(self.design)
        return out

    def label(self) -> str:
        """A one-line description, e.g. ``x: c=0.0005 v=0.005 a=0.05; y: ...`` (then ``; at a switch
        x: ...; y: ...`` when there is a switch box)."""
        text = "; ".join(
            f"{axis}: " + " ".join(f"{n}={h:g}" for n, h in zip(COORDINATES, w, strict=True))
            for axis, w in zip(AXES, (self.x, self.y), strict=True)
        )
        if self.by_sample is not None:
            text = f"standing {text}; into sample " + "; ".join(
                f"{s}: {box.label()}" for s, box in enumerate(self.by_sample.boxes())
            )
        if not self.default_design:
            text += f" (tightened for {self.design[0]:g} x, {self.design[1]:g} y)"
        return text if self.switch is None else f"{text}; at a switch {self.switch.label()}"


def _parse_items(items: list[str]) -> tuple[dict[str, float], dict[tuple[str, str], float]]:
    """``KEY=VALUE`` items split into both-axes keys and per-axis keys (see :meth:`DisturbanceBox.parse`)."""
    both: dict[str, float] = {}
    single: dict[tuple[str, str], float] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep:
            raise ValueError(f"item {item!r} is not KEY=VALUE")
        try:
            value = float(raw)
        except ValueError:
            raise ValueError(f"{key}: {raw.strip()!r} is not a number") from None
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"{key}: must be a finite number >= 0, got {raw.strip()!r}")
        axis, dot, name = key.rpartition(".")
        if name not in COORDINATES or (dot and axis not in AXES):
            raise ValueError(f"unknown key {key!r} (expected c, v, a or x.c, ..., y.a)")
        target = (axis, name) if dot else name
        if target in (single if dot else both):
            raise ValueError(f"{key} given twice")
        if dot:
            single[(axis, name)] = value
        else:
            both[name] = value
    return both, single
