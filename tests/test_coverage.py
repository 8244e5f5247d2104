"""The coverage of a walk's one-step errors by D (humanoid_srf.walking.coverage) and of a campaign's."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_srf.campaigns.montecarlo import coverage_summary
from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.walking.coverage import COORDINATE_NAMES, disturbance_coverage

BOX = DisturbanceBox(
    x=(0.004, 0.06, 0.0),
    y=(0.002, 0.026, 0.0),
    switch=DisturbanceBox((0.012, 0.04, 0.0), (0.005, 0.018, 0.0)),
)


def _w(xc=0.0, xv=0.0, yc=0.0, yv=0.0) -> np.ndarray:
    return np.array([xc, xv, 0.0, yc, yv, 0.0])


def test_each_sample_is_judged_by_the_box_of_its_transition() -> None:
    errors = [_w(xc=0.008), _w(xc=0.008), _w(yv=0.02), _w(yv=0.02)]
    switches = [True, False, False, True]
    coverage = disturbance_coverage(errors, switches, [0, 3, 5, 0], BOX)
    # 8 mm of x inside the switch box (12 mm) but outside D's (4 mm); 20 mm/s of y' inside D (26) but
    # outside the switch box (18).
    assert coverage.samples == 4 and coverage.outside == 2
    assert coverage.outside_by_coordinate == {"x.c": 1, "x.v": 0, "x.a": 0, "y.c": 0, "y.v": 1, "y.a": 0}
    assert coverage.outside_by_sample == [1, 0, 0, 1, 0, 0]
    assert coverage.scale_needed == pytest.approx(2.0) and coverage.worst_coordinate == "x.c"
    assert not coverage.inside
    assert "2 of 4 walking samples outside D" in coverage.describe() and "2.00 D" in coverage.describe()


def test_a_walk_inside_d_needs_a_scale_below_one() -> None:
    coverage = disturbance_coverage([_w(xv=0.03), _w(yc=0.001)], [False, False], [1, 2], BOX)
    assert coverage.inside and coverage.scale_needed == pytest.approx(0.5)
    assert coverage.worst_coordinate == "x.v"


def test_no_scale_of_a_zero_box_holds_an_error() -> None:
    coverage = disturbance_coverage([_w(xv=0.01)], [False], [0], DisturbanceBox())
    assert coverage.outside == 1 and coverage.scale_needed is None
    assert "no scale of D" in coverage.describe()
    empty = disturbance_coverage([], [], [], BOX)
    assert empty.samples == 0 and empty.inside and set(empty.outside_by_coordinate) == set(COORDINATE_NAMES)


def test_the_campaign_counts_the_cases_whose_every_sample_stayed_inside() -> None:
    def row(outside: int, by: dict[str, int]) -> dict:
        return {
            "summary": {"samples": 99, "samples_outside_disturbance": outside, "outside_by_coordinate": by}
        }

    rows = [row(0, {}), row(3, {"y.v": 3, "x.c": 1}), row(0, {}), row(1, {"y.v": 1})]
    summary = coverage_summary(rows)
    assert summary["cases_inside"] == 2 and summary["share_inside"] == 0.5
    low, high = summary["wilson95"]
    assert low < 0.5 < high
    assert summary["samples"] == 396 and summary["samples_outside"] == 4
    assert summary["outside_by_coordinate"] == {"y.v": 4, "x.c": 1} and summary["worst_coordinate"] == "y.v"
