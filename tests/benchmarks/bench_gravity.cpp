// tests/benchmarks/bench_gravity.cpp — speed and accuracy of self-gravity on the fiducial A-ring
// patch (Perrine (2011) §3.1: R = 1 m, rho = 500 kg/m^3, Sigma = 500 kg/m^2, 4 x 10 lambda_crit
// = 354.5 m x 886.2 m, about 75,000 particles). For each setting it prints the wall time per force
// evaluation (slowest rank, mean of 3), interactions per particle, and the rms relative force
// error against direct summation over the same replicas on 2000 sampled particles.
// Run through scripts/bench/gravity.sh (np = 1 and 2); sweeps: theta, replicas, bucket, order,
// precision, accuracy; `compare` (not in `all`) prints the rows scripts/bench/gravity_vs_commit.sh
// reads; `scaling` (not in `all`) the run defaults alone. `bench_gravity theta STATE.h5` measures
// the opening angles of the atlas (0.25 ... 1) on a saved state instead (its patch, Omega and time;
// scripts/atlas/run_atlas.sh).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/gravity/direct_sum.hpp"
#include "ringpatch/gravity/replicas.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/io/state_file.hpp"
#include "ringpatch/scene/random_ring.hpp"

using namespace ringpatch;
using namespace ringpatch::gravity;

namespace {

constexpr int samples = 2000;

struct Setup {
  Scene scene;
  ParticleStore all;
  double time = 10000.0;  // of the forces: a non-zero shear offset
};

struct Row {
  double seconds, particle_interactions, cell_interactions, rms_error;
  double tree, exchange, walk;  // seconds of the phases, slowest rank
};

// Direct-sum accelerations of the sampled particles (ids k * N / samples), split over ranks.
std::vector<double> direct_samples(const parallel::Communicator& comm, const Setup& s,
                                   int replicas) {
  const std::size_t n = s.all.size();
  const SourceParticles sources{s.all.position[0], s.all.position[1], s.all.position[2],
                                s.all.mass};
  const auto offsets = replica_offsets(s.scene, s.time, replicas);
  std::vector<double> out(3 * samples, 0.0);
  for (int k = comm.rank(); k < samples; k += comm.size()) {
    const std::size_t i = static_cast<std::size_t>(k) * n / samples;
    const auto a =
        direct_sum({s.all.position[0][i]}, {s.all.position[1][i]}, {s.all.position[2][i]}, sources,
                   offsets, 0.0, constants::gravitational_constant);
    out[3 * k] = a[0].x;
    out[3 * k + 1] = a[0].y;
    out[3 * k + 2] = a[0].z;
  }
  comm.sum_in_place(out);
  return out;
}

Row measure(const parallel::Communicator& comm, const Setup& s, const GravitySettings& g,
            const std::vector<double>& reference) {
  Simulation sim(s.scene, comm, comm.is_root() ? s.all : ParticleStore{}, s.all.size(), s.time, 0);
  auto module = std::make_unique<SelfGravity>(s.scene, g, comm);
  SelfGravity* gravity = module.get();
  sim.add_force(std::move(module));
  sim.rebalance();
  const int repeats = 3;
  double seconds = 0, tree_s = 0, exchange_s = 0, walk_s = 0;
  AccelerationField field;
  for (int r = 0; r < repeats; ++r) {
    field.zero(sim.particles().size());
    comm.barrier();
    const auto start = std::chrono::steady_clock::now();
    gravity->add_accelerations(sim.particles(), s.time, field);
    const double local =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    seconds += comm.max(local);
    tree_s += comm.max(gravity->timing().tree);
    exchange_s += comm.max(gravity->timing().exchange);
    walk_s += comm.max(gravity->timing().walk);
  }
  const auto& st = gravity->stats();
  const double per = 1.0 / static_cast<double>(s.all.size());
  const double pp = comm.sum(static_cast<double>(st.particle_interactions)) * per;
  const double pc = comm.sum(static_cast<double>(st.cell_interactions)) * per;
  // Errors on the sampled ids.
  std::vector<double> tree(3 * samples, 0.0);
  const std::size_t n = s.all.size();
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const std::uint64_t id = sim.particles().id[i];
    const std::uint64_t k = (id * samples + samples - 1) / n;  // inverse of k * n / samples
    if (k < static_cast<std::uint64_t>(samples) && k * n / samples == id)
      for (int c = 0; c < 3; ++c) tree[3 * k + c] = field.a[c][i];
  }
  comm.sum_in_place(tree);
  double sum = 0;
  for (int k = 0; k < samples; ++k) {
    double e2 = 0, a2 = 0;
    for (int c = 0; c < 3; ++c) {
      e2 += std::pow(tree[3 * k + c] - reference[3 * k + c], 2);
      a2 += reference[3 * k + c] * reference[3 * k + c];
    }
    sum += e2 / a2;
  }
  return {
      seconds / repeats, pp, pc, std::sqrt(sum / samples), tree_s / repeats, exchange_s / repeats,
      walk_s / repeats};
}

