// src/analysis/ring_structure.cpp — optical depths, scale height, dispersion, filling factor and
// Toomre's Q of a snapshot (Perrine (2011) §3.2).
#include "ringpatch/analysis/ring_structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/grid_cells.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/core/units.hpp"

namespace ringpatch::analysis {

double physical_optical_depth(const parallel::Communicator& comm, const ParticleStore& p,
                              const PatchGeometry& g, std::uint64_t rays, std::uint64_t seed) {
  if (comm.sum(static_cast<std::uint64_t>(p.size())) == 0 || rays == 0) return 0;
  // Discs in a uniform grid of the patch plane; each disc is entered with its images in the
  // eight neighbour boxes that reach into the patch (x images shifted by s(t) in y).
  double largest = 0;
  for (double r : p.radius) largest = std::max(largest, r);
  const auto counts = grid_cells(g.lx, g.ly, 2 * largest, p.size());
  const int nx = static_cast<int>(counts[0]), ny = static_cast<int>(counts[1]);
  const double cx = g.lx / nx, cy = g.ly / ny;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx) * ny);
  struct Disc {
    double x, y, r2;
  };
  std::vector<Disc> discs;
  auto cell_of = [&](double v, double origin, double size, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / size)), 0, n - 1);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    for (int ix = -1; ix <= 1; ++ix) {
      // The image in box (ix, iy) sits at (x + ix lx, y + iy ly - ix s(t)) (ShearedBoundary).
      const double x = p.position[0][i] + ix * g.lx;
      if (x + r < -0.5 * g.lx || x - r > 0.5 * g.lx) continue;
      double base = p.position[1][i] - ix * g.shear_offset;
      base -= g.ly * std::floor((base + 0.5 * g.ly) / g.ly);
      for (int iy = -1; iy <= 1; ++iy) {
        const double y = base + iy * g.ly;
        if (y + r < -0.5 * g.ly || y - r > 0.5 * g.ly) continue;
        const auto k = static_cast<std::uint32_t>(discs.size());
        discs.push_back({x, y, r * r});
        const int x0 = cell_of(x - r, -0.5 * g.lx, cx, nx),
                  x1 = cell_of(x + r, -0.5 * g.lx, cx, nx);
        const int y0 = cell_of(y - r, -0.5 * g.ly, cy, ny),
                  y1 = cell_of(y + r, -0.5 * g.ly, cy, ny);
        for (int a = x0; a <= x1; ++a)
          for (int b = y0; b <= y1; ++b) cells[static_cast<std::size_t>(a) * ny + b].push_back(k);
      }
    }
  }
  // Every rank draws the same rays and marks those its discs block; a ray passes when no rank's
  // disc blocks it. Rays go in batches so that the marks stay small.
  constexpr std::uint64_t batch = 1 << 16;
  Random random(seed);
  std::uint64_t passed = 0;
  std::vector<double> blocked;
  for (std::uint64_t first = 0; first < rays; first += batch) {
    blocked.assign(static_cast<std::size_t>(std::min(batch, rays - first)), 0.0);
    for (double& mark : blocked) {
      const double x = g.lx * (random.uniform() - 0.5), y = g.ly * (random.uniform() - 0.5);
      for (std::uint32_t k : cells[static_cast<std::size_t>(cell_of(x, -0.5 * g.lx, cx, nx)) * ny +
                                   cell_of(y, -0.5 * g.ly, cy, ny)]) {
        const double dx = x - discs[k].x, dy = y - discs[k].y;
        if (dx * dx + dy * dy < discs[k].r2) {
          mark = 1;
          break;
        }
      }
    }
    comm.sum_in_place(blocked);
    for (double mark : blocked) passed += mark == 0 ? 1 : 0;
  }
  if (passed == 0) return std::numeric_limits<double>::infinity();
  return -std::log(static_cast<double>(passed) / static_cast<double>(rays));
}

double dynamical_optical_depth(const parallel::Communicator& comm, const ParticleStore& p,
                               const PatchGeometry& g) {
  double area = 0;
  for (double r : p.radius) area += constants::pi * r * r;
  return comm.sum(area) / (g.lx * g.ly);
}

double scale_height(const parallel::Communicator& comm, const ParticleStore& p) {
  const auto n = comm.sum(static_cast<std::uint64_t>(p.size()));
  if (n == 0) return 0;
  double sum = 0;
  for (double z : p.position[2]) sum += z * z;
  return std::sqrt(comm.sum(sum) / static_cast<double>(n));
}

double Dispersion::sigma_x() const {
  return std::sqrt(xx);
}
double Dispersion::sigma_y() const {
  return std::sqrt(yy);
}
double Dispersion::sigma_z() const {
  return std::sqrt(zz);
}

Dispersion velocity_dispersion(const parallel::Communicator& comm, const ParticleStore& p,
                               const PatchGeometry& g) {
  Dispersion d;
  const auto n = static_cast<double>(comm.sum(static_cast<std::uint64_t>(p.size())));
  if (n == 0) return d;
  auto u = [&](std::size_t i, int k) {
    return p.velocity[k][i] + (k == 1 ? 1.5 * g.omega * p.position[0][i] : 0.0);
  };
  // Two passes (the mean, then the moments about it): no cancellation when sigma << |<u>|.
  std::vector<double> mean(3, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) mean[static_cast<std::size_t>(k)] += u(i, k);
  comm.sum_in_place(mean);
  for (double& m : mean) m /= n;
  std::vector<double> moments(4, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = u(i, 0) - mean[0], y = u(i, 1) - mean[1], z = u(i, 2) - mean[2];
    moments[0] += x * x;
    moments[1] += y * y;
    moments[2] += z * z;
    moments[3] += x * y;
  }
  comm.sum_in_place(moments);
  d.xx = moments[0] / n;
  d.yy = moments[1] / n;
  d.zz = moments[2] / n;
  d.xy = moments[3] / n;
  return d;
}

double filling_factor(const parallel::Communicator& comm, const ParticleStore& p,
                      const PatchGeometry& g, double half_thickness) {
  // Volume of a sphere of radius R centred at height z between -h and h: the integral of
  // pi (R^2 - (u - z)^2) over the overlap of [z - R, z + R] with [-h, h].
  double inside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], z = p.position[2][i];
    const double lo = std::max(-half_thickness, z - r) - z,
                 hi = std::min(half_thickness, z + r) - z;
    if (hi <= lo) continue;
    inside += constants::pi * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3);
  }
  return comm.sum(inside) / (g.lx * g.ly * 2 * half_thickness);
}

double toomre_q(const parallel::Communicator& comm, const ParticleStore& p, const PatchGeometry& g,
                const Dispersion& d) {
  double mass = 0;
  for (double m : p.mass) mass += m;
  return units::toomre_q(d.sigma_x(), g.omega, comm.sum(mass) / (g.lx * g.ly));
}

}  // namespace ringpatch::analysis
