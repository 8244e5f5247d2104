"""Benchmark: time of one MPC sample on the walking loop's path (projection onto X, then the MPC solve,
:meth:`~humanoid_srf.walking.planner_step.PlannerStep.solve`), straight and turning, on the LIPM.

Usage: python benchmarks/bench_turning.py [--duration 20] [--repeats 3]

The loop's path is the planner step itself: the gait advance with the yaw schedule, the projector and
the MPC with the rotated constraints of the yaw increments in force, both ways the walk can run it: the
projector on every sample (``WalkSettings.project_every_sample``) and the probe solve from the state
itself with the projector on faults only (the default).  The LIPM closes the loop (the
next state is ``A x + B kappa``), so no MuJoCo time is counted.  Prints the median and 95th percentile
over all samples (a sample whose phase and increments are new builds its matrices and solvers) and
over the samples whose phase and increments were seen before.
"""

from __future__ import annotations

import argparse

import numpy as np

from humanoid_srf.gait import initial_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.params import talos
from humanoid_srf.simulation import standing_state
from humanoid_srf.walking.planner_step import PlannerStep

CASES = {"straight 0.3 m/s": (0.3, 0.0), "turn in place 0.3 rad/s": (0.0, 0.3), "circle": (0.2, 0.2)}


def sample_times(
    speed: float, yaw_rate: float, duration: float, every_sample: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Milliseconds of every planner sample, and whether its (phase, increments) was seen before."""
    config = talos()
    A0, B0 = axis_dynamics(config.mpc.sampling_time)
    A, B = two_axis(A0), two_axis(B0)
    gait = initial_gait(config)
    planner = PlannerStep(config, gait, project_every_sample=every_sample)
    x = standing_state(gait)
    times, seen, keys = [], [], set()
    for i in range(round(duration / config.mpc.sampling_time)):
        ramp = min(1.0, i * config.mpc.sampling_time)
        planner.advance(walking=True, yaw_rate=ramp * yaw_rate)
        key = (planner.gait.phase, planner.increments)
        output = planner.solve(x, np.array([ramp * speed, 0.0]))
        times.append(output.milliseconds)
        seen.append(key in keys)
        keys.add(key)
        x = A @ x + B @ output.plan.jerk
    return np.array(times), np.array(seen)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="walked seconds per run")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(
        f"{'path':22} {'case':24} {'median ms':>10} {'p95 ms':>8} {'seen median':>12} {'samples':>8} "
        f"{'new keys':>9}"
    )
    for every_sample, path in ((True, "projector every sample"), (False, "probe, faults only")):
        for name, (speed, yaw_rate) in CASES.items():
            runs = [sample_times(speed, yaw_rate, args.duration, every_sample) for _ in range(args.repeats)]
            t = np.concatenate([r[0] for r in runs])
            seen = np.concatenate([r[1] for r in runs])
            warm = np.median(t[seen]) if seen.any() else float("nan")
            print(
                f"{path:22} {name:24} {np.median(t):10.3f} {np.percentile(t, 95):8.3f} {warm:12.3f} "
                f"{t.size:8d} {int((~seen).sum() / args.repeats):9d}"
            )


if __name__ == "__main__":
    main()
