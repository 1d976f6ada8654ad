// ringpatch/integrate/simulation.hpp — the state of a run on one rank (its particles, step, time)
// and the step pipeline of the enabled modules:
//   opening kick -> drift -> boundaries (wrap, shear) -> migrate -> forces -> closing kick.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/integrate/force_module.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/parallel/orb_decomposition.hpp"
#include "ringpatch/scene/scene.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch {

struct StepStats {
  std::uint64_t collisions = 0;  // filled by the collision module (issue 4)
  std::uint64_t aggregates = 0;  // filled by the aggregate module (issue 5)
  std::size_t wraps = 0;         // on this rank
  std::size_t migrated = 0;      // sent by this rank
};

class Simulation {
 public:
  // `particles` are this rank's share (any distribution); `start_time` is the time of step 0.
  Simulation(const Scene& scene, const parallel::Communicator& comm, ParticleStore particles,
             std::uint64_t particle_count, double start_time, std::int64_t step);

  void add_force(std::unique_ptr<ForceModule> module);

  // Rebuilds the domain decomposition and sends particles to their owners (collective).
  void rebalance();
  // One leapfrog step (collective).
  StepStats advance();

  double time() const { return start_time_ + static_cast<double>(step_) * scene_.dt; }
  std::int64_t step() const { return step_; }
  double start_time() const { return start_time_; }
  std::uint64_t particle_count() const { return particle_count_; }
  const Scene& scene() const { return scene_; }
  const ParticleStore& particles() const { return particles_; }
  ParticleStore& particles() { return particles_; }

 private:
  void compute_forces();

  Scene scene_;
  const parallel::Communicator& comm_;
  ParticleStore particles_;
  std::uint64_t particle_count_;
  double start_time_;
  std::int64_t step_;
  ShearedBoundary boundary_;
  parallel::OrbDecomposition domains_;
  std::vector<std::unique_ptr<ForceModule>> forces_;
  AccelerationField accelerations_;
  bool forces_current_ = false;
};

}  // namespace ringpatch
