// tests/unit/test_boundary.cpp — wrapping across the sheared periodic boundaries (docs/physics.md).
#include <gtest/gtest.h>

#include <cmath>

#include "ringpatch/config/params.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch {
namespace {

ParticleStore at(double x, double y, double vy, double omega) {
  ParticleStore p;
  ParticleRecord r{};
  r.mass = r.radius = 1;
  r.aggregate_id = -1;
  r.position[0] = x;
  r.position[1] = y;
  r.velocity[1] = vy;
  r.momentum_y = vy + 2 * omega * x;
  p.append(r);
  return p;
}

TEST(ShearedBoundary, RadialExitShiftsAzimuthAndVelocity) {
  const Scene s = Scene::from(config::Params::parse("[patch]\nlx = 100.0\nly = 400.0\n", "t"));
  const ShearedBoundary b(s);
  const double t = 12345.0, offset = std::fmod(1.5 * s.omega * 100.0 * t, 400.0);
  EXPECT_DOUBLE_EQ(b.shear_offset(t), offset);
  ParticleStore p = at(51.0, 10.0, -1.5 * s.omega * 51.0, s.omega);
  EXPECT_EQ(b.wrap(p, t), 1u);
  EXPECT_DOUBLE_EQ(p.position[0][0], -49.0);
  EXPECT_NEAR(p.position[1][0], std::remainder(10.0 + offset, 400.0), 1e-12);
  // The velocity becomes that of the Keplerian shear at the new x (plus the same random part).
  EXPECT_NEAR(p.velocity[1][0], -1.5 * s.omega * -49.0, 1e-15);
  EXPECT_NEAR(p.momentum_y[0], p.velocity[1][0] + 2 * s.omega * p.position[0][0], 1e-15);

  ParticleStore q = at(-50.5, -199.0, 0.0, s.omega);
  b.wrap(q, t);
  EXPECT_DOUBLE_EQ(q.position[0][0], 49.5);
  EXPECT_NEAR(q.velocity[1][0], -1.5 * s.omega * 100.0, 1e-15);
  EXPECT_GE(q.position[1][0], -200.0);
  EXPECT_LT(q.position[1][0], 200.0);
}

TEST(ShearedBoundary, AzimuthalExitOnlyMovesY) {
  const Scene s = Scene::from(config::Params::parse("[patch]\nlx = 100.0\nly = 400.0\n", "t"));
  ParticleStore p = at(3.0, 201.0, 0.25, s.omega);
  ShearedBoundary(s).wrap(p, 99.0);
  EXPECT_DOUBLE_EQ(p.position[0][0], 3.0);
  EXPECT_DOUBLE_EQ(p.position[1][0], -199.0);
  EXPECT_DOUBLE_EQ(p.velocity[1][0], 0.25);
}

TEST(ShearedBoundary, EdgeValuesEndInsideTheHalfOpenPatch) {
  const Scene s = Scene::from(config::Params::parse("[patch]\nlx = 100.0\nly = 400.0\n", "t"));
  ParticleStore p = at(50.0, 200.0, 0.0, s.omega);
  ShearedBoundary(s).wrap(p, 0.0);
  EXPECT_GE(p.position[0][0], -50.0);
  EXPECT_LT(p.position[0][0], 50.0);
  EXPECT_GE(p.position[1][0], -200.0);
  EXPECT_LT(p.position[1][0], 200.0);
}

TEST(ShearedBoundary, PeriodicBoxHasNoShear) {
  const Scene s = Scene::from(
      config::Params::parse("[scene]\nframe = \"periodic\"\n[patch]\nlx = 100.0\n", "t"));
  ParticleStore p = at(51.0, 0.0, 0.5, s.omega);
  ShearedBoundary(s).wrap(p, 1e5);
  EXPECT_DOUBLE_EQ(p.position[0][0], -49.0);
  EXPECT_DOUBLE_EQ(p.position[1][0], 0.0);
  EXPECT_DOUBLE_EQ(p.velocity[1][0], 0.5);
}

}  // namespace
}  // namespace ringpatch
