// ringpatch/integrate/force_module.hpp — the interface through which physics modules add
// position-dependent accelerations (self-gravity, perturbers) to the leapfrog kicks. The step
// pipeline holds only the modules a scene enables; with none, no acceleration array exists.
#pragma once

#include <string>
#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/integrate/leapfrog.hpp"

namespace ringpatch {

class ForceModule {
 public:
  virtual ~ForceModule() = default;
  virtual std::string name() const = 0;
  // Adds this module's accelerations at the particles' current positions and time to `field`
  // (already sized and zeroed by the pipeline).
  virtual void add_accelerations(const ParticleStore& particles, double time,
                                 AccelerationField& field) = 0;
  // Work per particle of the last evaluation (same order as the particles then), the weights of
  // the cost-weighted domain decomposition; nullptr when the module's cost is negligible.
  virtual const std::vector<double>* costs() const { return nullptr; }
};

}  // namespace ringpatch
