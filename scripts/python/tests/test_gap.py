"""params/keeler_gap.toml end to end, shrunk (fewer particles, one orbit): the run with the
perturber and the random wrap, `ringpatch analyze --gap`, and ringpatch.plots.plot_gap. The gap
the scene starts with (half-width 20 km) is found where it is, the random wrap re-entered
particles, and the figure is written."""
import csv

import pytest

from conftest import repository_root
from ringpatch import plots


def test_keeler_gap_scene_runs_is_analysed_and_plotted(run_ringpatch, tmp_path):
    scene = repository_root() / "params" / "keeler_gap.toml"
    done = run_ringpatch(["run", scene, "--output", tmp_path / "run", "--set", "run.orbits=1",
                          "--set", "initial.surface_density=0.02",
                          "--set", "output.snapshot_every=25733.0"], cwd=tmp_path)
    assert "random wrap (Perrine (2011) §5.1.1): re-entering particles get sigma = (0.001, 0.0005, 0.0005)" in done.stdout
    re_entries = int(done.stdout.split("random wrap: ")[1].split()[0])
    assert re_entries > 1000
    snapshots = sorted((tmp_path / "run").glob("snapshot_*.h5"))
    run_ringpatch(["analyze", *snapshots, "--gap", "--bodies", "none", "--rays", "500",
                   "--out", tmp_path / "gap.csv"], cwd=tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "gap.csv")))
    first = rows[0]
    bin_width = 120e3 / 240
    assert float(first["gap_edge_inner"]) == pytest.approx(-20e3, abs=bin_width)
    assert float(first["gap_edge_outer"]) == pytest.approx(20e3, abs=bin_width)
    assert float(first["edge_wavelength_theory"]) == pytest.approx(
        3 * 3.141592653589793 * float(first["gap_half_width"]))
    png = plots.plot_gap(snapshots[-1], tmp_path / "gap.h5", tmp_path / "gap.png")
    assert png.stat().st_size > 20000


def test_random_wrap_takes_its_dispersion_from_an_equilibrated_snapshot(run_ringpatch, tmp_path):
    """patch.wrap_dispersion_from: the dispersion re-entering particles get is the one measured in
    the given snapshot, relative to the shear (Perrine (2011) §5.1.1 took it from a separate
    unperturbed run)."""
    import numpy as np
    import ringpatch
    (tmp_path / "ring.toml").write_text(
        '[scene]\nframe = "patch"\n[patch]\nlx = 60.0\nly = 120.0\n[initial]\nsource = "random"\n'
        'surface_density = 300.0\nthickness = 20.0\nseed = 9\n[run]\ndt = 5.0\norbits = 0.0\n')
    run_ringpatch(["run", tmp_path / "ring.toml", "--output", tmp_path / "ring"], cwd=tmp_path)
    snap = ringpatch.load(tmp_path / "ring" / "snapshot_00000.h5")
    u = snap.velocities.copy()
    u[:, 1] += 1.5 * snap.omega * snap.coordinates[:, 0]
    sigma = u.std(axis=0)  # population standard deviation, as analyze's dispersion
    scene = repository_root() / "params" / "keeler_gap.toml"
    done = run_ringpatch(["run", scene, "--output", tmp_path / "run", "--set", "run.orbits=0.2",
                          "--set", "initial.surface_density=0.005",
                          "--set", f"patch.wrap_dispersion_from={tmp_path / 'ring' / 'snapshot_00000.h5'}"],
                         cwd=tmp_path)
    line = [l for l in done.stdout.splitlines() if "re-entering particles get sigma" in l][0]
    printed = [float(v) for v in line.split("sigma = (")[1].split(")")[0].split(",")]
    assert printed == pytest.approx(list(sigma), rel=1e-5)
    assert "measured in" in line
