// tests/physics/test_aggregates.cpp — cohesive rigid aggregates through the whole step
// (Simulation + Collisions + Aggregates; Perrine (2011) §2.2, §2.3) on 1, 2 and 3 ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "tools/sphere_record.hpp"

// The cases, against answers written down elsewhere:
//  1. two slow spheres stick: one aggregate, linear and angular momentum of the pair kept;
//  2. a sphere bouncing off a dumbbell's end with eps_n = 1 keeps energy, momentum and angular
//     momentum (the rigid-body impulse);
//  3. a fast impact liberates the struck member; on a line of five the middle one, and the rest
//     falls into two dumbbells (no holes) — momentum and angular momentum kept throughout;
//  4. Fig. 2.2: an aggregate straddling the sheared radial boundary moves exactly like the same
//     aggregate in the middle of the patch, shifted by the uniform shear flow;
//  5. a dumbbell in the tidal field librates about the radial direction at Omega sqrt(3(B-A)/C);
//  6. the searches a body's listing spares after an event are never needed (the exact capsule
//     test, member by member), through bounces, merges and liberations.
// Runs on 1, 2 and 3 ranks (ctest): the particles start on rank 0 and are spread by the ORB;
// every check reads all ranks' particles.
namespace ringpatch::aggregate {
namespace {

constexpr double pi = constants::pi;
constexpr double density = 500;

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

// The aggregate id first: most spheres here are members.
ParticleRecord sphere(std::uint64_t id, std::int64_t aggregate, const Vec3& r, const Vec3& v,
                      double omega = 0, double radius = 1.0) {
  return testing::sphere(id, r, v, omega, aggregate, radius, density);
}

struct BodyRun {
  Scene scene;
  std::unique_ptr<Simulation> sim;
  std::shared_ptr<Aggregates> aggregates;
};

// A run from `all` at step `step` (time step dt) in the domains `domains` when given: as a
// restart from a checkpoint on the same rank count would be.
BodyRun start(const std::string& toml, const ParticleStore& all,
              const AggregateTable* stored = nullptr, std::int64_t step = 0,
              const parallel::OrbDecomposition* domains = nullptr) {
  const auto params = config::Params::parse(toml, "test_aggregates");
  BodyRun run;
  run.scene = Scene::from(params);
  const double time = static_cast<double>(step) * run.scene.dt;
  run.sim = std::make_unique<Simulation>(
      run.scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, step);
  if (run.scene.has_boundaries()) ShearedBoundary(run.scene).wrap(run.sim->particles(), time);
  if (run.scene.enabled.gravity)
    run.sim->add_force(std::make_unique<gravity::SelfGravity>(
        run.scene, gravity::GravitySettings::from(params.settings()), world()));
  collide::Collisions* collisions = nullptr;
  if (run.scene.enabled.collisions) {
    auto module = std::make_unique<collide::Collisions>(
        run.scene, world(), collide::CollisionSettings::from(params.settings()));
    collisions = module.get();
    run.sim->set_drift(std::move(module));
  }
  run.aggregates =
      std::make_shared<Aggregates>(run.scene, world(), AggregateSettings::from(params.settings()));
  run.aggregates->adopt(run.sim->particles(), time, stored);
  run.sim->set_aggregates(run.aggregates);
  if (collisions) collisions->attach(run.aggregates);
  if (domains)
    run.sim->adopt_decomposition(*domains);
  else
    run.sim->rebalance();
  return run;
}

// All ranks' particles, in id order, on every rank.
ParticleStore everyone(const ParticleStore& local) {
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < local.size(); ++i) mine.push_back(local.record(i));
  ParticleStore all;
  for (const ParticleRecord& r : world().all_gather(mine)) all.append(r);
  all.sort_by_id();
  return all;
}

// Inertial-frame totals of the particles (members carry their rigid velocity and the body spin).
struct Totals {
  Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();
  double energy = 0;
};
Totals totals(const ParticleStore& local) {
  const ParticleStore p = everyone(local);
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p.position_of(i), v = p.velocity_of(i);
    const Vec3 w(p.spin[0][i], p.spin[1][i], p.spin[2][i]);
    const double own = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    t.momentum += p.mass[i] * v;
    t.angular += p.mass[i] * r.cross(v) + own * w;
    t.energy += 0.5 * p.mass[i] * v.squaredNorm() + 0.5 * own * w.squaredNorm();
  }
  return t;
}

const char* inertial_toml(double merge, double frag, const char* restitution_extra = "") {
  static char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "[scene]\nframe = \"inertial\"\n[run]\ndt = 1.0\n[collisions]\nenabled = true\n"
                "restitution = \"constant\"\neps_n = 1.0\n%s\n[aggregates]\nenabled = true\n"
                "limit_units = \"m/s\"\nmerge_limit = %.17g\nfrag_limit = %.17g\n"
                "strength_tensile = inf\nstrength_shear = inf\n",
                restitution_extra, merge, frag);
  return buffer;
}

void expect_conserved(const Totals& before, const Totals& after, bool energy) {
  EXPECT_LT((after.momentum - before.momentum).norm(), 1e-12 * before.momentum.norm() + 1e-15);
  EXPECT_LT((after.angular - before.angular).norm(), 1e-12 * before.angular.norm() + 1e-15);
  if (energy) {
    EXPECT_NEAR(after.energy / before.energy, 1.0, 1e-12);
  }
}

