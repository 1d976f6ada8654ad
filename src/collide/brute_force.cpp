// src/collide/brute_force.cpp — all pairs, all neighbouring images.
#include "ringpatch/collide/brute_force.hpp"

#include <algorithm>
#include <tuple>

#include "ringpatch/collide/hard_sphere.hpp"
#include "ringpatch/integrate/leapfrog.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::collide {

std::vector<PredictedContact> brute_force_contacts(const ParticleStore& p, const Scene& scene,
                                                   double time, double dt) {
  const ShearedBoundary boundary(scene);
  const int reach = scene.has_boundaries() ? 1 : 0;
  std::vector<PredictedContact> out;
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::size_t b = 0; b < p.size(); ++b) {
      // (a, b, box) and (b, a, -box) are the same contact: keep the one with the smaller id first.
      if (a == b || p.id[a] > p.id[b]) continue;
      for (int i = -reach; i <= reach; ++i) {
        for (int j = -reach; j <= reach; ++j) {
          const Vec3 offset = boundary.image_offset(i, j, time);
          const Vec3 shift = boundary.image_velocity_shift(i);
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

namespace ringpatch::collide {

std::vector<CollisionEvent> brute_force_drift(ParticleStore& p, const Scene& scene, double time,
                                              const DriftSettings& s) {
  const ShearedBoundary boundary(scene);
  const int reach = scene.has_boundaries() ? 1 : 0;
  const std::size_t n = p.size();
  std::vector<Vec3> x(n), v(n), w(n);
  std::vector<double> since(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = p.position_of(i);
    v[i] = p.velocity_of(i);
    w[i] = Vec3(p.spin[0][i], p.spin[1][i], p.spin[2][i]);
  }
  auto at = [&](std::size_t i, double t) -> Vec3 { return x[i] + v[i] * (t - since[i]); };
  Vec3 offsets[3][3];  // s(t) once: fmod is slow
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j) offsets[i + 1][j + 1] = boundary.image_offset(i, j, time);
  std::vector<CollisionEvent> events;
  double now = 0;
  for (;;) {
    struct Best {
      double time;
      std::uint64_t first, second;
      int i, j;
      std::size_t a, b;
    } best{s.dt, 0, 0, 0, 0, n, n};
    bool found = false;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        if (a == b || p.id[a] > p.id[b]) continue;
        for (int i = -reach; i <= reach; ++i)
          for (int j = -reach; j <= reach; ++j) {
            const double t0 = std::max(since[a], since[b]);
            const Vec3 shift = boundary.image_velocity_shift(i);
            // The association of EventDrift::predict, so that both round alike.
            const Vec3 r = (at(b, t0) - at(a, t0)) + offsets[i + 1][j + 1] + shift * t0;
            const Vec3 u = (v[b] - v[a]) + shift;
            const double reach2 = (p.radius[a] + p.radius[b]) * (p.radius[a] + p.radius[b]);
            double t;
            if (!approaching(r, u)) continue;
            if (r.squaredNorm() < reach2) {
              t = t0;
            } else {
              const auto c = contact_time(r, u, p.radius[a] + p.radius[b]);
              if (!c) continue;
              t = t0 + *c;
            }
            if (t < now || t > s.dt) continue;
            const auto key = std::tie(t, p.id[a], p.id[b], i, j);
            if (!found || key < std::tie(best.time, best.first, best.second, best.i, best.j)) {
              best = {t, p.id[a], p.id[b], i, j, a, b};
              found = true;
            }
          }
      }
    if (!found) break;
    const std::size_t a = best.a, b = best.b;
    const double t = best.time;
    now = t;
    x[a] = at(a, t);
    x[b] = at(b, t);
    since[a] = since[b] = t;
    const Vec3 shift = boundary.image_velocity_shift(best.i);
    const Vec3 r = (x[b] - x[a]) + offsets[best.i + 1][best.j + 1] + shift * t;
    const Vec3 normal = r / r.norm();
    const Vec3 frame_spin = s.hill ? Vec3(0, 0, s.omega) : Vec3::Zero();
    const Sphere sa{p.mass[a], p.radius[a], v[a], w[a]};
    const Sphere sb{p.mass[b], p.radius[b], v[b] + shift, w[b]};
    const double speed = std::abs(contact_velocity(sa, sb, normal, frame_spin).dot(normal));
    const Bounce bounced = bounce(sa, sb, normal, s.restitution(speed), s.eps_t, frame_spin);
    v[a] += bounced.dv1;
    v[b] += bounced.dv2;
    w[a] += bounced.dspin1;
    w[b] += bounced.dspin2;
    for (std::size_t k : {a, b})
      p.momentum_y[k] =
          s.hill ? momentum_y_after_event(v[k][0], v[k][1], x[k][0], t, s.dt, s.omega) : v[k][1];
    events.push_back({t, best.first, best.second, speed, Outcome::bounce, best.i, best.j});
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 end = at(i, s.dt);
    for (int k = 0; k < 3; ++k) {
      p.position[k][i] = end[k];
      p.velocity[k][i] = v[i][k];
      p.spin[k][i] = w[i][k];
    }
  }
  return events;
}

}  // namespace ringpatch::collide
