"""Which proof decides (6) on one block of a transition: the witness, the containment, the vertices.

The verifier tries the cheapest proof first and keeps the first that *decides*, i.e. proves (6) (and
robust SRF for the transition's box D) or finds a real counterexample:

1. the shifted plan (:mod:`~humanoid_srf.feasibility.witness`), one LP per row of t+1 that is not a
   row of t, when no step enters the horizon (sufficient only);
2. the containment of the successor image in X_(t+1) (:mod:`~humanoid_srf.feasibility.containment`),
   one LP per facet of X_(t+1), whose exact description is computed once per set
   (:mod:`~humanoid_srf.feasibility.library`); exact both ways, up to a counterexample whose margin
   lies within the tolerance;
3. the complete vertex set of W_kappa and the margin at every vertex
   (:mod:`~humanoid_srf.feasibility.vertex_proof`): the paper's check, made complete.

:class:`BlockOutcome` is what a block tells the transition's verdict: whether (6) holds there, an
upper bound of its margin (or the margin at a counterexample), a point of W_t to assemble a full
counterexample with the other blocks, and the same for robust SRF.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.constraints import Transition
from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.feasibility.certificate import BlockResult
from humanoid_srf.feasibility.containment import (
    FACET_SLACK,
    ContainmentProof,
    prove_by_containment,
    search_counterexamples,
)
from humanoid_srf.feasibility.library import FeasibleSet, SetLibrary
from humanoid_srf.feasibility.lifted import SetStatus
from humanoid_srf.feasibility.margin import MarginLP
from humanoid_srf.feasibility.polytope import Block
from humanoid_srf.feasibility.robust import RobustBlock, robust_block
from humanoid_srf.feasibility.vertex_proof import vertex_block
from humanoid_srf.feasibility.witness import Candidate, WitnessProof, WitnessRows, prove_by_witness
from humanoid_srf.lipm import STATE_DIM

__all__ = ["PROOFS", "BlockOutcome", "ProofContext", "RobustOutcome", "prove_blocks"]

#: The proof choices of the verifier: ``auto`` (witness, then containment, then vertices),
#: ``facets`` (containment, then vertices) and ``vertices`` (the vertex proof alone).
PROOFS = ("auto", "facets", "vertices")


@dataclass
class RobustOutcome:
    """Robust SRF on one block for the transition's box: ``margin`` an upper bound (``holds``) or the
    margin at ``point = (v, z, w)`` (``violated``: a real counterexample); ``radius`` a certified
    radius (a lower bound of the largest); ``block`` the vertex proof's table, if that proof ran."""

    holds: bool
    margin: float
    radius: float
    point: tuple[np.ndarray, np.ndarray, np.ndarray] | None
    violated: bool
    block: RobustBlock | None = None


@dataclass
class BlockOutcome:
    """What one block decided (module docstring).  ``margin``: an upper bound of the margin (8) over
    the block's successors when ``holds``, else the margin at ``point`` (``violated`` when it exceeds
    the tolerance: a real counterexample); ``point = (v, z)`` a point of W_kappa and its witness (the
    worst vertex for the vertex proof).  ``result``, ``witness``, ``containment``: the data of the
    proof that decided."""

    name: str
    proof: str
    status: str
    reason: str
    holds: bool
    margin: float
    point: tuple[np.ndarray, np.ndarray] | None
    violated: bool
    lps: int
    result: BlockResult | None = None
    witness: WitnessProof | None = None
    containment: ContainmentProof | None = None
    robust: RobustOutcome | None = None
    block: Block | None = None


