// src/aggregate/rigid_body.cpp — assembling rigid aggregates from their members, and liberation:
// splitting the rest into touching groups, or keeping it one body with holes (Perrine (2011) §2.2).
#include "ringpatch/aggregate/rigid_body.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/disjoint_sets.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch::aggregate {

Mat3 RigidBody::inertia() const {
  return orientation * moments.asDiagonal() * orientation.transpose();
}

Mat3 RigidBody::inverse_inertia() const {
  return orientation * moments.cwiseInverse().asDiagonal() * orientation.transpose();
}

Vec3 RigidBody::angular_momentum() const {
  return orientation * moments.cwiseProduct(spin);
}

void RigidBody::set_angular_momentum(const Vec3& momentum) {
  spin = moments.cwiseInverse().cwiseProduct(orientation.transpose() * momentum);
}

void RigidBody::settle_offsets() {
  stored_reach = 0;
  for (std::size_t k = 0; k < members.size(); ++k) {
    members[k].offset = offset(k);
    stored_reach = std::max(stored_reach, members[k].offset.norm() + members[k].radius);
  }
  stored_axes = Mat3::Identity();
  stored_shift = Vec3::Zero();
}

MemberState RigidBody::member_state(std::size_t k, double frame_rate) const {
  const Vec3 d = arm(k);
  return {members[k].id,
          members[k].mass,
          members[k].radius,
          centre + d,
          velocity + patch_spin(frame_rate).cross(d),
          space_spin()};
}

std::size_t lowest_member(const RigidBody& body) {
  std::size_t lowest = 0;
  for (std::size_t k = 1; k < body.members.size(); ++k)
    if (body.members[k].id < body.members[lowest].id) lowest = k;
  return lowest;
}

RigidBody assemble(const std::vector<MemberState>& members, double frame_rate, std::int64_t id) {
  if (members.size() < 2) throw Error(ExitCode::internal, "an aggregate needs two members");
  RigidBody b;
  b.id = id;
  Vec3 weighted_position = Vec3::Zero(), momentum = Vec3::Zero();
  for (const MemberState& m : members) {
    b.mass += m.mass;
    weighted_position += m.mass * m.position;
    momentum += m.mass * m.velocity;
  }
  b.centre = weighted_position / b.mass;
  b.velocity = momentum / b.mass;
  // Inertia and inertial angular momentum about the COM (patch axes, aligned with space axes).
  const Vec3 frame(0, 0, frame_rate);
  Mat3 inertia = Mat3::Zero();
  Vec3 angular = Vec3::Zero();
  for (const MemberState& m : members) {
    const Vec3 d = m.position - b.centre;
    const double own = 0.4 * m.mass * m.radius * m.radius;  // (2/5) m R^2 of a uniform sphere
    inertia +=
        own * Mat3::Identity() + m.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
    angular += m.mass * d.cross(m.velocity - b.velocity + frame.cross(d)) + own * m.spin;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia);
  b.moments = solver.eigenvalues();
  b.orientation = solver.eigenvectors();
  if (b.orientation.determinant() < 0) b.orientation.col(2) *= -1;  // right-handed body axes
  b.set_angular_momentum(angular);
  b.members.reserve(members.size());
  for (const MemberState& m : members) {
    const Vec3 d = m.position - b.centre;
    b.members.push_back({m.id, b.orientation.transpose() * d, m.mass, m.radius});
    b.stored_reach = std::max(b.stored_reach, d.norm() + m.radius);
  }
  return b;
}

