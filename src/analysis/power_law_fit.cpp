// src/analysis/power_law_fit.cpp — binned log-log slope of a size distribution (Perrine (2011)
// §3.2, Fig. 3.1).
#include "ringpatch/analysis/power_law_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ringpatch::analysis {

SlopeFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  SlopeFit fit;
  fit.bins = static_cast<int>(x.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.size() < 3) {
    fit.slope = fit.error = fit.intercept = nan;
    return fit;
  }
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  double residuals = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double r = y[k] - (my + fit.slope * (x[k] - mx));
    residuals += r * r;
  }
  fit.error = std::sqrt(residuals / (n - 2) / sxx);
  return fit;
}

SlopeFit fit_binned_power_law(const parallel::Communicator& comm, const std::vector<double>& values,
                              double bin_width, double minimum) {
  // Counts of bins 0 .. highest, summed over the ranks (a dense histogram: bodies are at most
  // tens of metres, a few hundred bins).
  std::int64_t highest = -1;
  for (double v : values)
    highest = std::max(highest, static_cast<std::int64_t>(std::floor(v / bin_width)));
  highest = comm.max(highest);
  std::vector<double> counts(static_cast<std::size_t>(highest + 1), 0.0);
  for (double v : values) {
    const auto bin = static_cast<std::int64_t>(std::floor(v / bin_width));
    if (bin >= 0) counts[static_cast<std::size_t>(bin)] += 1;
  }
  comm.sum_in_place(counts);
  std::vector<double> x, y;
  for (std::size_t bin = 0; bin < counts.size(); ++bin) {
    // Leaves out every bin that holds values below the minimum (its lower edge is below it).
    if (static_cast<double>(bin) * bin_width < minimum - 1e-9 * bin_width || counts[bin] == 0)
      continue;
    x.push_back(std::log10((static_cast<double>(bin) + 0.5) * bin_width));
    y.push_back(std::log10(counts[bin]));
  }
  return fit_line(x, y);
}

}  // namespace ringpatch::analysis
