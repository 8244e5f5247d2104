"""The walking loop's components, one by one, without MuJoCo: supervisor, estimator layout, tracker,
planner step, metrics, settle path."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from humanoid_srf.gait import GaitState
from humanoid_srf.lipm import axis_dynamics, state_cop, two_axis
from humanoid_srf.mpc import InfeasibleMPCError, StateProjection, WalkingMPC
from humanoid_srf.params import ConfigError, builtin_spec, talos_nominal
from humanoid_srf.robot.ik import IKTargets
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.walking.commands import CommandEntry, CommandTimeline, RateLimitedCommand
from humanoid_srf.walking.estimator import Measurement, lipm_state, observed_velocity
from humanoid_srf.walking.metrics import TickStatistics, WalkMetrics
from humanoid_srf.walking.planner_step import PlannerStep
from humanoid_srf.walking.sensing import ContactState
from humanoid_srf.walking.settings import WalkSettings
from humanoid_srf.walking.stabilizer import StabilizerOutput
from humanoid_srf.walking.supervisor import FallLimits, Supervisor, WalkMode, fall_reason
from humanoid_srf.walking.tracker import (
    Tracker,
    TrackingReference,
    VelocityIntegral,
    WorldMap,
    settle_path,
    sole_pose,
    stabilized_targets,
)

LEFT, RIGHT = np.array([0.0, 0.1]), np.array([0.0, -0.1])


#: Half length and half width [m] of Talos's sole box.
TALOS_HALF_SOLE = builtin_spec("talos").sole.half_size
#: Where Talos's sole box centre lies ahead of its sole frame [m].
CENTER_X = builtin_spec("talos").sole.center_x


def _measurement(
    com=(0.0, 0.0, 0.85),
    velocity=(0.0, 0.0, 0.0),
    cop=(0.0, 0.0),
    left=True,
    right=True,
    others=(),
    base_height=0.95,
    tilt=0.0,
) -> Measurement:
    contacts = ContactState(None if cop is None else np.array(cop), 900.0, left, right, tuple(others))
    return Measurement(
        np.array(com),
        np.array(velocity),
        LEFT.copy(),
        RIGHT.copy(),
        contacts,
        base_height,
        tilt,
        sole_half_size=TALOS_HALF_SOLE,
    )


# ------------------------------------------------------------------------------------ settle path


OMEGA = 3.86


def _settle(t: float, duration: float = 1.5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    start, velocity, goal = np.array([0.1, -0.05]), np.array([0.3, -0.15]), np.array([0.05, 0.0])
    return settle_path(start, velocity, goal, t, duration, OMEGA)


def test_settle_path_starts_at_the_measured_state_with_the_cop_at_its_capture_point() -> None:
    position, velocity, acceleration = _settle(0.0)
    np.testing.assert_allclose(position, [0.1, -0.05], atol=1e-15)
    np.testing.assert_allclose(velocity, [0.3, -0.15], atol=1e-12)
    capture_point = position + velocity / OMEGA
    np.testing.assert_allclose(position - acceleration / OMEGA**2, capture_point, atol=1e-12)


def test_settle_path_is_the_lipm_brought_to_rest_at_the_goal() -> None:
    h = 1e-6
    for t in (0.3, 0.9, 1.4, 1.7, 2.5):  # inside the quintic and after it
        (p1, v1, _), (p0, v0, _), (_, v, a) = _settle(t + h), _settle(t - h), _settle(t)
        np.testing.assert_allclose((p1 - p0) / (2 * h), v, atol=1e-8)
        np.testing.assert_allclose((v1 - v0) / (2 * h), a, atol=1e-8)
    position, velocity, _ = _settle(1.5)
    np.testing.assert_allclose(position + velocity / OMEGA, [0.05, 0.0], atol=1e-12)  # xi at the goal
    position, velocity, _ = _settle(6.0)  # 4.5 s after: the CoM decays onto xi as exp(-omega t)
    np.testing.assert_allclose(position, [0.05, 0.0], atol=1e-6)
    np.testing.assert_allclose(velocity, 0.0, atol=1e-5)


def test_settle_path_cop_stays_near_the_segment_from_the_capture_point_to_the_goal() -> None:
    """``p = xi - xi'/omega`` leaves the segment by at most ``1.875 |xi_0 - goal| / (omega T)``."""
    duration = 1.5
    xi_0 = np.array([0.1, -0.05]) + np.array([0.3, -0.15]) / OMEGA
    goal = np.array([0.05, 0.0])
    bound = 1.875 * np.linalg.norm(xi_0 - goal) / (OMEGA * duration)
    direction = (xi_0 - goal) / np.linalg.norm(xi_0 - goal)
    for t in np.linspace(0.0, 3.0, 61):
        position, _, acceleration = _settle(float(t), duration)
        cop = position - acceleration / OMEGA**2
        along = float((cop - goal) @ direction)
        across = cop - goal - along * direction
        assert -1e-12 <= along <= np.linalg.norm(xi_0 - goal) + bound + 1e-12
        assert np.linalg.norm(across) < 1e-12


