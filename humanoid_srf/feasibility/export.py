"""The ``.npz`` export of a certificate: one file per transition, re-checkable from the file alone.

Every file holds the rows of the transition (:data:`NPZ_ARRAYS`: ``E_t, F_t, d_t`` and ``E_next,
F_next, d_next`` in inequality form, ``kappa_idx``, the successor map ``M, c``) and what the proof of
each block needs to be checked by independent LPs (the certificate page of the docs says how):

* the vertex proof: ``vertices`` (rows ``concat(x, kappa)``), their ``margins`` and the completeness
  certificate ``facet_normals, facet_offsets, facet_lp_max`` (:func:`product_facet_arrays`); with a
  disturbance box also ``disturbance_corners, robust_margins``;
* per block ``b`` of ``blocks`` (with ``block_proofs`` its proof): its columns and rows
  (``b_state_cols, b_u_cols, b_u_next_cols, b_rows, b_rows_next``: indices into x, U, U' and the
  rows of t and t+1), and

  - the witness proof: the candidate ``witness_W, witness_g, witness_H`` (``U' = W (x, U) + g + H w``,
    the same for every block) and ``b_witness_bounds`` (per row of the block at t+1, the proven upper
    bound of its residual, error excluded) with ``b_witness_support`` (the box's support of the
    row's error coefficients);
  - the containment proof: X_(t+1)'s polytope on the block, ``b_next_normals, b_next_offsets``
    (in the block's state coordinates), its vertices ``b_next_vertices`` with their margins at t+1
    ``b_next_member_margins``, and ``b_containment_bounds`` (per facet, the proven upper bound of
    ``normal . (M (x, kappa) + c)`` over W_t) with ``b_containment_support``.

  - the vertex proof (a block's own): ``b_vertices`` (rows ``(x_b, kappa_b)``, ``b_kappa_local`` the
    positions of kappa among ``b_u_cols``), ``b_margins``, ``b_facet_normals, b_facet_offsets``.

``tol`` is the verdict tolerance, ``verdict`` the transition's verdict, ``box`` the half-widths of
its disturbance box (zeros without one); a failing transition adds its counterexample
``counterexample_x, counterexample_kappa, counterexample_U``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from humanoid_srf.atomic_io import atomic_directory, atomic_open
from humanoid_srf.feasibility.certificate import Certificate, TransitionCertificate
from humanoid_srf.feasibility.robust import DisturbanceBox, product_corners, product_margins
from humanoid_srf.lipm import STATE_DIM

__all__ = [
    "MAX_ROBUST_MARGINS",
    "NPZ_ARRAYS",
    "NPZ_BLOCK_ARRAYS",
    "NPZ_ROBUST_ARRAYS",
    "export_npz",
    "export_transitions",
    "npz_name",
    "product_facet_arrays",
    "robust_arrays",
    "transition_arrays",
]

#: Arrays of every file of :func:`export_npz`, in order.
NPZ_ARRAYS = (
    "E_t",
    "F_t",
    "d_t",
    "kappa_idx",
    "M",
    "c",
    "E_next",
    "F_next",
    "d_next",
    "vertices",
    "margins",
    "facet_normals",
    "facet_offsets",
    "facet_lp_max",
    "blocks",
    "block_proofs",
    "witness_W",
    "witness_g",
    "witness_H",
    "tol",
    "verdict",
    "box",
)
#: Arrays of each block ``b`` (named ``b_<array>``): its columns and rows, and its proof's data.
NPZ_BLOCK_ARRAYS = (
    "state_cols",
    "u_cols",
    "u_next_cols",
    "rows",
    "rows_next",
    "witness_bounds",
    "witness_support",
    "vertices",
    "margins",
    "facet_normals",
    "facet_offsets",
    "kappa_local",
    "next_normals",
    "next_offsets",
    "next_vertices",
    "next_member_margins",
    "containment_bounds",
    "containment_support",
)
#: Arrays :func:`export_npz` adds when the certificate has a disturbance box.
NPZ_ROBUST_ARRAYS = ("disturbance_corners", "robust_margins")
#: Largest ``vertices x corners`` table of robust margins written (else ``robust_margins`` is empty).
MAX_ROBUST_MARGINS = 20_000_000


def product_facet_arrays(cert: TransitionCertificate) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(normals, offsets, lp_max)`` of W_kappa in the coordinates of ``vertices`` (concat(x, kappa)).

    W_kappa is the product of its blocks, so its facets are each block's facets (zero on the other
    blocks' coordinates); where a block is not full-dimensional each equation ``Q v = r`` of its affine
    hull is two opposite rows, ``Q v <= r`` and ``-Q v <= -r``, with the max and -min of the affine-hull
    LPs.  ``lp_max[i]`` is the LP maximum of ``normals[i] @ v`` over W that confirmed the row: the
    certificate claims ``lp_max[i] <= offsets[i] + HULL_TOL`` (normals in units of the normalised
    coordinates, see :mod:`~humanoid_srf.feasibility.exact`; for a coupled block the offsets are
    rigorous upper bounds of the LP maxima, ``lp_max <= offsets``, see
    :mod:`~humanoid_srf.feasibility.coupled`).  Empty when the set is not complete."""
    n = STATE_DIM + len(cert.transition.kappa_idx)
    normals, offsets, lp_max = [np.zeros((0, n))], [np.zeros(0)], [np.zeros(0)]
    if not cert.complete:
        return normals[0], offsets[0], lp_max[0]
    for b in cert.blocks:
        rows = [(b.facet_normals, b.facet_offsets, b.facet_lp_max)]
        if len(b.hull_r):
            rows.append((b.hull_Q, b.hull_r, b.hull_lp[:, 1]))
            rows.append((-b.hull_Q, -b.hull_r, -b.hull_lp[:, 0]))
        for A, off, top in rows:
            full = np.zeros((len(off), n))
            full[:, b.v_positions] = A
            normals.append(full)
            offsets.append(np.asarray(off, float))
            lp_max.append(np.asarray(top, float))
    return np.vstack(normals), np.concatenate(offsets), np.concatenate(lp_max)


