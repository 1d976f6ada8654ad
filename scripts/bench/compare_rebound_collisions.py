#!/usr/bin/env python3
"""scripts/bench/compare_rebound_collisions.py — ringpatch's collision step against REBOUND's
linetree collision search on the same particles: the fiducial A-ring patch (seed 3; 2 x 5 root
boxes of 177.25 m, about 75,000 particles of 1 m) and smaller or larger patches of the same density
(--boxes), single core each, one ring of sheared ghost boxes, dt = 5 s, constant normal restitution
0.5 or (--restitution borderies) the fiducial Borderies law. For every patch it times (a) collisions alone (REBOUND: gravity "none", linetree + hardsphere;
ringpatch: gravity off), (b) tree gravity + collisions (REBOUND at each --rebound-theta, ringpatch
at theta 0.5), and, on the REBOUND side only, the integrator alone and the linetree search with a
resolve routine that does nothing; it counts the collisions each code resolved per step and prints
ringpatch's speed-up, all measured in the same run.

REBOUND's coefficient of restitution is a C function pointer with no constant setting; this script
compiles a few lines of its own C (a function returning the constant, and the no-op resolve), so
that no Python runs inside REBOUND's step. Without a C compiler it falls back to Python callbacks and says so.

Run through scripts/bench/compare_rebound_collisions.sh, which makes the benchmark's own virtual
environment (rebound, numpy, h5py) and builds ringpatch. REBOUND is GPL-3: it is only called here.
"""
import argparse
import ctypes
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import rebound

G = 6.67430e-11
# REBOUND's root boxes are cubes: NX x NY boxes of 177.25 m; 2 x 5 is the 4 x 10 lambda_crit patch.
ROOT_BOX = 177.25
DT = 5.0
RINGPATCH_THETA = 0.5
# REBOUND's tree never reaches ringpatch's theta-0.5 force error (1.3e-4, docs/tradeoffs.md
# "Against REBOUND"); 0.08 is its closest (1.8e-4), 0.5 is the same nominal opening angle.
REBOUND_THETAS = "0.08,0.5"
CORES = os.cpu_count() or 1
BUSY = 0.5  # cores used by other processes during a timed section that earn it a warning

HELPERS_C = r"""
#include <math.h>
#include <stddef.h>
/* Argument layout of REBOUND's struct reb_collision (p1, p2, ghost-box reb_vec6d, root box). */
struct pair { size_t p1, p2; double gb[6]; size_t ri; };
static double eps_n = 0.5;
static long long noop_calls = 0;
static double v_star = 1e-5;
void set_eps(double e) { eps_n = e; }
void set_v_star(double v) { v_star = v; }
double constant_eps(void* sim, double v) { (void)sim; (void)v; return eps_n; }
/* Borderies et al. (1984) = Perrine (2011) eq. (3.1), as src/collide/restitution.cpp has it. */
double borderies_eps(void* sim, double v) {
  (void)sim;
  if (!(v > v_star)) return 1.0;
  const double x2 = (v_star / v) * (v_star / v);
  return sqrt(-2.0 / 3.0 * x2 + sqrt(10.0 / 3.0 * x2 - 5.0 / 9.0 * x2 * x2));
}
int noop_resolve(void* sim, struct pair c) { (void)sim; (void)c; ++noop_calls; return 0; }
long long noop_count(void) { return noop_calls; }
"""


