// src/gravity/tree_walk.cpp — bucket-wise interaction lists and kernels; OpenMP threads share
// the buckets (each bucket is one thread's, so results do not depend on the thread count).
#include "ringpatch/gravity/tree_walk.hpp"

#include <algorithm>
#include <cmath>

#include "ringpatch/gravity/float_walk.hpp"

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

bool accepts(const Cell& cell, const double lo[3], const double hi[3], const Vec3& offset,
             const WalkSettings& s, double field) {
  if (!accepts(cell, lo, hi, offset, s.theta)) return false;
  if (s.accuracy <= 0) return true;
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double cell_lo = cell.lo[k] + offset[k], cell_hi = cell.hi[k] + offset[k];
    const double gap = std::max({lo[k] - cell_hi, cell_lo - hi[k], 0.0});
    d2 += gap * gap;
  }
  // In the walk's form (collect), so that both decide alike.
  return truncation_bound(cell.moments.mass, cell.b_max, std::sqrt(d2), s.multipole_order) <=
         s.accuracy * field / s.gravitational_constant;
}

namespace {

// What the walk reads of a source cell, packed (a Cell with its moments is ~440 bytes; the walk
// visits many cells per bucket and should not stream the moments through the cache).
struct Node {
  double lo[3], hi[3];
  double b_max2, b_max, mass;
  std::int32_t first_child, begin, end;
  bool massless, point;  // point: all mass at the centre (every moment zero)
};

struct Source {
  const KdTree& tree;
  std::vector<Node> nodes;
  std::vector<float> moments;  // moment_values of each cell (float kernels only)
  Source(const KdTree& t, bool single) : tree(t) {
    const auto& cells = t.cells();
    nodes.resize(cells.size());
    if (single) moments.resize(cells.size() * (FloatLists::cell_values - 3));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      Node& n = nodes[i];
      for (int k = 0; k < 3; ++k) {
        n.lo[k] = c.lo[k];
        n.hi[k] = c.hi[k];
      }
      n.b_max2 = c.b_max * c.b_max;
      n.b_max = c.b_max;
      n.mass = c.moments.mass;
      n.first_child = c.first_child;
      n.begin = c.begin;
      n.end = c.end;
      n.massless = c.moments.mass == 0;
      n.point = c.moments.hexadecapole_trace2 == 0;
      if (single) moment_values(c.moments, &moments[i * (FloatLists::cell_values - 3)]);
    }
  }
};

// The interaction list of a bucket as references: leaves whose particles act directly and cells
// that act as multipoles, each through one replica offset, in the order the walk found them.
struct Ref {
  std::int32_t index;  // a leaf's cell or an accepted cell
  std::int32_t offset;
};
struct Refs {
  std::vector<Ref> leaves, cells;
  std::size_t n_particles = 0;
  std::vector<std::int32_t> stack;
  void clear() {
    leaves.clear();
    cells.clear();
    n_particles = 0;
  }
};

// The accuracy test's part beyond theta: `tolerance` = accuracy * field / G.
struct ErrorTest {
  bool active = false;  // false: theta alone
  double tolerance = 0;
  int order = 4;
};

// Out of line: inlined into the walk it makes the double kernels' loops there ~1.7x slower
// (bench_gravity compare on the 2.85-orbit state, theta 0.5 double: 550-850 ms per force
// evaluation out of line, 1140-1430 ms inlined; the float rows are unchanged).
[[gnu::noinline]] void collect(const Source& source, const Cell& bucket, const Vec3& offset,
                               std::int32_t o, double theta, const ErrorTest& e, Refs& r,
                               WalkStats& stats) {
  const Node* nodes = source.nodes.data();
  r.stack.clear();
  r.stack.push_back(0);
  while (!r.stack.empty()) {
    const std::int32_t i = r.stack.back();
    r.stack.pop_back();
    const Node& c = nodes[i];
    if (c.massless) continue;
    // The test of accepts(), on the packed node.
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double cell_lo = c.lo[k] + offset[k], cell_hi = c.hi[k] + offset[k];
      const double gap = std::max({bucket.lo[k] - cell_hi, cell_lo - bucket.hi[k], 0.0});
      d2 += gap * gap;
    }
    if (d2 * theta * theta > c.b_max2 &&
        (!e.active || truncation_bound(c.mass, c.b_max, std::sqrt(d2), e.order) <= e.tolerance)) {
      r.cells.push_back({i, o});
    } else if (c.first_child >= 0) {
      r.stack.push_back(c.first_child);
      r.stack.push_back(c.first_child + 1);
    } else if (c.end > c.begin) {
      r.leaves.push_back({i, o});
      r.n_particles += static_cast<std::size_t>(c.end - c.begin);
    } else {
      // A cell another rank sent unopened: its test passed for this whole domain, so it only
      // fails here through round-off at the domain edge. Use it; count it.
      r.cells.push_back({i, o});
      ++stats.forced_cells;
    }
  }
}

