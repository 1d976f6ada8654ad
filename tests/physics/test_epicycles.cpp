// tests/physics/test_epicycles.cpp — the Hill leapfrog against answers written down elsewhere:
// the analytic free solution of Hill's equations (Perrine (2011) eq. (1.1)), the
// exact discrete solution of the Stormer-Verlet map for a harmonic oscillator, conservation of P_y
// and of the Jacobi-like energy E_J, and the sheared periodic boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch {
namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

struct State6 {
  double x, y, z, vx, vy, vz;
};

// Analytic free solution of Hill's equations with Omega_z = Omega.
State6 hill_solution(const State6& s, double omega, double t) {
  const double c = std::cos(omega * t), sn = std::sin(omega * t);
  State6 r;
  r.x = 4 * s.x + 2 * s.vy / omega + (s.vx / omega) * sn - (3 * s.x + 2 * s.vy / omega) * c;
  r.y = s.y - 2 * s.vx / omega - (6 * omega * s.x + 3 * s.vy) * t + (2 * s.vx / omega) * c +
        (6 * s.x + 4 * s.vy / omega) * sn;
  r.z = s.z * c + (s.vz / omega) * sn;
  r.vx = s.vx * c + (3 * omega * s.x + 2 * s.vy) * sn;
  r.vy = -(6 * omega * s.x + 3 * s.vy) - 2 * s.vx * sn + (6 * omega * s.x + 4 * s.vy) * c;
  r.vz = -s.z * omega * sn + s.vz * c;
  return r;
}

Scene patch_scene(double lx, double ly, int steps_per_orbit) {
  config::Params p = config::Params::defaults();
  p.set("patch.lx", lx);
  p.set("patch.ly", ly);
  Scene s = Scene::from(p);
  s.dt = s.orbital_period() / steps_per_orbit;
  return s;
}

ParticleStore one_particle(const State6& s, double omega) {
  ParticleStore p;
  ParticleRecord r{};
  r.id = 0;
  r.aggregate_id = -1;
  r.mass = 1;
  r.radius = 1;
  const double pos[3] = {s.x, s.y, s.z}, vel[3] = {s.vx, s.vy, s.vz};
  for (int k = 0; k < 3; ++k) {
    r.position[k] = pos[k];
    r.velocity[k] = vel[k];
  }
  r.momentum_y = s.vy + 2 * omega * s.x;
  p.append(r);
  return p;
}

double jacobi_energy(const ParticleStore& p, double omega) {
  const double vx = p.velocity[0][0], vy = p.velocity[1][0], vz = p.velocity[2][0];
  const double x = p.position[0][0], z = p.position[2][0];
  return 0.5 * (vx * vx + vy * vy + vz * vz) - 1.5 * omega * omega * x * x +
         0.5 * omega * omega * z * z;
}

// Frequency of the Stormer-Verlet map for x'' = -Omega^2 x: sin(w dt / 2) = Omega dt / 2.
double leapfrog_frequency(double omega, double dt) {
  return 2.0 / dt * std::asin(0.5 * omega * dt);
}

class Epicycles : public ::testing::Test {
 protected:
  const parallel::Communicator comm = parallel::Communicator::world();
};

