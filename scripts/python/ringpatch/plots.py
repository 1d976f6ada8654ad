"""The dissertation's figure types (Perrine (2011) Figs. 3.1-3.3, 4.3-4.10) from the tables of
`ringpatch analyze` and scripts/sweep/collect.py.

Owns reading the analysis twin (read_analysis: the .h5 that `ringpatch analyze --out T.csv`
writes beside T.csv) and the figures drawn from it or from a collected suite:
  plot_distributions  Figs. 3.1, 3.2: size distribution of bonded bodies and of gravitational
                      aggregates with the fitted power law, and the density of aggregates;
  plot_time_series    Fig. 3.3: free %, aggregates, alpha and R_max against time, with the
                      equilibrium mean and 1 sigma;
  plot_wakes          §1.4: the surface-density autocorrelation with the measured pitch, and
                      the histogram of local tau_dyn (§5.2);
  plot_gap            §5.1.2: a moonlet's gap face-on, its edges along the patch with the edge
                      waves against lambda = 3 pi Delta a (eq. (5.1)), and the radial profile;
  plot_comparison     ring properties of several runs against time (e.g. the same scene with
                      and without aggregates);
  plot_suite          Figs. 4.3-4.7 (population) and 4.8-4.10 (tau_phys, h) against the
                      parameter a suite sweeps, with the observational bands alpha =
                      -2.75 ... -3 and R_max = 10-20 m of §4.4.
Fits are never redone here: the lines are the ones analyze fitted (alpha, alpha_intercept).
"""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Dict, Optional, Union

import numpy as np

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
BIN_WIDTH, FIT_MINIMUM = 0.1, 1.2  # m, as analyze (§3.2)

POPULATION = [("free_percent", "free particles (%)", None), ("alpha", "alpha", ALPHA_BAND),
              ("n_aggregates", "aggregates", None), ("r_max", "R_max (m)", R_MAX_BAND)]
STRUCTURE = [("tau_phys", "tau_phys", None), ("scale_height", "h (m)", None)]


