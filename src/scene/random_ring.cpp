// src/scene/random_ring.cpp — Perrine (2011) §3.1 initial conditions with rejection of overlaps
// through a periodic hash grid.
#include "ringpatch/scene/random_ring.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/core/grid_cells.hpp"
#include "ringpatch/core/random.hpp"

namespace ringpatch {
namespace {

// Integral of R^p over [a, b], with the logarithmic case p = -1.
double power_integral(double a, double b, double p) {
  if (std::abs(p + 1) < 1e-12) return std::log(b / a);
  return (std::pow(b, p + 1) - std::pow(a, p + 1)) / (p + 1);
}

// Cells at least one maximal diameter wide, periodic in x and y, so that overlap checks only
// look at the 3 x 3 neighbourhood (on grids under 3 cells wide a cell is merely checked twice).
class PlacementGrid {
 public:
  PlacementGrid(double lx, double ly, double cell_min, std::size_t count, bool periodic)
      : lx_(lx), ly_(ly), periodic_(periodic) {
    const auto [nx, ny] = grid_cells(lx, ly, cell_min, count);
    nx_ = nx;
    ny_ = ny;
    cells_.resize(static_cast<std::size_t>(nx_ * ny_));
  }
  bool overlaps(const ParticleStore& p, double x, double y, double z, double r) const {
    const long cx = cell_x(x), cy = cell_y(y);
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        long ix = cx + dx, iy = cy + dy;
        if (periodic_) {
          ix = (ix + nx_) % nx_;
          iy = (iy + ny_) % ny_;
        } else if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) {
          continue;
        }
        for (std::size_t j : cells_[static_cast<std::size_t>(ix * ny_ + iy)]) {
          double ddx = p.position[0][j] - x, ddy = p.position[1][j] - y;
          if (periodic_) {
            ddx -= lx_ * std::round(ddx / lx_);
            ddy -= ly_ * std::round(ddy / ly_);
          }
          const double ddz = p.position[2][j] - z, reach = p.radius[j] + r;
          if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) return true;
        }
      }
    }
    return false;
  }
  void insert(std::size_t index, double x, double y) {
    cells_[static_cast<std::size_t>(cell_x(x) * ny_ + cell_y(y))].push_back(index);
  }

 private:
  long cell_x(double x) const {
    return std::clamp<long>(static_cast<long>((x / lx_ + 0.5) * static_cast<double>(nx_)), 0,
                            nx_ - 1);
  }
  long cell_y(double y) const {
    return std::clamp<long>(static_cast<long>((y / ly_ + 0.5) * static_cast<double>(ny_)), 0,
                            ny_ - 1);
  }
  double lx_, ly_;
  bool periodic_;
  long nx_, ny_;
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

double RandomRingSpec::mean_mass() const {
  const double volume_factor = 4.0 / 3.0 * constants::pi * density;
  if (monodisperse()) return volume_factor * radius_min * radius_min * radius_min;
  return volume_factor * power_integral(radius_min, radius_max, size_slope + 3) /
         power_integral(radius_min, radius_max, size_slope);
}

std::uint64_t RandomRingSpec::particle_count(const Scene& scene) const {
  return static_cast<std::uint64_t>(
      std::llround(surface_density * (scene.lx - 2 * std::min(gap_half_width, 0.5 * scene.lx)) *
                   scene.ly / mean_mass()));
}

double RandomRingSpec::radius_for(double u) const {
  if (monodisperse()) return radius_min;
  const double q = size_slope + 1;
  if (std::abs(q) < 1e-12) return radius_min * std::pow(radius_max / radius_min, u);
  const double a = std::pow(radius_min, q), b = std::pow(radius_max, q);
  return std::pow(a + u * (b - a), 1.0 / q);
}