TEST_F(Epicycles, FollowHillsAnalyticSolutionWithinThePhaseErrorOfTheScheme) {
  if (comm.size() != 1) GTEST_SKIP() << "single-particle test";
  const int steps_per_orbit = 100, orbits = 100;
  // A patch wide enough that the 100-orbit drift never wraps.
  const Scene scene = patch_scene(1e6, 1e6, steps_per_orbit);
  const double omega = scene.omega, dt = scene.dt;
  const State6 s0{10.0, 0.0, 2.0, 0.01, -1.5 * omega * 10.0 + 0.004, 0.001};
  Simulation sim(scene, comm, one_particle(s0, omega), 1, 0.0, 0);
  sim.rebalance();

  const double amplitude_x = std::hypot(s0.vx / omega, 3 * s0.x + 2 * s0.vy / omega);
  const double amplitude_z = std::hypot(s0.z, s0.vz / omega);
  const double frequency_error = leapfrog_frequency(omega, dt) - omega;
  const double py0 = s0.vy + 2 * omega * s0.x;
  const double e0 = jacobi_energy(sim.particles(), omega);

  // Exact discrete solution of the x and z oscillators (the map is linear: x_n = x_g + C cos n
  // theta
  // + D sin n theta), from the first step.
  const double x_guide = 2 * py0 / omega, theta = leapfrog_frequency(omega, dt) * dt;
  double cx = s0.x - x_guide, dx = 0, cz = s0.z, dz = 0;

  double worst_excess = 0, worst_discrete = 0, worst_py = 0;
  double energy_early = 0, energy_late = 0;
  for (int n = 1; n <= steps_per_orbit * orbits; ++n) {
    sim.advance();
    const ParticleStore& p = sim.particles();
    const double t = sim.time();
    if (n == 1) {
      dx = (p.position[0][0] - x_guide - cx * std::cos(theta)) / std::sin(theta);
      dz = (p.position[2][0] - cz * std::cos(theta)) / std::sin(theta);
    }
    const State6 a = hill_solution(s0, omega, t);
    // Second-order phase error of the scheme plus its O((Omega dt)^2) amplitude distortion.
    const double phase = std::abs(frequency_error) * t + 0.25 * std::pow(omega * dt, 2);
    const double bound_x = 1.05 * amplitude_x * phase + 1e-9;
    const double bound_y = 2.1 * amplitude_x * phase + 1e-9 * (1 + std::abs(a.y));
    const double bound_z = 1.05 * amplitude_z * phase + 1e-9;
    worst_excess = std::max({worst_excess, std::abs(p.position[0][0] - a.x) / bound_x,
                             std::abs(p.position[1][0] - a.y) / bound_y,
                             std::abs(p.position[2][0] - a.z) / bound_z});
    const double xd = x_guide + cx * std::cos(n * theta) + dx * std::sin(n * theta);
    const double zd = cz * std::cos(n * theta) + dz * std::sin(n * theta);
    worst_discrete = std::max({worst_discrete, std::abs(p.position[0][0] - xd) / amplitude_x,
                               std::abs(p.position[2][0] - zd) / amplitude_z});
    worst_py = std::max(worst_py, std::abs(p.momentum_y[0] - py0));
    const double de = std::abs(jacobi_energy(p, omega) - e0);
    const double orbit = t / scene.orbital_period();
    if (orbit >= 10 && orbit < 20) energy_early = std::max(energy_early, de);
    if (orbit >= 90) energy_late = std::max(energy_late, de);
  }
  EXPECT_LE(worst_excess, 1.0) << "error beyond the scheme's phase error";
  // The positions are the Stormer-Verlet solution to round-off: 10^4 steps of ~eps each.
  EXPECT_LT(worst_discrete, 1e4 * 16 * eps);
  // P_y: no azimuthal force, so only round-off of P_y = v_y + 2 Omega x each step.
  EXPECT_LT(worst_py,
            1e4 * 4 * eps * (std::abs(py0) + 2 * omega * (std::abs(x_guide) + amplitude_x)));
  // E_J: bounded at O((Omega dt)^2) of the epicyclic energy, and no secular growth.
  const double epicyclic_energy =
      0.5 * omega * omega * (amplitude_x * amplitude_x + amplitude_z * amplitude_z);
  EXPECT_LT(energy_early, std::pow(omega * dt, 2) * epicyclic_energy);
  EXPECT_LT(energy_late, 1.05 * energy_early + 1e3 * eps * std::abs(e0));
  EXPECT_GT(energy_early, 0.0);
}

TEST_F(Epicycles, CrossingTheShearedBoundaryKeepsTheGuidingCentre) {
  if (comm.size() != 1) GTEST_SKIP() << "single-particle test";
  const int steps_per_orbit = 200, orbits = 20;
  const double lx = 100, ly = 300;
  const Scene scene = patch_scene(lx, ly, steps_per_orbit);
  const double omega = scene.omega;
  // Guiding centre at x = 46 m with a 10 m epicycle: crosses x = +lx/2 twice an orbit, and the
  // 3/2 Omega x drift carries it through the azimuthal boundary too.
  const double x_guide = 46.0, amplitude = 10.0;
  const State6 s0{x_guide, 0.0, 0.0, amplitude * omega, -1.5 * omega * x_guide, 0.0};
  Simulation sim(scene, comm, one_particle(s0, omega), 1, 0.0, 0);
  sim.rebalance();
  const ShearedBoundary boundary(scene);
  const double frequency_error = leapfrog_frequency(omega, scene.dt) - omega;

  int box = 0, box_changes = 0;
  double worst_guide = 0, worst_excess = 0;
  for (int n = 1; n <= steps_per_orbit * orbits; ++n) {
    sim.advance();
    const ParticleStore& p = sim.particles();
    const double t = sim.time();
    ASSERT_GE(p.position[0][0], -0.5 * lx);
    ASSERT_LT(p.position[0][0], 0.5 * lx);
    ASSERT_GE(p.position[1][0], -0.5 * ly);
    ASSERT_LT(p.position[1][0], 0.5 * ly);
    // Each radial wrap moves P_y by -/+ Omega lx / 2, i.e. the guiding centre by exactly one box.
    const double shift = (x_guide - 2 * p.momentum_y[0] / omega) / lx;
    const int k = static_cast<int>(std::lround(shift));
    worst_guide = std::max(worst_guide, std::abs(shift - k) * lx);
    if (k != box) ++box_changes;
    box = k;
    // Unwrapped, the particle is on its analytic epicycle: image of box k at (x + k lx, y - k
    // s(t)).
    const State6 a = hill_solution(s0, omega, t);
    const double xu = p.position[0][0] + k * lx;
    double dy = std::remainder(p.position[1][0] - k * boundary.shear_offset(t) - a.y, ly);
    const double phase = std::abs(frequency_error) * t + 0.25 * std::pow(omega * scene.dt, 2);
    const double vyu = p.velocity[1][0] - k * boundary.shear_speed();
    worst_excess = std::max({worst_excess, std::abs(xu - a.x) / (1.05 * amplitude * phase + 1e-8),
                             std::abs(dy) / (2.1 * amplitude * phase + 1e-8 * (1 + std::abs(a.y))),
                             std::abs(vyu - a.vy) / (2.1 * amplitude * omega * phase + 1e-10)});
  }
  EXPECT_GT(box_changes, 2 * orbits - 2) << "the epicycle should cross the boundary twice an orbit";
  EXPECT_LT(worst_guide, 1e-9 * lx);
  EXPECT_LE(worst_excess, 1.0);
}

