"""End to end with the real executable: an initial-condition file comes back unchanged.

`ringpatch run` with `run.orbits = 0` only writes the initial state, so
snapshot_00000.h5 must hold the initial conditions bit for bit, in the layout
the reader expects (docs/file_formats.md).
"""
import os
import subprocess

import h5py
import numpy as np
import pytest

import ringpatch
from ringpatch.snapshot import PARTICLE_DATASETS

N, LX, LY, RADIUS, MASS = 50, 100.0, 200.0, 1.0, 1000.0
CELL = 20.0  # 5 x 10 cells of 20 m: one particle each
IC_DATASETS = {"Coordinates": "coordinates", "Velocities": "velocities", "Masses": "masses",
               "Radii": "radii"}
PARAMS = """\
[scene]
frame = "patch"
[patch]
lx = 100.0
ly = 200.0
[initial]
source = "file"
file = "{ic}"
[run]
dt = 10.0
orbits = 0
"""


def initial_conditions(seed: int = 11) -> dict:
    """N discs of radius 1 m, one jittered in each 20 m cell so that none overlap."""
    rng = np.random.default_rng(seed)
    ix, iy = np.meshgrid(np.arange(LX / CELL), np.arange(LY / CELL), indexing="ij")
    centres = np.column_stack([(ix.ravel() + 0.5) * CELL - LX / 2, (iy.ravel() + 0.5) * CELL - LY / 2])
    # |jitter| < CELL/2 - 1.5 R leaves at least 3 R between discs of neighbouring cells.
    jitter = rng.uniform(-(CELL / 2 - 1.5 * RADIUS), CELL / 2 - 1.5 * RADIUS, (N, 2))
    return {
        "Coordinates": np.column_stack([centres + jitter, rng.uniform(-2.0, 2.0, N)]),
        "Velocities": rng.normal(0.0, 0.02, (N, 3)),
        "Masses": np.full(N, MASS),
        "Radii": np.full(N, RADIUS),
    }


class InitialRun(tuple):
    """(initial conditions written, run directory); short repr for failure reports."""
    def __repr__(self):
        return f"InitialRun(out={str(self[1])!r})"


@pytest.fixture(scope="module")
def initial_run(tmp_path_factory, run_ringpatch):
    """One `ringpatch run` with orbits = 0 on a file written here."""
    work = tmp_path_factory.mktemp("roundtrip")
    ic = initial_conditions()
    with h5py.File(work / "ic.h5", "w") as f:
        for name, data in ic.items():
            f.create_dataset(f"PartType1/{name}", data=data)
    (work / "params.toml").write_text(PARAMS.format(ic=work / "ic.h5"))
    run_ringpatch(["run", work / "params.toml", "--output", work / "out"], cwd=work)
    return InitialRun((ic, work / "out"))


def test_orbits_zero_writes_only_the_initial_snapshot(initial_run):
    _, out = initial_run
    assert [index for index, _ in ringpatch.snapshot_paths(out)] == [0]


def test_initial_snapshot_holds_the_initial_conditions_bitwise(initial_run):
    ic, out = initial_run
    snap = ringpatch.load(out / "snapshot_00000.h5").by_id()
    # Particle ids are the row indices of the initial-condition file.
    np.testing.assert_array_equal(snap.ids, np.arange(N, dtype=np.uint64))
    for name, field in IC_DATASETS.items():
        got = getattr(snap, field)
        assert got.dtype == np.float64 and got.shape == ic[name].shape, name
        differ = np.flatnonzero((got != ic[name]).reshape(N, -1).any(axis=1))
        assert differ.size == 0, f"{name} differs in rows {differ[:10].tolist()}"


def test_initial_snapshot_is_free_particles_at_time_zero(initial_run):
    _, out = initial_run
    snap = ringpatch.load(out / "snapshot_00000.h5")
    np.testing.assert_array_equal(snap.aggregate_ids, np.full(N, -1))
    assert snap.time == 0.0
    assert snap.step == 0
    assert snap.aggregates["AggregateIDs"].shape == (0,)


def test_snapshot_metadata_follows_the_contract(initial_run):
    _, out = initial_run
    snap = ringpatch.load(out / "snapshot_00000.h5")
    header = snap.header
    assert header["Code"] == "ringpatch"
    assert header["Dimension"] == 3
    assert isinstance(header["FormatVersion"], int)
    np.testing.assert_array_equal(header["MassTable"], np.zeros(6))
    expected_counts = np.array([0, N, 0, 0, 0, 0])
    np.testing.assert_array_equal(header["NumPart_Total"], expected_counts)
    np.testing.assert_array_equal(header["NumPart_ThisFile"], expected_counts)
    np.testing.assert_array_equal(snap.patch_size, [LX, LY, 0.0])
    assert np.isscalar(header["BoxSize"]) and header["BoxSize"] > 0
    assert snap.omega > 0
    assert snap.units == {"UnitLength_in_cm": 100.0, "UnitMass_in_g": 1000.0,
                          "UnitTime_in_s": 1.0, "UnitVelocity_in_cm_per_s": 100.0}
    # The contract's columns, plus MomentumY (the COMs' P_y, for exact restarts).
    assert set(snap.aggregates) == {"AggregateIDs", "Mass", "CentreOfMass", "Velocity",
                                    "Orientation", "AngularVelocity", "PrincipalMoments",
                                    "NumMembers", "MomentumY"}
    assert snap.code, "/Code has no attributes"