// The double lists: sources displaced by their offsets.
struct Lists {
  CellList cells;
  SourceParticles particles;
  void fill(const Source& s, const Refs& r, const std::vector<Vec3>& offsets) {
    cells.clear();
    for (auto* c : {&particles.x, &particles.y, &particles.z, &particles.mass}) c->clear();
    const auto& p = s.tree.particles();
    for (const Ref& leaf : r.leaves) {
      const Node& c = s.nodes[static_cast<std::size_t>(leaf.index)];
      const Vec3& o = offsets[static_cast<std::size_t>(leaf.offset)];
      for (std::int32_t i = c.begin; i < c.end; ++i) {
        const auto k = static_cast<std::size_t>(i);
        particles.x.push_back(p.x[k] + o[0]);
        particles.y.push_back(p.y[k] + o[1]);
        particles.z.push_back(p.z[k] + o[2]);
        particles.mass.push_back(p.mass[k]);
      }
    }
    for (const Ref& cell : r.cells) {
      const Vec3& o = offsets[static_cast<std::size_t>(cell.offset)];
      cells.push(s.tree.cells()[static_cast<std::size_t>(cell.index)].moments, o[0], o[1], o[2]);
    }
  }
};

// The float lists, relative to the bucket's centre (ox, oy, oz); a point cell is a particle.
void fill_float(const Source& s, const Refs& r, const std::vector<Vec3>& offsets, double ox,
                double oy, double oz, FloatLists& f) {
  std::size_t points = 0;
  for (const Ref& cell : r.cells) points += s.nodes[static_cast<std::size_t>(cell.index)].point;
  f.reset(r.n_particles + points, r.cells.size() - points);
  const auto& p = s.tree.particles();
  std::size_t n_p = 0, n_c = 0;
  for (const Ref& leaf : r.leaves) {
    const Node& c = s.nodes[static_cast<std::size_t>(leaf.index)];
    const Vec3& o = offsets[static_cast<std::size_t>(leaf.offset)];
    for (std::int32_t i = c.begin; i < c.end; ++i) {
      const auto k = static_cast<std::size_t>(i);
      f.set_particle(n_p++, static_cast<float>(p.x[k] + o[0] - ox),
                     static_cast<float>(p.y[k] + o[1] - oy), static_cast<float>(p.z[k] + o[2] - oz),
                     static_cast<float>(p.mass[k]));
    }
  }
  constexpr std::size_t moment_count = FloatLists::cell_values - 3;
  for (const Ref& cell : r.cells) {
    const auto i = static_cast<std::size_t>(cell.index);
    const Multipole& m = s.tree.cells()[i].moments;
    const Vec3& o = offsets[static_cast<std::size_t>(cell.offset)];
    const auto x = static_cast<float>(m.centre[0] + o[0] - ox),
               y = static_cast<float>(m.centre[1] + o[1] - oy),
               z = static_cast<float>(m.centre[2] + o[2] - oz);
    if (s.nodes[i].point)
      f.set_particle(n_p++, x, y, z, static_cast<float>(m.mass));
    else
      f.set_cell(n_c++, x, y, z, &s.moments[i * moment_count]);
  }
}

// The double kernels over one bucket: both loops vectorise (over sources, over targets); build
// with RINGPATCH_NATIVE (the default) for the processor's full vector width.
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

void evaluate_double(const SourceParticles& tp, std::size_t first, std::size_t members,
                     const Lists& lists, int order, double g, double eps2,
                     std::vector<Acceleration>& out) {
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
    evaluate(t, lists, order, g, eps2);
    for (std::size_t i = 0; i < n; ++i) {
      out[k + i].x += ax[i];
      out[k + i].y += ay[i];
      out[k + i].z += az[i];
      out[k + i].potential += phi[i];
    }
  }
}

}  // namespace