@dataclass
class ProofContext:
    """One transition as the block proofs need it (built by the verifier)."""

    transition: Transition
    library: SetLibrary
    proof: str
    tol: float
    box: DisturbanceBox | None
    candidate: Candidate | None
    rows: WitnessRows | None
    Mz: np.ndarray
    hull_tol: float
    max_vertices: int
    max_facets: int
    y_columns: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    zmax: np.ndarray | None = None
    """Bounds of ``|z|`` on W at t (:func:`~humanoid_srf.constraints.variable_bounds`), if known."""
    zmax_next: np.ndarray | None = None
    """The same at t+1."""

    def signs(self, block: Block, u_cols: np.ndarray) -> np.ndarray:
        """The mirror signs of the block's z (``y -> -y``): -1 on the y state and on the y columns of U."""
        state = np.where(block.state_cols >= 3, -1.0, 1.0)
        u = np.where(np.isin(u_cols, self.y_columns), -1.0, 1.0)
        return np.r_[state, u]

    def half_widths(self, block: Block) -> np.ndarray:
        return np.zeros(block.n_state) if self.box is None else self.box.vector[block.state_cols]


def _sets(ctx: ProofContext, block: Block) -> tuple[FeasibleSet, FeasibleSet]:
    """The block's W at t and at t+1 from the library (shared and mirrored), with the bounds of their
    variables from the regions when the context has them."""
    z_next = np.r_[block.state_cols, STATE_DIM + block.u_next_cols].astype(int)
    current = ctx.library.feasible_set(
        np.hstack([block.E, block.F]),
        block.d,
        block.n_state,
        ctx.signs(block, block.u_cols),
        None if ctx.zmax is None else ctx.zmax[block.z_columns],
    )
    following = ctx.library.feasible_set(
        np.hstack([block.E_next, block.F_next]),
        block.d_next,
        block.n_state,
        ctx.signs(block, block.u_next_cols),
        None if ctx.zmax_next is None else ctx.zmax_next[z_next],
    )
    return current, following


def prove_blocks(ctx: ProofContext, blocks: list[Block]) -> list[BlockOutcome]:
    """The outcome of every block of a transition, the cheapest work first across blocks: the
    structure and the witness of each; then the search for a counterexample where the witness did not
    decide; then the containment and the vertices for what is still open.  Once one block refutes (6)
    the others only give a point (``proof = "none"``): the transition fails whatever they are."""
    provers = [_Prover(ctx, block) for block in blocks]
    for prover in provers:
        prover.run(prover.start)
    for prover in provers:
        if prover.open and not any(p.refutes for p in provers):
            prover.run(prover.search)
    for prover in provers:
        if prover.open:
            prover.run(prover.point if any(p.refutes for p in provers) else prover.prove)
    return [prover.finished() for prover in provers]


@dataclass
class _Prover:
    """One block of a transition through the stages of :func:`prove_blocks`; ``lps`` counts the LPs
    its stages made the library solve (a set's shared work is paid by the first transition that needs
    it), plus the margin LPs at counterexamples and the vertex proof's own."""

    ctx: ProofContext
    block: Block
    outcome: BlockOutcome | None = None
    lps: int = 0

    def __post_init__(self) -> None:
        self.current, self.following = _sets(self.ctx, self.block)

    @property
    def open(self) -> bool:
        return self.outcome is None

    @property
    def refutes(self) -> bool:
        return self.outcome is not None and self.outcome.violated

    def run(self, stage: Callable[[], tuple[BlockOutcome | None, int]]) -> None:
        before = self.ctx.library.lps
        self.outcome, extra = stage()
        self.lps += self.ctx.library.lps - before + extra

    def finished(self) -> BlockOutcome:
        assert self.outcome is not None
        self.outcome.lps, self.outcome.block = self.lps, self.block
        return self.outcome

    def start(self) -> tuple[BlockOutcome | None, int]:
        """The structure of W_t, then the witness (proof ``auto``)."""
        structural = _structure(self.block, self.current)
        if structural is not None or self.ctx.proof == "vertices" or self.ctx.candidate is None:
            return structural, 0
        return _from_witness(
            self.ctx, self.block, self.current, _witness(self.ctx, self.block, self.current)
        ), 0

    def search(self) -> tuple[BlockOutcome | None, int]:
        """A counterexample along known facet normals, when X_(t+1)'s polytope is not computed yet."""
        if self.ctx.proof == "vertices" or self.following.has_state_polytope(FACET_SLACK, self.ctx.tol / 2):
            return None, 0
        return _search(self.ctx, self.block, self.current, self.following)

    def point(self) -> tuple[BlockOutcome | None, int]:
        point = _any_point(self.block, self.current)
        return BlockOutcome(
            self.block.name, "none", SetStatus.BOUNDED, "", False, float("nan"), point, False, 0
        ), 0

    def prove(self) -> tuple[BlockOutcome | None, int]:
        """The containment in X_(t+1), then the vertices."""
        ctx, block, extra = self.ctx, self.block, 0
        if ctx.proof != "vertices":
            containment = prove_by_containment(
                self.current, self.following, _block_Mz(ctx, block), block.c, ctx.half_widths(block), ctx.tol
            )
            if containment is not None:
                ctx.library.remember_normals(block.name, containment.polytope.normals, _state_signs(block))
                decided, extra = _from_containment(ctx, block, self.current, containment)
                if decided is not None:
                    return decided, extra
        outcome = _from_vertices(ctx, block)
        return outcome, extra + outcome.lps


