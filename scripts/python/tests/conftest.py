"""Shared fixtures: synthetic snapshot files, and the real ringpatch executable.

`write_snapshot` writes a file in the snapshot layout of docs/file_formats.md with h5py, so
the reader and plots are tested without the C++ code. `ringpatch_exe` and
`run_ringpatch` reach the real program for the end-to-end tests; when it is
missing those tests fail (they must not pass silently on a broken build).
"""
from __future__ import annotations

import json
import os
import sys
import subprocess
from pathlib import Path
from typing import Optional, Sequence

import h5py
import numpy as np
import pytest

OMEGA = 1.3e-4  # 1/s, about Saturn's A ring
UNITS = {"UnitLength_in_cm": 100.0, "UnitMass_in_g": 1000.0, "UnitTime_in_s": 1.0,
         "UnitVelocity_in_cm_per_s": 100.0}
AGGREGATE_TABLE = {  # dataset -> row shape
    "AggregateIDs": (), "Mass": (), "CentreOfMass": (3,), "Velocity": (3,), "Orientation": (9,),
    "AngularVelocity": (3,), "PrincipalMoments": (3,), "NumMembers": (),
}


def write_snapshot(path: Path, *, n: int = 12, time: float = 0.0, step: int = 0,
                   omega: float = OMEGA, patch: Sequence[float] = (100.0, 200.0, 0.0),
                   coordinates: Optional[np.ndarray] = None, radii: Optional[np.ndarray] = None,
                   aggregate_ids: Optional[np.ndarray] = None, accelerations: bool = False,
                   seed: int = 0) -> dict:
    """Write a synthetic snapshot; returns what was written, keyed by HDF5 names."""
    rng = np.random.default_rng(seed)
    lx, ly = patch[0], patch[1]
    if coordinates is None:
        coordinates = rng.uniform([-lx / 2, -ly / 2, -5.0], [lx / 2, ly / 2, 5.0], (n, 3))
    n = len(coordinates)
    if aggregate_ids is None:
        aggregate_ids = np.full(n, -1)
    particles = {
        "Coordinates": np.asarray(coordinates, dtype=np.float64),
        "Velocities": rng.normal(0.0, 0.01, (n, 3)),
        "Masses": rng.uniform(500.0, 1500.0, n),
        "Radii": rng.uniform(0.5, 1.5, n) if radii is None else np.asarray(radii, dtype=np.float64),
        # Shuffled, as after migration between MPI ranks.
        "ParticleIDs": rng.permutation(n).astype(np.uint64),
        "Spins": rng.normal(0.0, 1e-3, (n, 3)),
        "AggregateIDs": np.asarray(aggregate_ids, dtype=np.int64),
        "CanonicalMomentumY": rng.normal(0.0, 0.01, n),
    }
    if accelerations:
        particles["Accelerations"] = rng.normal(0.0, 1e-6, (n, 3))
    counts = np.zeros(6, dtype=np.uint64)
    counts[1] = n
    header = {
        "Time": np.float64(time), "NumPart_Total": counts, "NumPart_ThisFile": counts,
        "MassTable": np.zeros(6), "BoxSize": np.float64(max(lx, ly)), "Dimension": np.int32(3),
        # Fixed-length, as the HDF5 C API writes strings by default.
        "Code": np.bytes_(b"ringpatch"), "FormatVersion": np.int32(1),
        "PatchSize": np.asarray(patch, dtype=np.float64), "OrbitalFrequency": np.float64(omega),
        "Step": np.int64(step),
    }
    members = np.unique(particles["AggregateIDs"][particles["AggregateIDs"] >= 0])
    aggregates = {name: rng.normal(size=(len(members),) + shape) for name, shape in AGGREGATE_TABLE.items()}
    aggregates["AggregateIDs"] = members.astype(np.int64)
    aggregates["NumMembers"] = np.array([np.sum(particles["AggregateIDs"] == a) for a in members],
                                        dtype=np.int64)
    parameters = {"patch.lx": float(lx), "patch.ly": float(ly), "initial.source": "random",
                  "gravity.enabled": True, "run.dt": 10.0,
                  "parameter_file": f"[patch]\nlx = {lx}\nly = {ly}\n"}
    with h5py.File(path, "w") as f:
        f.create_group("Header").attrs.update(header)
        f.create_group("Units").attrs.update(UNITS)
        group = f.create_group("PartType1")
        for name, data in particles.items():
            group.create_dataset(name, data=data)
        group = f.create_group("Aggregates")
        for name, data in aggregates.items():
            group.create_dataset(name, data=data)
        f.create_group("RunParameters").attrs.update(parameters)
        f.create_group("Code").attrs.update({"version": "0.0.0-test", "ranks": np.int32(1)})
    return {"particles": particles, "header": header, "aggregates": aggregates,
            "parameters": parameters}