TEST(Aggregates, TwoSlowSpheresStickAndKeepTheirMomenta) {
  ParticleStore all;
  all.append(sphere(0, -1, {-2, 0, 0}, {1e-3, 0, 0}));
  all.append(sphere(1, -1, {2, 0.6, 0}, {-1e-3, 2e-4, 0}));
  BodyRun run = start(inertial_toml(0.01, 1.0), all);
  const Totals before = totals(run.sim->particles());
  for (int s = 0; s < 3000; ++s) run.sim->advance();
  ASSERT_EQ(run.aggregates->bodies().size(), 1u);
  const RigidBody& b = run.aggregates->bodies()[0];
  EXPECT_EQ(b.members.size(), 2u);
  EXPECT_EQ(run.aggregates->totals().merges, 1u);
  const Totals after = totals(run.sim->particles());
  std::printf(
      "stuck pair: spin %.6e rad/s, |dp| %.1e, |dL| %.1e (relative), members %.9f m "
      "apart\n",
      b.space_spin().norm(), (after.momentum - before.momentum).norm() / before.momentum.norm(),
      (after.angular - before.angular).norm() / before.angular.norm(),
      (everyone(run.sim->particles()).position_of(0) -
       everyone(run.sim->particles()).position_of(1))
          .norm());
  expect_conserved(before, after, false);
  // Stuck where they touched (to the refinement's tolerance) and rigid since.
  const ParticleStore p = everyone(run.sim->particles());
  EXPECT_NEAR((p.position_of(0) - p.position_of(1)).norm(), 2.0, 1e-7);
  EXPECT_EQ(p.aggregate_id[0], p.aggregate_id[1]);
  EXPECT_GE(p.aggregate_id[0], 0);
}

// A grazing impact: 1 mm/s past a sphere at impact parameter 1.9 m (contact at 2 m), so the
// normal speed at contact is 1e-3 sqrt(1 - 0.95^2) = 0.31 mm/s. With the merge limit at 0.5 mm/s
// the full relative speed (the default, Perrine (2011) §4.5) bounces, the normal speed sticks.
TEST(Aggregates, GrazingImpactsCompareTheFullRelativeSpeed) {
  for (const char* measure : {"total", "normal"}) {
    ParticleStore all;
    all.append(sphere(0, -1, {0, 0, 0}, {0, 0, 0}));
    all.append(sphere(1, -1, {-6, 1.9, 0}, {1e-3, 0, 0}));
    const std::string toml =
        std::string(inertial_toml(5e-4, 1.0)) + "impact_speed = \"" + measure + "\"\n";
    BodyRun run = start(toml, all);
    for (int s = 0; s < 8000; ++s) run.sim->advance();
    const bool total = std::string(measure) == "total";
    std::printf(
        "grazing 1 mm/s, normal 0.31 mm/s, merge limit 0.5 mm/s, impact_speed %s: %zu "
        "aggregates, %llu merges\n",
        measure, run.aggregates->bodies().size(),
        static_cast<unsigned long long>(run.aggregates->totals().merges));
    EXPECT_EQ(run.aggregates->bodies().size(), total ? 0u : 1u) << measure;
    EXPECT_EQ(run.aggregates->totals().merges, total ? 0u : 1u) << measure;
    // They did meet: the struck sphere moves off along the line of centres.
    EXPECT_GT(everyone(run.sim->particles()).velocity_of(0).norm(), 1e-4) << measure;
  }
}

// A sphere squeezed between two rods of 21 members (along y) that close on it, perfectly plastic
// contacts: each contact moves a rod by only m/M of the closing speed, so the sequence runs to
// ~M/m contacts per decade of speed (inelastic collapse; McNamara & Young 1994). Past twice the
// collapse guard the pair is left to overlap for the rest of the step: the step ends, momentum
// kept.
TEST(Aggregates, SphereSqueezedBetweenClosingBodiesEndsTheStep) {
  ParticleStore all;
  std::uint64_t id = 0;
  all.append(sphere(id++, -1, {0, 0, 0}, {0, 0, 0}));
  for (int k = -10; k <= 10; ++k) {
    all.append(sphere(id++, 7, {-2 - 1e-6, 2.0 * k, 0}, {1e-3, 0, 0}));
    all.append(sphere(id++, 8, {2 + 1e-6, 2.0 * k, 0}, {-1e-3, 0, 0}));
  }
  std::string toml = inertial_toml(0.0, 1e9);
  toml.replace(toml.find("eps_n = 1.0"), 11, "eps_n = 0.0");
  BodyRun run = start(toml, all);
  const Totals before = totals(run.sim->particles());
  const StepStats stats = run.sim->advance();
  const Totals after = totals(run.sim->particles());
  std::printf("squeezed sphere: %llu collisions, %llu jammed contacts left to overlap, |dp| %.1e\n",
              static_cast<unsigned long long>(stats.collisions),
              static_cast<unsigned long long>(run.aggregates->totals().jammed),
              (after.momentum - before.momentum).norm());
  // The rods stop each other through the sphere: their closing speed falls by orders of magnitude.
  {
    const ParticleStore q = everyone(run.sim->particles());
    EXPECT_LT(q.velocity[0][1] - q.velocity[0][2], 1e-2 * 2e-3);
  }
  EXPECT_GT(run.aggregates->totals().jammed, 0u);
  EXPECT_LT((after.momentum - before.momentum).norm(), 1e-12 * all.mass[0] * 1e-3 * 4);
}

