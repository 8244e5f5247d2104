"""Real-time factor of the whole walking loop (MPC + IK + MuJoCo), without and with Rerun recording.

Each run walks Talos 10 s (plus the 1.5 s weight shift) at 0.3 m/s; the factor is simulated time over
wall time, the recorder's ``close`` (where the time series are written) included.  Prints medians over
``--repeat`` runs (machines here are shared and noisy) and the cost of recording.

    python benchmarks/bench_walk.py [--repeat 3] [--duration 10]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from humanoid_srf.params import builtin_spec, talos
from humanoid_srf.recording.mujoco_meshes import robot_recorder
from humanoid_srf.walking.loop import WalkSettings, walk


def one_run(settings: WalkSettings, out: Path | None) -> tuple[float, float, int]:
    """(real-time factor, wall seconds, file bytes) of one walk."""
    recorder = None if out is None else robot_recorder(builtin_spec("talos"), out)
    start = time.perf_counter()
    summary = walk(talos(), settings, sink=None if recorder is None else recorder.add)
    if recorder is not None:
        recorder.close()
    wall = time.perf_counter() - start
    if summary.fell:
        raise RuntimeError(f"the benchmark walk fell: {summary.fall_reason}")
    return summary.simulated_s / wall, wall, out.stat().st_size if out is not None else 0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=10.0)
    args = parser.parse_args()
    settings = WalkSettings(duration=args.duration, speed=0.3)
    results: dict[str, list[tuple[float, float, int]]] = {"without recording": [], "with recording": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            results["without recording"].append(one_run(settings, None))
            results["with recording"].append(one_run(settings, Path(tmp) / f"walk{i}.rrd"))
    print(f"Talos, {args.duration:.0f} s walk at 0.3 m/s (+1.5 s weight shift), {args.repeat} runs each")
    medians = {}
    for name, runs in results.items():
        factors = [r[0] for r in runs]
        medians[name] = statistics.median(factors)
        size = statistics.median(r[2] for r in runs) / 1e6
        extra = f", file {size:.1f} MB" if size else ""
        print(
            f"  {name:18s} real-time factor median {medians[name]:5.2f} "
            f"(min {min(factors):.2f}, max {max(factors):.2f}), wall median "
            f"{statistics.median(r[1] for r in runs):.2f} s{extra}"
        )
    ratio = medians["without recording"] / medians["with recording"]
    print(f"  recording slows the loop by a factor {ratio:.2f}")


if __name__ == "__main__":
    main()
