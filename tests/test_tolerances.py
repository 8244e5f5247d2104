"""The shared tolerances (humanoid_srf.tolerances) are the ones the verifier, the command line, the
regions and the loops use."""

from __future__ import annotations

import inspect

import numpy as np

from humanoid_srf import tolerances
from humanoid_srf.cli import build_parser
from humanoid_srf.feasibility import TOL, certify
from humanoid_srf.params import Polygon
from humanoid_srf.simulation import VelocityCommand, command_at
from humanoid_srf.walking.settings import Push


def test_the_verdict_tolerance_is_the_verifiers_and_the_clis_default():
    assert TOL == tolerances.VERDICT_TOL
    assert inspect.signature(certify).parameters["tol"].default == tolerances.VERDICT_TOL
    args = build_parser().parse_args(["verify", "--preset", "hrp2"])
    assert args.tol == tolerances.VERDICT_TOL


def test_every_tolerance_is_documented_with_a_unit():
    for name in tolerances.__all__:
        value = getattr(tolerances, name)
        assert isinstance(value, float) and 0.0 < value < 1e-6, name
    source = inspect.getsource(tolerances)
    for name in tolerances.__all__:
        docstring = source.split(f"{name} = ")[1].split('"""')[1]
        assert "[" in docstring and "]" in docstring, f"{name} has no unit in its docstring"


def test_a_point_within_the_geometry_tolerance_is_in_the_region():
    square = Polygon(A=((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)), b=(1.0, 1.0, 1.0, 1.0))
    assert square.contains(np.array([1.0 + 0.5 * tolerances.GEOMETRY_TOL, 0.0]))
    assert not square.contains(np.array([1.0 + 2.0 * tolerances.GEOMETRY_TOL, 0.0]))


def test_events_are_in_force_within_the_time_tolerance():
    almost = 3.0 - 0.5 * tolerances.TIME_TOL
    assert command_at([VelocityCommand(0.0), VelocityCommand(3.0, vx=0.1)], almost).vx == 0.1
    push = Push(time=1.6, force=(10.0, 0.0), duration=0.1)
    assert push.active(almost - 1.4)
    assert not push.active(1.7 - 0.5 * tolerances.TIME_TOL)
