// ringpatch/gravity/perturber.hpp — an external perturber (Perrine (2011) §5.1.1): a point mass on
// its own orbit about the planet, moving through the patch on the epicycle of Hill's equations,
// acting on the particles through its gravity only. It is not a particle: not replicated, no
// collisions, no back-reaction (Newton's third law is given up, an error of order the particles'
// mass over the perturber's); an embedded moonlet is the alternative (a large particle).
#pragma once

#include <string>

#include "ringpatch/config/settings.hpp"
#include "ringpatch/core/vector.hpp"
#include "ringpatch/integrate/force_module.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::gravity {

struct PerturberOrbit {
  double mass = 0;          // kg
  double x = 0, y = 0;      // guiding centre at t = 0 (m)
  double eccentricity = 0;  // epicycle amplitude a e (a the patch's orbit radius)
  double inclination = 0;   // vertical amplitude a i (rad)
  double phase = 0;         // epicyclic phase at t = 0 (rad)
  double radius = 0;        // m: inside, the field of a uniform sphere (0: a point mass)

  static PerturberOrbit from(const config::Settings& settings);
};

class Perturber final : public ForceModule {
 public:
  Perturber(const Scene& scene, const PerturberOrbit& orbit);
  std::string name() const override { return "perturber"; }
  // Hill's epicycle about the guiding centre, which drifts with the shear:
  //   x = x0 - a e cos(Omega t + phase),  y = y0 - (3/2) Omega x0 t + 2 a e sin(Omega t + phase),
  //   z = a i sin(Omega_z t + phase)   (so that t = 0, phase 0 is its pericentre, inward).
  Vec3 position(double time) const;
  Vec3 velocity(double time) const;
  void add_accelerations(const ParticleStore& particles, double time,
                         AccelerationField& field) override;

 private:
  Scene scene_;
  PerturberOrbit orbit_;
};

}  // namespace ringpatch::gravity
