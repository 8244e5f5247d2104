"""Parameter sweeps of the certificate: which (N, m, t_s, T) satisfy property (6) at every transition.

:func:`sweep` certifies every combination through :func:`humanoid_srf.executor.run_cases` (one
:class:`SweepCase` each, in a process pool with ``workers > 1``, each process with its own HiGHS
instances); a combination that :meth:`~humanoid_srf.params.WalkingConfig.replace_mpc`
rejects is reported as ``"invalid"`` with the :class:`~humanoid_srf.params.ConfigError` reason.
"""

from __future__ import annotations

import csv
import dataclasses
import itertools
import json
import math
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_srf.atomic_io import atomic_open, atomic_write_text
from humanoid_srf.executor import CaseFailure, Engine, run_cases
from humanoid_srf.feasibility.certificate import Verdict
from humanoid_srf.feasibility.verify import TOL, certify
from humanoid_srf.params import ConfigError, WalkingConfig

#: The default number of workers: one per core (None when unknown).
_CORES = os.cpu_count()


@dataclass(frozen=True)
class SweepRow:
    """One combination: ``status`` is ``"holds"``, ``"fails"``, ``"invalid"`` or another verdict
    (``"unbounded"``, ``"empty"``, ``"refused"``, ``"error"``) of the first transition that does not hold.

    ``first_failure`` is the label of the first transition of the cycle that does not hold
    (``support:sample/steps``), ``first_kind`` its kind and ``first_margin`` its worst margin [m];
    ``failing`` counts the transitions that do not hold; ``worst_margin`` is the largest over the cycle.
    """

    horizon: int
    steps: int
    step_duration: float
    sampling_time: float
    status: str
    reason: str = ""
    transitions: int = 0
    failing: int = 0
    first_failure: str = ""
    first_kind: str = ""
    first_margin: float = math.nan
    worst_margin: float = math.nan
    lps: int = 0
    seconds: float = 0.0
    parameter_hash: str = ""


@dataclass(frozen=True)
class SweepCase:
    """One combination to certify, as the executor runs it: ``case_id`` is its position in the grid
    and its parameters (``"003:N=12,m=2,t_s=0.8,T=0.1"``), unique even when a value is repeated."""

    case_id: str
    base: WalkingConfig
    horizon: int
    steps: int
    step_duration: float
    sampling_time: float
    method: str
    lps: int
    seed: int
    tol: float

    def key(self) -> dict[str, Any]:
        """The MPC fields this combination sets (and the first fields of its :class:`SweepRow`)."""
        return dict(
            horizon=self.horizon,
            steps=self.steps,
            step_duration=self.step_duration,
            sampling_time=self.sampling_time,
        )


def _one(case: SweepCase) -> SweepRow:
    key = case.key()
    try:
        config = case.base.replace_mpc(**key)
    except ConfigError as exc:
        return SweepRow(**key, status="invalid", reason=str(exc))
    try:
        cert = certify(config, method=case.method, lps=case.lps, seed=case.seed, tol=case.tol)
    except Exception as exc:  # pragma: no cover - reported, not raised, so that a sweep finishes
        return SweepRow(**key, status=Verdict.ERROR, reason=f"{type(exc).__name__}: {exc}")
    bad = [t for t in cert.transitions if not t.holds]
    first = bad[0] if bad else None
    margins = [t.worst_margin for t in cert.transitions if not math.isnan(t.worst_margin)]
    return SweepRow(
        **key,
        status=Verdict.HOLDS if first is None else first.verdict,
        reason="" if first is None else first.reason,
        transitions=len(cert.transitions),
        failing=len(bad),
        first_failure="" if first is None else first.label,
        first_kind="" if first is None else first.kind,
        first_margin=math.nan if first is None else first.worst_margin,
        worst_margin=max(margins) if margins else math.nan,
        lps=cert.lps,
        seconds=cert.seconds,
        parameter_hash=config.parameter_hash(),
    )


