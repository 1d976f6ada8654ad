// ringpatch/gravity/float_walk.hpp — the single-precision evaluation of one bucket's interaction
// lists (gravity.precision = "float"): 8-lane float kernels over the list entries, positions
// relative to the bucket's centre, partial sums flushed into double.
#pragma once

#include <cstddef>
#include <vector>

#include "ringpatch/gravity/interactions.hpp"
#include "ringpatch/gravity/kd_tree.hpp"

// Why this is accurate enough. Positions are subtracted from the bucket's centre in double and
// only then rounded to float, so a separation d of a source a distance D from the centre carries
// an absolute error of eps D (eps = 2^-24 = 6e-8), a relative one of eps (D + s) / d with s the
// bucket's extent: a few eps for every source the walk does not resolve into a cell. 1/sqrt is
// the hardware estimate (relative error <= 1.5 2^-12) refined by one Newton step, which leaves
// 1.5 e^2 + a few eps = 2.4e-7 = 4 eps; the force term, ~ inv^3, then has <= 12 eps from 1/sqrt
// plus ~8 eps from the products, 20 eps per term in all. Each of the 8 lanes sums at most 16
// terms in float before they are added into double (<= 16 eps of a partial sum). So the float
// field of a target differs from the double one by at most ~40 eps sum_j |a_j| (sum over its list
// entries of the magnitudes of their terms, about sum_j G m_j / r_j^2), 2.4e-6 of that sum
// (tests/physics/test_gravity.cpp checks this bound); errors of random sign add up as
// sqrt(n), so the rms error is far below it.
namespace ringpatch::gravity {

// The lists of one bucket in float, padded to whole blocks of 8 lanes.
struct FloatLists {
  static constexpr std::size_t lanes = 8;
  // Values per cell: centre (3), then the moments of moment_values.
  static constexpr std::size_t cell_values = 45;
  std::vector<float> px, py, pz, pm;  // particles, SoA
  // Cells in blocks of 8: value v of cell j at [(j / 8) * 45 * 8 + v * 8 + j % 8].
  std::vector<float> cells;
  std::size_t n_particles = 0, n_cells = 0;  // padded counts

  // Room for n_p particles and n_c cells; padding entries are massless (cells 1 km away).
  void reset(std::size_t n_p, std::size_t n_c);
  void set_particle(std::size_t k, float x, float y, float z, float m) {
    px[k] = x;
    py[k] = y;
    pz[k] = z;
    pm[k] = m;
  }
  // Cell k: centre relative to the bucket, moments as written by moment_values.
  void set_cell(std::size_t k, float x, float y, float z, const float* moments) {
    float* block = &cells[(k / lanes) * cell_values * lanes + k % lanes];
    block[0] = x;
    block[lanes] = y;
    block[2 * lanes] = z;
    for (std::size_t v = 3; v < cell_values; ++v) block[v * lanes] = moments[v - 3];
  }
};

// The 42 moment values of a cell in float, in the order the float kernel reads them: mass,
// quadrupole, octupole, its trace, hexadecapole, its traces.
void moment_values(const Multipole& m, float* out);

// Adds the field of the float lists on targets [first, first + n) of `tp` (tree order) to out.
void evaluate_float(const SourceParticles& tp, std::size_t first, std::size_t n, double ox,
                    double oy, double oz, const FloatLists& f, int order, double g, double eps2,
                    std::vector<Acceleration>& out);

}  // namespace ringpatch::gravity
