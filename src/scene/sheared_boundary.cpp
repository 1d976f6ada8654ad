// src/scene/sheared_boundary.cpp — wrapping across sheared periodic boundaries
// (docs/physics.md, "Sheared periodic boundaries").
#include "ringpatch/scene/sheared_boundary.hpp"

#include <cmath>

namespace ringpatch {
namespace {

// How many box widths `x` lies outside [-L/2, L/2); robust to x exactly on the upper edge.
double box_index(double x, double length) {
  double k = std::floor((x + 0.5 * length) / length);
  const double inside = x - k * length;
  if (inside >= 0.5 * length)
    k += 1;
  else if (inside < -0.5 * length)
    k -= 1;
  return k;
}

}  // namespace

ShearedBoundary::ShearedBoundary(const Scene& scene)
    : bounded_(scene.has_boundaries()),
      sheared_(scene.has_hill_terms()),
      omega_(scene.omega),
      lx_(scene.lx),
      ly_(scene.ly),
      shear_speed_(scene.has_hill_terms() ? 1.5 * scene.omega * scene.lx : 0.0) {}

double ShearedBoundary::shear_offset(double time) const {
  if (!sheared_) return 0.0;
  return std::fmod(shear_speed_ * time, ly_);
}

Vec3 ShearedBoundary::image_offset(int i, int j, double time) const {
  return {i * lx_, j * ly_ - i * shear_offset(time), 0.0};
}

std::pair<int, int> ShearedBoundary::box_of(const Vec3& position, double time) const {
  if (!bounded_) return {0, 0};
  const double kx = box_index(position[0], lx_);
  const double y = position[1] + (sheared_ ? kx * shear_offset(time) : 0.0);
  return {static_cast<int>(kx), static_cast<int>(box_index(y, ly_))};
}

std::size_t ShearedBoundary::wrap(ParticleStore& p, double time) const {
  const double offset = shear_offset(time);
  std::size_t wraps = 0;
  auto& x = p.position[0];
  auto& y = p.position[1];
  auto& vy = p.velocity[1];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double kx = box_index(x[i], lx_);
    if (kx != 0) {
      x[i] -= kx * lx_;
      if (sheared_) {
        y[i] += kx * offset;
        vy[i] += kx * shear_speed_;
        p.momentum_y[i] -= kx * 0.5 * omega_ * lx_;
      }
      ++wraps;
    }
    const double ky = box_index(y[i], ly_);
    if (ky != 0) {
      y[i] -= ky * ly_;
      if (kx == 0) ++wraps;
    }
  }
  return wraps;
}

}  // namespace ringpatch
