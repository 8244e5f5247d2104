"""The push campaign: the largest impulse on the pelvis after which the robot keeps walking, per direction
and phase of the step cycle (``humanoid-srf pushes``, ``docs/campaigns.md``).

**Grid.**  ``directions`` evenly spaced angles in the world frame (0 deg = +x, forward; 90 deg = +y,
left) times ``phases`` evenly spaced instants over **one step cycle of two steps**: the step on the
right foot, then the step on the left one.  Both feet are measured because a push to the left is not
the same on the right foot (the swing foot can step out to catch it) as on the left foot (it would have
to cross), and because nothing makes the controller exactly symmetric.  Phase ``i`` starts
``i * 2 t_s / phases`` after the switch onto the right foot; it is labelled by where its start falls in
its step (:func:`phase_stage`): ``double support (switch)`` while both feet are down around a switch,
else ``early``/``mid``/``late single support`` by thirds of the swing.  ``--phases 4`` gives the switch
and mid single support of each foot; ``--phases 8`` the switch, early, mid and late of each.

**Steady state.**  The phases are instants of the cycle that starts ``steady_cycles`` whole cycles
after walking starts (default 2: steps 5 and 6, from 3.2 s for ``talos``), after the 1 s command
ramp.  A push lasts ``push_duration`` (default 0.1 s, a whole number of control periods) with a
constant force of magnitude ``impulse / push_duration``; it is started half a control period early so
that exactly ``push_duration * ik_rate`` control ticks apply it (the walk samples pushes once per tick).
The walk lasts until ``survive`` (3 s) after the push ends; it survived if it did not fall.

**Bisection** (:func:`bisect_impulse`): no push is survived (checked once per campaign by a baseline
walk).  From ``start_impulse`` (16 N s) the impulse doubles while it is survived, up to
``max_impulse`` (256 N s); the first fall brackets the limit, which is then bisected until the bracket
is at most ``resolution`` wide (1 N s).  Survival need not be monotonic in the impulse (a larger push
can land the swing foot somewhere better): the result is the largest impulse survived *below* the
smallest impulse seen to fall (``fell_at_Ns``), as a bisection sees it, not the largest survived ever.

Each (direction, phase) is one :class:`PushCase` for :func:`humanoid_srf.executor.run_cases`: its
result does not depend on the number of workers.
"""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from humanoid_srf.atomic_io import atomic_open, atomic_write_text
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.executor import CaseFailure, Engine, RayEngine, run_cases
from humanoid_srf.params import ConfigError, WalkingConfig
from humanoid_srf.tolerances import RATIO_TOL, TIME_TOL

if TYPE_CHECKING:
    from humanoid_srf.walking.settings import WalkSettings

#: The support foot of the two steps of a cycle, in order (the first step of a walk is on the right).
SUPPORTS = ("right", "left")
#: Where a phase falls in its step, and its short name for table columns.
STAGES = {
    "double support (switch)": "switch",
    "early single support": "early",
    "mid single support": "mid",
    "late single support": "late",
}
#: Names of the directions that are multiples of 45 deg.
_COMPASS = ("forward", "fwd-left", "left", "back-left", "backward", "back-right", "right", "fwd-right")


class CampaignError(HumanoidSRFError, RuntimeError):
    """The campaign cannot measure anything: the robot falls without any push."""


# --------------------------------------------------------------------------------------------- grid


@dataclass(frozen=True)
class PushPhase:
    """An instant of the two-step cycle at which pushes start.

    Attributes:
        index: position in the grid (0 = the switch onto the right foot).
        offset_s: time from the start of the cycle [s].
        support: ``"right"`` or ``"left"``, the support foot of the step it falls in.
        stage: a key of :data:`STAGES`.
    """

    index: int
    offset_s: float
    support: str
    stage: str

    @property
    def label(self) -> str:
        """``"right support: early single support"``."""
        return f"{self.support} support: {self.stage}"

    @property
    def short(self) -> str:
        """``"R early"`` (table columns, plot legend)."""
        return f"{self.support[0].upper()} {STAGES[self.stage]}"

    def to_dict(self) -> dict[str, Any]:
        return {"label": self.label, "offset_s": self.offset_s, "support": self.support, "stage": self.stage}


