"""Each feasible set of a certificate computed once: the lifted sets W and their state projections X.

A set of constraints (2) at one phase and yaw increments (one block of it: an axis, or both axes
when they couple) is the same set in every transition that leaves it (its W, at time t) or enters
it (its X, at time t+1), and a transition of a left support is the mirror image (``y -> -y``, the
feet swapped, the increments negated) of one of a right support.  :class:`SetLibrary` keeps one
:class:`~humanoid_srf.feasibility.lifted.LiftedSet` per distinct set, identified by its rows (the
row set, sorted, bit for bit: two sets share their work only when their matrices are identical), and
answers for the mirror image of a known set from that set
(:class:`~humanoid_srf.feasibility.lifted.MirroredSet`), after checking that the mirrored rows are
bit-identical.  Its HiGHS model, its warm starts, its memoised maxima, its bounds and its state
polytope (:class:`StatePolytope`, the exact H- and V-description of X that the containment proof
needs) are then computed once per certificate.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.feasibility.coupled import MEMBER_TOL, enumerate_coupled
from humanoid_srf.feasibility.exact import VertexSet
from humanoid_srf.feasibility.lifted import LiftedSet, MirroredSet, SetStatus
from humanoid_srf.feasibility.polytope import STATE_NAMES, Block

__all__ = ["FeasibleSet", "SetLibrary", "StatePolytope", "rows_key"]


@dataclass(frozen=True)
class StatePolytope:
    """The state projection X (5) of one block of a set, exactly: ``P = {x : normals x <= offsets}``
    with ``X subset P`` (each offset a rigorous upper bound of its row over X) and every vertex of P a
    point of X within ``member_residuals`` [m] (the margin of the rows (2) at that state), so
    ``X subset P subset X^(max member_residuals)``.  ``status`` is ``bounded`` when P was found
    (else ``reason`` says why and the arrays are empty); ``dim`` is the dimension of X; ``lps`` the
    LPs the enumeration cost."""

    status: str
    reason: str
    dim: int
    normals: np.ndarray
    offsets: np.ndarray
    vertices: np.ndarray
    member_residuals: np.ndarray
    lps: int

    @property
    def found(self) -> bool:
        """True when P is a full-dimensional polytope with its vertices (the proof can use it)."""
        return (
            self.status == SetStatus.BOUNDED and self.dim == self.vertices.shape[1] and len(self.offsets) > 0
        )

    def mirrored(self, signs: np.ndarray) -> StatePolytope:
        """The same polytope in coordinates ``signs * x``."""
        return StatePolytope(
            self.status,
            self.reason,
            self.dim,
            self.normals * signs,
            self.offsets,
            self.vertices * signs,
            self.member_residuals,
            0,
        )


def rows_key(A: np.ndarray, d: np.ndarray) -> str:
    """A digest of the row set ``A z <= d``: equal for equal sets of rows, whatever their order."""
    rows = np.hstack([np.asarray(A, dtype=float), np.asarray(d, dtype=float)[:, None]])
    rows = rows + 0.0  # -0.0 and 0.0 are the same coefficient
    order = np.lexsort(rows.T[::-1])
    return hashlib.sha256(np.ascontiguousarray(rows[order]).tobytes()).hexdigest()


def _projection_block(A: np.ndarray, d: np.ndarray, n_state: int) -> Block:
    """The rows of one set as a :class:`~humanoid_srf.feasibility.polytope.Block` whose ``v`` is the
    state alone (no kappa): what :func:`~humanoid_srf.feasibility.coupled.enumerate_coupled` needs to
    project W onto X."""
    E, F = A[:, :n_state], A[:, n_state:]
    state_cols = np.arange(n_state)
    u_cols = np.arange(F.shape[1])
    return Block(
        name="state",
        state_cols=state_cols,
        u_cols=u_cols,
        kappa_local=np.zeros(0, dtype=int),
        u_next_cols=u_cols,
        E=E,
        F=F,
        d=d,
        E_next=E,
        F_next=F,
        d_next=d,
        M=np.eye(n_state),
        c=np.zeros(n_state),
        v_positions=state_cols,
        coordinate_names=tuple(STATE_NAMES[:n_state]) if n_state == 6 else tuple(f"x{i}" for i in state_cols),
    )


@dataclass
class _Entry:
    """One distinct set: its lifted W and, once asked for, its state polytopes (per relaxation)."""

    lifted: LiftedSet
    polytopes: dict[tuple[float, float], StatePolytope] = field(default_factory=dict)
    other_lps: int = 0
    """LPs of the state polytopes' enumerations on models other than ``lifted``'s (memberships)."""

    def state_polytope(self, slack: float, member_tol: float) -> StatePolytope:
        """X with every cut raised by ``slack`` (chart units, see
        :func:`~humanoid_srf.feasibility.coupled.enumerate_coupled`), its vertices members within
        ``member_tol``; computed once per ``(slack, member_tol)`` on this set's own LPs."""
        key = (slack, member_tol)
        if key not in self.polytopes:
            lifted = self.lifted
            before = lifted.solves
            block = _projection_block(lifted.A, lifted.d, lifted.n_state)
            found = enumerate_coupled(block, member_tol=member_tol, lifted=lifted, offset_slack=slack)
            self.polytopes[key] = _state_polytope(found, lifted.n_state)
            self.other_lps += found.lps - (lifted.solves - before)
        return self.polytopes[key]


