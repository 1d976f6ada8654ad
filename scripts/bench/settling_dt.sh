#!/usr/bin/env bash
# scripts/bench/settling_dt.sh — the time step's accuracy cost with collisions: a non-gravitating
# A-ring patch (60 m x 210 m, Sigma = 250 kg/m^2, 1504 particles of 1 m, Borderies law) run for
# 16 orbits at 25-400 steps per orbit; prints the settled velocity dispersion (orbits 8-16,
# velocities relative to the shear, in Omega R), the scale height (rms z in R), the largest
# overlap count, collisions per orbit and the collision module's cost.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
bash scripts/build.sh release > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
period=51466.4  # s, the default orbit radius (ringpatch validate prints it)
for spo in 25 50 100 200 400; do
  dt=$(python3 -c "print($period / $spo)")
  build/release/bin/ringpatch run /dev/stdin --output "$work/out_$spo" --set run.dt="$dt" \
    > "$work/log_$spo.txt" << TOML
[patch]
lx = 60.0
ly = 210.0
[initial]
surface_density = 250.0
thickness = 6.0
seed = 1
[run]
orbits = 16.0
[collisions]
enabled = true
[output]
snapshot_every = $(python3 -c "print($period / 10)")
log_every = 1000000
TOML
done
.venv/bin/python - "$work" << 'PY'
import glob, sys
import h5py, numpy as np
work = sys.argv[1]
print("steps/orbit  sigma_x  sigma_y  sigma_z (Omega R)  rms z (R)  max overlaps  collisions/orbit  module ms/step")
for spo in [25, 50, 100, 200, 400]:
    rows = []
    for f in sorted(glob.glob(f"{work}/out_{spo}/snapshot_*.h5")):
        with h5py.File(f) as h:
            om = h["Header"].attrs["OrbitalFrequency"]
            if h["Header"].attrs["Time"] * om / (2 * np.pi) < 8.0:
                continue
            x, v = h["PartType1/Coordinates"][:], h["PartType1/Velocities"][:]
            unit = om * h["PartType1/Radii"][:].mean()
            rows.append((v[:, 0].std() / unit, (v[:, 1] + 1.5 * om * x[:, 0]).std() / unit,
                         v[:, 2].std() / unit, np.sqrt((x[:, 2] ** 2).mean()) * om / unit,
                         h["Collisions"].attrs["OverlapCount"]))
    r = np.array(rows)
    line = [l for l in open(f"{work}/log_{spo}.txt") if l.startswith("collisions:")][0].split()
    total, steps, ms = int(line[1]), int(line[3]), float(line[5])
    print(f"{spo:11d}  {r[:,0].mean():7.3f}  {r[:,1].mean():7.3f}  {r[:,2].mean():7.3f}"
          f"            {r[:,3].mean():6.3f}  {int(r[:,4].max()):12d}  {total / 16:16.0f}  {ms:14.3f}")
PY