namespace {

// A part entering a merge: its mass, COM state, inertia tensor about its COM and inertial angular
// momentum about it (patch axes).
struct Part {
  double mass;
  Vec3 centre, velocity;
  Mat3 inertia;
  Vec3 angular;
};

// Steiner's theorem: the inertia of a point mass m at d from the axis point.
Mat3 point_inertia(double m, const Vec3& d) {
  return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

// `body` becomes the union of itself and `guest`, whose members (`guest_members`) sit at
// `guest_arms` (patch axes) from its COM; offsets are then about the new COM in the new principal
// axes.
void combine(RigidBody& body, const Part& guest, double frame_rate,
             const std::vector<Vec3>& guest_arms, const std::vector<Member>& guest_members) {
  const Vec3 frame(0, 0, frame_rate);
  const Part host{body.mass, body.centre, body.velocity, body.inertia(), body.angular_momentum()};
  const double mass = host.mass + guest.mass;
  const Vec3 centre = (host.mass * host.centre + guest.mass * guest.centre) / mass;
  const Vec3 velocity = (host.mass * host.velocity + guest.mass * guest.velocity) / mass;
  Mat3 inertia = Mat3::Zero();
  Vec3 angular = Vec3::Zero();
  for (const Part* part : {&host, &guest}) {
    // About the new COM: each part's own terms plus those of its mass at its COM (the cross
    // terms vanish: each part's members' moments about its own COM sum to zero).
    const Vec3 d = part->centre - centre;
    inertia += part->inertia + point_inertia(part->mass, d);
    angular += part->angular + part->mass * d.cross(part->velocity - velocity + frame.cross(d));
  }
  const Mat3 old_orientation = body.orientation;
  const Vec3 host_shift = host.centre - centre, guest_shift = guest.centre - centre;
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia);
  body.mass = mass;
  body.centre = centre;
  body.velocity = velocity;
  body.moments = solver.eigenvalues();
  body.orientation = solver.eigenvectors();
  if (body.orientation.determinant() < 0) body.orientation.col(2) *= -1;  // right-handed axes
  body.set_angular_momentum(angular);
  // New offsets: o' = Lambda'^T (Lambda o + shift). The host's stored frame takes this map
  // (O(1)); a joining member is stored as o = stored_axes^T (o' - stored_shift), stored_axes
  // being a rotation to round-off.
  const Mat3 back = body.orientation.transpose();
  const Mat3 turn = back * old_orientation;
  body.stored_axes = turn * body.stored_axes;
  body.stored_shift = turn * body.stored_shift + back * host_shift;
  const Mat3 to_stored = body.stored_axes.transpose();
  for (std::size_t k = 0; k < guest_members.size(); ++k) {
    Member m = guest_members[k];
    m.offset = to_stored * (back * (guest_arms[k] + guest_shift) - body.stored_shift);
    body.stored_reach = std::max(body.stored_reach, m.offset.norm() + m.radius);
    body.members.push_back(m);
  }
}

}  // namespace

void absorb(RigidBody& body, const MemberState& joining, double frame_rate) {
  const double own = 0.4 * joining.mass * joining.radius * joining.radius;  // (2/5) m R^2
  combine(body,
          {joining.mass, joining.position, joining.velocity, own * Mat3::Identity(),
           own * joining.spin},
          frame_rate, {Vec3::Zero()}, {{joining.id, Vec3::Zero(), joining.mass, joining.radius}});
}

void absorb(RigidBody& body, const RigidBody& joining, double frame_rate) {
  std::vector<Vec3> arms(joining.members.size());
  for (std::size_t k = 0; k < arms.size(); ++k) arms[k] = joining.arm(k);
  combine(body,
          {joining.mass, joining.centre, joining.velocity, joining.inertia(),
           joining.angular_momentum()},
          frame_rate, arms, joining.members);
}

namespace {
constexpr std::size_t max_neighbourhood = 1024;  // stays_connected_without; ~170 around 1 m

// Whether two members' centres are closer than (R_a + R_b) reach_factor: "touching" with
// 1 + tolerance, overlapping with 1 - tolerance.
bool closer_than(const Member& a, const Member& b, double reach_factor) {
  const double reach = (a.radius + b.radius) * reach_factor;
  return (a.offset - b.offset).squaredNorm() < reach * reach;
}
}  // namespace

