// src/gravity/replicas.cpp — offsets of the sheared replica patches.
#include "ringpatch/gravity/replicas.hpp"

#include <cmath>

#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::gravity {

std::vector<Vec3> replica_offsets(const Scene& scene, double time, int rings) {
  std::vector<Vec3> offsets{Vec3::Zero()};
  if (!scene.has_boundaries()) return offsets;
  const double s = ShearedBoundary(scene).shear_offset(time);
  for (int i = -rings; i <= rings; ++i) {
    // Image of box i: y - i s(t), folded so that the ring stays centred on the patch.
    const double shift = std::remainder(-i * s, scene.ly);
    for (int j = -rings; j <= rings; ++j) {
      if (i == 0 && j == 0) continue;
      offsets.emplace_back(i * scene.lx, j * scene.ly + (i == 0 ? 0.0 : shift), 0.0);
    }
  }
  return offsets;
}

}  // namespace ringpatch::gravity
