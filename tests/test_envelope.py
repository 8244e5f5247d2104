"""The command envelope: hand computation (hrp2, Table I), the polygon helpers, saturation, the CLI, and
the numerical validation on the LIPM closed loop (the MPC walks 0.9 x the border, not 1.3 x)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from humanoid_srf.cli import main
from humanoid_srf.envelope import (
    DIRECTIONS,
    WALK_FRACTION,
    CommandEnvelope,
    EnvelopeError,
    com_region_bound,
    command_envelope,
    convex_hull,
    minkowski_sum,
    nominal_step_bound,
    steady_gait_polygon,
    step_region_bound,
)
from humanoid_srf.gait import advance_gait, initial_gait
from humanoid_srf.lipm import axis_dynamics, two_axis
from humanoid_srf.mpc import NOMINAL_STEP_MARGIN, InfeasibleMPCError, WalkingMPC
from humanoid_srf.params import ConfigError, Polygon, hrp2, talos_nominal
from humanoid_srf.simulation import standing_state
from humanoid_srf.walking.commands import CommandTimeline

PRESETS = {"talos": talos_nominal(), "hrp2": hrp2()}


def _same_polygon(vertices: np.ndarray, expected: list[list[float]], atol: float = 1e-7) -> bool:
    got = sorted(map(tuple, np.round(np.asarray(vertices), 7)))
    want = sorted(map(tuple, np.round(np.asarray(expected, dtype=float), 7)))
    return len(got) == len(want) and np.allclose(got, want, atol=atol)


def _with(config, **robot):
    return dataclasses.replace(config, robot=dataclasses.replace(config.robot, **robot)).validate()


def _area(vertices: np.ndarray) -> float:
    """Signed area of a polygon (positive: counter-clockwise)."""
    x, y = np.asarray(vertices, dtype=float).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _check_limits(limits: dict[str, float], forward: float, backward: float, lateral: float, tol: float):
    """The 8 directional limits of a rectangle vx in [-backward, forward], |vy| <= lateral: a diagonal ray
    leaves it through vy = lateral when lateral < forward (backward), at speed lateral sqrt(2)."""
    expected = {"forward": forward, "backward": backward, "left": lateral, "right": lateral}
    expected |= dict.fromkeys(("forward_left", "forward_right"), min(forward, lateral) * math.sqrt(2.0))
    expected |= dict.fromkeys(("backward_left", "backward_right"), min(backward, lateral) * math.sqrt(2.0))
    assert limits.keys() == expected.keys()
    for name, value in expected.items():
        assert limits[name] == pytest.approx(value, abs=tol), name


# ------------------------------------------------------------------------------ hand computations


def test_hrp2_envelope_is_the_hand_computed_rectangle():
    """Table I: S = [-0.15, 0.15] x [0.14, 0.26], t_s = 0.8 s, delta = 0.2, C the square of side 0.3.

    Step region (1): vx in [-0.15, 0.15] / 0.8 = +-0.1875 m/s; vy in +-(0.26 - 0.14) / (2 * 0.8) =
    +-0.075 m/s.  C: a step may reach C (+) (-M C) = [-0.3, 0.3]^2, which contains S: no cap.
    Diagonals: the 45 degree ray meets vy = 0.075 first (0.075 < 0.1875), at speed 0.075 sqrt(2).
    """
    config = PRESETS["hrp2"]
    rectangle = [[-0.1875, -0.075], [0.1875, -0.075], [0.1875, 0.075], [-0.1875, 0.075]]
    envelope = command_envelope(config)
    assert _same_polygon(envelope.vertices, rectangle)
    assert _same_polygon(step_region_bound(config), rectangle)
    assert _same_polygon(com_region_bound(config), rectangle)
    _check_limits(envelope.limits(), 0.1875, 0.1875, 0.075, tol=1e-7)  # diagonals 0.075 sqrt(2) = 0.10607
    assert envelope.walk_fraction == WALK_FRACTION == 0.9
    assert envelope.limits(envelope.walk_fraction)["forward"] == pytest.approx(0.16875, abs=1e-7)


def test_hrp2_nominal_step_bound_is_the_hand_computed_rectangle_sampled_in_64_directions():
    """Bound (4) with the MPC's nominal separation s = max(delta, y_lo + margin + |vy| t_s), margin
    0.01: the trailing nominal step s - |vy| t_s >= y_lo + 0.01 always; the leading one s + |vy| t_s
    <= y_hi gives, once s > delta (|vy| > (0.2 - 0.15) / 0.8 = 0.0625, where delta + |vy| t_s = 0.25 <=
    0.26 still holds), |vy| <= (0.26 - 0.14 - 0.01) / 1.6 = 0.06875 m/s; forward and backward, vx t_s in
    [-0.15, 0.15]: 0.1875 m/s, as S.  So (4) is the rectangle [-0.1875, 0.1875] x [-0.06875, 0.06875].

    It is computed along 64 directions (5.625 degrees apart, the 8 directions of the limits among them)
    and bisected to 1e-6 m/s: the limits are exact to that, the polygon lies inside the rectangle, and
    its corners (at atan(0.06875 / 0.1875) = 20.14 degrees) are cut between the rays at 16.875 degrees
    (on vx = 0.1875, vy = 0.1875 tan 16.875 deg = 0.05688) and 22.5 degrees (on vy = 0.06875, vx =
    0.06875 / tan 22.5 deg = 0.16598): four triangles of 0.5 x 0.02152 x 0.01187 m^2/s^2 off its area.
    """
    config = PRESETS["hrp2"]
    assert NOMINAL_STEP_MARGIN == 0.01
    nominal = nominal_step_bound(config)
    _check_limits(CommandEnvelope(nominal).limits(), 0.1875, 0.1875, 0.06875, tol=2e-6)
    rectangle = CommandEnvelope(
        np.array([[-0.1875, -0.06875], [0.1875, -0.06875], [0.1875, 0.06875], [-0.1875, 0.06875]])
    )
    assert all(rectangle.contains(v) for v in nominal)  # inner approximation
    assert not CommandEnvelope(nominal).contains(np.array([0.1875, 0.06875]) * (1 - 1e-3))  # cut corner
    x_cut = 0.1875 - 0.06875 / math.tan(math.radians(22.5))
    y_cut = 0.06875 - 0.1875 * math.tan(math.radians(16.875))
    assert _area(nominal) == pytest.approx(0.375 * 0.1375 - 4 * 0.5 * x_cut * y_cut, abs=2e-6)


def test_former_talos_envelope_and_where_the_rough_com_bound_would_cap_it():
    """talos before its lateral regions were widened for 0.15 m/s sideways: S = [-0.2, 0.35] x [0.1544,
    0.30] (y_lo = sole width 0.1344 + 0.02), C = [+-0.18] x [+-0.15], delta = 0.2, t_s = 0.8 s.

    Step region (1): vx in [-0.2, 0.35] / 0.8 = [-0.25, 0.4375], |vy| <= (0.30 - 0.1544) / 1.6 =
    0.1456 / 1.6 = 0.091 m/s; diagonals 0.091 sqrt(2) = 0.12869 (0.091 < 0.25).

    The continuous C bound (2) caps a step laterally at 2 cy = 0.30, which is S's y_hi: |vy| <= (min(0.30,
    0.30) - 0.1544) / 1.6 = 0.091 m/s, the same as (1) (forward 2 cx = 0.36 > 0.35 and backward -0.36 <
    -0.2 do not cap either): (2) equals (1) and caps nothing.  It would cap with a C of +-0.12
    sideways: 2 cy = 0.24 < 0.30, |vy| <= (0.24 - 0.1544) / 1.6 = 0.0535 m/s.  The MPC constrains C at
    the samples only; the sampled gait (3) reaches (1), and the LIPM closed loop with the preset's
    weights under a large command (0.2 m/s sideways) walks it (measured 0.09100 m/s).

    Nominal steps (4), s = max(0.2, 0.1544 + 0.01 + |vy| t_s): s = delta up to |vy| = (0.2 - 0.1644) /
    0.8 = 0.0445 (where delta + |vy| t_s = 0.2356 <= 0.30 still holds); beyond, the leading step
    0.1644 + 2 |vy| t_s <= 0.30 gives |vy| <= 0.1356 / 1.6 = 0.08475 m/s, diagonals 0.08475 sqrt(2) =
    0.11985; forward and backward as S.  The walk's lateral limit 0.9 x 0.091 = 0.0819 lies *inside*
    it, by 0.00285 m/s.
    """
    config = _with(
        PRESETS["talos"],
        step_region=Polygon.rectangle(-0.2, 0.35, 0.1544, 0.30),
        com_region=Polygon.centred_rectangle(0.36, 0.30),
    )
    envelope = command_envelope(config)
    rectangle = [[-0.25, -0.091], [0.4375, -0.091], [0.4375, 0.091], [-0.25, 0.091]]
    assert _same_polygon(envelope.vertices, rectangle)
    assert _same_polygon(step_region_bound(config), rectangle)
    assert _same_polygon(com_region_bound(config), rectangle)  # 2 cy = 0.30 = y_hi: no cap
    former_c = _with(config, com_region=Polygon.centred_rectangle(0.36, 0.24))
    com_bound = [[-0.25, -0.0535], [0.4375, -0.0535], [0.4375, 0.0535], [-0.25, 0.0535]]
    assert _same_polygon(com_region_bound(former_c), com_bound)
    _check_limits(envelope.limits(), 0.4375, 0.25, 0.091, tol=1e-7)  # diagonals 0.091 sqrt(2) = 0.12869
    nominal = CommandEnvelope(nominal_step_bound(config)).limits()
    _check_limits(nominal, 0.4375, 0.25, 0.08475, tol=2e-6)
    walk = envelope.limits(envelope.walk_fraction)
    assert walk["left"] == pytest.approx(0.0819, abs=1e-7)
    assert walk["forward"] == pytest.approx(0.39375, abs=1e-7)
    assert walk["backward"] == pytest.approx(0.225, abs=1e-7)
    assert walk["left"] < nominal["left"] - 2e-3  # 0.0819 < 0.08475
    assert walk["forward"] < nominal["forward"] and walk["backward"] < nominal["backward"]
    walked = _walked(config, np.array([0.0, 0.2]), duration=11.2)
    assert walked is not None and 0.9 * 0.091 <= walked[1] <= 1.01 * 0.091, walked


def test_talos_envelope_walks_0_15_sideways_and_c_caps_it_below_s():
    """talos: S = [-0.2, 0.35] x [0.1544, 0.45], C = [+-0.18] x [+-0.18].

    Step region (1): vx in [-0.25, 0.4375] as before, |vy| <= (0.45 - 0.1544) / 1.6 = 0.18475 m/s.
    The continuous C bound (2): 2 cy = 0.36 < 0.45, |vy| <= (0.36 - 0.1544) / 1.6 = 0.1285 m/s, which the
    sampled gait (3) exceeds (the MPC constrains C at the samples only): its lateral border, 0.18003 m/s
    from the LPs, lies between the two, so C (at the samples) caps sideways walking, not S.  At the walk
    fraction, 0.162 m/s: a 0.15 m/s sideways command is walked as commanded.  Nominal steps (4): the
    leading step 0.1644 + 2 |vy| t_s <= 0.45 gives |vy| <= 0.2856 / 1.6 = 0.1785 m/s.
    """
    config = PRESETS["talos"]
    assert np.allclose(config.robot.step_region.bounds(), [[-0.2, 0.1544], [0.35, 0.45]])
    assert np.allclose(config.robot.com_region.bounds(), [[-0.18, -0.18], [0.18, 0.18]])
    envelope = command_envelope(config)
    lateral = envelope.limits()["left"]
    assert lateral == pytest.approx(0.18003, abs=1e-5)
    assert _same_polygon(
        envelope.vertices, [[-0.25, -lateral], [0.4375, -lateral], [0.4375, lateral], [-0.25, lateral]]
    )
    s_bound = [[-0.25, -0.18475], [0.4375, -0.18475], [0.4375, 0.18475], [-0.25, 0.18475]]
    assert _same_polygon(step_region_bound(config), s_bound)
    c_bound = [[-0.25, -0.1285], [0.4375, -0.1285], [0.4375, 0.1285], [-0.25, 0.1285]]
    assert _same_polygon(com_region_bound(config), c_bound)
    _check_limits(CommandEnvelope(nominal_step_bound(config)).limits(), 0.4375, 0.25, 0.1785, tol=2e-6)
    walk = envelope.limits(envelope.walk_fraction)
    assert walk["left"] == pytest.approx(0.9 * lateral, abs=1e-9) and walk["left"] > 0.15
    assert envelope.contains(np.array([0.0, 0.15]), envelope.walk_fraction)
    assert envelope.contains(np.array([0.3, 0.1]), envelope.walk_fraction)
    walked = _walked(config, np.array([0.0, 0.3]), duration=11.2)
    assert walked is not None and 0.85 * lateral <= walked[1] <= 1.01 * lateral, walked


def test_the_steady_gait_polygon_is_the_minkowski_bound_for_a_chamfered_asymmetric_step_region():
    """A non-rectangular S, not symmetric about delta, with C and the sole large enough not to bind:
    the LP projection (3) equals (S (+) M S) / (2 t_s) vertex for vertex."""
    S = Polygon(
        A=((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (1.0, 1.0)),
        b=(0.15, 0.12, 0.30, -0.14, 0.40),
    )
    config = _with(PRESETS["hrp2"], step_region=S, com_region=Polygon.centred_rectangle(0.6, 0.7))
    orbit = steady_gait_polygon(config, mpc_feasible=False)
    bound = step_region_bound(config)
    assert len(bound) == 6  # the chamfer and its mirror image
    assert _same_polygon(orbit, bound.tolist(), atol=1e-6)
    assert _same_polygon(command_envelope(config).vertices, bound.tolist(), atol=1e-6)


# ---------------------------------------------------------------------------------- polygon helpers


def test_convex_hull_is_counter_clockwise_without_interior_or_collinear_points():
    points = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [1, 0.5], [0, 1], [1, 1], [0, 0]], dtype=float)
    hull = convex_hull(points)
    assert _same_polygon(hull, [[0, 0], [2, 0], [2, 1], [0, 1]])
    area = 0.5 * np.sum(hull[:, 0] * np.roll(hull[:, 1], -1) - np.roll(hull[:, 0], -1) * hull[:, 1])
    assert area == pytest.approx(2.0)  # positive: counter-clockwise


def test_minkowski_sum_of_a_square_and_a_triangle():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    triangle = np.array([[0, 0], [1, 0], [0, 1]], dtype=float)
    got = minkowski_sum(square, triangle)
    assert _same_polygon(got, [[0, 0], [2, 0], [2, 1], [1, 2], [0, 2]])


# ------------------------------------------------------------------------------------- saturation


def test_saturation_scales_towards_the_origin_and_keeps_the_direction():
    envelope = command_envelope(PRESETS["talos"])
    inside = np.array([0.2, 0.02])
    same, clipped = envelope.saturate(inside)
    assert not clipped and np.array_equal(same, inside)
    # talos: the border is vx in [-0.25, 0.4375], |vy| <= 0.18003, the walk polygon vx in [-0.225,
    # 0.39375], |vy| <= 0.16203 (0.9 x the border); [0.3, 0.17] is inside the border but outside the walk
    # polygon, [0.394, 0.1621] too and just outside both walk limits.
    lateral = envelope.limits()["left"]
    for v in ([0.3, 0.17], [0.394, 0.1621]):
        assert envelope.contains(np.array(v)) and not envelope.contains(np.array(v), envelope.walk_fraction)
    for v in ([2.0, 0.0], [0.0, -1.0], [0.3, 0.17], [-5.0, 3.0], [0.394, 0.1621]):
        v = np.array(v)
        out, clipped = envelope.saturate(v)
        assert clipped
        assert (
            out[0] * v[1] - out[1] * v[0] == pytest.approx(0.0, abs=1e-12) and out @ v > 0
        )  # same direction
        assert envelope.contains(out, envelope.walk_fraction)
        assert np.linalg.norm(out) == pytest.approx(envelope.walk_fraction * envelope.radius(v), rel=1e-12)
    assert np.allclose(envelope.saturate(np.array([2.0, 0.0]))[0], [0.9 * 0.4375, 0.0])
    assert np.allclose(envelope.saturate(np.array([0.0, -1.0]))[0], [0.0, -0.9 * lateral])
    assert np.allclose(envelope.saturate(np.array([-1.0, 0.0]))[0], [-0.9 * 0.25, 0.0])
    # a diagonal leaves the border through vy = 0.18003 (< 0.4375): saturated to 0.9 x that on both axes
    assert np.allclose(envelope.saturate(np.array([0.3, 0.3]))[0], [0.9 * lateral, 0.9 * lateral])
    zero, clipped = envelope.saturate(np.zeros(2))
    assert not clipped and np.array_equal(zero, np.zeros(2))
    on_border, clipped = envelope.saturate(np.array([2.0, 0.0]), fraction=1.0)
    assert clipped and np.allclose(on_border, [0.4375, 0.0])
    with pytest.raises(ValueError, match="finite"):
        envelope.saturate(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="non-zero"):
        envelope.radius(np.zeros(2))


def test_contains_is_the_border_and_saturate_the_walk_polygon():
    envelope = command_envelope(PRESETS["hrp2"])
    v = np.array([0.18, 0.0])  # between 0.9 x border (0.16875) and the border (0.1875)
    assert envelope.contains(v) and not envelope.contains(v, envelope.walk_fraction)
    assert envelope.saturate(v)[1]
    assert not envelope.contains(np.array([0.19, 0.0]))


def test_envelope_json_and_bad_inputs():
    envelope = command_envelope(PRESETS["hrp2"])
    data = json.loads(json.dumps(envelope.to_json_dict()))
    assert set(data) >= {"vertices", "walk_fraction", "limits"}
    assert np.allclose(data["vertices"], envelope.vertices)
    assert set(data["limits"]) == set(DIRECTIONS)
    copy = CommandEnvelope(envelope.vertices.copy(), envelope.walk_fraction)
    assert copy == envelope and hash(copy) == hash(envelope)
    assert copy != CommandEnvelope(envelope.vertices, walk_fraction=0.8)
    with pytest.raises(ConfigError, match="walk_fraction"):
        CommandEnvelope(envelope.vertices, walk_fraction=1.5)
    with pytest.raises(EnvelopeError, match="origin"):
        CommandEnvelope(envelope.vertices + np.array([1.0, 0.0]))
    with pytest.raises(ValueError):
        envelope.vertices[0, 0] = 1.0  # read-only: the envelope is cached and shared


def test_no_steady_gait_is_an_envelope_error():
    """A step region whose forward range excludes 0 (a robot that must always step forward by >= 0.1 m)
    cannot stand still: the origin is outside, refused with a message."""
    config = _with(PRESETS["hrp2"], step_region=Polygon.rectangle(0.1, 0.15, 0.14, 0.26))
    with pytest.raises(EnvelopeError):
        command_envelope(config)


# ----------------------------------------------------------------------- LIPM closed-loop validation


def _walked(
    config, v: np.ndarray, duration: float = 8.0, periods: int = 2, nominal: bool = True
) -> np.ndarray | None:
    """Mean CoM velocity over the last ``periods`` two-step periods of the LIPM closed loop (None: the MPC
    became infeasible).

    The loop plans as the walk does (``walking.planner_step.PlannerStep.solve``): the nominal steps
    ``mpc.nominal_separation(v_y)`` apart (``nominal=False``: ``delta`` apart, the paper's nominal pair).
    (``simulation.simulate_lipm`` plans with ``delta``, so it is not used here.)
    """
    T = config.mpc.sampling_time
    A0, B0 = axis_dynamics(T)
    A, B = two_axis(A0), two_axis(B0)
    mpc = WalkingMPC(config)
    gait = initial_gait(config)
    x = standing_state(gait)
    v = np.asarray(v, dtype=float)
    separation = mpc.nominal_separation(v[1]) if nominal else None
    states = []
    try:
        for _ in range(round(duration / T)):
            plan = mpc.plan(x, gait.support_foot, gait.phase, v, separation)
            states.append(x)
            x = A @ x + B @ plan.jerk
            gait = advance_gait(gait, plan, config, walking=True)
    except InfeasibleMPCError:
        return None
    n = round(periods * 2 * config.mpc.step_duration / T)
    states = np.array(states)
    return (states[-1, [0, 3]] - states[-1 - n, [0, 3]]) / (n * T)


def _tracks(walked: np.ndarray | None, command: np.ndarray) -> bool:
    """Walked at >= 90 % of the command: within 10 % of it (as a vector)."""
    return walked is not None and np.linalg.norm(walked - command) <= 0.1 * np.linalg.norm(command)


def _steering(config):
    """The same MPC with a footstep weight of 1000: the envelope does not depend on the weights; this
    cost pulls the steps onto the nominal step of the command, which realises it exactly."""
    return config.replace_mpc(weights=dataclasses.replace(config.mpc.weights, footstep=1000.0))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_the_mpc_cannot_walk_beyond_the_border(name):
    """1.3 x the border, 8 directions, the preset's own MPC: the walked velocity stays in the border
    (the bound is hard), so the command is tracked below 90 %."""
    config = PRESETS[name]
    envelope = command_envelope(config)
    for direction, u in DIRECTIONS.items():
        command = 1.3 * envelope.radius(np.array(u)) * np.array(u)
        walked = _walked(config, command)
        assert not _tracks(walked, command), (direction, command, walked)
        assert walked is None or envelope.contains(walked / 1.01), (direction, walked)


#: Directions the preset's own weights walk at >= 90 % of walk_fraction x the border (hard assertions).
#: Measured (LIPM closed loop, 8 s, mean over the last two periods): talos (footstep weight 10) forward
#: 0.3822 of 0.39375 m/s (97.1 %), backward -0.2184 of -0.225 (97.0 %); hrp2 (Table I, footstep weight
#: 1e-3) forward and backward 0.16866 of 0.16875 (99.9 %).
PRESET_WEIGHTS_TRACK = {"talos": ("forward", "backward"), "hrp2": ("forward", "backward")}

#: The other 6 directions (left, right and the 4 diagonals): the preset's weights walk the sagittal part
#: of the command at >= 90 % but only part of its lateral part -- the cost's velocity term penalises the
#: lateral sway and so prefers a narrow stance (a gain of the cost, not a bound of the envelope; the
#: steered MPC walks them).  Measured lateral walked / commanded, the same in all 6: talos 0.05788 of
#: 0.0819 m/s = 0.707 (diagonals: sagittal 0.07948 of 0.0819 = 0.970); hrp2 0.04290 of 0.0675 = 0.636
#: (diagonals: sagittal 0.06746 of 0.0675 = 0.9995).  Asserted: sagittal within 10 %, lateral in
#: [0.5, 0.9) of the command (at 0.9 or more the direction belongs in PRESET_WEIGHTS_TRACK).
LATERAL_RATIO_RANGE = (0.5, 0.9)

#: Directions whose walk command lies in the nominal step bound (4).  hrp2: all 8 (0.9 x 0.075 = 0.0675
#: < 0.06875).  talos: all 8 too: forward 0.39375 < 0.4375, backward 0.225 < 0.25, laterally 0.9 x
#: 0.091 = 0.0819 < 0.08475 (0.00285 m/s inside; with an S reaching 0.2456 m sideways, 0.9 x 0.057
#: = 0.0513 was 0.00055 m/s outside 0.05075 and only forward and backward were inside).
INSIDE_NOMINAL_BOUND = {"talos": tuple(DIRECTIONS), "hrp2": tuple(DIRECTIONS)}


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_the_mpc_walks_the_walk_fraction_of_the_border_in_8_directions(name):
    """walk_fraction x the border, 8 directions: the command lies in bound (4) in
    :data:`INSIDE_NOMINAL_BOUND` (and outside it in the others, none today); walked at >= 90 % in all 8
    with a footstep weight that makes the MPC realise its command (talos, measured within 0.2 % of the
    command in each: forward 0.39396 of 0.39375, lateral 0.08206 of 0.0819); with the preset's own
    weights at >= 90 % in :data:`PRESET_WEIGHTS_TRACK`, and in the others the sagittal part within 10 %
    and the lateral part at a ratio in :data:`LATERAL_RATIO_RANGE`."""
    config = PRESETS[name]
    envelope = command_envelope(config)
    nominal = CommandEnvelope(nominal_step_bound(config))
    steering = _steering(config)
    low, high = LATERAL_RATIO_RANGE
    for direction, u in DIRECTIONS.items():
        command = envelope.walk_fraction * envelope.radius(np.array(u)) * np.array(u)
        assert nominal.contains(command) == (direction in INSIDE_NOMINAL_BOUND[name]), direction
        walked = _walked(steering, command)
        assert _tracks(walked, command), (direction, command, walked)
        walked = _walked(config, command)
        if direction in PRESET_WEIGHTS_TRACK[name]:
            assert _tracks(walked, command), (direction, command, walked)
        else:
            assert walked is not None, direction
            assert abs(walked[0] - command[0]) <= 0.1 * abs(command[0]) + 1e-4, (direction, command, walked)
            assert low <= walked[1] / command[1] < high, (direction, command, walked)


def test_a_step_region_asymmetric_about_delta_is_walked_beyond_its_nominal_step_bound():
    """S laterally [0.18, 0.26] around delta = 0.2 (forward as hrp2).

    Envelope (1) = (3): |vy| <= (0.26 - 0.18) / 1.6 = 0.05 m/s.  Nominal steps (4), s = max(0.2, 0.19 +
    |vy| t_s): the trailing step s - |vy| t_s >= 0.19 always; the leading one 0.19 + 2 |vy| t_s <= 0.26
    gives |vy| <= 0.07 / 1.6 = 0.04375 m/s (with s = delta, the paper's pair, 0.2 - |vy| t_s >= 0.18 caps
    it at 0.02 / 0.8 = 0.025).

    The LIPM, footstep weight 1000, at 0.04 m/s (between 0.025 and 0.04375): walked at >= 90 % with the
    nominal separation (measured 0.0400), below 90 % with the pair delta +- vy t_s (0.0325: the
    trailing step held near S's bound 0.18 while the cost pulls it to 0.168).  hrp2's own weights under
    0.2 m/s walk the envelope 0.05 (the trailing step on the no-crossing bound 0.18), beyond (4).
    """
    config = _with(PRESETS["hrp2"], step_region=Polygon.rectangle(-0.15, 0.15, 0.18, 0.26))
    envelope = command_envelope(config)
    _check_limits(envelope.limits(), 0.1875, 0.1875, 0.05, tol=1e-7)
    _check_limits(CommandEnvelope(nominal_step_bound(config)).limits(), 0.1875, 0.1875, 0.04375, tol=2e-6)
    command = np.array([0.0, 0.04])
    assert _tracks(_walked(_steering(config), command, duration=11.2), command)
    walked = _walked(_steering(config), command, duration=11.2, nominal=False)
    assert walked is not None and walked[1] < 0.9 * 0.04
    walked = _walked(config, np.array([0.0, 0.2]), duration=11.2)
    assert 0.9 * 0.05 <= walked[1] <= 1.01 * 0.05


def _wide_talos():
    """talos with a wide CoM region C = [+-0.22] x [+-0.18] (0.44 x 0.36), a wide step region S =
    [-0.25, 0.45] x [0.1544, 0.5] and footstep weight 100, built explicitly (the preset is narrower:
    C 0.36 x 0.30, S [-0.2, 0.35] x [0.1544, 0.30], footstep weight 10)."""
    config = PRESETS["talos"]
    robot = dataclasses.replace(
        config.robot,
        com_region=Polygon.centred_rectangle(0.44, 0.36),
        step_region=Polygon.rectangle(-0.25, 0.45, 0.1544, 0.5),
    )
    weights = dataclasses.replace(config.mpc.weights, footstep=100.0)
    return dataclasses.replace(
        config, robot=robot, mpc=dataclasses.replace(config.mpc, weights=weights)
    ).validate()


def test_where_the_com_region_caps_the_envelope_the_mpc_reaches_the_sampled_bound():
    """A wide talos (:func:`_wide_talos`: S = [-0.25, 0.45] x [0.1544, 0.5], C = [+-0.22] x [+-0.18]):
    sideways the step region (1) allows (0.5 - 0.1544) / 1.6 = 0.216 m/s, the continuous C bound (2)
    (2 cy - 0.1544) / 1.6 = (0.36 - 0.1544) / 1.6 = 0.1285 m/s, the sampled gait (3) 0.1800 m/s (the
    nominal steps (4) would allow (0.5 - 0.1544 - 0.01) / 1.6 = 0.20975: they do not cap).  C caps the
    envelope, through the sampled bound (3).  The LIPM with footstep weight 100 under a large command
    (0.3 m/s sideways) walks between 0.9 and 1.01 of (3) (measured 0.1711 m/s, 0.951 of it; under
    0.2 m/s 0.1637, 0.910): (3) is the cap, (2) is wrong."""
    config = _wide_talos()
    assert np.allclose(config.robot.com_region.bounds(), [[-0.22, -0.18], [0.22, 0.18]])
    assert np.allclose(config.robot.step_region.bounds(), [[-0.25, 0.1544], [0.45, 0.5]])
    assert config.mpc.weights.footstep == 100.0
    envelope = command_envelope(config)
    left = envelope.limits()["left"]
    assert CommandEnvelope(step_region_bound(config)).limits()["left"] == pytest.approx(0.216, abs=1e-6)
    assert CommandEnvelope(com_region_bound(config)).limits()["left"] == pytest.approx(0.1285, abs=1e-6)
    assert CommandEnvelope(nominal_step_bound(config)).limits()["left"] == pytest.approx(0.20975, abs=2e-6)
    assert left == pytest.approx(0.1800, abs=1e-4)
    assert 0.1285 + 0.01 < left < 0.216 - 0.01
    walked = _walked(config, np.array([0.0, 0.3]), duration=11.2)
    assert walked is not None and 0.9 * left <= walked[1] <= 1.01 * left, walked


# -------------------------------------------------------------------------------------------- CLI


def test_cli_prints_and_writes_the_envelope(tmp_path, capsys):
    out = tmp_path / "envelope.json"
    assert main(["envelope", "--preset", "hrp2", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "0.1875" in printed and "forward_left" in printed and "walk fraction 0.9" in printed
    data = json.loads(out.read_text())
    assert _same_polygon(
        data["vertices"], [[-0.1875, -0.075], [0.1875, -0.075], [0.1875, 0.075], [-0.1875, 0.075]]
    )
    assert data["walk_fraction"] == 0.9 and data["limits"]["left"] == pytest.approx(0.075)


def test_cli_writes_a_random_timeline_inside_the_walk_polygon(tmp_path):
    path = tmp_path / "timeline.toml"
    assert (
        main(
            [
                "envelope",
                "--preset",
                "talos",
                "--random-timeline",
                str(path),
                "--duration",
                "30",
                "--seed",
                "3",
            ]
        )
        == 0
    )
    timeline = CommandTimeline.load(path)
    envelope = command_envelope(PRESETS["talos"])
    assert timeline.changes()[0] == 0.0 and timeline.changes()[-1] < 30.0
    assert all(envelope.contains(e.velocity, envelope.walk_fraction) for e in timeline.entries)


def test_cli_bad_inputs_exit_2(tmp_path, capsys):
    assert main(["envelope", "--preset", "talos_nominal", "--walk-fraction", "0"]) == 2
    assert "--walk-fraction" in capsys.readouterr().err
    assert main(["envelope", "--random-timeline", str(tmp_path / "t.txt")]) == 2
    assert "--random-timeline" in capsys.readouterr().err
    assert main(["envelope", "--plot", str(tmp_path / "plot.svg")]) == 2
    assert main(["envelope", "--json", str(tmp_path / "missing" / "e.json")]) == 2


def test_cli_plot(tmp_path):
    pytest.importorskip("matplotlib")
    path = tmp_path / "envelope.png"
    assert main(["envelope", "--preset", "hrp2", "--plot", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
