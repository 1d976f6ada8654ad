// src/analysis/gap_profile.cpp — gap edges, half-width and edge-wave wavelengths (Perrine (2011)
// §5.1.2, eq. (5.1)).
#include "ringpatch/analysis/gap_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::size_t bin_of(double v, double low, double width, std::size_t n) {
  const double k = std::floor((v - low) / width);
  return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(n - 1)));
}

// Scanning from the moonlet outwards (step -1 or +1), the first point where the profile reaches
// half the unperturbed value, interpolated linearly between bin centres.
double half_point(const std::vector<double>& sigma, double low, double width, double centre,
                  double level, int direction) {
  const auto n = static_cast<std::ptrdiff_t>(sigma.size());
  auto k = static_cast<std::ptrdiff_t>(std::floor((centre - low) / width));
  k = std::clamp<std::ptrdiff_t>(k, 0, n - 1);
  double previous_x = centre, previous = sigma[static_cast<std::size_t>(k)];
  if (previous >= level) return nan;  // no gap at the moonlet
  for (; k >= 0 && k < n; k += direction) {
    const double x = low + (static_cast<double>(k) + 0.5) * width;
    const double s = sigma[static_cast<std::size_t>(k)];
    if (s >= level) return previous_x + (x - previous_x) * (level - previous) / (s - previous);
    previous_x = x;
    previous = s;
  }
  return nan;
}

}  // namespace

double autocorrelation_wavelength(const std::vector<double>& profile, double spacing) {
  const std::size_t n = profile.size();
  if (n < 8) return nan;
  double mean = 0;
  for (double v : profile) mean += v / static_cast<double>(n);
  std::vector<double> acf(n / 2 + 1, 0.0);
  for (std::size_t lag = 0; lag < acf.size(); ++lag)
    for (std::size_t k = 0; k < n; ++k)
      acf[lag] += (profile[k] - mean) * (profile[(k + lag) % n] - mean);
  if (!(acf[0] > 0)) return nan;
  std::size_t lag = 1;
  while (lag < acf.size() && acf[lag] > 0) ++lag;  // the first zero crossing
  std::size_t best = 0;
  for (std::size_t k = lag; k + 1 < acf.size(); ++k)
    if (acf[k] > acf[k - 1] && acf[k] >= acf[k + 1] && acf[k] > 0) {
      best = k;
      break;
    }
  if (best == 0) return nan;
  const double a = acf[best - 1], b = acf[best], c = acf[best + 1];
  const double shift = (a - c) / (2 * (a - 2 * b + c));
  return (static_cast<double>(best) + (std::isfinite(shift) ? shift : 0.0)) * spacing;
}

GapProfile gap_profile(const parallel::Communicator& comm, const ParticleStore& p,
                       const PatchGeometry& g, const GapOptions& o) {
  GapProfile out;
  const std::size_t nx = std::max<std::size_t>(o.radial_bins, 4);
  const double width = g.lx / static_cast<double>(nx), low = -0.5 * g.lx;
  out.radial_profile.assign(nx, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    out.radial_profile[bin_of(p.position[0][i], low, width, nx)] += p.mass[i] / (width * g.ly);
  comm.sum_in_place(out.radial_profile);
  std::vector<double> far;
  for (std::size_t k = 0; k < nx; ++k) {
    const double x = low + (static_cast<double>(k) + 0.5) * width;
    if (std::abs(x - o.centre) > 0.25 * g.lx) far.push_back(out.radial_profile[k]);
  }
  out.unperturbed = nan;
  if (!far.empty()) {
    std::nth_element(far.begin(), far.begin() + static_cast<std::ptrdiff_t>(far.size() / 2),
                     far.end());
    out.unperturbed = far[far.size() / 2];
  }
  const double level = 0.5 * out.unperturbed;
  out.inner_edge = half_point(out.radial_profile, low, width, o.centre, level, -1);
  out.outer_edge = half_point(out.radial_profile, low, width, o.centre, level, +1);
  out.half_width = 0.5 * ((out.outer_edge - o.centre) + (o.centre - out.inner_edge));
  out.predicted_wavelength = 3 * constants::pi * out.half_width;
  // Edge waves: the edge's radial position along the patch — in each azimuthal bin, the
  // distance from the moonlet within which the nearest 5% of that side's ring particles lie (a
  // quantile, so that strays inside the gap do not set it). Across ranks the q-th smallest of a
  // bin is among the union of every rank's q + 1 smallest: those go to every rank.
  auto wavelength = [&](double edge, int direction) {
    if (!std::isfinite(edge)) return nan;
    const std::size_t ny = std::max<std::size_t>(o.azimuthal_bins, 8);
    std::vector<std::vector<double>> distances(ny);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double d = (p.position[0][i] - o.centre) * direction;
      if (d > 0)
        distances[bin_of(p.position[1][i], -0.5 * g.ly, g.ly / static_cast<double>(ny), ny)]
            .push_back(d);
    }
    std::vector<double> counts(ny);
    for (std::size_t k = 0; k < ny; ++k) counts[k] = static_cast<double>(distances[k].size());
    comm.sum_in_place(counts);
    if (std::any_of(counts.begin(), counts.end(), [](double c) { return c == 0; })) return nan;
    std::vector<std::size_t> rank_in_bin(ny);
    struct Nearest {
      std::uint32_t bin;
      double distance;
    };
    std::vector<Nearest> nearest;
    for (std::size_t k = 0; k < ny; ++k) {
      rank_in_bin[k] = static_cast<std::size_t>(o.quantile * (counts[k] - 1));
      auto& d = distances[k];
      const std::size_t keep = std::min(d.size(), rank_in_bin[k] + 1);
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(keep), d.end());
      for (std::size_t j = 0; j < keep; ++j)
        nearest.push_back({static_cast<std::uint32_t>(k), d[j]});
    }
    std::vector<std::vector<double>> pooled(ny);
    for (const Nearest& n : comm.all_gather(nearest)) pooled[n.bin].push_back(n.distance);
    std::vector<double> front(ny, 0.0);
    for (std::size_t k = 0; k < ny; ++k) {
      auto& d = pooled[k];
      const auto q = static_cast<std::ptrdiff_t>(rank_in_bin[k]);
      std::nth_element(d.begin(), d.begin() + q, d.end());
      front[k] = d[static_cast<std::size_t>(q)];
    }
    return autocorrelation_wavelength(front, g.ly / static_cast<double>(ny));
  };
  out.inner_wavelength = wavelength(out.inner_edge, -1);
  out.outer_wavelength = wavelength(out.outer_edge, +1);
  return out;
}

}  // namespace ringpatch::analysis
