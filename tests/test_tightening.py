"""Constraint tightening for a disturbance box (humanoid_srf.tightening) and the robust certificate it
makes hold by construction."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import tomllib

from humanoid_srf.constraints import build_constraints
from humanoid_srf.disturbance import DisturbanceBox, SampleBoxes
from humanoid_srf.feasibility import certify
from humanoid_srf.lipm import axis_dynamics, cop_row
from humanoid_srf.params import (
    TALOS_DISTURBANCE,
    ConfigError,
    config_from_dict,
    load_config,
    preset,
    to_toml,
)
from humanoid_srf.schedule import (
    Phase,
    Side,
    cycle_phases,
    is_switch,
    next_phase,
    stopping_phases,
    transition_sample,
)
from humanoid_srf.tightening import (
    DESIGN_FACTOR,
    RESPONSE_SAMPLES,
    disturbance_response,
    horizon_boxes,
    stage_margins,
    switch_samples,
    transition_boxes,
)
from humanoid_srf.walking.metrics import WalkMetrics


def test_the_response_starts_at_the_error_follows_the_dynamics_and_returns_to_zero():
    T, omega, n = 0.1, 3.4, 8
    L = disturbance_response(T, omega, n)
    A, B = axis_dynamics(T)
    assert L.shape == (3, n + 1, 3)
    for i in range(3):
        np.testing.assert_allclose(L[i, 0], np.eye(3)[i])
        np.testing.assert_allclose(L[i, -1], 0.0, atol=1e-9)
        for j in range(n):
            # delta_(j+1) - A delta_j must be B times some jerk: orthogonal to B's complement
            residual = L[i, j + 1] - A @ L[i, j]
            jerk = float(B.ravel() @ residual / (B.ravel() @ B.ravel()))
            np.testing.assert_allclose(residual, B.ravel() * jerk, atol=1e-9)
    with pytest.raises(ValueError, match="at least 3"):
        disturbance_response(T, omega, 2)


def _lag_supports(config, box: DisturbanceBox, row: np.ndarray) -> np.ndarray:
    """``h_box(a' R L_j)`` per lag j = 0..N and axis, from the response itself (N + 1, 2)."""
    mpc = config.mpc
    L = disturbance_response(mpc.sampling_time, config.robot.omega, min(RESPONSE_SAMPLES, mpc.horizon))
    per_lag = np.abs(L @ row).T @ box.vector.reshape(2, 3).T
    out = np.zeros((mpc.horizon + 1, 2))
    out[: len(per_lag)] = per_lag
    return out


def test_margins_start_at_zero_and_sample_1_pays_the_error_itself():
    config = preset("talos")
    phase = Phase(3, Side.RIGHT, config.mpc.steps)  # the transition into sample 1 is not a switch
    margins = stage_margins(config, phase)
    assert margins is not None and stage_margins(preset("talos_nominal"), phase) is None
    for table in (margins.cop, margins.com):
        assert table.shape == (config.mpc.horizon + 1, 2)
        np.testing.assert_array_equal(table[0], 0.0)
    # sample 1: the error itself, h_D(R w) = |c| h_c + |c''| h_a / omega^2 on the CoP row, for the
    # designed box (each axis times its design factor)
    omega = config.robot.omega
    h = TALOS_DISTURBANCE.designed().vector
    np.testing.assert_allclose(
        h, np.r_[1.01 * TALOS_DISTURBANCE.vector[:3], 1.6 * TALOS_DISTURBANCE.vector[3:]]
    )
    expected = [abs(cop_row(omega)[0]) @ h[:3], abs(cop_row(omega)[0]) @ h[3:]]
    np.testing.assert_allclose(margins.cop[1], expected)


def test_turned_transitions_pay_the_support_of_their_turned_box():
    """A row's margin sums each transition's part on the normal turned into that transition's frame:
    unturned it is ``|n| . mu_k``; a quarter turn of every frame swaps the axes."""
    config = preset("talos")
    margins = stage_margins(config, Phase(3, Side.RIGHT, config.mpc.steps))
    assert margins is not None
    k = 6
    np.testing.assert_allclose(margins.cop_parts.sum(axis=0), margins.cop, atol=1e-15)
    normals = np.array([[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]])
    straight = margins.row_margins("cop", k, normals)
    np.testing.assert_allclose(margins.row_margins("cop", k, normals, np.zeros(k)), straight)
    np.testing.assert_allclose(straight, np.abs(normals) @ margins.cop[k])
    quarter = margins.row_margins("com", k, normals, np.full(k, np.pi / 2))
    np.testing.assert_allclose(quarter, np.abs(normals[:, ::-1]) @ margins.com[k], atol=1e-15)
    # one transition turned: only its part moves, to |R(-theta) n|
    theta = np.zeros(k)
    theta[2] = 0.3
    c, s = np.cos(0.3), np.sin(0.3)
    turned_x = np.array([c, -s])  # R(-0.3) (1, 0)
    expected = margins.cop[k, 0] - margins.cop_parts[2, k, 0] + np.abs(turned_x) @ margins.cop_parts[2, k]
    assert margins.row_margins("cop", k, normals[:1], theta)[0] == pytest.approx(expected, abs=1e-15)


@pytest.mark.parametrize("walking", [True, False], ids=["walking", "stopping"])
def test_the_margins_shift_by_the_support_of_the_next_transitions_box(walking):
    """The design identity of the module docstring, at every phase of the cycle (and of a stop):
    ``mu_t(k + 1) = h_(D_1)(a' R L_k) + mu_(t+1)(k)``, ``D_1`` the box of the transition t -> t+1 (the
    switch box at a foot switch), so the tail of the plan at t plus the response meets t+1's rows."""
    config = preset("talos")
    mpc, omega = config.mpc, config.robot.omega
    phases = cycle_phases(mpc) if walking else stopping_phases(mpc)
    for phase in phases:
        following = next_phase(phase, mpc, walking)
        switch = is_switch(phase, following)
        assert switch_samples(phase, mpc)[0] is switch
        box = config.disturbance.designed().at_transition(switch)
        now, later = stage_margins(config, phase), stage_margins(config, following)
        for group, row in (("cop", cop_row(omega)[0]), ("com", np.array([1.0, 0.0, 0.0]))):
            h = _lag_supports(config, box, row)
            a, b = getattr(now, group), getattr(later, group)
            label = f"{phase.label()} {group}"
            np.testing.assert_allclose(a[1:-1], h[:-2] + b[:-2], atol=1e-15, err_msg=label)
            # sample N: at least that (a switch due there is undecided at t: the larger box is paid)
            assert np.all(a[-1] >= h[-2] + b[-2] - 1e-15), label


def test_a_switch_due_at_sample_n_is_undecided_and_pays_the_larger_box():
    config = preset("talos")
    mpc = config.mpc
    assert switch_samples(Phase(0, Side.RIGHT, 2), mpc)[-1] is None  # step 2 would start at N
    assert switch_samples(Phase(0, Side.RIGHT, 2), mpc)[7] is True  # step 1 lands at sample 8
    assert not any(switch_samples(Phase(0, Side.RIGHT, 0), mpc))  # standing: no switch
    boxes = transition_boxes(config.disturbance)
    either, ordinary, switch = boxes[None], boxes[False], boxes[True]
    assert np.all(either.vector >= ordinary.vector) and np.all(either.vector >= switch.vector)
    assert np.all((either.vector == ordinary.vector) | (either.vector == switch.vector))


def test_the_switch_box_is_paid_at_the_switches_only():
    """A switch box of its own tightens less than the smallest single box holding both boxes, which
    would pay the landing error at every sample."""
    config = preset("talos")
    phase = Phase(3, Side.RIGHT, config.mpc.steps)
    mixed = stage_margins(config, phase)
    joined = dataclasses.replace(transition_boxes(config.disturbance)[None], design=config.disturbance.design)
    uniform = stage_margins(config.with_disturbance(joined), phase)
    for group in ("cop", "com"):
        a, b = getattr(mixed, group), getattr(uniform, group)
        assert np.all(a <= b + 1e-15) and np.any(a < b - 1e-4), group


def test_tightening_moves_only_the_cop_and_com_offsets_by_the_margins():
    robust = preset("talos")
    nominal = preset("talos_nominal").replace_mpc(terminal=robust.mpc.terminal)
    phase = Phase(3, Side.RIGHT, robust.mpc.steps)
    margins = stage_margins(robust, phase)
    a, b = build_constraints(nominal, phase), build_constraints(robust, phase)
    np.testing.assert_array_equal(a.E, b.E)
    np.testing.assert_array_equal(a.F, b.F)
    np.testing.assert_array_equal(a.d_eq, b.d_eq)
    for r, (group, k) in enumerate(zip(a.groups, a.samples, strict=True)):
        normal = np.array([a.E[r, 0], a.E[r, 3]])  # the region's normal (the position columns)
        if group == "step":
            assert a.d[r] == b.d[r]
        else:
            expected = margins.row_margins(group, k, normal[None, :])[0]
            assert a.d[r] - b.d[r] == pytest.approx(expected, abs=1e-15)


def test_the_tightened_mpc_is_robustly_certified_and_the_nominal_one_is_not():
    """The design of the module docstring: robust SRF for D holds with the tightening (radius just
    below DESIGN_FACTOR: the margins are as large as needed for that box, less what the capture-point
    terminal set (13), which is not invariant, takes at the lateral binding phase) and fails without
    it (a vertex on the boundary of X)."""
    robust = certify(preset("talos"), disturbance=TALOS_DISTURBANCE)
    assert robust.holds and robust.robust_holds
    assert 1.005 < robust.disturbance_radius <= DESIGN_FACTOR + 1e-9
    phase = [Phase(0, Side.RIGHT, 2)]
    nominal = certify(preset("talos_nominal"), disturbance=TALOS_DISTURBANCE, phases=phase)
    assert nominal.holds and nominal.robust_holds is False
    assert nominal.disturbance_radius < 1e-3


def test_the_disturbance_table_round_trips_and_bad_values_name_their_field():
    config = preset("talos")
    data = tomllib.loads(to_toml(config))
    assert config_from_dict(data) == config
    del data["disturbance"]
    assert config_from_dict(data).disturbance == DisturbanceBox()  # absent: the nominal D = 0
    data["disturbance"] = {"x": [0.001, 0.01, 0.0], "y": [0.001, -0.01, 0.0]}
    with pytest.raises(ConfigError, match=r"disturbance\.y.*>= 0"):
        config_from_dict(data)
    data["disturbance"] = {"x": [0.001, 0.01], "y": [0.0, 0.0, 0.0]}
    with pytest.raises(ConfigError, match=r"disturbance\.x.*3 half-widths"):
        config_from_dict(data)


def test_the_design_factor_round_trips_defaults_to_1_01_and_its_bad_values_name_their_field():
    """``[disturbance] design``: a factor per axis on the box the tightening is designed for; absent,
    1.01 each (and not hashed, so a box without it keeps its certificate); below 1 refused."""
    config = preset("talos")
    data = tomllib.loads(to_toml(config))
    assert data["disturbance"]["design"] == [1.01, 1.6]
    assert config_from_dict(data) == config
    del data["disturbance"]["design"], data["disturbance"]["switch"]["design"]
    plain = config_from_dict(data)
    assert plain.disturbance.design == (DESIGN_FACTOR, DESIGN_FACTOR)
    assert plain.certificate_hash() != config.certificate_hash()
    assert "design" not in plain.to_dict()["disturbance"]
    for bad, reason in (([0.9, 1.2], ">= 1"), ([1.1], "2 factors"), ("x", "2 factors")):
        data["disturbance"]["design"] = bad
        with pytest.raises(ConfigError, match=rf"disturbance\.design.*{reason}"):
            config_from_dict(data)


def test_a_default_design_written_against_a_designed_base_reads_back_as_the_default():
    """A file that names ``base = "talos"`` (designed 1.01 x 1.6) and leaves ``design`` out
    would read back with the base's design: the default is written out there, on both boxes."""
    config = preset("talos")
    box = dataclasses.replace(
        config.disturbance,
        design=(DESIGN_FACTOR, DESIGN_FACTOR),
        switch=dataclasses.replace(config.disturbance.switch, design=(DESIGN_FACTOR, DESIGN_FACTOR)),
    )
    plain = config.with_disturbance(box)
    data = tomllib.loads(to_toml(plain, base="talos"))
    assert data["disturbance"]["design"] == data["disturbance"]["switch"]["design"] == [DESIGN_FACTOR] * 2
    assert config_from_dict(data) == plain
    assert "design" not in tomllib.loads(to_toml(plain))["disturbance"]  # no base: left out, the default


def test_the_switch_box_round_trips_is_optional_and_its_bad_values_name_their_field():
    config = preset("talos")
    data = tomllib.loads(to_toml(config))
    assert data["disturbance"]["switch"] == {
        "x": [0.0085, 0.0055, 0.0],
        "y": [0.0095, 0.0055, 0.0],
        "design": [1.01, 1.26],
    }
    del data["disturbance"]["switch"]
    single = config_from_dict(data).disturbance
    assert single.switch is None and single.at_transition(True) == single.at_transition(False)
    data["disturbance"]["switch"] = {"x": [0.01, 0.03, 0.0], "y": [0.003, float("nan"), 0.0]}
    with pytest.raises(ConfigError, match=r"disturbance\.switch\.y.*finite"):
        config_from_dict(data)
    data["disturbance"]["switch"] = {"x": [0.01, 0.03, 0.0]}
    with pytest.raises(ConfigError, match=r"disturbance\.switch\.y.*missing"):
        config_from_dict(data)
    data["disturbance"]["switch"] = {"x": [0.0] * 3, "y": [0.0] * 3, "z": [0.0] * 3}
    with pytest.raises(ConfigError, match=r"disturbance\.switch\.z.*unknown key"):
        config_from_dict(data)
    with pytest.raises(ValueError, match="switch box of its own"):
        DisturbanceBox(switch=DisturbanceBox(switch=DisturbanceBox()))


def test_the_robust_check_of_a_switch_uses_the_switch_box():
    """At a foot switch the corners are those of the switch box (its x position 8.5 mm against D's
    5.5 mm), elsewhere those of D; the certified radius scales both."""
    config = preset("talos")
    switch, ordinary = Phase(7, Side.RIGHT, 2), Phase(3, Side.RIGHT, 2)
    cert = certify(config, disturbance=config.disturbance, phases=[switch, ordinary], proof="vertices")
    boxes = {t.phase.label(): t.robust.box for t in cert.transitions}
    assert boxes[switch.label()] == config.disturbance.at_transition(True)
    assert boxes[ordinary.label()] == config.disturbance.at_transition(False)
    corners = next(t for t in cert.transitions if t.phase == switch).robust.blocks[0].corners
    assert np.max(np.abs(corners[:, 0])) == pytest.approx(config.disturbance.switch.x[0]) == 0.0085
    assert DisturbanceBox.parse("c=0.001").scaled(2.0).switch is None
    assert config.disturbance.scaled(2.0).switch == config.disturbance.switch.scaled(2.0)


def test_the_walk_counts_the_samples_whose_error_left_the_box_of_their_transition():
    metrics = WalkMetrics(disturbance=TALOS_DISTURBANCE)
    inside = TALOS_DISTURBANCE.vector * 0.5
    switch = TALOS_DISTURBANCE.switch
    assert switch is not None and switch.x[0] > TALOS_DISTURBANCE.x[0]
    outside = inside.copy()
    outside[4] = 2 * max(TALOS_DISTURBANCE.y[1], switch.y[1])  # y velocity outside both boxes
    landing = inside.copy()
    landing[0] = (TALOS_DISTURBANCE.x[0] + switch.x[0]) / 2  # x position outside D, inside the switch box
    for w in (inside, -inside, outside, None):
        metrics.record_one_step_error(w, standing=False)
    metrics.record_one_step_error(landing, standing=False, switch=True)
    metrics.record_one_step_error(outside, standing=True)  # the stand-still is not counted
    assert metrics.samples_outside_disturbance() == 1
    metrics.record_one_step_error(landing, standing=False)  # the same error away from a switch
    assert metrics.samples_outside_disturbance() == 2


def test_a_walk_certified_for_a_box_without_acceleration_errors_plans_from_the_plans_acceleration():
    """With a non-zero D whose c'' half-widths are 0 the loop takes none of the CoP-implied
    acceleration (the one-step error's c'' coordinate is then 0, inside D); the nominal D = 0 keeps
    the default share; a given share is used as given."""
    from humanoid_srf.walking.settings import MEASURED_ACCELERATION, WalkSettings

    assert WalkSettings().acceleration_share(preset("talos")) == 0.0
    assert WalkSettings().acceleration_share(preset("talos_nominal")) == MEASURED_ACCELERATION
    with_acceleration = preset("talos_nominal").with_disturbance(DisturbanceBox.uniform(0.001, 0.01, 0.1))
    assert WalkSettings().acceleration_share(with_acceleration) == MEASURED_ACCELERATION
    assert WalkSettings(measured_acceleration=0.3).acceleration_share(preset("talos")) == 0.3


def _sample_box_config():
    """talos with a box per sample of the step: large around the switch, small mid-step."""
    config = preset("talos")
    P = config.mpc.samples_per_step
    x = tuple((0.004 if s == 0 else 0.001, 0.02 if s in (0, 1, 5) else 0.012, 0.0) for s in range(P))
    y = tuple((0.005 if s == 0 else 0.001, 0.025 if s in (0, 1, P - 1) else 0.008, 0.0) for s in range(P))
    box = DisturbanceBox((0.001, 0.02, 0.0), (0.001, 0.02, 0.0), by_sample=SampleBoxes(x, y))
    return config.with_disturbance(box)


@pytest.mark.parametrize("walking", [True, False], ids=["walking", "stopping"])
def test_boxes_per_sample_keep_the_margins_shift_sound(walking):
    """With a box per sample, ``mu_t(k + 1) >= h_(D_1)(a' R L_k) + mu_(t+1)(k)`` at every phase (the
    box of t -> t+1 that of the sample it leads into, the standing box when it leaves the robot
    standing), with equality while no stop could have the robot standing."""
    config = _sample_box_config()
    mpc, omega = config.mpc, config.robot.omega
    designed = config.disturbance.designed()
    for phase in cycle_phases(mpc) if walking else stopping_phases(mpc):
        following = next_phase(phase, mpc, walking)
        box = designed.at_sample(*transition_sample(phase, following))
        now, later = stage_margins(config, phase), stage_margins(config, following)
        for group, row in (("cop", cop_row(omega)[0]), ("com", np.array([1.0, 0.0, 0.0]))):
            h = _lag_supports(config, box, row)
            a, b = getattr(now, group), getattr(later, group)
            assert np.all(a[1:] >= h[:-1] + b[:-1] - 1e-15), f"{phase.label()} {group}"
    phase = Phase(3, Side.RIGHT, mpc.steps)
    boxes = horizon_boxes(phase, mpc, config.disturbance)
    assert boxes[0] == config.disturbance.by_sample.box(4)  # the transition into sample 4
    assert boxes[4] == config.disturbance.by_sample.box(0)  # into sample 0: the foot switch


def test_the_robust_check_uses_the_box_of_the_sample_a_transition_leads_into():
    config = _sample_box_config()
    switch, ordinary = Phase(7, Side.RIGHT, 2), Phase(3, Side.RIGHT, 2)
    cert = certify(config, disturbance=config.disturbance, phases=[switch, ordinary], proof="vertices")
    boxes = {t.phase.label(): t.robust.box for t in cert.transitions}
    assert boxes[switch.label()] == config.disturbance.by_sample.box(0)
    assert boxes[ordinary.label()] == config.disturbance.by_sample.box(4)


def test_boxes_per_sample_round_trip_and_bad_rows_name_their_field():
    config = _sample_box_config()
    data = tomllib.loads(to_toml(config))
    assert len(data["disturbance"]["by_sample"]["x"]) == config.mpc.samples_per_step
    assert config_from_dict(data) == config
    assert config.parameter_hash() != preset("talos").parameter_hash()
    data["disturbance"]["by_sample"]["y"] = data["disturbance"]["by_sample"]["y"][:-1]
    with pytest.raises(ConfigError, match=r"disturbance\.by_sample.*as many rows"):
        config_from_dict(data)
    data["disturbance"]["by_sample"]["x"] = data["disturbance"]["by_sample"]["x"][:-1]
    with pytest.raises(ConfigError, match=r"disturbance\.by_sample.*one row per sample of the step \(8"):
        config_from_dict(data)
    data["disturbance"]["by_sample"]["x"][2] = [0.001, -0.01, 0.0]
    with pytest.raises(ConfigError, match=r"disturbance\.by_sample\.x\[2\].*>= 0"):
        config_from_dict(data)
    data = tomllib.loads(to_toml(config))
    data["disturbance"]["switch"] = {"x": [0.001, 0.01, 0.0], "y": [0.001, 0.01, 0.0]}
    with pytest.raises(ConfigError, match=r"disturbance\.switch.*one or the other"):
        config_from_dict(data)


def test_the_box_per_sample_of_the_certificate_page_is_robustly_certified():
    """``tests/data/talos_by_sample.toml`` (``docs/robust.md``, A box per sample of the step):
    robust SRF at every transition of the cycle and of a stop, radius at least 1."""
    config = load_config(Path(__file__).parent / "data" / "talos_by_sample.toml")
    assert config.disturbance.by_sample is not None and config.disturbance.switch is None
    cert = certify(config, disturbance=config.disturbance, stopping=True)
    assert cert.holds and cert.robust_holds and cert.disturbance_radius >= 1.0