void for_each_close_pair(const RigidBody& body, double reach_factor,
                         const std::function<void(std::size_t, std::size_t)>& f) {
  // Sweep and prune along the body's longest extent: members sorted by that coordinate, each
  // compared only with those ahead of it within the largest reach (a slab a few radii thick).
  const std::size_t n = body.members.size();
  if (n < 2) return;
  Vec3 low = body.members[0].offset, high = low;
  double largest = 0;
  for (const Member& m : body.members) {
    low = low.cwiseMin(m.offset);
    high = high.cwiseMax(m.offset);
    largest = std::max(largest, m.radius);
  }
  int axis = 0;
  (high - low).maxCoeff(&axis);
  std::vector<std::pair<double, std::size_t>> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = {body.members[k].offset[axis], k};
  std::sort(order.begin(), order.end());
  const double slab = 2 * largest * reach_factor;
  for (std::size_t u = 0; u < n; ++u) {
    const Member& a = body.members[order[u].second];
    for (std::size_t w = u + 1; w < n && order[w].first - order[u].first < slab; ++w) {
      const Member& b = body.members[order[w].second];
      if (closer_than(a, b, reach_factor))
        f(std::min(order[u].second, order[w].second), std::max(order[u].second, order[w].second));
    }
  }
}

namespace {
// Calls f(j, k) for every pair for which closer_than(reach_factor) holds, in no fixed order (for
// callers whose result does not depend on it). Sweep and prune over the members' intervals
// [x - R f, x + R f] along the longest extent: a large member widens only its own window, not
// everyone's (for_each_close_pair's slab is twice the largest radius for all members).
template <class F>
void for_each_touching_pair(const std::vector<Member>& members, double reach_factor, F&& f) {
  const std::size_t n = members.size();
  if (n < 2) return;
  Vec3 low = members[0].offset, high = low;
  for (const Member& m : members) {
    low = low.cwiseMin(m.offset);
    high = high.cwiseMax(m.offset);
  }
  int axis = 0;
  (high - low).maxCoeff(&axis);
  const double grow = reach_factor * (1 + 1e-9);  // round-off never drops a touching pair
  struct Span {
    double lo, hi;
    std::size_t k;
  };
  std::vector<Span> spans(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = members[k].offset[axis], r = members[k].radius * grow;
    spans[k] = {x - r, x + r, k};
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.lo < b.lo; });
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t w = u + 1; w < n && spans[w].lo <= spans[u].hi; ++w)
      if (closer_than(members[spans[u].k], members[spans[w].k], reach_factor))
        f(spans[u].k, spans[w].k);
}
}  // namespace

namespace {
// Members (a subset, by index) binned in cubic cells no narrower than `width`, the longest
// distance at which two of them touch: touching members then sit in the same or adjacent cells,
// so each looks at its 27 cells (a few dozen members in a packed body) instead of a slab across
// the whole body. Built by counting sort, O(members).
class TouchCells {
 public:
  TouchCells(const std::vector<Member>& members, const std::vector<std::size_t>& subset,
             double width) {
    const std::size_t count = subset.size();
    Vec3 low = members[subset[0]].offset, high = low;
    for (std::size_t k : subset) {
      low = low.cwiseMin(members[k].offset);
      high = high.cwiseMax(members[k].offset);
    }
    // Never more than ~8 cells per member (a sparse or elongated set).
    const Vec3 extent = high - low;
    const double budget = 8.0 * static_cast<double>(count) + 64.0;
    width = std::max(
        width, std::cbrt((extent[0] + width) * (extent[1] + width) * (extent[2] + width) / budget));
    if (!(width > 0)) width = 1;  // members of no size in one point
    width *= 1 + 1e-9;            // round-off never puts touching members two cells apart
    for (int a = 0; a < 3; ++a) {
      low_[a] = low[a];
      inverse_[a] = 1.0 / width;
      n_[a] = static_cast<int>(extent[a] * inverse_[a]) + 1;
    }
    cell_.resize(count);
    start_.assign(static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) *
                          static_cast<std::size_t>(n_[2]) +
                      1,
                  0);
    for (std::size_t u = 0; u < count; ++u) {
      const Vec3& o = members[subset[u]].offset;
      for (int a = 0; a < 3; ++a)
        cell_[u][a] = std::min(n_[a] - 1, static_cast<int>((o[a] - low_[a]) * inverse_[a]));
      ++start_[index(cell_[u][0], cell_[u][1], cell_[u][2]) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(count);
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t u = 0; u < count; ++u)
      order_[fill[index(cell_[u][0], cell_[u][1], cell_[u][2])]++] = u;
  }
  // Calls f(w) for every w (a position in the subset) in u's cell and the 26 around it,
  // u itself included.
  template <class F>
  void for_each_near(std::size_t u, F&& f) const {
    const std::array<int, 3>& c = cell_[u];
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, n_[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, n_[1] - 1); ++y) {
        const std::size_t first = index(std::max(c[0] - 1, 0), y, z);
        const std::size_t last = index(std::min(c[0] + 1, n_[0] - 1), y, z);
        for (std::size_t k = start_[first]; k < start_[last + 1]; ++k) f(order_[k]);
      }
  }