RandomRingSpec RandomRingSpec::from(const config::Params& p) {
  using config::Key;
  const config::Settings::initial_keys& c = p.settings().initial;
  RandomRingSpec s;
  bool poly = c.radius_min || c.radius_max;
  if (poly && p.is_set(Key::initial_radius)) {
    // One form on the command line over the file's other (a suite's polydisperse runs).
    const bool poly_on_line =
        p.on_command_line(Key::initial_radius_min) || p.on_command_line(Key::initial_radius_max);
    if (poly_on_line == p.on_command_line(Key::initial_radius))
      throw config_error(p.origin(Key::initial_radius) +
                         ": initial.radius (monodisperse) and "
                         "initial.radius_min/radius_max (polydisperse) contradict; keep one");
    poly = poly_on_line;
  }
  if (poly) {
    if (!c.radius_min || !c.radius_max)
      throw config_error(std::string(c.radius_min ? p.origin(Key::initial_radius_min)
                                                  : p.origin(Key::initial_radius_max)) +
                         ": a polydisperse population needs both initial.radius_min and "
                         "initial.radius_max");
    s.radius_min = *c.radius_min;
    s.radius_max = *c.radius_max;
    if (!(s.radius_min < s.radius_max))
      throw config_error(p.origin(Key::initial_radius_max) +
                         ": initial.radius_max must exceed "
                         "initial.radius_min");
  } else {
    s.radius_min = s.radius_max = c.radius;
  }
  s.surface_density = c.surface_density;
  s.size_slope = c.size_slope;
  s.density = c.density;
  s.thickness = c.thickness;
  s.gap_half_width = c.gap_half_width;
  s.seed = static_cast<std::uint64_t>(c.seed);
  return s;
}

ParticleStore generate_random_ring(const Scene& scene, const RandomRingSpec& spec) {
  const std::uint64_t n = spec.particle_count(scene);
  ParticleStore p;
  p.reserve(n);
  Random rng(spec.seed);
  PlacementGrid grid(scene.lx, scene.ly, 2 * spec.radius_max, n, scene.has_boundaries());
  const double omega = scene.omega;
  constexpr int max_attempts = 10000;
  for (std::uint64_t i = 0; i < n; ++i) {
    ParticleRecord r{};
    r.id = i;
    r.aggregate_id = -1;
    r.radius = spec.radius_for(rng.uniform());
    r.mass = 4.0 / 3.0 * constants::pi * spec.density * r.radius * r.radius * r.radius;
    int attempt = 0;
    for (; attempt < max_attempts; ++attempt) {
      if (spec.gap_half_width > 0) {  // outside a gap: |x| uniform in [gap, lx / 2), either side
        const double reach = rng.uniform(spec.gap_half_width, 0.5 * scene.lx);
        r.position[0] = rng.uniform() < 0.5 ? -reach : reach;
      } else {  // (the same draws as before the gap existed)
        r.position[0] = rng.uniform(-0.5 * scene.lx, 0.5 * scene.lx);
      }
      r.position[1] = rng.uniform(-0.5 * scene.ly, 0.5 * scene.ly);
      r.position[2] = rng.uniform(-0.5 * spec.thickness, 0.5 * spec.thickness);
      if (!grid.overlaps(p, r.position[0], r.position[1], r.position[2], r.radius)) break;
    }
    if (attempt == max_attempts) {
      const double filling = static_cast<double>(n) * spec.mean_mass() / spec.density /
                             (scene.lx * scene.ly * spec.thickness);
      throw config_error("initial conditions: could not place particle " + std::to_string(i) +
                         " of " + std::to_string(n) + " without overlap (volume filling factor " +
                         std::to_string(filling) + "); increase initial.thickness");
    }
    // Perrine (2011) §3.1: uniform in +-2 Omega R (x, y) and +-Omega R (z), plus the shear.
    const double scale = omega * r.radius;
    r.velocity[0] = rng.uniform(-2 * scale, 2 * scale);
    r.velocity[1] = rng.uniform(-2 * scale, 2 * scale);
    r.velocity[2] = rng.uniform(-scale, scale);
    if (scene.has_hill_terms()) r.velocity[1] += -1.5 * omega * r.position[0];
    r.momentum_y = r.velocity[1] + (scene.has_hill_terms() ? 2 * omega * r.position[0] : 0.0);
    grid.insert(p.size(), r.position[0], r.position[1]);
    p.append(r);
  }
  return p;
}

}  // namespace ringpatch
