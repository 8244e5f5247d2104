"""The walking MPC in closed loop on the LIPM: constraints at every sample, tracking, stopping, errors."""

import dataclasses
import itertools

import numpy as np
import pytest

from humanoid_srf.constraints import build_constraints, com_region, sole_region, step_region
from humanoid_srf.lipm import capture_point_row, cop_row, simulate
from humanoid_srf.mpc import FeasibleStateProjector, InfeasibleMPCError, StepCommitment, WalkingMPC
from humanoid_srf.params import hrp2, talos, talos_nominal
from humanoid_srf.schedule import Phase, Side, foot_indices
from humanoid_srf.simulation import VelocityCommand, simulate_lipm

CONFIG = talos_nominal()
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


# -------------------------------------------------------------------------------------- fallback


def test_a_solve_the_active_set_does_not_accept_is_retried_with_proxsuite():
    """When the DAQP solve is not accepted (here: made to report a failure), the plan comes from the
    proxsuite fallback, counted in ``fallbacks``: the same QP, so the same plan to proxsuite's
    tolerance.  A probe does not fall back: it raises with no diagnosis (the caller's fault path)."""
    phase = Phase(0, Side.RIGHT, CONFIG.mpc.steps)
    x, v = np.array([0.0, 0.1, 0.0, 0.0, 0.0, 0.0]), np.array([0.3, 0.0])
    reference = WalkingMPC(CONFIG).plan(x, np.zeros(2), phase, v)
    mpc = WalkingMPC(CONFIG)
    qp = mpc._phase_qp(phase).qp
    solve = qp.solve

    def failing(*args, **kwargs):
        return dataclasses.replace(solve(*args, **kwargs), solved=False, exit_flag=-4)

    qp.solve = failing
    plan = mpc.plan(x, np.zeros(2), phase, v)
    assert mpc.fallbacks == 1
    np.testing.assert_allclose(plan.footsteps, reference.footsteps, atol=1e-5)
    np.testing.assert_allclose(plan.states, reference.states, atol=1e-5)
    with pytest.raises(InfeasibleMPCError) as error:
        mpc.plan(x, np.zeros(2), phase, v, probe=True)
    assert error.value.groups == {} and mpc.fallbacks == 1


# ---------------------------------------------------------------------------------- cost of the QP


def _documented_cost(config, phase, x, v_ref, U) -> float:
    """The cost of the mpc module docstring, evaluated on the LIPM predictions of (x, U) directly."""
    N, m = config.mpc.horizon, config.mpc.steps
    w = config.mpc.weights
    omega2 = config.robot.gravity / config.robot.com_height
    jerks = np.stack([U[:N], U[N : 2 * N]], axis=1)
    steps = np.stack([U[2 * N : 2 * N + m], U[2 * N + m :]], axis=1)
    states = simulate(x, jerks, config.mpc.sampling_time)  # samples 0..N, support frame
    feet = np.vstack([np.zeros(2), steps])  # s_0 = 0: the current support foot
    foot_of = foot_indices(phase, config.mpc)
    cost = 0.0
    for k in range(1, N + 1):
        velocity = states[k, [1, 4]]
        cop = states[k, [0, 3]] - states[k, [2, 5]] / omega2  # (9)
        cost += w.velocity / 2 * np.sum((velocity - v_ref) ** 2)
        cost += w.cop / 2 * np.sum((cop - feet[foot_of[k]]) ** 2)
    cost += w.jerk / 2 * np.sum(jerks**2)
    t_s, delta = config.mpc.step_duration, config.robot.feet_separation
    for j in range(1, m + 1):
        side = phase.support if j % 2 == 0 else phase.support.other
        nominal = np.array([v_ref[0] * t_s, side.sign * delta + v_ref[1] * t_s])  # n_j
        cost += w.footstep / 2 * np.sum((feet[j] - feet[j - 1] - nominal) ** 2)
    return float(cost)


