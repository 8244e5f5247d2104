"""Metrics of a walk: what is accumulated tick by tick, and the summary (:class:`WalkSummary`) it gives."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import MISSING, asdict, dataclass, field, fields
from typing import Any

import numpy as np

from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.lipm import capture_point
from humanoid_srf.mpc import StateProjection
from humanoid_srf.walking.coverage import DisturbanceCoverage, disturbance_coverage
from humanoid_srf.walking.estimator import Measurement
from humanoid_srf.walking.geometry import outside_distances, polygon_distances
from humanoid_srf.walking.tracker import TrackingReference

#: A projection counts in ``projections`` when it moves the state by more than this [m, m/s] (numerical
#: zero: the projector's small regularisation of U moves states inside X by up to ~0.4 mm, see
#: tests/test_projector.py).
MOVED = 1e-9
#: A projection that moves the CoM by more than this [m] (or its velocity by 10x this [m/s]) counts as a
#: correction of the measured state in the summary.
PROJECTION_REPORT = 1e-3


@dataclass
class WalkSummary:
    """Outcome of a walk (the JSON of ``humanoid-srf walk --summary``).

    ``max_cop_margin_violation_m``: worst distance of the measured CoP (contact forces) outside the
    support polygon of the soles in contact; ``max_com_error_m``: worst horizontal distance between the
    measured CoM and the planned one; ``cop_tracking_*``: distance between the measured CoP and the plan's
    CoP (9) in single support, ``tracked_cop_*`` to the ZMP the stabilizer tracked (the plan's CoP plus
    the shift of the whole body's angular momentum, :mod:`~humanoid_srf.walking.momentum`: the CoP with
    which the CoM accelerates as planned); ``projected_states``: MPC samples whose measured state was
    moved into X by more than 1 mm (or 1 cm/s), ``max_projection_m`` the largest such move;
    ``certificate_holds``: the walk was gated by a certificate that holds
    (:func:`~humanoid_srf.walking.gate.certified_walk`) and covers every step walked (False for an ungated
    :func:`walk`, and once a step turned: see ``turning_certificate``); ``samples``, ``disturbance_max``,
    ``disturbance_p99``: the one-step errors ``w_t = x(t+1) - (A x(t) + B kappa(t))`` of the MPC samples
    while walking, per axis (``"x"``, ``"y"``) and coordinate (c [m], c' [m/s], c'' [m/s^2]), in the
    support frame the MPC plans in (``standing_*``: the stand-still after a stop, apart); ``projections``:
    every sample whose state the projector moved (by more than 1e-9; ``standing_projections`` those of the
    stand-still after a stop, a double support the certificate does not cover),
    ``max_projection_position_m`` / ``_velocity_mps`` its largest shifts; ``dcm_tracking_*``: distance
    between the measured capture point (14) and the reference one while walking; ``command_clipped``: the
    command was outside the command envelope and was saturated to it, ``applied_command`` the (vx, vy)
    [m/s] actually commanded (the last entry of a timeline); ``pushes``: the pushes applied (time, fx, fy,
    duration, impulse); ``interrupted``: the walk was stopped by an interrupt (SIGINT/SIGTERM) at
    ``duration_s``; ``disturbance_box``: the box D of the configuration (half-widths per axis, c, c', c'',
    and ``"switch"``, the same for its switch box when it has one), which its MPC is tightened and
    certified for; ``switch_samples`` / ``switch_disturbance_max``: the samples right after a foot switch
    (whose error holds the landing error) and the max of their ``|w|``; ``samples_outside_disturbance``:
    the walking samples whose one-step error left the box of their transition (some ``|w_i| > h_i``, the
    switch box after a foot switch: the certificate does not cover those steps; with D = 0 every sample
    with an error counts), ``outside_by_coordinate`` of them per coordinate (``x.c`` ... ``y.a``),
    ``outside_by_sample`` per sample of the step, ``disturbance_scale_needed`` the smallest scale of D
    that holds every error (None: none does) and ``worst_coordinate`` the coordinate that sets it
    (:mod:`~humanoid_srf.walking.coverage`); ``disturbance_max_by_sample``: the max of ``|w|`` per sample
    of the step (index 0: right after a switch), the errors being phase-locked (``docs/robust.md``, Sizing
    D); ``velocity_estimate_gap_max_mps``: the largest gap, per axis, between the measured CoM velocity
    and the velocity the MPC planned from while walking (0 unless the velocity observer filters it,
    ``WalkSettings.velocity_observer_gain``): the certificate covers the estimate, the robot is within
    this gap of it; ``com_offset_m``: the (x, y) offset of the robot's CoM from its model's that the
    CoM offset observer applied last (zeros without one, ``WalkSettings.com_offset_window``).

    Turning: ``heading_change_rad`` is the change of the heading (the circular mean of the measured
    sole yaws, unwrapped tick by tick) over the walk, ``mean_yaw_rate_radps`` that change over
    ``duration_s``; ``min_feet_distance_m`` the smallest distance between the two measured sole
    rectangles (0: they overlapped); ``yaw_increments_used`` the levels of Theta the yaw schedule gave
    the steps [rad per step], ``yaw_command_clipped`` whether a yaw-rate command was beyond the
    schedule's largest rate; ``turning_certificate``: ``""`` when every step was straight, otherwise
    says that the certificate of the walk covers the zero-yaw cycle only.
    """

    fell: bool
    fall_reason: str
    duration_s: float
    distance_m: float
    lateral_m: float
    steps: int
    mean_speed_mps: float
    max_cop_margin_violation_m: float
    max_com_error_m: float
    cop_tracking_median_m: float
    cop_tracking_p95_m: float
    realtime_factor: float
    certificate_holds: bool
    mpc_ms_median: float
    ik_ms_median: float
    projected_states: int
    max_projection_m: float
    final_com_speed_mps: float
    simulated_s: float
    dcm_tracking_median_m: float = 0.0
    dcm_tracking_p95_m: float = 0.0
    tracked_cop_median_m: float = 0.0
    tracked_cop_p95_m: float = 0.0
    samples: int = 0
    disturbance_max: dict[str, list[float]] = field(default_factory=dict)
    disturbance_p99: dict[str, list[float]] = field(default_factory=dict)
    standing_samples: int = 0
    standing_disturbance_max: dict[str, list[float]] = field(default_factory=dict)
    projections: int = 0
    standing_projections: int = 0
    max_projection_position_m: float = 0.0
    max_projection_velocity_mps: float = 0.0
    command_clipped: bool = False
    applied_command: list[float] = field(default_factory=lambda: [0.0, 0.0])
    pushes: list[dict[str, float]] = field(default_factory=list)
    interrupted: bool = False
    disturbance_box: dict[str, Any] = field(default_factory=dict)
    switch_samples: int = 0
    switch_disturbance_max: dict[str, list[float]] = field(default_factory=dict)
    samples_outside_disturbance: int = 0
    outside_by_coordinate: dict[str, int] = field(default_factory=dict)
    outside_by_sample: list[int] = field(default_factory=list)
    disturbance_scale_needed: float | None = 0.0
    worst_coordinate: str = ""
    disturbance_max_by_sample: list[dict[str, list[float]]] = field(default_factory=list)
    heading_change_rad: float = 0.0
    mean_yaw_rate_radps: float = 0.0
    min_feet_distance_m: float = 0.0
    yaw_increments_used: list[float] = field(default_factory=list)
    yaw_command_clipped: bool = False
    turning_certificate: str = ""
    velocity_estimate_gap_max_mps: float = 0.0
    com_offset_m: list[float] = field(default_factory=lambda: [0.0, 0.0])

    def to_dict(self) -> dict[str, object]:
        return asdict(self)

    def coverage(self) -> DisturbanceCoverage:
        """The coverage of the walk's one-step errors by D, from the summary's fields."""
        return DisturbanceCoverage(
            self.samples,
            self.samples_outside_disturbance,
            self.outside_by_coordinate,
            self.outside_by_sample,
            self.disturbance_scale_needed,
            self.worst_coordinate,
        )

    @classmethod
    def not_started(cls) -> WalkSummary:
        """The summary of a walk interrupted before its first tick (while the models load): the same
        fields, nothing walked, ``interrupted`` set."""
        zero: dict[str, Any] = {"bool": False, "str": "", "int": 0, "float": 0.0}
        required = [f for f in fields(cls) if f.default is MISSING and f.default_factory is MISSING]
        return cls(**{f.name: zero[str(f.type)] for f in required}, interrupted=True)


def _per_axis(errors: list[np.ndarray], statistic: Callable[..., np.ndarray]) -> dict[str, list[float]]:
    """``{"x": [c, c', c''], "y": [...]}`` of ``statistic(|w|, axis=0)`` over the samples (empty: {})."""
    if not errors:
        return {}
    values = statistic(np.array(errors), axis=0)
    return {"x": [float(v) for v in values[:3]], "y": [float(v) for v in values[3:]]}


def _box_lists(box: DisturbanceBox) -> dict[str, Any]:
    """``{"x": [c, c', c''], "y": [...]}`` of ``box`` (and ``"switch"`` in that form, when it has one;
    ``"by_sample"``, a list of that form per sample of the step, when it has boxes per sample)."""
    out: dict[str, Any] = {"x": list(box.x), "y": list(box.y)}
    if box.switch is not None:
        out["switch"] = _box_lists(box.switch)
    if box.by_sample is not None:
        out["by_sample"] = [_box_lists(sample_box) for sample_box in box.by_sample.boxes()]
    return out


def turning_covered(increments: set[float] | list[float], certified: tuple[float, ...] | None) -> bool:
    """Every turned increment the walk took lies in the certified Theta (True when none turned)."""
    turned = [v for v in increments if v != 0.0]
    return not turned or (certified is not None and all(v in certified for v in turned))


def _turning_certificate(increments: list[float], certified: tuple[float, ...] | None) -> str:
    """What the certificate says about the turning steps (see :class:`WalkSummary`): ``certified`` is
    Theta when the gate certified turning for it (:mod:`humanoid_srf.feasibility.turning`)."""
    turned = sorted(v for v in increments if v != 0.0)
    if not turned:
        return ""
    if certified is not None and turning_covered(turned, certified):
        return (
            f"certified: steps turned by the yaw increments {turned} rad per step, every transition of "
            f"Theta = {list(certified)} (walking and stopping) certified by the gate"
        )
    return (
        f"not covered: steps turned by the yaw increments {turned} rad per step; the gate certified the "
        "zero-yaw cycle only (`humanoid-srf verify --turning=LEVELS` certifies Theta once)"
    )


def _median(values: list[float]) -> float:
    return float(np.median(values)) if values else 0.0


def _p95(values: list[float]) -> float:
    return float(np.percentile(values, 95)) if values else 0.0


#: Ticks kept before :class:`TickStatistics` evaluates them (a bound on its memory, not on its results).
TICK_BATCH = 1000


def _norms(a: list[np.ndarray], b: list[np.ndarray]) -> list[float]:
    """``float(np.linalg.norm(a[i] - b[i]))`` of each pair of vectors, which is ``sqrt(d . d)`` (the same
    dot product per row, the same correctly rounded square root), for all pairs at once."""
    gaps = np.array(a) - np.array(b)
    return np.sqrt(np.vecdot(gaps, gaps)).tolist()


@dataclass
class TickStatistics:
    """What the metrics take from every control tick, kept and evaluated in batches: the worst distance
    of the measured CoP outside the support polygon, the smallest distance between the two sole
    rectangles, the CoM, CoP and DCM tracking errors.

    Each tick's vectors and polygons are kept and evaluated when a statistic is read or
    :data:`TICK_BATCH` ticks have accumulated: the batched functions (``outside_distances``,
    ``polygon_distances``, row-wise norms) give every tick's number to the bit as the one-tick ones do,
    the error lists keep the ticks' order, and a max or a min does not depend on the order, so every
    statistic is that of a tick-by-tick evaluation, at a small fraction of its cost (a numpy call per
    batch instead of a few dozen per tick)."""

    _max_cop: float = 0.0
    _min_feet: float = float("inf")
    _max_com_error: float = 0.0
    _cop_errors: list[float] = field(default_factory=list)
    _dcm_errors: list[float] = field(default_factory=list)
    _tracked_cop_errors: list[float] = field(default_factory=list)
    #: (CoP, support polygon) per tick, by the polygon's number of vertices (a batch needs one shape).
    _excursions: dict[int, list[tuple[np.ndarray, np.ndarray]]] = field(default_factory=dict)
    _feet: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    #: (measured, reference) pairs of each error: CoP (single support), CoM, DCM (while tracking).
    _gaps: dict[str, tuple[list[np.ndarray], list[np.ndarray]]] = field(
        default_factory=lambda: {"cop": ([], []), "tracked_cop": ([], []), "com": ([], []), "dcm": ([], [])}
    )
    _pending: int = 0

    def add_excursion(self, cop: np.ndarray, polygon: np.ndarray) -> None:
        """A tick's measured CoP (2,) and its support polygon (k, 2)."""
        self._excursions.setdefault(len(polygon), []).append((cop, polygon))

    def add_feet(self, soles: tuple[np.ndarray, np.ndarray]) -> None:
        """A tick's (left, right) sole rectangles (4, 2)."""
        self._feet.append(soles)
        self._pending += 1
        if self._pending >= TICK_BATCH:
            self._evaluate()

    def add_gap(self, kind: str, measured: np.ndarray, reference: np.ndarray) -> None:
        """A tick's measured and reference vectors (2,) of the error ``kind`` (``"cop"``,
        ``"tracked_cop"``, ``"com"``, ``"dcm"``)."""
        measured_list, reference_list = self._gaps[kind]
        measured_list.append(measured)
        reference_list.append(reference)

    def _evaluate(self) -> None:
        # The running extrema take the batch's values one by one with Python's max and min, as the
        # tick-by-tick updates did (a NaN tick is passed over, not spread over its batch).
        for pairs in self._excursions.values():
            points, polygons = np.array([c for c, _ in pairs]), np.array([p for _, p in pairs])
            self._max_cop = max(self._max_cop, *outside_distances(points, polygons).tolist())
        if self._feet:
            left, right = np.array([f[0] for f in self._feet]), np.array([f[1] for f in self._feet])
            self._min_feet = min(self._min_feet, *polygon_distances(left, right).tolist())
        for kind, (measured, reference) in self._gaps.items():
            if not measured:
                continue
            errors = _norms(measured, reference)
            if kind == "com":
                self._max_com_error = max(self._max_com_error, *errors)
            else:
                lists = {"cop": self._cop_errors, "tracked_cop": self._tracked_cop_errors}
                lists.get(kind, self._dcm_errors).extend(errors)
            measured.clear()
            reference.clear()
        self._excursions.clear()
        self._feet.clear()
        self._pending = 0

    @property
    def max_cop(self) -> float:
        """Worst distance [m] of a CoP outside its support polygon (0: never outside)."""
        self._evaluate()
        return self._max_cop

    @property
    def min_feet_distance(self) -> float:
        """Smallest distance [m] between the soles (inf before the first tick)."""
        self._evaluate()
        return self._min_feet

    @property
    def max_com_error(self) -> float:
        """Worst horizontal distance [m] between the measured and the reference CoM."""
        self._evaluate()
        return self._max_com_error

    @property
    def cop_errors(self) -> list[float]:
        """Distance [m] between the measured CoP and the plan's, each tracked single-support tick."""
        self._evaluate()
        return self._cop_errors

    @property
    def tracked_cop_errors(self) -> list[float]:
        """Distance [m] between the measured CoP and the ZMP the stabilizer tracked (the plan's CoP plus
        the angular-momentum shift), each tracked single-support tick."""
        self._evaluate()
        return self._tracked_cop_errors

    @property
    def dcm_errors(self) -> list[float]:
        """Distance [m] between the measured capture point and the reference one, each tracked tick."""
        self._evaluate()
        return self._dcm_errors


@dataclass
class WalkMetrics:
    """Statistics accumulated during a walk (those of every control tick in :class:`TickStatistics`)."""

    steps: int = 0
    projected: int = 0
    max_projection: float = 0.0
    mpc_ms: list[float] = field(default_factory=list)
    ik_ms: list[float] = field(default_factory=list)
    one_step_errors: list[np.ndarray] = field(default_factory=list)
    #: for each of ``one_step_errors``: was its transition a foot switch?
    error_at_switch: list[bool] = field(default_factory=list)
    #: for each of ``one_step_errors``: its sample in the step (0 right after a switch)
    error_phase_samples: list[int] = field(default_factory=list)
    standing_errors: list[np.ndarray] = field(default_factory=list)
    projections: int = 0
    standing_projections: int = 0
    max_projection_velocity: float = 0.0
    #: largest horizontal gap [m/s] between the measured CoM velocity and the one the MPC planned from
    max_velocity_estimate_gap: float = 0.0
    #: the configuration's disturbance box D (with its switch box, if any)
    disturbance: DisturbanceBox = field(default_factory=DisturbanceBox)
    heading: float | None = None
    heading_start: float = 0.0
    ticks: TickStatistics = field(default_factory=TickStatistics)

    @property
    def max_cop(self) -> float:
        """Worst distance [m] of the measured CoP outside the support polygon of the soles in contact."""
        return self.ticks.max_cop

    @property
    def min_feet_distance(self) -> float:
        """Smallest distance [m] between the measured sole rectangles (inf before the first tick)."""
        return self.ticks.min_feet_distance

    @property
    def max_com_error(self) -> float:
        """Worst horizontal distance [m] between the measured and the planned CoM."""
        return self.ticks.max_com_error

    @property
    def cop_errors(self) -> list[float]:
        """CoP tracking error [m] of each tracked single-support tick, in order."""
        return self.ticks.cop_errors

    @property
    def tracked_cop_errors(self) -> list[float]:
        """CoP error [m] against the ZMP the stabilizer tracked, each tracked single-support tick."""
        return self.ticks.tracked_cop_errors

    @property
    def dcm_errors(self) -> list[float]:
        """DCM tracking error [m] of each tracked tick, in order."""
        return self.ticks.dcm_errors

    def record_feet(self, measurement: Measurement) -> None:
        """The heading (circular mean of the sole yaws, unwrapped) and the distance between the soles."""
        yaws = (measurement.left_yaw, measurement.right_yaw)
        mean = float(np.arctan2(np.sin(yaws).sum(), np.cos(yaws).sum()))
        if self.heading is None:
            self.heading = self.heading_start = mean
        else:
            self.heading += float(np.angle(np.exp(1j * (mean - self.heading))))
        self.ticks.add_feet(measurement.sole_rectangles)

    def record_plan(self, projection: StateProjection, milliseconds: float, standing: bool = False) -> None:
        """One MPC sample: its projection of the measured state onto X and its compute time;
        ``standing``: the sample is in the stand-still after a stop (counted apart too)."""
        self.mpc_ms.append(milliseconds)
        if (
            projection.position_shift > PROJECTION_REPORT
            or projection.velocity_shift > 10 * PROJECTION_REPORT
        ):
            self.projected += 1
        self.max_projection = max(self.max_projection, projection.position_shift)
        self.max_projection_velocity = max(self.max_projection_velocity, projection.velocity_shift)
        if max(projection.position_shift, projection.velocity_shift) > MOVED:
            self.projections += 1
            self.standing_projections += int(standing)

    def record_velocity_estimate(self, gap: np.ndarray, standing: bool) -> None:
        """The measured CoM velocity minus the one the MPC's initial state holds (2,) [m/s], at an MPC
        sample (non-zero with ``WalkSettings.velocity_observer_gain`` below 1); walking only."""
        if not standing:
            self.max_velocity_estimate_gap = max(self.max_velocity_estimate_gap, float(np.abs(gap).max()))

    def record_one_step_error(
        self, error: np.ndarray | None, standing: bool, switch: bool = False, sample: int = 0
    ) -> None:
        """The one-step error ``w_t`` (6,) of an MPC sample (None before the second plan), ``switch``
        when the transition into the sample was a foot switch, ``sample`` its place in the step
        (:attr:`~humanoid_srf.schedule.Phase.sample`); the stand-still after a stop (a double support
        the certificate does not cover) apart."""
        if error is None:
            return
        if standing:
            self.standing_errors.append(np.abs(error))
        else:
            self.one_step_errors.append(np.abs(error))
            self.error_at_switch.append(switch)
            self.error_phase_samples.append(sample)

    def _max_by_sample(self) -> list[dict[str, list[float]]]:
        """``disturbance_max`` per sample of the step, 0 (right after a switch) to the last seen."""
        if not self.error_phase_samples:
            return []
        by_sample: list[list[np.ndarray]] = [[] for _ in range(max(self.error_phase_samples) + 1)]
        for w, sample in zip(self.one_step_errors, self.error_phase_samples, strict=True):
            by_sample[sample].append(w)
        return [_per_axis(errors, np.max) for errors in by_sample]

    def samples_outside_disturbance(self) -> int:
        """Walking samples whose one-step error left the box of their transition (some ``|w_i| > h_i``)."""
        return self.coverage().outside

    def coverage(self) -> DisturbanceCoverage:
        """The walking samples' one-step errors against D (:func:`~humanoid_srf.walking.coverage.
        disturbance_coverage`)."""
        return disturbance_coverage(
            self.one_step_errors, self.error_at_switch, self.error_phase_samples, self.disturbance
        )

    def record_tick(
        self,
        measurement: Measurement,
        polygon: np.ndarray,
        reference: TrackingReference,
        track: bool,
        omega: float,
        tracked_cop: np.ndarray | None = None,
    ) -> None:
        """One control tick: CoP excursion outside ``polygon``, CoM error against ``reference``, and
        (``track``: walking, not settling) the DCM tracking error and, in single support, the CoP
        tracking error against the plan's CoP and against ``tracked_cop``, the ZMP the stabilizer
        tracked (the plan's CoP plus the angular-momentum shift; the plan's CoP when None)."""
        ticks, cop = self.ticks, measurement.contacts.cop
        if cop is not None:
            ticks.add_excursion(cop, polygon)
            if track and measurement.contacts.left != measurement.contacts.right:  # one sole: the LIPM's CoP
                ticks.add_gap("cop", cop, reference.cop)
                ticks.add_gap("tracked_cop", cop, reference.cop if tracked_cop is None else tracked_cop)
        ticks.add_gap("com", measurement.com[:2], reference.com[:2])
        if track:
            dcm = capture_point(measurement.com[:2], measurement.com_velocity[:2], omega)
            # state_capture_point of the (6,) reference state, its axes picked by slices: the same numbers.
            ticks.add_gap("dcm", dcm, capture_point(reference.state[0::3], reference.state[1::3], omega))
        self.record_feet(measurement)

    def summary(
        self,
        *,
        fall_reason: str,
        duration: float,
        displacement: np.ndarray,
        final: Measurement,
        simulated: float,
        wall: float,
        certificate_holds: bool,
        turning: tuple[list[float], bool] = ([], False),
        turning_certified: tuple[float, ...] | None = None,
    ) -> WalkSummary:
        """The summary of a walk of ``duration`` [s] (``simulated`` with the weight shift, ``wall`` of
        compute) that moved the base by ``displacement`` (x, y) [m]; ``turning``: the yaw increments
        the steps took and whether the yaw command was clipped; ``turning_certified``: Theta when the
        gate certified turning for it."""
        distance, lateral = (float(v) for v in displacement)
        coverage = self.coverage()
        heading = 0.0 if self.heading is None else self.heading - self.heading_start
        increments, yaw_clipped = turning
        return WalkSummary(
            heading_change_rad=heading,
            mean_yaw_rate_radps=heading / duration if duration > 0 else 0.0,
            min_feet_distance_m=0.0 if self.heading is None else self.min_feet_distance,
            yaw_increments_used=[float(v) for v in increments],
            yaw_command_clipped=yaw_clipped,
            turning_certificate=_turning_certificate(increments, turning_certified),
            fell=bool(fall_reason),
            fall_reason=fall_reason,
            duration_s=duration,
            distance_m=distance,
            lateral_m=lateral,
            steps=self.steps,
            mean_speed_mps=distance / duration if duration > 0 else 0.0,
            max_cop_margin_violation_m=self.max_cop,
            max_com_error_m=self.max_com_error,
            cop_tracking_median_m=_median(self.cop_errors),
            cop_tracking_p95_m=_p95(self.cop_errors),
            tracked_cop_median_m=_median(self.tracked_cop_errors),
            tracked_cop_p95_m=_p95(self.tracked_cop_errors),
            realtime_factor=simulated / wall if wall > 0 else 0.0,
            certificate_holds=certificate_holds,
            mpc_ms_median=_median(self.mpc_ms),
            ik_ms_median=_median(self.ik_ms),
            projected_states=self.projected,
            max_projection_m=self.max_projection,
            final_com_speed_mps=float(np.linalg.norm(final.com_velocity[:2])),
            simulated_s=simulated,
            dcm_tracking_median_m=_median(self.dcm_errors),
            dcm_tracking_p95_m=_p95(self.dcm_errors),
            samples=len(self.one_step_errors),
            disturbance_max=_per_axis(self.one_step_errors, np.max),
            disturbance_p99=_per_axis(self.one_step_errors, lambda a, axis: np.percentile(a, 99, axis=axis)),
            standing_samples=len(self.standing_errors),
            standing_disturbance_max=_per_axis(self.standing_errors, np.max),
            projections=self.projections,
            standing_projections=self.standing_projections,
            max_projection_position_m=self.max_projection,
            max_projection_velocity_mps=self.max_projection_velocity,
            disturbance_box=_box_lists(self.disturbance),
            switch_samples=sum(self.error_at_switch),
            switch_disturbance_max=_per_axis(
                [w for w, kind in zip(self.one_step_errors, self.error_at_switch, strict=True) if kind],
                np.max,
            ),
            samples_outside_disturbance=coverage.outside,
            outside_by_coordinate=coverage.outside_by_coordinate,
            outside_by_sample=coverage.outside_by_sample,
            disturbance_scale_needed=coverage.scale_needed,
            worst_coordinate=coverage.worst_coordinate,
            disturbance_max_by_sample=self._max_by_sample(),
            velocity_estimate_gap_max_mps=self.max_velocity_estimate_gap,
        )
