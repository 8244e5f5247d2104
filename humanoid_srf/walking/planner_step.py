"""The planner step: what the walking loop does at every MPC sample (every T).

1. advance the gait by one sample (:func:`~humanoid_srf.gait.advance_gait`); at a foot switch the new
   support foot is where the sole *really* landed (:meth:`PlannerStep.land`), so the MPC keeps planning
   from reality;
2. solve the MPC (:class:`~humanoid_srf.mpc.WalkingMPC`) from the measured state; over the last
   sample of a step its cost pins the landing step where the swing sole touched down
   (:class:`~humanoid_srf.mpc.StepCommitment`: a step moved then is one the foot cannot follow);
3. only when it cannot (the measured state left X: the full robot is not a LIPM, and a push or a
   one-step error outside the certified box D can take it out), the fault path: project the measured
   state onto X (5) (:class:`~humanoid_srf.mpc.FeasibleStateProjector`) and plan from its closest
   point of X; the metrics count every such sample with its shifts.

Turning: the planner keeps the world yaw of the support foot (the planned one, ``gait.support_yaw``:
the MPC's frame is that foot's, turned) and the yaw increments of the predicted steps
(:mod:`humanoid_srf.yaw`).  When a step enters the horizon it gets the increment the yaw schedule
gives for the yaw-rate command (:func:`~humanoid_srf.yaw.quantise`); the steps already in the horizon
keep theirs; the schedule carries the error between the commanded heading (extrapolated to the landing
of the step before) and the planned one (:func:`~humanoid_srf.yaw.heading_error`).  At a switch the
increments shift (the state is re-expressed in the new foot's frame by
:func:`~humanoid_srf.mpc.support_frame_state` with the new yaw).  The support yaw is the planned one,
not the measured sole's: the IK holds each foot at its planned yaw (as it holds its position where its
model has it), and straight walking has exactly the frames of zero yaw.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from humanoid_srf.gait import GaitState, advance_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import (
    FeasibleStateProjector,
    InfeasibleMPCError,
    MPCPlan,
    StateProjection,
    StepCommitment,
    WalkingMPC,
    support_frame_state,
)
from humanoid_srf.params import WalkingConfig, YawParameters
from humanoid_srf.schedule import Phase, foot_sides, next_phase
from humanoid_srf.walking.estimator import Measurement, cop_acceleration, lipm_state, observed_velocity
from humanoid_srf.yaw import (
    advance_increments,
    entering_step,
    heading_error,
    quantise,
    relative_yaws,
    yaw_schedule,
    zero_increments,
)

#: The arguments of :meth:`~humanoid_srf.mpc.WalkingMPC.plan` after the state and the support foot:
#: the phase, the velocity reference, the nominal separation, the support yaw and the yaw increments.
_PlanArguments = tuple[Phase, np.ndarray, float, float, tuple[float, ...]]


@dataclass(frozen=True)
class PlannerOutput:
    """One MPC sample: the plan, the projection of the measured state it was made from, and the wall
    time of projection and solve [ms]."""

    plan: MPCPlan
    projection: StateProjection
    milliseconds: float


class PlannerStep:
    """The gait, the current plan, and the MPC that makes the next one (see the module docstring).

    Attributes:
        gait: where the feet are and where the gait is.
        plan: the last plan (None before the first sample).
        x_plan: the state (world) the last plan was made from.
    """

    def __init__(
        self,
        config: WalkingConfig,
        gait: GaitState,
        yaw: YawParameters | None = None,
        project_every_sample: bool = False,
        lateral_step_gain: float = 1.0,
        commitment: StepCommitment | None = None,
    ) -> None:
        self.config = config
        #: Plan from the projection of every measured state (True), or only on the fault path (False).
        self.project_every_sample = project_every_sample
        #: Theta and the limits of the yaw schedule (None: the configuration's, ``config.yaw``).
        self.yaw = config.yaw if yaw is None else yaw
        #: Yaw increments of the m predicted steps (support frame) the next plan is made with.
        self.increments = zero_increments(config.mpc)
        #: Increment of the current support foot relative to the foot before it.
        self.support_increment = 0.0
        #: The integral of the yaw-rate command so far [rad] (the commanded heading).
        self.command_heading = gait.support_yaw
        #: Every increment the schedule gave a step (for the summary).
        self.increments_used: set[float] = set()
        self.mpc = WalkingMPC(config, lateral_step_gain=lateral_step_gain, commitment=commitment)
        self.projector = FeasibleStateProjector(config)
        self.gait = gait
        self.plan: MPCPlan | None = None
        self.x_plan = np.zeros(6)
        self.nominal_successor: np.ndarray | None = None
        A0, B0 = axis_dynamics(config.mpc.sampling_time)
        self._A, self._B = two_axis(A0), two_axis(B0)
        self._transitions: dict[tuple[Phase, bool], tuple[Phase, int]] = {}
        self._increments_after: dict[tuple, tuple[float, ...]] = {}

    def advance(self, walking: bool, yaw_rate: float = 0.0) -> bool:
        """Advance the gait one sample after the last plan (no-op before the first); ``walking=False``
        once a stop is commanded; ``yaw_rate`` [rad/s] is the yaw command in force (for a step entering
        the horizon).  Returns True at a foot switch."""
        if self.plan is None:
            return False
        previous = self.gait.phase.support
        predicted = self.predicted_state()
        self._advance_increments(walking, yaw_rate)
        self.gait = advance_gait(self.gait, self.plan, self.config, walking=walking)
        # The nominal successor A x + B kappa (15) in the frame the MPC plans in at t+1: the support foot
        # is the plan's footstep at a switch (before :meth:`land` replaces it by the measured sole).
        self.nominal_successor = support_frame_state(predicted, self.gait.support_foot, self.gait.support_yaw)
        return self.gait.phase.support != previous

    def schedule_first_steps(self, yaw_rate: float) -> None:
        """Before the first plan: the m predicted steps take the yaw schedule's increments for the
        yaw-rate command ``yaw_rate`` [rad/s] (:func:`~humanoid_srf.yaw.yaw_schedule`, from the
        standing support foot's increment 0, one level of Theta per step) instead of 0, so that a
        turn commanded from standing starts with the first step rather than with the first step that
        enters the horizon (a step, about 0.25 rad of a turn in place, later).  The tuple is one the
        certificate of turning covers (:func:`~humanoid_srf.yaw.turning_cases`: the first step from
        any level, each next a neighbour); the first plan's feasibility is that plan's own solve.

        Raises:
            RuntimeError: after the first plan (the steps in the horizon are committed then).
        """
        if self.plan is not None:
            raise RuntimeError("the first steps are scheduled before the first plan only")
        if yaw_rate == 0.0:
            return
        mpc = self.config.mpc
        first_side = foot_sides(self.gait.phase, mpc.steps + 1)[1]
        self.increments = tuple(yaw_schedule([yaw_rate] * mpc.steps, first_side, mpc.step_duration, self.yaw))
        self.increments_used.update(self.increments)

    def _advance_increments(self, walking: bool, yaw_rate: float) -> None:
        """The yaw increments one sample later: shifted at a switch, and the step entering the horizon
        scheduled for ``yaw_rate`` (one level of Theta at most from the step before it)."""
        mpc, phase = self.config.mpc, self.gait.phase
        self.command_heading += yaw_rate * mpc.sampling_time
        following, j = self._transition(phase, walking)
        switch = following.support != phase.support
        shifted = self._advanced(phase, walking, None)
        if switch:
            self.support_increment = self.increments[0]
        entering = None
        if j >= 1:
            before = shifted[j - 2] if j >= 2 else self.support_increment
            side = foot_sides(following, mpc.steps + 1)[j]
            # The step before the entering one: its planned world yaw and when it lands.
            thetas = (0.0, *relative_yaws(self.increments))
            planned = self.gait.support_yaw + thetas[j - 1 + int(switch)]
            P = mpc.samples_per_step
            lead = (P - following.sample + (j - 2) * P) * mpc.sampling_time if j >= 2 else 0.0
            error = heading_error(self.command_heading, yaw_rate, lead, planned)
            entering, _ = quantise(yaw_rate, before, error, side, mpc.step_duration, self.yaw)
            self.increments_used.add(entering)
        self.increments = self._advanced(phase, walking, entering)

    def _transition(self, phase: Phase, walking: bool) -> tuple[Phase, int]:
        """``next_phase`` and ``entering_step`` of ``phase``: pure functions of it, kept per phase (a
        walk visits the 2P phases of the cycle and those of a stop, the schedule's functions rebuild
        the horizon's foot indices at each call)."""
        key = (phase, walking)
        known = self._transitions.get(key)
        if known is None:
            mpc = self.config.mpc
            known = self._transitions[key] = (
                next_phase(phase, mpc, walking),
                entering_step(phase, mpc, walking),
            )
        return known

    def _advanced(self, phase: Phase, walking: bool, entering: float | None) -> tuple[float, ...]:
        """``advance_increments`` of the current increments (pure, kept per argument tuple: straight
        walking asks for the same few every sample; the memo is cleared past 4096 entries)."""
        key = (self.increments, phase, walking, entering)
        known = self._increments_after.get(key)
        if known is None:
            if len(self._increments_after) >= 4096:
                self._increments_after.clear()
            known = advance_increments(self.increments, phase, self.config.mpc, walking, entering)
            self._increments_after[key] = known
        return known

    def one_step_error(self, state: np.ndarray) -> np.ndarray | None:
        """``w_t = x(t+1) - (A x(t) + B kappa(t))`` (6,), layout (16), in the support frame of t+1, for
        the state ``state`` (world) the next plan starts from; None before the second plan.  At a foot
        switch it includes the landing error (the measured sole against the planned footstep)."""
        if self.nominal_successor is None:
            return None
        gait = self.gait
        return support_frame_state(state, gait.support_foot, gait.support_yaw) - self.nominal_successor

    def land(self, measured_sole: np.ndarray) -> None:
        """After a foot switch: the support foot is the measured sole (2,), not the planned footstep."""
        self.gait = replace(self.gait, support_foot=np.array(measured_sole, dtype=float))

    def predicted_acceleration(self) -> np.ndarray:
        """The CoM acceleration (2,) the last plan predicts now (zero before the first plan): the part
        of the state nothing measures."""
        if self.plan is None:
            return np.zeros(2)
        return self.predicted_state()[[2, 5]]

    def initial_state(
        self,
        measurement: Measurement,
        cop: np.ndarray | None,
        feedback: bool = True,
        measured_acceleration: float = 0.0,
        cop_margin: float = 0.01,
        velocity_gain: float = 1.0,
    ) -> np.ndarray:
        """The state (world, 6,) the next plan starts from.

        Closed loop (``feedback``, or before the first plan): the measured CoM position, a velocity,
        the last plan's prediction (15) moved by ``velocity_gain`` (1: all the way) towards the
        measured one (:func:`~humanoid_srf.walking.estimator.observed_velocity`), and an acceleration,
        which nothing measures directly: the last plan's prediction moved by ``measured_acceleration``
        (0: none, 1: all the way) towards the one the measured (filtered) CoP ``cop`` implies
        (:func:`~humanoid_srf.walking.estimator.cop_acceleration`).  Open loop: the last plan's
        prediction (a diagnostic of the tracking alone).
        """
        if not feedback and self.plan is not None:
            return self.predicted_state()
        acceleration = self.predicted_acceleration()
        if measured_acceleration != 0.0 and cop is not None and self.plan is not None:
            omega = self.config.robot.omega
            gait = self.gait
            measured = cop_acceleration(
                measurement.com,
                cop,
                gait.support_foot,
                omega,
                cop_margin,
                gait.support_yaw,
                half_size=measurement.sole_half_size,
            )
            acceleration = acceleration + measured_acceleration * (measured - acceleration)
        state = lipm_state(measurement, acceleration)
        if velocity_gain != 1.0 and self.plan is not None:
            state = observed_velocity(self.predicted_state(), state, velocity_gain)
        return state

    def predicted_state(self) -> np.ndarray:
        """The state (world, 6,) the last plan predicts one sample after it was made, by (15)."""
        if self.plan is None:
            return self.x_plan.copy()
        return self._A @ self.x_plan + self._B @ self.plan.jerk

    def _committed_step(self, landed_sole: np.ndarray | None) -> np.ndarray | None:
        """The point the landing step is pinned to at this phase (None where the MPC pins nothing):
        ``landed_sole`` when given, else the last plan's first step."""
        mpc = self.mpc
        if not mpc.commitment.applies(self.gait.phase, self.config.mpc.samples_per_step):
            return None
        if landed_sole is not None:
            return np.asarray(landed_sole, dtype=float)
        if self.plan is None:
            raise RuntimeError("the landing step is pinned before the first plan")
        return self.plan.footsteps[0]

    def _probe(
        self, state: np.ndarray, args: _PlanArguments, committed: np.ndarray | None
    ) -> tuple[StateProjection, MPCPlan] | None:
        """The normal path of :meth:`solve`: plan from ``state`` itself (the identity projection), or
        None when the probe solve fails (the fault path)."""
        try:
            plan = self.mpc.plan(state, self.gait.support_foot, *args, probe=True, committed_step=committed)
        except InfeasibleMPCError:
            return None
        return StateProjection(np.array(state, dtype=float), 0.0, 0.0, 0.0), plan

    def solve(
        self, state: np.ndarray, velocity_reference: np.ndarray, landed_sole: np.ndarray | None = None
    ) -> PlannerOutput:
        """Plan from ``state`` (world, 6,); only when the MPC cannot plan from it (the measured state
        left X, which the certificate then does not cover) plan from its projection onto X;
        ``velocity_reference`` (2,) is in the frame of the support foot.  At a phase of the MPC's
        :class:`~humanoid_srf.mpc.StepCommitment` the landing step is pinned to ``landed_sole`` (world,
        the swing sole when it touches the floor), else to the last plan's step.

        The normal path is one probe solve of the MPC (:meth:`~humanoid_srf.mpc.WalkingMPC.plan`,
        ``probe=True``); the projection it returns is the identity (zero shifts).  The fault path, the
        projector (:class:`~humanoid_srf.mpc.FeasibleStateProjector`) and a full solve, is counted by
        the metrics with the shifts it made.  With ``project_every_sample`` every sample takes the
        projector's path (see ``WalkSettings.project_every_sample``).

        Raises:
            InfeasibleMPCError: when X is empty at this phase or the MPC has no solution.
        """
        start = time.perf_counter()
        gait = self.gait
        increments = self.increments
        separation = self.mpc.nominal_separation(velocity_reference[1])
        args: _PlanArguments = (gait.phase, velocity_reference, separation, gait.support_yaw, increments)
        committed = self._committed_step(landed_sole)
        probed = None if self.project_every_sample else self._probe(state, args, committed)
        if probed is None:  # the projector's path: every sample, or a fault
            projection = self.projector.project(
                state, gait.support_foot, gait.phase, gait.support_yaw, increments
            )
            plan = self.mpc.plan(projection.state, gait.support_foot, *args, committed_step=committed)
        else:
            projection, plan = probed
        self.plan = plan
        self.x_plan = projection.state
        return PlannerOutput(plan, projection, (time.perf_counter() - start) * 1e3)
