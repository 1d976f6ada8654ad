// tests/physics/test_rigid_bodies.cpp — the rigid-body mechanics of aggregate/ against answers
// written down elsewhere.
#include <gsl/gsl_sf_ellint.h>
#include <gsl/gsl_sf_elljac.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <vector>

#include "ringpatch/aggregate/loads.hpp"
#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/aggregate/rigid_impact.hpp"
#include "ringpatch/aggregate/rotation.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"

// The cases:
//  1. a torque-free asymmetric top follows the Jacobi-elliptic solution of Euler's equations
//     (Landau & Lifshitz, Mechanics §37) and conserves its angular momentum and energy;
//  2. in the rotating patch a torque-free aggregate keeps its inertial orientation: it turns at
//     -Omega about z (precesses clockwise seen from +z, Perrine (2011) §2.3.3);
//  3. an elongated aggregate in the tidal field librates about the radial direction at
//     Omega sqrt(3 (B - A) / C) (small amplitude, from its own moments);
//  4. impacts: the frictionless impulse against the hand-derived one for a sphere hitting a
//     dumbbell's end, energy/momentum/angular momentum for eps_n = 1, -eps_n u_n otherwise;
//  5. merging and liberation conserve linear and angular momentum to round-off;
//  6. a spinning rod loses its outer members exactly when omega^2 r passes the strength limit;
//  7. the "no holes" split into connected components (Perrine (2011) §2.2's five-in-a-line).
namespace ringpatch::aggregate {
namespace {

constexpr double pi = constants::pi;
constexpr double density = 500;  // kg/m^3, Perrine (2011) §3.1

MemberState sphere_at(std::uint64_t id, const Vec3& position, double radius = 1.0,
                      const Vec3& velocity = Vec3::Zero()) {
  return {id,       4.0 / 3.0 * pi * density * radius * radius * radius,
          radius,   position,
          velocity, Vec3::Zero()};
}

// Inertial linear and angular momentum (about the patch origin) of member states in a frame
// turning at frame_rate about z: sum m v, sum m r x (v + Omega z x r) + (2/5) m R^2 spin.
struct Totals {
  Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();
};
Totals totals(const std::vector<MemberState>& states, double frame_rate) {
  Totals t;
  const Vec3 frame(0, 0, frame_rate);
  for (const MemberState& s : states) {
    t.momentum += s.mass * s.velocity;
    t.angular += s.mass * s.position.cross(s.velocity + frame.cross(s.position)) +
                 0.4 * s.mass * s.radius * s.radius * s.spin;
  }
  return t;
}
std::vector<MemberState> states_of(const RigidBody& b, double frame_rate) {
  std::vector<MemberState> out;
  for (std::size_t k = 0; k < b.members.size(); ++k) out.push_back(b.member_state(k, frame_rate));
  return out;
}

// An irregular aggregate of touching spheres (a bent chain with a branch).
std::vector<MemberState> irregular(const Vec3& centre = Vec3::Zero()) {
  std::vector<MemberState> m;
  const Vec3 p[] = {{0, 0, 0}, {2, 0, 0}, {4, 0.3, 0}, {2, 2, 0}, {0, 0, 2}, {-1.6, 1.2, 0}};
  for (int k = 0; k < 6; ++k) m.push_back(sphere_at(k, centre + p[k], k == 3 ? 0.9 : 1.0));
  return m;
}

TEST(RigidBody, TorqueFreeAsymmetricTopFollowsTheJacobiEllipticSolution) {
  RigidBody body = assemble(irregular(), 0.0, 0);
  const double I1 = body.moments[0], I2 = body.moments[1], I3 = body.moments[2];
  ASSERT_LT(I1, I2);
  ASSERT_LT(I2, I3);
  // Start on the (1, 3) plane: Omega = (A1 cn, A2 sn, A3 dn) with M^2 > 2 E I2 (L&L §37).
  const double w1 = 2e-3, w3 = 5e-3;
  body.spin = {w1, 0, w3};
  const double energy = 0.5 * (I1 * w1 * w1 + I3 * w3 * w3);
  const double m2 = I1 * I1 * w1 * w1 + I3 * I3 * w3 * w3;
  ASSERT_GT(m2, 2 * energy * I2);
  const double A1 = std::sqrt((2 * energy * I3 - m2) / (I1 * (I3 - I1)));
  const double A2 = std::sqrt((2 * energy * I3 - m2) / (I2 * (I3 - I2)));
  const double A3 = std::sqrt((m2 - 2 * energy * I1) / (I3 * (I3 - I1)));
  const double rate = std::sqrt((I3 - I2) * (m2 - 2 * energy * I1) / (I1 * I2 * I3));
  const double k2 = (I2 - I1) * (2 * energy * I3 - m2) / ((I3 - I2) * (m2 - 2 * energy * I1));
  ASSERT_NEAR(A1, w1, 1e-15);
  ASSERT_NEAR(A3, w3, 1e-15);
  const double period = 4 * gsl_sf_ellint_Kcomp(std::sqrt(k2), GSL_PREC_DOUBLE) / rate;
  const Vec3 angular0 = body.angular_momentum();

  const double tolerance = 1e-10, dt = period / 200;
  RotationIntegrator rotation(tolerance);
  const int steps = 20 * 200;
  double worst = 0, worst_l = 0, worst_e = 0;
  for (int s = 1; s <= steps; ++s) {
    rotation.advance(body, dt, Vec3::Zero(), 0.0);
    double sn, cn, dn;
    gsl_sf_elljac_e(rate * s * dt, k2, &sn, &cn, &dn);
    const Vec3 exact(A1 * cn, A2 * sn, A3 * dn);
    worst = std::max(worst, (body.spin - exact).norm() / exact.norm());
    worst_l = std::max(worst_l, (body.angular_momentum() - angular0).norm() / angular0.norm());
    const double e = 0.5 * body.moments.dot(body.spin.cwiseProduct(body.spin));
    worst_e = std::max(worst_e, std::abs(e / energy - 1));
  }
  std::printf(
      "asymmetric top: period %.1f s, k^2 %.3f, 20 periods in %d intervals: spin error "
      "%.2e, |L| drift %.2e, E drift %.2e (%.1f evaluations per interval)\n",
      period, k2, steps, worst, worst_l, worst_e,
      static_cast<double>(rotation.evaluations()) / steps);
  // Local error per interval <= tolerance (in radians of the interval's rotation and in the
  // entries of Lambda); over n intervals it grows at most linearly: n * tolerance per radian of
  // phase, and the phase of 20 periods is ~ 20 * 2 pi.
  EXPECT_LT(worst, steps * tolerance * 20 * 2 * pi);
  EXPECT_LT(worst_l, steps * tolerance * 10);
  EXPECT_LT(worst_e, steps * tolerance * 10);
  EXPECT_GT(k2, 0.05);  // a genuinely asymmetric motion, not a near-axial one
}

TEST(RigidBody, TorqueFreeAggregateKeepsItsInertialOrientationInThePatch) {
  const double omega = 1.2e-4;  // A ring
  // A regular tetrahedron of equal spheres: isotropic inertia ("sphere-like").
  std::vector<MemberState> m;
  const double s = 2 / std::sqrt(8.0);
  const Vec3 p[] = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
  for (int k = 0; k < 4; ++k) m.push_back(sphere_at(k, p[k]));
  // Members at rest in the patch: the inertial spin is Omega z (co-rotating). Give them instead
  // an inertial spin of zero: patch velocities -Omega z x d.
  for (auto& x : m) x.velocity = -Vec3(0, 0, omega).cross(x.position);
  RigidBody body = assemble(m, omega, 0);
  EXPECT_LT(body.space_spin().norm(), 1e-18);
  const Mat3 start = body.orientation;
  RotationIntegrator rotation(1e-10);
  const double dt = 5.0;
  const int steps = 10000;  // ~ 0.95 orbit
  for (int k = 0; k < steps; ++k) rotation.advance(body, dt, Vec3::Zero(), omega);
  const double angle = -omega * dt * steps;
  Mat3 turn;
  turn << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  const double error = (body.orientation - turn * start).norm();
  // A member offset turns clockwise seen from +z: its polar angle decreases by Omega t.
  const Vec3 d0 = start * body.offset(0), d1 = body.arm(0);
  double turned = std::atan2(d1[1], d1[0]) - std::atan2(d0[1], d0[0]);
  turned = std::remainder(turned, 2 * pi);
  std::printf(
      "inertially fixed tetrahedron: Lambda vs R_z(-Omega t) Lambda0 %.2e after %.2f "
      "orbits; member angle %.6f rad (expected %.6f)\n",
      error, omega * dt * steps / (2 * pi), turned, std::remainder(angle, 2 * pi));
  EXPECT_LT(error, 1e-12);
  EXPECT_NEAR(turned, std::remainder(angle, 2 * pi), 1e-12);

  // Spinning about a tilted axis: the inertial angular momentum is fixed, so in patch axes it
  // turns at -Omega about z.
  RigidBody spinning = body;
  spinning.set_angular_momentum(spinning.inertia() * Vec3(1e-3, 0, 2e-3));
  const Vec3 l0 = spinning.angular_momentum();
  for (int k = 0; k < 1000; ++k) rotation.advance(spinning, dt, Vec3::Zero(), omega);
  const double a = -omega * dt * 1000;
  const Vec3 expected(std::cos(a) * l0[0] - std::sin(a) * l0[1],
                      std::sin(a) * l0[0] + std::cos(a) * l0[1], l0[2]);
  const double l_error = (spinning.angular_momentum() - expected).norm() / l0.norm();
  std::printf("spinning tetrahedron: L in patch axes vs R_z(-Omega t) L0: %.2e\n", l_error);
  EXPECT_LT(l_error, 1e-9);
}

// One rotational leapfrog step (kick-drift-kick of the angular momentum) as the aggregate module
// takes it: L += h N, torque-free Euler drift with the frame turn, L += h N at the new attitude.
void rotational_step(RigidBody& b, RotationIntegrator& rotation, const TidalField& tides,
                     double dt) {
  const std::vector<Vec3> none(b.members.size(), Vec3::Zero());
  b.set_angular_momentum(b.angular_momentum() + 0.5 * dt * body_load(b, none, tides).torque);
  rotation.advance(b, dt, Vec3::Zero(), tides.omega);
  b.set_angular_momentum(b.angular_momentum() + 0.5 * dt * body_load(b, none, tides).torque);
}

TEST(RigidBody, ElongatedAggregateLibratesAboutTheRadialDirectionAtTheTidalFrequency) {
  const double omega = 1.2e-4;
  const TidalField tides{omega, omega};
  // A planar body (three in a line with one on the side): principal axis 3 along z.
  std::vector<MemberState> m{sphere_at(0, {-2, 0, 0}), sphere_at(1, {0, 0, 0}),
                             sphere_at(2, {2, 0, 0}), sphere_at(3, {0.5, 1.9, 0})};
  RigidBody body = assemble(m, omega, 0);
  const double A = body.moments[0], B = body.moments[1], C = body.moments[2];
  ASSERT_GT(std::abs(body.orientation(2, 2)), 1 - 1e-12);  // axis 3 is z
  const double expected = omega * std::sqrt(3 * (B - A) / C);
  // Long axis (axis 1) 0.01 rad from radial; co-rotating (at rest in the patch).
  const double phi0 = 0.01;
  Mat3 attitude;
  attitude << std::cos(phi0), -std::sin(phi0), 0, std::sin(phi0), std::cos(phi0), 0, 0, 0, 1;
  body.orientation = attitude;
  body.set_angular_momentum(body.inertia() * Vec3(0, 0, omega));
  RotationIntegrator rotation(1e-12);
  const double dt = 5.0;
  auto angle = [&] { return std::atan2(body.orientation(1, 0), body.orientation(0, 0)); };
  double previous = angle(), t = 0;
  std::vector<double> crossings;
  while (crossings.size() < 7) {
    rotational_step(body, rotation, tides, dt);
    t += dt;
    const double now = angle();
    if ((previous > 0) != (now > 0)) crossings.push_back(t - dt * now / (now - previous));
    previous = now;
  }
  const double measured = 3 * 2 * pi / (crossings[6] - crossings[0]);
  // The tidal torque is -(3/2) Omega^2 (B - A) sin 2 phi: a pendulum in psi = 2 phi, whose
  // frequency at amplitude psi0 is lower by psi0^2 / 16 (= phi0^2 / 4) to leading order.
  const double finite_amplitude = expected * (1 - phi0 * phi0 / 4);
  std::printf(
      "libration: A, B, C = %.4g %.4g %.4g kg m^2; frequency %.6e vs Omega sqrt(3(B-A)/C) "
      "= %.6e rad/s (%.2e; with the amplitude correction %.2e)\n",
      A, B, C, measured, expected, measured / expected - 1, measured / finite_amplitude - 1);
  // Left over: the leapfrog's (w dt)^2 / 24 ~ 2e-8, the next amplitude term ~ phi0^4 ~ 1e-8 and
  // the linear interpolation of the zero crossings.
  EXPECT_NEAR(measured / finite_amplitude, 1.0, 1e-6);
}

TEST(RigidBody, SphereHittingADumbbellsEndBouncesWithTheRigidBodyImpulse) {
  const double omega = 0;  // inertial: energy is the plain kinetic energy
  RigidBody dumbbell = assemble({sphere_at(0, {-1, 0, 0}), sphere_at(1, {1, 0, 0})}, omega, 0);
  const MemberState ball = sphere_at(2, {1, 2, 0}, 1.0, {0, -0.01, 0});  // hits member 1
  const Vec3 n(0, -1, 0);  // from the ball (body 1) to the member (body 2)
  ImpactBody a{ball.mass, Mat3::Zero(), -n * ball.radius, ball.velocity};
  const Vec3 contact = dumbbell.centre + dumbbell.arm(1) - n;  // member 1's surface
  const Vec3 arm = contact - dumbbell.centre;
  ImpactBody b{dumbbell.mass, dumbbell.inverse_inertia(), arm,
               dumbbell.velocity + dumbbell.patch_spin(omega).cross(arm)};
  // Hand derivation (arm (1, 1, 0), n along y): 1/m_eff = 1/m + 1/M + l_x^2 / I_z.
  const double Iz = dumbbell.inertia()(2, 2);
  for (double eps : {1.0, 0.5}) {
    const Impulse j = rigid_impact(a, b, n, eps);
    const double by_hand = (1 + eps) * 0.01 / (1 / ball.mass + 1 / dumbbell.mass + 1.0 / Iz);
    EXPECT_NEAR(j.magnitude, by_hand, 1e-15 * by_hand);
    // After: momentum, angular momentum (about the origin), normal speed -eps times.
    const Vec3 v1 = ball.velocity + j.dv1, v2 = dumbbell.velocity + j.dv2;
    const Vec3 w2 = dumbbell.space_spin() + j.dspin2;
    const Vec3 p_before = ball.mass * ball.velocity + dumbbell.mass * dumbbell.velocity;
    const Vec3 p_after = ball.mass * v1 + dumbbell.mass * v2;
    EXPECT_LT((p_after - p_before).norm(), 1e-15 * p_before.norm());
    const Vec3 l_before = ball.mass * ball.position.cross(ball.velocity);
    const Vec3 l_after = ball.mass * ball.position.cross(v1) +
                         dumbbell.mass * dumbbell.centre.cross(v2) + dumbbell.inertia() * w2;
    EXPECT_LT((l_after - l_before).norm(), 1e-14 * l_before.norm());
    const double u_after = (v2 + w2.cross(arm) - v1).dot(n);
    EXPECT_NEAR(u_after, eps * 0.01, 1e-15);
    if (eps == 1.0) {
      const double e_before = 0.5 * ball.mass * ball.velocity.squaredNorm();
      const double e_after = 0.5 * ball.mass * v1.squaredNorm() +
                             0.5 * dumbbell.mass * v2.squaredNorm() +
                             0.5 * w2.dot(dumbbell.inertia() * w2);
      std::printf("sphere on dumbbell end, eps 1: j = %.6e (hand %.6e), energy %.3e relative\n",
                  j.magnitude, by_hand, e_after / e_before - 1);
      EXPECT_NEAR(e_after / e_before, 1.0, 1e-14);
    }
  }
}

TEST(RigidBody, MergingAndLiberationConserveMomentumAndAngularMomentum) {
  const double omega = 1.2e-4;
  Random random(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<MemberState> m =
        irregular(Vec3(random.uniform(-50, 50), random.uniform(-50, 50), 0));
    for (auto& s : m) {
      for (int k = 0; k < 3; ++k) {
        s.velocity[k] = random.uniform(-1e-3, 1e-3);
        s.spin[k] = random.uniform(-1e-3, 1e-3);
      }
      s.velocity[1] += -1.5 * omega * s.position[0];  // the shear
    }
    const Totals before = totals(m, omega);
    const RigidBody body = assemble(m, omega, 1);
    const Totals merged = totals(states_of(body, omega), omega);
    const double scale_p = before.momentum.norm() + 1e-300, scale_l = before.angular.norm();
    EXPECT_LT((merged.momentum - before.momentum).norm(), 1e-13 * scale_p);
    EXPECT_LT((merged.angular - before.angular).norm(), 1e-13 * scale_l);
    // Liberate member 2: it leaves with its rigid-body velocity and spin; the rest reassembles.
    std::vector<MemberState> rest = states_of(body, omega);
    const MemberState freed = rest[2];
    rest.erase(rest.begin() + 2);
    const RigidBody remaining = assemble(rest, omega, 1);
    std::vector<MemberState> after = states_of(remaining, omega);
    after.push_back(freed);
    const Totals split = totals(after, omega);
    EXPECT_LT((split.momentum - before.momentum).norm(), 1e-13 * scale_p);
    EXPECT_LT((split.angular - before.angular).norm(), 1e-13 * scale_l);
  }
}

TEST(RigidBody, SpinningRodLosesItsOuterMembersExactlyAtTheStrengthLimit) {
  std::vector<MemberState> m;
  for (int k = 0; k < 5; ++k) m.push_back(sphere_at(k, {2.0 * (k - 2), 0, 0}));
  RigidBody rod = assemble(m, 0.0, 0);
  const Strength strength{100.0, 1e300, 0.0};
  // Tensile load on the outer members (r = 4 m) is omega^2 r: the limit 100 Pa pi R^2 / m.
  const double limit = 100.0 * pi / m[0].mass;
  const double critical = std::sqrt(limit / 4.0);
  const std::vector<Vec3> no_forces(5, Vec3::Zero());
  const TidalField none{};
  for (double factor : {1 - 1e-9, 1 + 1e-9}) {
    rod.set_angular_momentum(rod.inertia() * Vec3(0, 0, critical * factor));
    const BodyLoad load = body_load(rod, no_forces, none);
    const Vec3 alpha = angular_acceleration(rod, load.torque);
    std::vector<int> failed;
    for (std::size_t k = 0; k < 5; ++k) {
      const BondLoad bond = bond_load(rod, k, Vec3::Zero(), load, alpha, none);
      if (strength.fails(rod, k, bond)) failed.push_back(static_cast<int>(rod.members[k].id));
      if (std::abs(rod.arm(k).norm() - 4) < 1e-9) {
        EXPECT_NEAR(bond.tensile, std::pow(critical * factor, 2) * 4, 1e-12 * limit);
      }
    }
    if (factor < 1) {
      EXPECT_TRUE(failed.empty());
    } else {
      EXPECT_EQ(failed, (std::vector<int>{0, 4}));
    }
  }
  // The size scaling: R_enclosing^exponent multiplies the strength.
  const Strength scaled{100.0, 1e300, 1.0};
  rod.set_angular_momentum(rod.inertia() * Vec3(0, 0, critical * std::sqrt(5.0) * 0.999));
  const BodyLoad load = body_load(rod, no_forces, none);
  EXPECT_FALSE(scaled.fails(rod, 0, bond_load(rod, 0, Vec3::Zero(), load, Vec3::Zero(), none)));
  EXPECT_DOUBLE_EQ(rod.enclosing_radius(), 5.0);
}

TEST(RigidBody, LiberationSplitsTheRestIntoTouchingGroups) {
  // Perrine (2011) §2.2's artefact: five in a line, the middle one liberated.
  std::vector<MemberState> line;
  for (int k = 0; k < 5; ++k) line.push_back(sphere_at(k, {2.0 * k, 0, 0}));
  const RigidBody rod = assemble(line, 0.0, 0);
  EXPECT_EQ(connected_components(rod).size(), 1u);
  std::vector<MemberState> rest = states_of(rod, 0.0);
  rest.erase(rest.begin() + 2);
  const RigidBody holed = assemble(rest, 0.0, 0);
  const auto groups = connected_components(holed);
  ASSERT_EQ(groups.size(), 2u);
  std::vector<std::uint64_t> first, second;
  for (std::size_t k : groups[0]) first.push_back(holed.members[k].id);
  for (std::size_t k : groups[1]) second.push_back(holed.members[k].id);
  EXPECT_EQ(first, (std::vector<std::uint64_t>{0, 1}));
  EXPECT_EQ(second, (std::vector<std::uint64_t>{3, 4}));
  // A compact cluster with a gap of 2% of a diameter stays whole only within the tolerance.
  std::vector<MemberState> pair{sphere_at(0, {0, 0, 0}), sphere_at(1, {2.0 * 1.005, 0, 0})};
  EXPECT_EQ(connected_components(assemble(pair, 0, 0)).size(), 1u);
  pair[1].position[0] = 2.0 * 1.02;
  EXPECT_EQ(connected_components(assemble(pair, 0, 0)).size(), 2u);
}

// A random connected cluster grown by sticking each new sphere (radius 0.8-1.2 m) onto a random
// earlier one, where it touches nothing it would overlap; then every member in turn leaves. The
// split must equal the components of the rest found by brute force (all pairs, union-find), and
// the close pairs must be exactly the brute-force ones.
TEST(RigidBody, SplitsEqualTheBruteForceComponentsOfARandomCluster) {
  Random random(2011);
  std::vector<MemberState> grown;
  while (grown.size() < 60) {
    const double radius = random.uniform(0.8, 1.2);
    const MemberState& onto =
        grown.empty()
            ? sphere_at(0, {0, 0, 0})
            : grown[static_cast<std::size_t>(random.uniform(0, static_cast<double>(grown.size())))];
    Vec3 direction(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    if (grown.empty()) {
      grown.push_back(sphere_at(0, {0, 0, 0}, radius));
      continue;
    }
    if (direction.norm() < 0.1) continue;
    const Vec3 at = onto.position + direction.normalized() * (onto.radius + radius);
    bool clear = true;
    for (const MemberState& m : grown)
      clear = clear && (m.position - at).norm() >= (m.radius + radius) * (1 - 1e-9);
    if (clear) grown.push_back(sphere_at(grown.size(), at, radius));
  }
  const RigidBody cluster = assemble(grown, 0.0, 0);
  const std::size_t n = cluster.members.size();
  auto touch = [&](std::size_t j, std::size_t k, double factor) {
    const double reach = (cluster.members[j].radius + cluster.members[k].radius) * factor;
    return (cluster.members[j].offset - cluster.members[k].offset).squaredNorm() < reach * reach;
  };
  std::vector<std::pair<std::size_t, std::size_t>> swept, brute;
  for_each_close_pair(cluster, 1 + touching_tolerance,
                      [&](std::size_t j, std::size_t k) { swept.emplace_back(j, k); });
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = j + 1; k < n; ++k)
      if (touch(j, k, 1 + touching_tolerance)) brute.emplace_back(j, k);
  std::sort(swept.begin(), swept.end());
  EXPECT_EQ(swept, brute);
  int leaves = 0, splits = 0, shown_locally = 0;
  for (std::size_t gone = 0; gone < n; ++gone) {
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](std::size_t k) {
      while (parent[k] != k) k = parent[k];
      return k;
    };
    for (const auto& [j, k] : brute)
      if (j != gone && k != gone) parent[root(k)] = root(j);
    std::map<std::size_t, std::vector<std::uint64_t>> groups;
    for (std::size_t k = 0; k < n; ++k)
      if (k != gone) groups[root(k)].push_back(cluster.members[k].id);
    std::vector<std::vector<std::uint64_t>> expected, found;
    for (auto& [r, ids] : groups)
      if (ids.size() > 1) expected.push_back(ids);
    // The local look may only ever say "whole" when the rest is whole.
    if (stays_connected_without(cluster, {gone})) {
      ++shown_locally;
      EXPECT_EQ(groups.size(), 1u) << "member " << gone << " leaving";
    }
    std::int64_t next_id = 1;
    const Breakup parts = break_up(cluster, {gone}, 0.0, next_id);
    // Every freed member and part member names the cluster member it came from.
    ASSERT_EQ(parts.freed_from.size(), parts.freed.size());
    for (std::size_t j = 0; j < parts.freed.size(); ++j)
      EXPECT_EQ(cluster.members[parts.freed_from[j]].id, parts.freed[j].id);
    ASSERT_EQ(parts.parts_from.size(), parts.parts.size());
    for (std::size_t p = 0; p < parts.parts.size(); ++p) {
      ASSERT_EQ(parts.parts_from[p].size(), parts.parts[p].members.size());
      for (std::size_t k = 0; k < parts.parts[p].members.size(); ++k)
        EXPECT_EQ(cluster.members[parts.parts_from[p][k]].id, parts.parts[p].members[k].id);
    }
    for (const RigidBody& part : parts.parts) {
      std::vector<std::uint64_t> ids;
      for (const Member& m : part.members) ids.push_back(m.id);
      std::sort(ids.begin(), ids.end());
      found.push_back(ids);
    }
    std::sort(expected.begin(), expected.end());
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, expected) << "member " << gone << " leaving";
    EXPECT_EQ(
        parts.freed.size(), n - 1 - [&] {
          std::size_t held = 0;
          for (const auto& ids : expected) held += ids.size();
          return held;
        }() + 1);
    (groups.size() == 1 ? leaves : splits) += 1;
  }
  std::printf(
      "random cluster of %zu: %d members leave it whole (%d seen so from their neighbourhood), %d "
      "split it; all as brute force\n",
      n, leaves, shown_locally, splits);
  EXPECT_GT(splits, 0);
  EXPECT_GT(leaves, 0);
  EXPECT_GT(shown_locally, 0);
}

