"""The whole body's angular momentum and its ZMP shift (humanoid_srf.walking.momentum)."""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin
import pytest

from humanoid_srf.params import GRAVITY, builtin_spec
from humanoid_srf.robot.model import load_robot_model
from humanoid_srf.walking.momentum import AngularMomentumFeedforward, zmp_shift
from humanoid_srf.walking.stabilizer import Stabilizer, StabilizerGains


@pytest.fixture(scope="module")
def robot():
    return load_robot_model(builtin_spec("talos"))


def _joint_motion(robot, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A joint velocity and acceleration (the base still) of the legs and arms, seeded."""
    rng = np.random.default_rng(seed)
    v0, a = np.zeros(robot.nv), np.zeros(robot.nv)
    v0[6:] = rng.uniform(-0.5, 0.5, robot.nv - 6)
    a[6:] = rng.uniform(-2.0, 2.0, robot.nv - 6)
    return v0, a


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_momentum_rate_matches_pinocchio_s_time_variation(robot, seed: int) -> None:
    """Joints moving at constant acceleration from the reference posture: the rate the feedforward
    differentiates from successive configurations is Pinocchio's analytic dh_g/dt (angular part) at
    the middle of the two periods it spans, to O(dt) (the momentum of a period is taken at its end
    configuration)."""
    v0, a = _joint_motion(robot, seed)
    dt, model = 1e-3, robot.model
    feedforward = AngularMomentumFeedforward(model, dt)
    q = [pin.integrate(model, robot.q_ref, v0 * t + 0.5 * a * t * t) for t in dt * np.arange(4)]
    for previous, current in itertools.pairwise(q):
        feedforward.update(previous, current)
    t_mid = 2.0 * dt  # the rate of periods [dt, 2dt] and [2dt, 3dt]: the velocity at 1.5 dt and 2.5 dt
    v_mid = v0 + a * t_mid
    q_mid = pin.integrate(model, robot.q_ref, v0 * t_mid + 0.5 * a * t_mid**2)
    analytic = pin.computeCentroidalMomentumTimeVariation(model, model.createData(), q_mid, v_mid, a)
    expected = analytic.angular
    assert np.linalg.norm(expected) > 1.0  # a real rate [N m], not a trivial zero
    assert np.allclose(feedforward.rate, expected, rtol=1e-2, atol=1e-2)


def test_the_shift_is_the_moment_balance_about_the_zmp(robot) -> None:
    """``p = p_ref + (-L'_y, L'_x) / (m g)``: a pitch-up rate (L'_y > 0, the legs swinging forward
    under the CoM) moves the ZMP back; a roll rate L'_x > 0 moves it left."""
    mass = robot.mass
    shift = zmp_shift(np.array([0.0, 9.0, 0.0]), mass)
    assert shift[0] == pytest.approx(-9.0 / (mass * GRAVITY)) and shift[1] == 0.0
    shift = zmp_shift(np.array([4.0, 0.0, 5.0]), mass)
    assert shift[1] == pytest.approx(4.0 / (mass * GRAVITY)) and shift[0] == 0.0


def test_no_share_no_shift_and_the_filter_lags(robot) -> None:
    v0, a = _joint_motion(robot, 3)
    dt, model = 0.01, robot.model
    q = [pin.integrate(model, robot.q_ref, v0 * t + 0.5 * a * t * t) for t in dt * np.arange(3)]
    none = AngularMomentumFeedforward(model, dt, share=0.0)
    plain = AngularMomentumFeedforward(model, dt)
    filtered = AngularMomentumFeedforward(model, dt, time_constant=0.02)
    for ff in (none, plain, filtered):
        for previous, current in itertools.pairwise(q):
            ff.update(previous, current)
    assert np.all(none.shift == 0.0) and np.any(plain.shift != 0.0)
    # One period of a first-order filter from rest: dt / (tau + dt) of the raw rate.
    assert np.allclose(filtered.rate, plain.rate * dt / (0.02 + dt))


def test_the_stabilizer_tracks_the_shifted_zmp() -> None:
    """The desired ZMP moves by the shift (inside the polygon, the DCM on its reference)."""
    from tests.test_stabilizer import _measurement  # the helper that builds a measurement

    omega = 3.4
    state = np.array([0.0, 0.1, 0.0, 0.05, 0.0, 0.0])
    polygon = np.array([[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]])
    measurement = _measurement(com=(0.0, 0.05), velocity=(0.1, 0.0))
    outputs = []
    for shift in (None, np.array([0.02, -0.01])):
        stabilizer = Stabilizer(StabilizerGains(), omega, 0.01, builtin_spec("talos").sole.half_size)
        outputs.append(stabilizer.update(state, measurement, polygon, zmp_shift=shift))
    plain, shifted = outputs
    assert np.allclose(shifted.zmp_desired - plain.zmp_desired, [0.02, -0.01])
    assert np.allclose(shifted.zmp_tracked, plain.zmp_reference + np.array([0.02, -0.01]))
