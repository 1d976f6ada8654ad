// tests/unit/test_particle_store.cpp — column bookkeeping of the structure-of-arrays store.
#include <gtest/gtest.h>

#include "ringpatch/core/particle_store.hpp"

namespace ringpatch {
namespace {

ParticleStore numbered(std::size_t n) {
  ParticleStore p;
  for (std::size_t i = 0; i < n; ++i) {
    ParticleRecord r{};
    r.id = 100 - i;  // descending, to exercise sorting
    r.aggregate_id = static_cast<std::int64_t>(i);
    r.mass = static_cast<double>(i);
    r.spin[2] = -static_cast<double>(i);
    p.append(r);
  }
  return p;
}

TEST(ParticleStore, RecordsRoundTripThroughEveryColumn) {
  ParticleRecord r{7, 3, 1.5, 0.25, {1, 2, 3}, {4, 5, 6}, {7, 8, 9}, 10};
  ParticleStore p;
  p.append(r);
  const ParticleRecord back = p.record(0);
  EXPECT_EQ(back.id, 7u);
  EXPECT_EQ(back.aggregate_id, 3);
  EXPECT_EQ(back.radius, 0.25);
  EXPECT_EQ(back.position[2], 3);
  EXPECT_EQ(back.velocity[1], 5);
  EXPECT_EQ(back.spin[0], 7);
  EXPECT_EQ(back.momentum_y, 10);
}

TEST(ParticleStore, RemoveUnorderedKeepsEveryOtherParticleIntact) {
  ParticleStore p = numbered(10);
  p.remove_unordered({0, 3, 8, 9});
  ASSERT_EQ(p.size(), 6u);
  std::vector<bool> seen(10, false);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(p.aggregate_id[i]);
    seen[k] = true;
    EXPECT_EQ(p.mass[i], static_cast<double>(k));  // columns moved together
    EXPECT_EQ(p.spin[2][i], -static_cast<double>(k));
    EXPECT_EQ(p.id[i], 100 - k);
  }
  for (std::size_t k : {1, 2, 4, 5, 6, 7}) EXPECT_TRUE(seen[k]) << k;
  for (std::size_t k : {0, 3, 8, 9}) EXPECT_FALSE(seen[k]) << k;
}

TEST(ParticleStore, SortByIdPermutesAllColumns) {
  ParticleStore p = numbered(5);
  p.sort_by_id();
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(p.id[i], 96 + i);
    EXPECT_EQ(p.mass[i], static_cast<double>(4 - i));
  }
}

}  // namespace
}  // namespace ringpatch
