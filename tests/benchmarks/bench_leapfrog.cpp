// tests/benchmarks/bench_leapfrog.cpp — Google Benchmark kernels of the Hill leapfrog:
//   BM_HillStep/N          one full step (kick, drift, sheared wrap, kick) of N free particles;
//                          items/s = particle-steps per second.
//   BM_EpicycleAccuracy/S  S steps per orbit for one orbit of 4096 epicycles; reports the largest
//                          position error against Hill's analytic solution, relative to the
//                          epicycle amplitude (counter rel_error), i.e. the accuracy the speed
//                          buys.
// Run: build/release/bin/bench_leapfrog (see docs/tradeoffs.md).
#include <benchmark/benchmark.h>

#include <cmath>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/integrate/leapfrog.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

namespace ringpatch {
namespace {

Scene bench_scene(double lx, double ly) {
  config::Params p = config::Params::defaults();
  p.set("patch.lx", lx);
  p.set("patch.ly", ly);
  return Scene::from(p);
}

// N particles with 1 m epicycles about random guiding centres (the random part of §3.1 ICs).
ParticleStore epicycles(std::size_t n, const Scene& s, double amplitude) {
  ParticleStore p;
  p.reserve(n);
  Random rng(5);
  for (std::size_t i = 0; i < n; ++i) {
    ParticleRecord r{};
    r.id = i;
    r.aggregate_id = -1;
    r.mass = r.radius = 1;
    r.position[0] = rng.uniform(-0.5 * s.lx, 0.5 * s.lx);
    r.position[1] = rng.uniform(-0.5 * s.ly, 0.5 * s.ly);
    r.position[2] = rng.uniform(-10, 10);
    const double phase = rng.uniform(0, 6.283185307179586);
    r.velocity[0] = amplitude * s.omega * std::cos(phase);
    r.velocity[1] = -1.5 * s.omega * r.position[0] + 2 * amplitude * s.omega * std::sin(phase);
    r.velocity[2] = rng.uniform(-1, 1) * s.omega;
    r.momentum_y = r.velocity[1] + 2 * s.omega * r.position[0];
    p.append(r);
  }
  return p;
}

void BM_HillStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Scene scene = bench_scene(1294, 3236);
  const ShearedBoundary boundary(scene);
  ParticleStore p = epicycles(n, scene, 2.0);
  const AccelerationField none;
  double t = 0;
  for (auto _ : state) {
    opening_kick(p, scene, none);
    drift(p, scene.dt);
    t += scene.dt;
    boundary.wrap(p, t);
    closing_kick(p, scene, none);
    benchmark::DoNotOptimize(p.position[0].data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(n));
}
BENCHMARK(BM_HillStep)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_EpicycleAccuracy(benchmark::State& state) {
  const int steps_per_orbit = static_cast<int>(state.range(0));
  Scene scene = bench_scene(1e6, 1e6);  // no wraps: compare with the unwrapped analytic solution
  scene.dt = scene.orbital_period() / steps_per_orbit;
  const double amplitude = 2.0, w = scene.omega;
  const AccelerationField none;
  double worst = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ParticleStore p = epicycles(4096, scene, amplitude);
    const ParticleStore start = p;
    state.ResumeTiming();
    for (int n = 0; n < steps_per_orbit; ++n) {
      opening_kick(p, scene, none);
      drift(p, scene.dt);
      closing_kick(p, scene, none);
    }
    state.PauseTiming();
    const double t = steps_per_orbit * scene.dt, c = std::cos(w * t), s = std::sin(w * t);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double x0 = start.position[0][i], vx0 = start.velocity[0][i],
                   vy0 = start.velocity[1][i];
      const double x = 4 * x0 + 2 * vy0 / w + (vx0 / w) * s - (3 * x0 + 2 * vy0 / w) * c;
      worst = std::max(worst, std::abs(p.position[0][i] - x) / amplitude);
    }
    state.ResumeTiming();
  }
  state.counters["rel_error"] = worst;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 4096 * steps_per_orbit);
}
BENCHMARK(BM_EpicycleAccuracy)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ringpatch

BENCHMARK_MAIN();
