// tests/unit/test_collide.cpp — the first pieces of the collision module: restitution
// laws against hand values, the Richardson (1994) bounce against analytic post-collision states
// and conservation laws, the straight-line contact time, and the in-place merge of a particle or a
// body into an aggregate against a from-scratch assembly of the merged members, and the candidate
// grid against a scan of every box.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/collide/brute_force.hpp"
#include "ringpatch/collide/cell_grid.hpp"
#include "ringpatch/collide/hard_sphere.hpp"
#include "ringpatch/collide/restitution.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch::collide {
namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

TEST(Restitution, BorderiesLawAsPerrineQuotesIt) {
  const double v_star = 1e-5;  // Perrine (2011) §3.1: 0.001 cm/s
  // Hand values of eq. (3.1): x = v*/v.
  const double x = v_star / 5e-4;
  const double at_half_mm =
      std::sqrt(-2.0 / 3.0 * x * x + std::sqrt(10.0 / 3.0 * x * x - 5.0 / 9.0 * std::pow(x, 4)));
  EXPECT_DOUBLE_EQ(borderies_restitution(5e-4, v_star), at_half_mm);
  EXPECT_NEAR(at_half_mm, 0.1904, 1e-4);                // "approximately 0.2" at 0.5 mm/s
  EXPECT_LT(borderies_restitution(2e-3, v_star), 0.1);  // "below 0.1 above 2 mm/s"
  EXPECT_LT(borderies_restitution(1e-2, v_star), borderies_restitution(2e-3, v_star));
  EXPECT_EQ(borderies_restitution(v_star, v_star), 1.0);
  EXPECT_EQ(borderies_restitution(0.5 * v_star, v_star), 1.0);
  // Continuous at v*: the formula itself reaches 1 there.
  EXPECT_NEAR(borderies_restitution(v_star * (1 + 1e-9), v_star), 1.0, 1e-6);
}

TEST(Restitution, BridgesLawAndFloor) {
  // (v / 0.0077 cm/s)^-0.234 = 0.32 (v / 1 cm/s)^-0.234: at 1 cm/s, 0.3202.
  EXPECT_NEAR(bridges_restitution(0.01), std::pow(0.01 / 7.7e-5, -0.234), 1e-15);
  EXPECT_NEAR(bridges_restitution(0.01), 0.3202, 1e-4);
  EXPECT_EQ(bridges_restitution(7.7e-5), 1.0);
  EXPECT_EQ(bridges_restitution(1e-6), 1.0);
  Restitution law;
  law.law = RestitutionLaw::bridges;
  law.floor = 0.5;
  EXPECT_EQ(law(0.01), 0.5);
  law.law = RestitutionLaw::constant;
  law.eps_n = 0.8;
  EXPECT_EQ(law(123.0), 0.8);
  const auto p = config::Params::parse(
      "[collisions]\nrestitution = \"bridges\"\nrestitution_floor = 0.1\n", "t");
  EXPECT_EQ(Restitution::from(p.settings()).law, RestitutionLaw::bridges);
  EXPECT_EQ(Restitution::from(p.settings()).floor, 0.1);
}

Sphere sphere(double m, double r, Vec3 v, Vec3 w) {
  return {m, r, v, w};
}

TEST(HardSphere, HeadOnImpactReversesAndScalesTheRelativeSpeed) {
  // Masses 2 and 3 kg, head on along x at 1 m/s and -0.5 m/s, eps_n = 0.6, smooth.
  const Sphere a = sphere(2, 0.5, {1, 0, 0}, {0, 0, 0}),
               b = sphere(3, 0.7, {-0.5, 0, 0}, {0, 0, 0});
  const Vec3 n(1, 0, 0);
  const Bounce r = bounce(a, b, n, 0.6, 1.0);
  // Analytic: v1' = (m1 v1 + m2 v2 - m2 e (v1 - v2)) / M, v2' = (m1 v1 + m2 v2 + m1 e (v1 - v2)) /
  // M.
  const double P = 2 * 1 + 3 * -0.5, rel = 1.5;
  EXPECT_NEAR(a.velocity.x() + r.dv1.x(), (P - 3 * 0.6 * rel) / 5, 1e-15);
  EXPECT_NEAR(b.velocity.x() + r.dv2.x(), (P + 2 * 0.6 * rel) / 5, 1e-15);
  EXPECT_NEAR(r.energy_lost, 0.5 * (6.0 / 5) * (1 - 0.36) * rel * rel, 1e-15);
  EXPECT_EQ(r.dspin1.norm(), 0.0);
  EXPECT_NEAR(r.normal_speed, 1.5, 1e-15);
}

