"""Turning: the yaw schedule (humanoid_srf.yaw) and the rotated constraints of the one builder."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_srf.constraints import (
    ULayout,
    build_constraints,
    build_transition,
    state_rotation,
    step_region,
    successor_map,
    turned_step_region,
)
from humanoid_srf.feasibility import Verdict
from humanoid_srf.feasibility.verify import certify_transition
from humanoid_srf.mpc import WalkingMPC, support_frame_state, world_frame_state
from humanoid_srf.params import (
    YAW_INWARD_LIMIT,
    ConfigError,
    Polygon,
    YawParameters,
    builtin_spec,
    spec_names,
    talos_nominal,
)
from humanoid_srf.schedule import Phase, Side, cycle_phases, foot_sides
from humanoid_srf.yaw import (
    advance_increments,
    allowed_levels,
    constant_increments,
    entering_step,
    is_inward,
    next_increment,
    quantise,
    relative_yaws,
    rotation,
    yaw_schedule,
)

CONFIG = talos_nominal()
YAW = YawParameters()
#: The schedule's mechanics with both feet allowed +-0.3 (the default limits turning outward to 0.2).
WIDE = YawParameters(outward_limit=0.6)


# ------------------------------------------------------------------------------------ the schedule
def test_inward_is_the_toe_turning_towards_the_stance_foot() -> None:
    assert is_inward(Side.RIGHT, 0.1) and not is_inward(Side.LEFT, 0.1)
    assert is_inward(Side.LEFT, -0.1) and not is_inward(Side.RIGHT, -0.1)
    assert not is_inward(Side.LEFT, 0.0)


def test_the_inward_limit_removes_levels_of_one_sign_per_side() -> None:
    yaw = YawParameters(inward_limit=0.15, outward_limit=0.3)
    assert allowed_levels(Side.LEFT, yaw) == (-0.1, 0.0, 0.1, 0.2, 0.3)
    assert allowed_levels(Side.RIGHT, yaw) == (-0.3, -0.2, -0.1, 0.0, 0.1)


def test_an_increment_moves_one_level_at_most_and_respects_the_limits() -> None:
    assert next_increment(0.3, 0.0, Side.LEFT, WIDE) == 0.1  # rate limit: one level per step
    assert next_increment(0.3, 0.1, Side.LEFT, WIDE) == 0.2
    assert next_increment(0.04, 0.0, Side.LEFT, WIDE) == 0.0
    assert next_increment(-1.0, -0.3, Side.RIGHT, WIDE) == -0.3  # Theta's end
    tight = YawParameters(inward_limit=0.1, outward_limit=0.6)
    # A right foot turning counter-clockwise turns inward: at most 0.1, even from 0.3.
    assert next_increment(0.3, 0.3, Side.RIGHT, tight) == 0.1
    assert next_increment(0.3, 0.3, Side.LEFT, tight) == 0.3
    # The default limits turning outward (a left foot counter-clockwise) to 0.2, inward to 0.349.
    assert next_increment(0.3, 0.3, Side.LEFT, YAW) == 0.2
    assert next_increment(0.3, 0.2, Side.RIGHT, YAW) == 0.3


def test_a_constant_command_without_dither_settles_on_the_nearest_level() -> None:
    plain = YawParameters(dither=False, outward_limit=0.6)
    increments = yaw_schedule([0.3] * 6, Side.LEFT, 0.8, plain)  # 0.24 rad per step
    assert increments == [0.1, 0.2, 0.2, 0.2, 0.2, 0.2]


def test_dither_follows_the_mean_rate_between_levels() -> None:
    increments = yaw_schedule([0.3] * 40, Side.LEFT, 0.8, WIDE)
    assert set(increments) <= set(WIDE.levels)
    assert np.all(np.abs(np.diff(increments)) <= 0.1 + 1e-12)
    # The heading lost while ramping up one level per step is caught up: the total follows 40 x 0.24.
    assert abs(sum(increments) - 40 * 0.24) <= 0.3 + 1e-9
    assert abs(np.mean(increments[10:]) - 0.24) < 0.02


def test_a_command_beyond_theta_does_not_wind_up() -> None:
    increments = yaw_schedule([2.0] * 10 + [0.0] * 6, Side.LEFT, 0.8, WIDE)
    assert increments[9] == 0.3
    assert increments[-1] == 0.0  # back to straight within a few steps after the command stops


def test_quantise_without_turning_is_exactly_zero() -> None:
    assert quantise(0.0, 0.0, 0.0, Side.LEFT, 0.8, YAW) == (0.0, 0.0)
    assert relative_yaws((0.0, 0.0)) == (0.0, 0.0)
    assert relative_yaws((0.1, 0.2)) == pytest.approx((0.1, 0.3))


def test_increments_shift_at_a_switch_and_change_only_for_the_entering_step() -> None:
    mpc = CONFIG.mpc
    P = mpc.samples_per_step
    assert entering_step(Phase(0, Side.RIGHT, 2), mpc) == 2  # step 2 enters at sample 0 -> 1
    assert advance_increments((0.1, 0.2), Phase(0, Side.RIGHT, 2), mpc, entering=0.3) == (0.1, 0.3)
    assert entering_step(Phase(3, Side.RIGHT, 2), mpc) == 0
    assert advance_increments((0.1, 0.2), Phase(3, Side.RIGHT, 2), mpc, entering=0.3) == (0.1, 0.2)
    # At a switch the new last step holds the increment of its own side's step (two before it).
    assert advance_increments((0.1, 0.2), Phase(P - 1, Side.RIGHT, 2), mpc) == (0.2, 0.1)


def test_yaw_parameters_are_validated() -> None:
    for bad, field in (
        (YawParameters(levels=(0.1, 0.0)), "yaw.levels"),
        (YawParameters(levels=(-0.1, 0.1)), "yaw.levels"),
        (YawParameters(levels=(0.0, 2.0)), "yaw.levels"),
        (YawParameters(inward_limit=-0.1), "yaw.inward_limit"),
        (YawParameters(outward_limit=math.nan), "yaw.outward_limit"),
    ):
        with pytest.raises(ConfigError) as error:
            bad.validate()
        assert error.value.field == field
    assert WIDE.max_rate(0.8) == pytest.approx(0.3 / 0.8)
    # Default: outward at most 0.2, the inward steps 0.3 (one level away): 0.25 per step.
    assert YAW.max_rate(0.8) == pytest.approx(0.25 / 0.8)
    assert YawParameters(outward_limit=0.0).max_rate(0.8) == pytest.approx(0.05 / 0.8)


@pytest.mark.parametrize("name", spec_names())
def test_the_default_inward_limit_is_within_each_robots_hip_yaw_limits(name: str) -> None:
    """Every robot of ``models/`` turns a toe inward by :data:`YAW_INWARD_LIMIT` and outward by the
    default outward limit within its hip yaw joints' ranges (Talos: exactly its inward limit)."""
    pytest.importorskip("pinocchio")
    from humanoid_srf.robot.model import load_robot_model

    spec = builtin_spec(name)
    model = load_robot_model(spec).model
    left, right = (model.joints[model.getJointId(j)].idx_q for j in spec.joints.hip_yaw)
    # Left hip yaw > 0 turns the left toe outward (counter-clockwise); the right leg mirrors it.
    inward = min(-model.lowerPositionLimit[left], model.upperPositionLimit[right])
    outward = min(model.upperPositionLimit[left], -model.lowerPositionLimit[right])
    assert inward >= YAW_INWARD_LIMIT - 1e-12
    assert outward >= YawParameters().outward_limit
    if name == "talos":
        assert inward == pytest.approx(YAW_INWARD_LIMIT)


