"""The state projection onto X (5), ``mpc.FeasibleStateProjector``, against an independent QP solver.

The projector solves ``min 1/2 sum w_i (x_i - x_meas,i)^2 + 1/2 1e-6 ||U||^2`` over ``(x, U)`` subject
to ``E x + F U <= d - margin`` and ``E_eq x + F_eq U = d_eq`` (the very rows of the MPC, tightened by
``margin``), with proxsuite.  Here the same problem is solved with HiGHS (active-set QP, its default
Hessian regularisation switched off: it is 1e-7, the size of the 1e-6 weight on U).
"""

from __future__ import annotations

import highspy
import numpy as np
import pytest
from scipy.optimize import linprog

from humanoid_srf.constraints import ConstraintSet, build_constraints
from humanoid_srf.mpc import PROJECTION_WEIGHTS, FeasibleStateProjector, WalkingMPC, support_frame_state
from humanoid_srf.params import hrp2, talos_nominal
from humanoid_srf.schedule import Phase, Side

#: Weight of ``||U||^2`` in the projector's objective (``H[n_x:, n_x:] = 1e-6 I``).
U_WEIGHT = 1e-6
PRESETS = {"talos": talos_nominal(), "hrp2": hrp2()}
#: An ordinary phase, the new-step phase (sample 0, left support) and the last sample before a switch.
PHASES = [Phase(3, Side.RIGHT, 2), Phase(0, Side.LEFT, 2), Phase(7, Side.RIGHT, 2)]
#: Support-frame states: at rest on the foot, at rest between the feet (CoP off the sole), thrown.
STATES = [
    np.zeros(6),
    np.array([0.0, 0.0, 0.0, 0.1, 0.0, 0.0]),
    np.array([0.05, 0.6, 0.3, -0.08, -0.4, 1.0]),
]


