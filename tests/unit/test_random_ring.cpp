// tests/unit/test_random_ring.cpp — Perrine (2011) §3.1 initial conditions: the count from the
// surface density, the size distribution, no overlaps, the velocity bounds, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/scene/random_ring.hpp"

namespace ringpatch {
namespace {

struct Setup {
  Scene scene;
  RandomRingSpec spec;
};

Setup make(const std::string& toml) {
  const auto p = config::Params::parse("[patch]\nlx = 60.0\nly = 150.0\n" + toml, "test");
  return {Scene::from(p), RandomRingSpec::from(p)};
}

void expect_no_overlaps(const ParticleStore& p, const Scene& s) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.position[0][i] - p.position[0][j], dy = p.position[1][i] - p.position[1][j];
      dx -= s.lx * std::round(dx / s.lx);  // periodic images count too
      dy -= s.ly * std::round(dy / s.ly);
      const double dz = p.position[2][i] - p.position[2][j], reach = p.radius[i] + p.radius[j];
      ASSERT_GE(dx * dx + dy * dy + dz * dz, reach * reach) << i << " overlaps " << j;
    }
  }
}

TEST(RandomRing, MonodisperseCountMatchesSurfaceDensity) {
  const auto [scene, spec] =
      make("[initial]\nsurface_density = 500.0\nradius = 1.0\ndensity = 500.0\n");
  const ParticleStore p = generate_random_ring(scene, spec);
  const double m = 4.0 / 3.0 * constants::pi * 500.0;
  EXPECT_EQ(p.size(), static_cast<std::size_t>(std::llround(500.0 * 60.0 * 150.0 / m)));
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.mass[i], m);
    EXPECT_EQ(p.id[i], i);
    EXPECT_EQ(p.aggregate_id[i], -1);
  }
  expect_no_overlaps(p, scene);
}

TEST(RandomRing, VelocitiesAndPositionsWithinTheirBounds) {
  const auto [scene, spec] = make("[initial]\nthickness = 12.0\n");
  const ParticleStore p = generate_random_ring(scene, spec);
  const double w = scene.omega;
  double max_dvx = 0, max_dvz = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], x = p.position[0][i];
    EXPECT_GE(x, -30.0);
    EXPECT_LT(x, 30.0);
    EXPECT_LE(std::abs(p.position[2][i]), 6.0);
    EXPECT_LE(std::abs(p.velocity[0][i]), 2 * w * r);
    EXPECT_LE(std::abs(p.velocity[1][i] + 1.5 * w * x), 2 * w * r * (1 + 1e-12));
    EXPECT_LE(std::abs(p.velocity[2][i]), w * r);
    EXPECT_NEAR(p.momentum_y[i], p.velocity[1][i] + 2 * w * x, 1e-15);
    max_dvx = std::max(max_dvx, std::abs(p.velocity[0][i]) / (2 * w * r));
    max_dvz = std::max(max_dvz, std::abs(p.velocity[2][i]) / (w * r));
  }
  // Uniform deviates fill their range: with ~540 draws the extremes come within a few percent.
  EXPECT_GT(max_dvx, 0.95);
  EXPECT_GT(max_dvz, 0.95);
}

TEST(RandomRing, PolydisperseFollowsThePowerLaw) {
  const auto [scene, spec] =
      make("[initial]\nradius_min = 0.8\nradius_max = 1.2\nsize_slope = -3.0\n");
  // <m> analytic for n(R) ~ R^-3 on [0.8, 1.2]: (4/3) pi rho * int R^0 / int R^-3.
  const double mean_r3 = (1.2 - 0.8) / ((std::pow(0.8, -2) - std::pow(1.2, -2)) / 2);
  EXPECT_NEAR(spec.mean_mass(), 4.0 / 3.0 * constants::pi * 500.0 * mean_r3, 1e-9);
  const ParticleStore p = generate_random_ring(scene, spec);
  EXPECT_EQ(p.size(), static_cast<std::size_t>(std::llround(500.0 * 60 * 150 / spec.mean_mass())));
  double total = 0, below_one = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_GE(p.radius[i], 0.8);
    ASSERT_LE(p.radius[i], 1.2);
    total += p.mass[i];
    below_one += p.radius[i] < 1.0;
  }
  // The realised mass agrees with Sigma lx ly within its sampling error (a few sigma).
  const double n = static_cast<double>(p.size());
  EXPECT_NEAR(total / (500.0 * 60 * 150), 1.0, 4 * 0.15 / std::sqrt(n));
  // Fraction below 1 m: (0.8^-2 - 1^-2) / (0.8^-2 - 1.2^-2).
  const double expected = (std::pow(0.8, -2) - 1.0) / (std::pow(0.8, -2) - std::pow(1.2, -2));
  EXPECT_NEAR(below_one / n, expected, 4 * std::sqrt(expected * (1 - expected) / n));
  expect_no_overlaps(p, scene);
}

TEST(RandomRing, SameSeedSameParticlesOtherSeedOthers) {
  const auto [scene, spec] = make("[initial]\nseed = 7\n");
  const ParticleStore a = generate_random_ring(scene, spec), b = generate_random_ring(scene, spec);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.position[0][i], b.position[0][i]);
  const auto other = make("[initial]\nseed = 8\n");
  const ParticleStore c = generate_random_ring(other.scene, other.spec);
  EXPECT_NE(a.position[0][0], c.position[0][0]);
}

TEST(RandomRing, OverfullSlabIsAConfigError) {
  const auto [scene, spec] = make("[initial]\nsurface_density = 3000.0\nthickness = 2.0\n");
  try {
    generate_random_ring(scene, spec);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::config);
    EXPECT_NE(std::string(e.what()).find("initial.thickness"), std::string::npos);
  }
}

}  // namespace
}  // namespace ringpatch
