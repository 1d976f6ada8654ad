// tests/physics/test_collisions.cpp — the collision module against answers written down elsewhere:
// the reference O(N^2) event-driven drift (every pair, every neighbouring image, earliest contact
// first) on dense polydisperse patches and around a 100 m moonlet; a pair meeting across the
// sheared radial boundary against the hand-computed bounce; conservation of momentum and of
// angular momentum in the periodic box; and a long patch run in which nothing passes through
// anything. Runs on 1, 2 and 3 ranks: the particles are split in radial slabs, so pairs meet
// across ranks and across the periodic boundaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "ringpatch/collide/brute_force.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/collide/overlap_repulsion.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/leapfrog.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"
#include "tools/sphere_record.hpp"

namespace ringpatch::collide {
namespace {

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

// Free spheres without Hill terms (P_y = v_y).
ParticleRecord sphere(std::uint64_t id, double radius, double density, const Vec3& x,
                      const Vec3& v) {
  return testing::sphere(id, x, v, 0, -1, radius, density);
}

// Random non-overlapping spheres (radii from `radius`) in the patch with velocities of size
// `speed`: dense, so that most particles collide within one drift.
ParticleStore random_spheres(const Scene& scene, int count, double speed, std::uint64_t seed,
                             const std::function<double(Random&, int)>& radius) {
  Random rng(seed);
  ParticleStore p;
  const ShearedBoundary boundary(scene);
  int tries = 0;
  while (static_cast<int>(p.size()) < count && ++tries < 200000) {
    const double r = radius(rng, static_cast<int>(p.size()));
    const Vec3 x((rng.uniform() - 0.5) * scene.lx, (rng.uniform() - 0.5) * scene.ly,
                 (rng.uniform() - 0.5) * 4.0);
    bool clear = true;
    for (std::size_t i = 0; i < p.size() && clear; ++i)
      for (int a = -1; a <= 1 && clear; ++a)
        for (int b = -1; b <= 1 && clear; ++b)
          clear = (p.position_of(i) + boundary.image_offset(a, b, 0) - x).norm() >
                  p.radius[i] + r + 1e-6;
    if (!clear) continue;
    const Vec3 v(speed * (2 * rng.uniform() - 1), speed * (2 * rng.uniform() - 1),
                 0.2 * speed * (2 * rng.uniform() - 1));
    p.append(sphere(p.size(), r, 900.0, x, v));
  }
  return p;
}

// This rank's radial slab of `all`.
ParticleStore slab(const ParticleStore& all, const Scene& scene) {
  ParticleStore mine;
  const int n = world().size();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const int owner =
        std::clamp(static_cast<int>((all.position[0][i] / scene.lx + 0.5) * n), 0, n - 1);
    if (owner == world().rank()) mine.append(all.record(i));
  }
  return mine;
}

// Every rank's particles, on every rank, sorted by id.
ParticleStore gather(const ParticleStore& mine) {
  std::vector<ParticleRecord> records;
  for (std::size_t i = 0; i < mine.size(); ++i) records.push_back(mine.record(i));
  const std::vector<ParticleRecord> all = world().exchange(
      std::vector<std::vector<ParticleRecord>>(static_cast<std::size_t>(world().size()), records));
  ParticleStore out;
  for (const ParticleRecord& r : all) out.append(r);
  out.sort_by_id();
  return out;
}

std::vector<LoggedCollision> gather(const std::vector<LoggedCollision>& mine) {
  std::vector<LoggedCollision> all = world().exchange(
      std::vector<std::vector<LoggedCollision>>(static_cast<std::size_t>(world().size()), mine));
  std::sort(all.begin(), all.end(), [](const LoggedCollision& a, const LoggedCollision& b) {
    return std::tie(a.time, a.first_id, a.second_id) < std::tie(b.time, b.first_id, b.second_id);
  });
  return all;
}

// A patch lx x ly (m) in steps of dt (s), collisions on and logged, the [collisions] keys `extra`.
config::Params params_for(const std::string& extra, double lx = 40.0, double ly = 40.0,
                          double dt = 4.0) {
  return config::Params::parse(
      "[patch]\nlx = " + std::to_string(lx) + "\nly = " + std::to_string(ly) +
          "\n[run]\ndt = " + std::to_string(dt) +
          "\n[output]\ncollision_log = true\n[collisions]\nenabled = true\n" + extra,
      "test");
}

// One drift of the collision module from `start`, each rank holding its radial slab of `all`:
// every rank's events and particles, gathered.
struct Drifted {
  std::vector<LoggedCollision> events;
  ParticleStore particles;
  StepStats stats;
  std::size_t local = 0;  // particles this rank held
};
Drifted drift_on_slabs(const config::Params& params, const ParticleStore& all, double start) {
  const Scene scene = Scene::from(params);
  Collisions module(scene, world(), CollisionSettings::from(params.settings()));
  ParticleStore mine = slab(all, scene);
  Drifted out;
  out.local = mine.size();
  module.drift(mine, start, scene.dt, out.stats);
  out.events = gather(module.take_log());
  out.particles = gather(mine);
  return out;
}

// One drift of the collision module on this rank's slab against the reference on everything:
// the same events (ids, in time order, times to round-off) and the same final states.
void expect_drift_matches_reference(const config::Params& params, const ParticleStore& all,
                                    std::size_t minimum_events) {
  const Scene scene = Scene::from(params);
  const double start = 1234.5;  // a non-zero shear offset
  const auto [events, result, stats, local] = drift_on_slabs(params, all, start);
  EXPECT_EQ(world().sum(std::uint64_t{local}), all.size());
  if (!world().is_root()) return;  // the reference runs once, on rank 0
  ParticleStore reference = all;
  const std::vector<CollisionEvent> expected = brute_force_drift(
      reference, scene, start,
      Collisions::settings_from(scene, CollisionSettings::from(params.settings())));
  std::vector<CollisionEvent> sorted = expected;
  std::sort(sorted.begin(), sorted.end(), [](const CollisionEvent& a, const CollisionEvent& b) {
    return std::tie(a.time, a.first, a.second) < std::tie(b.time, b.first, b.second);
  });
  ASSERT_GE(expected.size(), minimum_events) << "the scene should be dense";
  EXPECT_EQ(stats.collisions, expected.size());
  for (std::size_t k = 0; k < std::min(events.size(), sorted.size()); ++k)
    if (events[k].first_id != sorted[k].first || events[k].second_id != sorted[k].second) {
      std::printf("first difference at %zu: %llu-%llu at %.17g vs %llu-%llu at %.17g\n", k,
                  (unsigned long long)events[k].first_id, (unsigned long long)events[k].second_id,
                  events[k].time - start, (unsigned long long)sorted[k].first,
                  (unsigned long long)sorted[k].second, sorted[k].time);
      break;
    }
  ASSERT_EQ(events.size(), sorted.size());
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    EXPECT_EQ(events[k].first_id, sorted[k].first) << "event " << k;
    EXPECT_EQ(events[k].second_id, sorted[k].second) << "event " << k;
    // Round-off, amplified by chains of collisions: far below any physical time.
    EXPECT_NEAR(events[k].time - start, sorted[k].time, 1e-9 * scene.dt) << "event " << k;
  }
  ASSERT_EQ(result.size(), reference.size());
  for (std::size_t i = 0; i < result.size(); ++i) {
    EXPECT_EQ(result.id[i], reference.id[i]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(result.position[k][i], reference.position[k][i], 1e-9) << "particle " << i;
      EXPECT_NEAR(result.velocity[k][i], reference.velocity[k][i], 1e-11) << "particle " << i;
      EXPECT_NEAR(result.spin[k][i], reference.spin[k][i], 1e-11) << "particle " << i;
    }
    EXPECT_NEAR(result.momentum_y[i], reference.momentum_y[i], 1e-11) << "particle " << i;
  }
}

