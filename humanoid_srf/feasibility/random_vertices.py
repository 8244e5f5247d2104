"""The paper's randomised baseline (Section III and VI): vertices of W_kappa from random LPs (7).

For random directions gamma, non-zero only on the entries of (x, kappa) (Section VI: "set to zero the
entries of gamma that do not multiply x_t or kappa"), solve

    min gamma^T (x, U)   s.t.   E x + F U <= d                                  (7)

with the simplex method (HiGHS, presolve off, primal simplex hot-started from the last basis after
``changeColsCost``).  The optimum is a basic solution; for a generic gamma its (x, kappa) part is the
unique minimiser of gamma over W_kappa, i.e. a vertex of W_kappa.  Duplicates are detected by rounding
``(v - lower) / (upper - lower)`` to :data:`DEDUPE_DECIMALS` decimals (``lower``/``upper`` is the
bounding box of W_kappa, from 2 LPs per coordinate), i.e. two vertices are equal when they agree to
1e-7 of the coordinate's range.  The curve "unique vertices vs LPs" is the paper's Fig. 6.

The random method gives no completeness proof: the vertices it misses are unknown to it (see
:mod:`humanoid_srf.feasibility.exact`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from humanoid_srf.feasibility.polytope import Block, SetStatus, bounding_box

#: Rounding of the normalised coordinates for duplicate detection (1e-7 of each coordinate's range).
DEDUPE_DECIMALS = 7


@dataclass
class RandomSample:
    """Unique vertices found by random LPs (7) on one block.

    ``curve`` holds ``(lps, unique)`` at the checkpoints; ``lps`` counts the LPs (7) only (the
    bounding box LPs are in ``box_lps``).
    """

    status: str
    reason: str
    vertices: np.ndarray
    witnesses: np.ndarray
    lps: int
    box_lps: int
    seconds: float
    curve: list[tuple[int, int]] = field(default_factory=list)

    @property
    def lps_per_second(self) -> float:
        return self.lps / self.seconds if self.seconds > 0 else float("nan")


def default_checkpoints(lps: int) -> list[int]:
    """1, 2, 5 times powers of ten up to ``lps``, and ``lps``."""
    points = {lps}
    p = 1
    while p <= lps:
        points.update(q for q in (p, 2 * p, 5 * p) if q <= lps)
        p *= 10
    return sorted(points)


def sample_vertices(
    block: Block,
    lps: int,
    rng: np.random.Generator,
    checkpoints: list[int] | None = None,
    progress: Callable[[str], None] | None = None,
) -> RandomSample:
    """Solve ``lps`` LPs (7) with gamma ~ N(0, I) on the (x, kappa) entries of ``block``."""
    lp = block.lp()
    box = bounding_box(block, lp)
    empty = np.zeros((0, block.dim_v))
    if box.status != SetStatus.BOUNDED:
        return RandomSample(box.status, box.reason, empty, np.zeros((0, block.n_z)), 0, box.lps, 0.0)
    lower = box.lower
    scale = np.maximum(box.upper - lower, 1e-12)
    marks = sorted(set(checkpoints or default_checkpoints(lps)))
    seen: dict[bytes, int] = {}
    vertices: list[np.ndarray] = []
    witnesses: list[np.ndarray] = []
    curve: list[tuple[int, int]] = []
    cost = np.zeros(block.n_z)
    proj = block.projection
    next_mark = 0
    t0 = time.perf_counter()
    for i in range(1, lps + 1):
        cost[proj] = rng.standard_normal(len(proj))
        res = lp.solve(cost)
        if not res.optimal:
            return RandomSample(
                "error",
                f"LP (7) {i} failed: {res.status.value}",
                np.array(vertices).reshape(-1, block.dim_v),
                np.array(witnesses).reshape(-1, block.n_z),
                i,
                box.lps,
                time.perf_counter() - t0,
                curve,
            )
        v = res.point[proj]
        # "+ 0.0" turns -0.0 into 0.0 so that the bytes of equal keys are equal.
        key = (np.round((v - lower) / scale, DEDUPE_DECIMALS) + 0.0).tobytes()
        if key not in seen:
            seen[key] = len(vertices)
            vertices.append(v)
            witnesses.append(res.point)
        while next_mark < len(marks) and marks[next_mark] <= i:
            curve.append((marks[next_mark], len(vertices)))
            next_mark += 1
            if progress is not None:
                progress(f"block {block.name}: {i} LPs, {len(vertices)} unique vertices")
    seconds = time.perf_counter() - t0
    return RandomSample(
        SetStatus.BOUNDED,
        "",
        np.array(vertices).reshape(-1, block.dim_v),
        np.array(witnesses).reshape(-1, block.n_z),
        lps,
        box.lps,
        seconds,
        curve,
    )
