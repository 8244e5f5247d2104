"""Condensed predictions (17)-(18), (22)-(26) against step-by-step simulation of (15), and CoP (9)."""

import numpy as np
import pytest

from humanoid_srf.lipm import (
    axis_dynamics,
    capture_point_row,
    condensed_cop_matrices,
    condensed_state_matrices,
    cop_row,
    simulate,
    state_capture_point,
    state_cop,
    state_prediction,
    two_axis,
)

T, N, OMEGA = 0.1, 16, np.sqrt(9.81 / 0.8)


def test_axis_matrices_match_equation_15():
    A0, B0 = axis_dynamics(T)
    assert np.allclose(A0, [[1, T, T**2 / 2], [0, 1, T], [0, 0, 1]])
    assert np.allclose(B0.ravel(), [T**3 / 6, T**2 / 2, T])
    assert two_axis(B0).shape == (6, 2)


@pytest.mark.parametrize("seed", range(5))
def test_condensed_states_equal_simulation(seed):
    rng = np.random.default_rng(seed)
    x0, u = rng.normal(size=3), rng.normal(size=N)
    Ac, Bc = condensed_state_matrices(T, N)
    states = simulate(x0, u, T)
    assert np.allclose((Ac @ x0 + Bc @ u).reshape(N, 3), states[1:], atol=1e-12)
    Phi, Gamma = state_prediction(T, N)
    assert np.allclose(Phi[0] @ x0 + Gamma[0] @ u, x0)


@pytest.mark.parametrize("seed", range(5))
def test_condensed_cop_equals_simulation_and_satisfies_equation_9(seed):
    rng = np.random.default_rng(seed)
    x0, u = rng.normal(size=3), rng.normal(size=N)
    Ap, Bp = condensed_cop_matrices(T, N, OMEGA)
    states = simulate(x0, u, T)[1:]
    cop = Ap @ x0 + Bp @ u
    assert np.allclose(cop, (cop_row(OMEGA) @ states.T).ravel(), atol=1e-12)
    # (9): c'' = omega^2 (c - p)
    assert np.allclose(states[:, 2], OMEGA**2 * (states[:, 0] - cop), atol=1e-9)


def test_two_axis_simulation_is_two_independent_axes():
    rng = np.random.default_rng(0)
    x0, u = rng.normal(size=6), rng.normal(size=(N, 2))
    both = simulate(x0, u, T)
    assert np.allclose(both[:, :3], simulate(x0[:3], u[:, 0], T))
    assert np.allclose(both[:, 3:], simulate(x0[3:], u[:, 1], T))


def test_two_axis_cop_and_capture_point_equal_the_axis_rows():
    """``state_cop`` / ``state_capture_point`` on (..., 6) states are the rows C_0 of (26) and (14)
    applied to each axis (x = columns 0..2, y = columns 3..5); the MPC's plans use the former."""
    rng = np.random.default_rng(3)
    states = rng.normal(size=(4, 5, 6))
    per_axis = states.reshape(4, 5, 2, 3)
    np.testing.assert_allclose(state_cop(states, OMEGA), (per_axis @ cop_row(OMEGA)[0]), atol=1e-15)
    np.testing.assert_allclose(
        state_capture_point(states, OMEGA), per_axis @ capture_point_row(OMEGA)[0], atol=1e-15
    )
    x = np.array([0.1, 0.0, 2.0, -0.2, 0.0, -1.0])
    np.testing.assert_allclose(state_cop(x, OMEGA), [0.1 - 2.0 / OMEGA**2, -0.2 + 1.0 / OMEGA**2], atol=1e-15)
