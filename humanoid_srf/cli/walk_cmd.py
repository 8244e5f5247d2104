"""``humanoid-srf walk``: certify the MPC, then walk the configuration's robot (``robot.model``) in
MuJoCo (headless), optionally recording a Rerun ``.rrd`` file and a JSON summary.

MuJoCo, Pinocchio and Rerun are imported inside :func:`cmd_walk` only, so that the other commands
(``verify`` and ``sweep`` in particular) never load them.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_srf.cli.common import (
    DEFAULT_THETA_HELP,
    EXIT_FAIL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    NO_MATPLOTLIB,
    CommandError,
    add_cache_arguments,
    add_config_arguments,
    add_engine_arguments,
    add_progress_arguments,
    cache_from_arguments,
    check_output,
    config_from_arguments,
    engine_from_arguments,
    finish_recording,
    messages,
    parse_levels,
    pending_output,
    progress_bar,
    report_stream,
    write_output,
)
from humanoid_srf.params import ConfigError, check_walkable
from humanoid_srf.params.gains import check_bound
from humanoid_srf.walking.commands import CommandTimeline
from humanoid_srf.walking.model_errors import PAYLOAD_BODIES, ModelErrors
from humanoid_srf.walking.settings import Push, check_yaw_rate

if TYPE_CHECKING:
    from humanoid_srf.cli.common import Subparsers
    from humanoid_srf.params import WalkingConfig
    from humanoid_srf.progress import Progress
    from humanoid_srf.walking.loop import WalkSummary


def parse_push(text: str) -> Push:
    """``T,FX,FY[,DURATION]`` as a :class:`~humanoid_srf.walking.settings.Push` (argparse type)."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) not in (3, 4) or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected T,FX,FY[,DURATION] (finite numbers), got {text!r}")
    if len(values) == 4 and values[3] <= 0.0:
        raise argparse.ArgumentTypeError(f"the duration must be > 0 s, got {values[3]}")
    return Push(values[0], (values[1], values[2]), *values[3:])


def parse_offset(text: str) -> tuple[float, float, float]:
    """``X,Y,Z`` [m] (argparse type of ``--payload-offset``)."""
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected X,Y,Z (finite numbers, metres), got {text!r}")
    return values


#: (flag, argparse destination, ModelErrors field) of the model-error options of ``walk``.
_MODEL_ERROR_FLAGS = (
    ("--payload", "payload", "payload_mass"),
    ("--payload-offset", "payload_offset", "payload_offset"),
    ("--payload-body", "payload_body", "payload_body"),
    ("--mass-scale", "mass_scale", "mass_scale"),
    ("--friction", "friction", "friction"),
    ("--gain-scale", "gain_scale", "gain_scale"),
    ("--velocity-noise", "velocity_noise", "velocity_noise"),
    ("--noise-seed", "noise_seed", "noise_seed"),
)


def model_errors_from_arguments(args: argparse.Namespace) -> ModelErrors | None:
    """The :class:`ModelErrors` of the model-error flags (None when none is given: the nominal walk);
    a bad value is a ``ConfigError`` naming the flag (exit 2)."""
    given = {
        field: getattr(args, dest) for _, dest, field in _MODEL_ERROR_FLAGS if getattr(args, dest) is not None
    }
    if not given and not args.latency:
        return None
    errors = ModelErrors(**given, latency=args.latency)
    try:
        return errors.validate()
    except ConfigError as error:
        field = error.field.rsplit(".", 1)[-1]
        flag = next((f for f, _, name in _MODEL_ERROR_FLAGS if name == field), "--latency")
        raise ConfigError(flag, error.reason) from None