TEST(HardSphere, ObliqueRoughImpactConservesMomentaAndGivesTheAnalyticState) {
  const Sphere a = sphere(1.3, 0.9, {0.2, -0.1, 0.05}, {0.01, -0.03, 0.02});
  const Sphere b = sphere(0.7, 0.4, {-0.3, 0.25, 0.0}, {-0.02, 0.0, 0.05});
  const Vec3 n = Vec3(1, 0.4, -0.2).normalized();
  const double eps_n = 0.4, eps_t = 0.3;
  const Vec3 ra(1.0, 2.0, 3.0), rb = ra + (a.radius + b.radius) * n;
  const Bounce r = bounce(a, b, n, eps_n, eps_t);
  Sphere a2 = a, b2 = b;
  a2.velocity += r.dv1;
  b2.velocity += r.dv2;
  a2.spin += r.dspin1;
  b2.spin += r.dspin2;
  // Contact-point velocity: normal part -eps_n times, tangential eps_t times (Richardson 1994).
  const Vec3 u = contact_velocity(a, b, n, Vec3::Zero()),
             u2 = contact_velocity(a2, b2, n, Vec3::Zero());
  const Vec3 un = u.dot(n) * n, ut = u - un;
  EXPECT_LT((u2.dot(n) * n + eps_n * un).norm(), 1e-15);
  EXPECT_LT(((u2 - u2.dot(n) * n) - eps_t * ut).norm(), 1e-15);
  // Linear and total (orbital about the origin + spin) angular momentum, to round-off.
  const Vec3 p0 = a.mass * a.velocity + b.mass * b.velocity,
             p1 = a2.mass * a2.velocity + b2.mass * b2.velocity;
  EXPECT_LT((p1 - p0).norm(), 1e-14 * p0.norm());
  auto angular = [&](const Sphere& x, const Sphere& y) {
    return Vec3(x.mass * ra.cross(x.velocity) + y.mass * rb.cross(y.velocity) +
                0.4 * x.mass * x.radius * x.radius * x.spin +
                0.4 * y.mass * y.radius * y.radius * y.spin);
  };
  const Vec3 l0 = angular(a, b), l1 = angular(a2, b2);
  EXPECT_LT((l1 - l0).norm(), 1e-14 * l0.norm());
  // Kinetic energy (translation + rotation) lost equals the analytic value.
  auto energy = [](const Sphere& s) {
    return 0.5 * s.mass * s.velocity.squaredNorm() +
           0.2 * s.mass * s.radius * s.radius * s.spin.squaredNorm();
  };
  EXPECT_NEAR(energy(a) + energy(b) - energy(a2) - energy(b2), r.energy_lost,
              1e-14 * (energy(a) + energy(b)));
  EXPECT_GT(r.energy_lost, 0.0);
}

TEST(HardSphere, SmoothPerfectlyElasticImpactKeepsEnergyAndSpin) {
  const Sphere a = sphere(1, 1, {1, 0.3, 0}, {0, 0, 0.2}),
               b = sphere(1, 1, {0, 0, 0}, {0, 0, -0.1});
  const Bounce r = bounce(a, b, Vec3(1, 0, 0), 1.0, 1.0);
  EXPECT_EQ(r.energy_lost, 0.0);
  EXPECT_EQ(r.dspin1.norm(), 0.0);
  EXPECT_NEAR(r.dv1.x(), -1.0, 1e-15);  // equal masses swap the normal velocity
  EXPECT_NEAR(r.dv2.x(), 1.0, 1e-15);
}

