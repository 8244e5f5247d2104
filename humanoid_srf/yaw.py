"""The yaw schedule: the orientation of every predicted footstep, decided before the position QP.

As in Herdt et al. (2010), the orientations are fixed first so that the position problem stays a QP:
with the yaw of each foot known, the constraints (10)-(12) of a rotated foot are linear in the
positions again (:func:`humanoid_srf.constraints.build_constraints`).

Conventions
    * Yaws are counter-clockwise [rad].  The *increment* ``delta_j`` of predicted step ``j`` is its yaw
      relative to the foot before it (``j = 1`` relative to the current support foot); the *relative
      yaw* ``theta_j = delta_1 + ... + delta_j`` is its yaw in the current support frame.  A plan carries
      ``m`` increments (one per predicted step, :class:`~humanoid_srf.params.MPCParameters` ``steps``).
    * A step is *inward* when the new foot turns its toe towards the stance foot: a right foot turning
      counter-clockwise, a left foot clockwise (``delta * side.sign < 0``).  Talos's hip yaw joints
      allow far less inward than outward (:data:`~humanoid_srf.params.TALOS_HIP_YAW_INWARD`), hence
      two limits (:class:`~humanoid_srf.params.YawParameters`).

The schedule (:func:`next_increment`, :func:`yaw_schedule`)
    Each step the commanded increment ``yaw_rate * t_s`` (plus, with ``dither``, the quantisation error
    carried over from the step before) is quantised to the nearest level of Theta allowed for that
    step's side and direction, and moves at most one level of Theta away from the increment of the step
    before it (a rate limit).  So every increment lies in Theta, and two consecutive increments are equal
    or neighbours in Theta: exactly the transitions a certificate of Theta has to cover (a constant
    increment, and the change to a neighbouring level at the step entering the horizon).

In the walking loop (:func:`advance_increments`) the increments of the steps already in the horizon
are committed; only the step entering the horizon gets a new one.

Pure numpy: no solver, no robot.
"""

from __future__ import annotations

import math

import numpy as np

from humanoid_srf.params import MPCParameters, YawParameters
from humanoid_srf.schedule import Phase, Side, inserts_step, is_switch, next_phase, steps_in_horizon

#: Levels of Theta within this distance [rad] of a limit are allowed by it (limits typed as decimals).
LEVEL_TOL = 1e-9


def rotation(theta: float) -> np.ndarray:
    """The 2 x 2 rotation by ``theta`` [rad]; exactly the identity for ``theta == 0``."""
    if theta == 0.0:
        return np.eye(2)
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def wrap_angle(theta: float) -> float:
    """``theta`` wrapped into ``[-pi, pi)``."""
    return (theta + math.pi) % (2 * math.pi) - math.pi


def is_inward(side: Side, increment: float) -> bool:
    """Whether a step of the ``side`` foot by ``increment`` turns its toe towards the stance foot."""
    return increment * side.sign < 0.0


def allowed_levels(side: Side, yaw: YawParameters) -> tuple[float, ...]:
    """The levels of Theta a step of the ``side`` foot may take under the inward/outward limits."""
    return tuple(
        v
        for v in yaw.levels
        if abs(v) <= (yaw.inward_limit if is_inward(side, v) else yaw.outward_limit) + LEVEL_TOL
    )


def next_increment(
    target: float,
    previous: float,
    side: Side,
    yaw: YawParameters,
    command: float | None = None,
    error: float = 0.0,
) -> float:
    """The increment of a step of the ``side`` foot: the level of Theta closest to ``target`` [rad]
    among those the step may take (:func:`allowed_levels`) that are at most one level of Theta away from
    ``previous`` (the increment of the step before; snapped to Theta first).  Ties go to the smaller
    magnitude.

    With ``command`` (the commanded increment ``yaw_rate * t_s``) and the heading ``error`` carried
    into this step, a level is taken only if the heading it leaves to catch up, ``error - (level -
    command)``, still covers the extra turn of braking back to ``command`` one level per step
    (:func:`braking_turn`): a rate-limited heading then approaches the commanded one without
    overshooting it.  When no level passes (already overshooting), the one closest to ``command``."""
    levels = list(yaw.levels)
    index = int(np.argmin([abs(v - previous) for v in levels]))
    reachable = set(levels[max(0, index - 1) : index + 2]) & set(allowed_levels(side, yaw))
    if not reachable:  # the limits of this side are tighter than a level's move: the limits win
        allowed = allowed_levels(side, yaw)
        reachable = {min(allowed, key=lambda v: abs(v - previous))}
    ranked = sorted(sorted(reachable), key=lambda v: (abs(v - target), abs(v)))
    if command is None:
        return ranked[0]
    for level in ranked:
        left = error - (level - command)  # heading still to turn after this step, beyond the command
        excess = braking_turn(level, command, yaw.levels)
        if (level > command and left >= excess - LEVEL_TOL) or (
            level < command and -left >= excess - LEVEL_TOL
        ):
            return level
        if abs(level - command) <= LEVEL_TOL:
            return level
    return min(ranked, key=lambda v: (abs(v - command), abs(v)))


