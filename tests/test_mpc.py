"""The walking MPC in closed loop on the LIPM: constraints at every sample, tracking, stopping, errors."""

import itertools

import numpy as np
import pytest

from humanoid_srf.constraints import build_constraints, com_region, sole_region, step_region
from humanoid_srf.lipm import capture_point_row, cop_row
from humanoid_srf.mpc import InfeasibleMPCError, WalkingMPC
from humanoid_srf.params import talos
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.simulation import VelocityCommand, simulate_lipm

CONFIG = talos()
T = CONFIG.mpc.sampling_time
FORWARD_END, LATERAL_END, DURATION = 14.0, 18.0, 25.0
TOL = 1e-6


@pytest.fixture(scope="module")
def walk():
    commands = [
        VelocityCommand(0.0, vx=0.3),
        VelocityCommand(FORWARD_END, vy=0.05),
        VelocityCommand(LATERAL_END, stop=True),
    ]
    return simulate_lipm(CONFIG, commands, DURATION)


def test_walk_keeps_cop_and_com_in_their_regions_at_every_sample(walk):
    omega = CONFIG.robot.omega
    for s in walk:
        support = s.gait.phase.support
        cop = (cop_row(omega) @ s.x.reshape(2, 3).T).ravel()
        com = s.x[[0, 3]]
        assert sole_region(CONFIG, support).contains(cop - s.gait.support_foot, TOL), s.time
        assert com_region(CONFIG, support).contains(com - s.gait.support_foot, TOL), s.time


def test_every_plan_meets_all_constraints_and_the_terminal_condition(walk):
    omega = CONFIG.robot.omega
    for s in walk:
        plan = s.plan
        cs = build_constraints(CONFIG, plan.phase)
        x_rel = s.x.copy()
        x_rel[[0, 3]] -= s.gait.support_foot
        assert max(cs.violation(x_rel, plan.U).values()) <= TOL
        end = plan.states[-1].reshape(2, 3)
        xi, p = (capture_point_row(omega) @ end.T).ravel(), (cop_row(omega) @ end.T).ravel()
        assert np.allclose(xi, p, atol=TOL)  # (13): 0-step capturable at the end of every plan
        last_foot = int(plan.foot_of_sample[-1])
        foot = plan.support_foot if last_foot == 0 else plan.footsteps[last_foot - 1]
        side = plan.phase.support if last_foot % 2 == 0 else plan.phase.support.other
        assert sole_region(CONFIG, side).contains(p - foot, TOL)


def _landings(walk):
    """(side, position) of each support foot in order, starting with the initial one."""
    feet = [(walk[0].gait.phase.support, walk[0].gait.support_foot)]
    for s in walk[1:]:
        if s.gait.phase.support != feet[-1][0] or not np.allclose(s.gait.support_foot, feet[-1][1]):
            feet.append((s.gait.phase.support, s.gait.support_foot))
    return feet


def test_footsteps_alternate_stay_in_their_regions_and_never_cross(walk):
    feet = _landings(walk)
    assert len(feet) >= 20
    for (side0, p0), (side1, p1) in itertools.pairwise(feet):
        assert side1 is side0.other
        assert step_region(CONFIG, side0).contains(p1 - p0, TOL)
        left, right = (p1, p0) if side1 is Side.LEFT else (p0, p1)
        assert left[1] - right[1] >= CONFIG.robot.step_region.bounds()[0][1] - TOL


def test_mean_velocity_tracks_the_command(walk):
    t = np.array([s.time for s in walk])
    x = np.array([s.x for s in walk])
    steady = (t >= 3.0) & (t < FORWARD_END)
    mean_vx = (x[steady][-1, 0] - x[steady][0, 0]) / (t[steady][-1] - t[steady][0])
    assert mean_vx == pytest.approx(0.3, rel=0.10)
    # Mean lateral CoM over the step cycle (1.6 s) before each command change (removes the sway).
    cycle = 2 * CONFIG.mpc.step_duration

    def mean_y(end: float) -> float:
        return float(x[(t >= end - cycle) & (t < end), 3].mean())

    sideways = mean_y(LATERAL_END) - mean_y(FORWARD_END)
    # 4 s at a 0.05 m/s command; S (at most 0.0456 m wider than delta) caps the lateral speed near 0.03 m/s.
    assert sideways > 0.04


def test_stop_command_ends_at_rest_with_capture_point_in_the_support_foot(walk):
    last = walk[-1]
    assert last.gait.standing
    assert np.hypot(last.x[1], last.x[4]) < 0.01
    xi = (capture_point_row(CONFIG.robot.omega) @ last.x.reshape(2, 3).T).ravel()
    assert sole_region(CONFIG, last.gait.phase.support).contains(xi - last.gait.support_foot)


def test_infeasible_initial_state_raises_typed_error_naming_the_group():
    mpc = WalkingMPC(CONFIG)
    x = np.zeros(6)
    x[4] = 3.0  # 3 m/s sideways from standstill: cannot be captured within the CoM reach
    with pytest.raises(InfeasibleMPCError) as error:
        mpc.plan(x, np.zeros(2), Phase(0, Side.RIGHT, CONFIG.mpc.steps), np.zeros(2))
    assert error.value.phase == Phase(0, Side.RIGHT, CONFIG.mpc.steps)
    assert error.value.groups and set(error.value.groups) <= {"cop", "com", "step", "terminal"}
    assert np.allclose(error.value.x, x)
    assert "infeasible" in str(error.value)


def test_cop_outside_the_foot_names_the_cop_group():
    mpc = WalkingMPC(CONFIG)
    x = np.zeros(6)
    x[3] = 0.1  # CoM at rest between the feet: its CoP is outside the single support foot
    with pytest.raises(InfeasibleMPCError) as error:
        mpc.plan(x, np.zeros(2), Phase(0, Side.RIGHT, CONFIG.mpc.steps), np.zeros(2))
    assert "cop" in error.value.groups