def sweep(
    base_config: WalkingConfig,
    horizons: Iterable[int],
    steps: Iterable[int],
    step_durations: Iterable[float],
    samplings: Iterable[float],
    workers: Engine | None = _CORES,
    method: str = "exact",
    lps: int = 10_000,
    seed: int = 0,
    tol: float = TOL,
    progress: Callable[[SweepRow], None] | None = None,
) -> list[SweepRow]:
    """Certify every combination of the MPC parameters (robot geometry from ``base_config``).

    Rows come back in the order of ``itertools.product(horizons, steps, step_durations, samplings)``;
    ``progress`` sees each row as it finishes.  ``workers=1`` runs in-process (no pool); ``None``
    means one worker per core; a :class:`~humanoid_srf.executor.RayEngine` runs on its cluster.
    """
    cases = [
        SweepCase(
            f"{i:03d}:N={n},m={m},t_s={ts:g},T={t:g}",
            base_config,
            int(n),
            int(m),
            float(ts),
            float(t),
            method,
            lps,
            seed,
            tol,
        )
        for i, (n, m, ts, t) in enumerate(itertools.product(horizons, steps, step_durations, samplings))
    ]
    rows: dict[str, SweepRow] = {}
    for case, row in run_cases(_one, cases, workers=workers or os.cpu_count() or 1):
        if isinstance(row, CaseFailure):  # a worker that died: reported, so that the sweep finishes
            row = SweepRow(**case.key(), status=Verdict.ERROR, reason=row.error)
        rows[case.case_id] = row
        if progress is not None:
            progress(row)
    return [rows[case.case_id] for case in cases]


FIELDS = tuple(f.name for f in dataclasses.fields(SweepRow))


def write_csv(rows: list[SweepRow], path: str | Path) -> None:
    with atomic_open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow(dataclasses.asdict(row))


def rows_to_json(rows: list[SweepRow]) -> list[dict[str, Any]]:
    out = []
    for row in rows:
        d = dataclasses.asdict(row)
        for k, v in d.items():
            if isinstance(v, float) and math.isnan(v):
                d[k] = None
        out.append(d)
    return out


def write_json(rows: list[SweepRow], path: str | Path) -> None:
    atomic_write_text(path, json.dumps(rows_to_json(rows), indent=2))


def sweep_table(rows: list[SweepRow]) -> str:
    """Readable table: one line per combination, with the first failing transition and its margin."""
    header = (
        f"{'N':>4}{'m':>3}{'t_s':>6}{'T':>6}  {'status':<10}{'failing':>8}  {'first failure':<26}"
        f"{'margin [m]':>12}{'worst [m]':>12}{'time [s]':>9}"
    )
    lines = [header, "-" * len(header)]
    for r in rows:
        if r.status == "invalid":
            lines.append(
                f"{r.horizon:>4}{r.steps:>3}{r.step_duration:>6g}{r.sampling_time:>6g}  invalid   {r.reason}"
            )
            continue
        first = f"{r.first_failure} ({r.first_kind})" if r.first_failure else "-"
        fm = "-" if math.isnan(r.first_margin) else f"{r.first_margin:.3e}"
        wm = "-" if math.isnan(r.worst_margin) else f"{r.worst_margin:.3e}"
        lines.append(
            f"{r.horizon:>4}{r.steps:>3}{r.step_duration:>6g}{r.sampling_time:>6g}  {r.status:<10}"
            f"{f'{r.failing}/{r.transitions}':>8}  {first:<26}{fm:>12}{wm:>12}{r.seconds:>9.2f}"
        )
    held = sum(r.status == Verdict.HOLDS for r in rows)
    invalid = sum(r.status == "invalid" for r in rows)
    lines.append(f"{held} of {len(rows) - invalid} valid combinations hold ({invalid} invalid)")
    return "\n".join(lines)
