// ringpatch/io/state_file.hpp — snapshot, checkpoint and initial-condition files
// (docs/file_formats.md: GADGET-compatible HDF5 with ring extensions, SI units). All ranks write
// one file collectively with parallel HDF5, rows ordered by particle id, to a temporary name that
// is renamed only when complete. A checkpoint is a snapshot plus /Checkpoint (what a restart needs
// to continue bit for bit) and a checksum on every dataset, verified when a restart reads it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::io {

inline constexpr std::int64_t format_version = 1;

// The overlap census and collision counts of a state (written as /Collisions when present).
struct CollisionCensus {
  std::uint64_t overlaps = 0;
  double deepest_overlap = 0;          // (R1 + R2 - d) / min(R1, R2)
  double overlap_volume_fraction = 0;  // overlapped / particle volume
  std::uint64_t collisions_last_step = 0, collisions_total = 0;
  // With aggregates: overlaps frozen inside aggregates (not in the counts above), written as
  // FrozenOverlapCount and DeepestFrozenOverlap.
  bool aggregates = false;
  std::uint64_t frozen_overlaps = 0;
  double deepest_frozen_overlap = 0;
};

struct StateHeader {
  double time = 0;
  std::int64_t step = 0;
  std::uint64_t particle_count = 0;
  double omega = 0;
  double lx = 0, ly = 0;
  std::optional<CollisionCensus> collisions;
};

// Where a run stands in its output schedule; stored in checkpoints.
struct RunProgress {
  double start_time = 0;  // time of the initial state; run time t = start_time + step * dt
  // The domain cuts (OrbDecomposition::to_rows) and the rank count they are for.
  std::vector<double> domain_rows;
  std::int64_t domain_ranks = 0;
  std::int64_t next_snapshot_index = 0;
  double next_snapshot_time = 0;
  std::int64_t next_checkpoint_index = 0;
  double next_checkpoint_time = 0;
};

struct StateFile {
  StateHeader header;
  ParticleStore particles;  // this rank's id block
  bool has_momentum_y = false;
  std::optional<RunProgress> progress;  // only in checkpoints
  std::string parameter_text;
  // /Aggregates rows (members' masses and radii are filled from the particles by the reader of
  // the bodies); empty when the file has none.
  aggregate::AggregateTable aggregates;
  // read_checkpoint: every dataset matched its checksum (false: a file written before checksums).
  bool checksums_verified = false;
};

// Collective. Throws Error(io) naming the file; never leaves a partial file at `path`.
// `accelerations` (same order as `local`) adds /PartType1/Accelerations.
// Collective: creates `path` through a temporary name, lets `body` write into the open file
// (HDF5 file and collective transfer property), and renames it into place only if all went well,
// so a failed write never replaces a good file. Throws Error(io) naming the path.
void write_hdf5_atomically(
    const parallel::Communicator& comm, const std::string& path,
    const std::function<void(std::int64_t file, std::int64_t transfer)>& body);

void write_state_file(const parallel::Communicator& comm, const std::string& path,
                      const StateHeader& header, const ParticleStore& local,
                      const config::Params& params, const RunProgress* checkpoint = nullptr,
                      const ParticleStore::VectorColumns* accelerations = nullptr,
                      const aggregate::AggregateTable* aggregates = nullptr);

// Collective. Only Coordinates, Velocities, Masses and Radii are required; particle ids are the
// row index; the header's time, step, Omega and patch size are taken when /Header has them.
// Throws Error(no_input) naming the file and what is missing.
StateFile read_state_file(const parallel::Communicator& comm, const std::string& path);

// Collective: whether the checkpoint at `path` can serve a restart. Every dataset is read whole
// and, when the file carries checksums (checkpoints do since they exist; returns true), compared
// with its checksum. Throws Error(io) "checkpoint '<path>' is damaged: <why>" naming the dataset
// when one fails or the file is truncated or cannot be opened as HDF5; Error(no_input) when it
// does not exist or is whole but not a checkpoint (no /Checkpoint group).
bool verify_checkpoint(const parallel::Communicator& comm, const std::string& path);

// Collective: verify_checkpoint, then read_state_file.
StateFile read_checkpoint(const parallel::Communicator& comm, const std::string& path);

// Serial (one rank): time, step and particle count from /Header, for listings.
StateHeader read_header(const std::string& path);

}  // namespace ringpatch::io
