// ringpatch/gravity/interactions.hpp — the particle-particle and particle-cell (to hexadecapole)
// gravity kernels, header-visible so that the walk and the direct sum inline them into vector
// loops.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "ringpatch/gravity/kd_tree.hpp"
#include "ringpatch/gravity/multipole_terms.hpp"

// The kernels:
//   particle-particle with Plummer softening, a = G m d / (|d|^2 + eps^2)^(3/2), d = source -
//   target,
//     vectorised over the sources of one target;
//   particle-cell to hexadecapole order, vectorised over the targets of one bucket (the cell's
//     moments are then loop constants). With symmetric trace-free moments Q_n the expansion is
//       phi = -G sum_n c_n Q_n[r^n] / r^(2n+1),  c_n = (2n-1)!!/n!  (1, 1, 3/2, 5/2, 35/8),
//       a = G sum_n c_n [n Q_n[r^(n-1)] / r^(2n+1) - (2n+1) Q_n[r^n] r / r^(2n+3)],
//     r = target - centre of mass (the Legendre expansion of 1/|r - d|; no dipole about the centre
//     of mass). The trace-free contractions follow from the raw moments and their traces:
//       Q_2[r^2] = (1/3) r.Q.r with Q = sum m (3 d d - d^2 I),
//       Q_3[r^3] = M_3[r^3] - (3/5) r^2 (t_3 . r),
//       Q_4[r^4] = M_4[r^4] - (6/7) r^2 T_4[r^2] + (3/35) s_4 r^4.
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

// The field of one cell (centre already displaced by its replica offset) on every target of a
// block, through multipole Order (2, 3 or 4; a template so that the loop has no branches).
template <int Order>
[[gnu::always_inline]] inline void add_cell(const TargetBlock& t, const Multipole& m, double cx,
                                            double cy, double cz, double g, double softening2) {
  const double* q = m.quadrupole;
  const double* t3 = m.octupole_trace;
  const double* t4 = m.hexadecapole_trace;
  const double s4 = m.hexadecapole_trace2;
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
    const double inv = 1.0 / std::sqrt(r2 + softening2), inv2 = inv * inv;
    const double inv3 = inv * inv2, inv5 = inv3 * inv2, inv7 = inv5 * inv2, inv9 = inv7 * inv2,
                 inv11 = inv9 * inv2;
    // Monopole and quadrupole.
    const double qrx = q[0] * rx + q[1] * ry + q[2] * rz;
    const double qry = q[1] * rx + q[3] * ry + q[4] * rz;
    const double qrz = q[2] * rx + q[4] * ry + q[5] * rz;
    const double rqr = rx * qrx + ry * qry + rz * qrz;
    double radial = -m.mass * inv3 - 2.5 * rqr * inv7;
    double ax = qrx * inv5, ay = qry * inv5, az = qrz * inv5;
    double phi = m.mass * inv + 0.5 * rqr * inv5;
    if constexpr (Order >= 3) {
      double s3, v3[3];
      contract_octupole(m.octupole, rx, ry, rz, s3, v3);
      const double rt = t3[0] * rx + t3[1] * ry + t3[2] * rz;
      const double p3 = s3 - 0.6 * r2 * rt;
      radial -= 17.5 * p3 * inv9;
      ax += 7.5 * (v3[0] - 0.2 * (2 * rx * rt + r2 * t3[0])) * inv7;
      ay += 7.5 * (v3[1] - 0.2 * (2 * ry * rt + r2 * t3[1])) * inv7;
      az += 7.5 * (v3[2] - 0.2 * (2 * rz * rt + r2 * t3[2])) * inv7;
      phi += 2.5 * p3 * inv7;
    }
    if constexpr (Order >= 4) {
      double s, v4[3];
      contract_hexadecapole(m.hexadecapole, rx, ry, rz, s, v4);
      const double trx = t4[0] * rx + t4[1] * ry + t4[2] * rz;
      const double try_ = t4[1] * rx + t4[3] * ry + t4[4] * rz;
      const double trz = t4[2] * rx + t4[4] * ry + t4[5] * rz;
      const double rtr = rx * trx + ry * try_ + rz * trz;
      const double p4 = s - (6.0 / 7.0) * r2 * rtr + (3.0 / 35.0) * s4 * r2 * r2;
      const double common = -(3.0 / 7.0) * rtr + (3.0 / 35.0) * s4 * r2;
      radial -= 39.375 * p4 * inv11;
      ax += 17.5 * (v4[0] + common * rx - (3.0 / 7.0) * r2 * trx) * inv9;
      ay += 17.5 * (v4[1] + common * ry - (3.0 / 7.0) * r2 * try_) * inv9;
      az += 17.5 * (v4[2] + common * rz - (3.0 / 7.0) * r2 * trz) * inv9;
      phi += 4.375 * p4 * inv9;
    }
    out_x[i] += g * (ax + radial * rx);
    out_y[i] += g * (ay + radial * ry);
    out_z[i] += g * (az + radial * rz);
    out_phi[i] -= g * phi;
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