TEST(RigidBody, ALongLoopStaysWholeWhenOneMemberLeavesThoughTheDetourIsFarAway) {
  // 60 spheres of 1 m in a circle of 19 m radius: without one the rest is a chain, connected
  // only the long way round, beyond the neighbourhood the local look examines. The split must
  // then be found by the whole-body search: one body of 59 and no one freed but the leaving one.
  std::vector<MemberState> loop;
  const std::size_t n = 60;
  const double ring = 1.0 / std::sin(std::acos(-1.0) / static_cast<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const double phi = 2 * std::acos(-1.0) * static_cast<double>(k) / static_cast<double>(n);
    loop.push_back(sphere_at(k, {ring * std::cos(phi), ring * std::sin(phi), 0}));
  }
  const RigidBody body = assemble(loop, 0.0, 0);
  EXPECT_FALSE(stays_connected_without(body, {7}));
  std::int64_t next_id = 1;
  const Breakup parts = break_up(body, {7}, 0.0, next_id);
  ASSERT_EQ(parts.parts.size(), 1u);
  EXPECT_EQ(parts.parts[0].members.size(), n - 1);
  EXPECT_EQ(parts.freed.size(), 1u);
  // Two leaving members cut it in two chains of 29.
  const Breakup halves = break_up(body, {0, 30}, 0.0, next_id);
  ASSERT_EQ(halves.parts.size(), 2u);
  EXPECT_EQ(halves.parts[0].members.size() + halves.parts[1].members.size(), n - 2);
  EXPECT_EQ(halves.freed.size(), 2u);
  std::printf("loop of %zu: one leaving keeps %zu members whole, two leaving give %zu + %zu\n", n,
              parts.parts[0].members.size(), halves.parts[0].members.size(),
              halves.parts[1].members.size());
}

}  // namespace
}  // namespace ringpatch::aggregate