TEST(HardSphere, InThePatchFrameNonRotatingBodiesSlideAtTheirContact) {
  // Two bodies with zero inertial spin and equal velocities seen from a frame rotating at Omega:
  // their surfaces move at -Omega z x rho relative to the frame: -Omega y at body 1's contact point
  // (rho = +x), +Omega y at body 2's (rho = -x), a relative 2 Omega y.
  const double omega = 1.2e-4;
  const Sphere a = sphere(1, 1, {0, 0, 0}, {0, 0, 0}), b = sphere(1, 1, {0, 0, 0}, {0, 0, 0});
  const Vec3 n(1, 0, 0), frame(0, 0, omega);
  EXPECT_NEAR(contact_velocity(a, b, n, frame).y(), 2 * omega, 1e-18);
  EXPECT_EQ(contact_velocity(a, b, n, Vec3::Zero()).norm(), 0.0);  // no slip seen inertially
  // Spinning at Omega in space (co-rotating), the surfaces are at rest in the frame.
  const Sphere ca = sphere(1, 1, {0, 0, 0}, frame), cb = sphere(1, 1, {0, 0, 0}, frame);
  EXPECT_EQ(contact_velocity(ca, cb, n, frame).norm(), 0.0);
}

TEST(ContactTime, StraightPathsMeetWhenTheyShould) {
  EXPECT_NEAR(*contact_time({10, 0, 0}, {-1, 0, 0}, 2.0), 8.0, 8 * eps);
  EXPECT_NEAR(*contact_time({10, 1, 0}, {-1, 0, 0}, 2.0), 10 - std::sqrt(3.0), 16 * eps);
  EXPECT_FALSE(contact_time({10, 0, 0}, {1, 0, 0}, 2.0));            // receding
  EXPECT_FALSE(contact_time({10, 3, 0}, {-1, 0, 0}, 2.0));           // passes by
  EXPECT_FALSE(contact_time({1, 0, 0}, {-1, 0, 0}, 2.0));            // already overlapping
  EXPECT_NEAR(*contact_time({2, 0, 0}, {-1, 0, 0}, 2.0), 0.0, 0.0);  // touching now
  // Grazing: distance of closest approach exactly the reach.
  EXPECT_NEAR(*contact_time({10, 2, 0}, {-1, 0, 0}, 2.0), 10.0, 1e-6);
}

ParticleStore two(const Vec3& r1, const Vec3& v1, const Vec3& r2, const Vec3& v2) {
  ParticleStore p;
  for (int k = 0; k < 2; ++k) {
    ParticleRecord rec{};
    rec.id = static_cast<std::uint64_t>(k);
    rec.aggregate_id = -1;
    rec.mass = rec.radius = 1;
    const Vec3& r = k ? r2 : r1;
    const Vec3& v = k ? v2 : v1;
    for (int c = 0; c < 3; ++c) {
      rec.position[c] = r[c];
      rec.velocity[c] = v[c];
    }
    p.append(rec);
  }
  return p;
}

TEST(BruteForce, PairMeetingAcrossTheShearedRadialBoundary) {
  const Scene scene = Scene::from(config::Params::parse("[patch]\nlx = 100.0\nly = 300.0\n", "t"));
  const double time = 5000.0, s = ShearedBoundary(scene).shear_offset(time);
  const double shear = 1.5 * scene.omega * scene.lx;
  // B (id 1) sits 3 m inside -lx/2, azimuthally shifted by s(t); its image in the outer box
  // (x + lx, y - s) is 6 m from A (id 0), which sits 3 m inside +lx/2: 4 m of gap for a 2 m
  // reach, closed at 0.01 m/s. The image moves at v_y - (3/2) Omega lx, so B's v_y = +(3/2) Omega
  // lx keeps it azimuthally at rest next to A.
  const ParticleStore p = two({47.0, 10.0, 0.0}, {0.005, 0.0, 0.0},
                              {-47.0, std::remainder(10.0 + s, 300.0), 0.0}, {-0.005, shear, 0.0});
  const auto contacts = brute_force_contacts(p, scene, time, 500.0);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].time, 400.0, 1e-9);  // (6 m - 2 m) / 0.01 m/s
  EXPECT_EQ(contacts[0].first_id, 0u);
  EXPECT_EQ(contacts[0].image_x, 1);  // B's image in the outer radial neighbour (x + lx)
}

