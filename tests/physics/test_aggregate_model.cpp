// tests/physics/test_aggregate_model.cpp — aggregates.model and the choices it governs, against
// what Perrine (2011) §2.2-§3.1 describe, on 1, 2 and 3 ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ringpatch/aggregate/aggregates.hpp"
#include "ringpatch/aggregate/rigid_body.hpp"
#include "ringpatch/collide/collisions.hpp"
#include "ringpatch/config/aggregate_model.hpp"
#include "ringpatch/config/params.hpp"
#include "ringpatch/core/constants.hpp"
#include "ringpatch/core/random.hpp"
#include "ringpatch/integrate/simulation.hpp"
#include "tools/sphere_record.hpp"

// The cases:
//  1. the model sets every governed key, an explicit key overrides it, `ringpatch` is the
//     schema's defaults, and the fixed unit is the escape speed of a 1 m particle (0.53 mm/s);
//  2. liberating the middle of a chain: connected_pieces gives two bodies, one_body one body with
//     a hole whose mass, COM, velocity, inertia tensor and angular momentum equal a from-scratch
//     assembly of the remaining members, with the momenta of body + freed member conserved;
//  3. through the whole step: the holed body moves rigidly; stress failure removes exactly the
//     failing members, an interior one leaving a hole under one_body; the event drift's listing
//     bound holds for holed bodies;
//  4. a sphere between two heavy walls meets one wall twice in one step, first between the
//     limits (a bounce), then slower than merge_limit: every_contact sticks, once_per_step bounces;
//  5. two pairs of different sizes at the same impact speed: fixed limits decide them alike,
//     limits in each pair's escape speed differently.
namespace ringpatch::aggregate {
namespace {

constexpr double pi = constants::pi;
constexpr double density = 500;

double sphere_mass(double radius) {
  return 4.0 / 3.0 * pi * radius * radius * radius * density;
}

const parallel::Communicator& world() {
  static const parallel::Communicator c = parallel::Communicator::world();
  return c;
}

ParticleRecord sphere(std::uint64_t id, std::int64_t aggregate, const Vec3& r, const Vec3& v,
                      double radius = 1.0) {
  return testing::sphere(id, r, v, 0.0, aggregate, radius, density);
}

struct BodyRun {
  Scene scene;
  std::unique_ptr<Simulation> sim;
  std::shared_ptr<Aggregates> aggregates;
};

// Collisions and aggregates (no gravity) from `all`, spread over the ranks by the ORB.
BodyRun start(const std::string& toml, const ParticleStore& all) {
  const auto params = config::Params::parse(toml, "test_aggregate_model");
  BodyRun run;
  run.scene = Scene::from(params);
  run.sim = std::make_unique<Simulation>(
      run.scene, world(), world().is_root() ? all : ParticleStore{}, all.size(), 0.0, 0);
  auto collisions = std::make_unique<collide::Collisions>(
      run.scene, world(), collide::CollisionSettings::from(params.settings()));
  collide::Collisions* drift = collisions.get();
  run.sim->set_drift(std::move(collisions));
  run.aggregates =
      std::make_shared<Aggregates>(run.scene, world(), AggregateSettings::from(params.settings()));
  run.aggregates->adopt(run.sim->particles(), 0.0, nullptr);
  run.sim->set_aggregates(run.aggregates);
  drift->attach(run.aggregates);
  run.sim->rebalance();
  return run;
}

// All ranks' particles, in id order, on every rank.
ParticleStore everyone(const ParticleStore& local) {
  std::vector<ParticleRecord> mine;
  for (std::size_t i = 0; i < local.size(); ++i) mine.push_back(local.record(i));
  ParticleStore all;
  for (const ParticleRecord& r : world().all_gather(mine)) all.append(r);
  all.sort_by_id();
  return all;
}

// An inertial scene with collisions and aggregates, unbreakable bonds; `extra` goes into
// [aggregates] (after the model line).
std::string inertial_toml(const std::string& model, const std::string& extra, double dt = 1.0,
                          double eps_n = 1.0) {
  char head[512];
  std::snprintf(head, sizeof head,
                "[scene]\nframe = \"inertial\"\n[run]\ndt = %.17g\n[collisions]\nenabled = true\n"
                "restitution = \"constant\"\neps_n = %.17g\n[aggregates]\nenabled = true\n"
                "model = \"%s\"\nstrength_tensile = inf\nstrength_shear = inf\n",
                dt, eps_n, model.c_str());
  return head + extra;
}

// ---- 1. the model and its keys ----

TEST(AggregateModel, ModelSetsEveryGovernedKeyAndExplicitKeysOverrideIt) {
  const auto dissertation = config::Params::parse(
      "[aggregates]\nmodel = \"perrine2011\"\nremainder = \"connected_pieces\"\n", "m.toml");
  const config::Settings::aggregates_keys& a = dissertation.settings().aggregates;
  EXPECT_EQ(a.limit_units, config::LimitUnits::v_esc_fiducial);
  EXPECT_EQ(a.impact_speed, config::ImpactSpeed::total);
  EXPECT_EQ(a.pair_decisions, config::PairDecisions::every_contact);
  EXPECT_EQ(a.remainder, config::Remainder::connected_pieces);  // given: overrides the model
  EXPECT_EQ(dissertation.origin(config::Key::aggregates_remainder), "m.toml:3");
  EXPECT_EQ(dissertation.origin(config::Key::aggregates_pair_decisions),
            "default of aggregates.model = \"perrine2011\"");
  EXPECT_FALSE(dissertation.is_set(config::Key::aggregates_pair_decisions));
  EXPECT_TRUE(dissertation.is_set(config::Key::aggregates_remainder));
  // The effective values are what `validate` prints.
  EXPECT_NE(dissertation.resolved_toml().find("pair_decisions = \"every_contact\""),
            std::string::npos);
  // --set of the model after the file: keys follow it unless given.
  const auto switched = config::Params::parse("[aggregates]\nimpact_speed = \"normal\"\n", "s",
                                              {"aggregates.model=perrine2011"});
  EXPECT_EQ(switched.settings().aggregates.impact_speed, config::ImpactSpeed::normal);
  EXPECT_EQ(switched.settings().aggregates.remainder, config::Remainder::one_body);
  // Params::set of the model back to ringpatch restores the schema's defaults.
  config::Params back = config::Params::parse("[aggregates]\nmodel = \"perrine2011\"\n", "b");
  back.set("aggregates.model", std::string("ringpatch"));
  EXPECT_EQ(back.settings().aggregates.remainder, config::Remainder::connected_pieces);
  EXPECT_EQ(back.origin(config::Key::aggregates_remainder), "default");
  // "ringpatch" is exactly the schema's defaults (one table of choices, not two).
  for (const config::ModelDefault& d : config::model_defaults(config::AggregateModel::ringpatch))
    EXPECT_EQ(std::get<std::string>(*config::spec_of(d.key).default_value), d.word)
        << config::name_of(d.key);
  // Both models govern the same keys.
  const auto ours = config::model_defaults(config::AggregateModel::ringpatch);
  const auto theirs = config::model_defaults(config::AggregateModel::perrine2011);
  ASSERT_EQ(ours.size(), theirs.size());
  for (std::size_t k = 0; k < ours.size(); ++k) EXPECT_EQ(ours[k].key, theirs[k].key);
}

TEST(AggregateModel, FixedUnitIsTheEscapeSpeedOfTheFiducialParticle) {
  const auto params = config::Params::parse("[aggregates]\nmodel = \"perrine2011\"\n", "f");
  const aggregate::StickingRules rules = aggregate::StickingRules::from(params.settings());
  EXPECT_FALSE(rules.in_escape_speeds);
  EXPECT_TRUE(rules.every_contact);
  EXPECT_TRUE(rules.one_body);
  // v_esc = sqrt(2 G m / R), m = (4/3) pi (1 m)^3 500 kg/m^3 (Perrine (2011) §1.4, §3.1).
  const double v_esc = std::sqrt(2 * 6.674e-11 * sphere_mass(1.0) / 1.0);
  std::printf("fixed unit %.6e m/s (hand: %.6e; dissertation: 0.53 mm/s), merge %.4e m/s\n",
              rules.fixed_unit, v_esc, rules.fixed_unit * rules.merge_limit);
  EXPECT_NEAR(rules.fixed_unit, v_esc, 1e-3 * v_esc);
  EXPECT_NEAR(rules.fixed_unit, 0.53e-3, 0.005e-3);
  EXPECT_DOUBLE_EQ(rules.scale(1.0, 0.8, 2.0, 1.2), rules.fixed_unit);  // any pair alike
}

// ---- 2. liberation with and without the split ----

// A bent, spinning chain of five spheres of different sizes, touching in sequence.
std::vector<MemberState> chain() {
  const double radii[] = {1.0, 0.8, 1.2, 0.9, 1.1};
  std::vector<MemberState> m;
  Vec3 at(0.3, -0.2, 0.1);
  const Vec3 direction[] = {{1, 0, 0}, {0.9, 0.3, 0.1}, {1, -0.2, 0.2}, {0.8, 0.4, -0.3}};
  for (int k = 0; k < 5; ++k) {
    if (k > 0) at += direction[k - 1].normalized() * (radii[k - 1] + radii[k]);
    MemberState s;
    s.id = static_cast<std::uint64_t>(k);
    s.radius = radii[k];
    s.mass = sphere_mass(radii[k]);
    s.position = at;
    m.push_back(s);
  }
  // Rigid motion: COM velocity and a spin (space frame); every member moves with it.
  const Vec3 v(1e-3, -2e-4, 3e-4), w(2e-4, -1e-4, 5e-4);
  for (MemberState& s : m) {
    s.velocity = v + w.cross(s.position);
    s.spin = w;
  }
  return m;
}

Mat3 inertia_about(const std::vector<MemberState>& m, const Vec3& centre) {
  Mat3 inertia = Mat3::Zero();
  for (const MemberState& s : m) {
    const Vec3 d = s.position - centre;
    inertia += 0.4 * s.mass * s.radius * s.radius * Mat3::Identity() +
               s.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return inertia;
}

TEST(AggregateModel, MiddleOfAChainLiberatedSplitsInTwoOrLeavesOneBodyWithAHole) {
  const std::vector<MemberState> members = chain();
  const RigidBody body = assemble(members, 0.0, 4);
  std::int64_t next_id = 5;
  const Breakup split = break_up(body, {2}, 0.0, next_id, config::Remainder::connected_pieces);
  EXPECT_EQ(split.parts.size(), 2u);  // two dumbbells
  EXPECT_EQ(split.freed.size(), 1u);

  const Breakup holed = break_up(body, {2}, 0.0, next_id, config::Remainder::one_body);
  ASSERT_EQ(holed.parts.size(), 1u);
  ASSERT_EQ(holed.freed.size(), 1u);
  EXPECT_EQ(holed.freed[0].id, 2u);
  const RigidBody& rest = holed.parts[0];
  EXPECT_EQ(rest.id, body.id);
  ASSERT_EQ(rest.members.size(), 4u);
  // From scratch on the remaining members (hand sums here, and assemble).
  std::vector<MemberState> remaining;
  for (int k : {0, 1, 3, 4}) remaining.push_back(members[static_cast<std::size_t>(k)]);
  double mass = 0;
  Vec3 centre = Vec3::Zero(), momentum = Vec3::Zero();
  for (const MemberState& s : remaining) {
    mass += s.mass;
    centre += s.mass * s.position;
    momentum += s.mass * s.velocity;
  }
  centre /= mass;
  const Mat3 inertia = inertia_about(remaining, centre);
  const Vec3 w = members[0].spin;
  std::printf("holed chain: mass %.6e (hand %.6e), |dCOM| %.1e m, |dI|/|I| %.1e, |dL|/|L| %.1e\n",
              rest.mass, mass, (rest.centre - centre).norm(),
              (rest.inertia() - inertia).norm() / inertia.norm(),
              (rest.angular_momentum() - inertia * w).norm() / (inertia * w).norm());
  EXPECT_NEAR(rest.mass, mass, 1e-12 * mass);
  EXPECT_LT((rest.centre - centre).norm(), 1e-12);
  EXPECT_LT((rest.velocity - momentum / mass).norm(), 1e-15);
  EXPECT_LT((rest.inertia() - inertia).norm(), 1e-12 * inertia.norm());
  EXPECT_LT((rest.angular_momentum() - inertia * w).norm(), 1e-12 * (inertia * w).norm());
  const RigidBody fresh = assemble(remaining, 0.0, 4);
  EXPECT_LT((rest.moments - fresh.moments).norm(), 1e-12 * fresh.moments.norm());
  // Members where they were (the hole stays a hole: members 1 and 3 do not touch).
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_LT((rest.centre + rest.arm(k) - remaining[k].position).norm(), 1e-12) << k;
  EXPECT_GT((rest.arm(1) - rest.arm(2)).norm(), 0.8 + 0.9 + 1.0);
  // Linear and angular momentum (about the origin, inertial) of body = rest + freed member.
  auto angular_of_body = [](const RigidBody& b) {
    return Vec3(b.mass * b.centre.cross(b.velocity) + b.angular_momentum());
  };
  const MemberState& f = holed.freed[0];
  const double own = 0.4 * f.mass * f.radius * f.radius;
  const Vec3 p_after = rest.mass * rest.velocity + f.mass * f.velocity;
  const Vec3 l_after = angular_of_body(rest) + f.mass * f.position.cross(f.velocity) + own * f.spin;
  const Vec3 p_before = body.mass * body.velocity, l_before = angular_of_body(body);
  EXPECT_LT((p_after - p_before).norm(), 1e-13 * p_before.norm());
  EXPECT_LT((l_after - l_before).norm(), 1e-12 * l_before.norm());
  // The freed member leaves with the rigid velocity at its place and the body's spin (§2.2:
  // "a free particle again at its current position and velocity").
  EXPECT_LT((f.velocity - members[2].velocity).norm(), 1e-15);
  EXPECT_LT((f.spin - w).norm(), 1e-18);
}

TEST(AggregateModel, OneBodyRemainderMatchesAFreshAssemblyInThePatchFrame) {
  // Rotating frame (Omega = 2e-4 rad/s): the rest of the chain after its two first members, and
  // after three of five (most of the mass gone: summed afresh), against assemble.
  const double omega = 2e-4;
  const std::vector<MemberState> members = chain();
  const RigidBody body = assemble(members, omega, 1);
  for (const std::vector<std::size_t>& leaving :
       {std::vector<std::size_t>{0, 1}, std::vector<std::size_t>{1, 2, 4}}) {
    std::int64_t next_id = 2;
    const Breakup out = break_up(body, leaving, omega, next_id, config::Remainder::one_body);
    ASSERT_EQ(out.parts.size(), 1u);
    std::vector<MemberState> remaining;
    for (std::size_t k = 0; k < members.size(); ++k)
      if (std::find(leaving.begin(), leaving.end(), k) == leaving.end())
        remaining.push_back(body.member_state(k, omega));
    const RigidBody fresh = assemble(remaining, omega, 1);
    const RigidBody& rest = out.parts[0];
    EXPECT_NEAR(rest.mass, fresh.mass, 1e-12 * fresh.mass);
    EXPECT_LT((rest.centre - fresh.centre).norm(), 1e-12);
    EXPECT_LT((rest.velocity - fresh.velocity).norm(), 1e-15);
    EXPECT_LT((rest.inertia() - fresh.inertia()).norm(), 1e-12 * fresh.inertia().norm());
    EXPECT_LT((rest.angular_momentum() - fresh.angular_momentum()).norm(),
              1e-12 * fresh.angular_momentum().norm());
    EXPECT_LT((rest.space_spin() - body.space_spin()).norm(), 1e-15);
    EXPECT_EQ(out.parts_from[0].size(), remaining.size());
  }
}

// ---- 3. through the step: the holed body moves rigidly ----

TEST(AggregateModel, LineOfFiveHitInTheMiddleSplitsOrKeepsAHoleAndMovesRigidly) {
  for (const char* model : {"ringpatch", "perrine2011"}) {
    ParticleStore all;
    for (int k = 0; k < 5; ++k) all.append(sphere(k, 3, {2.0 * (k - 2), 0, 0}, {0, 0, 0}));
    all.append(sphere(5, -1, {0, 8, 0}, {0, -0.05, 0}));
    // Limits in m/s given explicitly: they override the model's unit.
    BodyRun run = start(
        inertial_toml(model, "limit_units = \"m/s\"\nmerge_limit = 1e-3\nfrag_limit = 0.01\n"),
        all);
    for (int s = 0; s < 200; ++s) run.sim->advance();
    const ParticleStore p = everyone(run.sim->particles());
    std::vector<std::int64_t> ids(6);
    for (std::size_t i = 0; i < p.size(); ++i) ids[p.id[i]] = p.aggregate_id[i];
    std::printf("%s: ids %lld %lld %lld %lld %lld | impactor %lld; %zu bodies\n", model,
                static_cast<long long>(ids[0]), static_cast<long long>(ids[1]),
                static_cast<long long>(ids[2]), static_cast<long long>(ids[3]),
                static_cast<long long>(ids[4]), static_cast<long long>(ids[5]),
                run.aggregates->bodies().size());
    EXPECT_EQ(ids[2], -1) << model;
    EXPECT_EQ(ids[5], -1) << model;
    EXPECT_EQ(ids[0], ids[1]) << model;
    EXPECT_EQ(ids[3], ids[4]) << model;
    if (std::string(model) == "ringpatch") {
      EXPECT_NE(ids[0], ids[3]);
      EXPECT_EQ(run.aggregates->bodies().size(), 2u);
      continue;
    }
    EXPECT_EQ(ids[0], ids[3]);  // one body with a hole
    ASSERT_EQ(run.aggregates->bodies().size(), 1u);
    // Set it moving and spinning: the members keep their distances (rigid) across the hole.
    const RigidBody& b = run.aggregates->bodies()[0];
    EXPECT_EQ(b.members.size(), 4u);
    ParticleStore moving = p;
    const Vec3 v(2e-3, 1e-3, 0), w(0, 0, 1e-3), c = b.centre;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      const Vec3 r = moving.position_of(i);
      const Vec3 u = moving.aggregate_id[i] >= 0 ? Vec3(v + w.cross(r - c)) : Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        moving.velocity[k][i] = u[k];
        moving.spin[k][i] = moving.aggregate_id[i] >= 0 ? w[k] : 0.0;
      }
      if (moving.aggregate_id[i] < 0) moving.position[1][i] += 1e4 * (1 + static_cast<double>(i));
    }
    BodyRun again = start(inertial_toml(model, "limit_units = \"m/s\"\n"), moving);
    auto distance = [](const ParticleStore& q, std::uint64_t i, std::uint64_t j) {
      return (q.position_of(i) - q.position_of(j)).norm();
    };
    for (int s = 0; s < 500; ++s) again.sim->advance();
    const ParticleStore q = everyone(again.sim->particles());
    const RigidBody& moved = again.aggregates->bodies().at(0);
    std::printf("holed body after 500 s: COM moved %.6f m, spin %.3e rad/s, |d13| %.12f m\n",
                (moved.centre - c).norm(), moved.space_spin().norm(), distance(q, 1, 3));
    EXPECT_NEAR((moved.centre - c).norm(), v.norm() * 500, 1e-9);
    EXPECT_LT((moved.space_spin() - w).norm(), 1e-15);
    for (std::uint64_t i : {0u, 1u, 3u})
      for (std::uint64_t j : {1u, 3u, 4u})
        if (i < j) {
          EXPECT_NEAR(distance(q, i, j), distance(p, i, j), 1e-9) << i << "-" << j;
        }
  }
}

// Stress failure (Perrine (2011) §2.2, §2.3.4): every member whose own load exceeds its strength
// leaves. A symmetric chain spun about z: a 0.3 m member at the centre, 1.2 m members at +-1.5 m,
// 0.4 m members at +-3.1 m. The tensile load omega^2 r passes the limit S pi R^2 / m =
// 3 S / (4 rho R) where r R > 3 S / (4 rho omega^2) = 1.5 m^2 (omega^2 = 0.1 s^-2, S = 100 Pa):
// the 1.2 m members (r R = 1.8) fail, the outer ones (1.24) and the centre (0) hold. The three
// left touch none of each other: free spheres under connected_pieces, one body under one_body.
TEST(AggregateModel, StressFailureRemovesTheFailingMembersAndLeavesOneBodyWithHoles) {
  const double omega = std::sqrt(0.1);
  const double x[] = {-3.1, -1.5, 0.0, 1.5, 3.1}, radii[] = {0.4, 1.2, 0.3, 1.2, 0.4};
  for (const char* model : {"ringpatch", "perrine2011"}) {
    ParticleStore all;
    for (std::uint64_t k = 0; k < 5; ++k) {
      const Vec3 r(x[k], 0, 0);
      ParticleRecord p = sphere(k, 1, r, Vec3(0, 0, omega).cross(r), radii[k]);
      p.spin[2] = omega;
      all.append(p);
    }
    char toml[512];
    std::snprintf(toml, sizeof toml,
                  "[scene]\nframe = \"inertial\"\n[run]\ndt = 0.01\n[collisions]\nenabled = "
                  "true\n[aggregates]\nenabled = true\nmodel = \"%s\"\nstrength_tensile = 100.0\n"
                  "strength_shear = inf\n",
                  model);
    BodyRun run = start(toml, all);
    ASSERT_EQ(run.aggregates->bodies().size(), 1u);
    run.sim->advance();
    const ParticleStore p = everyone(run.sim->particles());
    std::printf(
        "%s: spun chain after the stress test: ids %lld %lld %lld %lld %lld, %zu bodies\n", model,
        static_cast<long long>(p.aggregate_id[0]), static_cast<long long>(p.aggregate_id[1]),
        static_cast<long long>(p.aggregate_id[2]), static_cast<long long>(p.aggregate_id[3]),
        static_cast<long long>(p.aggregate_id[4]), run.aggregates->bodies().size());
    EXPECT_EQ(run.aggregates->totals().stress_liberations, 2u) << model;
    EXPECT_EQ(p.aggregate_id[1], -1) << model;
    EXPECT_EQ(p.aggregate_id[3], -1) << model;
    if (std::string(model) == "ringpatch") {
      EXPECT_TRUE(run.aggregates->bodies().empty());
      for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(p.aggregate_id[k], -1) << k;
      continue;
    }
    ASSERT_EQ(run.aggregates->bodies().size(), 1u);
    const RigidBody& b = run.aggregates->bodies()[0];
    EXPECT_EQ(b.members.size(), 3u);
    EXPECT_NEAR(b.mass, sphere_mass(0.4) * 2 + sphere_mass(0.3), 1e-9 * b.mass);
    EXPECT_LT(b.centre.norm(), 1e-9);  // symmetric: the COM stays at the centre
    EXPECT_NEAR(b.space_spin()[2], omega, 1e-12);
    for (std::size_t k : {0u, 2u, 4u}) EXPECT_EQ(p.aggregate_id[k], b.id) << k;
  }
}

// The listing bound of the event drift (DriftBodies::Listing: after an event a body's members are
// spared a search when one bound shows them inside their listed capsules) carried onto holed
// bodies: a 6 x 6 x 2 block in the patch frame (spinning at 4 Omega) in a rain of 60 spheres
// fast enough to liberate, in the middle and across the radial boundary; the exact capsule test,
// member by member, never finds a member wrongly spared.
TEST(AggregateModel, HoledBodiesKeepTheEventDriftsListingsRight) {
  const char* toml_head =
      "[scene]\nframe = \"patch\"\n[patch]\nlx = 400.0\nly = 400.0\n[run]\ndt = 20.0\n"
      "[collisions]\nenabled = true\nrestitution = \"constant\"\neps_n = 1.0\n[aggregates]\n"
      "enabled = true\nmodel = \"perrine2011\"\nlimit_units = \"m/s\"\nmerge_limit = 0.0\n"
      "frag_limit = 2e-3\nstrength_tensile = inf\nstrength_shear = inf\n"
      "rotation_tolerance = 1e-12\n";
  const double omega = Scene::from(config::Params::parse(toml_head, "t")).omega;
  for (const double x : {0.0, 200.0 - 3.0}) {
    ParticleStore all;
    Random random(11);
    std::uint64_t id = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 2; ++k) {
          const Vec3 r = Vec3(x, 0, 0) + Vec3(2.0 * i - 5, 2.0 * j - 5, 2.0 * k - 1);
          all.append(
              testing::sphere(id++, r, {0, -1.5 * omega * r[0], 0}, 4 * omega, 0, 1.0, density));
        }
    while (id < 132) {
      const double angle = random.uniform(0, 2 * pi), lift = random.uniform(-0.3, 0.3);
      const Vec3 direction(std::cos(angle) * std::cos(lift), std::sin(angle) * std::cos(lift),
                           std::sin(lift));
      const Vec3 r = Vec3(x, 0, 0) + direction * random.uniform(10.0, 13.0);
      const Vec3 v = -direction * random.uniform(3e-3, 8e-3) + Vec3(0, -1.5 * omega * r[0], 0);
      all.append(sphere(id++, -1, r, v));
    }
    BodyRun run = start(toml_head, all);
    run.aggregates->verify_listings(true);
    std::size_t most_bodies = 0;
    for (int s = 0; s < 150; ++s) {
      run.sim->advance();
      most_bodies = std::max(most_bodies, run.aggregates->bodies().size());
    }
    const AggregateTotals& t = run.aggregates->totals();
    const auto sum = [](std::uint64_t n) { return world().sum(n); };
    std::printf(
        "holed block at x = %g m: %llu liberations, at most %zu bodies; %llu events spared the "
        "body's searches, %llu members wrongly spared\n",
        x, static_cast<unsigned long long>(sum(t.liberations)), most_bodies,
        static_cast<unsigned long long>(sum(t.listings_kept)),
        static_cast<unsigned long long>(sum(t.listing_violations)));
    EXPECT_EQ(sum(t.listing_violations), 0u) << x;
    EXPECT_GT(sum(t.listings_kept), 10u) << x;
    std::printf("holed block at x = %g m: %llu predictions spared, %llu of them wrongly\n", x,
                static_cast<unsigned long long>(sum(t.predictions_kept)),
                static_cast<unsigned long long>(sum(t.prediction_violations)));
    EXPECT_EQ(sum(t.prediction_violations), 0u) << x;
    EXPECT_GT(sum(t.predictions_kept), 10u) << x;
    EXPECT_GT(sum(t.liberations), 10u) << x;
    EXPECT_EQ(most_bodies, 1u) << x;  // merge_limit 0: no new bodies, and one_body never splits
  }
}

