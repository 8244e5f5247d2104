"""The package's shared numerical tolerances, each defined once, with its unit and its reason.

Every module that compares times, ratios of durations, points against regions or margins against
the verdict imports its tolerance from here (this module imports nothing of the package, so every
layer may).  Tolerances internal to one algorithm (the LP solver's, the vertex enumeration's, the
QP's, ...) stay next to that algorithm with their own reasons; they do not restate these.
"""

from __future__ import annotations

__all__ = [
    "GEOMETRY_TOL",
    "RATIO_TOL",
    "ROUNDING_TOL",
    "STRICT_LP_TOL",
    "TIME_TOL",
    "VERDICT_TOL",
]

TIME_TOL = 1e-9
"""Two times within this [s] are the same instant.

The loops sample time on a grid of ticks (sums of 0.01 s and 0.1 s, so 2.9999999999 s for 3 s):
an event due at ``t`` (a command, a push, a stop) is in force at a tick within this of ``t``, and a
push of 0.1 s acts on exactly 10 ticks of 10 ms, not 11.  Nine orders below the shortest period of
the presets (1 ms of MuJoCo) and far above the rounding of a sum of ticks (~1e-15 s)."""

RATIO_TOL = 1e-9
"""A ratio of two durations within this [-] of an integer (relative to the ratio, when larger
than 1) is that integer.

The samples per step ``t_s / T``, the ticks per sample of the IK and the boundaries of the stages
of a step are such ratios of decimals (``0.8 / 0.1 = 8.000000000000002``): the rounding of the
division, not the configuration, leaves them off the integer."""

GEOMETRY_TOL = 1e-9
"""A point within this [m] outside a region (a half-plane ``a p <= b`` of a polygon) is in it.

The regions of :class:`~humanoid_srf.params.Polygon` are given to a few decimals and their vertices
are computed by 2 x 2 solves, whose rounding is ~1e-16 m; a vertex of a region must still count as
in the region."""

VERDICT_TOL = 1e-9
"""The largest margin [m] at which (6) holds at a vertex of W_kappa: the verifier's default
tolerance (:func:`humanoid_srf.feasibility.certify`, ``humanoid-srf verify --tol``).

The margins are residuals of LPs solved by HiGHS at a feasibility tolerance of 1e-9 (and refined
at :data:`STRICT_LP_TOL` when close): a successor exactly on the boundary of X_(t+1) gives margins
of ~1e-10 m, which must not decide a verdict."""

ROUNDING_TOL = 1e-12
"""Slack [the compared quantity's unit: m, m/s, rad, m^2 or -] for the rounding of a comparison of
quantities of order one that are equal in exact arithmetic: a point on an edge, a bound reached exactly, a
determinant or an area of zero.  A few float operations on values of order one round by ~1e-16; this
is four orders above, and far below any tolerance of the geometry itself."""

STRICT_LP_TOL = 1e-10
"""HiGHS's primal and dual feasibility tolerance [-] where its default for the verifier (1e-9,
:data:`~humanoid_srf.feasibility.lp.SOLVER_TOLERANCE`) is too loose: at 1e-9 the simplex can stop at a
basis whose value is 1e-10 to 1e-9 m above the optimum (measured on margin and containment LPs of
tight transitions), as large as :data:`VERDICT_TOL`; at 1e-10 it stopped at an exactly optimal basis
on every case tried, while at 1e-11 HiGHS returned primal-infeasible bases."""
