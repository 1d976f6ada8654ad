// ringpatch/aggregate/aggregates.hpp — the aggregate module of the step (Perrine (2011) §2.2,
// §2.3): owns the rigid bodies of a run and plugs them into the kicks, the drift and the
// boundaries.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ringpatch/aggregate/drift_bodies.hpp"
#include "ringpatch/aggregate/loads.hpp"
#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/aggregate/rotation.hpp"
#include "ringpatch/aggregate/sticking_rules.hpp"
#include "ringpatch/collide/body_model.hpp"
#include "ringpatch/collide/known_set.hpp"
#include "ringpatch/config/settings.hpp"
#include "ringpatch/core/particle_store.hpp"
#include "ringpatch/integrate/body_module.hpp"
#include "ringpatch/integrate/drift_module.hpp"
#include "ringpatch/integrate/leapfrog.hpp"
#include "ringpatch/parallel/communicator.hpp"
#include "ringpatch/scene/random_wrap.hpp"
#include "ringpatch/scene/scene.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"

// How the bodies enter each part of the step:
//   opening kick  -> COM kicked like a particle (same leapfrog code, on a store of COMs), angular
//                    momentum kicked by half the torque; members take their rigid drift velocities
//   drift         -> with collisions: the event drift moves and changes the bodies (DriftBodies);
//                    without: COMs drift straight, Euler's equations turn the bodies
//   boundaries    -> members wrap as particles (position/velocity "#1"), COMs wrap as points
//   forces        -> COM acceleration and torque from the members' accelerations (loads.hpp)
//   closing kick  -> COM and angular momentum kicked; bond stress test (liberation and the
//                    split into connected groups); members take their rigid velocities, P_y, spin.
// Torque enters as kicks around a torque-free Euler drift: the rotational analogue of the
// leapfrog (second order and time-symmetric), where the dissertation passes the torque into its
// Runge-Kutta; the Runge-Kutta integrates eqs. (2.3), (2.4) either way.
//
// Work on an aggregate is proportional to its member count; the per-step passes over all
// particles are one id -> index table.
//
// Several ranks: between drifts the bodies are replicated — every rank holds all of them and
// changes them in the same way — while members are particles like any other, owned by the rank
// of their position. The members' accelerations are summed into a table every rank holds (one
// all-reduce), so loads, torques and stress decisions are the same bits everywhere; each rank
// places its own members. In the collision drift each rank runs the bodies it meets (whole), and
// each body's result comes from the rank owning its lowest-id member (end_drift).
namespace ringpatch::aggregate {

// The /Aggregates rows of a file (docs/file_formats.md), plus what an exact read-back needs: each
// body's members (ids) and their body-frame offsets, the COM's P_y, and the next free id.
struct AggregateTable {
  std::vector<RigidBody> bodies;
  std::int64_t next_id = 0;
  // Rows without members (an initial-conditions file) carry a spin to start the body with.
  bool spins_given = true;
};

struct AggregateTotals {
  std::uint64_t merges = 0, liberations = 0, stress_liberations = 0, refinements = 0, misses = 0,
                jammed = 0;
  // Events after which a body's listed members needed no search (DriftBodies), and the
  // members wrongly spared so, counted only with verify_listings (tests).
  std::uint64_t listings_kept = 0, listing_violations = 0;
  // Pair predictions the path bound spared after events on bodies, and those that would have
  // queued a contact, counted only with verify_listings (tests).
  std::uint64_t predictions_kept = 0, prediction_violations = 0;
  double seconds = 0;
};

// The module's parameters ([aggregates]).
struct AggregateSettings {
  Strength strength;
  StickingRules rules;
  bool refine_contacts = true;
  bool quartic = false;  // aggregates.prediction = "quartic"
  double rotation_tolerance = 1e-10;
  static AggregateSettings from(const config::Settings& settings);
};

class Aggregates final : public BodyModule, public collide::BodyOwner {
 public:
  Aggregates(const Scene& scene, const parallel::Communicator& comm,
             const AggregateSettings& settings);

  // Bodies from the particles' AggregateIDs: from `stored` when it describes them (exact), else
  // assembled from the members' positions, velocities and spins. Members are then placed on their
  // bodies (positions, velocities, spins, P_y).
  void adopt(ParticleStore& particles, double time, const AggregateTable* stored);

