// tests/physics/test_granular.cpp — hard-sphere collisions through the whole step (Simulation +
// Collisions) against answers written down elsewhere, on 1 and 2 ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "tools/sphere_record.hpp"

// The cases:
//  1. the homogeneous cooling of a 2-D granular gas (Haff 1983) at the rate of Enskog's kinetic
//     theory of hard discs, and its collision frequency;
//  2. Newton's cradle: an elastic chain passes the striker's momentum to the last sphere, an
//     inelastic one loses exactly the sum of its per-collision losses and ends where a 1-D
//     reference computation of the same binary collisions ends;
//  3. a non-gravitating A-ring patch with the Borderies et al. (1984) law settles to a steady
//     velocity dispersion of order Omega R that satisfies the vertical virial theorem (with the
//     collisional pressure), with the epicyclic-like anisotropy of a sheared sheet.
// Every test prints its figures on rank 0 (the test main silences the other ranks' gtest output).
namespace ringpatch::collide {
namespace {

constexpr double pi = constants::pi;

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

double to_double(std::uint64_t n) {
  return static_cast<double>(n);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// P_y = v_y without Hill terms (the patch test uses the generator's).
ParticleRecord sphere(std::uint64_t id, double mass, double radius, double x, double y, double z,
                      double vx, double vy, double vz) {
  return testing::particle(id, mass, radius, {x, y, z}, {vx, vy, vz});
}

// A simulation with collisions, all particles given to rank 0 and then spread by the ORB.
struct CollisionalRun {
  std::unique_ptr<Simulation> sim;
  Collisions* collisions = nullptr;
};
CollisionalRun start(const Scene& scene, const config::Params& params, const ParticleStore& all) {
  CollisionalRun run;
  run.sim = std::make_unique<Simulation>(scene, world(), world().is_root() ? all : ParticleStore{},
                                         all.size(), 0.0, 0);
  auto module =
      std::make_unique<Collisions>(scene, world(), CollisionSettings::from(params.settings()));
  run.collisions = module.get();
  run.sim->set_drift(std::move(module));
  run.sim->rebalance();
  return run;
}

// A per-particle column gathered by id on every rank (ids are 0..N-1).
std::vector<double> by_id(const ParticleStore& p, const std::vector<double>& column,
                          std::size_t n) {
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) out[p.id[i]] = column[i];
  world().sum_in_place(out);
  return out;
}

// ------------------------------------------------------------------------------------------------
// 1. Homogeneous cooling of a 2-D gas of hard discs (Haff's law).
//
// Equal spheres (radius R, mass m) with z = 0 and v_z = 0 in the periodic frame (no Hill terms,
// no z boundary) stay in the plane (every contact normal has n_z = 0), so they collide as hard
// discs of diameter sigma = 2R. With T = <|v|^2>/2 per unit mass (per degree of freedom), n the
// number per area and phi = n pi sigma^2 / 4 the area fraction:
//  * Enskog collision frequency per particle: the relative velocity g of a Maxwellian pair has
//    <|g|> = sqrt(pi T) (2-D Rayleigh of variance 2T per component); a disc sweeps a band of
//    width 2 sigma; contacts are enhanced by the pair correlation at contact g(sigma):
//        omega = 2 n sigma g(sigma) sqrt(pi T),  g(sigma) = (1 - 7 phi / 16) / (1 - phi)^2
//    (Henderson 1975; accurate to < 0.5% at phi = 0.05).
//  * Collision-weighted normal speed: rate ~ |g| cos(theta) over theta in (-pi/2, pi/2), so
//    <u_n^2>_coll = (int cos^3 / int cos) <g^3>/<g> = (2/3)(6 T) = 4 T; likewise
//    <u_n^4>_coll = (8/15)(60 T^2) = 32 T^2.
//  * Each collision loses (1/2)(m/2)(1 - eps^2) u_n^2, on average m (1 - eps^2) T; there are
//    N omega / 2 per unit time and the energy is N m T, so dT/dt = -(1 - eps^2) omega T / 2.
//    With omega ~ sqrt(T): d(T^-1/2)/dt = (1 - eps^2) n sigma g sqrt(pi) / 2 (a constant), i.e.
//        T(t) = T0 / (1 + t/tau)^2,  tau = 4 / ((1 - eps^2) omega(T0))        (Haff 1983).
// Statistics: the energy lost in one collision is a fraction (1 - eps^2) u_n^2 / (4 N T) of the
// total, of mean (1 - eps^2)/N and (from <u_n^4> = 32 T^2) standard deviation (1 - eps^2)/N; so
// after N_c collisions ln T has wandered by sd (1 - eps^2) sqrt(N_c)/N about its mean path (and
// T^-1/2 by half that, relatively) — about 1.2% of T^-1/2 for N = 1000 at T0/T = 25.
// Clustering: a shear (vortex) mode of wavenumber k decays as exp(-nu k^2 t) while the thermal
// speed decays as exp(-zeta t / 2) (zeta = (1 - eps^2) omega / 2, the cooling rate), so it grows
// relative to the thermal motion when nu k^2 < zeta / 2, with nu = f_nu sqrt(T/pi) / (2 n sigma)
// the kinematic shear viscosity of hard discs (Chapman-Enskog; Enskog factor f_nu = 1/g + 2 phi +
// (1 + 8/pi) phi^2 g ~ 1.03 here). The criterion does not depend on T: the box of side L is
// stable while L / L_c = sqrt(N phi g (1 - eps^2) / f_nu) / pi < 1 (its longest mode has
// k = 2 pi / L). N = 1000 at phi = 0.05, the most stable choice in the ranges asked for, gives
// L / L_c = 1.0: the longest mode is marginal, and the run stops at T0/T = 25 (t = 4 tau). The
// test also measures it: the mean-flow energy on a 4 x 4 grid and the density variance of the
// cells must stay near their thermal levels (clustering would raise them by an order of
// magnitude).
struct CoolingRun {
  std::vector<double> temperature;        // after each step; [0] initial
  std::vector<std::uint64_t> collisions;  // in each step
  double max_flow_fraction = 0, max_density_index = 0, max_momentum = 0;
  double max_out_of_plane = 0;
  std::uint64_t overlaps = 0;
  double seconds = 0;
  // From the collision log: sum over collisions of u_n^2 / (4 T) (T of the step), their number,
  // and the sum of the losses (1/2)(m/2)(1 - eps^2) u_n^2 against the drop of the kinetic energy.
  double normal_sum = 0, logged = 0, logged_loss = 0, energy_drop = 0;
};

constexpr int cooling_particles = 1000;
constexpr double cooling_phi = 0.05, cooling_eps = 0.9, cooling_radius = 1.0, cooling_t0 = 1e-6;
constexpr double cooling_dt = 200.0;  // s: <|v|> dt = 0.125 sigma at T0, 0.025 sigma at the end
constexpr int flow_cells = 4;         // coarse-graining of the mean flow (4 x 4 cells)

double cooling_box() {
  return std::sqrt(cooling_particles * pi * cooling_radius * cooling_radius / cooling_phi);
}
double contact_value(double phi) {
  return (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi));
}
double enskog_frequency(double temperature) {
  const double l = cooling_box(), n = cooling_particles / (l * l), sigma = 2 * cooling_radius;
  return 2 * n * sigma * contact_value(cooling_phi) * std::sqrt(pi * temperature);
}
double haff_time() {
  return 4 / ((1 - cooling_eps * cooling_eps) * enskog_frequency(cooling_t0));
}

// Uniform non-overlapping discs, Maxwellian velocities with zero total momentum, T = T0 exactly.
ParticleStore cooling_gas(std::uint64_t seed) {
  const double l = cooling_box(), sigma = 2 * cooling_radius;
  Random rng(seed);
  auto gaussian = [&rng] {
    const double u = 1 - rng.uniform(), w = rng.uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(constants::two_pi * w);
  };
  ParticleStore p;
  while (p.size() < static_cast<std::size_t>(cooling_particles)) {
    const double x = rng.uniform(-0.5 * l, 0.5 * l), y = rng.uniform(-0.5 * l, 0.5 * l);
    bool free = true;
    for (std::size_t j = 0; j < p.size() && free; ++j) {
      const double dx = std::remainder(x - p.position[0][j], l),
                   dy = std::remainder(y - p.position[1][j], l);
      free = dx * dx + dy * dy > sigma * sigma * (1 + 1e-9);
    }
    if (!free) continue;
    const double vx = gaussian(), vy = gaussian();  // in this order (not as two arguments)
    p.append(sphere(p.size(), 1.0, cooling_radius, x, y, 0.0, vx, vy, 0.0));
  }
  const double n = to_double(p.size());
  double mean[2] = {0, 0}, squares = 0;
  for (int k = 0; k < 2; ++k)
    for (double v : p.velocity[k]) mean[k] += v / n;
  for (int k = 0; k < 2; ++k)
    for (double& v : p.velocity[k]) {
      v -= mean[k];
      squares += v * v;
    }
  const double scale = std::sqrt(2 * cooling_t0 * n / squares);
  for (int k = 0; k < 2; ++k)
    for (double& v : p.velocity[k]) v *= scale;
  p.momentum_y = p.velocity[1];
  return p;
}

double gas_temperature(const ParticleStore& p) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) sum += p.velocity[k][i] * p.velocity[k][i];
  return world().sum(sum) / (2.0 * cooling_particles);
}

