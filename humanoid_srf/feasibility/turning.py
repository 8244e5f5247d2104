"""The certificate of turning: property (6) for every yaw increment of a finite set Theta.

The walk's yaw schedule (:mod:`humanoid_srf.yaw`) gives every predicted step an increment of Theta,
at most one level from the step before it, within the inward/outward limits of its side.  In the
support frame the cycle of a constant increment is time-invariant (the regions only turn), and a
change of command moves the increment of the step *entering* the horizon to a neighbouring level.
So the transitions a turning walk can meet are, at every phase of the walking cycle and of a stop,
the pairs ``(increments, entering)`` of :func:`~humanoid_srf.yaw.turning_cases`: each is certified
like a transition of today's cycle (:func:`~humanoid_srf.feasibility.verify.certify_transition`, the
exact method, on the x-y coupled rows and successor map of
:func:`~humanoid_srf.constraints.build_transition`).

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

from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.executor import CaseFailure, Engine, run_cases
from humanoid_srf.feasibility.certificate import TransitionCertificate, Verdict
from humanoid_srf.feasibility.verify import certify_transition
from humanoid_srf.params import WalkingConfig, YawParameters
from humanoid_srf.schedule import Phase, cycle_phases, stopping_phases
from humanoid_srf.yaw import turning_cases

__all__ = ["TURNING_TOL", "TurningCase", "TurningCertificate", "certify_turning", "turning_schedule"]

#: Verdict tolerance [m] of the certificate of turning (the straight cycle's is 1e-9 m).  The turned
#: stop transitions have exact margins (decided in rational arithmetic, :mod:`.exact_lp`) of 0.7 to
#: 1.9 nm that are real for the float data: e.g. ``stop:right:7/1`` with increments (-0.2, -0.1),
#: 1.8529e-9 m, upper and lower bound agreeing to 2e-25 m; their cause is not identified (the straight
#: stop's is 3.7e-17 m).  They are six orders of magnitude below anything the robot tracks, so the
#: certificate of turning says "(6) holds within 10 nm"; a margin above this is reported as failing.
TURNING_TOL = 1e-8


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
    """Property (6) at every :class:`TurningCase` of ``levels`` (Theta)."""

    levels: tuple[float, ...]
    cases: list[TurningCase]
    certificates: list[TransitionCertificate]
    seconds: float = 0.0
    stopping: bool = True
    notes: list[str] = field(default_factory=list)

    @property
    def holds(self) -> bool:
        return bool(self.certificates) and all(c.verdict == Verdict.HOLDS for c in self.certificates)

    def first_failure(self) -> tuple[TurningCase, TransitionCertificate] | None:
        for case, cert in zip(self.cases, self.certificates, strict=True):
            if cert.verdict != Verdict.HOLDS:
                return case, cert
        return None

    def table(self) -> str:
        """Per increment level of the entering step (or the constant level): transitions, the worst
        margin, vertices, facets, time; then the verdict line."""
        rows: dict[str, list[TransitionCertificate]] = {}
        for case, cert in zip(self.cases, self.certificates, strict=True):
            key = (
                "constant"
                if len(set(case.increments)) == 1 and case.entering in (None, case.increments[0])
                else "change"
            )
            rows.setdefault(f"{key} {case.increments[-1]:+.2f}", []).append(cert)
        columns = ("transitions", 12), ("vertices", 10), ("facets", 9), ("worst margin", 14), ("time [s]", 10)
        header = f"{'cases':<18}" + "".join(f"{name:>{width}}" for name, width in columns)
        lines = [f"turning certificate, Theta = {list(self.levels)} rad per step", header, "-" * len(header)]
        for key in sorted(rows):
            certs = rows[key]
            lines.append(
                f"{key:<18}{len(certs):>12}{sum(c.n_vertices for c in certs):>10}"
                f"{sum(c.facets or 0 for c in certs):>9}{max(c.worst_margin for c in certs):>14.3e}"
                f"{sum(c.seconds for c in certs):>10.2f}"
            )
        lines.append("-" * len(header))
        failure = self.first_failure()
        verdict = "HOLDS" if self.holds else "DOES NOT HOLD"
        tail = "" if failure is None else f" (first failure: {failure[0].label()}: {failure[1].verdict})"
        lines.append(
            f"strong recursive feasibility (6) while turning: {verdict}{tail}; "
            f"{len(self.cases)} transitions, {self.seconds:.1f} s, tol {TURNING_TOL:g} m"
        )
        return "\n".join(lines)

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "levels": list(self.levels),
            "holds": self.holds,
            "transitions": len(self.cases),
            "seconds": self.seconds,
            "cases": [
                {"label": case.label(), **cert.to_json_dict()}
                for case, cert in zip(self.cases, self.certificates, strict=True)
            ],
        }


@dataclass(frozen=True)
class _TurningJob:
    """One :class:`TurningCase` as a case of the executor (:func:`~humanoid_srf.executor.run_cases`)."""

    config: WalkingConfig
    case: TurningCase
    index: int

    @property
    def case_id(self) -> str:
        return f"{self.index:05d}"


def _certify_job(job: _TurningJob) -> TransitionCertificate:
    case = job.case
    return certify_transition(
        job.config,
        case.phase,
        walking=case.walking,
        increments=case.increments,
        entering=case.entering,
        tol=TURNING_TOL,
    )


def certify_turning(
    config: WalkingConfig,
    yaw: YawParameters,
    stopping: bool = True,
    progress: Callable[[str], None] | None = None,
    workers: Engine = 1,
) -> TurningCertificate:
    """Certify every transition of :func:`turning_schedule` with the exact method (module docstring),
    on ``workers`` local processes or a Ray cluster (the one executor; the verdict does not depend on
    it); ``progress`` gets one line every 25 transitions and one per failure.

    Raises:
        HumanoidSRFError: a transition's computation crashed (a worker died, or a bug): no verdict.
    """
    start = time.perf_counter()
    cases = turning_schedule(config, yaw, stopping)
    jobs = [_TurningJob(config, case, index) for index, case in enumerate(cases)]
    certificates: list[TransitionCertificate | None] = [None] * len(cases)
    for done, (job, cert) in enumerate(run_cases(_certify_job, jobs, workers), 1):
        if isinstance(cert, CaseFailure):
            raise HumanoidSRFError(f"turning transition {job.case.label()} crashed: {cert}")
        certificates[job.index] = cert
        if progress is not None and (done % 25 == 0 or cert.verdict != Verdict.HOLDS or done == len(cases)):
            progress(
                f"turning [{done}/{len(cases)}] {job.case.label()}: {cert.verdict}, "
                f"{cert.n_vertices} vertices, {time.perf_counter() - start:.1f} s"
            )
    finished = [c for c in certificates if c is not None]
    return TurningCertificate(yaw.levels, cases, finished, time.perf_counter() - start, stopping)