def test_settle_path_of_zero_duration_puts_the_capture_point_at_the_goal() -> None:
    start, velocity, goal = np.zeros(2), np.ones(2), np.array([1.0, 2.0])
    position, _, acceleration = settle_path(start, velocity, goal, 0.0, 0.0, OMEGA)
    np.testing.assert_allclose(position - acceleration / OMEGA**2, goal, atol=1e-12)
    position, _, _ = settle_path(start, velocity, goal, 5.0, 0.0, OMEGA)
    np.testing.assert_allclose(position, goal, atol=1e-7)


# ------------------------------------------------------------------------------------ supervisor


def test_command_ramps_then_stops() -> None:
    settings = WalkSettings(speed=0.3, lateral=-0.1, ramp=1.0, stop_at=5.0)
    supervisor = Supervisor(settings, 0.01, settings.timeline())
    np.testing.assert_allclose(supervisor.command(0.0), [0.003, -0.001])
    np.testing.assert_allclose(supervisor.command(0.49), [0.15, -0.05])
    np.testing.assert_allclose(supervisor.command(2.0), [0.3, -0.1])
    np.testing.assert_array_equal(supervisor.command(5.0), [0.0, 0.0])
    assert not supervisor.stop_commanded(4.99) and supervisor.stop_commanded(5.0)
    no_ramp = Supervisor(
        WalkSettings(speed=0.2, ramp=0.0), 0.01, WalkSettings(speed=0.2, ramp=0.0).timeline()
    )
    np.testing.assert_array_equal(no_ramp.command(0.0), [0.2, 0.0])


def test_rate_limited_command_moves_at_most_its_acceleration_towards_the_timeline() -> None:
    # A reversal from (0.3, 0.1) to (-0.2, -0.1) at 2 s with a 1 s ramp: 0.54 m/s in 1 s, five times
    # the bound of 0.1 m/s^2.
    timeline = CommandTimeline((CommandEntry(0.0, 0.3, 0.1), CommandEntry(2.0, -0.2, -0.1)), ramp=1.0)
    period, acceleration = 0.01, 0.1
    limited = RateLimitedCommand(timeline, acceleration, period)
    values = np.array([limited.at(i * period) for i in range(1201)])
    moves = np.linalg.norm(np.diff(values, axis=0), axis=1)
    assert moves.max() <= acceleration * period * (1 + 1e-12)
    np.testing.assert_allclose(values[-1], [-0.2, -0.1], atol=1e-12)  # reached by 12 s
    # each value lies on the segment from the one before to the timeline's (the envelope is convex)
    for i in (50, 250, 400):
        before, target, value = values[i - 1], timeline.at(i * period), values[i]
        step = value - before
        assert abs(step[0] * (target - before)[1] - step[1] * (target - before)[0]) < 1e-15
    np.testing.assert_allclose(limited.at(3.0), values[300])  # any order of queries: the same values


def test_rate_limited_command_without_a_bound_is_the_timeline() -> None:
    timeline = CommandTimeline.constant(0.3, -0.1, ramp=1.0, yaw_rate=0.2)
    limited = RateLimitedCommand(timeline, float("inf"), 0.01)
    for t in (0.0, 0.37, 1.5):
        np.testing.assert_array_equal(limited.at(t), timeline.at(t))
    with pytest.raises(ValueError, match="acceleration"):
        RateLimitedCommand(timeline, 0.0, 0.01)


def test_supervisor_follows_the_command_at_its_acceleration_and_stops_at_once() -> None:
    settings = WalkSettings(speed=0.3, ramp=0.0, stop_at=2.0, yaw_rate=0.2)
    supervisor = Supervisor(settings, 0.01, settings.timeline(), command_acceleration=0.1)
    assert supervisor.yaw_rate(0.0) == 0.2  # the yaw rate steps: the bound is on the velocity
    # the command of the period that ends at 1 s: 101 control periods from rest at 0.1 m/s^2
    np.testing.assert_allclose(supervisor.command(0.99), [0.101, 0.0], atol=1e-12)
    np.testing.assert_array_equal(supervisor.command(2.0), [0.0, 0.0])


