// src/collide/kept_predictions.cpp — the pairs' clearances and the bodies' queues of pairs
// falling due (kept_predictions.hpp).
#include "ringpatch/collide/kept_predictions.hpp"

#include <algorithm>

namespace ringpatch::collide {

void KeptPredictions::start(std::size_t body_count) {
  pairs_.clear();
  tracks_.assign(body_count, BodyTrack{});
  dues_.resize(body_count);
  for (std::vector<Due>& heap : dues_) heap.clear();
  tallied_.assign(body_count, 1);
  restarted_.assign(body_count, 0);
}

std::uint32_t KeptPredictions::add_pair(const PairSide& a, const PairSide& b) {
  const auto pair = static_cast<std::uint32_t>(pairs_.size());
  pairs_.emplace_back();
  for (const PairSide* side : {&a, &b})
    if (side->body >= 0) push_due(*side, -std::numeric_limits<double>::infinity());
  return pair;
}

void KeptPredictions::grow(std::size_t body) {
  if (body < tallied_.size()) return;
  tallied_.resize(body + 1, 0);
  restarted_.resize(body + 1, 0);
  dues_.resize(body + 1);
}

void KeptPredictions::track(std::uint32_t body, const BodyMotion& now, std::uint64_t state,
                            double dt) {
  if (tracks_.size() <= body) tracks_.resize(body + 1);
  BodyTrack& track = tracks_[body];
  if (track.state != ~std::uint64_t{0}) track.changed += path_change(track.motion, now, dt);
  track.motion = now;
  track.state = state;
}

void KeptPredictions::keep(std::uint32_t pair, const PairSide& a, const PairSide& b,
                           double clearance) {
  PairBound& bound = pairs_[pair];
  const PairSide* side[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    bound.body[k] = side[k]->body;
    bound.spent[k] = 0;
    if (side[k]->body < 0) continue;
    // Read from a state its track did not see (a contact revised on the exact paths moved the
    // body): the changes are counted from another motion, so nothing is spared.
    if (!current(*side[k])) return;
    bound.spent[k] = tracks_[static_cast<std::size_t>(side[k]->body)].changed;
  }
  bound.first = a.mover;
  bound.clearance = clearance;
}

bool KeptPredictions::stands(std::uint32_t pair, const PairSide& x, const PairSide& y) const {
  const PairBound& bound = pairs_[pair];
  if (!(bound.clearance > 0)) return false;
  const PairSide* side[2] = {&x, &y};
  if (bound.first != x.mover) std::swap(side[0], side[1]);
  double spent = 0;
  for (int s = 0; s < 2; ++s) {
    if (side[s]->body != bound.body[s]) return false;  // merged, freed or split since
    if (side[s]->body < 0) {
      // A free mover changes its path only in its own events, which predict all its pairs.
      if (side[s]->touched) return false;
      continue;
    }
    if (!current(*side[s])) return false;
    spent += tracks_[static_cast<std::size_t>(side[s]->body)].changed - bound.spent[s];
  }
  return spent < bound.clearance;
}

void KeptPredictions::tally(std::uint32_t pair, const PairSide& x, const PairSide& y, bool standing,
                            std::uint32_t epoch) {
  const PairBound& bound = pairs_[pair];
  const PairSide* side[2] = {&x, &y};
  // The clearance left: what the bound had less what its bodies' paths changed since.
  double left = bound.clearance > 0 ? bound.clearance : -1.0;
  int members = 0;
  for (const PairSide* s : side) {
    if (s->body < 0) continue;
    ++members;
    const int mine = bound.first == s->mover ? 0 : 1;
    if (s->body != bound.body[mine] || !current(*s))
      left = -1.0;
    else
      left -= tracks_[static_cast<std::size_t>(s->body)].changed - bound.spent[mine];
  }
  if (standing && members == 1) {
    const auto body = static_cast<std::size_t>(x.body >= 0 ? x.body : y.body);
    if (body >= restarted_.size() || restarted_[body] != epoch) return;
  }
  for (const PairSide* s : side) {
    if (s->body < 0) continue;
    push_due(*s, left > 0 ? tracks_[static_cast<std::size_t>(s->body)].changed + left / members
                          : -std::numeric_limits<double>::infinity());
  }
}

void KeptPredictions::push_due(const PairSide& member, double at) {
  const auto body = static_cast<std::size_t>(member.body);
  grow(body);
  if (!tallied_[body]) return;  // touched whole at its next event anyway
  dues_[body].push_back({at, member.mover});
  std::push_heap(dues_[body].begin(), dues_[body].end());
}

bool KeptPredictions::spares(std::uint32_t body, std::uint64_t state) const {
  return body < tallied_.size() && tallied_[body] && body < tracks_.size() &&
         tracks_[body].state == state;
}

void KeptPredictions::restart(std::uint32_t body, std::uint32_t epoch) {
  grow(body);
  dues_[body].clear();
  tallied_[body] = 1;
  restarted_[body] = epoch;
}

void KeptPredictions::take_due(std::uint32_t body, std::vector<std::uint32_t>& out) {
  std::vector<Due>& heap = dues_[body];
  const double changed = tracks_[body].changed;
  while (!heap.empty() && heap.front().at <= changed) {
    std::pop_heap(heap.begin(), heap.end());
    out.push_back(heap.back().mover);
    heap.pop_back();
  }
}

}  // namespace ringpatch::collide
