"""Outward yaw increments and the turned step region: re-run the exact verifier on the transitions
that fail when every edge of S is moved in by the turned sole's extra reach (the *full shrink*), and
on a seeded sample of the other turning transitions, with the builder's turned step region (only the
no-crossing edge moved in).

    PYTHONPATH=$PWD python3 benchmarks/outward_yaw.py new-step     # the new_step cases, first step outward
    PYTHONPATH=$PWD python3 benchmarks/outward_yaw.py sample 20    # 20 other cases (seed 0) + straight
    PYTHONPATH=$PWD python3 benchmarks/outward_yaw.py analyse      # why the full shrink fails (below)

``analyse`` rebuilds the counterexample of ``right:0/2 [+0.2, +0.2 -> +0.2]`` with the full shrink and
solves, at t+1, the LP of the smallest uniform relaxation of the CoP rows (10): its dual is a Farkas
certificate naming the rows that cannot hold together; then it re-runs the verifier with the shrink
applied to chosen edges of S only.
"""

from __future__ import annotations

import random
import statistics
import sys
import time

import numpy as np
from scipy.optimize import linprog

import humanoid_srf.constraints as constraints
from humanoid_srf.constraint_groups import STEP
from humanoid_srf.feasibility.turning import turning_schedule
from humanoid_srf.feasibility.verify import certify_transition
from humanoid_srf.params import Polygon, YawParameters, preset
from humanoid_srf.schedule import Phase, Side
from humanoid_srf.yaw import is_inward, rotation

CONFIG = preset("talos_nominal")
#: The builder's turned step region (only the no-crossing edge moved in).
BUILDER = constraints.turned_step_region
WIDE = YawParameters(outward_limit=0.6)


def run(cases: list, label: str) -> bool:
    seconds, ok = [], True
    for case in cases:
        start = time.perf_counter()
        cert = certify_transition(
            CONFIG, case.phase, walking=case.walking, increments=case.increments, entering=case.entering
        )
        seconds.append(time.perf_counter() - start)
        ok &= str(cert.verdict) == "holds"
        print(
            f"{label} {case.label():40s} {cert.verdict!s:6s} {cert.worst_margin:+.3e} {seconds[-1]:.1f} s",
            flush=True,
        )
    print(f"{label}: {len(cases)} transitions, all hold: {ok}, median {statistics.median(seconds):.1f} s")
    return ok


def new_step_outward() -> list:
    """The new_step cases (sample 0 -> 1) whose first predicted step turns outward by >= 0.2 rad."""
    return [
        c
        for c in turning_schedule(CONFIG, WIDE, stopping=False)
        if c.phase.sample == 0
        and abs(c.increments[0]) >= 0.2 - 1e-9
        and not is_inward(c.phase.support.other, c.increments[0])
    ]


def sample(count: int, seed: int = 0) -> list:
    """``count`` cases of the whole schedule (walking and stopping, seeded), plus the straight cycle's
    new-step and switch transitions."""
    everything = turning_schedule(CONFIG, WIDE)
    straight = [c for c in everything if not any(c.increments) and not c.entering and c.walking]
    straight = [c for c in straight if c.phase.sample in (0, 1, 7)]
    switches = [  # the switch after an outward first step of 0.2 rad, both sides
        c
        for c in everything
        if c.walking and c.phase.sample == 7 and c.increments == (0.2 * -c.phase.support.sign,) * 2
    ]
    rest = [c for c in everything if c not in straight + switches]
    return straight + switches + random.Random(seed).sample(rest, count)


def shrink_edges(rows: list[int]):
    """The full shrink (every edge moved in by the turned sole's extra reach), applied to ``rows`` only
    (0 front, 1 back, 2 outer lateral, 3 inner = no-crossing, for the preset rectangles)."""

    def region(config, from_side, increment):
        base = constraints.step_region(config, from_side)
        if increment == 0.0:
            return base
        sole = constraints.sole_region(config, from_side.other).vertices()
        A = base.A_array
        extra = np.maximum(0.0, (A @ (sole @ rotation(increment).T).T).max(axis=1) - (A @ sole.T).max(axis=1))
        b = base.b_array.copy()
        b[rows] -= extra[rows]
        return Polygon(A=base.A, b=tuple(float(v) for v in b))

    return region


