"""Coupled (non-axis-aligned) regions: which hull method can certify them, and at what cost.

For one transition of a coupled configuration (the ``talos_hexagonal`` preset, or
``tests/data/talos_rotated.toml``) the script runs

* the axis-wise method's hull of the points found (qhull, :mod:`humanoid_srf.feasibility.exact`) on
  the full block: it fails ("refused") on these degenerate 8-10-D sets;
* pycddlib-standalone (``pip install pycddlib-standalone``, the ``cdd`` extra; floating point only:
  its wheel has no GMP) on the vertex set found by the coupled method, V -> H, and on the coupled
  method's facets, H -> V: do the float codes even reproduce the answer;
* the coupled method (:mod:`humanoid_srf.feasibility.coupled`: exact integer double description of an
  LP-proven outer polytope cut by membership-LP cuts), with vertices, facets, LPs and seconds;

and, with ``--decoupled``, the axis-wise fast path of ``talos`` against the coupled method on the same
rectangles (``decouple=False``), the median of ``--repeat`` runs.

    python benchmarks/bench_coupled.py [--config talos_hexagonal|FILE.toml] [--phases 0,7] [--decoupled]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from humanoid_srf.constraints import build_transition
from humanoid_srf.feasibility.coupled import enumerate_coupled
from humanoid_srf.feasibility.exact import enumerate_vertices
from humanoid_srf.feasibility.polytope import full_block
from humanoid_srf.feasibility.verify import certify
from humanoid_srf.params import load_config, preset, talos_nominal
from humanoid_srf.schedule import cycle_phases


def _cdd(rows: np.ndarray, generators: bool) -> str:
    """pycddlib (float) on ``rows`` (V: ``[1, v]``; H: ``[b, -a]``): what it returns, or its error."""
    try:
        import cdd
    except ImportError:
        return "pycddlib not installed"
    t0 = time.perf_counter()
    try:
        rep = cdd.RepType.GENERATOR if generators else cdd.RepType.INEQUALITY
        poly = cdd.polyhedron_from_matrix(cdd.matrix_from_array(rows.tolist(), rep_type=rep))
        out = cdd.copy_inequalities(poly) if generators else cdd.copy_generators(poly)
        return f"{len(out.array)} rows in {time.perf_counter() - t0:.2f} s"
    except Exception as exc:  # cdd raises RuntimeError on numerical inconsistency
        return f"failed ({str(exc).splitlines()[0][:70]})"


def _one(config, index: int) -> None:
    phase = cycle_phases(config.mpc)[index]
    block = full_block(build_transition(config, phase))
    t0 = time.perf_counter()
    qhull = enumerate_vertices(block)
    print(
        f"{phase.label()}: qhull hull of the points found: {qhull.status} ({time.perf_counter() - t0:.2f} s)"
    )
    t0 = time.perf_counter()
    vs = enumerate_coupled(block)
    seconds = time.perf_counter() - t0
    print(
        f"  coupled method: {vs.status}, dim {vs.dim}, {len(vs.vertices)} vertices, {len(vs.facet_offsets)} "
        f"facets, {vs.lps} LPs, {seconds:.2f} s (max witness residual {np.max(vs.member_residuals):.1e} m)"
    )
    lo, hi = vs.vertices.min(axis=0), vs.vertices.max(axis=0)
    Y = (vs.vertices - lo) / np.maximum(hi - lo, 1e-12)  # unit box, as cdd would best see it
    print(f"  cdd float V->H on those vertices: {_cdd(np.hstack([np.ones((len(Y), 1)), Y]), True)}")
    N = vs.facet_normals * (hi - lo)[None, :]
    b = vs.facet_offsets - vs.facet_normals @ lo
    print(f"  cdd float H->V on those facets:   {_cdd(np.hstack([b[:, None], -N]), False)}")


def _decoupled(repeat: int) -> None:
    config = talos_nominal()
    for label, decouple in (("axis-wise (qhull per axis)", True), ("coupled method, decouple=False", False)):
        runs = []
        for _ in range(repeat):
            cert = certify(config, decouple=decouple, proof="vertices")
            runs.append(cert.seconds)
        print(
            f"talos cycle, {label}: holds={cert.holds}, {cert.lps} LPs, "
            f"median {statistics.median(runs):.3f} s over {repeat} (min {min(runs):.3f})"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="talos_hexagonal", help="a preset name or a TOML file")
    parser.add_argument("--phases", default="0,7", help="comma-separated phase indices of the cycle")
    parser.add_argument("--decoupled", action="store_true", help="also time talos: axis-wise vs coupled")
    parser.add_argument("--repeat", type=int, default=3, help="runs for --decoupled (median reported)")
    args = parser.parse_args()
    path = Path(args.config)
    config = load_config(path) if path.suffix == ".toml" else preset(args.config)
    for index in (int(i) for i in args.phases.split(",")):
        _one(config, index)
    if args.decoupled:
        _decoupled(args.repeat)


if __name__ == "__main__":
    main()