TEST(BruteForce, NoContactWithoutTheShear) {
  // The same pair without B's compensating shear speed: the image slides past at (3/2) Omega lx
  // and misses A (azimuthal drift 0.0183 m/s x 400 s = 7 m > 2 m reach).
  const Scene scene = Scene::from(config::Params::parse("[patch]\nlx = 100.0\nly = 300.0\n", "t"));
  const double time = 5000.0, s = ShearedBoundary(scene).shear_offset(time);
  const ParticleStore p = two({47.0, 10.0, 0.0}, {0.005, 0.0, 0.0},
                              {-47.0, std::remainder(10.0 + s, 300.0), 0.0}, {-0.005, 0.0, 0.0});
  EXPECT_TRUE(brute_force_contacts(p, scene, time, 500.0).empty());
}

// ---- CellGrid against a scan of every box ----

// Swept boxes of 1 m spheres in a slab 60 x 40 x 8 m (the drift's capsules), a few much larger
// (a moonlet's), and some outside the grid's region (clamped to its border cells).
std::vector<Box3> scattered_boxes(std::size_t count, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> x(0, 60), y(0, 40), z(-4, 4), step(-1.5, 1.5);
  std::vector<Box3> boxes;
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 a(x(random), y(random), z(random));
    const double radius = k % 97 == 0 ? 6.0 : 1.0;
    boxes.push_back(
        Box3::swept(a, a + Vec3(step(random), step(random), 0.2 * step(random)), radius));
  }
  boxes.push_back(Box3::swept(Vec3(-20, 50, 9), Vec3(-18, 52, 9), 1.0));  // beyond the region
  return boxes;
}

std::vector<std::uint32_t> near_items(CellGrid& grid, const Box3& box) {
  std::vector<std::uint32_t> out;
  grid.for_each_near(box, [&](std::uint32_t item) { out.push_back(item); });
  return out;
}

// Every box the query overlaps is reported, and nothing twice.
void expect_covers(const std::vector<std::uint32_t>& found, const std::vector<Box3>& boxes,
                   const Box3& query) {
  std::vector<int> times(boxes.size(), 0);
  for (std::uint32_t item : found) {
    ASSERT_LT(item, boxes.size());
    ++times[item];
  }
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    EXPECT_LE(times[k], 1) << "item " << k;
    if (boxes[k].overlaps(query)) {
      EXPECT_EQ(times[k], 1) << "item " << k;
    }
  }
}

TEST(CellGrid, ReportsEveryOverlappingBoxOnceBeforeAndAfterInsertions) {
  std::vector<Box3> boxes = scattered_boxes(3000, 11);
  Box3 region;
  for (std::size_t k = 0; k + 1 < boxes.size(); ++k) region.include(boxes[k]);
  CellGrid grid;
  grid.build(region, 2.5, boxes);
  for (std::size_t k = 0; k < boxes.size(); k += 7)
    expect_covers(near_items(grid, boxes[k]), boxes, boxes[k]);
  // Boxes moved and grown during the drift (a collision), some far out, and new items.
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> shift(-3, 3);
  for (std::size_t k = 0; k < boxes.size(); k += 5) {
    boxes[k] = boxes[k].shifted(Vec3(shift(random), shift(random), shift(random))).grown(0.5);
    grid.insert(static_cast<std::uint32_t>(k), boxes[k]);
  }
  boxes.push_back(Box3::swept(Vec3(30, 20, 0), Vec3(31, 20, 0), 8.0));
  grid.insert(static_cast<std::uint32_t>(boxes.size() - 1), boxes.back());
  for (std::size_t k = 0; k < boxes.size(); k += 3)
    expect_covers(near_items(grid, boxes[k]), boxes, boxes[k]);
}

