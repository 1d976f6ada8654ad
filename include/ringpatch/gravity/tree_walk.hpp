// ringpatch/gravity/tree_walk.hpp — the tree walk: per bucket of the target tree, interaction
// lists from each source tree and replica offset, evaluated by the kernels of interactions.hpp.
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/core/vector.hpp"
#include "ringpatch/gravity/interactions.hpp"
#include "ringpatch/gravity/kd_tree.hpp"

// Opening criterion: a cell is used as a multipole for a bucket when the gap d between the
// bucket's bounding box and the cell's bounding box satisfies d theta > b_max, b_max the largest
// distance from the cell's centre of mass to a point of its box. Every target is then farther
// than b_max / theta from every source of the cell and from its centre of mass, so the truncation
// error of the expansion is bounded by a power of theta for every theta < 1, wherever the centre
// of mass lies (Salmon & Warren 1994, J. Comp. Phys. 111, 136, discuss the unbounded worst cases
// of the plain Barnes-Hut size/distance test). Measuring the gap to the cell's box rather than to
// its centre of mass was measured (docs/tradeoffs.md) to give the same error per interaction with
// a smoother error-versus-theta curve in the replicated patch. theta = 0 opens every cell: the
// exact direct sum.
namespace ringpatch::gravity {

struct WalkSettings {
  double theta = 0.5;
  double softening = 0;
  double gravitational_constant = 0;
  int multipole_order = 4;        // 2: quadrupole, 3: + octupole, 4: + hexadecapole
  bool single_precision = false;  // the float kernels of float_walk.hpp instead of double
};

struct WalkStats {
  std::uint64_t particle_interactions = 0;
  std::uint64_t cell_interactions = 0;
  std::uint64_t forced_cells = 0;  // multipole leaves of a pruned tree used despite the test
  WalkStats& operator+=(const WalkStats& o) {
    particle_interactions += o.particle_interactions;
    cell_interactions += o.cell_interactions;
    forced_cells += o.forced_cells;
    return *this;
  }
};

// True when `cell`, displaced by `offset`, may act as a multipole on every point of the box.
bool accepts(const Cell& cell, const double lo[3], const double hi[3], const Vec3& offset,
             double theta);

// Adds to `out` (indexed in the target tree's order) the field of `sources` seen through every
// offset. `cost` (optional, per target) receives the number of interactions of its bucket.
WalkStats walk(const KdTree& targets, const KdTree& sources, const std::vector<Vec3>& offsets,
               const WalkSettings& settings, std::vector<Acceleration>& out,
               std::vector<double>* cost = nullptr);

}  // namespace ringpatch::gravity
