// tests/physics/test_gravity.cpp — self-gravity against answers written down elsewhere: direct
// summation with the same sheared replicas, Newton's law for two bodies, the images of the sheared
// boundary, invariance under lattice shifts of the sheared patch, the field 2 pi G Sigma of a wide
// uniform sheet, and conservation of momentum and energy; the float kernels against the double
// ones within their derived bound, the tree's moments against direct sums, and the accuracy test
// meeting its target on random, wake-like and clumped states. Runs on 1, 2 and 3 ranks.
#include <gtest/gtest.h>

#include <cmath>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/gravity/direct_sum.hpp"
#include "ringpatch/gravity/multipole_terms.hpp"
#include "ringpatch/gravity/replicas.hpp"
#include "ringpatch/gravity/self_gravity.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/sheared_boundary.hpp"
#include "tools/sphere_record.hpp"

namespace ringpatch::gravity {
namespace {

constexpr double G = constants::gravitational_constant;
const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

Scene make_scene(const std::string& toml) {
  return Scene::from(config::Params::parse(toml, "test"));
}

GravitySettings settings(double theta, int replicas, int order = 4) {
  GravitySettings s;
  s.theta = theta;
  s.replicas = replicas;
  s.multipole_order = order;
  return s;
}

ParticleStore particle_at(std::uint64_t id, double mass, double x, double y, double z) {
  ParticleStore p;
  p.append(testing::particle(id, mass, 1, {x, y, z}, Vec3::Zero()));
  return p;
}

// Tree accelerations of `all` (the same on every rank) spread over the ranks, by particle id.
struct Field {
  std::vector<double> ax, ay, az, potential;
};
Field tree_field(const Scene& scene, const ParticleStore& all, const GravitySettings& s,
                 double time) {
  ParticleStore mine = world().is_root() ? all : ParticleStore{};
  Simulation sim(scene, world(), std::move(mine), all.size(), time, 0);
  auto module = std::make_unique<SelfGravity>(scene, s, world());
  SelfGravity* gravity = module.get();
  sim.add_force(std::move(module));
  sim.rebalance();
  sim.ensure_forces();
  Field f;
  for (auto* c : {&f.ax, &f.ay, &f.az, &f.potential}) c->assign(all.size(), 0.0);
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(p.id[i]);
    f.ax[k] = sim.accelerations().a[0][i];
    f.ay[k] = sim.accelerations().a[1][i];
    f.az[k] = sim.accelerations().a[2][i];
    f.potential[k] = gravity->potential()[i];
  }
  // Every rank ends with the whole field (each entry is non-zero on one rank only).
  for (auto* c : {&f.ax, &f.ay, &f.az, &f.potential}) world().sum_in_place(*c);
  return f;
}

std::vector<Acceleration> direct_field(const Scene& scene, const ParticleStore& all, int replicas,
                                       double time) {
  const SourceParticles sources{all.position[0], all.position[1], all.position[2], all.mass};
  return direct_sum(all.position[0], all.position[1], all.position[2], sources,
                    replica_offsets(scene, time, replicas), 0.0, G);
}

double rms_relative_error(const Field& tree, const std::vector<Acceleration>& direct) {
  double sum = 0;
  for (std::size_t i = 0; i < direct.size(); ++i) {
    const double dx = tree.ax[i] - direct[i].x, dy = tree.ay[i] - direct[i].y,
                 dz = tree.az[i] - direct[i].z;
    sum += (dx * dx + dy * dy + dz * dz) /
           (direct[i].x * direct[i].x + direct[i].y * direct[i].y + direct[i].z * direct[i].z);
  }
  return std::sqrt(sum / static_cast<double>(direct.size()));
}

// A 2000-particle random A-ring patch (Perrine (2011) §3.1 initial conditions).
const char* patch_2000 = "[patch]\nlx = 58.0\nly = 144.5\n[initial]\nseed = 4\n";

TEST(Gravity, TreeMatchesDirectSummationWithinItsTolerance) {
  const auto params = config::Params::parse(patch_2000, "test");
  const Scene scene = Scene::from(params);
  const ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(params));
  ASSERT_NEAR(static_cast<double>(all.size()), 2000.0, 10.0);
  const double time = 12345.0;  // a non-zero shear offset of the replicas
  const auto direct = direct_field(scene, all, 1, time);
  struct Case {
    double theta;
    int order;
    double bound;  // the promised accuracy: 2e-3 at theta 0.5, 1e-2 at 0.8
  };
  for (const Case c :
       {Case{0.5, 4, 2e-3}, Case{0.8, 4, 1e-2}, Case{0.5, 2, 2e-3}, Case{0.8, 2, 1e-2}}) {
    const double error =
        rms_relative_error(tree_field(scene, all, settings(c.theta, 1, c.order), time), direct);
    EXPECT_LE(error, c.bound) << "theta " << c.theta << " order " << c.order << " on "
                              << world().size() << " rank(s)";
    if (world().is_root())
      std::printf("theta %.1f order %d ranks %d: rms relative force error %.3g\n", c.theta, c.order,
                  world().size(), error);
  }
}

