// tests/physics/test_extremes.cpp — stability at the edges of the parameters: each case
// runs correctly or stops with a clear error, never NaN, a hang, a crash or silent nonsense. The
// behaviour each asserts is in its name; every case takes well under a few seconds.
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
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"
#include "tools/sphere_record.hpp"

namespace ringpatch {
namespace {

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

using testing::sphere;

// Every module the parameters enable, as `ringpatch run` assembles them.
struct SceneRun {
  Scene scene;
  std::unique_ptr<Simulation> sim;
  std::shared_ptr<aggregate::Aggregates> aggregates;
  collide::Collisions* collisions = nullptr;
};
SceneRun start(const config::Params& params, const ParticleStore& all) {
  SceneRun run;
  run.scene = Scene::from(params);
  run.sim = std::make_unique<Simulation>(
      run.scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  if (run.scene.enabled.gravity)
    run.sim->add_force(std::make_unique<gravity::SelfGravity>(
        run.scene, gravity::GravitySettings::from(params.settings()), world()));
  if (run.scene.enabled.collisions) {
    auto module = std::make_unique<collide::Collisions>(
        run.scene, world(), collide::CollisionSettings::from(params.settings()));
    run.collisions = module.get();
    run.sim->set_drift(std::move(module));
  }
  if (run.scene.enabled.aggregates) {
    run.aggregates = std::make_shared<aggregate::Aggregates>(
        run.scene, world(), aggregate::AggregateSettings::from(params.settings()));
    run.aggregates->adopt(run.sim->particles(), 0.0, nullptr);
    run.sim->set_aggregates(run.aggregates);
    if (run.collisions) run.collisions->attach(run.aggregates);
  }
  run.sim->rebalance();
  return run;
}

std::vector<ParticleRecord> everyone(const ParticleStore& local) {
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < local.size(); ++i) mine.push_back(local.record(i));
  return world().all_gather(mine);
}

bool all_finite(const std::vector<ParticleRecord>& p) {
  for (const ParticleRecord& r : p)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(r.position[k]) || !std::isfinite(r.velocity[k])) return false;
  return true;
}

// `extra` continues the [aggregates] table unless it opens another.
config::Params every_module(const std::string& extra = "") {
  return config::Params::parse(
      "[patch]\nlx = 40.0\nly = 80.0\n[gravity]\nenabled = true\n[collisions]\nenabled = true\n"
      "[aggregates]\nenabled = true\n" +
          extra,
      "extremes.toml");
}

TEST(Extremes, EmptyOneAndTwoParticlePatchesRunWithEveryModule) {
  const double omega = Scene::from(every_module()).omega;
  for (std::size_t n = 0; n <= 2; ++n) {
    ParticleStore all;
    for (std::size_t k = 0; k < n; ++k)
      all.append(sphere(k, {3.0 * static_cast<double>(k) - 1.5, 0, 0}, {0, 0, 0}, omega));
    SceneRun run = start(every_module(), all);
    for (int s = 0; s < 50; ++s) run.sim->advance();
    const auto after = everyone(run.sim->particles());
    EXPECT_EQ(after.size(), n);
    EXPECT_TRUE(all_finite(after)) << n << " particles";
  }
}

TEST(Extremes, ParticlesExactlyOnTheBoundariesAndCornersEndInsideThePatchAndNoneIsLost) {
  const auto params = every_module("[run]\ndt = 5.0\n");
  const Scene scene = Scene::from(params);
  const double hx = 0.5 * scene.lx, hy = 0.5 * scene.ly;
  ParticleStore all;
  // Edges and a corner (the four corners are one point of the lattice: one particle there); on
  // two ranks some ranks hold none of them.
  const Vec3 places[] = {{hx, 0, 0},  {-hx, 10, 0},    {0, hy, 0},     {5, -hy, 0},
                         {hx, hy, 0}, {-hx, -30, 1.0}, {12, -hy, -1.0}};
  for (const Vec3& r : places)
    all.append(sphere(all.size(), r, {0, -1.5 * scene.omega * r[0], 0}, scene.omega));
  SceneRun run = start(params, all);
  for (int s = 0; s < 100; ++s) run.sim->advance();
  const auto after = everyone(run.sim->particles());
  ASSERT_EQ(after.size(), all.size());
  for (const ParticleRecord& r : after) {
    EXPECT_GE(r.position[0], -hx);
    EXPECT_LT(r.position[0], hx);
    EXPECT_GE(r.position[1], -hy);
    EXPECT_LT(r.position[1], hy);
  }
  EXPECT_TRUE(all_finite(after));
}

TEST(Extremes, TinyTimeStepKeepsTheCanonicalMomentumAndTheFreeDrift) {
  const auto params = config::Params::parse("[patch]\nlx = 40.0\nly = 80.0\n", "tiny.toml");
  Scene scene = Scene::from(params);
  scene.dt = 1e-3;
  ParticleStore all;
  all.append(sphere(0, {3, 1, 0.5}, {1e-3, -1.5 * scene.omega * 3 + 2e-4, 0}, scene.omega));
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, 1, 0.0, 0);
  sim.rebalance();
  for (int s = 0; s < 2000; ++s) sim.advance();  // 2 s
  const auto after = everyone(sim.particles());
  ASSERT_EQ(after.size(), 1u);
  // P_y = v_y + 2 Omega x is an invariant of the kick-drift-kick map (Quinn et al. 2010).
  EXPECT_NEAR(after[0].momentum_y, all.momentum_y[0], 1e-15);
  // Over 2 s Hill's x'' = 2 Omega u_y (u_y = 2e-4 m/s past the shear; the tide and the shear's
  // Coriolis cancel): x = x0 + v_x t + Omega u_y t^2, to the next order's Omega^2 v_x t^3 ~ 2e-11.
  EXPECT_NEAR(after[0].position[0], 3 + 1e-3 * 2 + scene.omega * 2e-4 * 4, 1e-10);
}

