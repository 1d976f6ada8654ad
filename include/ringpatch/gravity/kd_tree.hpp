// ringpatch/gravity/kd_tree.hpp — the k-d tree of gravity sources: cells with bounding boxes and
// multipole moments through quadrupole, leaves ("buckets") holding at most bucket_size particles.
// The same structure serves a rank's own particles and the pruned trees other ranks send it
// (locally essential trees), whose unopened cells are multipole-only leaves.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace ringpatch::gravity {

// Moments about the centre of mass (d = particle - centre):
//   quadrupole: traceless Q_ij = sum m (3 d_i d_j - |d|^2 delta_ij), components xx xy xz yy yz zz;
//   octupole: raw sum m d_i d_j d_k (10 components, exponent order of multipole_terms.hpp) and
//     its trace sum m |d|^2 d_k;
//   hexadecapole: raw sum m d_i d_j d_k d_l (15 components), traces sum m |d|^2 d_k d_l
//     (xx xy xz yy yz zz) and sum m |d|^4.
// The kernels form the symmetric trace-free parts from raw moment and traces (interactions.hpp).
struct Multipole {
  double mass = 0;
  double centre[3] = {0, 0, 0};
  double quadrupole[6] = {0, 0, 0, 0, 0, 0};
  double octupole[10] = {};
  double octupole_trace[3] = {};
  double hexadecapole[15] = {};
  double hexadecapole_trace[6] = {};
  double hexadecapole_trace2 = 0;
};

struct Cell {
  double lo[3], hi[3];  // bounding box of the particles below
  Multipole moments;
  double b_max = 0;               // largest distance from the centre of mass to a point of the box
  std::int32_t first_child = -1;  // children at first_child and first_child + 1; -1: a leaf
  std::int32_t begin = 0, end = 0;  // particles [begin, end) in tree order (empty: multipole leaf)
  bool leaf() const { return first_child < 0; }
};
static_assert(std::is_trivially_copyable_v<Cell>);

// Sources in tree order, structure of arrays.
struct SourceParticles {
  std::vector<double> x, y, z, mass;
  std::size_t size() const { return x.size(); }
};

class KdTree {
 public:
  KdTree() = default;
  // Builds over the given particles (copied in tree order); `order` maps tree position -> input
  // index. Splits each cell at the median of its longest side until at most bucket_size remain.
  // Subtrees are built by OpenMP tasks; the tree is the same bit for bit on any thread count.
  void build(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<double>& z, const std::vector<double>& mass, int bucket_size);
  // Adopts cells and particles as they are (a received locally essential tree).
  void adopt(std::vector<Cell> cells, SourceParticles particles);

  const std::vector<Cell>& cells() const { return cells_; }
  const SourceParticles& particles() const { return particles_; }
  const std::vector<std::int32_t>& order() const { return order_; }
  bool empty() const { return cells_.empty() || cells_[0].moments.mass == 0; }

 private:
  std::vector<Cell> cells_;
  SourceParticles particles_;
  std::vector<std::int32_t> order_;
};

}  // namespace ringpatch::gravity
