// tests/benchmarks/bench_liberation.cpp — Google Benchmark of liberation (src/aggregate/
// rigid_body.cpp) on a large body: a jittered face-centred cubic packing of touching 1 m spheres,
// N members (the late A-ring state's largest body holds ~4,800):
//   BM_BreakUp/N/where       break_up of one member (where 0: at the surface, 1: deep inside) into
//                            the connected rest (stays_connected_without + assemble)
//   BM_ConnectedComponents/N the touching groups of the whole body (the split's search)
//   BM_StaysConnected/N      the local test alone, for an inner member
// items/s = calls per second. Run: build/release/bin/bench_liberation.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "ringpatch/aggregate/rigid_body.hpp"

namespace ringpatch::aggregate {
namespace {

// The members of a roughly spherical FCC packing of about `count` spheres of radius 1 m (centres
// 2 m apart, each moved by a fixed jitter of up to 5 mm), spinning slowly in the patch.
RigidBody packed_body(std::size_t count) {
  std::vector<MemberState> members;
  const double spacing = 2.0 * std::sqrt(2.0);  // cube edge of the FCC cell for touching spheres
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  const int half = static_cast<int>(std::cbrt(static_cast<double>(count) / 4.0 / 0.52) / 2.0) + 1;
  std::vector<Vec3> sites;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j)
      for (int k = -half; k <= half; ++k)
        for (const Vec3& b : basis) sites.push_back(spacing * (Vec3(i, j, k) + b));
  std::sort(sites.begin(), sites.end(), [](const Vec3& a, const Vec3& b) {
    return a.squaredNorm() < b.squaredNorm() ||
           (a.squaredNorm() == b.squaredNorm() &&
            std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]));
  });
  sites.resize(count);
  const double mass = 500.0 * 4.0 / 3.0 * 3.141592653589793;
  for (std::size_t n = 0; n < sites.size(); ++n) {
    const double x = static_cast<double>(n);
    const Vec3 jitter(0.005 * std::sin(x), 0.005 * std::cos(1.7 * x), 0.005 * std::sin(2.3 * x));
    const Vec3 d = sites[n] + jitter;
    members.push_back(
        {n, mass, 1.0, d, Vec3(1e-3, 0, 0) + Vec3(0, 0, 1e-4).cross(d), Vec3(0, 0, 1e-4 + 2e-4)});
  }
  return assemble(members, 2e-4, 1);
}

// The member farthest from the COM (0) or nearest to it (1).
std::size_t chosen_member(const RigidBody& body, int where) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < body.members.size(); ++k) {
    const double r = body.members[k].offset.norm(), b = body.members[best].offset.norm();
    if (where == 0 ? r > b : r < b) best = k;
  }
  return best;
}

void BM_BreakUp(benchmark::State& state) {
  const RigidBody body = packed_body(static_cast<std::size_t>(state.range(0)));
  const std::vector<std::size_t> leaving{chosen_member(body, static_cast<int>(state.range(1)))};
  std::size_t parts = 0;
  for (auto _ : state) {
    std::int64_t next_id = 2;
    const Breakup out = break_up(body, leaving, 2e-4, next_id);
    parts += out.parts.size();
    benchmark::DoNotOptimize(out.parts.data());
  }
  state.counters["parts"] = static_cast<double>(parts) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_BreakUp)->Args({600, 0})->Args({4800, 0})->Args({4800, 1});

void BM_ConnectedComponents(benchmark::State& state) {
  const RigidBody body = packed_body(static_cast<std::size_t>(state.range(0)));
  std::size_t groups = 0;
  for (auto _ : state) groups += connected_components(body).size();
  state.counters["groups"] = static_cast<double>(groups) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ConnectedComponents)->Arg(600)->Arg(4800);

void BM_StaysConnected(benchmark::State& state) {
  const RigidBody body = packed_body(static_cast<std::size_t>(state.range(0)));
  const std::vector<std::size_t> leaving{chosen_member(body, 1)};
  for (auto _ : state) benchmark::DoNotOptimize(stays_connected_without(body, leaving));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_StaysConnected)->Arg(4800);

}  // namespace
}  // namespace ringpatch::aggregate

BENCHMARK_MAIN();
