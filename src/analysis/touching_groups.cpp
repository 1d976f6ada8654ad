// src/analysis/touching_groups.cpp — friends-of-friends groups of touching particles across the
// sheared periodic boundaries and across ranks (gravitational aggregates, Perrine (2011) §3.2).
#include "ringpatch/analysis/touching_groups.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/collide/known_set.hpp"
#include "ringpatch/core/grid_cells.hpp"

namespace ringpatch::analysis {

namespace {

// A contact of local particle i: mover j (local or ghost) seen from i lies at r_j + offset.
struct Link {
  std::uint32_t other;
  Vec3 offset;
};

// One rank's connected part of a group: its members (local indices), whether it reaches its own
// image, and its label, the smallest particle id in it (unique over all ranks).
struct Part {
  std::vector<std::uint32_t> members;
  bool wraps = false;
  std::int64_t label = 0;
};

// Messages between ranks (plain data: Vec3 is not trivially copyable).
struct CrossLink {  // part `from` expects ghost `to` at `expected` in its own frame
  std::int64_t from = 0;
  std::uint64_t to = 0;
  double expected[3];
  std::int32_t from_wraps = 0;
};
struct PartOf {  // the part holding particle `id`, and where that part placed it
  std::uint64_t id = 0;
  std::int64_t label = 0;
  double at[3];
  std::int32_t wraps = 0;
};
struct Joined {  // part `label` belongs to the group `group`; its frame + shift is the group's
  std::int64_t label = 0, group = 0;
  double shift[3];
  std::int32_t wraps = 0;
};
struct MemberMessage {
  std::int64_t group = 0;
  std::uint64_t id = 0;
  double mass = 0, radius = 0, at[3];
};

Vec3 vec(const double (&v)[3]) {
  return {v[0], v[1], v[2]};
}
void put(double (&out)[3], const Vec3& v) {
  for (int k = 0; k < 3; ++k) out[k] = v[k];
}

// Every (local particle, appearance) pair closer than touching, by a uniform grid of the
// appearances' horizontal positions.
std::vector<std::vector<Link>> contacts(const collide::KnownSet& known, std::size_t locals,
                                        double tolerance) {
  std::vector<std::vector<Link>> links(locals);
  if (known.appearances.empty()) return links;
  double largest = 0;
  for (const collide::Mover& m : known.movers) largest = std::max(largest, m.radius);
  const double reach_max = 2 * largest * (1 + tolerance);
  auto place = [&](const collide::Appearance& a) -> Vec3 {
    return known.movers[a.mover].position + known.images.offset(a.image_x, a.image_y);
  };
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const collide::Appearance& a : known.appearances) {
    const Vec3 r = place(a);
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], r[k]);
      hi[k] = std::max(hi[k], r[k]);
    }
  }
  const auto cells = grid_cells(hi[0] - lo[0] + reach_max, hi[1] - lo[1] + reach_max, reach_max,
                                known.appearances.size());
  const long nx = cells[0], ny = cells[1];
  const double cx = (hi[0] - lo[0] + reach_max) / static_cast<double>(nx),
               cy = (hi[1] - lo[1] + reach_max) / static_cast<double>(ny);
  auto cell = [](double v, double origin, double size, long n) {
    return std::clamp(static_cast<long>(std::floor((v - origin) / size)), 0L, n - 1);
  };
  // Compressed rows: the appearances of cell c are sorted[start[c] .. start[c + 1]).
  std::vector<std::size_t> start(static_cast<std::size_t>(nx * ny) + 1, 0);
  std::vector<std::size_t> cell_of(known.appearances.size());
  for (std::size_t k = 0; k < known.appearances.size(); ++k) {
    const Vec3 r = place(known.appearances[k]);
    cell_of[k] =
        static_cast<std::size_t>(cell(r[0], lo[0], cx, nx) * ny + cell(r[1], lo[1], cy, ny));
    ++start[cell_of[k] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> sorted(known.appearances.size());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < cell_of.size(); ++k)
    sorted[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
  for (std::size_t i = 0; i < locals; ++i) {
    const collide::Mover& mi = known.movers[i];
    const long x0 = cell(mi.position[0] - reach_max, lo[0], cx, nx),
               x1 = cell(mi.position[0] + reach_max, lo[0], cx, nx);
    const long y0 = cell(mi.position[1] - reach_max, lo[1], cy, ny),
               y1 = cell(mi.position[1] + reach_max, lo[1], cy, ny);
    for (long a = x0; a <= x1; ++a)
      for (long b = y0; b <= y1; ++b) {
        const auto c = static_cast<std::size_t>(a * ny + b);
        for (std::size_t s = start[c]; s < start[c + 1]; ++s) {
          const collide::Appearance& ap = known.appearances[sorted[s]];
          if (ap.mover == i && ap.image_x == 0 && ap.image_y == 0) continue;
          const collide::Mover& mj = known.movers[ap.mover];
          const Vec3 offset = known.images.offset(ap.image_x, ap.image_y);
          const double reach = (mi.radius + mj.radius) * (1 + tolerance);
          if ((mj.position + offset - mi.position).squaredNorm() < reach * reach)
            links[i].push_back({ap.mover, offset});
        }
      }
  }
  return links;
}

// Parts joined into groups on the root: a union-find over labels carrying the shift from each
// label's frame to its root's (P_root = P_label + shift); a contact that asks for another shift
// than the one already known closes a loop around the patch.
class ShiftedUnion {
 public:
  void add(std::int64_t label, bool wraps) {
    auto [it, fresh] = nodes_.try_emplace(label, Node{label, Vec3::Zero(), wraps});
    if (!fresh) it->second.wraps = it->second.wraps || wraps;
  }
  // The root of `label` and the shift from label's frame to it.
  std::pair<std::int64_t, Vec3> find(std::int64_t label) {
    Node& n = nodes_.at(label);
    if (n.parent == label) return {label, Vec3::Zero()};
    auto [root, shift] = find(n.parent);
    n.parent = root;
    n.shift += shift;
    return {root, n.shift};
  }
  // The same member sits at P in part a's frame and at P - d in part b's.
  void join(std::int64_t a, std::int64_t b, const Vec3& d, double tolerance) {
    const auto [ra, sa] = find(a);
    const auto [rb, sb] = find(b);
    const Vec3 b_to_a = sa + d - sb;  // P_ra = P_rb + b_to_a
    if (ra == rb) {
      if (b_to_a.norm() > tolerance) nodes_.at(ra).wraps = true;
      return;
    }
    // The smaller label stays root, so a group's name is its smallest particle id.
    const std::int64_t root = std::min(ra, rb), child = std::max(ra, rb);
    Node& moved = nodes_.at(child);
    moved.parent = root;
    moved.shift = child == rb ? b_to_a : Vec3(-b_to_a);
    nodes_.at(root).wraps = nodes_.at(root).wraps || moved.wraps;
  }
  bool wraps(std::int64_t root) const { return nodes_.at(root).wraps; }
  std::vector<std::int64_t> labels() const {
    std::vector<std::int64_t> out;
    for (const auto& [label, node] : nodes_) out.push_back(label);
    return out;
  }

 private:
  struct Node {
    std::int64_t parent;
    Vec3 shift;
    bool wraps;
  };
  std::map<std::int64_t, Node> nodes_;
};

}  // namespace

