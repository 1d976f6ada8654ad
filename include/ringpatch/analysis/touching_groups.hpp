// ringpatch/analysis/touching_groups.hpp — gravitational aggregates (Perrine (2011) §3.2):
// friends-of-friends groups of touching particles, bonded or not, sized like bonded bodies.
#pragma once

#include <cstddef>
#include <vector>

#include "ringpatch/analysis/body_sizes.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

// Several ranks: each holds the particles of its ORB domain; contacts across domains come from the
// collision search's known set (ghosts and images, collide/known_set.hpp), groups that span ranks
// are joined on the root with the periodic shifts between their parts, and each such group is
// sized on one rank. The result does not depend on the rank count.
namespace ringpatch::analysis {

struct TouchingGroups {
  // This rank's share: groups of two or more particles (aggregate = their smallest particle id,
  // in increasing order), and the particles touching no other.
  std::vector<BodySize> groups;
  std::vector<BodySize> singles;
  std::size_t percolating = 0;  // groups that reach their own periodic image (all ranks; unsized)
  std::size_t spanning = 0;     // groups with members on more than one rank (all ranks)
};

// Collective. Particles i, j touch when their centres are closer than (R_i + R_j)(1 + tolerance);
// the images are those of `scene`'s boundaries at `time` (the shear offset s(t)).
TouchingGroups touching_groups(const parallel::Communicator& comm, const ParticleStore& p,
                               const Scene& scene, double time, double tolerance);

}  // namespace ringpatch::analysis
