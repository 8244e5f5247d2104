"""Exact method vs cdd double description (pycddlib) on one transition of Table I.

cdd gets the H-representation of W (x and all U) of one axis at the critical transition and must
compute its V-representation (then project the vertices onto (x, kappa)); the exact method of
:mod:`humanoid_srf.feasibility.exact` works on the projection directly.  cdd runs in a child process
with a timeout.  If pycddlib is not importable the script says so and exits 0.

    python benchmarks/bench_double_description.py [--timeout 60]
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    args = parser.parse_args()
    try:
        import cdd  # noqa: F401
    except ImportError:
        print(
            "pycddlib is not importable here (it needs the cddlib and gmp headers to build); "
            "nothing to compare, exiting."
        )
        sys.exit(0)
    config = hrp2()
    phase = cycle_phases(config.mpc)[0]
    block = decompose(build_transition(config, phase))[0]
    t0 = time.perf_counter()
    vs = enumerate_vertices(block)
    exact_s = time.perf_counter() - t0
    print(f"Table I, {phase.label()}, axis {block.name}: W has {block.n_z} variables, {len(block.d)} rows")
    print(
        f"exact method: {len(vs.vertices)} vertices, {len(vs.facet_offsets)} facets of W_kappa "
        f"(dim {vs.dim}), {vs.lps} LPs, {exact_s:.3f} s"
    )
    A = np.hstack([block.E, block.F])
    queue: mp.Queue = mp.Queue()
    proc = mp.Process(target=_cdd_vertices, args=(A, block.d, queue))
    t0 = time.perf_counter()
    proc.start()
    proc.join(args.timeout)
    if proc.is_alive():
        proc.terminate()
        proc.join()
        print(
            f"cdd double description on W (lifted, {block.n_z} variables): did not finish within "
            f"{args.timeout:.0f} s"
        )
        return
    seconds, gen = queue.get()
    points = gen[gen[:, 0] == 1][:, 1:]
    proj = np.unique(np.round(points[:, block.projection], 9), axis=0)
    print(
        f"cdd double description: {len(points)} vertices of W -> {len(proj)} distinct projections "
        f"(a superset of the vertices of W_kappa) in {seconds:.2f} s (wall {time.perf_counter() - t0:.2f} s)"
    )


if __name__ == "__main__":
    main()
