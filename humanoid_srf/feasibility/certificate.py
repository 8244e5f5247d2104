"""Results of the verifier: per-transition certificates, JSON, ``.npz`` export and a readable table.

A :class:`TransitionCertificate` says whether property (6) of Definition 1 holds at one transition
``t -> t+1`` of the walking cycle, with the vertex set of W_kappa (4) it was checked on, the margin
(see :mod:`humanoid_srf.feasibility.margin`) at each vertex and, when it fails, a
:class:`Counterexample`.  A :class:`Certificate` gathers all transitions of the cycle.
"""

from __future__ import annotations

import importlib.metadata
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from humanoid_srf.constraints import Transition
from humanoid_srf.feasibility.robust import DisturbanceBox, RobustTransition
from humanoid_srf.params import WalkingConfig
from humanoid_srf.schedule import Phase
from humanoid_srf.version import __version__


class Verdict:
    """Verdict labels of a transition."""

    HOLDS = "holds"  # (6) holds at every vertex (exact: proven; random: on the vertices found)
    FAILS = "fails"  # a point of W_kappa whose successor is outside X_{t+1} (a counterexample)
    UNBOUNDED = "unbounded"  # W_kappa has no finite vertex set: (6) cannot be checked on vertices
    EMPTY = "empty"  # W_t is empty: the MPC is infeasible at this phase
    REFUSED = "refused"  # the exact enumeration exceeded its budget; no violation among points found
    ERROR = "error"  # an LP failed


@dataclass
class Counterexample:
    """``(x, kappa)`` in W_kappa(t) (a vertex) whose successor is not in X_{t+1}.

    Attributes:
        x, kappa: the point (kappa in the order of ``Transition.kappa_idx``).
        U: a witness, ``E x + F U <= d`` and ``U[kappa_idx] = kappa``.
        x_next: the successor ``M (x, kappa) + c``.
        margin: the smallest uniform relaxation of the rows of t+1 that admits some U' (> 0).
        U_next: a U' attaining ``margin``.
        group_violations: largest violation of each constraint group by ``(x_next, U_next)``.
        witness_violation: largest residual of ``E x + F U - d`` (<= ~1e-9).
    """

    x: np.ndarray
    kappa: np.ndarray
    U: np.ndarray
    x_next: np.ndarray
    margin: float
    U_next: np.ndarray
    group_violations: dict[str, float]
    witness_violation: float

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "x": self.x.tolist(),
            "kappa": self.kappa.tolist(),
            "U": self.U.tolist(),
            "x_next": self.x_next.tolist(),
            "margin": self.margin,
            "U_next": self.U_next.tolist(),
            "group_violations": self.group_violations,
            "witness_violation": self.witness_violation,
        }


@dataclass
class RobustCounterexample(Counterexample):
    """A vertex ``(x, kappa)`` of W_kappa and a corner ``w`` of the disturbance box D whose disturbed
    successor ``x_next = M (x, kappa) + c + w`` is not in X_{t+1} (robust SRF fails, see
    :mod:`~humanoid_srf.feasibility.robust`); ``margin`` is re-solved on the full rows of t+1."""

    w: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def to_json_dict(self) -> dict[str, Any]:
        return {**super().to_json_dict(), "w": self.w.tolist()}


@dataclass
class BlockResult:
    """One independent block (axis) of a transition: its own W_kappa, vertices, facets and margins."""

    name: str
    status: str
    dim: int
    vertices: np.ndarray
    witnesses: np.ndarray
    margins: np.ndarray
    facet_normals: np.ndarray
    facet_offsets: np.ndarray
    facet_lp_max: np.ndarray
    hull_Q: np.ndarray
    hull_r: np.ndarray
    v_positions: np.ndarray
    lps: int
    reason: str = ""
    hull_lp: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    """``(min, max)`` of ``hull_Q[i] @ v`` over W by the affine-hull LPs."""
    outer_vertices: int = 0
    """Vertices of the LP-proven outer polytope (:mod:`~humanoid_srf.feasibility.coupled`)."""
    outer_margin: float = float("nan")
    """Worst margin over those vertices: the certified upper bound of the margin over W_kappa."""

    @property
    def n_facets(self) -> int:
        return len(self.facet_offsets)


