"""The margin LP decided in exact rational arithmetic (humanoid_srf.feasibility.exact_lp)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from humanoid_srf.feasibility.exact_lp import ExactRows, exact_margin
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.verify import certify_transition
from humanoid_srf.params import preset
from humanoid_srf.schedule import cycle_phases


def _interval_lp(a: float, b: float) -> tuple[np.ndarray, ...]:
    """``U <= a + s`` and ``-U <= -b + s``: the least uniform relaxation is ``s = (b - a) / 2``.  The
    state x (1-D, x = v) shifts both bounds: rows ``E x + F U <= d`` with E = (1, -1)."""
    E = np.array([[1.0], [-1.0]])
    F = np.array([[1.0], [-1.0]])
    d = np.array([a, -b])
    return E, F, d, np.eye(1), np.zeros(1)


def test_exact_bounds_at_the_optimal_basis_are_the_rational_optimum() -> None:
    a, b, x = 0.1, 0.3, 0.7  # none of them a dyadic rational: the answer is exact in their doubles
    E, F, d, M, c = _interval_lp(a, b)
    # Optimal basis: both rows active, no column at a bound.
    bounds = exact_margin(
        ExactRows.of(E, F, d, M, c), np.array([x]), np.array([0, 1]), np.array([], dtype=int)
    )
    assert bounds is not None and bounds.exact
    # rhs = (a - x, -b + x); U - s = a - x and -U - s = x - b, so s = (b - a) / 2 - 0 ... exactly:
    expected = (Fraction(b) - Fraction(a)) / 2
    assert Fraction(bounds.lower) <= expected <= Fraction(bounds.upper)
    assert bounds.upper - bounds.lower <= 2 * np.spacing(float(expected))


def test_a_basis_that_is_not_optimal_gives_an_upper_bound_and_no_lower_bound() -> None:
    E, F, d, M, c = _interval_lp(0.1, 0.3)
    # Row 0 active and U fixed at 0 (a non-basic free column): feasible but not optimal.
    bounds = exact_margin(ExactRows.of(E, F, d, M, c), np.array([0.0]), np.array([0]), np.array([0]))
    assert bounds is not None and not bounds.exact
    assert bounds.lower == -np.inf
    assert bounds.upper >= 0.1  # any feasible point bounds the optimum 0.1 from above
    # Not square: not a basis.
    assert exact_margin(ExactRows.of(E, F, d, M, c), np.array([0.0]), np.array([0, 1]), np.array([0])) is None


def test_exact_margin_agrees_with_the_float_margin_on_talos() -> None:
    config = preset("talos_nominal")
    cert = certify_transition(config, cycle_phases(config.mpc)[0], proof="vertices")
    assert cert.verdict == "holds"
    assert len(cert.vertices) > 0  # the loop below checks something
    transition = cert.transition
    margin_lp = MarginLP(*transition.following.as_inequalities(), transition.M, transition.c)
    for v in cert.vertices[:: max(1, len(cert.vertices) // 5)]:
        value, _ = margin_lp.solve(v)
        bounds = margin_lp.exact(v)
        assert bounds is not None
        assert bounds.lower <= bounds.upper
        assert bounds.upper <= value + 1e-12  # the float residual is an upper bound too, up to rounding
        assert bounds.upper - bounds.lower < 1e-10  # a dual certificate brackets the margin