// Collective. The kinetic energy of the mean flow of flow_cells^2 cells over the total (thermal
// level (cells - 1)/N for independent velocities) and the variance over the mean of the cell
// counts (about 1 for a homogeneous gas; O(10) or more once clusters form).
std::pair<double, double> flow_and_density(const ParticleStore& p, double l) {
  constexpr int c = flow_cells;
  std::vector<double> cells(3 * c * c, 0.0);
  double energy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int ix = std::clamp(static_cast<int>((p.position[0][i] / l + 0.5) * c), 0, c - 1);
    const int iy = std::clamp(static_cast<int>((p.position[1][i] / l + 0.5) * c), 0, c - 1);
    const auto k = static_cast<std::size_t>(3 * (ix * c + iy));
    cells[k] += 1;
    cells[k + 1] += p.velocity[0][i];
    cells[k + 2] += p.velocity[1][i];
    energy += 0.5 * (p.velocity[0][i] * p.velocity[0][i] + p.velocity[1][i] * p.velocity[1][i]);
  }
  world().sum_in_place(cells);
  energy = world().sum(energy);
  const double mean_count = to_double(cooling_particles) / (c * c);
  double flow = 0, variance = 0;
  for (std::size_t k = 0; k < cells.size(); k += 3) {
    if (cells[k] > 0)
      flow += 0.5 * (cells[k + 1] * cells[k + 1] + cells[k + 2] * cells[k + 2]) / cells[k];
    variance += (cells[k] - mean_count) * (cells[k] - mean_count) / (c * c);
  }
  return {flow / energy, variance / mean_count};
}

