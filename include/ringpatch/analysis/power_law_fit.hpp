// ringpatch/analysis/power_law_fit.hpp — the slope of an incremental size distribution on a
// log-log histogram (Perrine (2011) §3.2, Fig. 3.1): values binned in bins of fixed width from 0,
// bins whose lower edge is below `minimum` left out, then a least-squares line through
// (log10 bin centre, log10 count) of the non-empty bins; n(R) ~ R^alpha.
#pragma once

#include <vector>

#include "ringpatch/parallel/communicator.hpp"

namespace ringpatch::analysis {

struct SlopeFit {
  double slope = 0;      // NaN with fewer than three bins
  double error = 0;      // 1 sigma of the slope from the residual scatter (NaN likewise)
  double intercept = 0;  // log10 count at log10 R = 0 (the fitted line, for plots)
  int bins = 0;          // non-empty bins in the fit
};

// Collective: each rank passes its values; the histogram is of all of them.
SlopeFit fit_binned_power_law(const parallel::Communicator& comm, const std::vector<double>& values,
                              double bin_width, double minimum);

// Least squares y = p + q x: q and its 1 sigma from the residuals (n - 2 degrees of freedom).
SlopeFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ringpatch::analysis