TEST(Aggregates, SphereBouncingOffADumbbellsEndKeepsEnergyAndMomenta) {
  ParticleStore all;
  all.append(sphere(0, 7, {-1, 0, 0}, {0, 0, 0}));
  all.append(sphere(1, 7, {1, 0, 0}, {0, 0, 0}));
  all.append(sphere(2, -1, {1.3, 6, 0.2}, {0, -2e-3, 0}));  // off-centre on member 1
  BodyRun run = start(inertial_toml(0.0, 1e9), all);
  const Totals before = totals(run.sim->particles());
  for (int s = 0; s < 4000; ++s) run.sim->advance();
  const Totals after = totals(run.sim->particles());
  ASSERT_EQ(run.aggregates->bodies().size(), 1u);
  const RigidBody& b = run.aggregates->bodies()[0];
  std::printf(
      "sphere on dumbbell: dumbbell spin %.4e rad/s, COM speed %.4e m/s; energy %.2e, "
      "|dp| %.1e, |dL| %.1e (relative)\n",
      b.space_spin().norm(), b.velocity.norm(), after.energy / before.energy - 1,
      (after.momentum - before.momentum).norm() / before.momentum.norm(),
      (after.angular - before.angular).norm() / before.angular.norm());
  EXPECT_GT(b.space_spin().norm(), 1e-5);  // an off-centre hit spins the dumbbell up
  expect_conserved(before, after, true);
}

TEST(Aggregates, FastImpactsLiberateMembersAndTheRestSplitsWithoutHoles) {
  // A line of five, hit on the middle member from +y faster than frag_limit.
  ParticleStore all;
  for (int k = 0; k < 5; ++k) all.append(sphere(k, 3, {2.0 * (k - 2), 0, 0}, {0, 0, 0}));
  all.append(sphere(5, -1, {0, 8, 0}, {0, -0.05, 0}));
  BodyRun run = start(inertial_toml(1e-3, 0.01), all);
  const Totals before = totals(run.sim->particles());
  for (int s = 0; s < 200; ++s) run.sim->advance();
  const Totals after = totals(run.sim->particles());
  const ParticleStore p = everyone(run.sim->particles());
  std::vector<std::int64_t> ids(6);
  for (std::size_t i = 0; i < p.size(); ++i) ids[p.id[i]] = p.aggregate_id[i];
  std::printf(
      "line of five: aggregate ids after the hit %lld %lld %lld %lld %lld | impactor "
      "%lld; %zu bodies\n",
      static_cast<long long>(ids[0]), static_cast<long long>(ids[1]),
      static_cast<long long>(ids[2]), static_cast<long long>(ids[3]),
      static_cast<long long>(ids[4]), static_cast<long long>(ids[5]),
      run.aggregates->bodies().size());
  EXPECT_EQ(ids[2], -1);  // the struck member is free
  EXPECT_EQ(ids[5], -1);
  EXPECT_GE(ids[0], 0);
  EXPECT_EQ(ids[0], ids[1]);  // the two halves are dumbbells of their own
  EXPECT_GE(ids[3], 0);
  EXPECT_EQ(ids[3], ids[4]);
  EXPECT_NE(ids[0], ids[3]);
  EXPECT_EQ(run.aggregates->bodies().size(), 2u);
  expect_conserved(before, after, false);
  // The halves keep the body's rigid motion: at rest, as the line was.
  for (const RigidBody& b : run.aggregates->bodies()) EXPECT_LT(b.velocity.norm(), 1e-15);
}

// The patch frame without gravity or collisions: a rigid body under Hill's equations and the
// planet's tidal torque only.
const char* patch_toml() {
  return "[scene]\nframe = \"patch\"\n[patch]\nlx = 60.0\nly = 150.0\n[run]\ndt = 5.0\n"
         "[aggregates]\nenabled = true\nstrength_tensile = inf\nstrength_shear = inf\n"
         "rotation_tolerance = 1e-12\n";
}

