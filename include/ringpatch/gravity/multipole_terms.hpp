// ringpatch/gravity/multipole_terms.hpp — the monomials x^a y^b z^c of the raw octupole (a+b+c
// = 3) and hexadecapole (= 4) moments, their multinomial weights n!/(a! b! c!), and the
// contractions M[r^n] (a scalar) and M[r^(n-1)] = grad(M[r^n]) / n (a vector) of a symmetric
// tensor stored by monomial.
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

inline double integer_power(double v, int n) {
  double r = 1;
  for (int i = 0; i < n; ++i) r *= v;
  return r;
}

inline double monomial(const Monomial& t, double x, double y, double z) {
  return integer_power(x, t.a) * integer_power(y, t.b) * integer_power(z, t.c);
}

// M[r^n] and grad(M[r^n]) / n for a tensor of order n given by its monomial components.
template <std::size_t N>
inline void contract(const std::array<Monomial, N>& terms, const double* m, int n, double x,
                     double y, double z, double& scalar, double vector[3]) {
  double px[5], py[5], pz[5];
  px[0] = py[0] = pz[0] = 1;
  for (int i = 1; i < 5; ++i) {
    px[i] = px[i - 1] * x;
    py[i] = py[i - 1] * y;
    pz[i] = pz[i - 1] * z;
  }
  scalar = 0;
  vector[0] = vector[1] = vector[2] = 0;
  for (std::size_t t = 0; t < N; ++t) {
    const Monomial& k = terms[t];
    const double w = k.weight * m[t];
    scalar += w * px[k.a] * py[k.b] * pz[k.c];
    if (k.a) vector[0] += w * k.a * px[k.a - 1] * py[k.b] * pz[k.c];
    if (k.b) vector[1] += w * k.b * px[k.a] * py[k.b - 1] * pz[k.c];
    if (k.c) vector[2] += w * k.c * px[k.a] * py[k.b] * pz[k.c - 1];
  }
  for (int i = 0; i < 3; ++i) vector[i] /= n;
}

}  // namespace ringpatch::gravity
