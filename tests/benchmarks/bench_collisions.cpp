// tests/benchmarks/bench_collisions.cpp — speed of the collision module on the fiducial A-ring
// patch (Perrine (2011) §3.1: R = 1 m, rho = 500 kg/m^3, Sigma = 500 kg/m^2, 354.5 m x 886.2 m,
// about 75,000 particles; no gravity, Borderies law). For each setting (time step, search margin,
// patch scale) it runs a few steps and prints the collision module's wall time per step (drift
// with events + overlap census, slowest rank), particle-steps per second of the module and of the
// whole step, collisions, candidate pairs and ghosts per step, re-done drifts, and the overlap
// census as the accuracy bought. Run through scripts/bench/collisions.sh (np = 1 and 2).
//   bench_collisions [--steps N] [--scale S] [--sweep dt|margin|size|moonlet]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/scene/random_ring.hpp"

using namespace ringpatch;

namespace {

struct Row {
  std::uint64_t particles = 0;
  double step_seconds = 0, module_seconds = 0;
  double collisions = 0, candidates = 0, ghosts = 0;
  double known_set = 0, events = 0, census = 0;  // seconds per step, slowest rank
  std::uint64_t retries = 0, overlaps = 0;
  double deepest = 0;
};

Row measure(const parallel::Communicator& comm, double scale, double dt, double margin, int steps,
            double moonlet = 0, double surface_density = 500.0) {
  char text[512];
  std::snprintf(text, sizeof text,
                "[patch]\nlx = %.6g\nly = %.6g\n[initial]\nseed = 3\nsurface_density = %.6g\n"
                "[run]\ndt = %.6g\n[collisions]\nenabled = true\nsearch_margin = %.6g\n",
                354.5 * scale, 886.2 * scale, surface_density, dt, margin);
  const config::Params params = config::Params::parse(text, "bench");
  const Scene scene = Scene::from(params);
  ParticleStore all =
      comm.is_root() ? generate_random_ring(scene, RandomRingSpec::from(params)) : ParticleStore{};
  if (moonlet > 0 && comm.is_root()) {
    // A moonlet of radius `moonlet` at the centre (density 500 kg/m^3) replacing the particles
    // it would overlap; ids stay 0..N-1.
    ParticleStore kept;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all.position_of(i).norm() > moonlet + all.radius[i]) kept.append(all.record(i));
    ParticleRecord m{};
    m.aggregate_id = -1;
    m.radius = moonlet;
    m.mass = 4.0 / 3.0 * 3.141592653589793 * moonlet * moonlet * moonlet * 500.0;
    kept.append(m);
    for (std::size_t i = 0; i < kept.size(); ++i) kept.id[i] = i;
    all = std::move(kept);
  }
  const std::uint64_t n = comm.sum(std::uint64_t{all.size()});
  Simulation sim(scene, comm, std::move(all), n, 0.0, 0);
  auto module = std::make_unique<collide::Collisions>(
      scene, comm, collide::CollisionSettings::from(params.settings()));
  const collide::Collisions* collisions = module.get();
  sim.set_drift(std::move(module));
  sim.rebalance();
  sim.ensure_forces();
  for (int k = 0; k < 3; ++k) sim.advance();  // warm the caches and the allocations
  const collide::CollisionTotals before = collisions->totals();
  Row row;
  row.particles = n;
  comm.barrier();
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    const StepStats s = sim.advance();
    row.overlaps += s.overlaps;
    row.deepest = std::max(row.deepest, s.deepest_overlap);
  }
  row.step_seconds =
      comm.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) /
      steps;
  const collide::CollisionTotals& after = collisions->totals();
  row.module_seconds = comm.max(after.seconds - before.seconds) / steps;
  row.known_set = comm.max(after.known_set_seconds - before.known_set_seconds) / steps;
  row.events = comm.max(after.events_seconds - before.events_seconds) / steps;
  row.census = comm.max(after.census_seconds - before.census_seconds) / steps;
  row.collisions = static_cast<double>(after.collisions - before.collisions) / steps;
  row.candidates = static_cast<double>(comm.sum(after.candidates - before.candidates)) / steps;
  row.ghosts = static_cast<double>(comm.sum(after.ghosts - before.ghosts)) / steps;
  row.retries = comm.sum(after.retries - before.retries);
  return row;
}