@pytest.mark.parametrize("bound", [0.0, -0.1, float("nan"), True])
def test_command_acceleration_that_is_not_a_positive_bound_is_refused(bound: float) -> None:
    with pytest.raises(ConfigError, match=r"walk\.command_acceleration"):
        WalkSettings(command_acceleration=bound).validate(talos_nominal())


def test_supervisor_modes_follow_the_stop_and_the_gait() -> None:
    supervisor = Supervisor(WalkSettings(stop_at=2.0), 0.01, WalkSettings().timeline())
    assert supervisor.mode is WalkMode.WEIGHT_SHIFT
    assert supervisor.update(1.0, gait_standing=False) is WalkMode.WALKING
    assert supervisor.update(2.5, gait_standing=False) is WalkMode.STOPPING
    assert supervisor.update(3.0, gait_standing=True) is WalkMode.STANDING


@pytest.mark.parametrize(
    ("changes", "fragment"),
    [
        ({}, ""),
        ({"base_height": 0.55}, "base height 0.55"),
        ({"tilt": 0.6}, "trunk tilt 0.60"),
        ({"others": ("arm_left_7_link_collision",)}, "non-foot contact"),
    ],
)
def test_fall_reason(changes: dict, fragment: str) -> None:
    reason = fall_reason(_measurement(**changes), FallLimits())
    assert (fragment in reason) if fragment else reason == ""


def test_fall_limits_are_parameters() -> None:
    assert fall_reason(_measurement(base_height=0.7), FallLimits(min_base_height=0.8)).startswith(
        "base height"
    )


# ------------------------------------------------------------------------------------ estimator


def test_lipm_state_layout_is_that_of_equation_16() -> None:
    m = _measurement(com=(1.0, 2.0, 0.85), velocity=(3.0, 4.0, 0.5))
    np.testing.assert_array_equal(lipm_state(m, np.array([5.0, 6.0])), [1.0, 3.0, 5.0, 2.0, 4.0, 6.0])


def test_observed_velocity_moves_only_the_velocity_by_its_gain() -> None:
    predicted = np.array([1.0, 0.2, 3.0, 2.0, -0.1, 4.0])
    measured = np.array([1.1, 0.4, 5.0, 2.1, 0.1, 6.0])
    np.testing.assert_array_equal(observed_velocity(predicted, measured, 1.0), measured)
    estimate = observed_velocity(predicted, measured, 0.25)
    np.testing.assert_allclose(estimate, [1.1, 0.25, 5.0, 2.1, -0.05, 6.0])
    np.testing.assert_array_equal(measured, [1.1, 0.4, 5.0, 2.1, 0.1, 6.0])  # not changed in place


def test_the_observed_state_has_its_gain_times_the_measured_one_step_velocity_error() -> None:
    """With the observer, the estimate's one-step error in ``c'`` is the gain times the measured one
    (what the certificate's D bounds), and the position is the measured one."""
    planner, _ = _planner_and_tracker(WalkSettings())
    planner.advance(walking=True)
    predicted = planner.predicted_state()
    off = np.array([0.004, 0.03, 0.0, -0.002, -0.02, 0.0])
    m = _measurement(
        com=(predicted[0] + off[0], predicted[3] + off[3], 0.85),
        velocity=(predicted[1] + off[1], predicted[4] + off[4], 0.0),
    )
    full = planner.one_step_error(planner.initial_state(m, None))
    observed = planner.one_step_error(planner.initial_state(m, None, velocity_gain=0.3))
    assert full is not None and observed is not None
    np.testing.assert_allclose(observed[[1, 4]], 0.3 * full[[1, 4]], atol=1e-12)
    np.testing.assert_allclose(observed[[0, 3]], full[[0, 3]], atol=1e-12)
    np.testing.assert_allclose(full[[1, 4]], off[[1, 4]], atol=1e-12)


@pytest.mark.parametrize("gain", [0.0, -0.1, 1.5, float("nan")])
def test_velocity_observer_gain_outside_its_interval_is_refused(gain: float) -> None:
    with pytest.raises(ConfigError, match=r"walk\.velocity_observer_gain"):
        WalkSettings(velocity_observer_gain=gain).validate(talos_nominal())