def _figure(*args, **kwargs):
    """A figure off pyplot's global state (Agg), as plot.py draws."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(*args, **kwargs)
    FigureCanvasAgg(figure)
    return figure


def read_table(path: PathLike):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def read_analysis(path: PathLike) -> Dict:
    """The .h5 twin of an analyze table: {"columns": {name: array}, "averages": {name: (mean,
    sigma, samples)} or None, "equilibrium_start", "tau_histogram" (rows x bins), "tau_bin",
    "gap_profile" (rows x radial bins, analyze --gap, or None),
    "bodies", "gravitational" ({field: array}), "acf" and "power" (rows x ny x nx, or None)}."""
    import h5py
    path = Path(path)
    if path.suffix != ".h5":
        path = path.with_suffix(".h5")
    out: Dict = {"averages": None, "equilibrium_start": None, "acf": None, "power": None,
                 "gap_profile": None}
    with h5py.File(path, "r") as f:
        group = f["/Analysis"]
        out["columns"] = {k: group[k][()] for k in group if isinstance(group[k], h5py.Dataset)
                          and group[k].ndim == 1}
        if "GapProfile" in group:
            out["gap_profile"] = group["GapProfile"][()]
        if "TauDynHistogram" in group:
            out["tau_histogram"] = group["TauDynHistogram"][()]
            out["tau_bin"] = float(group.attrs["TauDynBinWidth"])
        if "Averages" in group:
            a = group["Averages"]
            out["averages"] = {k: tuple(a.attrs[k]) for k in a.attrs if k != "EquilibriumStart"}
            out["equilibrium_start"] = float(a.attrs["EquilibriumStart"])
        for name, key in (("/Bodies", "bodies"), ("/GravitationalBodies", "gravitational")):
            out[key] = {k: f[name][k][()] for k in f[name]} if name in f else {}
        if "/Wakes" in f:
            rows, ny, nx = (int(v) for v in f["/Wakes"].attrs["GridShape"])
            out["acf"] = f["/Wakes/Autocorrelation"][()].reshape(rows, ny, nx)
            out["power"] = f["/Wakes/PowerSpectrum"][()].reshape(rows, ny // 2 + 1, nx)
    return out


def _row_index(analysis: Dict, row: int) -> int:
    n = len(analysis["columns"]["time"])
    if not -n <= row < n:
        raise ValueError(f"row {row}: the table has {n} snapshot(s)")
    return row % n


def _size_panel(ax, radii, alpha, alpha_err, intercept, label):
    """Counts in 0.1 m bins from 0 on log-log axes, the bins of the fit filled, the fit line."""
    radii = np.asarray(radii, dtype=float)
    if radii.size == 0:
        ax.set_title(f"{label}: none")
        return
    edges = np.arange(0.0, radii.max() + 2 * BIN_WIDTH, BIN_WIDTH)
    counts, edges = np.histogram(radii, bins=edges)
    centres = 0.5 * (edges[1:] + edges[:-1])
    shown = counts > 0
    fitted = shown & (edges[:-1] >= FIT_MINIMUM - 1e-9 * BIN_WIDTH)
    ax.loglog(centres[shown & ~fitted], counts[shown & ~fitted], "o", mfc="none", color="0.5",
              label="left out of the fit")
    ax.loglog(centres[fitted], counts[fitted], "ko", ms=4, label="fitted bins")
    if np.isfinite(alpha) and fitted.any():
        r = np.array([centres[fitted].min(), centres[fitted].max()])
        ax.loglog(r, 10.0 ** intercept * r ** alpha, "r-",
                  label=f"alpha = {alpha:.2f} +- {alpha_err:.2f}")
    ax.set_xlabel("R (m)")
    ax.set_ylabel("bodies per 0.1 m bin")
    ax.set_title(label)
    ax.legend(fontsize=7)


def plot_distributions(analysis_path: PathLike, png_path: PathLike, *, row: int = -1,
                       dpi: int = 120) -> Path:
    """Figs. 3.1 and 3.2 for one snapshot (row of the table, default the last): the size
    distribution of bonded bodies and of gravitational aggregates with the fitted power law, and
    the density distribution of aggregates; atomic write."""
    a = read_analysis(analysis_path)
    k = _row_index(a, row)
    c = a["columns"]
    time = c["time"][k]
    figure = _figure(figsize=(12, 4), layout="constrained")
    axes = figure.subplots(1, 3)
    bodies, groups = a["bodies"], a["gravitational"]
    if not bodies:
        raise ValueError(f"{analysis_path}: no /Bodies (analyze --bodies none?)")
    here = bodies["Time"] == time
    _size_panel(axes[0], bodies["Radius"][here], c["alpha"][k], c["alpha_err"][k],
                c["alpha_intercept"][k], "bonded bodies (free particles included)")
    mine = groups["Time"] == time if groups else np.zeros(0, bool)
    _size_panel(axes[1], groups["Radius"][mine] if groups else [],
                c["alpha_gravitational"][k], c["alpha_gravitational_err"][k],
                c["alpha_gravitational_intercept"][k],
                "gravitational aggregates (touching, bonded or not)")
    aggregates = here & (bodies["Members"] > 1)
    if aggregates.any():
        axes[2].hist(bodies["Density"][aggregates], bins=30, color="0.3")
        axes[2].axvline(np.nanmin(bodies["Density"][aggregates]), color="r", ls=":",
                        label=f"min {c['min_density'][k]:.0f} kg/m^3")
        axes[2].legend(fontsize=7)
    axes[2].set_xlabel("aggregate density 3M / (4 pi R^3) (kg/m^3)")
    axes[2].set_ylabel("aggregates")
    axes[2].set_title("densities (Fig. 3.2)")
    figure.suptitle(f"t = {c['orbits'][k]:.3f} orbits")
    return save_png(figure, png_path, dpi=dpi)


def plot_time_series(analysis_path: PathLike, png_path: PathLike, *, dpi: int = 120) -> Path:
    """Fig. 3.3: the four population properties against time; with averages (analyze
    --equilibrium-start) their mean and 1 sigma over the equilibrium stretch; atomic write."""
    a = read_analysis(analysis_path)
    c = a["columns"]
    figure = _figure(figsize=(8, 6), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for ax, (key, label, band) in zip(axes.flat, POPULATION):
        ax.plot(c["orbits"], c[key], "k.-", lw=0.8)
        if key == "alpha":
            ax.errorbar(c["orbits"], c[key], yerr=c["alpha_err"], fmt="none", ecolor="0.5")
        if band:
            ax.axhspan(*band, color="tab:blue", alpha=0.2, lw=0)
        if a["averages"] and key in a["averages"]:
            mean, sigma, _ = a["averages"][key]
            start = a["equilibrium_start"]
            end = float(np.nanmax(c["orbits"]))
            ax.hlines(mean, start, end, colors="r")
            ax.fill_between([start, end], mean - sigma, mean + sigma, color="r", alpha=0.2, lw=0)
        ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel("time (orbits)")
    return save_png(figure, png_path, dpi=dpi)


def plot_wakes(analysis_path: PathLike, png_path: PathLike, *, row: int = -1,
               lx: Optional[float] = None, ly: Optional[float] = None, dpi: int = 120) -> Path:
    """The autocorrelation of the surface density (analyze --maps) with the crest direction of
    the measured pitch, and the local tau_dyn histogram of the same snapshot; atomic write.
    lx, ly: the patch (m) for the axes; cells otherwise."""
    a = read_analysis(analysis_path)
    if a["acf"] is None:
        raise ValueError(f"{analysis_path}: no /Wakes maps (run analyze with --maps)")
    k = _row_index(a, row)
    c = a["columns"]
    acf = a["acf"][k]
    ny, nx = acf.shape
    sx = (lx or nx) / nx
    sy = (ly or ny) / ny
    figure = _figure(figsize=(10, 6), layout="constrained")
    left, right = figure.subplots(1, 2, width_ratios=[1, 1.4])
    extent = [-nx // 2 * sx, (nx - nx // 2) * sx, -ny // 2 * sy, (ny - ny // 2) * sy]
    image = left.imshow(acf, origin="lower", extent=extent, cmap="RdBu_r", vmin=-0.5, vmax=1.0)
    figure.colorbar(image, ax=left, shrink=0.8, label="autocorrelation")
    phi = math.radians(c["wake_pitch_acf"][k]) if np.isfinite(c["wake_pitch_acf"][k]) else None
    if phi is not None:
        reach = c["wake_wavelength"][k]
        left.plot([reach * math.sin(phi), -reach * math.sin(phi)],
                  [-reach * math.cos(phi), reach * math.cos(phi)], "k--", lw=1,
                  label=f"crests at {c['wake_pitch_acf'][k]:.1f} deg")
        left.legend(fontsize=7, loc="upper right")
    left.set_xlabel("radial lag (m)" if lx else "radial lag (cells)")
    left.set_ylabel("azimuthal lag (m)" if ly else "azimuthal lag (cells)")
    left.set_title(f"lambda = {c['wake_wavelength'][k]:.1f} m = "
                   f"{c['wake_wavelength_critical'][k]:.2f} lambda_crit")
    if "tau_histogram" in a:
        share = a["tau_histogram"][k]
        edges = a["tau_bin"] * np.arange(share.size + 1)
        right.stairs(share, edges, fill=True, color="0.4")
        right.axvline(c["tau_dyn"][k], color="r", ls=":", label=f"tau_dyn {c['tau_dyn'][k]:.2f}")
        right.set_xlabel("local tau_dyn")
        right.set_ylabel("share of cells")
        right.set_title("local optical depth (§5.2)")
        right.legend(fontsize=7)
    figure.suptitle(f"t = {c['orbits'][k]:.3f} orbits")
    return save_png(figure, png_path, dpi=dpi)


def plot_gap(snapshot_path: PathLike, analysis_path: PathLike, png_path: PathLike, *,
             row: int = -1, centre: float = 0.0, dpi: int = 120) -> Path:
    """§5.1.2 for one snapshot analysed with `ringpatch analyze --gap`: the patch face-on (x
    stretched), the edges along the patch (the nearest 5% of each side's particles per azimuthal
    bin, as analyze measures them), with the measured edge-wave wavelengths and eq. (5.1)'s
    3 pi Delta a, and the radial surface density with the half-density edges; atomic write."""
    from .snapshot import load
    a = read_analysis(analysis_path)
    k = _row_index(a, row)
    c = a["columns"]
    snap = load(snapshot_path)
    x, y = snap.coordinates[:, 0] / 1e3, snap.coordinates[:, 1] / 1e3
    lx, ly = snap.patch_size[0] / 1e3, snap.patch_size[1] / 1e3
    figure = _figure(figsize=(13, 6), layout="constrained")
    face, edges, radial = figure.subplots(1, 3, width_ratios=[1, 1.6, 1])
    face.scatter(x, y, s=0.05, c="tab:green", lw=0)
    face.plot([centre / 1e3], [0], "ro", ms=5, label="moonlet")
    face.set_xlim(-lx / 2, lx / 2)
    face.set_ylim(-ly / 2, ly / 2)
    face.set_xlabel("x (km)")
    face.set_ylabel("y (km)")
    face.set_title("face-on (x stretched)")
    face.legend(fontsize=7, loc="upper right")
    bins = 240
    yb = np.linspace(-ly / 2, ly / 2, bins + 1)
    centres = 0.5 * (yb[1:] + yb[:-1])
    for side, key, colour in ((1, "outer", "tab:blue"), (-1, "inner", "tab:orange")):
        d = (x - centre / 1e3) * side
        front = np.full(bins, np.nan)
        index = np.clip(np.digitize(y, yb) - 1, 0, bins - 1)
        for b in range(bins):
            here = d[(index == b) & (d > 0)]
            if here.size:
                front[b] = np.quantile(here, 0.05, method="lower")
        measured = c[f"edge_wavelength_{key}"][k] / 1e3
        edges.plot(centres, front, color=colour,
                   label=f"{key} edge: lambda {measured:.0f} km")
    theory = c["edge_wavelength_theory"][k] / 1e3
    edges.set_xlabel("y (km)")
    edges.set_ylabel("distance of the edge from the moonlet (km)")
    edges.set_title(f"edge waves; eq. (5.1): 3 pi Delta a = {theory:.0f} km "
                    f"(Delta a = {c['gap_half_width'][k] / 1e3:.2f} km)")
    edges.legend(fontsize=8)
    if a["gap_profile"] is not None:
        profile = a["gap_profile"][k]
        xb = np.linspace(-lx / 2, lx / 2, profile.size + 1)
        radial.stairs(profile, xb, color="0.3")
        for key in ("gap_edge_inner", "gap_edge_outer"):
            radial.axvline(c[key][k] / 1e3, color="r", ls=":")
        radial.set_xlabel("x (km)")
        radial.set_ylabel("surface density (kg/m^2)")
        radial.set_title(f"gap half-width {c['gap_half_width'][k] / 1e3:.2f} km")
    figure.suptitle(f"t = {c['orbits'][k]:.2f} orbits")
    return save_png(figure, png_path, dpi=dpi)


COMPARED = [("sigma_x", "sigma_x (mm/s)", 1e3), ("toomre_q", "Toomre Q", 1.0),
            ("scale_height", "h (m)", 1.0), ("tau_phys", "tau_phys", 1.0)]


def plot_comparison(analysis_paths, labels, png_path: PathLike, *, title: str = "",
                    dpi: int = 120) -> Path:
    """sigma_x, Q, h and tau_phys against time for several analysed runs (their analyze .h5
    twins), one line each; atomic write."""
    figure = _figure(figsize=(9, 6), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for path, label in zip(analysis_paths, labels):
        c = read_analysis(path)["columns"]
        for ax, (key, name, scale) in zip(axes.flat, COMPARED):
            ax.plot(c["orbits"], np.asarray(c[key]) * scale, ".-", lw=0.8, label=label)
            ax.set_ylabel(name)
    axes.flat[0].legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("time (orbits)")
    figure.suptitle(title)
    return save_png(figure, png_path, dpi=dpi)


def plot_suite(table_path: PathLike, png_path: PathLike, *, parameter: str = "merge_limit_vesc",
               title: Optional[str] = None, structure: bool = True, dpi: int = 120) -> Path:
    """Figs. 4.3-4.7 (and with `structure` 4.8-4.10: tau_phys and h): the equilibrated properties
    of a collected suite against `parameter`, error bars 1 sigma; atomic write."""
    rows = sorted(read_table(table_path), key=lambda r: float(r[parameter]))
    x = [float(r[parameter]) for r in rows]
    panels = POPULATION + (STRUCTURE if structure else [])
    figure = _figure(figsize=(8, 3 * math.ceil(len(panels) / 2)), layout="constrained")
    axes = figure.subplots(math.ceil(len(panels) / 2), 2, sharex=True)
    for ax, (key, label, band) in zip(axes.flat, panels):
        y = [float(r[key]) for r in rows]
        e = [float(r[key + "_sigma"]) for r in rows]
        ax.errorbar(x, y, yerr=e, fmt="k:o", capsize=3)
        if band:
            ax.axhspan(*band, color="tab:blue", alpha=0.25, lw=0)
        ax.set_ylabel(label)
        if parameter == "strength_pa":
            ax.set_xscale("log")
    for ax in axes[-1]:
        ax.set_xlabel(LABELS.get(parameter, parameter))
    figure.suptitle(title or str(table_path))
    return save_png(figure, png_path, dpi=dpi)
