"""The push campaign (humanoid_srf.campaigns.pushes, ``humanoid-srf pushes``): the bisection on a fake
survival function, the grid and its labels, the outputs, bad input, and one tiny real campaign in
MuJoCo (2 directions x 1 phase, coarse resolution, 1 s of walking after the push)."""

from __future__ import annotations

import csv
import json
import math

import pytest

from humanoid_srf.campaigns import pushes
from humanoid_srf.campaigns.pushes import (
    PushCampaign,
    PushCampaignResult,
    PushResult,
    Trial,
    bisect_impulse,
    direction_grid,
    phase_grid,
    table,
    write_csv,
    write_json,
    write_png,
)
from humanoid_srf.cli import main
from humanoid_srf.params import ConfigError, preset

# ---------------------------------------------------------------------------------------- bisection


def threshold(limit: float):
    calls: list[float] = []

    def survives(impulse: float) -> tuple[bool, str]:
        calls.append(impulse)
        return impulse <= limit, "" if impulse <= limit else f"fell at {impulse}"

    return survives, calls


def test_bisection_brackets_by_doubling_then_bisects_to_the_resolution():
    survives, calls = threshold(23.4)
    found = bisect_impulse(survives, resolution=1.0, start=16.0, limit=256.0)
    assert calls == [16.0, 32.0, 24.0, 20.0, 22.0, 23.0]
    assert (found.max_impulse_Ns, found.fell_at_Ns) == (23.0, 24.0)
    assert found.fall_reason == "fell at 24.0"
    assert found.walks == 6 and found.trials[0] == Trial(16.0, True, "")


def test_bisection_below_the_first_impulse_and_above_the_limit():
    survives, calls = threshold(5.0)
    found = bisect_impulse(survives, resolution=2.0, start=16.0, limit=256.0)
    assert calls == [16.0, 8.0, 4.0, 6.0]
    assert (found.max_impulse_Ns, found.fell_at_Ns) == (4.0, 6.0)
    survives, calls = threshold(1e9)
    found = bisect_impulse(survives, resolution=1.0, start=16.0, limit=100.0)
    assert calls == [16.0, 32.0, 64.0, 100.0]
    assert (found.max_impulse_Ns, found.fell_at_Ns, found.fall_reason) == (100.0, None, "")


def test_bisection_when_survival_is_not_monotonic():
    """Falls in a band (10, 14) and above 40: a bisection sees the band or not; what it reports is
    always the largest survived impulse below the smallest one it saw fall."""

    def survives(impulse: float) -> tuple[bool, str]:
        ok = not (10.0 < impulse < 14.0 or impulse > 40.0)
        return ok, "" if ok else "band"

    for start in (12.0, 16.0, 30.0):
        found = bisect_impulse(survives, resolution=1.0, start=start, limit=256.0)
        falls = [t.impulse_Ns for t in found.trials if not t.survived]
        assert found.fell_at_Ns == min(falls)
        below = [t.impulse_Ns for t in found.trials if t.survived and t.impulse_Ns < found.fell_at_Ns]
        assert found.max_impulse_Ns == max(below, default=0.0)
        assert 0 < found.fell_at_Ns - found.max_impulse_Ns <= 1.0
    assert 10.0 < bisect_impulse(survives, start=12.0).fell_at_Ns < 14.0  # saw the band
    assert bisect_impulse(survives, start=16.0).fell_at_Ns == 41.0  # jumped over it: 16, 32 survived


def test_bisection_refuses_a_bad_resolution():
    with pytest.raises(ValueError, match="resolution"):
        bisect_impulse(lambda _: (True, ""), resolution=0.0)


# ---------------------------------------------------------------------------------------------- grid


