// ringpatch/collide/prediction_bound.hpp — when a member's predicted contacts need not be
// predicted again after its body was hit. The prediction of a pair with a member is the
// second-order expansion r + v tau + c tau^2 / 2 of their separation (Perrine (2011) §2.3.5);
// a pair it found no contact for keeps that answer while the expansion predict would compute now
// stays farther from contact than it was from touching. Both bounds below are in metres, so a
// pair's clearance is spent by the path changes of its bodies summed (docs/physics.md,
// "Collisions": a big body hit by one particle keeps almost all its predictions).
#pragma once

#include "ringpatch/core/vector.hpp"

namespace ringpatch::collide {

// A body's motion as the bounds read it (BodyModel::motion): the COM at drift time `time` and its
// velocity, both in the frame of the body's box (0, 0); the spin in space and relative to the
// patch frame; `reach`, a bound on every member's distance from the COM.
struct BodyMotion {
  Vec3 centre = Vec3::Zero(), velocity = Vec3::Zero();
  Vec3 space_spin = Vec3::Zero(), patch_spin = Vec3::Zero();
  double time = 0, reach = 0;
};

// How far the expansion of any member's path (from its body's state) can move over the rest of
// the drift [after.time, dt] when the body goes from `before` to `after` (an event, a merge, a
// liberation that keeps the body, or only time passing). Members keep their places through an
// event; their velocities V + w x o and curvatures w x (w x o) jump with the COM velocity, the
// spin and the COM's place (o changes by the COM's jump). Between the two states the expansion
// drifts from the true path by the angular acceleration of torque-free rotation (|dw/dt| <= |w|^2
// by Euler's equations, each |I_j - I_k| <= I_i) and the turn of the curvature (<= 3 |w|^3 |o|).
// Infinite (no bound) when the body turns by more than 0.1 rad in the drift.
double path_change(const BodyMotion& before, const BodyMotion& after, double dt);

// A lower bound on how far the expansion r + v tau + c tau^2 / 2 stays from touching (|.| =
// reach) over tau in [0, horizon], less the margin by which the quadratic predict solves differs
// from |expansion|^2 - reach^2 (its cubic and quartic terms) for any expansion within the bound
// of this one. Negative when the expansion comes within that of touching.
double expansion_clearance(const Vec3& r, const Vec3& v, const Vec3& c, double reach,
                           double horizon);

}  // namespace ringpatch::collide
