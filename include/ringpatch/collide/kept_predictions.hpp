// ringpatch/collide/kept_predictions.hpp — which pair predictions an event on a rigid body
// leaves standing, and which of its members the event must touch. A pair predicted to have no
// contact keeps the clearance of its expansion (prediction_bound.hpp) and the path changes its
// bodies had summed then; each body sums its path changes over the drift and queues when its
// members' pairs fall due. The event drift asks, after an event on a body, for the members with
// a pair due (O(due) instead of O(members with partners)) and, per pair, whether it stands.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "ringpatch/collide/prediction_bound.hpp"

namespace ringpatch::collide {

// One side of a pair as the drift sees it now: its mover, its body slot (-1: free), that body's
// state stamp (EventDrift::body_changed), and whether the mover's path changed in this event.
struct PairSide {
  std::uint32_t mover = 0;
  std::int32_t body = -1;
  std::uint64_t state = 0;
  bool touched = false;
};

class KeptPredictions {
 public:
  // What a pair's last prediction left: the clearance of the expansion it found no contact on
  // (-inf: a contact queued, or no bound), its movers' bodies (-1: free) and the path changes
  // those had summed then.
  struct PairBound {
    double clearance = -std::numeric_limits<double>::infinity();
    double spent[2] = {0, 0};
    std::int32_t body[2] = {-1, -1};
    std::uint32_t first = 0;  // the mover of side 0
  };

  // Per drift: no pairs; the bodies there are tallied (their first predictions queue every
  // pair); a slot added later is not, and is touched whole at its first event.
  void start(std::size_t body_count);
  // A new candidate pair: its index (due at once on its member sides).
  std::uint32_t add_pair(const PairSide& a, const PairSide& b);
  PairBound& bound(std::uint32_t pair) { return pairs_[pair]; }

  // The body's path change from the motion last tracked to `now` (read at body state `state`)
  // is added to its sum (prediction_bound.hpp: path_change); a slot new here starts its sum.
  void track(std::uint32_t body, const BodyMotion& now, std::uint64_t state, double dt);

  // A prediction of the pair begins: no clearance until keep.
  void forget(std::uint32_t pair) {
    pairs_[pair].clearance = -std::numeric_limits<double>::infinity();
  }
  // The pair (a: the lower id's side) was predicted to have no contact, with this clearance;
  // kept only when each member side's body is tracked at its state.
  void keep(std::uint32_t pair, const PairSide& a, const PairSide& b, double clearance);
  // Whether the pair still has no contact: the same slots, tracked, free sides untouched, and
  // the bodies' path changes since the prediction summing to less than its clearance.
  bool stands(std::uint32_t pair, const PairSide& x, const PairSide& y) const;
  // Queues the pair on its member sides' bodies: at the sum that ends what is left of its
  // clearance (shared between two bodies), at once without one. A standing pair with a free
  // partner is queued already, unless its body's queue restarted in this event (`epoch`).
  void tally(std::uint32_t pair, const PairSide& x, const PairSide& y, bool standing,
             std::uint32_t epoch);

  // Whether the body's queue holds every pair of its members and its track is current: then an
  // event touches only the members take_due gives.
  bool spares(std::uint32_t body, std::uint64_t state) const;
  // Empties the body's queue: every pair of its members is about to be visited and queued.
  void restart(std::uint32_t body, std::uint32_t epoch);
  // Appends the movers with a pair due at the body's current sum (some may have left it).
  void take_due(std::uint32_t body, std::vector<std::uint32_t>& out);

 private:
  struct BodyTrack {
    BodyMotion motion;
    std::uint64_t state = ~std::uint64_t{0};  // none tracked yet
    double changed = 0;
  };
  struct Due {
    double at;
    std::uint32_t mover;
    bool operator<(const Due& o) const { return at > o.at; }  // std heaps: the least on top
  };
  void grow(std::size_t body);
  bool current(const PairSide& side) const {
    const auto b = static_cast<std::size_t>(side.body);
    return b < tracks_.size() && tracks_[b].state != ~std::uint64_t{0} &&
           tracks_[b].state == side.state;
  }
  void push_due(const PairSide& member, double at);

  std::vector<PairBound> pairs_;
  std::vector<BodyTrack> tracks_;         // per body slot
  std::vector<std::vector<Due>> dues_;    // per body slot: a min-heap on `at`
  std::vector<std::uint8_t> tallied_;     // per body slot: dues_ holds every pair
  std::vector<std::uint32_t> restarted_;  // per body slot: the event its queue restarted in
};

}  // namespace ringpatch::collide
