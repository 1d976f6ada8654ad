// ringpatch/core/constants.hpp — physical constants (SI) and the cgs factors written to /Units.
#pragma once

#include <numbers>

namespace ringpatch::constants {

inline constexpr double gravitational_constant = 6.67430e-11;  // m^3 kg^-1 s^-2 (CODATA 2018)
inline constexpr double saturn_gm = 3.7931187e16;              // m^3 s^-2 (Jacobson et al. 2006)
inline constexpr double pi = std::numbers::pi;
inline constexpr double two_pi = 2.0 * std::numbers::pi;

// GADGET-style unit block: the files are in SI, readers expect cgs factors.
inline constexpr double unit_length_in_cm = 100.0;
inline constexpr double unit_mass_in_g = 1000.0;
inline constexpr double unit_time_in_s = 1.0;
inline constexpr double unit_velocity_in_cm_per_s = 100.0;

}  // namespace ringpatch::constants
