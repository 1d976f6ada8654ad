// src/gravity/self_gravity.cpp — local tree, essential-tree exchange, walks.
#include "ringpatch/gravity/self_gravity.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/gravity/essential_tree.hpp"
#include "ringpatch/gravity/replicas.hpp"

namespace ringpatch::gravity {

GravitySettings GravitySettings::from(const config::Settings& c) {
  GravitySettings s;
  s.theta = c.gravity.theta;
  s.softening = c.gravity.softening;
  s.bucket_size = static_cast<int>(c.gravity.bucket_size);
  s.multipole_order = static_cast<int>(c.gravity.multipole_order);
  s.replicas = static_cast<int>(c.patch.replicas);
  s.single_precision = c.gravity.precision == config::GravityPrecision::single_precision;
  s.accuracy = c.gravity.accuracy;
  return s;
}

SelfGravity::SelfGravity(const Scene& scene, const GravitySettings& settings,
                         const parallel::Communicator& comm)
    : scene_(scene), settings_(settings), comm_(comm) {}

void SelfGravity::add_accelerations(const ParticleStore& p, double time, AccelerationField& field) {
  const WalkSettings walk_settings{
      settings_.theta,           settings_.softening,        constants::gravitational_constant,
      settings_.multipole_order, settings_.single_precision, settings_.accuracy};
  const std::vector<Vec3> offsets = replica_offsets(scene_, time, settings_.replicas);
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  auto start = Clock::now();
  // The tree is built from the particles in id order, so that forces do not depend on the order
  // migrations left them in (and a restart, which reads them in id order, continues bit for bit).
  // Ids are unique, so sorting the halves on two threads and merging gives the one order.
  std::vector<std::size_t> by_id(p.size());
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  const auto by_id_less = [&p](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; };
  const auto half = by_id.begin() + static_cast<std::ptrdiff_t>(by_id.size() / 2);
#pragma omp parallel sections if (by_id.size() > 4096)
  {
#pragma omp section
    std::sort(by_id.begin(), half, by_id_less);
#pragma omp section
    std::sort(half, by_id.end(), by_id_less);
  }
  std::inplace_merge(by_id.begin(), half, by_id.end(), by_id_less);
  const auto count = static_cast<std::ptrdiff_t>(p.size());
  std::vector<double> x(p.size()), y(p.size()), z(p.size()), m(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t j = 0; j < count; ++j) {
    const auto i = static_cast<std::size_t>(j);
    x[i] = p.position[0][by_id[i]];
    y[i] = p.position[1][by_id[i]];
    z[i] = p.position[2][by_id[i]];
    m[i] = p.mass[by_id[i]];
  }
  KdTree tree;
  tree.build(x, y, z, m, settings_.bucket_size);
  timing_ = Timing{};
  timing_.tree = seconds_since(start);
  std::vector<Acceleration> acc(p.size());
  std::vector<double> cost(p.size(), 0.0);
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const Box3 mine = bounding_box(x, y, z);
  // The accuracy test's field scale of every bucket (tree_walk.hpp), from this rank's tree and,
  // on several ranks, from the others' trees pruned for that first pass (theta 1).
  std::vector<double> scale;
  double least_field = std::numeric_limits<double>::infinity();
  if (settings_.accuracy > 0) {
    start = Clock::now();
    std::vector<Acceleration> estimate(tree.cells().size());
    estimate_bucket_fields(tree, tree, offsets, constants::gravitational_constant, estimate);
    if (ranks > 1) {
      WalkSettings coarse;
      coarse.theta = 1.0;
      const std::vector<Box3> boxes = comm_.exchange(std::vector<std::vector<Box3>>(ranks, {mine}));
      std::vector<std::vector<std::byte>> outgoing(ranks);
      for (std::size_t r = 0; r < ranks; ++r)
        if (static_cast<int>(r) != comm_.rank() && !boxes[r].empty)
          serialize(essential_tree(tree, boxes[r], offsets, coarse), outgoing[r]);
      for (const auto& bytes : outgoing) totals_.bytes_sent += bytes.size();
      for (const KdTree& remote : deserialize_all(comm_.exchange(outgoing)))
        estimate_bucket_fields(tree, remote, offsets, constants::gravitational_constant, estimate);
    }
    scale.assign(tree.cells().size(), 0.0);
    for (std::size_t c = 0; c < scale.size(); ++c) {
      const Cell& cell = tree.cells()[c];
      if (!cell.leaf() || cell.end == cell.begin) continue;
      scale[c] = std::sqrt(estimate[c].x * estimate[c].x + estimate[c].y * estimate[c].y +
                           estimate[c].z * estimate[c].z);
      least_field = std::min(least_field, scale[c]);
    }
    timing_.tree += seconds_since(start);
  }
  const std::vector<double>* field_scale = scale.empty() ? nullptr : &scale;
  start = Clock::now();
  stats_ = walk(tree, tree, offsets, walk_settings, acc, &cost, field_scale);
  timing_.walk = seconds_since(start);

  if (ranks > 1) {
    start = Clock::now();
    struct Domain {
      Box3 box;
      double least_field;
    };
    const std::vector<Domain> domains =
        comm_.exchange(std::vector<std::vector<Domain>>(ranks, {Domain{mine, least_field}}));
    std::vector<std::vector<std::byte>> outgoing(ranks);
    for (std::size_t r = 0; r < ranks; ++r)
      if (static_cast<int>(r) != comm_.rank() && !domains[r].box.empty)
        serialize(
            essential_tree(tree, domains[r].box, offsets, walk_settings, domains[r].least_field),
            outgoing[r]);
    for (const auto& bytes : outgoing) totals_.bytes_sent += bytes.size();
    const std::vector<KdTree> remotes = deserialize_all(comm_.exchange(outgoing));
    timing_.exchange = seconds_since(start);
    start = Clock::now();
    for (const KdTree& remote : remotes)
      stats_ += walk(tree, remote, offsets, walk_settings, acc, &cost, field_scale);
    timing_.walk += seconds_since(start);
  }

  ++totals_.evaluations;
  totals_.seconds.tree += timing_.tree;
  totals_.seconds.exchange += timing_.exchange;
  totals_.seconds.walk += timing_.walk;
  potential_.resize(p.size());
  cost_.resize(p.size());
  const auto& order = tree.order();
  // Tree order and id order are permutations: every particle is written by one iteration.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t j = 0; j < count; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const std::size_t k = by_id[static_cast<std::size_t>(order[i])];
    field.a[0][k] += acc[i].x;
    field.a[1][k] += acc[i].y;
    field.a[2][k] += acc[i].z;
    potential_[k] = acc[i].potential;
    cost_[k] = cost[i];
  }
}

}  // namespace ringpatch::gravity