def _state_signs(block: Block) -> np.ndarray:
    return np.where(block.state_cols >= 3, -1.0, 1.0)


def _search(
    ctx: ProofContext, block: Block, current: FeasibleSet, following: FeasibleSet
) -> tuple[BlockOutcome | None, int]:
    """A counterexample found before X_(t+1)'s polytope is computed, along the facet normals of the
    block's other sets (:func:`~humanoid_srf.feasibility.containment.search_counterexamples`): the
    first candidate whose margin (8) exceeds the tolerance refutes the block (three candidates at
    most); None when none does.  Also the margin LPs it took."""
    directions = ctx.library.normals(block.name)
    if directions is None:
        return None, 0
    lps = 0
    for z in search_counterexamples(current, following, _block_Mz(ctx, block), block.c, directions)[:3]:
        v = z[block.projection]
        margin, solves = _margin_at(block, v, ctx.tol)
        lps += solves
        if margin > ctx.tol:
            return BlockOutcome(
                block.name, "search", SetStatus.BOUNDED, "", False, margin, (v, z), True, 0
            ), lps
    return None, lps


def _structure(block: Block, current: FeasibleSet) -> BlockOutcome | None:
    """An outcome when W_t is empty, unbounded along a coordinate of W_kappa, or its bounds failed."""
    status, reason = current.lifted.status()
    if status == SetStatus.BOUNDED:
        unbounded = [
            int(j) for j in current.lifted.unbounded_columns() if j in set(block.projection.tolist())
        ]
        if not unbounded:
            return None
        name = block.coordinate_names[int(np.flatnonzero(block.projection == unbounded[0])[0])]
        status = SetStatus.UNBOUNDED
        reason = (
            f"W_kappa (block {block.name}) is unbounded: {name} is unbounded (a ray of W projects onto it), "
            "so W_kappa has no finite vertex set"
        )
    elif status == SetStatus.EMPTY:
        reason = f"W (block {block.name}) is empty: no (x, U) satisfies (2)"
    return BlockOutcome(block.name, "structure", status, reason, False, float("nan"), None, False, 0)


def _block_Mz(ctx: ProofContext, block: Block) -> np.ndarray:
    return ctx.Mz[np.ix_(block.state_cols, block.z_columns)]


def _witness(ctx: ProofContext, block: Block, current: FeasibleSet) -> WitnessProof:
    assert ctx.rows is not None and block.rows_next is not None
    rows = block.rows_next
    return prove_by_witness(
        current,
        np.hstack([block.E, block.F]),
        block.d,
        ctx.rows.Cz[np.ix_(rows, block.z_columns)],
        ctx.rows.Cw[np.ix_(rows, block.state_cols)],
        ctx.rows.const[rows],
        ctx.half_widths(block),
    )


