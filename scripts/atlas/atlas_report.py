"""scripts/atlas/atlas_report.py ROWS — tables, figure and recommended defaults of the atlas.

Reads what scripts/atlas/run_atlas.sh left in ROWS (rows.txt, <name>/{log, analysis.csv,
wall_seconds}) and --force-errors (bench_gravity's theta table) and writes the atlas section of docs/tradeoffs.md (between the
markers `<!-- atlas:begin -->` and `<!-- atlas:end -->`, replaced atomically) and
docs/figures/atlas_tradeoffs.png (one panel per knob: wall time per orbit against each outcome's
difference from the knob's reference in units of their combined scatter).

A setting passes when every outcome lies within 1 sigma of the knob's reference
(|mean - mean_ref| <= sqrt(sigma^2 + sigma_ref^2 + resolution^2), sigma the scatter over the
continuation's snapshots, the resolution one particle, one body, 1 cm, 0.01 in alpha...) and its
deepest overlap stays below 1% of a radius. The recommended default is the current one when it
passes (cheaper settings that pass are listed as candidates: a short continuation cannot see
errors that accumulate over orbits), else the cheapest setting that passes.

Energy: E = (sigma_x^2 + sigma_y^2 + sigma_z^2) / 2, the random kinetic energy per unit mass; its
trend (least-squares slope over the snapshots, per orbit, over the mean) is the heating or cooling
a setting causes. P_y needs no column: collisions and bonds keep it to round-off (tests) and the
radial wrap changes it by the exact -(1/2) Omega lx per crossing, so its total says nothing about
accuracy.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import re
import sys
import tempfile
from pathlib import Path

OUTCOMES = [  # (column of analyze, label, scale for printing)
    ("free_percent", "free %", 1.0),
    ("n_aggregates", "aggregates", 1.0),
    ("r_max", "R_max (m)", 1.0),
    ("alpha", "alpha", 1.0),
    ("tau_phys", "tau_phys", 1.0),
    ("scale_height", "h (m)", 1.0),
    ("sigma_x", "sigma_x (mm/s)", 1e3),
]
REFERENCE = {  # the most accurate setting of each knob
    "dt": "dt_0.5",
    "theta": "theta_0.25",
    "replicas": "replicas_3",
    "prediction": "quartic",
    "rk_tolerance": "rk_1e-12",
    "overlap": "default",
}
DEFAULT_VALUE = {  # what the default run is, knob by knob
    "dt": "5",
    "theta": "0.5",
    "replicas": "1",
    "prediction": "quadratic, refine",
    "rk_tolerance": "1e-10",
    "overlap": "repel",
}
TITLES = {
    "dt": "Time step `run.dt` (s)",
    "theta": "Opening angle `gravity.theta`",
    "replicas": "Replica rings `patch.replicas`",
    "prediction": "Contact prediction `aggregates.prediction`, `aggregates.refine_contacts`",
    "rk_tolerance": "Runge-Kutta tolerance `aggregates.rotation_tolerance`",
    "overlap": "Overlap strategy `collisions.overlap`",
}


def mean_sigma(values: list[float]) -> tuple[float, float]:
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return math.nan, math.nan
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, 0.0
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))


def read_row(directory: Path) -> dict:
    log = (directory / "log").read_text()
    row: dict = {"wall": float((directory / "wall_seconds").read_text())}
    m = re.search(r"done: (\d+) steps of (\d+) particles in [0-9.]+ s wall: ([0-9.e+]+) particle-steps/s", log)
    if not m:
        raise SystemExit(f"atlas_report: {directory / 'log'}: no 'done:' line (did the run finish?)")
    row["steps"], row["particles"], row["rate"] = int(m[1]), int(m[2]), float(m[3])
    m = re.search(r"collisions: (\d+) in (\d+) steps", log)
    row["collisions"] = int(m[1]) if m else 0
    counts, deepest = [], 0.0
    for line in log.splitlines():
        o = re.search(r"overlaps (\d+) \(deepest ([0-9.e+-]+) R", line)
        if o and line.startswith("step"):
            counts.append(int(o[1]))
            deepest = max(deepest, float(o[2]))
    row["overlaps"] = sum(counts) / len(counts) if counts else math.nan
    row["deepest"] = deepest
    with open(directory / "analysis.csv", newline="") as f:
        table = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    start = min(r["time"] for r in table)
    later = [r for r in table if r["time"] > start]  # the first snapshot is the shared state
    row["period"] = later[0]["time"] / later[0]["orbits"] if later and later[0]["orbits"] > 0 else math.nan
    row["energy_trend"] = energy_trend(later)
    for column, _, _ in OUTCOMES:
        row[column] = mean_sigma([r[column] for r in later])
    return row


def energy_trend(table: list[dict]) -> float:
    """Least-squares slope of E = (sx^2 + sy^2 + sz^2) / 2 against orbits, over its mean."""
    points = [(r["orbits"], 0.5 * (r["sigma_x"] ** 2 + r["sigma_y"] ** 2 + r["sigma_z"] ** 2)) for r in table]
    if len(points) < 2:
        return math.nan
    n = len(points)
    mx = sum(p[0] for p in points) / n
    me = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - me) for p in points) / sxx / me if sxx > 0 and me > 0 else math.nan


def force_errors(path: Path) -> dict[str, float]:
    out: dict[str, float] = {}
    if not path.exists():
        return out
    for line in path.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 9 and cells[0] == "theta":
            try:
                out[f"{float(cells[1]):.2f}"] = float(cells[8])
            except ValueError:
                pass
    return out


def resolution(column: str, particles: int) -> float:
    """The smallest difference an outcome can show: one particle, one body, a centimetre..."""
    return {"free_percent": 100.0 / particles, "n_aggregates": 1.0, "r_max": 0.01, "alpha": 0.01,
            "tau_phys": 1e-3, "scale_height": 1e-3, "sigma_x": 1e-6}[column]


def z_scores(row: dict, reference: dict) -> dict[str, float]:
    z = {}
    for column, _, _ in OUTCOMES:
        (m, s), (mr, sr) = row[column], reference[column]
        if math.isnan(m) and math.isnan(mr):
            z[column] = 0.0  # neither has it (alpha without enough bins)
            continue
        floor = resolution(column, row["particles"])
        scatter = math.sqrt(s * s + sr * sr + floor * floor)
        z[column] = abs(m - mr) / scatter if math.isfinite(m - mr) else math.inf
    return z


def fmt(value: float, digits: int = 3) -> str:
    if not math.isfinite(value):
        return "nan"
    return f"{value:.{digits}g}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rows", help="the rows folder of run_atlas.sh")
    ap.add_argument("--force-errors", default="", help="bench_gravity theta table on the state")
    ap.add_argument("--span", type=float, required=True, help="seconds of each continuation")
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--tradeoffs", default="docs/tradeoffs.md")
    ap.add_argument("--command", default="scripts/atlas/run_atlas.sh")
    ap.add_argument("--wall", type=float, default=math.nan, help="wall seconds of the whole atlas")
    args = ap.parse_args()
    folder = Path(args.rows)
    specs = [line.split("|") for line in (folder / "rows.txt").read_text().splitlines() if line]
    rows = {name: read_row(folder / name) for name, *_ in specs}
    forces = force_errors(Path(args.force_errors)) if args.force_errors else {}
    default = rows["default"]
    orbits = args.span / default["period"]
    knobs: dict[str, list[tuple[str, str]]] = {}
    for name, knob, value, _ in specs:
        if knob != "all":
            knobs.setdefault(knob, []).append((value, name))
    for knob, members in knobs.items():
        members.append((DEFAULT_VALUE[knob], "default"))
        knobs[knob] = members

    lines = [
        "<!-- atlas:begin -->",
        "## The atlas: one knob at a time from one state with aggregates",
        "",
        f"Command: `{args.command}` (wall time {fmt(args.wall / 60, 3)} min on this 2-core machine, two rows",
        "at a time, one core each). State: `params/a_ring_aggregates.toml` on the patch given by SCALE,",
        f"{default['particles']} particles, run from its random start; each continuation lasts",
        f"{args.span:.0f} s ({orbits:.3f} orbit) with 5 snapshots. Outcomes are the mean and 1 sigma over",
        "those snapshots (the shared starting state left out); `z` is an outcome's distance from the",
        "knob's reference in units of the two scatters combined, the largest over the outcomes",
        "(named); dE/E per orbit is the trend of the random kinetic energy (heating > 0). Short",
        "continuations from one state are correlated, so z measures how far a knob moves the state",
        "in that time, not an ensemble difference, and errors that build up over many orbits (the",
        "first-order Omega dt of contacts resolved with drift velocities) need longer runs.",
        "",
    ]
    recommendations = []
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(14, 8.5))
    for ax, (knob, members) in zip(axes.flat, knobs.items()):
        reference = rows[REFERENCE[knob]]
        ref_value = next(v for v, n in members if n == REFERENCE[knob])
        lines += [f"### {TITLES[knob]} — reference {ref_value}", ""]
        header = ["setting", "s per orbit", "x default", "collisions / particle / orbit",
                  "mean overlaps (deepest R)", "dE/E per orbit"]
        if knob == "theta":
            header.append("rms force error")
        header += [label for _, label, _ in OUTCOMES] + ["largest z"]
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        candidates = []
        for value, name in members:
            r = rows[name]
            per_orbit = r["wall"] / orbits
            z = z_scores(r, reference)
            worst = max(z, key=lambda k: z[k])
            cells = [
                value + (" (default)" if name == "default" else "") + (" (ref.)" if name == REFERENCE[knob] else ""),
                f"{per_orbit:.0f}",
                f"{r['wall'] / default['wall']:.2f}",
                fmt(r["collisions"] / r["particles"] / orbits),
                f"{fmt(r['overlaps'])} ({fmt(r['deepest'], 2)})",
                f"{r['energy_trend']:+.3f}",
            ]
            if knob == "theta":
                cells.append(fmt(forces.get(f"{float(value):.2f}", math.nan)))
            for column, _, scale in OUTCOMES:
                m, s = r[column]
                cells.append(f"{fmt(m * scale)} ± {fmt(s * scale, 2)}")
            cells.append("—" if name == REFERENCE[knob] else f"{z[worst]:.1f} ({dict((c, l) for c, l, _ in OUTCOMES)[worst]})")
            lines.append("| " + " | ".join(cells) + " |")
            ok = max(z.values()) <= 1.0 and r["deepest"] < 0.01
            candidates.append((per_orbit, value, name, ok, z))
            for k, (column, label, _) in enumerate(OUTCOMES):
                ax.scatter(per_orbit, max(z[column], 1e-3), s=18, color=f"C{k}",
                           label=label if value == members[0][0] else None)
            ax.annotate(value, (per_orbit, max(max(z.values()), 1e-3)), fontsize=7,
                        textcoords="offset points", xytext=(2, 4))
        lines.append("")
        passing = sorted((c for c in candidates if c[3]), key=lambda c: c[0])
        default_cost = default["wall"] / orbits
        default_ok = any(c[2] == "default" and c[3] for c in candidates)
        cheaper = [f"{c[1]} ({c[0]:.0f} s per orbit)" for c in passing if c[0] < 0.9 * default_cost]
        if default_ok:
            verdict = (f"**{knob}**: keep **{DEFAULT_VALUE[knob]}** — it passes ({default_cost:.0f} s per orbit)"
                       + (f"; cheaper settings that also pass over this span: {', '.join(cheaper)} — candidates "
                          "for a longer continuation before the default changes" if cheaper else
                          "; nothing cheaper passes"))
        elif passing:
            best = passing[0]
            verdict = (f"**{knob}**: the default {DEFAULT_VALUE[knob]} does not pass; the cheapest that does is "
                       f"**{best[1]}** ({best[0]:.0f} s per orbit against {default_cost:.0f})")
        else:
            verdict = (f"**{knob}**: no setting other than the reference passes; keep the default "
                       f"{DEFAULT_VALUE[knob]} unless the outcome that moved matters (table)")
        recommendations.append(verdict + ".")
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        costs = [c[0] for c in candidates]
        if max(costs) > 3 * min(costs):
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall seconds per orbit")
        ax.set_ylabel("|outcome - reference| / scatter (0 drawn at 1e-3)")
        ax.set_title(TITLES[knob].split(" `")[0] + f" (ref. {ref_value})", fontsize=10)
    axes.flat[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"ringpatch atlas: {default['particles']} particles, continuations of {args.span:.0f} s", fontsize=11)
    fig.tight_layout()
    figures = Path(args.figures)
    figures.mkdir(parents=True, exist_ok=True)
    png = figures / "atlas_tradeoffs.png"
    tmp = png.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, png)
    lines += ["### Recommended defaults (the rule of scripts/atlas/atlas_report.py)", ""]
    lines += ["A setting passes when every outcome is within 1 sigma of the reference (scatters and",
              "resolution combined) and its deepest overlap stays below 1% of a radius.", ""]
    lines += [f"- {v}" for v in recommendations]
    lines += ["", f"Figure: `{png}`.", "<!-- atlas:end -->"]
    section = "\n".join(lines) + "\n"

    path = Path(args.tradeoffs)
    text = path.read_text() if path.exists() else ""
    begin, end = text.find("<!-- atlas:begin -->"), text.find("<!-- atlas:end -->")
    if begin >= 0 and end > begin:
        text = text[:begin] + section + text[end + len("<!-- atlas:end -->") + 1:]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    with tempfile.NamedTemporaryFile("w", dir=path.parent, delete=False, suffix=".tmp") as f:
        f.write(text)
    os.replace(f.name, path)
    print(section)
    return 0


if __name__ == "__main__":
    sys.exit(main())
