// src/gravity/essential_tree.cpp — pruning, serialisation and reassembly of essential trees.
#include "ringpatch/gravity/essential_tree.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "ringpatch/gravity/tree_walk.hpp"

namespace ringpatch::gravity {

Box3 bounding_box(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& z) {
  Box3 b;
  const std::vector<double>* c[3] = {&x, &y, &z};
  b.empty = x.empty();
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = std::numeric_limits<double>::max();
    b.hi[k] = std::numeric_limits<double>::lowest();
    for (double v : *c[k]) {
      b.lo[k] = std::min(b.lo[k], v);
      b.hi[k] = std::max(b.hi[k], v);
    }
  }
  return b;
}

KdTree essential_tree(const KdTree& tree, const Box3& box, const std::vector<Vec3>& offsets,
                      const WalkSettings& settings, double field) {
  std::vector<Cell> cells;
  SourceParticles particles;
  if (box.empty || tree.empty()) {
    KdTree t;
    t.adopt({}, {});
    return t;
  }
  const auto& source = tree.cells();
  const auto& p = tree.particles();
  // Breadth first over the kept cells; `from[i]` is the source index of kept cell i.
  std::vector<std::int32_t> from{0};
  cells.push_back(source[0]);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& original = source[static_cast<std::size_t>(from[i])];
    Cell kept = original;
    const bool accepted_everywhere = std::all_of(
        offsets.begin(), offsets.end(),
        [&](const Vec3& o) { return accepts(original, box.lo, box.hi, o, settings, field); });
    kept.begin = kept.end = 0;
    if (accepted_everywhere) {
      kept.first_child = -1;  // a multipole leaf
    } else if (!original.leaf()) {
      kept.first_child = static_cast<std::int32_t>(cells.size());
      for (int child = 0; child < 2; ++child) {
        from.push_back(original.first_child + child);
        cells.push_back(source[static_cast<std::size_t>(original.first_child + child)]);
      }
    } else {
      kept.begin = static_cast<std::int32_t>(particles.size());
      for (std::int32_t k = original.begin; k < original.end; ++k) {
        const auto q = static_cast<std::size_t>(k);
        particles.x.push_back(p.x[q]);
        particles.y.push_back(p.y[q]);
        particles.z.push_back(p.z[q]);
        particles.mass.push_back(p.mass[q]);
      }
      kept.end = static_cast<std::int32_t>(particles.size());
    }
    cells[i] = kept;
  }
  KdTree t;
  t.adopt(std::move(cells), std::move(particles));
  return t;
}

namespace {

template <class T>
void append(std::vector<std::byte>& out, const T* data, std::size_t n) {
  if (n == 0) return;
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  out.insert(out.end(), bytes, bytes + n * sizeof(T));
}

template <class T>
void take(const std::vector<std::byte>& in, std::size_t& at, T* data, std::size_t n) {
  if (at + n * sizeof(T) > in.size()) throw std::runtime_error("truncated essential tree");
  if (n) std::memcpy(data, in.data() + at, n * sizeof(T));  // an empty vector's data() may be null
  at += n * sizeof(T);
}

}  // namespace

void serialize(const KdTree& tree, std::vector<std::byte>& out) {
  const std::uint64_t counts[2] = {tree.cells().size(), tree.particles().size()};
  append(out, counts, 2);
  append(out, tree.cells().data(), tree.cells().size());
  const auto& p = tree.particles();
  for (const auto* c : {&p.x, &p.y, &p.z, &p.mass}) append(out, c->data(), c->size());
}

std::vector<KdTree> deserialize_all(const std::vector<std::byte>& in) {
  std::vector<KdTree> trees;
  std::size_t at = 0;
  while (at < in.size()) {
    std::uint64_t counts[2];
    take(in, at, counts, 2);
    std::vector<Cell> cells(counts[0]);
    take(in, at, cells.data(), cells.size());
    SourceParticles p;
    for (auto* c : {&p.x, &p.y, &p.z, &p.mass}) {
      c->resize(counts[1]);
      take(in, at, c->data(), c->size());
    }
    KdTree t;
    t.adopt(std::move(cells), std::move(p));
    if (!t.empty()) trees.push_back(std::move(t));
  }
  return trees;
}

}  // namespace ringpatch::gravity