TouchingGroups touching_groups(const parallel::Communicator& comm, const ParticleStore& p,
                               const Scene& scene, double time, double tolerance) {
  collide::KnownSetRequest request;
  request.time = time;
  request.margin = tolerance;  // envelopes (R (1 + tolerance)) meet exactly when spheres touch
  const collide::KnownSet known = collide::gather_known_set(comm, p, scene, request);
  const std::size_t locals = p.size();
  const std::vector<std::vector<Link>> links = contacts(known, locals, tolerance);
  const double loop_tolerance = 1e-6 * (scene.lx + scene.ly);
  // Where the other end of i's contact l lies in the frame of i's part.
  auto seen_at = [&](const std::vector<Vec3>& unwrapped, std::uint32_t i, const Link& l) -> Vec3 {
    return unwrapped[i] - known.movers[i].position + known.movers[l.other].position + l.offset;
  };

  // This rank's parts: breadth-first through local contacts, each member unwrapped next to the
  // one that reached it; a member reached again at another place means the part wraps.
  std::vector<int> part_of(locals, -1);
  std::vector<Vec3> unwrapped(locals);
  std::vector<Part> parts;
  std::vector<CrossLink> cross;
  for (std::size_t seed = 0; seed < locals; ++seed) {
    if (part_of[seed] >= 0) continue;
    const int index = static_cast<int>(parts.size());
    Part part;
    part.members.push_back(static_cast<std::uint32_t>(seed));
    part_of[seed] = index;
    unwrapped[seed] = known.movers[seed].position;
    for (std::size_t k = 0; k < part.members.size(); ++k) {
      const std::uint32_t i = part.members[k];
      for (const Link& l : links[i]) {
        if (l.other >= locals) continue;
        const Vec3 at = seen_at(unwrapped, i, l);
        if (part_of[l.other] < 0) {
          part_of[l.other] = index;
          unwrapped[l.other] = at;
          part.members.push_back(l.other);
        } else if ((unwrapped[l.other] - at).norm() > loop_tolerance) {
          part.wraps = true;
        }
      }
    }
    part.label = static_cast<std::int64_t>(known.movers[seed].id);
    for (std::uint32_t i : part.members)
      part.label = std::min(part.label, static_cast<std::int64_t>(known.movers[i].id));
    parts.push_back(std::move(part));
  }
  // Contacts with other ranks' particles (ghosts), and the question to each ghost's owner: which
  // of its parts holds that particle, and where.
  std::vector<std::vector<std::uint64_t>> asks(static_cast<std::size_t>(comm.size()));
  for (std::uint32_t i = 0; i < locals; ++i)
    for (const Link& l : links[i]) {
      if (l.other < locals) continue;
      const Part& part = parts[static_cast<std::size_t>(part_of[i])];
      CrossLink c;
      c.from = part.label;
      c.to = known.movers[l.other].id;
      put(c.expected, seen_at(unwrapped, i, l));
      c.from_wraps = part.wraps;
      cross.push_back(c);
      asks[static_cast<std::size_t>(known.movers[l.other].owner)].push_back(c.to);
    }

  // Parts that touch other ranks' particles are joined on the root.
  std::map<std::int64_t, Joined> joined;  // by part label
  if (comm.size() > 1) {
    const auto ranks = static_cast<std::size_t>(comm.size());
    const std::vector<CrossLink> all_links = comm.gather_to_root(cross);
    std::unordered_map<std::uint64_t, std::uint32_t> local_index;
    for (std::size_t i = 0; i < locals; ++i) local_index[p.id[i]] = static_cast<std::uint32_t>(i);
    std::vector<PartOf> answers;
    for (std::uint64_t id : comm.exchange(asks)) {
      const std::uint32_t i = local_index.at(id);
      const Part& part = parts[static_cast<std::size_t>(part_of[i])];
      PartOf a;
      a.id = id;
      a.label = part.label;
      put(a.at, unwrapped[i]);
      a.wraps = part.wraps;
      answers.push_back(a);
    }
    const std::vector<PartOf> ends = comm.gather_to_root(answers);
    std::vector<std::vector<Joined>> result(ranks);
    if (comm.is_root()) {
      std::unordered_map<std::uint64_t, const PartOf*> end_of;
      for (const PartOf& e : ends) end_of[e.id] = &e;
      ShiftedUnion unions;
      for (const CrossLink& c : all_links) {
        const PartOf& e = *end_of.at(c.to);
        unions.add(c.from, c.from_wraps != 0);
        unions.add(e.label, e.wraps != 0);
        unions.join(c.from, e.label, vec(c.expected) - vec(e.at), loop_tolerance);
      }
      std::vector<Joined> table;
      for (std::int64_t label : unions.labels()) {
        const auto [root, shift] = unions.find(label);
        Joined j;
        j.label = label;
        j.group = root;
        put(j.shift, shift);
        j.wraps = unions.wraps(root);
        table.push_back(j);
      }
      result.assign(ranks, table);
    }
    for (const Joined& j : comm.exchange(result)) joined[j.label] = j;
  }

  // Sizes: parts that are whole groups here; the parts of a group spanning ranks go, in the
  // group's frame, to the rank its name maps to.
  TouchingGroups out;
  std::size_t percolating = 0, spanning = 0;
  std::map<std::int64_t, std::vector<aggregate::MemberState>> groups;
  std::vector<std::vector<MemberMessage>> shipped(static_cast<std::size_t>(comm.size()));
  auto state_of = [&](std::uint32_t i, const Vec3& at) {
    return aggregate::MemberState{p.id[i], p.mass[i], p.radius[i], at, Vec3::Zero(), Vec3::Zero()};
  };
  for (const Part& part : parts) {
    const auto found = joined.find(part.label);
    if (found == joined.end()) {
      if (part.members.size() == 1) {
        out.singles.push_back(size_of_sphere(p.mass[part.members[0]], p.radius[part.members[0]]));
      } else if (part.wraps) {
        ++percolating;
      } else {
        auto& states = groups[part.label];
        for (std::uint32_t i : part.members) states.push_back(state_of(i, unwrapped[i]));
      }
      continue;
    }
    const Joined& j = found->second;
    if (j.group == part.label) ++spanning;
    if (j.wraps) {
      if (j.group == part.label) ++percolating;  // counted once, by the part that names it
      continue;
    }
    const auto rank = static_cast<std::size_t>(j.group % comm.size());
    for (std::uint32_t i : part.members) {
      MemberMessage m;
      m.group = j.group;
      m.id = p.id[i];
      m.mass = p.mass[i];
      m.radius = p.radius[i];
      put(m.at, unwrapped[i] + vec(j.shift));
      shipped[rank].push_back(m);
    }
  }
  for (const MemberMessage& m : comm.exchange(shipped))
    groups[m.group].push_back({m.id, m.mass, m.radius, vec(m.at), Vec3::Zero(), Vec3::Zero()});
  for (auto& [id, states] : groups) {
    std::sort(states.begin(), states.end(),
              [](const auto& a, const auto& b) { return a.id < b.id; });
    out.groups.push_back(size_of(aggregate::assemble(states, 0.0, id)));
  }
  out.percolating = static_cast<std::size_t>(comm.sum(static_cast<std::uint64_t>(percolating)));
  out.spanning = static_cast<std::size_t>(comm.sum(static_cast<std::uint64_t>(spanning)));
  return out;
}

}  // namespace ringpatch::analysis
