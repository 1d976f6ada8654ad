// ringpatch/analysis/touching_groups.hpp — gravitational aggregates (Perrine (2011) §3.2, last
// paragraph, its future work): friends-of-friends groups of particles that touch, bonded or not,
// through the sheared periodic images, measured like bonded bodies (body_sizes.hpp) so that the
// two size distributions can be compared on the same footing.
#pragma once

#include <vector>

#include "ringpatch/analysis/body_sizes.hpp"
#include "ringpatch/analysis/ring_structure.hpp"

namespace ringpatch::analysis {

struct TouchingGroups {
  std::vector<BodySize> groups;   // groups of two or more particles (aggregate = group index)
  std::vector<BodySize> singles;  // particles touching no other
  std::size_t percolating = 0;    // groups that reach their own periodic image (not sized)
};

// Particles i, j touch when their centres are closer than (R_i + R_j)(1 + tolerance).
TouchingGroups touching_groups(const ParticleStore& p, const PatchGeometry& g, double tolerance);

}  // namespace ringpatch::analysis
