"""Throughput of the executor on the campaign path, and what Ray costs per case.

Three engines of :func:`humanoid_srf.executor.run_cases`: the process pool with 1 worker (in this
process) and 2 workers (a new pool per run, as a command makes one) and a local Ray of 2 CPUs started
once in this process (:class:`~humanoid_srf.executor.RayEngine`; its start is timed apart, its
workers stay up between runs).  Each repeat runs ``n`` and ``2 n`` cases: the throughput is the slope
(cases per second once running), the rest of the short run is the engine's fixed cost per run (a
pool's processes and their first model load; Ray's warm workers have none).

* **Walks**: Monte Carlo cases of ``--duration`` s through
  :func:`humanoid_srf.campaigns.montecarlo.run_campaign` (rows appended to a ``cases.jsonl``, as
  ``humanoid-srf campaign`` does; no certificate gate), ``n = --cases``.
* **Trivial cases**: cases whose function returns at once, ``n = --trivial``: the per-case cost of the
  engine itself (submission, pickling, scheduling, result transfer).

Prints medians over ``--repeat`` and ratios (machines here are shared and noisy).

    python benchmarks/bench_executor.py [--repeat 3] [--cases 6] [--duration 2] [--trivial 200]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from humanoid_srf.campaigns import montecarlo as mc
from humanoid_srf.executor import Engine, RayEngine, connect_ray, run_cases
from humanoid_srf.params import talos_nominal, to_toml


@dataclass(frozen=True)
class Trivial:
    case_id: str
    value: int


def trivial(case: Trivial) -> int:
    """A case that costs nothing: what is left is the engine's own cost."""
    return 2 * case.value


def _walks(engine: Engine, cases: list[mc.MonteCarloCase], root: Path, run: str) -> float:
    """Wall seconds of one campaign run of ``cases`` on ``engine`` (a fresh output directory)."""
    out = root / run
    out.mkdir()
    config_path = out / "config.toml"
    config_path.write_text(to_toml(talos_nominal()))
    start = time.perf_counter()
    rows = mc.run_campaign(cases, out, config_path, engine)
    wall = time.perf_counter() - start
    failed = [r["error"] for r in rows.values() if r["error"]]
    if failed:
        raise RuntimeError(f"a benchmark case failed: {failed[0]}")
    return wall


def _trivial(engine: Engine, count: int) -> float:
    cases = [Trivial(f"t{i:05d}", i) for i in range(count)]
    start = time.perf_counter()
    results = dict(run_cases(trivial, cases, engine))
    wall = time.perf_counter() - start
    if sorted(results.values()) != [2 * i for i in range(count)]:
        raise RuntimeError("the trivial cases came back wrong")
    return wall


def _measure(label: str, runner, count: int, repeat: int, ray: RayEngine) -> dict[str, tuple[float, float]]:
    """Per engine, the medians over ``repeat`` of (seconds per case, fixed seconds): each repeat runs
    ``count`` and ``2 count`` cases, the per-case cost is the slope (its start, a pool's processes and
    their first model load, cancels out) and the fixed cost what is left of the short run."""
    print(f"{label} (runs of {count} and {2 * count} cases, {repeat} repeats):")
    engines: list[tuple[str, Engine]] = [("pool, 1 worker", 1), ("pool, 2 workers", 2), ("Ray, 2 CPUs", ray)]
    runner(ray, 1, "warm-up")  # starts Ray's workers once (they stay up; a pool's do not)
    medians = {}
    for name, engine in engines:
        slopes, fixed = [], []
        for i in range(repeat):
            short = runner(engine, count, f"{name}-{i}-short")
            long = runner(engine, 2 * count, f"{name}-{i}-long")
            slopes.append((long - short) / count)
            fixed.append(short - count * slopes[-1])
        per_case, start = statistics.median(slopes), statistics.median(fixed)
        medians[name] = (per_case, start)
        print(
            f"  {name:16s} {1 / per_case:8.2f} cases/s ({1000 * per_case:8.2f} ms/case; "
            f"min {1000 * min(slopes):.2f}, max {1000 * max(slopes):.2f}), fixed {start:+.2f} s per run"
        )
    return medians


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cases", type=int, default=6, help="Monte Carlo walks of the short run")
    parser.add_argument("--duration", type=float, default=2.0, help="walking time of each case [s]")
    parser.add_argument("--trivial", type=int, default=200, help="trivial cases of the short run")
    args = parser.parse_args()

    import ray

    ray_engine = RayEngine(num_cpus=2)
    start = time.perf_counter()
    connect_ray(ray_engine)
    print(f"local Ray started in {time.perf_counter() - start:.1f} s (2 CPUs; kept for every run below)")
    cases = mc.draw_cases(talos_nominal(), 2 * args.cases, 0, args.duration, pushes=False)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            root = Path(tmp)
            walks = _measure(
                f"Monte Carlo walks of {args.duration:g} s (campaign path)",
                lambda engine, n, run: _walks(engine, cases[:n], root, run),
                args.cases,
                args.repeat,
                ray_engine,
            )
        cheap = _measure(
            "trivial cases",
            lambda engine, n, run: _trivial(engine, n),
            args.trivial,
            args.repeat,
            ray_engine,
        )
    finally:
        ray.shutdown()
    one, two, on_ray = (walks[k][0] for k in ("pool, 1 worker", "pool, 2 workers", "Ray, 2 CPUs"))
    print(
        f"walks: throughput 2 workers / 1 worker {one / two:.2f}x, "
        f"Ray (2 CPUs) / pool (2 workers) {two / on_ray:.2f}x"
    )
    print(f"walks: Ray's cost per case over the 2-worker pool {1000 * (on_ray - two):+.1f} ms")
    pool_cost, ray_cost = cheap["pool, 2 workers"][0], cheap["Ray, 2 CPUs"][0]
    ratio = f" ({ray_cost / pool_cost:.1f}x)" if pool_cost > 0 else " (the pool's is below the noise)"
    print(
        f"trivial: per case {1000 * pool_cost:.2f} ms (pool, 2 workers) vs {1000 * ray_cost:.2f} ms (Ray): "
        f"Ray's overhead {1000 * (ray_cost - pool_cost):+.2f} ms per case{ratio}; a pool's start "
        f"{cheap['pool, 2 workers'][1]:.2f} s per run"
    )


if __name__ == "__main__":
    main()
