"""Talos walks in MuJoCo under the certified MPC (humanoid_srf.walking, ``humanoid-srf walk``).

The short walks here run in CI (a few seconds of wall time each); the acceptance runs of the closing
note (20 s forward, lateral, start-walk-stop) are marked ``slow``.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
from pathlib import Path

import numpy as np
import pytest

from humanoid_srf.cli import main
from humanoid_srf.params import ConfigError, Polygon, WalkingConfig, preset, save_config, talos, talos_nominal
from humanoid_srf.recording import FrameRecord, PlanRecord
from humanoid_srf.recording.readback import read_recording, verify_recording
from humanoid_srf.walking.gate import (
    CertificateRefusedError,
    cache_entry_name,
    certified_walk,
    code_fingerprint,
    walking_certificate,
)
from humanoid_srf.walking.loop import Push, WalkSettings, walk
from humanoid_srf.walking.stabilizer import StabilizerGains

#: A step region of ``talos`` with a narrow lateral reach (y in [0.1544, 0.2456] m): with it, a CoM
#: region of +-0.15 m sideways fails (6) at the new step.
NARROW_STEP_REGION = Polygon.rectangle(-0.2, 0.35, 0.1344 + 0.02, 0.4 - 0.1344 - 0.02)


def _uncertified_config() -> WalkingConfig:
    """Talos with a lateral CoM region of +-0.15 m and a narrow step region: fails (6) at the new-step
    transition."""
    base = talos_nominal()
    robot = dataclasses.replace(
        base.robot, com_region=Polygon.centred_rectangle(0.36, 0.3), step_region=NARROW_STEP_REGION
    )
    return WalkingConfig(robot, base.mpc).validate()


@pytest.fixture(scope="module")
def short_walk():
    records: list[FrameRecord | PlanRecord] = []
    summary, verdict = certified_walk(talos(), WalkSettings(duration=4.0), sink=records.append)
    return summary, verdict, records


def test_short_walk_makes_progress_without_falling(short_walk) -> None:
    summary, verdict, records = short_walk
    assert verdict.holds and summary.certificate_holds
    assert not summary.fell, summary.fall_reason
    assert summary.steps >= 4  # one switch every 0.8 s
    assert summary.distance_m > 0.5  # 0.3 m/s after a 1 s ramp
    assert abs(summary.lateral_m) < 0.1
    assert summary.max_com_error_m < 0.05
    assert summary.max_cop_margin_violation_m < 0.01
    plans = [r for r in records if isinstance(r, PlanRecord)]
    frames = [r for r in records if isinstance(r, FrameRecord)]
    assert len(plans) == 40  # one MPC solve every T = 0.1 s
    assert len(frames) == 200  # 50 Hz
    # The footsteps come from the MPC: each plan's first step lies in S (12) relative to the support foot.
    (x_lo, y_lo), (x_hi, y_hi) = talos().robot.step_region.bounds()
    for plan in plans:
        dx, dy = plan.footsteps[0] - plan.support_foot
        assert x_lo - 1e-6 <= dx <= x_hi + 1e-6 and y_lo - 1e-6 <= abs(dy) <= y_hi + 1e-6


#: The 4 s walk of ``talos`` (the default preset) at 0.3 m/s with the default loop, with the
#: tolerances it must keep: distance to 1 mm, CoP tracking to 0.1 mm.  Runs of the same code differ by
#: ~5e-7 m (floating-point non-determinism in the solvers), far inside these.  A change of the
#: controller that moves these is a behaviour change: re-record them in the same commit and say so
#: (the values of earlier versions of the controller are in CHANGELOG.md).
GOLDEN_4S = {
    "distance_m": (0.7034458, 1e-3),
    "lateral_m": (-0.0290963, 1e-3),
    "cop_tracking_median_m": (0.0220971, 1e-4),
    "cop_tracking_p95_m": (0.0452929, 1e-4),
    "tracked_cop_median_m": (0.0087869, 1e-4),
    "tracked_cop_p95_m": (0.0197262, 1e-4),
    "max_com_error_m": (0.0019152, 1e-4),
    "final_com_speed_mps": (0.4381217, 1e-3),
}


def test_short_walk_reproduces_the_golden_figures(short_walk) -> None:
    summary, _, _ = short_walk
    assert summary.steps == 4 and summary.projected_states == 0
    for key, (value, tolerance) in GOLDEN_4S.items():
        assert abs(getattr(summary, key) - value) <= tolerance, (key, getattr(summary, key), value)


def test_the_default_loop_plans_from_the_measured_state(short_walk) -> None:
    """The default (fault path only) plans from every measured state itself: no sample of the 4 s
    walk takes the projector.  ``project_every_sample=True`` sends every one through the projector,
    which returns a state already in X unchanged: the same walk, to the last digit."""
    summary, _, _ = short_walk
    assert not summary.fell and summary.projections == 0
    every = walk(talos(), WalkSettings(duration=4.0, project_every_sample=True))
    assert not every.fell and every.projections == 0
    assert every.distance_m == summary.distance_m
    assert every.cop_tracking_median_m == summary.cop_tracking_median_m


def test_the_stabilizer_reduces_the_cop_tracking_error(short_walk) -> None:
    """Same 4 s walk with the stabilizer switched off: the measured CoP misses the plan's by more."""
    stabilized, _, _ = short_walk
    off = walk(talos(), WalkSettings(duration=4.0, stabilizer=StabilizerGains(enabled=False)))
    assert not off.fell
    assert stabilized.cop_tracking_median_m < 0.9 * off.cop_tracking_median_m
    assert stabilized.cop_tracking_p95_m < 0.8 * off.cop_tracking_p95_m
    assert stabilized.dcm_tracking_median_m < off.dcm_tracking_median_m


