"""Talos walks sideways (0.05 m/s command, to its left) for 12 s; writes lateral_walk.rrd.

python demos/lateral_walk.py [--out FILE.rrd]
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings

if __name__ == "__main__":
    settings = WalkSettings(duration=12.0, speed=0.0, lateral=0.05)
    sys.exit(run_demo("lateral_walk", settings, __doc__.splitlines()[0]))
