"""ringpatch.collision_log against a real run: every collision the C++ code resolved is in the
log once, in time order, with the structure the C++ writer documents."""
import re

import h5py
import numpy as np

import ringpatch

TOML = """[patch]
lx = 60.0
ly = 150.0
[initial]
surface_density = 500.0
density = 500.0
thickness = 20.0
seed = 5
[run]
dt = 100.0
orbits = 0.2
[collisions]
enabled = true
[output]
collision_log = true
snapshot_every = 2000.0
"""


def test_collision_log_holds_every_collision_once(tmp_path, run_ringpatch):
    (tmp_path / "p.toml").write_text(TOML)
    done = run_ringpatch(["run", "p.toml", "--output", "out"], cwd=tmp_path)
    total = int(re.search(r"^collisions: (\d+) in", done.stdout, re.M).group(1))
    log = ringpatch.collision_log(tmp_path / "out")
    assert total > 100
    assert len(log["Time"]) == total
    assert np.all(np.diff(log["Time"]) >= 0)
    assert np.all(log["FirstID"] < log["SecondID"])
    assert set(np.unique(log["Outcome"])) <= set(ringpatch.collisions.OUTCOMES)
    bounces = log["Outcome"] == 0
    assert np.all(log["NormalSpeed"][bounces] > 0)
    assert set(np.unique(log["ImageX"])) <= {-1, 0, 1}
    # The final snapshot carries the census and the running count.
    final = sorted((tmp_path / "out").glob("snapshot_*.h5"))[-1]
    with h5py.File(final, "r") as f:
        assert f["Collisions"].attrs["OverlapCount"] == 0
        assert f["Collisions"].attrs["CollisionsTotal"] == total
    # No collision is logged twice (same pair at the same time).
    keys = set(zip(log["Time"], log["FirstID"], log["SecondID"]))
    assert len(keys) == total