CoolingRun cool(std::uint64_t seed) {
  const double l = cooling_box();
  char toml[512];
  std::snprintf(
      toml, sizeof toml,
      "[scene]\nframe = \"periodic\"\n[patch]\nlx = %.17g\nly = %.17g\n[run]\ndt = %.17g\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = %.17g\n"
      "eps_t = 1.0\n[output]\ncollision_log = true\n",
      l, l, cooling_dt, cooling_eps);
  const auto params = config::Params::parse(toml, "test_granular");
  const Scene scene = Scene::from(params);
  CollisionalRun run = start(scene, params, cooling_gas(seed));
  Simulation& sim = *run.sim;
  const auto steps = static_cast<std::size_t>(std::ceil(4 * haff_time() / cooling_dt));
  CoolingRun out;
  out.temperature.push_back(gas_temperature(sim.particles()));
  const auto start_clock = std::chrono::steady_clock::now();
  for (std::size_t s = 0; s < steps; ++s) {
    const StepStats stats = sim.advance();
    out.collisions.push_back(stats.collisions);
    out.overlaps += stats.overlaps;
    out.temperature.push_back(gas_temperature(sim.particles()));
    const double step_temperature = std::sqrt(out.temperature[s] * out.temperature[s + 1]);
    for (const LoggedCollision& e : run.collisions->take_log()) {
      const double un2 = e.normal_speed * e.normal_speed;
      out.normal_sum += un2 / (4 * step_temperature);
      out.logged += 1;
      out.logged_loss += 0.25 * (1 - cooling_eps * cooling_eps) * un2;  // m = 1
    }
    if (s % 50 == 49 || s + 1 == steps) {
      const ParticleStore& p = sim.particles();
      const auto [flow, density] = flow_and_density(p, l);
      out.max_flow_fraction = std::max(out.max_flow_fraction, flow);
      out.max_density_index = std::max(out.max_density_index, density);
      double momentum[2] = {0, 0}, off_plane = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        momentum[0] += p.mass[i] * p.velocity[0][i];
        momentum[1] += p.mass[i] * p.velocity[1][i];
        off_plane = std::max({off_plane, std::abs(p.position[2][i]), std::abs(p.velocity[2][i])});
      }
      out.max_momentum = std::max(out.max_momentum,
                                  std::hypot(world().sum(momentum[0]), world().sum(momentum[1])));
      out.max_out_of_plane = std::max(out.max_out_of_plane, world().max(off_plane));
    }
  }
  out.seconds = seconds_since(start_clock);
  out.normal_sum = world().sum(out.normal_sum);
  out.logged = world().sum(out.logged);
  out.logged_loss = world().sum(out.logged_loss);
  out.energy_drop =
      to_double(cooling_particles) * (out.temperature.front() - out.temperature.back());
  return out;
}

