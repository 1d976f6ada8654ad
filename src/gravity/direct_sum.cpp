// src/gravity/direct_sum.cpp — direct summation with replicas (threads share the targets).
#include "ringpatch/gravity/direct_sum.hpp"

namespace ringpatch::gravity {

std::vector<Acceleration> direct_sum(const std::vector<double>& tx, const std::vector<double>& ty,
                                     const std::vector<double>& tz, const SourceParticles& sources,
                                     const std::vector<Vec3>& offsets, double softening, double g) {
  std::vector<Acceleration> out(tx.size());
  const auto n = static_cast<std::int64_t>(tx.size());
  const double eps2 = softening * softening;
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (const Vec3& o : offsets) {
      // Shifting the target by -o is shifting every source by +o.
      add_particles(out[k], tx[k] - o[0], ty[k] - o[1], tz[k] - o[2], sources.x.data(),
                    sources.y.data(), sources.z.data(), sources.mass.data(), sources.size(), g,
                    eps2);
    }
  }
  return out;
}

}  // namespace ringpatch::gravity
