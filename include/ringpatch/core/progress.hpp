// ringpatch/core/progress.hpp — the progress line (docs/command_line.md: step, time in orbits, dt,
// collisions in the step, aggregates, wall ms per step, particle-steps per second, ETA) and the
// final summary. Formatting only; the caller prints on rank 0.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace ringpatch {

class ProgressMeter {
 public:
  ProgressMeter(std::uint64_t particles, std::int64_t first_step, std::int64_t final_step,
                double orbital_period, double dt);

  // The line for `step`, measuring the interval since the previous call.
  std::string line(std::int64_t step, double time, std::uint64_t collisions,
                   std::uint64_t aggregates);
  // "N steps, wall s, particle-steps/s".
  std::string summary(std::int64_t step) const;
  double particle_steps_per_second(std::int64_t step) const;

 private:
  using Clock = std::chrono::steady_clock;
  std::uint64_t particles_;
  std::int64_t first_step_, final_step_, last_step_;
  double period_, dt_;
  Clock::time_point start_, last_;
};

std::string format_duration(double seconds);

}  // namespace ringpatch
