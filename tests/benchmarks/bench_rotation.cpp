// tests/benchmarks/bench_rotation.cpp — Google Benchmark of the aggregate rotation kernel
// (Euler's equations (2.3), (2.4) with GSL's adaptive Runge-Kutta, src/aggregate/rotation.cpp):
//   BM_Rotation/T/S   one interval (advance) of a torque-free asymmetric six-member aggregate at
//                     rotation_tolerance 10^-T with S intervals per period of its motion; items/s
//                     = body-steps per second. Counters: spin_error (largest relative deviation of
//                     the body-frame spin from the Jacobi-elliptic solution of Landau & Lifshitz
//                     §37 over 20 periods), evaluations per interval.
// Run: build/release/bin/bench_rotation (docs/tradeoffs.md, "Aggregates").
#include <benchmark/benchmark.h>
#include <gsl/gsl_sf_ellint.h>
#include <gsl/gsl_sf_elljac.h>

#include <cmath>
#include <vector>

#include "ringpatch/aggregate/rotation.hpp"

namespace ringpatch::aggregate {
namespace {

RigidBody top() {
  std::vector<MemberState> m;
  const Vec3 p[] = {{0, 0, 0}, {2, 0, 0}, {4, 0.3, 0}, {2, 2, 0}, {0, 0, 2}, {-1.6, 1.2, 0}};
  for (int k = 0; k < 6; ++k)
    m.push_back({static_cast<std::uint64_t>(k), 2094.4, 1.0, p[k], Vec3::Zero(), Vec3::Zero()});
  RigidBody b = assemble(m, 0.0, 0);
  b.spin = {2e-3, 0, 5e-3};
  return b;
}

struct Jacobi {
  double A1, A2, A3, rate, k2, period;
  explicit Jacobi(const RigidBody& b) {
    const double I1 = b.moments[0], I2 = b.moments[1], I3 = b.moments[2];
    const Vec3 w = b.spin;
    const double e = 0.5 * b.moments.dot(w.cwiseProduct(w));
    const double m2 = (b.moments.cwiseProduct(w)).squaredNorm();
    A1 = std::sqrt((2 * e * I3 - m2) / (I1 * (I3 - I1)));
    A2 = std::sqrt((2 * e * I3 - m2) / (I2 * (I3 - I2)));
    A3 = std::sqrt((m2 - 2 * e * I1) / (I3 * (I3 - I1)));
    rate = std::sqrt((I3 - I2) * (m2 - 2 * e * I1) / (I1 * I2 * I3));
    k2 = (I2 - I1) * (2 * e * I3 - m2) / ((I3 - I2) * (m2 - 2 * e * I1));
    period = 4 * gsl_sf_ellint_Kcomp(std::sqrt(k2), GSL_PREC_DOUBLE) / rate;
  }
  Vec3 at(double t) const {
    double sn, cn, dn;
    gsl_sf_elljac_e(rate * t, k2, &sn, &cn, &dn);
    return {A1 * cn, A2 * sn, A3 * dn};
  }
};

void BM_Rotation(benchmark::State& state) {
  const double tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  const int per_period = static_cast<int>(state.range(1));
  const RigidBody start = top();
  const Jacobi exact(start);
  const double dt = exact.period / per_period;
  // Accuracy over 20 periods, outside the timing.
  RotationIntegrator check(tolerance);
  RigidBody b = start;
  double worst = 0;
  for (int s = 1; s <= 20 * per_period; ++s) {
    check.advance(b, dt, Vec3::Zero(), 0.0);
    worst = std::max(worst, (b.spin - exact.at(s * dt)).norm() / exact.at(s * dt).norm());
  }
  RotationIntegrator rotation(tolerance);
  b = start;
  for (auto _ : state) {
    rotation.advance(b, dt, Vec3::Zero(), 0.0);
    benchmark::DoNotOptimize(b.spin);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["spin_error"] = worst;
  state.counters["evaluations"] = static_cast<double>(check.evaluations()) / (20.0 * per_period);
}
// Tolerances 1e-6 .. 1e-12; 200 intervals per period (a body turning 1.8 degrees per step) and 20
// (18 degrees: a fast spinner at dt = 5 s).
BENCHMARK(BM_Rotation)->ArgsProduct({{6, 8, 10, 12}, {20, 200}});

}  // namespace
}  // namespace ringpatch::aggregate

BENCHMARK_MAIN();