def print_summary(config: WalkingConfig, summary: WalkSummary) -> None:
    """The two lines ``walk`` prints on stdout: what the robot did, then how well it tracked."""
    print(
        f"{config.robot.name}: walked {summary.duration_s:.1f} s, {summary.steps} steps, "
        f"{summary.distance_m:.2f} m forward ({summary.mean_speed_mps:.3f} m/s), "
        f"{summary.lateral_m:.2f} m sideways"
        + (f", turned {summary.heading_change_rad:.2f} rad" if any(summary.yaw_increments_used) else "")
        + f"; fell: {summary.fell}"
        + (f" ({summary.fall_reason})" if summary.fell else "")
        + (f"; interrupted at {summary.duration_s:.1f} s" if summary.interrupted else "")
    )
    if summary.turning_certificate:
        print(f"  turning certificate {summary.turning_certificate}")
    print(
        f"  worst CoP excursion {summary.max_cop_margin_violation_m * 1000:.1f} mm, worst CoM error "
        f"{summary.max_com_error_m * 1000:.1f} mm, CoP tracking median "
        f"{summary.cop_tracking_median_m * 1000:.1f} mm (p95 {summary.cop_tracking_p95_m * 1000:.1f} mm), "
        f"DCM tracking median {summary.dcm_tracking_median_m * 1000:.1f} mm "
        f"(p95 {summary.dcm_tracking_p95_m * 1000:.1f} mm), "
        f"{summary.projected_states} projected states, "
        f"final CoM speed {summary.final_com_speed_mps:.3f} m/s, "
        f"real-time factor {summary.realtime_factor:.1f}"
    )
    if summary.samples:
        n_standing = summary.standing_projections
        standing = f", {n_standing} of them standing" if n_standing else ""
        if not config.disturbance.is_zero:
            errors = f"one-step errors: {summary.coverage().describe()}"
        else:
            errors = (
                "the certificate is nominal (D = 0): it covers no one-step error of the "
                f"{summary.samples} walking samples"
            )
        gap = summary.velocity_estimate_gap_max_mps
        observed = f"; the velocity planned from within {gap * 1000:.1f} mm/s of the measured" if gap else ""
        print(f"  {errors}; {summary.projections} projections{standing}{observed}")
    offset_x, offset_y = summary.com_offset_m
    if offset_x or offset_y:
        offset = f"({offset_x * 1e3:.1f}, {offset_y * 1e3:.1f}) mm"
        print(f"  the robot's CoM estimated {offset} from its model's (the CoM offset observer)")


