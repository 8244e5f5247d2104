"""Exact certificates for coupled (non-axis-aligned) regions: humanoid_srf.feasibility.coupled and
exact_dd, re-checked from the ``--export`` files by independent scipy LPs (not the verifier's code)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from humanoid_srf.constraints import build_transition
from humanoid_srf.feasibility import Verdict, certify, certify_transition, export_npz
from humanoid_srf.feasibility.exact import VertexSet
from humanoid_srf.feasibility.exact_dd import ExactPolytope
from humanoid_srf.feasibility.polytope import decompose
from humanoid_srf.params import builtin_spec, load_config, talos_hexagonal, talos_nominal
from humanoid_srf.schedule import cycle_phases

DATA = Path(__file__).parent / "data"
OPTIONS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}
#: The rows of (2) a reported vertex may violate [m] (the membership tolerance of coupled.py).
MEMBER = 1e-8


def _lp(cost, A, b, A_eq=None, b_eq=None):
    for method in ("highs-ds", "highs-ipm"):  # the dual simplex occasionally stalls (status 4)
        res = linprog(
            cost, A_ub=A, b_ub=b, A_eq=A_eq, b_eq=b_eq, bounds=(None, None), method=method, options=OPTIONS
        )
        if res.status != 4:
            return res
    return res


def _relaxation(E, F, d, x, fixed_cols=None, fixed=None) -> float:
    """min s over ``E x + F U <= d + s`` (U free except ``U[fixed_cols] = fixed``)."""
    n = F.shape[1]
    A_eq = b_eq = None
    if fixed_cols is not None:
        A_eq = np.zeros((len(fixed_cols), n + 1))
        A_eq[np.arange(len(fixed_cols)), fixed_cols] = 1.0
        b_eq = fixed
    res = _lp(np.r_[np.zeros(n), 1.0], np.hstack([F, -np.ones((len(d), 1))]), d - E @ x, A_eq, b_eq)
    assert res.status == 0
    return float(res.fun)


def _max_over_W(E, F, d, kappa_idx, a) -> float:
    n_x, n_u = E.shape[1], F.shape[1]
    cost = np.zeros(n_x + n_u)
    cost[:n_x] = -a[:n_x]
    cost[n_x + kappa_idx] = -a[n_x:]
    res = _lp(cost, np.hstack([E, F]), d)
    assert res.status == 0
    return float(-res.fun)


def recheck_export(path: Path, tol: float = 1e-9, directions: int = 100) -> None:
    """From one exported ``.npz`` alone: (a) every vertex is in W_kappa (some U with kappa fixed
    satisfies (2)), (b) its successor is feasible at t+1 (some U' satisfies the rows of t+1, within the
    verdict tolerance) and its margin is the exported one, (c) every facet contains W (its maximum over
    W is at most its offset) and every vertex satisfies every facet, (d) the facet polytope has no point
    beyond the vertices in random directions (its vertices are the exported ones)."""
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    E, F, d, k_idx = data["E_t"], data["F_t"], data["d_t"], data["kappa_idx"]
    En, Fn, dn, M, c = data["E_next"], data["F_next"], data["d_next"], data["M"], data["c"]
    V, N, off = data["vertices"], data["facet_normals"], data["facet_offsets"]
    assert len(V) > 0 and len(off) > 0
    rng = np.random.default_rng(0)
    picks = rng.choice(len(V), min(len(V), 40), replace=False)
    picks = np.union1d(picks, [int(np.argmax(data["margins"]))])
    for i in picks:
        v = V[i]
        assert _relaxation(E, F, d, v[:6], k_idx, v[6:]) <= MEMBER  # (a)
        margin = _relaxation(En, Fn, dn, M @ v + c)  # (b)
        assert margin <= tol
        assert margin == pytest.approx(data["margins"][i], abs=1e-9)
    for a, b, top in zip(N, off, data["facet_lp_max"], strict=True):  # (c)
        value = _max_over_W(E, F, d, k_idx, a)
        assert value <= b + 1e-9 * max(1.0, float(np.max(np.abs(a))))
        assert value == pytest.approx(top, abs=1e-8 * max(1.0, float(np.max(np.abs(a)))))
    scale = np.maximum(np.max(np.abs(N), axis=0), 1.0)
    assert np.max((V @ N.T - off) / np.max(np.abs(N), axis=1)) <= 1e-8
    lo, hi = V.min(axis=0), V.max(axis=0)
    for _ in range(directions):  # (d)
        g = rng.normal(size=V.shape[1]) / np.maximum(hi - lo, 1e-9)
        res = _lp(-g, N, off)
        assert res.status == 0
        assert -res.fun <= float(np.max(V @ g)) + 1e-7 * float(np.abs(g) @ (np.abs(V).max(axis=0) + 1.0))
    del scale


# ---------------------------------------------------------------------------------- exact polytope


def test_exact_polytope_cuts_and_degenerate_vertices():
    """Unit cube (in units of 2**-2): a cut through 3 vertices leaves the exact tetrahedron (a
    degenerate cut, decided exactly), a generic cut a hexagonal section (10 vertices)."""
    unit = 4
    cube = ExactPolytope(3, [0, 0, 0], [unit] * 3, bits=2)
    assert cube.n_vertices == 8
    assert cube.add([unit, unit, unit], unit)  # x + y + z <= 1: through (1,0,0), (0,1,0), (0,0,1)
    assert cube.n_vertices == 4
    assert sorted(map(tuple, cube.vertices().tolist())) == [(0, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 0)]
    box = ExactPolytope(3, [0, 0, 0], [unit] * 3, bits=2)
    assert box.add([2, 2, 2], 3)  # x + y + z <= 1.5
    V = box.vertices()
    assert len(V) == 10 and np.allclose(V.sum(axis=1)[V.sum(axis=1) > 1], 1.5)
    assert not box.add([unit, 0, 0], unit)  # x <= 1 cuts nothing: kept out, False


def test_hair_cuts_are_loosened_not_split():
    """A cut that would shave a vertex by less than ``loosen`` is raised past it instead (no cluster)."""
    square = ExactPolytope(2, [0, 0], [1 << 20, 1 << 20], bits=20)
    assert not square.add([1 << 20, 1 << 20], 2 * (1 << 20) - 3, loosen=4)
    assert square.n_vertices == 4
    assert square.add([1 << 20, 1 << 20], 2 * (1 << 20) - 3, loosen=2)
    assert square.n_vertices == 5


# --------------------------------------------------------------------------------- configurations


def test_rotated_config_regions_are_the_rotated_talos_regions():
    """tests/data/talos_rotated.toml: the talos sole rotated by 0.1 rad, against hand-computed corners."""
    config = load_config(DATA / "talos_rotated.toml")
    c, s = math.cos(0.1), math.sin(0.1)
    half = np.array(builtin_spec("talos").sole.half_size)
    corners = [
        np.array([c * x - s * y, s * x + c * y]) for x in (-half[0], half[0]) for y in (-half[1], half[1])
    ]
    found = config.robot.sole.vertices()
    assert len(found) == 4
    for corner in corners:
        assert np.min(np.linalg.norm(found - corner, axis=1)) < 1e-12
    phase = cycle_phases(config.mpc)[0]
    assert [b.name for b in decompose(build_transition(config, phase))] == ["full"]


def test_hexagonal_preset_couples_the_axes():
    config = talos_hexagonal()
    assert len(config.robot.sole.vertices()) == 6
    assert config.robot.com_region == talos_nominal().robot.com_region
    assert [b.name for b in decompose(build_transition(config, cycle_phases(config.mpc)[0]))] == ["full"]


# ------------------------------------------------------------------------------ coupled certificates


@pytest.mark.parametrize("source", ["talos_hexagonal", "talos_rotated"])
def test_coupled_certificate_rechecked_independently(tmp_path, source):
    """A new-step transition (dimension 8) of a coupled configuration: certified, never refused, and
    its export re-checked by independent LPs."""
    config = talos_hexagonal() if source == "talos_hexagonal" else load_config(DATA / "talos_rotated.toml")
    phase = cycle_phases(config.mpc)[0]
    cert = certify(config, phases=[phase], proof="vertices")
    t = cert.transitions[0]
    assert t.verdict in (Verdict.HOLDS, Verdict.FAILS), t.reason
    assert t.complete and t.dim == 8 and t.blocks[0].name == "full"
    if t.verdict == Verdict.FAILS:  # a real counterexample: its successor misses X_(t+1)
        assert _relaxation(*t.transition.following.as_inequalities(), t.counterexample.x_next) > cert.tol
        return
    assert t.blocks[0].outer_margin == pytest.approx(t.worst_margin)
    (path,) = export_npz(cert, tmp_path / "npz")
    recheck_export(path, cert.tol)


def test_perturbed_facet_is_caught_by_the_recheck(tmp_path):
    """An unsound tolerance shows: moving one exported facet inward by 1e-6 (as a confirmation that
    accepted an LP maximum above its offset would) fails the independent facet check."""
    config = load_config(DATA / "talos_rotated.toml")
    cert = certify(config, phases=[cycle_phases(config.mpc)[0]], proof="vertices")
    (path,) = export_npz(cert, tmp_path / "npz")
    recheck_export(path, cert.tol, directions=5)
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    i = int(np.argmax(np.abs(data["facet_normals"]).max(axis=1)))
    data["facet_offsets"][i] -= 1e-6 * float(np.max(np.abs(data["facet_normals"][i])))
    bad = tmp_path / "bad.npz"
    np.savez(bad, **data)
    with pytest.raises(AssertionError):
        recheck_export(bad, cert.tol, directions=0)


def test_facet_bounds_are_rigorous_upper_bounds():
    """The coupled method's offsets (dual bounds) are never below the LP maximum over W (scipy)."""
    from humanoid_srf.feasibility.coupled import _Oracle
    from humanoid_srf.feasibility.exact import normalising_scale
    from humanoid_srf.feasibility.lifted import LiftedSet
    from humanoid_srf.feasibility.polytope import Chart, affine_hull, bounding_box, full_block

    config = load_config(DATA / "talos_rotated.toml")
    tr = build_transition(config, cycle_phases(config.mpc)[0])
    block = full_block(tr)
    lifted = LiftedSet(np.hstack([block.E, block.F]), block.d, block.n_state)
    lp = lifted.lp
    box = bounding_box(block, lp)
    scale = normalising_scale(box)
    hull = affine_hull(block, lp, box, scale, 1e-8, list(box.points), list(box.witnesses))
    oracle = _Oracle(block, lifted, Chart.of(box, scale, hull))
    E, F, d = tr.current.as_inequalities()
    rng = np.random.default_rng(1)
    for _ in range(5):
        a = rng.normal(size=8)
        bound, top = oracle.upper_bound(a)
        c, c0 = oracle.chart.cost(a)
        value = _max_over_W(E, F, d, np.asarray(tr.kappa_idx), c) + c0
        assert bound >= value - 1e-12 and bound >= top
        assert bound - value < 1e-9


