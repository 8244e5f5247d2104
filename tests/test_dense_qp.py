"""The dense QP of the MPC and the projector (``humanoid_srf.dense_qp.DenseQP``, DAQP): optimal by the
KKT conditions checked here, equal to an independent solver (proxsuite at a tight tolerance), the same
from a hot start as from a cold one, and an infeasible QP reported, never returned as solved."""

from __future__ import annotations

import numpy as np
import proxsuite
import pytest

from humanoid_srf.dense_qp import DenseQP


def _random_qp(seed: int, n: int = 12, n_eq: int = 2, n_in: int = 30):
    """A strictly convex QP whose feasible set holds ``z0`` strictly (so it is feasible)."""
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n, n))
    H = M @ M.T + 0.1 * np.eye(n)
    g = rng.normal(size=n)
    A, C = rng.normal(size=(n_eq, n)), rng.normal(size=(n_in, n))
    z0 = rng.normal(size=n)
    return H, g, A, A @ z0, C, C @ z0 + rng.uniform(0.0, 0.5, size=n_in)


def _proxsuite(H, g, A, b, C, u) -> np.ndarray:
    qp = proxsuite.proxqp.dense.QP(len(g), len(b), len(u))
    qp.settings.eps_abs = 1e-12
    qp.settings.eps_rel = 0.0
    qp.init(H, g, A, b, C, np.full(len(u), -1e20), u)
    qp.solve()
    return np.array(qp.results.x)


@pytest.mark.parametrize("seed", range(4))
def test_the_solution_meets_the_kkt_conditions_and_matches_proxsuite(seed) -> None:
    H, g, A, b, C, u = _random_qp(seed)
    solution = DenseQP(H, A, C).solve(g, b, u)
    assert solution.solved and solution.exit_flag == 1
    z = solution.x
    assert solution.violation <= 1e-9
    # KKT: H z + g = -(A' y + C' mu) with mu >= 0 on the active rows only (an LSQ for the multipliers).
    active = np.flatnonzero(C @ z - u > -1e-9)
    G = np.hstack([A.T, C[active].T])
    multipliers, *_ = np.linalg.lstsq(G, -(H @ z + g), rcond=None)
    np.testing.assert_allclose(G @ multipliers, -(H @ z + g), atol=1e-8)
    assert np.all(multipliers[len(b) :] >= -1e-8)
    np.testing.assert_allclose(z, _proxsuite(H, g, A, b, C, u), atol=1e-7)


def test_a_hot_start_gives_the_cold_solution() -> None:
    """The workspace kept between solves (other vectors, same matrices) changes the start, not the
    optimum."""
    H, g, A, b, C, u = _random_qp(7)
    qp = DenseQP(H, A, C)
    rng = np.random.default_rng(8)
    for _ in range(5):
        g2, u2 = g + rng.normal(scale=0.3, size=g.shape), u + rng.uniform(0.0, 0.2, size=u.shape)
        hot = qp.solve(g2, b, u2)
        cold = DenseQP(H, A, C).solve(g2, b, u2, warm=False)
        assert hot.solved and cold.solved
        np.testing.assert_allclose(hot.x, cold.x, atol=1e-9)


def test_an_infeasible_qp_is_reported_and_the_next_feasible_one_solves() -> None:
    H, g, A, b, C, u = _random_qp(3, n_in=4)
    C = np.vstack([C, A[:1], -A[:1]])  # A_0 z = b_0 and also A_0 z <= b_0 - 1: infeasible
    qp = DenseQP(H, A, C)
    for warm in (False, True):  # infeasible at the set-up, then through a hot update
        bad = qp.solve(g, b, np.r_[u, b[0] - 1.0, -b[0]], warm=warm)
        assert not bad.solved and bad.exit_flag < 0
    good = qp.solve(g, b, np.r_[u, b[0] + 1.0, -b[0] + 1.0])
    assert good.solved and good.violation <= 1e-9


def test_violation_measures_equalities_both_ways_and_inequalities_one_way() -> None:
    A, C = np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]])
    qp = DenseQP(np.eye(2), A, C)
    bounds = np.array([1.0, 2.0])  # z_0 = 1, z_1 <= 2
    assert qp.violation(np.array([1.0, 1.5]), bounds) == pytest.approx(0.0)
    assert qp.violation(np.array([0.7, 1.0]), bounds) == pytest.approx(0.3)
    assert qp.violation(np.array([1.0, 2.25]), bounds) == pytest.approx(0.25)
    assert np.isnan(qp.violation(np.array([np.nan, 0.0]), bounds))