def braking_turn(level: float, command: float, levels: tuple[float, ...]) -> float:
    """The turn beyond ``command`` [rad] of the steps that bring the increment back from ``level`` to
    ``command`` one level of Theta per step: the sum of ``|l - command|`` over the levels strictly
    between them."""
    low, high = sorted((level, command))
    return float(sum(abs(v - command) for v in levels if low < v < high))


#: Largest heading error [rad] the yaw schedule carries (:func:`quantise`): a deficit beyond it (a
#: robot kept from turning for seconds) is forgotten rather than caught up.
MAX_HEADING_ERROR = 1.0


def quantise(
    yaw_rate: float, previous: float, residual: float, side: Side, step_duration: float, yaw: YawParameters
) -> tuple[float, float]:
    """``(increment, error)`` of the next step of the ``side`` foot for a yaw-rate command [rad/s]:
    :func:`next_increment` of ``target = c + r`` with ``c = yaw_rate * t_s`` and ``r`` the heading
    error carried over (``residual``, clipped to +-:data:`MAX_HEADING_ERROR`), braking-aware, and
    ``error = target - increment``.  Without ``yaw.dither`` the error is ignored (one constant level,
    the nearest, for a constant command)."""
    command = yaw_rate * step_duration
    if not yaw.dither:
        increment = next_increment(command, previous, side, yaw)
        return increment, command - increment
    carried = float(np.clip(residual, -MAX_HEADING_ERROR, MAX_HEADING_ERROR))
    target = command + carried
    increment = next_increment(target, previous, side, yaw, command, carried)
    return increment, target - increment


def heading_error(command_heading: float, yaw_rate: float, lead: float, planned_heading: float) -> float:
    """The heading error [rad] the walking loop carries into :func:`quantise` for a step entering the
    horizon: the commanded heading (the integral of the yaw-rate command so far, extrapolated at
    ``yaw_rate`` over ``lead`` [s], the time until the step before it lands) minus the planned yaw of
    that step before.  So the planned footsteps follow the commanded heading without the lag of the
    horizon (a step is scheduled about 1.5 s before it lands)."""
    return command_heading + yaw_rate * lead - planned_heading


def yaw_schedule(
    yaw_rates: list[float],
    first_side: Side,
    step_duration: float,
    yaw: YawParameters,
    previous: float = 0.0,
    residual: float = 0.0,
) -> list[float]:
    """The increments of consecutive steps, the first by the ``first_side`` foot, for the yaw-rate
    commands ``yaw_rates`` [rad/s] in force when each step is scheduled (sides alternate)."""
    increments, side = [], first_side
    for rate in yaw_rates:
        previous, residual = quantise(rate, previous, residual, side, step_duration, yaw)
        increments.append(previous)
        side = side.other
    return increments


def relative_yaws(increments: tuple[float, ...]) -> tuple[float, ...]:
    """``theta_j = delta_1 + ... + delta_j``, the yaw of predicted step ``j`` in the support frame; the
    sum of zeros is exactly 0."""
    return tuple(float(v) for v in np.cumsum(increments)) if any(increments) else (0.0,) * len(increments)


def constant_increments(mpc: MPCParameters, increment: float) -> tuple[float, ...]:
    """The increments of the time-invariant turning cycle: ``increment`` for every predicted step."""
    return (float(increment),) * mpc.steps