def cmd_walk(args: argparse.Namespace) -> int:
    """Refuse (exit 2) a configuration that its robot cannot walk (:func:`~humanoid_srf.params.spec.
    check_walkable`) and (exit 1) one whose certificate fails, then walk; exit 1 if the robot fell,
    else 0."""
    from humanoid_srf.recording.mujoco_meshes import robot_recorder
    from humanoid_srf.robot.paths import RobotDataNotFoundError
    from humanoid_srf.walking.gate import (
        CertificateRefusedError,
        certified_turning,
        require_certificate,
    )
    from humanoid_srf.walking.loop import WalkSettings, WalkSummary, walk

    config = config_from_arguments(args)
    spec = check_walkable(config)  # before any work: the robot must be the configuration's
    check_output(args.out, ".rrd", "--out")
    check_output(args.summary, ".json", "--summary", stdout=True)
    check_output(args.disturbance_plot, ".png", "--disturbance-plot")
    speed = args.speed if args.speed is not None else (0.0 if args.lateral else spec.walk.speed)
    commands = None
    if args.commands is not None:
        if args.speed is not None or args.lateral or args.yaw_rate:
            raise ConfigError(
                "--commands", "a timeline replaces --speed, --lateral and --yaw-rate: give one or the other"
            )
        commands = CommandTimeline.load(args.commands)
    settings = WalkSettings(
        duration=args.duration,
        speed=speed,
        lateral=args.lateral,
        yaw_rate=check_yaw_rate(args.yaw_rate, "--yaw-rate"),
        yaw=parse_levels(args.yaw_levels, "--yaw-levels", config),
        commands=commands,
        stop_at=args.stop_at,
        pushes=tuple(args.push),
        model_errors=model_errors_from_arguments(args),
        lateral_step_gain=args.lateral_step_gain,
        command_acceleration=None
        if args.command_acceleration is None
        else check_bound(args.command_acceleration, "--command-acceleration"),
    ).validate(config)
    cache, say = cache_from_arguments(args), messages(args)
    engine = engine_from_arguments(args)
    meter = functools.partial(_meter, args)
    try:
        verdict = require_certificate(config, cache, say, meter)
        theta = certified_turning(config, settings, cache, say, args.uncertified_turning, engine, meter)
    except CertificateRefusedError as refused:
        raise CommandError(str(refused), EXIT_FAIL) from None
    recorder, recording = None, pending_output(args.out)  # a temporary .rrd, renamed when closed
    try:
        if recording is not None:
            recorder = robot_recorder(spec, recording.path, verdict.markdown())
        sink = None if recorder is None else recorder.add
        with progress_bar(args, settings.duration, "walk", "s") as bar:  # simulated seconds
            summary = walk(
                config, settings, sink, bar.note, verdict, turning_certified=theta, clock=bar.advance_to
            )
    except KeyboardInterrupt:  # while the recording's meshes load: no recording, the summary all the same
        summary = WalkSummary.not_started()
    except (RobotDataNotFoundError, FileNotFoundError) as error:
        raise ConfigError("model", str(error)) from None
    finally:
        finish_recording(recorder, recording)  # footer written; interrupts deferred from here on
    with report_stream(args.summary):  # --summary -: the JSON alone on stdout
        print_summary(config, summary)
    write_output(args.summary, json.dumps(summary.to_dict(), indent=2) + "\n")
    _write_disturbance_plot(args.disturbance_plot, summary, config.robot.name)
    if summary.interrupted:  # SIGINT: 130; main turns it into 143 when SIGTERM stopped the walk
        return EXIT_INTERRUPTED
    return EXIT_FAIL if summary.fell else EXIT_OK


def _meter(args: argparse.Namespace, total: int, what: str) -> Progress:
    """The bar of a certificate the walk computes first (transitions)."""
    return progress_bar(args, total, what, "transitions")


def _write_disturbance_plot(path: Path | None, summary: WalkSummary, name: str) -> None:
    """``--disturbance-plot``: the one-step errors per sample of the step against D (a line on stderr
    when matplotlib is missing, or when the walk had no sample)."""
    from humanoid_srf.cli.disturbance_plot import plot_one_step_errors

    if path is None:
        return
    if not summary.samples:
        print(
            "no disturbance plot: the walk has no one-step error (it ended before its second plan)",
            file=sys.stderr,
        )
    elif plot_one_step_errors(summary.to_dict(), name, path):
        print(f"wrote {path}", file=sys.stderr)
    else:
        print(f"no disturbance plot: {NO_MATPLOTLIB}", file=sys.stderr)


