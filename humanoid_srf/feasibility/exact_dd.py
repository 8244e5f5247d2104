"""Exact vertex enumeration of a polytope ``{y : a_i . y <= b_i}`` in integer arithmetic.

The incremental double-description method (Motzkin; Fukuda and Prodon 1996) on a polytope that
starts as a box and is cut by one inequality at a time.  Every coordinate and every row is an exact
rational (rows are integers ``a_i . y <= b_i``, vertices are ``num / den`` with Python integers), so
the degenerate vertices of W_kappa (4) (many facets through one point, the products of per-axis
polytopes) are decided exactly: no tolerance, no merging of nearly coplanar facets, nothing a
floating-point hull code can get wrong.

Adding the row ``a . y <= b`` keeps the vertices with ``a . y <= b``, drops the others, and creates
one vertex on every edge ``[p, q]`` that the row crosses (``p`` outside, ``q`` inside).  Two vertices
of a polytope span an edge iff the rows tight at both have no other vertex tight at all of them and
there are at least ``k - 1`` of them (the combinatorial adjacency test of Fukuda and Prodon, exact
because the tight sets are exact).

:func:`dyadic_normal` and :func:`dyadic_offset` turn a floating-point row into an integer row on the
grid ``2**-GRID_BITS``, the offset rounded *up*, so that the exact polytope contains the float one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

#: Normals are rounded to multiples of ``2**-GRID_BITS`` of their largest entry (offsets rounded up):
#: about 1e-12 relative, below every tolerance of the verifier.
GRID_BITS = 40


class VertexBudgetError(RuntimeError):
    """The polytope has more vertices than the budget allows."""


def dyadic_normal(a: np.ndarray, bits: int = GRID_BITS) -> list[int]:
    """``a / max|a|`` rounded to the grid ``2**-bits``, as integers ``A`` (the normal ``A / 2**bits`` is
    an exact float, so an LP can be solved with exactly this normal)."""
    a = np.asarray(a, dtype=float)
    size = float(np.max(np.abs(a)))
    return [round(float(x) / size * 2.0**bits) for x in a]


def dyadic_offset(value: float, bits: int = GRID_BITS) -> int:
    """``ceil(value * 2**bits)``: the offset rounded *up* (the exact row contains the float one)."""
    return math.ceil(value * 2.0**bits)


@dataclass
class _Vertex:
    num: list[int]
    den: int


class ExactPolytope:
    """``{y in R^k : rows}``, starting from the box ``lo[i] <= y_i <= hi[i]`` (integers over ``2**bits``).

    Attributes:
        rows: ``(A, B)`` integer rows, ``A . y <= B``.
        tight: boolean matrix (vertices x rows), ``tight[j, i]`` iff row i is tight at vertex j.
    """

    def __init__(
        self, k: int, lo: list[int], hi: list[int], bits: int = GRID_BITS, max_vertices: int = 200_000
    ) -> None:
        self.k = k
        self.max_vertices = max_vertices
        unit = 1 << bits
        self.rows: list[tuple[list[int], int]] = []
        for i in range(k):
            e = [0] * k
            e[i] = unit
            self.rows.append((e, hi[i]))
            self.rows.append(([-x for x in e], -lo[i]))
        self._vertices: list[_Vertex] = []
        tight = []
        for corner in range(1 << k):
            num = [hi[i] if corner >> i & 1 else lo[i] for i in range(k)]
            self._vertices.append(_Vertex(num, unit))
            row = np.zeros(2 * k, dtype=bool)
            for i in range(k):
                row[2 * i + (0 if corner >> i & 1 else 1)] = True
            tight.append(row)
        self.tight = np.array(tight, dtype=bool).reshape(-1, 2 * k)
        self._float: np.ndarray | None = None
        self._keys: list[tuple[tuple[int, ...], int]] | None = None

    @property
    def n_vertices(self) -> int:
        return len(self._vertices)

    def vertices(self) -> np.ndarray:
        """Vertices as floats (rows; each entry is the exact rational rounded to nearest)."""
        if self._float is None:
            self._float = np.array([[n / v.den for n in v.num] for v in self._vertices]).reshape(-1, self.k)
        return self._float

    def key(self, j: int) -> tuple[tuple[int, ...], int]:
        """Vertex ``j`` exactly, ``(numerators, denominator)`` in lowest terms (a hashable identity)."""
        return self.vertex_keys()[j]

    def vertex_keys(self) -> list[tuple[tuple[int, ...], int]]:
        """:meth:`key` of every vertex."""
        if self._keys is None:
            self._keys = [(tuple(v.num), v.den) for v in self._vertices]
        return self._keys

    def _slack(self, A: list[int], B: int, j: int) -> int:
        """``B den - A . num`` at vertex j (exact; its sign says on which side of the row it lies)."""
        v = self._vertices[j]
        return B * v.den - sum(a * n for a, n in zip(A, v.num, strict=True))

    def add(self, A: list[int], B: int, loosen: int = 0) -> bool:
        """Cut by ``A . y <= B'``; returns whether some vertex was cut off (a row that cuts nothing off
        is redundant and not kept).

        ``B' >= B`` is ``B`` raised just enough to keep every vertex that ``A . y <= B`` would cut off
        by at most ``loosen`` (in units of ``2**-bits`` of ``A . y``): a valid row of a set stays valid
        when loosened, and a hair-thin cut at a degenerate vertex would split it into a cluster of
        vertices ``1e-12`` apart (the rounding of the offsets makes the exact polytope generic).

        Signs are decided exactly; a float evaluation only spares the exact one where its error bound
        (``1e-9`` relative, many orders above the rounding of a k-term dot product) cannot flip it.
        """
        Y = self.vertices()
        a = np.array(A, dtype=float)
        sf = float(B) - Y @ a
        unsure_band = 1e-9 * (np.abs(Y) @ np.abs(a) + abs(float(B))) + float(loosen)
        unsure = np.flatnonzero(np.abs(sf) <= unsure_band)
        exact = {int(j): self._slack(A, B, int(j)) for j in unsure}
        hair = [
            Fraction(-x, self._vertices[j].den)
            for j, x in exact.items()
            if 0 < -x <= loosen * self._vertices[j].den
        ]
        if hair:
            raise_by = math.ceil(max(hair))
            B += raise_by
            sf += raise_by
            exact = {j: x + raise_by * self._vertices[j].den for j, x in exact.items()}
        sign = np.sign(sf)
        for j, x in exact.items():
            sign[j] = (x > 0) - (x < 0)
        minus = np.flatnonzero(sign < 0)
        if not len(minus):
            return False
        plus = np.flatnonzero(sign > 0)
        new_vertices, new_tight = self._edge_points(A, B, exact, plus, minus)
        keep = np.flatnonzero(sign >= 0)
        if len(keep) + len(new_vertices) > self.max_vertices:
            raise VertexBudgetError(f"more than {self.max_vertices} vertices")
        tight = np.vstack([self.tight[keep], np.array(new_tight, dtype=bool).reshape(-1, len(self.rows))])
        zero = np.r_[sign[keep] == 0, np.ones(len(new_vertices), dtype=bool)]
        self._vertices = [self._vertices[j] for j in keep] + new_vertices
        self._float, self._keys = None, None
        self.tight = np.hstack([tight, zero[:, None]])
        self.rows.append((list(A), int(B)))
        return True

    def _edge_points(
        self, A: list[int], B: int, exact: dict[int, int], plus: np.ndarray, minus: np.ndarray
    ) -> tuple[list[_Vertex], list[np.ndarray]]:
        """The new vertices: the row's crossing point on every edge ``[q, p]`` (q cut off, p kept)."""
        if not len(plus):
            return [], []
        T = self.tight
        common = T[minus].astype(np.float32) @ T[plus].astype(np.float32).T  # exact small integers
        candidates = np.nonzero(common >= self.k - 1.5)
        if not len(candidates[0]):
            return [], []
        # Vertices tight at each row, as bitsets: a pair is adjacent iff no third vertex is tight at
        # every row tight at both (the combinatorial test).
        column_bits = [
            int.from_bytes(np.packbits(T[:, i], bitorder="little").tobytes(), "little")
            for i in range(T.shape[1])
        ]
        out, out_tight = [], []
        for mi, pi in zip(*candidates, strict=True):
            q, p = int(minus[mi]), int(plus[pi])
            Z = np.flatnonzero(T[q] & T[p])
            both = -1
            for i in Z:
                both &= column_bits[i]
            if both.bit_count() != 2:
                continue
            sp = exact[p] if p in exact else self._slack(A, B, p)
            sq = exact[q] if q in exact else self._slack(A, B, q)
            out.append(self._crossing(self._vertices[p], sp, self._vertices[q], sq))
            out_tight.append(T[q] & T[p])
        return out, out_tight

    @staticmethod
    def _crossing(p: _Vertex, sp: int, q: _Vertex, sq: int) -> _Vertex:
        """The point of ``[p, q]`` on the new row: slack ``sp > 0`` at p, ``sq < 0`` at q (slacks are
        ``B den - A . num``, so ``sp q - sq p`` in homogeneous coordinates has slack 0)."""
        num = [sp * nq - sq * np_ for nq, np_ in zip(q.num, p.num, strict=True)]
        den = sp * q.den - sq * p.den
        g = math.gcd(den, *num)
        return _Vertex([n // g for n in num], den // g)


__all__ = ["GRID_BITS", "ExactPolytope", "VertexBudgetError", "dyadic_normal", "dyadic_offset"]
