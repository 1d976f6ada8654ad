#!/usr/bin/env python3
"""scripts/sweep/collect.py SUITE [--runs DIR] [--out TABLE.csv] [--equilibrium-start T] [--plot PNG]

Gathers a suite of params/suites/perrine2011.csv run by scripts/sweep/run_suite.sh into one
table: for every row of the suite (its run folder under --runs, default out/suites, following
the links of rows that are the same simulation), `ringpatch analyze` of the run's snapshots
with its time averages from --equilibrium-start T (orbits; default: the second half of the run;
kept as RUN/analysis.csv and RUN/analysis_averages.csv, redone only when a snapshot is newer or T
differs) as mean and 1 sigma columns beside the row's parameters (index, merge_limit_vesc, frag_limit_vesc, strength_pa,
surface_density, orbit_radius_km, population). --plot draws the four population properties
against the suite's swept parameter with the observational bands (ringpatch.plots,
Figs. 4.3-4.7). Rows without a finished run are listed and left out.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "python"))

from ringpatch.plots import SWEPT, plot_suite  # noqa: E402
from ringpatch.snapshot import read_header  # noqa: E402

PARAMETERS = ["index", "merge_limit_vesc", "frag_limit_vesc", "strength_pa", "surface_density",
              "orbit_radius_km", "population"]


def suite_rows(csv_path, suite):
    with open(csv_path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    chosen = [r for r in rows if suite in ("all", r["index"], r["suite"])]
    if not chosen:
        raise SystemExit(f"collect.py: no run '{suite}' in {csv_path}")
    return chosen


def averages_of(run_dir, exe, rays, start):
    """The time averages of `ringpatch analyze` for one run from `start` orbits on (None: the
    second half of the run), kept as RUN/analysis.csv and RUN/analysis_averages.csv and redone
    only when a snapshot is newer or the start differs. Returns (start, {column: (mean, sigma)})."""
    snapshots = sorted(run_dir.glob("snapshot_*.h5"))
    if start is None:
        last = read_header(snapshots[-1])
        start = 0.5 * float(last["Time"]) * float(last["OrbitalFrequency"]) / (2 * math.pi)
    table, averages = run_dir / "analysis.csv", run_dir / "analysis_averages.csv"
    newest = max(p.stat().st_mtime for p in snapshots)
    heading = f"# time averages from orbit {start:.10g} on"
    fresh = (averages.exists() and averages.stat().st_mtime >= newest
             and averages.read_text().startswith(heading))
    if not fresh:
        subprocess.run([str(exe), "analyze", *map(str, snapshots), "--out", str(table),
                        "--rays", str(rays), "--equilibrium-start", f"{start:.10g}"],
                       check=True, stdout=subprocess.DEVNULL)
    with open(averages) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return start, {r["quantity"]: (float(r["mean"]), float(r["sigma"])) for r in rows}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("suite")
    parser.add_argument("--runs", default="out/suites")
    parser.add_argument("--out")
    parser.add_argument("--equilibrium-start", type=float)
    parser.add_argument("--plot")
    parser.add_argument("--rays", type=int, default=100000)
    parser.add_argument("--csv", default=str(ROOT / "params" / "suites" / "perrine2011.csv"))
    args = parser.parse_args()
    exe = Path(os.environ.get("RINGPATCH_EXE", ROOT / "build" / "release" / "bin" / "ringpatch"))
    table, missing = [], []
    for row in suite_rows(args.csv, args.suite):
        run_dir = Path(args.runs) / row["index"]
        if not (run_dir / "done").exists():
            missing.append(row["index"])
            continue
        start, averages = averages_of(run_dir.resolve(), exe, args.rays, args.equilibrium_start)
        entry = {k: row[k] for k in PARAMETERS}
        entry["equilibrium_start"] = start
        for key, (mean, sigma) in averages.items():
            entry[key], entry[key + "_sigma"] = mean, sigma
        table.append(entry)
    if missing:
        print(f"collect.py: not finished, left out: {' '.join(missing)}", file=sys.stderr)
    if not table:
        raise SystemExit("collect.py: no finished run in the suite")
    out = Path(args.out or f"{args.suite}.csv")
    temporary = out.with_name(out.name + ".tmp")
    with open(temporary, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(table[0].keys()))
        writer.writeheader()
        writer.writerows(table)
    os.replace(temporary, out)
    print(f"collect.py: {len(table)} runs of {args.suite} -> {out}")
    if args.plot:
        parameter = SWEPT.get(table[0]["index"].split("-")[1] if "-" in table[0]["index"] else "", "merge_limit_vesc")
        plot_suite(out, args.plot, parameter=parameter, title=args.suite)
        print(f"collect.py: plot -> {args.plot}")


if __name__ == "__main__":
    main()
