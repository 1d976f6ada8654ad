// tests/physics/test_moonlets.cpp — moonlets and perturbers (Perrine (2011) Ch. 5.1) against
// answers written down elsewhere: the perturber's own orbit solves Hill's equations, and test
// particles passing a circular-orbit perturber leave with the eccentricity of the impulse
// approximation, e = 2.24 (m / M) (a / Delta a)^2 for |Delta a| well outside the Hill radius
// (Julian & Toomre 1966; Goldreich & Tremaine 1980).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/gravity/perturber.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/random_wrap.hpp"
#include "tools/sphere_record.hpp"

namespace ringpatch {
namespace {

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

// The random-wrap tests' patch: 100 x 100 m, dt = 20 s, no forces but Hill's.
Scene wrap_scene() {
  config::Params params = config::Params::defaults();
  params.set("patch.lx", 100.0);
  params.set("patch.ly", 100.0);
  params.set("run.dt", 20.0);
  return Scene::from(params);
}

// A free particle of radius 1 m on a circular orbit at (x, y): v_y = -(3/2) Omega x.
ParticleRecord circular(std::uint64_t id, double mass, double x, double y, double omega) {
  return testing::particle(id, mass, 1, {x, y, 0}, {0, -1.5 * omega * x, 0}, omega);
}

// `all` for one orbit under Hill's equations and the random wrap: every rank's particles after
// it, and this rank's re-entry totals.
struct WrapRun {
  std::vector<ParticleRecord> after;
  RandomWrapTotals totals;
};
WrapRun one_orbit_with_random_wrap(const Scene& scene, const RandomWrapSettings& settings,
                                   const ParticleStore& all) {
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  sim.set_random_wrap(std::make_unique<RandomWrap>(scene, settings));
  sim.rebalance();
  const int steps = static_cast<int>(scene.orbital_period() / scene.dt);
  for (int s = 0; s < steps; ++s) sim.advance();
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    mine.push_back(sim.particles().record(i));
  return {world().all_gather(mine), sim.random_wrap()->totals()};
}

TEST(Perturber, EccentricInclinedOrbitSolvesHillsEquations) {
  config::Params params = config::Params::defaults();
  const Scene scene = Scene::from(params);
  gravity::PerturberOrbit orbit;
  orbit.mass = 1e15;
  orbit.x = 300;
  orbit.y = -50;
  orbit.eccentricity = 3.5e-5;  // Daphnis (Jacobson et al. 2008), a e = 4.8 km
  orbit.inclination = 1e-5;
  orbit.phase = 0.7;
  const gravity::Perturber p(scene, orbit);
  const double w = scene.omega, h = 1.0;  // s, for finite differences of the velocity
  double worst = 0, scale = scene.orbit_radius * orbit.eccentricity * w * w;
  for (double t = 0; t < 2 * scene.orbital_period(); t += 997) {
    const Vec3 r = p.position(t), v = p.velocity(t);
    const Vec3 a = (p.velocity(t + h) - p.velocity(t - h)) / (2 * h);
    // Hill's equations (Perrine (2011) §1.3): x'' = 2 Omega y' + 3 Omega^2 x, y'' = -2 Omega x',
    // z'' = -Omega_z^2 z.
    worst = std::max(worst, std::abs(a[0] - 2 * w * v[1] - 3 * w * w * r[0]) / scale);
    worst = std::max(worst, std::abs(a[1] + 2 * w * v[0]) / scale);
    worst = std::max(worst, std::abs(a[2] + scene.omega_z * scene.omega_z * r[2]) / scale);
    // The velocity is the position's derivative.
    worst = std::max(worst,
                     ((p.position(t + h) - p.position(t - h)) / (2 * h) - v).norm() / (scale / w));
  }
  std::printf("perturber orbit: Hill's equations hold to %.1e of the epicyclic acceleration\n",
              worst);
  EXPECT_LT(worst, 1e-6);  // the finite differences' (w h)^2 ~ 1e-8, and round-off
  const Vec3 start = p.position(0);
  EXPECT_NEAR(start[0], 300 - scene.orbit_radius * 3.5e-5 * std::cos(0.7), 1e-9);
}

TEST(Perturber, PassingParticlesGetTheImpulseApproximationsEccentricity) {
  config::Params params = config::Params::defaults();
  params.set("patch.lx", 8000.0);
  params.set("patch.ly", 2.0e5);
  params.set("run.dt", 20.0);
  const Scene scene = Scene::from(params);
  const double omega = scene.omega, a = scene.orbit_radius;
  const double planet = scene.central_gm / constants::gravitational_constant;
  const double hill = 100.0;  // m: the perturber's Hill radius a (m / 3M)^(1/3)
  gravity::PerturberOrbit orbit;
  orbit.mass = 3 * planet * std::pow(hill / a, 3);
  // Test particles at Delta a = 10 ... 30 Hill radii on both sides, 20 Delta a upstream, on
  // circular orbits (the local shear).
  const std::vector<double> separations = {1000, 1500, 2000, 3000, -1000, -1500, -2000, -3000};
  ParticleStore all;
  for (std::size_t k = 0; k < separations.size(); ++k) {
    const double d = separations[k];
    ParticleRecord r{};
    r.id = k;
    r.aggregate_id = -1;
    r.mass = 1;
    r.radius = 1;
    r.position[0] = d;
    r.position[1] = 20 * d;  // upstream: the shear carries x > 0 to -y and x < 0 to +y
    r.velocity[1] = -1.5 * omega * d;
    r.momentum_y = r.velocity[1] + 2 * omega * d;
    all.append(r);
  }
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  sim.add_force(std::make_unique<gravity::Perturber>(scene, orbit));
  sim.rebalance();
  // 40 Delta a at the shear speed (3/2) Omega Delta a: 26.7 / Omega, the same for every particle.
  const int steps = static_cast<int>(std::ceil(40.0 / 1.5 / omega / scene.dt));
  for (int s = 0; s < steps; ++s) sim.advance();
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    mine.push_back(sim.particles().record(i));
  double worst = 0;
  for (const ParticleRecord& r : world().all_gather(mine)) {
    const double d = separations[r.id];
    // Hill's epicycle: guiding centre x_g = 2 (v_y + 2 Omega x) / Omega, amplitude
    // A = sqrt((x - x_g)^2 + (v_x / Omega)^2) = a e.
    const double x = r.position[0], vx = r.velocity[0], vy = r.velocity[1];
    const double guide = 2 * (vy + 2 * omega * x) / omega;
    const double e = std::hypot(x - guide, vx / omega) / a;
    const double expected = 2.24 * (orbit.mass / planet) * (a / d) * (a / d);
    std::printf("Delta a = %6.0f m (%4.1f r_H): e = %.4e, impulse approximation %.4e (%+.1f%%)\n",
                d, std::abs(d) / hill, e, expected, 100 * (e / expected - 1));
    worst = std::max(worst, std::abs(e / expected - 1));
    EXPECT_NEAR(e / expected, 1.0, 0.10) << "Delta a = " << d;
    EXPECT_LT(r.position[1] * d, 0) << "the particle passed the perturber";
  }
  std::printf("on %d rank(s): largest deviation from the impulse approximation %.1f%%\n",
              world().size(), 100 * worst);
}

// Free particles on circular orbits in a 100 x 100 m patch, no forces: each guide crosses the
// azimuthal boundary every ly / ((3/2) Omega |x|), and re-enters with a fresh epicycle. Checked
// against Hill's equations: the guiding centre x_g = 2 P_y / Omega is kept (modulo lx, for radial
// wraps), and an epicycle keeps u_x^2 + 4 u_y^2 = (A Omega)^2 and u_z^2 + Omega^2 z^2 from its draw
// on, so over the re-entered particles <u_x^2 + 4 u_y^2> = sigma_x^2 + 4 sigma_y^2 and <u_z^2 +
// Omega^2 z^2> = 2 sigma_z^2.
TEST(RandomWrap, KeepsParticlesMassAndGuidingCentresAndDrawsTheRequestedDispersion) {
  const Scene scene = wrap_scene();
  const double omega = scene.omega;
  RandomWrapSettings settings;
  // Epicycles of sigma / Omega ~ 1.6 m, well inside the radial margins: a draw large enough to
  // cross x = +-lx/2 would change its guide's box and speed, and be replaced sooner.
  settings.sigma_x = 2e-4;
  settings.sigma_y = 1e-4;
  settings.sigma_z = 1.5e-4;
  settings.strip_max = std::numeric_limits<double>::infinity();
  settings.seed = 5;
  const std::size_t n = 2000;
  ParticleStore all;
  Random random(11);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = 80 * (random.uniform() - 0.5), y = 100 * (random.uniform() - 0.5);
    all.append(circular(k, 1.0 + static_cast<double>(k % 7), x, y, omega));
  }
  const WrapRun run = one_orbit_with_random_wrap(scene, settings, all);
  const std::vector<ParticleRecord>& after = run.after;
  ASSERT_EQ(after.size(), n);
  double mass = 0, worst_guide = 0, planar = 0, vertical = 0;
  std::size_t entered = 0;
  for (const ParticleRecord& r : after) {
    const ParticleRecord& before = all.record(r.id);
    mass += r.mass;
    EXPECT_EQ(r.mass, before.mass);
    double d = 2 * (r.momentum_y - before.momentum_y) / omega;
    d -= scene.lx * std::round(d / scene.lx);
    worst_guide = std::max(worst_guide, std::abs(d));
    const double ux = r.velocity[0], uy = r.velocity[1] + 1.5 * omega * r.position[0];
    // Guiding centres beyond 25 m travel (3/2) Omega 25 m x 1 orbit = 236 m > ly: they have
    // re-entered at least once, wherever they started.
    if (std::abs(2 * before.momentum_y / omega) < 25) continue;
    ++entered;
    planar += (ux * ux + 4 * uy * uy);
    vertical += r.velocity[2] * r.velocity[2] + omega * omega * r.position[2] * r.position[2];
  }
  planar /= static_cast<double>(entered);
  vertical /= static_cast<double>(entered);
  const double want_planar = 4e-8 + 4 * 1e-8, want_vertical = 2 * 2.25e-8;
  std::vector<double> totals = {static_cast<double>(run.totals.entries), run.totals.sum_ux2,
                                run.totals.sum_uy2, run.totals.sum_uz2};
  world().sum_in_place(totals);
  std::printf(
      "random wrap: %.0f re-entries (%zu particles re-entered); guiding centres kept to %.1e m; "
      "<ux^2 + 4 uy^2> %.3e (want %.3e), <uz^2 + Omega^2 z^2> %.3e (want %.3e); drawn sigma_x "
      "%.3e, sigma_y %.3e, sigma_z %.3e\n",
      totals[0], entered, worst_guide, planar, want_planar, vertical, want_vertical,
      std::sqrt(totals[1] / totals[0]), std::sqrt(totals[2] / totals[0]),
      std::sqrt(totals[3] / totals[0]));
  EXPECT_DOUBLE_EQ(mass, [&] {
    double m = 0;
    for (std::size_t i = 0; i < all.size(); ++i) m += all.mass[i];
    return m;
  }());
  EXPECT_GT(entered, n / 3);
  EXPECT_LT(worst_guide, 1e-9);
  // Means of chi^2-like sums over `entered` draws: 1 sigma ~ sqrt(2 / entered); 5 sigma.
  const double tolerance = 5 * std::sqrt(2.0 / static_cast<double>(entered));
  EXPECT_NEAR(planar / want_planar, 1.0, tolerance);
  EXPECT_NEAR(vertical / want_vertical, 1.0, tolerance);
  EXPECT_NEAR(std::sqrt(totals[1] / totals[0]) / settings.sigma_x, 1.0, tolerance);
}

// Strips (patch.wrap_strip_min/max): only guiding centres with |x_g| in [25, 40) m wrap randomly;
// the others wrap periodically and keep their circular orbits (no epicycle ever drawn).
TEST(RandomWrap, OnlyGuidingCentresInsideTheStripsReEnterRandomly) {
  const Scene scene = wrap_scene();
  const double omega = scene.omega;
  RandomWrapSettings settings;
  settings.sigma_x = settings.sigma_y = settings.sigma_z = 2e-4;
  settings.strip_min = 25;
  settings.strip_max = 40;
  ParticleStore all;
  for (int k = 0; k < 90; ++k)  // |x| from 1 to 45.5 m
    all.append(circular(static_cast<std::uint64_t>(k), 1, (k % 2 ? 1 : -1) * (1.0 + 0.5 * k),
                        50.0 * std::sin(k), omega));
  int inside = 0, drawn_inside = 0, drawn_outside = 0;
  for (const ParticleRecord& r : one_orbit_with_random_wrap(scene, settings, all).after) {
    const double guide = std::abs(2 * r.momentum_y / omega);
    const bool drawn = std::abs(r.velocity[0]) > 1e-9 || std::abs(r.velocity[2]) > 1e-9;
    // |x_g| >= 25 m crosses ly within an orbit ((3/2) Omega 25 m x 1 orbit = 236 m).
    if (guide >= 25 && guide < 40) {
      ++inside;
      drawn_inside += drawn ? 1 : 0;
    } else {
      drawn_outside += drawn ? 1 : 0;
    }
  }
  std::printf("strips 25-40 m: %d of %d guides inside drew new epicycles, %d outside did\n",
              drawn_inside, inside, drawn_outside);
  EXPECT_EQ(drawn_inside, inside);
  EXPECT_GT(inside, 20);
  EXPECT_EQ(drawn_outside, 0);
}

// The random wrap with aggregates (which the dissertation's code could not do): 40 dumbbells in a
// 100 x 100 m patch, no forces but Hill's; each re-enters as a whole when its COM's guiding
// centre leaves downstream. Kept: the bodies and their members' separation, the COM guiding
// centres (modulo lx).
TEST(RandomWrap, AggregatesReEnterWholeAtTheirGuidingCentres) {
  const char* toml =
      "[patch]\nlx = 100.0\nly = 100.0\nazimuthal_wrap = \"random\"\nwrap_sigma_x = 2e-4\n"
      "wrap_sigma_y = 1e-4\nwrap_sigma_z = 1e-4\n[run]\ndt = 20.0\n[gravity]\nenabled = false\n"
      "[aggregates]\nenabled = true\nstrength_tensile = inf\nstrength_shear = inf\n";
  const auto params = config::Params::parse(toml, "wrap.toml");
  const Scene scene = Scene::from(params);
  const double omega = scene.omega;
  ParticleStore all;
  Random random(3);
  for (int b = 0; b < 40; ++b) {
    const double x = 80 * (random.uniform() - 0.5), y = 100 * (random.uniform() - 0.5);
    for (int k = 0; k < 2; ++k) {
      ParticleRecord r{};
      r.id = all.size();
      r.aggregate_id = b;
      r.radius = 1;
      r.mass = 4.0 / 3.0 * constants::pi * 500;
      r.position[0] = x + (2.0 * k - 1);
      r.position[1] = y;
      r.velocity[1] = -1.5 * omega * r.position[0];
      r.momentum_y = r.velocity[1] + 2 * omega * r.position[0];
      all.append(r);
    }
  }
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  auto aggregates = std::make_shared<aggregate::Aggregates>(
      scene, world(), aggregate::AggregateSettings::from(params.settings()));
  aggregates->adopt(sim.particles(), 0.0, nullptr);
  sim.set_aggregates(aggregates);
  sim.set_random_wrap(
      std::make_unique<RandomWrap>(scene, RandomWrapSettings::from(params.settings())));
  sim.rebalance();
  std::vector<double> guide_before;
  for (const aggregate::RigidBody& b : aggregates->bodies())
    guide_before.push_back(2 * b.momentum_y / omega);
  const int steps = static_cast<int>(scene.orbital_period() / scene.dt);
  for (int s = 0; s < steps; ++s) sim.advance();
  ASSERT_EQ(aggregates->bodies().size(), 40u);
  double worst_guide = 0;
  for (std::size_t k = 0; k < aggregates->bodies().size(); ++k) {
    const aggregate::RigidBody& b = aggregates->bodies()[k];
    EXPECT_EQ(b.members.size(), 2u);
    double d = 2 * b.momentum_y / omega - guide_before[k];
    d -= scene.lx * std::round(d / scene.lx);
    worst_guide = std::max(worst_guide, std::abs(d));
  }
  // Members where their bodies are: two unit spheres touching.
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    mine.push_back(sim.particles().record(i));
  double worst_pair = 0;
  std::vector<ParticleRecord> after = world().all_gather(mine);
  std::sort(after.begin(), after.end(), [](auto& a, auto& b) { return a.id < b.id; });
  for (std::size_t k = 0; k + 1 < after.size(); k += 2) {
    Vec3 d(after[k + 1].position[0] - after[k].position[0],
           after[k + 1].position[1] - after[k].position[1],
           after[k + 1].position[2] - after[k].position[2]);
    d[1] -= scene.ly * std::round(d[1] / scene.ly);  // a member across the azimuthal edge
    if (std::abs(d[0]) > 0.5 * scene.lx) continue;   // ... or across the radial one (sheared)
    worst_pair = std::max(worst_pair, std::abs(d.norm() - 2.0));
  }
  const std::uint64_t entries = sim.random_wrap()->totals().body_entries;
  std::printf(
      "random wrap of aggregates: %llu re-entries of 40 dumbbells (on %d rank(s)), COM guiding "
      "centres kept to %.1e m, members %.1e m from touching\n",
      static_cast<unsigned long long>(entries), world().size(), worst_guide, worst_pair);
  EXPECT_GT(entries, 40u);
  EXPECT_EQ(sim.random_wrap()->totals().entries, 0u);  // no free particle
  EXPECT_LT(worst_guide, 1e-9);
  EXPECT_LT(worst_pair, 1e-9);
}

// A moonlet of 500 m at the origin (id 0) and `count` spheres of 0.5 m in an annulus 510-700 m
// round it (|z| < 2 m, not overlapping), falling in at 5 cm/s.
constexpr double big = 500, small = 0.5;
ParticleStore moonlet_and_falling_ring(std::size_t count, std::uint64_t seed) {
  ParticleStore all;
  auto add = [&](double radius, const Vec3& r, const Vec3& v) {
    ParticleRecord p{};
    p.id = all.size();
    p.aggregate_id = -1;
    p.radius = radius;
    p.mass = 4.0 / 3.0 * constants::pi * 500 * radius * radius * radius;
    for (int k = 0; k < 3; ++k) {
      p.position[k] = r[k];
      p.velocity[k] = v[k];
    }
    all.append(p);
  };
  add(big, {0, 0, 0}, {0, 0, 0});
  Random random(seed);
  while (all.size() < count + 1) {
    const double radius =
        std::sqrt(510.0 * 510.0 + (700.0 * 700.0 - 510.0 * 510.0) * random.uniform());
    const double angle = 2 * constants::pi * random.uniform();
    const Vec3 r(radius * std::cos(angle), radius * std::sin(angle), 4 * (random.uniform() - 0.5));
    bool clear = true;
    for (std::size_t j = 1; j < all.size() && clear; ++j)
      clear = (all.position_of(j) - r).norm() > 2 * small;
    if (clear) add(small, r, -0.05 * Vec3(r[0], r[1], 0) / radius);
  }
  return all;
}

// An embedded moonlet (Perrine (2011) §5.1.1): a particle of 500 m among 2000 of 0.5 m thrown
// at it (a periodic box, no gravity, eps_n = 0.5). None may pass into it, the ones that reach it
// bounce off, and the candidate search must stay O(1) per particle: the moonlet's box is listed
// in many cells instead of making every cell as large as the moonlet (cell_grid.hpp).
TEST(EmbeddedMoonlet, RingParticlesBounceOffAThousandTimesLargerBodyAndNeverEnterIt) {
  const char* toml =
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 3000.0\nly = 3000.0\n[run]\ndt = 5.0\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 0.5\n";
  const auto params = config::Params::parse(toml, "moonlet.toml");
  const Scene scene = Scene::from(params);
  const ParticleStore all = moonlet_and_falling_ring(2000, 21);
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  auto module = std::make_unique<collide::Collisions>(
      scene, world(), collide::CollisionSettings::from(params.settings()));
  collide::Collisions* collisions = module.get();
  sim.set_drift(std::move(module));
  sim.rebalance();
  for (int s = 0; s < 1000; ++s) sim.advance();  // 5000 s: every particle has reached the moonlet
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    mine.push_back(sim.particles().record(i));
  const std::vector<ParticleRecord> after = world().all_gather(mine);
  Vec3 centre = Vec3::Zero();
  for (const ParticleRecord& r : after)
    if (r.id == 0) centre = Vec3(r.position[0], r.position[1], r.position[2]);
  double deepest = 0;
  std::size_t bounced = 0;
  for (const ParticleRecord& r : after) {
    if (r.id == 0) continue;
    const Vec3 d = Vec3(r.position[0], r.position[1], r.position[2]) - centre;
    deepest = std::max(deepest, (big + small - d.norm()) / small);
    if (Vec3(r.velocity[0], r.velocity[1], r.velocity[2]).dot(d) > 0) ++bounced;
  }
  const collide::CollisionTotals& t = collisions->totals();
  const double candidates = static_cast<double>(t.candidates) / static_cast<double>(t.steps);
  std::printf(
      "moonlet 1000:1: %llu collisions, %zu of 2000 moving away after bouncing, deepest overlap "
      "%.2e of a small radius, %.1f candidate pairs per step (%.2f per particle)\n",
      static_cast<unsigned long long>(t.collisions), bounced, deepest, candidates,
      candidates / 2001.0);
  EXPECT_LT(deepest, 1e-6);  // none inside the moonlet
  EXPECT_GT(bounced, 1000u);
  EXPECT_GT(t.collisions, 1000u);
  EXPECT_LT(candidates / 2001.0, 20.0);  // O(1) per particle (all pairs would be 1000)
}

// The same moonlet with cohesion (Perrine (2011) §2.2 rules): impacts below merge_limit stick, so
// the ring particles accrete onto it — one aggregate of the moonlet and what it caught, momentum
// kept, nothing inside it.
TEST(EmbeddedMoonlet, RingParticlesAccreteOntoItAsTheMergeRulesSay) {
  const char* toml =
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = 3000.0\nly = 3000.0\n[run]\ndt = 5.0\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 0.5\n"
      "[aggregates]\nenabled = true\nlimit_units = \"m/s\"\nmerge_limit = 1.0\n"
      "frag_limit = 2.0\nstrength_tensile = inf\nstrength_shear = inf\n";
  const auto params = config::Params::parse(toml, "accrete.toml");
  const Scene scene = Scene::from(params);
  const ParticleStore all = moonlet_and_falling_ring(300, 22);
  Vec3 momentum = Vec3::Zero();
  for (std::size_t i = 0; i < all.size(); ++i) momentum += all.mass[i] * all.velocity_of(i);
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  auto module = std::make_unique<collide::Collisions>(
      scene, world(), collide::CollisionSettings::from(params.settings()));
  collide::Collisions* collisions = module.get();
  sim.set_drift(std::move(module));
  auto aggregates = std::make_shared<aggregate::Aggregates>(
      scene, world(), aggregate::AggregateSettings::from(params.settings()));
  aggregates->adopt(sim.particles(), 0.0, nullptr);
  sim.set_aggregates(aggregates);
  collisions->attach(aggregates);
  sim.rebalance();
  for (int s = 0; s < 1000; ++s) sim.advance();
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    mine.push_back(sim.particles().record(i));
  const std::vector<ParticleRecord> after = world().all_gather(mine);
  std::int64_t host = -2;
  Vec3 centre = Vec3::Zero(), total = Vec3::Zero();
  for (const ParticleRecord& r : after) {
    total += r.mass * Vec3(r.velocity[0], r.velocity[1], r.velocity[2]);
    if (r.id == 0) {
      host = r.aggregate_id;
      centre = Vec3(r.position[0], r.position[1], r.position[2]);
    }
  }
  std::size_t caught = 0;
  double deepest = 0;
  for (const ParticleRecord& r : after) {
    if (r.id == 0) continue;
    const Vec3 d = Vec3(r.position[0], r.position[1], r.position[2]) - centre;
    deepest = std::max(deepest, (big + small - d.norm()) / small);
    if (host >= 0 && r.aggregate_id == host) ++caught;
  }
  std::printf(
      "accreting moonlet: %zu of 300 ring particles stuck on it (aggregate %lld), %llu merges, "
      "deepest %.2e of a small radius inside it, |dp| / p_moonlet-scale %.1e\n",
      caught, static_cast<long long>(host),
      static_cast<unsigned long long>(aggregates->totals().merges), deepest,
      (total - momentum).norm() / (all.mass[1] * 0.05 * 300));
  EXPECT_GE(host, 0);
  EXPECT_GT(caught, 250u);
  EXPECT_LT(deepest, 1e-6);
  EXPECT_LT((total - momentum).norm(), 1e-9 * all.mass[1] * 0.05 * 300);
}

}  // namespace
}  // namespace ringpatch
