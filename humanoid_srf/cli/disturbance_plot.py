"""``walk --disturbance-plot``: the walk's one-step errors per sample of the step against the box D.

The errors ``w`` are phase-locked (``docs/robust.md``, Sizing D): their largest value at each sample
of the step (``WalkSummary.disturbance_max_by_sample``) against the half-width the certificate covers
there (D's switch box at sample 0, right after a foot switch, and D at the others; or D's box of each
sample) says at a glance which
coordinate, at which moment of the step, leaves what is proven.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_one_step_errors"]

#: (axis, coordinate index, label, scale to the plotted unit, unit) of the four panels; c'' is not
#: drawn (the robust walks plan from the plan's own acceleration, so its error is 0).
PANELS = (
    ("x", 0, "x position", 1e3, "mm"),
    ("x", 1, "x velocity", 1e3, "mm/s"),
    ("y", 0, "y position", 1e3, "mm"),
    ("y", 1, "y velocity", 1e3, "mm/s"),
)


def plot_one_step_errors(summary: dict[str, Any], title: str, path: Path) -> bool:
    """Draw ``summary``'s (the walk summary's JSON form) largest |w| per sample of the step and the
    box of each sample's transition to ``path`` (PNG); ``False``, drawing nothing, when matplotlib is
    not installed (optional extra ``plot``)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        return False
    from humanoid_srf.atomic_io import atomic_open

    by_sample = summary["disturbance_max_by_sample"]
    box = summary["disturbance_box"]
    samples = np.arange(len(by_sample))
    boxes = box.get("by_sample") or [box.get("switch", box) if k == 0 else box for k in samples]
    figure = Figure(figsize=(9, 5), layout="constrained")
    FigureCanvasAgg(figure)
    for panel, (axis, coordinate, label, scale, unit) in enumerate(PANELS):
        ax = figure.add_subplot(2, 2, panel + 1)
        measured = [scale * s[axis][coordinate] if s else np.nan for s in by_sample]
        covered = [scale * boxes[k][axis][coordinate] for k in samples]
        outside = [m > c for m, c in zip(measured, covered, strict=True)]
        ax.bar(
            samples, measured, color=["tab:red" if o else "tab:blue" for o in outside], label="largest |w|"
        )
        ax.step(samples, covered, where="mid", color="k", label="certified half-width")
        ax.set_title(label, fontsize="medium")
        ax.set_xlabel("sample of the step (0: right after a foot switch)")
        ax.set_ylabel(unit)
        ax.set_xticks(samples)
    handles, labels = figure.axes[0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncol=2, fontsize="small")
    figure.suptitle(
        f"{title}: {summary['samples_outside_disturbance']} of {summary['samples']} walking samples "
        "outside D (red: the largest error of that sample leaves it)"
    )
    with atomic_open(path, "wb") as stream:
        figure.savefig(stream, format="png", dpi=110)
    return True
