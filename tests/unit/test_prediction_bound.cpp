// tests/unit/test_prediction_bound.cpp — the bounds that spare a body's members predictions
// (collide/prediction_bound.hpp) against what they bound: the second-order expansion of a
// member's path computed from a torque-free rigid body integrated here on its own (Euler's
// equations, RK4 with small steps, in a frame turning at Omega), before and after random
// events (a kick, a new spin, the COM moved and the axes turned as a merge does); and the
// clearance of an expansion against a dense scan of it and of the quadratic predict solves for
// expansions moved by less than the clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ringpatch/collide/prediction_bound.hpp"
#include "ringpatch/core/vector.hpp"

namespace ringpatch::collide {
namespace {

constexpr double omega_frame = 1.6e-4;  // the patch frame's rate (rad/s)
constexpr double dt = 5.0;              // the drift

Mat3 cross_matrix(const Vec3& w) {
  Mat3 m;
  m << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  return m;
}

Mat3 random_rotation(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(random), normal(random), normal(random), normal(random));
  return q.normalized().toRotationMatrix();
}

Vec3 random_vector(std::mt19937_64& random, double scale) {
  std::normal_distribution<double> normal;
  return Vec3(normal(random), normal(random), normal(random)) * scale;
}

// A rigid body drifting torque-free in the patch frame: COM on a straight line, attitude L
// (body to patch axes) turning at the patch spin L w - Omega z, body spin w by Euler's equations.
struct Body {
  Vec3 centre, velocity, spin;  // spin in body axes
  Vec3 moments;                 // principal, in body axes
  Mat3 attitude;
  double time = 0, reach = 0;

  Vec3 patch_spin() const { return attitude * spin - Vec3(0, 0, omega_frame); }
  BodyMotion motion() const {
    return {centre, velocity, attitude * spin, patch_spin(), time, reach};
  }
  void advance(double to) {
    const int steps = std::max(1, static_cast<int>(std::ceil((to - time) / 0.01)));
    const double h = (to - time) / steps;
    auto rate = [&](const Mat3& l, const Vec3& w, Mat3& dl, Vec3& dw) {
      dl = cross_matrix(l * w - Vec3(0, 0, omega_frame)) * l;
      const Vec3 iw = moments.cwiseProduct(w);
      dw = iw.cross(w).cwiseQuotient(moments);
    };
    for (int k = 0; k < steps; ++k) {
      Mat3 l1, l2, l3, l4;
      Vec3 w1, w2, w3, w4;
      rate(attitude, spin, l1, w1);
      rate(attitude + 0.5 * h * l1, spin + 0.5 * h * w1, l2, w2);
      rate(attitude + 0.5 * h * l2, spin + 0.5 * h * w2, l3, w3);
      rate(attitude + h * l3, spin + h * w3, l4, w4);
      attitude += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
      spin += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
    }
    centre += velocity * (to - time);
    time = to;
  }
};

// The expansion predict computes for a member at body offset o (body axes) from the body's
// state: position, velocity V + w x a and curvature w x (w x a) with a = L o.
struct Expansion {
  Vec3 position, velocity, curvature;
  double from;
  Vec3 at(double s) const {
    const double tau = s - from;
    return position + velocity * tau + 0.5 * curvature * tau * tau;
  }
};

Expansion expansion_of(const Body& b, const Vec3& offset) {
  const Vec3 arm = b.attitude * offset, w = b.patch_spin();
  return {b.centre + arm, b.velocity + w.cross(arm), w.cross(w.cross(arm)), b.time};
}

double largest_gap(const Expansion& x, const Expansion& y, double from) {
  double most = 0;
  for (int k = 0; k <= 400; ++k) {
    const double s = from + (dt - from) * k / 400.0;
    most = std::max(most, (x.at(s) - y.at(s)).norm());
  }
  return most;
}

Body random_body(std::mt19937_64& random, double spin) {
  std::uniform_real_distribution<double> uniform(0, 1);
  Body b;
  // Principal moments of a real body: each at most the sum of the other two.
  const Vec3 extent(0.2 + uniform(random), 0.2 + uniform(random), 0.2 + uniform(random));
  b.moments = Vec3(extent[1] * extent[1] + extent[2] * extent[2],
                   extent[0] * extent[0] + extent[2] * extent[2],
                   extent[0] * extent[0] + extent[1] * extent[1]);
  b.centre = random_vector(random, 100.0);
  b.velocity = random_vector(random, 1e-2);
  b.spin = random_vector(random, spin);
  b.attitude = random_rotation(random);
  b.reach = 1 + 50 * uniform(random);
  return b;
}

// One event at time t: the COM kicked, the spin changed, and (as a merge does) the COM moved by
// `jump` with the members in place and the principal axes turned, the moments changed.
void hit(Body& b, std::vector<Vec3>& offsets, std::mt19937_64& random, double kick, double turn,
         double jump) {
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<Vec3> places;
  for (const Vec3& o : offsets) places.push_back(b.centre + b.attitude * o);
  const Vec3 space_spin = b.attitude * b.spin + random_vector(random, turn);
  b.velocity += random_vector(random, kick);
  b.centre += random_vector(random, jump);
  if (jump > 0) {
    const Mat3 small =
        Eigen::AngleAxisd(0.3 * uniform(random), Vec3(random_vector(random, 1.0).normalized()))
            .toRotationMatrix();
    b.attitude = b.attitude * small;
    b.moments = b.moments.cwiseProduct(
        Vec3(1 + 0.1 * uniform(random), 1 + 0.1 * uniform(random), 1 + 0.1 * uniform(random)));
    b.moments[2] = std::min(b.moments[2], b.moments[0] + b.moments[1]);
  }
  b.spin = b.attitude.transpose() * space_spin;
  double reach = 0;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    offsets[k] = b.attitude.transpose() * (places[k] - b.centre);
    reach = std::max(reach, offsets[k].norm());
  }
  b.reach = std::max(b.reach, reach);
}

