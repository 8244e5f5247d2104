"""Talos stands, walks forward at 0.3 m/s, is told to stop at t = 7 s and ends standing still.

python demos/start_walk_stop.py [--out FILE.rrd]
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings

if __name__ == "__main__":
    settings = WalkSettings(duration=12.0, speed=0.3, stop_at=7.0)
    sys.exit(run_demo("start_walk_stop", settings, __doc__.splitlines()[0]))