@pytest.fixture
def make_snapshot():
    """`write_snapshot` itself, for tests that need particular contents."""
    return write_snapshot


@pytest.fixture
def snapshot_file(tmp_path):
    """A default synthetic snapshot: (path, what was written)."""
    path = tmp_path / "snapshot_00000.h5"
    return path, write_snapshot(path)


def repository_root() -> Optional[Path]:
    """The nearest folder above this file whose CMakeLists.txt declares the project."""
    for folder in Path(__file__).resolve().parents:
        cmake = folder / "CMakeLists.txt"
        # Subfolders (tests/, src/) may have their own CMakeLists.txt without project().
        if cmake.is_file() and "project(" in cmake.read_text(errors="replace"):
            return folder
    return None


@pytest.fixture(scope="session")
def ringpatch_exe() -> Path:
    if os.environ.get("RINGPATCH_EXE"):
        exe, origin = Path(os.environ["RINGPATCH_EXE"]), "from RINGPATCH_EXE"
    else:
        root = repository_root()
        if root is None:
            pytest.fail(f"no repository root (a CMakeLists.txt with project()) above {__file__}; "
                        "set RINGPATCH_EXE to the ringpatch executable", pytrace=False)
        exe, origin = root / "build" / "release" / "bin" / "ringpatch", "default location"
    if not (exe.is_file() and os.access(exe, os.X_OK)):
        pytest.fail(f"ringpatch executable not found at {exe} ({origin}); build it "
                    "(cmake --preset release && cmake --build --preset release) "
                    "or set RINGPATCH_EXE", pytrace=False)
    return exe


@pytest.fixture(scope="session")
def run_ringpatch(ringpatch_exe):
    """Call `ringpatch ARGS...` in `cwd`; fails the test, showing the output, unless it exits 0."""
    def run(args: Sequence[str], cwd: Path, timeout: float = 600.0) -> subprocess.CompletedProcess:
        env = dict(os.environ)
        # Only matter when the tests run as root (containers): Open MPI refuses root otherwise.
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        command = [str(ringpatch_exe), *map(str, args)]
        done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                              timeout=timeout)
        if done.returncode != 0:
            pytest.fail(f"{' '.join(command)} exited {done.returncode}\n"
                        f"--- stdout ---\n{done.stdout[-4000:]}\n--- stderr ---\n{done.stderr[-4000:]}",
                        pytrace=False)
        return done
    return run


@pytest.fixture(scope="session")
def tiny_suite(ringpatch_exe, tmp_path_factory) -> Path:
    """A-Str-mono (9 runs, one of them a link) by scripts/sweep/run_suite.sh at --scale small,
    a few steps each without gravity: the runs folder."""
    root = repository_root()
    runs = tmp_path_factory.mktemp("suite") / "runs"
    env = dict(os.environ, RINGPATCH_EXE=str(ringpatch_exe))
    subprocess.run(["bash", str(root / "scripts/sweep/run_suite.sh"), "A-Str-mono", "--out", str(runs),
                    "--jobs", "2", "--", "--set", "run.orbits=0.004", "--set", "gravity.enabled=false",
                    "--set", "output.snapshot_every=50.0"], check=True, env=env, capture_output=True)
    return runs


NOTEBOOK_KERNEL = "ringpatch-tests-python"


@pytest.fixture
def notebook_kernel(tmp_path, monkeypatch) -> str:
    """A kernelspec for sys.executable (so that a user-level "python3" kernel pointing at another
    Python cannot be picked up), and the environment the kernel inherits; its name."""
    spec = tmp_path / "jupyter" / "kernels" / NOTEBOOK_KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "ringpatch tests", "language": "python"}))
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))
    monkeypatch.setenv("JUPYTER_RUNTIME_DIR", str(tmp_path / "runtime"))
    monkeypatch.setenv("IPYTHONDIR", str(tmp_path / "ipython"))
    # The kernel imports the same ringpatch as these tests, installed or not.
    import ringpatch
    monkeypatch.setenv("PYTHONPATH", str(Path(ringpatch.__file__).resolve().parents[1]))
    monkeypatch.delenv("MPLBACKEND", raising=False)
    return NOTEBOOK_KERNEL


def outputs(cell, kind):
    """The outputs of one kind ("stream", "display_data", ...) of an executed notebook cell."""
    return [o for o in cell.get("outputs", []) if o.get("output_type") == kind]
