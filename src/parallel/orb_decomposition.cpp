// src/parallel/orb_decomposition.cpp — level-by-level ORB: at each level every group of ranks
// is bisected at the cut that puts the wanted share of the weight below it, found by bisection on
// the coordinate with one all-reduce per iteration for all groups at once.
#include "ringpatch/parallel/orb_decomposition.hpp"

#include <cmath>

namespace ringpatch::parallel {
namespace {

struct Group {
  int node;
  int first_rank, ranks;
  Box2 box;
};

bool inside(const Box2& b, double x, double y) {
  return x >= b.lo[0] && x < b.hi[0] && y >= b.lo[1] && y < b.hi[1];
}

}  // namespace

void OrbDecomposition::build(const Communicator& comm, const ParticleStore& p, const Box2& box,
                             const std::vector<double>& weights) {
  ranks_ = comm.size();
  nodes_.assign(1, Node{});
  std::vector<Group> open{{0, 0, ranks_, box}};
  const auto& x = p.position[0];
  const auto& y = p.position[1];
  auto weight = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };

  while (!open.empty()) {
    std::vector<Group> splitting, next;
    for (const auto& g : open) {
      if (g.ranks == 1)
        nodes_[static_cast<std::size_t>(g.node)].rank = g.first_rank;
      else
        splitting.push_back(g);
    }
    if (splitting.empty()) break;
    const std::size_t n = splitting.size();
    std::vector<int> axis(n);
    std::vector<double> lo(n), hi(n), target(n), totals(n, 0.0);
    for (std::size_t g = 0; g < n; ++g) {
      const Box2& b = splitting[g].box;
      axis[g] = (b.hi[0] - b.lo[0]) >= (b.hi[1] - b.lo[1]) ? 0 : 1;
      lo[g] = b.lo[axis[g]];
      hi[g] = b.hi[axis[g]];
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t g = 0; g < n; ++g)
        if (inside(splitting[g].box, x[i], y[i])) totals[g] += weight(i);
    comm.sum_in_place(totals);
    for (std::size_t g = 0; g < n; ++g)
      target[g] = totals[g] * (splitting[g].ranks / 2) / splitting[g].ranks;

    // Bisection on the cut; 60 halvings reach round-off of the box size.
    std::vector<double> cut(n);
    for (int iteration = 0; iteration < 60; ++iteration) {
      std::vector<double> below(n, 0.0);
      for (std::size_t g = 0; g < n; ++g) cut[g] = 0.5 * (lo[g] + hi[g]);
      for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::size_t g = 0; g < n; ++g) {
          if (!inside(splitting[g].box, x[i], y[i])) continue;
          const double c = axis[g] == 0 ? x[i] : y[i];
          if (c < cut[g]) below[g] += weight(i);
        }
      }
      comm.sum_in_place(below);
      for (std::size_t g = 0; g < n; ++g) (below[g] < target[g] ? lo[g] : hi[g]) = cut[g];
    }
    for (std::size_t g = 0; g < n; ++g) {
      const Group& parent = splitting[g];
      const int left_ranks = parent.ranks / 2;
      Node node;
      node.axis = axis[g];
      node.cut = cut[g];
      node.below = static_cast<int>(nodes_.size());
      node.above = node.below + 1;
      nodes_.push_back(Node{});
      nodes_.push_back(Node{});
      Box2 below_box = parent.box, above_box = parent.box;
      below_box.hi[axis[g]] = cut[g];
      above_box.lo[axis[g]] = cut[g];
      next.push_back({node.below, parent.first_rank, left_ranks, below_box});
      next.push_back(
          {node.above, parent.first_rank + left_ranks, parent.ranks - left_ranks, above_box});
      nodes_[static_cast<std::size_t>(parent.node)] = node;
    }
    open = std::move(next);
  }
}

int OrbDecomposition::owner(double x, double y) const {
  const Node* node = &nodes_[0];
  while (node->axis >= 0) {
    const double c = node->axis == 0 ? x : y;
    node = &nodes_[static_cast<std::size_t>(c < node->cut ? node->below : node->above)];
  }
  return node->rank;
}

std::vector<double> OrbDecomposition::to_rows() const {
  std::vector<double> rows;
  for (const Node& n : nodes_)
    rows.insert(rows.end(), {static_cast<double>(n.axis), n.cut, static_cast<double>(n.below),
                             static_cast<double>(n.above), static_cast<double>(n.rank)});
  return rows;
}

void OrbDecomposition::from_rows(const std::vector<double>& rows, int ranks) {
  nodes_.clear();
  for (std::size_t i = 0; i + row_width <= rows.size(); i += row_width) {
    Node n;
    n.axis = static_cast<int>(rows[i]);
    n.cut = rows[i + 1];
    n.below = static_cast<int>(rows[i + 2]);
    n.above = static_cast<int>(rows[i + 3]);
    n.rank = static_cast<int>(rows[i + 4]);
    nodes_.push_back(n);
  }
  if (nodes_.empty()) nodes_.push_back(Node{});
  ranks_ = ranks;
}

}  // namespace ringpatch::parallel