// A constant force through the module hook: P_y changes only through F_y (P_y = P_y0 + F_y t).
class ConstantForce : public ForceModule {
 public:
  ConstantForce(double ax, double ay) : ax_(ax), ay_(ay) {}
  std::string name() const override { return "constant"; }
  void add_accelerations(const ParticleStore& p, double, AccelerationField& f) override {
    for (std::size_t i = 0; i < p.size(); ++i) {
      f.a[0][i] += ax_;
      f.a[1][i] += ay_;
    }
  }

 private:
  double ax_, ay_;
};

TEST_F(Epicycles, CanonicalMomentumChangesOnlyThroughTheAzimuthalForce) {
  if (comm.size() != 1) GTEST_SKIP() << "single-particle test";
  const Scene scene = patch_scene(1e5, 1e5, 100);
  const double omega = scene.omega, ay = 1e-7;
  const State6 s0{5.0, 0.0, 0.0, 0.0, -1.5 * omega * 5.0, 0.0};
  Simulation sim(scene, comm, one_particle(s0, omega), 1, 0.0, 0);
  sim.add_force(std::make_unique<ConstantForce>(3e-7, ay));
  sim.rebalance();
  const double py0 = s0.vy + 2 * omega * s0.x;
  double worst = 0;
  for (int n = 1; n <= 1000; ++n) {
    sim.advance();
    worst = std::max(worst, std::abs(sim.particles().momentum_y[0] - (py0 + ay * sim.time())));
    // The stored P_y is consistent with the physical velocity at every step boundary.
    ASSERT_NEAR(sim.particles().momentum_y[0],
                sim.particles().velocity[1][0] + 2 * omega * sim.particles().position[0][0],
                1e3 * eps * (std::abs(py0) + ay * sim.time() + 1));
  }
  EXPECT_LT(worst, 1e3 * 4 * eps * (std::abs(py0) + ay * sim.time() + 2 * omega * 10));
}

TEST_F(Epicycles, InertialFrameIsExactForConstantForce) {
  if (comm.size() != 1) GTEST_SKIP() << "single-particle test";
  config::Params p = config::Params::defaults();
  p.set("scene.frame", std::string("inertial"));
  Scene scene = Scene::from(p);
  const State6 s0{1.0, 2.0, 3.0, 0.1, -0.2, 0.05};
  Simulation sim(scene, comm, one_particle(s0, 0.0), 1, 0.0, 0);
  const double a[3] = {1e-4, -2e-4, 3e-5};
  sim.add_force(std::make_unique<ConstantForce>(a[0], a[1]));
  sim.rebalance();
  for (int n = 0; n < 200; ++n) sim.advance();
  const double t = sim.time();
  // Leapfrog integrates a constant force exactly: x = x0 + v0 t + a t^2 / 2.
  EXPECT_NEAR(sim.particles().position[0][0], s0.x + s0.vx * t + 0.5 * a[0] * t * t,
              1e-12 * (1 + a[0] * t * t));
  EXPECT_NEAR(sim.particles().position[1][0], s0.y + s0.vy * t + 0.5 * a[1] * t * t,
              1e-12 * (1 + std::abs(a[1]) * t * t));
  EXPECT_NEAR(sim.particles().position[2][0], s0.z + s0.vz * t, 1e-12 * (1 + t));
  EXPECT_NEAR(sim.particles().velocity[0][0], s0.vx + a[0] * t, 1e-14 * (1 + t));
}

}  // namespace
}  // namespace ringpatch
