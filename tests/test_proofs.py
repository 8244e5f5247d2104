"""The proofs of (6) and their sharing: witness, containment, vertices; the mirror image; the export
re-checked by the independent checker of ``examples/recheck_export.py``."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from humanoid_srf.constraints import build_transition
from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.feasibility import Verdict, certify, certify_transition, export_npz
from humanoid_srf.feasibility.library import SetLibrary, rows_key
from humanoid_srf.feasibility.turning import turning_schedule
from humanoid_srf.feasibility.witness import shifted_candidate, witness_rows
from humanoid_srf.params import YawParameters, hrp2, preset, talos, talos_nominal
from humanoid_srf.schedule import Phase, Side, cycle_phases

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _checker():
    spec = importlib.util.spec_from_file_location("recheck_export", EXAMPLES / "recheck_export.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _mirror_signs(layout) -> tuple[np.ndarray, np.ndarray]:
    N, m = layout.horizon, layout.steps
    xs = np.array([1.0, 1.0, 1.0, -1.0, -1.0, -1.0])
    us = np.r_[np.ones(N), -np.ones(N), np.ones(m), -np.ones(m)]
    return xs, us


def _same_up_to_mirror(left, right, xs: np.ndarray, us: np.ndarray) -> bool:
    """The left set's rows are the right set's with y negated, bit for bit (an equality row of y may
    flip its sign: it is the same equation)."""
    if not (
        np.array_equal(left.E * xs, right.E)
        and np.array_equal(left.F * us, right.F)
        and np.array_equal(left.d, right.d)
    ):
        return False
    E_eq, F_eq = left.E_eq * xs, left.F_eq * us
    same = np.all(E_eq == right.E_eq, axis=1) & np.all(F_eq == right.F_eq, axis=1)
    flip = np.where(same, 1.0, -1.0)[:, None]
    return np.array_equal(E_eq * flip, right.E_eq) and np.array_equal(F_eq * flip, right.F_eq)


@pytest.mark.parametrize("name", ["talos_nominal", "talos", "talos_hexagonal"])
def test_mirrored_transitions_are_bit_identical(name):
    """y -> -y with the feet swapped maps the transition of a left support with increments d onto
    the right support's with -d: rows at t and t+1 and the successor map, bit for bit."""
    config = preset(name)
    cases = [c for c in turning_schedule(config, YawParameters()) if c.phase.support is Side.LEFT][::7]
    assert len(cases) > 40
    for case in cases:
        right = Phase(case.phase.sample, Side.RIGHT, case.phase.steps)
        entering = None if case.entering is None else -case.entering
        left_tr = build_transition(config, case.phase, case.walking, case.increments, case.entering)
        right_tr = build_transition(config, right, case.walking, tuple(-v for v in case.increments), entering)
        xs, us = _mirror_signs(left_tr.current.layout)
        assert _same_up_to_mirror(left_tr.current, right_tr.current, xs, us), case.label()
        assert _same_up_to_mirror(left_tr.following, right_tr.following, xs, us), case.label()
        ks = np.r_[xs, us[left_tr.kappa_idx]]
        assert np.array_equal(left_tr.M * xs[:, None] * ks[None, :], right_tr.M), case.label()


def test_the_library_shares_a_set_and_its_mirror_image():
    """The left support's y block is the right support's mirrored: one set of LPs serves both."""
    config = talos_nominal()
    library = SetLibrary()
    right = certify_transition(config, Phase(3, Side.RIGHT, 2), library=library)
    sets, lps = library.sets, library.lps
    left = certify_transition(config, Phase(3, Side.LEFT, 2), library=library)
    assert library.sets == sets and library.lps == lps  # no new set, no new LP
    assert right.holds and left.holds and right.worst_margin == left.worst_margin
    E, F, d = build_transition(config, Phase(3, Side.RIGHT, 2)).current.as_inequalities()
    order = np.random.default_rng(0).permutation(len(d))
    assert rows_key(np.hstack([E, F]), d) == rows_key(np.hstack([E, F])[order], d[order])


