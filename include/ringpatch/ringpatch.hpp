// ringpatch/ringpatch.hpp — the public API of the ringpatch library in one include: parameters,
// the scene, particles, the simulation and its module interfaces, the physics modules, state
// files, random ring initial conditions, units, the communicator, and version(). What this file
// includes is what docs/library.md promises to keep stable; other headers may change.
#pragma once

#include <string>

// Parameters: the schema of every key and a resolved set (parse TOML, defaults, set).
#include "ringpatch/config/params.hpp"
#include "ringpatch/config/schema.hpp"
// Errors (one exception type with an exit code), constants and characteristic scales.
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/core/units.hpp"
// Particles as structure-of-arrays columns, and Vec3.
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/core/vector.hpp"
// What is simulated, and Perrine (2011) §3.1's random ring initial conditions.
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/scene.hpp"
// The step pipeline and the interfaces of the modules plugged into it.
#include "ringpatch/integrate/body_module.hpp"
#include "ringpatch/integrate/drift_module.hpp"
#include "ringpatch/integrate/force_module.hpp"
#include "ringpatch/integrate/simulation.hpp"
// The physics modules: self-gravity, collisions, rigid aggregates.
#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
// Snapshots, checkpoints and initial-condition files.
#include "ringpatch/io/state_file.hpp"
// MPI: the session and the communicator every collective call takes.
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch {

// The library's version, "MAJOR.MINOR.PATCH" (the CMake project version it was built as).
std::string version();

}  // namespace ringpatch