def test_support_polygon_is_the_sole_in_contact() -> None:
    SOLE_HALF_LENGTH, SOLE_HALF_WIDTH = TALOS_HALF_SOLE

    polygon = _measurement(left=False).support_polygon()
    np.testing.assert_allclose(polygon.min(axis=0), RIGHT - np.array([SOLE_HALF_LENGTH, SOLE_HALF_WIDTH]))
    np.testing.assert_allclose(polygon.max(axis=0), RIGHT + np.array([SOLE_HALF_LENGTH, SOLE_HALF_WIDTH]))
    both = _measurement().support_polygon()
    np.testing.assert_allclose(both.max(axis=0)[1], LEFT[1] + SOLE_HALF_WIDTH)


# ------------------------------------------------------------------------------------ metrics


def _reference(com: tuple[float, float], cop: tuple[float, float]) -> TrackingReference:
    """A tracking reference at rest at ``com`` whose CoP is ``cop`` (targets are not read by metrics)."""
    state = np.array([com[0], 0.0, 0.0, com[1], 0.0, 0.0])
    return TrackingReference(None, np.r_[com, 0.85], np.array(cop), state)  # type: ignore[arg-type]


def test_metrics_track_the_cop_only_in_single_support() -> None:
    metrics, omega = WalkMetrics(), 3.4
    single = _measurement(cop=(0.03, -0.1), left=False)
    polygon = single.support_polygon()
    metrics.record_tick(single, polygon, _reference((0.0, 0.0), (0.0, -0.1)), True, omega)
    metrics.record_tick(
        _measurement(cop=(0.0, 0.0)), polygon, _reference((0.0, 0.0), (0.0, 0.0)), True, omega
    )
    metrics.record_tick(single, polygon, _reference((0.0, 0.0), (0.0, 0.0)), False, omega)
    assert metrics.cop_errors == [pytest.approx(0.03)]
    # The double-support CoP (0, 0) lies 0.1 - 0.0672 m outside the right sole alone.
    assert metrics.max_cop == pytest.approx(0.1 - 0.0672)


def test_tick_extrema_in_batches_are_those_of_every_tick(monkeypatch) -> None:
    """The CoP excursion and the feet distance, kept per tick and evaluated in batches (here of 7, so
    that batches end mid-walk), are the extrema of the one-tick functions."""
    from humanoid_srf.walking import metrics as metrics_module
    from humanoid_srf.walking.geometry import outside_distance, polygon_distance, sole_rectangle

    monkeypatch.setattr(metrics_module, "TICK_BATCH", 7)
    rng = np.random.default_rng(0)
    extrema, worst, nearest = TickStatistics(), 0.0, float("inf")
    for tick in range(30):
        centres = rng.normal(scale=0.1, size=(2, 2)) + np.array([[0.0, 0.1], [0.0, -0.1]])
        left, right = (sole_rectangle(c, 0.11, 0.067, rng.normal(scale=0.2)) for c in centres)
        polygon = left if tick % 3 else np.vstack([left, right])[[0, 1, 6, 7]]
        cop = rng.normal(scale=0.15, size=2)
        extrema.add_excursion(cop, polygon)
        extrema.add_feet((left, right))
        worst, nearest = (
            max(worst, outside_distance(cop, polygon)),
            min(nearest, polygon_distance(left, right)),
        )
        if tick in (3, 20):  # reading evaluates what is pending
            assert extrema.max_cop == worst and extrema.min_feet_distance == nearest
    assert extrema.max_cop == worst > 0.0 and extrema.min_feet_distance == nearest


def test_tick_tracking_errors_in_batches_are_the_norms_of_every_tick(monkeypatch) -> None:
    from humanoid_srf.walking import metrics as metrics_module

    monkeypatch.setattr(metrics_module, "TICK_BATCH", 4)
    rng = np.random.default_rng(1)
    from humanoid_srf.walking.geometry import sole_rectangle

    soles = tuple(sole_rectangle(np.array([0.0, y]), 0.1, 0.05) for y in (0.1, -0.1))
    ticks = TickStatistics()
    cops, coms = rng.normal(size=(10, 2, 2)), rng.normal(size=(10, 2, 2))
    for (cop, plan_cop), (com, plan_com) in zip(cops, coms, strict=True):
        ticks.add_gap("cop", cop, plan_cop)
        ticks.add_gap("com", com, plan_com)
        ticks.add_feet(soles)
    assert ticks.cop_errors == [float(np.linalg.norm(a - b)) for a, b in cops]
    assert ticks.max_com_error == max(float(np.linalg.norm(a - b)) for a, b in coms)
    assert ticks.dcm_errors == []


