// tests/unit/test_energy_ledger.cpp — the collision module's energy ledger
// (collide/energy_ledger.hpp) against hand-computed answers: a rigid body's random energy against
// the sum over its members, a bounce's loss against (1 - eps^2) of the normal relative-motion
// energy, a merge's against the state from scratch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/aggregate/body_energy.hpp"
#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/collide/energy_ledger.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/random.hpp"
#include "tools/sphere_record.hpp"

namespace ringpatch::collide {
namespace {

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

// E_rand of a particle store from scratch, each particle's own velocity (members carry their
// body's rigid velocity), relative to u(x) = -1.5 Omega x e_y.
double random_energy_of(const ParticleStore& p, double omega) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 v = p.velocity_of(i), x = p.position_of(i);
    const Vec3 relative(v[0], v[1] + 1.5 * omega * x[0], v[2]);
    e += 0.5 * p.mass[i] * relative.squaredNorm();
  }
  return e;
}

TEST(EnergyLedger, RigidBodyEnergyIsTheSumOverItsMembers) {
  const double omega = 1.2e-4;
  std::vector<aggregate::MemberState> members;
  const Vec3 where[] = {{10, 3, 0}, {11.9, 3.2, 0.1}, {10.5, 4.8, -0.3}, {9.7, 2.1, 1.6}};
  const Vec3 noise[] = {{1e-3, -2e-3, 5e-4}, {-4e-4, 1e-3, 0}, {2e-3, 3e-4, -1e-3}, {0, 0, 7e-4}};
  for (std::uint64_t k = 0; k < 4; ++k) {
    const Vec3 flow(0, -1.5 * omega * where[k][0], 0);
    members.push_back({k, 1000.0 * (1 + static_cast<double>(k)), 1.0 + 0.1 * static_cast<double>(k),
                       where[k], flow + noise[k], Vec3(1e-4, -2e-4, omega + 3e-4)});
  }
  const aggregate::RigidBody body = aggregate::assemble(members, omega, 0);
  double from_members = 0, about_centre = 0;
  for (std::size_t k = 0; k < body.members.size(); ++k) {
    const aggregate::MemberState s = body.member_state(k, omega);
    from_members += random_energy(s.mass, s.position, s.velocity, 1.5 * omega);
    // Relative to the COM's motion and to the flow's difference across the arm.
    const Vec3 arm = s.position - body.centre, flow_difference(0, -1.5 * omega * arm[0], 0);
    about_centre += 0.5 * s.mass * (s.velocity - body.velocity - flow_difference).squaredNorm();
  }
  const double formula = random_energy(body, 1.5 * omega, omega, own_inertia(body));
  std::printf("rigid body: E_rand %.12e J from its members, %.12e J from the body\n", from_members,
              formula);
  EXPECT_NEAR(formula / from_members, 1.0, 1e-10);
  const double internal = internal_random_energy(body, 1.5 * omega, omega, own_inertia(body));
  EXPECT_NEAR(internal / about_centre, 1.0, 1e-10);
  EXPECT_GT(about_centre, 1e-3 * from_members);  // the test means something
}

struct Pair {
  Scene scene;
  std::unique_ptr<Collisions> collisions;
  std::shared_ptr<aggregate::Aggregates> aggregates;
  ParticleStore particles;
};

// Two unit spheres at the same radial place x0 (so the flow is the same for both and their
// straight paths keep E_rand), approaching along y at `speed`, the second offset by dz.
Pair pair_at(const std::string& extra, double speed, double dz, bool with_aggregates) {
  const std::string toml =
      "[scene]\nframe = \"patch\"\n[patch]\nlx = 400.0\nly = 400.0\n[run]\ndt = 200.0\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 0.5\neps_t = 1.0\n"
      "[gravity]\nenabled = false\n" +
      extra;
  const auto params = config::Params::parse(toml, "test_energy_ledger");
  Pair run;
  run.scene = Scene::from(params);
  const double omega = run.scene.omega, x0 = 30.0;
  const Vec3 flow(0, -1.5 * omega * x0, 0);
  ParticleRecord a = testing::sphere(0, {x0, -1.5, 0}, flow + Vec3(0, 0.5 * speed, 0), omega);
  ParticleRecord b = testing::sphere(1, {x0, 1.5, dz}, flow - Vec3(0, 0.5 * speed, 0), omega);
  for (ParticleRecord* r : {&a, &b}) r->spin[2] = omega;  // at rest in the patch
  run.particles.append(a);
  run.particles.append(b);
  run.collisions =
      std::make_unique<Collisions>(run.scene, world(), CollisionSettings::from(params.settings()));
  if (with_aggregates) {
    run.aggregates = std::make_shared<aggregate::Aggregates>(
        run.scene, world(), aggregate::AggregateSettings::from(params.settings()));
    run.aggregates->adopt(run.particles, 0.0, nullptr);
    run.collisions->attach(run.aggregates);
  }
  return run;
}

