"""Re-check a certificate export (``humanoid-srf verify --export DIR``) with independent LPs.

Reads every ``.npz`` of DIR (the format of the certificate page of the docs) and re-derives each
transition's verdict from the file alone, with ``scipy.optimize.linprog`` and numpy, never the
verifier's code:

* a failing transition: its counterexample ``(x, kappa, U)`` satisfies the rows of t and its successor
  misses X_(t+1) by more than the tolerance;
* a holding transition, block by block, by the proof the block carries:

  - ``witness``: every row of t+1 at the candidate ``U' = W (x, U) + g`` is at most its exported
    bound over W_t (an LP per row) and every bound (plus the box's support) is within the tolerance;
  - ``facets``: every facet of X_(t+1)'s polytope P is at least the maximum of its normal over the
    successor image of W_t (an LP per facet, plus the box's support), every vertex of P is a point
    of X_(t+1) within the tolerance (an LP each), P has no point beyond its vertices (LPs in random
    directions), and every facet is valid on X_(t+1);
  - ``vertices``: every vertex is a point of W_kappa, its successor is in X_(t+1) within the
    tolerance, and the facets contain W_kappa and leave no point beyond the vertices.

    python examples/recheck_export.py DIR [--directions 20]

Prints one line per file and a summary; exit 0 when every file checks, 1 otherwise.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import linprog

#: HiGHS tolerances of the re-check LPs (tighter than the verifier's 1e-9).
OPTIONS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}
#: Slack allowed between an exported bound and the re-check's LP value (the two solvers' tolerances).
SLACK = 1e-8
STATE = 6


def _lp(cost, A, b, A_eq=None, b_eq=None):
    """``min cost . z`` over ``A z <= b`` (all variables free); the dual simplex, then interior point."""
    res = None
    for method in ("highs-ds", "highs-ipm"):
        res = linprog(
            cost, A_ub=A, b_ub=b, A_eq=A_eq, b_eq=b_eq, bounds=(None, None), method=method, options=OPTIONS
        )
        if res.status != 4:
            break
    return res


def _maximum(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    res = _lp(-c, A, b)
    if res.status != 0:
        raise AssertionError(f"LP over W failed: {res.message}")
    return float(-res.fun)


def margin(E: np.ndarray, F: np.ndarray, d: np.ndarray, x: np.ndarray, fixed=None) -> float:
    """``min s`` over ``E x + F U <= d + s`` (U free, or ``U[cols] = values`` with ``fixed``)."""
    n = F.shape[1]
    A_eq = b_eq = None
    if fixed is not None:
        cols, values = fixed
        A_eq = np.zeros((len(cols), n + 1))
        A_eq[np.arange(len(cols)), cols] = 1.0
        b_eq = values
    res = _lp(np.r_[np.zeros(n), 1.0], np.hstack([F, -np.ones((len(d), 1))]), d - E @ x, A_eq, b_eq)
    if res.status != 0:
        raise AssertionError(f"margin LP failed: {res.message}")
    return float(res.fun)


class Transition:
    """The arrays of one file, with the block views the proofs work on."""

    def __init__(self, data: dict[str, np.ndarray]) -> None:
        self.data = data
        self.tol = float(data["tol"])
        n_u = data["F_t"].shape[1]
        self.Mz = np.zeros((STATE, STATE + n_u))
        self.Mz[:, :STATE] = data["M"][:, :STATE]
        for i, col in enumerate(data["kappa_idx"]):
            self.Mz[:, STATE + col] += data["M"][:, STATE + i]

    def block(self, name: str) -> dict[str, np.ndarray]:
        d = self.data
        s, u, un = (d[f"{name}_{k}"].astype(int) for k in ("state_cols", "u_cols", "u_next_cols"))
        rows, rows_next = d[f"{name}_rows"].astype(int), d[f"{name}_rows_next"].astype(int)
        z = np.r_[s, STATE + u]
        return {
            "A": np.hstack([d["E_t"][np.ix_(rows, s)], d["F_t"][np.ix_(rows, u)]]),
            "b": d["d_t"][rows],
            "En": d["E_next"][np.ix_(rows_next, s)],
            "Fn": d["F_next"][np.ix_(rows_next, un)],
            "dn": d["d_next"][rows_next],
            "Mz": self.Mz[np.ix_(s, z)],
            "c": d["c"][s],
            "s": s,
            "u_next": un,
            "z": z,
            "box": d["box"][s],
        }


def check_witness(t: Transition, name: str) -> None:
    b, d = t.block(name), t.data
    W = d["witness_W"][np.ix_(b["u_next"], b["z"])]
    g = d["witness_g"][b["u_next"]]
    H = d["witness_H"][np.ix_(b["u_next"], b["s"])]
    Cz = b["En"] @ b["Mz"] + b["Fn"] @ W
    const = b["En"] @ b["c"] + b["Fn"] @ g - b["dn"]
    support = np.abs(b["En"] + b["Fn"] @ H) @ b["box"]
    bounds = d[f"{name}_witness_bounds"]
    assert len(bounds) == len(const), "one bound per row of t+1"
    assert np.all(bounds + support <= t.tol), (
        f"a witness bound exceeds the tolerance: {np.max(bounds + support):.3e}"
    )
    for r in range(len(const)):
        if not np.any(Cz[r]):
            assert const[r] <= bounds[r] + SLACK
            continue
        value = _maximum(b["A"], b["b"], Cz[r]) + const[r]
        assert value <= bounds[r] + SLACK, f"row {r}: max {value:.3e} above its bound {bounds[r]:.3e}"


def check_facets(t: Transition, name: str, rng: np.random.Generator, directions: int) -> None:
    b, d = t.block(name), t.data
    N, off = d[f"{name}_next_normals"], d[f"{name}_next_offsets"]
    V, members = d[f"{name}_next_vertices"], d[f"{name}_next_member_margins"]
    assert len(off) and len(V), "a containment proof needs the polytope"
    A_next = np.hstack([b["En"], b["Fn"]])
    support = np.abs(N) @ b["box"]
    for a, o, h in zip(N, off, support, strict=True):
        image = _maximum(b["A"], b["b"], a @ b["Mz"]) + float(a @ b["c"])
        assert image + h <= o + SLACK, f"the (disturbed) image leaves a facet of P by {image + h - o:.3e}"
        cost = np.r_[a, np.zeros(b["Fn"].shape[1])]
        assert _maximum(A_next, b["dn"], cost) <= o + SLACK, "a facet of P cuts X_(t+1)"
    for v, m in zip(V, members, strict=True):
        value = margin(b["En"], b["Fn"], b["dn"], v)
        assert value <= t.tol and value <= m + SLACK, f"a vertex of P is not in X_(t+1): {value:.3e}"
    _no_point_beyond(N, off, V, rng, directions)


def _no_point_beyond(N: np.ndarray, off: np.ndarray, V: np.ndarray, rng: np.random.Generator, k: int) -> None:
    """The polytope ``N y <= off`` has no point beyond its listed vertices in ``k`` random directions."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    for _ in range(k):
        g = rng.normal(size=V.shape[1]) / np.maximum(hi - lo, 1e-9)
        res = _lp(-g, N, off)
        assert res.status == 0, "the facet polytope is unbounded"
        top = float(np.max(V @ g))
        assert -res.fun <= top + 1e-7 * float(np.abs(g) @ (np.abs(V).max(axis=0) + 1.0)), (
            "a point beyond the vertices"
        )