TEST(CellGrid, ReportsInTheSameOrderWhateverWasInsertedAgainInPlace) {
  // Items inserted again with the boxes they were built with occupy the same cells (they are told
  // apart by stamps instead of by where their cells begin): every query reports the same items in
  // the same order, which the drift's pair lists (and so its results) depend on.
  const std::vector<Box3> boxes = scattered_boxes(2000, 3);
  Box3 region;
  for (const Box3& b : boxes) region.include(b);
  CellGrid plain, stamped;
  plain.build(region, 2.0, boxes);
  stamped.build(region, 2.0, boxes);
  for (std::size_t k = 0; k < boxes.size(); k += 2)
    stamped.insert(static_cast<std::uint32_t>(k), boxes[k]);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Box3 query = boxes[k].grown(k % 3 == 0 ? 4.0 : 0.0);
    ASSERT_EQ(near_items(plain, query), near_items(stamped, query)) << "query " << k;
  }
}

TEST(CellGrid, ReportsEachOverlappingPairOfDifferentGroupsOnce) {
  // for_each_later from every item: each pair of overlapping boxes exactly once, from its earlier
  // item, and never a pair of one group (members of one rigid body in its own image).
  const std::vector<Box3> boxes = scattered_boxes(2500, 17);
  std::vector<std::uint64_t> groups(boxes.size(), CellGrid::lone);
  for (std::size_t k = 0; k < boxes.size(); ++k)
    if (k % 3 != 0) groups[k] = k % 11;  // a third free, the rest in 11 groups
  Box3 region;
  for (const Box3& b : boxes) region.include(b);
  CellGrid grid;
  grid.build(region, 2.0, boxes, groups);
  std::size_t expected = 0, found = 0;
  std::vector<std::uint8_t> seen(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    std::fill(seen.begin(), seen.end(), 0);
    grid.for_each_later(boxes[k], static_cast<std::uint32_t>(k), [&](std::uint32_t f) {
      ASSERT_GT(f, k);
      ASSERT_EQ(seen[f], 0) << "pair " << k << ", " << f << " reported twice";
      seen[f] = 1;
      EXPECT_FALSE(groups[k] != CellGrid::lone && groups[k] == groups[f]) << k << ", " << f;
      if (boxes[k].overlaps(boxes[f])) ++found;
    });
    for (std::size_t f = k + 1; f < boxes.size(); ++f) {
      const bool apart = groups[k] == CellGrid::lone || groups[k] != groups[f];
      if (apart && boxes[k].overlaps(boxes[f])) {
        ++expected;
        EXPECT_EQ(seen[f], 1) << "pair " << k << ", " << f << " missed";
      }
    }
  }
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected, 2000u);  // the slab is crowded enough for the test to mean something
}

// ---- aggregate::absorb against aggregate::assemble ----

// Members of a lumpy body: a 4 x 3 x 3 lattice of touching 1 m spheres with fixed jitter, moving
// rigidly (COM velocity plus a spin), each sphere spinning with the body.
std::vector<aggregate::MemberState> lumpy_members(const Vec3& centre, const Vec3& velocity,
                                                  const Vec3& spin, std::uint64_t first_id,
                                                  double omega) {
  std::vector<aggregate::MemberState> out;
  std::uint64_t id = first_id;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        const double x = static_cast<double>(id);
        const Vec3 jitter(0.01 * std::sin(1.0 + x), 0.01 * std::cos(2.0 * x),
                          0.005 * static_cast<double>(id % 3));
        const Vec3 d = Vec3(2.0 * i - 3.0, 2.0 * j - 2.0, 2.0 * k - 2.0) + jitter;
        const double radius = 0.8 + 0.05 * static_cast<double>(id % 5);
        const double mass = 900.0 * 4.0 / 3.0 * 3.141592653589793 * radius * radius * radius;
        // Rigid motion as seen in the patch: the patch spin is the inertial spin minus Omega z.
        const Vec3 patch_spin = spin - Vec3(0, 0, omega);
        out.push_back({id++, mass, radius, centre + d, velocity + patch_spin.cross(d), spin});
      }
  return out;
}