 private:
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(n_[1]) +
            static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(n_[0]) +
           static_cast<std::size_t>(x);
  }
  double low_[3] = {0, 0, 0}, inverse_[3] = {1, 1, 1};
  int n_[3] = {1, 1, 1};
  std::vector<std::array<int, 3>> cell_;  // by position in the subset
  std::vector<std::size_t> start_;        // cell c holds order_[start_[c], start_[c + 1])
  std::vector<std::size_t> order_;        // positions in the subset, by cell
};

// Members this close in size share the cells of the largest reach; a much larger member (a
// moonlet) would make every cell hold it and its surroundings: the sweep of intervals then.
bool similar_radii(const std::vector<Member>& members, double& largest) {
  double smallest = std::numeric_limits<double>::infinity();
  largest = 0;
  for (const Member& m : members) {
    smallest = std::min(smallest, m.radius);
    largest = std::max(largest, m.radius);
  }
  return largest <= 2 * smallest;
}
}  // namespace

std::vector<std::vector<std::size_t>> connected_components(const RigidBody& body,
                                                           double tolerance) {
  const std::size_t n = body.members.size();
  DisjointSets<std::size_t> touching(n);  // joined over touching pairs
  // The groups (each in member order, in order of their first member) depend only on which
  // pairs touch, not on the order they are joined in.
  const double reach_factor = 1 + tolerance;
  double largest = 0;
  if (n >= 2 && similar_radii(body.members, largest)) {
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), 0);
    const TouchCells cells(body.members, all, 2 * largest * reach_factor);
    for (std::size_t j = 0; j < n; ++j)
      cells.for_each_near(j, [&](std::size_t k) {
        if (k > j && closer_than(body.members[j], body.members[k], reach_factor))
          touching.unite(j, k);
      });
  } else {
    for_each_touching_pair(body.members, reach_factor,
                           [&](std::size_t j, std::size_t k) { touching.unite(j, k); });
  }
  std::vector<std::vector<std::size_t>> groups;
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> group_of_root(n, none);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t& group = group_of_root[touching.find(k)];
    if (group == none) {
      group = groups.size();
      groups.emplace_back();
    }
    groups[group].push_back(k);
  }
  return groups;
}

namespace {
// Whether every one of `ends` (indices into `near`) is reached from the first through touching
// members of `near` (touching: closer_than with reach_factor, never `width` or more apart).
// Breadth-first, each member compared only with those in its cell and the adjacent ones
// (TouchCells): the same graph as comparing every pair, at a fraction of the O(near^2) cost.
bool all_reached(const std::vector<Member>& members, const std::vector<std::size_t>& near,
                 const std::vector<std::size_t>& ends, double width, double reach_factor) {
  const TouchCells cells(members, near, width);
  std::vector<std::uint8_t> reached(near.size(), 0);
  std::vector<std::size_t> queue{ends[0]};
  reached[ends[0]] = 1;
  std::size_t ends_left = ends.size() - 1;
  std::vector<std::uint8_t> is_end(near.size(), 0);
  for (std::size_t u : ends) is_end[u] = 1;
  for (std::size_t head = 0; head < queue.size() && ends_left > 0; ++head) {
    const Member& from = members[near[queue[head]]];
    cells.for_each_near(queue[head], [&](std::size_t u) {
      if (reached[u] || !closer_than(from, members[near[u]], reach_factor)) return;
      reached[u] = 1;
      if (is_end[u]) --ends_left;
      queue.push_back(u);
    });
  }
  return ends_left == 0;
}
}  // namespace