def phase_stage(tau: float, step_duration: float, double_support: float) -> str:
    """Where time ``tau`` [s] from the start of a step falls: both feet down (``double_support`` after
    the switch and before the next one), else by thirds of the swing ``(ds, t_s - ds)``."""
    if tau < double_support - TIME_TOL or tau >= step_duration - double_support - TIME_TOL:
        return "double support (switch)"
    fraction = (tau - double_support) / (step_duration - 2 * double_support)
    if fraction < 1 / 3 - RATIO_TOL:
        return "early single support"
    return "mid single support" if fraction < 2 / 3 - RATIO_TOL else "late single support"


def phase_grid(phases: int, step_duration: float, double_support: float) -> tuple[PushPhase, ...]:
    """``phases`` instants evenly spaced over the cycle of two steps (right support, then left)."""
    grid = []
    for index in range(phases):
        offset = 2 * step_duration * index / phases
        step = math.floor(offset / step_duration + RATIO_TOL)
        tau = max(0.0, offset - step * step_duration)
        stage = phase_stage(tau, step_duration, double_support)
        grid.append(PushPhase(index, round(offset, 9), SUPPORTS[step % 2], stage))
    return tuple(grid)


def direction_grid(directions: int) -> tuple[float, ...]:
    """``directions`` angles [deg] evenly spaced from 0 (forward), counter-clockwise (90 = left)."""
    return tuple(round(360.0 * i / directions, 9) for i in range(directions))


def direction_name(degrees: float) -> str:
    """``"45 (fwd-left)"`` for multiples of 45 deg, else ``"30"`` (table rows, in degrees)."""
    eighth = degrees / 45.0
    if abs(eighth - round(eighth)) < 1e-6:
        return f"{degrees:g} ({_COMPASS[round(eighth) % 8]})"
    return f"{degrees:g}"


def direction_label(degrees: float) -> str:
    """``"45 deg (fwd-left)"``, ``"30 deg"`` (sentences)."""
    name = direction_name(degrees)
    return name.replace(" (", " deg (", 1) if "(" in name else f"{name} deg"


# ---------------------------------------------------------------------------------------- bisection


@dataclass(frozen=True)
class Trial:
    """One walk of a bisection: the impulse [N s], whether the robot kept walking, why not."""

    impulse_Ns: float
    survived: bool
    reason: str = ""


@dataclass(frozen=True)
class Bisection:
    """What :func:`bisect_impulse` found.

    Attributes:
        max_impulse_Ns: the largest impulse survived below ``fell_at_Ns`` (the limit when none fell).
        fell_at_Ns: the smallest impulse seen to fall (None: every impulse up to the limit survived).
        fall_reason: why it fell at ``fell_at_Ns``.
        trials: every walk, in the order run.
    """

    max_impulse_Ns: float
    fell_at_Ns: float | None
    fall_reason: str
    trials: tuple[Trial, ...]

    @property
    def walks(self) -> int:
        return len(self.trials)


