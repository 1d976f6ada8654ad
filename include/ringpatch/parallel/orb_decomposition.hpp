// ringpatch/parallel/orb_decomposition.hpp — orthogonal recursive bisection of the patch plane
// (x, y; z is unbounded) into one domain per rank. Each cut splits a group of ranks at the
// weighted median of the particles in its box, along the box's longer side, so the cost-weighted
// ORB that gravity and collisions need is this class with non-unit weights.
#pragma once

#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::parallel {

struct Box2 {
  double lo[2];
  double hi[2];
};

class OrbDecomposition {
 public:
  // One domain covering everything (a single rank, or before the first build).
  OrbDecomposition() = default;

  // Collective. `weights` empty means one per particle. `box` bounds the domain of the patch.
  void build(const Communicator& comm, const ParticleStore& particles, const Box2& box,
             const std::vector<double>& weights = {});

  int owner(double x, double y) const;
  int ranks() const { return ranks_; }

  // The cut tree as flat rows (axis, cut, below, above, rank), for checkpoints: a restart on the
  // same rank count adopts the same domains, which keeps runs with gravity bit for bit.
  std::vector<double> to_rows() const;
  static constexpr int row_width = 5;
  // Adopts rows written by to_rows() for `ranks` ranks.
  void from_rows(const std::vector<double>& rows, int ranks);

 private:
  struct Node {
    int axis = -1;  // -1: leaf
    double cut = 0;
    int below = -1, above = -1;  // child nodes
    int rank = 0;                // leaf: the owning rank
  };
  std::vector<Node> nodes_{Node{}};
  int ranks_ = 1;
};

}  // namespace ringpatch::parallel
