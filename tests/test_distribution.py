"""The wrench distribution of double support (humanoid_srf.walking.distribution), without MuJoCo."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_srf.walking.distribution import (
    _equalities,
    _sole_inequalities,
    distribute_wrench,
    pressure_ratio,
)
from humanoid_srf.walking.geometry import (
    clamp_to_polygon,
    outside_distance,
    sole_axes,
    sole_rectangle,
    support_polygon,
)

HALF = (0.1104, 0.0672)  # Talos's sole box


def _in_sole(cop: np.ndarray, centre: np.ndarray, yaw: float) -> bool:
    return outside_distance(cop, sole_rectangle(centre, *HALF, yaw)) <= 1e-7


@pytest.mark.parametrize(
    ("left", "right", "yaws"),
    [
        ((0.0, 0.1), (0.0, -0.1), (0.0, 0.0)),  # side by side
        ((0.3, 0.1), (0.0, -0.1), (0.0, 0.0)),  # a step forward
        ((0.25, 0.12), (0.0, -0.1), (0.3, -0.2)),  # turned feet
    ],
)
def test_the_split_realises_the_net_zmp_with_each_cop_in_its_sole(left, right, yaws) -> None:
    """Anywhere in the support polygon (its vertices, its centroid and random points inside, clamped a
    millimetre in), the forces sum to the total, the moments to the net ZMP, each CoP lies in its sole
    and no force is negative."""
    centres = (np.array(left), np.array(right))
    polygon = support_polygon(list(centres), *HALF, list(yaws))
    rng = np.random.default_rng(3)
    low, high = polygon.min(axis=0), polygon.max(axis=0)
    points = [*polygon, polygon.mean(axis=0), *rng.uniform(low, high, (20, 2))]
    for point in points:
        zmp = clamp_to_polygon(point, polygon, 1e-3)
        split = distribute_wrench(zmp, 900.0, centres, yaws, HALF)
        assert np.all(split.forces >= 0.0)
        assert split.forces.sum() == pytest.approx(900.0, abs=1e-6)
        net = split.forces @ split.cops / 900.0
        np.testing.assert_allclose(net, zmp, atol=1e-6)
        for cop, centre, yaw in zip(split.cops, centres, yaws, strict=True):
            assert _in_sole(cop, centre, yaw), (zmp, split)


def test_a_zmp_on_the_segment_between_the_centres_needs_no_ankle_torque() -> None:
    left, right = np.array([0.3, 0.1]), np.array([0.0, -0.1])
    for share in (0.0, 0.25, 0.5, 1.0):
        zmp = right + share * (left - right)
        split = distribute_wrench(zmp, 800.0, (left, right), (0.0, 0.0), HALF)
        np.testing.assert_allclose(split.forces, [800.0 * share, 800.0 * (1.0 - share)], atol=1e-4)
        for foot, centre in enumerate((left, right)):
            if split.forces[foot] > 1.0:
                np.testing.assert_allclose(split.cops[foot], centre, atol=1e-5)


def test_a_zmp_beside_the_segment_moves_both_cops_towards_it() -> None:
    """Feet side by side, ZMP 3 cm ahead of their midpoint: equal loads, each CoP 3 cm ahead of its
    sole centre (the least squared ankle torques)."""
    left, right = np.array([0.0, 0.1]), np.array([0.0, -0.1])
    split = distribute_wrench(np.array([0.03, 0.0]), 900.0, (left, right), (0.0, 0.0), HALF)
    np.testing.assert_allclose(split.forces, [450.0, 450.0], atol=1e-4)
    np.testing.assert_allclose(split.cops, [[0.03, 0.1], [0.03, -0.1]], atol=1e-6)


def test_pressure_ratio_and_bad_force() -> None:
    left, right = np.array([0.0, 0.1]), np.array([0.0, -0.1])
    assert pressure_ratio(np.array([0.05, 0.05]), left, right) == pytest.approx(0.75)
    assert pressure_ratio(np.array([0.0, 0.5]), left, right) == 1.0
    assert pressure_ratio(np.array([0.0, -0.5]), left, right) == 0.0
    with pytest.raises(ValueError, match="total normal force"):
        distribute_wrench(np.zeros(2), 0.0, (left, right), (0.0, 0.0), HALF)


def test_the_qp_rows_are_the_ones_written_out_in_full() -> None:
    """The equality and sole rows, built from their variable parts only, are the matrices written out
    in full (np.r_, np.vstack), to the last bit: the solver sees the same QP."""
    zmp, left, right, half = (
        np.array([0.03, -0.01]),
        np.array([0.2, 0.11]),
        np.array([0.0, -0.1]),
        np.array(HALF),
    )
    A_full = np.zeros((3, 6))
    A_full[0, :2] = 1.0
    A_full[1:, 0], A_full[1:, 1] = left, right
    A_full[1:, 2:4], A_full[1:, 4:6] = np.eye(2), np.eye(2)
    A, b = _equalities(zmp, left, right)
    np.testing.assert_array_equal(A, A_full)
    np.testing.assert_array_equal(b, np.r_[1.0, zmp])
    axes = (sole_axes(0.3), sole_axes(-0.2))
    C_full = np.zeros((8, 6))
    for foot in range(2):
        rows = slice(4 * foot, 4 * foot + 4)
        C_full[rows, 2 + 2 * foot : 4 + 2 * foot] = np.vstack([axes[foot], -axes[foot]])
        C_full[rows, foot] = -np.r_[half, half]
    np.testing.assert_array_equal(_sole_inequalities(axes, half), C_full)
