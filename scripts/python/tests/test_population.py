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


def test_a_state_with_aggregates_read_without_the_module_starts_with_every_particle_free(
        tmp_path, run_ringpatch):
    (tmp_path / "p.toml").write_text(TOML)
    run_ringpatch(["run", "p.toml", "--output", "out"], cwd=tmp_path)
    state = ringpatch.last_snapshot(tmp_path / "out")
    bonded = int(np.sum(state.aggregate_ids >= 0))
    assert bonded > 0
    done = run_ringpatch(["run", "p.toml", "--output", "free", "--set", "initial.source=file",
                          "--set", f"initial.file={state.path}", "--set", "aggregates.enabled=false",
                          "--set", f"run.t_end={state.time + 50.0}"], cwd=tmp_path)
    assert f"aggregates.enabled = false: its {bonded} bonded particles start free" in done.stdout
    for _, path in ringpatch.snapshot_paths(tmp_path / "free"):
        s = ringpatch.load(path)
        assert np.all(s.aggregate_ids == -1), path
        assert len(s.aggregates.get("AggregateIDs", [])) == 0, path
    # The same from a checkpoint: a restart without the module frees the members too.
    done = run_ringpatch(["run", "p.toml", "--output", "out", "--restart", "auto", "--set",
                          "aggregates.enabled=false", "--set", f"run.t_end={state.time + 50.0}"],
                         cwd=tmp_path)
    assert "bonded particles start free" in done.stdout
    last = ringpatch.last_snapshot(tmp_path / "out")
    assert last.time > state.time and np.all(last.aggregate_ids == -1)