// The inertial angular momentum of members about `centre` in the assemble convention:
// orbital m d x (v - V + Omega z x d) plus (2/5) m R^2 spin, counted member by member.
Vec3 member_angular_momentum(const std::vector<aggregate::MemberState>& members, const Vec3& centre,
                             const Vec3& velocity, double omega) {
  Vec3 total = Vec3::Zero();
  for (const aggregate::MemberState& m : members) {
    const Vec3 d = m.position - centre;
    total += m.mass * d.cross(m.velocity - velocity + Vec3(0, 0, omega).cross(d)) +
             0.4 * m.mass * m.radius * m.radius * m.spin;
  }
  return total;
}

void expect_same_body(const aggregate::RigidBody& merged, const aggregate::RigidBody& scratch,
                      const std::vector<aggregate::MemberState>& members, double omega) {
  // Round-off: sums of ~40 terms of size |x| ~ 10 m and eigen-decompositions to ~10 eps of the
  // tensor's norm; 1e-12 relative leaves two orders of magnitude of room.
  const double tolerance = 1e-12;
  EXPECT_NEAR(merged.mass, scratch.mass, tolerance * scratch.mass);
  const double size = 10.0;
  EXPECT_LT((merged.centre - scratch.centre).norm(), tolerance * size);
  EXPECT_LT((merged.velocity - scratch.velocity).norm(),
            tolerance * (scratch.velocity.norm() + 1.0));
  const Mat3 inertia = merged.inertia(), reference = scratch.inertia();
  EXPECT_LT((inertia - reference).norm(), tolerance * reference.norm());
  // Total linear and angular momentum: the members' own, counted independently of both.
  Vec3 momentum = Vec3::Zero(), weighted = Vec3::Zero();
  double mass = 0;
  for (const aggregate::MemberState& m : members) {
    momentum += m.mass * m.velocity;
    weighted += m.mass * m.position;
    mass += m.mass;
  }
  EXPECT_LT((merged.mass * merged.velocity - momentum).norm(), tolerance * momentum.norm());
  const Vec3 angular = member_angular_momentum(members, weighted / mass, momentum / mass, omega);
  EXPECT_LT((merged.angular_momentum() - angular).norm(), tolerance * angular.norm());
  EXPECT_LT((scratch.angular_momentum() - angular).norm(), tolerance * angular.norm());
  // Every member where it was: the offsets in the new axes place the members back.
  ASSERT_EQ(merged.members.size(), members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    EXPECT_EQ(merged.members[k].id, members[k].id);
    EXPECT_LT((merged.centre + merged.arm(k) - members[k].position).norm(), tolerance * size);
  }
  // In place the enclosing radius is a bound (no pass over the members); settled, it is exact,
  // and the settled offsets (written from the stored frame) place the members where they were.
  EXPECT_GE(merged.enclosing_radius(), scratch.enclosing_radius() - tolerance * size);
  aggregate::RigidBody settled = merged;
  settled.settle_offsets();
  EXPECT_NEAR(settled.enclosing_radius(), scratch.enclosing_radius(), tolerance * size);
  EXPECT_TRUE(settled.stored_axes == Mat3::Identity() && settled.stored_shift == Vec3::Zero());
  for (std::size_t k = 0; k < members.size(); ++k)
    EXPECT_LT((settled.arm(k) - merged.arm(k)).norm(), tolerance * size);
}

TEST(Absorb, AParticleJoiningABodyGivesTheAssembledBody) {
  const double omega = 1.9e-4;  // the A ring's Omega (rad/s): the patch frame's term counts
  std::vector<aggregate::MemberState> members =
      lumpy_members(Vec3(30, -12, 1), Vec3(0.02, -0.01, 0.003), Vec3(1e-3, -2e-3, 3e-3), 0, omega);
  aggregate::RigidBody body = aggregate::assemble(members, omega, 7);
  // A particle arriving at the end of the body with its own velocity and spin (a merger: the
  // motion that is not rigid is lost, momentum is not).
  const aggregate::MemberState particle{99,
                                        3000.0,
                                        0.9,
                                        Vec3(30 + 4.85, -12 + 0.3, 1 - 0.2),
                                        Vec3(-0.05, 0.04, -0.01),
                                        Vec3(0.2, -0.1, 0.05)};
  aggregate::absorb(body, particle, omega);
  members.push_back(particle);
  expect_same_body(body, aggregate::assemble(members, omega, 7), members, omega);
}