  void after_opening_kick(ParticleStore& particles, double time) override;
  // The drift when no collision module runs.
  void drift(ParticleStore& particles, double time, double dt) override;
  // The collision drift's view of the bodies with a member among the movers; attaches members
  // to the movers, and adds movers placed from the body for members this rank was not sent.
  collide::BodyModel& begin_drift(std::vector<collide::Mover>& movers, double time,
                                  double dt) override;
  // How far each particle of `store` may stray from its straight drift path (members: their arm's
  // turn).
  const std::vector<double>& extra_reach(const ParticleStore& store, double dt) override;
  // Every body's COM, sorted by id.
  const std::vector<collide::BodyCentre>& body_centres() override;
  // Collective. Takes back the bodies after the drift, each from the rank owning its lowest-id
  // member, numbers the bodies made in the drift, and writes the members' aggregate ids.
  void end_drift(const std::vector<collide::Mover>& movers, ParticleStore& particles) override;
  // After the particles' wrap: the COMs wrap (with `random`, a body whose guiding centre left
  // downstream re-enters with a fresh epicycle first, its members placed on it at once).
  void after_wrap(double time, ParticleStore& particles, RandomWrap* random,
                  std::int64_t step) override;
  // COM accelerations and torques from the accelerations at the current positions.
  void take_loads(const ParticleStore& particles, const AccelerationField& accelerations) override;
  void after_closing_kick(ParticleStore& particles, const AccelerationField& accelerations,
                          double time, StepStats& stats) override;

  const std::vector<RigidBody>& bodies() const { return bodies_; }
  AggregateTable table() const { return {bodies_, next_id_}; }
  const AggregateTotals& totals() const { return totals_; }
  // Tests: the collision drift checks each search its bodies' listings spare (DriftBodies).
  void verify_listings(bool on) { verify_listings_ = on; }
  // Members in bodies, and the frozen overlaps inside them (Perrine (2011) §2.3.6).
  std::uint64_t member_count() const;
  collide::OverlapStats frozen() const;

 private:
  // The COMs into the patch (randomly re-entered first with `random`).
  void wrap_centres(double time, RandomWrap* random, std::int64_t step);
  // id -> index in `particles`, npos for ids not there (another rank's).
  void index_particles(const ParticleStore& particles);
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t index_of(std::uint64_t id) const {
    return id < index_of_id_.size() ? index_of_id_[id] : npos;
  }
  // Members' positions (wrapped, "#1"), velocities (rigid; `drift_velocity` picks the COM's), spin,
  // P_y and aggregate id from their bodies.
  void place_members(ParticleStore& particles, double time, bool drifting);
  // A body's point (unwrapped, with its velocity) put back into the patch at time t: the wrapped
  // ("#1") position and velocity, the box it was in, and P_y = v_y + 2 Omega x at a step boundary.
  struct Wrapped {
    Vec3 position, velocity;
    int box_x, box_y;
    double momentum_y;
  };
  Wrapped wrap_point(const Vec3& unwrapped, const Vec3& velocity, double time) const;
  // COM store for the leapfrog kernels, and back.
  ParticleStore centres() const;
  void take_centres(const ParticleStore& centres);
  // Half kick of the COMs (opening or closing leapfrog kernel) and of the angular momenta.
  void kick(bool opening);
  void stress_test(ParticleStore& particles, const AccelerationField& accelerations, double time);
  // The rank that sums body b's loads and decides its stress failures (its id modulo the ranks:
  // known to every rank without asking, and kept while the body keeps its id).
  std::size_t load_owner(std::size_t b) const {
    return static_cast<std::uint64_t>(bodies_[b].id) % static_cast<std::uint64_t>(comm_.size());
  }
  bool owns_loads(std::size_t b) const {
    return load_owner(b) == static_cast<std::size_t>(comm_.rank());
  }
  // Every body's members that fail under their loads (in member order), decided by its owner.
  std::vector<std::vector<std::size_t>> stress_failures() const;

  Scene scene_;
  const parallel::Communicator& comm_;
  ShearedBoundary boundary_;
  double frame_rate_;
  TidalField tides_;
  Strength strength_;
  StickingRules rules_;
  bool refine_, quartic_;
  bool verify_listings_ = false;
  std::unique_ptr<RotationIntegrator> rotation_;
  std::vector<RigidBody> bodies_;  // in id order, settled (RigidBody::settle_offsets)
  std::vector<BodyLoad> loads_;
  // The members' accelerations of the bodies whose loads this rank owns, body after body.
  std::vector<Vec3> member_accelerations_;
  std::vector<std::size_t> first_member_;  // of body b in member_accelerations_ (if owned)
  AccelerationField com_accelerations_;
  std::int64_t next_id_ = 0;
  std::vector<std::size_t> index_of_id_;
  std::vector<double> extra_reach_;
  std::vector<collide::BodyCentre> centres_;
  DriftBodies drifting_;  // the bodies during a collision drift (begin_drift .. end_drift)
  AggregateTotals totals_;
};

}  // namespace ringpatch::aggregate
