"""ringpatch.plots on a real analysis twin: the tables it reads add up (every particle in exactly
one body, bonded and touching), the fit line drawn is analyze's own, and every figure is written."""
import math

import numpy as np
import pytest

import ringpatch
from ringpatch import plots

PARAMS = """\
[scene]
frame = "patch"
orbit_radius = 1.3653e8
[patch]
lx = 60.0
ly = 120.0
[initial]
source = "random"
surface_density = 1500.0
radius = 1.0
density = 500.0
thickness = 10.0
seed = 3
[collisions]
enabled = true
restitution = "borderies"
v_star = 1e-5
[aggregates]
enabled = true
merge_limit = 5.0
frag_limit = 10.0
[run]
dt = 5.0
orbits = 0.03
[output]
snapshot_every = 300.0
"""


@pytest.fixture(scope="module")
def analysed(tmp_path_factory, run_ringpatch):
    work = tmp_path_factory.mktemp("plots")
    (work / "params.toml").write_text(PARAMS)
    run_ringpatch(["run", work / "params.toml", "--output", work / "out"], cwd=work)
    snapshots = sorted((work / "out").glob("snapshot_*.h5"))
    run_ringpatch(["analyze", *snapshots, "--out", work / "t.csv", "--maps", "--rays", "2000",
                   "--equilibrium-start", "0.01"], cwd=work)
    return work


def test_every_particle_is_in_one_body_of_each_table(analysed):
    a = plots.read_analysis(analysed / "t.h5")
    times = a["columns"]["time"]
    assert len(times) >= 3
    for table in ("bodies", "gravitational"):
        for t, n in zip(times, a["columns"]["n_particles"]):
            here = a[table]["Time"] == t
            assert a[table]["Members"][here].sum() == n, table
    last = ringpatch.last_snapshot(analysed / "out")
    bonded = a["bodies"]["Time"] == times[-1]
    assert np.count_nonzero(bonded & (a["bodies"]["Members"] > 1)) == a["columns"]["n_aggregates"][-1]
    assert np.count_nonzero(a["bodies"]["Members"][bonded] == 1) == np.count_nonzero(last.is_free)
    shares = a["tau_histogram"]
    assert shares.shape == (len(times), 60) and np.allclose(shares.sum(axis=1), 1.0)
    assert a["acf"].shape[0] == len(times) and np.allclose(a["acf"][:, a["acf"].shape[1] // 2,
                                                                    a["acf"].shape[2] // 2], 1.0)
    assert a["equilibrium_start"] == 0.01 and a["averages"]["free_percent"][2] >= 1


def test_the_bodies_table_gives_analyzes_fit_and_the_figure_draws_it(analysed, tmp_path):
    from matplotlib.figure import Figure
    a = plots.read_analysis(analysed / "t.h5")
    c = a["columns"]
    k = int(np.nanargmax(c["alpha_bins"]))
    assert c["alpha_bins"][k] >= 3 and np.isfinite(c["alpha"][k])
    # The same fit from the /Bodies table by hand: 0.1 m bins from 0, bins from 1.2 m on.
    radii = a["bodies"]["Radius"][a["bodies"]["Time"] == c["time"][k]]
    bins = np.floor(radii / 0.1 + 1e-12).astype(int)
    kept, counts = np.unique(bins[bins * 0.1 >= 1.2 - 1e-9], return_counts=True)
    slope, intercept = np.polyfit(np.log10((kept + 0.5) * 0.1), np.log10(counts), 1)
    assert slope == pytest.approx(c["alpha"][k], rel=1e-9)
    assert intercept == pytest.approx(c["alpha_intercept"][k], rel=1e-9, abs=1e-12)
    ax = Figure().subplots()
    plots._size_panel(ax, radii, c["alpha"][k], c["alpha_err"][k], c["alpha_intercept"][k], "t")
    (line,) = [line for line in ax.get_lines() if line.get_label().startswith("alpha")]
    x, y = line.get_data()
    assert np.allclose(np.log10(y), intercept + slope * np.log10(x))
    png = plots.plot_distributions(analysed / "t.h5", tmp_path / "d.png", row=k)
    assert png.stat().st_size > 10000


def test_time_series_and_wakes_are_written(analysed, tmp_path):
    assert plots.plot_time_series(analysed / "t.h5", tmp_path / "s.png").stat().st_size > 10000
    assert plots.plot_wakes(analysed / "t.h5", tmp_path / "w.png", lx=60, ly=120).stat().st_size > 10000
    with pytest.raises(ValueError, match="row 99"):
        plots.plot_wakes(analysed / "t.h5", tmp_path / "x.png", row=99)
    assert not (tmp_path / "x.png").exists()


def test_analyze_out_into_a_folder_not_yet_made_makes_it(analysed, run_ringpatch):
    snapshot = sorted((analysed / "out").glob("snapshot_*.h5"))[-1]
    table = analysed / "new" / "deeper" / "t.csv"
    run_ringpatch(["analyze", snapshot, "--out", table, "--rays", "200"], cwd=analysed)
    rows = table.read_text().splitlines()
    assert len(rows) == 2 and rows[0].startswith("time")
    assert table.with_suffix(".h5").is_file()
