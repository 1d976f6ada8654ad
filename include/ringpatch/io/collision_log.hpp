// ringpatch/io/collision_log.hpp — the collision log (output.collision_log = true): one HDF5
// table per output, `collision_log_SSSSSSSSSS.h5`, of the collisions resolved since the previous
// one (layout: docs/file_formats.md, "Collision logs"); rows are sorted by time within a rank's
// block only.
#pragma once

#include <string>
#include <vector>

#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::io {

std::string collision_log_name(std::int64_t step);

// Collective; each rank passes the collisions it logged.
void write_collision_log(const parallel::Communicator& comm, const std::string& path,
                         std::vector<collide::LoggedCollision> events, double from_time,
                         double to_time);

}  // namespace ringpatch::io
