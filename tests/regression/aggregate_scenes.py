"""Scenes of rigid aggregates for tests/regression/aggregates_ranks.sh and their checks: `write
SCENE FILE` (initial conditions: lattices of touching spheres sharing an AggregateIDs value, free
particles on the shear flow), `check SCENE IC FINAL` (rigidity, Hill's epicycle, P_y, spin),
`ranks CHECKPOINT [FILE]` (particles per rank and ranks per body under the checkpoint's ORB cuts).
"""
from __future__ import annotations

import sys

import h5py
import numpy as np

RADIUS = 1.0
MASS = 4.0 / 3.0 * np.pi * RADIUS**3 * 500.0
GM, ORBIT_RADIUS = 3.7931187e16, 136530000.0  # the [scene] defaults of params/aggregates_ranks.toml
OMEGA = np.sqrt(GM / ORBIT_RADIUS**3)
LX = LY = 64.0  # square: the first ORB cut is along x, the next ones along y


def lattice(nx, ny, nz=1, centre=(0.0, 0.0, 0.0)):
    """Touching spheres (spacing 2 R) on a nx x ny x nz grid centred on `centre` (scenes centre
    them off the dyadic grid where the ORB bisection can land a cut exactly on a column)."""
    grid = np.stack(np.meshgrid(np.arange(nx) - (nx - 1) / 2, np.arange(ny) - (ny - 1) / 2,
                                np.arange(nz) - (nz - 1) / 2, indexing="ij"), -1).reshape(-1, 3)
    return 2.0 * RADIUS * grid + np.asarray(centre)


def wrap(p, v):
    """Into the patch at t = 0 (no shear offset yet): a particle moved by one box in x takes the
    shear flow of its new place, as ShearedBoundary::wrap does."""
    p, v = p.copy(), v.copy()
    kx = np.floor(p[:, 0] / LX + 0.5)
    p[:, 0] -= LX * kx
    v[:, 1] += 1.5 * OMEGA * LX * kx
    p[:, 1] -= LY * np.floor(p[:, 1] / LY + 0.5)
    return p, v


class Scene:
    def __init__(self):
        self.positions, self.velocities, self.ids, self.spins = [], [], [], {}

    def body(self, members, velocity=None, spin_z=OMEGA):
        """A rigid body: members moving with its centre (on the shear flow unless `velocity`),
        inertial spin spin_z about the patch's z axis (OMEGA: not turning in the patch)."""
        aid = len(self.spins)
        centre = members.mean(axis=0)
        v = np.array([0.0, -1.5 * OMEGA * centre[0], 0.0]) if velocity is None else velocity
        self.positions.append(members)
        self.velocities.append(np.tile(v, (len(members), 1)))
        self.ids.append(np.full(len(members), aid))
        self.spins[aid] = spin_z

    def free(self, position, velocity=(0.0, 0.0, 0.0)):
        """A free particle at `position`, its velocity relative to the shear flow."""
        p = np.asarray([position], dtype=float)
        self.positions.append(p)
        self.velocities.append(np.asarray([velocity]) + [0.0, -1.5 * OMEGA * p[0, 0], 0.0])
        self.ids.append(np.array([-1]))

    def background(self, spacing=4.0, margin=4.0):
        """Free particles at rest on the shear flow, in columns `spacing` apart in x (the shear
        never brings two of them together), `margin` beyond the sphere any body sweeps turning
        about its centre (images included: the shear offset grows by under 2 m in these runs)."""
        reach = [(m.mean(axis=0), np.max(np.linalg.norm(m - m.mean(axis=0), axis=1)) + 2 * RADIUS)
                 for m, a in zip(self.positions, self.ids) if a[0] >= 0]
        for x in np.arange(-LX / 2 + spacing / 2, LX / 2, spacing):
            for y in np.arange(-LY / 2 + spacing / 2, LY / 2, spacing):
                d = [np.hypot(*separation(np.array([x, y, 0.0]), c, 0.0)[:2]) - r for c, r in reach]
                if min(d, default=np.inf) > margin:
                    self.free((x, y, 0.0))

    def write(self, path):
        pos, vel = wrap(np.concatenate(self.positions), np.concatenate(self.velocities))
        ids = np.concatenate(self.ids).astype(np.int64)
        n = len(pos)
        with h5py.File(path, "w") as f:
            g = f.create_group("PartType1")
            g["Coordinates"] = pos
            g["Velocities"] = vel
            g["Masses"] = np.full(n, MASS)
            g["Radii"] = np.full(n, RADIUS)
            g["Spins"] = np.zeros((n, 3))
            g["AggregateIDs"] = ids
            a = f.create_group("Aggregates")
            a["AggregateIDs"] = np.array(sorted(self.spins), dtype=np.int64)
            a["AngularVelocity"] = np.array([[0.0, 0.0, self.spins[k]] for k in sorted(self.spins)])


