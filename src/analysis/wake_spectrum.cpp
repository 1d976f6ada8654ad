// src/analysis/wake_spectrum.cpp — the shearing-box power spectrum and autocorrelation of the
// surface density (FFTW), and the wavelength and pitch angle of the dominant wake.
#include "ringpatch/analysis/wake_spectrum.hpp"

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <stdexcept>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double degrees = 180.0 / constants::pi;

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
using ComplexBuffer = std::unique_ptr<fftw_complex[], FftwFree>;
using RealBuffer = std::unique_ptr<double[], FftwFree>;

ComplexBuffer complex_buffer(std::size_t n) {
  auto* p = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * n));
  if (!p) throw std::bad_alloc();
  return ComplexBuffer(p);
}
RealBuffer real_buffer(std::size_t n) {
  auto* p = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  if (!p) throw std::bad_alloc();
  return RealBuffer(p);
}

// Runs and destroys a plan (FFTW_ESTIMATE leaves the arrays untouched while planning).
void execute(fftw_plan plan) {
  if (!plan) throw std::runtime_error("FFTW could not plan the wake transform");
  fftw_execute(plan);
  fftw_destroy_plan(plan);
}

std::complex<double>& as_complex(fftw_complex& c) {
  return *reinterpret_cast<std::complex<double>*>(&c);  // layout-compatible (FFTW manual §4.1.1)
}

std::ptrdiff_t centred(std::size_t k, std::size_t n) {  // 0 .. n-1 -> -n/2 .. (n-1)/2
  const auto s = static_cast<std::ptrdiff_t>(k), m = static_cast<std::ptrdiff_t>(n);
  return s >= m - m / 2 ? s - m : s;
}

}  // namespace

double WakeSpectrum::kx(std::ptrdiff_t n, std::ptrdiff_t m) const {
  return constants::two_pi / lx *
         (static_cast<double>(n) + static_cast<double>(m) * shear_offset / ly);
}
double WakeSpectrum::ky(std::ptrdiff_t m) const {
  return constants::two_pi / ly * static_cast<double>(m);
}

WakeSpectrum sheared_power_spectrum(const PatchGrid& density, double lx, double ly,
                                    double shear_offset) {
  WakeSpectrum out;
  out.nx = density.nx;
  out.ny = density.ny;
  out.lx = lx;
  out.ly = ly;
  out.shear_offset = shear_offset;
  const std::size_t nx = density.nx, ny = density.ny, rows = out.rows();
  const double mean = density.mean();
  out.power.assign(rows * nx, 0.0);
  if (!(mean > 0)) return out;
  RealBuffer contrast = real_buffer(nx * ny);
  for (std::size_t k = 0; k < nx * ny; ++k) contrast[k] = density.values[k] / mean - 1.0;
  ComplexBuffer modes = complex_buffer(rows * nx);
  const int n_x = static_cast<int>(nx), n_y = static_cast<int>(ny), n_rows = static_cast<int>(rows);
  // Along y for every column ix: element iy at ix + iy nx, mode m to m nx + ix.
  execute(fftw_plan_many_dft_r2c(1, &n_y, n_x, contrast.get(), nullptr, n_x, 1, modes.get(),
                                 nullptr, n_x, 1, FFTW_ESTIMATE));
  // The sheared phase makes each ky row periodic in x.
  for (std::size_t m = 0; m < rows; ++m)
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const double x = (static_cast<double>(ix) + 0.5) * lx / static_cast<double>(nx) - 0.5 * lx;
      as_complex(modes[m * nx + ix]) *=
          std::polar(1.0, -out.ky(static_cast<std::ptrdiff_t>(m)) * shear_offset * x / lx);
    }
  execute(fftw_plan_many_dft(1, &n_x, n_rows, modes.get(), nullptr, 1, n_x, modes.get(), nullptr, 1,
                             n_x, FFTW_FORWARD, FFTW_ESTIMATE));
  const double norm = 1.0 / (static_cast<double>(nx) * static_cast<double>(ny));
  for (std::size_t k = 0; k < rows * nx; ++k) out.power[k] = std::norm(as_complex(modes[k]) * norm);
  return out;
}

