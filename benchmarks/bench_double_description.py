"""Exact method vs cdd double description (pycddlib) on one transition of Table I.

cdd gets the H-representation of W (x and all U) of one axis at the critical transition and must
compute its V-representation (then project the vertices onto (x, kappa)); the exact method of
:mod:`humanoid_srf.feasibility.exact` works on the projection directly.  cdd runs in a child process
with a timeout, for growing horizons N (the lifted set grows with N, its projection does not).
If pycddlib (``pip install pycddlib-standalone``, the ``cdd`` extra) is not importable the script says
so and exits 0.

    python benchmarks/bench_double_description.py [--timeout 60] [--horizons 4,6,8,10,16]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import sys
import time

import numpy as np

from humanoid_srf.constraints import build_transition
from humanoid_srf.feasibility.exact import enumerate_vertices
from humanoid_srf.feasibility.polytope import decompose
from humanoid_srf.params import hrp2
from humanoid_srf.schedule import cycle_phases


def _cdd_vertices(A: np.ndarray, b: np.ndarray, queue: mp.Queue) -> None:
    import cdd

    t0 = time.perf_counter()
    rows = np.hstack([b[:, None], -A]).tolist()  # cdd: b - A z >= 0
    if hasattr(cdd, "matrix_from_array"):  # pycddlib >= 3
        mat = cdd.matrix_from_array(rows, rep_type=cdd.RepType.INEQUALITY)
        poly = cdd.polyhedron_from_matrix(mat)
        gen = np.array(cdd.copy_generators(poly).array)
    else:  # pycddlib 2.x
        mat = cdd.Matrix(rows, number_type="float")
        mat.rep_type = cdd.RepType.INEQUALITY
        gen = np.array(cdd.Polyhedron(mat).get_generators())
    queue.put((time.perf_counter() - t0, gen))


def _compare(config, timeout: float) -> str:
    """One table row: exact method vs cdd on axis x of the first transition of the cycle."""
    phase = cycle_phases(config.mpc)[0]
    block = decompose(build_transition(config, phase))[0]
    t0 = time.perf_counter()
    vs = enumerate_vertices(block)
    exact_s = time.perf_counter() - t0
    A = np.hstack([block.E, block.F])
    queue: mp.Queue = mp.Queue()
    proc = mp.Process(target=_cdd_vertices, args=(A, block.d, queue))
    t0 = time.perf_counter()
    proc.start()
    proc.join(timeout)
    if proc.is_alive():
        proc.terminate()
        proc.join()
        cdd_text = f"did not finish in {timeout:.0f} s"
    else:
        seconds, gen = queue.get()
        points = gen[gen[:, 0] == 1][:, 1:]
        proj = np.unique(np.round(points[:, block.projection], 9), axis=0)
        cdd_text = f"{seconds:8.3f} s, {len(points)} vertices of W -> {len(proj)} projections"
    ratio = "" if "did not" in cdd_text else f"  (cdd/exact {seconds / exact_s:.2g}x)"
    return (
        f"{config.mpc.horizon:3d} {config.mpc.steps:2d} {block.n_z:6d} {len(block.d):5d} "
        f"{len(vs.vertices):8d} {exact_s:9.3f}   {cdd_text}{ratio}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds allowed to cdd per case")
    parser.add_argument(
        "--horizons", default="4,6,8,10,16", help="comma-separated N (m = 1 below N = 10, else Table I)"
    )
    args = parser.parse_args()
    try:
        import cdd  # noqa: F401
    except ImportError:
        print(
            "pycddlib is not importable here (install the 'cdd' extra; it needs the cddlib and gmp "
            "headers to build, e.g. apt-get install libcdd-dev); nothing to compare, exiting."
        )
        sys.exit(0)
    print("Exact method vs cdd double description, axis x of the first transition (hrp2, Table I)")
    print("  N  m  vars  rows  vertices  exact [s]   cdd (lifted set: x and all of U)")
    for horizon in (int(n) for n in args.horizons.split(",")):
        config = hrp2().replace_mpc(horizon=horizon, steps=2 if horizon >= 10 else 1)
        print(_compare(config, args.timeout), flush=True)


if __name__ == "__main__":
    main()