// ---- 4. every contact decided ----

// A unit sphere between two heavy walls (radius 5, 125 times its mass) with 5 cm gaps, moving at
// u = 1 mm/s towards the right wall; eps_n = 0.5, merge 0.4 mm/s, frag 10 mm/s. In one step of
// 1000 s it meets the right wall at ~u (t = 50 s, between the limits: a bounce), the left one at
// ~u/2 (t = 250 s) and the right one again at ~u/4 = 0.25 mm/s (t = 650 s): below the merge limit.
TEST(AggregateModel, SecondContactOfAPairInOneStepIsDecidedOnlyUnderEveryContact) {
  const double u = 1e-3;
  for (const char* model : {"ringpatch", "perrine2011"}) {
    ParticleStore all;
    all.append(sphere(0, -1, {0, 0, 0}, {u, 0, 0}));
    all.append(sphere(1, -1, {6.05, 0, 0}, {0, 0, 0}, 5.0));
    all.append(sphere(2, -1, {-6.05, 0, 0}, {0, 0, 0}, 5.0));
    BodyRun run =
        start(inertial_toml(model, "limit_units = \"m/s\"\nmerge_limit = 4e-4\nfrag_limit = 1e-2\n",
                            1e3, 0.5),
              all);
    const StepStats stats = run.sim->advance();
    const ParticleStore p = everyone(run.sim->particles());
    std::printf("%s: %llu collisions in the step, %llu merges, ids %lld %lld %lld\n", model,
                static_cast<unsigned long long>(stats.collisions),
                static_cast<unsigned long long>(run.aggregates->totals().merges),
                static_cast<long long>(p.aggregate_id[0]),
                static_cast<long long>(p.aggregate_id[1]),
                static_cast<long long>(p.aggregate_id[2]));
    EXPECT_GE(stats.collisions, 3u) << model;
    if (std::string(model) == "perrine2011") {
      EXPECT_EQ(run.aggregates->totals().merges, 1u);
      EXPECT_GE(p.aggregate_id[0], 0);
      EXPECT_EQ(p.aggregate_id[0], p.aggregate_id[1]);  // stuck to the right wall
      EXPECT_EQ(p.aggregate_id[2], -1);
    } else {
      EXPECT_EQ(run.aggregates->totals().merges, 0u);
      EXPECT_EQ(p.aggregate_id[0], -1);
    }
  }
}