def test_metrics_dcm_error_is_the_capture_point_distance() -> None:
    metrics, omega = WalkMetrics(), 4.0
    moving = _measurement(com=(0.01, 0.0, 0.85), velocity=(0.2, 0.0, 0.0), left=False)
    metrics.record_tick(moving, moving.support_polygon(), _reference((0.0, 0.0), (0.0, 0.0)), True, omega)
    assert metrics.dcm_errors == [pytest.approx(0.01 + 0.2 / 4.0)]


def test_metrics_count_projections_above_the_report_threshold() -> None:
    metrics = WalkMetrics()
    for position, velocity in ((0.0, 0.0), (5e-4, 5e-3), (2e-3, 0.0), (0.0, 0.02)):
        metrics.record_plan(StateProjection(np.zeros(6), 0.0, position, velocity), 1.0)
    assert metrics.projected == 2
    assert metrics.max_projection == pytest.approx(2e-3)
    summary = metrics.summary(
        fall_reason="",
        duration=2.0,
        displacement=np.array([0.5, 0.1]),
        final=_measurement(velocity=(0.3, 0.4, 0.0)),
        simulated=3.0,
        wall=1.5,
        certificate_holds=False,
    )
    assert summary.mean_speed_mps == pytest.approx(0.25)
    assert summary.realtime_factor == pytest.approx(2.0)
    assert summary.final_com_speed_mps == pytest.approx(0.5)
    assert not summary.fell and not summary.certificate_holds


# ------------------------------------------------------------------------------------ tracker


def test_velocity_integral_integrates_and_clips() -> None:
    integral = VelocityIntegral(gain=0.5, limit=0.1)
    integral.update(np.array([0.2, -0.1]), 0.1)
    np.testing.assert_allclose(integral.correction(), [0.01, -0.005])
    for _ in range(100):
        integral.update(np.array([0.2, -0.1]), 0.1)
    np.testing.assert_allclose(integral.correction(), [0.1, -0.1])


def test_velocity_integral_does_not_wind_up() -> None:
    """After 100 s of an unreachable command, the correction leaves its bound at the first sample of
    opposite error (a clip of the output alone would hold it there for ~100 s)."""
    integral = VelocityIntegral(gain=0.5, limit=0.1)
    for _ in range(1000):
        integral.update(np.array([0.2, 0.0]), 0.1)
    np.testing.assert_allclose(integral.integral, [0.2, 0.0])  # saturated state: limit / gain
    integral.update(np.array([-0.2, 0.0]), 0.1)
    assert integral.correction()[0] == pytest.approx(0.1 - 0.5 * 0.02)


def test_velocity_integral_leaks_with_its_time_constant() -> None:
    integral = VelocityIntegral(gain=0.5, limit=0.1, leak=30.0, integral=np.array([0.1, -0.1]))
    for _ in range(300):  # 30 s without error
        integral.update(np.zeros(2), 0.1)
    np.testing.assert_allclose(integral.integral, np.array([0.1, -0.1]) * np.exp(-1.0), rtol=1e-12)


def _planner_and_tracker(settings: WalkSettings) -> tuple[PlannerStep, Tracker]:
    config = talos_nominal()
    planner = PlannerStep(config, GaitState(Phase(0, Side.RIGHT, config.mpc.steps), RIGHT.copy()))
    tracker = Tracker(config, settings, LEFT, RIGHT, sole_center_x=CENTER_X, double_support=0.1)
    x0 = np.zeros(6)
    x0[[0, 3]] = RIGHT + 0.25 * (LEFT - RIGHT)
    planner.solve(x0, np.array([0.2, 0.0]))
    return planner, tracker


def test_planner_step_predicts_by_equation_15_and_lands_on_the_measured_sole() -> None:
    planner, _ = _planner_and_tracker(WalkSettings())
    A0, B0 = axis_dynamics(talos_nominal().mpc.sampling_time)
    expected = two_axis(A0) @ planner.x_plan + two_axis(B0) @ planner.plan.jerk
    np.testing.assert_allclose(planner.predicted_state(), expected)
    np.testing.assert_allclose(planner.predicted_state(), planner.plan.states[1], atol=1e-12)
    switched = []
    for _ in range(8):  # one step of P = 8 samples, re-planning at each sample from the prediction
        switched.append(planner.advance(walking=True))
        planner.solve(planner.predicted_state(), np.array([0.2, 0.0]))
    assert switched == [False] * 7 + [True]
    assert planner.gait.phase == Phase(0, Side.LEFT, planner.gait.phase.steps)
    planner.land(np.array([0.31, 0.12]))
    np.testing.assert_array_equal(planner.gait.support_foot, [0.31, 0.12])