def bisect_impulse(
    survives: Callable[[float], tuple[bool, str]],
    resolution: float = 1.0,
    start: float = 16.0,
    limit: float = 256.0,
) -> Bisection:
    """Bracket, then bisect, the largest impulse [N s] that ``survives(impulse) -> (survived, reason)``.

    Impulse 0 is taken as survived (not called).  ``start`` doubles while survived, up to ``limit``;
    the first fall brackets the threshold, bisected until the bracket is at most ``resolution`` wide.
    The result is the largest survived impulse below the smallest one seen to fall: survival need not
    be monotonic, and a bisection reports what it saw (module docstring).
    """
    for name, value in (("resolution", resolution), ("start", start), ("limit", limit)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {value}")
    trials: list[Trial] = []

    def run(impulse: float) -> bool:
        survived, reason = survives(impulse)
        trials.append(Trial(impulse, bool(survived), "" if survived else str(reason)))
        return bool(survived)

    lo, hi = 0.0, None
    impulse = min(start, limit)
    while hi is None:
        if not run(impulse):
            hi = impulse
        elif impulse >= limit:
            break
        else:
            lo, impulse = impulse, min(2.0 * impulse, limit)
    while hi is not None and hi - lo > resolution:
        middle = 0.5 * (lo + hi)
        if run(middle):
            lo = middle
        else:
            hi = middle
    if hi is None:
        return Bisection(limit, None, "", tuple(trials))
    reason = next(t.reason for t in reversed(trials) if t.impulse_Ns == hi and not t.survived)
    return Bisection(lo, hi, reason, tuple(trials))


# ------------------------------------------------------------------------------------ cases, walks


@dataclass(frozen=True)
class PushCase:
    """One cell of the grid, as the executor runs it (plain, picklable, stable ``case_id``)."""

    case_id: str
    config: WalkingConfig
    direction_deg: float
    phase: PushPhase
    push_time_s: float
    push_duration_s: float
    speed: float
    survive_s: float
    resolution: float
    start_impulse: float
    max_impulse: float

    def settings(self, impulse: float) -> WalkSettings:
        """The walk with a push of ``impulse`` [N s] (none for 0), until ``survive_s`` after it."""
        from humanoid_srf.walking.settings import Push, WalkSettings

        base = WalkSettings(speed=self.speed)
        force = impulse / self.push_duration_s
        angle = math.radians(self.direction_deg)
        start = self.push_time_s - 0.5 / base.ik_rate  # exactly push_duration * ik_rate ticks
        push = Push(start, (force * math.cos(angle), force * math.sin(angle)), self.push_duration_s)
        duration = self.push_time_s + self.push_duration_s + self.survive_s
        return replace(base, duration=duration, pushes=(push,) if impulse > 0 else ())


def survives(case: PushCase, impulse: float) -> tuple[bool, str]:
    """Walk ``case`` with a push of ``impulse`` [N s]: ``(True, "")`` or ``(False, why it fell)``.

    An MPC without solution counts as a fall (the push left the robot where the MPC cannot plan from);
    an interrupted walk raises :class:`KeyboardInterrupt` instead of passing for a survived one.
    """
    from humanoid_srf.mpc import InfeasibleMPCError
    from humanoid_srf.walking.loop import walk

    try:
        summary = walk(case.config, case.settings(impulse))
    except InfeasibleMPCError as error:
        return False, f"MPC infeasible: {str(error).splitlines()[0]}"
    if getattr(summary, "interrupted", False):
        raise KeyboardInterrupt
    if not summary.fell:
        return True, ""
    after = summary.duration_s - case.push_time_s
    when = (
        f"{after:.2f} s after the push" if after >= 0 else f"at {summary.duration_s:.2f} s, before the push"
    )
    return False, f"{summary.fall_reason}, {when}"


@dataclass(frozen=True)
class PushResult:
    """The outcome of one case (``error`` set, impulses None, when the case itself failed)."""

    case_id: str
    direction_deg: float
    phase: PushPhase
    push_time_s: float
    max_impulse_Ns: float | None
    fell_at_Ns: float | None
    fall_reason: str
    walks: int
    trials: tuple[Trial, ...] = ()
    seconds: float = 0.0
    error: str = ""

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["phase"] = self.phase.to_dict()
        data["phase_index"] = self.phase.index
        return data


def run_push_case(case: PushCase) -> PushResult:
    """The executor's function: bisect the impulse of one case (runs in a worker process).

    The worker's cache is its imported modules (MuJoCo, Pinocchio, the controller): :func:`walk`
    builds a fresh plant for every walk, so that no state leaks from one walk into the next.
    """
    start = time.perf_counter()
    found = bisect_impulse(
        lambda impulse: survives(case, impulse), case.resolution, case.start_impulse, case.max_impulse
    )
    return PushResult(
        case.case_id,
        case.direction_deg,
        case.phase,
        case.push_time_s,
        found.max_impulse_Ns,
        found.fell_at_Ns,
        found.fall_reason,
        found.walks,
        found.trials,
        time.perf_counter() - start,
    )


# ------------------------------------------------------------------------------------------ campaign


@dataclass(frozen=True)
class PushCampaign:
    """The settings of a campaign (module docstring): grid, push, survival time, bisection."""

    speed: float = 0.3
    directions: int = 8
    phases: int = 4
    push_duration: float = 0.1
    resolution: float = 1.0
    survive: float = 3.0
    steady_cycles: int = 2
    start_impulse: float = 16.0
    max_impulse: float = 256.0

    def validate(self, config: WalkingConfig) -> PushCampaign:
        """Raise :class:`~humanoid_srf.params.ConfigError` naming the first bad field (``pushes.*``)."""
        from humanoid_srf.walking.settings import WalkSettings

        for name in ("directions", "phases"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ConfigError(f"pushes.{name}", f"must be an integer >= 1, got {getattr(self, name)!r}")
        if not (isinstance(self.steady_cycles, int) and self.steady_cycles >= 1):
            raise ConfigError("pushes.steady_cycles", f"must be an integer >= 1, got {self.steady_cycles!r}")
        for name in ("push_duration", "resolution", "survive", "start_impulse", "max_impulse"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ConfigError(f"pushes.{name}", f"must be a finite number > 0, got {value!r}")
        if self.max_impulse < self.start_impulse:
            raise ConfigError("pushes.max_impulse", f"must be >= start_impulse = {self.start_impulse}")
        settings = WalkSettings(speed=self.speed).validate(config)
        ticks = self.push_duration * settings.ik_rate
        if abs(ticks - round(ticks)) > 1e-6:
            raise ConfigError(
                "pushes.push_duration",
                f"must be a multiple of the control period {1 / settings.ik_rate:g} s, "
                f"got {self.push_duration}",
            )
        return self

    def window_start(self, config: WalkingConfig) -> float:
        """Walking time [s] of the switch onto the right foot that starts the measured cycle."""
        return self.steady_cycles * 2 * config.mpc.step_duration

    def grid(self, config: WalkingConfig) -> tuple[tuple[float, ...], tuple[PushPhase, ...]]:
        """The directions [deg] and the phases of the campaign."""
        from humanoid_srf.params import check_walkable
        from humanoid_srf.walking.settings import WalkSettings

        double_support = WalkSettings().double_support_time(check_walkable(config).walk)
        phases = phase_grid(self.phases, config.mpc.step_duration, double_support)
        return direction_grid(self.directions), phases

    def cases(self, config: WalkingConfig) -> list[PushCase]:
        """One case per (direction, phase), direction-major; ids ``"d1:45deg-p2"`` (grid indices)."""
        directions, phases = self.grid(config)
        start = self.window_start(config)
        return [
            PushCase(
                f"d{index}:{direction:g}deg-p{phase.index}",
                config,
                direction,
                phase,
                round(start + phase.offset_s, 9),
                self.push_duration,
                self.speed,
                self.survive,
                self.resolution,
                self.start_impulse,
                self.max_impulse,
            )
            for index, direction in enumerate(directions)
            for phase in phases
        ]


@dataclass(frozen=True)
class PushCampaignResult:
    """Every case of a campaign, direction-major, and what the campaign was."""

    campaign: PushCampaign
    robot: str
    parameter_hash: str
    window_start_s: float
    directions_deg: tuple[float, ...]
    phases: tuple[PushPhase, ...]
    results: tuple[PushResult, ...]
    baseline: Trial | None
    #: The number of local workers, or where the cases ran on Ray (``"Ray at auto"``).
    workers: int | str
    seconds: float
    #: Stopped by an interrupt: ``results`` holds the cases that finished before it, the others were
    #: not run (:meth:`not_run`).
    interrupted: bool = False

    @property
    def failures(self) -> tuple[PushResult, ...]:
        """Cases that could not be run (an error, not a fall)."""
        return tuple(r for r in self.results if r.error)

    @property
    def worst(self) -> PushResult | None:
        """The case with the smallest survived impulse (first in grid order on ties)."""
        measured = [(r.max_impulse_Ns, r) for r in self.results if r.max_impulse_Ns is not None]
        return min(measured, key=lambda pair: pair[0])[1] if measured else None

    @property
    def worst_impulse_Ns(self) -> float | None:
        worst = self.worst
        return None if worst is None else worst.max_impulse_Ns

    def cell(self, direction: float, phase: PushPhase) -> PushResult | None:
        """The case of ``direction`` and ``phase`` (None: not run, the campaign was interrupted)."""
        return next((r for r in self.results if r.direction_deg == direction and r.phase == phase), None)

    def not_run(self) -> list[tuple[float, PushPhase]]:
        """The (direction, phase) of the grid without a result (an interrupted campaign's)."""
        return [(d, p) for d in self.directions_deg for p in self.phases if self.cell(d, p) is None]

    def worst_per_direction(self) -> list[float | None]:
        """The worst-phase impulse of each direction (None when no phase of it was measured)."""
        out = []
        for direction in self.directions_deg:
            values = [r.max_impulse_Ns for r in self.results if r.direction_deg == direction]
            measured = [v for v in values if v is not None]
            out.append(min(measured) if measured else None)
        return out

    def to_json_dict(self) -> dict[str, Any]:
        worst = self.worst
        return {
            "worst_impulse_Ns": self.worst_impulse_Ns,
            "worst_case": None
            if worst is None
            else {k: v for k, v in worst.to_dict().items() if k != "trials"},
            "settings": asdict(self.campaign)
            | {
                "robot": self.robot,
                "parameter_hash": self.parameter_hash,
                "window_start_s": self.window_start_s,
                "workers": self.workers,
            },
            "baseline": None if self.baseline is None else asdict(self.baseline),
            "failures": len(self.failures),
            "seconds": self.seconds,
            "interrupted": self.interrupted,
            "not_run": [{"direction_deg": d, "phase_index": p.index} for d, p in self.not_run()],
            "cases": [r.to_dict() for r in self.results],
        }


def _failed(case: PushCase, failure: CaseFailure) -> PushResult:
    return PushResult(
        case.case_id, case.direction_deg, case.phase, case.push_time_s, None, None, "", 0, error=failure.error
    )


def run_campaign(
    config: WalkingConfig,
    campaign: PushCampaign,
    workers: Engine = 1,
    progress: Callable[[int, int, PushResult], None] | None = None,
    baseline: bool = True,
) -> PushCampaignResult:
    """Run every case of ``campaign`` (the caller certifies ``config`` first: the gate's job).

    ``progress(done, total, result)`` is called as each case finishes.  With ``baseline``, one walk
    without a push (as long as the longest case) is run first, in this process.  An interrupt while
    the cases run returns the cases finished so far, ``interrupted`` set (an interrupt during the
    baseline walk propagates: nothing was measured).

    Raises:
        ConfigError: a bad campaign field.
        CampaignError: the robot falls without a push.
    """
    campaign.validate(config)
    cases = campaign.cases(config)
    started = time.perf_counter()
    base = None
    if baseline:
        survived, reason = survives(cases[-1], 0.0)
        base = Trial(0.0, survived, reason)
        if not survived:
            raise CampaignError(f"the robot falls without any push ({reason}): nothing to measure")
    done, interrupted = _run_cases(cases, workers, progress)
    directions, phases = campaign.grid(config)
    return PushCampaignResult(
        campaign,
        config.robot.name,
        config.parameter_hash(),
        campaign.window_start(config),
        directions,
        phases,
        tuple(done[case.case_id] for case in cases if case.case_id in done),
        base,
        str(workers) if isinstance(workers, RayEngine) else workers,
        time.perf_counter() - started,
        interrupted,
    )


def _run_cases(
    cases: list[PushCase], workers: Engine, progress: Callable[[int, int, PushResult], None] | None
) -> tuple[dict[str, PushResult], bool]:
    """The result of each case by id, and whether an interrupt (``KeyboardInterrupt``: SIGINT, or
    SIGTERM as the command line raises it) stopped the run: then the cases that finished are kept and
    the running ones abandoned (the executor stops their workers at once)."""
    done: dict[str, PushResult] = {}
    try:
        for count, (case, outcome) in enumerate(run_cases(run_push_case, cases, workers), start=1):
            result = _failed(case, outcome) if isinstance(outcome, CaseFailure) else outcome
            done[case.case_id] = result
            if progress is not None:
                progress(count, len(cases), result)
    except KeyboardInterrupt:
        return done, True
    return done, False


# ------------------------------------------------------------------------------------------ outputs


def _impulse(value: float | None) -> str:
    return "-" if value is None else f"{value:.4g}"


def _cell(result: PushResult | None) -> str:
    if result is None:
        return "not run"
    if result.error:
        return "error"
    text = _impulse(result.max_impulse_Ns)
    return f">={text}" if result.fell_at_Ns is None else text


def table(result: PushCampaignResult) -> str:
    """Rows: directions; columns: phases (and the worst phase); cells: largest survived impulse [N s]."""
    c = result.campaign
    width = max(10, *(len(p.short) + 2 for p in result.phases))
    head = "".join(f"{p.short:>{width}}" for p in result.phases) + f"{'worst':>{width}}"
    offsets = "".join(f"{f'+{p.offset_s:.2f} s':>{width}}" for p in result.phases)
    lines = [
        f"largest impulse survived [N s] by {result.robot} walking {c.speed:g} m/s: {c.push_duration:g} s "
        f"pushes on the pelvis, then >= {c.survive:g} s of walking (resolution {c.resolution:g} N s; "
        f"cycle from t = {result.window_start_s:.2f} s)",
        f"{'direction [deg]':<16}{head}",
        f"{'':<16}{offsets}",
    ]
    for direction, impulse in zip(result.directions_deg, result.worst_per_direction(), strict=True):
        cells = "".join(f"{_cell(result.cell(direction, p)):>{width}}" for p in result.phases)
        lines.append(f"{direction_name(direction):<16}{cells}{_impulse(impulse):>{width}}")
    worst = result.worst
    if worst is not None:
        falls = (
            ""
            if worst.fell_at_Ns is None
            else f" (falls at {_impulse(worst.fell_at_Ns)} N s: {worst.fall_reason})"
        )
        where = f"pushed {direction_label(worst.direction_deg)}, {worst.phase.label}"
        lines.append(f"worst: {_impulse(worst.max_impulse_Ns)} N s, {where}{falls}")
    walks = sum(r.walks for r in result.results)
    lines.append(
        f"{len(result.results)} cases, {walks} walks, {result.seconds:.0f} s on "
        + (result.workers if isinstance(result.workers, str) else f"{result.workers} worker(s)")
    )
    for failed in result.failures:
        lines.append(f"case {failed.case_id} failed: {failed.error}")
    if result.interrupted:
        missing = len(result.not_run())
        lines.append(f"interrupted: {missing} case(s) not run, {len(result.results)} finished and kept")
    return "\n".join(lines)


CSV_FIELDS = (
    "case_id",
    "direction_deg",
    "phase",
    "support",
    "stage",
    "phase_offset_s",
    "push_time_s",
    "max_impulse_Ns",
    "fell_at_Ns",
    "fall_reason",
    "walks",
    "seconds",
    "error",
)


def write_csv(result: PushCampaignResult, path: str | Path) -> None:
    """One row per case (:data:`CSV_FIELDS`), written atomically."""
    with atomic_open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for r in result.results:
            row = asdict(r) | {
                "phase": r.phase.label,
                "support": r.phase.support,
                "stage": r.phase.stage,
                "phase_offset_s": r.phase.offset_s,
            }
            writer.writerow({key: row[key] for key in CSV_FIELDS})


def write_json(result: PushCampaignResult, path: str | Path) -> None:
    """:meth:`PushCampaignResult.to_json_dict`, written atomically."""
    atomic_write_text(path, json.dumps(result.to_json_dict(), indent=2))


def write_png(result: PushCampaignResult, path: str | Path) -> bool:
    """Polar plot of the worst-phase impulse per direction (and each phase, thin); False, writing
    nothing, when matplotlib is not installed (optional extra ``plot``)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.projections.polar import PolarAxes
    except ImportError:
        return False
    figure = Figure(figsize=(7.0, 6.0))
    FigureCanvasAgg(figure)
    axes = cast(PolarAxes, figure.add_subplot(projection="polar"))  # the stubs say Axes
    axes.set_theta_zero_location("N")  # forward up, left to the left (counter-clockwise)
    theta = [math.radians(d) for d in (*result.directions_deg, result.directions_deg[0])]

    def closed(values: list[float | None]) -> list[float]:
        filled = [math.nan if v is None else v for v in values]
        return [*filled, filled[0]]

    for phase in result.phases:
        cells = [result.cell(d, phase) for d in result.directions_deg]
        values = [None if cell is None else cell.max_impulse_Ns for cell in cells]
        axes.plot(theta, closed(values), lw=0.8, alpha=0.6, marker=".", label=phase.short)
    axes.plot(theta, closed(result.worst_per_direction()), "k-o", lw=2.0, label="worst phase")
    measured = [r.max_impulse_Ns for r in result.results if r.max_impulse_Ns is not None]
    axes.set_ylim(0.0, 1.15 * max(measured, default=1.0))
    axes.set_title(
        f"{result.robot} at {result.campaign.speed:g} m/s: largest impulse survived [N s]\n"
        f"{result.campaign.push_duration:g} s pushes on the pelvis, 0 deg = forward, 90 deg = left; "
        f"worst {_impulse(result.worst_impulse_Ns)} N s",
        fontsize=9,
    )
    axes.legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8)
    with atomic_open(path, "wb") as stream:
        figure.savefig(stream, format="png", dpi=120, bbox_inches="tight")
    return True


__all__ = [
    "STAGES",
    "SUPPORTS",
    "Bisection",
    "CampaignError",
    "PushCampaign",
    "PushCampaignResult",
    "PushCase",
    "PushPhase",
    "PushResult",
    "Trial",
    "bisect_impulse",
    "direction_grid",
    "direction_label",
    "direction_name",
    "phase_grid",
    "phase_stage",
    "run_campaign",
    "run_push_case",
    "survives",
    "table",
    "write_csv",
    "write_json",
    "write_png",
]
