"""Shared by the demo scripts: run one certified walk, record it, print the summary."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from humanoid_srf.params import talos
from humanoid_srf.recording import SceneConfig, WalkRecorder
from humanoid_srf.recording.mujoco_meshes import visual_meshes
from humanoid_srf.robot.mjcf import SOLE_HALF_LENGTH, SOLE_HALF_WIDTH, load_mujoco_model
from humanoid_srf.walking.gate import CertificateRefusedError, certified_walk
from humanoid_srf.walking.loop import WalkSettings


def run_demo(name: str, settings: WalkSettings, description: str) -> int:
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument(
        "--out", type=Path, default=Path(f"{name}.rrd"), help=f"recording (default {name}.rrd)"
    )
    args = parser.parse_args()
    scene = SceneConfig(2 * SOLE_HALF_LENGTH, 2 * SOLE_HALF_WIDTH)
    recorder = WalkRecorder(args.out, visual_meshes(load_mujoco_model()), scene)
    try:
        summary, verdict = certified_walk(talos(), settings, recorder.add, progress=print)
        recorder.set_certificate(f"certificate holds: {verdict.holds}\n\n```\n{verdict.summary}\n```")
    except CertificateRefusedError as refused:
        print(refused, file=sys.stderr)
        return 1
    finally:
        recorder.close()
    print(json.dumps(summary.to_dict(), indent=2))
    print(f"wrote {args.out}; open it with `rerun {args.out}`")
    return 1 if summary.fell else 0
