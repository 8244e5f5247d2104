"""Closed-loop walking of a humanoid in MuJoCo, in one call: :func:`walk`.

The MPC plans every T from the *measured* CoM state, the whole-body IK runs at 100 Hz, MuJoCo at its own
time step.  The loop is made of small components (see :mod:`humanoid_srf.walking.controller` for the
per-tick data flow):

* :mod:`~humanoid_srf.walking.plant` -- the robot of the configuration's spec in MuJoCo (actuators,
  pushes);
* :mod:`~humanoid_srf.walking.estimator` -- the measurement of each tick;
* :mod:`~humanoid_srf.walking.planner_step` -- gait advance, foot switch, projection onto X, MPC;
* :mod:`~humanoid_srf.walking.tracker` -- IK targets from the plan (swing foot, lag, velocity integral,
  settling);
* :mod:`~humanoid_srf.walking.stabilizer` -- offsets of the IK targets from the measured contact
  wrenches (DCM feedback, wrench distribution, foot-CoP and CoM admittance);
* :mod:`~humanoid_srf.walking.supervisor` -- the command, the phases of the walk, fall detection;
* :mod:`~humanoid_srf.walking.metrics` -- the summary;
* :mod:`~humanoid_srf.walking.telemetry` -- the plain records (:mod:`humanoid_srf.records`) emitted
  through an optional sink; the loop knows nothing of how they are stored.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Protocol

from humanoid_srf.envelope import command_envelope
from humanoid_srf.params import WalkingConfig, check_walkable
from humanoid_srf.walking.controller import WalkingController
from humanoid_srf.walking.metrics import PROJECTION_REPORT, WalkSummary
from humanoid_srf.walking.plant import RobotPlant
from humanoid_srf.walking.settings import Push, WalkSettings
from humanoid_srf.walking.telemetry import Sink

#: Progress messages are printed every this many seconds of walking.
PROGRESS_PERIOD = 2.0


class Verdict(Protocol):
    """What :func:`walk` reads of a certificate (:class:`~humanoid_srf.walking.gate.WalkingCertificate`)."""

    @property
    def holds(self) -> bool: ...


def walk(
    config: WalkingConfig,
    settings: WalkSettings,
    sink: Sink | None = None,
    progress: Callable[[str], None] | None = None,
    certificate: Verdict | None = None,
    turning_certified: tuple[float, ...] | None = None,
    clock: Callable[[float], None] | None = None,
) -> WalkSummary:
    """Walk the robot of ``config`` (``robot.model``, whose geometry must be the configuration's:
    :func:`~humanoid_srf.params.spec.check_walkable`) in MuJoCo with the MPC of ``config``; returns the
    summary (``fell`` when it fell).

    ``progress`` receives the walk's messages, and a line every :data:`PROGRESS_PERIOD` seconds of
    walking unless ``clock`` is given: ``clock`` is then called after every tick with the walking time
    reached [s] (a progress bar, :class:`humanoid_srf.progress.Progress`).

    This function does not certify: the gate that refuses uncertified parameters is
    :func:`humanoid_srf.walking.gate.certified_walk`, which passes its ``certificate`` on; the summary's
    ``certificate_holds`` is True only when a holding certificate was passed and, once a step turned,
    ``turning_certified`` (Theta, from the gate's certificate of turning) covers its increments.  An
    interrupt (``KeyboardInterrupt``) stops the walk with its summary so far, ``interrupted`` set
    (:meth:`WalkSummary.not_started` when it came while the models loaded).
    """
    spec = check_walkable(config)
    settings.validate(config)
    envelope = command_envelope(config)
    try:
        plant = RobotPlant.load(spec, 1.0 / settings.ik_rate, settings.model_errors)
        controller = WalkingController(config, settings, plant, sink, envelope)
    except KeyboardInterrupt:  # while the models load: nothing walked, the summary all the same
        return WalkSummary.not_started()
    if controller.command_clipped and progress:
        walked = ", ".join(f"({e.vx:.3f}, {e.vy:.3f})" for e in controller.timeline.entries)
        progress(
            f"the command leaves the command envelope of {config.robot.name} "
            f"(`humanoid-srf envelope`): saturated to {walked} m/s"
        )
    start = time.perf_counter()
    interrupted = False
    try:
        _run(controller, progress, clock)
    except KeyboardInterrupt:  # SIGINT, or SIGTERM turned into one by the caller: stop, keep the summary
        interrupted = True
    holds = certificate is not None and certificate.holds
    summary = controller.summary(time.perf_counter() - start, holds, turning_certified)
    summary.interrupted = interrupted
    summary.command_clipped = controller.command_clipped
    summary.applied_command = [float(v) for v in controller.timeline.entries[-1].velocity]
    if controller.com_offset is not None:
        summary.com_offset_m = [float(v) for v in controller.com_offset.applied]
    summary.pushes = [
        {
            "time_s": p.time,
            "fx_N": p.force[0],
            "fy_N": p.force[1],
            "duration_s": p.duration,
            "impulse_Ns": p.impulse,
        }
        for p in settings.pushes
    ]
    return summary


def _run(
    controller: WalkingController,
    progress: Callable[[str], None] | None,
    clock: Callable[[float], None] | None = None,
) -> None:
    """The weight shift, then the ticks of the walk until its end or a fall."""
    settings = controller.settings
    if controller.shift_weight():
        return
    if progress:
        progress(f"weight shifted over the right foot in {settings.weight_shift:.1f} s")
    report_every = round(PROGRESS_PERIOD * settings.ik_rate)
    for tick in range(round(settings.duration * settings.ik_rate)):
        if controller.tick(tick):
            return
        if clock is not None:
            clock((tick + 1) * controller.ik_dt)
        elif progress and tick and tick % report_every == 0:
            base_x = controller.plant.base_position()[0] - controller.base_start[0]
            t = tick * controller.ik_dt
            progress(f"t = {t:5.1f} s, base x = {base_x:6.2f} m, steps {controller.metrics.steps}")


__all__ = ["PROJECTION_REPORT", "Push", "Sink", "Verdict", "WalkSettings", "WalkSummary", "walk"]
