// src/run/initial_state.cpp — random, file or checkpoint initial states.
#include "ringpatch/run/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ringpatch/core/error.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::run {

namespace {

// Two particles of a file at one place (after the wrap into the patch, so images count: the four
// corners are one point) have no line of centres; the collision drift cannot resolve them. Refused
// here, with their ids, before anything is written.
void refuse_coincident_particles(const parallel::Communicator& comm, const ParticleStore& p,
                                 const Scene& scene, double time, const std::string& where) {
  ParticleStore wrapped = p;
  if (scene.has_boundaries()) ShearedBoundary(scene).wrap(wrapped, time);
  struct Point {
    double x, y, z, reach;
    std::uint64_t id;
  };
  std::vector<Point> mine;
  for (std::size_t i = 0; i < wrapped.size(); ++i)
    mine.push_back({wrapped.position[0][i], wrapped.position[1][i], wrapped.position[2][i],
                    wrapped.radius[i], wrapped.id[i]});
  std::vector<Point> all = comm.gather_to_root(mine);  // the root alone checks
  parallel::collective(comm, [&] {
    if (!comm.is_root()) return;
    std::sort(all.begin(), all.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    for (std::size_t i = 0; i < all.size(); ++i)
      for (std::size_t j = i + 1; j < all.size(); ++j) {
        const double tolerance = 1e-9 * (all[i].reach + all[j].reach);
        if (all[j].x - all[i].x > tolerance) break;
        if (std::abs(all[j].y - all[i].y) <= tolerance &&
            std::abs(all[j].z - all[i].z) <= tolerance)
          throw input_error(
              where + ": particles " + std::to_string(std::min(all[i].id, all[j].id)) + " and " +
              std::to_string(std::max(all[i].id, all[j].id)) + " are at the same place (" +
              std::to_string(all[i].x) + ", " + std::to_string(all[i].y) + ", " +
              std::to_string(all[i].z) + " m, periodic images included); move one of them");
      }
  });
}

// Without the aggregate module nothing holds the bonds: a state's members go free, and the
// snapshots say so (no AggregateIDs pointing at bodies that are not there).
void dissolve_without_module(const parallel::Communicator& comm, const config::Params& params,
                             InitialState& s) {
  if (params.settings().aggregates.enabled) return;
  std::uint64_t bonded = 0;
  for (std::int64_t& id : s.particles.aggregate_id) {
    bonded += id >= 0 ? 1 : 0;
    id = -1;
  }
  bonded = comm.sum(bonded);
  if (bonded > 0)
    s.origin += " (aggregates.enabled = false: its " + std::to_string(bonded) +
                " bonded particles start free)";
  s.aggregates = {};
}

}  // namespace

InitialState make_initial_state(const parallel::Communicator& comm, const config::Params& params,
                                const Scene& scene, const std::string& checkpoint) {
  InitialState s;
  if (!checkpoint.empty()) {
    // Verified first: a damaged checkpoint is an error (exit 74) naming it and the dataset.
    io::StateFile f = io::read_checkpoint(comm, checkpoint);
    if (!f.progress || !f.has_momentum_y)
      throw input_error("'" + checkpoint +
                        "' is not a checkpoint (no /Checkpoint group); "
                        "use it as initial.file instead");
    s.particles = std::move(f.particles);
    s.particle_count = f.header.particle_count;
    s.time = f.header.time;
    s.step = f.header.step;
    s.progress = f.progress;
    s.aggregates = std::move(f.aggregates);
    s.origin = "checkpoint " + checkpoint + " (step " + std::to_string(s.step) +
               (f.checksums_verified ? ")" : "; written without checksums, only read back whole)");
    dissolve_without_module(comm, params, s);
    return s;
  }
  using config::Key;
  const config::Settings::initial_keys& initial = params.settings().initial;
  if (initial.source == config::InitialSource::file) {
    if (!initial.file)
      throw config_error(params.origin(Key::initial_source) +
                         ": initial.source = \"file\" needs initial.file");
    const std::string& path = *initial.file;
    io::StateFile f;
    try {
      f = io::read_state_file(comm, path);
    } catch (const Error& e) {
      throw Error(e.code(), params.origin(Key::initial_file) + ": initial.file " + e.what());
    }
    s.particles = std::move(f.particles);
    s.particle_count = f.header.particle_count;
    s.time = f.header.time;
    s.aggregates = std::move(f.aggregates);
    if (!f.has_momentum_y || !scene.has_hill_terms()) {
      const double two_omega = scene.has_hill_terms() ? 2 * scene.omega : 0.0;
      auto& p = s.particles;
      for (std::size_t i = 0; i < p.size(); ++i)
        p.momentum_y[i] = p.velocity[1][i] + two_omega * p.position[0][i];
    }
    refuse_coincident_particles(comm, s.particles, scene, s.time,
                                params.origin(Key::initial_file) + ": initial.file " + path);
    s.origin = "file " + path;
    dissolve_without_module(comm, params, s);
    return s;
  }
  const RandomRingSpec spec = RandomRingSpec::from(params);
  s.particle_count = spec.particle_count(scene);
  // One rank draws the whole population so the result cannot depend on the rank count; the
  // first rebalance spreads it.
  parallel::collective(comm, [&] {
    if (comm.is_root()) s.particles = generate_random_ring(scene, spec);
  });
  s.origin = "random (Perrine (2011) §3.1, seed " + std::to_string(spec.seed) + ")";
  return s;
}

}  // namespace ringpatch::run