def test_planner_plans_from_the_measured_state_and_projects_only_on_a_fault() -> None:
    """A state in X is planned from as measured (no projection); a state outside X
    (a CoM pushed to 2 m/s) goes through the fault path, which moves it into X and still plans."""
    planner, _ = _planner_and_tracker(WalkSettings())
    planner.advance(walking=True)
    inside = planner.predicted_state()
    out = planner.solve(inside, np.array([0.2, 0.0]))
    assert out.projection.position_shift == 0.0 and out.projection.velocity_shift == 0.0
    np.testing.assert_array_equal(planner.x_plan, inside)
    planner.advance(walking=True)
    pushed = planner.predicted_state()
    pushed[1] += 2.0
    with pytest.raises(InfeasibleMPCError) as probe:  # the probe alone: no fallback, no diagnosis
        WalkingMPC(talos_nominal()).plan(
            pushed, planner.gait.support_foot, planner.gait.phase, np.zeros(2), probe=True
        )
    assert probe.value.groups == {}
    out = planner.solve(pushed, np.array([0.2, 0.0]))
    assert out.projection.velocity_shift > 0.5
    np.testing.assert_allclose(planner.x_plan, out.projection.state)
    assert np.isfinite(out.plan.U).all()


def test_tracker_reference_is_the_plan_at_the_next_sample() -> None:
    settings = WalkSettings()
    planner, tracker = _planner_and_tracker(settings)
    last = round(settings.ik_rate * talos_nominal().mpc.sampling_time) - 1  # tau = T
    reference = tracker.reference(0.0, last, planner.plan, planner.x_plan, planner.gait)
    x1 = planner.plan.states[1]
    np.testing.assert_allclose(reference.com[:2], x1[[0, 3]], atol=1e-12)
    np.testing.assert_allclose(reference.cop, state_cop(x1, talos_nominal().robot.omega), atol=1e-12)
    # Sample 0 of the step is double support: both feet are held where the IK has them.
    assert reference.targets.left_contact and reference.targets.right_contact
    np.testing.assert_allclose(reference.targets.com[:2], reference.com[:2])  # no offset, no lag yet


def test_tracker_sends_the_ik_the_com_offset_less_and_keeps_it_out_of_the_lag() -> None:
    """The plan is of the robot's CoM, the IK's model has no payload: its CoM target is the reference
    less the offset, and the lag (measured CoM, which carries the offset, less the IK's) does not
    count the offset again."""
    settings = WalkSettings()
    planner, tracker = _planner_and_tracker(settings)
    offset = np.array([0.01, -0.02])
    tracker.com_offset = offset
    ik_com = np.array([0.3, 0.1, 0.88])
    tracker.update_lag(np.array([0.3 + 0.01 + 0.002, 0.1 - 0.02, 0.88]), ik_com)
    np.testing.assert_allclose(tracker.lag, [0.002, 0.0], atol=1e-15)
    reference = tracker.reference(0.0, 0, planner.plan, planner.x_plan, planner.gait)
    expected = reference.com[:2] - offset - settings.lag_compensation * tracker.lag
    np.testing.assert_allclose(reference.targets.com[:2], expected, atol=1e-15)


def test_world_map_is_the_rigid_motion_of_the_support_sole_and_its_inverse() -> None:
    """``to_ik`` takes the measured support sole onto the IK's and turns about it by ``yaw``; ``to_mpc``
    undoes it; ``turn_to_ik`` turns a vector without moving it; the default is the identity."""
    world = WorldMap((1.0, 2.0), (1.1, 1.9), 0.5)
    assert world.to_ik(1.0, 2.0) == pytest.approx((1.1, 1.9))
    x, y = world.to_ik(1.3, 2.0)  # 0.3 m ahead of the sole, turned by 0.5 rad
    assert (x, y) == pytest.approx((1.1 + 0.3 * np.cos(0.5), 1.9 + 0.3 * np.sin(0.5)))
    assert world.to_mpc(x, y) == pytest.approx((1.3, 2.0), abs=1e-15)
    assert world.turn_to_ik(0.3, 0.0) == pytest.approx((x - 1.1, y - 1.9))
    assert WorldMap().to_ik(0.2, -0.4) == (0.2, -0.4)


