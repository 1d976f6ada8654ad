// src/gravity/kd_tree.cpp — median-split k-d tree; moments to hexadecapole order, shifted up from
// the leaves.
#include "ringpatch/gravity/kd_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace ringpatch::gravity {
namespace {

// Raw moments sum m x^a y^b z^c about a cell's centre of mass, for every monomial of degree 0
// to 4 (35), degree by degree, each degree in the exponent order of multipole_terms.hpp.
constexpr std::size_t n_raw = 35;
using Raw = std::array<double, n_raw>;
struct Exponents {
  int a, b, c;
};
constexpr std::array<Exponents, n_raw> raw_terms = [] {
  std::array<Exponents, n_raw> t{};
  std::size_t k = 0;
  for (int n = 0; n <= 4; ++n)
    for (int a = n; a >= 0; --a)
      for (int b = n - a; b >= 0; --b) t[k++] = {a, b, n - a - b};
  return t;
}();
constexpr std::size_t raw_index(int a, int b, int c) {
  for (std::size_t k = 0; k < n_raw; ++k)
    if (raw_terms[k].a == a && raw_terms[k].b == b && raw_terms[k].c == c) return k;
  return n_raw;
}
constexpr std::size_t first_of_degree[5] = {0, 1, 4, 10, 20};
constexpr double binomial[5][5] = {
    {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};

// The parallel-axis theorem of every degree: about a point at -s, raw moment `to` gains
// coefficient * s^(a,b,c) * raw moment `from` ((d + s)^a expanded binomially per coordinate).
struct ShiftTerm {
  std::size_t to, from;
  int a, b, c;
  double coefficient;
};
constexpr std::size_t n_shift_terms = [] {
  std::size_t n = 0;
  for (const auto& e : raw_terms) n += static_cast<std::size_t>((e.a + 1) * (e.b + 1) * (e.c + 1));
  return n;
}();
constexpr std::array<ShiftTerm, n_shift_terms> shift_terms = [] {
  std::array<ShiftTerm, n_shift_terms> t{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < n_raw; ++k) {
    const auto& e = raw_terms[k];
    for (int a = 0; a <= e.a; ++a)
      for (int b = 0; b <= e.b; ++b)
        for (int c = 0; c <= e.c; ++c)
          t[n++] = {k,       raw_index(a, b, c),
                    e.a - a, e.b - b,
                    e.c - c, binomial[e.a][a] * binomial[e.b][b] * binomial[e.c][c]};
  }
  return t;
}();

struct Powers {
  double x[5], y[5], z[5];
  Powers(double dx, double dy, double dz)
      : x{1, dx, dx * dx, dx * dx * dx, dx * dx * dx * dx},
        y{1, dy, dy * dy, dy * dy * dy, dy * dy * dy * dy},
        z{1, dz, dz * dz, dz * dz * dz, dz * dz * dz * dz} {}
};

// Unrolled at compile time (the indices are constants), so the sums stay in registers.
template <std::size_t... K>
void add_point(Raw& r, double m, const Powers& p, std::index_sequence<K...>) {
  ((r[K] += m * p.x[raw_terms[K].a] * p.y[raw_terms[K].b] * p.z[raw_terms[K].c]), ...);
}
template <std::size_t... T>
void add_shifted(Raw& r, const Raw& child, const Powers& p, std::index_sequence<T...>) {
  ((r[shift_terms[T].to] += shift_terms[T].coefficient * p.x[shift_terms[T].a] *
                            p.y[shift_terms[T].b] * p.z[shift_terms[T].c] *
                            child[shift_terms[T].from]),
   ...);
}

// Where the traces of to_multipole read: raw moments with (2,0,0), (0,2,0), (0,0,2) added to the
// exponents of d_k d_l (hexadecapole traces), of d_k (octupole trace) and of 1 (the trace of M2).
struct TraceIndices {
  std::size_t hexadecapole[6][3], octupole[3][3], quadrupole[3];
};
constexpr TraceIndices trace_indices = [] {
  TraceIndices t{};
  for (std::size_t q = 0; q < 6; ++q) {
    const auto& e = raw_terms[first_of_degree[2] + q];
    t.hexadecapole[q][0] = raw_index(e.a + 2, e.b, e.c);
    t.hexadecapole[q][1] = raw_index(e.a, e.b + 2, e.c);
    t.hexadecapole[q][2] = raw_index(e.a, e.b, e.c + 2);
  }
  for (int k = 0; k < 3; ++k) {
    const int a = k == 0, b = k == 1, c = k == 2;
    t.octupole[k][0] = raw_index(a + 2, b, c);
    t.octupole[k][1] = raw_index(a, b + 2, c);
    t.octupole[k][2] = raw_index(a, b, c + 2);
  }
  t.quadrupole[0] = raw_index(2, 0, 0);
  t.quadrupole[1] = raw_index(0, 2, 0);
  t.quadrupole[2] = raw_index(0, 0, 2);
  return t;
}();

// The stored moments (kd_tree.hpp) of raw moments about the centre of mass.
void to_multipole(const Raw& r, Multipole& m) {
  const auto& t = trace_indices;
  const double trace2 = r[t.quadrupole[0]] + r[t.quadrupole[1]] + r[t.quadrupole[2]];
  constexpr bool diagonal[6] = {true, false, false, true, false, true};  // xx xy xz yy yz zz
  for (std::size_t q = 0; q < 6; ++q) {
    m.quadrupole[q] = 3 * r[first_of_degree[2] + q] - (diagonal[q] ? trace2 : 0.0);
    m.hexadecapole_trace[q] =
        r[t.hexadecapole[q][0]] + r[t.hexadecapole[q][1]] + r[t.hexadecapole[q][2]];
  }
  for (std::size_t k = 0; k < 3; ++k)
    m.octupole_trace[k] = r[t.octupole[k][0]] + r[t.octupole[k][1]] + r[t.octupole[k][2]];
  for (std::size_t i = 0; i < 10; ++i) m.octupole[i] = r[first_of_degree[3] + i];
  for (std::size_t i = 0; i < 15; ++i) m.hexadecapole[i] = r[first_of_degree[4] + i];
  m.hexadecapole_trace2 =
      m.hexadecapole_trace[0] + m.hexadecapole_trace[3] + m.hexadecapole_trace[5];
}

// The points with their input index, packed: the median splits then move 32-byte records rather
// than chase indices into three arrays (the same comparisons, so the same order).
struct Point {
  double r[3];
  std::int32_t index;
};

void reset_box(Cell& cell) {
  const bool empty = cell.end == cell.begin;
  for (int k = 0; k < 3; ++k) {
    cell.lo[k] = empty ? 0.0 : std::numeric_limits<double>::max();
    cell.hi[k] = empty ? 0.0 : std::numeric_limits<double>::lowest();
  }
}

void widen_box(const std::vector<Point>& points, std::int32_t begin, std::int32_t end, double lo[3],
               double hi[3]) {
  for (std::int32_t i = begin; i < end; ++i) {
    const Point& q = points[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], q.r[k]);
      hi[k] = std::max(hi[k], q.r[k]);
    }
  }
}

