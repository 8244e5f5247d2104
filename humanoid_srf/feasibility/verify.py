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
pair is the larger per-axis margin.  Otherwise it works in the full dimension (with budgets; beyond
them the transition is ``"refused"``, never answered wrongly).
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable

import numpy as np

from humanoid_srf.constraints import Transition, build_transition
from humanoid_srf.feasibility.certificate import (
    BlockResult,
    Certificate,
    Counterexample,
    TransitionCertificate,
    Verdict,
)
from humanoid_srf.feasibility.exact import HULL_TOL, MAX_FACETS, MAX_VERTICES, enumerate_vertices
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.polytope import Block, SetStatus, decompose, full_block
from humanoid_srf.feasibility.random_vertices import sample_vertices
from humanoid_srf.lipm import STATE_DIM
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Phase, cycle_phases, stopping_phases

#: Default tolerance on the margin: (6) holds at a vertex iff margin <= TOL (metres).
TOL = 1e-9
METHODS = ("exact", "random")
#: Largest vertex set assembled from per-axis vertices (the product) for the report and export.
MAX_PRODUCT_VERTICES = 2_000_000

Progress = Callable[[str], None]


def _status_verdict(status: str) -> str:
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
) -> TransitionCertificate:
    """Property (6) at the transition ``phase -> next_phase(phase, walking)``.

    Args:
        config: the walking parameters (validated).
        phase: start of the transition (one of :func:`~humanoid_srf.schedule.cycle_phases`).
        method: ``"exact"`` (proof) or ``"random"`` (the paper's baseline, ``lps`` LPs (7)).
        lps: number of random LPs (random method).
        seed: seed of the numpy Generator (random method) unless ``rng`` is given.
        tol: (6) holds at a vertex iff its margin <= tol [m].
        progress: called with short messages.
        decouple: exact method: use the per-axis product structure when present (else full dimension).
        random_per_axis: random method: run the LPs (7) per axis (``lps`` each) and pair the vertices
            (mathematically identical on a product; off by default: the paper solves the full LP (7)).
        hull_tol, max_vertices, max_facets: see :func:`~humanoid_srf.feasibility.exact.enumerate_vertices`.
        walking: the schedule of the transition: walking (new steps keep entering the horizon) or
            stopping (:func:`~humanoid_srf.schedule.next_phase` with ``walking=False``).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    start = time.perf_counter()
    transition = build_transition(config, phase, walking)
    # The random method solves the paper's full LP (7) unless asked to decouple.
    use_blocks = decouple if method == "exact" else random_per_axis
    blocks = decompose(transition) if use_blocks else [full_block(transition)]
    full_margin = _full_margin(transition)
    results: list[BlockResult] = []
    lp_count = 0
    verdict, reason = Verdict.HOLDS, ""
    curve: list[tuple[int, int]] = []
    rng = rng if rng is not None else np.random.default_rng(seed)
    for block in blocks:
        margin_lp = MarginLP(block.E_next, block.F_next, block.d_next, block.M, block.c)
        if method == "exact":
            vs = enumerate_vertices(block, tol=hull_tol, max_vertices=max_vertices, max_facets=max_facets)
            status, why, dim = vs.status, vs.reason, vs.dim
            V, Z = (vs.vertices, vs.witnesses) if vs.complete else (vs.points, vs.point_witnesses)
            facets = (vs.facet_normals, vs.facet_offsets, vs.facet_lp_max, vs.hull_Q, vs.hull_r)
            block_lps = vs.lps
        else:
            rs = sample_vertices(block, lps, rng, progress=progress)
            status, why, dim = rs.status, rs.reason, -1
            V, Z = rs.vertices, rs.witnesses
            none = np.zeros((0, block.dim_v))
            facets = (none, np.zeros(0), np.zeros(0), none, np.zeros(0))
            block_lps = rs.lps + rs.box_lps
            curve = curve or rs.curve
        V = V.reshape(-1, block.dim_v) if V.size else np.zeros((0, block.dim_v))
        Z = Z.reshape(-1, block.n_z) if Z.size else np.zeros((0, block.n_z))
        margins = margin_lp.margins(V) if len(V) else np.zeros(0)
        block_lps += len(V)
        lp_count += block_lps
        results.append(
            BlockResult(block.name, status, dim, V, Z, margins, *facets, block.v_positions, block_lps, why)
        )
        if progress is not None:
            progress(f"{phase.label()} block {block.name}: {status}, {len(V)} vertices")
        if status != SetStatus.BOUNDED and verdict == Verdict.HOLDS:
            verdict, reason = _status_verdict(status), f"block {block.name}: {why}"
    # Assemble the vertex set of W_kappa (product of the blocks) and the margins (max over blocks).
    counterexample = None
    if all(len(r.vertices) for r in results):
        worst_idx = [int(np.argmax(r.margins)) for r in results]
        worst = max(float(r.margins[i]) for r, i in zip(results, worst_idx, strict=True))
        if worst > tol:
            pairs = [(r.vertices[i], r.witnesses[i]) for r, i in zip(results, worst_idx, strict=True)]
            v, U = _assemble(transition, blocks, pairs)
            counterexample = _counterexample(transition, v, U, full_margin)
            lp_count += 1
            # A violation at a point of W_kappa refutes (6) whatever the completeness of the enumeration.
            if verdict in (Verdict.HOLDS, Verdict.REFUSED):
                verdict = Verdict.FAILS
                groups = ", ".join(g for g, val in counterexample.group_violations.items() if val > tol)
                reason = (
                    f"the successor of a vertex of W_kappa misses X_(t+1) by {counterexample.margin:.3e} m "
                    f"(rows relaxed at the optimum: {groups})"
                )
    vertices, margins = _product(transition, results)
    complete = method == "exact" and all(r.status == SetStatus.BOUNDED for r in results)
    dims = [r.dim for r in results]
    return TransitionCertificate(
        phase=phase,
        kind=transition.kind.value,
        new_step=transition.new_step,
        method=method,
        verdict=verdict,
        reason=reason,
        dim=sum(dims) if method == "exact" and complete else None,
        vertices=vertices,
        margins=margins,
        facets=_product_facets(results) if complete else None,
        lps=lp_count,
        seconds=time.perf_counter() - start,
        complete=complete,
        tol=tol,
        transition=transition,
        blocks=results,
        counterexample=counterexample,
        curve=curve if len(blocks) == 1 else [],
        walking=walking,
    )


def _product(transition: Transition, results: list[BlockResult]) -> tuple[np.ndarray, np.ndarray]:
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
    **kwargs,
) -> Certificate:
    """Property (6) at every transition of the walking cycle (both sides), see the module docstring.

    ``phases`` restricts the check to some transitions (default: all of ``cycle_phases``).
    ``stopping=True`` adds every transition of a stop (:func:`~humanoid_srf.schedule.stopping_phases`
    under ``walking=False``: a stop commanded at any phase, the remaining steps, standing).  The random
    method draws all its directions from one ``numpy.random.default_rng(seed)``.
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
            **kwargs,
        )
        certs.append(cert)
        if progress is not None:
            progress(
                f"{phase.label()} {cert.kind}: {cert.verdict}, {cert.n_vertices} vertices, "
                f"worst margin {cert.worst_margin:.3e}, {cert.seconds:.3f} s"
            )
    return Certificate(config, method, tol, seed, certs, time.perf_counter() - start)
