"""The exact certificate of a whole cycle, against the paper's random LPs timed in the same run.

Prints the verdict table, the proof that decided each transition, and the median wall time of the
exact method over the cycle (``--stopping``: and a stop) over ``--repeat`` runs; beside it the median
time of one of the paper's random LPs (7) (the full LP of the critical transition, ``--random-lps`` of
them per run, interleaved with the certificate runs), and the ratio: how many random LPs the whole
exact certificate costs.  Machines here are shared and noisy: the ratio, measured in one run, is
the figure to compare.

    python benchmarks/bench_verifier.py [--preset hrp2] [--repeat 5] [--random-lps 2000] [--stopping]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter

import numpy as np

from humanoid_srf.constraints import build_transition
from humanoid_srf.feasibility import certify, summary_table
from humanoid_srf.feasibility.polytope import full_block
from humanoid_srf.feasibility.random_vertices import sample_vertices
from humanoid_srf.params import preset
from humanoid_srf.schedule import cycle_phases


def random_lp_seconds(preset_name: str, lps: int, seed: int) -> float:
    """Seconds per LP (7) of the paper's random method on the critical transition (full LP)."""
    config = preset(preset_name)
    phase = next(p for p in cycle_phases(config.mpc) if build_transition(config, p).new_step)
    sample = sample_vertices(full_block(build_transition(config, phase)), lps, np.random.default_rng(seed))
    return sample.seconds / max(sample.lps, 1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="hrp2")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--random-lps", type=int, default=2000)
    parser.add_argument("--stopping", action="store_true", help="certify the transitions of a stop too")
    parser.add_argument("--proof", default="auto", help="auto, facets or vertices")
    args = parser.parse_args()
    config = preset(args.preset)
    box = None if config.disturbance.is_zero else config.disturbance
    walls, per_lp = [], []
    cert = None
    for run in range(args.repeat):
        t0 = time.perf_counter()
        cert = certify(config, method="exact", stopping=args.stopping, disturbance=box, proof=args.proof)
        walls.append(time.perf_counter() - t0)
        per_lp.append(random_lp_seconds(args.preset, args.random_lps, run))
    assert cert is not None
    print(summary_table(cert))
    print()
    proofs = Counter(t.proof for t in cert.transitions)
    print("proofs: " + ", ".join(f"{name} {count}" for name, count in sorted(proofs.items())))
    wall, lp = statistics.median(walls), statistics.median(per_lp)
    print(
        f"exact method, {len(cert.transitions)} transitions: {cert.lps} LPs, median wall {wall:.3f} s over "
        f"{args.repeat} runs (min {min(walls):.3f}, max {max(walls):.3f})"
    )
    print(
        f"the paper's random LP (7), same runs: median {lp * 1e3:.3f} ms per LP "
        f"({args.random_lps} per run); the exact certificate costs the time of {wall / lp:.0f} random LPs"
    )


if __name__ == "__main__":
    main()