def test_reanchor_turns_the_map_by_the_stance_slips_averaged_over_two_switches() -> None:
    """The map turns by what the stance feet slipped while the IK held them (measured yaw at the next
    switch minus at their landing), averaged over this switch and the one before; a landing's own
    yaw is not a slip.  The swing foot is sent to its plan's yaw plus the map's."""
    _, tracker = _planner_and_tracker(WalkSettings())
    tracker.reanchor(LEFT.copy(), RIGHT.copy(), Side.RIGHT, RIGHT.copy(), 0.1, (0.0, 0.12))
    assert tracker.world.yaw == 0.0  # the left sole has not landed yet: nothing slipped
    assert tracker.foot_yaws[Side.RIGHT] == pytest.approx(0.1)
    support = LEFT + np.array([0.01, 0.0])
    tracker.reanchor(LEFT.copy(), RIGHT.copy(), Side.LEFT, support, 0.2, (0.2, 0.14))
    assert tracker.world.yaw == pytest.approx(-0.01)  # the right sole slipped 0.02: (-0.02 + 0) / 2
    assert tracker.world.to_ik(*support) == pytest.approx(tuple(LEFT))
    tracker.reanchor(LEFT.copy(), RIGHT.copy(), Side.RIGHT, RIGHT.copy(), 0.3, (0.23, 0.3))
    assert tracker.foot_yaws[Side.RIGHT] == pytest.approx(0.29)  # sent with the map's -0.01
    assert tracker.world.yaw == pytest.approx(-0.035)  # the left sole slipped 0.03: (-0.05 - 0.02) / 2
    tracker.reanchor(LEFT.copy(), RIGHT.copy(), Side.LEFT, LEFT.copy(), 0.4)
    assert tracker.world.yaw == 0.0  # no measured yaws: a map without rotation


def test_reanchor_compares_the_yaws_modulo_a_full_turn() -> None:
    """Past half a turn the measured yaws wrap to -pi: a sole that landed at 3.13 rad and is measured
    at -3.13 rad slipped 0.0232 rad, not 2 pi less that."""
    _, tracker = _planner_and_tracker(WalkSettings())
    tracker.reanchor(LEFT.copy(), RIGHT.copy(), Side.RIGHT, RIGHT.copy(), 3.13, (3.1, 3.13))
    tracker.reanchor(LEFT.copy(), RIGHT.copy(), Side.LEFT, LEFT.copy(), 3.2, (3.2, -3.13))
    assert tracker.world.yaw == pytest.approx(-0.5 * (2 * np.pi - 6.26))


def test_tracker_lifts_the_swing_foot_mid_step() -> None:
    settings = WalkSettings()
    planner, tracker = _planner_and_tracker(settings)
    gait = GaitState(Phase(4, Side.RIGHT, planner.gait.phase.steps), RIGHT.copy())  # mid-step
    reference = tracker.reference(0.4, 0, planner.plan, planner.x_plan, gait)
    assert reference.targets.right_contact and not reference.targets.left_contact
    assert reference.targets.left_foot.translation[2] > 0.5 * settings.swing_height
    assert reference.targets.left_foot_velocity is not None


def test_stabilized_targets_move_the_com_and_tilt_only_the_held_soles() -> None:
    """The stabilizer's CoM offset is added; a held sole turns by its (roll, pitch) about its own axes
    (a turned foot keeps its yaw); the swing foot and its pose stay as the swing trajectory has them;
    the height offsets act only in double support."""
    left, right = sole_pose(LEFT, CENTER_X, yaw=0.4), sole_pose(RIGHT, CENTER_X, z=0.03)
    targets = IKTargets(np.array([0.0, 0.0, 0.85]), left, right, left_contact=True, right_contact=False)
    out = StabilizerOutput(
        np.array([0.01, -0.02]),
        *(np.zeros(2),) * 4,
        foot_heights=(0.001, -0.001),
        foot_tilts=(np.array([0.02, -0.03]), np.array([0.05, 0.05])),
    )
    moved = stabilized_targets(targets, out)
    np.testing.assert_allclose(moved.com, [0.01, -0.02, 0.85])
    np.testing.assert_allclose(moved.left_foot.translation, left.translation)  # single support: no height
    expected = left.rotation @ pin.rpy.rpyToMatrix(0.02, -0.03, 0.0)
    np.testing.assert_allclose(moved.left_foot.rotation, expected, atol=1e-12)
    assert moved.right_foot.isApprox(right)  # the swing foot
    assert targets.left_foot.isApprox(left)  # the tracker's targets are not changed in place
    both = stabilized_targets(IKTargets(targets.com, left, right), out)
    assert both.left_foot.translation[2] == pytest.approx(0.001)
    assert both.right_foot.translation[2] == pytest.approx(0.029)