def _highs_projection(cs: ConstraintSet, x_meas: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """``(x, U)`` minimising the projector's objective under its constraints, solved by HiGHS."""
    w = np.tile(np.asarray(PROJECTION_WEIGHTS, dtype=float), 2)
    n_u = cs.layout.size
    n = 6 + n_u
    A = np.vstack([np.hstack([cs.E, cs.F]), np.hstack([cs.E_eq, cs.F_eq])])
    inf = highspy.kHighsInf
    lower = np.r_[np.full(len(cs.d), -inf), cs.d_eq]
    upper = np.r_[cs.d - margin, cs.d_eq]
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("qp_regularization_value", 0.0)
    for option in ("primal_feasibility_tolerance", "dual_feasibility_tolerance", "optimality_tolerance"):
        h.setOptionValue(option, 1e-10)
    h.addVars(n, np.full(n, -inf), np.full(n, inf))
    h.changeColsCost(n, np.arange(n, dtype=np.int32), np.r_[-w * x_meas, np.zeros(n_u)])
    nonzero = A != 0.0
    starts = np.r_[0, np.cumsum(nonzero.sum(axis=1))[:-1]].astype(np.int32)
    columns = np.nonzero(nonzero)[1].astype(np.int32)
    h.addRows(len(A), lower, upper, int(nonzero.sum()), starts, columns, A[nonzero])
    hessian = np.r_[w, np.full(n_u, U_WEIGHT)]
    index = np.arange(n, dtype=np.int32)
    h.passHessian(n, n, highspy.HessianFormat.kTriangular, np.arange(n + 1, dtype=np.int32), index, hessian)
    h.run()
    assert h.getModelStatus() == highspy.HighsModelStatus.kOptimal
    z = np.array(h.getSolution().col_value)
    return z[:6], z[6:]


def _largest_uniform_slack(cs: ConstraintSet, x: np.ndarray) -> float:
    """max s such that some U has ``E x + F U <= d - s`` and the equalities (scipy LP)."""
    n = cs.F.shape[1]
    result = linprog(
        np.r_[np.zeros(n), -1.0],
        A_ub=np.hstack([cs.F, np.ones((len(cs.d), 1))]),
        b_ub=cs.d - cs.E @ x,
        A_eq=np.hstack([cs.F_eq, np.zeros((len(cs.d_eq), 1))]),
        b_eq=cs.d_eq - cs.E_eq @ x,
        bounds=(None, None),
        method="highs",
    )
    assert result.status == 0
    return float(-result.fun)


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("phase", PHASES, ids=lambda p: p.label())
def test_projection_is_the_closest_state_of_x_under_the_weights(preset, phase):
    config = PRESETS[preset]
    projector = FeasibleStateProjector(config)
    cs = build_constraints(config, phase)
    foot = np.array([0.3, -0.1])  # a support foot away from the origin: the frame change is tested too
    w = np.tile(np.asarray(PROJECTION_WEIGHTS, dtype=float), 2)
    for x_support in STATES:
        x_world = x_support.copy()
        x_world[[0, 3]] += foot
        projection = projector.project(x_world, foot, phase)
        slack = _largest_uniform_slack(cs, x_support)
        if abs(slack - projector.margin) < 1e-6:
            continue  # on the tightened boundary: either answer is right to the solvers' tolerance
        # A state already margin inside X stays as it is; any other moves to the closest one.
        inside = slack > projector.margin
        x_ref = x_support if inside else _highs_projection(cs, x_support, projector.margin)[0]
        x_proj = support_frame_state(projection.state, foot)
        np.testing.assert_allclose(x_proj, x_ref, atol=1e-5)
        delta = x_proj - x_support
        assert projection.distance == pytest.approx(np.sqrt(w @ delta**2), rel=1e-12)
        assert projection.position_shift == pytest.approx(np.hypot(delta[0], delta[3]), rel=1e-12)
        assert projection.velocity_shift == pytest.approx(np.hypot(delta[1], delta[4]), rel=1e-12)
        # Strictly inside X: every row holds with the projector's margin, so the MPC solves from it.
        assert _largest_uniform_slack(cs, x_proj) >= projector.margin - 1e-7
        plan = WalkingMPC(config).plan(projection.state, foot, phase, np.zeros(2))
        assert max(cs.violation(x_proj, plan.U).values()) <= 1e-6


@pytest.mark.parametrize("preset", PRESETS)
def test_state_outside_x_is_moved_into_it(preset):
    """At rest between the feet the CoP is off the support sole: the state is outside X, and moved."""
    config = PRESETS[preset]
    phase = PHASES[0]
    cs = build_constraints(config, phase)
    x = STATES[1]
    assert _largest_uniform_slack(cs, x) < 0.0
    projection = FeasibleStateProjector(config).project(x, np.zeros(2), phase)
    assert projection.distance > 1e-3
    assert _largest_uniform_slack(cs, projection.state) > 0.0


def test_state_inside_x_is_returned_unchanged():
    """A CoM at rest on the foot, 1.7 cm inside every row: the membership QP returns it as it is (the
    projection QP's 1e-6 ||U||^2 regulariser alone would move its acceleration by 0.06 m/s^2)."""
    config = talos_nominal()
    phase = PHASES[0]
    x = STATES[0]
    assert _largest_uniform_slack(build_constraints(config, phase), x) > 0.01
    projection = FeasibleStateProjector(config).project(x, np.zeros(2), phase)
    np.testing.assert_allclose(projection.state, x, atol=1e-7)
    assert projection.distance < 1e-7


def test_bad_projector_settings_are_refused():
    with pytest.raises(ValueError, match="weights"):
        FeasibleStateProjector(talos_nominal(), weights=(1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="margin"):
        FeasibleStateProjector(talos_nominal(), margin=-1e-3)


def test_a_failed_solve_is_retried_cold_and_never_returned() -> None:
    """A solve that returns NaN (seen once in a long walk) is not passed on, nor used as a warm start."""
    config = talos_nominal()
    phase, foot = PHASES[0], np.array([0.1, -0.1])
    x = np.array([0.1, 0.2, 0.0, 0.1, 0.0, 0.0])  # at rest between the feet: outside X, projected
    reference = FeasibleStateProjector(config).project(x, foot, phase)
    assert reference.distance > 1e-3
    projector = FeasibleStateProjector(config)
    solve, calls = projector._solve, []

    def failing_once(cs, solver, x_meas):
        calls.append(1)
        z = solve(cs, solver, x_meas)
        return np.full_like(z, np.nan) if len(calls) == 1 else z

    projector._solve = failing_once
    projection = projector.project(x, foot, phase)
    assert len(calls) == 2
    np.testing.assert_allclose(projection.state, reference.state, atol=1e-7)


def test_the_mpc_refuses_a_non_finite_state() -> None:
    with pytest.raises(ValueError, match="finite"):
        WalkingMPC(talos_nominal()).plan(np.full(6, np.nan), np.zeros(2), PHASES[0], np.zeros(2))