void print(const parallel::Communicator& comm, const char* label, const Row& r) {
  if (!comm.is_root()) return;
  std::printf(
      "%-18s N %7llu  module %8.3f ms/step %9.3g p-steps/s  whole step %8.3f ms %9.3g p-steps/s  "
      "coll/step %7.1f  cand/step %8.0f  ghosts/step %6.0f  redone %llu  overlaps %llu "
      "(deepest %.2g R)  [drift: known set %.1f ms, events %.1f ms; census %.1f ms]\n",
      label, static_cast<unsigned long long>(r.particles), 1e3 * r.module_seconds,
      static_cast<double>(r.particles) / r.module_seconds, 1e3 * r.step_seconds,
      static_cast<double>(r.particles) / r.step_seconds, r.collisions, r.candidates, r.ghosts,
      static_cast<unsigned long long>(r.retries), static_cast<unsigned long long>(r.overlaps),
      r.deepest, 1e3 * r.known_set, 1e3 * r.events, 1e3 * r.census);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  parallel::MpiSession mpi(argc, argv);
  const parallel::Communicator comm = parallel::Communicator::world();
  int steps = 10;
  double scale = 1.0;
  std::string sweep = "dt";
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--steps")) steps = std::atoi(argv[k + 1]);
    if (!std::strcmp(argv[k], "--scale")) scale = std::atof(argv[k + 1]);
    if (!std::strcmp(argv[k], "--sweep")) sweep = argv[k + 1];
  }
  if (comm.is_root())
    std::printf("bench_collisions: %d rank(s), %d steps per row, A-ring patch x %.3g\n",
                comm.size(), steps, scale);
  char label[64];
  if (sweep == "dt") {
    for (double dt : {2.5, 5.0, 10.0, 20.0, 40.0}) {
      std::snprintf(label, sizeof label, "dt %.3g s", dt);
      print(comm, label, measure(comm, scale, dt, 0.5, steps));
    }
  } else if (sweep == "margin") {
    for (double margin : {0.0, 0.25, 0.5, 1.0, 2.0, 4.0}) {
      std::snprintf(label, sizeof label, "margin %.3g R", margin);
      print(comm, label, measure(comm, scale, 5.0, margin, steps));
    }
  } else if (sweep == "moonlet") {
    // Size ratios 1-100 in the A-ring patch, 300 in a patch twice as wide, 1000 in a wider one.
    for (double radius : {0.0, 10.0, 30.0, 100.0}) {
      std::snprintf(label, sizeof label, "moonlet %.0f m", radius);
      print(comm, label, measure(comm, scale, 5.0, 0.5, steps, radius));
    }
    std::snprintf(label, sizeof label, "x2, no moonlet");
    print(comm, label, measure(comm, 2 * scale, 5.0, 0.5, steps));
    std::snprintf(label, sizeof label, "x2, moonlet 300 m");
    print(comm, label, measure(comm, 2 * scale, 5.0, 0.5, steps, 300.0));
    // Size ratio 1000 in a patch 6.5 times as wide at a tenth of the surface density.
    std::snprintf(label, sizeof label, "x6.5 S/10, none");
    print(comm, label, measure(comm, 6.5 * scale, 5.0, 0.5, steps, 0.0, 50.0));
    std::snprintf(label, sizeof label, "x6.5 S/10, 1000 m");
    print(comm, label, measure(comm, 6.5 * scale, 5.0, 0.5, steps, 1000.0, 50.0));
  } else {
    for (double s : {0.125, 0.25, 0.5, 1.0, 2.0}) {
      std::snprintf(label, sizeof label, "scale %.3g", s);
      print(comm, label, measure(comm, s, 5.0, 0.5, steps));
    }
  }
  return 0;
}
