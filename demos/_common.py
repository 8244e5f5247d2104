"""Shared by the demo scripts: run one certified walk, record it, print the summary."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from humanoid_srf.params import talos
from humanoid_srf.recording.mujoco_meshes import talos_recorder
from humanoid_srf.walking.gate import CertificateRefusedError, certified_walk
from humanoid_srf.walking.loop import WalkSettings


def run_demo(name: str, settings: WalkSettings, description: str) -> int:
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument(
        "--out", type=Path, default=Path(f"{name}.rrd"), help=f"recording (default {name}.rrd)"
    )
    args = parser.parse_args()
    recorder = talos_recorder(args.out)
    try:
        summary, verdict = certified_walk(talos(), settings, recorder.add, progress=print)
        recorder.set_certificate(verdict.markdown())
    except CertificateRefusedError as refused:
        print(refused, file=sys.stderr)
        return 1
    finally:
        recorder.close()
    print(json.dumps(summary.to_dict(), indent=2))
    print(f"wrote {args.out}; open it with `rerun {args.out}`")
    return 1 if summary.fell else 0