@pytest.mark.parametrize("preset", ["hrp2", "talos"])
@pytest.mark.parametrize("phase", [Phase(3, Side.RIGHT, 2), Phase(7, Side.LEFT, 2), Phase(0, Side.LEFT, 2)])
def test_qp_matrices_are_the_documented_cost(preset, phase):
    """``1/2 U'HU + g'U`` with ``g = G_x x + G_v v + g_0`` equals the docstring's cost up to a constant."""
    config = {"hrp2": hrp2, "talos": talos}[preset]()
    qp = WalkingMPC(config)._phase_qp(phase)
    np.testing.assert_allclose(qp.H, qp.H.T, atol=1e-12)
    rng = np.random.default_rng(7)
    n = qp.H.shape[0]
    for _ in range(3):
        x = rng.normal(scale=[0.05, 0.3, 1.0, 0.05, 0.3, 1.0])
        v_ref = rng.normal(scale=0.3, size=2)
        g = qp.G_x @ x + qp.G_v @ v_ref + qp.g_0
        U1, U2 = rng.normal(size=n), rng.normal(size=n)
        quadratic = [0.5 * U @ qp.H @ U + g @ U for U in (U1, U2)]
        direct = [_documented_cost(config, phase, x, v_ref, U) for U in (U1, U2)]
        assert quadratic[0] - quadratic[1] == pytest.approx(direct[0] - direct[1], rel=1e-9, abs=1e-12)
        # The gradient too, H U + g: central differences are exact on a quadratic (up to rounding).
        eps = 1e-2
        for i in rng.choice(n, size=6, replace=False):
            e = np.zeros(n)
            e[i] = eps
            up, down = (_documented_cost(config, phase, x, v_ref, U1 + s * e) for s in (1.0, -1.0))
            assert (up - down) / (2 * eps) == pytest.approx((qp.H @ U1 + g)[i], rel=1e-7, abs=1e-9)


def test_nominal_separation_keeps_the_trailing_nominal_step_in_s() -> None:
    from humanoid_srf.mpc import NOMINAL_STEP_MARGIN, nominal_separation

    config = talos_nominal()  # S laterally [0.1544, 0.2456] around delta = 0.2, t_s = 0.8 s
    assert nominal_separation(config, 0.0) == config.robot.feet_separation
    assert nominal_separation(config, 0.02) == config.robot.feet_separation  # 0.2 - 0.016 > 0.1644
    s = nominal_separation(config, -0.05)
    assert s == pytest.approx(0.1544 + NOMINAL_STEP_MARGIN + 0.04)
    assert s - 0.05 * 0.8 == pytest.approx(0.1544 + NOMINAL_STEP_MARGIN)  # the trailing step


def test_the_separation_enters_the_gradient_linearly() -> None:
    """``g_0`` is the configured separation's term: ``G_s delta == g_0``, and a plan with
    ``separation=delta`` is the default plan."""
    config = talos_nominal()
    mpc = WalkingMPC(config)
    phase = Phase(3, Side.RIGHT, 2)
    data = mpc._phase_qp(phase)
    np.testing.assert_allclose(data.G_s * config.robot.feet_separation, data.g_0, atol=1e-12)
    assert np.any(data.G_s != 0.0)
    x = np.array([0.01, 0.1, 0.0, 0.05, 0.0, 0.0])
    default = mpc.plan(x, np.zeros(2), phase, np.array([0.1, 0.0]))
    mpc.reset()
    same = mpc.plan(x, np.zeros(2), phase, np.array([0.1, 0.0]), separation=config.robot.feet_separation)
    np.testing.assert_allclose(same.footsteps, default.footsteps, atol=1e-6)
    mpc.reset()
    wide = mpc.plan(x, np.zeros(2), phase, np.array([0.1, 0.0]), separation=0.24)
    assert abs(wide.footsteps[0, 1]) > abs(default.footsteps[0, 1]) + 5e-3  # pulled further out


# --------------------------------------------------------------------- what is solved is what is certified