def robust_arrays(cert: TransitionCertificate) -> tuple[np.ndarray, np.ndarray]:
    """``(disturbance_corners, robust_margins)``: the corners of D (rows in the coordinates of x) and
    the robust margin of every (vertex, corner) pair (rows as ``vertices``); empty when undecided or
    larger than :data:`MAX_ROBUST_MARGINS`."""
    rob = cert.robust
    if rob is None or not rob.blocks:
        return np.zeros((0, STATE_DIM)), np.zeros((len(cert.vertices), 0))
    corners = product_corners(rob.blocks, STATE_DIM)
    if not len(cert.vertices) or len(cert.vertices) * len(corners) > MAX_ROBUST_MARGINS:
        return corners, np.zeros((len(cert.vertices), 0))
    return corners, product_margins(rob.blocks)


def npz_name(cert: TransitionCertificate, index: int) -> str:
    mode = "" if cert.walking else "stop_"
    phase = cert.phase
    return f"transition_{index:02d}_{mode}{phase.support.value}_{phase.sample:02d}_m{phase.steps}.npz"


def _block_arrays(cert: TransitionCertificate) -> dict[str, np.ndarray]:
    """The per-block arrays of :data:`NPZ_BLOCK_ARRAYS` (empty where the block's proof is another)."""
    out: dict[str, np.ndarray] = {}
    for o in cert.outcomes:
        b = o.block
        if b is None:
            continue
        n = b.n_state
        empty = {"witness_bounds": np.zeros(0), "witness_support": np.zeros(0)}
        empty.update(next_normals=np.zeros((0, n)), next_offsets=np.zeros(0), next_vertices=np.zeros((0, n)))
        empty.update(
            next_member_margins=np.zeros(0), containment_bounds=np.zeros(0), containment_support=np.zeros(0)
        )
        data = dict(empty)
        data.update(state_cols=b.state_cols, u_cols=b.u_cols, u_next_cols=b.u_next_cols)
        data.update(rows=b.rows, rows_next=b.rows_next, kappa_local=b.kappa_local)
        result = o.result
        data.update(vertices=np.zeros((0, b.dim_v)), margins=np.zeros(0))
        data.update(facet_normals=np.zeros((0, b.dim_v)), facet_offsets=np.zeros(0))
        if result is not None and o.status == "bounded":
            data.update(vertices=result.vertices, margins=result.margins)
            data.update(facet_normals=result.facet_normals, facet_offsets=result.facet_offsets)
        if o.witness is not None:
            data.update(witness_bounds=o.witness.bounds, witness_support=o.witness.support)
        if o.containment is not None:
            p = o.containment.polytope
            data.update(next_normals=p.normals, next_offsets=p.offsets, next_vertices=p.vertices)
            margins = o.containment.member_margins
            data.update(next_member_margins=margins, containment_bounds=o.containment.bounds)
            data.update(containment_support=o.containment.support)
        out.update({f"{b.name}_{key}": np.asarray(value) for key, value in data.items()})
    return out


