"""The ZMP stabilizer (humanoid_srf.walking.stabilizer) on hand-made measurements, without MuJoCo."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_srf.lipm import state_capture_point, state_cop
from humanoid_srf.walking.estimator import Measurement
from humanoid_srf.walking.geometry import clamp_to_polygon, outside_distance, sole_rectangle
from humanoid_srf.walking.sensing import ContactState, FootContact
from humanoid_srf.walking.stabilizer import Stabilizer, StabilizerGains, desired_force_difference

OMEGA = np.sqrt(9.81 / 0.85)
#: Talos's sole box, half length and half width [m].
HALF_SOLE = (0.1104, 0.0672)
SOLE = sole_rectangle(np.zeros(2), 0.11, 0.067)


def _measurement(com=(0.0, 0.0), velocity=(0.0, 0.0), cop=(0.0, 0.0), contacts=None) -> Measurement:
    """Single support on the left sole (at the origin; the right one at y = -0.2 m), Talos's soles."""
    if contacts is None:
        contacts = ContactState(np.array(cop, dtype=float), 900.0, True, False, ())
    position, rate = np.r_[com, 0.85], np.r_[velocity, 0.0]
    feet = (np.zeros(2), np.array([0.0, -0.2]))
    return Measurement(position, rate, *feet, contacts, 0.95, 0.0, sole_half_size=HALF_SOLE)


def _reference(c=(0.0, 0.0), v=(0.0, 0.0), a=(0.0, 0.0)) -> np.ndarray:
    return np.array([c[0], v[0], a[0], c[1], v[1], a[1]])


def test_clamp_to_polygon() -> None:
    np.testing.assert_array_equal(clamp_to_polygon(np.array([0.02, 0.01]), SOLE, 0.01), [0.02, 0.01])
    np.testing.assert_allclose(clamp_to_polygon(np.array([0.3, 0.0]), SOLE, 0.01), [0.10, 0.0])
    corner = clamp_to_polygon(np.array([0.3, 0.3]), SOLE, 0.01)
    np.testing.assert_allclose(corner, [0.10, 0.057])
    assert outside_distance(corner, SOLE) == 0.0
    # A margin larger than the polygon leaves its centroid.
    np.testing.assert_allclose(clamp_to_polygon(np.array([0.3, 0.3]), SOLE, 0.2), [0.0, 0.0], atol=1e-12)


def test_disabled_stabilizer_passes_the_plan_through() -> None:
    stabilizer = Stabilizer(StabilizerGains(enabled=False), OMEGA, 0.01, HALF_SOLE)
    x_ref = _reference(c=(0.01, 0.0), v=(0.3, 0.0), a=(0.5, 0.0))
    out = stabilizer.update(x_ref, _measurement(cop=(0.05, 0.0)), SOLE)
    np.testing.assert_array_equal(out.com_offset, np.zeros(2))
    np.testing.assert_allclose(out.zmp_desired, state_cop(x_ref, OMEGA))
    np.testing.assert_allclose(out.dcm_reference, state_capture_point(x_ref, OMEGA))


def test_dcm_feedback_moves_the_desired_zmp_with_the_dcm_error() -> None:
    gains = StabilizerGains(enabled=True, dcm_gain=2.0, zmp_admittance=0.0, polygon_margin=0.0)
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE)
    ahead = _measurement(com=(0.01, 0.0), velocity=(0.0, 0.0))  # DCM 1 cm ahead of the reference
    out = stabilizer.update(_reference(), ahead, SOLE)
    np.testing.assert_allclose(out.dcm_measured - out.dcm_reference, [0.01, 0.0])
    np.testing.assert_allclose(out.zmp_desired, [0.02, 0.0])  # k_dcm = 2: the ZMP moves ahead twice as far
    far = stabilizer.update(_reference(), _measurement(com=(0.2, 0.0)), SOLE)
    assert outside_distance(far.zmp_desired, SOLE) == 0.0  # clamped into the sole


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_zmp_ahead_of_the_desired_one_accelerates_the_com_target_forward(sign: float) -> None:
    """``dc'' = k omega^2 (z_measured - z_desired)``: a forward CoM acceleration moves the real ZMP back."""
    gains = StabilizerGains(enabled=True, zmp_admittance=1.0, return_frequency=0.0, zmp_filter=0.0)
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE)
    offsets = [
        stabilizer.update(_reference(), _measurement(cop=(sign * 0.03, 0.0)), SOLE).com_offset
        for _ in range(3)
    ]
    # Semi-implicit Euler of dc'' = omega^2 * 0.03: offsets dt^2 a (1, 3, 6).
    a = OMEGA**2 * 0.03 * sign
    np.testing.assert_allclose([o[0] for o in offsets], np.array([1, 3, 6]) * 1e-4 * a, rtol=1e-12)
    assert all(o[1] == 0.0 for o in offsets)