TEST(Gravity, OpeningAngleZeroIsTheDirectSumAndNearlyOneStaysWithinItsScaledBound) {
  // The extremes of gravity.theta on the same patch as above.
  const auto params = config::Params::parse(patch_2000, "test");
  const Scene scene = Scene::from(params);
  const ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(params));
  const double time = 12345.0;
  const auto direct = direct_field(scene, all, 1, time);
  // theta = 0 opens every cell: the direct sum to round-off.
  const double exact = rms_relative_error(tree_field(scene, all, settings(0.0, 1), time), direct);
  EXPECT_LT(exact, 1e-12);
  // theta = 0.99: the bounds of the test above scale as theta^3.4 (5x from 0.5 to 0.8), which
  // gives 2.1e-2 at 0.99.
  const double loose =
      rms_relative_error(tree_field(scene, all, settings(0.99, 1, 4), time), direct);
  if (world().is_root())
    std::printf("theta 0: rms relative force error %.3g; theta 0.99 order 4: %.3g (ranks %d)\n",
                exact, loose, world().size());
  EXPECT_LE(loose, 2.1e-2);
}

// An embedded moonlet (Perrine (2011) §5.1.1): one particle 1000 times the radius of the others
// (10^9 times the mass) in the same patch. The tree's error bound is relative to each target's
// field, now dominated by the moonlet: it must hold for the ring particles near and far.
TEST(Gravity, TreeWithAThousandToOneMoonletMatchesDirectSummation) {
  const auto params = config::Params::parse(patch_2000, "test");
  const Scene scene = Scene::from(params);
  ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(params));
  ParticleRecord moonlet = all.record(0);
  moonlet.id = all.size();
  moonlet.radius = 1000 * all.radius[0];
  moonlet.mass = 1e9 * all.mass[0];
  moonlet.position[0] = 3.0;  // inside the patch; the ring particles overlap it (gravity only)
  moonlet.position[1] = -7.0;
  moonlet.position[2] = 0.0;
  all.append(moonlet);
  const double time = 12345.0;
  const auto direct = direct_field(scene, all, 1, time);
  for (const double theta : {0.5, 0.8}) {
    const double error =
        rms_relative_error(tree_field(scene, all, settings(theta, 1, 4), time), direct);
    if (world().is_root())
      std::printf("moonlet 1000:1, theta %.1f ranks %d: rms relative force error %.3g\n", theta,
                  world().size(), error);
    EXPECT_LE(error, theta == 0.5 ? 2e-3 : 1e-2);  // the bounds of the plain patch
  }
}

