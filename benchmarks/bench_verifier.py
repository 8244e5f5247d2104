"""Exact certificate of Table I (and optionally other presets): figures of the verifier.

Prints the vertices and facets of W_kappa at the critical (new_step) transition, the verdict and the
worst margin at every transition, and the LPs and seconds of the exact method over the whole cycle
(median of repeated runs).

    python benchmarks/bench_verifier.py [--preset hrp2] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

from humanoid_srf.feasibility import certify, summary_table
from humanoid_srf.params import preset


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="hrp2")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    config = preset(args.preset)
    walls = []
    cert = None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        cert = certify(config, method="exact")
        walls.append(time.perf_counter() - t0)
    assert cert is not None
    print(summary_table(cert))
    print()
    for t in cert.transitions:
        if t.kind == "new_step":
            blocks = ", ".join(
                f"{b.name}: dim {b.dim}, {len(b.vertices)} vertices, {b.n_facets} facets" for b in t.blocks
            )
            print(
                f"critical transition {t.phase.label()}: W_kappa dim {t.dim}, {t.n_vertices} vertices, "
                f"{t.facets} facets ({blocks}); verdict {t.verdict}, worst margin {t.worst_margin:.3e} m"
            )
    print(
        f"exact method, whole cycle ({len(cert.transitions)} transitions): {cert.lps} LPs, "
        f"median wall {statistics.median(walls):.3f} s over {args.repeat} runs "
        f"(min {min(walls):.3f}, max {max(walls):.3f})"
    )


if __name__ == "__main__":
    main()