def _state_polytope(found: VertexSet, n: int) -> StatePolytope:
    """The enumeration of X as a :class:`StatePolytope` (empty arrays when it did not finish)."""
    complete = found.complete
    return StatePolytope(
        found.status,
        found.reason,
        found.dim,
        found.facet_normals if complete else np.zeros((0, n)),
        found.facet_offsets if complete else np.zeros(0),
        found.vertices if complete else np.zeros((0, n)),
        found.member_residuals if complete else np.zeros(0),
        found.lps,
    )


@dataclass
class FeasibleSet:
    """One block of one constraint set as a proof sees it: its W (``lifted``) and its X
    (:meth:`state_polytope`), shared with every other transition through it; ``mirror`` tells
    whether the work is that of its mirror image (then ``state_signs`` maps between the two)."""

    lifted: LiftedSet | MirroredSet
    state_signs: np.ndarray
    _entry: _Entry = field(repr=False)

    @property
    def mirror(self) -> bool:
        return isinstance(self.lifted, MirroredSet)

    def has_state_polytope(self, slack: float = 0.0, member_tol: float = MEMBER_TOL) -> bool:
        """Whether :meth:`state_polytope` is already computed (then it costs nothing)."""
        return (slack, member_tol) in self._entry.polytopes

    def state_polytope(self, slack: float = 0.0, member_tol: float = MEMBER_TOL) -> StatePolytope:
        """X (its cuts raised by ``slack``, see :meth:`_Entry.state_polytope`) in this set's
        coordinates."""
        polytope = self._entry.state_polytope(slack, member_tol)
        return polytope.mirrored(self.state_signs) if self.mirror else polytope


@dataclass
class SetLibrary:
    """The distinct sets of one certificate (module docstring).  ``mirror=False`` computes the two
    sides separately (for comparison)."""

    mirror: bool = True
    _entries: dict[str, _Entry] = field(default_factory=dict, repr=False)
    _normals: dict[str, list[np.ndarray]] = field(default_factory=dict, repr=False)

    def remember_normals(self, block: str, normals: np.ndarray, signs: np.ndarray) -> None:
        """Keep the facet normals of the last state polytope of ``block`` (and their mirror images,
        ``signs`` on the state): the directions :meth:`normals` offers the search for counterexamples
        of the block's next transitions (the sets of one block differ little from phase to phase)."""
        self._normals[block] = [normals, normals * signs]

    def normals(self, block: str) -> np.ndarray | None:
        """The normals remembered for ``block`` (None when none is)."""
        known = self._normals.get(block)
        return None if not known else np.vstack(known)

    def feasible_set(
        self, A: np.ndarray, d: np.ndarray, n_state: int, signs: np.ndarray, zmax: np.ndarray | None = None
    ) -> FeasibleSet:
        """The set ``A z <= d`` (``z = (x_b, U_b)``, ``n_state`` state coordinates first); ``signs``
        (one per coordinate of z) is its mirror map: the rows ``A diag(signs)`` are the other side's;
        ``zmax``: bounds of ``|z|`` known to hold on it (:meth:`LiftedSet.assume_bounds
        <humanoid_srf.feasibility.lifted.LiftedSet.assume_bounds>`), for a new set."""
        A, d = np.asarray(A, dtype=float), np.asarray(d, dtype=float)
        state_signs = np.asarray(signs[:n_state], dtype=float)
        key = rows_key(A, d)
        entry = self._entries.get(key)
        if entry is not None:
            return FeasibleSet(entry.lifted, np.ones(n_state), entry)
        if self.mirror and np.any(signs < 0):
            twin = self._entries.get(rows_key(A * signs, d))
            if twin is not None:
                return FeasibleSet(MirroredSet(twin.lifted, np.asarray(signs, float)), state_signs, twin)
        entry = self._entries[key] = _Entry(LiftedSet(A, d, n_state))
        if zmax is not None:
            entry.lifted.assume_bounds(zmax)
        return FeasibleSet(entry.lifted, np.ones(n_state), entry)

    @property
    def sets(self) -> int:
        return len(self._entries)

    @property
    def lps(self) -> int:
        """Every LP solved for the sets so far: the differences of this count measure a proof's cost."""
        return sum(e.lifted.solves + e.other_lps for e in self._entries.values())
