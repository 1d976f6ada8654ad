// ringpatch/scene/sheared_boundary.hpp — the sheared periodic boundaries of the sliding patch
// (Perrine (2011) §1.3, Fig. 1.1; Wisdom & Tremaine 1988) and the plain periodic box. Owns the
// shear offset s(t) of the radial neighbour boxes and the wrap of particles back into the patch.
#pragma once

#include <utility>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/core/vector.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch {

class ShearedBoundary {
 public:
  explicit ShearedBoundary(const Scene& scene);

  // Azimuthal offset of the radial neighbour box at time t: s(t) = (3/2) Omega lx t mod ly.
  double shear_offset(double time) const;
  // Shift of the azimuthal velocity of the image in the radial neighbour i: -(3/2) i Omega lx.
  double shear_speed() const { return shear_speed_; }
  // Offset of the image in box (i, j) at time t: (i lx, j ly - i s(t), 0). Exactly antisymmetric,
  // offset(-i, -j) = -offset(i, j), so pairs computed from either side agree to the last bit.
  Vec3 image_offset(int i, int j, double time) const;
  // Velocity of the image in radial box i relative to the particle: (0, -(3/2) i Omega lx, 0).
  Vec3 image_velocity_shift(int i) const { return {0.0, -i * shear_speed_, 0.0}; }

  // The box (i, j) holding `position` at time t: position - image_offset(i, j, t) lies in the
  // patch (the same arithmetic as wrap). (0, 0) without boundaries.
  std::pair<int, int> box_of(const Vec3& position, double time) const;

  // Puts every particle back inside [-lx/2, lx/2) x [-ly/2, ly/2): a particle leaving through
  // x = +lx/2 re-enters at x - lx, y + s(t), with v_y += (3/2) Omega lx and P_y -= Omega lx / 2
  // (P_y = v_y + 2 Omega x stays consistent); azimuthal exits only shift y by ly.
  // Returns the number of wraps.
  std::size_t wrap(ParticleStore& particles, double time) const;

 private:
  bool bounded_;  // false in the inertial frame
  bool sheared_;  // false for the periodic box without Hill terms
  double omega_, lx_, ly_, shear_speed_;
};

}  // namespace ringpatch
