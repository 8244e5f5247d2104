"""Locate the robot files shipped by the ``example-robot-data`` package (no loader package needed).

``example-robot-data`` >= 4.4 installs only data files, under
``<site-packages>/cmeel.prefix/share/example-robot-data/robots``. This module finds that folder with
``sysconfig``/``site`` search paths; a robot spec names its files relative to it.
"""

from __future__ import annotations

import contextlib
import os
import site
import sys
import sysconfig
from pathlib import Path

from humanoid_srf.errors import HumanoidSRFError

ROBOTS_SUBDIR = Path("cmeel.prefix") / "share" / "example-robot-data" / "robots"
ROBOTS_ENV_VAR = "EXAMPLE_ROBOT_DATA_ROBOTS"


class RobotDataNotFoundError(HumanoidSRFError, FileNotFoundError):
    """The example-robot-data robots folder (or a file inside it) could not be found."""

    def __init__(self, what: str, searched: list[Path]) -> None:
        self.searched = list(searched)
        lines = "\n  ".join(str(p) for p in self.searched) or "(no candidate path)"
        super().__init__(
            f"{what} not found. Searched:\n  {lines}\n"
            f"Install it with `pip install 'example-robot-data>=6,<7'` "
            f"or set ${ROBOTS_ENV_VAR} to the robots folder."
        )


def _candidate_roots() -> list[Path]:
    """Site-packages style folders that may hold ``cmeel.prefix`` (deduplicated, in search order)."""
    roots: list[str] = []
    for key in ("purelib", "platlib"):
        path = sysconfig.get_paths().get(key)
        if path:
            roots.append(path)
    with contextlib.suppress(AttributeError):  # some virtualenv flavours lack it
        roots.extend(site.getsitepackages())
    user_site = site.getusersitepackages() if hasattr(site, "getusersitepackages") else None
    if isinstance(user_site, str):
        roots.append(user_site)
    roots.extend(p for p in sys.path if p.endswith("site-packages"))
    unique: list[Path] = []
    for r in roots:
        p = Path(r)
        if p not in unique:
            unique.append(p)
    return unique


def robots_dir() -> Path:
    """Return the installed ``example-robot-data`` robots folder.

    The environment variable ``EXAMPLE_ROBOT_DATA_ROBOTS`` overrides the search.

    Raises:
        RobotDataNotFoundError: no candidate folder exists.
    """
    override = os.environ.get(ROBOTS_ENV_VAR)
    if override:
        path = Path(override)
        if path.is_dir():
            return path
        raise RobotDataNotFoundError(f"${ROBOTS_ENV_VAR} folder", [path])
    searched = [root / ROBOTS_SUBDIR for root in _candidate_roots()]
    for path in searched:
        if path.is_dir():
            return path
    raise RobotDataNotFoundError("example-robot-data robots folder", searched)


def robot_file(rel: Path | str) -> Path:
    """Return ``robots_dir() / rel``, raising :class:`RobotDataNotFoundError` when the file is missing."""
    path = robots_dir() / rel
    if not path.exists():
        raise RobotDataNotFoundError(f"robot file {rel}", [path])
    return path
