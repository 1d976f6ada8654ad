// src/parallel/migration.cpp — particle exchange through Communicator::exchange of ParticleRecords.
#include "ringpatch/parallel/migration.hpp"

#include <vector>

#include "ringpatch/core/error.hpp"

namespace ringpatch::parallel {

std::size_t migrate(const Communicator& comm, const OrbDecomposition& domains, ParticleStore& p) {
  if (comm.size() == 1) return 0;
  // Few particles leave per step: collect only the leavers, then fill their holes from the end.
  std::vector<std::vector<ParticleRecord>> outgoing(static_cast<std::size_t>(comm.size()));
  std::vector<std::size_t> leaving;
  const auto& x = p.position[0];
  const auto& y = p.position[1];
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int to = domains.owner(x[i], y[i]);
    if (to != comm.rank()) {
      outgoing[static_cast<std::size_t>(to)].push_back(p.record(i));
      leaving.push_back(i);
    }
  }
  const auto received = comm.exchange(outgoing);
  p.remove_unordered(leaving);
  p.reserve(p.size() + received.size());
  for (const auto& r : received) p.append(r);
  return leaving.size();
}

std::pair<std::uint64_t, std::uint64_t> id_block(std::uint64_t n_total, int rank, int ranks) {
  const auto r = static_cast<std::uint64_t>(rank), P = static_cast<std::uint64_t>(ranks);
  return {n_total * r / P, n_total * (r + 1) / P};
}

int id_block_owner(std::uint64_t id, std::uint64_t n_total, int ranks) {
  if (id >= n_total) throw internal_error("particle id " + std::to_string(id) + " >= N");
  // The largest r with n_total * r / P <= id; the estimate is off by at most one.
  const auto P = static_cast<std::uint64_t>(ranks);
  auto r = static_cast<int>(std::min<std::uint64_t>(P - 1, (id * P + P - 1) / n_total));
  while (r > 0 && id_block(n_total, r, ranks).first > id) --r;
  while (r + 1 < ranks && id_block(n_total, r + 1, ranks).first <= id) ++r;
  return r;
}

void check_id_block(const Communicator& comm, std::size_t received, std::uint64_t n_total) {
  const auto [first, last] = id_block(n_total, comm.rank(), comm.size());
  if (received != last - first)
    throw internal_error("output block of rank " + std::to_string(comm.rank()) + " holds " +
                         std::to_string(received) + " records, expected " +
                         std::to_string(last - first) + " (particle ids must be 0..N-1)");
}

ParticleStore gather_id_block(const Communicator& comm, const ParticleStore& p,
                              std::uint64_t n_total) {
  std::vector<ParticleRecord> records(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) records[i] = p.record(i);
  ParticleStore block;
  const auto gathered = gather_id_block(comm, records, n_total);
  block.reserve(gathered.size());
  for (const auto& r : gathered) block.append(r);
  return block;
}

}  // namespace ringpatch::parallel
