// ringpatch/gravity/multipole_terms.hpp — the monomials x^a y^b z^c of the raw octupole (a+b+c
// = 3) and hexadecapole (= 4) moments, their multinomial weights n!/(a! b! c!), and the
// contractions M[r^n] (a scalar) and M[r^(n-1)] = grad(M[r^n]) / n (a vector) of a symmetric
// tensor stored by monomial. The contractions are unrolled (generated once from the tables by a
// few lines of Python; regenerate them if a table changes) so the compiler can schedule them.
#pragma once

#include <array>

namespace ringpatch::gravity {

struct Monomial {
  int a, b, c;    // exponents of x, y, z
  double weight;  // n! / (a! b! c!): how many index orderings the component stands for
};

inline constexpr std::array<Monomial, 10> octupole_terms{{{3, 0, 0, 1},
                                                          {2, 1, 0, 3},
                                                          {2, 0, 1, 3},
                                                          {1, 2, 0, 3},
                                                          {1, 1, 1, 6},
                                                          {1, 0, 2, 3},
                                                          {0, 3, 0, 1},
                                                          {0, 2, 1, 3},
                                                          {0, 1, 2, 3},
                                                          {0, 0, 3, 1}}};
inline constexpr std::array<Monomial, 15> hexadecapole_terms{{{4, 0, 0, 1},
                                                              {3, 1, 0, 4},
                                                              {3, 0, 1, 4},
                                                              {2, 2, 0, 6},
                                                              {2, 1, 1, 12},
                                                              {2, 0, 2, 6},
                                                              {1, 3, 0, 4},
                                                              {1, 2, 1, 12},
                                                              {1, 1, 2, 12},
                                                              {1, 0, 3, 4},
                                                              {0, 4, 0, 1},
                                                              {0, 3, 1, 4},
                                                              {0, 2, 2, 6},
                                                              {0, 1, 3, 4},
                                                              {0, 0, 4, 1}}};

// Generated: M[r^3] and grad(M[r^3])/3 for the monomial order of multipole_terms.hpp.
[[gnu::always_inline]] inline void contract_octupole(const double* m, double x, double y, double z,
                                                     double& s, double v[3]) {
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  const double x3 = x2 * x, y3 = y2 * y, z3 = z2 * z;
  s = 1.0 * m[0] * x3 + 3.0 * m[1] * x2 * y + 3.0 * m[2] * x2 * z + 3.0 * m[3] * x * y2 +
      6.0 * m[4] * x * y * z + 3.0 * m[5] * x * z2 + 1.0 * m[6] * y3 + 3.0 * m[7] * y2 * z +
      3.0 * m[8] * y * z2 + 1.0 * m[9] * z3;
  v[0] = 1.0 * m[0] * x2 + 2.0 * m[1] * x * y + 2.0 * m[2] * x * z + 1.0 * m[3] * y2 +
         2.0 * m[4] * y * z + 1.0 * m[5] * z2;
  v[1] = 1.0 * m[1] * x2 + 2.0 * m[3] * x * y + 2.0 * m[4] * x * z + 1.0 * m[6] * y2 +
         2.0 * m[7] * y * z + 1.0 * m[8] * z2;
  v[2] = 1.0 * m[2] * x2 + 2.0 * m[4] * x * y + 2.0 * m[5] * x * z + 1.0 * m[7] * y2 +
         2.0 * m[8] * y * z + 1.0 * m[9] * z2;
}

// Generated: M[r^4] and grad(M[r^4])/4 for the monomial order of multipole_terms.hpp.
[[gnu::always_inline]] inline void contract_hexadecapole(const double* m, double x, double y,
                                                         double z, double& s, double v[3]) {
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  const double x3 = x2 * x, y3 = y2 * y, z3 = z2 * z;
  const double x4 = x2 * x2, y4 = y2 * y2, z4 = z2 * z2;
  s = 1.0 * m[0] * x4 + 4.0 * m[1] * x3 * y + 4.0 * m[2] * x3 * z + 6.0 * m[3] * x2 * y2 +
      12.0 * m[4] * x2 * y * z + 6.0 * m[5] * x2 * z2 + 4.0 * m[6] * x * y3 +
      12.0 * m[7] * x * y2 * z + 12.0 * m[8] * x * y * z2 + 4.0 * m[9] * x * z3 + 1.0 * m[10] * y4 +
      4.0 * m[11] * y3 * z + 6.0 * m[12] * y2 * z2 + 4.0 * m[13] * y * z3 + 1.0 * m[14] * z4;
  v[0] = 1.0 * m[0] * x3 + 3.0 * m[1] * x2 * y + 3.0 * m[2] * x2 * z + 3.0 * m[3] * x * y2 +
         6.0 * m[4] * x * y * z + 3.0 * m[5] * x * z2 + 1.0 * m[6] * y3 + 3.0 * m[7] * y2 * z +
         3.0 * m[8] * y * z2 + 1.0 * m[9] * z3;
  v[1] = 1.0 * m[1] * x3 + 3.0 * m[3] * x2 * y + 3.0 * m[4] * x2 * z + 3.0 * m[6] * x * y2 +
         6.0 * m[7] * x * y * z + 3.0 * m[8] * x * z2 + 1.0 * m[10] * y3 + 3.0 * m[11] * y2 * z +
         3.0 * m[12] * y * z2 + 1.0 * m[13] * z3;
  v[2] = 1.0 * m[2] * x3 + 3.0 * m[4] * x2 * y + 3.0 * m[5] * x2 * z + 3.0 * m[7] * x * y2 +
         6.0 * m[8] * x * y * z + 3.0 * m[9] * x * z2 + 1.0 * m[11] * y3 + 3.0 * m[12] * y2 * z +
         3.0 * m[13] * y * z2 + 1.0 * m[14] * z3;
}

}  // namespace ringpatch::gravity
