// ringpatch/run/assemble_modules.hpp — the physics modules a run's parameters enable, each built
// from its settings (XSettings::from(config::Settings)) and wired into the Simulation. A module
// the scene does not enable is not created, so it costs nothing.
#pragma once

#include <memory>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::run {

// The modules the run reports on (null when not enabled); the Simulation owns them.
struct Modules {
  gravity::SelfGravity* gravity = nullptr;
  collide::Collisions* collisions = nullptr;
  std::shared_ptr<aggregate::Aggregates> aggregates;
};

// Self-gravity, the perturber, the random wrap, collisions (and their repulsion) and aggregates,
// as enabled; the aggregates adopt the bodies of `stored` (a file's /Aggregates) or assemble them
// from the particles' AggregateIDs.
Modules assemble_modules(Simulation& sim, const Scene& scene, const parallel::Communicator& comm,
                         const config::Params& params, const aggregate::AggregateTable* stored);

}  // namespace ringpatch::run
