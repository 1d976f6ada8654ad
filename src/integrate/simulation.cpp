// src/integrate/simulation.cpp — the step pipeline.
#include "ringpatch/integrate/simulation.hpp"

#include <cmath>
#include <limits>

#include "ringpatch/integrate/leapfrog.hpp"
#include "ringpatch/parallel/migration.hpp"

namespace ringpatch {

Simulation::Simulation(const Scene& scene, const parallel::Communicator& comm,
                       ParticleStore particles, std::uint64_t particle_count, double start_time,
                       std::int64_t step)
    : scene_(scene),
      comm_(comm),
      particles_(std::move(particles)),
      particle_count_(particle_count),
      start_time_(start_time),
      step_(step),
      boundary_(scene) {}

void Simulation::add_force(std::unique_ptr<ForceModule> module) {
  forces_.push_back(std::move(module));
  forces_current_ = false;
}

void Simulation::set_drift(std::unique_ptr<DriftModule> module) {
  drift_ = std::move(module);
  forces_current_ = false;
}

void Simulation::set_random_wrap(std::unique_ptr<RandomWrap> wrap) {
  random_wrap_ = std::move(wrap);
}

void Simulation::set_aggregates(std::shared_ptr<BodyModule> module) {
  aggregates_ = std::move(module);
  forces_current_ = false;
}

parallel::Box2 Simulation::domain_box() const {
  if (scene_.has_boundaries())
    return {{-0.5 * scene_.lx, -0.5 * scene_.ly}, {0.5 * scene_.lx, 0.5 * scene_.ly}};
  // Inertial frame: the bounding box of all particles, a little enlarged so none sits on hi.
  double lo[2], hi[2];
  for (int k = 0; k < 2; ++k) {
    double l = std::numeric_limits<double>::max(), h = std::numeric_limits<double>::lowest();
    for (double v : particles_.position[k]) {
      l = std::min(l, v);
      h = std::max(h, v);
    }
    lo[k] = comm_.min(l);
    hi[k] = comm_.max(h);
    if (!(lo[k] <= hi[k])) lo[k] = hi[k] = 0;  // no particles anywhere
    const double pad = 1e-9 * (hi[k] - lo[k]) + 1e-300;
    lo[k] -= pad;
    hi[k] += pad;
  }
  return {{lo[0], lo[1]}, {hi[0], hi[1]}};
}

void Simulation::rebalance() {
  domains_.build(comm_, particles_, domain_box());
  parallel::migrate(comm_, domains_, particles_);
  forces_current_ = false;
}

void Simulation::adopt_decomposition(const parallel::OrbDecomposition& domains) {
  domains_ = domains;
  parallel::migrate(comm_, domains_, particles_);
  forces_current_ = false;
}

std::vector<double> Simulation::cost_weights() const {
  std::vector<double> weights;
  for (const auto& f : forces_) {
    const std::vector<double>* c = f->costs();
    if (!c || c->size() != particles_.size()) continue;
    if (weights.empty()) weights.assign(particles_.size(), 1.0);  // a floor for the step itself
    for (std::size_t i = 0; i < weights.size(); ++i) weights[i] += (*c)[i];
  }
  return weights;
}

void Simulation::rebalance_if_uneven() {
  if (comm_.size() == 1 || step_ % rebalance_interval != 0) return;
  const std::vector<double> weights = cost_weights();
  double local = 0;
  for (double w : weights) local += w;
  if (!comm_.any(!weights.empty())) return;
  const double busiest = comm_.max(local), mean = comm_.sum(local) / comm_.size();
  if (busiest > rebalance_threshold * mean)
    domains_.build(comm_, particles_, domain_box(), weights);
}

void Simulation::compute_forces() {
  if (drift_) {
    current_stats_ = StepStats{};
    drift_->inspect(particles_, time(), current_stats_);
  }
  forces_current_ = true;
  if (!forces_.empty()) {  // else no acceleration array at all: a force-free scene pays nothing
    accelerations_.zero(particles_.size());
    for (auto& f : forces_) f->add_accelerations(particles_, time(), accelerations_);
  }
  if (aggregates_) aggregates_->take_loads(particles_, accelerations_);
}

void Simulation::ensure_forces() {
  if (!forces_current_) compute_forces();
}

StepStats Simulation::advance() {
  StepStats stats;
  ensure_forces();
  opening_kick(particles_, scene_, accelerations_);
  if (aggregates_) aggregates_->after_opening_kick(particles_, time());
  if (drift_)
    drift_->drift(particles_, time(), scene_.dt, stats);
  else if (aggregates_)
    aggregates_->drift(particles_, time(), scene_.dt);
  else
    drift(particles_, scene_.dt);
  ++step_;
  if (random_wrap_) stats.random_wraps = random_wrap_->apply(particles_, step_);
  if (scene_.has_boundaries()) stats.wraps = boundary_.wrap(particles_, time());
  if (aggregates_) aggregates_->after_wrap(time(), particles_, random_wrap_.get(), step_);
  rebalance_if_uneven();  // costs still match the particle order: nothing has moved between ranks
  stats.migrated = parallel::migrate(comm_, domains_, particles_);
  forces_current_ = false;
  compute_forces();
  closing_kick(particles_, scene_, accelerations_);
  if (aggregates_) aggregates_->after_closing_kick(particles_, accelerations_, time(), stats);
  stats.overlaps = current_stats_.overlaps;
  stats.deepest_overlap = current_stats_.deepest_overlap;
  stats.overlap_volume_fraction = current_stats_.overlap_volume_fraction;
  stats.has_collisions = current_stats_.has_collisions;
  return stats;
}

}  // namespace ringpatch
