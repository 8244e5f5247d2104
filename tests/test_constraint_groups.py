"""The registry of constraint groups (humanoid_srf.constraint_groups): every row of a constraint set
belongs to a registered group, the tightening refuses a group it has no margins for, and the
violation reports name every group."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from humanoid_srf.constraint_groups import (
    CONSTRAINT_GROUPS,
    STEP,
    TERMINAL,
    ConstraintGroup,
    UnknownConstraintGroupError,
    constraint_group,
)
from humanoid_srf.constraints import build_constraints
from humanoid_srf.mpc import InfeasibleMPCError
from humanoid_srf.params import preset
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.tightening import StageMargins, stage_margins


def _robust_margins() -> tuple[StageMargins, int]:
    config = preset("talos")
    margins = stage_margins(config, Phase(3, Side.RIGHT, config.mpc.steps))
    assert margins is not None
    return margins, config.mpc.horizon


def test_the_registry_names_each_group_once_with_its_equation():
    names = [group.name for group in CONSTRAINT_GROUPS]
    assert names == ["cop", "com", "step", "terminal"]
    assert [group.equation for group in CONSTRAINT_GROUPS] == ["(10)", "(11)", "(12)", "(13)"]
    assert all(constraint_group(name).name == name for name in names)
    assert [group.name for group in CONSTRAINT_GROUPS if group.tightened] == ["cop", "com"]
    assert [group.name for group in CONSTRAINT_GROUPS if group.equality] == ["terminal"]


def test_an_unknown_group_name_is_refused_with_the_known_ones():
    with pytest.raises(UnknownConstraintGroupError, match=r"'heel'.*cop, com, step, terminal"):
        constraint_group("heel")
    impostor = ConstraintGroup("cop", "(99)", "not the registered cop", tightened="com")
    with pytest.raises(KeyError):
        constraint_group(impostor)


@pytest.mark.parametrize(
    ("group", "error"),
    [
        ("heel", UnknownConstraintGroupError),
        (ConstraintGroup("heel", "(99)", "a made-up group", tightened="cop"), UnknownConstraintGroupError),
        (STEP, ValueError),
        ("terminal", ValueError),
    ],
    ids=["unknown-name", "unregistered-group", "step", "terminal"],
)
def test_the_tightening_refuses_a_group_it_has_no_margins_for(group, error):
    margins, horizon = _robust_margins()
    normals = np.array([[1.0, 0.0]])
    for frames in (None, np.full(horizon, 0.2)):
        with pytest.raises(error):
            margins.row_margins(group, horizon, normals, frames)


def test_the_tightening_reads_each_tightened_groups_own_table():
    margins, horizon = _robust_margins()
    normals = np.array([[1.0, 0.0], [0.0, 1.0]])
    np.testing.assert_array_equal(margins.row_margins("cop", horizon, normals), margins.cop[horizon])
    np.testing.assert_array_equal(margins.row_margins("com", horizon, normals), margins.com[horizon])


@pytest.mark.parametrize("name", ["talos_nominal", "talos"])
def test_every_group_of_a_constraint_set_is_registered_and_reported(name):
    config = preset(name)
    cs = build_constraints(config, Phase(0, Side.RIGHT, config.mpc.steps))
    present = {*cs.groups, *cs.eq_groups}
    assert present == {group.name for group in CONSTRAINT_GROUPS}
    assert set(cs.eq_groups) == {TERMINAL.name}
    assert cs.present_groups() == CONSTRAINT_GROUPS
    report = cs.violation(np.zeros(cs.E.shape[1]), np.zeros(cs.F.shape[1]))
    assert list(report) == [group.name for group in CONSTRAINT_GROUPS]


def test_a_row_of_an_unregistered_group_fails_the_report():
    config = preset("talos_nominal")
    cs = build_constraints(config, Phase(0, Side.RIGHT, config.mpc.steps))
    forged = dataclasses.replace(cs, groups=("heel", *cs.groups[1:]))
    with pytest.raises(UnknownConstraintGroupError):
        forged.violation(np.zeros(cs.E.shape[1]), np.zeros(cs.F.shape[1]))


def test_the_infeasibility_message_labels_groups_with_their_equation():
    error = InfeasibleMPCError(np.zeros(6), np.zeros(2), Phase(0, Side.RIGHT, 2), {"com": 0.01})
    assert "com (11) (slack 0.01 m)" in str(error)
    with pytest.raises(UnknownConstraintGroupError):
        InfeasibleMPCError(np.zeros(6), np.zeros(2), Phase(0, Side.RIGHT, 2), {"heel": 0.01})