TEST(Granular, HomogeneousCoolingFollowsHaffsLawAtTheEnskogRate) {
  // Two independent gases (seeds 1 and 2): the ensemble halves the variance of the random walk.
  const std::vector<std::uint64_t> seeds{1, 2};
  std::vector<CoolingRun> runs;
  for (std::uint64_t seed : seeds) runs.push_back(cool(seed));
  const double m = to_double(seeds.size()), n_particles = cooling_particles;
  const double tau = haff_time(), loss = 1 - cooling_eps * cooling_eps, dt = cooling_dt;
  const std::size_t steps = runs[0].collisions.size();
  auto mean_temperature = [&](std::size_t s) {
    double sum = 0;
    for (const CoolingRun& r : runs) sum += r.temperature[s] / m;
    return sum;
  };

  // (a, b) Least-squares line u = a + b t through u = T^-1/2 of the ensemble every 10 steps.
  std::vector<double> t, u;
  for (std::size_t s = 0; s <= steps; s += 10) {
    t.push_back(to_double(s) * dt);
    u.push_back(1 / std::sqrt(mean_temperature(s)));
  }
  const double k = to_double(t.size());
  double st = 0, su = 0, stt = 0, stu = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    su += u[i];
    stt += t[i] * t[i];
    stu += t[i] * u[i];
  }
  const double slope = (k * stu - st * su) / (k * stt - st * st), intercept = (su - slope * st) / k;
  const double u0 = 1 / std::sqrt(cooling_t0), enskog_slope = 1 / (tau * std::sqrt(cooling_t0));
  double collisions_per_run = 0;
  for (const CoolingRun& r : runs)
    for (std::uint64_t c : r.collisions) collisions_per_run += to_double(c) / m;
  // The random walk of T^-1/2 at the end of the run (relative), from the derivation above.
  const double walk = loss * std::sqrt(collisions_per_run / m) / (2 * n_particles);
  double worst_residual = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    worst_residual = std::max(
        worst_residual, std::abs(u[i] - (intercept + slope * t[i])) / (intercept + slope * t[i]));
  const double u_end = u.back();
  // Error of the slope: at most the end point's wander over the rise of u (the fit averages it
  // down), about 1.1% for two gases. Systematics 3%: Henderson's g(sigma) (< 0.5%), the
  // non-Maxwellian cooling state (Sonine a2 = -0.012 for eps = 0.9 in 2-D, van Noije & Ernst
  // 1998: cooling rate x (1 + 3 a2/16), 0.2%), and the velocity correlations of the cooling gas,
  // chiefly the kinetic energy of the marginal shear mode (L = L_c), which decays only through
  // viscosity and is counted in T (a few per cent of T at the end, see the mean-flow fraction).
  // Over 8 gases (4 pairs of seeds) tried while writing the test the slope was 2% below Enskog
  // on average, 3.2% for the worst pair: 6.3% is 3 sigma plus these systematics.
  const double slope_sigma = walk * u_end / (u_end - u0);
  const double slope_tolerance = 3 * slope_sigma + 0.03;
  const double tau_fit = intercept / slope;

  const double final_ratio = cooling_t0 / mean_temperature(steps);
  const double g = contact_value(cooling_phi);
  const double viscosity_factor =
      1 / g + 2 * cooling_phi + (1 + 8 / pi) * cooling_phi * cooling_phi * g;
  const double box_over_critical =
      std::sqrt(n_particles * cooling_phi * g * loss / viscosity_factor) / pi;
  const double thermal_flow = (flow_cells * flow_cells - 1) / n_particles;
  double max_flow = 0, max_density = 0, max_momentum = 0, off_plane = 0, seconds = 0;
  std::uint64_t overlaps = 0;
  for (const CoolingRun& r : runs) {
    max_flow = std::max(max_flow, r.max_flow_fraction);
    max_density = std::max(max_density, r.max_density_index);
    max_momentum = std::max(max_momentum, r.max_momentum);
    off_plane = std::max(off_plane, r.max_out_of_plane);
    overlaps += r.overlaps;
    seconds += r.seconds;
  }
  if (world().is_root()) {
    std::printf(
        "[Haff] N = %d discs x %zu gases, phi = %.2f, eps = %.2f, g(sigma) = %.4f, "
        "tau_Enskog = %.4g s, dt = %.0f s (<|v|> dt = %.3f sigma at T0), %zu steps, "
        "%.1f s\n",
        cooling_particles, runs.size(), cooling_phi, cooling_eps, g, tau, dt,
        std::sqrt(pi * cooling_t0 / 2) * dt / (2 * cooling_radius), steps, seconds);
    std::printf(
        "[Haff] L/L_c (shear mode) = %.2f; max mean-flow energy fraction %.4f (thermal "
        "level %.4f); max cell-count variance/mean %.2f\n",
        box_over_critical, max_flow, thermal_flow, max_density);
    std::printf("[Haff]   t/tau   T0/T   sqrt(T0/T)   Haff 1+t/tau\n");
    for (std::size_t s = 0; s <= steps; s += steps / 8) {
      const double ratio = cooling_t0 / mean_temperature(s);
      std::printf("[Haff]   %5.2f  %6.2f   %8.4f     %8.4f\n", to_double(s) * dt / tau, ratio,
                  std::sqrt(ratio), 1 + to_double(s) * dt / tau);
    }
    std::printf(
        "[Haff] T dropped by %.1f; fitted tau/tau_Enskog = %.4f, slope/Enskog = %.4f "
        "(tolerance %.4f: 3 x %.4f statistical + 0.03); worst |residual| of the line "
        "%.4f (bound %.4f = 4 x random walk %.4f)\n",
        final_ratio, tau_fit / tau, slope / enskog_slope, slope_tolerance, slope_sigma,
        worst_residual, 4 * walk, walk);
  }
  // The run spans the range asked for, and the gas stayed a homogeneous 2-D gas.
  EXPECT_GT(final_ratio, 10.0);
  EXPECT_LT(final_ratio, 30.0);
  EXPECT_LT(box_over_critical, 1.1);
  EXPECT_LT(max_flow, 5 * thermal_flow)
      << "a mean flow (vortex) grew: the cooling is not homogeneous";
  EXPECT_LT(max_density, 4.0) << "clusters formed";  // chi^2_15/15 > 4 has probability ~1e-7
  EXPECT_EQ(off_plane, 0.0) << "contact normals in the plane must keep z = v_z = 0 exactly";
  EXPECT_EQ(overlaps, 0u) << "hard discs overlapped at the end of a step";
  EXPECT_LT(max_momentum, 1e-12 * n_particles * std::sqrt(2 * cooling_t0));
  // (a) Haff: T^-1/2 is linear in t.
  EXPECT_LT(worst_residual, 4 * walk);
  // (b) at Enskog's rate.
  EXPECT_NEAR(slope / enskog_slope, 1.0, slope_tolerance);
  EXPECT_NEAR(tau_fit / tau, 1.0, slope_tolerance);

  // (c) Collisions in each quarter of the run against omega(T) integrated over the measured T(t)
  // (independent of the cooling law). Poisson statistics; systematics 1.5%: for elastic discs in
  // equilibrium omega = 2 n sigma g(sigma) sqrt(pi T) is exact given the contact value (Henderson
  // < 0.5% here), the Sonine correction changes it by (1 - a2/16) (0.1%), and the mean-flow
  // energy counted in T (up to a few % of T, so ~1% in sqrt(T)).
  for (int window = 0; window < 4; ++window) {
    double measured = 0, predicted = 0;
    for (const CoolingRun& r : runs)
      for (std::size_t s = 0; s < steps; ++s) {
        const double time = to_double(s) * dt;
        if (time < window * tau || time >= (window + 1) * tau) continue;
        measured += to_double(r.collisions[s]);
        predicted += 0.5 * n_particles *
                     enskog_frequency(std::sqrt(r.temperature[s] * r.temperature[s + 1])) * dt;
      }
    const double tolerance = 3 / std::sqrt(predicted) + 0.015;
    if (world().is_root())
      std::printf(
          "[Haff] collisions in t/tau [%d, %d): %.0f measured, %.1f Enskog, ratio %.4f "
          "(tolerance %.4f)\n",
          window, window + 1, measured, predicted, measured / predicted, tolerance);
    EXPECT_NEAR(measured / predicted, 1.0, tolerance) << "window " << window;
  }

  // The logged collisions: every one of them counted, the collision-weighted <u_n^2> = 4 T of the
  // derivation (sd of u_n^2/(4T) is 1 per collision, so 1/sqrt(N_c) for the mean; systematics
  // 2%: the mean-flow energy counted in T, and the Sonine correction, O(a2) = 1%), and the kinetic
  // energy lost equal to the sum of the per-collision losses (1/2) mu (1 - eps^2) u_n^2, to the
  // round-off of ~10^4 terms (each known to ~1e-15 of the energy).
  double normal_sum = 0, logged = 0, counted = 0;
  for (const CoolingRun& r : runs) {
    normal_sum += r.normal_sum;
    logged += r.logged;
    for (std::uint64_t c : r.collisions) counted += to_double(c);
  }
  const double normal_ratio = normal_sum / logged;
  const double normal_tolerance = 3 / std::sqrt(logged) + 0.02;
  if (world().is_root())
    std::printf(
        "[Haff] %.0f collisions logged (%.0f counted): <u_n^2>/(4T) = %.4f (tolerance "
        "%.4f); energy lost / logged losses - 1 = %.3g, %.3g\n",
        logged, counted, normal_ratio, normal_tolerance,
        runs[0].energy_drop / runs[0].logged_loss - 1,
        runs[1].energy_drop / runs[1].logged_loss - 1);
  EXPECT_EQ(logged, counted);
  EXPECT_NEAR(normal_ratio, 1.0, normal_tolerance);
  for (const CoolingRun& r : runs) EXPECT_NEAR(r.energy_drop / r.logged_loss, 1.0, 1e-10);
}

