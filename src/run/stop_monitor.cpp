// src/run/stop_monitor.cpp — signal flags, STOP file and wall clock, agreed by an all-reduce.
#include "ringpatch/run/stop_monitor.hpp"

#include <csignal>

namespace ringpatch::run {
namespace {

volatile std::sig_atomic_t signal_received = 0;

extern "C" void on_stop_signal(int signal_number) {
  signal_received = signal_number;
}

}  // namespace

std::string describe(StopReason reason) {
  switch (reason) {
    case StopReason::none:
      return "not stopped";
    case StopReason::signal:
      return "stopped by signal " + std::to_string(signal_received);
    case StopReason::stop_file:
      return "stopped by the STOP file";
    case StopReason::wall_clock:
      return "stopped at run.max_wall_seconds";
  }
  return "stopped";
}

StopMonitor::StopMonitor(std::filesystem::path output_dir, double max_wall_seconds)
    : stop_file_(std::move(output_dir) / "STOP"),
      max_wall_seconds_(max_wall_seconds),
      started_(std::chrono::steady_clock::now()) {
  signal_received = 0;
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGUSR1, on_stop_signal);
}

StopReason StopMonitor::poll(const parallel::Communicator& comm) const {
  StopReason local = StopReason::none;
  if (signal_received) local = StopReason::signal;
  if (comm.is_root() && local == StopReason::none) {
    std::error_code ec;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (std::filesystem::exists(stop_file_, ec))
      local = StopReason::stop_file;
    else if (elapsed > max_wall_seconds_)
      local = StopReason::wall_clock;
  }
  return static_cast<StopReason>(comm.max(static_cast<std::int64_t>(local)));
}

void StopMonitor::acknowledge(StopReason reason) const {
  if (reason != StopReason::stop_file) return;
  std::error_code ec;
  std::filesystem::remove(stop_file_, ec);
}

}  // namespace ringpatch::run