TEST(Aggregates, BodyAcrossTheRadialBoundaryMovesLikeOneInTheMiddle) {
  const auto params = config::Params::parse(patch_toml(), "t");
  const Scene scene = Scene::from(params);
  const double omega = scene.omega, lx = scene.lx, X = 0.5 * lx - 0.4;
  // The same three-member body (with its own epicycle and spin), centred at x = 0 and at
  // x = X, where its members straddle x = +lx/2 and move with the local shear.
  const Vec3 offsets[] = {{-1.0, -0.5, 0}, {1.0, -0.5, 0}, {0.0, 1.2, 0.3}};
  auto body_at = [&](double x0) {
    ParticleStore all;
    for (int k = 0; k < 3; ++k) {
      const Vec3 r = Vec3(x0, 0, 0) + offsets[k];
      // Peculiar velocity (epicycle) + slow spin about z + the shear at the member's x.
      const Vec3 v(2e-3 - 3e-4 * offsets[k][1], -1.5 * omega * r[0] + 3e-4 * offsets[k][0], 1e-4);
      all.append(sphere(k, 0, r, v, omega));
    }
    return start(patch_toml(), all);
  };
  BodyRun middle = body_at(0.0), edge = body_at(X);
  {
    const RigidBody &a = middle.aggregates->bodies().at(0), &b = edge.aggregates->bodies().at(0);
    EXPECT_LT((a.moments - b.moments).norm(), 1e-12 * a.moments.norm());
    EXPECT_LT((a.space_spin() - b.space_spin()).norm(), 1e-15);
  }
  const ShearedBoundary boundary(scene);
  double worst_position = 0, worst_attitude = 0;
  int straddling = 0, split_between_ranks = 0;
  for (int s = 1; s <= 10000; ++s) {  // ~1 orbit
    middle.sim->advance();
    edge.sim->advance();
    const double t = middle.sim->time();
    const RigidBody &a = middle.aggregates->bodies().at(0), &b = edge.aggregates->bodies().at(0);
    // Hill's equations are invariant under the uniform shear flow (x + X, y - (3/2) Omega X t).
    Vec3 d = b.centre - a.centre - Vec3(X, -1.5 * omega * X * t, 0);
    const auto [i, j] = boundary.box_of(d, t);
    d -= boundary.image_offset(i, j, t);
    worst_position = std::max(worst_position, d.norm());
    for (std::size_t k = 0; k < 3; ++k)  // members' arms (sign conventions of Lambda aside)
      worst_attitude = std::max(worst_attitude, (b.arm(k) - a.arm(k)).norm());
    const ParticleStore p = everyone(edge.sim->particles());
    double lo = 1e300, hi = -1e300;
    for (std::size_t k = 0; k < p.size(); ++k) {
      lo = std::min(lo, p.position[0][k]);
      hi = std::max(hi, p.position[0][k]);
    }
    if (hi - lo > 0.5 * lx) ++straddling;  // members on both sides of the boundary
    // On several ranks: steps in which the central body's members are on more than one rank.
    const double holders = world().sum(middle.sim->particles().empty() ? 0.0 : 1.0);
    if (holders > 1) ++split_between_ranks;
  }
  std::printf(
      "Fig. 2.2: COM difference from the shear flow %.2e m, member arms differ by %.2e m over "
      "an orbit; the body straddled the radial boundary in %d of 10000 steps\n",
      worst_position, worst_attitude, straddling);
  EXPECT_GT(straddling, 100);
  std::printf("on %d rank(s): the central body had members on several ranks in %d steps\n",
              world().size(), split_between_ranks);
  if (world().size() > 1) {
    EXPECT_GT(split_between_ranks, 100);
  }
  EXPECT_LT(worst_position, 1e-8);
  EXPECT_LT(worst_attitude, 1e-9);
}

// Hill's equations keep each particle's Jacobi constant, E_J = |v|^2/2 - (3/2) Omega^2 x^2 +
// Omega^2 z^2/2 per mass (Perrine (2011) §1.3); the Coriolis force and a rigid body's internal
// forces do no work, an elastic impulse keeps the kinetic energy of the patch-frame velocities and
// a liberated member leaves with its rigid velocity and the body's spin. So without gravity the
// sum over the particles, with the members' own spin energy (1/5) m R^2 |w - Omega z|^2 (w the
// inertial spin, w - Omega z the spin seen in the patch), is kept through bounces (eps_n = 1) and
// liberations; merges only lower it. Kept to what accuracy: a contact inside the drift is
// resolved with the drift (half-kicked) velocities, which differ from the true ones at the contact
// time by the Coriolis and tidal accelerations times up to dt/2 — a first-order error, of order
// Omega dt of the energy the impulse exchanges (measured: 2e-7 ... 2e-6 of the peculiar energy at
// dt = 0.25 s, 7e-6 at 1 s, 1.4e-5 at 4 s over 20,000 s; free spheres alike). The bound is
// Omega dt.
double jacobi_constant(const ParticleStore& local, double omega) {
  const ParticleStore p = everyone(local);
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p.position_of(i), v = p.velocity_of(i);
    const Vec3 w = Vec3(p.spin[0][i], p.spin[1][i], p.spin[2][i]) - Vec3(0, 0, omega);
    e += p.mass[i] * (0.5 * v.squaredNorm() - 1.5 * omega * omega * r[0] * r[0] +
                      0.5 * omega * omega * r[2] * r[2]) +
         0.2 * p.mass[i] * p.radius[i] * p.radius[i] * w.squaredNorm();
  }
  return e;
}

// A cluster in the patch: an L of three, a dumbbell and eight free spheres thrown at them (with
// the local shear), no gravity, no boundary reached.
ParticleStore patch_cluster(double omega, bool bonded) {
  ParticleStore all;
  std::uint64_t id = 0;
  auto add = [&](std::int64_t aggregate, const Vec3& r, const Vec3& peculiar) {
    all.append(sphere(id++, bonded ? aggregate : -1, r, peculiar + Vec3(0, -1.5 * omega * r[0], 0),
                      omega));
  };
  add(0, {0, 0, 0}, {0, 0, 0});
  add(0, {2, 0, 0}, {0, 0, 0});
  add(0, {0, 2, 0}, {0, 0, 0});
  add(1, {7, 3, 0.2}, {-4e-4, 0, 0});
  add(1, {7, 5, 0.2}, {-4e-4, 0, 0});
  Random random(7);
  for (int k = 0; k < 8; ++k) {
    const double angle = 2 * pi * k / 8 + 0.3;
    const Vec3 r(9 * std::cos(angle), 9 * std::sin(angle), 0.5 * (random.uniform() - 0.5));
    add(-1, r, -r.normalized() * (1.5e-3 + 1e-3 * random.uniform()));
  }
  return all;
}

