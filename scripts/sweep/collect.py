#!/usr/bin/env python3
"""scripts/sweep/collect.py SUITE [--runs DIR] [--out TABLE.csv] [--equilibrium-start T] [--plot PNG]

Gathers a suite of params/suites/perrine2011.csv run by scripts/sweep/run_suite.sh into one
table: for every row of the suite (its run folder under --runs, default out/suites, following
the links of rows that are the same simulation), `ringpatch analyze` of the run's snapshots
(kept as RUN/analysis.csv and redone only when a snapshot is newer), then the time averages from
--equilibrium-start T (orbits; default: the second half of the run) as mean and 1 sigma columns
beside the row's parameters (index, merge_limit_vesc, frag_limit_vesc, strength_pa,
surface_density, orbit_radius_km, population). --plot draws the four population properties
against the suite's swept parameter with the observational bands (ringpatch.plots,
Figs. 4.3-4.7). Rows without a finished run are listed and left out.
"""
import argparse
import csv
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "python"))

from ringpatch.plots import SWEPT, plot_suite  # noqa: E402

PARAMETERS = ["index", "merge_limit_vesc", "frag_limit_vesc", "strength_pa", "surface_density",
              "orbit_radius_km", "population"]


def suite_rows(csv_path, suite):
    with open(csv_path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    chosen = [r for r in rows if suite in ("all", r["index"], r["suite"])]
    if not chosen:
        raise SystemExit(f"collect.py: no run '{suite}' in {csv_path}")
    return chosen


def analysis_of(run_dir, exe, rays):
    snapshots = sorted(run_dir.glob("snapshot_*.h5"))
    table = run_dir / "analysis.csv"
    newest = max(p.stat().st_mtime for p in snapshots)
    if not table.exists() or table.stat().st_mtime < newest:
        subprocess.run([str(exe), "analyze", *map(str, snapshots), "--out", str(table),
                        "--rays", str(rays)], check=True, stdout=subprocess.DEVNULL)
    with open(table) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def averages(rows, start):
    import math
    out = {}
    chosen = [r for r in rows if r["orbits"] >= start]
    for key in rows[0]:
        values = [r[key] for r in chosen if math.isfinite(r[key])]
        if not values:
            out[key], out[key + "_sigma"] = math.nan, math.nan
            continue
        mean = sum(values) / len(values)
        var = sum((v - mean) ** 2 for v in values) / (len(values) - 1) if len(values) > 1 else 0.0
        if key == "alpha":  # the fit errors join the scatter (Perrine (2011) Fig. 3.3)
            errors = [r["alpha_err"] for r in chosen if math.isfinite(r["alpha_err"])]
            var += sum(e * e for e in errors) / max(len(errors), 1)
        out[key], out[key + "_sigma"] = mean, math.sqrt(var)
    return out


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
        rows = analysis_of(run_dir.resolve(), exe, args.rays)
        start = args.equilibrium_start
        if start is None:
            start = 0.5 * rows[-1]["orbits"]
        entry = {k: row[k] for k in PARAMETERS}
        entry["equilibrium_start"] = start
        entry.update(averages(rows, start))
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