std::vector<double> autocorrelation(const WakeSpectrum& s) {
  const std::size_t nx = s.nx, ny = s.ny, rows = s.rows();
  std::vector<double> acf(nx * ny, 0.0);
  if (nx * ny == 0) return acf;
  ComplexBuffer lags = complex_buffer(rows * nx);
  for (std::size_t k = 0; k < rows * nx; ++k) {
    lags[k][0] = s.power[k];
    lags[k][1] = 0.0;
  }
  // The Nyquist row of an even ny is the same row seen from both half-planes with different
  // sheared kx: ambiguous, left out.
  if (ny % 2 == 0)
    for (std::size_t n = 0; n < nx; ++n) lags[(rows - 1) * nx + n][0] = 0.0;
  const int n_x = static_cast<int>(nx), n_y = static_cast<int>(ny), n_rows = static_cast<int>(rows);
  execute(fftw_plan_many_dft(1, &n_x, n_rows, lags.get(), nullptr, 1, n_x, lags.get(), nullptr, 1,
                             n_x, FFTW_BACKWARD, FFTW_ESTIMATE));
  // exp(i kx dx_i) = exp(2 pi i n i / nx) exp(i ky s dx_i / lx) with the lag dx_i signed.
  for (std::size_t m = 0; m < rows; ++m)
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const double dx = static_cast<double>(centred(ix, nx)) * s.lx / static_cast<double>(nx);
      as_complex(lags[m * nx + ix]) *=
          std::polar(1.0, s.ky(static_cast<std::ptrdiff_t>(m)) * s.shear_offset * dx / s.lx);
    }
  RealBuffer field = real_buffer(nx * ny);
  execute(fftw_plan_many_dft_c2r(1, &n_y, n_x, lags.get(), nullptr, n_x, 1, field.get(), nullptr,
                                 n_x, 1, FFTW_ESTIMATE));
  // Shot noise of the particles is white: it adds to the zero lag only. The zero lag is taken as
  // the mean of its four neighbours, so that 1 is the correlation of the structure itself.
  // A field without structure (the nearest lags uncorrelated) keeps its own zero lag.
  auto lag = [&](std::size_t ix, std::size_t iy) { return field[(iy % ny) * nx + ix % nx]; };
  if (nx > 2 && ny > 2) {
    const double nearest = 0.25 * (lag(1, 0) + lag(nx - 1, 0) + lag(0, 1) + lag(0, ny - 1));
    if (nearest > 0) field[0] = nearest;
  }
  const double zero = field[0];
  for (std::size_t iy = 0; iy < ny; ++iy)
    for (std::size_t ix = 0; ix < nx; ++ix)
      acf[((iy + ny / 2) % ny) * nx + (ix + nx / 2) % nx] =
          zero > 0 ? field[iy * nx + ix] / zero : 0.0;
  return acf;
}

