"""Constraint tightening for a disturbance box (humanoid_srf.tightening) and the robust certificate it
makes hold by construction."""

from __future__ import annotations

import numpy as np
import pytest
import tomllib

from humanoid_srf.constraints import build_constraints
from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.feasibility import certify
from humanoid_srf.lipm import axis_dynamics, cop_row
from humanoid_srf.params import (
    TALOS_DISTURBANCE,
    ConfigError,
    config_from_dict,
    preset,
    to_toml,
)
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.tightening import RESPONSE_SAMPLES, disturbance_response, stage_margins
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


def test_margins_start_at_zero_grow_and_stop_growing_after_the_response():
    config = preset("talos_robust")
    margins = stage_margins(config)
    assert margins is not None and stage_margins(preset("talos")) is None
    for table in (margins.cop, margins.com):
        assert table.shape == (config.mpc.horizon + 1, 2)
        np.testing.assert_array_equal(table[0], 0.0)
        assert np.all(np.diff(table, axis=0) >= -1e-15)
        np.testing.assert_allclose(table[RESPONSE_SAMPLES + 1 :] - table[RESPONSE_SAMPLES + 1], 0.0)
    # sample 1: the error itself, h_D(R w) = |c| h_c + |c''| h_a / omega^2 on the CoP row
    omega = config.robot.omega
    h = TALOS_DISTURBANCE.vector
    expected = [abs(cop_row(omega)[0]) @ h[:3], abs(cop_row(omega)[0]) @ h[3:]]
    np.testing.assert_allclose(margins.cop[1], expected)


def test_tightening_moves_only_the_cop_and_com_offsets_by_the_margins():
    nominal, robust = preset("talos"), preset("talos_robust")
    margins = stage_margins(robust)
    phase = Phase(3, Side.RIGHT, robust.mpc.steps)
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
    """The design of the module docstring: robust SRF for D holds with the tightening (radius 1: the
    margins are exactly as large as needed) and fails without it (a vertex on the boundary of X)."""
    robust = certify(preset("talos_robust"), disturbance=TALOS_DISTURBANCE)
    assert robust.holds and robust.robust_holds
    assert robust.disturbance_radius == pytest.approx(1.0, abs=1e-5)
    phase = [Phase(0, Side.RIGHT, 2)]
    nominal = certify(preset("talos"), disturbance=TALOS_DISTURBANCE, phases=phase)
    assert nominal.holds and nominal.robust_holds is False
    assert nominal.disturbance_radius < 1e-3


def test_the_disturbance_table_round_trips_and_bad_values_name_their_field():
    config = preset("talos_robust")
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


def test_the_walk_counts_the_samples_whose_error_left_the_box():
    metrics = WalkMetrics(disturbance=TALOS_DISTURBANCE.vector)
    inside = TALOS_DISTURBANCE.vector * 0.5
    outside = inside.copy()
    outside[4] = 0.01  # y velocity error of 1 cm/s > 6 mm/s
    for w in (inside, -inside, outside, None):
        metrics.record_one_step_error(w, standing=False)
    metrics.record_one_step_error(outside, standing=True)  # the stand-still is not counted
    assert metrics.outside_disturbance() == 1


def test_a_walk_certified_for_a_box_without_acceleration_errors_plans_from_the_plans_acceleration():
    """With a non-zero D whose c'' half-widths are 0 the loop takes none of the CoP-implied
    acceleration (the one-step error's c'' coordinate is then 0, inside D); the nominal D = 0 keeps
    the default share; a given share is used as given."""
    from humanoid_srf.walking.settings import MEASURED_ACCELERATION, WalkSettings

    assert WalkSettings().acceleration_share(preset("talos_robust")) == 0.0
    assert WalkSettings().acceleration_share(preset("talos")) == MEASURED_ACCELERATION
    with_acceleration = preset("talos").with_disturbance(DisturbanceBox.uniform(0.001, 0.01, 0.1))
    assert WalkSettings().acceleration_share(with_acceleration) == MEASURED_ACCELERATION
    assert WalkSettings(measured_acceleration=0.3).acceleration_share(preset("talos_robust")) == 0.3
