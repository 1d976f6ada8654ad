// ringpatch/integrate/simulation.hpp — the state of a run on one rank (its particles, step, time)
// and the step pipeline of the enabled modules:
//   opening kick -> drift (with collisions) -> boundaries (wrap, shear) -> migrate
//   -> inspection (overlaps) -> forces -> closing kick; a BodyModule (the aggregates) hooks in
//   after each kick, into the drift and after the wrap (integrate/body_module.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/integrate/body_module.hpp"
#include "ringpatch/integrate/drift_module.hpp"
#include "ringpatch/integrate/force_module.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/parallel/orb_decomposition.hpp"
#include "ringpatch/scene/random_wrap.hpp"
#include "ringpatch/scene/scene.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch {

class Simulation {
 public:
  // `particles` are this rank's share (any distribution); `start_time` is the time of step 0.
  Simulation(const Scene& scene, const parallel::Communicator& comm, ParticleStore particles,
             std::uint64_t particle_count, double start_time, std::int64_t step);

  void add_force(std::unique_ptr<ForceModule> module);
  // Replaces the plain drift (at most one such module: collisions).
  void set_drift(std::unique_ptr<DriftModule> module);
  // Rigid aggregates (Perrine (2011) §2.3, aggregate::Aggregates): kicks and drift of their COMs
  // and spins around the particles' own. The module must already have adopted the particles'
  // bodies; whoever needs its concrete type keeps its own pointer.
  void set_aggregates(std::shared_ptr<BodyModule> module);
  // The random-wrap azimuthal boundary (Perrine (2011) §5.1.1); without it, periodic.
  void set_random_wrap(std::unique_ptr<RandomWrap> wrap);
  const RandomWrap* random_wrap() const { return random_wrap_.get(); }

  // Rebuilds the domain decomposition and sends particles to their owners (collective).
  void rebalance();
  // Adopts a stored decomposition (a checkpoint's, same rank count) and migrates (collective).
  void adopt_decomposition(const parallel::OrbDecomposition& domains);
  const parallel::OrbDecomposition& decomposition() const { return domains_; }
  // One leapfrog step (collective).
  StepStats advance();
  // Evaluates the forces at the current positions if they are not current (collective).
  void ensure_forces();

  // What the drift module saw at the current positions (overlaps), for outputs.
  const StepStats& current_stats() const { return current_stats_; }
  // Accelerations of the force modules at the current positions (empty without modules).
  const AccelerationField& accelerations() const { return accelerations_; }
  // Steps between checks of the cost balance of the domains (cost-weighted ORB).
  static constexpr std::int64_t rebalance_interval = 16;
  // Rebuild the domains when the busiest rank carries more than this times the mean cost.
  static constexpr double rebalance_threshold = 1.1;

  double time() const { return start_time_ + static_cast<double>(step_) * scene_.dt; }
  std::int64_t step() const { return step_; }
  double start_time() const { return start_time_; }
  std::uint64_t particle_count() const { return particle_count_; }
  const Scene& scene() const { return scene_; }
  const ParticleStore& particles() const { return particles_; }
  ParticleStore& particles() { return particles_; }

 private:
  // Inspection by the drift module, then the forces (positions have changed).
  void compute_forces();
  parallel::Box2 domain_box() const;
  // Cost weights of the particles (sum over modules), or empty when no module reports costs.
  std::vector<double> cost_weights() const;
  void rebalance_if_uneven();

  Scene scene_;
  const parallel::Communicator& comm_;
  ParticleStore particles_;
  std::uint64_t particle_count_;
  double start_time_;
  std::int64_t step_;
  ShearedBoundary boundary_;
  parallel::OrbDecomposition domains_;
  std::vector<std::unique_ptr<ForceModule>> forces_;
  std::unique_ptr<DriftModule> drift_;
  std::shared_ptr<BodyModule> aggregates_;
  std::unique_ptr<RandomWrap> random_wrap_;
  StepStats current_stats_;
  AccelerationField accelerations_;
  bool forces_current_ = false;
};

}  // namespace ringpatch
