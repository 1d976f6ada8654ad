#!/usr/bin/env python3
"""scripts/bench/compare_rebound.py — ringpatch's tree gravity against REBOUND's on the same
positions: the fiducial A-ring patch (about 75,000 particles, 1 ring of sheared ghost boxes, t = 0),
single core each. For every opening angle it measures the rms relative force error against a direct
sum (2000 sampled particles, numpy, the same 9 boxes) and the time per force evaluation, then
prints ringpatch's speed-up over the fastest REBOUND setting of equal or better error.

Run through scripts/bench/compare_rebound.sh, which makes the benchmark's own virtual environment
(rebound, numpy, h5py) and builds ringpatch.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import rebound

G = 6.67430e-11
# REBOUND's boxes are cubes: 2 x 5 root boxes of 177.25 m give the 4 x 10 lambda_crit patch.
ROOT_BOX, NX, NY = 177.25, 2, 5
LX, LY = NX * ROOT_BOX, NY * ROOT_BOX
SAMPLES = 2000


def ringpatch_run(exe, work, theta, extra):
    params = work / "bench.toml"
    params.write_text(f"[patch]\nlx = {LX}\nly = {LY}\nreplicas = 1\n[initial]\nseed = 3\n"
                      f"[gravity]\nenabled = true\ntheta = {theta}\n[run]\ndt = 5.0\n"
                      f"[output]\nlog_every = 1000\n")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    out = subprocess.run([exe, "run", str(params), "--output", str(work / f"out_{theta}"), *extra],
                         capture_output=True, text=True, env=env, check=True)
    return out.stdout


def ringpatch_positions_and_field(exe, work, theta):
    ringpatch_run(exe, work, theta, ["--set", "run.orbits=0", "--set", "output.accelerations=true"])
    with h5py.File(work / f"out_{theta}" / "snapshot_00000.h5") as f:
        p = f["PartType1"]
        order = np.argsort(p["ParticleIDs"][:])
        return (p["Coordinates"][:][order], p["Masses"][:][order], p["Radii"][:][order],
                p["Accelerations"][:][order], float(f["Header"].attrs["OrbitalFrequency"]))


def ringpatch_seconds_per_force(exe, work, theta, n):
    # Ten steps; the free Hill step costs ~1% of a gravity step (bench_leapfrog), the rest is forces.
    log = ringpatch_run(exe, work, theta, ["--set", "run.t_end=50.0"])
    rate = float(re.search(r"([0-9.e+]+) particle-steps/s", log).group(1))
    return n / rate


def direct(pos, m, targets):
    """Direct sum over the particles and their 8 ghost images (no shear at t = 0)."""
    out = np.zeros((len(targets), 3))
    for i in (-1, 0, 1):
        for j in (-1, 0, 1):
            src = pos + np.array([i * LX, j * LY, 0.0])
            for k0 in range(0, len(targets), 100):
                t = pos[targets[k0:k0 + 100]]
                d = src[None, :, :] - t[:, None, :]
                r2 = np.einsum("ijk,ijk->ij", d, d)
                inv3 = np.zeros_like(r2)
                np.power(r2, -1.5, out=inv3, where=r2 > 0)
                out[k0:k0 + 100] += G * np.einsum("ij,ijk->ik", m[None, :] * inv3, d)
    return out


def rms_error(a, ref):
    rel = np.linalg.norm(a - ref, axis=1) / np.linalg.norm(ref, axis=1)
    return float(np.sqrt((rel ** 2).mean()))


def rebound_field(pos, m, r, omega, theta, repeats=3):
    sim = rebound.Simulation()
    sim.G = G
    sim.integrator = "sei"
    sim.OMEGA = omega
    # REBOUND 5's box and ghost boxes (what configure_box / configure_ghostboxes set in older ones).
    sim.root_size, sim.N_root_x, sim.N_root_y, sim.N_root_z = ROOT_BOX, NX, NY, 1
    sim.N_ghost_x, sim.N_ghost_y, sim.N_ghost_z = 1, 1, 0
    sim.boundary = "shear"
    sim.gravity = "tree"
    sim.opening_angle2 = theta * theta
    sim.dt = 1e-9  # a step only to have REBOUND compute its tree forces at (nearly) these positions
    for (x, y, z), mi, ri in zip(pos, m, r):
        sim.add(m=mi, r=ri, x=x, y=y, z=z, vy=-1.5 * omega * x)
    sim.steps(1)  # builds the tree
    start = time.perf_counter()
    for _ in range(repeats):
        sim.steps(1)
    seconds = (time.perf_counter() - start) / repeats
    acc = np.array([[p.ax, p.ay, p.az] for p in sim.particles])
    return acc, seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=str(Path(__file__).resolve().parents[2] / "build/release/bin/ringpatch"))
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="ringpatch-rebound-"))
    pos, m, r, a_rp, omega = ringpatch_positions_and_field(args.exe, work, 0.5)
    n = len(m)
    targets = np.linspace(0, n - 1, SAMPLES).astype(int)
    print(f"A-ring patch {LX} m x {LY} m, N = {n}, 1 ring of ghost boxes, t = 0, single core; "
          f"REBOUND {rebound.__version__}")
    print("computing the direct-sum reference on", SAMPLES, "particles ...", flush=True)
    ref = direct(pos, m, targets)

    print("\n| code | theta | rms rel. force error | s per force evaluation |\n|---|---|---|---|")
    ours = []
    for theta in (0.3, 0.5, 0.7, 1.0):
        _, _, _, a, _ = ringpatch_positions_and_field(args.exe, work, theta)
        err, sec = rms_error(a[targets], ref), ringpatch_seconds_per_force(args.exe, work, theta, n)
        ours.append((theta, err, sec))
        print(f"| ringpatch | {theta} | {err:.2e} | {sec:.3f} |", flush=True)
    theirs = []
    for theta in (0.7, 0.5, 0.35, 0.25, 0.18, 0.12, 0.08):
        a, sec = rebound_field(pos, m, r, omega, theta)
        err = rms_error(a[targets], ref)
        theirs.append((theta, err, sec))
        print(f"| REBOUND | {theta} | {err:.2e} | {sec:.3f} |", flush=True)

    print("\n| ringpatch theta | its error | fastest REBOUND at equal or better error | speed-up |\n|---|---|---|---|")
    for theta, err, sec in ours:
        good = [t for t in theirs if t[1] <= err]
        if not good:
            best = min(theirs, key=lambda t: t[1])
            print(f"| {theta} | {err:.2e} | none reached it (best {best[1]:.2e} at theta {best[0]}, "
                  f"{best[2]:.2f} s) | > {best[2] / sec:.0f}x |")
        else:
            best = min(good, key=lambda t: t[2])
            print(f"| {theta} | {err:.2e} | theta {best[0]}: {best[1]:.2e} in {best[2]:.2f} s | {best[2] / sec:.1f}x |")


if __name__ == "__main__":
    sys.exit(main())
