"""The vertex proof of (6) on one block: the complete vertex set of W_kappa (4) and the margin LP at each.

(6) holds on a polytope iff it holds at its vertices (the margin of (8) is convex in ``(x, kappa)``,
Section II).  The vertex set comes from the axis-wise enumeration
(:mod:`~humanoid_srf.feasibility.exact`, LP-driven incremental hull) or, for coupled blocks, from the
exact outer polytope of :mod:`~humanoid_srf.feasibility.coupled`; the random method samples vertices
by the paper's LPs (7) (:mod:`~humanoid_srf.feasibility.random_vertices`).  The block holds only when
the margin at every vertex of an LP-proven outer polytope of W_kappa is ``<= tol``
(``BlockResult.outer_margin``).  This is the method of the paper, made complete; the verifier uses it
where the cheaper proofs (:mod:`~humanoid_srf.feasibility.witness`,
:mod:`~humanoid_srf.feasibility.containment`) do not decide, and on request (``proof="vertices"``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.feasibility.certificate import BlockResult
from humanoid_srf.feasibility.coupled import MEMBER_TOL, enumerate_coupled, outer_vertices
from humanoid_srf.feasibility.exact import enumerate_vertices
from humanoid_srf.feasibility.lifted import LiftedSet
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.polytope import Block
from humanoid_srf.feasibility.random_vertices import sample_vertices

__all__ = ["PAIR_TOL", "PAIR_WITNESS_TOL", "vertex_block"]

Progress = Callable[[str], None]


@dataclass
class _BlockVertices:
    """Vertices (or points) of one block's W_kappa with their witnesses, before the margin LPs.

    ``facets`` is ``(facet_normals, facet_offsets, facet_lp_max, hull_Q, hull_r)`` (empty for the
    random method); ``lps`` counts the LPs spent finding the vertices; ``curve`` is the random
    method's "unique vertices vs LPs".
    """

    status: str
    reason: str
    dim: int
    V: np.ndarray
    Z: np.ndarray
    facets: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    lps: int
    curve: list[tuple[int, int]] = field(default_factory=list)
    hull_lp: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    outer: np.ndarray | None = None
    """Vertices of the LP-proven outer polytope when they differ from ``V`` (axis-wise method)."""


def _exact_vertices(
    block: Block, hull_tol: float, max_vertices: int, max_facets: int, lifted: LiftedSet | None = None
) -> _BlockVertices:
    """Exact method: the complete vertex set with its facet certificate, or every point found when
    incomplete.  Coupled blocks: :func:`~humanoid_srf.feasibility.coupled.enumerate_coupled`, whose
    vertices are those of its LP-proven outer polytope.  Axis-wise blocks:
    :func:`~humanoid_srf.feasibility.exact.enumerate_vertices`, then the vertices of the LP-proven
    outer polytope (:func:`~humanoid_srf.feasibility.coupled.outer_vertices`) take the place of the
    vertices found when each is one of them moved by less than :data:`PAIR_TOL` and its witness,
    moved with it, still satisfies (2) within :data:`PAIR_WITNESS_TOL` (then the margins computed at
    the vertices are the certified bound); otherwise both sets get margins."""
    outer = None
    if block.name == "full":  # the axes do not decouple: the exact outer polytope (coupled.py)
        vs = enumerate_coupled(block, tol=hull_tol, max_vertices=max_vertices, lifted=lifted)
    else:
        vs = enumerate_vertices(block, tol=hull_tol, max_vertices=max_vertices, max_facets=max_facets)
        if vs.complete and vs.dim > 0:
            outer = outer_vertices(block, vs)
    V, Z = (vs.vertices, vs.witnesses) if vs.complete else (vs.points, vs.point_witnesses)
    if outer is not None and vs.chart is not None:  # an outer polytope comes with its chart
        paired = _paired_outer(block, outer, V, Z, vs.chart.scale)
        if paired is not None:
            V, Z, outer = *paired, None
    facets = (vs.facet_normals, vs.facet_offsets, vs.facet_lp_max, vs.hull_Q, vs.hull_r)
    found = _BlockVertices(vs.status, vs.reason, vs.dim, V, Z, facets, vs.lps, hull_lp=vs.hull_lp)
    found.outer = outer
    return found


#: An outer-polytope vertex replaces the vertex found nearest to it when they differ by less than this
#: (unit-box units, max norm) ...
PAIR_TOL = 1e-7
#: ... and the witness moved with it satisfies (2) within this [m]: as a member of W_kappa does.
PAIR_WITNESS_TOL = MEMBER_TOL


def _paired_outer(
    block: Block, outer: np.ndarray, V: np.ndarray, Z: np.ndarray, scale: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """``(outer, witnesses)`` when the outer vertices pair one-to-one with the vertices found (see
    :func:`_exact_vertices`), else ``None``."""
    if len(outer) != len(V) or not len(V):
        return None
    gaps = np.max(np.abs(outer[:, None, :] - V[None, :, :]) / scale, axis=2)
    nearest = np.argmin(gaps, axis=1)
    if len(set(nearest.tolist())) != len(V) or np.max(gaps[np.arange(len(V)), nearest]) > PAIR_TOL:
        return None
    W = Z[nearest].copy()
    W[:, block.projection] = outer
    if np.max(W @ np.hstack([block.E, block.F]).T - block.d) > PAIR_WITNESS_TOL:
        return None
    return outer, W


def _random_vertices(
    block: Block, lps: int, rng: np.random.Generator, progress: Progress | None
) -> _BlockVertices:
    """Random method: the vertices found by ``lps`` random LPs (7)
    (:func:`~humanoid_srf.feasibility.random_vertices.sample_vertices`); no facets, dimension -1."""
    rs = sample_vertices(block, lps, rng, progress=progress)
    none = np.zeros((0, block.dim_v))
    facets = (none, np.zeros(0), np.zeros(0), none, np.zeros(0))
    return _BlockVertices(
        rs.status, rs.reason, -1, rs.vertices, rs.witnesses, facets, rs.lps + rs.box_lps, rs.curve
    )


def _block_result(block: Block, found: _BlockVertices, margin_lp: MarginLP, tol: float) -> BlockResult:
    """The margin LP at every vertex of one block (its rows of t+1 only), decided exactly near ``tol``
    (:meth:`~humanoid_srf.feasibility.margin.MarginLP.margins`); its LPs are counted."""
    V = found.V.reshape(-1, block.dim_v) if found.V.size else np.zeros((0, block.dim_v))
    Z = found.Z.reshape(-1, block.n_z) if found.Z.size else np.zeros((0, block.n_z))
    margins = margin_lp.margins(V, exact_above=tol) if len(V) else np.zeros(0)
    block_lps = found.lps + len(V)
    # The certified bound: the worst margin over the vertices of the LP-proven outer polytope (the
    # vertices themselves for the coupled method, whose vertex set *is* that polytope's).
    outer = found.outer if found.outer is not None else V
    outer_margins = margins if found.outer is None else margin_lp.margins(outer, exact_above=tol)
    block_lps += 0 if found.outer is None else len(outer)
    result = BlockResult(
        block.name,
        found.status,
        found.dim,
        V,
        Z,
        margins,
        *found.facets,
        block.v_positions,
        block_lps,
        found.reason,
        hull_lp=found.hull_lp,
    )
    result.outer_vertices = len(outer)
    result.outer_margin = float(np.max(outer_margins)) if len(outer_margins) else float("nan")
    return result


def vertex_block(
    block: Block,
    method: str,
    tol: float,
    hull_tol: float,
    max_vertices: int,
    max_facets: int,
    lps: int = 0,
    rng: np.random.Generator | None = None,
    progress: Progress | None = None,
    lifted: LiftedSet | None = None,
) -> tuple[BlockResult, list[tuple[int, int]]]:
    """The vertices (exact, or ``lps`` random LPs (7) with ``rng``) and margins of one block, and the
    random method's curve; ``lifted``: the block's W when it is shared (coupled blocks reuse its LPs)."""
    margin_lp = MarginLP(block.E_next, block.F_next, block.d_next, block.M, block.c)
    if method == "exact":
        found = _exact_vertices(block, hull_tol, max_vertices, max_facets, lifted)
    else:
        assert rng is not None
        found = _random_vertices(block, lps, rng, progress)
    return _block_result(block, found, margin_lp, tol), found.curve