def check_vertices(t: Transition, name: str, rng: np.random.Generator, directions: int) -> None:
    b, d = t.block(name), t.data
    V, margins = d[f"{name}_vertices"], d[f"{name}_margins"]
    N, off = d[f"{name}_facet_normals"], d[f"{name}_facet_offsets"]
    kappa = d[f"{name}_kappa_local"].astype(int)
    n_s = len(b["s"])
    assert len(V), "a vertex proof needs its vertices"
    E, F = b["A"][:, :n_s], b["A"][:, n_s:]
    M_v = b["Mz"][:, np.r_[np.arange(n_s), n_s + kappa]]
    for v, m in zip(V, margins, strict=True):
        assert margin(E, F, b["b"], v[:n_s], (kappa, v[n_s:])) <= 1e-8, "a vertex is not in W_kappa"
        value = margin(b["En"], b["Fn"], b["dn"], M_v @ v + b["c"])
        assert value <= t.tol and abs(value - m) <= 1e-8, (
            f"a vertex's successor: {value:.3e} (exported {m:.3e})"
        )
    for a, o in zip(N, off, strict=True):
        cost = np.zeros(b["A"].shape[1])
        cost[np.r_[np.arange(n_s), n_s + kappa]] = a
        assert _maximum(b["A"], b["b"], cost) <= o + 1e-8 * max(1.0, float(np.max(np.abs(a)))), (
            "a facet cuts W"
        )
    _no_point_beyond(N, off, V, rng, directions)


def check_counterexample(t: Transition) -> None:
    d = t.data
    x, kappa, U = d["counterexample_x"], d["counterexample_kappa"], d["counterexample_U"]
    assert np.max(d["E_t"] @ x + d["F_t"] @ U - d["d_t"]) <= 1e-9, "the counterexample is not in W"
    assert np.allclose(U[d["kappa_idx"]], kappa, atol=1e-12), "kappa is not U's"
    x_next = d["M"] @ np.r_[x, kappa] + d["c"]
    value = margin(d["E_next"], d["F_next"], d["d_next"], x_next)
    assert value > t.tol, f"the counterexample's successor is in X_(t+1) (margin {value:.3e})"


def recheck_file(path: Path, directions: int = 20) -> str:
    """The verdict of one file re-derived, as ``"holds"``/``"fails"``; raises AssertionError naming
    what does not check."""
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    t = Transition(data)
    verdict = str(data["verdict"])
    if verdict == "fails":
        check_counterexample(t)
        return verdict
    assert verdict == "holds", f"verdict {verdict}: nothing to re-check"
    rng = np.random.default_rng(0)
    for name, proof in zip(data["blocks"], data["block_proofs"], strict=True):
        if proof == "witness":
            check_witness(t, str(name))
        elif proof == "facets":
            check_facets(t, str(name), rng, directions)
        elif proof == "vertices":
            check_vertices(t, str(name), rng, directions)
        else:
            raise AssertionError(f"block {name}: unknown proof {proof!r}")
    return verdict


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path)
    parser.add_argument("--directions", type=int, default=20, help="random directions per polytope")
    args = parser.parse_args()
    paths = sorted(args.directory.glob("*.npz"))
    if not paths:
        print(f"no .npz file in {args.directory}", file=sys.stderr)
        return 1
    failed = 0
    for path in paths:
        try:
            print(f"{path.name}: {recheck_file(path, args.directions)} (re-checked)")
        except AssertionError as error:
            failed += 1
            print(f"{path.name}: DOES NOT CHECK: {error}")
    print(f"{len(paths) - failed} of {len(paths)} files re-checked")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
