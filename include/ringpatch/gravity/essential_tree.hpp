// ringpatch/gravity/essential_tree.hpp — locally essential trees (Salmon 1991; Warren & Salmon
// 1993): what one rank's tree must show another rank. Every cell that the opening criterion
// accepts for the receiver's whole domain box (seen through every replica offset) is sent as a
// multipole leaf; cells it rejects are opened, down to the particles of the buckets. Because a
// bucket lies inside the domain box, the receiver's walk never needs more than it got.
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

#include "ringpatch/core/vector.hpp"
#include "ringpatch/gravity/kd_tree.hpp"
#include "ringpatch/gravity/tree_walk.hpp"

namespace ringpatch::gravity {

struct Box3 {
  double lo[3], hi[3];
  bool empty = true;
};
static_assert(std::is_trivially_copyable_v<Box3>);

// Bounding box of points (empty for none).
Box3 bounding_box(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& z);

// The part of `tree` that a receiver whose particles lie in `box` needs, for the opening test of
// `settings`; with the accuracy test, `field` is the least field scale of the receiver's buckets.
KdTree essential_tree(const KdTree& tree, const Box3& box, const std::vector<Vec3>& offsets,
                      const WalkSettings& settings, double field = 0);

// Flat byte form for Communicator::exchange, and back (a buffer may hold several trees).
void serialize(const KdTree& tree, std::vector<std::byte>& out);
std::vector<KdTree> deserialize_all(const std::vector<std::byte>& in);

}  // namespace ringpatch::gravity
