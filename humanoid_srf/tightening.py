"""Constraint tightening along the horizon for a disturbance box ``D`` (restricted constraints,
Chisci, Rossiter and Zappa 2001), so that the MPC is robustly recursively feasible by construction.

The design argument
    Let ``w in D`` be the one-step error at t+1 (:mod:`humanoid_srf.disturbance`).  Take a fixed linear
    *response*: the CoM deviation ``delta_j = L_j w`` it causes ``j`` samples later when the plan is
    corrected by jerks alone, with ``delta_0 = w``, the sampled dynamics (15)
    ``delta_(j+1) = A delta_j + B v_j`` and ``delta_n = 0`` after ``n`` samples
    (:func:`disturbance_response`).  Tighten every CoP row (10) and CoM row (11) ``a' z_k <= b`` at
    prediction sample ``k`` by

        mu_k = sum_(i = 1..k) h_(D_i)(a' R L_(k-i))      (R: the CoP row (9) or the position row),

    ``h_D`` the support function of a box, ``D_i`` the box of the transition into prediction sample
    ``i``: D's switch box (:attr:`~humanoid_srf.disturbance.DisturbanceBox.switch`) at the foot switches
    of the schedule (:func:`switch_samples`), D at the others, and the smallest box holding both at a
    switch due at sample N, which happens when the robot walks on but not when it stops
    (:func:`transition_boxes`; with a single box, ``mu_k = sum_(j < k) h_D(a' R L_j)``); or, with a
    box per sample of the step, that of the sample transition ``i`` leads into (:func:`horizon_boxes`).

    The candidate at t+1 (the tail of the plan at t plus the response to ``w``) then meets the
    tightened row at sample k, because it met the row of sample ``k + 1`` at t, whose tightening is
    larger by ``h_(D_1)(a' R L_k)`` (exactly, but at k + 1 = N after an undecided switch: by at least
    that; the switches of t+1's schedule are those of t's, one sample earlier); the response is zero
    after ``n <= N`` samples, so the terminal equalities (13) and the footstep rows (12) are
    untouched.  The margins are those of :data:`DESIGN_FACTOR` times D, so that a certificate at
    exactly the designed box is not decided by rounding (a certified radius of 1 would be a margin of 0
    up to the LP solver's 1e-9).

    The argument is a design (why the margins have this shape); the *proof* that robust SRF holds is
    the exact verifier's check at the vertices of ``W_kappa`` times the corners of ``D``
    (:mod:`humanoid_srf.feasibility.robust`), which also reports the certified radius (up to
    :data:`DESIGN_FACTOR` when the tightening is exactly as large as needed).

Turning
    With turned steps (:mod:`humanoid_srf.yaw`), the error of transition i is measured in the frame of
    the support foot of sample i (turned by ``theta_i`` from the frame at t), where D is a box; its
    response lives in that frame too (the LIPM's axes are alike, so a turned error has the turned
    response).  A row of normal ``n`` (in the frame at t, the row's own foot turned in) therefore pays
    ``h_(D_i)`` on the turned normal ``R(-theta_i) n``: ``mu_k(n) = sum_i |R(-theta_i) n| . part_i(k)``
    (:meth:`StageMargins.row_margins`), which is ``|n| . mu_k`` for straight walking.  The shift
    identity holds transition by transition: the rows of t+1 are those of t expressed in t+1's frame.

The response
    For each state coordinate ``i`` (c, c', c''), the response to the unit error ``e_i`` minimises
    ``sum_j |p(delta_j)| + POSITION_WEIGHT sum_j |c(delta_j)|`` (an LP): the CoP excursion it costs,
    which the sole (10) pays, plus a tenth of the CoM excursion, which C (11) pays.  Since ``D`` is a
    box, ``h_D(a' R L_j) = sum_i |a' R L_j e_i| h_i`` and the coordinates are designed independently.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from humanoid_srf.constraint_groups import ConstraintGroup, constraint_group
from humanoid_srf.disturbance import DESIGN_FACTOR as _DEFAULT_DESIGN_FACTOR
from humanoid_srf.disturbance import DisturbanceBox, half_widths
from humanoid_srf.lipm import axis_dynamics, cop_row
from humanoid_srf.params import MPCParameters, WalkingConfig
from humanoid_srf.schedule import Phase, next_phase, transition_sample
from humanoid_srf.yaw import rotation

__all__ = [
    "DESIGN_FACTOR",
    "POSITION_WEIGHT",
    "RESPONSE_SAMPLES",
    "StageMargins",
    "disturbance_response",
    "horizon_boxes",
    "response_jerks",
    "stage_margins",
    "switch_samples",
    "transition_boxes",
]

#: Length ``n`` [samples] of the disturbance response.  8 (one step of the presets, 0.8 s): the
#: cumulative CoP margin per unit position error falls from 19 (n = 3, deadbeat) to 10.5 (4), 5.3 (8)
#: and 4.5 (16), while the CoM margin rises from 2.0 to 3.8 (8) and 4.4 (16).  Capped at N.
RESPONSE_SAMPLES = 8
#: Weight of the CoM excursion against the CoP excursion in the response LP (module docstring).
POSITION_WEIGHT = 0.1
#: The tightening is designed for ``DESIGN_FACTOR * D`` [-] on each axis unless the box says otherwise
#: (:attr:`~humanoid_srf.disturbance.DisturbanceBox.design`), so a box certified at radius 1 holds by a
#: margin, not by the LP tolerance: 1.01.  With 1, the capture-point terminal of ``talos``
#: failed robust SRF by 3.9e-9 m at radius 1.0 (the verdict tolerance is 1e-9 m).
DESIGN_FACTOR = _DEFAULT_DESIGN_FACTOR
_AXIS = 3


def disturbance_response(sampling_time: float, omega: float, samples: int) -> np.ndarray:
    """``L[i, j]``: the state deviation (3,) ``j = 0..samples`` samples after the unit error on
    coordinate ``i`` (c, c', c''), corrected by jerks to zero at ``samples`` (module docstring).

    Raises ``ValueError`` when ``samples < 3`` (a triple integrator needs 3 jerks to return to 0).
    """
    powers, G = _response_system(sampling_time, samples)
    jerks = response_jerks(sampling_time, omega, samples)
    out = np.zeros((_AXIS, samples + 1, _AXIS))
    for coordinate in range(_AXIS):
        e = np.eye(_AXIS)[coordinate]
        out[coordinate] = [powers[j] @ e + G[j] @ jerks[coordinate] for j in range(samples + 1)]
    return out


@functools.lru_cache(maxsize=16)
def response_jerks(sampling_time: float, omega: float, samples: int) -> np.ndarray:
    """``V[i, j]``: the correcting jerk at sample ``j = 0..samples-1`` of the response to the unit
    error on coordinate ``i`` (c, c', c''): the ``v`` of the LP of the module docstring (read-only).

    Raises ``ValueError`` when ``samples < 3`` (a triple integrator needs 3 jerks to return to 0).
    """
    powers, G = _response_system(sampling_time, samples)
    rows = (cop_row(omega)[0], np.array([1.0, 0.0, 0.0]))
    jerks = np.array(
        [_response_jerks(powers, G, np.eye(_AXIS)[coordinate], rows, samples) for coordinate in range(_AXIS)]
    )
    jerks.setflags(write=False)
    return jerks


def _response_system(sampling_time: float, samples: int) -> tuple[list[np.ndarray], np.ndarray]:
    """``(A^j, G[j])`` for ``j = 0..samples``: the state ``j`` samples after an error ``e`` under the
    jerks ``v`` is ``A^j e + G[j] v`` (15).  Raises ``ValueError`` when ``samples < 3``."""
    if samples < _AXIS:
        raise ValueError(f"the response needs at least {_AXIS} samples, got {samples}")
    A, B = axis_dynamics(sampling_time)
    b = B.reshape(_AXIS)
    powers = [np.linalg.matrix_power(A, j) for j in range(samples + 1)]
    G = np.zeros((samples + 1, _AXIS, samples))
    for j in range(1, samples + 1):
        for i in range(j):
            G[j, :, i] = powers[j - 1 - i] @ b
    return powers, G


def _response_jerks(
    powers: list[np.ndarray], G: np.ndarray, e: np.ndarray, rows: tuple[np.ndarray, ...], n: int
) -> np.ndarray:
    """The LP of the module docstring for the error ``e``: variables ``(v, t_cop, t_pos)``, with
    ``|row . state_j| <= t_j`` and ``state_n = 0``."""
    n_var = n + 2 * (n + 1)
    A_ub, b_ub = [], []
    for slot, row in enumerate(rows):
        for j in range(n + 1):
            for sign in (1.0, -1.0):
                r = np.zeros(n_var)
                r[:n] = sign * (row @ G[j])
                r[n + slot * (n + 1) + j] = -1.0
                A_ub.append(r)
                b_ub.append(-sign * (row @ powers[j] @ e))
    A_eq = np.zeros((_AXIS, n_var))
    A_eq[:, :n] = G[n]
    cost = np.r_[np.zeros(n), np.ones(n + 1), POSITION_WEIGHT * np.ones(n + 1)]
    bounds = [(None, None)] * n + [(0.0, None)] * (2 * n + 2)
    result = linprog(
        cost, A_ub=np.array(A_ub), b_ub=b_ub, A_eq=A_eq, b_eq=-powers[n] @ e, bounds=bounds, method="highs"
    )
    if result.status != 0:  # the LP is feasible (3 jerks suffice) and bounded below by 0
        raise RuntimeError(f"disturbance response LP failed: {result.message}")
    return result.x[:n]


@dataclass(frozen=True)
class StageMargins:
    """``mu`` of the module docstring per group, prediction sample ``k = 0..N`` and axis:
    ``cop[k, a]`` and ``com[k, a]`` [m] (the margin of a row with normal ``n`` is
    ``|n_x| mu[k, 0] + |n_y| mu[k, 1]`` when every error is measured in the frame of the rows), and
    the part of each transition: ``cop_parts[i - 1, k, a]`` (``com_parts``), the term
    ``h_(D_i)(a' R L_(k-i))`` of transition ``i = 1..N`` (zero for ``k < i``), whose sum over the
    transitions ``mu`` is."""

    cop_parts: np.ndarray
    com_parts: np.ndarray

    @functools.cached_property
    def cop(self) -> np.ndarray:
        """``mu`` of the CoP rows (10): ``cop_parts`` summed over the transitions."""
        return self.cop_parts.sum(axis=0)

    @functools.cached_property
    def com(self) -> np.ndarray:
        """``mu`` of the CoM rows (11): ``com_parts`` summed over the transitions."""
        return self.com_parts.sum(axis=0)

    def tables(self, group: str | ConstraintGroup) -> tuple[np.ndarray, np.ndarray]:
        """``(mu, parts)`` of ``group``: ``(cop, cop_parts)`` or ``(com, com_parts)`` by its
        :attr:`~humanoid_srf.constraint_groups.ConstraintGroup.tightened`.

        Raises :class:`~humanoid_srf.constraint_groups.UnknownConstraintGroupError` for a name
        that is not a registered group, and ``ValueError`` for a group the tightening leaves
        untouched (no margins: the footsteps (12), the terminal equalities (13))."""
        registered = constraint_group(group)
        if registered.tightened == "cop":
            return self.cop, self.cop_parts
        if registered.tightened == "com":
            return self.com, self.com_parts
        raise ValueError(f"the tightening has no margins for the constraint group {registered.label()}")

    def row_margins(
        self, group: str | ConstraintGroup, k: int, normals: np.ndarray, frames: np.ndarray | None = None
    ) -> np.ndarray:
        """Margins of the rows with 2-D normals ``normals`` (r, 2) of ``group`` at sample ``k``
        (raises for a group without margins, :meth:`tables`).

        ``frames`` (k,): the yaws [rad] of the frames the errors of transitions ``1..k`` are measured
        in (the support foot at each sample), relative to the frame of ``normals`` (module docstring,
        Turning): the error of transition i is a box in its frame, so its part is the support of that
        turned box, ``|R(-theta_i) n| . part_i``.  None (or all zero): one frame, ``|n| . mu_k``."""
        mu, all_parts = self.tables(group)
        if frames is None or not np.any(frames):
            return np.abs(normals) @ mu[k]
        parts = all_parts[:k, k]  # (k, 2)
        # R(-theta_i) n for every transition i and normal r: (k, r, 2)
        turned = np.stack([normals @ rotation(-theta).T for theta in frames])
        return np.einsum("irc,ic->r", np.abs(turned), parts)


def switch_samples(phase: Phase, mpc: MPCParameters) -> tuple[bool | None, ...]:
    """For ``i = 1..N``: is the transition into prediction sample ``i`` a foot switch?  The schedule's
    switches (19): every ``P`` samples from the phase's, at most ``phase.steps`` of them (the steps in
    use: none when standing).  ``None`` when the phase does not decide it: a switch due at sample N
    itself (its step has no sample in the horizon) happens if the robot walks on, not if it stops."""
    P, N = mpc.samples_per_step, mpc.horizon
    first = P - phase.sample
    switches = {first + j * P for j in range(phase.steps)}
    return tuple((None if i == N else True) if i in switches else False for i in range(1, N + 1))


def stage_margins(config: WalkingConfig, phase: Phase) -> StageMargins | None:
    """The tightening of ``config``'s CoP and CoM rows at ``phase`` for its disturbance box (None when
    D = 0)."""
    box = config.disturbance
    if box.is_zero:
        return None
    mpc, omega = config.mpc, config.robot.omega
    return _margins(mpc.sampling_time, omega, mpc.horizon, horizon_boxes(phase, mpc, box.designed()))


def horizon_boxes(phase: Phase, mpc: MPCParameters, box: DisturbanceBox) -> tuple[DisturbanceBox, ...]:
    """The box ``D_i`` of each transition ``i = 1..N`` of ``phase``'s horizon, sound for every future
    of the schedule (walking on, or a stop from any sample on):

    * without boxes per sample, by :func:`switch_samples` and :func:`transition_boxes`;
    * with :attr:`~humanoid_srf.disturbance.DisturbanceBox.by_sample`, the box of the sample of the
      step transition ``i`` leads into, ``(phase.sample + i) mod P`` (the same in every future while
      the robot steps), joined with the standing box (the ordinary one) from the first transition at
      which a stop commanded now would have the robot standing still: a stop commanded later stands
      later, so from there on both can happen, and before it neither future stands.  A robot
      standing still stands on (the certified schedules do not start a walk): the standing box."""
    N = mpc.horizon
    if box.by_sample is None:
        kinds = switch_samples(phase, mpc) if box.switch is not None else (False,) * N
        boxes = transition_boxes(box)
        return tuple(boxes[kind] for kind in kinds)
    P, standing_box = mpc.samples_per_step, box.at_transition(False)
    if phase.steps == 0:  # standing still: a stop stands on, and no certified future starts walking
        return (standing_box,) * N
    out, stop = [], phase
    for i in range(1, N + 1):
        following = next_phase(stop, mpc, walking=False)
        walking_box = box.by_sample.box((phase.sample + i) % P)
        standing = transition_sample(stop, following)[0] is None
        out.append(_joined(walking_box, standing_box) if standing else walking_box)
        stop = following
    return tuple(out)


def transition_boxes(box: DisturbanceBox) -> dict[bool | None, DisturbanceBox]:
    """The box of a transition by :func:`switch_samples`' answer: the ordinary box (False), the switch
    box (True), and, when the phase does not decide (None), the smallest box holding both (their
    half-widths' maxima), which makes the margins sound for either future."""
    ordinary, switch = box.at_transition(False), box.at_transition(True)
    return {False: ordinary, True: switch, None: _joined(ordinary, switch)}


def _joined(first: DisturbanceBox, second: DisturbanceBox) -> DisturbanceBox:
    """The smallest box holding both (their half-widths' maxima)."""
    return DisturbanceBox(
        half_widths(np.maximum(first.x, second.x)), half_widths(np.maximum(first.y, second.y))
    )


@functools.lru_cache(maxsize=64)
def _margins(
    sampling_time: float, omega: float, horizon: int, boxes: tuple[DisturbanceBox, ...]
) -> StageMargins:
    """``mu_k`` of the module docstring, ``boxes[i - 1]`` the box of the transition into sample i."""
    n = min(RESPONSE_SAMPLES, horizon)
    response = disturbance_response(sampling_time, omega, n)  # (3, n+1, 3)
    parts = []
    for row in (cop_row(omega)[0], np.array([1.0, 0.0, 0.0])):
        lag_gain = np.abs(response @ row).T  # (n+1, coordinate): |a' R L_j e_i| per lag j
        per_lag = {b: _lag_support(lag_gain, b, horizon) for b in set(boxes)}
        part = np.zeros((horizon, horizon + 1, 2))
        for i in range(1, horizon + 1):  # transition i's term of mu_k: h_(D_i)(a' R L_(k-i)), k >= i
            part[i - 1, i:] = per_lag[boxes[i - 1]][: horizon + 1 - i]
        part.setflags(write=False)
        parts.append(part)
    return StageMargins(cop_parts=parts[0], com_parts=parts[1])


def _lag_support(lag_gain: np.ndarray, box: DisturbanceBox, horizon: int) -> np.ndarray:
    """``h_D(a' R L_j)`` per lag ``j = 0..N`` (0 past the response) and axis: (N + 1, 2)."""
    half_widths = box.vector.reshape(2, _AXIS)  # (axis, coordinate)
    per_lag = lag_gain @ half_widths.T  # (n+1, axis)
    padded = np.zeros((horizon + 1, 2))
    padded[: min(len(per_lag), horizon + 1)] = per_lag[: horizon + 1]
    return padded