def test_the_foot_cop_admittance_reduces_the_cop_tracking_error(short_walk) -> None:
    """Same 4 s walk without the foot-CoP admittance (damping and compliance off, the rest of the
    stabilizer on): the CoP misses the ZMP the stabilizer tracks by more, and the DCM its reference."""
    stabilized, _, _ = short_walk
    gains = StabilizerGains(cop_admittance=0.0, cop_compliance=0.0)
    without = walk(talos(), WalkSettings(duration=4.0, stabilizer=gains))
    assert not without.fell
    assert stabilized.tracked_cop_median_m < 0.7 * without.tracked_cop_median_m
    assert stabilized.tracked_cop_p95_m < 0.7 * without.tracked_cop_p95_m
    assert stabilized.dcm_tracking_median_m < without.dcm_tracking_median_m


def test_the_angular_momentum_shift_shrinks_the_forward_one_step_error(short_walk) -> None:
    """Same 4 s walk without the angular-momentum shift: the CoM leaves the LIPM's prediction by more
    along x (the swing leg's momentum), the phase-locked error robust SRF has to cover (its largest x
    velocity error: 22.4 against 29.3 mm/s)."""
    shifted, _, _ = short_walk
    without = walk(talos(), WalkSettings(duration=4.0, stabilizer=StabilizerGains(angular_momentum=0.0)))
    assert not without.fell
    assert shifted.disturbance_max["x"][1] < 0.8 * without.disturbance_max["x"][1]
    assert shifted.tracked_cop_median_m < without.tracked_cop_median_m


def test_open_loop_plans_from_its_own_prediction() -> None:
    """``feedback=False``: every plan starts where the previous one predicted, one sample later, moved
    only by the projection onto the (tightened) feasible set; the closed loop starts from the measured
    CoM, millimetres away."""

    def first_state_gaps(settings: WalkSettings) -> tuple[list[float], float]:
        records: list[FrameRecord | PlanRecord] = []
        summary = walk(talos_nominal(), settings, sink=records.append)
        assert not summary.fell
        plans = [r for r in records if isinstance(r, PlanRecord)]
        assert len(plans) == round(settings.duration / 0.1)
        gaps = [
            float(np.max(np.abs(b.predicted_com[0] - a.predicted_com[1])))
            for a, b in itertools.pairwise(plans)
        ]
        return gaps, summary.max_projection_m

    open_gaps, open_projection = first_state_gaps(WalkSettings(duration=1.6, feedback=False))
    assert open_projection < 5e-4
    assert max(open_gaps) <= open_projection + 1e-9
    closed_gaps, _ = first_state_gaps(WalkSettings(duration=1.6))
    assert max(closed_gaps) > 1e-3