TEST(EventDrift, DensePolydispersePatchMatchesTheReference) {
  const config::Params params =
      params_for("restitution = \"constant\"\neps_n = 0.5\neps_t = 0.3\n");
  const Scene scene = Scene::from(params);
  // Radii 0.3-1.5 m (size ratio 5), speeds up to 0.6 m/s: ~2.4 m per drift, a few radii.
  const ParticleStore all = random_spheres(
      scene, 160, 0.6, 7, [](Random& rng, int) { return 0.3 + 1.2 * rng.uniform(); });
  expect_drift_matches_reference(params, all, 40);
}

TEST(EventDrift, BorderiesLawOnAMonodispersePatchMatchesTheReference) {
  const config::Params params = params_for("restitution = \"borderies\"\neps_t = 1.0\n");
  const Scene scene = Scene::from(params);
  const ParticleStore all = random_spheres(scene, 200, 0.4, 11, [](Random&, int) { return 1.0; });
  expect_drift_matches_reference(params, all, 40);
}

TEST(EventDrift, MoonletAmongMetreSizeParticlesMatchesTheReference) {
  // A 100 m moonlet at the centre of a 300 m patch, 1 m particles around it falling onto it
  // (size ratio 100). Spaced so that few hit each other first: chains of collisions among small
  // spheres amplify round-off like any hard-sphere gas, and the comparison is meant to be exact.
  const config::Params params =
      params_for("restitution = \"constant\"\neps_n = 0.8\n", 300.0, 300.0, 5.0);
  const Scene scene = Scene::from(params);
  ParticleStore all;
  all.append(sphere(0, 100.0, 900.0, Vec3::Zero(), Vec3::Zero()));
  Random rng(5);
  while (all.size() < 200) {
    const double phi = 2 * 3.141592653589793 * rng.uniform(), z = 2 * rng.uniform() - 1;
    const double rho = std::sqrt(1 - z * z), distance = 101.2 + 4 * rng.uniform();
    const Vec3 n(rho * std::cos(phi), rho * std::sin(phi), z);
    const Vec3 x = distance * n;
    bool clear = std::abs(x[0]) < 0.5 * scene.lx - 1 && std::abs(x[1]) < 0.5 * scene.ly - 1;
    for (std::size_t i = 1; i < all.size() && clear; ++i)
      clear = (all.position_of(i) - x).norm() > 6.0;
    if (clear) all.append(sphere(all.size(), 1.0, 900.0, x, -1.0 * n));
  }
  expect_drift_matches_reference(params, all, 80);
}