bool stays_connected_without(const RigidBody& body, const std::vector<std::size_t>& leaving,
                             double tolerance) {
  const std::vector<Member>& members = body.members;
  double largest = 0;
  for (const Member& m : members) largest = std::max(largest, m.radius);
  std::vector<bool> leaves(members.size(), false);
  for (std::size_t k : leaving) leaves[k] = true;
  // The neighbourhood: remaining members within three diameters of a leaving one's surface, where
  // the detours around it run in a packed body; `ends` are the ones touching a leaving member.
  const double around = 6 * largest * (1 + tolerance);
  std::vector<std::size_t> near, ends;
  for (std::size_t j = 0; j < members.size(); ++j) {
    if (leaves[j]) continue;
    bool is_near = false, is_end = false;
    for (std::size_t k : leaving) {
      // One squared distance for both tests (closer_than's, to the same bits).
      const double d2 = (members[j].offset - members[k].offset).squaredNorm();
      const double reach = members[k].radius + around;
      const double touch = (members[j].radius + members[k].radius) * (1 + tolerance);
      is_near = is_near || d2 < reach * reach;
      is_end = is_end || d2 < touch * touch;
    }
    if (is_near) near.push_back(j);
    if (is_end) ends.push_back(near.size() - 1);  // an end is near: its index in `near`
  }
  if (ends.size() < 2) return true;  // a leaf (or an isolated member) disconnects nothing
  // With a member much larger than the leaving one (a moonlet in the body) the neighbourhood may
  // hold the whole body, and the split's O(n log n) is cheaper.
  if (near.size() > max_neighbourhood) return false;
  return all_reached(members, near, ends, 2 * largest * (1 + tolerance), 1 + tolerance);
}

collide::OverlapStats frozen_overlaps(const RigidBody& body, double tolerance) {
  collide::OverlapStats out;
  for_each_close_pair(body, 1 - tolerance, [&](std::size_t j, std::size_t k) {
    const Member &a = body.members[j], &b = body.members[k];
    out.add(a.radius, b.radius, (a.offset - b.offset).norm());
  });
  return out;
}

namespace {

// `body` without a part of mass `leaving_mass` whose first moment about the COM is
// `first_moment` and whose inertia about the COM is `leaving_inertia` (patch axes), the rest
// staying one rigid body (Perrine (2011) §2.2): its mass, COM, the rigid velocity at the new COM,
// the inertia moved there (Steiner) and re-diagonalised, the same inertial spin, and the stored
// frame for the new COM and axes (O(1): no offset rewritten). The members are the caller's.
void take_away(RigidBody& body, double leaving_mass, const Vec3& first_moment,
               const Mat3& leaving_inertia, double frame_rate) {
  const double mass = body.mass - leaving_mass;
  const Vec3 shift = -first_moment / mass;  // new COM - old COM
  const Vec3 space_spin = body.space_spin();
  const Mat3 inertia = body.inertia() - leaving_inertia - point_inertia(mass, shift);
  const Mat3 old_orientation = body.orientation;
  body.velocity += body.patch_spin(frame_rate).cross(shift);
  body.mass = mass;
  body.centre += shift;  // callers set P_y for the new COM
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia);
  body.moments = solver.eigenvalues();
  body.orientation = solver.eigenvectors();
  if (body.orientation.determinant() < 0) body.orientation.col(2) *= -1;  // right-handed axes
  const Mat3 back = body.orientation.transpose();
  body.spin = back * space_spin;
  // o' = Lambda'^T (Lambda o - shift), folded into the stored frame.
  const Mat3 turn = back * old_orientation;
  body.stored_axes = turn * body.stored_axes;
  body.stored_shift = turn * body.stored_shift - back * shift;
}

