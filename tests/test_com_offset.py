"""The CoM offset observer: its estimate on LIPM trajectories, its latch, and a walk with a payload."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pytest

from humanoid_srf.params import talos
from humanoid_srf.params.spec import check_walkable
from humanoid_srf.walking.com_offset import ComOffsetObserver
from humanoid_srf.walking.loop import walk
from humanoid_srf.walking.metrics import WalkSummary
from humanoid_srf.walking.model_errors import ModelErrors
from humanoid_srf.walking.plant import RobotPlant
from humanoid_srf.walking.settings import WalkSettings

OMEGA, PERIOD = 3.4, 0.01
DELTA = np.array([0.007, -0.004])


def _lipm_walk(duration: float = 8.0) -> tuple[np.ndarray, np.ndarray]:
    """A CoM that walks at 0.3 m/s swaying 5 cm sideways, and the CoP (one per inner period) that moves
    it on the LIPM integrated by second differences: ``c_{k+1} - 2 c_k + c_{k-1} = T^2 w^2 (c_k - p_k)``."""
    t = np.arange(0.0, duration, PERIOD)
    com = np.stack([0.3 * t + 0.01 * np.sin(2 * np.pi * t / 0.8), 0.05 * np.sin(np.pi * t / 0.8)], axis=1)
    cop = com[1:-1] - (com[2:] - 2 * com[1:-1] + com[:-2]) / (PERIOD**2 * OMEGA**2)
    return com, cop


def test_the_estimate_is_the_offset_on_a_lipm_walk_once_three_periods_are_held() -> None:
    """The model CoM ``DELTA`` away from the CoM the CoP moves: from the third period on, the estimate
    is ``DELTA`` to rounding, though the CoP swings 5 cm around the CoM (the acceleration term)."""
    com, cop = _lipm_walk()
    observer = ComOffsetObserver(OMEGA, PERIOD, window=3.2)
    errors = [observer.update(com[k + 1] - DELTA, cop[k]) - DELTA for k in range(len(cop))]
    assert np.abs(errors[2:]).max() < 1e-12
    assert np.abs(errors[0]).max() > 1e-3  # the first period alone is read as standing: not exact


def test_standing_the_estimate_is_the_cop_less_the_model_com() -> None:
    observer = ComOffsetObserver(OMEGA, PERIOD, window=0.5)
    for _ in range(80):  # more than the window
        estimate = observer.update(np.array([0.1, 0.2, 0.88]), np.array([0.1, 0.2]) + DELTA)
    np.testing.assert_allclose(estimate, DELTA, atol=1e-15)


def test_without_the_acceleration_term_the_swing_would_bias_a_short_window() -> None:
    """A window that is not whole gait cycles sees the CoP's swing: the mean of ``p - c_m`` alone is
    centimetres off, the estimate (with the velocity change across the window) is not."""
    com, cop = _lipm_walk()
    observer = ComOffsetObserver(OMEGA, PERIOD, window=0.5)
    residual_means, errors = [], []
    for k in range(len(cop)):
        errors.append(observer.update(com[k + 1] - DELTA, cop[k]) - DELTA)
        window = slice(max(0, k - observer.length + 1), k + 1)
        residual_means.append(np.mean(cop[window] - (com[1:][window] - DELTA), axis=0) - DELTA)
    assert np.abs(residual_means[100:]).max() > 0.01
    assert np.abs(errors[100:]).max() < 1e-12


def test_the_applied_offset_changes_only_at_a_latch() -> None:
    observer = ComOffsetObserver(OMEGA, PERIOD, window=0.5)
    observer.update(np.zeros(2), DELTA)
    np.testing.assert_array_equal(observer.applied, np.zeros(2))  # nothing before the first latch
    observer.latch()
    np.testing.assert_array_equal(observer.applied, DELTA)
    observer.update(np.zeros(2), 3 * DELTA)
    np.testing.assert_array_equal(observer.applied, DELTA)
    assert not np.array_equal(observer.offset, DELTA)


def test_a_window_shorter_than_a_period_is_refused() -> None:
    with pytest.raises(ValueError, match="window"):
        ComOffsetObserver(OMEGA, PERIOD, window=0.005)


@pytest.mark.parametrize("window", [-1, 1.5, True, "4"])
def test_a_com_offset_window_that_is_not_a_whole_number_of_steps_is_refused(
    window: object, walk_tuning_refused: Callable[[str, object], None]
) -> None:
    walk_tuning_refused("com_offset_window", window)


def _true_offset(errors: ModelErrors) -> np.ndarray:
    """MuJoCo's CoM of the robot carrying the payload less the model's (the reference posture)."""
    plant = RobotPlant.load(check_walkable(talos()), 0.01, errors)
    model_com, _ = plant.sensors.com(plant.mj_data)
    return plant.mj_data.subtree_com[0][:2] - model_com[:2]


def test_with_a_payload_the_walk_estimates_its_offset_and_stays_closer_to_the_plan() -> None:
    """10 kg 10 cm in front of the torso: the observer finds the CoM's offset (MuJoCo's, to 3 mm), and
    the walk that plans the corrected CoM needs a smaller multiple of D, its x position errors between
    the switches (where the payload's drift shows) the smaller, than the one that takes the model's CoM
    for the robot's."""
    errors = ModelErrors(payload_mass=10.0, payload_offset=(0.1, 0.0, 0.1))
    true = _true_offset(errors)
    assert true[0] > 0.005
    settings = WalkSettings(duration=6.0, model_errors=errors)
    observed = walk(talos(), settings)
    unobserved = walk(talos(), dataclasses.replace(settings, com_offset_window=0))
    assert not observed.fell and not unobserved.fell
    np.testing.assert_allclose(observed.com_offset_m, true, atol=0.003)
    assert unobserved.com_offset_m == [0.0, 0.0]
    assert observed.disturbance_scale_needed < 0.9 * unobserved.disturbance_scale_needed

    def x_position_between_switches(summary: WalkSummary) -> float:
        return max(box["x"][0] for box in summary.disturbance_max_by_sample[1:])

    assert x_position_between_switches(observed) < 0.8 * x_position_between_switches(unobserved)