# -------------------------------------------------------------------------- the rotated builder
def _region_corners(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    return Polygon(tuple(map(tuple, A)), tuple(b)).vertices()


def test_zero_increments_give_the_straight_matrices_exactly() -> None:
    for phase in cycle_phases(CONFIG.mpc):
        straight = build_transition(CONFIG, phase)
        zero = build_transition(CONFIG, phase, increments=constant_increments(CONFIG.mpc, 0.0))
        for a, b in ((straight.current, zero.current), (straight.following, zero.following)):
            for name in ("E", "F", "d", "E_eq", "F_eq", "d_eq"):
                assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert np.array_equal(straight.M, zero.M)


def test_the_cop_region_of_a_turned_foot_has_the_turned_corners() -> None:
    """(10) on step 1 turned by 0.3 rad: with the state fixed at 0 and all jerks 0 except that
    footstep 1 sits at s, the set of CoPs allowed at a sample on step 1 is s + R(0.3) P: its
    corners are the sole corners, rotated by hand."""
    phase = Phase(0, Side.RIGHT, 2)
    theta = 0.3
    cs = build_constraints(CONFIG, phase, (theta, 0.0))
    k = CONFIG.mpc.samples_per_step + 1  # a sample on step 1
    rows = [r for r, (g, s) in enumerate(zip(cs.groups, cs.samples, strict=True)) if g == "cop" and s == k]
    # The CoP p_k depends on U; relative to footstep 1 the rows read A' (p - s_1) <= b: recover A'
    # from the footstep columns (coefficient -A').
    cols = list(cs.layout.step_columns(1))
    A_rot = -cs.F[np.ix_(rows, cols)]
    corners = _region_corners(A_rot, cs.d[rows])
    half_l, half_w = 0.2208 / 2, 0.1344 / 2
    c, s = math.cos(theta), math.sin(theta)
    expected = [(c * x - s * y, s * x + c * y) for x, y in ((half_l, half_w), (-half_l, half_w))]
    expected += [(c * x - s * y, s * x + c * y) for x, y in ((-half_l, -half_w), (half_l, -half_w))]
    for corner in expected:
        assert np.min(np.linalg.norm(corners - np.array(corner), axis=1)) < 1e-12


def _rows(cs, group: str, index: int) -> list[int]:
    return [r for r, key in enumerate(zip(cs.groups, cs.samples, strict=True)) if key == (group, index)]


def _shifted_over_a_switch(U: np.ndarray, turn: float) -> np.ndarray:
    """The plan U one sample later, across a foot switch onto step 1 turned by ``turn``: the jerks
    shifted by a sample (the last one repeated), the footsteps relative to step 1 (the new support) and
    shifted by a step (the last one extrapolated), then all rotated by ``-turn`` into its frame."""
    layout = ULayout(CONFIG.mpc.horizon, CONFIG.mpc.steps)
    jerks, steps = [], []
    for axis in range(2):
        u = U[layout.jerk(axis)]
        rel = U[layout.step(axis)] - U[layout.step(axis)][0]
        jerks.append(np.r_[u[1:], u[-1]])
        steps.append(np.r_[rel[1:], 2 * rel[-1] - (rel[-2] if len(rel) > 1 else 0.0)])
    R = rotation(-turn)
    shifted = np.empty_like(U)
    for (x_cols, y_cols), pair in (
        ((layout.jerk(0), layout.jerk(1)), jerks),
        ((layout.step(0), layout.step(1)), steps),
    ):
        shifted[x_cols], shifted[y_cols] = R @ np.stack(pair)
    return shifted


def test_the_com_region_turns_with_the_foot_of_its_sample_and_step_region_with_the_previous() -> None:
    phase = Phase(0, Side.RIGHT, 2)
    d1, d2 = 0.2, -0.1
    cs = build_constraints(CONFIG, phase, (d1, d2))
    straight = build_constraints(CONFIG, phase)
    P = CONFIG.mpc.samples_per_step
    # The CoM region at a sample on the current foot is not turned; on step 1 it is turned by d1.
    r0 = _rows(cs, "com", 0)
    assert np.array_equal(cs.E[r0], straight.E[r0])
    r1 = _rows(cs, "com", P + 1)
    cols = list(cs.layout.step_columns(1))
    np.testing.assert_allclose(
        -cs.F[np.ix_(r1, cols)], CONFIG.robot.com_region.mirrored().A_array @ rotation(d1).T
    )
    # Step 2 relative to step 1: S of a step from the left foot (step 1 is a left step), turned by
    # d1 and moved in by the extra reach of a sole turned by d2.
    r2 = _rows(cs, "step", 2)
    region = turned_step_region(CONFIG, Side.LEFT, d2)
    np.testing.assert_allclose(
        cs.F[np.ix_(r2, list(cs.layout.step_columns(2)))], region.A_array @ rotation(d1).T
    )
    np.testing.assert_allclose(cs.d[r2], region.b_array)


def test_the_turned_step_region_keeps_the_turned_sole_clear_of_the_stance_foot() -> None:
    """The no-crossing edge of S (y >= width + 2 cm for a left step) moves in by exactly the extra
    lateral reach of the turned sole: L/2 |sin d| + W/2 cos d - W/2."""
    d = 0.3
    region = turned_step_region(CONFIG, Side.RIGHT, d)
    (_, y_min), _ = region.bounds()
    (_, y0), _ = CONFIG.robot.step_region.bounds()
    L, W = 0.2208, 0.1344
    assert y_min - y0 == pytest.approx(L / 2 * math.sin(d) + W / 2 * math.cos(d) - W / 2)
    assert turned_step_region(CONFIG, Side.RIGHT, 0.0) == CONFIG.robot.step_region


@pytest.mark.parametrize("side", [Side.RIGHT, Side.LEFT])
@pytest.mark.parametrize("d", [0.3, -0.3])
def test_the_turned_step_region_keeps_the_reach_of_the_foot_centre(side, d) -> None:
    """Only the no-crossing edge moves: the front, back and outer edges of S bound where the foot
    centre may go (the leg's reach), which turning the sole about its centre does not change."""
    straight = step_region(CONFIG, side)
    turned = turned_step_region(CONFIG, side, d)
    moved = np.flatnonzero(turned.b_array != straight.b_array)
    assert moved.tolist() == [3]  # the rectangle's inner lateral edge, b < 0
    assert straight.A[3][1] == side.sign and straight.b[3] < 0.0


def test_an_outward_first_step_of_0_2_rad_is_strongly_recursively_feasible_at_the_new_step() -> None:
    """With every edge of S moved in, (6) fails here by 1.25 mm (the successor needs the
    first step's centre 2 cm beyond the shrunk outer edge); with the reach edges kept it holds."""
    cert = certify_transition(CONFIG, Phase(0, Side.RIGHT, 2), increments=(0.2, 0.2), entering=0.2)
    assert cert.verdict == Verdict.HOLDS, cert.reason


def test_the_switch_re_expresses_the_state_in_the_turned_frame() -> None:
    rng = np.random.default_rng(3)
    x, kappa = rng.normal(size=6), rng.normal(size=4)
    yaw = 0.25
    M, _ = successor_map(CONFIG, True, yaw)
    straight, _ = successor_map(CONFIG, True)
    world_next = straight @ np.concatenate([x, kappa])  # positions relative to s_1, old axes
    expected = state_rotation(-yaw) @ world_next
    np.testing.assert_allclose(M @ np.concatenate([x, kappa]), expected)
    assert np.any(M[:3, 3:6] != 0.0)  # x and y coupled
    # The same as mapping through the world frame with the frame helpers.
    foot = np.array([kappa[2], kappa[3]])
    world = world_frame_state(straight[:, :8] @ np.concatenate([x, kappa[:2]]), np.zeros(2))
    np.testing.assert_allclose(support_frame_state(world, foot, yaw), expected)


def test_the_mpc_plans_turned_footsteps_inside_their_turned_regions() -> None:
    mpc = WalkingMPC(CONFIG)
    phase = Phase(0, Side.RIGHT, 2)
    x = np.zeros(6)
    foot, yaw = np.array([1.0, 2.0]), 0.7
    x[[0, 3]] = foot + rotation(yaw) @ np.array([0.0, 0.05])
    plan = mpc.plan(x, foot, phase, np.zeros(2), None, yaw, (0.2, 0.3))
    np.testing.assert_allclose(plan.footstep_yaws, [0.9, 1.2])
    # Step 1 (a left step) lies in S turned with the support foot (yaw 0.7).
    local = rotation(-yaw) @ (plan.footsteps[0] - foot)
    assert turned_step_region(CONFIG, Side.RIGHT, 0.2).contains(local, tol=1e-6)
    # Turning in place the step goes sideways in the foot's frame and the CoP stays under the feet.
    assert abs(local[0]) < 0.1 and local[1] > 0.15


def test_the_turning_cases_cover_every_pair_the_walk_schedules() -> None:
    """Run the planner's schedule on the LIPM through a mixed yaw command: every (phase, increments,
    entering) it produces is among :func:`turning_cases` (what a certificate of Theta must cover)."""
    from humanoid_srf.gait import initial_gait
    from humanoid_srf.lipm import axis_dynamics, two_axis
    from humanoid_srf.simulation import standing_state
    from humanoid_srf.walking.planner_step import PlannerStep
    from humanoid_srf.yaw import turning_cases

    A0, B0 = axis_dynamics(CONFIG.mpc.sampling_time)
    A, B = two_axis(A0), two_axis(B0)
    gait = initial_gait(CONFIG)
    planner, x = PlannerStep(CONFIG, gait), standing_state(gait)
    seen = set()
    for rate in [0.0] * 5 + [0.3] * 40 + [-0.37] * 40 + [0.1] * 30:
        phase, before = planner.gait.phase, planner.increments
        if planner.plan is not None:  # the first sample plans before any advance
            planner.advance(walking=True, yaw_rate=rate)
            j = entering_step(phase, CONFIG.mpc)
            entering = planner.increments[j - 1] if j >= 1 else None
            assert (before, entering) in turning_cases(phase, CONFIG.mpc, YAW), (phase, before, entering)
            seen.add((phase, before, entering))
        x = A @ x + B @ planner.solve(x, np.zeros(2)).plan.jerk
    assert len(seen) > 40
    assert any(len(set(b)) > 1 for _, b, _ in seen)  # neighbour changes happened


@pytest.mark.parametrize("rate", [0.3, -0.3, 0.1])
def test_a_turn_commanded_from_standing_starts_with_the_first_step(rate) -> None:
    """Before the first plan the predicted steps take the schedule's increments (one level of Theta
    per step from the standing foot's 0), a tuple the certificate of turning covers; the first plan
    turns its footsteps by them; once planned, the steps in the horizon are committed."""
    from humanoid_srf.gait import initial_gait
    from humanoid_srf.simulation import standing_state
    from humanoid_srf.walking.planner_step import PlannerStep
    from humanoid_srf.yaw import turning_cases

    gait = initial_gait(CONFIG)
    planner = PlannerStep(CONFIG, gait)
    planner.schedule_first_steps(rate)
    first_side = foot_sides(gait.phase, CONFIG.mpc.steps + 1)[1]
    expected = tuple(yaw_schedule([rate] * CONFIG.mpc.steps, first_side, CONFIG.mpc.step_duration, YAW))
    assert planner.increments == expected and any(expected)
    assert expected[0] == pytest.approx(math.copysign(0.1, rate))  # one level from the standing 0
    assert any(t == expected for t, _ in turning_cases(gait.phase, CONFIG.mpc, YAW))
    plan = planner.solve(standing_state(gait), np.zeros(2)).plan
    np.testing.assert_allclose(plan.footstep_yaws, np.cumsum(expected))
    with pytest.raises(RuntimeError, match="before the first plan"):
        planner.schedule_first_steps(rate)


@pytest.mark.parametrize("increments", [(0.2, 0.3), (-0.3, -0.2), (0.0, 0.1)])
def test_the_successor_sees_the_same_constraints_after_a_turned_switch(increments) -> None:
    """At a foot switch onto a turned foot, the successor ``M (x, kappa)`` and the plan shifted into
    the new foot's frame meet the CoP and CoM rows of the next phase exactly as the plan met those one
    sample later in the current phase: the builder, ``successor_map`` and ``advance_increments`` agree
    on the frames (what the certificate of Theta relies on)."""
    P = CONFIG.mpc.samples_per_step
    phase = Phase(P - 1, Side.RIGHT, CONFIG.mpc.steps)
    transition = build_transition(CONFIG, phase, increments=increments)
    mpc = WalkingMPC(CONFIG)
    x = np.array([0.0, 0.1, 0.0, 0.05, 0.2, 0.0])
    plan = mpc.plan(x, np.zeros(2), phase, np.array([0.1, 0.0]), None, 0.0, increments)
    U = plan.U
    x_next = transition.successor(x, U[transition.kappa_idx])
    U_next = _shifted_over_a_switch(U, increments[0])
    now, later = transition.current, transition.following
    for group in ("cop", "com"):
        for k in range(CONFIG.mpc.horizon):
            a = (now.E @ x + now.F @ U - now.d)[_rows(now, group, k + 1)]
            b = (later.E @ x_next + later.F @ U_next - later.d)[_rows(later, group, k)]
            np.testing.assert_allclose(b, a, atol=1e-9, err_msg=f"{group} k={k}")