void box_of_serial(const std::vector<Point>& points, Cell& cell) {
  reset_box(cell);
  widen_box(points, cell.begin, cell.end, cell.lo, cell.hi);
}

// Splits a cell of more than `bucket` points at the median of its longest side (points
// [begin, middle) below, [middle, end) above).
void split(std::vector<Point>& points, const Cell& cell, std::int32_t bucket) {
  if (cell.end - cell.begin <= bucket) return;
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (cell.hi[k] - cell.lo[k] > cell.hi[axis] - cell.lo[axis]) axis = k;
  const std::int32_t middle = cell.begin + (cell.end - cell.begin) / 2;
  std::nth_element(points.begin() + cell.begin, points.begin() + middle, points.begin() + cell.end,
                   [axis](const Point& a, const Point& b) { return a.r[axis] < b.r[axis]; });
}

// Moments and b_max of cell i from its particles (a leaf) or its children's raw moments.
void finish_cell(std::vector<Cell>& cells, const SourceParticles& p, std::vector<Raw>& raw,
                 std::size_t i) {
  Cell& c = cells[i];
  Multipole m;
  Raw& r = raw[i];
  r.fill(0.0);
  if (c.leaf()) {
    for (std::int32_t j = c.begin; j < c.end; ++j) {
      const auto k = static_cast<std::size_t>(j);
      m.mass += p.mass[k];
      m.centre[0] += p.mass[k] * p.x[k];
      m.centre[1] += p.mass[k] * p.y[k];
      m.centre[2] += p.mass[k] * p.z[k];
    }
  } else {
    for (int child = 0; child < 2; ++child) {
      const Multipole& cm = cells[static_cast<std::size_t>(c.first_child + child)].moments;
      m.mass += cm.mass;
      for (int k = 0; k < 3; ++k) m.centre[k] += cm.mass * cm.centre[k];
    }
  }
  if (m.mass > 0) {
    for (double& v : m.centre) v /= m.mass;
  } else {
    for (int k = 0; k < 3; ++k) m.centre[k] = 0.5 * (c.lo[k] + c.hi[k]);
  }
  if (c.leaf()) {
    for (std::int32_t j = c.begin; j < c.end; ++j) {
      const auto k = static_cast<std::size_t>(j);
      add_point(r, p.mass[k],
                Powers(p.x[k] - m.centre[0], p.y[k] - m.centre[1], p.z[k] - m.centre[2]),
                std::make_index_sequence<n_raw>{});
    }
  } else {
    for (int child = 0; child < 2; ++child) {
      const auto ci = static_cast<std::size_t>(c.first_child + child);
      const Multipole& cm = cells[ci].moments;
      if (cm.mass == 0) continue;
      add_shifted(r, raw[ci],
                  Powers(cm.centre[0] - m.centre[0], cm.centre[1] - m.centre[1],
                         cm.centre[2] - m.centre[2]),
                  std::make_index_sequence<n_shift_terms>{});
    }
  }
  to_multipole(r, m);
  c.moments = m;
  // b_max: the farthest corner of the bounding box from the centre of mass bounds every particle.
  double b2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max(m.centre[k] - c.lo[k], c.hi[k] - m.centre[k]);
    b2 += d * d;
  }
  c.b_max = std::sqrt(b2);
}

