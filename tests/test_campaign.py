"""The Monte Carlo campaign (``humanoid-srf campaign``) and the model errors it draws."""

from __future__ import annotations

import json
import shlex

import mujoco
import numpy as np
import pytest

from humanoid_srf.campaigns import montecarlo as mc
from humanoid_srf.cli import main
from humanoid_srf.params import ConfigError, builtin_spec, preset
from humanoid_srf.walking.model_errors import FRICTION_GEOMS, ModelErrors
from humanoid_srf.walking.settings import WalkSettings

CASES = ["--cases", "6", "--duration", "2", "--seed", "7", "--pushes"]
#: Summary figures compared between runs, to 1e-5 (the walk repeats to ~1e-7 m).
FIGURES = ("distance_m", "lateral_m", "max_com_error_m", "cop_tracking_median_m")


def _rows(path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def _essence(row: dict) -> tuple:
    s = row["summary"]
    return row["case_id"], row["parameters"], row["fell"], row["fall_reason"], s["steps"], s["duration_s"]


def _same(a: dict, b: dict) -> None:
    """Same case, same outcome, same figures up to the walk's run-to-run noise (not rounding: a value
    next to a rounding boundary flips)."""
    assert _essence(a) == _essence(b)
    for key in FIGURES:
        assert a["summary"][key] == pytest.approx(b["summary"][key], abs=1e-5), key


@pytest.fixture(scope="module")
def campaigns(tmp_path_factory, certificate_cache):
    """The same 6 cases through 1 and through 2 workers (one certificate, cached)."""
    root = tmp_path_factory.mktemp("campaign")
    cache = ["--cache-dir", str(certificate_cache)]
    for workers in (1, 2):
        code = main(
            ["campaign", *CASES, "--workers", str(workers), "--out", str(root / f"w{workers}"), *cache]
        )
        assert code == 0
    return root, cache


def test_one_and_two_workers_give_the_same_rows(campaigns):
    root, _ = campaigns
    one, two = _rows(root / "w1" / mc.ROWS), _rows(root / "w2" / mc.ROWS)
    assert len(one) == len(two) == 6
    for a, b in zip(sorted(one, key=_essence), sorted(two, key=_essence), strict=True):
        _same(a, b)
    assert all(row["parameters"]["pushes"] for row in one)  # --pushes draws one push per case
    summaries = [json.loads((root / w / mc.SUMMARY).read_text()) for w in ("w1", "w2")]
    for key in ("cases", "falls", "fall_rate", "wilson95"):
        assert summaries[0][key] == summaries[1][key]
    assert summaries[0]["cases"] == 6 and len(summaries[0]["worst"]) == 5
    assert set(summaries[0]["per_factor"]) == {*mc.FACTORS, "latency"}
    assert sum(b["cases"] for b in summaries[0]["per_factor"]["friction"]) == 6


def test_cases_are_drawn_from_the_seed_and_index_alone():
    config = preset("talos_nominal")
    from humanoid_srf.envelope import command_envelope

    envelope = command_envelope(config)
    assert mc.draw_case(config, envelope, 7, 3, 2.0, True) == mc.draw_cases(config, 4, 7, 2.0, True)[3]
    assert mc.draw_case(config, envelope, 7, 3, 2.0, True) != mc.draw_case(config, envelope, 8, 3, 2.0, True)
    errors = [mc.draw_case(config, envelope, 0, i, 2.0, False).model_errors for i in range(30)]
    assert all(0 <= e.payload_mass <= 10 and 0.4 <= e.friction <= 1.0 for e in errors)
    assert all(0.9 <= e.mass_scale <= 1.1 and 0.8 <= e.gain_scale <= 1.2 for e in errors)
    assert {e.latency for e in errors} == {False, True}


def test_a_replay_command_walks_the_case_again(campaigns, tmp_path):
    root, cache = campaigns
    summary = json.loads((root / "w1" / mc.SUMMARY).read_text())
    worst = summary["worst"][0]
    argv = shlex.split(worst["replay"])
    assert argv[:2] == ["humanoid-srf", "walk"]
    out = tmp_path / "replay.json"
    code = main([*argv[1:], *cache, "--summary", str(out)])
    row = next(r for r in _rows(root / "w1" / mc.ROWS) if r["case_id"] == worst["case_id"])
    assert code == (1 if row["fell"] else 0)
    replayed = json.loads(out.read_text())
    _same(row | {"summary": replayed}, row)


def test_resume_runs_only_the_missing_cases(campaigns, capsys):
    root, cache = campaigns
    out = root / "w1"
    before = (out / mc.ROWS).read_text()
    assert main(["campaign", *CASES, "--workers", "1", "--out", str(out), *cache]) == 2  # no --resume
    args = ["campaign", "--cases", "7", "--duration", "2", "--seed", "7", "--pushes", "--out", str(out)]
    assert main([*args, "--resume", "--workers", "1", *cache]) == 0
    err = capsys.readouterr().err
    assert "1 to run" in err and "[1/1] c00006" in err
    after = (out / mc.ROWS).read_text()
    assert after.startswith(before)  # finished rows untouched, nothing run twice
    assert [r["case_id"] for r in _rows(out / mc.ROWS)] == [mc.case_id(i) for i in range(7)]
    assert main([*args, "--seed", "8", "--resume", *cache]) == 2  # another campaign in the directory


def test_a_torn_last_row_is_dropped(tmp_path):
    path = tmp_path / mc.ROWS
    path.write_text('{"case_id": "c00000", "error": "boom"}\n{"case_id": "c000')
    rows = mc.read_rows(path)
    assert list(rows.by_id) == ["c00000"]
    assert rows.dropped == ["line 2: not JSON (column 13: Unterminated string starting at); cut short"]
    mc.keep_valid_rows(path, rows)
    assert path.read_text() == '{"case_id": "c00000", "error": "boom"}\n'
    path.write_text('{"case_id": "c00000", "error": "boom"}\n{"case_id": "c00001", "error": "boom"}')
    rows = mc.read_rows(path)  # a whole last row without its end of line: kept, the end of line added
    assert list(rows.by_id) == ["c00000", "c00001"] and not rows.dropped
    mc.keep_valid_rows(path, rows)
    assert path.read_text().endswith('"boom"}\n') and len(path.read_text().splitlines()) == 2


def test_wilson_interval_by_hand():
    low, high = mc.wilson(0, 3)
    assert low == 0.0 and high == pytest.approx(1.959964**2 / (3 + 1.959964**2))
    assert mc.wilson(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)  # the textbook 5/10
    assert mc.wilson(1, 10) == pytest.approx((0.0179, 0.4042), abs=1e-4)
    assert mc.wilson(0, 0) == (0.0, 1.0)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("payload_mass", -1.0),
        ("payload_mass", float("nan")),
        ("payload_offset", (0.0, 0.0)),
        ("payload_offset", (0.0, 0.0, 5.0)),
        ("payload_body", "head"),
        ("mass_scale", 0.0),
        ("friction", -0.1),
        ("gain_scale", float("inf")),
        ("velocity_noise", -0.01),
        ("noise_seed", -1),
        ("latency", 1),
    ],
)
def test_model_errors_are_validated_naming_the_field(field, value):
    errors = ModelErrors(**{field: value})
    with pytest.raises(ConfigError) as raised:
        WalkSettings(model_errors=errors).validate(preset("talos_nominal"))
    assert raised.value.field == f"walk.model_errors.{field}"


