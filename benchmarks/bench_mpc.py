"""Benchmark: time of one MPC step.

Usage: python benchmarks/bench_mpc.py [--duration 20] [--repeats 3] [--walk-duration 10]

1. The loop's path: what the walking loop does at every sample (:meth:`PlannerStep.solve`), timed
   inside real Talos walks in MuJoCo (the summary's ``mpc_ms_median``), straight and turning in place,
   both ways: the probe solve from the measured state with the projector on faults only, and the
   projector on every sample (``WalkSettings.project_every_sample``; the default is the probe).
2. The QP alone (vector update + DAQP solve, :class:`~humanoid_srf.dense_qp.DenseQP`) on the LIPM
   closed loop, per preset, warm (from the phase's last working set) versus cold (a fresh workspace)
   start (the first visit of each phase, which builds its matrices and workspace, is excluded: that is
   set-up, not a step).
"""

from __future__ import annotations

import argparse

import numpy as np

from humanoid_srf.gait import advance_gait, initial_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import WalkingMPC
from humanoid_srf.params import preset
from humanoid_srf.simulation import VelocityCommand, command_at, standing_state


def solve_times(name: str, warm: bool, duration: float) -> tuple[np.ndarray, int]:
    config = preset(name)
    A0, B0 = axis_dynamics(config.mpc.sampling_time)
    A, B = two_axis(A0), two_axis(B0)
    commands = [VelocityCommand(0.0, vx=0.3), VelocityCommand(0.6 * duration, vy=0.05)]
    mpc = WalkingMPC(config, warm_start=warm)
    gait = initial_gait(config)
    x = standing_state(gait)
    times, seen = [], set()
    for i in range(round(duration / config.mpc.sampling_time)):
        c = command_at(commands, i * config.mpc.sampling_time)
        plan = mpc.plan(x, gait.support_foot, gait.phase, np.array([c.vx, c.vy]))
        if gait.phase in seen:  # the first visit of a phase builds its matrices and solver (set-up)
            times.append(plan.solve_seconds)
        seen.add(gait.phase)
        x = A @ x + B @ plan.jerk
        gait = advance_gait(gait, plan, config, walking=True)
    return np.array(times), mpc.fallbacks


#: The walks of part 1: (speed [m/s], yaw rate [rad/s]).
WALKS = {"0.3 m/s": (0.3, 0.0), "turning in place 0.3 rad/s": (0.0, 0.3)}


def loop_path(walk_duration: float, repeats: int) -> None:
    """Part 1 of the module docstring: median over ``repeats`` walks of the per-walk median."""
    from humanoid_srf.walking.loop import walk
    from humanoid_srf.walking.settings import WalkSettings

    for every_sample in (False, True):
        for name, (speed, yaw_rate) in WALKS.items():
            medians, projected = [], []
            for _ in range(repeats):
                settings = WalkSettings(
                    duration=walk_duration, speed=speed, yaw_rate=yaw_rate, project_every_sample=every_sample
                )
                summary = walk(preset("talos"), settings)
                medians.append(summary.mpc_ms_median)
                projected.append(summary.projections)
            path = "projector every sample" if every_sample else "probe, projector on faults"
            print(
                f"loop path, {path} (talos, {walk_duration:g} s, {name}, {repeats} walks): MPC step "
                f"median {np.median(medians):.3f} ms (per walk {', '.join(f'{m:.3f}' for m in medians)}), "
                f"projected samples {projected}"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="walked seconds per run")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--walk-duration", type=float, default=10.0, help="seconds per walk (0: skip)")
    args = parser.parse_args()
    if args.walk_duration > 0:
        loop_path(args.walk_duration, args.repeats)
    print(f"{'preset':8} {'start':5} {'median ms':>10} {'p95 ms':>8} {'solves':>7} {'fallbacks':>9}")
    medians = {}
    for name in ("hrp2", "talos"):
        for warm in (True, False):
            runs = [solve_times(name, warm, args.duration) for _ in range(args.repeats)]
            t = np.concatenate([r[0] for r in runs]) * 1e3
            medians[name, warm] = np.median(t)
            label = "warm" if warm else "cold"
            fallbacks = sum(r[1] for r in runs)
            p95 = np.percentile(t, 95)
            print(f"{name:8} {label:5} {np.median(t):10.3f} {p95:8.3f} {t.size:7d} {fallbacks:9d}")
    for name in ("hrp2", "talos"):
        print(f"{name}: cold/warm median ratio {medians[name, False] / medians[name, True]:.2f}")


if __name__ == "__main__":
    main()
