"""Talos walks sideways (0.05 m/s command, to its left) for 12 s; writes lateral_walk.rrd.

python demos/lateral_walk.py [--out FILE.rrd] [--duration S] [--cache-dir DIR]
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings


def settings(duration: float) -> WalkSettings:
    """Sideways at 0.05 m/s (to the left) for ``duration`` seconds."""
    return WalkSettings(duration=duration, speed=0.0, lateral=0.05)


if __name__ == "__main__":
    sys.exit(run_demo("lateral_walk", __doc__.splitlines()[0], settings, duration=12.0))