void header(const parallel::Communicator& comm, const char* knob) {
  if (comm.is_root())
    std::printf(
        "\n| %s | theta | replicas | bucket | order | ms per force evaluation | particle-particle "
        "/ particle | particle-cell / particle | rms rel. force error | tree / exchange / walk ms "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n",
        knob);
}

void row(const parallel::Communicator& comm, const char* knob, const GravitySettings& g,
         const Row& r) {
  if (comm.is_root())
    std::printf("| %s | %.2f | %d | %d | %d | %.1f | %.0f | %.0f | %.2e | %.0f / %.0f / %.0f |\n",
                knob, g.theta, g.replicas, g.bucket_size, g.multipole_order, 1e3 * r.seconds,
                r.particle_interactions, r.cell_interactions, r.rms_error, 1e3 * r.tree,
                1e3 * r.exchange, 1e3 * r.walk);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  parallel::MpiSession mpi(argc, argv);
  const parallel::Communicator comm = parallel::Communicator::world();
  const std::string sweep = argc > 1 ? argv[1] : "all";
  const auto params =
      config::Params::parse("[patch]\nlx = 354.5\nly = 886.2\n[initial]\nseed = 3\n", "bench");
  Setup s{Scene::from(params), {}};
  const bool from_file = argc > 2;
  if (from_file) {
    io::StateFile state = io::read_state_file(parallel::Communicator::self(), argv[2]);
    s.scene.lx = state.header.lx;
    s.scene.ly = state.header.ly;
    s.scene.omega = s.scene.omega_z = state.header.omega;
    s.time = state.header.time;
    s.all = std::move(state.particles);
  } else {
    s.all = generate_random_ring(s.scene, RandomRingSpec::from(params));
  }
  if (comm.is_root())
    std::printf("%s: patch %.1f m x %.1f m, N = %zu, t = %.0f s, %d rank(s), %s threads per rank\n",
                from_file ? argv[2] : "A-ring patch", s.scene.lx, s.scene.ly, s.all.size(), s.time,
                comm.size(),
                std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "default");
  GravitySettings base;
  base.theta = 0.5;
  base.replicas = 1;
  base.bucket_size = 16;
  base.multipole_order = 4;
  std::vector<std::vector<double>> reference(4);
  auto reference_for = [&](int replicas) -> const std::vector<double>& {
    auto& r = reference[static_cast<std::size_t>(replicas)];
    if (r.empty()) r = direct_samples(comm, s, replicas);
    return r;
  };
  if (sweep == "all" || sweep == "theta") {
    header(comm, "theta");
    const std::vector<double> thetas = from_file ? std::vector<double>{0.25, 0.35, 0.5, 0.7, 1.0}
                                                 : std::vector<double>{0.3, 0.5, 0.7, 1.0};
    for (double theta : thetas) {
      GravitySettings g = base;
      g.theta = theta;
      row(comm, "theta", g, measure(comm, s, g, reference_for(1)));
    }
  }
  if (sweep == "all" || sweep == "order") {
    header(comm, "order");
    for (int order : {2, 3, 4})
      for (double theta : {0.5, 0.7}) {
        GravitySettings g = base;
        g.multipole_order = order;
        g.theta = theta;
        row(comm, "order", g, measure(comm, s, g, reference_for(1)));
      }
  }
  if (sweep == "all" || sweep == "bucket") {
    header(comm, "bucket");
    for (int bucket : {4, 8, 16, 32, 64}) {
      GravitySettings g = base;
      g.bucket_size = bucket;
      row(comm, "bucket", g, measure(comm, s, g, reference_for(1)));
    }
  }
  if (sweep == "all" || sweep == "precision") {
    header(comm, "precision");
    struct Case {
      bool single;
      int bucket, order;
      double theta;
    };
    for (const Case c : {Case{false, 16, 4, 0.5}, Case{true, 16, 4, 0.5}, Case{false, 16, 4, 0.7},
                         Case{true, 16, 4, 0.7}, Case{false, 16, 2, 0.5}, Case{true, 16, 2, 0.5},
                         Case{false, 48, 4, 0.5}, Case{true, 48, 4, 0.5}, Case{true, 48, 2, 0.5}}) {
      GravitySettings g = base;
      g.theta = c.theta;
      g.single_precision = c.single;
      g.bucket_size = c.bucket;
      g.multipole_order = c.order;
      row(comm, c.single ? "float" : "double", g, measure(comm, s, g, reference_for(1)));
    }
  }
  if (sweep == "all" || sweep == "accuracy") {
    // The accuracy test (cap theta 1) against theta alone, float kernels, bucket 48.
    header(comm, "accuracy");
    for (double accuracy : {0.0, 3e-2, 1e-2, 3e-3, 1e-3}) {
      GravitySettings g = base;
      g.theta = accuracy > 0 ? 1.0 : 0.5;
      g.accuracy = accuracy;
      g.single_precision = true;
      g.bucket_size = 48;
      char knob[48];
      std::snprintf(knob, sizeof knob, accuracy > 0 ? "accuracy %.0e" : "theta alone", accuracy);
      row(comm, knob, g, measure(comm, s, g, reference_for(1)));
    }
  }
  if (sweep == "compare") {
    // The settings scripts/bench/gravity_vs_commit.sh weighs against an older build's theta 0.5:
    // the same setting, then the faster kernels and opening tests at comparable accuracy.
    header(comm, "compare");
    struct Candidate {
      const char* name;
      double theta;
      bool single;
      int bucket;
      double accuracy;
    };
    for (const Candidate c :
         {Candidate{"double", 0.5, false, 16, 0}, Candidate{"float", 0.5, true, 16, 0},
          Candidate{"float b48", 0.5, true, 48, 0}, Candidate{"float b48", 0.53, true, 48, 0},
          Candidate{"float b32", 0.53, true, 32, 0}, Candidate{"float b64", 0.53, true, 64, 0},
          Candidate{"float b48 acc 1e-2", 1.0, true, 48, 1e-2}}) {
      GravitySettings g = base;
      g.theta = c.theta;
      g.single_precision = c.single;
      g.bucket_size = c.bucket;
      g.accuracy = c.accuracy;
      row(comm, c.name, g, measure(comm, s, g, reference_for(1)));
    }
  }
  if (sweep == "scaling") {
    // The run defaults alone (float kernels, bucket 48, theta 0.5): scripts/bench/gravity.sh
    // times them on 1 rank, 2 ranks and 1 rank x 2 threads and prints the ratios.
    header(comm, "scaling");
    GravitySettings g = base;
    g.single_precision = true;
    g.bucket_size = 48;
    row(comm, "scaling", g, measure(comm, s, g, reference_for(1)));
  }
  if (sweep == "all" || sweep == "replicas") {
    header(comm, "replicas");
    for (int replicas : {0, 1, 2, 3}) {
      GravitySettings g = base;
      g.replicas = replicas;
      row(comm, "replicas", g, measure(comm, s, g, reference_for(replicas)));
    }
  }
  return 0;
}
