"""Support-polygon geometry of the walking loop (``humanoid_srf.walking.geometry``), by hand."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_srf.walking.estimator import _hull_of_rectangle
from humanoid_srf.walking.geometry import (
    clamp_to_polygon,
    convex_hull,
    outside_distance,
    outside_distances,
    polygon_distance,
    polygon_distances,
    sole_axes,
    sole_rectangle,
    support_polygon,
)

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


# The per-edge formulas the vectorised functions replaced, one vertex and one edge at a time: the
# functions must give the same numbers to the last bit (the golden walk depends on them).
def _reference_polygon_distance(a: np.ndarray, b: np.ndarray) -> float:
    for poly, other in ((a, b), (b, a)):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        if any(np.all((other - p) @ n > 0.0) for n, p in zip(normals, poly, strict=True)):
            break
    else:
        return 0.0

    def point_segment(p: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> float:
        d = s1 - s0
        t = float(np.clip((p - s0) @ d / (d @ d), 0.0, 1.0))
        return float(np.linalg.norm(p - (s0 + t * d)))

    return min(
        point_segment(p, s0, s1)
        for poly, other in ((a, b), (b, a))
        for p in poly
        for s0, s1 in zip(other, np.roll(other, -1, axis=0), strict=True)
    )


def _reference_outside_distance(point: np.ndarray, polygon: np.ndarray) -> float:
    worst = -np.inf
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        worst = max(worst, float(normal @ (point[:2] - a)))
    return max(worst, 0.0)


def _random_polygons(rng: np.random.Generator, count: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Pairs of convex polygons: turned sole rectangles (overlapping or not) and hulls of random points."""
    pairs = []
    for i in range(count):
        if i % 2:
            yaws = rng.uniform(-1.0, 1.0, 2) if i % 3 else (0.0, 0.0)
            centres = rng.normal(scale=0.15, size=(2, 2))
            pairs.append(tuple(sole_rectangle(c, 0.11, 0.067, y) for c, y in zip(centres, yaws, strict=True)))
        else:
            shift = rng.normal(scale=0.5, size=2)
            a = convex_hull(rng.normal(size=(rng.integers(3, 9), 2)))
            pairs.append((a, convex_hull(rng.normal(size=(rng.integers(3, 9), 2)) + shift)))
    return pairs


def test_polygon_distance_is_the_per_edge_formula_to_the_last_bit():
    rng = np.random.default_rng(0)
    separated = 0
    for a, b in _random_polygons(rng, 600):
        expected = _reference_polygon_distance(a, b)
        assert polygon_distance(a, b) == expected
        separated += expected > 0.0
    assert 100 < separated < 550  # both cases were exercised


def test_polygon_distance_by_hand():
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    assert polygon_distance(square, square + np.array([3.0, 0.0])) == pytest.approx(1.0, abs=1e-15)
    assert polygon_distance(square, square + np.array([3.0, 3.0])) == pytest.approx(np.sqrt(2.0), abs=1e-15)
    assert polygon_distance(square, square + np.array([1.5, 0.5])) == 0.0


def test_outside_distance_is_the_per_edge_formula_to_the_last_bit():
    rng = np.random.default_rng(1)
    for a, b in _random_polygons(rng, 300):
        hull = convex_hull(np.vstack([a, b]))
        for point in rng.normal(scale=0.4, size=(4, 2)):
            assert outside_distance(point, hull) == _reference_outside_distance(point, hull)


def _reference_clamp(point: np.ndarray, polygon: np.ndarray, margin: float) -> np.ndarray:
    """clamp_to_polygon as array expressions: the mean, the unit outward normals, the offsets and the
    alternating projections on the most violated edge."""
    point = np.array(point, dtype=float)
    edges = np.roll(polygon, -1, axis=0) - polygon
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1) / np.linalg.norm(edges, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, polygon) - margin
    if margin == 0.0 and (normals @ point - offsets).max() <= 0.0:
        return point
    centre = polygon.mean(axis=0)
    if (normals @ centre > offsets).any():
        return centre
    for _ in range(20):
        excess = normals @ point - offsets
        worst = int(excess.argmax())
        if excess[worst] <= 1e-12:
            break
        point -= excess[worst] * normals[worst]
    return point


def test_the_clamp_is_its_array_expressions_to_the_last_bits():
    """clamp_to_polygon, on Python floats, gives the array expressions' point (products summed in
    another order by BLAS: within 2 ulp of the coordinates), inside, outside, and too small."""
    rng = np.random.default_rng(2)
    for i, (a, _) in enumerate(_random_polygons(rng, 300)):
        margin = (0.0, 0.005, 0.02, 0.5)[i % 4]
        centre = a.mean(axis=0)
        for point in (centre, centre + rng.normal(scale=0.3, size=2)):
            expected = _reference_clamp(point, a, margin)
            np.testing.assert_allclose(clamp_to_polygon(point, a, margin), expected, rtol=0, atol=5e-16)


def test_sole_axes_are_the_rotation_rows_and_keep_the_sign_of_zero():
    for yaw in (0.3, -1.2, 0.0, -0.0):
        c, s = np.cos(yaw), np.sin(yaw)
        np.testing.assert_array_equal(sole_axes(yaw), np.array([[c, s], [-s, c]]))
    assert np.signbit(sole_axes(-0.0)[0, 1]) and not np.signbit(sole_axes(0.0)[0, 1])
    with pytest.raises(ValueError):
        sole_axes(0.3)[0, 0] = 1.0  # shared: read-only


def test_the_batched_distances_are_those_of_each_pair_to_the_last_bit():
    """polygon_distances and outside_distances over a batch (one shape: the walk's soles, and
    polygons of different vertex counts) give each item's number of the one-pair functions."""
    rng = np.random.default_rng(3)
    pairs = _random_polygons(rng, 400)
    soles = [(a, b) for a, b in pairs if a.shape == b.shape == (4, 2)]
    left, right = np.array([a for a, _ in soles]), np.array([b for _, b in soles])
    expected = [_reference_polygon_distance(a, b) for a, b in soles]
    np.testing.assert_array_equal(polygon_distances(left, right), expected)
    square = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    triangles = np.array([[[3.0, 0.0], [4.0, 0.0], [3.0, 1.0]], [[0.0, 0.0], [4.0, 0.0], [3.0, 1.0]]])
    mixed = polygon_distances(np.array([square, square]), triangles)
    np.testing.assert_array_equal(mixed, [_reference_polygon_distance(square, t) for t in triangles])
    points = rng.normal(scale=0.3, size=(len(soles), 2))
    one_by_one = [_reference_outside_distance(p, a) for p, (a, _) in zip(points, soles, strict=True)]
    np.testing.assert_array_equal(outside_distances(points, left), one_by_one)


def test_the_hull_of_one_sole_is_its_rectangle_from_the_lowest_corner():
    """Single support: the support polygon skips the monotone chain and is its result to the bit, the
    rectangle's corners from the lowest in (x, y), whatever the yaw (axis-aligned ties included)."""
    rng = np.random.default_rng(5)
    yaws = [0.0, -0.0, np.pi / 2, -np.pi / 2, np.pi, *rng.uniform(-np.pi, np.pi, 300)]
    for yaw in yaws:
        corners = sole_rectangle(rng.normal(size=2), 0.1104, 0.0672, yaw)
        np.testing.assert_array_equal(_hull_of_rectangle(corners), convex_hull(corners))
