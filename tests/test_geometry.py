"""Support-polygon geometry of the walking loop (``humanoid_srf.walking.geometry``), by hand."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_srf.walking.geometry import convex_hull, outside_distance, sole_rectangle, support_polygon

HL, HW = 0.1, 0.05  # half length, half width of the soles used here


def _signed_area(polygon: np.ndarray) -> float:
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(x @ np.roll(y, -1) - y @ np.roll(x, -1))


def _same_cycle(actual: np.ndarray, expected: np.ndarray) -> bool:
    """Same vertices in the same cyclic order (any starting vertex)."""
    if actual.shape != expected.shape:
        return False
    return any(np.allclose(np.roll(actual, -k, axis=0), expected, atol=1e-12) for k in range(len(actual)))


def test_sole_rectangle_corners_counter_clockwise():
    corners = sole_rectangle(np.array([1.0, 2.0, 0.7]), HL, HW)  # a 3-D centre: z is ignored
    expected = [[1.1, 2.05], [0.9, 2.05], [0.9, 1.95], [1.1, 1.95]]
    np.testing.assert_allclose(corners, expected, atol=1e-15)
    assert _signed_area(corners) == pytest.approx(4 * HL * HW)


def test_two_feet_side_by_side_give_a_rectangle():
    hull = support_polygon([np.array([0.0, 0.1]), np.array([0.0, -0.1])], HL, HW)
    # The inner corners and edges of the soles disappear; 4 vertices, counter-clockwise.
    expected = np.array([[0.1, 0.15], [-0.1, 0.15], [-0.1, -0.15], [0.1, -0.15]])
    assert _same_cycle(hull, expected), hull
    assert _signed_area(hull) == pytest.approx(0.2 * 0.3)


def test_diagonal_feet_give_a_hexagon():
    hull = support_polygon([np.array([0.0, 0.1]), np.array([0.2, -0.1])], HL, HW)
    expected = np.array([[0.3, -0.15], [0.3, -0.05], [0.1, 0.15], [-0.1, 0.15], [-0.1, 0.05], [0.1, -0.15]])
    assert _same_cycle(hull, expected), hull
    # The 0.4 x 0.3 bounding box minus two right triangles with legs 0.2 and 0.2.
    assert _signed_area(hull) == pytest.approx(0.4 * 0.3 - 2 * 0.5 * 0.2 * 0.2)


def test_one_sole_is_its_own_support_polygon_and_none_is_an_error():
    centre = np.array([0.3, -0.2])
    assert _same_cycle(support_polygon([centre], HL, HW), sole_rectangle(centre, HL, HW))
    with pytest.raises(ValueError, match="no sole"):
        support_polygon([], HL, HW)


def test_hull_drops_collinear_interior_and_repeated_points():
    square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    extra = [[0.5, 0.0], [1.0, 0.5], [0.5, 0.5], [0.2, 0.7], [1.0, 1.0], [0.0, 0.0]]
    hull = convex_hull(np.array(square + extra))
    assert _same_cycle(hull, np.array(square)), hull
    # Points on a line: the hull is the segment between its ends.
    line = convex_hull(np.array([[2.0, 1.0], [0.0, 0.0], [1.0, 0.5], [3.0, 1.5]]))
    np.testing.assert_allclose(line, [[0.0, 0.0], [3.0, 1.5]])
    # Two points or fewer are returned sorted.
    np.testing.assert_allclose(convex_hull(np.array([[1.0, 0.0], [0.0, 1.0]])), [[0.0, 1.0], [1.0, 0.0]])


def test_outside_distance_inside_on_the_boundary_and_along_an_edge_normal():
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    assert outside_distance(np.array([0.3, -0.9]), square) == 0.0
    assert outside_distance(np.array([1.0, 0.2]), square) == 0.0
    assert outside_distance(np.array([1.25, 0.2]), square) == pytest.approx(0.25, abs=1e-15)
    assert outside_distance(np.array([0.0, -3.0, 5.0]), square) == pytest.approx(2.0, abs=1e-15)
    # A slanted edge of the hexagon: (0.1, 0.15) -> (0.3, -0.05), outward normal (1, 1) / sqrt(2).
    hexagon = support_polygon([np.array([0.0, 0.1]), np.array([0.2, -0.1])], HL, HW)
    midpoint = np.array([0.2, 0.05])
    point = midpoint + 0.03 * np.array([1.0, 1.0]) / np.sqrt(2.0)
    assert outside_distance(point, hexagon) == pytest.approx(0.03, abs=1e-12)


def test_outside_distance_near_a_corner_is_the_largest_edge_distance():
    """Beyond a corner the function returns the largest distance to an edge *line* (the worst violated
    half-plane), not the Euclidean distance to the corner: 1 here, where the corner is sqrt(2) away."""
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    assert outside_distance(np.array([2.0, 2.0]), square) == pytest.approx(1.0, abs=1e-15)
    assert outside_distance(np.array([1.5, 3.0]), square) == pytest.approx(2.0, abs=1e-15)