def farkas(cert) -> None:
    """Rows of t+1 in the dual of the smallest uniform relaxation of (10), the counterexample's."""
    tr, ce = cert.transition, cert.counterexample
    En, Fn, dn = tr.following.as_inequalities()
    groups = np.array(tr.following.inequality_groups())
    samples = np.array(tr.following.samples + (-1,) * (len(groups) - len(tr.following.samples)))
    x_next = tr.successor(ce.x, ce.kappa)
    cop = (groups == "cop").astype(float)
    res = linprog(
        np.r_[np.zeros(Fn.shape[1]), 1.0],
        A_ub=np.hstack([Fn, -cop[:, None]]),
        b_ub=dn - En @ x_next,
        bounds=[(None, None)] * Fn.shape[1] + [(0, None)],
        method="highs",
    )
    dual = -res.ineqlin.marginals
    N = tr.current.layout.horizon
    print(f"x = {np.round(ce.x, 4)}, kappa = {np.round(ce.kappa, 3)}")
    print(
        f"CoP rows relaxed uniformly by {res.x[-1] * 1e3:.3f} mm; steps at t {np.round(ce.U[2 * N :], 5)}, "
        f"at t+1 {np.round(res.x[2 * N : -1], 5)} (s1x s2x s1y s2y)"
    )
    for i in np.argsort(-dual):
        if dual[i] > 1e-3:
            print(f"  dual {dual[i]:.3f}  {groups[i]:8s} sample/step {samples[i]:2d}  row {i}")


def s1_lateral_range(cs, x: np.ndarray, fixed=None) -> list:
    """The range of step 1's lateral position over the plans of ``cs`` feasible at state ``x``
    (``fixed``: columns and values of U held, kappa at t)."""
    E, F, d = cs.as_inequalities()
    column, bounds = cs.layout.step_columns(1)[1], []
    A_eq = b_eq = None
    if fixed is not None:
        A_eq = np.zeros((len(fixed[0]), F.shape[1]))
        A_eq[range(len(fixed[0])), fixed[0]] = 1.0
        b_eq = fixed[1]
    for sign in (1.0, -1.0):
        c = np.zeros(F.shape[1])
        c[column] = sign
        res = linprog(c, A_ub=F, b_ub=d - E @ x, A_eq=A_eq, b_eq=b_eq, bounds=[(None, None)] * len(c))
        bounds.append(round(sign * res.fun, 5) if res.status == 0 else None)
    return sorted(bounds, key=lambda v: -1 if v is None else v) if None not in bounds else bounds


def centre_needed(cert) -> None:
    """Where step 1's centre is at t, and where the successor needs it with S_1's outer edge unshrunk."""
    ce, phase = cert.counterexample, cert.phase
    tr = cert.transition
    print(
        f"  s1_y over the plans at t: {s1_lateral_range(tr.current, ce.x, (tr.kappa_idx, ce.kappa))}, "
        f"outer edge of the shrunk S_1 at {tr.current.d[tr.current.groups.index(STEP.name) + 2]:.5f}"
    )
    constraints.turned_step_region = shrink_edges([0, 1, 3])
    constraints._phase_blocks.cache_clear()
    relaxed = constraints.build_transition(CONFIG, phase, True, tr.current.increments, 0.2)
    print(
        f"  s1_y over the plans at t+1 with that edge at the straight 0.30: "
        f"{s1_lateral_range(relaxed.following, tr.successor(ce.x, ce.kappa))}"
    )


def analyse() -> None:
    phase = Phase(0, Side.RIGHT, 2)
    for rows in ([0, 1, 2, 3], [3], [0, 1, 3], [2], [2, 3]):
        constraints.turned_step_region = shrink_edges(rows)
        constraints._phase_blocks.cache_clear()
        for increments, entering in (((0.2, 0.2), 0.2), ((-0.2, -0.2), -0.2)):
            cert = certify_transition(CONFIG, phase, increments=increments, entering=entering)
            print(
                f"shrink on edges {rows}: {increments} -> {entering}: {cert.verdict!s} "
                f"{cert.worst_margin:+.3e}",
                flush=True,
            )
            if rows == [0, 1, 2, 3] and cert.counterexample is not None:
                farkas(cert)
                centre_needed(cert)
                constraints.turned_step_region = shrink_edges(rows)
                constraints._phase_blocks.cache_clear()
    # 0.3 rad outward fails with the builder's region too; without any shrink it nearly holds.
    for name, region in (("builder", BUILDER), ("no shrink at all", shrink_edges([]))):
        constraints.turned_step_region = region
        constraints._phase_blocks.cache_clear()
        cert = certify_transition(CONFIG, phase, increments=(0.3, 0.3), entering=0.3)
        print(f"{name}: (0.3, 0.3) -> 0.3: {cert.verdict!s} {cert.worst_margin:+.3e}", flush=True)
        if name == "builder" and cert.counterexample is not None:
            farkas(cert)


if __name__ == "__main__":
    mode = sys.argv[1] if len(sys.argv) > 1 else "new-step"
    if mode == "analyse":
        analyse()
    elif mode == "sample":
        sys.exit(0 if run(sample(int(sys.argv[2]) if len(sys.argv) > 2 else 20), "sample") else 1)
    else:
        sys.exit(0 if run(new_step_outward(), "new-step") else 1)
