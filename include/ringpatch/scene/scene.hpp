// ringpatch/scene/scene.hpp — what is being simulated: the frame (sliding patch with Hill's
// equations, inertial, or periodic box), its orbital frequency and size, which physics modules are
// enabled, and the time span of the run. Built once from the resolved parameters; all
// contradictions between keys are reported here.
#pragma once

#include <cstdint>

#include "ringpatch/config/params.hpp"

namespace ringpatch {

using Frame = config::Frame;  // scene.frame

struct EnabledPhysics {
  bool gravity = false;
  bool collisions = false;
  bool aggregates = false;
  bool perturber = false;
};

struct Scene {
  Frame frame = Frame::patch;
  double central_gm = 0;
  double orbit_radius = 0;
  double omega = 0;    // orbital frequency of the patch centre, sqrt(GM / a^3)
  double omega_z = 0;  // vertical frequency (= omega for a point-mass planet)
  double lx = 0, ly = 0;
  int replicas = 0;
  EnabledPhysics enabled;
  double dt = 0;

  bool has_hill_terms() const { return frame == Frame::patch; }
  bool has_boundaries() const { return frame != Frame::inertial; }
  double orbital_period() const;

  static Scene from(const config::Params& params);
};

// The run's span in steps from the start time of its initial state (run.orbits or run.t_end).
std::int64_t final_step(const config::Params& params, const Scene& scene, double start_time);

}  // namespace ringpatch
