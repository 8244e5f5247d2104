"""The exception root of the package: every error the library raises on purpose is a
:class:`HumanoidSRFError`, so that a caller can catch them all in one ``except``.

The concrete errors live next to the code that raises them (``ConfigError`` in
:mod:`humanoid_srf.params`, ``InfeasibleMPCError`` in :mod:`humanoid_srf.mpc`,
``CertificateRefusedError`` in :mod:`humanoid_srf.walking.gate`, ``RobotDataNotFoundError`` in
:mod:`humanoid_srf.robot.paths`); each also derives from the matching built-in exception
(``ValueError``, ``RuntimeError``, ``FileNotFoundError``), so handlers of those catch it too.
"""

from __future__ import annotations

from pathlib import Path


class HumanoidSRFError(Exception):
    """Root of every error raised on purpose by :mod:`humanoid_srf`."""


class PathError(HumanoidSRFError):
    """An error about one file or directory: ``path``, and ``reason``, one line that names it
    (the root of :class:`~humanoid_srf.atomic_io.OutputPathError` and
    :class:`~humanoid_srf.input_io.InputFileError`)."""

    def __init__(self, path: str | Path, reason: str) -> None:
        super().__init__(reason)
        self.path = Path(path)
        self.reason = reason


__all__ = ["HumanoidSRFError", "PathError"]
