"""The linear inverted pendulum as a triple integrator, and its condensed predictions.

Per horizontal axis the state is ``(c, c', c'')`` and the control is the CoM jerk (15).  The full state
of (16) stacks the x axis then the y axis: ``x = (c_x, c'_x, c''_x, c_y, c'_y, c''_y)``.

Note on (25): the paper prints ``B = [B_0; B_0]``; each axis has its own jerk, so the two-axis input
matrix is block diagonal, ``B = diag(B_0, B_0)`` (6 x 2), which is what :func:`two_axis` builds.
"""

from __future__ import annotations

import numpy as np

STATE_DIM = 6
AXIS_STATE_DIM = 3


def axis_dynamics(T: float) -> tuple[np.ndarray, np.ndarray]:
    """``(A_0, B_0)`` of (15)/(24)-(25) for one axis, sampling time ``T``."""
    A0 = np.array([[1.0, T, T**2 / 2], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
    B0 = np.array([[T**3 / 6], [T**2 / 2], [T]])
    return A0, B0


def cop_row(omega: float) -> np.ndarray:
    """``C_0`` of (26): the CoP of (9), ``p = c - c'' / omega^2``, as a row acting on the axis state."""
    return np.array([[1.0, 0.0, -1.0 / omega**2]])


def capture_point_row(omega: float) -> np.ndarray:
    """The capture point (14), ``xi = c + c' / omega``, as a row acting on the axis state."""
    return np.array([[1.0, 1.0 / omega, 0.0]])


def cop(position: np.ndarray, acceleration: np.ndarray, omega: float) -> np.ndarray:
    """The CoP (9) of the LIPM, ``p = c - c'' / omega^2``, for positions and accelerations of any shape."""
    return np.asarray(position) - np.asarray(acceleration) / omega**2


def capture_point(position: np.ndarray, velocity: np.ndarray, omega: float) -> np.ndarray:
    """The capture point (14), ``xi = c + c' / omega`` (the DCM), for arrays of any shape."""
    return np.asarray(position) + np.asarray(velocity) / omega


def state_cop(x: np.ndarray, omega: float) -> np.ndarray:
    """CoP (9) ``(p_x, p_y)`` of two-axis states ``(..., 6)`` ordered as in (16): shape ``(..., 2)``."""
    x = np.asarray(x)
    return cop(x[..., [0, 3]], x[..., [2, 5]], omega)


def state_capture_point(x: np.ndarray, omega: float) -> np.ndarray:
    """Capture point (14) ``(xi_x, xi_y)`` of two-axis states ``(..., 6)``: shape ``(..., 2)``."""
    x = np.asarray(x)
    return capture_point(x[..., [0, 3]], x[..., [1, 4]], omega)


def two_axis(M: np.ndarray) -> np.ndarray:
    """Block-diagonal copy of an axis matrix for both axes (``diag(M, M)``, as in (24)-(26))."""
    return np.kron(np.eye(2), M)


def state_prediction(T: float, N: int) -> tuple[np.ndarray, np.ndarray]:
    """Axis states at samples ``k = 0..N`` as affine functions of the initial state and the jerks.

    Returns ``(Phi, Gamma)`` with shapes ``(N+1, 3, 3)`` and ``(N+1, 3, N)`` such that the state at
    sample k is ``Phi[k] @ x_0 + Gamma[k] @ u`` with ``u = (u_0, ..., u_{N-1})``.  Rows ``k = 1..N`` are
    the block rows of (22); row 0 is the identity (the current state).
    """
    A0, B0 = axis_dynamics(T)
    Phi = np.empty((N + 1, 3, 3))
    Gamma = np.zeros((N + 1, 3, N))
    Phi[0] = np.eye(3)
    for k in range(1, N + 1):
        Phi[k] = A0 @ Phi[k - 1]
        Gamma[k] = A0 @ Gamma[k - 1]
        Gamma[k][:, k - 1] = B0[:, 0]
    return Phi, Gamma


def condensed_state_matrices(T: float, N: int) -> tuple[np.ndarray, np.ndarray]:
    """``(A_c, B_c)`` of (22) for one axis: the stacked states of samples 1..N, shapes (3N, 3), (3N, N).

    The library itself uses :func:`state_prediction`; this literal form of (22) is kept as the reference
    the tests check the predictions against (``tests/test_lipm.py``).
    """
    Phi, Gamma = state_prediction(T, N)
    return Phi[1:].reshape(3 * N, 3), Gamma[1:].reshape(3 * N, N)


def condensed_cop_matrices(T: float, N: int, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """``(A_p, B_p)`` of (23) for one axis: the CoPs of samples 1..N, shapes (N, 3), (N, N).

    Not used by the library (the constraint builder and the MPC apply :func:`cop_row` to
    :func:`state_prediction`); kept as the literal form of (23) that ``tests/test_lipm.py`` checks.
    """
    Phi, Gamma = state_prediction(T, N)
    C0 = cop_row(omega)
    return (C0 @ Phi[1:]).reshape(N, 3), (C0 @ Gamma[1:]).reshape(N, N)


def simulate(x0: np.ndarray, jerks: np.ndarray, T: float) -> np.ndarray:
    """Step-by-step simulation of (15) for one or two axes.

    ``x0`` has shape (3,) with ``jerks`` of shape (n,), or (6,) with ``jerks`` of shape (n, 2).
    Returns the states at samples 0..n, shape (n+1, len(x0)).
    """
    A0, B0 = axis_dynamics(T)
    x0 = np.asarray(x0, dtype=float)
    if x0.shape == (6,):
        A, B = two_axis(A0), two_axis(B0)
        jerks = np.asarray(jerks, dtype=float).reshape(-1, 2)
    else:
        A, B = A0, B0
        jerks = np.asarray(jerks, dtype=float).reshape(-1, 1)
    states = [x0]
    for u in jerks:
        states.append(A @ states[-1] + B @ u)
    return np.array(states)
