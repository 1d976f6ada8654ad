"""Command line for shell scripts: `python -m ringpatch face-on|summary|population|stirring|figures ...`.

Owns argument parsing and exit codes only; the work is done by the library.
Exit codes follow the ringpatch executable (docs/command_line.md; sysexits): 0 done,
64 usage, 66 missing or unreadable input, 74 output could not be written.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import List, Optional

import numpy as np

from .plot import plot_face_on
from .plots import plot_distributions, plot_time_series, plot_wakes
from .population import plot_population_rows, population_rows
from .series import snapshot_paths
from .snapshot import GADGET_TYPE, load, orbits, read_header
from .stirring import plot_stirring, stirring
from .tables import read_rows, with_earlier, write_rows

EX_USAGE, EX_NOINPUT, EX_IOERR = 64, 66, 74


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse would exit 2
        self.print_usage(sys.stderr)
        self.exit(EX_USAGE, f"{self.prog}: error: {message}\n")


def _face_on(args: argparse.Namespace) -> int:
    try:
        snapshot = load(args.snapshot)
    except (OSError, ValueError) as error:
        print(f"ringpatch face-on: {error}", file=sys.stderr)
        return EX_NOINPUT
    try:
        plot_face_on(snapshot, args.png, dpi=args.dpi)
    except OSError as error:
        print(f"ringpatch face-on: cannot write {args.png}: {error}", file=sys.stderr)
        return EX_IOERR
    return 0


def _summary(args: argparse.Namespace) -> int:
    # Headers only: a summary of a long run must not read every particle.
    try:
        paths = snapshot_paths(args.run_dir)
        if not paths:
            raise FileNotFoundError(f"no snapshot_NNNNN.h5 files in {args.run_dir}")
        rows = [(index, read_header(path)) for index, path in paths]
    except (OSError, ValueError) as error:
        print(f"ringpatch summary: {error}", file=sys.stderr)
        return EX_NOINPUT
    for index, header in rows:
        n = int(np.atleast_1d(header["NumPart_ThisFile"])[GADGET_TYPE])
        print(f"{index:5d} {orbits(header['Time'], header['OrbitalFrequency']):12.6f} {n:10d}")
    return 0


def _earlier(args: argparse.Namespace) -> List[dict]:
    """The rows of the --earlier table (none without it)."""
    return read_rows(args.earlier) if args.earlier else []


def _write_table(rows: List[dict], args: argparse.Namespace, command: str) -> int:
    if args.csv:
        try:
            write_rows(rows, args.csv)
        except OSError as error:
            print(f"ringpatch {command}: cannot write {args.csv}: {error}", file=sys.stderr)
            return EX_IOERR
    return 0


def _population(args: argparse.Namespace) -> int:
    try:
        rows = population_rows(args.run_dir, _earlier(args))
    except (OSError, ValueError) as error:
        print(f"ringpatch population: {error}", file=sys.stderr)
        return EX_NOINPUT
    print("# orbits free_percent n_aggregates largest_members largest_radius_m")
    for r in rows:
        print(f"{r['orbits']:10.4f} {r['free_percent']:8.2f} {int(r['n_aggregates']):8d} "
              f"{int(r['largest_members']):6d} {r['largest_radius']:8.3f}")
    if _write_table(rows, args, "population"):
        return EX_IOERR
    if args.png:
        try:
            plot_population_rows(rows, args.png, title=args.run_dir)
        except OSError as error:
            print(f"ringpatch population: cannot write {args.png}: {error}", file=sys.stderr)
            return EX_IOERR
    return 0


def _figures(args: argparse.Namespace) -> int:
    """Figs. 3.1-3.3 and the wake figure of one analysed run (its analyze .h5 twin)."""
    written = []
    if not Path(args.analysis).is_file():
        print(f"ringpatch figures: {args.analysis} does not exist", file=sys.stderr)
        return EX_NOINPUT
    try:
        written.append(plot_distributions(args.analysis, f"{args.prefix}_distributions.png",
                                          row=args.row))
        written.append(plot_time_series(args.analysis, f"{args.prefix}_time_series.png"))
        if args.wakes:
            written.append(plot_wakes(args.analysis, f"{args.prefix}_wakes.png", row=args.row,
                                      lx=args.lx, ly=args.ly))
    except (KeyError, ValueError) as error:
        print(f"ringpatch figures: {args.analysis}: {error}", file=sys.stderr)
        return EX_NOINPUT
    except OSError as error:
        print(f"ringpatch figures: {error}", file=sys.stderr)
        return EX_IOERR
    for path in written:
        print(path)
    return 0


def _stirring(args: argparse.Namespace) -> int:
    try:
        earlier = _earlier(args)
    except (OSError, ValueError) as error:
        print(f"ringpatch stirring: {error}", file=sys.stderr)
        return EX_NOINPUT
    rows = []
    for path in args.snapshots:
        try:
            rows.append(stirring(load(path)))
        except (OSError, ValueError, KeyError) as error:
            print(f"ringpatch stirring: {path}: {error}", file=sys.stderr)
            return EX_NOINPUT
    rows = with_earlier(rows, earlier)
    print("# orbits bonded_% sigma_x_mm/s mass_weighted_mm/s bodies_sigma_x_mm/s internal_rms_x_mm/s "
          "largest_members largest_radius_m largest_v_esc_mm/s sigma_x/v_esc")
    for r in rows:
        print(f"{r['orbits']:8.4f} {r['bonded_percent']:7.2f} {1e3 * r['sigma_x']:8.3f} "
              f"{1e3 * r['sigma_mass_x']:8.3f} "
              f"{1e3 * r['bodies_sigma_x']:8.3f} {1e3 * r['internal_rms_x']:8.3f} "
              f"{int(r['largest_members']):7d} {r['largest_radius']:8.2f} "
              f"{1e3 * r['largest_escape_speed']:8.3f} {r['sigma_x_over_escape']:7.3f}")
    if _write_table(rows, args, "stirring"):
        return EX_IOERR
    if args.png:
        try:
            plot_stirring(rows, args.png, title=str(Path(args.snapshots[0]).parent))
        except OSError as error:
            print(f"ringpatch stirring: {args.png}: {error}", file=sys.stderr)
            return EX_IOERR
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    parser = _Parser(prog="python -m ringpatch", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    face_on = commands.add_parser("face-on", help="write a face-on PNG of one snapshot")
    face_on.add_argument("snapshot", help="snapshot_NNNNN.h5")
    face_on.add_argument("png", help="output PNG (written atomically)")
    face_on.add_argument("--dpi", type=int, default=150)
    face_on.set_defaults(run=_face_on)
    summary = commands.add_parser(
        "summary", help="one line per snapshot of a run: index, time in orbits, N")
    summary.add_argument("run_dir")
    summary.set_defaults(run=_summary)
    population = commands.add_parser(
        "population", help="free %%, aggregates and largest aggregate per snapshot of a run")
    population.add_argument("run_dir")
    population.add_argument("--png", help="also plot them against time")
    population.add_argument("--csv", help="also write the rows as a CSV table (atomically)")
    population.add_argument("--earlier", help="a --csv table of the run's earlier snapshots "
                            "(gone from RUN_DIR: a run continued elsewhere from a checkpoint)")
    population.set_defaults(run=_population)
    stir = commands.add_parser(
        "stirring", help="dispersion of particles and of bodies against the largest body's v_esc")
    stir.add_argument("snapshots", nargs="+", help="snapshot_NNNNN.h5 files")
    stir.add_argument("--png", help="also plot them against time")
    stir.add_argument("--csv", help="also write the rows as a CSV table (atomically)")
    stir.add_argument("--earlier", help="a --csv table of earlier snapshots (rows before the "
                      "first of SNAPSHOTS are put in front)")
    stir.set_defaults(run=_stirring)
    figures = commands.add_parser(
        "figures", help="size/density distributions, time series (and wakes) of an analysed run")
    figures.add_argument("analysis", help="the .h5 twin of `ringpatch analyze --out T.csv`")
    figures.add_argument("prefix", help="PNGs go to PREFIX_distributions.png, ...")
    figures.add_argument("--row", type=int, default=-1, help="snapshot row (default the last)")
    figures.add_argument("--wakes", action="store_true", help="also the wake figure (--maps)")
    figures.add_argument("--lx", type=float, help="patch width for the wake axes (m)")
    figures.add_argument("--ly", type=float, help="patch length for the wake axes (m)")
    figures.set_defaults(run=_figures)
    args = parser.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