def test_a_bad_model_error_flag_exits_2_naming_it(capsys):
    assert main(["walk", "--friction", "-1", "--duration", "1"]) == 2
    assert "--friction" in capsys.readouterr().err


def test_model_errors_act_on_the_plant():
    from humanoid_srf.walking.plant import RobotPlant

    def stand(errors):
        plant = RobotPlant.load(builtin_spec("talos"), 0.01, errors)
        q = plant.robot.q_ref
        for _ in range(30):
            plant.actuate(q, q)
        return plant, plant.sensors.contacts(plant.mj_data).normal_force

    nominal, force = stand(None)
    heavy, heavy_force = stand(ModelErrors(payload_mass=10.0, payload_offset=(0.0, 0.0, 0.2)))
    assert heavy_force - force == pytest.approx(10.0 * 9.81, rel=0.05)  # the floor carries the payload
    assert heavy.mj_model.body_subtreemass[1] == pytest.approx(nominal.mj_model.body_subtreemass[1] + 10.0)
    tuned, _ = stand(ModelErrors(friction=0.5, gain_scale=0.8, mass_scale=1.1))
    for name in FRICTION_GEOMS:
        assert (
            tuned.mj_model.geom_friction[mujoco.mj_name2id(tuned.mj_model, mujoco.mjtObj.mjOBJ_GEOM, name), 0]
            == 0.5
        )
    kp, kv = tuned.mj_model.actuator_gainprm[:, 0], -tuned.mj_model.actuator_biasprm[:, 2]
    nominal_kp, nominal_kv = nominal.mj_model.actuator_gainprm[:, 0], -nominal.mj_model.actuator_biasprm[:, 2]
    np.testing.assert_allclose(kp, 0.8 * nominal_kp)
    np.testing.assert_allclose(kv / kp, nominal_kv / nominal_kp)  # the ratio the MJCF chose is kept
    np.testing.assert_allclose(-tuned.mj_model.actuator_biasprm[:, 1], kp)
    assert tuned.mj_model.body_mass.sum() == pytest.approx(1.1 * nominal.mj_model.body_mass.sum())


def test_velocity_noise_is_seeded_and_latency_delays_the_measurement():
    from humanoid_srf.walking.controller import WalkingController
    from humanoid_srf.walking.estimator import StateEstimator
    from humanoid_srf.walking.plant import RobotPlant

    plant = RobotPlant.load(builtin_spec("talos"), 0.01)
    clean = StateEstimator(plant.sensors).measure(plant.mj_data).com_velocity
    noisy = [StateEstimator(plant.sensors, 0.05, 3).measure(plant.mj_data).com_velocity for _ in range(2)]
    np.testing.assert_array_equal(noisy[0], noisy[1])
    assert np.abs(noisy[0][:2] - clean[:2]).max() > 1e-4 and noisy[0][2] == clean[2]
    config = preset("talos_nominal")
    late = WalkingController(
        config,
        WalkSettings(model_errors=ModelErrors(latency=True)),
        RobotPlant.load(builtin_spec("talos"), 0.01),
    )
    now = WalkingController(config, WalkSettings(), RobotPlant.load(builtin_spec("talos"), 0.01))
    for controller in (late, now):
        seen = []
        for tick in range(3):
            controller._actuate(
                controller.tracker.weight_shift_targets(tick, controller.plant.robot.com(controller.q))
            )
            seen.append(controller.measurement.com.copy())
        controller.seen = seen
    np.testing.assert_allclose(late.seen[1], now.seen[0], atol=1e-9)
    np.testing.assert_allclose(late.seen[2], now.seen[1], atol=1e-9)