TEST(Gravity, TwoBodiesFeelNewtonsLawExactly) {
  const Scene scene = make_scene("[scene]\nframe = \"inertial\"\n");
  ParticleStore all = particle_at(0, 3e9, 1.0, 2.0, 3.0);
  all.append(particle_at(1, 5e9, 4.0, -2.0, 3.5).record(0));
  const Field f = tree_field(scene, all, settings(0.5, 0), 0.0);
  const double d[3] = {3.0, -4.0, 0.5}, r2 = 25.25, r = std::sqrt(r2);
  for (int k = 0; k < 3; ++k) {
    const double on0 = G * 5e9 * d[k] / (r2 * r), on1 = -G * 3e9 * d[k] / (r2 * r);
    EXPECT_NEAR((k == 0 ? f.ax : k == 1 ? f.ay : f.az)[0], on0, 1e-14 * std::abs(G * 5e9 / r2));
    EXPECT_NEAR((k == 0 ? f.ax : k == 1 ? f.ay : f.az)[1], on1, 1e-14 * std::abs(G * 3e9 / r2));
  }
  EXPECT_NEAR(f.potential[0], -G * 5e9 / r, 1e-14 * G * 5e9 / r);
}

TEST(Gravity, ShearedImagesMeetAcrossTheRadialBoundary) {
  const Scene scene = make_scene("[patch]\nlx = 100.0\nly = 300.0\n");
  const double time = 20000.0, s = ShearedBoundary(scene).shear_offset(time);
  // B sits just inside x = -lx/2, shifted azimuthally by s(t): its image in the outer box is 2 m
  // from A, which sits just inside x = +lx/2.
  ParticleStore all = particle_at(0, 1e9, 49.0, 10.0, 0.0);
  all.append(particle_at(1, 1e9, -49.0, std::remainder(10.0 + s, 300.0), 0.0).record(0));
  const Field f = tree_field(scene, all, settings(0.5, 1), time);
  const auto direct = direct_field(scene, all, 1, time);
  // The far images of the pair are a cell at >= 2 patch widths: hexadecapole error ~ (1/4)^5 of a
  // term 1e-4 of the total.
  EXPECT_NEAR(f.ax[0], direct[0].x, 1e-6 * std::abs(direct[0].x));
  // Newton for the 2 m pair, plus the far images (>= 98 m away) at well under 1%.
  EXPECT_NEAR(f.ax[0], G * 1e9 / 4.0, 0.01 * G * 1e9 / 4.0);
  EXPECT_NEAR(f.ax[1], -G * 1e9 / 4.0, 0.01 * G * 1e9 / 4.0);
  EXPECT_LT(std::abs(f.ay[0]), 0.01 * G * 1e9 / 4.0);
}

TEST(Gravity, ForcesAreInvariantUnderLatticeShiftsOfTheShearedPatch) {
  const auto params = config::Params::parse(patch_2000, "test");
  const Scene scene = Scene::from(params);
  const ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(params));
  const double time = 7777.0, s = ShearedBoundary(scene).shear_offset(time);
  const Field reference = tree_field(scene, all, settings(0.5, 1), time);
  const auto direct = direct_field(scene, all, 1, time);
  double worst_tree_error = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    worst_tree_error = std::max(
        worst_tree_error, std::hypot(reference.ax[i] - direct[i].x, reference.ay[i] - direct[i].y,
                                     reference.az[i] - direct[i].z) /
                              std::hypot(direct[i].x, direct[i].y, direct[i].z));
  const double lattice[3][2] = {{scene.lx, -s}, {0.0, scene.ly}, {-2 * scene.lx, 2 * s + scene.ly}};
  for (const auto& shift : lattice) {
    ParticleStore moved = all;
    for (std::size_t i = 0; i < moved.size(); ++i) {
      moved.position[0][i] += shift[0];
      moved.position[1][i] += shift[1];
    }
    ShearedBoundary(scene).wrap(moved, time);
    const Field f = tree_field(scene, moved, settings(0.5, 1), time);
    double worst = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const double scale = std::hypot(reference.ax[i], reference.ay[i], reference.az[i]);
      worst = std::max(worst, std::hypot(f.ax[i] - reference.ax[i], f.ay[i] - reference.ay[i],
                                         f.az[i] - reference.az[i]) /
                                  scale);
    }
    // The wrap returns every particle to its place up to round-off of x + lx - lx. On one rank
    // the tree is then the same; on several, round-off may move a particle across a domain cut,
    // which changes the trees: the forces then agree within twice the tree's own worst error.
    const double bound = world().size() == 1 ? 1e-9 : 2 * worst_tree_error + 1e-9;
    EXPECT_LT(worst, bound) << "shift (" << shift[0] << ", " << shift[1] << ")";
    // The physics itself (the direct sum over the replicas) is invariant to round-off.
    const auto direct_moved = direct_field(scene, moved, 1, time);
    double worst_direct = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const auto& a = direct[static_cast<std::size_t>(i)];
      const auto& b = direct_moved[i];
      worst_direct = std::max(
          worst_direct, std::hypot(a.x - b.x, a.y - b.y, a.z - b.z) / std::hypot(a.x, a.y, a.z));
    }
    EXPECT_LT(worst_direct, 1e-9);
  }
}

