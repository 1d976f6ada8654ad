// ringpatch/aggregate/sticking_rules.hpp — what an impact does to aggregates (Perrine (2011)
// §2.2): the merge and fragmentation limits, their unit and the speed compared with them.
#pragma once

#include "ringpatch/config/settings.hpp"
#include "ringpatch/core/vector.hpp"

namespace ringpatch::aggregate {

// Slower than merge_limit -> the bodies stick; faster than frag_limit -> the impacted member (and
// the impacting one, if bonded) is liberated and the pair bounces as free spheres; in between ->
// a frictionless rigid-body bounce.
struct StickingRules {
  bool enabled = false;
  double merge_limit = 0, frag_limit = 0;
  bool in_escape_speeds = true;  // limits in multiples of the pair's mutual escape speed
  double fixed_unit = 1.0;       // else in multiples of this speed (m/s; limit_units)
  bool total_speed = true;       // compare the full relative speed of the centres, else normal
  bool every_contact = false;    // every contact of a pair decided, not only the step's first
  bool one_body = false;         // liberation leaves one body, holes and all (no split)
  // The limits' unit for a pair of particles: their mutual escape speed
  // sqrt(2 G (m1 + m2) / (R1 + R2)), or the fixed unit.
  double scale(double m1, double r1, double m2, double r2) const;
  // The speed compared with the limits: |relative velocity of the two particles' centres| (the
  // "impact speed" whose floor is the shear speed, Perrine (2011) §4.5) or its component along
  // the line of centres.
  double impact_speed(const Vec3& relative_velocity, double normal_speed) const {
    return total_speed ? relative_velocity.norm() : normal_speed;
  }
  static StickingRules from(const config::Settings& settings);
};

}  // namespace ringpatch::aggregate