TEST(EventDrift, PairMeetsAcrossTheShearedRadialBoundary) {
  // A at rest just inside x = +lx/2; B just inside x = -lx/2 at y = s(t), moving so that its
  // image in box (+1, 0) approaches A head-on at 0.1 m/s: B's own azimuthal velocity is the shear
  // speed (3/2) Omega lx that its image loses. Equal masses, eps_n = 0.5: afterwards A moves at
  // -(1 + eps)/2 * 0.1 and B's image at -0.1 + (1 + eps)/2 * 0.1; contact after 0.4 m / 0.1 m/s.
  const config::Params params =
      params_for("restitution = \"constant\"\neps_n = 0.5\n", 100.0, 300.0, 10.0);
  const Scene scene = Scene::from(params);
  const ShearedBoundary boundary(scene);
  const double start = 777.0, s = boundary.shear_offset(start), shear = boundary.shear_speed();
  ParticleStore all;
  all.append(sphere(0, 1.0, 900.0, Vec3(0.5 * scene.lx - 1.2, 0, 0), Vec3::Zero()));
  all.append(sphere(1, 1.0, 900.0, Vec3(-0.5 * scene.lx + 1.2, s, 0), Vec3(-0.1, shear, 0)));
  const auto [events, out, stats, local] = drift_on_slabs(params, all, start);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(stats.collisions, 1u);
  EXPECT_NEAR(events[0].time - start, 4.0, 1e-9);
  EXPECT_NEAR(events[0].normal_speed, 0.1, 1e-12);
  EXPECT_EQ(events[0].image_x, 1);  // A (the first id) met B's image in box +1
  const double eps = 0.5;
  // Columns are components: velocity[k][i] is component k of particle i.
  EXPECT_NEAR(out.velocity[0][0], -0.5 * (1 + eps) * 0.1, 1e-12);        // A: -0.075 m/s
  EXPECT_NEAR(out.velocity[0][1], -0.1 + 0.5 * (1 + eps) * 0.1, 1e-12);  // B: -0.025 m/s
  // Head-on in the image frame: no azimuthal or vertical impulse; B keeps the shear speed.
  EXPECT_NEAR(out.velocity[1][0], 0.0, 1e-12);
  EXPECT_NEAR(out.velocity[1][1], shear, 1e-12);
  EXPECT_NEAR(out.velocity[2][0], 0.0, 1e-12);
  EXPECT_NEAR(out.velocity[2][1], 0.0, 1e-12);
  // Perrine (2011) eq. (2.2) for both, at the contact positions.
  const double omega = scene.omega;
  ASSERT_TRUE(scene.has_hill_terms());
  EXPECT_NEAR(out.momentum_y[0],
              momentum_y_after_event(-0.075, 0.0, 0.5 * scene.lx - 1.2, 4.0, scene.dt, omega),
              1e-15);
  EXPECT_NEAR(
      out.momentum_y[1],
      momentum_y_after_event(-0.025, shear, -0.5 * scene.lx + 1.2 - 0.4, 4.0, scene.dt, omega),
      1e-15);
}

