"""The step schedule (19), (27)-(28): which foot carries each sample of the horizon.

Timing convention (made explicit here, used by the constraint builder and the verifier):

* A step lasts ``P = t_s / T`` samples.  :attr:`Phase.sample` counts the samples already spent on the
  current support foot, ``0 <= sample < P``; ``r = P - sample`` samples remain, including the current one.
* Sample ``k`` of the horizon (``k = 0..N-1``) belongs to the foot that carries the interval
  ``[t_k, t_{k+1})``: the current foot for ``k < r`` (index 0), then predicted step ``j`` for
  ``r + (j-1) P <= k < r + j P``.  Sample ``N`` (the terminal state of (13)) belongs to the foot of
  sample ``N - 1``: the robot stops on its last support.  So the CoP is on the new foot from the very
  instant of the switch, and a constraint on sample 0 at time i+1 is the constraint on sample 1 at
  time i: the schedule is coherent when it shifts by one sample.
* ``Phase.steps`` caps the predicted steps in use: samples beyond the last allowed step stay on it.
  Walking uses ``steps = m``; stopping freezes the cap (no new step enters the horizon) and lowers it
  at every foot switch, until the robot stands on its current foot (``steps == 0``).

The columns of ``V_c`` and ``V_f`` of (27) are the indicator vectors of ``foot_indices == 0`` and
``foot_indices == j`` (see :func:`selection_matrices`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from humanoid_srf.params import MPCParameters


class Side(enum.Enum):
    """A foot; ``sign`` is +1 for the left foot (y > 0 side), -1 for the right."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def sign(self) -> int:
        return 1 if self is Side.LEFT else -1

    @property
    def other(self) -> Side:
        return Side.RIGHT if self is Side.LEFT else Side.LEFT


class TransitionKind(enum.Enum):
    """The three kinds of transition of the step cycle (Section V)."""

    NEW_STEP = "new_step"  # a new predicted step enters at the end of the horizon (the critical one)
    SWITCH = "switch"  # the support foot changes; kappa also holds the chosen footstep
    ORDINARY = "ordinary"  # the horizon shifts by one sample, nothing else changes


@dataclass(frozen=True)
class Phase:
    """Where the gait is at a sampling instant.

    Attributes:
        sample: samples already spent on the current support foot (0 <= sample < P).
        support: the current support foot.
        steps: number of predicted steps in use (m when walking, fewer when stopping, 0 when standing).
    """

    sample: int
    support: Side
    steps: int

    def label(self) -> str:
        return f"{self.support.value}:{self.sample}/{self.steps}"


def foot_indices(phase: Phase, mpc: MPCParameters) -> np.ndarray:
    """Index of the foot carrying each sample ``k = 0..N``: 0 is the current foot, j >= 1 step j."""
    P, N = mpc.samples_per_step, mpc.horizon
    if not 0 <= phase.sample < P:
        raise ValueError(f"phase.sample must be in [0, {P}), got {phase.sample}")
    remaining = P - phase.sample
    k = np.arange(N)
    j = np.where(k < remaining, 0, (k - remaining) // P + 1)
    j = np.minimum(j, phase.steps)
    return np.append(j, j[-1])


def foot_sides(phase: Phase, n_feet: int) -> list[Side]:
    """Side of foot j = 0..n_feet-1 (feet alternate, starting with the current support)."""
    return [phase.support if j % 2 == 0 else phase.support.other for j in range(n_feet)]


def steps_in_horizon(phase: Phase, mpc: MPCParameters) -> int:
    """Number of predicted steps that carry at least one sample of the horizon."""
    return int(foot_indices(phase, mpc)[-1])


def selection_matrices(phase: Phase, mpc: MPCParameters) -> tuple[np.ndarray, np.ndarray]:
    """``(V_0, V_1)`` of (27) over samples ``k = 0..N``: shapes (N+1, 1) and (N+1, m).

    The footstep of sample k is ``V_0[k] s_c + V_1[k] U_s`` per axis (19).
    """
    j = foot_indices(phase, mpc)
    V0 = (j == 0).astype(float)[:, None]
    V1 = (j[:, None] == np.arange(1, mpc.steps + 1)[None, :]).astype(float)
    return V0, V1


def next_phase(phase: Phase, mpc: MPCParameters, walking: bool = True) -> Phase:
    """The phase one sample later.

    ``walking=True`` keeps ``steps = m`` (new steps enter the horizon as it advances);
    ``walking=False`` (stopping) lets no new step enter: the cap is frozen at the steps already in the
    horizon and drops by one at each foot switch.  A standing robot (``steps == 0``) stays put.
    """
    if phase.steps == 0 and not walking:
        return phase
    steps = mpc.steps if walking else min(phase.steps, steps_in_horizon(phase, mpc))
    if phase.sample + 1 < mpc.samples_per_step:
        return Phase(phase.sample + 1, phase.support, steps)
    if steps == 0:  # walking from standing at the last sample: start a new cycle on the same foot
        return Phase(0, phase.support, steps)
    return Phase(0, phase.support.other, steps if walking else steps - 1)


def is_switch(phase: Phase, following: Phase) -> bool:
    return following.support != phase.support


def transition_sample(phase: Phase, following: Phase) -> tuple[int | None, bool]:
    """``(sample, switch)`` of the transition ``phase -> following``, what its disturbance box depends
    on (:meth:`~humanoid_srf.disturbance.DisturbanceBox.at_sample`): the sample of the step it leads
    into (None when the robot stands still: no step in use after it and no foot switch), and whether
    it switches the support foot."""
    switch = is_switch(phase, following)
    return (following.sample if following.steps > 0 or switch else None), switch


def transition_kind(phase: Phase, mpc: MPCParameters, walking: bool = True) -> TransitionKind:
    """Kind of the transition ``phase -> next_phase(phase)``; a switch takes precedence."""
    following = next_phase(phase, mpc, walking)
    if is_switch(phase, following):
        return TransitionKind.SWITCH
    if steps_in_horizon(following, mpc) > steps_in_horizon(phase, mpc):
        return TransitionKind.NEW_STEP
    return TransitionKind.ORDINARY


def inserts_step(phase: Phase, mpc: MPCParameters, walking: bool = True) -> bool:
    """True when a predicted step enters the horizon at this transition (also at a switch, e.g. m = 1)."""
    following = next_phase(phase, mpc, walking)
    shift = 1 if is_switch(phase, following) else 0
    return steps_in_horizon(following, mpc) > steps_in_horizon(phase, mpc) - shift


def cycle_phases(mpc: MPCParameters) -> list[Phase]:
    """Every phase of the walking cycle, both support sides: the start points of its 2P transitions."""
    P = mpc.samples_per_step
    return [Phase(s, side, mpc.steps) for side in (Side.RIGHT, Side.LEFT) for s in range(P)]


def stopping_phases(mpc: MPCParameters) -> list[Phase]:
    """Every phase a stop can pass through: the start points of the transitions with ``walking=False``.

    A stop may be commanded at any phase of the cycle (so the cycle phases come first); from there the
    schedule runs with a frozen, then decreasing, step count until the robot stands (``steps == 0``,
    a fixed point).  Ordered by first visit, without repetitions.
    """
    seen: dict[Phase, None] = {}
    for start in cycle_phases(mpc):
        phase = start
        while phase not in seen:
            seen[phase] = None
            phase = next_phase(phase, mpc, walking=False)
    return list(seen)