// The mass, first moment and inertia about the COM (patch axes) of member k, for take_away.
struct Leaving {
  double mass = 0;
  Vec3 first_moment = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
  void add(const RigidBody& body, std::size_t k) {
    const Member& m = body.members[k];
    const Vec3 d = body.arm(k);
    const double own = 0.4 * m.mass * m.radius * m.radius;  // (2/5) m R^2 of a uniform sphere
    mass += m.mass;
    first_moment += m.mass * d;
    inertia += own * Mat3::Identity() + point_inertia(m.mass, d);
  }
};

// The members `leaves` marks removed from a body that stays one rigid body, holes and all
// (take_away). When most of the mass leaves, the remainder is summed afresh instead (assemble),
// so the round-off of the subtraction never exceeds twice that of a fresh sum. `rest_states`
// gives the remaining members' states (only needed for the fresh sum).
RigidBody without_members(const RigidBody& body, const std::vector<bool>& leaves,
                          const std::function<std::vector<MemberState>()>& rest_states,
                          double frame_rate) {
  Leaving leaving;
  for (std::size_t k = 0; k < body.members.size(); ++k)
    if (leaves[k]) leaving.add(body, k);
  if (body.mass - leaving.mass < 0.5 * body.mass) {
    RigidBody fresh = assemble(rest_states(), frame_rate, body.id);
    fresh.momentum_y = body.momentum_y;
    return fresh;
  }
  RigidBody out = body;
  take_away(out, leaving.mass, leaving.first_moment, leaving.inertia, frame_rate);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < body.members.size(); ++k)
    if (!leaves[k]) out.members[kept++] = body.members[k];
  out.members.resize(kept);
  out.settle_offsets();  // break_up's parts are settled bodies
  return out;
}

}  // namespace

bool detachable(const RigidBody& body, std::size_t k) {
  return body.members.size() >= 3 && !(body.mass - body.members[k].mass < 0.5 * body.mass);
}

MemberState detach(RigidBody& body, std::size_t k, double frame_rate) {
  const MemberState freed = body.member_state(k, frame_rate);
  Leaving leaving;
  leaving.add(body, k);
  take_away(body, leaving.mass, leaving.first_moment, leaving.inertia, frame_rate);
  body.members[k] = body.members.back();
  body.members.pop_back();
  return freed;
}

namespace {
// assemble() of the members `from` of `body` in the states break_up gives them (the body's rigid
// motion: position C + Lambda o, velocity V + patch spin x Lambda o, the body's inertial spin),
// computed term for term as assemble computes it — the same sums in the same order, so the same
// bits — without building the states (a fifth of the memory traffic of a large body's split).
RigidBody assemble_moving(const RigidBody& body, const std::vector<std::size_t>& from,
                          const Vec3& patch_spin, const Vec3& space_spin, double frame_rate,
                          std::int64_t id) {
  RigidBody b;
  b.id = id;
  std::vector<Vec3> positions(from.size()), velocities(from.size());
  Vec3 weighted_position = Vec3::Zero(), momentum = Vec3::Zero();
  for (std::size_t u = 0; u < from.size(); ++u) {
    const Member& m = body.members[from[u]];
    const Vec3 d = body.arm(from[u]);
    positions[u] = body.centre + d;
    velocities[u] = body.velocity + patch_spin.cross(d);
    b.mass += m.mass;
    weighted_position += m.mass * positions[u];
    momentum += m.mass * velocities[u];
  }
  b.centre = weighted_position / b.mass;
  b.velocity = momentum / b.mass;
  const Vec3 frame(0, 0, frame_rate);
  Mat3 inertia = Mat3::Zero();
  Vec3 angular = Vec3::Zero();
  for (std::size_t u = 0; u < from.size(); ++u) {
    const Member& m = body.members[from[u]];
    const Vec3 d = positions[u] - b.centre;
    const double own = 0.4 * m.mass * m.radius * m.radius;  // (2/5) m R^2 of a uniform sphere
    inertia +=
        own * Mat3::Identity() + m.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
    angular += m.mass * d.cross(velocities[u] - b.velocity + frame.cross(d)) + own * space_spin;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia);
  b.moments = solver.eigenvalues();
  b.orientation = solver.eigenvectors();
  if (b.orientation.determinant() < 0) b.orientation.col(2) *= -1;  // right-handed body axes
  b.set_angular_momentum(angular);
  b.members.reserve(from.size());
  for (std::size_t u = 0; u < from.size(); ++u) {
    const Member& m = body.members[from[u]];
    const Vec3 d = positions[u] - b.centre;
    b.members.push_back({m.id, b.orientation.transpose() * d, m.mass, m.radius});
    b.stored_reach = std::max(b.stored_reach, d.norm() + m.radius);
  }
  return b;
}
}  // namespace

