"""Certified humanoid walking: LIPM MPC, strong-recursive-feasibility certificate, Talos and G1 in
MuJoCo.

The names a user needs, in one place::

    import humanoid_srf as hs

    config = hs.preset("talos")                        # or hs.load_config("my.toml")
    certificate = hs.certify(config, stopping=True)    # Definition 1 at every transition
    summary, verdict = hs.certified_walk(config, hs.WalkSettings(duration=8.0))

``import humanoid_srf`` stays light: the parameters and the constraint builder (NumPy only) are
imported with it; the MPC (DAQP, proxsuite), the verifier (SciPy, HiGHS) and everything that needs MuJoCo or
Pinocchio (:mod:`humanoid_srf.walking`, :mod:`humanoid_srf.robot`) are imported on first use of one of
their names.  The layers themselves (``humanoid_srf.params``, ``humanoid_srf.feasibility``, ...) stay
importable as before.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from humanoid_srf.constraints import build_constraints
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.params import (
    PRESETS,
    ConfigError,
    CostWeights,
    MPCParameters,
    Polygon,
    RobotGeometry,
    RobotSpec,
    WalkingConfig,
    builtin_spec,
    g1,
    hrp2,
    load_config,
    load_spec,
    preset,
    save_config,
    talos,
)
from humanoid_srf.version import __version__

if TYPE_CHECKING:
    from humanoid_srf.feasibility import certify
    from humanoid_srf.mpc import InfeasibleMPCError, WalkingMPC
    from humanoid_srf.robot.paths import RobotDataNotFoundError
    from humanoid_srf.walking.gate import CertificateRefusedError, certified_walk
    from humanoid_srf.walking.loop import WalkSettings, walk


#: Names imported on first access (their modules pull in DAQP, proxsuite, SciPy, MuJoCo or Pinocchio).
_LAZY = {
    "WalkingMPC": "humanoid_srf.mpc",
    "InfeasibleMPCError": "humanoid_srf.mpc",
    "certify": "humanoid_srf.feasibility",
    "walk": "humanoid_srf.walking.loop",
    "WalkSettings": "humanoid_srf.walking.loop",
    "certified_walk": "humanoid_srf.walking.gate",
    "CertificateRefusedError": "humanoid_srf.walking.gate",
    "RobotDataNotFoundError": "humanoid_srf.robot.paths",
}


def __getattr__(name: str) -> Any:
    """Import a heavy name of :data:`__all__` on first access (then it is a plain module attribute)."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's attributes, the lazy names included."""
    return sorted({*globals(), *_LAZY})


__all__ = [
    "PRESETS",
    "CertificateRefusedError",
    "ConfigError",
    "CostWeights",
    "HumanoidSRFError",
    "InfeasibleMPCError",
    "MPCParameters",
    "Polygon",
    "RobotDataNotFoundError",
    "RobotGeometry",
    "RobotSpec",
    "WalkSettings",
    "WalkingConfig",
    "WalkingMPC",
    "__version__",
    "build_constraints",
    "builtin_spec",
    "certified_walk",
    "certify",
    "g1",
    "hrp2",
    "load_config",
    "load_spec",
    "preset",
    "save_config",
    "talos",
    "walk",
]
