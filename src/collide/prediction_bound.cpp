// src/collide/prediction_bound.cpp — the bounds that spare a body's members predictions after an
// event (prediction_bound.hpp).
#include "ringpatch/collide/prediction_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ringpatch::collide {

double path_change(const BodyMotion& before, const BodyMotion& after, double dt) {
  const double inf = std::numeric_limits<double>::infinity();
  const double elapsed = after.time - before.time, horizon = dt - after.time;
  if (!(elapsed >= 0) || !(horizon >= 0)) return inf;
  // Half again on the spin for its torque-free changes (as DriftBodies::turn).
  const double w = 1.5 * std::max({before.space_spin.norm(), before.patch_spin.norm(),
                                   after.space_spin.norm(), after.patch_spin.norm()});
  if (!(w * dt <= 0.1)) return inf;
  const double arm = std::max(before.reach, after.reach);
  const double jump = (after.centre - (before.centre + before.velocity * elapsed)).norm();
  const double steer = (after.velocity - before.velocity).norm();
  const double spun = (after.patch_spin - before.patch_spin).norm();
  // The true path's acceleration less the expansion's constant curvature, over `elapsed`.
  const double stray = w * w * arm * (1 + 3 * w * elapsed);
  const double position = 0.5 * stray * elapsed * elapsed;
  const double velocity = stray * elapsed + steer + spun * arm + w * jump;
  const double curvature =
      3 * w * w * w * arm * elapsed + (2 * w + spun) * spun * arm + w * w * jump;
  const double round_off =
      1e-9 * (after.centre.norm() + before.centre.norm() + arm + after.velocity.norm() * dt);
  return position + velocity * horizon + 0.5 * curvature * horizon * horizon + round_off;
}

double expansion_clearance(const Vec3& r, const Vec3& v, const Vec3& c, double reach,
                           double horizon) {
  const double none = -std::numeric_limits<double>::infinity();
  if (!(horizon > 0) || !(reach > 0)) return none;
  const double v2 = v.squaredNorm();
  const double closest = v2 > 0 ? std::clamp(-r.dot(v) / v2, 0.0, horizon) : 0.0;
  const double h2 = horizon * horizon;
  const double gap = (r + v * closest).norm() - 0.5 * c.norm() * h2 - reach;
  if (!(gap > 0)) return none;
  // An expansion within `gap` over the horizon has speed and curvature at most these (its
  // velocity may start later on this one's, which has turned by c meanwhile).
  const double speed = v.norm() + c.norm() * horizon + gap / horizon;
  const double bend = c.norm() + 2 * gap / h2;
  // The quadratic's linear shortcut (|a2| horizon < 1e-12 |r.v|) drops up to 1e-12 |r.v| horizon.
  const double truncation = (speed * bend * h2 * horizon + 0.25 * bend * bend * h2 * h2 +
                             1e-12 * (r.norm() + gap) * speed * horizon) /
                            (2 * reach);
  return gap - truncation;
}

}  // namespace ringpatch::collide
