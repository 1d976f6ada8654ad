// ringpatch/parallel/migration.hpp — moving particles between ranks: to the rank whose domain
// holds them (after each drift), and into contiguous id blocks (for collective file output).
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/parallel/orb_decomposition.hpp"

namespace ringpatch::parallel {

// Sends every particle to the owner of its (x, y). Returns the number this rank sent.
std::size_t migrate(const Communicator& comm, const OrbDecomposition& domains,
                    ParticleStore& particles);

// The id range [first, last) that rank `rank` holds in files: ids are 0..n_total-1.
std::pair<std::uint64_t, std::uint64_t> id_block(std::uint64_t n_total, int rank, int ranks);

// The rank whose file block holds `id` (inverse of id_block).
int id_block_owner(std::uint64_t id, std::uint64_t n_total, int ranks);

// Records (anything trivially copyable with a member `id` in 0..n_total-1) redistributed so that
// this rank holds exactly its id block, sorted by id. Throws Error(internal) if ids are missing.
template <class Record>
std::vector<Record> gather_id_block(const Communicator& comm, const std::vector<Record>& records,
                                    std::uint64_t n_total);

// The particles redistributed the same way.
ParticleStore gather_id_block(const Communicator& comm, const ParticleStore& particles,
                              std::uint64_t n_total);

// Implementation of the template.
void check_id_block(const Communicator& comm, std::size_t received, std::uint64_t n_total);

template <class Record>
std::vector<Record> gather_id_block(const Communicator& comm, const std::vector<Record>& records,
                                    std::uint64_t n_total) {
  std::vector<std::vector<Record>> outgoing(static_cast<std::size_t>(comm.size()));
  for (const Record& r : records)
    outgoing[static_cast<std::size_t>(id_block_owner(r.id, n_total, comm.size()))].push_back(r);
  std::vector<Record> block = comm.exchange(outgoing);
  std::sort(block.begin(), block.end(),
            [](const Record& a, const Record& b) { return a.id < b.id; });
  check_id_block(comm, block.size(), n_total);
  return block;
}

}  // namespace ringpatch::parallel