def register(subparsers: Subparsers) -> None:
    """Add the ``walk`` command."""
    p = subparsers.add_parser(
        "walk", help="certify the MPC, then walk its robot (robot.model) in MuJoCo (headless)"
    )
    add_config_arguments(p)
    p.add_argument("--duration", type=float, default=20.0, help="walking time [s] (default 20)")
    p.add_argument(
        "--speed",
        type=float,
        help="forward velocity command [m/s] (default: the robot spec's walk.speed, 0.3 for talos and g1; "
        "0 when --lateral is given)",
    )
    p.add_argument("--lateral", type=float, default=0.0, help="lateral velocity command [m/s] (default 0)")
    p.add_argument(
        "--yaw-rate",
        type=float,
        default=0.0,
        metavar="W",
        help="yaw-rate command [rad/s], counter-clockwise (default 0); quantised to the yaw increments "
        "per step of the yaw schedule, limited to its largest rate (reported)",
    )
    p.add_argument(
        "--commands",
        type=Path,
        metavar="FILE",
        help="command timeline (.toml: [[command]] time, vx, vy; or .csv: time,vx,vy), piecewise constant "
        "with a 1 s ramp between entries; instead of --speed/--lateral",
    )
    p.add_argument("--stop-at", type=float, help="time of a stop command [s] (default: never)")
    p.add_argument(
        "--push",
        type=parse_push,
        action="append",
        default=[],
        metavar="T,FX,FY[,DURATION]",
        help="push the pelvis at walking time T [s] with the world force (FX, FY) [N] for DURATION [s] "
        "(default 0.1); repeatable",
    )
    _add_loop_arguments(p)
    _add_model_error_arguments(p)
    p.add_argument("--out", type=Path, help="write a Rerun recording (.rrd)")
    p.add_argument("--summary", type=Path, help="write the walk summary (.json; '-': stdout)")
    p.add_argument(
        "--disturbance-plot",
        type=Path,
        metavar="PNG",
        help="draw the one-step errors' largest |w| per sample of the step against the certified box D "
        "(needs matplotlib: extra 'plot')",
    )
    add_cache_arguments(p)
    add_engine_arguments(p)  # where a certificate of turning not in the cache is computed
    p.add_argument(
        "--yaw-levels",
        metavar="LEVELS",
        default="default",
        help="Theta, the yaw increments per step the yaw command is quantised to (comma-separated [rad], "
        "sorted, with 0, keeping the configuration's inward and outward limits; default: "
        f"{DEFAULT_THETA_HELP}); its certificate of turning is read from the cache, or computed there "
        "first (on --workers / --ray)",
    )
    p.add_argument(
        "--uncertified-turning",
        action="store_true",
        help="turn without computing the certificate of turning when none is cached; the summary then "
        "says the turned steps are not covered and certificate_holds is false",
    )
    add_progress_arguments(p)
    p.set_defaults(func=cmd_walk)


def _add_loop_arguments(p: argparse.ArgumentParser) -> None:
    """The walking loop's tuning flags (cost and command shaping: the certificate depends on neither)."""
    p.add_argument(
        "--lateral-step-gain",
        type=float,
        metavar="K",
        help="gain on the lateral nominal step the MPC's cost pulls a sideways step towards (default: "
        "calibrated on the LIPM so that it walks the largest lateral command; talos 1.56; 1: the "
        "paper's nominal step); cost only, the certificate does not depend on it",
    )
    p.add_argument(
        "--command-acceleration",
        type=float,
        metavar="A",
        help="the fastest the velocity command is followed [m/s^2] ('inf': as commanded; default: the "
        "robot's, talos 0.1: 0.3 m/s reached 3 s after the start); a faster change leaves D more often "
        "(docs: Following the command)",
    )


def _add_model_error_arguments(p: argparse.ArgumentParser) -> None:
    """The model errors of a walk (``ModelErrors``; what ``campaign`` prints to replay a case)."""
    g = p.add_argument_group("model errors (the simulated robot differs from the controller's models)")
    g.add_argument("--payload", type=float, metavar="KG", help="payload mass on the torso [kg] (default 0)")
    g.add_argument(
        "--payload-offset", type=parse_offset, metavar="X,Y,Z", help="payload position in its body [m]"
    )
    g.add_argument(
        "--payload-body",
        choices=PAYLOAD_BODIES,
        help="body carrying the payload: the robot's torso (default) or its pelvis",
    )
    g.add_argument("--mass-scale", type=float, metavar="F", help="factor on every link mass and inertia")
    g.add_argument("--friction", type=float, metavar="MU", help="floor friction coefficient (default 1)")
    g.add_argument("--gain-scale", type=float, metavar="F", help="factor on the actuators' kp and kv")
    g.add_argument("--velocity-noise", type=float, metavar="MPS", help="CoM velocity noise std [m/s]")
    g.add_argument("--noise-seed", type=int, metavar="N", help="seed of that noise (default 0)")
    g.add_argument("--latency", action="store_true", help="one control period of measurement latency")