def test_the_shifted_plan_meets_the_rows_of_t_plus_1_as_it_met_those_of_t():
    """CoM at rest at N: at an ordinary transition every row of t+1 at the shifted plan is a row of t
    but those of the last sample and the terminal rows (which W_t's equalities imply)."""
    config = talos_nominal()
    transition = build_transition(config, Phase(3, Side.RIGHT, 2))
    rows = witness_rows(transition, shifted_candidate(config, transition))
    E, F, _ = transition.current.as_inequalities()
    A = np.hstack([E, F])
    matched = [bool(np.any(np.all(np.abs(A - c) <= 1e-15, axis=1))) for c in rows.Cz]
    samples = transition.following.samples
    groups = transition.following.inequality_groups()
    N = config.mpc.horizon
    for r, ok in enumerate(matched):
        last = groups[r] == "terminal" or (groups[r] in ("cop", "com") and samples[r] == N)
        assert ok or last, (groups[r], samples[r] if r < len(samples) else None)
    assert shifted_candidate(config, build_transition(config, Phase(0, Side.RIGHT, 2))) is None  # new step


@pytest.mark.parametrize(
    "config",
    [hrp2(), hrp2().replace_mpc(terminal="rest"), talos_nominal()],
    ids=["hrp2", "hrp2-rest", "talos"],
)
def test_the_proofs_agree_with_the_vertex_proof(config):
    """The default proofs give the vertex proof's verdict at every transition; where (6) holds both
    margins are upper bounds within the tolerance, where it fails the counterexample's margin is at
    most the worst vertex's (a point of W_kappa, not necessarily the worst)."""
    auto = certify(config)
    vertices = certify(config, proof="vertices")
    for a, v in zip(auto.transitions, vertices.transitions, strict=True):
        assert a.verdict == v.verdict, a.label
        assert a.complete and a.margin_kind in ("upper bound", "counterexample")
        if a.holds:
            assert max(a.worst_margin, v.worst_margin) <= auto.tol
        else:
            assert auto.tol < a.worst_margin <= v.worst_margin + 1e-9
    assert auto.lps < vertices.lps


def test_robust_proofs_agree_with_the_vertex_proof():
    """talos: robust SRF by the witness and the facets, as by the vertices, with a certified
    radius that is a lower bound of the vertex proof's (exact) one."""
    config = talos()
    phases = [cycle_phases(config.mpc)[i] for i in (0, 3, 7)]
    auto = certify(config, disturbance=config.disturbance, phases=phases)
    vertices = certify(config, disturbance=config.disturbance, phases=phases, proof="vertices")
    assert auto.holds and auto.robust_holds and vertices.robust_holds
    for a, v in zip(auto.transitions, vertices.transitions, strict=True):
        assert 1.0 < a.robust.radius <= v.robust.radius + 1e-6, a.label


def test_the_export_is_rechecked_by_the_independent_checker(tmp_path):
    """From the files alone (examples/recheck_export.py: scipy and numpy): witness and containment
    blocks with a disturbance box (talos), failing transitions with their counterexamples
    (hrp2), and a perturbed bound is caught."""
    checker = _checker()
    config = talos()
    phases = [cycle_phases(config.mpc)[i] for i in (0, 1, 7)]  # new step, shifted plan, switch
    robust = certify(config, disturbance=config.disturbance, phases=phases)
    failing = certify(hrp2(), phases=cycle_phases(hrp2().mpc)[:2])
    paths = export_npz(robust, tmp_path / "robust") + export_npz(failing, tmp_path / "failing")
    verdicts = [checker.recheck_file(path, directions=5) for path in paths]
    assert verdicts == ["holds"] * 3 + ["holds", "fails"]
    proofs = {str(p) for path in paths for p in np.load(path)["block_proofs"]}
    assert {"witness", "facets"} <= proofs
    path, name = next(  # the first block proven by the shifted plan
        (p, str(b))
        for p in paths[:3]
        for b, proof in zip(np.load(p)["blocks"], np.load(p)["block_proofs"], strict=True)
        if proof == "witness"
    )
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    key = f"{name}_witness_bounds"
    data[key] = data[key] - 1e-6  # a bound below the true maximum
    bad = tmp_path / "bad.npz"
    np.savez(bad, **data)
    with pytest.raises(AssertionError):
        checker.recheck_file(bad, directions=0)


#: A box of Talos, sized on the measured velocity (more velocity, less position than the default's),
#: under which a robust turn of ``talos`` is tight by the floats of its facet polytope's vertices.
TIGHT_TURN_BOX = DisturbanceBox(
    x=(0.0025, 0.027, 0.0),
    y=(0.00184, 0.02392, 0.0),
    switch=DisturbanceBox(x=(0.0035, 0.026, 0.0), y=(0.0044, 0.0182, 0.0), design=(1.01, 1.26)),
    design=(1.01, 1.26),
)


