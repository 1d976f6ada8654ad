// src/gravity/tree_walk.cpp — bucket-wise interaction lists and kernels; OpenMP threads share
// the buckets (each bucket is one thread's, so results do not depend on the thread count).
#include "ringpatch/gravity/tree_walk.hpp"

#include <algorithm>

namespace ringpatch::gravity {

bool accepts(const Cell& cell, const double lo[3], const double hi[3], const Vec3& offset,
             double theta) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double cell_lo = cell.lo[k] + offset[k], cell_hi = cell.hi[k] + offset[k];
    const double gap = std::max({lo[k] - cell_hi, cell_lo - hi[k], 0.0});
    d2 += gap * gap;
  }
  return d2 * theta * theta > cell.b_max * cell.b_max;
}

namespace {

struct Lists {
  CellList cells;
  SourceParticles particles;
  std::vector<std::int32_t> stack;
  void clear() {
    cells.clear();
    for (auto* c : {&particles.x, &particles.y, &particles.z, &particles.mass}) c->clear();
  }
};

void collect(const Cell& bucket, const KdTree& sources, const Vec3& offset, double theta, Lists& l,
             WalkStats& stats) {
  const auto& cells = sources.cells();
  const auto& p = sources.particles();
  l.stack.clear();
  l.stack.push_back(0);
  while (!l.stack.empty()) {
    const Cell& c = cells[static_cast<std::size_t>(l.stack.back())];
    l.stack.pop_back();
    if (c.moments.mass == 0) continue;
    if (accepts(c, bucket.lo, bucket.hi, offset, theta)) {
      l.cells.push(c.moments, offset[0], offset[1], offset[2]);
    } else if (!c.leaf()) {
      l.stack.push_back(c.first_child);
      l.stack.push_back(c.first_child + 1);
    } else if (c.end > c.begin) {
      for (std::int32_t i = c.begin; i < c.end; ++i) {
        const auto k = static_cast<std::size_t>(i);
        l.particles.x.push_back(p.x[k] + offset[0]);
        l.particles.y.push_back(p.y[k] + offset[1]);
        l.particles.z.push_back(p.z[k] + offset[2]);
        l.particles.mass.push_back(p.mass[k]);
      }
    } else {
      // A cell another rank sent unopened: its test passed for this whole domain, so it only
      // fails here through round-off at the domain edge. Use it; count it.
      l.cells.push(c.moments, offset[0], offset[1], offset[2]);
      ++stats.forced_cells;
    }
  }
}

// The kernels over one bucket: both loops vectorise (over sources, over targets); build with
// RINGPATCH_NATIVE (the default) for the processor's full vector width.
void evaluate(const TargetBlock& t, const Lists& l, int order, double g, double eps2) {
  const auto& lp = l.particles;
  for (std::size_t i = 0; i < t.n; ++i) {
    Acceleration a;
    add_particles(a, t.x[i], t.y[i], t.z[i], lp.x.data(), lp.y.data(), lp.z.data(), lp.mass.data(),
                  lp.size(), g, eps2);
    t.ax[i] += a.x;
    t.ay[i] += a.y;
    t.az[i] += a.z;
    t.phi[i] += a.potential;
  }
  const CellList& c = l.cells;
  for (std::size_t j = 0; j < c.size(); ++j) {
    const Multipole& m = *c.moments[j];
    switch (order) {
      case 2:
        add_cell<2>(t, m, c.x[j], c.y[j], c.z[j], g, eps2);
        break;
      case 3:
        add_cell<3>(t, m, c.x[j], c.y[j], c.z[j], g, eps2);
        break;
      default:
        add_cell<4>(t, m, c.x[j], c.y[j], c.z[j], g, eps2);
        break;
    }
  }
}

}  // namespace

WalkStats walk(const KdTree& targets, const KdTree& sources, const std::vector<Vec3>& offsets,
               const WalkSettings& s, std::vector<Acceleration>& out, std::vector<double>* cost) {
  WalkStats total;
  if (sources.empty() || targets.particles().size() == 0) return total;
  std::vector<std::int32_t> buckets;
  for (std::size_t c = 0; c < targets.cells().size(); ++c)
    if (targets.cells()[c].leaf() && targets.cells()[c].end > targets.cells()[c].begin)
      buckets.push_back(static_cast<std::int32_t>(c));
  const double g = s.gravitational_constant, eps2 = s.softening * s.softening;
  const auto& tp = targets.particles();
  const auto n_buckets = static_cast<std::int64_t>(buckets.size());
#pragma omp parallel
  {
    Lists lists;
    WalkStats stats;
#pragma omp for schedule(dynamic, 4) nowait
    for (std::int64_t b = 0; b < n_buckets; ++b) {
      const Cell& bucket =
          targets.cells()[static_cast<std::size_t>(buckets[static_cast<std::size_t>(b)])];
      lists.clear();
      for (const Vec3& offset : offsets) collect(bucket, sources, offset, s.theta, lists, stats);
      const auto first = static_cast<std::size_t>(bucket.begin);
      const auto members = static_cast<std::size_t>(bucket.end - bucket.begin);
      double ax[64], ay[64], az[64], phi[64];
      // Buckets hold at most bucket_size targets; evaluate them in blocks of 64.
      for (std::size_t block = 0; block < members; block += 64) {
        const std::size_t n = std::min<std::size_t>(64, members - block);
        std::fill(ax, ax + n, 0.0);
        std::fill(ay, ay + n, 0.0);
        std::fill(az, az + n, 0.0);
        std::fill(phi, phi + n, 0.0);
        const std::size_t k = first + block;
        const TargetBlock t{tp.x.data() + k, tp.y.data() + k, tp.z.data() + k, n, ax, ay, az, phi};
        evaluate(t, lists, s.multipole_order, g, eps2);
        for (std::size_t i = 0; i < n; ++i) {
          out[k + i].x += ax[i];
          out[k + i].y += ay[i];
          out[k + i].z += az[i];
          out[k + i].potential += phi[i];
          if (cost)
            (*cost)[k + i] += static_cast<double>(lists.particles.size() + lists.cells.size());
        }
      }
      stats.particle_interactions += members * lists.particles.size();
      stats.cell_interactions += members * lists.cells.size();
    }
#pragma omp critical
    total += stats;
  }
  return total;
}

}  // namespace ringpatch::gravity