TEST(Absorb, TwoBodiesJoiningGiveTheAssembledBody) {
  const double omega = 1.9e-4;
  std::vector<aggregate::MemberState> first =
      lumpy_members(Vec3(0, 0, 0), Vec3(0.01, 0.0, 0.0), Vec3(0, 0, 2e-3), 0, omega);
  const std::vector<aggregate::MemberState> second =
      lumpy_members(Vec3(8.1, 1.0, -0.5), Vec3(-0.03, 0.02, 0.01), Vec3(4e-3, 1e-3, 0), 100, omega);
  aggregate::RigidBody body = aggregate::assemble(first, omega, 1);
  aggregate::absorb(body, aggregate::assemble(second, omega, 2), omega);
  first.insert(first.end(), second.begin(), second.end());
  expect_same_body(body, aggregate::assemble(first, omega, 1), first, omega);
}

TEST(Detach, MembersTakenOutInPlaceLeaveTheAssembledRest) {
  // Merges, then liberations in place (O(1) each: the stored frame, not the offsets, changes):
  // the rest must be assemble() of the remaining members in their rigid states, the freed ones
  // leave with those states, and momenta are the members' (rigid motion has no merger loss).
  const double omega = 1.9e-4;
  std::vector<aggregate::MemberState> first =
      lumpy_members(Vec3(0, 0, 0), Vec3(0.01, 0.0, 0.0), Vec3(0, 0, 2e-3), 0, omega);
  const std::vector<aggregate::MemberState> second =
      lumpy_members(Vec3(8.1, 1.0, -0.5), Vec3(-0.03, 0.02, 0.01), Vec3(4e-3, 1e-3, 0), 100, omega);
  aggregate::RigidBody body = aggregate::assemble(first, omega, 1);
  aggregate::absorb(body, aggregate::assemble(second, omega, 2), omega);
  std::vector<aggregate::MemberState> rigid;
  for (std::size_t k = 0; k < body.members.size(); ++k)
    rigid.push_back(body.member_state(k, omega));
  const double size = 10.0, tolerance = 1e-12;
  for (std::size_t k :
       {std::size_t{0}, std::size_t{17}, std::size_t{5}, std::size_t{40}, std::size_t{1}}) {
    ASSERT_TRUE(aggregate::detachable(body, k));
    const aggregate::MemberState freed = aggregate::detach(body, k, omega);
    EXPECT_EQ(freed.id, rigid[k].id);
    EXPECT_LT((freed.position - rigid[k].position).norm(), tolerance * size);
    EXPECT_LT((freed.velocity - rigid[k].velocity).norm(), tolerance);
    rigid[k] = rigid.back();  // the last member takes the leaving one's index
    rigid.pop_back();
  }
  EXPECT_FALSE(body.stored_axes.isApprox(Mat3::Identity()));  // the frame did the work
  expect_same_body(body, aggregate::assemble(rigid, omega, 1), rigid, omega);
}

TEST(Detach, RefusedWhenTooFewMembersOrMostOfTheMassWouldLeave) {
  const double omega = 1.9e-4;
  const aggregate::MemberState a{1, 1.0, 1.0, Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero()};
  const aggregate::MemberState b{2, 1.0, 1.0, Vec3(2, 0, 0), Vec3::Zero(), Vec3::Zero()};
  const aggregate::MemberState c{3, 5.0, 1.0, Vec3(4, 0, 0), Vec3::Zero(), Vec3::Zero()};
  EXPECT_FALSE(aggregate::detachable(aggregate::assemble({a, b}, omega, 1), 0));
  const aggregate::RigidBody three = aggregate::assemble({a, b, c}, omega, 1);
  EXPECT_TRUE(aggregate::detachable(three, 0));
  EXPECT_FALSE(aggregate::detachable(three, 2));  // 5 of 7 kg would leave
}

}  // namespace
}  // namespace ringpatch::collide
