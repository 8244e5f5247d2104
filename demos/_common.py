"""Shared by the demo scripts: run one certified walk, record it, print the summary.

Every demo takes ``--out FILE.rrd`` (default ``<demo>.rrd``), ``--duration S`` (walking time; default
the demo's own) and ``--cache-dir DIR`` (reuse the certificate verdict cached there; default: certify
afresh).  ``tests/test_demos.py`` runs each demo briefly with these.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

from humanoid_srf.params import ConfigError, check_walkable, preset
from humanoid_srf.recording.mujoco_meshes import robot_recorder
from humanoid_srf.walking.gate import CertificateRefusedError, certified_walk
from humanoid_srf.walking.loop import WalkSettings


def demo_arguments(name: str, description: str, duration: float) -> argparse.Namespace:
    """Parse the command line of the demo ``name`` (whose walk lasts ``duration`` seconds by default)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument(
        "--out", type=Path, default=Path(f"{name}.rrd"), help=f"recording (default {name}.rrd)"
    )
    parser.add_argument(
        "--duration", type=float, default=duration, help=f"walking time [s] (default {duration:g})"
    )
    parser.add_argument("--cache-dir", type=Path, help="certificate cache to reuse (default: certify afresh)")
    return parser.parse_args()


def run_demo(
    name: str,
    description: str,
    settings: Callable[[float], WalkSettings],
    duration: float,
    preset_name: str = "talos",
) -> int:
    """Certify the preset ``preset_name``, walk ``settings(duration)`` (``duration`` overridden by
    ``--duration``) with its robot and record it.

    Returns the exit code: 0 walked, 1 refused or fell, 2 bad input.
    """
    args = demo_arguments(name, description, duration)
    config = preset(preset_name)
    recorder = robot_recorder(check_walkable(config), args.out)
    try:
        summary, verdict = certified_walk(
            config, settings(args.duration), recorder.add, progress=print, cache_dir=args.cache_dir
        )
        recorder.set_certificate(verdict.markdown())
    except CertificateRefusedError as refused:
        print(refused, file=sys.stderr)
        return 1
    except ConfigError as error:
        print(f"{name}: error: {error}", file=sys.stderr)
        return 2
    finally:
        recorder.close()
    print(json.dumps(summary.to_dict(), indent=2))
    print(f"wrote {args.out}; open it with `rerun {args.out}`")
    return 1 if summary.fell else 0