class Helpers:
    """The restitution law (constant or Borderies) and the no-op resolve, as C function pointers
    when a C compiler is there, otherwise as Python callbacks (slower per collision; the report
    says which)."""

    def __init__(self, work, eps, law="constant", v_star=1e-5):
        self.eps, self.law, self.v_star = eps, law, v_star
        self.lib = None
        cc = shutil.which("cc") or shutil.which("gcc")
        if cc:
            src, so = work / "helpers.c", work / "helpers.so"
            src.write_text(HELPERS_C)
            if subprocess.run([cc, "-O2", "-shared", "-fPIC", str(src), "-o", str(so), "-lm"]).returncode == 0:
                self.lib = ctypes.CDLL(str(so))
                self.lib.set_eps(ctypes.c_double(eps))
                self.lib.set_v_star(ctypes.c_double(v_star))
                self.lib.noop_count.restype = ctypes.c_longlong
        self.py_calls = 0
        self.kind = "C function pointers" if self.lib else "Python callbacks (no C compiler)"

    def address(self, name):
        return ctypes.cast(getattr(self.lib, name), ctypes.c_void_p).value

    def set_restitution(self, sim):
        # The setter wraps its argument in CFUNCTYPE: an int is taken as a function address.
        if self.lib:
            sim.coefficient_of_restitution = self.address(f"{self.law}_eps")
        elif self.law == "borderies":
            def borderies(s, v):
                if not v > self.v_star:
                    return 1.0
                x2 = (self.v_star / v) ** 2
                return (-2 / 3 * x2 + (10 / 3 * x2 - 5 / 9 * x2 * x2) ** 0.5) ** 0.5
            sim.coefficient_of_restitution = borderies
        else:
            sim.coefficient_of_restitution = lambda s, v: self.eps

    def set_noop(self, sim):
        if self.lib:
            sim.collision_resolve = self.address("noop_resolve")
        else:
            def noop(s, c):
                self.py_calls += 1
                return 0
            sim.collision_resolve = noop

    def noop_calls(self):
        return int(self.lib.noop_count()) if self.lib else self.py_calls


def params_text(lx, ly, initial):
    source = f'source = "file"\nfile = "{initial}"\n' if initial else "seed = 3\n"
    return (f"[patch]\nlx = {lx}\nly = {ly}\nreplicas = 1\n[initial]\n{source}"
            f"[gravity]\ntheta = {RINGPATCH_THETA}\n[run]\ndt = {DT}\n[output]\nlog_every = 1\n")


def run_ringpatch(exe, params, out, sets, timeout=None):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    args = [exe, "run", str(params), "--output", str(out)]
    for s in sets:
        args += ["--set", s]
    return subprocess.run(args, capture_output=True, text=True, env=env, timeout=timeout)


def read_particles(path):
    with h5py.File(path) as f:
        p, h = f["PartType1"], f["Header"].attrs
        order = np.argsort(p["ParticleIDs"][:])
        return dict(pos=p["Coordinates"][:][order], vel=p["Velocities"][:][order],
                    m=p["Masses"][:][order], r=p["Radii"][:][order],
                    omega=float(h["OrbitalFrequency"]), t=float(h["Time"]),
                    lx=float(h["PatchSize"][0]), ly=float(h["PatchSize"][1]))


def make_patch(exe, work, nx, ny, initial):
    """The parameter file and the particles of one patch (ringpatch's initial snapshot)."""
    d = work / f"patch_{nx}x{ny}"
    d.mkdir()
    params = d / "bench.toml"
    params.write_text(params_text(nx * ROOT_BOX, ny * ROOT_BOX, initial))
    run = run_ringpatch(exe, params, d / "initial", ["run.orbits=0"])
    if run.returncode != 0:
        sys.exit(f"ringpatch could not make the {nx} x {ny} patch:\n{run.stderr}")
    return params, read_particles(d / "initial" / "snapshot_00000.h5")


def rebound_sim(parts, nx, ny, gravity, theta, resolve, helpers):
    sim = rebound.Simulation()
    sim.G = G
    sim.integrator = "sei"
    sim.OMEGA = sim.OMEGAZ = parts["omega"]
    sim.dt = DT
    sim.t = parts["t"]  # the shear offset of the ghost boxes depends on t
    # The linetree search walks REBOUND's tree, so it needs root boxes even without tree gravity;
    # one box high in z (the particles fill +-10 m), as in compare_rebound.py.
    sim.root_size, sim.N_root_x, sim.N_root_y, sim.N_root_z = ROOT_BOX, nx, ny, 1
    sim.N_ghost_x, sim.N_ghost_y, sim.N_ghost_z = 1, 1, 0
    sim.boundary = "shear"
    sim.gravity = gravity
    sim.opening_angle2 = theta * theta
    if resolve == "off":
        sim.collision = "none"
    else:
        sim.collision = "linetree"
        if resolve == "hardsphere":
            sim.collision_resolve = "hardsphere"
            helpers.set_restitution(sim)
        else:
            helpers.set_noop(sim)
    for (x, y, z), (vx, vy, vz), mi, ri in zip(parts["pos"], parts["vel"], parts["m"], parts["r"]):
        sim.add(m=mi, r=ri, x=x, y=y, z=z, vx=vx, vy=vy, vz=vz)
    return sim