// a_z above the centre of a uniform rectangle 2A x 2B at height h:
// -4 G Sigma atan(A B / (h sqrt(A^2 + B^2 + h^2))), which tends to -2 pi G Sigma for a wide sheet.
double rectangle_field(double sigma, double a, double b, double h) {
  return -4 * G * sigma * std::atan(a * b / (h * std::sqrt(a * a + b * b + h * h)));
}

TEST(Gravity, VerticalFieldOfAWideSheetApproachesTwoPiGSigma) {
  const double l = 100.0, spacing = 2.0, mass = 4e6, h = 10.0;
  const Scene scene = make_scene("[patch]\nlx = 100.0\nly = 100.0\n");
  ParticleStore all;
  std::uint64_t id = 0;
  for (double x = -l / 2 + spacing / 2; x < l / 2; x += spacing)
    for (double y = -l / 2 + spacing / 2; y < l / 2; y += spacing)
      all.append(particle_at(id++, mass, x, y, 0.0).record(0));
  const std::uint64_t probe = id;
  all.append(particle_at(probe, 1e-30, 0.0, 0.0, h).record(0));  // a test particle
  const double sigma = mass / (spacing * spacing), sheet = -2 * constants::pi * G * sigma;
  double previous = 0;
  for (int rings = 0; rings <= 3; ++rings) {
    const double az = tree_field(scene, all, settings(0.5, rings), 0.0).az[probe];
    const double half = (2 * rings + 1) * l / 2;
    // Discreteness of a grid of spacing 2 m seen from 10 m: ~exp(-2 pi h / spacing) ~ 1e-14.
    EXPECT_NEAR(az, rectangle_field(sigma, half, half, h), 1e-4 * std::abs(sheet))
        << rings << " rings";
    EXPECT_LT(az, previous) << "the field grows with every ring";
    previous = az;
  }
  EXPECT_GT(previous / sheet, 0.97);
  EXPECT_LT(previous / sheet, 1.0);
}

