// tests/benchmarks/bench_gravity_kernels.cpp — the peak of the two gravity kernels as plain SoA
// loops, without any tree: what the walk's interaction rate (bench_gravity) is measured against.
//   BM_ParticleParticle/S   16 targets x S sources, items/s = particle-particle interactions/s
//   BM_ParticleCell/O       16 targets x 200 cells of multipole order O, items/s = p-c
//   interactions/s
//   BM_Float*               the same through the float kernels (gravity.precision = "float")
#include <benchmark/benchmark.h>

#include <vector>

#include "ringpatch/core/random.hpp"
#include "ringpatch/gravity/float_walk.hpp"
#include "ringpatch/gravity/interactions.hpp"

namespace ringpatch::gravity {
namespace {

struct Points {
  std::vector<double> x, y, z, m;
  explicit Points(std::size_t n, std::uint64_t seed, double extent) {
    Random rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
      x.push_back(rng.uniform(-extent, extent));
      y.push_back(rng.uniform(-extent, extent));
      z.push_back(rng.uniform(-extent, extent));
      m.push_back(1.0);
    }
  }
};

void BM_ParticleParticle(benchmark::State& state) {
  const auto sources = static_cast<std::size_t>(state.range(0));
  const Points t(16, 1, 1.0), s(sources, 2, 50.0);
  for (auto _ : state) {
    for (std::size_t i = 0; i < 16; ++i) {
      Acceleration a;
      add_particles(a, t.x[i], t.y[i], t.z[i], s.x.data(), s.y.data(), s.z.data(), s.m.data(),
                    sources, 1.0, 0.0);
      benchmark::DoNotOptimize(a);
    }
  }
  state.SetItemsProcessed(state.iterations() * 16 * static_cast<std::int64_t>(sources));
}
BENCHMARK(BM_ParticleParticle)->Arg(64)->Arg(512);

template <int Order>
void BM_ParticleCell(benchmark::State& state) {
  const Points t(16, 3, 1.0), c(200, 4, 50.0);
  std::vector<Multipole> cells(200);
  Random rng(9);
  for (auto& m : cells) {
    m.mass = 1;
    for (double& q : m.quadrupole) q = rng.uniform(-1, 1);
    for (double& q : m.octupole) q = rng.uniform(-1, 1);
    for (double& q : m.hexadecapole) q = rng.uniform(-1, 1);
  }
  double ax[16] = {}, ay[16] = {}, az[16] = {}, phi[16] = {};
  const TargetBlock block{t.x.data(), t.y.data(), t.z.data(), 16, ax, ay, az, phi};
  for (auto _ : state) {
    for (std::size_t j = 0; j < cells.size(); ++j)
      add_cell<Order>(block, cells[j], c.x[j], c.y[j], c.z[j], 1.0, 0.0);
    benchmark::DoNotOptimize(ax);
  }
  state.SetItemsProcessed(state.iterations() * 16 * 200);
}
BENCHMARK_TEMPLATE(BM_ParticleCell, 2);
BENCHMARK_TEMPLATE(BM_ParticleCell, 4);

void BM_FloatParticleParticle(benchmark::State& state) {
  const auto sources = static_cast<std::size_t>(state.range(0));
  const Points t(16, 1, 1.0), s(sources, 2, 50.0);
  const SourceParticles targets{t.x, t.y, t.z, t.m};
  FloatLists f;
  f.reset(sources, 0);
  for (std::size_t j = 0; j < sources; ++j)
    f.set_particle(j, static_cast<float>(s.x[j]), static_cast<float>(s.y[j]),
                   static_cast<float>(s.z[j]), 1.0f);
  std::vector<Acceleration> out(16);
  for (auto _ : state) {
    evaluate_float(targets, 0, 16, 0, 0, 0, f, 4, 1.0, 0.0, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 16 * static_cast<std::int64_t>(sources));
}
BENCHMARK(BM_FloatParticleParticle)->Arg(64)->Arg(512);

template <int Order>
void BM_FloatParticleCell(benchmark::State& state) {
  const Points t(16, 3, 1.0), c(200, 4, 50.0);
  const SourceParticles targets{t.x, t.y, t.z, t.m};
  FloatLists f;
  f.reset(0, 200);
  Random rng(9);
  for (std::size_t j = 0; j < 200; ++j) {
    Multipole m;
    m.mass = 1;
    for (double& q : m.quadrupole) q = rng.uniform(-1, 1);
    for (double& q : m.octupole) q = rng.uniform(-1, 1);
    for (double& q : m.hexadecapole) q = rng.uniform(-1, 1);
    m.hexadecapole_trace2 = 1;
    float values[FloatLists::cell_values - 3];
    moment_values(m, values);
    f.set_cell(j, static_cast<float>(c.x[j]), static_cast<float>(c.y[j]),
               static_cast<float>(c.z[j]), values);
  }
  std::vector<Acceleration> out(16);
  for (auto _ : state) {
    evaluate_float(targets, 0, 16, 0, 0, 0, f, Order, 1.0, 0.0, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 16 * 200);
}
BENCHMARK_TEMPLATE(BM_FloatParticleCell, 2);
BENCHMARK_TEMPLATE(BM_FloatParticleCell, 4);

}  // namespace
}  // namespace ringpatch::gravity

BENCHMARK_MAIN();