def straddle_cut():
    """Case 1: a 10 x 10 plate at the centre (both ORB cuts run through it), spinning."""
    s = Scene()
    s.body(lattice(10, 10, centre=(0.23, 0.37, 0.0)), spin_z=0.01)
    s.background()
    return s


def radial_boundary():
    """Case 2: an 8 x 8 plate across x = +lx/2 (its centre 3 m inside) and the y cut."""
    s = Scene()
    s.body(lattice(8, 8, centre=(LX / 2 - 3.0, 0.41, 0.0)), spin_z=0.005)
    s.background()
    return s


def long_body():
    """Case 3: a rod of 3 x 20 members (40 m, beyond ly / 2 = 32 m) along y, across the x cut,
    the y cuts and the azimuthal boundary; it keeps its attitude in the patch (inertial spin
    Omega: its axes stay principal along x, y, z, so no gravity-gradient torque) and epicycles."""
    s = Scene()
    rod = lattice(3, 20, centre=(0.3, LY / 2 - 11.83, 0.0))
    s.body(rod, velocity=np.array([1e-3, 0.0, 0.0]))
    s.background()
    return s


def one_body():
    """Case 4: every particle in one body, a plate of two layers of 10 x 10 on an epicycle."""
    s = Scene()
    plate = lattice(10, 10, 2, centre=(3.13, 0.29, 0.0))
    s.body(plate, velocity=np.array([2e-3, -1.5 * OMEGA * 3.13, 0.0]), spin_z=0.004)
    return s


def empty_rank():
    """Case 5: three particles (fewer than 4 ranks: at least one rank holds none): a bonded
    pair and a free particle closing on it at 5 mm/s (below merge_limit: it sticks)."""
    s = Scene()
    s.body(lattice(2, 1, centre=(0.0, 0.0, 0.0)))
    s.free((0.3, 2.1 * RADIUS, 0.0), velocity=(0.0, -5e-3, 0.0))
    return s


def events():
    """Case 6: two 6 x 6 plates above and below y = 0, both across the x cut, closing at 6 mm/s
    (they merge); a free particle closing slowly on each (merges) and one shot fast at each
    (liberations), free particles elsewhere."""
    s = Scene()
    gap = 0.1  # m between surfaces
    x0 = 0.21  # off the grid the ORB bisection can land on exactly
    half = 5.0 * RADIUS + RADIUS + gap / 2  # centre of a plate from y = 0
    s.body(lattice(6, 6, centre=(x0, -half, 0.0)), velocity=np.array([0.0, 3e-3, 0.0]),
           spin_z=OMEGA)
    s.body(lattice(6, 6, centre=(x0, half, 0.0)), velocity=np.array([0.0, -3e-3, 0.0]),
           spin_z=OMEGA)
    for sign in (-1.0, 1.0):
        y = sign * half
        # slow: 0.1 m from the plate's +x edge (x = 5 R), closing at 4 mm/s
        s.free((x0 + 5.0 * RADIUS + 2.0 * RADIUS + 0.1, y + 0.3, 0.0), velocity=(-4e-3, 0.0, 0.0))
        # fast: 2 m from its -x edge, at 0.3 m/s
        s.free((x0 - 5.0 * RADIUS - 2.0 * RADIUS - 2.0, y - 1.0, 0.0), velocity=(0.3, 0.0, 0.0))
    s.background(margin=10.0)
    return s


