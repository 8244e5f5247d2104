"""What the walking loop costs against the physics alone, measured in one run on one machine.

1. **MuJoCo alone**: the MJCF the plant loads (:meth:`RobotPlant.load` of Talos, keyframe 0, its time step),
   the actuators holding the initial pose (the targets the loop starts from, ``q_ref``), stepped for
   as long as a walk simulates.  Its real-time factor is what the machine allows at best.
2. **The loop**: :func:`humanoid_srf.walking.loop.walk` of Talos at 0.3 m/s without recording, timed
   over its ticks (weight shift included; the set-up before them is not, as in the summary's
   ``realtime_factor``).
3. Their **ratio** (loop / MuJoCo alone), both measured in the same run, interleaved, ``--repeat``
   times, medians printed.  Each real-time factor is given twice: over the wall time, and over the
   process's CPU time (``time.process_time``).  Machines here are shared: other processes take turns
   on the cores, which slows a long walk and a short MuJoCo run by different amounts; the CPU time
   counts only the turns the benchmark had (their cache and frequency effects remain).
4. A **per-component breakdown** in ms per control tick (the weight shift's ticks included) from an
   instrumented walk: each component's own wall time (a component called inside another is charged to
   itself, not to its caller).  The instrumentation costs about 1 us per call; the instrumented walk's
   total is printed next to the uninstrumented median.

    python benchmarks/bench_loop.py [--repeat 5] [--duration 10]
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import statistics
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import mujoco

from humanoid_srf.params import builtin_spec, talos
from humanoid_srf.robot.ik import WholeBodyIK
from humanoid_srf.walking import controller, loop
from humanoid_srf.walking.controller import WalkingController
from humanoid_srf.walking.estimator import Measurement, StateEstimator
from humanoid_srf.walking.plant import RobotPlant
from humanoid_srf.walking.settings import WalkSettings
from humanoid_srf.walking.stabilizer import Stabilizer
from humanoid_srf.walking.tracker import Tracker

#: The components of the breakdown and the calls charged to each (owner, attribute).
COMPONENTS: dict[str, tuple[tuple[Any, str], ...]] = {
    "estimator": ((StateEstimator, "measure"),),
    "planner": ((WalkingController, "_sample"),),
    "tracker": (
        (Tracker, "reference"),
        (Tracker, "weight_shift_targets"),
        (controller, "stabilized_targets"),
    ),
    "stabilizer": ((Stabilizer, "update"), (Stabilizer, "new_sample")),
    "IK": ((WholeBodyIK, "solve"),),
    "physics": ((RobotPlant, "actuate"), (RobotPlant, "apply_wrench")),
    "metrics": ((WalkingController, "_observe"),),
}
#: Computed once per measurement, when first asked (by the stabilizer or the metrics): the estimator's.
MEASUREMENT_PROPERTIES = ("_support_polygon", "sole_rectangles")


@dataclass(frozen=True)
class Timing:
    """Simulated seconds of a run and the wall and CPU seconds it took."""

    simulated: float
    wall: float
    cpu: float

    def factors(self) -> tuple[float, float]:
        """The (wall, CPU) real-time factors."""
        return self.simulated / self.wall, self.simulated / self.cpu


@contextlib.contextmanager
def _clocks() -> Iterator[list[float]]:
    """Yields a list that holds (wall, CPU) seconds of the block when it ends."""
    elapsed: list[float] = []
    wall, cpu = time.perf_counter(), time.process_time()
    yield elapsed
    elapsed.extend((time.perf_counter() - wall, time.process_time() - cpu))


def mujoco_alone(simulated: float) -> Timing:
    """``mj_step`` alone on the plant's model, holding the initial pose, for ``simulated`` seconds."""
    plant = RobotPlant.load(builtin_spec("talos"), 0.01)
    plant.mj_data.ctrl[:] = plant.joint_map.pin_q_to_ctrl(plant.robot.q_ref)
    model, data = plant.mj_model, plant.mj_data
    steps = round(simulated / model.opt.timestep)
    with _clocks() as elapsed:
        for _ in range(steps):
            mujoco.mj_step(model, data)
    return Timing(steps * model.opt.timestep, *elapsed)


@contextlib.contextmanager
def _ticks_wrapped(wrap: Callable[[Callable[..., None]], Callable[..., None]]) -> Iterator[None]:
    """Within the block, the walk's ticks (``loop._run``) run through ``wrap`` of themselves."""
    run = loop._run
    loop._run = wrap(run)
    try:
        yield
    finally:
        loop._run = run


def walk_timing(settings: WalkSettings) -> Timing:
    """One walk without recording (it must not fall), timed over its ticks (``loop._run``)."""
    elapsed: list[float] = []

    def timed(run: Callable[..., None]) -> Callable[..., None]:
        def timed_run(*args: Any) -> None:
            with _clocks() as clocks:
                run(*args)
            elapsed.extend(clocks)

        return timed_run

    with _ticks_wrapped(timed):
        summary = loop.walk(talos(), settings)
    if summary.fell:
        raise RuntimeError(f"the benchmark walk fell: {summary.fall_reason}")
    return Timing(summary.simulated_s, *elapsed)


