// src/core/particle_store.cpp — column management of the particle store.
#include "ringpatch/core/particle_store.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ringpatch {

void ParticleStore::resize(std::size_t n) {
  for_each_column([n](auto& c) { c.resize(n); });
}

void ParticleStore::reserve(std::size_t n) {
  for_each_column([n](auto& c) { c.reserve(n); });
}

void ParticleStore::append(const ParticleRecord& r) {
  resize(size() + 1);
  set(size() - 1, r);
}

ParticleRecord ParticleStore::record(std::size_t i) const {
  ParticleRecord r{};
  r.id = id[i];
  r.aggregate_id = aggregate_id[i];
  r.mass = mass[i];
  r.radius = radius[i];
  for (int k = 0; k < 3; ++k) {
    r.position[k] = position[k][i];
    r.velocity[k] = velocity[k][i];
    r.spin[k] = spin[k][i];
  }
  r.momentum_y = momentum_y[i];
  return r;
}

void ParticleStore::set(std::size_t i, const ParticleRecord& r) {
  id[i] = r.id;
  aggregate_id[i] = r.aggregate_id;
  mass[i] = r.mass;
  radius[i] = r.radius;
  for (int k = 0; k < 3; ++k) {
    position[k][i] = r.position[k];
    velocity[k][i] = r.velocity[k];
    spin[k][i] = r.spin[k];
  }
  momentum_y[i] = r.momentum_y;
}

void ParticleStore::remove_unordered(const std::vector<std::size_t>& indices) {
  const std::size_t n = size(), kept = n - indices.size();
  for_each_column([&](auto& c) {
    std::size_t last = n;
    // From the highest index down, so a particle moved into a hole is never itself removed.
    for (auto it = indices.rbegin(); it != indices.rend(); ++it) {
      --last;
      if (*it != last) c[*it] = c[last];
    }
    c.resize(kept);
  });
}

void ParticleStore::sort_by_id() {
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [this](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  permute(order);
}

void ParticleStore::sort_by_cell(double cell) {
  // Rows of cells along x, cells along y within a row; ids break ties so the order is unique.
  std::vector<std::pair<std::pair<std::int64_t, std::uint64_t>, std::size_t>> keys(size());
  for (std::size_t i = 0; i < size(); ++i) {
    const auto cx = static_cast<std::int64_t>(std::floor(position[0][i] / cell));
    const auto cy = static_cast<std::int64_t>(std::floor(position[1][i] / cell));
    keys[i] = {{cx * (std::int64_t{1} << 32) + cy, id[i]}, i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(size());
  for (std::size_t i = 0; i < size(); ++i) order[i] = keys[i].second;
  permute(order);
}

void ParticleStore::permute(const std::vector<std::size_t>& order) {
  for_each_column([&order](auto& c) {
    auto copy = c;
    for (std::size_t i = 0; i < order.size(); ++i) c[i] = copy[order[i]];
  });
}

}  // namespace ringpatch