TEST(EventDrift, PeriodicBoxConservesMomentumAndAngularMomentumToRoundOff) {
  // Rough spheres (eps_t = -0.5) in the periodic box without Hill terms: linear momentum and the
  // total angular momentum (orbital about the origin with unwrapped images + spin) are invariant.
  const config::Params params = config::Params::parse(
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 30.0\nly = 30.0\n[run]\ndt = 4.0\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 0.4\neps_t = -0.5\n",
      "test");
  const Scene scene = Scene::from(params);
  // Spheres in the central 15 m x 15 m: no path reaches a boundary within the drift, so the
  // orbital angular momentum needs no images (a periodic boundary does not conserve it).
  Scene centre = scene;
  centre.lx = centre.ly = 15.0;
  const ParticleStore all =
      random_spheres(centre, 100, 0.6, 3, [](Random& rng, int) { return 0.5 + rng.uniform(); });
  auto totals = [](const ParticleStore& p) {
    Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();
    double scale_p = 0, scale_l = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 mv = p.mass[i] * p.velocity_of(i);
      const Vec3 spin(p.spin[0][i], p.spin[1][i], p.spin[2][i]);
      momentum += mv;
      angular += p.position_of(i).cross(mv) + 0.4 * p.mass[i] * p.radius[i] * p.radius[i] * spin;
      scale_p += mv.norm();
      scale_l += p.position_of(i).norm() * mv.norm();
    }
    return std::make_tuple(momentum, angular, scale_p, scale_l);
  };
  const auto [p0, l0, sp, sl] = totals(all);
  const Drifted drifted = drift_on_slabs(params, all, 0.0);
  const ParticleStore& out = drifted.particles;
  EXPECT_GT(drifted.stats.collisions, 20u);
  const auto [p1, l1, sp1, sl1] = totals(out);
  // Every bounce conserves both exactly; sums of ~150 terms carry ~1e-14 relative round-off.
  EXPECT_LT((p1 - p0).norm(), 1e-13 * sp);
  EXPECT_LT((l1 - l0).norm(), 1e-13 * sl);
  (void)sp1;
  (void)sl1;
}

