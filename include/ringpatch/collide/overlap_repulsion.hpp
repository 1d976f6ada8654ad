// ringpatch/collide/overlap_repulsion.hpp — the "repel" overlap strategy of Perrine (2011) §2.3.6
// as a force module: overlapping pairs feel a repulsion linear in depth instead of their gravity.
#pragma once

#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/integrate/force_module.hpp"

// Every overlapping pair of the collision module's census (not only pairs sharing a tree bucket) is
// repelled; the exact pair term is subtracted from whatever the tree gave, so a pair split across
// cells or ranks is treated the same.
//
// Relative acceleration along the line of centres: repel_factor * G (m1 + m2) / (R1 + R2)^3 *
// depth, i.e. repel_factor times the pair's contact gravity at full overlap; shared in inverse
// proportion to the masses, so momentum is conserved.
namespace ringpatch::collide {

// The repulsion's parameters: collisions.repel_factor, and whether (and with which softening)
// self-gravity's pair term is to be replaced.
struct RepulsionSettings {
  double repel_factor = 1;
  bool replaces_gravity = false;
  double softening = 0;  // m
  static RepulsionSettings from(const config::Settings& settings);
};

class OverlapRepulsion : public ForceModule {
 public:
  // `census` is the collision module whose inspection runs before the forces each step.
  OverlapRepulsion(const Collisions& census, const RepulsionSettings& settings);
  std::string name() const override { return "overlap repulsion"; }
  void add_accelerations(const ParticleStore& particles, double time,
                         AccelerationField& field) override;

 private:
  const Collisions& census_;
  double repel_factor_;
  bool replaces_gravity_;
  double softening2_;
};

}  // namespace ringpatch::collide