def test_walk_records_a_readable_rrd(tmp_path: Path) -> None:
    out, summary_path = tmp_path / "walk.rrd", tmp_path / "walk.json"
    code = main(["walk", "--duration", "2", "--out", str(out), "--summary", str(summary_path), "--no-cache"])
    assert code == 0
    summary = json.loads(summary_path.read_text())
    for key in (
        "fell",
        "duration_s",
        "distance_m",
        "steps",
        "mean_speed_mps",
        "max_cop_margin_violation_m",
        "realtime_factor",
        "certificate_holds",
    ):
        assert key in summary
    assert summary["fell"] is False and summary["certificate_holds"] is True
    verify_recording(out)
    contents = read_recording(out)
    entities = contents.entities
    robot_meshes = [p for p in entities if p.startswith("world/robot/") and p.count("/") == 3]
    assert len(robot_meshes) > 40  # the visual meshes of Talos
    frames = 100  # 2 s at 50 Hz
    assert contents.times("world/robot/base_link") == frames
    for path in ("world/com", "world/cop", "world/capture_point", "world/support_polygon"):
        assert contents.times(path) == frames, path
    assert contents.times("world/plan/footsteps") == 20  # one plan per T
    for path in ("plots/velocity/actual_x", "plots/cop/x", "plots/timing/mpc_ms", "plots/timing/ik_ms"):
        assert contents.times(path) == frames, path
    assert "certificate" in entities


def test_gate_refuses_an_uncertified_configuration(tmp_path: Path, capsys) -> None:
    config = _uncertified_config()
    with pytest.raises(CertificateRefusedError) as refused:
        certified_walk(config, WalkSettings(duration=1.0))
    assert not refused.value.verdict.holds
    assert "new_step" in str(refused.value)
    path = tmp_path / "wide_com.toml"
    save_config(config, path)
    out = tmp_path / "never.rrd"
    code = main(["walk", "--config", str(path), "--out", str(out), "--no-cache"])
    assert code == 1
    assert "refusing to walk" in capsys.readouterr().err
    assert not out.exists()  # no physics, no recording


def test_certificate_cache_is_keyed_by_parameters(tmp_path: Path) -> None:
    config = talos_nominal()
    first = walking_certificate(config, tmp_path)
    again = walking_certificate(config, tmp_path)
    assert first.holds and not first.cached and again.cached and again.holds
    entry = tmp_path / cache_entry_name(config.certificate_hash(), code_fingerprint())
    assert entry.is_file()
    # A verdict copied under the name of other parameters is never reused for them.
    other = _uncertified_config()
    (tmp_path / cache_entry_name(other.certificate_hash(), code_fingerprint())).write_text(entry.read_text())
    verdict = walking_certificate(other, tmp_path)
    assert not verdict.cached and not verdict.holds


def test_retuning_the_cost_keeps_the_certificate(tmp_path: Path) -> None:
    """SRF is a property of the constraints: new cost weights reuse the cached verdict, a new region
    does not (and each code fingerprint has its own entry, so two versions never overwrite each other)."""
    config = talos_nominal()
    walking_certificate(config, tmp_path)
    retuned = dataclasses.replace(config.mpc, weights=dataclasses.replace(config.mpc.weights, cop=1.0))
    retuned_config = WalkingConfig(config.robot, retuned).validate()
    assert retuned_config.parameter_hash() != config.parameter_hash()
    assert retuned_config.certificate_hash() == config.certificate_hash()
    assert walking_certificate(retuned_config, tmp_path).cached
    wider = dataclasses.replace(config.robot, com_region=Polygon.centred_rectangle(0.36, 0.32))
    assert WalkingConfig(wider, config.mpc).validate().certificate_hash() != config.certificate_hash()
    name = cache_entry_name(config.certificate_hash(), code_fingerprint())
    assert name != cache_entry_name(config.certificate_hash(), "0" * 64)
    assert [p.name for p in tmp_path.glob("*.json")] == [name]