SCENES = {"straddle_cut": straddle_cut, "radial_boundary": radial_boundary,
          "long_body": long_body, "one_body": one_body, "empty_rank": empty_rank, "events": events}


def read(path):
    with h5py.File(path, "r") as f:
        p = {k: f["PartType1/" + k][:] for k in ("Coordinates", "Velocities", "Masses",
                                                 "AggregateIDs")}
        if "ParticleIDs" in f["PartType1"]:
            order = np.argsort(f["PartType1/ParticleIDs"][:])
            p = {k: v[order] for k, v in p.items()}
        p["Time"] = f["Header"].attrs["Time"] if "Header" in f else 0.0
        if "Aggregates/Members" in f:
            a = {k: f["Aggregates/" + k][:] for k in ("AggregateIDs", "Mass", "CentreOfMass",
                                                      "Velocity", "AngularVelocity", "NumMembers",
                                                      "MomentumY", "Members/ParticleIDs",
                                                      "Members/Offsets")}
            p["bodies"] = a
        if "Checkpoint/DomainCuts" in f:
            p["cuts"] = f["Checkpoint/DomainCuts"][:]
    return p


def members_of(bodies):
    """{aggregate id: (member ids, offsets)} from /Aggregates."""
    out, start = {}, 0
    for aid, count in zip(bodies["AggregateIDs"], bodies["NumMembers"]):
        out[int(aid)] = (bodies["Members/ParticleIDs"][start:start + count],
                         bodies["Members/Offsets"][start:start + count])
        start += count
    return out


def separation(a, b, time):
    """b - a for the nearest image (the sheared boundary: an image one box out in x is shifted
    by -s(t) in y)."""
    shift = np.fmod(1.5 * OMEGA * LX * time, LY)
    d = b - a
    kx = np.round(d[..., 0] / LX)
    d[..., 0] -= kx * LX
    d[..., 1] += kx * shift
    d[..., 1] -= LY * np.round(d[..., 1] / LY)
    return d


def epicycle(x0, y0, vx0, vy0, t):
    """Hill's equations without forces (Perrine (2011) eq. (1.1)), exact."""
    s, c = np.sin(OMEGA * t), np.cos(OMEGA * t)
    x = 4 * x0 + 2 * vy0 / OMEGA + vx0 / OMEGA * s - (3 * x0 + 2 * vy0 / OMEGA) * c
    y = (y0 - 2 * vx0 / OMEGA + 2 * vx0 / OMEGA * c + (6 * x0 + 4 * vy0 / OMEGA) * s
         - (6 * OMEGA * x0 + 3 * vy0) * t)
    return x, y


