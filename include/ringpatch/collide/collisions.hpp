// ringpatch/collide/collisions.hpp — the collision module of the step: the drift with time-ordered
// hard-sphere collisions (Perrine (2011) §2.1, §3.1) across boundaries and ranks, and the overlap
// census of §2.3.6.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ringpatch/collide/body_model.hpp"
#include "ringpatch/collide/cell_grid.hpp"
#include "ringpatch/collide/event_drift.hpp"
#include "ringpatch/collide/overlaps.hpp"
#include "ringpatch/config/settings.hpp"
#include "ringpatch/integrate/drift_module.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/scene.hpp"

// Across ranks every rank runs the events of its known set (its particles, ghosts and images,
// known_set.hpp); pair quantities are computed canonically, so a pair seen by two ranks is
// resolved identically by both, each applying it to its own particle (counted and logged once,
// by the owner of the lower id). The drift is then verified: every ghost whose path fed a local
// particle's events must have the history its owner computed, and no particle may have left its
// envelope. If either fails anywhere, all ranks redo the drift with wider envelopes (a bounded
// number of times), so the result is the one sequential time-ordered processing gives.
//
// Rigid aggregates take part the same way: a rank knows each body it meets whole (known_set.hpp),
// a body's members count as one in the verification (an event anywhere on it moves all of
// them), and the aggregate module takes each body's result from one rank (BodyOwner::end_drift).
namespace ringpatch::collide {

// An overlapping partner of a local particle, for the repulsion of overlap = "repel".
struct OverlapContact {
  std::size_t particle;  // local index
  Vec3 separation;       // partner centre (image) minus particle centre
  double partner_mass, partner_radius;
};

// A collision as written to the log (output.collision_log).
struct LoggedCollision {
  double time;  // s
  std::uint64_t first_id, second_id;
  double normal_speed;   // m/s
  std::int32_t outcome;  // Outcome
  std::int32_t image_x;
};

struct CollisionTotals {
  std::uint64_t steps = 0, collisions = 0, retries = 0, ghosts = 0, candidates = 0;
  std::uint64_t last_step = 0;  // collisions in the last drift
  double seconds = 0;           // in drift() and inspect()
  double known_set_seconds = 0, events_seconds = 0, census_seconds = 0;  // parts of it
  EnergyLedger energy;  // summed over the drifts of this rank (with aggregates: rank 0's)
};

// The module's parameters: [collisions] and output.collision_log.
struct CollisionSettings {
  Restitution restitution;
  double eps_t = 1;
  OverlapStrategy overlap = OverlapStrategy::repel;
  double search_margin = 0.5;  // radii
  bool keep_log = false;
  static CollisionSettings from(const config::Settings& settings);
};

class Collisions : public DriftModule {
 public:
  Collisions(const Scene& scene, const parallel::Communicator& comm,
             const CollisionSettings& settings);

  std::string name() const override { return "collisions"; }
  void drift(ParticleStore& particles, double time, double dt, StepStats& stats) override;
  // Keeps the particles in cell order (every sort_interval calls) and takes the overlap census.
  void inspect(ParticleStore& particles, double time, StepStats& stats) override;
  static constexpr int sort_interval = 8;

  // Rigid aggregates take part in the drift (their members are movers of their bodies): their
  // owner (the aggregate module) hands the drift a BodyModel.
  void attach(std::shared_ptr<BodyOwner> bodies) { bodies_ = std::move(bodies); }

  const std::vector<OverlapContact>& overlap_contacts() const { return contacts_; }
  // The collisions this rank logged since the last call (when the log is enabled).
  std::vector<LoggedCollision> take_log();
  const CollisionTotals& totals() const { return totals_; }

  // The event drift's settings (also used by tests that drive EventDrift directly).
  static DriftSettings settings_from(const Scene& scene, const CollisionSettings& settings);

 private:
  bool histories_agree(const KnownSet& known) const;
  // The steps of drift: the event drift on widening envelopes until it verifies; the
  // end-of-drift overlapping pairs kept for the inspection; this rank's particles written back;
  // the events counted and logged.
  KnownSet run_verified(const ParticleStore& drifting, double time, double dt);
  void keep_drift_pairs(const KnownSet& known);
  void write_back(const KnownSet& known, double dt, ParticleStore& particles) const;
  std::uint64_t count_events(const KnownSet& known, double time);
  // The census (and, for repulsion, the contacts) from overlapping pairs of a known set.
  void take_census(const KnownSet& known, const std::vector<OverlapPair>& pairs,
                   const ParticleStore& particles, StepStats& stats);

  Scene scene_;
  const parallel::Communicator& comm_;
  DriftSettings settings_;
  double search_margin_;
  bool keep_log_;
  EventDrift engine_;
  std::shared_ptr<BodyOwner> bodies_;
  CellGrid overlap_grid_;
  std::vector<OverlapContact> contacts_;
  std::vector<LoggedCollision> log_;
  CollisionTotals totals_;
  int inspections_ = 0;
  // The census of the end of the last drift: what the next inspection would find, unless it is
  // not zero (then the inspection searches again, for the contacts of the repulsion).
  std::optional<StepStats> drift_census_;
  // With aggregates on one rank the drift sees every particle: the pairs that overlap at its
  // end, sorted by ids. Wrapping and migration move no pair relative to its images, so the
  // inspection takes the census and the contacts from them instead of a static search.
  struct EndPair {
    std::uint64_t first, second;  // ids, first < second
    int image_x, image_y;
    Vec3 separation;  // second's image minus first
    double first_mass, first_radius, second_mass, second_radius;
  };
  std::optional<std::vector<EndPair>> drift_pairs_;
  void census_from_drift_pairs(const ParticleStore& particles, StepStats& stats);
};

}  // namespace ringpatch::collide