@dataclass
class TransitionCertificate:
    """Property (6) at the transition from ``phase`` (see the module docstring).

    ``vertices`` has rows ``concat(x, kappa)``; ``margins[i]`` is the margin at ``vertices[i]``.
    ``complete`` is True when the vertex set is proven complete (exact method); the random method only
    samples it.  ``curve`` (random method) lists ``(lps, unique vertices)`` pairs.
    """

    phase: Phase
    kind: str
    new_step: bool
    method: str
    verdict: str
    reason: str
    dim: int | None
    vertices: np.ndarray
    margins: np.ndarray
    facets: int | None
    lps: int
    seconds: float
    complete: bool
    tol: float
    transition: Transition
    blocks: list[BlockResult] = field(default_factory=list)
    counterexample: Counterexample | None = None
    curve: list[tuple[int, int]] = field(default_factory=list)
    walking: bool = True
    """False for a transition of a stop (no new step enters the horizon)."""
    robust: RobustTransition | None = None
    """Robust SRF for a disturbance box (``certify(..., disturbance=D)``), else ``None``."""
    proofs: tuple[str, ...] = ()
    """The proof that decided each block (:data:`~humanoid_srf.feasibility.proofs.PROOFS`: ``witness``,
    ``facets``, ``vertices``; ``random`` for the paper's method)."""
    margin_bound: float | None = None
    """With a witness or containment proof: an upper bound of the margin over W_kappa when (6) holds,
    the margin at the counterexample when it fails (the vertex proof's margins are per vertex)."""
    outcomes: list[Any] = field(default_factory=list)
    """Each block's :class:`~humanoid_srf.feasibility.proofs.BlockOutcome` (the proofs' data)."""
    candidate: Any = None
    """The shifted plan of the witness proof (:class:`~humanoid_srf.feasibility.witness.Candidate`),
    when one was built."""

    @property
    def holds(self) -> bool:
        return self.verdict == Verdict.HOLDS

    @property
    def proof(self) -> str:
        """The proofs of the blocks, joined (``witness``, ``facets``, ``vertices``, ``facets+vertices``)."""
        return "+".join(dict.fromkeys(self.proofs)) or self.method

    @property
    def label(self) -> str:
        """The phase label, with ``stop:`` in front for a transition of a stop."""
        return self.phase.label() if self.walking else f"stop:{self.phase.label()}"

    @property
    def worst_margin(self) -> float:
        """The largest margin over the vertices (vertex proof), else :attr:`margin_bound`."""
        if self.margin_bound is not None:
            return self.margin_bound
        return float(np.max(self.margins)) if len(self.margins) else float("nan")

    @property
    def margin_kind(self) -> str:
        """What :attr:`worst_margin` is: ``upper bound`` (a proof), ``counterexample`` (its margin, a
        lower bound of the worst) or ``vertices`` (the largest over the vertices found)."""
        if self.margin_bound is None:
            return "vertices"
        return "counterexample" if self.counterexample is not None else "upper bound"

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    def to_json_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "phase": self.phase.sample,
            "support": self.phase.support.value,
            "steps": self.phase.steps,
            "label": self.label,
            "mode": "walking" if self.walking else "stopping",
            "kind": self.kind,
            "new_step": self.new_step,
            "method": self.method,
            "proof": self.proof,
            "verdict": self.verdict,
            "holds": self.holds,
            "complete": self.complete,
            "reason": self.reason,
            "dim": self.dim,
            "vertices": self.n_vertices,
            "facets": self.facets,
            "lps": self.lps,
            "worst_margin": _json_float(self.worst_margin),
            "margin_kind": self.margin_kind,
            "seconds": self.seconds,
            "blocks": [
                {
                    "name": b.name,
                    "status": b.status,
                    "dim": b.dim,
                    "vertices": len(b.vertices),
                    "facets": b.n_facets,
                    "lps": b.lps,
                    "worst_margin": _json_float(float(np.max(b.margins)) if len(b.margins) else float("nan")),
                    "outer_vertices": b.outer_vertices,
                    "certified_margin": _json_float(b.outer_margin),
                }
                for b in self.blocks
            ],
        }
        out["disturbance_radius"] = None if self.robust is None else _json_float(self.robust.radius)
        if self.robust is not None:
            out["robust"] = self.robust.to_json_dict()
        if self.curve:
            out["curve"] = [list(p) for p in self.curve]
        if self.counterexample is not None:
            out["counterexample"] = self.counterexample.to_json_dict()
        return out