class ExclusiveTimer:
    """Charges wall time to the innermost labelled call in progress (``"other"`` outside all)."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}
        self._stack = ["other"]
        self._mark = time.perf_counter()

    def _charge(self) -> None:
        now = time.perf_counter()
        label = self._stack[-1]
        self.seconds[label] = self.seconds.get(label, 0.0) + now - self._mark
        self._mark = now

    def wrap(self, function: Callable[..., Any], label: str) -> Callable[..., Any]:
        @functools.wraps(function)
        def timed(*args: Any, **kwargs: Any) -> Any:
            self._charge()
            self._stack.append(label)
            try:
                return function(*args, **kwargs)
            finally:
                self._charge()
                self._stack.pop()

        return timed


@contextlib.contextmanager
def instrumented(timer: ExclusiveTimer) -> Iterator[None]:
    """The calls of :data:`COMPONENTS` and :data:`MEASUREMENT_PROPERTIES` timed by ``timer``."""
    saved: list[tuple[Any, str, Any]] = []
    try:
        for label, calls in COMPONENTS.items():
            for owner, name in calls:
                function = getattr(owner, name)
                saved.append((owner, name, function))
                setattr(owner, name, timer.wrap(function, label))
        for name in MEASUREMENT_PROPERTIES:
            prop = Measurement.__dict__.get(name)
            if prop is None:  # an older Measurement
                continue
            saved.append((prop, "func", prop.func))
            prop.func = timer.wrap(prop.func, "estimator")
        yield
    finally:
        for owner, name, function in reversed(saved):
            setattr(owner, name, function)


def breakdown(settings: WalkSettings) -> tuple[dict[str, float], int]:
    """Seconds per component of one instrumented walk, and its number of control ticks."""
    timer = ExclusiveTimer()

    def charged(run: Callable[..., None]) -> Callable[..., None]:
        def charged_run(*args: Any) -> None:
            timer.seconds.clear()
            timer._mark = time.perf_counter()
            run(*args)
            timer._charge()

        return charged_run

    with _ticks_wrapped(charged), instrumented(timer):
        loop.walk(talos(), settings)
    ticks = round((settings.weight_shift + settings.duration) * settings.ik_rate)
    return timer.seconds, ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--duration", type=float, default=10.0)
    args = parser.parse_args()
    settings = WalkSettings(duration=args.duration, speed=0.3)
    walk_timing(WalkSettings(duration=0.5))  # the one-off set-up (envelope, step gain, imports)
    alone, walked = [], []
    for _ in range(args.repeat):
        alone.append(mujoco_alone(settings.weight_shift + settings.duration))
        walked.append(walk_timing(settings))
    seconds, ticks = breakdown(settings)
    _report(settings, alone, walked)
    walls = (statistics.median(w.wall for w in walked), statistics.median(a.wall for a in alone))
    _report_breakdown(seconds, ticks, *walls)


def _report(settings: WalkSettings, alone: list[Timing], walked: list[Timing]) -> None:
    """Print the real-time factors and their ratio, over wall and CPU time (module docstring)."""
    model = RobotPlant.load(builtin_spec("talos"), 1.0 / settings.ik_rate).mj_model
    print(
        f"Talos, {settings.duration:g} s walk at {settings.speed:g} m/s (+{settings.weight_shift:g} s "
        f"weight shift), MuJoCo time step {model.opt.timestep * 1e3:g} ms, {len(alone)} runs of each, "
        "interleaved"
    )
    for clock, index in (("wall", 0), ("CPU", 1)):
        factors = {
            "MuJoCo alone": [t.factors()[index] for t in alone],
            "loop, no recording": [t.factors()[index] for t in walked],
        }
        for name, values in factors.items():
            print(
                f"  {clock:4s} {name:20s} real-time factor median {statistics.median(values):6.2f} "
                f"(min {min(values):.2f}, max {max(values):.2f})"
            )
        loop_values, alone_values = factors["loop, no recording"], factors["MuJoCo alone"]
        ratios = [w / a for w, a in zip(loop_values, alone_values, strict=True)]
        print(
            f"  {clock:4s} ratio loop / MuJoCo alone: "
            f"{statistics.median(loop_values) / statistics.median(alone_values):.3f} (of the medians; "
            f"per run median {statistics.median(ratios):.3f}, min {min(ratios):.3f}, max {max(ratios):.3f})"
        )


def _report_breakdown(seconds: dict[str, float], ticks: int, wall: float, alone: float) -> None:
    """Print the per-component breakdown of the instrumented walk (module docstring); ``wall``,
    ``alone``: the median wall seconds of a walk and of MuJoCo alone for as long."""
    total = sum(seconds.values())
    print(
        f"per-component breakdown, ms per control tick ({ticks} ticks, one instrumented walk: "
        f"{total / ticks * 1e3:.3f} ms per tick; uninstrumented median {wall / ticks * 1e3:.3f}):"
    )
    for label in [*COMPONENTS, "other"]:
        value = seconds.get(label, 0.0)
        print(f"  {label:10s} {value / ticks * 1e3:7.3f} ms  {100 * value / total:5.1f} %")
    print(f"  (MuJoCo alone: {alone / ticks * 1e3:.3f} ms per tick)")


if __name__ == "__main__":
    main()
