#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#include <gtest/gtest.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/integrate/simulation.hpp"
using namespace ringpatch;
const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}
double gauss(Random& r) {
  double u = 1 - r.uniform(), v = r.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(constants::two_pi * v);
}
TEST(Proto, Haff) {
  const int N = std::getenv("NP") ? atoi(std::getenv("NP")) : 1000;
  const double phi = std::getenv("PHI") ? atof(std::getenv("PHI")) : 0.05;
  const double R = 1, sigma = 2, eps = 0.9, T0 = 1e-6;
  const double L = std::sqrt(N * constants::pi * R * R / phi);
  const double dt = std::getenv("DT") ? atof(std::getenv("DT")) : 200;
  char toml[512];
  std::snprintf(toml, sizeof toml,
                "[scene]\nframe = \"periodic\"\n[patch]\nlx = %.17g\nly = %.17g\n[run]\ndt = "
                "%.17g\n[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = "
                "%.17g\neps_t = 1.0\n",
                L, L, dt, eps);
  const auto params = config::Params::parse(toml, "test");
  const Scene scene = Scene::from(params);
  ParticleStore all;
  Random rng(std::getenv("SEED") ? atoi(std::getenv("SEED")) : 7);
  std::vector<double> xs, ys;
  while ((int)all.size() < N) {
    double x = rng.uniform(-L / 2, L / 2), y = rng.uniform(-L / 2, L / 2);
    bool ok = true;
    for (size_t j = 0; j < xs.size() && ok; ++j) {
      double dx = std::remainder(x - xs[j], L), dy = std::remainder(y - ys[j], L);
      ok = dx * dx + dy * dy >= sigma * sigma * (1 + 1e-9);
    }
    if (!ok) continue;
    xs.push_back(x);
    ys.push_back(y);
    ParticleRecord r{};
    r.id = all.size();
    r.aggregate_id = -1;
    r.mass = 1;
    r.radius = R;
    r.position[0] = x;
    r.position[1] = y;
    r.velocity[0] = gauss(rng);
    r.velocity[1] = gauss(rng);
    all.append(r);
  }
  double mx = 0, my = 0;
  for (int i = 0; i < N; ++i) {
    mx += all.velocity[0][i];
    my += all.velocity[1][i];
  }
  mx /= N;
  my /= N;
  double k = 0;
  for (int i = 0; i < N; ++i) {
    all.velocity[0][i] -= mx;
    all.velocity[1][i] -= my;
    k += all.velocity[0][i] * all.velocity[0][i] + all.velocity[1][i] * all.velocity[1][i];
  }
  const double s = std::sqrt(2 * T0 * N / k);
  for (int i = 0; i < N; ++i) {
    all.velocity[0][i] *= s;
    all.velocity[1][i] *= s;
    all.momentum_y[i] = all.velocity[1][i];
  }
  Simulation sim(scene, world(), world().is_root() ? all : ParticleStore{}, N, 0.0, 0);
  sim.set_drift(std::make_unique<collide::Collisions>(scene, world(), params));
  sim.rebalance();
  const double n = N / (L * L), g = (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi));
  auto omega = [&](double T) { return 2 * n * sigma * g * std::sqrt(constants::pi * T); };
  const double tau = 4 / ((1 - eps * eps) * omega(T0));
  auto temp = [&] {
    double e = 0;
    const auto& p = sim.particles();
    for (size_t i = 0; i < p.size(); ++i)
      e += p.velocity[0][i] * p.velocity[0][i] + p.velocity[1][i] * p.velocity[1][i] +
           p.velocity[2][i] * p.velocity[2][i];
    return world().sum(e) / (2.0 * N);
  };
  auto t0 = std::chrono::steady_clock::now();
  const int steps = (int)std::ceil(4 * tau / dt);
  std::uint64_t coll = 0;
  double pred = 0;
  double T = temp();
  auto flow = [&](int C) {
    std::vector<double> c(3 * C * C, 0.0);
    const auto& p = sim.particles();
    for (size_t i = 0; i < p.size(); ++i) {
      int ix = std::min(C - 1, (int)((p.position[0][i] / L + 0.5) * C)),
          iy = std::min(C - 1, (int)((p.position[1][i] / L + 0.5) * C));
      c[3 * (ix * C + iy)] += 1;
      c[3 * (ix * C + iy) + 1] += p.velocity[0][i];
      c[3 * (ix * C + iy) + 2] += p.velocity[1][i];
    }
    world().sum_in_place(c);
    double ef = 0, var = 0;
    for (int k = 0; k < C * C; ++k) {
      if (c[3 * k] > 0)
        ef += (c[3 * k + 1] * c[3 * k + 1] + c[3 * k + 2] * c[3 * k + 2]) / (2 * c[3 * k]);
      var += (c[3 * k] - double(N) / (C * C)) * (c[3 * k] - double(N) / (C * C));
    }
    return std::pair<double, double>(ef, var / (C * C) / (double(N) / (C * C)));
  };
  for (int st = 0; st < steps; ++st) {
    double Tb = T;
    auto ss = sim.advance();
    coll += ss.collisions;
    T = temp();
    pred += N / 2.0 * omega(std::sqrt(Tb * T)) * dt;
    if (world().is_root() && st % (steps / 20) == 0) {
      auto f4 = flow(4);
      auto f8 = flow(8);
      std::printf("flow4 %.4f dens4 %.3f flow8 %.4f dens8 %.3f  ", f4.first / (N * T), f4.second,
                  f8.first / (N * T), f8.second);
    }
    std::printf("t/tau %.3f  T0/T %.3f  sqrt(T0/T)-1-t/tau %.4f  coll %lu pred %.0f overl %lu\n",
                sim.time() / tau, T0 / T, std::sqrt(T0 / T) - 1 - sim.time() / tau, coll, pred,
                ss.overlaps);
  }
  double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (world().is_root())
    std::printf("N %d L %.1f tau %.4g steps %d  %.2f s  coll %lu pred %.0f\n", N, L, tau, steps,
                sec, coll, pred);
}