def test_a_tight_robust_turn_is_decided_by_its_facets_with_exact_member_margins(tmp_path, monkeypatch):
    """``right:4/2 [-0.10/+0.00]`` of ``talos`` robust for :data:`TIGHT_TURN_BOX`: P's vertices are
    members of X_(t+1) within 1.6e-9 m by their floats, above the tolerance; decided again exactly,
    they are within it, and the facets prove the transition (the vertex proof takes 15-25 s).
    The export carries the decided margins, and the independent checker re-derives the verdict."""
    from humanoid_srf.feasibility import proofs
    from humanoid_srf.feasibility.export import export_transitions

    float_margins: list[float] = []
    decide = proofs._decide_member_margins

    def spy(block, proof, tol):  # the float margin the exact decision starts from
        float_margins.append(float(proof.margin))
        return decide(block, proof, tol)

    monkeypatch.setattr(proofs, "_decide_member_margins", spy)
    config = talos().with_disturbance(TIGHT_TURN_BOX)
    (case,) = [c for c in turning_schedule(config, config.yaw) if c.label() == "right:4/2 [-0.10/+0.00]"]
    cert = certify_transition(
        config, case.phase, increments=case.increments, entering=case.entering, disturbance=config.disturbance
    )
    assert float_margins and min(float_margins) > cert.tol  # the floats alone do not decide it
    assert cert.verdict == Verdict.HOLDS and cert.proofs == ("facets",)
    assert cert.worst_margin <= cert.tol and cert.robust.radius >= 1.0
    (path,) = export_transitions([cert], ["tight"], tmp_path, config.disturbance)
    with np.load(path) as data:
        assert np.max(data["full_next_member_margins"]) <= cert.tol
    assert _checker().recheck_file(path, directions=5) == "holds"


def test_a_transition_that_fails_by_the_facets_has_a_real_counterexample():
    config = hrp2()
    cert = certify_transition(config, cycle_phases(config.mpc)[3])
    assert cert.verdict == Verdict.FAILS and "facets" in cert.proofs
    ce = cert.counterexample
    E, F, d = cert.transition.current.as_inequalities()
    assert np.max(E @ ce.x + F @ ce.U - d) <= 1e-9
    assert ce.margin > cert.tol


def test_a_certificate_of_turning_holds_and_its_export_rechecks(tmp_path):
    """Theta = {0, 0.1} while walking (72 transitions, x-y coupled): every transition holds by the
    shifted plan or the containment, and the export of one of each re-checks independently."""
    from humanoid_srf.feasibility.export import export_transitions
    from humanoid_srf.feasibility.turning import certify_turning

    certificate = certify_turning(talos_nominal(), YawParameters(levels=(0.0, 0.1)), stopping=False)
    assert certificate.holds and len(certificate.certificates) == 72
    proofs = [cert.proof for cert in certificate.certificates]
    assert set(proofs) == {"witness", "facets"}
    picks = [proofs.index("witness"), proofs.index("facets")]
    certs = [certificate.certificates[i] for i in picks]
    names = [certificate.names()[i] for i in picks]
    checker = _checker()
    for path in export_transitions(certs, names, tmp_path / "turning"):
        assert checker.recheck_file(path, directions=5) == "holds"


@pytest.mark.slow
def test_the_certificate_of_turning_of_the_default_theta_holds():
    """Every transition the yaw schedule of the default Theta can produce, walking and stopping."""
    from humanoid_srf.feasibility.turning import certify_turning

    certificate = certify_turning(talos_nominal(), YawParameters(), workers=2)
    assert certificate.holds and len(certificate.certificates) == 802
    assert max(cert.worst_margin for cert in certificate.certificates) <= certificate.tol


@pytest.mark.slow
def test_the_default_preset_turns_robustly_by_the_default_theta():
    """The default ``talos``: nominal and robust SRF for its D at all 802 transitions of turning by the
    default Theta, certified radius at least 1 (1.002)."""
    from humanoid_srf.feasibility.turning import certify_turning

    config = talos()
    certificate = certify_turning(config, config.yaw, workers=2, disturbance=config.disturbance)
    assert certificate.holds and len(certificate.certificates) == 802
    radius = certificate.disturbance_radius
    assert radius is not None and 1.0 <= radius < 1.01