TEST(Extremes, StepsCrossingManyDiametersStillFindEveryContact) {
  // Two spheres 100 m apart closing at 20 m/s with dt = 20 s: they would pass through each other
  // four times over within one drift; the swept-box search finds the contact.
  const auto params = config::Params::parse(
      "[scene]\nframe = \"inertial\"\n[run]\ndt = 20.0\n[collisions]\nenabled = true\n"
      "restitution = \"constant\"\neps_n = 1.0\n",
      "fast.toml");
  ParticleStore all;
  all.append(sphere(0, {-50, 0, 0}, {10, 0, 0}, 0));
  all.append(sphere(1, {50, 0.5, 0}, {-10, 0, 0}, 0));
  SceneRun run = start(params, all);
  std::uint64_t collisions = 0;
  for (int s = 0; s < 3; ++s) collisions += run.sim->advance().collisions;
  const auto after = everyone(run.sim->particles());
  EXPECT_EQ(collisions, 1u);
  for (const ParticleRecord& r : after)  // they bounced: each moves back the way it came
    EXPECT_LT(r.velocity[0] * (r.id == 0 ? 1 : -1), 0) << r.id;
}

TEST(Extremes, RestitutionZeroStopsTheNormalMotionAndOneReversesItExactly) {
  for (const double eps : {0.0, 1.0}) {
    const auto params = config::Params::parse(
        "[scene]\nframe = \"inertial\"\n[run]\ndt = 1.0\n[collisions]\nenabled = true\n"
        "restitution = \"constant\"\neps_n = " +
            std::to_string(eps) + "\n",
        "eps.toml");
    ParticleStore all;
    all.append(sphere(0, {-3, 0, 0}, {1e-2, 0, 0}, 0));
    all.append(sphere(1, {3, 0, 0}, {-1e-2, 0, 0}, 0));
    SceneRun run = start(params, all);
    for (int s = 0; s < 400; ++s) run.sim->advance();
    const auto after = everyone(run.sim->particles());
    double closing = 0;
    for (const ParticleRecord& r : after) closing += (r.id == 0 ? 1 : -1) * r.velocity[0];
    EXPECT_NEAR(closing, eps == 0 ? 0.0 : -2e-2, 1e-15) << "eps " << eps;
  }
}

TEST(Extremes, StrengthZeroFreesEveryMemberAndInfinityKeepsTheBodyWhole) {
  for (const char* strength : {"0.0", "inf"}) {
    const auto params = config::Params::parse(
        std::string("[patch]\nlx = 60.0\nly = 120.0\n[aggregates]\nenabled = true\n"
                    "strength_tensile = ") +
            strength + "\nstrength_shear = " + strength + "\n",
        "strength.toml");
    const double omega = Scene::from(params).omega;
    ParticleStore all;
    for (int k = 0; k < 5; ++k)  // a radial rod: the tide pulls its ends apart
      all.append(sphere(k, {2.0 * k - 4, 0, 0}, {0, -1.5 * omega * (2.0 * k - 4), 0}, omega, 0));
    SceneRun run = start(params, all);
    for (int s = 0; s < 20; ++s) run.sim->advance();
    const std::size_t bodies = run.aggregates->bodies().size();
    const std::size_t bonded = [&] {
      std::size_t n = 0;
      for (const auto& r : everyone(run.sim->particles())) n += r.aggregate_id >= 0 ? 1 : 0;
      return n;
    }();
    if (std::string(strength) == "inf") {
      EXPECT_EQ(bodies, 1u);
      EXPECT_EQ(bonded, 5u);
    } else {
      EXPECT_EQ(bodies, 0u);
      EXPECT_EQ(bonded, 0u);
    }
  }
}