def _any_point(block: Block, current: FeasibleSet) -> tuple[np.ndarray, np.ndarray]:
    z = current.lifted.point()
    return z[block.projection], z


def _corner(block: Block, ctx: ProofContext, direction: np.ndarray) -> np.ndarray:
    """The corner of the box on the block's state coordinates that maximises ``direction . w``."""
    return np.where(direction >= 0.0, 1.0, -1.0) * ctx.half_widths(block)


def _from_witness(
    ctx: ProofContext, block: Block, current: FeasibleSet, witness: WitnessProof
) -> BlockOutcome | None:
    """The witness decides only when it proves (6) and, with a box, robust SRF too."""
    if witness.margin > ctx.tol or (ctx.box is not None and witness.robust_margin > ctx.tol):
        return None
    point = _any_point(block, current)
    robust = None
    if ctx.box is not None:
        w = _corner(block, ctx, np.ones(block.n_state))
        robust = RobustOutcome(True, witness.robust_margin, witness.radius(ctx.tol), (*point, w), False)
    return BlockOutcome(
        block.name,
        "witness",
        SetStatus.BOUNDED,
        "",
        True,
        witness.margin,
        point,
        False,
        0,
        witness=witness,
        robust=robust,
    )


def _margin_at(block: Block, v: np.ndarray, tol: float, w: np.ndarray | None = None) -> tuple[float, int]:
    """The margin (8) of the block's successor of ``v`` (plus ``w``), decided exactly near the
    tolerance, and the LPs it took."""
    margin_lp = MarginLP(block.E_next, block.F_next, block.d_next, block.M, block.c)
    if w is None:
        margin = float(margin_lp.margins(v[None, :], exact_above=tol)[0])
    else:
        margin = float(margin_lp.solve_state(margin_lp.successor(v) + w)[0])
    return margin, margin_lp.solves


def _from_containment(
    ctx: ProofContext, block: Block, current: FeasibleSet, proof: ContainmentProof
) -> tuple[BlockOutcome | None, int]:
    """The containment decides when the image is inside P (nominal, and robust with a box), or when the
    worst facet's maximiser is a real counterexample (its margin above the tolerance); also the margin
    LPs it took."""
    if not proof.contained:
        z = proof.points[proof.worst_facet(robust=False)]
        if not np.all(np.isfinite(z)):
            return None, 0
        v = z[block.projection]
        margin, lps = _margin_at(block, v, ctx.tol)
        if margin <= ctx.tol:
            return None, lps  # outside P by its rounding only: undecided here
        outcome = BlockOutcome(
            block.name, "facets", SetStatus.BOUNDED, "", False, margin, (v, z), True, 0, containment=proof
        )
        return outcome, lps
    lps = 0
    if proof.margin > ctx.tol:  # P's vertices are members within more than the tolerance by their floats
        lps = _decide_member_margins(block, proof, ctx.tol)
        if proof.margin > ctx.tol:
            return None, lps
    robust = None
    if ctx.box is not None:
        robust, robust_lps = _robust_containment(ctx, block, proof)
        lps += robust_lps
        if robust is None:
            return None, lps
    point = _any_point(block, current)
    outcome = BlockOutcome(
        block.name,
        "facets",
        SetStatus.BOUNDED,
        "",
        True,
        proof.margin,
        point,
        False,
        0,
        containment=proof,
        robust=robust,
    )
    return outcome, lps


