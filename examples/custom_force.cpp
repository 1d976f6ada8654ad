// examples/custom_force.cpp — a ForceModule of our own: a constant outward pull g on every
// particle (a toy radiation pressure). In Hill's equations (Perrine (2011) eq. (1.1)) a particle
// starting at rest at the patch centre then moves on
//   x(t) = (g / Omega^2) (1 - cos Omega t),   y(t) = -(2 g / Omega) (t - sin(Omega t) / Omega):
// pushed outwards, it falls behind. Checked after one orbit against the leapfrog's error.
#include <ringpatch/ringpatch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace {

class RadialPull : public ringpatch::ForceModule {
 public:
  explicit RadialPull(double acceleration) : acceleration_(acceleration) {}
  std::string name() const override { return "radial pull"; }
  void add_accelerations(const ringpatch::ParticleStore& particles, double,
                         ringpatch::AccelerationField& field) override {
    for (std::size_t i = 0; i < particles.size(); ++i) field.a[0][i] += acceleration_;
  }

 private:
  double acceleration_;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace ringpatch;
  parallel::MpiSession mpi(argc, argv);
  const parallel::Communicator comm = parallel::Communicator::world();

  config::Params params = config::Params::defaults();
  const int steps = 400;  // per orbit
  params.set("run.dt", Scene::from(params).orbital_period() / steps);
  const Scene scene = Scene::from(params);
  const double omega = scene.omega, g = 1e-7;  // m/s^2

  // Eight particles at rest at x = 0 along the patch (made by hand, on rank 0).
  const std::size_t count = 8;
  ParticleStore particles;
  for (std::size_t k = 0; comm.is_root() && k < count; ++k) {
    ParticleRecord r{};
    r.id = k;
    r.aggregate_id = -1;  // free
    r.mass = 1000;
    r.radius = 1;
    r.position[1] = -300 + 80 * static_cast<double>(k);
    r.momentum_y = r.velocity[1] + 2 * omega * r.position[0];  // canonical P_y
    particles.append(r);
  }
  Simulation sim(scene, comm, std::move(particles), count, 0.0, 0);
  sim.add_force(std::make_unique<RadialPull>(g));
  sim.rebalance();
  for (int n = 0; n < steps; ++n) sim.advance();

  // The continuous answer after one orbit, and the leapfrog's error: its epicycle frequency is
  // (2 / dt) asin(Omega dt / 2), so it runs ahead by `lead` radians per orbit; with that frequency
  // the solution above ends off by s lead^2 / 2 in x and 2 s lead in y (s = g / Omega^2).
  const double t = sim.time(), s = g / (omega * omega);
  const double x_expected = s * (1 - std::cos(omega * t));
  const double y_shift = -2 * g / omega * (t - std::sin(omega * t) / omega);
  const double lead =
      2 * constants::pi * (2 / (omega * scene.dt) * std::asin(omega * scene.dt / 2) - 1);
  const double round_off = 1e-9;  // m
  const double allowed_x = 1.1 * s * lead * lead / 2 + round_off;
  const double allowed_y = 1.1 * 2 * s * lead + round_off;

  double worst_x = 0, worst_y = 0, mean_x = 0, mean_y_shift = 0;
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double shift = p.position[1][i] - (-300 + 80 * static_cast<double>(p.id[i]));
    worst_x = std::max(worst_x, std::abs(p.position[0][i] - x_expected));
    worst_y = std::max(worst_y, std::abs(shift - y_shift));
    mean_x += p.position[0][i] / static_cast<double>(count);
    mean_y_shift += shift / static_cast<double>(count);
  }
  worst_x = comm.max(worst_x);
  worst_y = comm.max(worst_y);
  mean_x = comm.sum(mean_x);
  mean_y_shift = comm.sum(mean_y_shift);
  const bool ok = worst_x <= allowed_x && worst_y <= allowed_y;
  if (comm.is_root())
    std::printf(
        "%d rank(s), pull %.1e m/s^2 outwards for one orbit (%d steps):\n"
        "  azimuthal shift %.4f m (Hill's equations: %.4f m), error %.2e m (allowed %.2e m)\n"
        "  radial offset %.2e m (Hill's equations: %.2e m), error %.2e m (allowed %.2e m)\n"
        "%s\n",
        comm.size(), g, steps, mean_y_shift, y_shift, worst_y, allowed_y, mean_x, x_expected,
        worst_x, allowed_x, ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
