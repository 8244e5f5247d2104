"""Talos walks forward for 8 s at 0.3 m/s in MuJoCo under the certified MPC; writes short_walk.rrd.

python demos/short_walk.py [--out FILE.rrd] [--duration S] [--cache-dir DIR]
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings


def settings(duration: float) -> WalkSettings:
    """Forward at 0.3 m/s for ``duration`` seconds."""
    return WalkSettings(duration=duration, speed=0.3)


if __name__ == "__main__":
    sys.exit(run_demo("short_walk", __doc__.splitlines()[0], settings, duration=8.0))