def test_fall_is_detected() -> None:
    """A 0.2 s, 600 N sideways shove of the pelvis in single support: Talos falls, and the run says so."""
    settings = WalkSettings(duration=5.0, pushes=(Push(time=1.2, force=(0.0, 600.0), duration=0.2),))
    summary = walk(talos_nominal(), settings)
    assert summary.fell
    assert not summary.certificate_holds  # an ungated walk is not certified
    assert (
        "tilt" in summary.fall_reason or "height" in summary.fall_reason or "contact" in summary.fall_reason
    )
    assert summary.duration_s < 5.0


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"ik_rate": 95.0}, "walk.ik_rate"),
        ({"duration": -1.0}, "walk.duration"),
        ({"double_support": 0.5}, "walk.double_support"),
        ({"speed": float("nan")}, "walk.speed"),
        ({"stabilizer": StabilizerGains(dcm_gain=-1.0)}, "walk.stabilizer.dcm_gain"),
        ({"stabilizer": StabilizerGains(cop_admittance=float("nan"))}, "walk.stabilizer.cop_admittance"),
        ({"stabilizer": StabilizerGains(cop_compliance=-1e-4)}, "walk.stabilizer.cop_compliance"),
        ({"stabilizer": StabilizerGains(cop_leak=0.0)}, "walk.stabilizer.cop_leak"),
        ({"measured_acceleration": 1.5}, "walk.measured_acceleration"),
        ({"lateral_step_gain": 0.0}, "walk.lateral_step_gain"),
        ({"lateral_step_gain": float("inf")}, "walk.lateral_step_gain"),
    ],
)
def test_bad_walk_settings_name_the_field(changes: dict, field: str) -> None:
    with pytest.raises(ConfigError) as error:
        WalkSettings(**changes).validate(talos_nominal())
    assert error.value.field == field


def test_walk_cli_rejects_a_bad_output_path(tmp_path: Path, capsys) -> None:
    assert main(["walk", "--out", str(tmp_path / "walk.txt")]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["walk", "--disturbance-plot", str(tmp_path / "w.jpg")]) == 2
    assert "--disturbance-plot" in capsys.readouterr().err


def test_walk_cli_draws_the_one_step_errors_against_the_box(tmp_path: Path) -> None:
    """``--disturbance-plot`` writes a PNG from the summary's per-sample maxima (8 samples a step)."""
    plot, summary_path = tmp_path / "w.png", tmp_path / "w.json"
    args = ["walk", "--preset", "talos", "--duration", "2", "--no-cache"]
    assert main([*args, "--summary", str(summary_path), "--disturbance-plot", str(plot)]) == 0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summary = json.loads(summary_path.read_text())
    assert len(summary["disturbance_max_by_sample"]) == 8
    box = preset("talos").disturbance
    assert box.switch is not None and box.switch.x[0] != box.x[0]
    assert summary["disturbance_box"]["switch"]["x"][0] == box.switch.x[0]  # the switch box's, reported


@pytest.mark.parametrize("lateral", [0.15, -0.15, -1.0])
def test_sideways_walking_covers_its_applied_command(lateral: float) -> None:
    """0.15 m/s sideways, both ways, lies inside the envelope (0.162 m/s at the walk fraction) and -1 m/s
    is saturated to it: 10 s walk at least 80 % of the applied displacement, without falling (the
    lateral step gain; with k = 1 the MPC planned 60-76 % of its command)."""
    summary = walk(talos_nominal(), WalkSettings(duration=10.0, speed=0.0, lateral=lateral))
    assert not summary.fell and summary.command_clipped == (abs(lateral) > 0.162)
    applied = summary.applied_command[1]
    assert applied == pytest.approx(max(-0.162, lateral), abs=1e-3)
    assert summary.lateral_m / (applied * 10.0) >= 0.8
    assert abs(summary.distance_m) < 0.1


# ------------------------------------------------------------------------------ acceptance (slow)


@pytest.mark.slow
def test_twenty_seconds_forward() -> None:
    summary, _ = certified_walk(talos(), WalkSettings(duration=20.0, speed=0.3))
    assert not summary.fell
    assert summary.distance_m >= 4.5


@pytest.mark.slow
def test_lateral_walk() -> None:
    summary, _ = certified_walk(talos(), WalkSettings(duration=12.0, speed=0.0, lateral=0.05))
    assert not summary.fell
    assert summary.lateral_m > 0.3
    assert abs(summary.distance_m) < 0.3