Breakup break_up(const RigidBody& body, const std::vector<std::size_t>& leaving, double frame_rate,
                 std::int64_t& next_id, config::Remainder remainder) {
  Breakup out;
  std::vector<bool> leaves(body.members.size(), false);
  for (std::size_t k : leaving) leaves[k] = true;
  // RigidBody::member_state with the body's spins computed once, not per member.
  const Vec3 space_spin = body.space_spin(), patch_spin = body.patch_spin(frame_rate);
  auto state_of = [&](std::size_t k) -> MemberState {
    const Vec3 d = body.arm(k);
    const Member& m = body.members[k];
    return {m.id,      m.mass, m.radius, body.centre + d, body.velocity + patch_spin.cross(d),
            space_spin};
  };
  std::vector<std::size_t> rest_from;  // the remaining members' indices in the body
  rest_from.reserve(body.members.size());
  for (std::size_t k = 0; k < body.members.size(); ++k) {
    if (leaves[k]) {
      out.freed.push_back(state_of(k));
      out.freed_from.push_back(k);
    } else {
      rest_from.push_back(k);
    }
  }
  auto rest_states = [&] {
    std::vector<MemberState> states;
    states.reserve(rest_from.size());
    for (std::size_t k : rest_from) states.push_back(state_of(k));
    return states;
  };
  if (rest_from.size() < 2) {
    for (const MemberState& s : rest_states()) out.freed.push_back(s);
    out.freed_from.insert(out.freed_from.end(), rest_from.begin(), rest_from.end());
    return out;
  }
  if (remainder == config::Remainder::one_body) {
    out.parts.push_back(without_members(body, leaves, rest_states, frame_rate));
    out.parts_from.push_back(std::move(rest_from));
    return out;
  }
  // Most liberations leave the rest in one piece, and a look at the members around the leaving
  // ones shows it; otherwise the rest is split into its touching groups (bodies are connected:
  // built by merges at contact and split into connected parts).
  if (stays_connected_without(body, leaving)) {  // one part: assemble() of the rest's states
    out.parts.push_back(
        assemble_moving(body, rest_from, patch_spin, space_spin, frame_rate, body.id));
    out.parts_from.push_back(std::move(rest_from));
    return out;
  }
  const std::vector<MemberState> rest = rest_states();
  RigidBody shape;  // the remaining members' offsets are all the split needs
  for (std::size_t k = 0; k < body.members.size(); ++k)
    if (!leaves[k]) shape.members.push_back(body.members[k]);
  const std::vector<std::vector<std::size_t>> groups = connected_components(shape);
  std::size_t largest = 0;
  for (std::size_t g = 1; g < groups.size(); ++g)
    if (groups[g].size() > groups[largest].size()) largest = g;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].size() == 1) {
      out.freed.push_back(rest[groups[g][0]]);
      out.freed_from.push_back(rest_from[groups[g][0]]);
      continue;
    }
    std::vector<MemberState> states;
    std::vector<std::size_t> from;
    for (std::size_t k : groups[g]) {
      states.push_back(rest[k]);
      from.push_back(rest_from[k]);
    }
    out.parts.push_back(assemble(states, frame_rate, g == largest ? body.id : next_id++));
    out.parts_from.push_back(std::move(from));
  }
  return out;
}

}  // namespace ringpatch::aggregate
