// src/gravity/self_gravity.cpp — local tree, essential-tree exchange, walks.
#include "ringpatch/gravity/self_gravity.hpp"

#include <algorithm>
#include <chrono>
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
  return s;
}

SelfGravity::SelfGravity(const Scene& scene, const GravitySettings& settings,
                         const parallel::Communicator& comm)
    : scene_(scene), settings_(settings), comm_(comm) {}

void SelfGravity::add_accelerations(const ParticleStore& p, double time, AccelerationField& field) {
  const WalkSettings walk_settings{settings_.theta, settings_.softening,
                                   constants::gravitational_constant, settings_.multipole_order,
                                   settings_.single_precision};
  const std::vector<Vec3> offsets = replica_offsets(scene_, time, settings_.replicas);
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  auto start = Clock::now();
  // The tree is built from the particles in id order, so that forces do not depend on the order
  // migrations left them in (and a restart, which reads them in id order, continues bit for bit).
  std::vector<std::size_t> by_id(p.size());
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  std::sort(by_id.begin(), by_id.end(),
            [&p](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  std::vector<double> x(p.size()), y(p.size()), z(p.size()), m(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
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
  start = Clock::now();
  stats_ = walk(tree, tree, offsets, walk_settings, acc, &cost);
  timing_.walk = seconds_since(start);

  if (comm_.size() > 1) {
    start = Clock::now();
    const Box3 mine = bounding_box(x, y, z);
    const auto ranks = static_cast<std::size_t>(comm_.size());
    const std::vector<Box3> boxes = comm_.exchange(std::vector<std::vector<Box3>>(ranks, {mine}));
    std::vector<std::vector<std::byte>> outgoing(ranks);
    for (std::size_t r = 0; r < ranks; ++r)
      if (static_cast<int>(r) != comm_.rank() && !boxes[r].empty)
        serialize(essential_tree(tree, boxes[r], offsets, settings_.theta), outgoing[r]);
    for (const auto& bytes : outgoing) totals_.bytes_sent += bytes.size();
    const std::vector<KdTree> remotes = deserialize_all(comm_.exchange(outgoing));
    timing_.exchange = seconds_since(start);
    start = Clock::now();
    for (const KdTree& remote : remotes)
      stats_ += walk(tree, remote, offsets, walk_settings, acc, &cost);
    timing_.walk += seconds_since(start);
  }

  ++totals_.evaluations;
  totals_.seconds.tree += timing_.tree;
  totals_.seconds.exchange += timing_.exchange;
  totals_.seconds.walk += timing_.walk;
  potential_.resize(p.size());
  cost_.resize(p.size());
  const auto& order = tree.order();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t k = by_id[static_cast<std::size_t>(order[i])];
    field.a[0][k] += acc[i].x;
    field.a[1][k] += acc[i].y;
    field.a[2][k] += acc[i].z;
    potential_[k] = acc[i].potential;
    cost_[k] = cost[i];
  }
}

}  // namespace ringpatch::gravity