def check(name, ic_path, final_path):
    """What must hold for an isolated body: it stays rigid, its centre follows Hill's epicycle,
    P_y of the patch is conserved, and a plate spinning about its symmetry axis (no gravity
    gradient torque: I1 = I2 in the plane) keeps its spin."""
    ic, fin = read(ic_path), read(final_path)
    t = float(fin["Time"])
    failures, worst_seen = [], {"distance": 0.0, "epicycle": 0.0, "spin": 0.0}
    final_bodies = members_of(fin["bodies"])
    scene = SCENES[name]()
    for aid, spin in scene.spins.items():
        ids = np.flatnonzero(ic["AggregateIDs"] == aid)
        row = np.flatnonzero(fin["bodies"]["AggregateIDs"] == aid)
        if len(row) != 1 or sorted(final_bodies[aid][0]) != list(ids):
            failures.append(f"body {aid}: members changed (it should neither merge nor break)")
            continue
        row = row[0]
        # Rigidity: distances of neighbouring member pairs (under 5 m, so the nearest image is
        # the right one) as written in the initial file.
        i, j = np.triu_indices(len(ids), 1)
        d0 = np.linalg.norm(separation(ic["Coordinates"][ids[i]], ic["Coordinates"][ids[j]], 0.0),
                            axis=-1)
        near = d0 < 5.0
        d1 = np.linalg.norm(separation(fin["Coordinates"][ids[i[near]]],
                                       fin["Coordinates"][ids[j[near]]], t), axis=-1)
        worst = np.max(np.abs(d1 - d0[near]))
        worst_seen["distance"] = max(worst_seen["distance"], worst)
        # The attitude's error per step is rotation_tolerance (1e-10 rad) on arms under 40 m.
        if worst > 1e-6:
            failures.append(f"body {aid}: member distances changed by up to {worst:.3e} m")
        offsets = np.linalg.norm(final_bodies[aid][1], axis=1)
        # The scene's members before wrapping (the nearest image fails across a long body).
        written = np.concatenate(scene.positions)[ids]
        centre0 = written.mean(axis=0)
        arms0 = np.linalg.norm(written - centre0, axis=1)
        by_id = dict(zip(final_bodies[aid][0], offsets))
        worst_arm = max(abs(by_id[k] - a) for k, a in zip(ids, arms0))
        if worst_arm > 1e-9:
            failures.append(f"body {aid}: |Members/Offsets| differ from the written arms by "
                            f"{worst_arm:.3e} m")
        # The centre on Hill's epicycle; the leapfrog's error is (Omega dt)^2 of the epicycle.
        v0 = np.concatenate(scene.velocities)[ids[0]]
        x, y = epicycle(centre0[0], centre0[1], v0[0], v0[1], t)
        com = fin["bodies"]["CentreOfMass"][row]
        miss = np.linalg.norm(separation(np.array([x, y, 0.0]), com[None, :], t)[0][:2])
        worst_seen["epicycle"] = max(worst_seen["epicycle"], miss)
        if miss > 1e-6:
            failures.append(f"body {aid}: centre of mass {miss:.3e} m off Hill's epicycle")
        py = fin["bodies"]["MomentumY"][row]
        if abs(py - (v0[1] + 2 * OMEGA * centre0[0])) > 1e-14:
            failures.append(f"body {aid}: P_y {py!r} != {v0[1] + 2 * OMEGA * centre0[0]!r}")
        w = np.linalg.norm(fin["bodies"]["AngularVelocity"][row])
        worst_seen["spin"] = max(worst_seen["spin"], abs(w - spin) / spin)
        if abs(w - spin) > 1e-9 * spin:
            failures.append(f"body {aid}: spin {w!r} rad/s, written {spin!r}")
    # Free particles on the shear flow stay there (nothing hits them).
    free = ic["AggregateIDs"] < 0
    if np.any(free):
        x0 = ic["Coordinates"][free]
        expect = x0.copy()
        expect[:, 1] -= 1.5 * OMEGA * x0[:, 0] * t
        miss = np.max(np.linalg.norm(separation(expect, fin["Coordinates"][free], t), axis=1))
        if miss > 1e-9:
            failures.append(f"free particles moved off the shear flow by up to {miss:.3e} m")
    for f in failures:
        print("  " + f)
    print(f"{name}: {'physics holds' if not failures else 'PHYSICS FAILS'} at t = {t} s "
          f"(member distances to {worst_seen['distance']:.1e} m, centre on the epicycle to "
          f"{worst_seen['epicycle']:.1e} m, spin to {worst_seen['spin']:.1e} relative)")
    return 1 if failures else 0


def owner(cuts, x, y):
    node = 0
    while cuts[node, 0] >= 0:
        c = x if cuts[node, 0] == 0 else y
        node = int(cuts[node, 2] if c < cuts[node, 1] else cuts[node, 3])
    return int(cuts[node, 4])


