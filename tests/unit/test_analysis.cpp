// tests/unit/test_analysis.cpp — `ringpatch analyze`'s measures against hand-made truth: body
// sizes of known aggregates (the equivalent ellipsoid of their moments), a power-law population,
// a lattice of known optical depth (across the sheared boundary), a slab of known RMS height, a
// known velocity dispersion and filling factor, the time averages of §3.2, the wavelength and
// pitch angle of a synthetic sinusoidal surface density and the local optical depth histogram.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "ringpatch/analysis/body_sizes.hpp"
#include "ringpatch/analysis/gap_profile.hpp"
#include "ringpatch/analysis/power_law_fit.hpp"
#include "ringpatch/analysis/ring_structure.hpp"
#include "ringpatch/analysis/snapshot_analysis.hpp"
#include "ringpatch/analysis/touching_groups.hpp"
#include "ringpatch/analysis/wake_spectrum.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/scene/scene.hpp"
#include "tools/sphere_record.hpp"

namespace ringpatch::analysis {
namespace {

constexpr double pi = constants::pi;
const parallel::Communicator self = parallel::Communicator::self();

// A sphere at rest (analysis tests set velocities where they need them).
ParticleRecord ball(std::uint64_t id, std::int64_t aggregate, const Vec3& r, double radius = 1.0) {
  return testing::sphere(id, r, Vec3::Zero(), 0, aggregate, radius);
}

// A sheared patch of lx x ly at Omega, and the time at which its shear offset is s.
Scene patch_scene(double lx, double ly, double omega) {
  Scene scene;
  scene.frame = Frame::patch;
  scene.omega = scene.omega_z = omega;
  scene.lx = lx;
  scene.ly = ly;
  return scene;
}
double time_of_offset(const Scene& scene, double s) {
  return s / (1.5 * scene.omega * scene.lx);
}

TEST(Analysis, KnownAggregatesHaveTheirEllipsoidRadii) {
  // A rod of n touching spheres along x: b = c = R and a^2 = R^2 + 5 <x^2> (I_xx = n (2/5) m R^2,
  // I_yy = I_zz = I_xx + m sum x^2): a dumbbell has a = sqrt(6) R, a rod of five sqrt(41) R.
  io::StateFile state;
  state.header.time = 0;
  state.header.omega = 1.2e-4;
  state.header.lx = state.header.ly = 100;
  std::uint64_t id = 0;
  for (int k = 0; k < 2; ++k) state.particles.append(ball(id++, 3, {2.0 * k - 1, 20, 0}));
  for (int k = 0; k < 5; ++k) state.particles.append(ball(id++, 9, {2.0 * k - 4, -20, 0}));
  for (int k = 0; k < 10; ++k) state.particles.append(ball(id++, -1, {-40, 4.0 * k - 20, 0}));
  const SnapshotAnalysis a = analyze_snapshot(self, state, AnalysisOptions{});
  auto value = [&](const char* name) {
    for (std::size_t k = 0; k < column_names.size(); ++k)
      if (std::string(column_names[k]) == name) return a.row[k];
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_EQ(value("n_aggregates"), 2);
  EXPECT_NEAR(value("free_percent"), 100.0 * 10 / 17, 1e-12);
  EXPECT_NEAR(value("r_max"), std::cbrt(std::sqrt(41.0)), 1e-9);
  EXPECT_EQ(value("r_max_members"), 5);
  int found = 0;
  for (const BodySize& b : a.bodies) {
    if (b.aggregate == 3) {
      EXPECT_NEAR(b.a, std::sqrt(6.0), 1e-9);
      EXPECT_NEAR(b.b, 1.0, 1e-9);
      EXPECT_NEAR(b.c, 1.0, 1e-9);
      ++found;
    } else if (b.aggregate < 0) {
      EXPECT_DOUBLE_EQ(b.radius, 1.0);  // a lone sphere is its own radius
      EXPECT_NEAR(b.density(), 500, 1e-9);
    }
  }
  EXPECT_EQ(found, 1);
}

TEST(Analysis, PowerLawPopulationGivesItsSlope) {
  // 10^6 radii drawn from n(R) ~ R^-3 on [1.2, 3] m plus 10^5 free 1 m particles (left out with
  // every bin below 1.2 m): the 0.1 m log-log fit returns -3 within 3 sigma of its own error and
  // the bias of the bins' curvature (< 0.01).
  Random random(3);
  std::vector<double> radii(100000, 1.0);
  const double lo = 1.2, hi = 3.0, alpha = -3;
  for (int k = 0; k < 1000000; ++k) {
    const double u = random.uniform();
    const double a1 = alpha + 1;
    radii.push_back(std::pow(std::pow(lo, a1) + u * (std::pow(hi, a1) - std::pow(lo, a1)), 1 / a1));
  }
  const SlopeFit fit = fit_binned_power_law(self, radii, 0.1, 1.2);
  std::printf("power law -3: alpha = %.4f +- %.4f over %d bins\n", fit.slope, fit.error, fit.bins);
  EXPECT_EQ(fit.bins, 18);
  EXPECT_NEAR(fit.slope, alpha, 3 * fit.error + 0.01);
  // A perfect line: exact slope, no error.
  const SlopeFit line = fit_line({0, 1, 2, 3}, {1, -1, -3, -5});
  EXPECT_NEAR(line.slope, -2, 1e-14);
  EXPECT_NEAR(line.error, 0, 1e-14);
  EXPECT_TRUE(std::isnan(fit_line({0, 1}, {0, 1}).slope));
}

TEST(Analysis, LatticeAcrossTheShearedBoundaryHasItsOpticalDepth) {
  // Discs of 1 m on a 4 m square lattice in a 40 m patch, centred on the edges x = -20 and
  // y = -20 so that half of them stick out; with the shear offset s = 8 m (two lattice cells) the
  // images continue the lattice: coverage pi/16 exactly, tau = -ln(1 - pi/16) = 0.2183.
  ParticleStore p;
  std::uint64_t id = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) p.append(ball(id++, -1, {-20.0 + 4 * i, -20.0 + 4 * j, 0}));
  const PatchGeometry g{40, 40, 1.2e-4, 8.0};
  const std::uint64_t rays = 1000000;
  const double tau = physical_optical_depth(self, p, g, rays, 11);
  const double expected = -std::log(1 - pi / 16);
  const double pass = std::exp(-expected);
  const double sigma = std::sqrt((1 - pass) / (pass * static_cast<double>(rays)));
  std::printf("lattice: tau_phys %.5f (expected %.5f +- %.5f)\n", tau, expected, sigma);
  EXPECT_NEAR(tau, expected, 4 * sigma);
  EXPECT_NEAR(dynamical_optical_depth(self, p, g), 100 * pi / 1600, 1e-12);
  // The images follow ShearedBoundary: box (1, 0) is offset by (lx, -s). A disc half out of the
  // left edge at (-19.5, 0) has its image at (20.5, -s); a disc at (19.5, -s) overlaps it by the
  // lens of two unit circles 1 m apart, 2 acos(1/2) - (1/2) sqrt(3) = 1.2284 m^2, which only the
  // right offset sees.
  ParticleStore pair;
  pair.append(ball(0, -1, {-19.5, 0, 0}));
  pair.append(ball(1, -1, {19.5, -8, 0}));
  const double lens = 2 * std::acos(0.5) - 0.5 * std::sqrt(3.0);
  const double with_lens = -std::log(1 - (2 * pi - lens) / 1600);
  const double pass2 = std::exp(-with_lens);
  const double sigma2 = std::sqrt((1 - pass2) / (pass2 * static_cast<double>(rays)));
  const double seen = physical_optical_depth(self, pair, g, rays, 5);
  const PatchGeometry mirrored{40, 40, 1.2e-4, -8.0};
  const double unseen = physical_optical_depth(self, pair, mirrored, rays, 5);
  std::printf("edge pair: tau_phys %.6f (expected %.6f +- %.6f); offset of the wrong sign %.6f\n",
              seen, with_lens, sigma2, unseen);
  EXPECT_NEAR(seen, with_lens, 4 * sigma2);
  EXPECT_NEAR(unseen, -std::log(1 - 2 * pi / 1600), 4 * sigma2);
}

TEST(Analysis, SlabHeightDispersionAndFillingFactor) {
  // z evenly spread over [-H, H]: <z^2> = (H^2 / 3)(1 - 1/N^2). Velocities: the shear flow plus
  // +-a in x alternately and b z / H in z, so sigma_x = a, sigma_y = 0, sigma_z^2 = b^2 <z^2>/H^2.
  const int n = 1000;
  const double h = 5, a = 2e-4, b = 1e-4, omega = 1.2e-4;
  ParticleStore p;
  for (int k = 0; k < n; ++k) {
    const double z = -h + (k + 0.5) * 2 * h / n, x = 0.01 * k - 5;
    ParticleRecord r = ball(static_cast<std::uint64_t>(k), -1, {x, 0, z});
    r.velocity[0] = k % 2 ? a : -a;
    r.velocity[1] = -1.5 * omega * x;
    r.velocity[2] = b * z / h;
    p.append(r);
  }
  const double mean_z2 = h * h / 3 * (1 - 1.0 / (n * n));
  EXPECT_NEAR(scale_height(self, p), std::sqrt(mean_z2), 1e-12);
  const PatchGeometry g{100, 100, omega, 0};
  const Dispersion d = velocity_dispersion(self, p, g);
  EXPECT_NEAR(d.sigma_x(), a, 1e-15);
  EXPECT_NEAR(d.sigma_y(), 0, 1e-15);
  EXPECT_NEAR(d.sigma_z(), b * std::sqrt(mean_z2) / h, 1e-15);
  // One sphere at the midplane in a slab of half-thickness R/2: (11/12) pi R^3 inside.
  ParticleStore one;
  one.append(ball(0, -1, {0, 0, 0}));
  EXPECT_NEAR(filling_factor(self, one, g, 0.5), 11.0 / 12.0 * pi / (100 * 100 * 1.0), 1e-15);
  // Toomre: Sigma = m / (lx ly).
  EXPECT_NEAR(toomre_q(self, one, g, d), a * omega / (3.36 * 6.67430e-11 * one.mass[0] / 1e4),
              1e-9);
}

TEST(Analysis, TouchingGroupsAcrossTheShearedBoundary) {
  // A rod of three touching spheres cut by the radial boundary x = +-20 of a 40 x 40 patch with
  // shear offset s = 7 m: its third sphere is at x = 21 - 40, y = 3 + 7 (where the wrap puts it,
  // box (1, 0) being offset by (lx, -s)). One group, sized as the rod of three:
  // a = sqrt(1 + 5 <x^2>) = sqrt(43/3), b = c = 1. A pair 1.5% apart is no group at 1%; a column
  // of touching spheres along y closes on itself through the azimuthal boundary: percolating.
  ParticleStore p;
  std::uint64_t id = 0;
  p.append(ball(id++, -1, {17, 3, 0}));
  p.append(ball(id++, -1, {19, 3, 0}));
  p.append(ball(id++, -1, {21 - 40, 3 + 7, 0}));
  p.append(ball(id++, -1, {0, 10, 5}));
  p.append(ball(id++, -1, {2.03, 10, 5}));
  for (int k = 0; k < 20; ++k) p.append(ball(id++, 7, {-10, -20 + 2.0 * k, -6}));
  const Scene scene = patch_scene(40, 40, 1.2e-4);
  const TouchingGroups t = touching_groups(self, p, scene, time_of_offset(scene, 7.0), 0.01);
  ASSERT_EQ(t.groups.size(), 1u);
  EXPECT_EQ(t.groups[0].members, 3u);
  EXPECT_NEAR(t.groups[0].a, std::sqrt(43.0 / 3.0), 1e-9);
  EXPECT_NEAR(t.groups[0].b, 1.0, 1e-9);
  EXPECT_EQ(t.singles.size(), 2u);
  EXPECT_EQ(t.percolating, 1u);
  // With the wrong shear offset the third sphere is not at the rod's end: no group of three.
  const TouchingGroups wrong = touching_groups(self, p, scene, 0.0, 0.01);
  ASSERT_EQ(wrong.groups.size(), 1u);
  EXPECT_EQ(wrong.groups[0].members, 2u);
}

// Particles drawn from Sigma ~ 1 + A cos(kx x + ky y) by rejection, on the A-ring patch at a time
// whose shear offset is s: the wave is a mode of the sheared patch, kx = (2 pi / lx)(n + m s/ly).
ParticleStore sinusoidal_patch(const PatchGeometry& g, double kx, double ky, double amplitude,
                               std::size_t count, std::uint64_t seed) {
  ParticleStore p;
  Random random(seed);
  while (p.size() < count) {
    const double x = g.lx * (random.uniform() - 0.5), y = g.ly * (random.uniform() - 0.5);
    if (random.uniform() * (1 + amplitude) < 1 + amplitude * std::cos(kx * x + ky * y))
      p.append(ball(p.size(), -1, {x, y, 0}));
  }
  return p;
}

TEST(Analysis, WakeSpectrumRecoversTheWavelengthAndPitchOfAShearedSinusoid) {
  const PatchGeometry g{353.6, 883.9, 1.2e-4, 0.37 * 883.9};
  const double n = 2, m = 3;  // lambda 106.0 m, pitch 21.1 deg (trailing)
  const double kx = 2 * pi / g.lx * (n + m * g.shear_offset / g.ly), ky = 2 * pi / g.ly * m;
  const double wavelength = 2 * pi / std::hypot(kx, ky);
  const double pitch = std::atan2(ky, kx) * 180 / pi;
  const ParticleStore p = sinusoidal_patch(g, kx, ky, 0.5, 40000, 17);
  const PatchGrid grid = grid_of_patch(self, p, g, 2.0, GridWeight::mass);
  const WakeSpectrum spectrum = sheared_power_spectrum(grid, g.lx, g.ly, g.shear_offset);
  const std::vector<double> acf = autocorrelation(spectrum);
  const WakeMeasure w = dominant_wake(spectrum, acf);
  std::printf(
      "sinusoid: lambda %.3f m (true %.3f, cell %.3f m), pitch %.3f deg (true %.3f), from the "
      "ACF %.3f deg; peak share %.3f, contrast rms %.4f\n",
      w.wavelength, wavelength, grid.cell_x, w.pitch_angle, pitch, w.pitch_angle_acf, w.peak_power,
      w.contrast_rms);
  EXPECT_NEAR(w.wavelength, wavelength, grid.cell_x);
  EXPECT_NEAR(w.pitch_angle, pitch, 1.0);
  EXPECT_NEAR(w.pitch_angle_acf, pitch, 1.0);
  // Parseval: both half-planes of the power sum to the variance of the contrast.
  const double mean = grid.mean();
  double variance = 0;
  for (double v : grid.values)
    variance += (v / mean - 1) * (v / mean - 1) / static_cast<double>(grid.values.size());
  double power = 0;
  for (std::size_t k = 0; k < spectrum.power.size(); ++k) {
    const std::size_t row = k / spectrum.nx;
    const bool nyquist = spectrum.ny % 2 == 0 && row == spectrum.rows() - 1;
    power += (row == 0 || nyquist ? 1.0 : 2.0) * spectrum.power[k];
  }
  EXPECT_NEAR(power, variance, 1e-12 * variance);
  // A cos of amplitude A has contrast variance A^2 / 2, plus the shot noise of cells holding mu
  // particles on average, 1 / mu (its sampling scatter is ~ sqrt(2 / cells) / mu).
  const double mu = 40000.0 / static_cast<double>(grid.values.size());
  EXPECT_NEAR(w.contrast_rms * w.contrast_rms, 0.125 + 1.0 / mu,
              5 * std::sqrt(2.0 / static_cast<double>(grid.values.size())) / mu);
  // Without the sheared basis (s taken as 0) the same field is seen through a seam: the wave lies
  // between the modes and the measure misses the tolerance.
  const WakeSpectrum naive = sheared_power_spectrum(grid, g.lx, g.ly, 0.0);
  const WakeMeasure wrong = dominant_wake(naive, autocorrelation(naive));
  std::printf("the same without the shear: lambda %.3f m, pitch %.3f deg\n", wrong.wavelength,
              wrong.pitch_angle);
  EXPECT_TRUE(std::abs(wrong.wavelength - wavelength) > grid.cell_x ||
              std::abs(wrong.pitch_angle - pitch) > 1.0);
}

TEST(Analysis, WakeOfAnAxisymmetricWaveHasNoPitch) {
  // Radial rings (ky = 0) at t = 0: the wavevector is radial, the crests azimuthal.
  const PatchGeometry g{200, 400, 1.2e-4, 0.0};
  const double kx = 2 * pi / g.lx * 4;
  const ParticleStore p = sinusoidal_patch(g, kx, 0, 0.8, 20000, 5);
  const PatchGrid grid = grid_of_patch(self, p, g, 2.0, GridWeight::mass);
  const WakeSpectrum spectrum = sheared_power_spectrum(grid, g.lx, g.ly, g.shear_offset);
  const WakeMeasure w = dominant_wake(spectrum, autocorrelation(spectrum));
  std::printf("rings: lambda %.3f m (true 50), pitch %.3f deg, from the ACF %.3f deg\n",
              w.wavelength, w.pitch_angle, w.pitch_angle_acf);
  EXPECT_NEAR(w.wavelength, 50.0, grid.cell_x);
  EXPECT_NEAR(w.pitch_angle, 0.0, 1.0);
  EXPECT_NEAR(w.pitch_angle_acf, 0.0, 1.0);
}

TEST(Analysis, LocalOpticalDepthHistogramOfAHalfFilledLattice) {
  // One unit disc per 5 m cell on the left half of a 100 x 100 m patch, none on the right:
  // half the cells have tau = pi / 25 = 0.1257 (bin 2 of 0.05), half 0; mean = tau_dyn.
  ParticleStore p;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 20; ++j)
      p.append(ball(p.size(), -1, {-50 + 5 * i + 2.5, -50 + 5 * j + 2.5, 0}));
  const PatchGeometry g{100, 100, 1.2e-4, 0.0};
  const TauHistogram h = local_optical_depth(self, p, g, 5.0, 0.05, 10);
  EXPECT_NEAR(h.share[0], 0.5, 1e-12);
  EXPECT_NEAR(h.share[2], 0.5, 1e-12);
  EXPECT_NEAR(h.mean, dynamical_optical_depth(self, p, g), 1e-12);
  EXPECT_NEAR(h.sigma, 0.5 * pi / 25, 1e-12);
  // Denser cells than the last bin land in it.
  const TauHistogram clipped = local_optical_depth(self, p, g, 5.0, 0.01, 5);
  EXPECT_NEAR(clipped.share[4], 0.5, 1e-12);
}

TEST(Analysis, GapEdgesHalfWidthAndEdgeWavesOfASyntheticGap) {
  // Ring material at |x| > W with its streamlines displaced by A sin(2 pi y / lambda) (an edge wave
  // of 6 wavelengths along the patch), on a 120 km x 1200 km patch: edges at -W and +W, half-width
  // W, the waves' wavelength lambda on both sides.
  const double lx = 120e3, ly = 1200e3, W = 20e3, A = 1.5e3, lambda = ly / 6;
  const PatchGeometry g{lx, ly, 1.2e-4, 0.0};
  ParticleStore p;
  Random random(9);
  while (p.size() < 200000) {
    const double u = random.uniform(), y = ly * (random.uniform() - 0.5);
    const double side = random.uniform() < 0.5 ? -1.0 : 1.0;
    const double x0 = W + (0.5 * lx - W - 2 * A) * u;      // the unperturbed streamline
    const double decay = std::exp(-(x0 - W) / (0.2 * W));  // waves strongest at the edge
    p.append(ball(p.size(), -1, {side * (x0 + A * decay * std::sin(2 * pi * y / lambda)), y, 0}));
  }
  const GapProfile gap = gap_profile(self, p, g, GapOptions{});
  const double bin = lx / 240;
  std::printf(
      "gap: edges %.0f m and %.0f m (true -+%.0f; the wave moves them by up to %.0f m), half-width "
      "%.0f m; edge waves %.0f m and %.0f m (true %.0f m, bins %.0f m), 3 pi Delta a = %.0f m\n",
      gap.inner_edge, gap.outer_edge, W, A, gap.half_width, gap.inner_wavelength,
      gap.outer_wavelength, lambda, ly / 240, gap.predicted_wavelength);
  // The azimuthal mean of a displaced edge still falls to half at W (the displacement is
  // symmetric); one radial bin of tolerance.
  EXPECT_NEAR(gap.inner_edge, -W, bin);
  EXPECT_NEAR(gap.outer_edge, W, bin);
  EXPECT_NEAR(gap.half_width, W, bin);
  EXPECT_NEAR(gap.predicted_wavelength, 3 * pi * gap.half_width, 1e-9);
  EXPECT_NEAR(gap.inner_wavelength, lambda, ly / 240);
  EXPECT_NEAR(gap.outer_wavelength, lambda, ly / 240);
  // A ring without a gap has none.
  ParticleStore full;
  for (int k = 0; k < 20000; ++k)
    full.append(ball(k, -1, {lx * (random.uniform() - 0.5), ly * (random.uniform() - 0.5), 0}));
  EXPECT_TRUE(std::isnan(gap_profile(self, full, g, GapOptions{}).outer_edge));
}

TEST(Analysis, OneSnapshotSharedByTheRanksGivesTheRowAndBodiesOfTheWholeSnapshot) {
  // A 60 x 60 m patch at shear offset 13 m: 500 spheres of 0.8-1.2 m outside a gap |x| < 8 m
  // (many touching groups, some across the boundaries and the ranks' domains), a rod of four
  // bonded spheres across the radial boundary and a bonded pair across the azimuthal one. Each
  // rank holds every size-th particle (no spatial order); the shared analysis must give what one
  // rank gives for the whole snapshot: sums to rounding, the same rays, groups and fits.
  const parallel::Communicator world = parallel::Communicator::world();
  const Scene scene = patch_scene(60, 60, 1.2e-4);
  const double s = 13;
  io::StateFile whole;
  whole.header.time = time_of_offset(scene, s);
  whole.header.omega = scene.omega;
  whole.header.lx = scene.lx;
  whole.header.ly = scene.ly;
  ParticleStore& p = whole.particles;
  Random random(29);
  std::uint64_t id = 0;
  for (int k = 0; k < 4; ++k) {  // x = 25.1 ... 31.1, the last two wrapped into box 0
    const double x = 25.1 + 2.0 * k;
    p.append(ball(id++, 2, x < 30 ? Vec3(x, 5, 0) : Vec3(x - 60, 5 + s, 0)));
  }
  p.append(ball(id++, 5, {-14, 29.2, 0.3}));
  p.append(ball(id++, 5, {-14, 31.2 - 60, 0.3}));
  for (int k = 0; k < 30; ++k) p.append(ball(id++, -1, {-20, -29 + 2.0 * k, -1.5}));  // percolates
  while (p.size() < 536) {
    const double x = 60 * (random.uniform() - 0.5), y = 60 * (random.uniform() - 0.5);
    if (std::abs(x) < 8) continue;
    ParticleRecord r =
        ball(id++, -1, {x, y, 3 * (random.uniform() - 0.5)}, 0.8 + 0.4 * random.uniform());
    for (int k = 0; k < 3; ++k) r.velocity[k] = 1e-3 * (random.uniform() - 0.5);
    r.velocity[1] -= 1.5 * scene.omega * x;
    p.append(r);
  }
  AnalysisOptions options;
  options.rays = 20000;
  options.gap = true;
  const SnapshotAnalysis alone = analyze_snapshot(self, whole, options);
  io::StateFile share = whole;
  share.particles = ParticleStore{};
  for (std::size_t i = 0; i < p.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(world.size())) == world.rank())
      share.particles.append(p.record(i));
  const SnapshotAnalysis shared = analyze_snapshot(world, share, options);
  int compared = 0;
  for (std::size_t k = 0; k < column_names.size(); ++k) {
    const double a = alone.row[k], b = shared.row[k];
    if (std::isnan(a)) {
      EXPECT_TRUE(std::isnan(b)) << column_names[k];
      continue;
    }
    EXPECT_NEAR(b, a, 1e-9 * std::max(1.0, std::abs(a))) << column_names[k];
    ++compared;
  }
  EXPECT_EQ(shared.row[8], alone.row[8]);  // tau_phys: the same rays, bit for bit
  EXPECT_EQ(shared.tau_histogram, alone.tau_histogram);
  ASSERT_EQ(shared.gap_profile.size(), alone.gap_profile.size());
  for (std::size_t k = 0; k < alone.gap_profile.size(); ++k)
    EXPECT_NEAR(shared.gap_profile[k], alone.gap_profile[k], 1e-12 * alone.gap_profile[k] + 1e-15);
  // The bodies and groups of all ranks together are those of the whole snapshot.
  auto sorted = [](std::vector<BodySize> v) {
    std::sort(v.begin(), v.end(), [](const BodySize& a, const BodySize& b) {
      return std::tie(a.aggregate, a.members, a.radius) <
             std::tie(b.aggregate, b.members, b.radius);
    });
    return v;
  };
  for (auto [mine, all] : {std::pair{&shared.bodies, &alone.bodies},
                           std::pair{&shared.gravitational, &alone.gravitational}}) {
    const std::vector<BodySize> a = sorted(*all), b = sorted(world.all_gather(*mine));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(b[k].aggregate, a[k].aggregate);
      EXPECT_EQ(b[k].members, a[k].members);
      EXPECT_NEAR(b[k].radius, a[k].radius, 1e-9);
    }
  }
  auto value = [&](const char* name) {
    for (std::size_t k = 0; k < column_names.size(); ++k)
      if (std::string(column_names[k]) == name) return alone.row[k];
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_EQ(value("n_aggregates"), 2);
  EXPECT_NEAR(value("r_max"), std::cbrt(std::sqrt(1 + 5 * 5.0)), 1e-9);  // the rod of four
  EXPECT_GT(value("n_gravitational"), 20);
  EXPECT_GE(value("percolating_groups"), 1);
  // Several ranks: groups did span the domains (the join across ranks was exercised).
  const TouchingGroups spread =
      touching_groups(world, share.particles, scene, whole.header.time, 0.01);
  if (world.size() > 1) {
    EXPECT_GT(spread.spanning, 0u);
  }
  if (world.is_root())
    std::printf(
        "%d ranks: %d columns equal; %g touching groups (largest %.2f m, %g percolating), "
        "gap half-width %.2f m, tau_phys %.4f; %zu groups spanning ranks (particles dealt "
        "round-robin)\n",
        world.size(), compared, value("n_gravitational"), value("r_max_gravitational"),
        value("percolating_groups"), value("gap_half_width"), value("tau_phys"), spread.spanning);
}

TEST(Analysis, TimeAveragesCombineScatterAndFitErrors) {
  // Fig. 3.3: mean and 1 sigma over the equilibrated rows; alpha's sigma = sqrt(var + <err^2>).
  std::vector<Row> rows(4);
  const double alphas[4] = {-9, -3, -2, -4}, errors[4] = {0, 0.3, 0.4, 0.0};
  for (int k = 0; k < 4; ++k) {
    rows[k].fill(0);
    rows[k][1] = k;  // orbits
    rows[k][6] = alphas[k];
    rows[k][7] = errors[k];
  }
  const auto av = time_averages(rows, 1.0);  // the first row is before equilibrium
  EXPECT_EQ(av[6].samples, 3u);
  EXPECT_NEAR(av[6].mean, -3, 1e-14);
  const double var = (0 + 1 + 1) / 2.0, fit = (0.09 + 0.16 + 0) / 3;
  EXPECT_NEAR(av[6].sigma, std::sqrt(var + fit), 1e-14);
  EXPECT_NEAR(av[1].mean, 2, 1e-14);
}

}  // namespace
}  // namespace ringpatch::analysis
