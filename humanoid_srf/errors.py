"""The exception root of the package: every error the library raises on purpose is a
:class:`HumanoidSRFError`, so that a caller can catch them all in one ``except``.

The concrete errors live next to the code that raises them (``ConfigError`` in
:mod:`humanoid_srf.params`, ``InfeasibleMPCError`` in :mod:`humanoid_srf.mpc`,
``CertificateRefusedError`` in :mod:`humanoid_srf.walking.gate`, ``RobotDataNotFoundError`` in
:mod:`humanoid_srf.robot.paths`); each also derives from the matching built-in exception
(``ValueError``, ``RuntimeError``, ``FileNotFoundError``), so handlers of those catch it too.
"""

from __future__ import annotations


class HumanoidSRFError(Exception):
    """Root of every error raised on purpose by :mod:`humanoid_srf`."""


__all__ = ["HumanoidSRFError"]