def test_reset_at_sample_restarts_the_offset_and_the_bound_holds() -> None:
    gains = StabilizerGains(
        enabled=True,
        zmp_admittance=1.0,
        return_frequency=0.0,
        zmp_filter=0.0,
        max_offset=0.002,
        reset_at_sample=False,
    )
    gains_reset = StabilizerGains(**{**gains.__dict__, "reset_at_sample": True})
    for g, reset in ((gains, False), (gains_reset, True)):
        stabilizer = Stabilizer(g, OMEGA, 0.01, HALF_SOLE)
        for _ in range(50):
            out = stabilizer.update(_reference(), _measurement(cop=(0.05, 0.0)), SOLE)
        assert out.com_offset[0] == pytest.approx(0.002)  # saturated
        stabilizer.new_sample()
        assert (np.all(stabilizer.offset == 0.0) and np.all(stabilizer.rate == 0.0)) == reset


def test_inactive_stabilizer_only_returns_to_zero() -> None:
    gains = StabilizerGains(enabled=True, zmp_admittance=1.0, return_frequency=4.0, zmp_filter=0.0)
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE, offset=np.array([0.01, -0.01]))
    for _ in range(300):
        out = stabilizer.update(_reference(), _measurement(cop=(0.05, 0.0)), SOLE, active=False)
    np.testing.assert_allclose(out.com_offset, np.zeros(2), atol=1e-5)


def test_the_measured_zmp_is_low_passed() -> None:
    gains = StabilizerGains(enabled=True, zmp_filter=0.02)
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE)
    stabilizer.update(_reference(), _measurement(cop=(0.0, 0.0)), SOLE)
    stabilizer.update(_reference(), _measurement(cop=(0.03, 0.0)), SOLE)
    np.testing.assert_allclose(stabilizer.zmp_filtered, [0.01, 0.0])  # dt / (tau + dt) = 1/3


def test_desired_force_difference_puts_the_zmp_between_the_feet() -> None:
    left, right = np.array([0.0, 0.1]), np.array([0.0, -0.1])
    assert desired_force_difference(np.array([0.0, 0.1]), left, right, 900.0) == pytest.approx(900.0)
    assert desired_force_difference(np.array([0.05, 0.0]), left, right, 900.0) == pytest.approx(0.0)
    assert desired_force_difference(np.array([0.0, -0.05]), left, right, 900.0) == pytest.approx(-450.0)
    assert desired_force_difference(np.array([0.0, -0.3]), left, right, 900.0) == pytest.approx(-900.0)


def _double_support(com=(0.0, 0.0)) -> Measurement:
    """Both soles side by side at y = +-0.1 m, each carrying 450 N with its CoP at its centre."""
    feet = (np.array([0.0, 0.1]), np.array([0.0, -0.1]))
    contacts = ContactState(
        np.zeros(2),
        900.0,
        True,
        True,
        (),
        FootContact(np.array([0.0, 0.0, 450.0]), feet[0].copy()),
        FootContact(np.array([0.0, 0.0, 450.0]), feet[1].copy()),
    )
    return Measurement(np.r_[com, 0.85], np.zeros(3), *feet, contacts, 0.95, 0.0, sole_half_size=HALF_SOLE)


def test_force_difference_control_lowers_the_foot_that_needs_more_load() -> None:
    """Double support, desired ZMP on the left foot, measured load shared evenly: the left foot target
    goes down (and the right one up) until the leak balances the error."""
    gains = StabilizerGains(force_difference_admittance=1e-5, force_difference_leak=0.1, dcm_gain=0.0)
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE)
    m = _double_support(com=(0.0, 0.1))
    x_ref = _reference(c=(0.0, 0.1))  # the plan's ZMP on the left sole
    polygon = np.array([[0.1, -0.17], [0.1, 0.17], [-0.1, 0.17], [-0.1, -0.17]])
    for _ in range(200):
        out = stabilizer.update(x_ref, m, polygon)
    # dz' = -A (900 - 0) - dz / 0.1 -> dz = -A 900 0.1 = -9e-4 m at equilibrium.
    assert out.foot_heights[0] == pytest.approx(-4.5e-4, rel=1e-3)
    assert out.foot_heights[1] == pytest.approx(4.5e-4, rel=1e-3)


def _stance(cop: tuple[float, float], force: float = 900.0) -> Measurement:
    """Single support on the left sole (centred at the origin, not turned), its CoP at ``cop``."""
    left = FootContact(np.array([0.0, 0.0, force]), np.array(cop, dtype=float))
    return _measurement(contacts=ContactState(np.array(cop, dtype=float), force, True, False, (), left))


