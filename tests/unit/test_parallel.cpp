// tests/unit/test_parallel.cpp — ORB decomposition, migration and id-block gathering; run with 1
// rank and under mpirun with 2 and 3 (label mpi).
#include <gtest/gtest.h>

#include <algorithm>

#include "ringpatch/core/error.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/parallel/migration.hpp"

namespace ringpatch::parallel {
namespace {

// Every rank draws the same 3000 points and keeps those with id % ranks == rank.
ParticleStore scattered(const Communicator& comm, std::uint64_t n) {
  ParticleStore p;
  Random rng(42);
  for (std::uint64_t i = 0; i < n; ++i) {
    ParticleRecord r{};
    r.id = i;
    r.aggregate_id = -1;
    r.mass = r.radius = 1;
    // Clustered in x so that equal-count cuts differ from equal-area ones.
    r.position[0] = std::pow(rng.uniform(), 3) * 100 - 50;
    r.position[1] = rng.uniform(-200, 200);
    r.velocity[0] = static_cast<double>(i);
    if (static_cast<int>(i % static_cast<std::uint64_t>(comm.size())) == comm.rank()) p.append(r);
  }
  return p;
}

TEST(Parallel, OrbBalancesCountsAndMigrationDeliversToOwners) {
  const Communicator comm = Communicator::world();
  const std::uint64_t n = 3000;
  ParticleStore p = scattered(comm, n);
  OrbDecomposition orb;
  orb.build(comm, p, Box2{{-50, -200}, {50, 200}});
  migrate(comm, orb, p);
  EXPECT_EQ(comm.sum(static_cast<std::uint64_t>(p.size())), n);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(orb.owner(p.position[0][i], p.position[1][i]), comm.rank());
  // Equal shares to within one particle per cut level.
  const double share = static_cast<double>(n) / comm.size();
  EXPECT_NEAR(static_cast<double>(p.size()), share, 4.0);
  // Records survive the trip intact.
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(p.velocity[0][i], static_cast<double>(p.id[i]));
}

TEST(Parallel, CostWeightedOrbBalancesWeightNotCount) {
  const Communicator comm = Communicator::world();
  ParticleStore p = scattered(comm, 3000);
  // Particles at x > 0 cost three times as much (as gravity's interaction counts would say).
  auto weights_of = [](const ParticleStore& q) {
    std::vector<double> w(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) w[i] = q.position[0][i] > 0 ? 3.0 : 1.0;
    return w;
  };
  OrbDecomposition orb;
  orb.build(comm, p, Box2{{-50, -200}, {50, 200}}, weights_of(p));
  migrate(comm, orb, p);
  double mine = 0;
  for (double w : weights_of(p)) mine += w;
  const double total = comm.sum(mine);
  // Each rank carries its share of the weight to within one heavy particle per cut level.
  EXPECT_NEAR(mine, total / comm.size(), 3.0 * 2);
  EXPECT_EQ(comm.sum(static_cast<std::uint64_t>(p.size())), 3000u);
}

TEST(Parallel, GatherIdBlockGivesContiguousSortedBlocks) {
  const Communicator comm = Communicator::world();
  const std::uint64_t n = 1001;
  const ParticleStore p = scattered(comm, n);
  const ParticleStore block = gather_id_block(comm, p, n);
  const auto [first, last] = id_block(n, comm.rank(), comm.size());
  ASSERT_EQ(block.size(), last - first);
  for (std::size_t i = 0; i < block.size(); ++i) {
    EXPECT_EQ(block.id[i], first + i);
    EXPECT_EQ(block.velocity[0][i], static_cast<double>(first + i));
  }
}

TEST(Parallel, CollectiveErrorsReachEveryRank) {
  const Communicator comm = Communicator::world();
  try {
    collective(comm, [&] {
      if (comm.rank() == comm.size() - 1) throw io_error("only the last rank failed");
    });
    FAIL() << "every rank should throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::io);
    EXPECT_STREQ(e.what(), "only the last rank failed");
  }
}

}  // namespace
}  // namespace ringpatch::parallel
