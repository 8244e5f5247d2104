"""Talos stands, walks forward at 0.3 m/s, is told to stop at t = 7 s and ends standing still.

python demos/start_walk_stop.py [--out FILE.rrd] [--duration S] [--cache-dir DIR]

The default run lasts 12 s; with ``--duration S`` the stop comes at the same fraction of the run,
``7 * S / 12`` seconds, so that a shorter run is still told to stop.
"""

from __future__ import annotations

import sys

from _common import run_demo

from humanoid_srf.walking.loop import WalkSettings

#: The default run: walking time and time of the stop command [s].
DURATION, STOP_AT = 12.0, 7.0


def settings(duration: float) -> WalkSettings:
    """Forward at 0.3 m/s, told to stop at ``7/12`` of ``duration`` (at exactly 7 s of the default 12 s)."""
    return WalkSettings(duration=duration, speed=0.3, stop_at=STOP_AT * duration / DURATION)


if __name__ == "__main__":
    sys.exit(run_demo("start_walk_stop", __doc__.splitlines()[0], settings, duration=DURATION))
