"""ringpatch.stirring against a hand-made snapshot: four free particles and a spinning dumbbell
whose dispersions, internal motion and escape speed are known in closed form."""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ringpatch import Snapshot, stirring
from ringpatch.units import GRAVITATIONAL_CONSTANT

OMEGA = 1.2e-4  # rad/s
M = 2000.0  # kg per particle


def _snapshot(free_x_shift: float = 0.0) -> Snapshot:
    # Free particles with shear-relative velocities u = (+-a, 0, 0) and (0, +-b, 0).
    a, b = 2e-3, 1e-3
    x = np.array([[0.0, 0, 0], [5, 0, 0], [-5, 0, 0], [0, 5, 0],
                  [10.0, 20, 0], [12.0, 20, 0]])  # the last two: the dumbbell, COM (11, 20, 0)
    u = np.array([[a, 0, 0], [-a, 0, 0], [0, b, 0], [0, -b, 0]])
    # Dumbbell: COM at rest relative to the shear, spinning at w about z: members +-d x-hat
    # move at -+ w d y-hat relative to the COM.
    w, d = 1e-3, 1.0
    u = np.vstack([u, [[0, -w * d, 0], [0, w * d, 0]]])
    x[0, 0] += free_x_shift  # a radial wrap: x and v_y shift together, u unchanged
    v = u.copy()
    v[:, 1] -= 1.5 * OMEGA * x[:, 0]
    com = np.array([[11.0, 20, 0]])
    com_v = np.array([[0.0, -1.5 * OMEGA * 11.0, 0]])
    body_mass = 2 * M
    moments = np.full((1, 3), 0.4 * body_mass * 3.0 ** 2)  # a uniform sphere of 3 m
    n = len(x)
    return Snapshot(
        path=Path("hand-made.h5"), coordinates=x, velocities=v, masses=np.full(n, M),
        radii=np.ones(n), ids=np.arange(n, dtype=np.uint64), spins=np.zeros((n, 3)),
        aggregate_ids=np.array([-1, -1, -1, -1, 0, 0], dtype=np.int64),
        canonical_momentum_y=np.zeros(n), accelerations=None,
        aggregates={"AggregateIDs": np.array([0]), "Mass": np.array([body_mass]),
                    "CentreOfMass": com, "Velocity": com_v, "PrincipalMoments": moments,
                    "NumMembers": np.array([2])},
        header={"Time": 2 * math.pi / OMEGA, "OrbitalFrequency": OMEGA, "Step": 0},
        units={}, parameters={}, code={})


def test_stirring_measures_equal_their_closed_forms():
    r = stirring(_snapshot())
    a, b, w = 2e-3, 1e-3, 1e-3
    # Over the six particles (equal weights, mean zero): sigma_x^2 = 2a^2/6, sigma_y^2 = (2b^2 + 2w^2)/6.
    assert r["sigma_x"] == pytest.approx(math.sqrt(2 * a * a / 6), rel=1e-12)
    assert r["sigma_y"] == pytest.approx(math.sqrt((2 * b * b + 2 * w * w) / 6), rel=1e-12)
    # Over bodies (four free of mass M, the dumbbell of 2M at rest): the dumbbell's spin is not heat.
    assert r["bodies_sigma_x"] == pytest.approx(math.sqrt(2 * M * a * a / (6 * M)), rel=1e-12)
    assert r["bodies_sigma_y"] == pytest.approx(math.sqrt(2 * M * b * b / (6 * M)), rel=1e-12)
    # Equal masses: the mass-weighted dispersion is the plain one, and it splits into the
    # bodies' part and the members' motion about their centres.
    for axis in "xyz":
        assert r[f"sigma_mass_{axis}"] == pytest.approx(r[f"sigma_{axis}"], rel=1e-12)
        assert r[f"sigma_mass_{axis}"] ** 2 == pytest.approx(
            r[f"bodies_sigma_{axis}"] ** 2 + r[f"internal_rms_{axis}"] ** 2, rel=1e-12, abs=1e-30)
    # Members about the COM: two of mass M at w d in y, over the whole mass 6M.
    assert r["internal_rms_y"] == pytest.approx(math.sqrt(2 * M * w * w / (6 * M)), rel=1e-12)
    assert r["internal_rms_x"] == pytest.approx(0.0, abs=1e-15)
    assert r["bonded_percent"] == pytest.approx(100 * 2 / 6)
    assert r["orbits"] == pytest.approx(1.0)
    # The largest body: the uniform sphere of 3 m its moments describe, and its escape speed.
    assert r["largest_members"] == 2
    assert r["largest_radius"] == pytest.approx(3.0, rel=1e-12)
    escape = math.sqrt(2 * GRAVITATIONAL_CONSTANT * 2 * M / 3.0)
    assert r["largest_escape_speed"] == pytest.approx(escape, rel=1e-12)
    assert r["sigma_x_over_escape"] == pytest.approx(r["sigma_x"] / escape, rel=1e-12)


def test_stirring_does_not_change_when_a_particle_is_seen_across_the_radial_boundary():
    plain, wrapped = stirring(_snapshot()), stirring(_snapshot(free_x_shift=176.8))
    for key, value in plain.items():
        assert wrapped[key] == pytest.approx(value, rel=1e-9, abs=1e-15), key


def test_a_member_of_an_unlisted_aggregate_is_named():
    s = _snapshot()
    s.aggregate_ids[5] = 7
    with pytest.raises(ValueError, match="particle 5 belongs to aggregate 7, which /Aggregates does not list"):
        stirring(s)


def test_stirring_command_prints_a_row_per_snapshot(tmp_path, run_ringpatch):
    (tmp_path / "p.toml").write_text(
        "[patch]\nlx = 18.3\nly = 45.8\n[initial]\nsurface_density = 500.0\ndensity = 500.0\n"
        "thickness = 10.0\nseed = 21\n[run]\ndt = 5.0\norbits = 0.05\n[collisions]\nenabled = true\n"
        "[aggregates]\nenabled = true\n[output]\nsnapshot_every = 1287.0\n")
    run_ringpatch(["run", "p.toml", "--output", "out"], cwd=tmp_path)
    snapshots = sorted(str(p) for p in (tmp_path / "out").glob("snapshot_*.h5"))
    png = tmp_path / "stirring.png"
    done = subprocess.run([sys.executable, "-m", "ringpatch", "stirring", *snapshots, "--png", str(png)],
                          capture_output=True, text=True, check=True)
    assert png.stat().st_size > 1000
    rows = [line.split() for line in done.stdout.splitlines() if not line.startswith("#")]
    assert len(rows) == len(snapshots) >= 2
    assert float(rows[0][1]) == 0.0  # the random start has no aggregate
    assert rows[-1][6] != "0" and float(rows[-1][8]) > 0  # one has formed, with an escape speed