#: Only the damping of the foot-CoP admittance: the desired ZMP is the plan's (at the sole centre), no
#: CoM offset, no compliance.
ADMITTANCE = StabilizerGains(
    dcm_gain=0.0, zmp_admittance=0.0, zmp_filter=0.0, cop_admittance=0.002, cop_compliance=0.0, cop_leak=0.5
)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_cop_ahead_of_the_desired_one_lifts_the_toes(sign: float) -> None:
    """CoP 2 cm ahead of (behind) the desired one under 900 N: the measured torque about y is 18 N m
    below (above) the desired one, so the sole's pitch goes negative (positive), toes up (down), which
    moves the CoP back (forward); the roll stays; the rate is A (tau_m - tau_d) on the first tick."""
    stabilizer = Stabilizer(ADMITTANCE, OMEGA, 0.01, HALF_SOLE)
    out = stabilizer.update(_reference(), _stance((sign * 0.02, 0.0)), SOLE, planned_contacts=(True, False))
    roll, pitch = out.foot_tilts[0]
    assert roll == 0.0
    assert pitch == pytest.approx(-sign * 0.01 * 0.002 * 900.0 * 0.02)
    np.testing.assert_array_equal(out.foot_tilts[1], np.zeros(2))  # the swing foot stays flat
    np.testing.assert_allclose(out.foot_cops[0], [0.0, 0.0])  # the desired CoP of the stance sole
    for _ in range(20):
        out = stabilizer.update(
            _reference(), _stance((sign * 0.02, 0.0)), SOLE, planned_contacts=(True, False)
        )
    assert -sign * out.foot_tilts[0][1] > 10 * abs(pitch)  # it integrates while the error stays


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_cop_left_of_the_desired_one_lifts_the_left_edge(sign: float) -> None:
    """CoP 1 cm to the left (right) of the desired one: roll positive (negative) lifts the left (right)
    edge of the sole; with the compliance term the tilt answers on the same tick by C (tau_m - tau_d)."""
    gains = StabilizerGains(**{**ADMITTANCE.__dict__, "cop_admittance": 0.0, "cop_compliance": 1e-4})
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE)
    out = stabilizer.update(_reference(), _stance((0.0, sign * 0.01)), SOLE, planned_contacts=(True, False))
    roll, pitch = out.foot_tilts[0]
    assert roll == pytest.approx(sign * 1e-4 * 900.0 * 0.01)
    assert pitch == 0.0


def test_the_tilt_is_bounded_leaks_back_and_restarts_flat_in_the_air() -> None:
    gains = StabilizerGains(**{**ADMITTANCE.__dict__, "cop_admittance": 1.0, "max_foot_tilt": 0.01})
    stabilizer = Stabilizer(gains, OMEGA, 0.01, HALF_SOLE)
    ahead = _stance((0.05, 0.0))
    for _ in range(5):
        out = stabilizer.update(_reference(), ahead, SOLE, planned_contacts=(True, False))
    assert out.foot_tilts[0][1] == pytest.approx(-0.01)  # saturated
    for _ in range(300):  # not stabilizing (standing): the tilt leaks back with 0.5 s
        out = stabilizer.update(_reference(), ahead, SOLE, active=False, planned_contacts=(True, False))
    assert abs(out.foot_tilts[0][1]) < 1e-4
    stabilizer.update(_reference(), ahead, SOLE, planned_contacts=(True, False))
    out = stabilizer.update(_reference(), ahead, SOLE, planned_contacts=(False, True))  # lifted off
    np.testing.assert_array_equal(out.foot_tilts[0], np.zeros(2))


def test_in_double_support_each_sole_follows_its_share_of_the_desired_zmp() -> None:
    """Feet side by side, desired ZMP on the left sole centre, the load measured evenly with each CoP
    at its sole centre: the distribution asks for no torque at either sole (all the load left, whose
    CoP is where it should be), so no sole tilts; with the desired ZMP 3 cm ahead of the midpoint, each
    sole is asked for a CoP 3 cm ahead of its centre, and both pitch forward (toes down)."""
    polygon = np.array([[0.11, -0.17], [0.11, 0.17], [-0.11, 0.17], [-0.11, -0.17]])
    m = _double_support()
    out = Stabilizer(ADMITTANCE, OMEGA, 0.01, HALF_SOLE).update(_reference(c=(0.0, 0.1)), m, polygon)
    np.testing.assert_allclose(out.foot_tilts, np.zeros((2, 2)), atol=1e-9)
    out = Stabilizer(ADMITTANCE, OMEGA, 0.01, HALF_SOLE).update(_reference(c=(0.03, 0.0)), m, polygon)
    np.testing.assert_allclose(out.foot_cops, [[0.03, 0.1], [0.03, -0.1]], atol=1e-6)
    for roll, pitch in out.foot_tilts:
        assert roll == pytest.approx(0.0, abs=1e-9)
        assert pitch == pytest.approx(0.01 * 0.002 * 450.0 * 0.03, rel=1e-4)
