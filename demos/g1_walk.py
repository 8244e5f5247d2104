"""Unitree G1 walks forward for 10 s at 0.3 m/s in MuJoCo under its certified MPC; writes g1_walk.rrd.

python demos/g1_walk.py [--out FILE.rrd] [--duration S] [--cache-dir DIR]
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings


def settings(duration: float) -> WalkSettings:
    """Forward at 0.3 m/s (the g1 spec's speed) for ``duration`` seconds."""
    return WalkSettings(duration=duration, speed=0.3)


if __name__ == "__main__":
    sys.exit(run_demo("g1_walk", __doc__.splitlines()[0], settings, duration=10.0, preset_name="g1"))
