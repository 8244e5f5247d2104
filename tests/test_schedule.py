"""Step schedule (19), (27)-(28): feet per sample, shift by one sample, step insertion, foot switch."""

import numpy as np

from humanoid_srf.params import hrp2
from humanoid_srf.schedule import (
    Phase,
    Side,
    TransitionKind,
    cycle_phases,
    foot_indices,
    next_phase,
    selection_matrices,
    steps_in_horizon,
    transition_kind,
)

MPC = hrp2().mpc  # T = 0.1, N = 16, t_s = 0.8 -> P = 8, m = 2


def test_feet_per_sample_at_start_of_step():
    j = foot_indices(Phase(0, Side.RIGHT, 2), MPC)
    assert j.tolist() == [0] * 8 + [1] * 9  # 8 samples on the current foot, terminal on step 1


def test_schedule_shifts_by_one_sample():
    for phase in cycle_phases(MPC):
        following = next_phase(phase, MPC)
        now, later = foot_indices(phase, MPC), foot_indices(following, MPC)
        shift = 1 if following.support != phase.support else 0
        # sample k+1 now is sample k later (same foot, re-indexed after a switch); only the end of the
        # horizon may change, where a new step enters
        assert np.array_equal(now[1:-1] - shift, later[:-2])


def test_step_insertion_and_switch_points():
    kinds = [transition_kind(p, MPC) for p in cycle_phases(MPC)]
    per_side = kinds[:8]
    assert per_side[0] is TransitionKind.NEW_STEP  # 0 -> 1: step 2 enters at the end of the horizon
    assert per_side[7] is TransitionKind.SWITCH  # 7 -> 0: the support foot changes
    assert all(k is TransitionKind.ORDINARY for k in per_side[1:7])
    assert kinds[8:] == per_side
    assert next_phase(Phase(7, Side.RIGHT, 2), MPC) == Phase(0, Side.LEFT, 2)
    assert steps_in_horizon(Phase(0, Side.RIGHT, 2), MPC) == 1
    assert steps_in_horizon(Phase(1, Side.RIGHT, 2), MPC) == 2


def test_selection_matrices_partition_the_samples():
    for phase in cycle_phases(MPC):
        V0, V1 = selection_matrices(phase, MPC)
        assert V0.shape == (17, 1) and V1.shape == (17, 2)
        assert np.all(V0.sum(axis=1) + V1.sum(axis=1) == 1)


def test_stopping_lets_no_new_step_enter_and_ends_standing():
    phase = Phase(3, Side.RIGHT, 2)
    seen = []
    for _ in range(40):
        following = next_phase(phase, MPC, walking=False)
        assert steps_in_horizon(following, MPC) <= steps_in_horizon(phase, MPC)
        phase = following
        seen.append(phase)
    assert phase.steps == 0 and np.all(foot_indices(phase, MPC) == 0)
    assert next_phase(phase, MPC, walking=False) == phase