@dataclass
class Certificate:
    """Property (6) at every transition of the walking cycle of ``config``."""

    config: WalkingConfig
    method: str
    tol: float
    seed: int | None
    transitions: list[TransitionCertificate]
    seconds: float
    disturbance: DisturbanceBox | None = None

    @property
    def holds(self) -> bool:
        """True iff every transition holds (for the random method: no violation was found)."""
        return all(t.holds for t in self.transitions)

    @property
    def robust_holds(self) -> bool | None:
        """True iff robust SRF holds at every transition for :attr:`disturbance` (``None`` without one)."""
        if self.disturbance is None:
            return None
        return all(t.robust is not None and t.robust.holds for t in self.transitions)

    @property
    def disturbance_radius(self) -> float | None:
        """Smallest certified disturbance radius over the transitions (``None`` without a box)."""
        if self.disturbance is None:
            return None
        return min((t.robust.radius if t.robust is not None else 0.0) for t in self.transitions)

    @property
    def complete(self) -> bool:
        return all(t.complete for t in self.transitions)

    @property
    def lps(self) -> int:
        return sum(t.lps for t in self.transitions)

    def first_failure(self) -> TransitionCertificate | None:
        return next((t for t in self.transitions if not t.holds), None)

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "parameters": self.config.to_dict(),
            "parameter_hash": self.config.parameter_hash(),
            "certificate_hash": self.config.certificate_hash(),
            "versions": package_versions(),
            "method": self.method,
            "tol": self.tol,
            "seed": self.seed,
            "holds": self.holds,
            "complete": self.complete,
            "lps": self.lps,
            "seconds": self.seconds,
            "disturbance": None if self.disturbance is None else self.disturbance.to_json_dict(),
            "robust_holds": self.robust_holds,
            "disturbance_radius": None
            if self.disturbance_radius is None
            else _json_float(self.disturbance_radius),
            "transitions": [t.to_json_dict() for t in self.transitions],
        }


def _json_float(value: float) -> float | str | None:
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def package_versions() -> dict[str, str]:
    """Versions of the packages the result depends on."""
    out = {}
    for name in ("numpy", "scipy", "highspy", "humanoid_srf"):
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = __version__ if name == "humanoid_srf" else "unknown"
    return out


def _fmt_margin(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.3e}"


