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
//
// The accuracy test (gravity.accuracy = alpha > 0) accepts a cell that passes the theta test
// (theta then only caps u = b_max / d) when the bound on the truncation error of its expansion
// is at most alpha times the field the bucket feels. The bound: the n-th term of the expansion
// of the field of a mass M whose sources lie within b of its centre, at r > b, has a gradient of
// at most (n + 1) G M b^n / r^(n+2) (|P_n| <= 1); summed over the omitted n > p,
//   |da| <= G M / r^2 u^(p+1) ((p + 2) - (p + 1) u) / (1 - u)^2,   u = b / r
// (Salmon & Warren 1994, J. Comp. Phys. 111, 136, §3: the same bound for the acceleration), with
// r >= d, the gap between the boxes, and p = multipole_order. The bucket's field |a| comes from a
// cheap first pass (estimate_bucket_fields: one point per bucket, theta 1, monopoles). As in
// Dehnen (2002, J. Comp. Phys. 179, 27, §3) and PKDGRAV3 (Potter et al. 2017), the force error
// is then controlled relative to the force itself: a particle in a dense clump, whose own field
// is strong, accepts far cells that theta would open, and a particle where the field is weak
// opens more. The bound is pessimistic (terms of random sign, |P_n| well below 1), so the rms
// relative error comes out one to two orders of magnitude below alpha (docs/tradeoffs.md).
namespace ringpatch::gravity {

struct WalkSettings {
  double theta = 0.5;
  double softening = 0;
  double gravitational_constant = 0;
  int multipole_order = 4;        // 2: quadrupole, 3: + octupole, 4: + hexadecapole
  bool single_precision = false;  // the float kernels of float_walk.hpp instead of double
  double accuracy = 0;            // > 0: the accuracy test above, with theta as its cap
};

// The error bound of the accuracy test: G M / d^2 u^(p+1) ((p+2) - (p+1) u) / (1 - u)^2.
inline double truncation_bound(double gm, double b_max, double d, int order) {
  const double u = b_max / d;
  double up = u;
  for (int n = 0; n < order; ++n) up *= u;  // u^(p+1)
  return gm / (d * d) * up * ((order + 2) - (order + 1) * u) / ((1 - u) * (1 - u));
}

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
// The same with the accuracy test when settings.accuracy > 0, for a box whose field is at least
// `field` (m/s^2).
bool accepts(const Cell& cell, const double lo[3], const double hi[3], const Vec3& offset,
             const WalkSettings& settings, double field);

// The field at the centre of every bucket of `targets` from `sources` (added to `out`, indexed by
// target cell): theta 1, monopoles and particles softened by the bucket's half-diagonal. The
// scale the accuracy test compares its bound with.
void estimate_bucket_fields(const KdTree& targets, const KdTree& sources,
                            const std::vector<Vec3>& offsets, double gravitational_constant,
                            std::vector<Acceleration>& out);

// Adds to `out` (indexed in the target tree's order) the field of `sources` seen through every
// offset. `cost` (optional, per target) receives the number of interactions of its bucket.
// With settings.accuracy > 0, `field` (indexed by target cell) is each bucket's field scale.
WalkStats walk(const KdTree& targets, const KdTree& sources, const std::vector<Vec3>& offsets,
               const WalkSettings& settings, std::vector<Acceleration>& out,
               std::vector<double>* cost = nullptr, const std::vector<double>* field = nullptr);

}  // namespace ringpatch::gravity