TEST(Collisions, NothingPassesThroughAnythingInALongPatchRun) {
  // The fiducial A-ring set-up (Perrine (2011) §3.1) without gravity, 300 steps with the
  // Borderies law: starting without overlaps, no overlap may appear (hard spheres on straight
  // drifts, every contact resolved), and particles do collide.
  const config::Params params = config::Params::parse(
      "[patch]\nlx = 60.0\nly = 150.0\n[initial]\nsurface_density = 500.0\ndensity = 500.0\n"
      "thickness = 6.0\nseed = 4\n[run]\ndt = 20.0\n[collisions]\nenabled = true\n",
      "test");
  const Scene scene = Scene::from(params);
  ParticleStore all = world().is_root() ? generate_random_ring(scene, RandomRingSpec::from(params))
                                        : ParticleStore{};
  const std::uint64_t n = world().sum(std::uint64_t{all.size()});
  Simulation sim(scene, world(), std::move(all), n, 0.0, 0);
  sim.set_drift(
      std::make_unique<Collisions>(scene, world(), CollisionSettings::from(params.settings())));
  sim.rebalance();
  std::uint64_t collisions = 0, overlaps = 0;
  for (int step = 0; step < 300; ++step) {
    const StepStats s = sim.advance();
    collisions += s.collisions;
    overlaps += s.overlaps;
  }
  EXPECT_GT(collisions, n / 4);
  EXPECT_EQ(overlaps, 0u);
  EXPECT_EQ(world().sum(std::uint64_t{sim.particles().size()}), n);
}

}  // namespace
}  // namespace ringpatch::collide

namespace ringpatch::collide {
namespace {

// Two equal spheres (R = 1) overlapping by 0.2 m along x, approaching at 0.1 m/s, on one or two
// ranks (split at x = 0), in the periodic box (no Hill terms: the analytic answers are simple).
struct OverlapCase {
  config::Params params;
  Scene scene;
  ParticleStore all;
};

OverlapCase overlapping_pair(const std::string& strategy, double vx = 0.05) {
  const config::Params params = config::Params::parse(
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 50.0\nly = 50.0\n[run]\ndt = 10.0\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 0.5\noverlap = \"" +
          strategy + "\"\n[output]\ncollision_log = true\n",
      "test");
  OverlapCase c{params, Scene::from(params), {}};
  c.all.append(sphere(0, 1.0, 900.0, Vec3(-0.9, 0, 0), Vec3(vx, 0, 0)));
  c.all.append(sphere(1, 1.0, 900.0, Vec3(0.9, 0, 0), Vec3(-vx, 0, 0)));
  return c;
}

// One drift of overlapping_pair(strategy, vx) from t = 0.
Drifted drift_pair(const std::string& strategy, double vx = 0.05) {
  const OverlapCase c = overlapping_pair(strategy, vx);
  return drift_on_slabs(c.params, c.all, 0.0);
}

TEST(Overlaps, BackstepBouncesAtTheContactInThePastAndMovesOn) {
  // Moving back at the relative speed 0.1 m/s the pair touched 2 s before the drift began; the
  // bounce there (eps 0.5) leaves each sphere at -/+0.025 m/s, and after 12 s from the contact
  // each is 1 m + 0.025 * 12 m from the centre.
  const auto [log, out, stats, local] = drift_pair("backstep");
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].outcome, static_cast<std::int32_t>(Outcome::backstep));
  EXPECT_NEAR(log[0].time, -2.0, 1e-12);
  EXPECT_NEAR(out.velocity[0][0], -0.025, 1e-14);
  EXPECT_NEAR(out.velocity[0][1], 0.025, 1e-14);
  EXPECT_NEAR(out.position[0][0], -1.0 - 0.025 * 12.0, 1e-12);
  EXPECT_NEAR(out.position[0][1], 1.0 + 0.025 * 12.0, 1e-12);
}