def _decide_member_margins(block: Block, proof: ContainmentProof, tol: float) -> int:
    """The membership margins (8) of P's vertices in X_(t+1) above ``tol`` decided again exactly near
    the tolerance (:meth:`~humanoid_srf.feasibility.margin.MarginLP.margins`, the margin LP at the state
    itself) into ``proof.member_margins``; the LPs it took.  A tight robust transition of turning has
    P's vertices members within 1.6e-9 m by their floats (above the 1e-9 tolerance): this decides it
    by its facets, where the vertices cost 15-25 s."""
    over = np.flatnonzero(proof.member_margins > tol)
    n = block.E_next.shape[1]
    margin_lp = MarginLP(block.E_next, block.F_next, block.d_next, np.eye(n), np.zeros(n))
    exact = margin_lp.margins(proof.polytope.vertices[over], exact_above=tol)
    proof.member_margins[over] = np.minimum(proof.member_margins[over], exact)
    return margin_lp.solves


def _robust_containment(
    ctx: ProofContext, block: Block, proof: ContainmentProof
) -> tuple[RobustOutcome | None, int]:
    """Robust SRF by the facets: contained with the box's support, or a real robust counterexample at
    the worst facet's maximiser and the corner that pushes it out (None: undecided), and its LPs."""
    i = proof.worst_facet(robust=True)
    z = proof.points[i]
    v = z[block.projection]
    w = _corner(block, ctx, proof.polytope.normals[i])
    if proof.robust_contained:
        return RobustOutcome(True, proof.margin, proof.radius(), (v, z, w), False), 0
    margin, lps = _margin_at(block, v, ctx.tol, w)
    if margin <= ctx.tol:
        return None, lps
    return RobustOutcome(False, margin, proof.radius(), (v, z, w), True), lps


def _from_vertices(ctx: ProofContext, block: Block) -> BlockOutcome:
    """The vertex proof (:func:`~humanoid_srf.feasibility.vertex_proof.vertex_block`, on its own LPs),
    with robust SRF at every (vertex, corner) when the block holds and there is a box; ``lps`` its LPs."""
    result, _ = vertex_block(block, "exact", ctx.tol, ctx.hull_tol, ctx.max_vertices, ctx.max_facets)
    outcome = outcome_of_vertices(block, result, ctx.tol)
    if ctx.box is not None and outcome.holds:
        rb = robust_block(block, result.vertices, ctx.box, ctx.tol)
        i, j = rb.worst
        worst = float(np.max(rb.margins))
        point = (result.vertices[i], result.witnesses[i], rb.corners[j])
        outcome.robust = RobustOutcome(
            worst <= ctx.tol, worst, float(np.min(rb.radii)), point, worst > ctx.tol, rb
        )
        outcome.lps += rb.lps
    return outcome


def outcome_of_vertices(
    block: Block, result: BlockResult, tol: float, proof: str = "vertices"
) -> BlockOutcome:
    """A vertex proof's :class:`~humanoid_srf.feasibility.certificate.BlockResult` as an outcome: it holds
    when every vertex and every vertex of the LP-proven outer polytope has a margin ``<= tol``."""
    if result.status != SetStatus.BOUNDED:
        return BlockOutcome(
            block.name,
            proof,
            result.status,
            result.reason,
            False,
            float("nan"),
            None,
            False,
            result.lps,
            result,
        )
    if not len(result.vertices):  # a bounded, non-empty set has a vertex: never a silent pass
        reason = "bounded W_kappa but no vertex was found"
        return BlockOutcome(
            block.name, proof, "error", reason, False, float("nan"), None, False, result.lps, result
        )
    i = int(np.argmax(result.margins))
    worst = float(result.margins[i])
    holds = worst <= tol and result.outer_margin <= tol
    reason = ""
    if worst <= tol and not holds:
        reason = (
            "refused: every vertex found satisfies (6), but the margin over the LP-proven outer polytope "
            f"is {result.outer_margin:.3e} m > tol {tol:g} (the tolerances of the enumeration could hide "
            "a violation)"
        )
    point = (result.vertices[i], result.witnesses[i])
    return BlockOutcome(
        block.name, proof, SetStatus.BOUNDED, reason, holds, worst, point, worst > tol, result.lps, result
    )