// ------------------------------------------------------------------------------------------------
// 2. Newton's cradle. Five equal spheres (R = 1 m, m = 1 kg) in a line along x, at rest, touching
// or 1e-9 R apart, and a sixth (the striker, id 0) hitting the first head-on at v. All centres are
// on the x axis, so every contact normal is exactly (1, 0, 0) and the equal-mass bounce
// v1' = v1 + (1 + eps)(v2 - v1)/2, v2' = v2 - (1 + eps)(v2 - v1)/2 is evaluated to round-off: with
// eps = 1 the velocities are exchanged exactly, so the striker and the line end at rest and the
// last sphere leaves with v. With eps < 1 the chain is a sequence of binary collisions, which the
// reference below replays in 1-D (next contact = earliest approaching neighbour pair): the same
// number of collisions, the same final velocities, momentum exactly conserved, and a kinetic
// energy loss equal to the sum over the logged collisions of (1/2) mu (1 - eps^2) u_n^2, mu = m/2.
// (eps = 0.9 keeps 6 spheres far from 1-D inelastic collapse, which needs N (1 - eps) of order
// unity or more: ~10-30 spheres at eps = 0.9; Bernu & Mazighi 1990, McNamara & Young 1992.)
// The line crosses the rank boundary on 2 ranks, and in the periodic case also the x seam of the
// box (through periodic images).
struct CradleCase {
  const char* label;
  const char* frame;
  double gap;    // between the spheres of the line, m
  double eps;    // constant normal restitution
  double first;  // x of the first sphere of the line
};
constexpr double cradle_speed = 1e-3, cradle_box = 20.0;
constexpr std::size_t cradle_spheres = 6;

std::vector<double> cradle_positions(const CradleCase& c) {
  std::vector<double> x(cradle_spheres);
  x[0] = c.first - 2.5;  // the striker, 0.5 m from the first sphere
  for (std::size_t i = 1; i < cradle_spheres; ++i)
    x[i] = c.first + to_double(i - 1) * (2.0 + c.gap);
  return x;
}

// 1-D replay of the binary collisions: final velocities, and the number of collisions.
std::pair<std::vector<double>, int> reference_chain(const CradleCase& c) {
  std::vector<double> x = cradle_positions(c), v(cradle_spheres, 0.0);
  v[0] = cradle_speed;
  int collisions = 0;
  for (;;) {
    double next = std::numeric_limits<double>::infinity();
    std::size_t pair = 0;
    for (std::size_t i = 0; i + 1 < cradle_spheres; ++i)
      if (v[i] > v[i + 1]) {
        const double when = std::max(0.0, (x[i + 1] - x[i] - 2.0) / (v[i] - v[i + 1]));
        if (when < next) {
          next = when;
          pair = i;
        }
      }
    if (next == std::numeric_limits<double>::infinity()) break;
    for (std::size_t i = 0; i < cradle_spheres; ++i) x[i] += v[i] * next;
    const double du = 0.5 * (1 + c.eps) * (v[pair + 1] - v[pair]);
    v[pair] += du;
    v[pair + 1] -= du;
    ++collisions;
  }
  return {v, collisions};
}

struct CradleOutcome {
  std::vector<double> vx, vy, vz, spin;  // by id; spin: largest |component|
  std::uint64_t collisions = 0, late_collisions = 0;
  double logged_loss = 0;  // sum over logged collisions of (1/2) mu (1 - eps^2) u_n^2
};

