// src/core/progress.cpp — progress line and summary formatting.
#include "ringpatch/core/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ringpatch {

ProgressMeter::ProgressMeter(std::uint64_t particles, std::int64_t first_step,
                             std::int64_t final_step, double orbital_period, double dt)
    : particles_(particles),
      first_step_(first_step),
      final_step_(final_step),
      last_step_(first_step),
      period_(orbital_period),
      dt_(dt),
      start_(Clock::now()),
      last_(start_) {}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%02lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

std::string ProgressMeter::line(std::int64_t step, double time, std::uint64_t collisions,
                                std::uint64_t aggregates) {
  const auto now = Clock::now();
  const double interval = std::chrono::duration<double>(now - last_).count();
  const auto steps = std::max<std::int64_t>(1, step - last_step_);
  const double ms_per_step = 1e3 * interval / static_cast<double>(steps);
  const double rate =
      static_cast<double>(particles_) * static_cast<double>(steps) / std::max(interval, 1e-12);
  // At the pace of the last interval, not the run's mean: with aggregates a step costs more as
  // the bodies grow (a 3-orbit ring run promised 20 minutes for two hours of steps).
  const double eta =
      interval / static_cast<double>(steps) * static_cast<double>(final_step_ - step);
  last_ = now;
  last_step_ = step;
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "step %lld/%lld  t %.4f orb  dt %g s  coll %llu  agg %llu  %.3f ms/step  "
                "%.3g p-steps/s  ETA %s",
                static_cast<long long>(step), static_cast<long long>(final_step_), time / period_,
                dt_, static_cast<unsigned long long>(collisions),
                static_cast<unsigned long long>(aggregates), ms_per_step, rate,
                format_duration(eta).c_str());
  return buffer;
}

double ProgressMeter::particle_steps_per_second(std::int64_t step) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  return static_cast<double>(particles_) * static_cast<double>(step - first_step_) /
         std::max(elapsed, 1e-12);
}

std::string ProgressMeter::summary(std::int64_t step) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  char buffer[256];
  std::snprintf(
      buffer, sizeof buffer, "%lld steps of %llu particles in %.3f s wall: %.4g particle-steps/s",
      static_cast<long long>(step - first_step_), static_cast<unsigned long long>(particles_),
      elapsed, particle_steps_per_second(step));
  return buffer;
}

}  // namespace ringpatch