def test_phases_cover_both_steps_of_the_cycle_with_their_labels():
    labels = [p.label for p in phase_grid(8, 0.8, 0.1)]
    assert labels == [
        f"{side} support: {stage}"
        for side in ("right", "left")
        for stage in (
            "double support (switch)",
            "early single support",
            "mid single support",
            "late single support",
        )
    ]
    four = phase_grid(4, 0.8, 0.1)
    assert [(p.offset_s, p.short) for p in four] == [
        (0.0, "R switch"),
        (0.4, "R mid"),
        (0.8, "L switch"),
        (1.2, "L mid"),
    ]
    assert [p.short for p in phase_grid(16, 0.8, 0.1)][7] == "R switch"  # 0.7 s: the foot is down
    assert direction_grid(4) == (0.0, 90.0, 180.0, 270.0)


def test_a_case_walks_until_3_s_after_an_exact_impulse():
    config = preset("talos_nominal")
    cases = PushCampaign(directions=4, phases=8, steady_cycles=1).cases(config)
    assert len({c.case_id for c in cases}) == 32
    case = next(c for c in cases if c.direction_deg == 90.0 and c.phase.index == 0)
    assert case.push_time_s == pytest.approx(1.6)  # the switch onto the right foot, after one cycle
    settings = case.settings(20.0)
    (push,) = settings.pushes
    assert settings.duration == pytest.approx(1.6 + 0.1 + 3.0)
    assert push.force == pytest.approx((0.0, 200.0), abs=1e-9)  # 90 deg: +y, left
    ticks = [k / settings.ik_rate for k in range(round(settings.duration * settings.ik_rate))]
    assert sum(push.active(t) for t in ticks) == 10
    assert case.settings(0.0).pushes == ()


def test_campaign_settings_are_validated():
    config = preset("talos_nominal")
    for field, value in (("directions", 0), ("phases", 0), ("push_duration", 0.0), ("resolution", -1.0)):
        with pytest.raises(ConfigError, match=f"pushes.{field}"):
            PushCampaign(**{field: value}).validate(config)
    with pytest.raises(ConfigError, match="control period"):
        PushCampaign(push_duration=0.105).validate(config)


@pytest.mark.parametrize(
    ("flag", "value"),
    [
        ("--directions", "0"),
        ("--phases", "0"),
        ("--push-duration", "0"),
        ("--resolution", "0"),
        ("--workers", "0"),
        ("--survive", "-1"),
    ],
)
def test_bad_input_exits_2_naming_the_flag(flag, value, capsys):
    assert main(["pushes", "--preset", "talos_nominal", flag, value]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and flag in err[0]


# ------------------------------------------------------------------------------------------- outputs


def _fake_result(tmp_path) -> PushCampaignResult:
    """A campaign of 2 directions x 2 phases, one of which failed, built without walking."""
    campaign = PushCampaign(directions=2, phases=2)
    config = preset("talos_nominal")
    directions, phases = campaign.grid(config)
    values = {(0.0, 0): 30.0, (0.0, 1): 25.0, (180.0, 0): 40.0}
    results = []
    for case in campaign.cases(config):
        value = values.get((case.direction_deg, case.phase.index))
        trials = () if value is None else (Trial(value, True), Trial(value + 1, False, "trunk tilt"))
        error = "RuntimeError: boom" if value is None else ""
        fell = None if value is None else value + 1
        reason = "" if value is None else "trunk tilt"
        results.append(
            PushResult(
                case.case_id,
                case.direction_deg,
                case.phase,
                case.push_time_s,
                value,
                fell,
                reason,
                2,
                trials,
                1.0,
                error,
            )
        )
    return PushCampaignResult(campaign, "talos", "abc", 3.2, directions, phases, tuple(results), None, 2, 9.0)


def test_table_json_csv_and_plot_of_a_campaign(tmp_path):
    result = _fake_result(tmp_path)
    assert result.worst_impulse_Ns == 25.0 and result.worst_per_direction() == [25.0, 40.0]
    text = table(result)
    assert "R switch" in text and "L switch" in text and "error" in text
    assert "worst: 25 N s, pushed 0 deg (forward), left support: double support (switch)" in text
    write_json(result, tmp_path / "pushes.json")
    data = json.loads((tmp_path / "pushes.json").read_text())
    assert data["worst_impulse_Ns"] == 25.0 and data["failures"] == 1
    assert {"direction_deg", "phase", "max_impulse_Ns", "fell_at_Ns"} <= set(data["cases"][0])
    assert data["settings"]["push_duration"] == 0.1 and data["settings"]["robot"] == "talos"
    write_csv(result, tmp_path / "pushes.csv")
    rows = list(csv.DictReader((tmp_path / "pushes.csv").open()))
    assert len(rows) == 4 and rows[3]["error"] == "RuntimeError: boom"
    wrote = write_png(result, tmp_path / "pushes.png")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert not wrote and not (tmp_path / "pushes.png").exists()
    else:
        assert wrote and (tmp_path / "pushes.png").stat().st_size > 10_000


def test_a_report_that_fails_midway_leaves_the_previous_file(tmp_path):
    """The reports are written atomically: a CSV that fails after its header leaves the file as it was
    and no temporary file."""
    from dataclasses import replace

    result = _fake_result(tmp_path)
    path = tmp_path / "pushes.csv"
    path.write_text("previous\n")
    broken = replace(result, results=(*result.results, "not a result"))
    with pytest.raises(TypeError):
        write_csv(broken, path)
    assert path.read_text() == "previous\n"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".partial")]


