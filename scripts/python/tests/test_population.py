"""ringpatch.population against a real run with cohesive aggregates: the census read from
AggregateIDs agrees with the /Aggregates group the C++ code wrote and with the run's summary, and
the merges are in the collision log."""
import re

import numpy as np

import ringpatch

TOML = """[patch]
lx = 18.3
ly = 45.8
[initial]
surface_density = 500.0
density = 500.0
thickness = 10.0
seed = 21
[run]
dt = 5.0
orbits = 0.05
[collisions]
enabled = true
[aggregates]
enabled = true
[output]
collision_log = true
snapshot_every = 515.0
"""


def test_population_matches_the_aggregates_the_run_wrote(tmp_path, run_ringpatch):
    (tmp_path / "p.toml").write_text(TOML)
    done = run_ringpatch(["run", "p.toml", "--output", "out"], cwd=tmp_path)
    bodies, members = map(int, re.search(r"^aggregates: (\d+) holding (\d+) particles", done.stdout,
                                         re.M).groups())
    s = ringpatch.population_series(tmp_path / "out")
    assert s["free_percent"][0] == 100.0 and s["n_aggregates"][0] == 0
    assert s["n_aggregates"][-1] == bodies > 0
    assert np.isclose(s["free_percent"][-1], 100.0 * (200 - members) / 200)
    last = ringpatch.last_snapshot(tmp_path / "out")
    agg = last.aggregates
    assert len(agg["AggregateIDs"]) == bodies
    assert np.sum(agg["NumMembers"]) == members
    assert s["largest_members"][-1] == np.max(agg["NumMembers"])
    # Every body's mass is its members' mass.
    for aid, mass in zip(agg["AggregateIDs"], agg["Mass"]):
        assert np.isclose(mass, np.sum(last.masses[last.aggregate_ids == aid]), rtol=1e-14)
    log = ringpatch.collision_log(tmp_path / "out")
    assert np.sum(log["Outcome"] == 4) >= bodies  # every aggregate began with a merge


def test_population_plot(tmp_path, run_ringpatch):
    (tmp_path / "p.toml").write_text(TOML)
    run_ringpatch(["run", "p.toml", "--output", "out"], cwd=tmp_path)
    ringpatch.plot_population(tmp_path / "out", tmp_path / "pop.png")
    assert (tmp_path / "pop.png").stat().st_size > 1000
