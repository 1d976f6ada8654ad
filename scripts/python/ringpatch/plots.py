"""The dissertation's figure types for suites (Perrine (2011) Figs. 4.3-4.7).

Owns plot_suite: the four equilibrated population properties (free %, number of aggregates,
alpha, R_max, each with 1 sigma) against the parameter a suite sweeps, with the observational
target bands alpha = -2.75 ... -3 and R_max = 10-20 m of §4.4. The table is the one
scripts/sweep/collect.py writes.
"""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Optional, Union

from .plot import save_png

PathLike = Union[str, Path]

# The parameter each suite code sweeps (the second part of a run index, §3.1).
SWEPT = {"M1": "merge_limit_vesc", "M2": "merge_limit_vesc", "F": "frag_limit_vesc",
         "Str": "strength_pa", "Sig": "surface_density", "mono": "orbit_radius_km"}
LABELS = {"merge_limit_vesc": "merge limit (v_esc)", "frag_limit_vesc": "fragmentation limit (v_esc)",
          "strength_pa": "strength (Pa)", "surface_density": "surface density (kg/m^2)",
          "orbit_radius_km": "a (km)"}
ALPHA_BAND = (-3.0, -2.75)
R_MAX_BAND = (10.0, 20.0)


def read_table(path: PathLike):
    with open(path) as f:
        return list(csv.DictReader(f))


def plot_suite(table_path: PathLike, png_path: PathLike, *, parameter: str = "merge_limit_vesc",
               title: Optional[str] = None, dpi: int = 120) -> None:
    """Figs. 4.3-4.7: four properties versus `parameter`, error bars 1 sigma; atomic write."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = sorted(read_table(table_path), key=lambda r: float(r[parameter]))
    x = [float(r[parameter]) for r in rows]
    fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True)
    panels = [("free_percent", "free particles (%)", None), ("alpha", "alpha", ALPHA_BAND),
              ("n_aggregates", "aggregates", None), ("r_max", "R_max (m)", R_MAX_BAND)]
    for ax, (key, label, band) in zip(axes.flat, panels):
        y = [float(r[key]) for r in rows]
        e = [float(r[key + "_sigma"]) for r in rows]
        ax.errorbar(x, y, yerr=e, fmt="k:o", capsize=3)
        if band:
            ax.axhspan(*band, color="tab:blue", alpha=0.25, lw=0)
        ax.set_ylabel(label)
        if parameter == "strength_pa":
            ax.set_xscale("log")
    for ax in axes[1]:
        ax.set_xlabel(LABELS.get(parameter, parameter))
    fig.suptitle(title or str(table_path))
    fig.tight_layout()
    try:
        save_png(fig, png_path, dpi=dpi)
    finally:
        plt.close(fig)
