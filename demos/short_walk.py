"""Talos walks forward for 8 s at 0.3 m/s in MuJoCo under the certified MPC; writes short_walk.rrd.

python demos/short_walk.py [--out FILE.rrd]
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings

if __name__ == "__main__":
    sys.exit(run_demo("short_walk", WalkSettings(duration=8.0, speed=0.3), __doc__.splitlines()[0]))
