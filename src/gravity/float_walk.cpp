// src/gravity/float_walk.cpp — 8-lane float particle-particle and particle-cell kernels (GCC/Clang
// vector extensions; the AVX reciprocal square root where available) with double accumulation.
// Both kernels put list entries in the lanes and loop over the bucket's targets.
#include "ringpatch/gravity/float_walk.hpp"

#include <cmath>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "ringpatch/gravity/cell_expansion.hpp"

namespace ringpatch::gravity {
namespace {

using v8f = float __attribute__((vector_size(32)));
using v8i = int __attribute__((vector_size(32)));
using v4d = double __attribute__((vector_size(32)));
constexpr std::size_t lanes = FloatLists::lanes;
constexpr std::size_t values = FloatLists::cell_values;
static_assert(sizeof(v8f) == lanes * sizeof(float));

inline v8f load(const float* p) {
  v8f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline v8f splat(float s) {
  return v8f{} + s;
}

// 1/sqrt(x): the hardware estimate and one Newton step (float_walk.hpp: about 4 eps).
inline v8f rsqrt(v8f x) {
#if defined(__AVX__)
  const v8f y = _mm256_rsqrt_ps(x);
#else
  v8f y;
  for (std::size_t k = 0; k < lanes; ++k) y[k] = 1.0f / std::sqrt(x[k]);
#endif
  return y * (1.5f - 0.5f * x * y * y);
}

inline v8f select(v8i mask, v8f a) {
  return mask ? a : v8f{};
}

// The contractions of multipole_terms.hpp for 8 cells at once, with fewer operations than the
// generated double ones: grad(M[r^n])/n = M[r^(n-1)] has, for every component, the weights
// (n-1)!/(a! b! c!) of the monomials of degree n-1 (so the weighted monomials are formed once),
// and M[r^n] = r . M[r^(n-1)] (the weights add up: (n-1)!/(a! b! c!) (a + b + c) = n!/(a! b! c!)).
inline void octupole(const v8f* m, v8f x, v8f y, v8f z, v8f& s, v8f v[3]) {
  // Degree 2, weights 1 2 2 1 2 1: x^2 xy xz y^2 yz z^2.
  const v8f w[6] = {x * x, 2.0f * x * y, 2.0f * x * z, y * y, 2.0f * y * z, z * z};
  v[0] = m[0] * w[0] + m[1] * w[1] + m[2] * w[2] + m[3] * w[3] + m[4] * w[4] + m[5] * w[5];
  v[1] = m[1] * w[0] + m[3] * w[1] + m[4] * w[2] + m[6] * w[3] + m[7] * w[4] + m[8] * w[5];
  v[2] = m[2] * w[0] + m[4] * w[1] + m[5] * w[2] + m[7] * w[3] + m[8] * w[4] + m[9] * w[5];
  s = x * v[0] + y * v[1] + z * v[2];
}

inline void hexadecapole(const v8f* m, v8f x, v8f y, v8f z, v8f& s, v8f v[3]) {
  // Degree 3, weights 1 3 3 3 6 3 1 3 3 1: x^3 x^2y x^2z xy^2 xyz xz^2 y^3 y^2z yz^2 z^3.
  const v8f x2 = x * x, y2 = y * y, z2 = z * z, x3 = 3.0f * x, y3 = 3.0f * y;
  const v8f w[10] = {x2 * x,  x3 * x * y, x3 * x * z, x3 * y2, 6.0f * x * y * z,
                     x3 * z2, y2 * y,     y3 * y * z, y3 * z2, z2 * z};
  v[0] = m[0] * w[0] + m[1] * w[1] + m[2] * w[2] + m[3] * w[3] + m[4] * w[4] + m[5] * w[5] +
         m[6] * w[6] + m[7] * w[7] + m[8] * w[8] + m[9] * w[9];
  v[1] = m[1] * w[0] + m[3] * w[1] + m[4] * w[2] + m[6] * w[3] + m[7] * w[4] + m[8] * w[5] +
         m[10] * w[6] + m[11] * w[7] + m[12] * w[8] + m[13] * w[9];
  v[2] = m[2] * w[0] + m[4] * w[1] + m[5] * w[2] + m[7] * w[3] + m[8] * w[4] + m[9] * w[5] +
         m[11] * w[6] + m[12] * w[7] + m[13] * w[8] + m[14] * w[9];
  s = x * v[0] + y * v[1] + z * v[2];
}

// Partial sums of one target, flushed into double every `flush_every` blocks: lane by lane in a
// fixed order (results do not depend on anything but the lists), the four sums side by side in
// one vector of doubles (written out, not left to the vectoriser, which does not always pair them).
constexpr std::size_t flush_every = 16;
struct Sums {
  v8f x{}, y{}, z{}, phi{};
  v4d d{};  // x, y, z, phi
  void flush_all() {
    for (std::size_t k = 0; k < lanes; ++k)
      d += v4d{static_cast<double>(x[k]), static_cast<double>(y[k]), static_cast<double>(z[k]),
               static_cast<double>(phi[k])};
    x = y = z = phi = v8f{};
  }
};

// Particle-particle (interactions.hpp), sources in the lanes; G applied by the caller.
void particles(const FloatLists& f, float tx, float ty, float tz, float eps2, Sums& s) {
  const v8f one = splat(1.0f);
  for (std::size_t j = 0, block = 0; j < f.n_particles; j += lanes, ++block) {
    const v8f dx = load(&f.px[j]) - tx, dy = load(&f.py[j]) - ty, dz = load(&f.pz[j]) - tz;
    const v8f d2 = dx * dx + dy * dy + dz * dz;
    const v8i other = d2 > 0.0f;  // the target itself contributes nothing
    const v8f inv = rsqrt(d2 + eps2 + select(~other, one));
    const v8f m_inv = select(other, load(&f.pm[j])) * inv, m_inv3 = m_inv * inv * inv;
    s.x += m_inv3 * dx;
    s.y += m_inv3 * dy;
    s.z += m_inv3 * dz;
    s.phi -= m_inv;
    if (block % flush_every == flush_every - 1) s.flush_all();
  }
  s.flush_all();
}

// The moments of one block of 8 cells (value v of lane k at c[v * 8 + k]) as cell_field reads
// them, with the contractions above.
struct LaneMoments {
  const float* c;
  v8f at(std::size_t v) const { return load(c + v * lanes); }
  v8f mass() const { return at(3); }
  v8f quadrupole(std::size_t k) const { return at(4 + k); }
  v8f octupole_trace(std::size_t k) const { return at(20 + k); }
  v8f hexadecapole_trace(std::size_t k) const { return at(38 + k); }
  v8f hexadecapole_trace2() const { return at(44); }
  void octupole(v8f x, v8f y, v8f z, v8f& s, v8f v[3]) const {
    v8f o[10];
    for (std::size_t k = 0; k < 10; ++k) o[k] = at(10 + k);
    gravity::octupole(o, x, y, z, s, v);
  }
  void hexadecapole(v8f x, v8f y, v8f z, v8f& s, v8f v[3]) const {
    v8f h[15];
    for (std::size_t k = 0; k < 15; ++k) h[k] = at(23 + k);
    gravity::hexadecapole(h, x, y, z, s, v);
  }
};

// Particle-cell through multipole Order (cell_expansion.hpp), cells in the lanes.
template <int Order>
void cells(const FloatLists& f, float tx, float ty, float tz, float eps2, Sums& s) {
  for (std::size_t j = 0, block = 0; j < f.n_cells; j += lanes, ++block) {
    const LaneMoments m{&f.cells[block * values * lanes]};
    const v8f rx = tx - m.at(0), ry = ty - m.at(1), rz = tz - m.at(2);
    const v8f r2 = rx * rx + ry * ry + rz * rz;
    const CellField<v8f> field = cell_field<Order, float>(m, rx, ry, rz, r2, rsqrt(r2 + eps2));
    const v8i real = m.mass() > 0.0f;  // padding lanes (massless, far away) contribute nothing
    s.x += select(real, field.x);
    s.y += select(real, field.y);
    s.z += select(real, field.z);
    s.phi -= select(real, field.phi);
    if (block % flush_every == flush_every - 1) s.flush_all();
  }
  s.flush_all();
}

std::size_t padded(std::size_t n) {
  return (n + lanes - 1) / lanes * lanes;
}

}  // namespace

void FloatLists::reset(std::size_t n_p, std::size_t n_c) {
  n_particles = padded(n_p);
  n_cells = padded(n_c);
  for (auto* v : {&px, &py, &pz, &pm}) v->assign(n_particles, 0.0f);
  cells.assign(n_cells * values, 0.0f);
  for (std::size_t c = n_c; c < n_cells; ++c)
    for (std::size_t v = 0; v < 3; ++v)
      cells[(c / lanes) * values * lanes + v * lanes + c % lanes] = 1e3f;
}

void moment_values(const Multipole& m, float* out) {
  std::size_t v = 0;
  auto put = [&](double value) { out[v++] = static_cast<float>(value); };
  put(m.mass);
  for (double q : m.quadrupole) put(q);
  for (double q : m.octupole) put(q);
  for (double q : m.octupole_trace) put(q);
  for (double q : m.hexadecapole) put(q);
  for (double q : m.hexadecapole_trace) put(q);
  put(m.hexadecapole_trace2);
}

void evaluate_float(const SourceParticles& tp, std::size_t first, std::size_t n, double ox,
                    double oy, double oz, const FloatLists& f, int order, double g, double eps2,
                    std::vector<Acceleration>& out) {
  const auto e2 = static_cast<float>(eps2);
  for (std::size_t i = first; i < first + n; ++i) {
    const auto tx = static_cast<float>(tp.x[i] - ox), ty = static_cast<float>(tp.y[i] - oy),
               tz = static_cast<float>(tp.z[i] - oz);
    Sums s;
    particles(f, tx, ty, tz, e2, s);
    switch (order) {
      case 2:
        cells<2>(f, tx, ty, tz, e2, s);
        break;
      case 3:
        cells<3>(f, tx, ty, tz, e2, s);
        break;
      default:
        cells<4>(f, tx, ty, tz, e2, s);
        break;
    }
    out[i].x += g * s.d[0];
    out[i].y += g * s.d[1];
    out[i].z += g * s.d[2];
    out[i].potential += g * s.d[3];
  }
}

}  // namespace ringpatch::gravity
