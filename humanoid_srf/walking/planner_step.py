"""The planner step: what the walking loop does at every MPC sample (every T).

1. advance the gait by one sample (:func:`~humanoid_srf.gait.advance_gait`); at a foot switch the new
   support foot is where the sole *really* landed (:meth:`PlannerStep.land`), so the MPC keeps planning
   from reality;
2. solve the MPC (:class:`~humanoid_srf.mpc.WalkingMPC`) from the measured state;
3. only when it cannot (the measured state left X: the full robot is not a LIPM, and a push or a
   one-step error outside the certified box D can take it out), the fault path: project the measured
   state onto X (5) (:class:`~humanoid_srf.mpc.FeasibleStateProjector`) and plan from its closest
   point of X; the metrics count every such sample with its shifts.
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
    WalkingMPC,
    support_frame_state,
)
from humanoid_srf.params import WalkingConfig
from humanoid_srf.walking.estimator import Measurement, cop_acceleration, lipm_state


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

    def __init__(self, config: WalkingConfig, gait: GaitState) -> None:
        self.config = config
        self.mpc = WalkingMPC(config)
        self.projector = FeasibleStateProjector(config)
        self.gait = gait
        self.plan: MPCPlan | None = None
        self.x_plan = np.zeros(6)
        self.nominal_successor: np.ndarray | None = None
        A0, B0 = axis_dynamics(config.mpc.sampling_time)
        self._A, self._B = two_axis(A0), two_axis(B0)

    def advance(self, walking: bool) -> bool:
        """Advance the gait one sample after the last plan (no-op before the first); ``walking=False``
        once a stop is commanded.  Returns True at a foot switch."""
        if self.plan is None:
            return False
        previous = self.gait.phase.support
        predicted = self.predicted_state()
        self.gait = advance_gait(self.gait, self.plan, self.config, walking=walking)
        # The nominal successor A x + B kappa (15) in the frame the MPC plans in at t+1: the support foot
        # is the plan's footstep at a switch (before :meth:`land` replaces it by the measured sole).
        self.nominal_successor = support_frame_state(predicted, self.gait.support_foot)
        return self.gait.phase.support != previous

    def one_step_error(self, state: np.ndarray) -> np.ndarray | None:
        """``w_t = x(t+1) - (A x(t) + B kappa(t))`` (6,), layout (16), in the support frame of t+1, for
        the state ``state`` (world) the next plan starts from; None before the second plan.  At a foot
        switch it includes the landing error (the measured sole against the planned footstep)."""
        if self.nominal_successor is None:
            return None
        return support_frame_state(state, self.gait.support_foot) - self.nominal_successor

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
    ) -> np.ndarray:
        """The state (world, 6,) the next plan starts from.

        Closed loop (``feedback``, or before the first plan): the measured CoM position and velocity,
        and an acceleration, which nothing measures directly: the last plan's prediction moved by
        ``measured_acceleration`` (0: none, 1: all the way) towards the one the measured (filtered)
        CoP ``cop`` implies (:func:`~humanoid_srf.walking.estimator.cop_acceleration`).  Open loop:
        the last plan's prediction (a diagnostic of the tracking alone).
        """
        if not feedback and self.plan is not None:
            return self.predicted_state()
        acceleration = self.predicted_acceleration()
        if measured_acceleration != 0.0 and cop is not None and self.plan is not None:
            omega = self.config.robot.omega
            measured = cop_acceleration(measurement.com, cop, self.gait.support_foot, omega, cop_margin)
            acceleration = acceleration + measured_acceleration * (measured - acceleration)
        return lipm_state(measurement, acceleration)

    def predicted_state(self) -> np.ndarray:
        """The state (world, 6,) the last plan predicts one sample after it was made, by (15)."""
        if self.plan is None:
            return self.x_plan.copy()
        return self._A @ self.x_plan + self._B @ self.plan.jerk

    def solve(self, state: np.ndarray, velocity_reference: np.ndarray) -> PlannerOutput:
        """Plan from ``state`` (world, 6,); only when the MPC cannot plan from it (the measured state
        left X, which the certificate then does not cover) plan from its projection onto X.

        The normal path is one probe solve of the MPC (:meth:`~humanoid_srf.mpc.WalkingMPC.plan`,
        ``probe=True``); the projection it returns is the identity (zero shifts).  The fault path, the
        projector (:class:`~humanoid_srf.mpc.FeasibleStateProjector`) and a full solve, is counted by
        the metrics with the shifts it made.

        Raises:
            InfeasibleMPCError: when X is empty at this phase or the MPC has no solution.
        """
        start = time.perf_counter()
        foot, phase = self.gait.support_foot, self.gait.phase
        separation = self.mpc.nominal_separation(velocity_reference[1])
        try:
            self.plan = self.mpc.plan(state, foot, phase, velocity_reference, separation, probe=True)
            projection = StateProjection(np.array(state, dtype=float), 0.0, 0.0, 0.0)
        except InfeasibleMPCError:
            projection = self.projector.project(state, foot, phase)
            self.plan = self.mpc.plan(projection.state, foot, phase, velocity_reference, separation)
        self.x_plan = projection.state
        return PlannerOutput(self.plan, projection, (time.perf_counter() - start) * 1e3)