def test_the_solved_rows_are_the_builders_bit_for_bit() -> None:
    """The MPC's and the projector's QPs are cached per (phase, yaw increments) and their workspaces
    reused; through a walk of keys crossing a foot switch and changes of the increments (each solved
    from a state), the rows they hold and the bounds they solve with equal a fresh
    ``build_constraints`` exactly, and each plan meets the fresh rows."""
    config = talos_nominal()
    P = config.mpc.samples_per_step
    keys = [
        (Phase(P - 2, Side.RIGHT, 2), (0.0, 0.0)),
        (Phase(P - 1, Side.RIGHT, 2), (0.1, 0.2)),
        (Phase(0, Side.LEFT, 2), (0.2, 0.1)),  # the switch, turned
        (Phase(0, Side.LEFT, 2), (0.2, 0.3)),  # the same phase, the increments changed
        (Phase(1, Side.LEFT, 2), (-0.1, 0.0)),
        (Phase(P - 2, Side.RIGHT, 2), (0.0, 0.0)),  # back to the first key (its workspace reused)
    ]
    mpc, projector = WalkingMPC(config), FeasibleStateProjector(config)
    x = np.array([0.0, 0.1, 0.0, 0.0, 0.05, 0.0])
    for phase, increments in keys * 2:
        fresh = build_constraints(config, phase, increments)
        projection = projector.project(x, np.zeros(2), phase, 0.0, increments)
        plan = mpc.plan(projection.state, np.zeros(2), phase, np.array([0.2, 0.0]), None, 0.0, increments)
        data = mpc._phase_qp(phase, increments)
        for name in ("E", "F", "d", "E_eq", "F_eq", "d_eq"):
            assert np.array_equal(getattr(data.constraints, name), getattr(fresh, name)), name
        assert data.constraints.increments == increments
        assert np.array_equal(data.qp.rows, np.vstack([fresh.F_eq, fresh.F]))
        entry = projector._qp(phase, increments)
        assert np.array_equal(
            entry.qp.rows, np.vstack([np.hstack([fresh.E_eq, fresh.F_eq]), np.hstack([fresh.E, fresh.F])])
        )
        assert np.array_equal(entry.upper, fresh.d - projector.margin)
        assert np.array_equal(entry.bounds, np.r_[fresh.d_eq, fresh.d])
        assert max(fresh.violation(projection.state, plan.U).values()) <= 1e-6


def test_the_lateral_step_gain_scales_the_lateral_step_pull_alone() -> None:
    """``k`` multiplies ``v_y t_s`` in the nominal step and nothing else: the gradient's forward
    column and its velocity terms are those of ``k = 1``, the lateral step pull is ``k`` times."""
    from humanoid_srf.mpc import nominal_separation

    config, k, phase = talos_nominal(), 1.6, Phase(3, Side.RIGHT, 2)
    plain, gained = WalkingMPC(config), WalkingMPC(config, lateral_step_gain=k)
    a, b = plain._phase_qp(phase), gained._phase_qp(phase)
    np.testing.assert_array_equal(a.G_v[:, 0], b.G_v[:, 0])
    velocity_only, _ = plain._costs[phase].gradients(a.thetas, 0.0)
    pull = a.G_v[:, 1] - velocity_only[:, 1]
    assert np.any(pull != 0.0)
    np.testing.assert_allclose(b.G_v[:, 1], velocity_only[:, 1] + k * pull, atol=1e-12)
    assert gained.nominal_separation(0.05) == pytest.approx(nominal_separation(config, k * 0.05))
    with pytest.raises(ValueError, match="lateral_step_gain"):
        WalkingMPC(config, lateral_step_gain=float("nan"))


def test_the_calibrated_lateral_step_gain_walks_the_largest_lateral_command() -> None:
    """With the paper's nominal step (k = 1) the talos MPC walks 0.78 of the largest lateral command
    the walk applies (the CoP term pulls the wide step in); with the calibrated k it walks it (within
    3 %: the line through the two probes is extrapolated).  hrp2's footstep weight (1e-3) barely pulls
    the steps: its gain stays 1."""
    from humanoid_srf.envelope import command_envelope
    from humanoid_srf.simulation import lateral_step_gain, lateral_walking_ratio

    config = talos_nominal()
    envelope = command_envelope(config)
    v = envelope.walk_fraction * envelope.radius(np.array([0.0, 1.0]))
    k = lateral_step_gain(config)
    assert 1.3 < k < 2.0
    assert lateral_walking_ratio(config, v, 1.0) < 0.8
    assert lateral_walking_ratio(config, v, k) == pytest.approx(1.0, abs=0.03)
    assert lateral_walking_ratio(config, -v, k) == pytest.approx(1.0, abs=0.05)  # started on the right foot
    assert lateral_step_gain(hrp2()) == 1.0