TEST(Gravity, ClusterConservesMomentumAndEnergyWithinTheTreeError) {
  // 300 particles of 1e7 kg in a 40 m ball, inertial frame, Plummer softening 2 m: dynamical
  // time sqrt(R^3 / G M) ~ 570 s, a softened close passage sqrt(eps^3 / G m) ~ 110 s; 100 steps
  // of 1 s resolve both.
  const Scene scene = make_scene("[scene]\nframe = \"inertial\"\n[run]\ndt = 1.0\n");
  ParticleStore all;
  Random rng(17);
  while (all.size() < 300) {
    const double x = rng.uniform(-40, 40), y = rng.uniform(-40, 40), z = rng.uniform(-40, 40);
    if (x * x + y * y + z * z < 1600) all.append(particle_at(all.size(), 1e7, x, y, z).record(0));
  }
  struct Totals {
    double p[3], energy, force_scale;
  };
  auto run = [&](double theta) {
    GravitySettings s = settings(theta, 0);
    s.softening = 2.0;
    ParticleStore mine = world().is_root() ? all : ParticleStore{};
    Simulation sim(scene, world(), std::move(mine), all.size(), 0.0, 0);
    auto module = std::make_unique<SelfGravity>(scene, s, world());
    SelfGravity* gravity = module.get();
    sim.add_force(std::move(module));
    sim.rebalance();
    auto totals = [&]() {
      sim.ensure_forces();
      const ParticleStore& p = sim.particles();
      Totals t{{0, 0, 0}, 0, 0};
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 v = p.velocity_of(i);
        for (int k = 0; k < 3; ++k) t.p[k] += p.mass[i] * v[k];
        t.energy += 0.5 * p.mass[i] * v.squaredNorm() + 0.5 * p.mass[i] * gravity->potential()[i];
        const auto& a = sim.accelerations().a;
        t.force_scale += p.mass[i] * std::hypot(a[0][i], a[1][i], a[2][i]);
      }
      for (int k = 0; k < 3; ++k) t.p[k] = world().sum(t.p[k]);
      t.energy = world().sum(t.energy);
      t.force_scale = world().sum(t.force_scale);
      return t;
    };
    const Totals start = totals();
    for (int n = 0; n < 100; ++n) sim.advance();
    const Totals end = totals();
    return std::pair{start, end};
  };
  const auto [exact_start, exact_end] = run(0.0);
  const auto [tree_start, tree_end] = run(0.5);
  const double duration = 100 * scene.dt;
  // Pairwise forces are antisymmetric: the exact sum conserves momentum to round-off.
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(exact_end.p[k] - exact_start.p[k]),
              1e-12 * exact_start.force_scale * duration);
  // The tree's forces are not: the drift is bounded by its force error (< 2e-3 rms, 1e-2 worst)
  // times the total force magnitude and the time.
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(tree_end.p[k] - tree_start.p[k]), 1e-2 * tree_start.force_scale * duration);
  // Energy: the leapfrog's own error is what the exact run shows; the tree may add its relative
  // potential error (~1e-3) of the binding energy.
  const double exact_drift = std::abs(exact_end.energy - exact_start.energy);
  EXPECT_LT(exact_drift, 1e-4 * std::abs(exact_start.energy));
  EXPECT_LT(std::abs(tree_end.energy - tree_start.energy),
            exact_drift + 1e-3 * std::abs(tree_start.energy));
  EXPECT_NEAR(tree_start.energy, exact_start.energy, 1e-3 * std::abs(exact_start.energy));
}