def test_a_case_that_raises_is_reported_and_the_campaign_goes_on(monkeypatch):
    def run(case):
        if case.direction_deg == 180.0:
            raise RuntimeError("no robot today")
        return PushResult(case.case_id, case.direction_deg, case.phase, case.push_time_s, 12.0, 13.0, "x", 1)

    monkeypatch.setattr(pushes, "run_push_case", run)
    result = pushes.run_campaign(
        preset("talos_nominal"), PushCampaign(directions=2, phases=1), baseline=False
    )
    assert [r.error for r in result.results] == ["", "RuntimeError: no robot today"]
    assert result.worst_impulse_Ns == 12.0


# --------------------------------------------------------------------------------- a real campaign


def test_a_tiny_campaign_in_mujoco(tmp_path, capsys):
    """2 directions x 1 phase on 2 workers, resolution 8 N s, 1 s of walking after the push: a table,
    the JSON with its keys, a push survived and one not survived with its reason."""
    out = tmp_path / "run"
    args = ["pushes", "--preset", "talos_nominal", "--directions", "2", "--phases", "1", "--resolution", "8"]
    args += ["--survive", "1", "--steady-cycles", "1", "--max-impulse", "128", "--workers", "2"]
    assert main([*args, "--out", str(out), "--cache-dir", str(tmp_path / "cache")]) == 0
    captured = capsys.readouterr()
    assert "direction [deg]" in captured.out and "180 (backward)" in captured.out
    assert "[2/2]" in captured.err
    data = json.loads((out / "pushes.json").read_text())
    assert {"worst_impulse_Ns", "cases", "settings"} <= set(data)
    assert data["baseline"]["survived"] is True
    assert len(data["cases"]) == 2
    for case in data["cases"]:
        assert {"direction_deg", "phase", "max_impulse_Ns", "fell_at_Ns", "fall_reason"} <= set(case)
        assert case["phase"]["label"] == "right support: double support (switch)"
        survived = [t for t in case["trials"] if t["survived"]]
        fell = [t for t in case["trials"] if not t["survived"]]
        assert survived and fell and all(t["reason"] for t in fell)
        assert case["fell_at_Ns"] - case["max_impulse_Ns"] <= 8.0
        assert case["fall_reason"] and "after the push" in case["fall_reason"]
    assert data["worst_impulse_Ns"] == min(c["max_impulse_Ns"] for c in data["cases"])
    assert (out / "pushes.csv").is_file()
    assert math.isfinite(data["seconds"])