def ranks(checkpoint, positions=None):
    """Print the particles per rank and, per body, how many ranks hold its members, with the
    ORB cuts of `checkpoint` and the particles of `positions` (default: the checkpoint's)."""
    cuts = read(checkpoint)["cuts"]
    p = read(positions or checkpoint)
    leaves = int(np.sum(cuts[:, 0] < 0))
    rank = np.array([owner(cuts, x, y) for x, y in p["Coordinates"][:, :2]])
    counts = np.bincount(rank, minlength=leaves)
    aids = p["AggregateIDs"]
    held = [len(np.unique(rank[aids == a])) for a in np.unique(aids[aids >= 0])]
    print("particles per rank " + " ".join(map(str, counts)) + "; ranks per body "
          + (" ".join(map(str, held)) or "none"))
    return 0


def momentum(ic_path, final_path):
    """Total canonical P_y of the patch (free particles and bodies' centres), conserved by Hill's
    equations and by every impact (positions do not jump) while nothing crosses x = +-lx/2."""
    with h5py.File(ic_path, "r") as f:
        m = f["PartType1/Masses"][:]
        before = np.sum(m * (f["PartType1/Velocities"][:, 1]
                             + 2 * OMEGA * f["PartType1/Coordinates"][:, 0]))
    with h5py.File(final_path, "r") as f:
        free = f["PartType1/AggregateIDs"][:] < 0
        after = (np.sum(f["PartType1/Masses"][free] * f["PartType1/CanonicalMomentumY"][free])
                 + np.sum(f["Aggregates/Mass"][:] * f["Aggregates/MomentumY"][:]))
    scale = np.sum(m) * OMEGA * LX
    ok = abs(after - before) <= 1e-12 * scale
    print(f"total P_y {before!r} -> {after!r} kg m/s: {'conserved' if ok else 'NOT CONSERVED'}")
    return 0 if ok else 1


def bodies_by_id(path):
    """/Aggregates as {id: (row values, members sorted by particle id)} and NextID: the rows'
    order is not part of the file's contract (docs/file_formats.md), their contents are."""
    with h5py.File(path, "r") as f:
        a = f["Aggregates"]
        rows = {k: a[k][:] for k in a if isinstance(a[k], h5py.Dataset)}
        ids, offsets = a["Members/ParticleIDs"][:], a["Members/Offsets"][:]
        next_id = a.attrs["NextID"]
    out, start = {}, 0
    for r, (aid, count) in enumerate(zip(rows["AggregateIDs"], rows["NumMembers"])):
        order = np.argsort(ids[start:start + count])
        out[int(aid)] = ({k: v[r] for k, v in rows.items()}, ids[start:start + count][order],
                         offsets[start:start + count][order])
        start += count
    return out, next_id


def same_bodies(a_path, b_path):
    """Every body of one file equal to the same body of the other (values compared exactly, as
    h5diff does), whatever the order of the rows."""
    (a, next_a), (b, next_b) = bodies_by_id(a_path), bodies_by_id(b_path)
    problems = [] if next_a == next_b else [f"NextID {next_a} vs {next_b}"]
    if sorted(a) != sorted(b):
        problems.append(f"body ids {sorted(a)} vs {sorted(b)}")
    for aid in sorted(set(a) & set(b)):
        (ra, ia, oa), (rb, ib, ob) = a[aid], b[aid]
        names = [k for k in ra if not np.array_equal(ra[k], rb[k])]
        if not np.array_equal(ia, ib):
            names.append("Members/ParticleIDs")
        elif not np.array_equal(oa, ob):
            names.append("Members/Offsets")
        if names:
            problems.append(f"body {aid}: {', '.join(names)} differ")
    for p in problems[:5]:
        print("  " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    command = sys.argv[1]
    if command == "write":
        SCENES[sys.argv[2]]().write(sys.argv[3])
        sys.exit(0)
    if command == "check":
        sys.exit(check(*sys.argv[2:5]))
    if command == "ranks":
        sys.exit(ranks(*sys.argv[2:4]))
    if command == "same_bodies":
        sys.exit(same_bodies(*sys.argv[2:4]))
    if command == "momentum":
        sys.exit(momentum(*sys.argv[2:4]))
    sys.exit(f"unknown command {command}")
