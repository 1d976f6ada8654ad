// ringpatch/gravity/self_gravity.hpp — the self-gravity force module (Perrine (2011) §2.1: a
// parallel tree code; §3.1: opening angle 0.5, sheared replicas). Each step every rank builds a
// k-d tree of its particles, sends every other rank the essential part of it for that rank's
// domain (through every replica offset), and walks its buckets through its own tree and the
// received ones. Per-particle interaction counts are the cost weights of the ORB domains.
#pragma once

#include <cstdint>
#include <vector>

#include "ringpatch/config/settings.hpp"
#include "ringpatch/gravity/tree_walk.hpp"
#include "ringpatch/integrate/force_module.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::gravity {

// The defaults here are the double-precision reference the tests compare with (theta 0.5,
// bucket 16); the parameter table's defaults (gravity.precision = "float", bucket_size 48) are
// the measured fast setting at equal-or-better force error (docs/tradeoffs.md).
struct GravitySettings {
  double theta = 0.5;
  double softening = 0;
  int bucket_size = 16;
  int multipole_order = 4;
  int replicas = 1;
  bool single_precision = false;  // gravity.precision = "float"
  double accuracy = 0;            // gravity.accuracy (0: theta alone)
  static GravitySettings from(const config::Settings& settings);
};

class SelfGravity : public ForceModule {
 public:
  SelfGravity(const Scene& scene, const GravitySettings& settings,
              const parallel::Communicator& comm);

  std::string name() const override { return "self-gravity"; }
  void add_accelerations(const ParticleStore& particles, double time,
                         AccelerationField& field) override;
  const std::vector<double>* costs() const override { return &cost_; }

  // Of the last evaluation, per particle in the store's order.
  const std::vector<double>& potential() const { return potential_; }
  // Of the last evaluation, this rank.
  const WalkStats& stats() const { return stats_; }
  // Wall seconds of the last evaluation's phases on this rank.
  struct Timing {
    double tree = 0, exchange = 0, walk = 0;
  };
  const Timing& timing() const { return timing_; }
  // Over the run, this rank: evaluations, their phases' seconds and the bytes of essential trees
  // this rank sent (the communication volume of gravity; docs/scaling.md).
  struct Totals {
    std::uint64_t evaluations = 0, bytes_sent = 0;
    Timing seconds;
  };
  const Totals& totals() const { return totals_; }

 private:
  Scene scene_;
  GravitySettings settings_;
  const parallel::Communicator& comm_;
  std::vector<double> potential_, cost_;
  WalkStats stats_;
  Timing timing_;
  Totals totals_;
};

}  // namespace ringpatch::gravity
