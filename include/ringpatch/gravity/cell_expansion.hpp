// ringpatch/gravity/cell_expansion.hpp — the particle-cell multipole expansion (to hexadecapole)
// for one target, written once for the double kernel (interactions.hpp: one cell, V = double) and
// the 8-lane float kernel (float_walk.cpp: 8 cells, V = 8 floats). Header-visible and always
// inlined, so each kernel keeps its own vector loop.
#pragma once

// With symmetric trace-free moments Q_n the expansion is
//   phi = -G sum_n c_n Q_n[r^n] / r^(2n+1),  c_n = (2n-1)!!/n!  (1, 1, 3/2, 5/2, 35/8),
//   a = G sum_n c_n [n Q_n[r^(n-1)] / r^(2n+1) - (2n+1) Q_n[r^n] r / r^(2n+3)],
// r = target - centre of mass (the Legendre expansion of 1/|r - d|; no dipole about the centre
// of mass). The trace-free contractions follow from the raw moments and their traces:
//   Q_2[r^2] = (1/3) r.Q.r with Q = sum m (3 d d - d^2 I),
//   Q_3[r^3] = M_3[r^3] - (3/5) r^2 (t_3 . r),
//   Q_4[r^4] = M_4[r^4] - (6/7) r^2 T_4[r^2] + (3/35) s_4 r^4.
namespace ringpatch::gravity {

// One cell's field on a target without the factor G: acceleration G (x, y, z), potential -G phi.
template <class V>
struct CellField {
  V x, y, z, phi;
};

// The expansion through multipole Order (2, 3 or 4) at r = (rx, ry, rz), r2 = |r|^2 and
// inv = 1/sqrt(r2 + softening^2), in lanes V with scalar constants S. Moments gives the cell's
// moments as V values: mass(), quadrupole(k) (xx xy xz yy yz zz), octupole_trace(k) (3),
// hexadecapole_trace(k) (6, the order of the quadrupole), hexadecapole_trace2(), and
// octupole(x, y, z, s, v), hexadecapole(x, y, z, s, v): the raw contractions M_n[r^n] -> s and
// M_n[r^(n-1)] -> v[3] (multipole_terms.hpp).
template <int Order, class S, class V, class Moments>
[[gnu::always_inline]] inline CellField<V> cell_field(const Moments& m, V rx, V ry, V rz, V r2,
                                                      V inv) {
  const V inv2 = inv * inv;
  const V inv3 = inv * inv2, inv5 = inv3 * inv2, inv7 = inv5 * inv2;
  // Monopole and quadrupole.
  const V q[6] = {m.quadrupole(0), m.quadrupole(1), m.quadrupole(2),
                  m.quadrupole(3), m.quadrupole(4), m.quadrupole(5)};
  const V mass = m.mass();
  const V qrx = q[0] * rx + q[1] * ry + q[2] * rz;
  const V qry = q[1] * rx + q[3] * ry + q[4] * rz;
  const V qrz = q[2] * rx + q[4] * ry + q[5] * rz;
  const V rqr = rx * qrx + ry * qry + rz * qrz;
  V radial = -mass * inv3 - S(2.5) * rqr * inv7;
  V ax = qrx * inv5, ay = qry * inv5, az = qrz * inv5;
  V phi = mass * inv + S(0.5) * rqr * inv5;
  if constexpr (Order >= 3) {
    const V inv9 = inv7 * inv2;
    const V t3[3] = {m.octupole_trace(0), m.octupole_trace(1), m.octupole_trace(2)};
    V s3, v3[3];
    m.octupole(rx, ry, rz, s3, v3);
    const V rt = t3[0] * rx + t3[1] * ry + t3[2] * rz;
    const V p3 = s3 - S(0.6) * r2 * rt;
    radial -= S(17.5) * p3 * inv9;
    ax += S(7.5) * (v3[0] - S(0.2) * (S(2) * rx * rt + r2 * t3[0])) * inv7;
    ay += S(7.5) * (v3[1] - S(0.2) * (S(2) * ry * rt + r2 * t3[1])) * inv7;
    az += S(7.5) * (v3[2] - S(0.2) * (S(2) * rz * rt + r2 * t3[2])) * inv7;
    phi += S(2.5) * p3 * inv7;
  }
  if constexpr (Order >= 4) {
    const V inv9 = inv7 * inv2, inv11 = inv9 * inv2;
    const V t4[6] = {m.hexadecapole_trace(0), m.hexadecapole_trace(1), m.hexadecapole_trace(2),
                     m.hexadecapole_trace(3), m.hexadecapole_trace(4), m.hexadecapole_trace(5)};
    const V s4 = m.hexadecapole_trace2();
    V s, v4[3];
    m.hexadecapole(rx, ry, rz, s, v4);
    const V trx = t4[0] * rx + t4[1] * ry + t4[2] * rz;
    const V try_ = t4[1] * rx + t4[3] * ry + t4[4] * rz;
    const V trz = t4[2] * rx + t4[4] * ry + t4[5] * rz;
    const V rtr = rx * trx + ry * try_ + rz * trz;
    const V p4 = s - (S(6) / S(7)) * r2 * rtr + (S(3) / S(35)) * s4 * r2 * r2;
    const V common = -(S(3) / S(7)) * rtr + (S(3) / S(35)) * s4 * r2;
    radial -= S(39.375) * p4 * inv11;
    ax += S(17.5) * (v4[0] + common * rx - (S(3) / S(7)) * r2 * trx) * inv9;
    ay += S(17.5) * (v4[1] + common * ry - (S(3) / S(7)) * r2 * try_) * inv9;
    az += S(17.5) * (v4[2] + common * rz - (S(3) / S(7)) * r2 * trz) * inv9;
    phi += S(4.375) * p4 * inv9;
  }
  return {ax + radial * rx, ay + radial * ry, az + radial * rz, phi};
}

}  // namespace ringpatch::gravity