std::string cluster_toml(double merge, double frag) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "[scene]\nframe = \"patch\"\n[patch]\nlx = 400.0\nly = 400.0\n[run]\ndt = 1.0\n"
                "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 1.0\n"
                "[aggregates]\nenabled = true\nlimit_units = \"m/s\"\nmerge_limit = %.17g\n"
                "frag_limit = %.17g\nstrength_tensile = inf\nstrength_shear = inf\n"
                "rotation_tolerance = 1e-12\n",
                merge, frag);
  return buffer;
}

// Every rank's accelerations by particle id, on every rank.
std::vector<Vec3> accelerations_by_id(const Simulation& sim) {
  struct Entry {
    std::uint64_t id;
    double a[3];
  };
  std::vector<Entry> mine;
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    mine.push_back(
        {p.id[i],
         {sim.accelerations().a[0][i], sim.accelerations().a[1][i], sim.accelerations().a[2][i]}});
  std::vector<Vec3> out;
  for (const Entry& e : world().all_gather(mine)) {
    if (out.size() <= e.id) out.resize(e.id + 1, Vec3::Zero());
    out[e.id] = Vec3(e.a[0], e.a[1], e.a[2]);
  }
  return out;
}

TEST(Aggregates, RunFromTheStateOfAnyStepContinuesBitForBit) {
  // A restart with a body across the radial boundary, collisions and
  // self-gravity. A checkpoint stores the members where their bodies place them; a restart
  // evaluates its first forces there, so the uninterrupted run must have evaluated its forces
  // there too (the collision drift leaves a member across the boundary there only to round-off,
  // and in a ring of thousands of bodies that round-off becomes the whole state). From the state
  // of every step k (particles and the /Aggregates table): the first forces equal the ones the
  // uninterrupted run used, bit for bit, and the run on to step 60 equals it.
  const std::string toml =
      std::string(patch_toml()) + "[gravity]\nenabled = true\n[collisions]\nenabled = true\n";
  const Scene scene = Scene::from(config::Params::parse(toml, "t"));
  const double omega = scene.omega, X = 0.5 * scene.lx - 0.4;
  const Vec3 offsets[] = {{-1.0, -0.5, 0}, {1.0, -0.5, 0}, {0.0, 1.2, 0.3}};
  ParticleStore all;
  for (int k = 0; k < 3; ++k) {
    const Vec3 r = Vec3(X, 0, 0) + offsets[k];
    const Vec3 v(2e-3 - 3e-4 * offsets[k][1], -1.5 * omega * r[0] + 3e-4 * offsets[k][0], 1e-4);
    all.append(sphere(k, 0, r, v, omega));
  }
  constexpr int steps = 60;
  BodyRun straight = start(toml, all);
  std::vector<ParticleStore> states;
  std::vector<AggregateTable> tables;
  std::vector<parallel::OrbDecomposition> domains;
  std::vector<std::vector<Vec3>> forces;  // the accelerations the step from state k starts with
  for (int s = 0; s < steps; ++s) {
    states.push_back(everyone(straight.sim->particles()));
    tables.push_back(straight.aggregates->table());
    domains.push_back(straight.sim->decomposition());
    straight.sim->ensure_forces();
    forces.push_back(accelerations_by_id(*straight.sim));
    straight.sim->advance();
  }
  const ParticleStore end = everyone(straight.sim->particles());
  const RigidBody& body = straight.aggregates->bodies().at(0);
  int other_forces = 0, parted = 0;
  for (int k = 1; k < steps; ++k) {
    const auto at = static_cast<std::size_t>(k);
    BodyRun restarted = start(toml, states[at], &tables[at], k, &domains[at]);
    ASSERT_EQ(restarted.sim->time(), static_cast<double>(k) * scene.dt);
    restarted.sim->ensure_forces();
    other_forces += accelerations_by_id(*restarted.sim) != forces[at];
    while (restarted.sim->time() < straight.sim->time()) restarted.sim->advance();
    const ParticleStore b = everyone(restarted.sim->particles());
    const RigidBody& other = restarted.aggregates->bodies().at(0);
    bool same = b.size() == end.size() && body.centre == other.centre && body.spin == other.spin &&
                body.orientation == other.orientation;
    for (std::size_t i = 0; same && i < b.size(); ++i)
      for (int c = 0; c < 3; ++c)
        same = same && b.position[c][i] == end.position[c][i] &&
               b.velocity[c][i] == end.velocity[c][i];
    parted += !same;
  }
  std::printf(
      "a body across the radial boundary, restarted at each of steps 1-%d: %d start "
      "from other forces, %d part from the uninterrupted run by step %d\n",
      steps - 1, other_forces, parted, steps);
  EXPECT_EQ(other_forces, 0);
  EXPECT_EQ(parted, 0);
}