// The float kernels (float_walk.hpp) differ from the double ones, on the same lists, by at most
// ~40 eps sum_j |a_j| per target (eps = 2^-24: positions rounded relative to the bucket centre,
// 1/sqrt after one Newton step ~4 eps, so ~20 eps per term, plus <= 16 eps of float partial
// sums); sum_j |a_j| is bounded here by the direct sum of G m_j / r_ij^2 over every source and
// replica (a cell's terms are close to the sum of its members').
TEST(Gravity, FloatKernelsMatchTheDoubleOnesWithinTheirDerivedBound) {
  const auto params = config::Params::parse(patch_2000, "test");
  const Scene scene = Scene::from(params);
  const ParticleStore all = generate_random_ring(scene, RandomRingSpec::from(params));
  const double time = 12345.0;
  const auto offsets = replica_offsets(scene, time, 1);
  for (const int bucket : {16, 32}) {
    GravitySettings d = settings(0.5, 1);
    d.bucket_size = bucket;
    GravitySettings f = d;
    f.single_precision = true;
    const Field fd = tree_field(scene, all, d, time), ff = tree_field(scene, all, f, time);
    const double eps = 0x1.0p-24;
    double worst = 0, rms = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      double magnitudes = 0;
      for (const Vec3& o : offsets)
        for (std::size_t j = 0; j < all.size(); ++j) {
          const double dx = all.position[0][j] + o[0] - all.position[0][i],
                       dy = all.position[1][j] + o[1] - all.position[1][i],
                       dz = all.position[2][j] + o[2] - all.position[2][i];
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 > 0) magnitudes += G * all.mass[j] / r2;
        }
      const double diff = std::hypot(ff.ax[i] - fd.ax[i], ff.ay[i] - fd.ay[i], ff.az[i] - fd.az[i]);
      worst = std::max(worst, diff / (eps * magnitudes));
      rms += std::pow(diff / std::hypot(fd.ax[i], fd.ay[i], fd.az[i]), 2);
    }
    rms = std::sqrt(rms / static_cast<double>(all.size()));
    if (world().is_root())
      std::printf(
          "float vs double, bucket %d: worst |da| = %.3g eps sum|a_j| (bound 40); rms "
          "relative difference %.3g\n",
          bucket, worst, rms);
    EXPECT_LE(worst, 40.0);
    EXPECT_GT(worst, 0.0);  // the float kernels really ran
    EXPECT_LT(rms, 1e-5);   // far below the tree's own error (~1e-4 at theta 0.5)
  }
}