# ------------------------------------------------------------------------- the landing step's pin

COMMITTED = StepCommitment(weight=1e4, samples=1)


def test_the_pin_is_the_documented_cost_term():
    """At a phase of the commitment, ``1/2 U'HU + g'U`` is the documented cost plus
    ``weight/2 ||s_1 - f||^2``; at the other phases the cost is the one without the pin."""
    phase, other = Phase(7, Side.RIGHT, 2), Phase(6, Side.RIGHT, 2)
    plain, pinned = WalkingMPC(CONFIG), WalkingMPC(CONFIG, commitment=COMMITTED)
    assert pinned._phase_qp(other).G_c is None
    np.testing.assert_array_equal(pinned._phase_qp(other).H, plain._phase_qp(other).H)
    qp, base = pinned._phase_qp(phase), plain._phase_qp(phase)
    f = np.array([0.31, -0.22])
    N, m = CONFIG.mpc.horizon, CONFIG.mpc.steps
    rng = np.random.default_rng(3)
    x, v = rng.normal(scale=[0.05, 0.3, 1.0, 0.05, 0.3, 1.0]), np.array([0.3, 0.0])
    U1, U2 = rng.normal(size=qp.H.shape[0]), rng.normal(size=qp.H.shape[0])

    def cost(data, U, pin):
        g = data.G_x @ x + data.G_v @ v + data.g_0 + (data.G_c @ f if pin else 0.0)
        return 0.5 * U @ data.H @ U + g @ U

    def step_1(U):
        return np.array([U[2 * N], U[2 * N + m]])

    difference = cost(qp, U1, True) - cost(qp, U2, True)
    expected = cost(base, U1, False) - cost(base, U2, False)
    expected += COMMITTED.weight / 2 * (np.sum((step_1(U1) - f) ** 2) - np.sum((step_1(U2) - f) ** 2))
    assert difference == pytest.approx(expected, rel=1e-9)


def test_the_pin_holds_the_landing_step_and_asks_for_its_point():
    """From a state where the plan's step would be elsewhere, the pinned plan's first step is at the
    committed point (within the cost's compromise: a weight 1e4 against the rest), and the constraints
    hold; the phase of the pin refuses a solve without a point."""
    phase, v = Phase(7, Side.RIGHT, 2), np.array([0.3, 0.0])
    start = np.array([0.0, 0.3, 0.0, 0.0, 0.0, 0.0])
    x = WalkingMPC(CONFIG).plan(start, np.zeros(2), Phase(0, Side.RIGHT, 2), v).states[7]  # a state of X
    free = WalkingMPC(CONFIG).plan(x, np.zeros(2), phase, v)
    target = free.footsteps[0] + np.array([-0.02, 0.015])
    pinned = WalkingMPC(CONFIG, commitment=COMMITTED).plan(x, np.zeros(2), phase, v, committed_step=target)
    assert np.linalg.norm(pinned.footsteps[0] - target) < 2e-3 < np.linalg.norm(free.footsteps[0] - target)
    cs = build_constraints(CONFIG, phase)
    assert np.all(cs.d - cs.E @ x + TOL >= cs.F @ pinned.U)
    with pytest.raises(ValueError, match="pins the landing step"):
        WalkingMPC(CONFIG, commitment=COMMITTED).plan(x, np.zeros(2), phase, v)
    x_3 = WalkingMPC(CONFIG).plan(start, np.zeros(2), Phase(0, Side.RIGHT, 2), v).states[3]
    WalkingMPC(CONFIG, commitment=COMMITTED).plan(x_3, np.zeros(2), Phase(3, Side.RIGHT, 2), v)  # no point
