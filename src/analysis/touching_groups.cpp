// src/analysis/touching_groups.cpp — friends-of-friends groups of touching particles across the
// sheared periodic boundaries (gravitational aggregates, Perrine (2011) §3.2).
#include "ringpatch/analysis/touching_groups.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/core/grid_cells.hpp"

namespace ringpatch::analysis {

namespace {

// A contact: particle j seen from i lies at r_j + offset (the image offset of its box).
struct Link {
  std::uint32_t other;
  Vec3 offset;
};

}  // namespace

TouchingGroups touching_groups(const ParticleStore& p, const PatchGeometry& g, double tolerance) {
  const std::size_t n = p.size();
  TouchingGroups out;
  if (n == 0) return out;
  double largest = 0;
  for (double r : p.radius) largest = std::max(largest, r);
  const double reach_max = 2 * largest * (1 + tolerance);
  // Cells of the patch plane at least one reach wide; images enter through the 3 x 3 boxes.
  const auto grid = grid_cells(g.lx, g.ly, reach_max, p.size());
  const int nx = static_cast<int>(grid[0]), ny = static_cast<int>(grid[1]);
  const double cx = g.lx / nx, cy = g.ly / ny;
  auto cell = [&](double v, double half, double size, int count) {
    return std::clamp(static_cast<int>(std::floor((v + half) / size)), 0, count - 1);
  };
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx) * ny);
  for (std::size_t i = 0; i < n; ++i)
    cells[static_cast<std::size_t>(cell(p.position[0][i], 0.5 * g.lx, cx, nx)) * ny +
          cell(p.position[1][i], 0.5 * g.ly, cy, ny)]
        .push_back(static_cast<std::uint32_t>(i));
  std::vector<std::vector<Link>> links(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 ri = p.position_of(i);
    for (int ix = -1; ix <= 1; ++ix) {
      // j's image in box (ix, iy) sits at r_j + (ix lx, iy ly - ix s) (ShearedBoundary).
      for (int iy = -2; iy <= 2; ++iy) {
        const Vec3 offset(ix * g.lx, iy * g.ly - ix * g.shear_offset, 0);
        // The cells where an image within reach of i can have its original.
        const Vec3 look = ri - offset;
        if (look[0] < -0.5 * g.lx - reach_max || look[0] > 0.5 * g.lx + reach_max ||
            look[1] < -0.5 * g.ly - reach_max || look[1] > 0.5 * g.ly + reach_max)
          continue;
        const int x0 = cell(look[0] - reach_max, 0.5 * g.lx, cx, nx),
                  x1 = cell(look[0] + reach_max, 0.5 * g.lx, cx, nx);
        const int y0 = cell(look[1] - reach_max, 0.5 * g.ly, cy, ny),
                  y1 = cell(look[1] + reach_max, 0.5 * g.ly, cy, ny);
        for (int a = x0; a <= x1; ++a)
          for (int b = y0; b <= y1; ++b)
            for (std::uint32_t j : cells[static_cast<std::size_t>(a) * ny + b]) {
              if (j == i && ix == 0 && iy == 0) continue;
              const double reach = (p.radius[i] + p.radius[j]) * (1 + tolerance);
              if ((p.position_of(j) + offset - ri).squaredNorm() < reach * reach)
                links[i].push_back({j, offset});
            }
      }
    }
  }
  // Breadth-first through the contacts, unwrapping each member next to the one that reached it;
  // a member reached again at another place means the group wraps around the patch.
  std::vector<int> group_of(n, -1);
  std::vector<Vec3> unwrapped(n);
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (group_of[seed] >= 0) continue;
    const int id = static_cast<int>(out.groups.size() + out.singles.size() + out.percolating);
    std::vector<std::uint32_t> members{static_cast<std::uint32_t>(seed)};
    group_of[seed] = id;
    unwrapped[seed] = p.position_of(seed);
    bool wraps = false;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const std::uint32_t i = members[k];
      for (const Link& l : links[i]) {
        const Vec3 at = unwrapped[i] - p.position_of(i) + p.position_of(l.other) + l.offset;
        if (group_of[l.other] < 0) {
          group_of[l.other] = id;
          unwrapped[l.other] = at;
          members.push_back(l.other);
        } else if ((unwrapped[l.other] - at).norm() > 1e-6 * (g.lx + g.ly)) {
          wraps = true;
        }
      }
    }
    if (members.size() == 1) {
      BodySize s;
      s.mass = p.mass[seed];
      s.a = s.b = s.c = s.radius = p.radius[seed];
      out.singles.push_back(s);
      continue;
    }
    if (wraps) {
      ++out.percolating;
      continue;
    }
    std::vector<aggregate::MemberState> states;
    for (std::uint32_t i : members)
      states.push_back({p.id[i], p.mass[i], p.radius[i], unwrapped[i], Vec3::Zero(), Vec3::Zero()});
    BodySize s =
        size_of(aggregate::assemble(states, 0.0, static_cast<std::int64_t>(out.groups.size())));
    out.groups.push_back(s);
  }
  return out;
}

}  // namespace ringpatch::analysis