// The root cell's moments, built upwards by shifting the children's, against sums over every
// particle about the root's centre of mass.
TEST(Gravity, ShiftedMomentsEqualDirectSumsAboutTheRoot) {
  Random rng(5);
  std::vector<double> x, y, z, m;
  for (int i = 0; i < 3000; ++i) {
    x.push_back(rng.uniform(-50, 30));
    y.push_back(rng.uniform(-200, 200));
    z.push_back(rng.uniform(-3, 3));
    m.push_back(rng.uniform(1, 5) * 1e3);
  }
  KdTree tree;
  tree.build(x, y, z, m, 16);
  const Multipole& root = tree.cells()[0].moments;
  Multipole direct;
  for (std::size_t i = 0; i < x.size(); ++i) {
    direct.mass += m[i];
    direct.centre[0] += m[i] * x[i];
    direct.centre[1] += m[i] * y[i];
    direct.centre[2] += m[i] * z[i];
  }
  for (double& c : direct.centre) c /= direct.mass;
  double scale2 = 0, scale3 = 0, scale4 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d[3] = {x[i] - direct.centre[0], y[i] - direct.centre[1], z[i] - direct.centre[2]};
    const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    scale2 += m[i] * d2;
    scale3 += m[i] * d2 * std::sqrt(d2);
    scale4 += m[i] * d2 * d2;
    const int pair[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (int q = 0; q < 6; ++q) {
      const int a = pair[q][0], b = pair[q][1];
      direct.quadrupole[q] += m[i] * (3 * d[a] * d[b] - (a == b ? d2 : 0.0));
      direct.hexadecapole_trace[q] += m[i] * d2 * d[a] * d[b];
    }
    for (int k = 0; k < 3; ++k) direct.octupole_trace[k] += m[i] * d2 * d[k];
    direct.hexadecapole_trace2 += m[i] * d2 * d2;
    for (std::size_t t = 0; t < octupole_terms.size(); ++t) {
      const auto& e = octupole_terms[t];
      direct.octupole[t] += m[i] * std::pow(d[0], e.a) * std::pow(d[1], e.b) * std::pow(d[2], e.c);
    }
    for (std::size_t t = 0; t < hexadecapole_terms.size(); ++t) {
      const auto& e = hexadecapole_terms[t];
      direct.hexadecapole[t] +=
          m[i] * std::pow(d[0], e.a) * std::pow(d[1], e.b) * std::pow(d[2], e.c);
    }
  }
  EXPECT_NEAR(root.mass, direct.mass, 1e-12 * direct.mass);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(root.centre[k], direct.centre[k], 1e-9);
  for (int q = 0; q < 6; ++q) {
    EXPECT_NEAR(root.quadrupole[q], direct.quadrupole[q], 1e-10 * scale2) << q;
    EXPECT_NEAR(root.hexadecapole_trace[q], direct.hexadecapole_trace[q], 1e-10 * scale4) << q;
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(root.octupole_trace[k], direct.octupole_trace[k], 1e-10 * scale3) << k;
  for (std::size_t t = 0; t < 10; ++t)
    EXPECT_NEAR(root.octupole[t], direct.octupole[t], 1e-10 * scale3) << t;
  for (std::size_t t = 0; t < 15; ++t)
    EXPECT_NEAR(root.hexadecapole[t], direct.hexadecapole[t], 1e-10 * scale4) << t;
  EXPECT_NEAR(root.hexadecapole_trace2, direct.hexadecapole_trace2, 1e-10 * scale4);
}

// States for the accuracy test: the random patch; a wake-like one (density bands pitched 20
// degrees from the azimuth with contrast 10, the look of self-gravity wakes); a clumped one (a
// quarter of the mass in a 4 m ball inside the random patch).
ParticleStore wake_like(const Scene& scene, std::size_t n, double mass) {
  ParticleStore p;
  Random rng(8);
  const double pitch = 20.0 * constants::pi / 180, wavelength = 30.0;
  while (p.size() < n) {
    const double x = rng.uniform(-scene.lx / 2, scene.lx / 2),
                 y = rng.uniform(-scene.ly / 2, scene.ly / 2), z = rng.uniform(-2, 2);
    const double phase =
        2 * constants::pi * (x * std::cos(pitch) - y * std::sin(pitch)) / wavelength;
    if (rng.uniform() * 1.9 < 1 + 0.9 * std::cos(phase))
      p.append(testing::particle(p.size(), mass, 1, {x, y, z}, Vec3::Zero()));
  }
  return p;
}

TEST(Gravity, AccuracyTargetIsMetOnRandomWakeAndClumpedStates) {
  const auto params = config::Params::parse(patch_2000, "test");
  const Scene scene = Scene::from(params);
  const ParticleStore random = generate_random_ring(scene, RandomRingSpec::from(params));
  const double mass = random.mass[0];
  ParticleStore clumped = random;
  Random rng(11);
  for (std::size_t k = 0; k < 500; ++k) {
    double r[3];
    do {
      for (double& c : r) c = rng.uniform(-4, 4);
    } while (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] > 16);
    clumped.append(
        testing::particle(clumped.size(), mass, 1, {5 + r[0], -20 + r[1], r[2]}, Vec3::Zero()));
  }
  struct State {
    const char* name;
    ParticleStore particles;
  };
  const double time = 12345.0;
  for (const State& state :
       {State{"random", random}, State{"wake-like", wake_like(scene, 2000, mass)},
        State{"clumped", clumped}}) {
    const auto direct = direct_field(scene, state.particles, 1, time);
    // The cap alone (theta 1) misses 1e-4; the accuracy test with that cap must meet it.
    const double cap_only =
        rms_relative_error(tree_field(scene, state.particles, settings(1.0, 1), time), direct);
    for (const double target : {1e-3, 1e-4}) {
      GravitySettings s = settings(1.0, 1);
      s.accuracy = target;
      const double error = rms_relative_error(tree_field(scene, state.particles, s, time), direct);
      if (world().is_root())
        std::printf(
            "%s (%zu particles): accuracy %.0e -> rms relative error %.3g (theta 1 "
            "alone %.3g), ranks %d\n",
            state.name, state.particles.size(), target, error, cap_only, world().size());
      EXPECT_LE(error, target) << state.name;
    }
    EXPECT_GT(cap_only, 1e-4) << state.name << ": the test needs a cap that misses the target";
  }
}

}  // namespace
}  // namespace ringpatch::gravity
