// ringpatch/run/run_report.hpp — what `ringpatch run` prints: lines on rank 0, the overlap note of
// the progress line and the summaries of each module over the run.
#pragma once

#include <cstdint>
#include <string>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/random_wrap.hpp"

namespace ringpatch::run {

// Prints a line on rank 0.
void say(const parallel::Communicator& comm, const std::string& line);

std::string overlap_note(const StepStats& s);
std::string collision_summary(const parallel::Communicator& comm,
                              const collide::CollisionTotals& t);
std::string gravity_summary(const parallel::Communicator& comm,
                            const gravity::SelfGravity::Totals& t);
std::string aggregate_summary(const aggregate::Aggregates& a, std::int64_t steps);
std::string random_wrap_summary(const parallel::Communicator& comm, const RandomWrap& wrap);

}  // namespace ringpatch::run