TEST(Aggregates, JacobiConstantIsKeptThroughBouncesAndLiberationsAndLoweredByMerges) {
  struct Case {
    const char* name;
    double merge, frag;  // m/s
    bool bonded;
  };
  for (const Case c : {Case{"free spheres", 0.0, 1.0, false}, Case{"bounces", 0.0, 1.0, true},
                       Case{"liberations", 0.0, 1e-4, true}, Case{"merges", 1.0, 2.0, true}}) {
    const double omega = Scene::from(config::Params::parse(cluster_toml(0, 1), "t")).omega;
    BodyRun run = start(cluster_toml(c.merge, c.frag), patch_cluster(omega, c.bonded));
    // The scale: the peculiar kinetic energy of the thrown spheres.
    double peculiar = 0;
    {
      const ParticleStore p = everyone(run.sim->particles());
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 u = p.velocity_of(i) + Vec3(0, 1.5 * omega * p.position[0][i], 0);
        peculiar += 0.5 * p.mass[i] * u.squaredNorm();
      }
    }
    const double start_value = jacobi_constant(run.sim->particles(), omega);
    double previous = start_value, worst_rise = 0;
    std::uint64_t collisions = 0;
    for (int s = 1; s <= 8000; ++s) {
      collisions += run.sim->advance().collisions;
      if (s % 10) continue;  // sampled every 10 steps: fewer collectives on oversubscribed ranks
      const double e = jacobi_constant(run.sim->particles(), omega);
      worst_rise = std::max(worst_rise, e - previous);
      previous = e;
    }
    const AggregateTotals t = run.aggregates->totals();
    const double change = (previous - start_value) / peculiar;
    std::printf(
        "%s: %llu collisions, %llu merges, %llu liberations; Jacobi constant changed by %.2e of "
        "the peculiar energy, largest rise in 10 steps %.2e\n",
        c.name, static_cast<unsigned long long>(collisions),
        static_cast<unsigned long long>(t.merges), static_cast<unsigned long long>(t.liberations),
        change, worst_rise / peculiar);
    const double bound = omega * 1.0;     // Omega dt
    EXPECT_GT(collisions, 5u) << c.name;  // StepStats counts over all ranks
    EXPECT_LT(worst_rise / peculiar, bound) << c.name;
    if (std::string(c.name) == "merges") {
      EXPECT_GT(t.merges, 3u);
      EXPECT_LT(change, -1e-2);  // perfectly inelastic sticking takes a visible share
    } else {
      EXPECT_LT(std::abs(change), bound) << c.name;
      if (std::string(c.name) == "liberations") {
        EXPECT_GT(t.liberations, 1u);
      }
      EXPECT_EQ(t.merges, 0u) << c.name;
    }
  }
}

// A spinning block of 6 x 6 x 2 members, whole or across the radial boundary, in a rain of 60
// free spheres aimed at it (ids shuffled, so either side of a pair may be the free one).
ParticleStore block_in_rain(double omega, double x) {
  ParticleStore all;
  Random random(11);
  std::vector<std::uint64_t> ids(132);
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = k;
  for (std::size_t k = ids.size(); k-- > 1;)
    std::swap(ids[k], ids[static_cast<std::size_t>(random.uniform() * static_cast<double>(k + 1))]);
  std::size_t next = 0;
  const Vec3 centre(x, 0, 0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 2; ++k) {
        const Vec3 r = centre + Vec3(2.0 * i - 5, 2.0 * j - 5, 2.0 * k - 1);
        all.append(sphere(ids[next++], 0, r, {0, -1.5 * omega * r[0], 0}, 4 * omega));
      }
  while (next < ids.size()) {
    const double angle = random.uniform(0, 2 * pi), lift = random.uniform(-0.3, 0.3);
    const Vec3 direction(std::cos(angle) * std::cos(lift), std::sin(angle) * std::cos(lift),
                         std::sin(lift));
    const Vec3 r = centre + direction * random.uniform(10.0, 13.0);
    const Vec3 v = -direction * random.uniform(3e-3, 8e-3) + Vec3(0, -1.5 * omega * r[0], 0);
    all.append(sphere(ids[next++], -1, r, v));
  }
  return all;
}

TEST(Aggregates, SearchesSparedByABodysListingAreNeverNeeded) {
  // The same for the predictions an event on a body keeps (prediction_bound.hpp): predicted
  // anyway under verify_listings, none may queue a contact.
  // After an event on a body the drift searches none of the members listed with the body when
  // one bound shows their new capsules inside the listed ones (DriftBodies::Listing:
  // the cost of an event not proportional to the members). The exact test, member by
  // member, must agree every time — through bounces, merges (the listing carried onto the merged
  // body, across the boundary too) and liberations (carried onto the part that keeps the id).
  struct Case {
    const char* name;
    double merge, frag;  // m/s
  };
  const double omega = Scene::from(config::Params::parse(cluster_toml(0, 1), "t")).omega;
  for (const double x : {0.0, 200.0 - 3.0})
    for (const Case c :
         {Case{"bounces", 0.0, 1.0}, Case{"merges", 1.0, 2.0}, Case{"liberations", 0.0, 2e-3}}) {
      // Steps of 20 s: several impacts on the block in one drift.
      std::string toml = cluster_toml(c.merge, c.frag);
      toml.replace(toml.find("dt = 1.0"), 8, "dt = 20.0");
      BodyRun run = start(toml, block_in_rain(omega, x));
      run.aggregates->verify_listings(true);
      std::uint64_t collisions = 0;
      for (int s = 0; s < 150; ++s) collisions += run.sim->advance().collisions;
      const AggregateTotals& t = run.aggregates->totals();
      const auto sum = [](std::uint64_t n) { return world().sum(n); };
      const std::uint64_t kept = sum(t.listings_kept), wrong = sum(t.listing_violations);
      const std::uint64_t standing = sum(t.predictions_kept), queued = sum(t.prediction_violations);
      std::printf(
          "%s, block at x = %g m: %llu collisions, %llu merges, %llu liberations; %llu "
          "events spared the body's searches, %llu members wrongly spared; %llu predictions "
          "spared, %llu of them wrongly\n",
          c.name, x, static_cast<unsigned long long>(collisions),
          static_cast<unsigned long long>(sum(t.merges)),
          static_cast<unsigned long long>(sum(t.liberations)),
          static_cast<unsigned long long>(kept), static_cast<unsigned long long>(wrong),
          static_cast<unsigned long long>(standing), static_cast<unsigned long long>(queued));
      EXPECT_EQ(wrong, 0u) << c.name << " at x = " << x;
      EXPECT_GT(kept, 10u) << c.name << " at x = " << x;  // the bound was put to the test
      EXPECT_EQ(queued, 0u) << c.name << " at x = " << x;
      EXPECT_GT(standing, 5u) << c.name << " at x = " << x;
      if (std::string(c.name) == "merges") {
        EXPECT_GT(sum(t.merges), 10u);
      }
      if (std::string(c.name) == "liberations") {
        EXPECT_GT(sum(t.liberations), 10u);
      }
    }
}

