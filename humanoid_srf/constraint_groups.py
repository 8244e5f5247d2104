"""The constraint groups of (2): one :class:`ConstraintGroup` per family of rows, and their registry.

A :class:`~humanoid_srf.constraints.ConstraintSet` names the group of each of its rows by
:attr:`ConstraintGroup.name` (plain strings, so that certificates and exports serialise them as
they are); every consumer that needs more than the name (the paper's equation, whether and how the
tightening of :mod:`humanoid_srf.tightening` treats the rows, whether they are equalities) looks
the group up here, by :func:`constraint_group`, which refuses a name it does not know.

This module imports nothing of the package: the constraint builder, the tightening, the MPC and
the verifier all read it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from humanoid_srf.errors import HumanoidSRFError

__all__ = [
    "COM",
    "CONSTRAINT_GROUPS",
    "COP",
    "STEP",
    "TERMINAL",
    "ConstraintGroup",
    "Tightened",
    "UnknownConstraintGroupError",
    "constraint_group",
]

#: Which margin table of :class:`~humanoid_srf.tightening.StageMargins` tightens a group's rows:
#: the CoP's (a row on the CoP (9) of the sample) or the CoM position's.
Tightened = Literal["cop", "com"]


@dataclass(frozen=True)
class ConstraintGroup:
    """One family of rows of (2).

    Attributes:
        name: the name the rows carry in :attr:`~humanoid_srf.constraints.ConstraintSet.groups`.
        equation: the paper's label of the constraint, e.g. ``"(10)"``.
        description: what the rows bound, in a few words (for reports).
        tightened: the margin table the tightening subtracts from the rows' bounds for a
            disturbance box (:data:`Tightened`), None for rows it leaves untouched.
        equality: the rows are equalities (``E_eq x + F_eq U = d_eq``), not inequalities.
    """

    name: str
    equation: str
    description: str
    tightened: Tightened | None = None
    equality: bool = False

    def label(self) -> str:
        """``name (equation)``, as reports print the group."""
        return f"{self.name} {self.equation}"


#: (10): the CoP of each constraint sample in the sole of its support foot.
COP = ConstraintGroup("cop", "(10)", "the CoP in the support sole", tightened="cop")
#: (11): the CoM of each constraint sample in the region C of its support foot.
COM = ConstraintGroup("com", "(11)", "the CoM in the region C of the support foot", tightened="com")
#: (12): each predicted footstep in the step region S of the foot before it.
STEP = ConstraintGroup("step", "(12)", "each footstep in the step region of the previous foot")
#: (13): the terminal constraint at sample N (equalities).
TERMINAL = ConstraintGroup("terminal", "(13)", "the terminal state at sample N", equality=True)

#: Every constraint group, in the order their rows appear in a constraint set.
CONSTRAINT_GROUPS: tuple[ConstraintGroup, ...] = (COP, COM, STEP, TERMINAL)

_BY_NAME = {group.name: group for group in CONSTRAINT_GROUPS}


class UnknownConstraintGroupError(HumanoidSRFError, KeyError):
    """A constraint group name that is not in :data:`CONSTRAINT_GROUPS`."""

    def __init__(self, name: str) -> None:
        known = ", ".join(_BY_NAME)
        super().__init__(f"unknown constraint group {name!r} (the groups are {known})")
        self.name = name

    def __str__(self) -> str:  # KeyError would print the message quoted
        return str(self.args[0])


def constraint_group(group: str | ConstraintGroup) -> ConstraintGroup:
    """The registered group named ``group`` (a group itself is returned as it is, once checked to be
    registered).  Raises :class:`UnknownConstraintGroupError` for any other."""
    name = group.name if isinstance(group, ConstraintGroup) else group
    found = _BY_NAME.get(name)
    if found is None or (isinstance(group, ConstraintGroup) and group != found):
        raise UnknownConstraintGroupError(name)
    return found
