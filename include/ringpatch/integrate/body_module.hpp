// ringpatch/integrate/body_module.hpp — the interface of a module that keeps bodies made of
// particles (rigid aggregates: Perrine (2011) §2.3) and carries them through the step: hooks after
// each kick, a drift of its own when no DriftModule runs, after the wrap, and the bodies' loads
// once the forces are known. A scene without such a module never calls any of them.
#pragma once

#include <cstdint>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/integrate/drift_module.hpp"
#include "ringpatch/integrate/leapfrog.hpp"
#include "ringpatch/scene/random_wrap.hpp"

namespace ringpatch {

class BodyModule {
 public:
  virtual ~BodyModule() = default;
  // After the particles' opening half kick at `time`.
  virtual void after_opening_kick(ParticleStore& particles, double time) = 0;
  // The drift [time, time + dt] when no DriftModule runs (the DriftModule moves the bodies
  // itself otherwise).
  virtual void drift(ParticleStore& particles, double time, double dt) = 0;
  // After the particles' wrap at `time`, `step` the new step; `random` is the random wrap that
  // re-entered particles before it (null without one).
  virtual void after_wrap(double time, ParticleStore& particles, RandomWrap* random,
                          std::int64_t step) = 0;
  // Collective. The bodies' loads from the accelerations at the current positions (empty field
  // without force modules).
  virtual void take_loads(const ParticleStore& particles,
                          const AccelerationField& accelerations) = 0;
  // After the particles' closing half kick at `time`; adds its figures to `stats`.
  virtual void after_closing_kick(ParticleStore& particles, const AccelerationField& accelerations,
                                  double time, StepStats& stats) = 0;
};

}  // namespace ringpatch
