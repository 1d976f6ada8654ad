// ringpatch/gravity/interactions.hpp — the particle-particle and particle-cell (to hexadecapole)
// gravity kernels, header-visible so that the walk and the direct sum inline them into vector
// loops.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "ringpatch/gravity/cell_expansion.hpp"
#include "ringpatch/gravity/kd_tree.hpp"
#include "ringpatch/gravity/multipole_terms.hpp"

// The kernels:
//   particle-particle with Plummer softening, a = G m d / (|d|^2 + eps^2)^(3/2), d = source -
//   target,
//     vectorised over the sources of one target;
//   particle-cell to hexadecapole order (the expansion of cell_expansion.hpp), vectorised over the
//     targets of one bucket (the cell's moments are then loop constants).
// A source at exactly the target's position (the target itself) contributes nothing.
namespace ringpatch::gravity {

struct Acceleration {
  double x = 0, y = 0, z = 0, potential = 0;
};

// Targets of one evaluation, structure of arrays; results are added to a*, phi.
struct TargetBlock {
  const double *x, *y, *z;
  std::size_t n;
  double *ax, *ay, *az, *phi;
};

// Sums particle-particle terms over n sources (SoA) for a target at (tx, ty, tz).
[[gnu::always_inline]] inline void add_particles(Acceleration& acc, double tx, double ty, double tz,
                                                 const double* sx, const double* sy,
                                                 const double* sz, const double* sm, std::size_t n,
                                                 double g, double softening2) {
  double ax = 0, ay = 0, az = 0, phi = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double dx = sx[j] - tx, dy = sy[j] - ty, dz = sz[j] - tz;
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double m = d2 > 0 ? sm[j] : 0.0;  // self-interaction excluded
    const double inv = 1.0 / std::sqrt(d2 + softening2 + (d2 > 0 ? 0.0 : 1.0));
    const double gm_inv = g * m * inv, gm_inv3 = gm_inv * inv * inv;
    ax += gm_inv3 * dx;
    ay += gm_inv3 * dy;
    az += gm_inv3 * dz;
    phi -= gm_inv;
  }
  acc.x += ax;
  acc.y += ay;
  acc.z += az;
  acc.potential += phi;
}

// A Multipole as cell_field reads it: scalars, the contractions of multipole_terms.hpp.
struct MultipoleMoments {
  const Multipole& m;
  double mass() const { return m.mass; }
  double quadrupole(std::size_t k) const { return m.quadrupole[k]; }
  double octupole_trace(std::size_t k) const { return m.octupole_trace[k]; }
  double hexadecapole_trace(std::size_t k) const { return m.hexadecapole_trace[k]; }
  double hexadecapole_trace2() const { return m.hexadecapole_trace2; }
  void octupole(double x, double y, double z, double& s, double v[3]) const {
    contract_octupole(m.octupole, x, y, z, s, v);
  }
  void hexadecapole(double x, double y, double z, double& s, double v[3]) const {
    contract_hexadecapole(m.hexadecapole, x, y, z, s, v);
  }
};

// The field of one cell (centre already displaced by its replica offset) on every target of a
// block, through multipole Order (2, 3 or 4; a template so that the loop has no branches).
template <int Order>
[[gnu::always_inline]] inline void add_cell(const TargetBlock& t, const Multipole& m, double cx,
                                            double cy, double cz, double g, double softening2) {
  const MultipoleMoments moments{m};
  const double* __restrict tx = t.x;
  const double* __restrict ty = t.y;
  const double* __restrict tz = t.z;
  double* __restrict out_x = t.ax;
  double* __restrict out_y = t.ay;
  double* __restrict out_z = t.az;
  double* __restrict out_phi = t.phi;
  const std::size_t n = t.n;
  for (std::size_t i = 0; i < n; ++i) {
    const double rx = tx[i] - cx, ry = ty[i] - cy, rz = tz[i] - cz;
    const double r2 = rx * rx + ry * ry + rz * rz;
    const double inv = 1.0 / std::sqrt(r2 + softening2);
    const CellField<double> f = cell_field<Order, double>(moments, rx, ry, rz, r2, inv);
    out_x[i] += g * f.x;
    out_y[i] += g * f.y;
    out_z[i] += g * f.z;
    out_phi[i] -= g * f.phi;
  }
}

// Cells accepted for a bucket: their moments and displaced centres.
struct CellList {
  std::vector<const Multipole*> moments;
  std::vector<double> x, y, z;
  std::size_t size() const { return moments.size(); }
  void clear() {
    moments.clear();
    x.clear();
    y.clear();
    z.clear();
  }
  void push(const Multipole& m, double ox, double oy, double oz) {
    moments.push_back(&m);
    x.push_back(m.centre[0] + ox);
    y.push_back(m.centre[1] + oy);
    z.push_back(m.centre[2] + oz);
  }
};

}  // namespace ringpatch::gravity
