"""Certificate of strong recursive feasibility (Definition 1, property (6)) for the walking MPC.

Public API::

    certify(config, method="exact"|"random", lps=..., seed=..., tol=1e-9, progress=None,
            disturbance=None|DisturbanceBox) -> Certificate
    certify_transition(config, phase, ...) -> TransitionCertificate
    summary_table(certificate) -> str
    export_npz(certificate, directory) -> list[Path]
    sweep(base_config, horizons, steps, step_durations, samplings, workers=...) -> list[SweepRow]

See :mod:`.verify` (the method), :mod:`.exact` (complete vertex enumeration with a facet certificate),
:mod:`.coupled` (the same for coupled, non-axis-aligned regions: an exact outer polytope, with
:mod:`.exact_dd` its integer double description), :mod:`.random_vertices` (the paper's randomised
baseline), :mod:`.margin` (LP (8) with a margin),
:mod:`.polytope` (axis decoupling, boundedness, affine hull), :mod:`.certificate` (results, JSON, npz),
:mod:`.robust` (robust SRF for a disturbance box, certified disturbance radius) and :mod:`.sweep`
(parameter sweeps).
"""

from humanoid_srf.feasibility.certificate import (
    Certificate,
    Counterexample,
    TransitionCertificate,
    Verdict,
    package_versions,
    summary_table,
)
from humanoid_srf.feasibility.export import NPZ_ARRAYS, NPZ_BLOCK_ARRAYS, NPZ_ROBUST_ARRAYS, export_npz
from humanoid_srf.feasibility.proofs import PROOFS
from humanoid_srf.feasibility.robust import DisturbanceBox
from humanoid_srf.feasibility.sweep import SweepRow, sweep, sweep_table, write_csv, write_json
from humanoid_srf.feasibility.verify import METHODS, TOL, certify, certify_transition

__all__ = [
    "METHODS",
    "NPZ_ARRAYS",
    "NPZ_BLOCK_ARRAYS",
    "NPZ_ROBUST_ARRAYS",
    "PROOFS",
    "TOL",
    "Certificate",
    "Counterexample",
    "DisturbanceBox",
    "SweepRow",
    "TransitionCertificate",
    "Verdict",
    "certify",
    "certify_transition",
    "export_npz",
    "package_versions",
    "summary_table",
    "sweep",
    "sweep_table",
    "write_csv",
    "write_json",
]
