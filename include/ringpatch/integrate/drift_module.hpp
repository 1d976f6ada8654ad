// ringpatch/integrate/drift_module.hpp — the interface of a module that replaces the plain drift
// of the leapfrog (collisions: Perrine (2011) §2.1, events predicted on the straight drift paths),
// and what one step reports (StepStats). A scene without such a module drifts with the plain loop
// of leapfrog.cpp and pays nothing.
#pragma once

#include <cstdint>
#include <string>

#include "ringpatch/core/particle_store.hpp"

namespace ringpatch {

struct StepStats {
  std::uint64_t collisions = 0;  // resolved in the step, each once (all ranks)
  std::uint64_t aggregates = 0;  // filled by the aggregate module
  std::size_t wraps = 0;         // on this rank
  std::size_t random_wraps = 0;  // re-entries by the random wrap, on this rank
  std::size_t migrated = 0;      // sent by this rank
  // Overlapping pairs at the end of the step (all ranks; Perrine (2011) §2.3.6).
  std::uint64_t overlaps = 0;
  double deepest_overlap = 0;          // (R1 + R2 - d) / min(R1, R2)
  double overlap_volume_fraction = 0;  // overlapped volume / particle volume
  bool has_collisions = false;         // a collision module filled the fields above
};

class DriftModule {
 public:
  virtual ~DriftModule() = default;
  virtual std::string name() const = 0;
  // Collective. Moves the particles over the drift [time, time + dt] at their drift velocities
  // and resolves what happens on the way (velocities, spins, P_y change; positions end at the
  // end of the drift); adds its figures to `stats`.
  virtual void drift(ParticleStore& particles, double time, double dt, StepStats& stats) = 0;
  // Collective. Looks at the particles where they are now (after wrap and migration, before the
  // forces are evaluated), e.g. for overlaps; may reorder them (nothing else holds their order
  // at that point).
  virtual void inspect(ParticleStore& particles, double time, StepStats& stats) = 0;
};

}  // namespace ringpatch