def test_resolved_parameters_are_stored(initial_run):
    _, out = initial_run
    parameters = ringpatch.load(out / "snapshot_00000.h5").parameters
    assert parameters["patch.lx"] == LX
    assert parameters["patch.ly"] == LY
    assert parameters["initial.source"] == "file"
    assert parameters["run.dt"] == 10.0
    assert "ly = 200.0" in parameters["parameter_file"]


def test_particle_datasets_have_the_contract_types(initial_run):
    _, out = initial_run
    with h5py.File(out / "snapshot_00000.h5", "r") as f:
        kinds = {name: f["PartType1"][name].dtype for name in PARTICLE_DATASETS}
    assert kinds.pop("ParticleIDs") == np.uint64
    assert kinds.pop("AggregateIDs") == np.int64
    assert all(dtype == np.float64 for dtype in kinds.values()), kinds


def test_spins_from_the_file_survive_a_run_and_bonds_without_the_module_go_free(tmp_path, ringpatch_exe):
    """Spins of an IC file are carried unchanged through steps, wraps and migration between 2
    ranks; its AggregateIDs, with aggregates.enabled = false, start free (nothing holds the bonds,
    and the snapshots do not name bodies that are not there). With the module on they become
    rigid bodies: tests/regression/aggregates_cli.sh and test_population.py."""
    ic = initial_conditions(seed=5)
    rng = np.random.default_rng(6)
    aggregate_ids = np.where(np.arange(N) < 20, np.arange(N) // 4, -1).astype(np.int64)
    spins = rng.normal(0.0, 1e-3, (N, 3))
    with h5py.File(tmp_path / "ic.h5", "w") as f:
        for name, data in ic.items():
            f.create_dataset(f"PartType1/{name}", data=data)
        f.create_dataset("PartType1/AggregateIDs", data=aggregate_ids)
        f.create_dataset("PartType1/Spins", data=spins)
    params = PARAMS.format(ic=tmp_path / "ic.h5").replace("orbits = 0", "orbits = 0.5")
    (tmp_path / "params.toml").write_text(params)
    env = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
    done = subprocess.run(["mpirun", "-np", "2", "--oversubscribe", str(ringpatch_exe), "run",
                           str(tmp_path / "params.toml"), "--output", str(tmp_path / "out")],
                          capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    last = ringpatch.last_snapshot(tmp_path / "out").by_id()
    assert last.orbits == pytest.approx(0.5, abs=1e-3)
    assert "aggregates.enabled = false: its 20 bonded particles start free" in done.stdout
    np.testing.assert_array_equal(last.aggregate_ids, np.full(N, -1))
    np.testing.assert_array_equal(last.spins, spins)
    # The particles did move (the check above is not comparing the initial state with itself).
    assert np.abs(last.coordinates[:, 1] - ic["Coordinates"][:, 1]).max() > 1.0


def test_snapshot_accelerations_match_a_direct_sum_done_here(tmp_path, run_ringpatch):
    """`output.accelerations` lets anyone check the forces from outside: at t = 0 (no shear
    offset) the sum over the particles and their 8 replica images, done here in numpy, agrees
    with /PartType1/Accelerations to the tree's accuracy (the promised rms 2e-3 at theta = 0.5)."""
    (tmp_path / "params.toml").write_text(
        "[patch]\nlx = 40.0\nly = 100.0\nreplicas = 1\n[gravity]\nenabled = true\ntheta = 0.5\n"
        "[run]\norbits = 0\n[output]\naccelerations = true\n")
    run_ringpatch(["run", tmp_path / "params.toml", "--output", tmp_path / "out"], cwd=tmp_path)
    snap = ringpatch.load(tmp_path / "out" / "snapshot_00000.h5").by_id()
    assert snap.accelerations is not None
    g = 6.67430e-11
    lx, ly = snap.patch_size[0], snap.patch_size[1]
    pos, m = snap.coordinates, snap.masses
    direct = np.zeros_like(pos)
    for i in (-1, 0, 1):
        for j in (-1, 0, 1):
            d = pos[None, :, :] + np.array([i * lx, j * ly, 0.0]) - pos[:, None, :]
            r2 = (d ** 2).sum(-1)
            inv3 = np.zeros_like(r2)
            np.power(r2, -1.5, out=inv3, where=r2 > 0)
            direct += g * (m[None, :, None] * d * inv3[:, :, None]).sum(1)
    relative = np.linalg.norm(snap.accelerations - direct, axis=1) / np.linalg.norm(direct, axis=1)
    assert len(m) > 900
    assert np.sqrt((relative ** 2).mean()) < 2e-3


def write_bonded_pair(directory, aggregates: dict) -> None:
    """ic.h5 and params.toml in `directory`: two touching spheres at rest bonded as aggregate 0,
    with `aggregates` (name -> data) in /Aggregates beside its AggregateIDs."""
    with h5py.File(directory / "ic.h5", "w") as f:
        f.create_dataset("PartType1/Coordinates", data=[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
        f.create_dataset("PartType1/Velocities", data=np.zeros((2, 3)))
        f.create_dataset("PartType1/Masses", data=[MASS, MASS])
        f.create_dataset("PartType1/Radii", data=[RADIUS, RADIUS])
        f.create_dataset("PartType1/AggregateIDs", data=np.array([0, 0], dtype=np.int64))
        f.create_dataset("Aggregates/AggregateIDs", data=np.array([0], dtype=np.int64))
        for name, data in aggregates.items():
            f.create_dataset(f"Aggregates/{name}", data=data)
    (directory / "params.toml").write_text(PARAMS.format(ic=directory / "ic.h5") + (
        "[collisions]\nenabled = true\n[aggregates]\nenabled = true\n"))


def test_an_initial_file_gives_a_body_its_spin_from_the_aggregates_rows(tmp_path, run_ringpatch):
    """Particles sharing an AggregateIDs value start as one rigid body; a row of /Aggregates with
    only AggregateIDs, Orientation and AngularVelocity (the inertial spin in those body axes) gives
    its spin, whatever the members' velocities say. Rotation by 90 degrees about x maps the body's
    y axis to the patch's z: a spin (0, w, 0) in the row's axes is w about the patch's z."""
    w = 0.01
    quarter_turn_x = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    write_bonded_pair(tmp_path, {"Orientation": quarter_turn_x.reshape(1, 9),
                                 "AngularVelocity": [[0.0, w, 0.0]]})
    run_ringpatch(["run", tmp_path / "params.toml", "--output", tmp_path / "out"], cwd=tmp_path)
    with h5py.File(tmp_path / "out" / "snapshot_00000.h5", "r") as f:
        orientation = f["Aggregates/Orientation"][0].reshape(3, 3)
        spin_body = f["Aggregates/AngularVelocity"][0]
        velocities = f["PartType1/Velocities"][:]
        ids = f["PartType1/ParticleIDs"][:]
        omega = f["Header"].attrs["OrbitalFrequency"]
    np.testing.assert_allclose(orientation @ spin_body, [0.0, 0.0, w], rtol=0, atol=1e-15)
    # The members move rigidly with it: seen from the rotating patch, at (w - Omega) z x arm.
    np.testing.assert_allclose(velocities[ids == 1][0], [0.0, w - omega, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(velocities[ids == 0][0], [0.0, omega - w, 0.0], rtol=0, atol=1e-15)


def test_a_file_with_members_must_hold_every_aggregate_dataset(tmp_path, ringpatch_exe):
    """/Aggregates with Members (an exact read-back) and a dataset missing: exit 66 naming the
    dataset by its full path."""
    write_bonded_pair(tmp_path, {"NumMembers": np.array([2], dtype=np.int64),
                                 "Members/ParticleIDs": np.array([0, 1], dtype=np.uint64),
                                 "Members/Offsets": [[-1.0, 0, 0], [1.0, 0, 0]]})
    env = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
    done = subprocess.run([str(ringpatch_exe), "run", str(tmp_path / "params.toml"), "--output",
                           str(tmp_path / "out")], capture_output=True, text=True, env=env,
                          timeout=120)
    assert done.returncode == 66, done.stdout + done.stderr
    assert "/Aggregates/Mass" in done.stdout + done.stderr


def test_a_restart_at_the_end_of_the_run_writes_nothing(tmp_path, run_ringpatch):
    """A finished run restarted with the same (or a shorter) length has nothing to compute: it says
    so, exits 0 and leaves the directory as it was (no repeated snapshot or checkpoint)."""
    ic = initial_conditions(seed=3)
    with h5py.File(tmp_path / "ic.h5", "w") as f:
        for name, data in ic.items():
            f.create_dataset(f"PartType1/{name}", data=data)
    params = PARAMS.format(ic=tmp_path / "ic.h5").replace("orbits = 0", "orbits = 0.01")
    (tmp_path / "params.toml").write_text(params)
    out = tmp_path / "out"
    run_ringpatch(["run", tmp_path / "params.toml", "--output", out], cwd=tmp_path)
    before = sorted(p.name for p in out.iterdir())
    assert "checkpoint_00000.h5" in before
    for length in ("0.01", "0.005"):
        done = run_ringpatch(["run", tmp_path / "params.toml", "--output", out, "--restart", "auto",
                              "--set", f"run.orbits={length}"], cwd=tmp_path)
        assert "nothing to do" in done.stdout
        assert sorted(p.name for p in out.iterdir()) == before