def transition_arrays(
    cert: TransitionCertificate, disturbance: DisturbanceBox | None
) -> dict[str, np.ndarray]:
    """Every array of one transition's file (module docstring)."""
    tr = cert.transition
    E, F, d = tr.current.as_inequalities()
    En, Fn, dn = tr.following.as_inequalities()
    normals, offsets, lp_max = product_facet_arrays(cert)
    n_z = STATE_DIM + tr.current.layout.size
    cand = cert.candidate
    out = {
        "E_t": E,
        "F_t": F,
        "d_t": d,
        "kappa_idx": np.asarray(tr.kappa_idx, dtype=np.int64),
        "M": tr.M,
        "c": tr.c,
        "E_next": En,
        "F_next": Fn,
        "d_next": dn,
        "vertices": cert.vertices,
        "margins": cert.margins,
        "facet_normals": normals,
        "facet_offsets": offsets,
        "facet_lp_max": lp_max,
        "blocks": np.array([o.name for o in cert.outcomes], dtype=str),
        "block_proofs": np.array(list(cert.proofs), dtype=str),
        "witness_W": np.zeros((0, n_z)) if cand is None else cand.W,
        "witness_g": np.zeros(0) if cand is None else cand.g,
        "witness_H": np.zeros((0, STATE_DIM)) if cand is None else cand.H,
        "tol": np.array(cert.tol),
        "verdict": np.array(cert.verdict),
        "box": np.zeros(STATE_DIM) if cert.robust is None else cert.robust.box.vector,
    }
    ce = cert.counterexample
    if ce is not None:
        out.update(counterexample_x=ce.x, counterexample_kappa=ce.kappa, counterexample_U=ce.U)
    if disturbance is not None:
        out.update(zip(NPZ_ROBUST_ARRAYS, robust_arrays(cert), strict=True))
    out.update(_block_arrays(cert))
    return out


def export_transitions(
    certs: list[TransitionCertificate],
    names: list[str],
    directory: str | Path,
    disturbance: DisturbanceBox | None = None,
) -> list[Path]:
    """One ``.npz`` per transition (:func:`transition_arrays`) named ``names[i]``, written atomically:
    a new directory appears complete, each file renamed into place once written."""
    directory = Path(directory)
    paths = []
    with atomic_directory(directory) as staging:
        for cert, name in zip(certs, names, strict=True):
            # Any: the stub of np.savez types its keyword arrays like its allow_pickle flag.
            arrays: dict[str, Any] = transition_arrays(cert, disturbance)
            with atomic_open(staging / name, "wb") as fh:
                np.savez(fh, **arrays)
            paths.append(directory / name)
    return paths


def export_npz(certificate: Certificate, directory: str | Path) -> list[Path]:
    """One ``.npz`` per transition of ``certificate`` (module docstring), in its order."""
    names = [npz_name(cert, i) for i, cert in enumerate(certificate.transitions)]
    return export_transitions(certificate.transitions, names, directory, certificate.disturbance)
