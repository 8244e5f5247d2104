"""The paper's randomised baseline (Sec. III/VI) on the critical transition of Table I.

Prints the unique vertices of W_kappa found after 1e3, 1e4, 1e5, ... random LPs (7) (full LP, both
axes, as in the paper), the LP throughput, and what the random set misses compared with the exact set.

    python benchmarks/bench_random_vertices.py [--lps 1e6] [--seed 0] [--preset hrp2]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from humanoid_srf.constraints import build_transition
from humanoid_srf.feasibility import certify_transition
from humanoid_srf.feasibility.polytope import full_block
from humanoid_srf.feasibility.random_vertices import sample_vertices
from humanoid_srf.params import preset
from humanoid_srf.schedule import cycle_phases


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lps", type=float, default=1e5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--preset", default="hrp2")
    args = parser.parse_args()
    lps = int(args.lps)
    config = preset(args.preset)
    phase = next(p for p in cycle_phases(config.mpc) if build_transition(config, p).new_step)
    transition = build_transition(config, phase)
    exact = certify_transition(config, phase, method="exact", proof="vertices")
    print(f"{args.preset}, critical transition {phase.label()} ({transition.kind.value})")
    print(
        f"exact: {exact.n_vertices} vertices, {exact.facets} facets, dim {exact.dim}, {exact.lps} LPs, "
        f"{exact.seconds:.3f} s, verdict {exact.verdict}, worst margin {exact.worst_margin:.3e}"
    )
    marks = sorted({m for m in (10**3, 10**4, 10**5, 10**6, 10**7) if m <= lps} | {lps})
    rng = np.random.default_rng(args.seed)
    t0 = time.perf_counter()
    sample = sample_vertices(full_block(transition), lps, rng, checkpoints=marks)
    wall = time.perf_counter() - t0
    print(
        f"random: {sample.lps} LPs (7) in {sample.seconds:.1f} s = {sample.lps_per_second:.0f} LPs/s "
        f"(one core, full LP, {transition.current.layout.size + 6} variables); wall {wall:.1f} s"
    )
    print(f"{'LPs':>10}{'unique vertices':>18}{'of exact':>10}")
    for n, u in sample.curve:
        print(f"{n:>10}{u:>18}{u / exact.n_vertices:>10.1%}")
    scale = np.ptp(exact.vertices, axis=0)
    dist = np.array([np.min(np.max(np.abs(sample.vertices - v) / scale, axis=1)) for v in exact.vertices])
    missed = dist > 1e-6
    stray = [v for v in sample.vertices if np.min(np.max(np.abs(exact.vertices - v) / scale, axis=1)) > 1e-6]
    print(
        f"missed exact vertices: {int(missed.sum())} of {exact.n_vertices}; "
        f"random vertices not in the exact set: {len(stray)}"
    )
    if missed.any():
        worst = exact.margins[missed].max()
        print(f"worst margin among the missed vertices: {worst:.3e} m (exact worst {exact.worst_margin:.3e})")


if __name__ == "__main__":
    main()