CradleOutcome run_cradle(const CradleCase& c) {
  char toml[512];
  std::snprintf(toml, sizeof toml,
                "[scene]\nframe = \"%s\"\n[patch]\nlx = %.17g\nly = %.17g\n[run]\ndt = 100.0\n"
                "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = %.17g\n"
                "[output]\ncollision_log = true\n",
                c.frame, cradle_box, cradle_box, c.eps);
  const auto params = config::Params::parse(toml, "test_granular");
  const Scene scene = Scene::from(params);
  const bool periodic = scene.has_boundaries();
  ParticleStore all;
  const std::vector<double> x = cradle_positions(c);
  for (std::size_t i = 0; i < cradle_spheres; ++i) {
    // In the periodic box the line is wrapped into [-L/2, L/2): it continues through the seam.
    const double xi = periodic ? x[i] - cradle_box * std::floor(x[i] / cradle_box + 0.5) : x[i];
    all.append(sphere(i, 1.0, 1.0, xi, 0.0, 0.0, i == 0 ? cradle_speed : 0.0, 0.0, 0.0));
  }
  CollisionalRun run = start(scene, params, all);
  CradleOutcome out;
  const double mu = 0.5;
  for (int step = 0; step < 20; ++step) {  // the chain runs at t = 500 s; 2000 s in all
    const StepStats stats = run.sim->advance();
    out.collisions += stats.collisions;
    if (step >= 10) out.late_collisions += stats.collisions;
    for (const LoggedCollision& e : run.collisions->take_log())
      out.logged_loss += 0.5 * mu * (1 - c.eps * c.eps) * e.normal_speed * e.normal_speed;
  }
  out.logged_loss = world().sum(out.logged_loss);
  const ParticleStore& p = run.sim->particles();
  out.vx = by_id(p, p.velocity[0], cradle_spheres);
  out.vy = by_id(p, p.velocity[1], cradle_spheres);
  out.vz = by_id(p, p.velocity[2], cradle_spheres);
  std::vector<double> spin(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    spin[i] = std::max({std::abs(p.spin[0][i]), std::abs(p.spin[1][i]), std::abs(p.spin[2][i])});
  out.spin = by_id(p, spin, cradle_spheres);
  return out;
}

double kinetic_energy(const CradleOutcome& o) {
  double e = 0;
  for (std::size_t i = 0; i < cradle_spheres; ++i)
    e += 0.5 * (o.vx[i] * o.vx[i] + o.vy[i] * o.vy[i] + o.vz[i] * o.vz[i]);
  return e;
}
double momentum_x(const CradleOutcome& o) {
  double p = 0;
  for (double v : o.vx) p += v;
  return p;
}

void print_cradle(const CradleCase& c, const CradleOutcome& o) {
  if (!world().is_root()) return;
  std::printf("[cradle] %s, eps %.2f: %llu collisions; v/v0 =", c.label, c.eps,
              static_cast<unsigned long long>(o.collisions));
  for (double v : o.vx) std::printf(" %.15g", v / cradle_speed);
  std::printf("\n[cradle]   momentum error %.3g, energy E/E0 = %.15f, logged loss/E0 = %.15f\n",
              momentum_x(o) / cradle_speed - 1,
              kinetic_energy(o) / (0.5 * cradle_speed * cradle_speed),
              o.logged_loss / (0.5 * cradle_speed * cradle_speed));
}

TEST(Granular, ElasticNewtonsCradlePassesTheStrikersMomentumToTheLastSphere) {
  const CradleCase cases[] = {
      {"touching, inertial frame", "inertial", 0.0, 1.0, -4.0},
      // x = -4.1 + 2k is not representable: neighbours touch or overlap by ~1e-16 m.
      {"touching to round-off, inertial frame", "inertial", 0.0, 1.0, -4.1},
      {"gaps 1e-9 R, inertial frame", "inertial", 1e-9, 1.0, -4.0},
      {"touching, across the periodic seam", "periodic", 0.0, 1.0, 6.0},
      {"gaps 1e-9 R, across the periodic seam", "periodic", 1e-9, 1.0, 6.0},
  };
  const double e0 = 0.5 * cradle_speed * cradle_speed, v = cradle_speed;
  for (const CradleCase& c : cases) {
    SCOPED_TRACE(c.label);
    const CradleOutcome o = run_cradle(c);
    print_cradle(c, o);
    EXPECT_EQ(o.collisions, 5u);
    EXPECT_NEAR(o.vx[cradle_spheres - 1], v, 1e-12 * v);
    for (std::size_t i = 0; i + 1 < cradle_spheres; ++i)
      EXPECT_LE(std::abs(o.vx[i]), 1e-12 * v) << i;
    for (std::size_t i = 0; i < cradle_spheres; ++i) {
      EXPECT_EQ(o.vy[i], 0.0);
      EXPECT_EQ(o.vz[i], 0.0);
      EXPECT_EQ(o.spin[i], 0.0);  // smooth spheres (eps_t = 1), central impacts
    }
    // Round-off of a few additions per collision.
    EXPECT_NEAR(momentum_x(o), v, 1e-14 * v);
    EXPECT_NEAR(kinetic_energy(o), e0, 1e-14 * e0);
    EXPECT_EQ(o.logged_loss, 0.0);
  }
}

TEST(Granular, InelasticNewtonsCradleLosesExactlyItsPerCollisionLosses) {
  const CradleCase cases[] = {
      {"gaps 1e-9 R, inertial frame", "inertial", 1e-9, 0.9, -4.0},
      {"gaps 1e-9 R, across the periodic seam", "periodic", 1e-9, 0.9, 6.0},
  };
  const double e0 = 0.5 * cradle_speed * cradle_speed, v = cradle_speed;
  for (const CradleCase& c : cases) {
    SCOPED_TRACE(c.label);
    const CradleOutcome o = run_cradle(c);
    const auto [reference, reference_collisions] = reference_chain(c);
    print_cradle(c, o);
    if (world().is_root()) {
      std::printf("[cradle]   1-D reference: %d collisions; v/v0 =", reference_collisions);
      for (double r : reference) std::printf(" %.15g", r / v);
      std::printf("\n");
    }
    EXPECT_EQ(o.collisions, static_cast<std::uint64_t>(reference_collisions));
    EXPECT_EQ(o.late_collisions, 0u);  // the spheres end receding from each other
    for (std::size_t i = 0; i < cradle_spheres; ++i) {
      EXPECT_NEAR(o.vx[i], reference[i], 1e-12 * v) << i;
      if (i + 1 < cradle_spheres) {
        EXPECT_LE(o.vx[i], o.vx[i + 1]) << i;
      }
      EXPECT_EQ(o.vy[i], 0.0);
      EXPECT_EQ(o.vz[i], 0.0);
    }
    EXPECT_NEAR(momentum_x(o), v, 1e-14 * v);
    const double lost = e0 - kinetic_energy(o);
    EXPECT_GT(lost, 0.0);
    EXPECT_LT(lost, e0);
    EXPECT_NEAR(lost, o.logged_loss, 1e-12 * e0);
  }
}

// ------------------------------------------------------------------------------------------------
// 3. A non-gravitating patch with the Borderies et al. (1984) restitution law (v* = 1e-5 m/s, the
// default, Perrine (2011) eq. (3.1)) settling from the code's own random initial conditions
// (Perrine (2011) §3.1: a 20 m slab, uniform velocities of +-2 Omega R, +-Omega R) at the default
// A-ring orbit. Sigma = 250 kg/m^2 of R = 1 m, 500 kg/m^3 spheres: tau_dyn = N pi R^2/(lx ly) =
// 0.375. dt = 1/100 orbit: Omega dt = 0.063 (leapfrog epicycle phase error (Omega dt)^2/24 per
// radian, 2e-4), and particles move ~0.1 R per step relative to the shear flow; the settled
// dispersion agrees with dt = 1/200 orbit within its statistics (checked while writing the test).
//
// What is written down:
//  * Vertical virial theorem. For z'' = -Omega_z^2 z plus impulses, d<z v_z>/dt = <v_z^2> -
//    Omega_z^2 <z^2> + C, with C the rate of change of <z v_z> by collisions; in a steady state
//    <z v_z> is bounded, so Omega_z^2 <z^2> = <v_z^2> + C. A collision impulse J along the line of
//    centres n (unit, from 1 to 2, |r| = 2R) changes z1 v1 + z2 v2 by (J/m) n_z (z2 - z1) =
//    (J/m) 2R n_z^2 >= 0: C is a positive collisional pressure. rms(z) Omega = rms(v_z) holds only
//    where C is negligible (a dilute, thick ring); in this ~monolayer it is not (C ~ 0.3 Omega^2
//    <z^2>), so the test checks the complete relation, with C measured step by step as the
//    difference between the actual (z v_z) and that of the collisionless leapfrog map from the same
//    start.
//  * Anisotropy. Relative to the shear flow (u = v_x, w = v_y + 3/2 Omega x) free particles obey
//    du/dt = 2 Omega w, dw/dt = -Omega u/2: epicycles with sigma_y/sigma_x = 1/2. A Krook model
//    of collisions relaxing the ellipsoid towards isotropy at rate nu gives in steady state
//    sigma_y^2/sigma_x^2 = (1/2 + q)/(2 + q), q = nu^2/(5 Omega^2): between 1/2 (nu = 0) and 1.
//    Since one collision does not isotropise a velocity, nu < omega_c (collisions per particle per
//    unit time); with the measured omega_c (~8 per orbit) that bounds the model's ratio at ~0.6.
//    Non-gravitating ring simulations (Wisdom & Tremaine 1988; Salo 1991) report ratios of this
//    kind, ~0.5-0.6 (from memory: not checked against the papers here). Asserted: 0.475 (1/2 less
//    5% for statistics) <= sigma_y/sigma_x <= 0.70 (the Krook bound plus ~20% for the nonlocal
//    stresses of a dense layer, which the model leaves out).
//  * Level. The Borderies law falls below the critical restitution of a dilute ring (~0.63,
//    Goldreich & Tremaine 1978; Spaute & Greenberg 1987) for impact speeds above 0.34 Omega R
//    (v* = 0.08 Omega R here): local viscous heating cannot hold a thick, hot layer and the ring
//    collapses to a near-monolayer whose dispersion is maintained by nonlocal (finite-size)
//    heating, the shear across a particle diameter being 3 Omega R (Araki & Tremaine 1986; Wisdom
//    & Tremaine 1988; Salo 1991 find dispersions of order Omega R in this regime). Asserted:
//    0.5 <= sigma_x/(Omega R) <= 3 and 0.5 <= rms(z)/R <= 3. For comparison the Bridges et al.
//    (1984) law (v_c = 0.63 Omega R) gives sigma_x ~ 3.2 Omega R in this patch (measured while
//    writing the test, not asserted).
struct OrbitMeans {
  double sx = 0, sy = 0, sz = 0, h = 0, vz2 = 0, z2 = 0, pressure = 0, collisions = 0;
  double deepest = 0;
  std::uint64_t overlaps = 0;
};

TEST(Granular, NonGravitatingBorderiesPatchSettlesToAVirialisedMonolayer) {
  auto params = config::Params::parse(
      "[patch]\nlx = 60.0\nly = 210.0\n[initial]\nsurface_density = 250.0\n"
      "[collisions]\nenabled = true\nrestitution = \"borderies\"\n",
      "test_granular");
  params.set("run.dt", Scene::from(params).orbital_period() / 100);
  const Scene scene = Scene::from(params);
  const ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(params));
  const std::size_t n = all.size();
  const double radius = 1.0, omega = scene.omega, omega_z2 = scene.omega_z * scene.omega_z;
  const double dt = scene.dt, h = 0.5 * dt, v_unit = omega * radius;
  const double tau_dyn = to_double(n) * pi * radius * radius / (scene.lx * scene.ly);
  CollisionalRun run = start(scene, params, all);
  Simulation& sim = *run.sim;
  constexpr int steps_per_orbit = 100, orbits = 16;
  std::vector<OrbitMeans> per_orbit(orbits);
  double virial_start = 0, virial_end = 0;  // <z v_z> at the start and end of orbits 9-16
  const auto start_clock = std::chrono::steady_clock::now();
  for (int orbit = 0; orbit < orbits; ++orbit) {
    OrbitMeans& o = per_orbit[static_cast<std::size_t>(orbit)];
    for (int step = 0; step < steps_per_orbit; ++step) {
      const std::vector<double> z0 = by_id(sim.particles(), sim.particles().position[2], n);
      const std::vector<double> w0 = by_id(sim.particles(), sim.particles().velocity[2], n);
      const StepStats stats = sim.advance();
      const ParticleStore& p = sim.particles();
      std::vector<double> sums(10, 0.0);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double vx = p.velocity[0][i], vy = p.velocity[1][i] + 1.5 * omega * p.position[0][i];
        const double vz = p.velocity[2][i], z = p.position[2][i];
        // The collisionless leapfrog map of (z, v_z) over the step.
        const double zs = z0[p.id[i]], ws = w0[p.id[i]];
        const double half = ws - h * omega_z2 * zs, z_free = zs + dt * half;
        const double w_free = half - h * omega_z2 * z_free;
        const double terms[10] = {
            vx, vy, vz, vx * vx, vy * vy, vz * vz, z, z * z, z * vz - z_free * w_free, z * vz};
        for (int k = 0; k < 10; ++k) sums[static_cast<std::size_t>(k)] += terms[k];
      }
      world().sum_in_place(sums);
      for (double& s : sums) s /= to_double(n);
      const double per = 1.0 / steps_per_orbit;
      o.sx += per * std::sqrt(sums[3] - sums[0] * sums[0]) / v_unit;
      o.sy += per * std::sqrt(sums[4] - sums[1] * sums[1]) / v_unit;
      o.sz += per * std::sqrt(sums[5] - sums[2] * sums[2]) / v_unit;
      o.h += per * std::sqrt(sums[7] - sums[6] * sums[6]) / radius;
      o.vz2 += per * sums[5];
      o.z2 += per * omega_z2 * sums[7];
      o.pressure += per * sums[8] / dt;
      o.collisions += 2.0 * to_double(stats.collisions) / to_double(n);  // per particle
      o.overlaps = std::max(o.overlaps, stats.overlaps);
      o.deepest = std::max(o.deepest, stats.deepest_overlap);
      if (orbit == orbits / 2 && step == 0)  // <z v_z> before this step
        for (std::size_t i = 0; i < n; ++i) virial_start += z0[i] * w0[i] / to_double(n);
      if (orbit == orbits - 1 && step == steps_per_orbit - 1) virial_end = sums[9];
    }
  }
  const double seconds = seconds_since(start_clock);
  if (world().is_root()) {
    std::printf(
        "[patch] N = %zu, tau_dyn = %.3f, Omega = %.5g /s, dt = %.1f s (1/%d orbit), "
        "%d orbits in %.1f s; velocities in Omega R = %.3g m/s\n",
        n, tau_dyn, omega, dt, steps_per_orbit, orbits, seconds, v_unit);
    std::printf(
        "[patch] orbit  sigma_x sigma_y sigma_z  rms(z)/R  sy/sx  coll/orbit  "
        "rms(z)W/rms(vz)  (W2z2-vz2-C)/W2z2  overlaps\n");
    for (std::size_t k = 0; k < per_orbit.size(); ++k) {
      const OrbitMeans& o = per_orbit[k];
      std::printf("[patch] %5zu  %7.3f %7.3f %7.3f  %8.3f  %5.3f  %10.2f  %15.3f  %17.4f  %llu\n",
                  k + 1, o.sx, o.sy, o.sz, o.h, o.sy / o.sx, o.collisions, std::sqrt(o.z2 / o.vz2),
                  (o.z2 - o.vz2 - o.pressure) / o.z2, static_cast<unsigned long long>(o.overlaps));
    }
  }

  // Block means and the scatter of the orbit means within a block.
  auto block = [&](std::size_t from, std::size_t to, double OrbitMeans::*field) {
    double mean = 0, square = 0;
    const double count = to_double(to - from);
    for (std::size_t k = from; k < to; ++k) mean += per_orbit[k].*field / count;
    for (std::size_t k = from; k < to; ++k)
      square += (per_orbit[k].*field - mean) * (per_orbit[k].*field - mean) / (count - 1);
    return std::pair<double, double>(mean, std::sqrt(square / count));  // mean, its error
  };
  // (1) Settled: orbits 13-16 against orbits 9-12, within 4 sigma of the difference (estimated
  // from the scatter of the four orbit means in each block) plus 1% (an estimate of a sd from
  // four values can come out small by chance; 1% is about 2x the sampling error of a four-orbit
  // mean of N = 1500 dispersions, sd ~ 1/sqrt(2 N) per collision time, ~8 collision times an
  // orbit).
  struct Named {
    const char* name;
    double OrbitMeans::*field;
  };
  for (const Named& q : {Named{"sigma_x", &OrbitMeans::sx}, Named{"sigma_y", &OrbitMeans::sy},
                         Named{"sigma_z", &OrbitMeans::sz}, Named{"rms z", &OrbitMeans::h}}) {
    const auto [early, early_error] = block(8, 12, q.field);
    const auto [late, late_error] = block(12, 16, q.field);
    const double tolerance = 4 * std::hypot(early_error, late_error) + 0.01 * late;
    if (world().is_root())
      std::printf("[patch] settled %-7s: orbits 9-12 %.4f, 13-16 %.4f (tolerance %.4f)\n", q.name,
                  early, late, tolerance);
    EXPECT_NEAR(late, early, tolerance) << q.name << " has not settled";
  }
  // Far from the start: the slab of 20 m (rms 5.8 R) has collapsed.
  EXPECT_LT(per_orbit.back().h, 0.5 * per_orbit.front().h);

  // (2) Vertical virial theorem over orbits 9-16. Tolerance 2%: the boundary term
  // (<z v_z>(end) - <z v_z>(start)) / (8 orbits), printed, is ~0.2% of Omega^2 <z^2>, and the
  // time average over step ends of the leapfrog differs from the continuous one by O((Omega dt)^2)
  // = 0.4%.
  double vz2 = 0, z2 = 0, pressure = 0, collision_rate = 0;
  for (std::size_t k = 8; k < 16; ++k) {
    vz2 += per_orbit[k].vz2 / 8;
    z2 += per_orbit[k].z2 / 8;
    pressure += per_orbit[k].pressure / 8;
    collision_rate += per_orbit[k].collisions / 8 / scene.orbital_period();
  }
  const double boundary = (virial_end - virial_start) / (8 * scene.orbital_period());
  const auto [sx, sx_error] = block(8, 16, &OrbitMeans::sx);
  const auto [sy, sy_error] = block(8, 16, &OrbitMeans::sy);
  const auto [sz, sz_error] = block(8, 16, &OrbitMeans::sz);
  const auto [rms_z, rms_z_error] = block(8, 16, &OrbitMeans::h);
  const double q = collision_rate * collision_rate / (5 * omega * omega);
  const double krook_bound = std::sqrt((0.5 + q) / (2 + q));
  unsigned long long worst_overlaps = 0;
  double deepest = 0;
  for (const OrbitMeans& o : per_orbit) {
    worst_overlaps = std::max<unsigned long long>(worst_overlaps, o.overlaps);
    deepest = std::max(deepest, o.deepest);
  }
  if (world().is_root()) {
    std::printf(
        "[patch] settled (orbits 9-16): sigma_x %.3f +- %.3f, sigma_y %.3f +- %.3f, "
        "sigma_z %.3f +- %.3f Omega R; rms(z) %.3f +- %.3f R; sigma_y/sigma_x %.3f "
        "(Krook bound with nu = omega_c = %.2f/orbit: %.3f)\n",
        sx, sx_error, sy, sy_error, sz, sz_error, rms_z, rms_z_error, sy / sx,
        collision_rate * scene.orbital_period(), krook_bound);
    std::printf(
        "[patch] virial: Omega^2<z^2> = %.4g, <v_z^2> = %.4g, C = %.4g (Omega R)^2; "
        "(Omega^2<z^2> - <v_z^2> - C)/Omega^2<z^2> = %.4f; boundary term %.4f; "
        "rms(z) Omega / rms(v_z) = %.3f; overlaps at step ends: at most %llu, deepest %.3g\n",
        z2 / (v_unit * v_unit), vz2 / (v_unit * v_unit), pressure / (v_unit * v_unit),
        (z2 - vz2 - pressure) / z2, boundary / z2, std::sqrt(z2 / vz2), worst_overlaps, deepest);
  }
  EXPECT_NEAR(z2, vz2 + pressure, 0.02 * z2);
  EXPECT_GT(pressure, 0.0) << "collisions must push the layer apart";
  EXPECT_GT(std::sqrt(z2 / vz2), 1.0);
  // (3) Anisotropy of the sheared sheet.
  EXPECT_GE(sy / sx, 0.475);
  EXPECT_LE(sy / sx, 0.70);
  // (4) A dispersion of order Omega R in a near-monolayer.
  EXPECT_GE(sx, 0.5);
  EXPECT_LE(sx, 3.0);
  EXPECT_GE(rms_z, 0.5);
  EXPECT_LE(rms_z, 3.0);
  // Hard spheres: no pair should end a step interpenetrating beyond round-off.
  EXPECT_LT(deepest, 1e-9);
}

}  // namespace
}  // namespace ringpatch::collide