// ---- 5. polydisperse pairs: fixed limits against each pair's escape speed ----

// Two head-on pairs far apart, of radii 0.8 m and 1.2 m, each closing at 0.24 mm/s; merge limit
// 0.5. In each pair's own escape speed the limits are 0.5 sqrt(2 G 2m / 2R): 0.212 mm/s (0.8 m:
// bounces) and 0.317 mm/s (1.2 m: sticks). In the fixed unit (0.529 mm/s) both limits are
// 0.265 mm/s: both stick.
TEST(AggregateModel, FixedLimitsDecidePairsOfDifferentSizesAlike) {
  const double closing = 2.4e-4, G = 6.674e-11;
  auto own_limit = [&](double radius) {
    return 0.5 * std::sqrt(2 * G * 2 * sphere_mass(radius) / (2 * radius));
  };
  ASSERT_GT(closing, own_limit(0.8));
  ASSERT_LT(closing, own_limit(1.2));
  ASSERT_LT(closing, 0.5 * std::sqrt(2 * G * sphere_mass(1.0)));
  for (const char* model : {"ringpatch", "perrine2011"}) {
    ParticleStore all;
    all.append(sphere(0, -1, {-1.0, 0, 0}, {0.5 * closing, 0, 0}, 0.8));
    all.append(sphere(1, -1, {1.0, 0, 0}, {-0.5 * closing, 0, 0}, 0.8));
    all.append(sphere(2, -1, {-1.3, 100, 0}, {0.5 * closing, 0, 0}, 1.2));
    all.append(sphere(3, -1, {1.3, 100, 0}, {-0.5 * closing, 0, 0}, 1.2));
    BodyRun run = start(inertial_toml(model, "merge_limit = 0.5\nfrag_limit = 1.0\n", 10.0), all);
    for (int s = 0; s < 300; ++s) run.sim->advance();
    const ParticleStore p = everyone(run.sim->particles());
    const bool small_stuck = p.aggregate_id[0] >= 0 && p.aggregate_id[0] == p.aggregate_id[1];
    const bool large_stuck = p.aggregate_id[2] >= 0 && p.aggregate_id[2] == p.aggregate_id[3];
    std::printf("%s: 0.8 m pair %s, 1.2 m pair %s\n", model, small_stuck ? "stuck" : "bounced",
                large_stuck ? "stuck" : "bounced");
    EXPECT_TRUE(large_stuck) << model;
    EXPECT_EQ(small_stuck, std::string(model) == "perrine2011") << model;
  }
}

}  // namespace
}  // namespace ringpatch::aggregate
