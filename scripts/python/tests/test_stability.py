"""Stability at the extremes, from the command line: a non-finite value stops the run in
the step it appears, naming the particle, and writes nothing of that state."""
import h5py

PARAMS = """\
[scene]
frame = "patch"
[patch]
lx = 40.0
ly = 80.0
[initial]
source = "random"
surface_density = 300.0
thickness = 20.0
seed = 5
[collisions]
enabled = true
[run]
dt = 5.0
orbits = 0.01
[output]
checkpoint_every = 20.0
"""


def initial_state(run_ringpatch, tmp_path):
    """The scene's initial snapshot written by a real run (tmp_path/p.toml), copied to
    tmp_path/start.h5 for a test to edit and run from."""
    (tmp_path / "p.toml").write_text(PARAMS)
    run_ringpatch(["run", tmp_path / "p.toml", "--output", tmp_path / "good"], cwd=tmp_path)
    start = tmp_path / "start.h5"
    start.write_bytes((tmp_path / "good" / "snapshot_00000.h5").read_bytes())
    return start


def test_an_infinite_velocity_stops_the_run_in_its_step_and_writes_nothing_of_it(
        run_ringpatch, ringpatch_exe, tmp_path):
    import subprocess
    start = initial_state(run_ringpatch, tmp_path)
    with h5py.File(start, "r+") as f:
        ids = f["/PartType1/ParticleIDs"][()]
        row = int((ids == 7).nonzero()[0][0])
        v = f["/PartType1/Velocities"][()]
        v[row] = [1e308, 0.0, 0.0]  # x overflows to inf in the first drift
        f["/PartType1/Velocities"][...] = v
    out = tmp_path / "bad"
    done = subprocess.run([str(ringpatch_exe), "run", str(tmp_path / "p.toml"), "--output", str(out),
                           "--set", "initial.source=file", "--set", f"initial.file={start}"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 70, done.stderr
    assert "step 1 (t = 5.000000 s): particle 7 has a non-finite position, first in this step" in done.stderr
    assert "the last good checkpoint: none yet" in done.stderr
    written = sorted(p.name for p in out.glob("*.h5"))
    assert written == ["snapshot_00000.h5"], written  # the initial state only


def test_a_step_that_crosses_several_diameters_warns_with_the_dt_that_would_not(
        run_ringpatch, tmp_path):
    start = initial_state(run_ringpatch, tmp_path)
    with h5py.File(start, "r+") as f:
        v = f["/PartType1/Velocities"][()]
        v[0, 2] = 1.0  # 1 m/s vertically: 2.5 diameters of 1 m spheres per 5 s step
        f["/PartType1/Velocities"][...] = v
    done = run_ringpatch(["run", tmp_path / "p.toml", "--output", tmp_path / "fast",
                          "--set", "initial.source=file", "--set", f"initial.file={start}"],
                         cwd=tmp_path)
    assert "warning: at run.dt = 5 s the fastest particle (peculiar speed 1 m/s) crosses 2.5 " \
           "diameters" in done.stdout
    assert "run.dt <= 2 s keeps it to one" in done.stdout
    assert "done:" in done.stdout


def test_two_particles_at_one_place_are_refused_before_anything_is_written(
        run_ringpatch, ringpatch_exe, tmp_path):
    """Opposite corners of the patch are one point of the periodic lattice: a file with particles
    there names them and stops before the output folder exists."""
    import subprocess
    start = initial_state(run_ringpatch, tmp_path)
    with h5py.File(start, "r+") as f:
        ids = f["/PartType1/ParticleIDs"][()]
        x = f["/PartType1/Coordinates"][()]
        a, b = int((ids == 3).nonzero()[0][0]), int((ids == 11).nonzero()[0][0])
        x[a] = [20.0, 40.0, 0.5]    # the corner (+lx/2, +ly/2)
        x[b] = [-20.0, -40.0, 0.5]  # and the opposite one: the same point
        f["/PartType1/Coordinates"][...] = x
    out = tmp_path / "bad"
    done = subprocess.run([str(ringpatch_exe), "run", str(tmp_path / "p.toml"), "--output", str(out),
                           "--set", "initial.source=file", "--set", f"initial.file={start}"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert "particles 3 and 11 are at the same place" in done.stderr, done.stderr
    assert not out.exists()