def zero_increments(mpc: MPCParameters) -> tuple[float, ...]:
    """Walking straight."""
    return (0.0,) * mpc.steps


def entering_step(phase: Phase, mpc: MPCParameters, walking: bool = True) -> int:
    """Index (1..m) of the predicted step entering the horizon at ``phase -> next``, 0 when none."""
    if not inserts_step(phase, mpc, walking):
        return 0
    return steps_in_horizon(next_phase(phase, mpc, walking), mpc)


def advance_increments(
    increments: tuple[float, ...],
    phase: Phase,
    mpc: MPCParameters,
    walking: bool = True,
    entering: float | None = None,
) -> tuple[float, ...]:
    """The increments at the phase after ``phase``, given those at ``phase`` (m of them).

    At a foot switch step 1 becomes the support foot: the others move down by one, and the new last
    step, until it enters the horizon at the next sample, holds the increment of the step two before
    it (the same foot's side, and a neighbour of the step before it: a tuple :func:`turning_cases`
    covers; repeating the last one would give that foot the other foot's increment, which its side's
    limit may not allow; 0 when m = 1).  When a step enters the horizon (:func:`entering_step`) and
    ``entering`` is given, that step (and the steps beyond it, which carry no sample yet) takes the
    increment ``entering``; the steps already in the horizon keep theirs.
    """
    if len(increments) != mpc.steps:
        raise ValueError(f"increments must hold m = {mpc.steps} values, got {len(increments)}")
    result = list(increments)
    following = next_phase(phase, mpc, walking)
    if is_switch(phase, following):
        result = result[1:] + ([result[-2]] if len(result) >= 2 else [0.0])
    j = entering_step(phase, mpc, walking)
    if entering is not None and j >= 1:
        result[j - 1 :] = [float(entering)] * (mpc.steps - j + 1)
    return tuple(result)


def neighbours(level: float, yaw: YawParameters) -> tuple[float, ...]:
    """The levels of Theta at most one level away from ``level`` (itself included)."""
    levels = list(yaw.levels)
    index = int(np.argmin([abs(v - level) for v in levels]))
    return tuple(levels[max(0, index - 1) : index + 2])


def turning_cases(
    phase: Phase, mpc: MPCParameters, yaw: YawParameters, walking: bool = True
) -> list[tuple[tuple[float, ...], float | None]]:
    """The ``(increments, entering)`` pairs the walk's schedule can produce at ``phase`` (for
    :func:`humanoid_srf.constraints.build_transition`): every tuple of m increments, each allowed for its
    foot's side and at most one level from the one before it (the first from any level: the support
    foot's own increment is not in the tuple), and, when a step enters the horizon, each level it may
    take (a neighbour of the step before it, allowed for its side); ``entering`` is None otherwise.
    Constant tuples are the time-invariant cycles; the others the neighbour changes."""
    sides = [phase.support if j % 2 == 0 else phase.support.other for j in range(mpc.steps + 1)]
    tuples: list[tuple[float, ...]] = [(v,) for v in allowed_levels(sides[1], yaw)]
    for j in range(2, mpc.steps + 1):
        allowed = set(allowed_levels(sides[j], yaw))
        tuples = [(*t, v) for t in tuples for v in neighbours(t[-1], yaw) if v in allowed]
    j = entering_step(phase, mpc, walking)
    if j == 0:
        return [(t, None) for t in tuples]
    following = next_phase(phase, mpc, walking)
    side = following.support if j % 2 == 0 else following.support.other
    cases: list[tuple[tuple[float, ...], float | None]] = []
    for t in tuples:
        shifted = advance_increments(t, phase, mpc, walking)
        before = shifted[j - 2] if j >= 2 else shifted[0]
        allowed = set(allowed_levels(side, yaw))
        cases += [(t, v) for v in neighbours(before, yaw) if v in allowed]
    return cases


__all__ = [
    "LEVEL_TOL",
    "advance_increments",
    "allowed_levels",
    "constant_increments",
    "entering_step",
    "heading_error",
    "is_inward",
    "neighbours",
    "next_increment",
    "quantise",
    "relative_yaws",
    "rotation",
    "turning_cases",
    "wrap_angle",
    "yaw_schedule",
    "zero_increments",
]
