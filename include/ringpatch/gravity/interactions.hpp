// ringpatch/gravity/interactions.hpp — the two gravity kernels, header-visible so that the walk
// and the direct sum inline them into plain loops the compiler vectorises:
//   particle-particle with Plummer softening, a = G m d / (|d|^2 + eps^2)^(3/2), d = source -
//   target; particle-cell, monopole + traceless quadrupole (Q_ij = sum m (3 d_i d_j - d^2
//   delta_ij)):
//     phi = -G M / r - (G/2) r.Q.r / r^5,   a = -G M r / r^3 + G [Q.r / r^5 - (5/2) (r.Q.r) r /
//     r^7],
//   r = target - centre of mass (e.g. Barnes & Hut 1986; Hernquist 1987, ApJS 64, 715, eq. 2.1).
// A source at exactly the target's position (the target itself) contributes nothing.
#pragma once

#include <cmath>
#include <vector>

#include "ringpatch/gravity/kd_tree.hpp"
#include "ringpatch/gravity/multipole_terms.hpp"

namespace ringpatch::gravity {

struct Acceleration {
  double x = 0, y = 0, z = 0, potential = 0;
};

// Sums particle-particle terms over n sources (SoA) for a target at (tx, ty, tz).
inline void add_particles(Acceleration& acc, double tx, double ty, double tz, const double* sx,
                          const double* sy, const double* sz, const double* sm, std::size_t n,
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

// Cells accepted for a bucket, SoA: centre (already shifted by the replica offset), mass, Q, and
// the full moments for the higher orders.
struct CellList {
  std::vector<double> x, y, z, mass, qxx, qxy, qxz, qyy, qyz, qzz;
  std::vector<const Multipole*> moments;
  std::size_t size() const { return x.size(); }
  void clear() {
    for (auto* c : {&x, &y, &z, &mass, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) c->clear();
    moments.clear();
  }
  void push(const Multipole& m, double ox, double oy, double oz) {
    moments.push_back(&m);
    x.push_back(m.centre[0] + ox);
    y.push_back(m.centre[1] + oy);
    z.push_back(m.centre[2] + oz);
    mass.push_back(m.mass);
    qxx.push_back(m.quadrupole[0]);
    qxy.push_back(m.quadrupole[1]);
    qxz.push_back(m.quadrupole[2]);
    qyy.push_back(m.quadrupole[3]);
    qyz.push_back(m.quadrupole[4]);
    qzz.push_back(m.quadrupole[5]);
  }
};

inline void add_cells(Acceleration& acc, double tx, double ty, double tz, const CellList& c,
                      double g, double softening2) {
  double ax = 0, ay = 0, az = 0, phi = 0;
  const std::size_t n = c.size();
  for (std::size_t j = 0; j < n; ++j) {
    const double rx = tx - c.x[j], ry = ty - c.y[j], rz = tz - c.z[j];
    const double r2 = rx * rx + ry * ry + rz * rz;
    const double inv = 1.0 / std::sqrt(r2 + softening2), inv2 = inv * inv;
    const double inv3 = inv * inv2, inv5 = inv3 * inv2, inv7 = inv5 * inv2;
    const double qrx = c.qxx[j] * rx + c.qxy[j] * ry + c.qxz[j] * rz;
    const double qry = c.qxy[j] * rx + c.qyy[j] * ry + c.qyz[j] * rz;
    const double qrz = c.qxz[j] * rx + c.qyz[j] * ry + c.qzz[j] * rz;
    const double rqr = rx * qrx + ry * qry + rz * qrz;
    const double radial = -c.mass[j] * inv3 - 2.5 * rqr * inv7;
    ax += g * (radial * rx + qrx * inv5);
    ay += g * (radial * ry + qry * inv5);
    az += g * (radial * rz + qrz * inv5);
    phi -= g * (c.mass[j] * inv + 0.5 * rqr * inv5);
  }
  acc.x += ax;
  acc.y += ay;
  acc.z += az;
  acc.potential += phi;
}

// The octupole (order 3) and hexadecapole (order 4) terms of accepted cells, added to what
// add_cells gives. With symmetric trace-free moments Q_n the expansion is
//   phi = -G sum_n c_n Q_n[r^n] / r^(2n+1),  c_n = (2n-1)!!/n!  (1, 1, 3/2, 5/2, 35/8),
//   a = G sum_n c_n [n Q_n[r^(n-1)] / r^(2n+1) - (2n+1) Q_n[r^n] r / r^(2n+3)],
// (the Legendre expansion of 1/|r - d|), and the trace-free contractions follow from the raw
// ones: Q_3[r^3] = M_3[r^3] - (3/5) r^2 (t_3 . r),
//       Q_4[r^4] = M_4[r^4] - (6/7) r^2 T_4[r^2] + (3/35) s_4 r^4.
inline void add_high_order(Acceleration& acc, double tx, double ty, double tz, const CellList& c,
                           int order, double g, double softening2) {
  double ax = 0, ay = 0, az = 0, phi = 0;
  const std::size_t n = c.size();
  for (std::size_t j = 0; j < n; ++j) {
    const Multipole& m = *c.moments[j];
    const double r[3] = {tx - c.x[j], ty - c.y[j], tz - c.z[j]};
    const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const double inv = 1.0 / std::sqrt(r2 + softening2), inv2 = inv * inv;
    const double inv7 = inv * inv2 * inv2 * inv2, inv9 = inv7 * inv2, inv11 = inv9 * inv2;
    double s3, v3[3];
    contract(octupole_terms, m.octupole, 3, r[0], r[1], r[2], s3, v3);
    const double* t3 = m.octupole_trace;
    const double rt = t3[0] * r[0] + t3[1] * r[1] + t3[2] * r[2];
    const double p3 = s3 - 0.6 * r2 * rt;
    double p4 = 0, v4[3] = {0, 0, 0};
    if (order >= 4) {
      double s4;
      contract(hexadecapole_terms, m.hexadecapole, 4, r[0], r[1], r[2], s4, v4);
      const double* t = m.hexadecapole_trace;
      const double tr[3] = {t[0] * r[0] + t[1] * r[1] + t[2] * r[2],
                            t[1] * r[0] + t[3] * r[1] + t[4] * r[2],
                            t[2] * r[0] + t[4] * r[1] + t[5] * r[2]};
      const double rtr = r[0] * tr[0] + r[1] * tr[1] + r[2] * tr[2];
      const double s = m.hexadecapole_trace2;
      p4 = s4 - (6.0 / 7.0) * r2 * rtr + (3.0 / 35.0) * s * r2 * r2;
      for (int k = 0; k < 3; ++k)
        v4[k] -= (3.0 / 7.0) * (r[k] * rtr + r2 * tr[k]) - (3.0 / 35.0) * s * r2 * r[k];
    }
    double a[3];
    for (int k = 0; k < 3; ++k) {
      const double v3k = v3[k] - 0.2 * (2 * r[k] * rt + r2 * t3[k]);
      a[k] = 2.5 * (3 * v3k * inv7 - 7 * p3 * r[k] * inv9) +
             4.375 * (4 * v4[k] * inv9 - 9 * p4 * r[k] * inv11);
    }
    ax += g * a[0];
    ay += g * a[1];
    az += g * a[2];
    phi -= g * (2.5 * p3 * inv7 + 4.375 * p4 * inv9);
  }
  acc.x += ax;
  acc.y += ay;
  acc.z += az;
  acc.potential += phi;
}

}  // namespace ringpatch::gravity