TEST(Extremes, MergeLimitEqualToFragmentationLimitMergesSlowerImpactsAndBouncesFasterOnes) {
  // merge_limit = frag_limit = 0.5 v_esc leaves no band between sticking and bouncing. Two 1 m
  // spheres side by side in azimuth (no shear between them) 2 cm apart meet at 0.1 and 2 v_esc
  // (v_esc = sqrt(2 G (m1 + m2) / (R1 + R2)) = 5.3e-4 m/s here, the speed the rules compare).
  const auto params = every_module("merge_limit = 0.5\nfrag_limit = 0.5\n");
  const double omega = Scene::from(params).omega;
  const double mass = 4.0 / 3.0 * constants::pi * 500;
  const double v_esc = std::sqrt(2 * constants::gravitational_constant * 2 * mass / 2.0);
  for (const double speed : {0.1 * v_esc, 2 * v_esc}) {
    ParticleStore all;
    all.append(sphere(0, {0, -1.01, 0}, {0, 0.5 * speed, 0}, omega));
    all.append(sphere(1, {0, 1.01, 0}, {0, -0.5 * speed, 0}, omega));
    SceneRun run = start(params, all);
    std::uint64_t collisions = 0;
    for (int s = 0; s < 100 && collisions == 0; ++s) collisions += run.sim->advance().collisions;
    EXPECT_GE(collisions, 1u) << speed / v_esc << " v_esc";
    const bool slow = speed < 0.5 * v_esc;
    EXPECT_EQ(run.aggregates->bodies().size(), slow ? 1u : 0u) << speed / v_esc << " v_esc";
    EXPECT_TRUE(all_finite(everyone(run.sim->particles())));
  }
}

