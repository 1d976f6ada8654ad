// src/collide/brute_force.cpp — all pairs, all neighbouring images.
#include "ringpatch/collide/brute_force.hpp"

#include <algorithm>
#include <tuple>

#include "ringpatch/collide/hard_sphere.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::collide {

std::vector<PredictedContact> brute_force_contacts(const ParticleStore& p, const Scene& scene,
                                                   double time, double dt) {
  const ShearedBoundary boundary(scene);
  const double s = boundary.shear_offset(time);
  const int reach = scene.has_boundaries() ? 1 : 0;
  std::vector<PredictedContact> out;
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::size_t b = 0; b < p.size(); ++b) {
      // (a, b, box) and (b, a, -box) are the same contact: keep the one with the smaller id first.
      if (a == b || p.id[a] > p.id[b]) continue;
      for (int i = -reach; i <= reach; ++i) {
        for (int j = -reach; j <= reach; ++j) {
          const Vec3 offset(i * scene.lx, j * scene.ly - i * s, 0.0);
          const Vec3 shift(0.0, -i * boundary.shear_speed(), 0.0);
          const Vec3 r = p.position_of(b) + offset - p.position_of(a);
          const Vec3 v = p.velocity_of(b) + shift - p.velocity_of(a);
          const auto t = contact_time(r, v, p.radius[a] + p.radius[b]);
          if (t && *t <= dt) out.push_back({*t, p.id[a], p.id[b], i, j});
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const PredictedContact& x, const PredictedContact& y) {
    return std::tie(x.time, x.first_id, x.second_id, x.image_x, x.image_y) <
           std::tie(y.time, y.first_id, y.second_id, y.image_x, y.image_y);
  });
  return out;
}

}  // namespace ringpatch::collide
