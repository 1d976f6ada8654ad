// examples/ring_epicycles.cpp — a scene built in code: a random ring (Perrine (2011) §3.1) without
// gravity or collisions, stepped for one orbit. Each particle then follows Hill's equations alone:
// its guiding centre x_g = 2 P_y / Omega stays put and its epicycle (x - x_g, z) comes back to
// where it started, up to the leapfrog's phase lag. Run it serially or under mpirun.
#include <ringpatch/ringpatch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  using namespace ringpatch;
  parallel::MpiSession mpi(argc, argv);
  const parallel::Communicator comm = parallel::Communicator::world();

  config::Params params = config::Params::defaults();  // an A-ring patch around Saturn
  params.set("patch.lx", 100.0);
  params.set("patch.ly", 200.0);
  const int steps = 200;  // per orbit
  params.set("run.dt", Scene::from(params).orbital_period() / steps);
  const Scene scene = Scene::from(params);
  const double omega = scene.omega;

  // 1 m particles of porous ice, 500 kg/m^2 in a 20 m slab (Perrine (2011) §3.1's A ring). Every
  // rank generates the same ring (ids 0..N-1) and keeps it as the reference; rank 0 gives the
  // simulation all particles and rebalance() shares them out.
  RandomRingSpec ring;
  ring.surface_density = 500;  // kg/m^2
  ring.radius_min = ring.radius_max = 1;
  ring.density = 500;  // kg/m^3
  ring.thickness = 20;
  ring.seed = 7;
  const ParticleStore start = generate_random_ring(scene, ring);
  Simulation sim(scene, comm, comm.is_root() ? start : ParticleStore{}, start.size(), 0.0, 0);
  sim.rebalance();
  for (int n = 0; n < steps; ++n) sim.advance();

  // The leapfrog's epicycle frequency is (2 / dt) asin(Omega dt / 2): after one orbit its phase
  // leads by 2 pi (that / Omega - 1), so an epicycle of amplitude A ends within A times that
  // (the discrete epicycle is at most (Omega dt)^2 / 8 wider than A).
  const double lead =
      2 * constants::pi * (2 / (omega * scene.dt) * std::asin(omega * scene.dt / 2) - 1);
  // x_g changes by round-off only (~1e-12 m here); 1 nm is far above it and far below physics.
  const double round_off = 1e-9;  // m
  double worst_epicycle = 0;      // in units of the allowed error
  double worst_guide = 0;         // m
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t k = p.id[i];  // the same particle at the start
    const double guide0 = 2 * start.momentum_y[k] / omega, guide = 2 * p.momentum_y[i] / omega;
    const double x0 = start.position[0][k] - guide0, z0 = start.position[2][k];
    const double amplitude_x = std::hypot(x0, start.velocity[0][k] / omega);
    const double amplitude_z = std::hypot(z0, start.velocity[2][k] / omega);
    worst_epicycle =
        std::max({worst_epicycle,
                  std::abs(p.position[0][i] - guide - x0) / (1.01 * lead * amplitude_x + round_off),
                  std::abs(p.position[2][i] - z0) / (1.01 * lead * amplitude_z + round_off)});
    // Crossing the sheared radial boundary moves x and x_g by the same lx.
    const double moved = guide - guide0;
    worst_guide = std::max(worst_guide, std::abs(moved - scene.lx * std::round(moved / scene.lx)));
  }
  worst_epicycle = comm.max(worst_epicycle);
  worst_guide = comm.max(worst_guide);
  const bool ok = worst_epicycle <= 1 && worst_guide <= round_off;
  if (comm.is_root())
    std::printf(
        "ringpatch %s, %d rank(s): %zu particles, one orbit in %d steps\n"
        "  epicycles back at their start: worst error %.3f of the leapfrog's phase lead "
        "(%.2e rad)\n  guiding centres kept: worst change %.1e m (allowed %.0e m)\n%s\n",
        version().c_str(), comm.size(), start.size(), steps, worst_epicycle, lead, worst_guide,
        round_off, ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
