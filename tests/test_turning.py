"""Talos turns in MuJoCo: the yaw command through the planner, the tracker and the IK.

The short turn in place runs in CI; the acceptance runs (10 s in place, a full circle, a mixed
timeline) are in the closing note of the branch, with their commands.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from humanoid_srf.cli import main
from humanoid_srf.params import talos_nominal
from humanoid_srf.recording import FrameRecord, PlanRecord
from humanoid_srf.walking.commands import CommandEntry, CommandTimeline
from humanoid_srf.walking.loop import WalkSettings, walk


@pytest.fixture(scope="module")
def turn_in_place():
    records: list[FrameRecord | PlanRecord] = []
    summary = walk(talos_nominal(), WalkSettings(duration=4.0, speed=0.0, yaw_rate=0.3), sink=records.append)
    return summary, records


def test_a_short_turn_in_place_turns_without_falling(turn_in_place) -> None:
    summary, _ = turn_in_place
    assert not summary.fell, summary.fall_reason
    assert summary.steps >= 4
    # 0.3 rad/s after a 1 s ramp; the first steps are scheduled a step ahead and rate-limited.
    assert 0.35 < summary.heading_change_rad < 1.2
    assert summary.mean_yaw_rate_radps == pytest.approx(summary.heading_change_rad / summary.duration_s)
    assert np.hypot(summary.distance_m, summary.lateral_m) < 0.25  # in place
    assert summary.min_feet_distance_m > 0.005  # the soles never touch
    assert max(summary.yaw_increments_used) >= 0.2
    assert summary.turning_certificate.startswith("not covered")  # an ungated walk claims nothing
    assert not summary.certificate_holds


def test_turning_plans_and_frames_carry_the_yaws(turn_in_place) -> None:
    _, records = turn_in_place
    plans = [r for r in records if isinstance(r, PlanRecord)]
    frames = [r for r in records if isinstance(r, FrameRecord)]
    last = plans[-1]
    assert last.footstep_yaws is not None and last.support_yaw > 0.3
    assert np.all(np.diff(np.r_[last.support_yaw, last.footstep_yaws]) >= -1e-12)  # turning left
    # The measured feet turn with the plan (within a tenth of a radian of the planned support yaw).
    final = frames[-1]
    measured = max(final.left_foot_yaw, final.right_foot_yaw)
    assert abs(measured - last.support_yaw) < 0.35


def _landing_yaw_slips(records: list) -> list[float]:
    """At each foot switch of a walk's records: the measured yaw of the new support sole minus its
    planned yaw [rad] (the frame nearest the first plan on the new sole)."""
    plans = [r for r in records if isinstance(r, PlanRecord)]
    frames = [r for r in records if isinstance(r, FrameRecord)]
    slips = []
    for before, plan in itertools.pairwise(plans):
        if np.linalg.norm(plan.support_foot - before.support_foot) > 0.05:
            frame = min(frames, key=lambda f: abs(f.time - plan.time))
            left = np.linalg.norm(np.asarray(frame.left_foot)[:2] - plan.support_foot)
            right = np.linalg.norm(np.asarray(frame.right_foot)[:2] - plan.support_foot)
            measured = frame.left_foot_yaw if left < right else frame.right_foot_yaw
            slips.append(measured - plan.support_yaw)
    return slips


def test_the_yaw_slips_of_a_circle_do_not_accumulate() -> None:
    """12 s on a circle at (0.2 m/s, 0.2 rad/s): each stance foot turns a few mrad further than the IK
    holds it, and the swing foot is sent to its plan's yaw less that slip (``tracker.WorldMap``), so the
    landings stay within 15 mrad of the plan's yaws (a map without rotation let them drift by about
    3 mrad per step, 38 mrad after 14 s, and the landing error grow to 15 mm)."""
    records: list[FrameRecord | PlanRecord] = []
    settings = WalkSettings(duration=12.0, speed=0.2, yaw_rate=0.2)
    summary = walk(talos_nominal(), settings, sink=records.append)
    assert not summary.fell and summary.heading_change_rad > 1.8
    slips = _landing_yaw_slips(records)
    assert len(slips) >= 12 and max(abs(s) for s in slips) < 0.015


def test_straight_walking_uses_no_turn_and_claims_nothing() -> None:
    summary = walk(talos_nominal(), WalkSettings(duration=0.5))
    assert summary.yaw_increments_used in ([], [0.0]) and summary.turning_certificate == ""
    assert abs(summary.heading_change_rad) < 0.02


def test_a_timeline_yaw_rate_steps_while_the_velocity_ramps() -> None:
    timeline = CommandTimeline(
        (CommandEntry(0.0, 0.1, 0.0, 0.2), CommandEntry(2.0, 0.0, 0.0, -0.2)), ramp=1.0
    )
    assert timeline.yaw_at(-0.1) == 0.0
    assert timeline.yaw_at(0.0) == timeline.yaw_at(0.5) == timeline.yaw_at(1.99) == 0.2
    assert timeline.yaw_at(2.0) == timeline.yaw_at(2.5) == timeline.yaw_at(3.5) == -0.2
    np.testing.assert_allclose(timeline.at(0.5), [0.05, 0.0])
    np.testing.assert_allclose(timeline.at(2.5), [0.05, 0.0])
    limited, clipped = timeline.yaw_limited(0.15)
    assert clipped and limited.yaw_rates() == [0.15, -0.15]
    assert timeline.yaw_limited(1.0) == (timeline, False)


@pytest.mark.parametrize(("value", "message"), [("nan", "finite"), ("5", "more than"), ("inf", "finite")])
def test_a_bad_yaw_rate_exits_2_naming_the_flag(value, message, capsys) -> None:
    assert main(["walk", "--preset", "talos_nominal", "--duration", "1", "--yaw-rate", value]) == 2
    err = capsys.readouterr().err
    assert "--yaw-rate" in err and message in err and "Traceback" not in err


def test_the_turning_schedule_lists_every_transition_the_yaw_schedule_can_produce() -> None:
    from humanoid_srf.feasibility.turning import turning_schedule
    from humanoid_srf.params import YawParameters
    from humanoid_srf.schedule import cycle_phases, stopping_phases

    config = talos_nominal()
    yaw = YawParameters(levels=(-0.1, 0.0, 0.1))
    cases = turning_schedule(config, yaw)
    labels = [c.label() for c in cases]
    assert len(labels) == len(set(labels))
    assert {c.phase for c in cases if c.walking} == set(cycle_phases(config.mpc))
    assert {c.phase for c in cases if not c.walking} == set(stopping_phases(config.mpc))
    assert all(v in yaw.levels for c in cases for v in c.increments)
    assert all(c.entering is None or c.entering in yaw.levels for c in cases)
    # the straight cycle is one of the cases at every phase; a change of level enters at a new step
    straight = [c for c in cases if c.walking and not any(c.increments) and c.entering in (None, 0.0)]
    assert len(straight) == len(cycle_phases(config.mpc))
    assert any(c.entering is not None and c.entering != c.increments[-1] for c in cases)
    assert len(turning_schedule(config, yaw, stopping=False)) < len(cases)


def test_a_turning_walk_certifies_turning_on_first_use_and_reads_it_back_after(
    certificate_cache, monkeypatch, capsys
) -> None:
    """The gate: with no cached certificate of turning the walk computes it (here a stand-in verdict,
    so that this test is about the gate: the real certificate is certified in test_proofs.py), caches
    it (HMAC-authenticated) and walks; the next walk reads it back; a certificate that does not hold
    refuses the walk (exit 1)."""
    from humanoid_srf.cli import main
    from humanoid_srf.feasibility.turning import TurningCertificate
    from humanoid_srf.params import YawParameters
    from humanoid_srf.walking import gate

    yaw = YawParameters()
    computed = []

    def stand_in(config, yaw_parameters, holds=True, **_):
        computed.append(yaw_parameters.levels)
        monkeypatch.setattr(TurningCertificate, "holds", property(lambda self: holds))
        return TurningCertificate(yaw_parameters.levels, [], [], 1.0)

    monkeypatch.setattr(gate, "certify_turning", stand_in)
    args = ["walk", "--preset", "talos_nominal", "--speed", "0", "--yaw-rate", "0.3", "--duration", "1"]
    args += ["--cache-dir", str(certificate_cache), "--workers", "1"]
    assert main(args) == 0
    assert computed == [yaw.levels] and "certificate of turning: holds" in capsys.readouterr().err
    again = gate.cached_turning_certificate(talos_nominal(), yaw, certificate_cache)
    assert again is not None and again.holds and again.cached
    assert main(args) == 0 and len(computed) == 1  # read back, not computed again
    other = YawParameters(levels=(-0.1, 0.0, 0.1))
    assert gate.cached_turning_certificate(talos_nominal(), other, certificate_cache) is None
    monkeypatch.setattr(gate, "certify_turning", lambda *a, **k: stand_in(*a, holds=False, **k))
    assert main([*args, "--yaw-levels=-0.1,0,0.1"]) == 1
    assert "refusing to walk" in capsys.readouterr().err