TEST(PathChange, BoundsTheMovedExpansionThroughEventsAndRotation) {
  std::mt19937_64 random(20261218);
  std::uniform_real_distribution<double> uniform(0, 1);
  int bounded = 0, worst_case = 0;
  double tightest = 0;  // the largest ratio of the moved expansion to the bound
  for (int trial = 0; trial < 400; ++trial) {
    // Spins from the ring's (~Omega) to ones that turn the body 0.05 rad in the drift.
    const double spin = std::pow(10.0, -4.0 + 2.0 * uniform(random)) * 0.6;
    Body body = random_body(random, spin);
    std::vector<Vec3> offsets;
    for (int k = 0; k < 4; ++k) {
      const Vec3 o = random_vector(random, 1.0).normalized() * body.reach * uniform(random);
      offsets.push_back(o);
    }
    // A chain of events; the expansions at the start against those after each event.
    std::vector<Expansion> first;
    for (const Vec3& o : offsets) first.push_back(expansion_of(body, o));
    double sum = 0;
    double t = 0;
    const int events = 1 + static_cast<int>(6 * uniform(random));
    for (int e = 0; e < events; ++e) {
      const BodyMotion before = body.motion();
      t += (dt - t) * uniform(random) * 0.5;
      body.advance(t);
      const int kind = trial % 4;  // time only, a kick, a new spin, a merge's move
      hit(body, offsets, random, kind == 1 ? 1e-4 * uniform(random) : 0.0,
          kind == 2 ? spin * 0.1 * uniform(random) : 0.0, kind == 3 ? 0.5 * uniform(random) : 0.0);
      const double change = path_change(before, body.motion(), dt);
      ASSERT_GE(change, 0.0);
      sum += change;
    }
    if (!std::isfinite(sum)) continue;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const double moved = largest_gap(expansion_of(body, offsets[k]), first[k], t);
      EXPECT_LE(moved, sum) << "trial " << trial << ", member " << k << ", spin " << spin;
      tightest = std::max(tightest, moved / sum);
      ++bounded;
      if (moved > 0.1 * sum) ++worst_case;
    }
  }
  std::printf("%d members bounded; the moved expansion reached %.3g of its bound (%d above 0.1)\n",
              bounded, tightest, worst_case);
  EXPECT_GT(bounded, 1000);
  EXPECT_GT(tightest, 1e-3);  // the bound is not vacuous
}

