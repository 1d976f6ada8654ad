// ringpatch/parallel/migration.hpp — moving particles between ranks: to the rank whose domain
// holds them (after each drift), and into contiguous id blocks (for collective file output).
#pragma once

#include <cstdint>
#include <utility>

#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/parallel/orb_decomposition.hpp"

namespace ringpatch::parallel {

// Sends every particle to the owner of its (x, y). Returns the number this rank sent.
std::size_t migrate(const Communicator& comm, const OrbDecomposition& domains,
                    ParticleStore& particles);

// The id range [first, last) that rank `rank` holds in files: ids are 0..n_total-1.
std::pair<std::uint64_t, std::uint64_t> id_block(std::uint64_t n_total, int rank, int ranks);

// A copy of the particles redistributed so that this rank holds exactly its id block, sorted by id.
ParticleStore gather_id_block(const Communicator& comm, const ParticleStore& particles,
                              std::uint64_t n_total);

}  // namespace ringpatch::parallel