def test_tracker_settles_after_a_stop_from_the_measured_state_without_the_lag() -> None:
    """The settle path starts at the measured CoM: the servo lag is in it, and is not anticipated."""
    settings = WalkSettings(settle=1.0, lag_compensation=0.5)
    planner, tracker = _planner_and_tracker(settings)
    tracker.lag = np.array([0.02, 0.0])
    tracker.start_settling(1.0, _measurement(com=(0.05, -0.05, 0.85), velocity=(0.1, 0.0, 0.0)))
    standing = GaitState(Phase(0, Side.RIGHT, 0), RIGHT.copy(), walking=False)
    end = tracker.reference(5.0, 0, planner.plan, planner.x_plan, standing)
    # 3 s after the settle: the capture point at the middle, the CoM on it to exp(-3 omega)
    np.testing.assert_allclose(end.com[:2], (LEFT + RIGHT) / 2, atol=1e-6)
    np.testing.assert_allclose(end.targets.com[:2], end.com[:2], atol=1e-12)
    np.testing.assert_allclose(end.targets.com_velocity, np.zeros(3), atol=1e-5)
    np.testing.assert_allclose(end.cop, (LEFT + RIGHT) / 2, atol=1e-6)  # the CoP of the settle path
    start = tracker.reference(1.0 - 0.01, 0, planner.plan, planner.x_plan, standing)
    np.testing.assert_allclose(start.com[:2], [0.05, -0.05], atol=1e-12)
    np.testing.assert_allclose(start.targets.com[:2], [0.05, -0.05], atol=1e-12)  # no lag term
    walking = tracker.reference(1.0 - 0.01, 0, planner.plan, planner.x_plan, planner.gait)
    assert walking.targets.com[0] == pytest.approx(walking.com[0] - 0.5 * 0.02, abs=1e-12)


def test_velocity_reference_is_the_command_alone_when_stopping() -> None:
    _, tracker = _planner_and_tracker(WalkSettings(velocity_integral_gain=1.0))
    command = np.array([0.3, 0.0])
    first = tracker.velocity_reference(command, np.array([0.1, 0.0, 0.0]), stopping=False)
    np.testing.assert_allclose(first, [0.3 + 0.02, 0.0])  # 1/s * 0.1 s * 0.2 m/s
    np.testing.assert_array_equal(tracker.velocity_reference(np.zeros(2), np.zeros(3), stopping=True), [0, 0])
    np.testing.assert_allclose(tracker.velocity_integral.integral, [0.02, 0.0])  # frozen while stopping


def test_one_step_error_is_measured_minus_nominal_successor_in_the_new_support_frame() -> None:
    """``w = x(t+1) - (A x + B kappa)``: zero when the next state is the plan's prediction, and at a
    switch the landing error (measured sole minus planned footstep) appears with the opposite sign."""
    planner, _ = _planner_and_tracker(WalkSettings())
    assert planner.one_step_error(np.zeros(6)) is None  # no successor before the first advance
    for _ in range(7):
        planner.advance(walking=True)
        predicted = (
            planner.nominal_successor
            + np.r_[planner.gait.support_foot[0], 0, 0, planner.gait.support_foot[1], 0, 0]
        )
        np.testing.assert_allclose(planner.one_step_error(predicted), np.zeros(6), atol=1e-12)
        planner.solve(predicted, np.array([0.2, 0.0]))
    assert planner.advance(walking=True)  # the switch
    planned = planner.gait.support_foot.copy()
    planner.land(planned + np.array([0.02, -0.01]))
    successor_world = planner.nominal_successor + np.r_[planned[0], 0, 0, planned[1], 0, 0]
    w = planner.one_step_error(successor_world)
    np.testing.assert_allclose(w[[0, 3]], [-0.02, 0.01], atol=1e-12)
    np.testing.assert_allclose(w[[1, 2, 4, 5]], 0.0, atol=1e-12)


@pytest.mark.parametrize("value", ["0", "-0.1", "nan"])
def test_a_bad_command_acceleration_exits_2_naming_the_flag(value: str, capsys) -> None:
    from humanoid_srf.cli import main

    args = ["walk", "--preset", "talos_nominal", "--duration", "1", "--command-acceleration", value]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "--command-acceleration" in err and "> 0" in err and "Traceback" not in err