TEST(PathChange, NoBoundForAFastTurningBody) {
  BodyMotion before, after;
  before.patch_spin = Vec3(0, 0, 0.1);
  before.space_spin = before.patch_spin;
  after = before;
  after.time = 1;
  EXPECT_TRUE(std::isinf(path_change(before, after, dt)));  // 0.75 rad in the drift
  after.time = -1;                                          // a state older than the one it follows
  before.patch_spin = before.space_spin = Vec3::Zero();
  EXPECT_TRUE(std::isinf(path_change(before, after, dt)));
}

TEST(ExpansionClearance, HoldsForTheExpansionAndTheQuadraticOfAnyNearOne) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  int tested = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double reach = 0.5 + 2 * uniform(random), horizon = dt * uniform(random);
    const Vec3 r = random_vector(random, 1.0).normalized() * reach * (1 + 0.05 * uniform(random));
    const Vec3 v = random_vector(random, 5e-3);
    const Vec3 c = random_vector(random, std::pow(10.0, -7 + 3 * uniform(random)));
    const double clearance = expansion_clearance(r, v, c, reach, horizon);
    if (!(clearance > 0)) continue;
    ++tested;
    auto x = [&](double tau) { return r + v * tau + 0.5 * c * tau * tau; };
    for (int k = 0; k <= 200; ++k)
      ASSERT_GE(x(horizon * k / 200.0).norm() - reach, clearance) << trial;
    // Another expansion from a later start, within the clearance of this one: the quadratic
    // of predict (|x|^2 - reach^2 to second order) has no root before the horizon.
    const double start = horizon * uniform(random), rest = horizon - start;
    const double budget = clearance * uniform(random);
    const double share[3] = {uniform(random), uniform(random), uniform(random)};
    const double total = share[0] + share[1] + share[2];
    const Vec3 r2 = x(start) + random_vector(random, 1.0).normalized() * budget * share[0] / total;
    const Vec3 v2 =
        v + c * start +
        random_vector(random, 1.0).normalized() * budget * share[1] / total / std::max(rest, 1e-9);
    const Vec3 c2 = c + random_vector(random, 1.0).normalized() * 2 * budget * share[2] / total /
                            std::max(rest * rest, 1e-18);
    const double gap = r2.squaredNorm() - reach * reach, rv = r2.dot(v2),
                 a2 = v2.squaredNorm() + r2.dot(c2);
    for (int k = 0; k <= 200; ++k) {
      const double s = rest * k / 200.0;
      ASSERT_GT(gap + 2 * rv * s + a2 * s * s, 0.0) << trial << " at " << s;
    }
  }
  std::printf("%d expansions with a clearance tested\n", tested);
  EXPECT_GT(tested, 1000);
}

TEST(ExpansionClearance, ByHand) {
  const Vec3 r(2.0, 0, 0), v(-1e-2, 0, 0), c = Vec3::Zero();
  // Closing at 1 cm/s from 0.5 m apart: 0.45 m left after 5 s; less the truncation margin.
  const double left = expansion_clearance(r, v, c, 1.5, 5.0);
  EXPECT_GT(left, 0.0);
  EXPECT_LE(left, 0.45);
  EXPECT_LT(expansion_clearance(r, v, c, 1.5, 100.0), 0.0);  // touches after 50 s
  // At rest but curving in by 0.05 tau^2: touches after 3.2 s.
  EXPECT_LT(expansion_clearance(r, Vec3::Zero(), Vec3(-0.1, 0, 0), 1.5, 5.0), 0.0);
  EXPECT_LT(expansion_clearance(r, v, c, 1.5, 0.0), 0.0);  // no horizon, nothing to bound
}

}  // namespace
}  // namespace ringpatch::collide
