"""Benchmark: cost of recording a walk to Rerun, per simulated frame, and the size of the file.

Usage: python benchmarks/bench_recording.py [--duration 10] [--rate 50] [--bodies 52] [--vertices 800]

Synthetic walk with ``--bodies`` moving bodies, one mesh of about ``--vertices`` vertices each, all the
balance points / polygons / plots (DCM and ZMP references, the stabilizer's desired ZMP, a 0.1 s push
every 2 s; ``--no-optional`` leaves those optional fields out: the cost of the bare frame), the top view
and an MPC plan every 0.1 s.  Prints, per frame (median over frames):
building the ``FrameRecord`` (what the loop pays to copy its arrays), ``WalkRecorder.add_frame``, and the
``close`` time (all ``send_columns`` calls plus the file footer) divided by the number of frames; then
the set-up time (static meshes) and the file size.  A second run logs each frame directly with
``rec.log`` per entity (no buffering), for comparison.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import rerun as rr

from humanoid_srf.recording import FrameRecord, MeshGeometry, PlanRecord, SceneConfig, WalkRecorder
from humanoid_srf.recording.rerun_log import body_entity, quat_wxyz_to_xyzw

SCENE = SceneConfig(sole_length=0.221, sole_width=0.134)


def sphere_mesh(name: str, body: str, n_vertices: int, radius: float = 0.05) -> MeshGeometry:
    """A UV sphere with about ``n_vertices`` vertices."""
    n = max(3, int(np.sqrt(n_vertices)))
    theta, phi = np.meshgrid(np.linspace(0, np.pi, n), np.linspace(0, 2 * np.pi, n, endpoint=False))
    vertices = radius * np.column_stack(
        [(np.sin(theta) * np.cos(phi)).ravel(), (np.sin(theta) * np.sin(phi)).ravel(), np.cos(theta).ravel()]
    )
    faces = []
    for i in range(n):
        for j in range(n - 1):
            a, b = i * n + j, ((i + 1) % n) * n + j
            faces += [[a, b, b + 1], [a, b + 1, a + 1]]
    return MeshGeometry(name=name, body=body, vertices=vertices, faces=faces)


def frame_arrays(
    k: int, rate: float, n_bodies: int, rng: np.random.Generator, optional: bool = True
) -> dict[str, object]:
    """The raw arrays a walking loop would have at frame ``k`` (not yet copied into a record)."""
    t = k / rate
    x = 0.2 * t
    pushed = optional and (t % 2.0) < 0.1
    extras = {
        "dcm_reference": np.array([x + 0.05, 0.0]) if optional else None,
        "zmp_reference": np.array([x, 0.01]) if optional else None,
        "zmp_desired": np.array([x + 0.005, 0.015]) if optional else None,
        "push_force": np.array([0.0, 150.0, 0.0]) if pushed else None,
        "push_point": np.array([x, 0.0, 1.0]) if pushed else None,
    }
    return extras | {
        "time": t,
        "body_positions": rng.normal(size=(n_bodies, 3)) * 0.3 + [x, 0.0, 0.6],
        "body_quats_wxyz": np.tile([1.0, 0.0, 0.0, 0.0], (n_bodies, 1)),
        "com": np.array([x, 0.0, 0.88]),
        "com_reference": np.array([x, 0.0, 0.88]),
        "cop_measured": np.array([x, 0.02, 0.0]),
        "capture_point": np.array([x + 0.05, 0.0, 0.0]),
        "support_polygon": np.array(
            [[x + 0.11, 0.17, 0], [x - 0.11, 0.17, 0], [x - 0.11, -0.17, 0], [x + 0.11, -0.17, 0]]
        ),
        "left_foot": np.array([x, 0.1, 0.0]),
        "right_foot": np.array([x, -0.1, 0.0]),
        "com_velocity": np.array([0.2, 0.0]),
        "velocity_command": np.array([0.2, 0.0]),
        "cop_bounds": np.array([[x - 0.11, x + 0.11], [-0.17, 0.17]]),
        "mpc_ms": 1.0,
        "ik_ms": 0.2,
    }


def plan_at(t: float, horizon: int = 16) -> PlanRecord:
    """A plan with two footsteps and straight predicted curves."""
    s = np.linspace(0.0, 1.6, horizon + 1)
    line = np.column_stack([0.2 * (t + s), np.zeros_like(s)])
    steps = [[0.2 * t + 0.2, -0.1], [0.2 * t + 0.4, 0.1]]
    return PlanRecord(
        time=t, footsteps=steps, predicted_com=line, predicted_cop=line, support_foot=[0.2 * t, 0.1]
    )


def run_buffered(path: Path, args: argparse.Namespace) -> dict[str, float]:
    """Record through :class:`WalkRecorder`; returns timings [µs per frame] and sizes."""
    names = tuple(f"body_{i:02d}" for i in range(args.bodies))
    meshes = [sphere_mesh("visual", b, args.vertices) for b in names]
    rng = np.random.default_rng(0)
    n = round(args.duration * args.rate)
    plan_every = max(1, round(0.1 * args.rate))
    t0 = time.perf_counter()
    recorder = WalkRecorder(path, meshes, SCENE, certificate_text="benchmark")
    setup = time.perf_counter() - t0
    build, add = np.empty(n), np.empty(n)
    for k in range(n):
        raw = frame_arrays(k, args.rate, args.bodies, rng, args.optional)
        t1 = time.perf_counter()
        frame = FrameRecord(body_names=names, **raw)
        t2 = time.perf_counter()
        recorder.add_frame(frame)
        if k % plan_every == 0:
            recorder.add_plan(plan_at(frame.time))
        t3 = time.perf_counter()
        build[k], add[k] = t2 - t1, t3 - t2
    t4 = time.perf_counter()
    recorder.close()
    close = time.perf_counter() - t4
    return {
        "frames": n,
        "build_us": np.median(build) * 1e6,
        "add_us": np.median(add) * 1e6,
        "close_us_per_frame": close / n * 1e6,
        "close_s": close,
        "setup_s": setup,
        "size_mb": path.stat().st_size / 1e6,
    }


def run_direct(path: Path, args: argparse.Namespace) -> dict[str, float]:
    """Log every frame at once with one ``rec.log`` per body (the unbuffered alternative)."""
    rng = np.random.default_rng(0)
    n = round(args.duration * args.rate)
    rec = rr.RecordingStream("bench_direct")
    rec.save(path)
    names = [body_entity(f"body_{i:02d}") for i in range(args.bodies)]
    per_frame = np.empty(n)
    for k in range(n):
        raw = frame_arrays(k, args.rate, args.bodies, rng)
        t1 = time.perf_counter()
        rec.set_time("sim_time", duration=raw["time"])
        quats = quat_wxyz_to_xyzw(raw["body_quats_wxyz"])
        for j, entity in enumerate(names):
            rec.log(entity, rr.Transform3D(translation=raw["body_positions"][j], quaternion=quats[j]))
        for key in ("com", "com_reference", "cop_measured", "capture_point"):
            rec.log(f"world/{key}", rr.Points3D(raw[key]))
        per_frame[k] = time.perf_counter() - t1
    rec.disconnect()
    return {"frames": n, "log_us": np.median(per_frame) * 1e6, "size_mb": path.stat().st_size / 1e6}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="simulated seconds")
    parser.add_argument("--rate", type=float, default=50.0, help="recorded frames per second")
    parser.add_argument("--bodies", type=int, default=52)
    parser.add_argument("--vertices", type=int, default=800, help="vertices per body mesh")
    parser.add_argument(
        "--no-optional", dest="optional", action="store_false", help="frames without the optional fields"
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        b = run_buffered(Path(tmp) / "buffered.rrd", args)
        d = run_direct(Path(tmp) / "direct.rrd", args)
    fields = "with" if args.optional else "without"
    print(f"{b['frames']} frames, {args.bodies} bodies, ~{args.vertices} vertices per mesh")
    print(f"  ({fields} the optional fields: DCM / ZMP references, desired ZMP, pushes)")
    print("WalkRecorder (buffered, send_columns at close):")
    print(f"  FrameRecord construction  {b['build_us']:8.1f} µs/frame (median)")
    print(f"  add_frame (+ add_plan)    {b['add_us']:8.1f} µs/frame (median)")
    print(f"  close                     {b['close_us_per_frame']:8.1f} µs/frame ({b['close_s']:.3f} s total)")
    print(f"  set-up (static meshes)    {b['setup_s']:8.3f} s")
    print(f"  file size                 {b['size_mb']:8.2f} MB")
    print("Direct rec.log per entity per frame (poses + 4 points only):")
    print(f"  logging                   {d['log_us']:8.1f} µs/frame (median), file {d['size_mb']:.2f} MB")


if __name__ == "__main__":
    main()