void estimate_bucket_fields(const KdTree& targets, const KdTree& sources,
                            const std::vector<Vec3>& offsets, double g,
                            std::vector<Acceleration>& out) {
  if (sources.empty()) return;
  const Source source(sources, false);
  const auto& cells = targets.cells();
  const auto& p = sources.particles();
  const auto n_cells = static_cast<std::int64_t>(cells.size());
#pragma omp parallel
  {
    Refs refs;
    WalkStats stats;
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t b = 0; b < n_cells; ++b) {
      const Cell& bucket = cells[static_cast<std::size_t>(b)];
      if (!bucket.leaf() || bucket.end == bucket.begin) continue;
      refs.clear();
      for (std::size_t o = 0; o < offsets.size(); ++o)
        collect(source, bucket, offsets[o], static_cast<std::int32_t>(o), 1.0, ErrorTest{}, refs,
                stats);
      double centre[3], h2 = 0;
      for (int k = 0; k < 3; ++k) {
        centre[k] = 0.5 * (bucket.lo[k] + bucket.hi[k]);
        h2 += 0.25 * (bucket.hi[k] - bucket.lo[k]) * (bucket.hi[k] - bucket.lo[k]);
      }
      Acceleration a;
      auto add = [&](double x, double y, double z, double m) {
        const double dx = x - centre[0], dy = y - centre[1], dz = z - centre[2];
        const double r2 = dx * dx + dy * dy + dz * dz + h2;
        const double inv = r2 > 0 ? 1 / std::sqrt(r2) : 0.0, f = g * m * inv * inv * inv;
        a.x += f * dx;
        a.y += f * dy;
        a.z += f * dz;
      };
      for (const Ref& leaf : refs.leaves) {
        const Node& c = source.nodes[static_cast<std::size_t>(leaf.index)];
        const Vec3& o = offsets[static_cast<std::size_t>(leaf.offset)];
        for (std::int32_t i = c.begin; i < c.end; ++i) {
          const auto k = static_cast<std::size_t>(i);
          add(p.x[k] + o[0], p.y[k] + o[1], p.z[k] + o[2], p.mass[k]);
        }
      }
      for (const Ref& cell : refs.cells) {
        const Multipole& m = sources.cells()[static_cast<std::size_t>(cell.index)].moments;
        const Vec3& o = offsets[static_cast<std::size_t>(cell.offset)];
        add(m.centre[0] + o[0], m.centre[1] + o[1], m.centre[2] + o[2], m.mass);
      }
      Acceleration& to = out[static_cast<std::size_t>(b)];
      to.x += a.x;
      to.y += a.y;
      to.z += a.z;
    }
  }
}

WalkStats walk(const KdTree& targets, const KdTree& sources, const std::vector<Vec3>& offsets,
               const WalkSettings& s, std::vector<Acceleration>& out, std::vector<double>* cost,
               const std::vector<double>* field) {
  WalkStats total;
  if (sources.empty() || targets.particles().size() == 0) return total;
  std::vector<std::int32_t> buckets;
  for (std::size_t c = 0; c < targets.cells().size(); ++c)
    if (targets.cells()[c].leaf() && targets.cells()[c].end > targets.cells()[c].begin)
      buckets.push_back(static_cast<std::int32_t>(c));
  const Source source(sources, s.single_precision);
  const double g = s.gravitational_constant, eps2 = s.softening * s.softening;
  const auto& tp = targets.particles();
  const auto n_buckets = static_cast<std::int64_t>(buckets.size());
#pragma omp parallel
  {
    Refs refs;
    Lists lists;
    FloatLists float_lists;
    WalkStats stats;
#pragma omp for schedule(dynamic, 4) nowait
    for (std::int64_t b = 0; b < n_buckets; ++b) {
      const Cell& bucket =
          targets.cells()[static_cast<std::size_t>(buckets[static_cast<std::size_t>(b)])];
      refs.clear();
      ErrorTest e;
      e.order = s.multipole_order;
      e.active = s.accuracy > 0 && field;
      if (e.active)
        e.tolerance = s.accuracy *
                      (*field)[static_cast<std::size_t>(buckets[static_cast<std::size_t>(b)])] / g;
      for (std::size_t o = 0; o < offsets.size(); ++o)
        collect(source, bucket, offsets[o], static_cast<std::int32_t>(o), s.theta, e, refs, stats);
      const auto first = static_cast<std::size_t>(bucket.begin);
      const auto members = static_cast<std::size_t>(bucket.end - bucket.begin);
      if (s.single_precision) {
        const double ox = 0.5 * (bucket.lo[0] + bucket.hi[0]),
                     oy = 0.5 * (bucket.lo[1] + bucket.hi[1]),
                     oz = 0.5 * (bucket.lo[2] + bucket.hi[2]);
        fill_float(source, refs, offsets, ox, oy, oz, float_lists);
        evaluate_float(tp, first, members, ox, oy, oz, float_lists, s.multipole_order, g, eps2,
                       out);
      } else {
        lists.fill(source, refs, offsets);
        evaluate_double(tp, first, members, lists, s.multipole_order, g, eps2, out);
      }
      const std::size_t n_p = refs.n_particles, n_c = refs.cells.size();
      if (cost)
        for (std::size_t i = 0; i < members; ++i)
          (*cost)[first + i] += static_cast<double>(n_p + n_c);
      stats.particle_interactions += members * n_p;
      stats.cell_interactions += members * n_c;
    }
#pragma omp critical
    total += stats;
  }
  return total;
}

}  // namespace ringpatch::gravity
