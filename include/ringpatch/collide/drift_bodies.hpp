// ringpatch/collide/drift_bodies.hpp — the rigid aggregates as the collision drift sees them
// (Perrine (2011) §2.2, §2.3.5): bodies' states at their drift times, members' movers, and the
// rules that decide what an impact does (merge, bounce, liberate).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/aggregate/rotation.hpp"
#include "ringpatch/config/settings.hpp"

// Members are movers like free particles (so the search, the images and the events are shared),
// but their positions come from their body: COM + Lambda offset, minus the offset of the periodic
// box the member sits in relative to the COM (member box, fixed for the drift). An event on one
// member moves the whole body to the event time and re-predicts every member's pairs.
namespace ringpatch::collide {

// What an impact does (Perrine (2011) §2.2): slower than merge_limit -> the bodies stick; faster
// than frag_limit -> the impacted member (and the impacting one, if bonded) is liberated and the
// pair bounces as free spheres; in between -> a frictionless rigid-body bounce.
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

struct DriftBody {
  aggregate::RigidBody body;  // valid at drift time `since`; centre in the frame of its box (0, 0)
  double since = 0;
  std::vector<std::uint32_t> movers;  // mover of member k
  bool alive = true;
};

struct DriftBodies {
  std::vector<DriftBody> bodies;
  double frame_rate = 0;     // Omega in the patch frame, 0 otherwise
  double dt = 0;             // length of the drift (for eq. (2.2) of new COMs)
  std::int64_t next_id = 0;  // the id a new aggregate takes
  StickingRules rules;
  bool refine = true;    // iterate predicted contact times on the exact paths (§2.3.6 fn. 5)
  bool quartic = false;  // full quartic prediction instead of the quadratic
  aggregate::RotationIntegrator* rotation = nullptr;
  // Counters of the drift; listings_kept: events after which a body needed no search of its
  // listed members (EventDrift::Listing).
  std::uint64_t merges = 0, liberations = 0, refinements = 0, misses = 0, jammed = 0,
                listings_kept = 0;
  // Tests: check every member spared a search by its body's listing against the exact capsule
  // test, counting the members the bound wrongly spared (none, if the bound is right).
  bool verify_listings = false;
  std::uint64_t listing_violations = 0;

  // How far member k of body b may stray, between drift time `from` (its body's time) and the end
  // of the drift, from the straight line through its position at the COM's velocity: its arm
  // turns by at most |patch spin| (dt - from) (with half again for nutation and torque-free
  // changes of the spin), and never further than across the arm's sphere.
  double stray(const DriftBody& d, std::size_t member, double from) const {
    return d.body.arm(member).norm() * turn(d, from);
  }
  // The stray of a member per metre of arm: the same for every member of the body.
  double turn(const DriftBody& d, double from) const {
    return std::min(2.0, 1.5 * d.body.patch_spin(frame_rate).norm() * (dt - from));
  }

  // Integrates body b forward to drift time t: COM on its straight drift path, rotation by
  // Euler's equations (torque-free: torques are kicks of the step) with the frame turn.
  void advance(std::uint32_t b, double t);
};

}  // namespace ringpatch::collide