def time_rebound(sim, steps, helpers):
    """Particle-steps/s over `steps` steps after one untimed step (which builds the tree), and the
    collisions resolved (hardsphere) and no-op resolve calls per timed step."""
    n = sim.N
    sim.steps(1)
    logged, calls = sim.collisions_log_n, helpers.noop_calls()
    start, cpu, busy = time.perf_counter(), time.process_time(), machine_busy()
    sim.steps(steps)
    seconds = time.perf_counter() - start
    return dict(rate=n * steps / seconds, coll=(sim.collisions_log_n - logged) / steps,
                calls=(helpers.noop_calls() - calls) / steps, lost=n - sim.N,
                others=others_load(busy, time.process_time() - cpu, seconds))


def machine_busy():
    """CPU seconds all processes have used since boot (/proc/stat), None where there is none."""
    try:
        ticks = [int(v) for v in Path("/proc/stat").read_text().split("\n")[0].split()[1:]]
    except (OSError, ValueError):
        return None
    return (sum(ticks[:8]) - ticks[3] - ticks[4]) / os.sysconf("SC_CLK_TCK")  # minus idle, iowait


def others_load(busy_before, own_cpu, seconds):
    """Cores that other processes kept busy while a section ran (ours is single-core); None for
    sections too short for /proc/stat's clock ticks."""
    if busy_before is None or seconds < 0.25:
        return None
    return max(0.0, (machine_busy() - busy_before - own_cpu) / seconds)


def children_cpu():
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def ringpatch_collisions(exe, params, work, tag, parts, steps, gravity, timeout, restitution):
    """ringpatch with the given restitution sets; None and the error when it cannot run."""
    t_end = parts["t"] + (steps + 1) * DT
    start, cpu, busy = time.perf_counter(), children_cpu(), machine_busy()
    try:
        run = run_ringpatch(exe, params, work / tag, [
            f"gravity.enabled={'true' if gravity else 'false'}", "collisions.enabled=true",
            *restitution, f"run.t_end={t_end!r}"],
            timeout)
    except subprocess.TimeoutExpired:
        return None, f"no result within {timeout:.0f} s (--ringpatch-timeout)"
    if run.returncode != 0:
        why = (f"killed by signal {-run.returncode}" if run.returncode < 0
               else f"exit code {run.returncode}")
        lines = run.stderr.strip().splitlines()
        return None, why + (f": {lines[-1]}" if lines else "")
    rates, colls = [], []
    for line in run.stdout.splitlines():
        m = re.match(r"step \d+/\d+ .* coll (\d+) .* ([0-9.e+-]+) p-steps/s", line)
        if m:
            colls.append(int(m.group(1)))
            rates.append(float(m.group(2)))
    if len(rates) > 1:
        # Lines after the first; the harmonic mean is total particle-steps over total time.
        rate = len(rates[1:]) / sum(1.0 / r for r in rates[1:])
        coll = sum(colls[1:]) / len(colls[1:])  # StepStats.collisions is per step
    else:
        summary = re.search(r"([0-9.e+-]+) particle-steps/s", run.stdout)
        if not summary:
            return None, "no progress lines in ringpatch's output"
        rate, coll = float(summary.group(1)), (sum(colls) / len(colls) if colls else float("nan"))
    phase = [line for line in run.stdout.splitlines() if line.startswith("collisions:")]
    # Over the whole run, with its setup and output.
    others = others_load(busy, children_cpu() - cpu, time.perf_counter() - start)
    return dict(rate=rate, coll=coll, phase=phase, others=others), None


def busy_note(others):
    """Flags a section during which other processes ran: even on another core they share caches
    and memory bandwidth (and on a virtual machine perhaps the physical core)."""
    if others is None or others < BUSY:
        return ""
    return f" [other processes kept {others:.1f} of {CORES} cores busy]"