// One build: the cells are laid out first (a median split's halves depend on counts alone), then
// each subtree is split and finished by one task, so the work needs no barrier per level and every
// cell does the same arithmetic, in the same order, whatever the thread count.
struct Builder {
  std::vector<Point>& points;
  std::vector<Cell>& cells;
  SourceParticles& particles;
  std::vector<std::int32_t>& order;
  std::vector<Raw>& raw;
  const std::vector<double>& x;
  const std::vector<double>& y;
  const std::vector<double>& z;
  const std::vector<double>& mass;
  std::int32_t bucket;

  // Subtrees of at least this many points become tasks; smaller ones run where they are.
  static constexpr std::int32_t task_points = 4096;

  void descend(std::size_t c) {
    Cell& cell = cells[c];
    if (c != 0) box_of_serial(points, cell);  // the root's box: build, with every thread
    if (cell.leaf()) {
      for (std::int32_t i = cell.begin; i < cell.end; ++i) {
        const auto u = static_cast<std::size_t>(i);
        const auto from = static_cast<std::size_t>(points[u].index);
        order[u] = points[u].index;
        particles.x[u] = x[from];
        particles.y[u] = y[from];
        particles.z[u] = z[from];
        particles.mass[u] = mass[from];
      }
    } else {
      split(points, cell, bucket);
      const auto below = static_cast<std::size_t>(cell.first_child);
      if (cell.end - cell.begin >= task_points) {
#pragma omp task default(shared) firstprivate(below)
        descend(below);
#pragma omp task default(shared) firstprivate(below)
        descend(below + 1);
#pragma omp taskwait
      } else {
        descend(below);
        descend(below + 1);
      }
    }
    finish_cell(cells, particles, raw, c);
  }
};

}  // namespace

void KdTree::build(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& z, const std::vector<double>& mass, int bucket_size) {
  const auto n = static_cast<std::int32_t>(x.size());
  const std::int32_t bucket = std::max(1, bucket_size);
  // Breadth first: every child has a larger index than its parent (the layout of a serial
  // breadth-first build, known from the counts before any point moves).
  cells_.clear();
  cells_.reserve(static_cast<std::size_t>(4 * n / bucket + 2));
  Cell root;
  root.begin = 0;
  root.end = n;
  cells_.push_back(root);
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    if (cells_[c].end - cells_[c].begin <= bucket) continue;
    const std::int32_t middle = cells_[c].begin + (cells_[c].end - cells_[c].begin) / 2;
    Cell below, above;
    below.begin = cells_[c].begin;
    below.end = middle;
    above.begin = middle;
    above.end = cells_[c].end;
    cells_[c].first_child = static_cast<std::int32_t>(cells_.size());
    cells_.push_back(below);
    cells_.push_back(above);
  }
  std::vector<Point> points(x.size());
  order_.resize(static_cast<std::size_t>(n));
  particles_ = SourceParticles{};
  for (auto* column : {&particles_.x, &particles_.y, &particles_.z, &particles_.mass})
    column->resize(x.size());
  std::vector<Raw> raw(cells_.size());
  Builder builder{points, cells_, particles_, order_, raw, x, y, z, mass, bucket};
  const auto count = static_cast<std::ptrdiff_t>(x.size());
  Cell& top = cells_[0];
  reset_box(top);
#pragma omp parallel
  {
    double lo[3], hi[3];
    std::copy(top.lo, top.lo + 3, lo);
    std::copy(top.hi, top.hi + 3, hi);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < count; ++i) {
      const auto u = static_cast<std::size_t>(i);
      points[u] = {{x[u], y[u], z[u]}, static_cast<std::int32_t>(i)};
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], points[u].r[k]);
        hi[k] = std::max(hi[k], points[u].r[k]);
      }
    }
    // min and max are exact: the order the partial boxes meet in does not matter.
#pragma omp critical
    for (int k = 0; k < 3; ++k) {
      top.lo[k] = std::min(top.lo[k], lo[k]);
      top.hi[k] = std::max(top.hi[k], hi[k]);
    }
#pragma omp barrier
#pragma omp single
    builder.descend(0);
  }
}

void KdTree::adopt(std::vector<Cell> cells, SourceParticles particles) {
  cells_ = std::move(cells);
  particles_ = std::move(particles);
  order_.clear();
}

}  // namespace ringpatch::gravity