TEST(Overlaps, AdjustMovesThePairApartAlongTheLineOfCentres) {
  // Moved apart to touching (x = -/+1, centre of mass kept), then the approach bounces at once.
  const auto [log, out, stats, local] = drift_pair("adjust");
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].outcome, static_cast<std::int32_t>(Outcome::adjust));
  EXPECT_NEAR(log[1].time, 0.0, 1e-12);
  EXPECT_NEAR(out.velocity[0][0], -0.025, 1e-14);
  EXPECT_NEAR(out.position[0][0], -1.0 - 0.025 * 10.0, 1e-12);
  EXPECT_NEAR(out.position[0][1], 1.0 + 0.025 * 10.0, 1e-12);
}

TEST(Overlaps, RepelBouncesTheApproachAndLeavesTheOverlapToTheForce) {
  // "repel" resolves nothing instantly except the approach (nothing passes through anything): the
  // pair bounces at t = 0 where it stands and separates at 0.05 m/s relative.
  const auto [log, out, stats, local] = drift_pair("repel");
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].outcome, static_cast<std::int32_t>(Outcome::overlap_bounce));
  EXPECT_NEAR(out.position[0][0], -0.9 - 0.025 * 10.0, 1e-12);
  // Receding while overlapping: no event at all.
  const Drifted apart = drift_pair("repel", -0.05);
  EXPECT_TRUE(apart.events.empty());
  EXPECT_NEAR(apart.particles.position[0][0], -0.9 - 0.05 * 10.0, 1e-12);
}

TEST(Overlaps, CensusAndRepulsionThroughTheWholeStep) {
  // At rest and overlapping by 0.2 m, in one step: the census counts one pair with depth
  // 0.2 / 1 and the lens volume pi h^2 (d^2 + 4 d R) / (12 d) (equal radii, h = 2R - d); the
  // repulsion's relative acceleration is repel_factor G (2m) / (2R)^3 * 0.2, and with gravity on
  // the pair's own attraction is removed (checked through the accelerations).
  OverlapCase c = overlapping_pair("repel", 0.0);
  const config::Params params = config::Params::parse(
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 50.0\nly = 50.0\n[run]\ndt = 10.0\n"
      "[gravity]\nenabled = true\n[collisions]\nenabled = true\nrepel_factor = 2.0\n",
      "test");
  const Scene scene = Scene::from(params);
  Simulation sim(scene, world(), slab(c.all, scene), 2, 0.0, 0);
  auto module =
      std::make_unique<Collisions>(scene, world(), CollisionSettings::from(params.settings()));
  Collisions* census = module.get();
  sim.set_drift(std::move(module));
  sim.add_force(std::make_unique<gravity::SelfGravity>(
      scene, gravity::GravitySettings::from(params.settings()), world()));
  sim.add_force(std::make_unique<OverlapRepulsion>(*census, RepulsionSettings{2.0, true, 0.0}));
  sim.rebalance();
  sim.ensure_forces();
  const StepStats& s = sim.current_stats();
  EXPECT_EQ(s.overlaps, 1u);
  EXPECT_NEAR(s.deepest_overlap, 0.2, 1e-12);
  const double d = 1.8, h = 0.2, lens = 3.141592653589793 * h * h * (d * d + 4 * d) / (12 * d);
  EXPECT_NEAR(s.overlap_volume_fraction, lens / (2 * 4.0 / 3.0 * 3.141592653589793), 1e-12);
  const double m = sim.particles().mass.empty() ? 0 : sim.particles().mass[0];
  const double total_m = world().max(m);
  const double expected = 0.5 * 2.0 * constants::gravitational_constant * 2 * total_m / 8.0 * 0.2;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const double sign = sim.particles().id[i] == 0 ? -1.0 : 1.0;  // pushed apart
    // Gravity from the partner's periodic images remains (the tree's, ~1e-3 of the pair term).
    EXPECT_NEAR(sim.accelerations().a[0][i], sign * expected, 2e-3 * expected);
  }
}

}  // namespace
}  // namespace ringpatch::collide
