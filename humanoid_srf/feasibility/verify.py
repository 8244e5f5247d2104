"""Certify strong recursive feasibility, Definition 1 / property (6), at every transition of the cycle.

``certify(config, method="exact")`` proves or refutes (6) at each of the 2P transitions of
:func:`~humanoid_srf.schedule.cycle_phases` (both support sides), and with ``stopping=True`` at every
transition of a stop.

* ``method="exact"``: a proof per transition, the cheapest that decides
  (:mod:`~humanoid_srf.feasibility.proofs`): the shifted plan as a witness
  (:mod:`~humanoid_srf.feasibility.witness`), the containment of the successor image in X_(t+1), one
  LP per facet (:mod:`~humanoid_srf.feasibility.containment`), or the complete vertex set of W_kappa
  (4) and the margin at every vertex (:mod:`~humanoid_srf.feasibility.vertex_proof`); ``proof=`` pins
  the choice (``"vertices"``: the vertex proof alone).  Every feasible set is computed once per
  certificate and shared, its mirror image included (:mod:`~humanoid_srf.feasibility.library`).
* ``method="random"``: the paper's baseline (Sections III, VI,
  :mod:`~humanoid_srf.feasibility.random_vertices`): vertices from ``lps`` random LPs (7), then the
  margin LP at each.  A violation is a proof of failure; "holds" only means that no sampled vertex
  violates (6).

When the rows split by axis (:func:`~humanoid_srf.feasibility.polytope.decompose`, rectangular regions)
every proof works per axis: W = W^x x W^y, X = X^x x X^y, and the margin of a pair is the larger
per-axis margin.  Otherwise (rotated or chamfered regions, turned feet) it works in the full dimension.
A transition holds only when every block's proof holds; it fails only with a counterexample, a point
of W_kappa whose successor is outside X_(t+1), re-solved on all rows of t+1; anything else (an
enumeration budget exceeded, an LP the solver could not solve) is ``refused`` or ``error``, never a
wrong answer.  The transition's ``worst_margin`` is an upper bound of the margin (8) over W_kappa when
it holds, and the margin at the counterexample when it fails.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable

import numpy as np

from humanoid_srf.constraints import Transition, build_transition, variable_bounds
from humanoid_srf.feasibility.certificate import (
    BlockResult,
    Certificate,
    Counterexample,
    RobustCounterexample,
    TransitionCertificate,
    Verdict,
)
from humanoid_srf.feasibility.exact import HULL_TOL, MAX_FACETS, MAX_VERTICES
from humanoid_srf.feasibility.library import SetLibrary
from humanoid_srf.feasibility.lp import LPFailedError
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.polytope import Block, SetStatus, decompose, full_block
from humanoid_srf.feasibility.proofs import (
    PROOFS,
    BlockOutcome,
    ProofContext,
    RobustOutcome,
    outcome_of_vertices,
    prove_blocks,
)
from humanoid_srf.feasibility.robust import DisturbanceBox, RobustTransition, robust_block
from humanoid_srf.feasibility.vertex_proof import vertex_block
from humanoid_srf.feasibility.witness import shifted_candidate, successor_on_z, witness_rows
from humanoid_srf.lipm import STATE_DIM
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Phase, cycle_phases, stopping_phases, transition_sample
from humanoid_srf.tolerances import VERDICT_TOL

#: Default tolerance on the margin: (6) holds at a vertex iff margin <= TOL (metres), the package's
#: :data:`~humanoid_srf.tolerances.VERDICT_TOL`.
TOL = VERDICT_TOL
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
    proof: str = "auto",
    library: SetLibrary | None = None,
) -> TransitionCertificate:
    """Property (6) at the transition ``phase -> next_phase(phase, walking)``.

    Args:
        config: the walking parameters (validated).
        phase: start of the transition (one of :func:`~humanoid_srf.schedule.cycle_phases`).
        method: ``"exact"`` (proof) or ``"random"`` (the paper's baseline, ``lps`` LPs (7)).
        lps, seed: random method: number of LPs, seed of the numpy Generator (unless ``rng`` is given).
        tol: (6) holds at a point iff its margin <= tol [m].
        progress: called with short messages.
        decouple: use the per-axis product structure when present (else full dimension).
        random_per_axis: random method: run the LPs (7) per axis (``lps`` each) and pair the vertices
            (mathematically identical on a product; off by default: the paper solves the full LP (7)).
        hull_tol, max_vertices, max_facets: see :func:`~humanoid_srf.feasibility.exact.enumerate_vertices`.
        walking: the schedule of the transition: walking (new steps keep entering the horizon) or
            stopping (:func:`~humanoid_srf.schedule.next_phase` with ``walking=False``).
        disturbance: a box D: also robust SRF (R) and the certified radius (:mod:`.robust`).
        increments, entering: turning (:func:`~humanoid_srf.constraints.build_transition`).
        proof: exact method: one of :data:`~humanoid_srf.feasibility.proofs.PROOFS`.
        library: the feasible sets shared with other transitions (a new one when None).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if proof not in PROOFS:
        raise ValueError(f"proof must be one of {PROOFS}, got {proof!r}")
    start = time.perf_counter()
    transition = build_transition(config, phase, walking, increments, entering)
    blocks = _split_blocks(transition, method, decouple, random_per_axis)
    box = (
        None
        if disturbance is None
        else disturbance.at_sample(*transition_sample(phase, transition.following.phase))
    )
    curve: list[tuple[int, int]] = []
    candidate = None
    try:
        if method == "exact":
            ctx = _context(config, transition, library or SetLibrary(), proof, tol, box, hull_tol)
            ctx.max_vertices, ctx.max_facets = max_vertices, max_facets
            candidate = ctx.candidate
            outcomes = prove_blocks(ctx, blocks)
        else:
            rng = rng if rng is not None else np.random.default_rng(seed)
            outcomes, curve = _random_outcomes(blocks, lps, rng, progress, tol, box)
        verdict, reason, found = _verdict(transition, blocks, outcomes, tol)
    except LPFailedError as failure:  # the verifier cannot decide this transition: say so, never crash
        outcomes, found = [], None
        label = phase.label() if walking else f"stop:{phase.label()}"
        verdict = Verdict.ERROR
        reason = f"refused: {failure} at transition {label} (too large or ill-conditioned for the LP solver)"
    if progress is not None and method == "exact":
        for o in outcomes:
            progress(f"{phase.label()} block {o.name}: {o.proof}, {o.status}")
    robust = None if box is None else _robust(transition, blocks, outcomes, verdict, box, tol)
    cert = _transition_certificate(
        transition, method, verdict, reason, outcomes, found, robust, tol, walking, curve, start
    )
    cert.candidate = candidate
    return cert


def _context(
    config: WalkingConfig,
    transition: Transition,
    library: SetLibrary,
    proof: str,
    tol: float,
    box: DisturbanceBox | None,
    hull_tol: float,
) -> ProofContext:
    """The transition as the block proofs see it: the shifted candidate and its rows (``auto`` only)."""
    candidate = shifted_candidate(config, transition) if proof == "auto" and _shift_can_hold(config) else None
    layout = transition.current.layout
    return ProofContext(
        transition=transition,
        library=library,
        proof=proof,
        tol=tol,
        box=box,
        candidate=candidate,
        rows=None if candidate is None else witness_rows(transition, candidate),
        Mz=successor_on_z(transition),
        hull_tol=hull_tol,
        max_vertices=MAX_VERTICES,
        max_facets=MAX_FACETS,
        y_columns=layout.axis_columns(1),
        zmax=variable_bounds(config, transition.current.phase),
        zmax_next=variable_bounds(config, transition.following.phase),
    )


def _shift_can_hold(config: WalkingConfig) -> bool:
    """Whether the shifted plan can prove (6): with the CoM at rest at N (a fixed point of (15)), or
    with rows tightened for a box; not with (13) alone, whose terminal set drifts under (15) (the
    formulation page of the docs), so the witness would only cost its LPs."""
    return config.mpc.terminal == "rest" or not config.disturbance.is_zero


def _random_outcomes(
    blocks: list[Block],
    lps: int,
    rng: np.random.Generator,
    progress: Progress | None,
    tol: float,
    box: DisturbanceBox | None,
) -> tuple[list[BlockOutcome], list[tuple[int, int]]]:
    """The random method on every block (vertices from LPs (7), margins at each, robust SRF at every
    (vertex, corner) when the block holds on its sample); the first non-empty curve."""
    outcomes: list[BlockOutcome] = []
    curve: list[tuple[int, int]] = []
    for block in blocks:
        result, block_curve = vertex_block(
            block, "random", tol, HULL_TOL, MAX_VERTICES, MAX_FACETS, lps, rng, progress
        )
        curve = curve or block_curve
        outcome = outcome_of_vertices(block, result, tol, proof="random")
        if box is not None and outcome.holds:
            rb = robust_block(block, result.vertices, box, tol)
            i, j = rb.worst
            worst = float(np.max(rb.margins))
            point = (result.vertices[i], result.witnesses[i], rb.corners[j])
            outcome.robust = RobustOutcome(
                worst <= tol, worst, float(np.min(rb.radii)), point, worst > tol, rb
            )
        outcomes.append(outcome)
        if progress is not None:
            progress(f"block {block.name}: {result.status}, {len(result.vertices)} vertices")
    return outcomes, curve


def _transition_certificate(
    transition: Transition,
    method: str,
    verdict: str,
    reason: str,
    outcomes: list[BlockOutcome],
    counterexample: Counterexample | None,
    robust: RobustTransition | None,
    tol: float,
    walking: bool,
    curve: list[tuple[int, int]],
    start: float,
) -> TransitionCertificate:
    """The certificate of one transition from its block outcomes."""
    results = [o.result for o in outcomes if o.result is not None]
    by_vertices = bool(outcomes) and len(results) == len(outcomes)
    vertices, margins = _product(transition, results) if by_vertices else _no_vertices(transition)
    complete = method == "exact" and bool(outcomes) and all(o.status == SetStatus.BOUNDED for o in outcomes)
    vertex_complete = complete and by_vertices
    bound = None
    if complete and not by_vertices:
        bound = counterexample.margin if counterexample is not None else max(o.margin for o in outcomes)
    return TransitionCertificate(
        phase=transition.phase,
        kind=transition.kind.value,
        new_step=transition.new_step,
        method=method,
        verdict=verdict,
        reason=reason,
        dim=sum(r.dim for r in results) if vertex_complete else None,
        vertices=vertices,
        margins=margins,
        facets=_product_facets(results) if vertex_complete else None,
        # Each block's LPs, and one margin LP on the full rows of t+1 for a counterexample.
        lps=sum(o.lps for o in outcomes) + (0 if counterexample is None else 1),
        seconds=time.perf_counter() - start,
        complete=complete,
        tol=tol,
        transition=transition,
        blocks=results,
        counterexample=counterexample,
        curve=curve if len(outcomes) == 1 else [],
        walking=walking,
        robust=robust,
        proofs=tuple(o.proof for o in outcomes),
        margin_bound=bound,
        outcomes=outcomes,
    )


def _no_vertices(transition: Transition) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros((0, STATE_DIM + len(transition.kappa_idx))), np.zeros(0)


def _verdict(
    transition: Transition, blocks: list[Block], outcomes: list[BlockOutcome], tol: float
) -> tuple[str, str, Counterexample | None]:
    """Verdict, reason and counterexample of the transition.

    The first block whose set is not bounded (or that has no point) sets the verdict; a violation of
    (6) at a point of W_kappa refutes it unless that verdict is already ``empty``/``unbounded``/``error``;
    a block that neither holds nor fails makes the transition ``refused``.
    """
    verdict, reason = Verdict.HOLDS, ""
    for o in outcomes:
        if o.status != SetStatus.BOUNDED:
            verdict, reason = _status_verdict(o.status), f"block {o.name}: {o.reason}"
            break
    counterexample = None
    if any(o.violated for o in outcomes) and all(o.point is not None for o in outcomes):
        v, U = _assemble(transition, blocks, [o.point for o in outcomes])  # type: ignore[misc]
        counterexample = _counterexample(transition, v, U, _full_margin(transition))
    # A violation at a point of W_kappa refutes (6) whatever the completeness of the enumeration.
    if counterexample is not None and verdict in (Verdict.HOLDS, Verdict.REFUSED):
        verdict, reason = Verdict.FAILS, _failure_reason(counterexample, tol)
    if verdict == Verdict.HOLDS:
        undecided = next((o for o in outcomes if not o.holds), None)
        if undecided is not None:
            verdict, reason = Verdict.REFUSED, undecided.reason or f"block {undecided.name}: undecided"
    return verdict, reason, counterexample


def _robust(
    transition: Transition,
    blocks: list[Block],
    outcomes: list[BlockOutcome],
    verdict: str,
    box: DisturbanceBox,
    tol: float,
) -> RobustTransition:
    """Robust SRF (R) for the transition's own box ``box`` from the blocks' robust outcomes (module
    docstring of :mod:`~humanoid_srf.feasibility.robust`): the worst margin, the smallest certified
    radius, and the worst (point, corner) of each block re-solved on the full rows of t+1 as a
    :class:`RobustCounterexample` when a block fails.  Not decided (``holds=False``, radius 0) unless
    the nominal verdict holds."""
    robust = [o.robust for o in outcomes]
    if verdict != Verdict.HOLDS or any(r is None for r in robust):
        why = f"nominal SRF (6) is not established (verdict {verdict})"
        return RobustTransition(box, False, float("nan"), 0.0, reason=why)
    decided = [r for r in robust if r is not None]
    worst = max(r.margin for r in decided)
    radius = min(r.radius for r in decided)
    rblocks = [r.block for r in decided if r.block is not None]
    counterexample, reason, lps = None, "", sum(rb.lps for rb in rblocks)
    if any(r.violated for r in decided):
        counterexample = _robust_counterexample(transition, blocks, decided)
        lps += 1
        reason = (
            f"a point of W_kappa disturbed by a corner of D misses X_(t+1) by {counterexample.margin:.3e} m "
            f"({_state_only_violations(transition, counterexample.x_next, tol)})"
        )
    holds = all(r.holds for r in decided)
    return RobustTransition(box, holds, worst, radius, rblocks, counterexample, lps, 0.0, reason)


def _robust_counterexample(
    transition: Transition, blocks: list[Block], robust: list[RobustOutcome]
) -> RobustCounterexample:
    """The worst (point, corner) of every block assembled into a full pair, re-solved on *all* rows of
    t+1 at ``M v + c + w`` (its margin is at least the failing block's)."""
    pairs, w = [], np.zeros(STATE_DIM)
    for block, r in zip(blocks, robust, strict=True):
        assert r.point is not None
        v, z, wb = r.point
        pairs.append((v, z))
        w[block.state_cols] = wb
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


def _failure_reason(counterexample: Counterexample, tol: float) -> str:
    """Why (6) fails: the margin of the counterexample and the constraint groups relaxed at the optimum."""
    groups = ", ".join(g for g, val in counterexample.group_violations.items() if val > tol)
    return (
        f"the successor of a point of W_kappa misses X_(t+1) by {counterexample.margin:.3e} m "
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
    tick: Callable[[], None] | None = None,
    **kwargs,
) -> Certificate:
    """Property (6) at every transition of the walking cycle (both sides), see the module docstring.

    ``phases`` restricts the check to some transitions (default: all of ``cycle_phases``).
    ``stopping=True`` adds every transition of a stop (:func:`~humanoid_srf.schedule.stopping_phases`
    under ``walking=False``: a stop commanded at any phase, the remaining steps, standing).  The random
    method draws all its directions from one ``numpy.random.default_rng(seed)``.  ``disturbance``
    (a :class:`~humanoid_srf.feasibility.robust.DisturbanceBox`) adds robust SRF and the certified
    disturbance radius at every transition (:mod:`~humanoid_srf.feasibility.robust`).  The transitions
    share one :class:`~humanoid_srf.feasibility.library.SetLibrary` (unless ``library=`` is given);
    ``tick`` is called once per transition certified (a progress bar's count).
    """
    start = time.perf_counter()
    rng = np.random.default_rng(seed)
    kwargs.setdefault("library", SetLibrary())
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
        if tick is not None:
            tick()
        if progress is not None:
            progress(
                f"{cert.label} {cert.kind}: {cert.verdict} ({'+'.join(cert.proofs) or method}), "
                f"worst margin {cert.worst_margin:.3e}, {cert.seconds:.3f} s"
            )
    return Certificate(config, method, tol, seed, certs, time.perf_counter() - start, disturbance)
