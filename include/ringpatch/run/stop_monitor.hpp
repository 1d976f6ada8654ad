// ringpatch/run/stop_monitor.hpp — the reasons a run stops early and cleanly: SIGTERM / SIGINT /
// SIGUSR1 (as batch systems send before the wall-clock limit), a STOP file created by the user in
// the output directory, or run.max_wall_seconds. All ranks agree on the same step boundary.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>

#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::run {

enum class StopReason : std::int64_t { none = 0, signal = 1, stop_file = 2, wall_clock = 3 };

std::string describe(StopReason reason);

class StopMonitor {
 public:
  StopMonitor(std::filesystem::path output_dir, double max_wall_seconds);
  // Collective: the reason every rank should stop now, or none.
  StopReason poll(const parallel::Communicator& comm) const;
  // Removes the STOP file once it has been obeyed, so a resubmitted job runs on.
  void acknowledge(StopReason reason) const;

 private:
  std::filesystem::path stop_file_;
  double max_wall_seconds_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace ringpatch::run