std::string config_message(const std::string& toml) {
  try {
    Scene::from(config::Params::parse(toml, "scene.toml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Extremes, APatchTooCloseToThePlanetForItsStepIsRefusedAndAFarOneRuns) {
  // a = 1000 km: the orbit lasts 32 s, dt = 5 s is more than 1/20 of it.
  EXPECT_NE(config_message("[scene]\norbit_radius = 1.0e6\n[patch]\nlx = 100.0\nly = 200.0\n")
                .find("more than 1/20 of an orbit"),
            std::string::npos);
  // a = 10^10 m (Omega ~ 2e-7 /s): Hill's terms are tiny, the run is an ordinary one.
  const auto far = config::Params::parse(
      "[scene]\norbit_radius = 1.0e10\n[patch]\nlx = 40.0\nly = 80.0\n[collisions]\n"
      "enabled = true\n",
      "far.toml");
  const Scene scene = Scene::from(far);
  ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(far));
  SceneRun run = start(far, all);
  for (int s = 0; s < 50; ++s) run.sim->advance();
  const auto after = everyone(run.sim->particles());
  EXPECT_EQ(after.size(), all.size());
  EXPECT_TRUE(all_finite(after));
}

TEST(Extremes, ARandomPatchBeyondClosePackingStopsWithAClearErrorAndAnEmptyOneRuns) {
  const auto packed = config::Params::parse(
      "[patch]\nlx = 20.0\nly = 20.0\n[initial]\nsurface_density = 20000.0\nthickness = 4.0\n",
      "packed.toml");
  try {
    generate_random_ring(Scene::from(packed), RandomRingSpec::from(packed));
    ADD_FAILURE() << "a patch beyond close packing was filled";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("increase initial.thickness"), std::string::npos);
  }
  // Sigma so low that one particle or none fits: it runs, nothing collides.
  const auto sparse = every_module("[initial]\nsurface_density = 0.5\n");
  ParticleStore all = generate_random_ring(Scene::from(sparse), RandomRingSpec::from(sparse));
  EXPECT_LE(all.size(), 1u);
  SceneRun run = start(sparse, all);
  std::uint64_t collisions = 0;
  for (int s = 0; s < 50; ++s) collisions += run.sim->advance().collisions;
  EXPECT_EQ(collisions, 0u);
}

TEST(Extremes, ASimpleCubicLatticeAtHalfVolumeFillingRunsWithoutLossOrDeepOverlaps) {
  // Close packing from a file rather than the random generator: three layers of spheres 2.02 m
  // apart (volume filling pi/6 (2/2.02)^3 = 0.51, the simple cubic lattice's 0.52 nearly), in the
  // shear flow with random motions of 1 mm/s (a gap of 2 cm is crossed in ~4 steps), with every
  // module.
  const auto params = every_module();
  const Scene scene = Scene::from(params);
  Random random(8);
  ParticleStore all;
  for (int i = 0; i < 19; ++i)
    for (int j = 0; j < 39; ++j)
      for (int k = 0; k < 3; ++k) {
        const Vec3 r(-19.0 + 2.02 * i, -39.0 + 2.02 * j, 2.02 * (k - 1));
        Vec3 v(0, -1.5 * scene.omega * r[0], 0);
        for (int c = 0; c < 3; ++c) v[c] += 2e-3 * (random.uniform() - 0.5);
        all.append(sphere(all.size(), r, v, scene.omega));
      }
  SceneRun run = start(params, all);
  std::uint64_t collisions = 0;
  double deepest = 0;
  for (int s = 0; s < 20; ++s) {
    const StepStats st = run.sim->advance();
    collisions += st.collisions;
    deepest = std::max(deepest, st.deepest_overlap);
  }
  const auto after = everyone(run.sim->particles());
  EXPECT_EQ(after.size(), all.size());
  EXPECT_TRUE(all_finite(after));
  EXPECT_GT(collisions, 0u);
  EXPECT_LT(deepest, 0.01);  // in radii
  if (world().is_root())
    std::printf(
        "%zu spheres at filling 0.51: %llu collisions in 20 steps, deepest overlap %.2g R\n",
        all.size(), static_cast<unsigned long long>(collisions), deepest);
}

TEST(Extremes, EveryParticleInOneAggregateMovesAsOneBody) {
  const auto params = every_module("strength_tensile = inf\nstrength_shear = inf\n");
  const double omega = Scene::from(params).omega;
  ParticleStore all;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      all.append(sphere(all.size(), {2.0 * i - 3, 2.0 * j - 3, 0},
                        {0, -1.5 * omega * (2.0 * i - 3), 0}, omega, 0));
  SceneRun run = start(params, all);
  for (int s = 0; s < 100; ++s) run.sim->advance();
  ASSERT_EQ(run.aggregates->bodies().size(), 1u);
  EXPECT_EQ(run.aggregates->bodies()[0].members.size(), 16u);
  EXPECT_TRUE(all_finite(everyone(run.sim->particles())));
}

TEST(Extremes, AnAggregateLongerThanHalfThePatchStaysOneRigidBodyAcrossTheBoundaries) {
  // A radial rod of 13 bonded spheres (26 m) in a 40 m wide patch, across the radial boundary,
  // with gravity and collisions: its members are placed from the body (never by the nearest
  // image), so it stays one body of unchanged shape and meets none of its own images.
  const auto params = every_module("strength_tensile = inf\nstrength_shear = inf\n");
  const Scene scene = Scene::from(params);
  const double omega = scene.omega;
  ParticleStore all;
  for (int k = 0; k < 13; ++k) {
    const double x = 8.0 + 2.0 * k;  // 8 ... 32 m: the outer half lies beyond lx / 2 = 20 m
    all.append(sphere(k, {x, 0, 0}, {0, -1.5 * omega * x, 0}, omega, 0));
  }
  ShearedBoundary(scene).wrap(all, 0.0);
  SceneRun run = start(params, all);
  std::uint64_t overlaps = 0;
  for (int s = 0; s < 200; ++s) overlaps += run.sim->advance().overlaps;
  ASSERT_EQ(run.aggregates->bodies().size(), 1u);
  EXPECT_EQ(run.aggregates->bodies()[0].members.size(), 13u);
  const auto after = everyone(run.sim->particles());
  ASSERT_EQ(after.size(), 13u);
  EXPECT_TRUE(all_finite(after));
  EXPECT_EQ(overlaps, 0u);
  // Neighbours along the rod are still 2 m apart (nearest image through the sheared boundary).
  std::vector<Vec3> at(13);
  for (const ParticleRecord& r : after)
    at[r.id] = Vec3(r.position[0], r.position[1], r.position[2]);
  const ShearedBoundary boundary(scene);
  const double time = run.sim->time();
  double worst = 0;
  for (int k = 0; k + 1 < 13; ++k) {
    double nearest = 1e300;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        nearest = std::min(nearest, (at[k + 1] + boundary.image_offset(i, j, time) - at[k]).norm());
    worst = std::max(worst, std::abs(nearest - 2.0));
  }
  if (world().is_root())
    std::printf("26 m rod in a 40 m patch after 200 steps: neighbours 2 m apart to %.2g m\n",
                worst);
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace ringpatch