@pytest.mark.slow
def test_start_walk_stop_ends_standing_still() -> None:
    summary, _ = certified_walk(talos(), WalkSettings(duration=12.0, speed=0.3, stop_at=7.0))
    assert not summary.fell
    assert summary.distance_m > 1.2
    assert summary.final_com_speed_mps < 0.01
    assert np.isfinite(summary.realtime_factor)


def test_an_interrupted_walk_returns_its_summary() -> None:
    """A KeyboardInterrupt (SIGINT, or SIGTERM as the CLI maps it) ends the walk with a summary."""
    frames = []

    def sink(record: FrameRecord | PlanRecord) -> None:
        if isinstance(record, FrameRecord):
            frames.append(record)
            if len(frames) == 25:  # 0.5 s of walking at 50 Hz
                raise KeyboardInterrupt

    summary = walk(talos_nominal(), WalkSettings(duration=5.0), sink=sink)
    assert summary.interrupted and not summary.fell
    assert summary.duration_s == pytest.approx(0.49, abs=0.011)
    assert summary.simulated_s == pytest.approx(1.5 + summary.duration_s, abs=1e-9)


def test_a_command_outside_the_envelope_is_saturated_and_walked(tmp_path: Path, capsys) -> None:
    """``--speed 2`` is far beyond the envelope (0.4375 m/s forward): walked at 0.9 x the border."""
    summary_path = tmp_path / "walk.json"
    code = main(["walk", "--speed", "2", "--duration", "2", "--summary", str(summary_path), "--no-cache"])
    assert code == 0
    err = capsys.readouterr().err
    assert "saturated to (0.394, 0.000)" in err
    assert "  walk: 2 s in " in err  # the progress of the walk off a terminal: plain lines, no bar
    summary = json.loads(summary_path.read_text())
    assert summary["command_clipped"] is True
    assert summary["applied_command"] == pytest.approx([0.9 * 0.4375, 0.0])
    assert not summary["fell"]


def test_a_timeline_and_a_push_from_the_command_line(tmp_path: Path, capsys) -> None:
    """``--commands`` replaces --speed; ``--push`` acts on the pelvis and is reported; ``--quiet``
    prints no progress."""
    timeline = tmp_path / "commands.csv"
    timeline.write_text("time,vx,vy\n0,0.2,0\n1.0,0,0.05\n")
    summary_path = tmp_path / "walk.json"
    args = ["walk", "--commands", str(timeline), "--push", "1.2,30,0,0.1", "--duration", "2.5"]
    assert main([*args, "--summary", str(summary_path), "--no-cache", "--quiet"]) == 0
    assert capsys.readouterr().err == f"wrote {summary_path}\n"
    summary = json.loads(summary_path.read_text())
    assert summary["applied_command"] == pytest.approx([0.0, 0.05])
    assert not summary["command_clipped"]
    assert summary["pushes"] == [
        {"time_s": 1.2, "fx_N": 30.0, "fy_N": 0.0, "duration_s": 0.1, "impulse_Ns": pytest.approx(3.0)}
    ]
    assert main(["walk", "--commands", str(timeline), "--speed", "0.1"]) == 2  # one or the other


def test_the_robust_walk_stays_inside_its_certified_disturbance_box() -> None:
    """The robust walk: ``talos`` walks 20 s at 0.3 m/s behind a gate that certified
    nominal and robust SRF for its box D, every measured one-step error lies in the box of its
    transition (the switch box right after a foot switch), and no measured state needed the projector."""
    config = preset("talos")
    summary, verdict = certified_walk(config, WalkSettings(duration=20.0))
    assert verdict.holds and summary.certificate_holds
    assert not summary.fell and summary.distance_m > 5.4
    assert summary.samples > 190 and summary.switch_samples >= 20
    assert summary.samples_outside_disturbance == 0
    assert summary.projections == 0
    # per sample of the step: sample 0 is the sample right after a switch, whose position error holds
    # the landing error, the largest of the step
    by_sample = summary.disturbance_max_by_sample
    assert len(by_sample) == config.mpc.samples_per_step
    assert summary.switch_disturbance_max["x"][0] > max(s["x"][0] for s in by_sample[1:])
    assert by_sample[0] == summary.switch_disturbance_max
    assert max(s["x"][1] for s in by_sample) == summary.disturbance_max["x"][1]
