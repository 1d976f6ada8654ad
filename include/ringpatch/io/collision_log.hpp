// ringpatch/io/collision_log.hpp — the collision log (output.collision_log = true): one HDF5
// table per output, `collision_log_SSSSSSSSSS.h5` (S = the step it was written at), holding the
// collisions resolved since the previous one — the raw material for impact-speed distributions.
//   /Collisions  Time (s), FirstID, SecondID (u64, First < Second), NormalSpeed (m/s, |u . n|
//                before the impact), Outcome (0 bounce, 1 bounce of an overlapping pair, 2
//                backstep, 3 adjusted apart, 4 merge, 5 liberation, 6 rigid-body bounce), ImageX
//                (radial box of the second particle's image, -2..2)
//   attributes FromTime, ToTime (s), Count. Rows are sorted by time within a rank's block, not
//   across blocks: sort by Time when reading.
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