def summary_table(certificate: Certificate) -> str:
    """Human-readable table: one line per transition (dimension, vertices, facets, LPs, worst margin,
    verdict, time), and a last line with the overall verdict."""
    header = (
        f"{'transition':<18}{'kind':<10}{'proof':<16}{'dim':>5}{'vertices':>10}{'facets':>8}{'LPs':>9}"
        f"{'worst margin':>14}{'verdict':>18}{'time [s]':>10}"
    )
    mpc = certificate.config.mpc
    lines = [
        f"{certificate.config.robot.name}: N={mpc.horizon} m={mpc.steps} "
        f"t_s={mpc.step_duration} T={mpc.sampling_time} "
        f"method={certificate.method} tol={certificate.tol:g}",
        header,
        "-" * len(header),
    ]
    for t in certificate.transitions:
        verdict = t.verdict if t.complete or t.verdict != Verdict.HOLDS else "holds (sampled)"
        vertices = t.n_vertices if t.margin_bound is None else "-"
        lines.append(
            f"{t.label:<18}{t.kind:<10}{t.proof:<16}{t.dim if t.dim is not None else '-':>5}{vertices:>10}"
            f"{t.facets if t.facets is not None else '-':>8}{t.lps:>9}{_fmt_margin(t.worst_margin):>14}"
            f"{verdict:>18}{t.seconds:>10.3f}"
        )
    lines.append("-" * len(header))
    overall = "HOLDS" if certificate.holds else "DOES NOT HOLD"
    if certificate.holds and not certificate.complete:
        overall = "NO VIOLATION FOUND (sampled vertices, not a proof)"
    first = certificate.first_failure()
    tail = f" (first failure: {first.label} {first.kind}: {first.verdict}" if first else ""
    if first is not None:
        if first.verdict == Verdict.FAILS:
            tail += f", margin {_fmt_margin(first.worst_margin)})"
        else:
            tail += f": {first.reason})"
    # The robust part (with a disturbance box) reports its own LPs and time.
    robust_seconds = sum(t.robust.seconds for t in certificate.transitions if t.robust is not None)
    lines.append(
        f"strong recursive feasibility (6): {overall}{tail}; "
        f"{certificate.lps} LPs, {certificate.seconds - robust_seconds:.3f} s"
    )
    for t in certificate.transitions:
        if t.reason and not t.holds:
            lines.append(f"  {t.label}: {t.reason}")
    if certificate.disturbance is not None:
        lines.extend(robust_table(certificate))
    return "\n".join(lines)


def _fmt_radius(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:.4g}"


def robust_table(certificate: Certificate) -> list[str]:
    """Lines of the robust part of :func:`summary_table`: per transition the robust worst margin over
    (vertex, corner of D) pairs, the certified disturbance radius (largest r with robust SRF for r D)
    and the robust verdict; a last line with the overall robust verdict and the first counterexample."""
    box = certificate.disturbance
    assert box is not None
    header = f"{'transition':<18}{'robust margin':>15}{'radius':>12}{'verdict':>10}{'LPs':>9}{'time [s]':>10}"
    lines = ["", f"robust SRF for the disturbance box D ({box.label()}):", header, "-" * len(header)]
    for t in certificate.transitions:
        rob = t.robust
        if rob is None:
            continue
        # 0 is in D: robust SRF fails wherever (6) fails; it is undecided where (6) is.
        failed = rob.counterexample is not None or t.verdict == Verdict.FAILS
        verdict = "holds" if rob.holds else "fails" if failed else "undecided"
        lines.append(
            f"{t.label:<18}{_fmt_margin(rob.worst_margin):>15}{_fmt_radius(rob.radius):>12}{verdict:>10}"
            f"{rob.lps:>9}{rob.seconds:>10.3f}"
        )
    lines.append("-" * len(header))
    overall = "HOLDS" if certificate.robust_holds else "DOES NOT HOLD"
    if certificate.robust_holds and not certificate.complete:
        overall = "NO VIOLATION FOUND (sampled vertices, not a proof)"
    radius = certificate.disturbance_radius
    lps = sum(t.robust.lps for t in certificate.transitions if t.robust is not None)
    seconds = sum(t.robust.seconds for t in certificate.transitions if t.robust is not None)
    lines.append(
        f"robust strong recursive feasibility for D: {overall}; certified radius "
        f"{_fmt_radius(radius or 0.0)}; {lps} LPs, {seconds:.3f} s"
    )
    first = next((t for t in certificate.transitions if t.robust is not None and not t.robust.holds), None)
    if first is not None and first.robust is not None:
        ce = first.robust.counterexample
        detail = (
            first.robust.reason
            if ce is None
            else (
                f"{first.robust.reason}; vertex (x, kappa) = {np.round(np.r_[ce.x, ce.kappa], 6).tolist()}, "
                f"corner w = {np.round(ce.w, 6).tolist()}"
            )
        )
        lines.append(f"  first robust failure {first.label}: {detail}")
    return lines
