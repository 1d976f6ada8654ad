// src/gravity/kd_tree.cpp — median-split k-d tree with quadrupole moments.
#include "ringpatch/gravity/kd_tree.hpp"

#include "ringpatch/gravity/multipole_terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ringpatch::gravity {
namespace {

// Adds a point mass m at d (from the centre) to the moments.
void add_moments(Multipole& M, double m, double dx, double dy, double dz) {
  const double d[3] = {dx, dy, dz};
  const double d2 = dx * dx + dy * dy + dz * dz;
  const int pair[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (int q = 0; q < 6; ++q) {
    const int a = pair[q][0], b = pair[q][1];
    M.quadrupole[q] += m * (3 * d[a] * d[b] - (a == b ? d2 : 0.0));
    M.hexadecapole_trace[q] += m * d2 * d[a] * d[b];
  }
  for (int k = 0; k < 3; ++k) M.octupole_trace[k] += m * d2 * d[k];
  M.hexadecapole_trace2 += m * d2 * d2;
  double px[5] = {1, dx, dx * dx, dx * dx * dx, dx * dx * dx * dx};
  double py[5] = {1, dy, dy * dy, dy * dy * dy, dy * dy * dy * dy};
  double pz[5] = {1, dz, dz * dz, dz * dz * dz, dz * dz * dz * dz};
  for (std::size_t t = 0; t < octupole_terms.size(); ++t) {
    const Monomial& k = octupole_terms[t];
    M.octupole[t] += m * px[k.a] * py[k.b] * pz[k.c];
  }
  for (std::size_t t = 0; t < hexadecapole_terms.size(); ++t) {
    const Monomial& k = hexadecapole_terms[t];
    M.hexadecapole[t] += m * px[k.a] * py[k.b] * pz[k.c];
  }
}

}  // namespace

void KdTree::build(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& z, const std::vector<double>& mass, int bucket_size) {
  const auto n = static_cast<std::int32_t>(x.size());
  const std::int32_t bucket = std::max(1, bucket_size);
  const std::vector<double>* coordinate[3] = {&x, &y, &z};
  order_.resize(static_cast<std::size_t>(n));
  std::iota(order_.begin(), order_.end(), 0);
  cells_.clear();
  cells_.reserve(static_cast<std::size_t>(4 * n / bucket + 2));
  Cell root;
  root.begin = 0;
  root.end = n;
  cells_.push_back(root);
  // Breadth first: every child has a larger index than its parent.
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    Cell cell = cells_[c];
    for (int k = 0; k < 3; ++k) {
      cell.lo[k] = n ? std::numeric_limits<double>::max() : 0.0;
      cell.hi[k] = n ? std::numeric_limits<double>::lowest() : 0.0;
    }
    for (std::int32_t i = cell.begin; i < cell.end; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double v =
            (*coordinate[k])[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
        cell.lo[k] = std::min(cell.lo[k], v);
        cell.hi[k] = std::max(cell.hi[k], v);
      }
    }
    if (cell.end - cell.begin > bucket) {
      int axis = 0;
      for (int k = 1; k < 3; ++k)
        if (cell.hi[k] - cell.lo[k] > cell.hi[axis] - cell.lo[axis]) axis = k;
      const std::int32_t middle = cell.begin + (cell.end - cell.begin) / 2;
      const auto& v = *coordinate[axis];
      std::nth_element(order_.begin() + cell.begin, order_.begin() + middle,
                       order_.begin() + cell.end, [&v](std::int32_t a, std::int32_t b) {
                         return v[static_cast<std::size_t>(a)] < v[static_cast<std::size_t>(b)];
                       });
      cell.first_child = static_cast<std::int32_t>(cells_.size());
      Cell below, above;
      below.begin = cell.begin;
      below.end = middle;
      above.begin = middle;
      above.end = cell.end;
      cells_.push_back(below);
      cells_.push_back(above);
    }
    cells_[c] = cell;
  }
  // Particles in tree order, so that every cell's particles are contiguous.
  particles_ = SourceParticles{};
  for (auto* column : {&particles_.x, &particles_.y, &particles_.z, &particles_.mass})
    column->resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto from = static_cast<std::size_t>(order_[i]);
    particles_.x[i] = x[from];
    particles_.y[i] = y[from];
    particles_.z[i] = z[from];
    particles_.mass[i] = mass[from];
  }
  for (auto c = cells_.rbegin(); c != cells_.rend(); ++c) finish_cell(*c);
}

void KdTree::finish_cell(Cell& c) const {
  // Every cell sums its own particles (contiguous in tree order): O(N log N) in all, and no
  // error-prone shifting of high-order moments between centres.
  Multipole m;
  const auto& p = particles_;
  for (std::int32_t i = c.begin; i < c.end; ++i) {
    const auto k = static_cast<std::size_t>(i);
    m.mass += p.mass[k];
    m.centre[0] += p.mass[k] * p.x[k];
    m.centre[1] += p.mass[k] * p.y[k];
    m.centre[2] += p.mass[k] * p.z[k];
  }
  if (m.mass > 0) {
    for (double& v : m.centre) v /= m.mass;
  } else {
    for (int k = 0; k < 3; ++k) m.centre[k] = 0.5 * (c.lo[k] + c.hi[k]);
  }
  for (std::int32_t i = c.begin; i < c.end; ++i) {
    const auto k = static_cast<std::size_t>(i);
    add_moments(m, p.mass[k], p.x[k] - m.centre[0], p.y[k] - m.centre[1], p.z[k] - m.centre[2]);
  }
  c.moments = m;
  // b_max: the farthest corner of the bounding box from the centre of mass bounds every particle.
  double b2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max(m.centre[k] - c.lo[k], c.hi[k] - m.centre[k]);
    b2 += d * d;
  }
  c.b_max = std::sqrt(b2);
}

void KdTree::adopt(std::vector<Cell> cells, SourceParticles particles) {
  cells_ = std::move(cells);
  particles_ = std::move(particles);
  order_.clear();
}

}  // namespace ringpatch::gravity