TEST(Aggregates, DumbbellLibratesInTheTidalFieldThroughTheStep) {
  const auto params = config::Params::parse(patch_toml(), "t");
  const Scene scene = Scene::from(params);
  const double omega = scene.omega, phi0 = 0.01;
  // A planar body (three in a line, one on the side) turned so that its long principal axis is
  // phi0 from radial; at rest in the patch, i.e. co-rotating (inertial spin Omega z).
  std::vector<MemberState> shape;
  const Vec3 body_frame[] = {{-2, 0, 0}, {0, 0, 0}, {2, 0, 0}, {0.5, 1.9, 0}};
  for (int k = 0; k < 4; ++k)
    shape.push_back(
        {static_cast<std::uint64_t>(k), 1.0, 1.0, body_frame[k], Vec3::Zero(), Vec3::Zero()});
  const RigidBody reference = assemble(shape, 0.0, 0);
  const double long_axis = std::atan2(reference.orientation(1, 0), reference.orientation(0, 0));
  const Eigen::AngleAxisd turn(phi0 - long_axis, Vec3::UnitZ());
  ParticleStore all;
  for (int k = 0; k < 4; ++k) {
    ParticleRecord member =
        sphere(k, 0, turn * (body_frame[k] - reference.centre), Vec3::Zero(), omega);
    member.spin[2] = omega;  // the spheres co-rotate too (spins are inertial)
    all.append(member);
  }
  BodyRun run = start(patch_toml(), all);
  const RigidBody& b0 = run.aggregates->bodies().at(0);
  const double A = b0.moments[0], B = b0.moments[1], C = b0.moments[2];
  const double expected = omega * std::sqrt(3 * (B - A) / C);
  auto angle = [&] {
    const Mat3& o = run.aggregates->bodies().at(0).orientation;
    return std::atan2(o(1, 0), o(0, 0));
  };
  // The equilibrium is the long axis (axis 1) radial; the start is the body's own attitude.
  const double start_angle = std::remainder(angle(), pi);
  double previous = std::remainder(angle(), pi), t = 0;
  std::vector<double> crossings;
  while (crossings.size() < 7 && t < 1e7) {
    run.sim->advance();
    t = run.sim->time();
    const double now = std::remainder(angle(), pi);
    if ((previous > 0) != (now > 0) && std::abs(now - previous) < 1)
      crossings.push_back(t - scene.dt * now / (now - previous));
    previous = now;
  }
  ASSERT_EQ(crossings.size(), 7u);
  const double measured = 3 * 2 * pi / (crossings[6] - crossings[0]);
  const double amplitude = std::abs(start_angle);
  const double finite = expected * (1 - amplitude * amplitude / 4);
  std::printf("libration through the step: %.6e vs %.6e rad/s (amplitude %.4f rad; %.2e)\n",
              measured, finite, amplitude, measured / finite - 1);
  EXPECT_NEAR(measured / finite, 1.0, 1e-5);
}

}  // namespace
}  // namespace ringpatch::aggregate