def test_bounded_block_without_vertex_is_an_error(monkeypatch):
    """A bounded block reported with no vertex is an error, never a silent pass."""
    import humanoid_srf.feasibility.vertex_proof as vertex_proof

    config = talos_hexagonal()

    def no_vertex(block, **_):
        return VertexSet(
            status="bounded", dim=8, vertices=np.zeros((0, 8)), witnesses=np.zeros((0, block.n_z))
        )

    monkeypatch.setattr(vertex_proof, "enumerate_coupled", no_vertex)
    t = certify_transition(config, cycle_phases(config.mpc)[0], proof="vertices")
    assert t.verdict == Verdict.ERROR and not t.holds and "no vertex" in t.reason


@pytest.mark.slow
@pytest.mark.parametrize("source", ["talos_hexagonal", "talos_rotated"])
def test_whole_coupled_cycle_never_refused(tmp_path, source):
    """Every transition of the cycle (dimension 8 and 10 at the switches): holds or fails with a real
    counterexample, never refused; the export re-checked independently."""
    config = talos_hexagonal() if source == "talos_hexagonal" else load_config(DATA / "talos_rotated.toml")
    cert = certify(config, proof="vertices")
    assert all(t.verdict in (Verdict.HOLDS, Verdict.FAILS) for t in cert.transitions)
    assert {t.dim for t in cert.transitions} == {8, 10}
    for path, t in zip(export_npz(cert, tmp_path / "npz"), cert.transitions, strict=True):
        if t.holds:
            recheck_export(path, cert.tol, directions=20)


@pytest.mark.slow
def test_a_cut_that_fails_at_the_default_tolerance_is_retried_strictly() -> None:
    """stop:left:4/2 with increments (-0.1, -0.2): at HiGHS's 1e-9 tolerance a rigorous cut did not
    remove a vertex 2.2e-6 m outside W (the transition was an ``error`` in the default-Theta
    certificate); the LPs over W solved again at 1e-10 cut it, and (6) holds."""
    from humanoid_srf.feasibility.verify import certify_transition
    from humanoid_srf.params import preset
    from humanoid_srf.schedule import stopping_phases

    config = preset("talos_nominal")
    phase = next(p for p in stopping_phases(config.mpc) if p.label() == "left:4/2")
    cert = certify_transition(
        config, phase, walking=False, increments=(-0.1, -0.2), tol=1e-8, proof="vertices"
    )
    assert cert.verdict == "holds", cert.reason
    assert cert.n_vertices > 1000