def fmt(x, spec=".3g"):
    return "n/a" if x is None else format(x, spec)


def ratio(ours, theirs):
    return "n/a" if ours is None or theirs is None else f"{ours / theirs:.1f}x"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=str(Path(__file__).resolve().parents[2] / "build/release/bin/ringpatch"))
    ap.add_argument("--boxes", default="1x1,1x2,2x5",
                    help="patches as NXxNY root boxes of 177.25 m, comma-separated "
                    "(4x10: ~300,000 particles)")
    ap.add_argument("--steps", type=int, default=20, help="timed steps without gravity (each code)")
    ap.add_argument("--grav-steps", type=int, default=3,
                    help="timed REBOUND steps with tree gravity (ringpatch always runs --steps)")
    ap.add_argument("--rebound-theta", default=REBOUND_THETAS,
                    help="REBOUND opening angles for gravity + collisions; the first is in the main table")
    ap.add_argument("--ringpatch-timeout", type=float,
                    help="seconds before a ringpatch run counts as failed (default 60 + 50 us per "
                    "particle-step)")
    ap.add_argument("--restitution", choices=("constant", "borderies"), default="constant",
                    help="normal restitution of both codes: constant 0.5, or Borderies et al. (1984) "
                    "with v* = 1e-5 m/s (Perrine (2011) eq. (3.1), the fiducial law)")
    ap.add_argument("--initial", help="start both codes from this snapshot instead (e.g. an evolved "
                    "state with more collisions); its patch must be whole root boxes")
    args = ap.parse_args()
    thetas = [float(t) for t in args.rebound_theta.split(",")]
    work = Path(tempfile.mkdtemp(prefix="ringpatch-rebound-coll-"))
    helpers = Helpers(work, 0.5, args.restitution)
    restitution = (["collisions.restitution=borderies", "collisions.v_star=1e-5"]
                   if args.restitution == "borderies"
                   else ["collisions.restitution=constant", "collisions.eps_n=0.5"])
    law = "Borderies (v* = 1e-5 m/s)" if args.restitution == "borderies" else "constant eps_n 0.5"
    if args.initial:
        args.initial = str(Path(args.initial).resolve())
        head = read_particles(args.initial)
        nx, ny = head["lx"] / ROOT_BOX, head["ly"] / ROOT_BOX
        if abs(nx - round(nx)) > 1e-9 * nx or abs(ny - round(ny)) > 1e-9 * ny:
            sys.exit(f"{args.initial}: patch {head['lx']} x {head['ly']} m is not whole {ROOT_BOX} m boxes")
        boxes = [(round(nx), round(ny))]
    else:
        boxes = [tuple(int(v) for v in b.split("x")) for b in args.boxes.split(",")]
    print(f"A-ring patches of {ROOT_BOX} m root boxes, 1 ring of sheared ghost boxes, dt {DT} s, "
          f"{law}, single core each; REBOUND {rebound.__version__} (sei, linetree + "
          f"hardsphere, restitution via {helpers.kind}); {args.steps} timed steps "
          f"({args.grav_steps} for REBOUND with gravity) after one untimed step", flush=True)

    rows, notes = [], []
    for nx, ny in boxes:
        params, parts = make_patch(args.exe, work, nx, ny, args.initial)
        n = len(parts["m"])
        print(f"\n{nx} x {ny} boxes ({nx * ROOT_BOX} m x {ny * ROOT_BOX} m), N = {n}, t = {parts['t']} s",
              flush=True)
        res = dict(n=n, boxes=f"{nx}x{ny}")
        for key, label, gravity, theta, resolve, steps in (
                [("integrator", "integrator alone", "none", 0.0, "off", args.steps),
                 ("coll", "linetree + hardsphere", "none", 0.0, "hardsphere", args.steps),
                 ("search", "linetree + no-op resolve", "none", 0.0, "noop", args.steps)]
                + [(("grav", t), f"tree gravity theta {t} + linetree + hardsphere", "tree", t,
                    "hardsphere", args.grav_steps) for t in thetas]):
            res[key] = time_rebound(rebound_sim(parts, nx, ny, gravity, theta, resolve, helpers),
                                    steps, helpers)
            r = res[key]
            print(f"  REBOUND {label}: {r['rate']:.3g} p-steps/s"
                  + (f", {r['coll']:.2f} collisions/step" if resolve == "hardsphere" else "")
                  + (f", {r['calls']:.1f} no-op resolve calls/step" if resolve == "noop" else "")
                  + (f", {r['lost']} particles lost" if r["lost"] else "")
                  + busy_note(r["others"]), flush=True)
        timeout = args.ringpatch_timeout or 60 + 5e-5 * n * (args.steps + 1)
        for key, gravity in (("rp_coll", False), ("rp_grav", True)):
            out, err = ringpatch_collisions(args.exe, params, work / f"patch_{nx}x{ny}", key, parts,
                                            args.steps, gravity, timeout, restitution)
            res[key] = out
            if err:
                what = f"{nx}x{ny} {'gravity + ' if gravity else ''}collisions"
                print(f"  ringpatch collisions not available ({what}): {err}", flush=True)
                notes.append(f"{what}: {err}")
                continue
            print(f"  ringpatch {'gravity theta 0.5 + ' if gravity else ''}collisions: "
                  f"{out['rate']:.3g} p-steps/s, {out['coll']:.2f} collisions/step"
                  + busy_note(out["others"]), flush=True)
            for line in out["phase"]:
                print("    " + line)
        rows.append(res)

    t0 = thetas[0]
    print(f"\n| N | root boxes | REBOUND coll-only p-steps/s | ringpatch coll-only p-steps/s | speed-up "
          f"| REBOUND grav+coll p-steps/s (theta {t0}) | ringpatch grav+coll p-steps/s (theta 0.5) "
          f"| speed-up | collisions/step REBOUND (coll-only / grav+coll) "
          f"| collisions/step ringpatch (coll-only / grav+coll) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        rc, rg = r["rp_coll"], r["rp_grav"]
        ours_c, ours_g = (rc or {}).get("rate"), (rg or {}).get("rate")
        theirs_c, theirs_g = r["coll"]["rate"], r[("grav", t0)]["rate"]
        coll_rp = (f"{rc['coll']:.2f}" if rc else "n/a") + " / " + (f"{rg['coll']:.2f}" if rg else "n/a")
        print(f"| {r['n']} | {r['boxes']} | {theirs_c:.3g} | {fmt(ours_c)} | {ratio(ours_c, theirs_c)} "
              f"| {theirs_g:.3g} | {fmt(ours_g)} | {ratio(ours_g, theirs_g)} "
              f"| {r['coll']['coll']:.2f} / {r[('grav', t0)]['coll']:.2f} | {coll_rp} |")

    print("\nREBOUND alone (p-steps/s): the integrator without collisions; linetree + hardsphere; the "
          "same linetree search with a no-op resolve (calls/step: the candidate pairs the search hands "
          "to the resolve routine, each pair from both sides; unresolved pairs stay in contact and are "
          "found again); gravity + collisions at each theta")
    print("| N | integrator only | linetree + hardsphere | linetree + no-op | no-op calls/step | "
          + " | ".join(f"grav theta {t} + coll" for t in thetas) + " |")
    print("|---|---|---|---|---|" + "---|" * len(thetas))
    for r in rows:
        print(f"| {r['n']} | {r['integrator']['rate']:.3g} | {r['coll']['rate']:.3g} | "
              f"{r['search']['rate']:.3g} | {r['search']['calls']:.1f} | "
              + " | ".join(f"{r[('grav', t)]['rate']:.3g}" for t in thetas) + " |")
    loads = [v["others"] for r in rows for v in r.values()
             if isinstance(v, dict) and v.get("others") is not None]
    if loads and max(loads) >= BUSY:
        print(f"\nwarning: other processes kept up to {max(loads):.1f} of the {CORES} cores busy during "
              f"timed sections (marked above); those rates and the speed-ups built on them are less "
              f"certain than their digits")
    if notes:
        print("\nringpatch collisions not available:\n" + "\n".join(f"- {note}" for note in notes))


if __name__ == "__main__":
    sys.exit(main())
