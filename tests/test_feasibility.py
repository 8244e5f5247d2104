"""Tests of the strong-recursive-feasibility certificate (humanoid_srf.feasibility)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from scipy.optimize import linprog

from humanoid_srf.constraints import build_transition
from humanoid_srf.feasibility import (
    NPZ_ARRAYS,
    Verdict,
    certify,
    certify_transition,
    export_npz,
    summary_table,
    sweep,
    sweep_table,
)
from humanoid_srf.feasibility.polytope import decompose
from humanoid_srf.feasibility.robust import DisturbanceBox
from humanoid_srf.params import Polygon, WalkingConfig, hrp2, talos_nominal
from humanoid_srf.schedule import Side, cycle_phases

LINPROG_OPTIONS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


@pytest.fixture(scope="module")
def hrp2_cert():
    """Table I by the vertex proof: the complete vertex sets of W_kappa (the paper's object)."""
    return certify(hrp2(), proof="vertices")


@pytest.fixture(scope="module")
def talos_cert():
    return certify(talos_nominal())


def _linprog_margin(transition, x_next: np.ndarray) -> float:
    """Independent phase-1 LP at t+1 (scipy, not the library's HiGHS wrapper): min s over
    E' x_next + F' U' <= d' + s, all variables free."""
    En, Fn, dn = transition.following.as_inequalities()
    n = Fn.shape[1]
    res = linprog(
        np.r_[np.zeros(n), 1.0],
        A_ub=np.hstack([Fn, -np.ones((len(dn), 1))]),
        b_ub=dn - En @ x_next,
        bounds=(None, None),
        method="highs-ds",
        options=LINPROG_OPTIONS,
    )
    assert res.status == 0
    return float(res.fun)


def _check_counterexample_independently(cert) -> None:
    tr, ce = cert.transition, cert.counterexample
    assert ce is not None
    E, F, d = tr.current.as_inequalities()
    # (x, kappa) in W_kappa(t): the witness U satisfies (2) and carries kappa.
    assert np.max(E @ ce.x + F @ ce.U - d) <= 1e-9
    np.testing.assert_allclose(ce.U[tr.kappa_idx], ce.kappa, atol=1e-12)
    # Its successor, recomputed from the dynamics, is outside X_{t+1}.
    x_next = tr.M @ np.concatenate([ce.x, ce.kappa]) + tr.c
    np.testing.assert_allclose(x_next, ce.x_next, atol=1e-12)
    margin = _linprog_margin(tr, x_next)
    assert margin > 1e-8  # well above the LP tolerances (1e-10)
    assert margin == pytest.approx(ce.margin, rel=1e-5, abs=1e-10)


def _check_points_independently(cert) -> None:
    """Every point the exact enumeration found (complete or not) is in W_kappa(t) with its witness, and
    its successor is in X_(t+1) by an independent scipy LP: no violation hides among them."""
    tr = cert.transition
    E, F, d = tr.current.as_inequalities()
    assert [b.name for b in cert.blocks] == ["full"]  # points are (x, kappa), witnesses (x, U)
    block = cert.blocks[0]
    assert len(block.vertices) > 0
    for v, z, margin in zip(block.vertices, block.witnesses, block.margins, strict=True):
        x, U = z[:6], z[6:]
        np.testing.assert_allclose(x, v[:6], atol=1e-12)
        np.testing.assert_allclose(U[tr.kappa_idx], v[6:], atol=1e-12)
        assert np.max(E @ x + F @ U - d) <= 1e-9
        independent = _linprog_margin(tr, tr.successor(v[:6], v[6:]))
        assert independent <= cert.tol
        assert independent == pytest.approx(margin, abs=1e-9)


# ----------------------------------------------------------------------------------------- Table I


def test_hrp2_table1_exact_verdicts(hrp2_cert):
    """Table I under our formulation: (6) holds at the paper's critical (new_step) transitions, and
    fails by < 1e-6 m at the ordinary and switch transitions (see the report: the terminal constraint
    (13) is not invariant under the sampled dynamics (15))."""
    cert = hrp2_cert
    assert cert.complete
    assert len(cert.transitions) == 16
    assert not cert.holds
    for t in cert.transitions:
        assert t.complete
        if t.kind == "new_step":
            assert t.holds, t.phase.label()
            assert t.worst_margin <= 1e-9
            assert (t.dim, t.n_vertices, t.facets) == (8, 256, 16)
        else:
            assert t.verdict == Verdict.FAILS, t.phase.label()
            assert 1e-8 < t.worst_margin < 1e-6
            assert t.dim == (10 if t.kind == "switch" else 8)
            _check_counterexample_independently(t)
    # Both sides: the left cycle mirrors the right one.
    right = [t for t in cert.transitions if t.phase.support is Side.RIGHT]
    left = [t for t in cert.transitions if t.phase.support is Side.LEFT]
    for r, lt in zip(right, left, strict=True):
        assert r.n_vertices == lt.n_vertices
        # Margins are residuals at the U' found (upper bounds, accurate to ~1e-11 m near 0).
        assert r.worst_margin == pytest.approx(lt.worst_margin, rel=1e-6, abs=1e-10)
    text = summary_table(cert)
    assert "new_step" in text and "DOES NOT HOLD" in text


def test_demo_config_certified_at_every_transition(talos_cert):
    """The certificate of the walking demo (talos preset, CoM-at-rest terminal constraint)."""
    cert = talos_cert
    assert cert.complete and cert.holds
    assert len(cert.transitions) == 16
    kinds = [t.kind for t in cert.transitions]
    assert kinds.count("new_step") == kinds.count("switch") == 2
    for t in cert.transitions:
        assert t.verdict == Verdict.HOLDS, t.phase.label()
        assert t.complete and t.worst_margin <= 1e-9 and t.margin_kind == "upper bound"


def test_demo_config_certified_through_a_stop():
    """The 34 transitions of a stop (commanded at any phase, then standing) hold too; they are labelled."""
    cert = certify(talos_nominal(), stopping=True)
    stops = [t for t in cert.transitions if not t.walking]
    assert len(cert.transitions) == 16 + len(stops) and len(stops) == 34
    assert cert.holds and cert.complete
    assert all(t.label.startswith("stop:") for t in stops)
    assert any(t.phase.steps == 0 for t in stops)  # standing is a transition too
    data = cert.to_json_dict()
    assert {t["mode"] for t in data["transitions"]} == {"walking", "stopping"}


def test_table1_with_rest_terminal_holds_everywhere():
    """Table I with the invariant terminal set: (6) holds at all 16 transitions, including new_step."""
    cert = certify(hrp2().replace_mpc(terminal="rest"), proof="vertices")
    assert cert.complete and cert.holds
    assert all(t.worst_margin <= 1e-9 for t in cert.transitions)
    new_step = next(t for t in cert.transitions if t.kind == "new_step")
    assert (new_step.dim, new_step.n_vertices, new_step.facets) == (8, 256, 16)


#: A step region of ``talos`` with a narrow lateral reach (y in [0.1544, 0.2456] m): with it, a CoM
#: region of +-0.15 m sideways fails (6) at the new step.
NARROW_STEP_REGION = Polygon.rectangle(-0.2, 0.35, 0.1344 + 0.02, 0.4 - 0.1344 - 0.02)


def test_wide_lateral_com_region_fails_at_new_step():
    """Talos with C = +-0.15 m laterally and a narrow S (lateral reach 0.2456 m): the new step cannot
    capture a CoM thrown 0.13 m outside the stance foot; the counterexample is re-checked with scipy.
    (With the preset's S, reaching 0.45 m, a wider C holds: see the preset certificate.)"""
    base = talos_nominal()
    robot = dataclasses.replace(
        base.robot, com_region=Polygon.centred_rectangle(0.36, 0.3), step_region=NARROW_STEP_REGION
    )
    config = WalkingConfig(robot, base.mpc).validate()
    cert = certify_transition(config, cycle_phases(config.mpc)[0])
    assert cert.kind == "new_step" and cert.complete
    assert cert.verdict == Verdict.FAILS
    assert cert.worst_margin > 1e-3
    _check_counterexample_independently(cert)


def test_failing_config_m1_counterexample_rechecked():
    """m = 1: the new step enters at the foot switch, where (6) fails by about 1 cm."""
    config = hrp2().replace_mpc(steps=1)
    phase = cycle_phases(config.mpc)[config.mpc.samples_per_step - 1]
    cert = certify_transition(config, phase)
    assert cert.kind == "switch" and cert.new_step
    assert cert.verdict == Verdict.FAILS and cert.complete
    assert cert.worst_margin > 5e-3
    _check_counterexample_independently(cert)


# --------------------------------------------------------------------------------- exact vs random


def test_exact_vertex_set_rechecked_by_facet_lps():
    """Every facet of the certificate is a valid inequality of W_kappa (re-solved with scipy) and every
    vertex has a witness U in W."""
    config = hrp2()
    transition = build_transition(config, cycle_phases(config.mpc)[0])
    cert = certify_transition(config, cycle_phases(config.mpc)[0], proof="vertices")
    for block, res in zip(decompose(transition), cert.blocks, strict=True):
        A = np.hstack([block.E, block.F])
        for normal, offset in zip(res.facet_normals, res.facet_offsets, strict=True):
            cost = np.zeros(block.n_z)
            cost[block.projection] = -normal
            lp = linprog(cost, A_ub=A, b_ub=block.d, bounds=(None, None), method="highs-ds")
            assert lp.status == 0
            assert -lp.fun <= offset + 1e-7 * np.linalg.norm(normal)
            # and the facet is tight at >= dim vertices
            on = np.abs(res.vertices @ normal - offset) <= 1e-7 * np.linalg.norm(normal)
            assert on.sum() >= res.dim
        assert np.max(A @ res.witnesses.T - block.d[:, None]) <= 1e-9
        np.testing.assert_allclose(res.witnesses[:, block.projection], res.vertices, atol=1e-12)
        # vertices satisfy every facet
        assert np.max(res.vertices @ res.facet_normals.T - res.facet_offsets) <= 1e-9


def test_exact_and_random_agree_on_small_case():
    config = hrp2()
    phase = cycle_phases(config.mpc)[0]
    exact = certify_transition(config, phase, method="exact", proof="vertices")
    rand = certify_transition(config, phase, method="random", lps=3000, seed=1)
    assert not rand.complete and exact.complete
    assert rand.verdict == exact.verdict == Verdict.HOLDS
    assert 0 < rand.n_vertices <= exact.n_vertices
    scale = np.ptp(exact.vertices, axis=0)
    nearest = []
    for v in rand.vertices:
        dist = np.max(np.abs(exact.vertices - v) / scale, axis=1)
        assert dist.min() < 1e-6
        nearest.append(int(dist.argmin()))
    assert len(set(nearest)) == len(nearest)  # no duplicate survived the duplicate detection
    assert rand.curve and rand.curve[-1] == (3000, rand.n_vertices)
    # Seeded: the same seed gives the same vertices.
    again = certify_transition(config, phase, method="random", lps=300, seed=1)
    first = certify_transition(config, phase, method="random", lps=300, seed=1)
    np.testing.assert_array_equal(again.vertices, first.vertices)


def test_random_method_finds_a_violation():
    config = hrp2().replace_mpc(steps=1)
    phase = cycle_phases(config.mpc)[config.mpc.samples_per_step - 1]
    rand = certify_transition(config, phase, method="random", lps=2000, seed=0)
    assert rand.verdict == Verdict.FAILS
    _check_counterexample_independently(rand)


# ------------------------------------------------------------------------------ structure, errors


def test_unbounded_w_kappa_detected():
    config = hrp2().replace_mpc(constraint_samples="1..N")
    cert = certify(config, phases=cycle_phases(config.mpc)[:1])
    t = cert.transitions[0]
    assert t.verdict == Verdict.UNBOUNDED and not t.holds and not cert.holds
    assert "unbounded" in t.reason
    assert t.to_json_dict()["holds"] is False


def test_coupled_case_is_never_answered_wrongly():
    """A hexagonal sole couples the axes: full-dimensional exact enumeration (coupled.py), certified
    (holds with a complete vertex set, or fails with a counterexample), never refused; a small budget
    is refused with the reason, and no point found may violate (6) either way."""
    base = hrp2()
    sole = Polygon(
        A=((1.0, 0.0), (-1.0, 0.0), (1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)),
        b=(0.12, 0.12, 0.14, 0.14, 0.14, 0.14),
    )
    config = WalkingConfig(dataclasses.replace(base.robot, sole=sole), base.mpc).validate()
    phase = cycle_phases(config.mpc)[0]
    assert [b.name for b in decompose(build_transition(config, phase))] == ["full"]
    cert = certify_transition(config, phase, proof="vertices")
    assert cert.verdict in (Verdict.HOLDS, Verdict.FAILS), cert.reason
    assert certify_transition(config, phase).verdict == cert.verdict  # the default proof agrees
    if cert.verdict == Verdict.FAILS:
        _check_counterexample_independently(cert)
    else:
        assert cert.complete and cert.counterexample is None
        _check_points_independently(cert)
    small = certify_transition(config, phase, max_vertices=300, proof="vertices")
    assert small.verdict == Verdict.REFUSED and "refused" in small.reason and not small.holds
    assert small.counterexample is None
    _check_points_independently(small)


# ----------------------------------------------------------------------------------- output formats


def test_json_and_npz_export(tmp_path, hrp2_cert):
    data = hrp2_cert.to_json_dict()
    json.dumps(data)
    assert data["parameter_hash"] == hrp2().parameter_hash()
    assert set(data["versions"]) == {"numpy", "scipy", "highspy", "humanoid_srf"}
    assert data["holds"] is False
    t0 = data["transitions"][0]
    keys = ("phase", "support", "kind", "dim", "vertices", "facets", "lps", "worst_margin", "holds")
    assert all(key in t0 for key in (*keys, "seconds"))
    failing = next(t for t in data["transitions"] if not t["holds"])
    assert "counterexample" in failing
    paths = export_npz(hrp2_cert, tmp_path)
    assert len(paths) == 16
    with np.load(paths[0]) as f:
        assert set(NPZ_ARRAYS) <= set(f.files)
        assert f["vertices"].shape == (256, 8)
        assert f["margins"].shape == (256,)
        E, F, d, V = f["E_t"], f["F_t"], f["d_t"], f["vertices"]
        assert E.shape[0] == F.shape[0] == d.shape[0]
        x_next = V @ f["M"].T + f["c"]
        assert x_next.shape == (256, 6)


def test_sweep_reports_invalid_and_failures():
    rows = sweep(hrp2(), horizons=[8], steps=[1, 2], step_durations=[0.8], samplings=[0.1], workers=1)
    assert [r.status for r in rows] == [Verdict.FAILS, "invalid"]
    assert "mpc.horizon" in rows[1].reason
    assert rows[0].first_failure and rows[0].first_margin > 0
    text = sweep_table(rows)
    assert "invalid" in text and "fails" in text


# ------------------------------------------------------------------------------- robust SRF (R)

SMALL_BOX = DisturbanceBox.uniform(5e-4, 5e-3, 5e-2)


def test_disturbance_box_spec():
    """``--disturbance`` specs: both axes, per-axis overrides, 'unit'; malformed specs are refused."""
    box = DisturbanceBox.parse("c=0.001, v=0.01,a=0.1,y.a=0.2")
    assert box.x == (0.001, 0.01, 0.1) and box.y == (0.001, 0.01, 0.2)
    assert DisturbanceBox.parse("unit") == DisturbanceBox.uniform(1e-3, 1e-2, 1e-1)
    assert DisturbanceBox.parse("x.v=0.5").vector.tolist() == [0, 0.5, 0, 0, 0, 0]
    for bad in ("", "c", "c=-1", "c=nan", "q=1", "z.c=1", "c=1,c=2", "c=1,,v=2", "c=abc"):
        with pytest.raises(ValueError):
            DisturbanceBox.parse(bad)
    corners = DisturbanceBox((1.0, 0.0, 2.0), (0.0, 0.0, 0.0)).corners(np.arange(3))
    assert corners.tolist() == [[-1, 0, -2], [-1, 0, 2], [1, 0, -2], [1, 0, 2]]
    assert DisturbanceBox().corners(np.arange(3)).tolist() == [[0, 0, 0]]


def test_zero_disturbance_is_the_nominal_certificate():
    """D = 0: robust SRF is (6) itself (same verdicts, robust margins = nominal margins) and the radius
    is unbounded."""
    nominal = certify(hrp2().replace_mpc(terminal="rest"))
    robust = certify(hrp2().replace_mpc(terminal="rest"), disturbance=DisturbanceBox())
    assert robust.robust_holds is True and robust.disturbance_radius == np.inf
    for a, b in zip(nominal.transitions, robust.transitions, strict=True):
        assert a.verdict == b.verdict and a.lps == b.lps
        # Both are the residuals at the U' their (differently hot-started) LPs found: equal to 1e-10.
        assert b.robust.worst_margin == pytest.approx(a.worst_margin, abs=1e-10)
    assert nominal.to_json_dict()["robust_holds"] is None
    assert nominal.to_json_dict()["transitions"][0]["disturbance_radius"] is None


def _check_robust_counterexample_independently(cert, box: DisturbanceBox) -> None:
    """The robust counterexample: a point of W_kappa (witness re-checked), a corner of D, and an
    independent scipy LP finds the disturbed successor outside X_(t+1)."""
    tr, ce = cert.transition, cert.robust.counterexample
    E, F, d = tr.current.as_inequalities()
    assert np.max(E @ ce.x + F @ ce.U - d) <= 1e-9
    np.testing.assert_allclose(ce.U[tr.kappa_idx], ce.kappa, atol=1e-12)
    np.testing.assert_allclose(np.abs(ce.w), box.vector, atol=0)  # a corner: every |w_i| = h_i
    x_next = tr.M @ np.concatenate([ce.x, ce.kappa]) + tr.c + ce.w
    np.testing.assert_allclose(x_next, ce.x_next, atol=1e-12)
    margin = _linprog_margin(tr, x_next)
    assert margin > 1e-6
    assert margin == pytest.approx(ce.margin, rel=1e-6)


def test_hrp2_small_disturbance_fails_without_tightening():
    """hrp2 with the CoM-at-rest terminal set holds nominally, but a small D breaks it at every
    transition: a vertex on the boundary of X, pushed outward by a corner of D, leaves X_(t+1) (the
    sample-0 rows of t+1 depend on the state only).  The counterexample is re-checked independently."""
    cert = certify(hrp2().replace_mpc(terminal="rest"), disturbance=SMALL_BOX)
    assert cert.holds and cert.robust_holds is False
    assert all(not t.robust.holds and t.robust.counterexample is not None for t in cert.transitions)
    assert 0 < cert.disturbance_radius < 1
    for t in (cert.transitions[0], cert.transitions[7]):  # new_step and switch
        _check_robust_counterexample_independently(t, SMALL_BOX)
    table = summary_table(cert)
    assert "robust strong recursive feasibility for D: DOES NOT HOLD" in table


def test_hrp2_tightened_for_a_small_disturbance_holds_robustly():
    """The other half of the hrp2 acceptance: Table I with the paper's (13), its MPC tightened for a
    small box (0.5 mm, 5 mm/s, no acceleration error), holds nominal and robust SRF at every
    transition of the cycle, radius up to the tightening's design factor; untightened, the same box
    fails (the test above, and :func:`certify` on ``hrp2()``)."""
    box = DisturbanceBox.uniform(5e-4, 5e-3, 0.0)
    cert = certify(hrp2().with_disturbance(box), disturbance=box)
    assert cert.holds and cert.robust_holds
    assert 1.0 < cert.disturbance_radius <= 1.01 + 1e-9
    untightened = certify(
        hrp2().replace_mpc(terminal="rest"), disturbance=box, phases=cycle_phases(hrp2().mpc)[:1]
    )
    assert untightened.holds and untightened.robust_holds is False


def test_certified_radius_is_exact():
    """With a loose tolerance the radius is large enough to test: robust SRF holds for 0.99 r D and
    fails for 1.01 r D (decided by the margin LPs, not the radius LPs), and at the minimising pair an
    independent scipy LP finds the margin of ``x_next + r w`` equal to the tolerance."""
    config, tol = hrp2().replace_mpc(terminal="rest"), 1e-4
    phases = [cycle_phases(config.mpc)[i] for i in (0, 7)]
    base = certify(config, tol=tol, phases=phases, disturbance=DisturbanceBox.unit(), proof="vertices")
    for t in base.transitions:
        r = t.robust.radius
        assert 0 < r < 1
        inside = certify(
            config, tol=tol, phases=[t.phase], disturbance=DisturbanceBox.unit().scaled(0.99 * r)
        )
        outside = certify(
            config, tol=tol, phases=[t.phase], disturbance=DisturbanceBox.unit().scaled(1.01 * r)
        )
        assert inside.robust_holds and not outside.robust_holds
        rb = min(t.robust.blocks, key=lambda b: float(np.min(b.radii)))
        i, j = np.unravel_index(int(np.argmin(rb.radii)), rb.radii.shape)
        block = next(b for b in decompose(t.transition) if b.name == rb.name)
        v = next(r_.vertices for r_ in t.blocks if r_.name == rb.name)[i]
        x_full = np.zeros(6)
        x_full[block.state_cols] = block.M @ v + block.c + r * rb.corners[j]
        # The other axis at a point of its own block where it is feasible: a vertex's nominal successor.
        other = next(b for b in decompose(t.transition) if b.name != rb.name)
        v_other = next(r_.vertices for r_ in t.blocks if r_.name == other.name)[0]
        x_full[other.state_cols] = other.M @ v_other + other.c
        assert _linprog_margin(t.transition, x_full) == pytest.approx(tol, rel=1e-4)


def _linprog_max_over_W(
    E: np.ndarray, F: np.ndarray, d: np.ndarray, kappa_idx: np.ndarray, a: np.ndarray
) -> float:
    """Independent LP (scipy): max of ``a @ (x, U[kappa_idx])`` over ``E x + F U <= d``."""
    n_x, n_u = E.shape[1], F.shape[1]
    cost = np.zeros(n_x + n_u)
    cost[:n_x] = -a[:n_x]
    cost[n_x + kappa_idx] = -a[n_x:]
    for method in ("highs-ds", "highs-ipm"):  # the dual simplex occasionally stalls (status 4): retry
        res = linprog(
            cost, A_ub=np.hstack([E, F]), b_ub=d, bounds=(None, None), method=method, options=LINPROG_OPTIONS
        )
        if res.status != 4:
            break
    assert res.status == 0
    return float(-res.fun)


def test_export_is_rechecked_by_independent_lps(tmp_path):
    """From the .npz alone: every facet's LP maximum over W (scipy) is its stored ``facet_lp_max`` and
    at most its offset + HULL_TOL, every vertex satisfies the facets, and the nominal and robust margins
    are the independent phase-1 LPs at ``M v + c`` and ``M v + c + w``."""
    from humanoid_srf.feasibility.exact import HULL_TOL
    from humanoid_srf.feasibility.export import NPZ_ROBUST_ARRAYS

    config = hrp2().replace_mpc(terminal="rest")
    phases = [cycle_phases(config.mpc)[i] for i in (0, 7)]  # new_step and switch (with s_1 in kappa)
    cert = certify(config, phases=phases, disturbance=SMALL_BOX, proof="vertices")
    paths = export_npz(cert, tmp_path / "npz")
    rng = np.random.default_rng(0)
    for path, tc in zip(paths, cert.transitions, strict=True):
        with np.load(path) as f:
            assert set(NPZ_ARRAYS) | set(NPZ_ROBUST_ARRAYS) <= set(f.files)
            data = {k: f[k] for k in f.files}
        E, F, d, k_idx = data["E_t"], data["F_t"], data["d_t"], data["kappa_idx"]
        V, normals, offsets = data["vertices"], data["facet_normals"], data["facet_offsets"]
        assert normals.shape == (len(offsets), V.shape[1]) and len(offsets) == tc.facets > 0
        for a, off, top in zip(normals, offsets, data["facet_lp_max"], strict=True):
            value = _linprog_max_over_W(E, F, d, k_idx, a)
            assert value == pytest.approx(top, abs=1e-9)
            assert value <= off + HULL_TOL
        assert np.max(V @ normals.T - offsets) <= 1e-7
        tr = build_transition(config, tc.phase)
        np.testing.assert_array_equal(tr.following.as_inequalities()[2], data["d_next"])
        X_next = V @ data["M"].T + data["c"]
        for i in rng.choice(len(V), 20, replace=False):
            assert _linprog_margin(tr, X_next[i]) == pytest.approx(data["margins"][i], abs=1e-9)
        W, R = data["disturbance_corners"], data["robust_margins"]
        assert R.shape == (len(V), len(W)) and len(W) == 64
        worst = np.unravel_index(int(np.argmax(R)), R.shape)
        picks = [worst, *zip(rng.integers(len(V), size=20), rng.integers(len(W), size=20), strict=True)]
        for i, j in picks:
            assert _linprog_margin(tr, X_next[i] + W[j]) == pytest.approx(R[i, j], abs=1e-9)