namespace ringpatch::aggregate {
namespace {

TEST(Aggregates, BodyTouchingItsOwnPeriodicImageStopsTheRun) {
  // A rod of five spheres, 10 m end to end (as a file's /Aggregates describes it), in a periodic
  // box 9.5 m wide: its ends meet through the boundary. The run must stop and say so rather than
  // let the body collide with itself.
  std::vector<MemberState> rod;
  ParticleStore all;
  for (int k = 0; k < 5; ++k) {
    const ParticleRecord r = sphere(k, 0, {2.0 * (k - 2), 0, 0}, {0, 0, 0});
    rod.push_back({r.id, r.mass, r.radius, Vec3(r.position[0], 0, 0), Vec3::Zero(), Vec3::Zero()});
    all.append(r);
  }
  all.append(sphere(5, -1, {0, 4, 0}, {0, 0, 0}));
  AggregateTable stored{{assemble(rod, 0.0, 0)}, 1};
  const std::string toml =
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 9.5\nly = 30.0\n[run]\ndt = 1.0\n"
      "[collisions]\nenabled = true\n[aggregates]\nenabled = true\n";
  try {
    BodyRun run = start(toml, all, &stored);
    run.sim->advance();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_EQ(e.code(), ExitCode::config);
    EXPECT_NE(what.find("aggregate 0 (5 members, 10.0"), std::string::npos);
    EXPECT_NE(what.find("touches its own periodic image"), std::string::npos);
  }
}

TEST(Aggregates, MembersOfAFileAreUnwrappedAlongTheirContacts) {
  // The same rod, 10 m long, in a box 12 m wide, its members wrapped into the box at x = 5:
  // the members are found along the chain of contacts, whatever the patch size (the dissertation
  // needed aggregates smaller than half a patch for this, §2.3.2).
  ParticleStore all;
  for (int k = 0; k < 5; ++k) {
    double x = 5.0 + 2.0 * (k - 2);
    if (x >= 6.0) x -= 12.0;
    all.append(sphere(k, 0, {x, 0, 0}, {0, 0, 0}));
  }
  const std::string toml =
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 12.0\nly = 30.0\n[run]\ndt = 1.0\n"
      "[aggregates]\nenabled = true\n";
  BodyRun run = start(toml, all);
  ASSERT_EQ(run.aggregates->bodies().size(), 1u);
  const RigidBody& b = run.aggregates->bodies()[0];
  std::printf("rod from a file: enclosing radius %.6f m, moments %.4g %.4g %.4g\n",
              b.enclosing_radius(), b.moments[0], b.moments[1], b.moments[2]);
  EXPECT_NEAR(b.enclosing_radius(), 5.0, 1e-12);
  EXPECT_NEAR(std::abs(b.centre[0]), 5.0, 1e-12);  // the COM where it was put, not near 0
}

}  // namespace
}  // namespace ringpatch::aggregate

namespace ringpatch::aggregate {
namespace {

// The first logged contact of a spinning dumbbell's member with a sphere at rest, for one choice of
// prediction and refinement (Perrine (2011) §2.3.5, §2.3.6 footnote 5).
double first_contact(const char* prediction, bool refine, double omega) {
  ParticleStore all;
  all.append(sphere(0, 0, {-1, 0, 0}, {0, omega, 0}));
  all.append(sphere(1, 0, {1, 0, 0}, {0, -omega, 0}));  // spin -omega z: member 1 turns clockwise
  all.append(sphere(2, -1, {0, -2.5, 0}, {0, 0, 0}));
  char toml[1024];
  std::snprintf(toml, sizeof toml,
                "[scene]\nframe = \"inertial\"\n[run]\ndt = 20.0\n[collisions]\nenabled = true\n"
                "restitution = \"constant\"\neps_n = 1.0\n[aggregates]\nenabled = true\n"
                "limit_units = \"m/s\"\nmerge_limit = 0\nfrag_limit = 1e9\nprediction = \"%s\"\n"
                "refine_contacts = %s\n[output]\ncollision_log = true\n",
                prediction, refine ? "true" : "false");
  const auto params = config::Params::parse(toml, "t");
  BodyRun run;
  run.scene = Scene::from(params);
  run.sim = std::make_unique<Simulation>(
      run.scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  auto module = std::make_unique<collide::Collisions>(
      run.scene, world(), collide::CollisionSettings::from(params.settings()));
  collide::Collisions* collisions = module.get();
  run.sim->set_drift(std::move(module));
  run.aggregates =
      std::make_shared<Aggregates>(run.scene, world(), AggregateSettings::from(params.settings()));
  run.aggregates->adopt(run.sim->particles(), 0.0, nullptr);
  run.sim->set_aggregates(run.aggregates);
  collisions->attach(run.aggregates);
  run.sim->rebalance();
  run.sim->advance();
  // Each collision is logged by the rank owning its first particle.
  const auto log = collisions->take_log();
  const double first = world().min(log.empty() ? 1e300 : log.front().time);
  return first < 1e300 ? first : -1.0;
}

TEST(Aggregates, ContactsOfASpinningBodyArePredictedAndRefinedToTheExactTime) {
  // Member 1 at arm 1 m turns clockwise into a sphere centred 2.5 m from the COM: contact at
  // |arm - P| = 2, sin(theta) = (2.5^2 - 3) / (2 * 2.5). The members' orbital angular momentum
  // 2 m omega (1 m)^2 spins a body of I = 2 m + 2 (2/5) m (the spheres' own inertia) at
  // omega / 1.4.
  const double omega = 0.05, spin = omega / 1.4, exact = std::asin(0.65) / spin;
  const double refined = first_contact("quadratic", true, omega);
  const double quadratic = first_contact("quadratic", false, omega);
  const double quartic = first_contact("quartic", false, omega);
  const double refined_quartic = first_contact("quartic", true, omega);
  std::printf(
      "spinning dumbbell (%.2f rad/s, %.2f rad to contact): exact %.9f s; refined %.9f "
      "(quartic start %.9f); predicted only: quadratic %.6f, quartic %.6f\n",
      spin, spin * exact, exact, refined, refined_quartic, quadratic, quartic);
  // Refinement finds the contact on the exact path to its tolerance (1e-8 of R1 + R2 in
  // distance; the contact point approaches at ~0.02 m/s).
  EXPECT_NEAR(refined, exact, 1e-6);
  EXPECT_NEAR(refined_quartic, exact, 1e-6);
  // The expansions alone are off by their truncation (the arm turns 0.7 rad before contact).
  EXPECT_GT(std::abs(quadratic - exact), 1e-3);
  EXPECT_LT(std::abs(quadratic - exact), 0.2 * exact);
  EXPECT_LT(std::abs(quartic - exact), 0.2 * exact);
}

}  // namespace
}  // namespace ringpatch::aggregate
