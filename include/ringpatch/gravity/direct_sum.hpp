// ringpatch/gravity/direct_sum.hpp — the reference: direct summation over every source and every
// replica offset, with the same softening and kernel as the tree. O(N M K); for tests and for the
// force errors that scripts/bench/ reports.
#pragma once

#include <vector>

#include "ringpatch/core/vector.hpp"
#include "ringpatch/gravity/interactions.hpp"

namespace ringpatch::gravity {

std::vector<Acceleration> direct_sum(const std::vector<double>& tx, const std::vector<double>& ty,
                                     const std::vector<double>& tz, const SourceParticles& sources,
                                     const std::vector<Vec3>& offsets, double softening, double g);

}  // namespace ringpatch::gravity
