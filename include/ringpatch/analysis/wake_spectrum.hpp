// ringpatch/analysis/wake_spectrum.hpp — self-gravity wakes from a snapshot's surface density
// (Perrine (2011) §1.4; Salo et al. 2004): the shearing-box power spectrum and autocorrelation.
#pragma once

#include <cstddef>
#include <vector>

#include "ringpatch/analysis/patch_grid.hpp"

// The patch is periodic in y and sheared-periodic in x: Sigma(x + lx, y) = Sigma(x, y + s(t)),
// s(t) = (3/2) Omega lx t mod ly (ShearedBoundary). A plain 2-D FFT of such a field sees a seam;
// the transform here is the shearing-box one: FFT along y, then for each ky the column phase
// exp(-i ky s x / lx) makes the field periodic in x, and the FFT along x gives the modes
// exp(i (kx x + ky y)) with kx = (2 pi / lx) (n + m s / ly), ky = 2 pi m / ly — the patch's own
// Fourier basis, exact for any s.
namespace ringpatch::analysis {

struct WakeSpectrum {
  std::size_t nx = 0, ny = 0;
  double lx = 0, ly = 0, shear_offset = 0;
  // Power of the density contrast Sigma / <Sigma> - 1, |G|^2 / (nx ny)^2, for ky >= 0:
  // power[m * nx + n], m = 0 .. ny / 2, n = 0 .. nx - 1. Summed over both half-planes it is the
  // variance of the contrast (Parseval).
  std::vector<double> power;
  std::size_t rows() const { return ny / 2 + 1; }
  double kx(std::ptrdiff_t n, std::ptrdiff_t m) const;  // the sheared mode's radial wavenumber
  double ky(std::ptrdiff_t m) const;
};

WakeSpectrum sheared_power_spectrum(const PatchGrid& surface_density, double lx, double ly,
                                    double shear_offset);

// The autocorrelation of the contrast on the grid's lags, centred: acf[(j + ny/2) % ny * nx +
// (i + nx/2) % nx] is the lag (i dx, j dy), |i| <= nx/2. The particles' shot noise only adds to
// the zero lag; it is replaced by the mean of its four neighbours (when that is positive) and the
// whole normalised to it.
std::vector<double> autocorrelation(const WakeSpectrum& spectrum);

struct WakeMeasure {
  double wavelength;       // m: 2 pi / |k| of the spectral peak
  double pitch_angle;      // deg from the azimuthal (y) direction, positive for trailing crests
  double pitch_angle_acf;  // deg: the long axis of the autocorrelation's central lobe
  double peak_power;       // share of the contrast variance in the peak's block (both halves)
  double contrast_rms;     // sqrt(variance of Sigma / <Sigma> - 1)
};

// The dominant wake: the strongest 3x3 block of modes (a single mode's power is too noisy; the
// mean and the Nyquist row left out), its wavevector the power-weighted mean over the block; the
// crests are perpendicular to it. The ACF
// lobe is the region with acf > 1/2 within half a wavelength of zero lag (clear of the next
// crests), its long axis from its second moments.
WakeMeasure dominant_wake(const WakeSpectrum& spectrum, const std::vector<double>& acf);

}  // namespace ringpatch::analysis