WakeMeasure dominant_wake(const WakeSpectrum& s, const std::vector<double>& acf) {
  WakeMeasure w{nan, nan, nan, nan, nan};
  const std::size_t nx = s.nx, ny = s.ny, rows = s.rows();
  if (nx * ny < 4) return w;
  const std::size_t usable_rows = ny % 2 == 0 ? rows - 1 : rows;  // no Nyquist row
  // Each row m > 0 stands for itself and its mirror -m.
  auto weight = [](std::size_t m) { return m == 0 ? 1.0 : 2.0; };
  const auto nxs = static_cast<std::ptrdiff_t>(nx);
  // Power of any mode (n, m), m of either sign: a mode below the stored half-plane is the mirror
  // of (-n, -m). Nyquist-row modes count as absent.
  auto power_of = [&](std::ptrdiff_t n, std::ptrdiff_t m) {
    if (m < 0) {
      n = -n;
      m = -m;
    }
    if (m >= static_cast<std::ptrdiff_t>(usable_rows)) return 0.0;
    return s.power[static_cast<std::size_t>(m) * nx +
                   static_cast<std::size_t>(((n % nxs) + nxs) % nxs)];
  };
  // One mode's power scatters like chi^2 with two degrees of freedom: the peak is the strongest
  // 3x3 block (the mean mode left out), not the strongest single mode.
  double variance = 0, best = -1;
  std::size_t best_n = 0, best_m = 0;
  for (std::size_t m = 0; m < usable_rows; ++m)
    for (std::size_t n = 0; n < nx; ++n) {
      variance += weight(m) * s.power[m * nx + n];
      if (!m && !n) continue;
      double block = 0;
      for (std::ptrdiff_t dm = -1; dm <= 1; ++dm)
        for (std::ptrdiff_t dn = -1; dn <= 1; ++dn) {
          const std::ptrdiff_t bn = static_cast<std::ptrdiff_t>(n) + dn,
                               bm = static_cast<std::ptrdiff_t>(m) + dm;
          if (bm != 0 || bn % nxs != 0) block += power_of(bn, bm);
        }
      if (block > best) {
        best = block;
        best_n = n;
        best_m = m;
      }
    }
  w.contrast_rms = std::sqrt(variance);
  if (!(best > 0)) return w;
  // The peak's radial index continued across the wrap so that its kx is the smallest one.
  const auto m0 = static_cast<std::ptrdiff_t>(best_m);
  std::ptrdiff_t n0 = static_cast<std::ptrdiff_t>(best_n);
  n0 -= nxs * static_cast<std::ptrdiff_t>(std::round(
                  (static_cast<double>(n0) + static_cast<double>(m0) * s.shear_offset / s.ly) /
                  static_cast<double>(nx)));
  const double peak_x = s.kx(n0, m0), peak_y = s.ky(m0);
  double sum = 0, kx = 0, ky = 0;
  for (std::ptrdiff_t dm = -1; dm <= 1; ++dm)
    for (std::ptrdiff_t dn = -1; dn <= 1; ++dn) {
      const std::ptrdiff_t n = n0 + dn, m = m0 + dm;
      if (m == 0 && n % nxs == 0) continue;  // the mean
      const double p = power_of(n, m);
      double qx = s.kx(n, m), qy = s.ky(m);
      if (qx * peak_x + qy * peak_y < 0) {  // the same wave, seen from the peak's side
        qx = -qx;
        qy = -qy;
      }
      sum += p;
      kx += p * qx;
      ky += p * qy;
    }
  kx /= sum;
  ky /= sum;
  w.peak_power = 2.0 * sum / variance;  // both half-planes
  if (kx < 0) {
    kx = -kx;
    ky = -ky;
  }
  w.wavelength = constants::two_pi / std::hypot(kx, ky);
  // Crests along (-sin phi, cos phi) have the wavevector (cos phi, sin phi): phi = atan2(ky, kx).
  w.pitch_angle = std::atan2(ky, kx) * degrees;

  if (acf.size() != nx * ny) return w;
  const double dx = s.lx / static_cast<double>(nx), dy = s.ly / static_cast<double>(ny);
  const double reach = 0.5 * w.wavelength;
  double mxx = 0, myy = 0, mxy = 0;
  std::size_t cells = 0;
  for (std::size_t iy = 0; iy < ny; ++iy)
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const double x = (static_cast<double>(ix) - static_cast<double>(nx / 2)) * dx;
      const double y = (static_cast<double>(iy) - static_cast<double>(ny / 2)) * dy;
      if (x * x + y * y > reach * reach || acf[iy * nx + ix] <= 0.5) continue;
      mxx += x * x;
      myy += y * y;
      mxy += x * y;
      ++cells;
    }
  if (cells >= 3) {
    // Long axis at theta from x; the crest direction (-sin phi, cos phi) is at 90 deg + phi.
    double phi = 0.5 * std::atan2(2 * mxy, mxx - myy) * degrees - 90.0;
    while (phi <= -90.0) phi += 180.0;
    while (phi > 90.0) phi -= 180.0;
    w.pitch_angle_acf = phi;
  }
  return w;
}

}  // namespace ringpatch::analysis