TEST(EnergyLedger, BounceLosesOneMinusEpsSquaredOfTheNormalRelativeEnergy) {
  // Oblique smooth impact: the normal at contact is (0, sqrt(4 - dz^2), dz) / 2, so the normal
  // relative speed is U sqrt(4 - dz^2) / 2 and the pair loses (1 - eps^2) mu u_n^2 / 2.
  const double speed = 1e-2, dz = 0.8, eps = 0.5;
  for (bool with_aggregates : {false, true}) {
    const std::string extra = with_aggregates
                                  ? "[aggregates]\nenabled = true\nlimit_units = \"m/s\"\n"
                                    "merge_limit = 0\nfrag_limit = 1e9\n"
                                  : "";
    Pair run = pair_at(extra, speed, dz, with_aggregates);
    const double mass = run.particles.mass[0], mu = 0.5 * mass;
    const double un = speed * std::sqrt(4 - dz * dz) / 2;
    const double expected = -(1 - eps * eps) * 0.5 * mu * un * un;
    const double before = random_energy_of(run.particles, run.scene.omega);
    StepStats stats;
    run.collisions->drift(run.particles, 0.0, run.scene.dt, stats);
    const double after = random_energy_of(run.particles, run.scene.omega);
    const EnergyLedger& l = run.collisions->totals().energy;
    const auto k = static_cast<std::size_t>(LedgerKind::free_bounce);
    std::printf("bounce (%s aggregates): ledger %.12e J, expected %.12e J, from scratch %.12e J\n",
                with_aggregates ? "with" : "without", l.total(k), expected, after - before);
    EXPECT_EQ(l.events[k], 1u);
    EXPECT_NEAR(l.total(k) / expected, 1.0, 1e-9);
    EXPECT_NEAR((after - before) / expected, 1.0, 1e-9);
    EXPECT_EQ(l.members[k], 0.0);
  }
}

TEST(EnergyLedger, MergeEntryIsTheChangeFromScratch) {
  // Head-on along y at the same x, spins Omega z: the stuck pair does not turn in the patch and
  // keeps its COM motion, so it loses the relative motion's mu U^2 / 2 and keeps E_rand after.
  const double speed = 1e-2;
  Pair run = pair_at(
      "[aggregates]\nenabled = true\nlimit_units = \"m/s\"\nmerge_limit = 1.0\nfrag_limit = 2.0\n"
      "strength_tensile = inf\nstrength_shear = inf\nrotation_tolerance = 1e-12\n",
      speed, 0.0, true);
  const double mu = 0.5 * run.particles.mass[0];
  const double before = random_energy_of(run.particles, run.scene.omega);
  StepStats stats;
  run.collisions->drift(run.particles, 0.0, run.scene.dt, stats);
  const double after = random_energy_of(run.particles, run.scene.omega);
  const EnergyLedger& l = run.collisions->totals().energy;
  const auto k = static_cast<std::size_t>(LedgerKind::merge);
  std::printf(
      "merge: ledger %.12e J (free %.6e, members %.6e), from scratch %.12e J, -mu U^2/2 "
      "%.12e J\n",
      l.total(k), l.free[k], l.members[k], after - before, -0.5 * mu * speed * speed);
  ASSERT_EQ(l.events[k], 1u);
  EXPECT_GE(run.particles.aggregate_id[0], 0);
  EXPECT_NEAR(l.total(k) / (after - before), 1.0, 1e-8);
  EXPECT_NEAR(l.total(k) / (-0.5 * mu * speed * speed), 1.0, 1e-8);
  EXPECT_NEAR(l.free[k], -before, 1e-12 * before);  // both spheres left the free bookkeeping
}

}  // namespace
}  // namespace ringpatch::collide
