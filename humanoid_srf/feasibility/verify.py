"""Certify strong recursive feasibility, Definition 1 / property (6), at every transition of the cycle.

``certify(config, method="exact")`` proves or refutes (6) at each of the 2P transitions of
:func:`~humanoid_srf.schedule.cycle_phases` (both support sides):

* ``method="exact"``: complete vertex set of W_kappa (4) with a facet certificate
  (:mod:`~humanoid_srf.feasibility.exact`), then the margin LP at every vertex
  (:mod:`~humanoid_srf.feasibility.margin`).  Since W_kappa is a polytope, X_{t+1} (5) is convex and
  the successor is affine, (6) holds on W_kappa iff it holds at its vertices (Section II).
* ``method="random"``: the paper's baseline (Sections III, VI,
  :mod:`~humanoid_srf.feasibility.random_vertices`): vertices from ``lps`` random LPs (7), then the
  margin LP at each.  A violation is a proof of failure;
  "holds" only means that no sampled vertex violates (6).

When the rows split by axis (:func:`~humanoid_srf.feasibility.polytope.decompose`, rectangular regions)
the exact method works per axis: W_kappa = W^x x W^y, the vertices are the pairs, and the margin of a
pair is the larger per-axis margin (:mod:`~humanoid_srf.feasibility.exact`).  Otherwise (rotated or
chamfered regions) it works in the full dimension with the exact outer polytope of
:mod:`~humanoid_srf.feasibility.coupled` (with budgets; beyond them the transition is ``"refused"``,
never answered wrongly).  Either way the transition holds only when the margin at every vertex of an
LP-proven outer polytope of W_kappa is ``<= tol`` (the certified bound, ``BlockResult.outer_margin``),
and a bounded block without a vertex is an error.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.constraints import Transition, build_transition
from humanoid_srf.feasibility.certificate import (
    BlockResult,
    Certificate,
    Counterexample,
    RobustCounterexample,
    TransitionCertificate,
    Verdict,
)
from humanoid_srf.feasibility.coupled import enumerate_coupled, outer_vertices
from humanoid_srf.feasibility.exact import HULL_TOL, MAX_FACETS, MAX_VERTICES, enumerate_vertices
from humanoid_srf.feasibility.lp import LPFailedError
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.polytope import Block, SetStatus, decompose, full_block
from humanoid_srf.feasibility.random_vertices import sample_vertices
from humanoid_srf.feasibility.robust import DisturbanceBox, RobustBlock, RobustTransition, robust_block
from humanoid_srf.lipm import STATE_DIM
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Phase, TransitionKind, cycle_phases, stopping_phases

#: Default tolerance on the margin: (6) holds at a vertex iff margin <= TOL (metres).
TOL = 1e-9
METHODS = ("exact", "random")
#: Largest vertex set assembled from per-axis vertices (the product) for the report and export.
MAX_PRODUCT_VERTICES = 2_000_000

Progress = Callable[[str], None]


def _status_verdict(status: str) -> str:
    """The verdict of a transition whose block set is not bounded (``status`` of the block)."""
    return {
        SetStatus.EMPTY: Verdict.EMPTY,
        SetStatus.UNBOUNDED: Verdict.UNBOUNDED,
        "refused": Verdict.REFUSED,
    }.get(status, Verdict.ERROR)


def _assemble(
    transition: Transition, blocks: list[Block], choice: list[tuple[np.ndarray, np.ndarray]]
) -> tuple[np.ndarray, np.ndarray]:
    """Full ``v = concat(x, kappa)`` and U from one ``(v_b, z_b)`` per block."""
    n_kappa = len(transition.kappa_idx)
    v = np.zeros(STATE_DIM + n_kappa)
    U = np.zeros(transition.current.layout.size)
    for block, (vb, zb) in zip(blocks, choice, strict=True):
        v[block.v_positions] = vb
        U[block.u_cols] = zb[block.n_state :]
    return v, U


def _counterexample(
    transition: Transition, v: np.ndarray, U: np.ndarray, full_margin: MarginLP
) -> Counterexample:
    """Counterexample at ``v`` with witness U, the margin re-solved on the *full* rows of t+1."""
    x, kappa = v[:STATE_DIM], v[STATE_DIM:]
    margin, U_next = full_margin.solve(v)
    x_next = full_margin.successor(v)
    E, F, d = transition.current.as_inequalities()
    return Counterexample(
        x=x,
        kappa=kappa,
        U=U,
        x_next=x_next,
        margin=margin,
        U_next=U_next,
        group_violations=transition.following.violation(x_next, U_next),
        witness_violation=float(np.max(E @ x + F @ U - d)),
    )


def _full_margin(transition: Transition) -> MarginLP:
    """The margin LP on *all* rows of t+1 (used to re-check a counterexample)."""
    En, Fn, dn = transition.following.as_inequalities()
    return MarginLP(En, Fn, dn, transition.M, transition.c)


def certify_transition(
    config: WalkingConfig,
    phase: Phase,
    method: str = "exact",
    lps: int = 10_000,
    seed: int | None = 0,
    tol: float = TOL,
    progress: Progress | None = None,
    decouple: bool = True,
    random_per_axis: bool = False,
    rng: np.random.Generator | None = None,
    hull_tol: float = HULL_TOL,
    max_vertices: int = MAX_VERTICES,
    max_facets: int = MAX_FACETS,
    walking: bool = True,
    disturbance: DisturbanceBox | None = None,
    increments: tuple[float, ...] | None = None,
    entering: float | None = None,
) -> TransitionCertificate:
    """Property (6) at the transition ``phase -> next_phase(phase, walking)``.

    Args:
        config: the walking parameters (validated).
        phase: start of the transition (one of :func:`~humanoid_srf.schedule.cycle_phases`).
        method: ``"exact"`` (proof) or ``"random"`` (the paper's baseline, ``lps`` LPs (7)).
        lps, seed: random method: number of LPs, seed of the numpy Generator (unless ``rng`` is given).
        tol: (6) holds at a vertex iff its margin <= tol [m].
        progress: called with short messages.
        decouple: exact method: use the per-axis product structure when present (else full dimension).
        random_per_axis: random method: run the LPs (7) per axis (``lps`` each) and pair the vertices
            (mathematically identical on a product; off by default: the paper solves the full LP (7)).
        hull_tol, max_vertices, max_facets: see :func:`~humanoid_srf.feasibility.exact.enumerate_vertices`.
        walking: the schedule of the transition: walking (new steps keep entering the horizon) or
            stopping (:func:`~humanoid_srf.schedule.next_phase` with ``walking=False``).
        disturbance: a box D: also robust SRF (R) and the certified radius (:mod:`.robust`).
        increments, entering: turning (:func:`~humanoid_srf.constraints.build_transition`).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    start = time.perf_counter()
    transition = build_transition(config, phase, walking, increments, entering)
    blocks = _split_blocks(transition, method, decouple, random_per_axis)
    full_margin = _full_margin(transition)
    rng = rng if rng is not None else np.random.default_rng(seed)
    try:
        results, curve = _certify_blocks(
            blocks, phase, method, lps, rng, progress, hull_tol, max_vertices, max_facets, tol
        )
        verdict, reason, counterexample = _verdict(transition, blocks, results, full_margin, tol)
    except LPFailedError as failure:  # the verifier cannot decide this transition: say so, never crash
        results, curve, counterexample = [], [], None
        label = phase.label() if walking else f"stop:{phase.label()}"
        verdict = Verdict.ERROR
        reason = f"refused: {failure} at transition {label} (too large or ill-conditioned for the LP solver)"
    robust = None if disturbance is None else _robust(transition, blocks, results, verdict, disturbance, tol)
    vertices, margins = _product(transition, results)
    complete = method == "exact" and bool(results) and all(r.status == SetStatus.BOUNDED for r in results)
    return TransitionCertificate(
        phase=phase,
        kind=transition.kind.value,
        new_step=transition.new_step,
        method=method,
        verdict=verdict,
        reason=reason,
        dim=sum(r.dim for r in results) if complete else None,
        vertices=vertices,
        margins=margins,
        facets=_product_facets(results) if complete else None,
        # Each block's LPs, and one margin LP on the full rows of t+1 for a counterexample.
        lps=sum(r.lps for r in results) + (0 if counterexample is None else 1),
        seconds=time.perf_counter() - start - (0.0 if robust is None else robust.seconds),
        complete=complete,
        tol=tol,
        transition=transition,
        blocks=results,
        counterexample=counterexample,
        curve=curve if len(blocks) == 1 else [],
        walking=walking,
        robust=robust,
    )


def _robust(
    transition: Transition,
    blocks: list[Block],
    results: list[BlockResult],
    verdict: str,
    box: DisturbanceBox,
    tol: float,
) -> RobustTransition:
    """Robust SRF (R) of :mod:`~humanoid_srf.feasibility.robust` on the vertices found: per block, the
    robust margin and the radius LP at every (vertex, corner); the worst pair is re-solved on the full
    rows of t+1 as a :class:`RobustCounterexample`.  Not decided (``holds=False``, radius 0) unless
    the nominal verdict holds on a complete vertex set of every block (or the sampled points).  The
    corners are those of the transition's own box: ``box``'s switch box at a foot switch."""
    start = time.perf_counter()
    box = box.at_transition(transition.kind is TransitionKind.SWITCH)
    if verdict != Verdict.HOLDS or not all(len(r.vertices) for r in results):
        why = f"nominal SRF (6) is not established (verdict {verdict})"
        return RobustTransition(box, False, float("nan"), 0.0, reason=why)
    try:
        rblocks = [robust_block(b, r.vertices, box, tol) for b, r in zip(blocks, results, strict=True)]
    except LPFailedError as failure:
        return RobustTransition(box, False, float("nan"), 0.0, reason=f"refused: {failure}")
    worst = max(float(np.max(rb.margins)) for rb in rblocks)
    radius = min(float(np.min(rb.radii)) for rb in rblocks)
    lps = sum(rb.lps for rb in rblocks)
    counterexample, reason = None, ""
    if worst > tol:
        counterexample = _robust_counterexample(transition, blocks, results, rblocks)
        lps += 1
        reason = (
            f"a vertex of W_kappa disturbed by a corner of D misses X_(t+1) by {counterexample.margin:.3e} m "
            f"({_state_only_violations(transition, counterexample.x_next, tol)})"
        )
    seconds = time.perf_counter() - start
    return RobustTransition(box, worst <= tol, worst, radius, rblocks, counterexample, lps, seconds, reason)


def _robust_counterexample(
    transition: Transition, blocks: list[Block], results: list[BlockResult], rblocks: list[RobustBlock]
) -> RobustCounterexample:
    """The worst (vertex, corner) of every block assembled into a full pair, re-solved on *all* rows of
    t+1 at ``M v + c + w`` (its margin is the worst robust margin, the largest per-block margin)."""
    pairs, w = [], np.zeros(STATE_DIM)
    for r, rb in zip(results, rblocks, strict=True):
        i, j = rb.worst
        pairs.append((r.vertices[i], r.witnesses[i]))
        w[rb.state_cols] = rb.corners[j]
    v, U = _assemble(transition, blocks, pairs)
    full_margin = _full_margin(transition)
    x_next = full_margin.successor(v) + w
    margin, U_next = full_margin.solve_state(x_next)
    E, F, d = transition.current.as_inequalities()
    return RobustCounterexample(
        x=v[:STATE_DIM],
        kappa=v[STATE_DIM:],
        U=U,
        x_next=x_next,
        margin=margin,
        U_next=U_next,
        group_violations=transition.following.violation(x_next, U_next),
        witness_violation=float(np.max(E @ v[:STATE_DIM] + F @ U - d)),
        w=w,
    )


def _state_only_violations(transition: Transition, x_next: np.ndarray, tol: float) -> str:
    """The rows of t+1 that depend on the state alone (no U' can help) violated by ``x_next``, as
    ``group k=sample`` items, or the note that the violation needs the whole U'."""
    following = transition.following
    En, Fn, dn = following.as_inequalities()
    groups = following.inequality_groups()
    samples = following.samples + (-1,) * (len(dn) - len(following.samples))  # equalities: no sample
    state_only = ~np.any(Fn != 0.0, axis=1)
    violated = state_only & (En @ x_next - dn > tol)
    items = sorted(
        {f"{groups[i]} k={samples[i]}" if samples[i] >= 0 else groups[i] for i in np.flatnonzero(violated)}
    )
    if not items:
        return "no state-only row of t+1 is violated: no U' satisfies all rows"
    return "state-only rows of t+1 violated, whatever U': " + ", ".join(items)


def _split_blocks(transition: Transition, method: str, decouple: bool, random_per_axis: bool) -> list[Block]:
    """The blocks of W_kappa (4) to work on: per axis (:func:`decompose`) or the full dimension.

    The exact method decouples unless ``decouple=False``; the random method solves the paper's full
    LP (7) unless asked to decouple (``random_per_axis``).
    """
    use_blocks = decouple if method == "exact" else random_per_axis
    return decompose(transition) if use_blocks else [full_block(transition)]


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


def _exact_vertices(block: Block, hull_tol: float, max_vertices: int, max_facets: int) -> _BlockVertices:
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
        vs = enumerate_coupled(block, tol=hull_tol, max_vertices=max_vertices)
    else:
        vs = enumerate_vertices(block, tol=hull_tol, max_vertices=max_vertices, max_facets=max_facets)
        if vs.complete and vs.dim > 0:
            outer = outer_vertices(block, vs)
    V, Z = (vs.vertices, vs.witnesses) if vs.complete else (vs.points, vs.point_witnesses)
    if outer is not None:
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
#: ... and the witness moved with it satisfies (2) within this [m].
PAIR_WITNESS_TOL = 1e-9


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


def _certify_blocks(
    blocks: list[Block],
    phase: Phase,
    method: str,
    lps: int,
    rng: np.random.Generator,
    progress: Progress | None,
    hull_tol: float,
    max_vertices: int,
    max_facets: int,
    tol: float,
) -> tuple[list[BlockResult], list[tuple[int, int]]]:
    """Vertices and margins of every block; also the first non-empty random-method curve."""
    results: list[BlockResult] = []
    curve: list[tuple[int, int]] = []
    for block in blocks:
        margin_lp = MarginLP(block.E_next, block.F_next, block.d_next, block.M, block.c)
        if method == "exact":
            found = _exact_vertices(block, hull_tol, max_vertices, max_facets)
        else:
            found = _random_vertices(block, lps, rng, progress)
            curve = curve or found.curve
        result = _block_result(block, found, margin_lp, tol)
        results.append(result)
        if progress is not None:
            progress(f"{phase.label()} block {block.name}: {result.status}, {len(result.vertices)} vertices")
    return results, curve


def _verdict(
    transition: Transition,
    blocks: list[Block],
    results: list[BlockResult],
    full_margin: MarginLP,
    tol: float,
) -> tuple[str, str, Counterexample | None]:
    """Verdict, reason and counterexample of the transition.

    The first block whose set is not bounded sets the verdict; a violation of (6) at a vertex refutes
    it unless that verdict is already ``empty``/``unbounded``/``error``.
    """
    verdict, reason = Verdict.HOLDS, ""
    for r in results:
        if r.status != SetStatus.BOUNDED:
            verdict, reason = _status_verdict(r.status), f"block {r.name}: {r.reason}"
            break
        if not len(r.vertices):  # a bounded, non-empty set has a vertex: never a silent pass
            verdict, reason = Verdict.ERROR, f"block {r.name}: bounded W_kappa but no vertex was found"
            break
    counterexample = _worst_vertex_counterexample(transition, blocks, results, full_margin, tol)
    # A violation at a point of W_kappa refutes (6) whatever the completeness of the enumeration.
    if counterexample is not None and verdict in (Verdict.HOLDS, Verdict.REFUSED):
        verdict, reason = Verdict.FAILS, _failure_reason(counterexample, tol)
    bound = max((r.outer_margin for r in results), default=float("nan"))
    if verdict == Verdict.HOLDS and not bound <= tol:  # also NaN: no bound, no proof
        verdict = Verdict.REFUSED
        reason = (
            f"refused: every vertex found satisfies (6), but the margin over the LP-proven outer polytope "
            f"is {bound:.3e} m > tol {tol:g} (the tolerances of the enumeration could hide a violation)"
        )
    return verdict, reason, counterexample


def _worst_vertex_counterexample(
    transition: Transition,
    blocks: list[Block],
    results: list[BlockResult],
    full_margin: MarginLP,
    tol: float,
) -> Counterexample | None:
    """The vertex of W_kappa (product of the blocks) with the largest margin, as a counterexample when
    that margin exceeds ``tol``.  The margin of a vertex is the max over its blocks, so the worst vertex
    pairs each block's worst vertex; ``None`` when (6) holds there or a block has no vertex."""
    if not all(len(r.vertices) for r in results):
        return None
    worst_idx = [int(np.argmax(r.margins)) for r in results]
    worst = max(float(r.margins[i]) for r, i in zip(results, worst_idx, strict=True))
    if worst > tol:
        pairs = [(r.vertices[i], r.witnesses[i]) for r, i in zip(results, worst_idx, strict=True)]
        v, U = _assemble(transition, blocks, pairs)
        return _counterexample(transition, v, U, full_margin)
    return None


def _failure_reason(counterexample: Counterexample, tol: float) -> str:
    """Why (6) fails: the margin of the counterexample and the constraint groups relaxed at the optimum."""
    groups = ", ".join(g for g, val in counterexample.group_violations.items() if val > tol)
    return (
        f"the successor of a vertex of W_kappa misses X_(t+1) by {counterexample.margin:.3e} m "
        f"(rows relaxed at the optimum: {groups})"
    )


def _product(transition: Transition, results: list[BlockResult]) -> tuple[np.ndarray, np.ndarray]:
    """Vertices of W_kappa as the product of the block vertices, margin = max over blocks (empty when
    a block has no vertex or the product exceeds :data:`MAX_PRODUCT_VERTICES`)."""
    n = STATE_DIM + len(transition.kappa_idx)
    sizes = [len(r.vertices) for r in results]
    total = int(np.prod(sizes)) if sizes else 0
    if total == 0 or total > MAX_PRODUCT_VERTICES:
        return np.zeros((0, n)), np.zeros(0)
    vertices = np.zeros((total, n))
    margins = np.full(total, -np.inf)
    for row, combo in enumerate(itertools.product(*[range(s) for s in sizes])):
        for r, i in zip(results, combo, strict=True):
            vertices[row, r.v_positions] = r.vertices[i]
            margins[row] = max(margins[row], r.margins[i])
    return vertices, margins


def _product_facets(results: list[BlockResult]) -> int:
    """Facets of a product of polytopes: the facets of each factor times the others (dim >= 1)."""
    return sum(r.n_facets for r in results)


def certify(
    config: WalkingConfig,
    method: str = "exact",
    lps: int = 10_000,
    seed: int | None = 0,
    tol: float = TOL,
    progress: Progress | None = None,
    decouple: bool = True,
    random_per_axis: bool = False,
    phases: list[Phase] | None = None,
    stopping: bool = False,
    disturbance: DisturbanceBox | None = None,
    **kwargs,
) -> Certificate:
    """Property (6) at every transition of the walking cycle (both sides), see the module docstring.

    ``phases`` restricts the check to some transitions (default: all of ``cycle_phases``).
    ``stopping=True`` adds every transition of a stop (:func:`~humanoid_srf.schedule.stopping_phases`
    under ``walking=False``: a stop commanded at any phase, the remaining steps, standing).  The random
    method draws all its directions from one ``numpy.random.default_rng(seed)``.  ``disturbance``
    (a :class:`~humanoid_srf.feasibility.robust.DisturbanceBox`) adds robust SRF and the certified
    disturbance radius at every transition (:mod:`~humanoid_srf.feasibility.robust`).
    """
    start = time.perf_counter()
    rng = np.random.default_rng(seed)
    certs = []
    walking_phases = phases if phases is not None else cycle_phases(config.mpc)
    schedule = [(p, True) for p in walking_phases]
    if stopping:
        schedule += [(p, False) for p in stopping_phases(config.mpc)]
    for phase, walking in schedule:
        cert = certify_transition(
            config,
            phase,
            method=method,
            lps=lps,
            seed=seed,
            tol=tol,
            progress=progress,
            decouple=decouple,
            random_per_axis=random_per_axis,
            rng=rng,
            walking=walking,
            disturbance=disturbance,
            **kwargs,
        )
        certs.append(cert)
        if progress is not None:
            progress(
                f"{phase.label()} {cert.kind}: {cert.verdict}, {cert.n_vertices} vertices, "
                f"worst margin {cert.worst_margin:.3e}, {cert.seconds:.3f} s"
            )
    return Certificate(config, method, tol, seed, certs, time.perf_counter() - start, disturbance)
