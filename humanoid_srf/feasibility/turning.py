"""The certificate of turning: property (6) for every yaw increment of a finite set Theta.

The walk's yaw schedule (:mod:`humanoid_srf.yaw`) gives every predicted step an increment of Theta,
at most one level from the step before it, within the inward/outward limits of its side.  In the
support frame the cycle of a constant increment is time-invariant (the regions only turn), and a
change of command moves the increment of the step *entering* the horizon to a neighbouring level.
So the transitions a turning walk can meet are, at every phase of the walking cycle and of a stop,
the pairs ``(increments, entering)`` of :func:`~humanoid_srf.yaw.turning_cases`: each is certified
like a transition of the straight cycle (:func:`~humanoid_srf.feasibility.verify.certify_transition`,
the exact method, on the x-y coupled rows and successor map of
:func:`~humanoid_srf.constraints.build_transition`), and with the configuration's box D robust SRF
too.  The transitions that share their expensive set (:func:`sharing_key`: the set a new step enters,
whose X the containment proof needs, or the set the others leave) run as one job of the executor
with one :class:`~humanoid_srf.feasibility.library.SetLibrary`, the mirror image included, so each
set's work is done once.

Covered: every transition the schedule can produce with the configured Theta and limits, walking and
stopping (a stop keeps the increments of the steps already in the horizon).  Not covered: a yaw that
is not a level of Theta (the walk never plans one), the measured sole's yaw differing from the
planned one (the MPC plans in the planned foot's frame), and the full robot's deviation from the LIPM
(the nominal certificate's limit; see the robust certificate).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.executor import CaseFailure, Engine, run_cases
from humanoid_srf.feasibility.certificate import TransitionCertificate
from humanoid_srf.feasibility.library import SetLibrary
from humanoid_srf.feasibility.verify import TOL, certify_transition
from humanoid_srf.params import WalkingConfig, YawParameters
from humanoid_srf.schedule import Phase, Side, cycle_phases, inserts_step, next_phase, stopping_phases
from humanoid_srf.yaw import advance_increments, turning_cases

__all__ = [
    "TurningCase",
    "TurningCertificate",
    "certify_turning",
    "sharing_key",
    "turning_jobs",
    "turning_schedule",
]


@dataclass(frozen=True)
class TurningCase:
    """One transition of a turning walk: ``phase -> next`` (walking or stopping) with the predicted
    steps' yaw increments ``increments`` and the level ``entering`` of the step entering the horizon
    (None when none enters)."""

    phase: Phase
    walking: bool
    increments: tuple[float, ...]
    entering: float | None

    def label(self) -> str:
        start = self.phase.label() if self.walking else f"stop:{self.phase.label()}"
        turn = "/".join(f"{v:+.2f}" for v in self.increments)
        return start + f" [{turn}" + ("" if self.entering is None else f" -> {self.entering:+.2f}") + "]"


def turning_schedule(config: WalkingConfig, yaw: YawParameters, stopping: bool = True) -> list[TurningCase]:
    """Every transition a walk with the yaw schedule ``yaw`` can meet (module docstring), walking cycle
    first, then (``stopping``) every transition of a stop."""
    schedule = [(p, True) for p in cycle_phases(config.mpc)]
    if stopping:
        schedule += [(p, False) for p in stopping_phases(config.mpc)]
    return [
        TurningCase(phase, walking, tuple(increments), entering)
        for phase, walking in schedule
        for increments, entering in turning_cases(phase, config.mpc, yaw, walking)
    ]


@dataclass
class TurningCertificate:
    """Property (6) at every :class:`TurningCase` of ``levels`` (Theta); with ``disturbance``, robust
    SRF for that box too (the verdict holds only when both do)."""

    levels: tuple[float, ...]
    cases: list[TurningCase]
    certificates: list[TransitionCertificate]
    seconds: float = 0.0
    stopping: bool = True
    notes: list[str] = field(default_factory=list)
    disturbance: DisturbanceBox | None = None
    tol: float = TOL

    @property
    def holds(self) -> bool:
        return bool(self.certificates) and all(_holds(c) for c in self.certificates)

    @property
    def disturbance_radius(self) -> float | None:
        """The smallest certified radius over the transitions (None without a box)."""
        if self.disturbance is None:
            return None
        return min((c.robust.radius if c.robust is not None else 0.0) for c in self.certificates)

    def first_failure(self) -> tuple[TurningCase, TransitionCertificate] | None:
        for case, cert in zip(self.cases, self.certificates, strict=True):
            if not _holds(cert):
                return case, cert
        return None

    def names(self) -> list[str]:
        """A file name per transition (``--export``): its index and its label."""
        out = []
        for i, case in enumerate(self.cases):
            label = case.label().replace(" -> ", "_to_").replace("+", "p").replace("-", "m")
            label = label.translate(str.maketrans(":/ ", "___", "[]"))
            out.append(f"turning_{i:04d}_{label}.npz")
        return out

    def table(self) -> str:
        """Per increment level of the entering step (or the constant level): transitions, the proofs,
        the worst margin, time; then the verdict line."""
        rows: dict[str, list[TransitionCertificate]] = {}
        for case, cert in zip(self.cases, self.certificates, strict=True):
            key = (
                "constant"
                if len(set(case.increments)) == 1 and case.entering in (None, case.increments[0])
                else "change"
            )
            rows.setdefault(f"{key} {case.increments[-1]:+.2f}", []).append(cert)
        columns = ("transitions", 12), ("witness", 9), ("facets", 8), ("vertices", 10), ("worst margin", 14)
        header = (
            f"{'cases':<18}" + "".join(f"{name:>{width}}" for name, width in columns) + f"{'time [s]':>10}"
        )
        lines = [f"turning certificate, Theta = {list(self.levels)} rad per step", header, "-" * len(header)]
        for key in sorted(rows):
            certs = rows[key]
            count = {p: sum(p in c.proofs for c in certs) for p in ("witness", "facets", "vertices")}
            lines.append(
                f"{key:<18}{len(certs):>12}{count['witness']:>9}{count['facets']:>8}{count['vertices']:>10}"
                f"{max(c.worst_margin for c in certs):>14.3e}{sum(c.seconds for c in certs):>10.2f}"
            )
        lines.append("-" * len(header))
        lines.append(self._verdict_line())
        return "\n".join(lines)

    def _verdict_line(self) -> str:
        failure = self.first_failure()
        verdict = "HOLDS" if self.holds else "DOES NOT HOLD"
        tail = "" if failure is None else f" (first failure: {failure[0].label()}: {failure[1].verdict})"
        robust = ""
        if self.disturbance is not None:
            robust = (
                f"; robust for D ({self.disturbance.label()}), certified radius {self.disturbance_radius:.4g}"
            )
        return (
            f"strong recursive feasibility (6) while turning: {verdict}{tail}{robust}; "
            f"{len(self.cases)} transitions, {self.seconds:.1f} s, tol {self.tol:g} m"
        )

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "levels": list(self.levels),
            "holds": self.holds,
            "transitions": len(self.cases),
            "seconds": self.seconds,
            "disturbance": None if self.disturbance is None else self.disturbance.to_json_dict(),
            "disturbance_radius": self.disturbance_radius,
            "cases": [
                {"label": case.label(), **cert.to_json_dict()}
                for case, cert in zip(self.cases, self.certificates, strict=True)
            ],
        }


@dataclass(frozen=True)
class _TurningJob:
    """The cases that share their expensive set, as one case of the executor
    (:func:`~humanoid_srf.executor.run_cases`): one :class:`~humanoid_srf.feasibility.library.SetLibrary`
    serves them all (and the mirror image of each)."""

    config: WalkingConfig
    cases: tuple[tuple[int, TurningCase], ...]
    group: int
    disturbance: DisturbanceBox | None
    proof: str
    tol: float

    @property
    def case_id(self) -> str:
        return f"{self.group:05d}"


def _certify_job(job: _TurningJob) -> list[tuple[int, TransitionCertificate]]:
    library = SetLibrary()
    return [
        (
            index,
            certify_transition(
                job.config,
                case.phase,
                walking=case.walking,
                increments=case.increments,
                entering=case.entering,
                tol=job.tol,
                disturbance=job.disturbance,
                proof=job.proof,
                library=library,
            ),
        )
        for index, case in job.cases
    ]


def sharing_key(config: WalkingConfig, case: TurningCase) -> tuple:
    """The set whose work a case shares with others, right-support form (the left one is its mirror):
    a transition where a step enters is proven on X of the set it enters (shared by the transitions
    from every set that enters it), any other on the set it leaves."""
    mpc = config.mpc
    phase, increments = case.phase, case.increments
    if inserts_step(phase, mpc, case.walking):
        increments = advance_increments(increments, phase, mpc, case.walking, case.entering)
        phase = next_phase(phase, mpc, case.walking)
    sign = 1.0 if phase.support is Side.RIGHT else -1.0
    return (phase.sample, phase.steps, tuple(sign * v + 0.0 for v in increments))


def turning_jobs(
    config: WalkingConfig,
    cases: list[TurningCase],
    disturbance: DisturbanceBox | None,
    proof: str = "auto",
    tol: float = TOL,
) -> list[_TurningJob]:
    """The cases grouped by :func:`sharing_key`, in the order of their first case."""
    groups: dict[tuple, list[tuple[int, TurningCase]]] = {}
    for index, case in enumerate(cases):
        groups.setdefault(sharing_key(config, case), []).append((index, case))
    return [
        _TurningJob(config, tuple(members), group, disturbance, proof, tol)
        for group, members in enumerate(groups.values())
    ]


def certify_turning(
    config: WalkingConfig,
    yaw: YawParameters,
    stopping: bool = True,
    progress: Callable[[str], None] | None = None,
    workers: Engine = 1,
    disturbance: DisturbanceBox | None = None,
    proof: str = "auto",
    tol: float = TOL,
    tick: Callable[[], None] | None = None,
) -> TurningCertificate:
    """Certify every transition of :func:`turning_schedule` (module docstring), on ``workers`` local
    processes or a Ray cluster (the one executor; the verdict does not depend on it), the cases that
    share a set in one job (:func:`turning_jobs`); ``disturbance``: robust SRF for that box too;
    ``progress`` gets one line every 25 transitions and one per failure, ``tick`` a call per transition.

    Raises:
        HumanoidSRFError: a transition's computation crashed (a worker died, or a bug): no verdict.
    """
    start = time.perf_counter()
    cases = turning_schedule(config, yaw, stopping)
    jobs = turning_jobs(config, cases, disturbance, proof, tol)
    certificates: list[TransitionCertificate | None] = [None] * len(cases)
    done = 0
    for job, result in run_cases(_certify_job, jobs, workers):
        if isinstance(result, CaseFailure):
            raise HumanoidSRFError(f"turning transitions {job.cases[0][1].label()}... crashed: {result}")
        for index, cert in result:
            certificates[index] = cert
            done += 1
            if tick is not None:
                tick()
            if progress is not None and (done % 25 == 0 or not _holds(cert) or done == len(cases)):
                elapsed = time.perf_counter() - start
                eta = elapsed / done * (len(cases) - done)
                progress(
                    f"turning [{done}/{len(cases)}] {cases[index].label()}: {cert.verdict} ({cert.proof}), "
                    f"{elapsed:.1f} s, ETA {eta:.0f} s"
                )
    finished = [c for c in certificates if c is not None]
    return TurningCertificate(
        yaw.levels, cases, finished, time.perf_counter() - start, stopping, disturbance=disturbance, tol=tol
    )


def _holds(cert: TransitionCertificate) -> bool:
    return cert.holds and (cert.robust is None or cert.robust.holds)
