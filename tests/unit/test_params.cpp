// tests/unit/test_params.cpp — the parameter schema, TOML parsing, --set and error messages.
#include <gtest/gtest.h>

#include <cmath>

#include "ringpatch/config/params.hpp"
#include "ringpatch/core/error.hpp"
#include "ringpatch/scene/random_ring.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::config {
namespace {

// The message of the config error that `f` throws ("" if it does not throw one).
template <class F>
std::string config_message(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::config);
    return e.what();
  }
  return "";
}

TEST(Params, DefaultsExistForEveryKeyWithADefault) {
  const Params p = Params::defaults();
  std::size_t with_default = 0;
  for (const auto& spec : schema()) with_default += spec.default_value ? 1 : 0;
  EXPECT_EQ(p.values().size(), with_default);
  const config::Settings& s = p.settings();
  EXPECT_DOUBLE_EQ(s.run.dt, 5.0);
  EXPECT_EQ(s.scene.frame, config::Frame::patch);
  EXPECT_FALSE(s.run.t_end.has_value());
  EXPECT_FALSE(s.initial.file.has_value());
  EXPECT_EQ(s.output.keep_checkpoints, 0);
  EXPECT_EQ(s.output.dir, "out");
  // A default-constructed Settings holds the same defaults.
  EXPECT_EQ(config::Settings{}.gravity.bucket_size, 48);
  EXPECT_EQ(config::Settings{}.aggregates.limit_units, config::LimitUnits::v_esc);
}

TEST(Params, KeysNameTheirSchemaEntries) {
  EXPECT_EQ(config::name_of(config::Key::gravity_theta), "gravity.theta");
  EXPECT_EQ(spec_of(config::Key::aggregates_limit_units).choices,
            (std::vector<std::string>{"v_esc", "m/s", "v_esc_fiducial"}));
  ASSERT_EQ(schema().size(), config::key_count);
  for (std::size_t i = 0; i < schema().size(); ++i)
    EXPECT_EQ(schema()[i].name(), config::key_names[i]);
  const Params p = Params::parse("[aggregates]\nlimit_units = \"m/s\"\n", "u.toml");
  EXPECT_EQ(p.settings().aggregates.limit_units, config::LimitUnits::meters_per_second);
  EXPECT_EQ(p.origin(config::Key::aggregates_limit_units), "u.toml:2");
}

TEST(Params, ReadsTomlWithOrigins) {
  const Params p = Params::parse("[patch]\nlx = 200\nly = 500.5\n[run]\ndt = 2\n", "a.toml");
  EXPECT_DOUBLE_EQ(p.settings().patch.lx, 200.0);  // TOML integer accepted for a real key
  EXPECT_DOUBLE_EQ(p.settings().patch.ly, 500.5);
  EXPECT_EQ(p.origin("patch.ly"), "a.toml:3");
  EXPECT_TRUE(p.is_set("run.dt"));
  EXPECT_FALSE(p.is_set("run.orbits"));
}

TEST(Params, UnknownKeySuggestsTheNearestAndNamesTheLine) {
  const std::string m =
      config_message([] { Params::parse("[patch]\nlx = 1\nlyy = 2\n", "b.toml"); });
  EXPECT_NE(m.find("b.toml:3"), std::string::npos) << m;
  EXPECT_NE(m.find("'patch.lyy'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'patch.ly'?"), std::string::npos) << m;
  const std::string section = config_message([] { Params::parse("[patchh]\nlx = 1\n", "c.toml"); });
  EXPECT_NE(section.find("did you mean 'patch.lx'?"), std::string::npos) << section;
}

TEST(Params, WrongTypeAndRangeAreExplained) {
  const std::string type =
      config_message([] { Params::parse("[run]\ndt = \"fast\"\n", "d.toml"); });
  EXPECT_NE(type.find("d.toml:2"), std::string::npos) << type;
  EXPECT_NE(type.find("expects a real number (s)"), std::string::npos) << type;
  const std::string negative =
      config_message([] { Params::parse("[run]\ndt = -5.0\n", "e.toml"); });
  EXPECT_NE(negative.find("out of range"), std::string::npos) << negative;
  EXPECT_NE(negative.find("> 0"), std::string::npos) << negative;
  const std::string choice =
      config_message([] { Params::parse("[scene]\nframe = \"box\"\n", "f.toml"); });
  EXPECT_NE(choice.find("\"patch\""), std::string::npos) << choice;
  const std::string syntax = config_message([] { Params::parse("[run\ndt = 1\n", "g.toml"); });
  EXPECT_NE(syntax.find("g.toml:1"), std::string::npos) << syntax;
}

TEST(Params, SetOverridesTheFile) {
  const Params p = Params::parse(
      "[run]\ndt = 2.0\n", "h.toml",
      {"run.dt=4.5", "initial.source=file", "initial.file=\"x.h5\"", "gravity.theta=0.7"});
  EXPECT_DOUBLE_EQ(p.settings().run.dt, 4.5);
  EXPECT_EQ(p.origin("run.dt"), "--set run.dt");
  EXPECT_EQ(p.settings().initial.file, "x.h5");
  EXPECT_EQ(p.settings().initial.source, config::InitialSource::file);
  EXPECT_DOUBLE_EQ(p.settings().gravity.theta, 0.7);
  EXPECT_NE(
      config_message([] { Params::parse("", "i", {"run.dtt=1"}); }).find("did you mean 'run.dt'?"),
      std::string::npos);
  EXPECT_NE(config_message([] { Params::parse("", "i", {"run.dt=abc"}); }).find("run.dt"),
            std::string::npos);
  EXPECT_NE(config_message([] { Params::parse("", "i", {"run.dt"}); }).find("section.key=value"),
            std::string::npos);
}

TEST(Params, InfinityIsAValidStrength) {
  const Params p = Params::parse("[aggregates]\nstrength_tensile = inf\n", "j.toml");
  EXPECT_TRUE(std::isinf(p.settings().aggregates.strength_tensile));
}

TEST(Params, ALengthOnTheCommandLineOverridesTheFilesOther) {
  // A file that says run.orbits, continued for a given time with --set run.t_end (and back).
  const Params by_end = Params::parse("[run]\ndt = 5.0\norbits = 3\n", "n.toml", {"run.t_end=100"});
  const Scene a = Scene::from(by_end);
  EXPECT_EQ(final_step(by_end, a, 50.0), 10);
  const Params by_orbits =
      Params::parse("[run]\ndt = 5.0\nt_end = 100\n", "o.toml", {"run.orbits=0.001"});
  const Scene b = Scene::from(by_orbits);
  EXPECT_EQ(final_step(by_orbits, b, 50.0),
            static_cast<std::int64_t>(std::ceil(0.001 * b.orbital_period() / 5.0 - 1e-9)));
}

TEST(Params, APopulationOnTheCommandLineOverridesTheFilesOther) {
  const RandomRingSpec poly = RandomRingSpec::from(Params::parse(
      "[initial]\nradius = 1\n", "p.toml", {"initial.radius_min=0.8", "initial.radius_max=1.2"}));
  EXPECT_EQ(poly.radius_min, 0.8);
  EXPECT_EQ(poly.radius_max, 1.2);
  const RandomRingSpec mono = RandomRingSpec::from(Params::parse(
      "[initial]\nradius_min = 0.8\nradius_max = 1.2\n", "q.toml", {"initial.radius=2"}));
  EXPECT_TRUE(mono.monodisperse());
  EXPECT_EQ(mono.radius_min, 2.0);
}

TEST(Params, ContradictionsAreConfigErrors) {
  EXPECT_NE(config_message([] {
              Scene::from(Params::parse("[run]\norbits = 1\nt_end = 5.0\n", "k.toml"));
            }).find("keep one"),
            std::string::npos);
  EXPECT_NE(config_message([] {
              RandomRingSpec::from(Params::parse(
                  "[initial]\nradius = 1\nradius_min = 0.8\nradius_max = 1.2\n", "l"));
            }).find("contradict"),
            std::string::npos);
  EXPECT_NE(config_message([] {
              RandomRingSpec::from(Params::parse("[initial]\nradius_min = 0.8\n", "m"));
            }).find("needs both"),
            std::string::npos);
  EXPECT_NE(config_message([] {
              Scene::from(Params::parse(
                  "[aggregates]\nenabled = true\nmerge_limit = 2\nfrag_limit = 1\n", "n.toml"));
            }).find("n.toml:4: aggregates.frag_limit = 1.000000 is below aggregates.merge_limit"),
            std::string::npos);
  EXPECT_NE(config_message([] {
              Scene::from(Params::parse("[perturber]\nenabled = true\n", "p.toml"));
            }).find("perturber.mass must be positive"),
            std::string::npos);
  EXPECT_NE(
      config_message([] {
        Scene::from(Params::parse(
            "[scene]\nframe = \"inertial\"\n[perturber]\nenabled = true\nmass = 1e12\n", "q.toml"));
      }).find("q.toml:4: perturber.enabled = true needs scene.frame = \"patch\""),
      std::string::npos);
  EXPECT_NE(config_message([] {
              Scene::from(Params::parse("[patch]\nazimuthal_wrap = \"random\"\n", "w.toml"));
            }).find("w.toml:2: patch.azimuthal_wrap = \"random\" needs the equilibrium dispersion"),
            std::string::npos);
  EXPECT_NE(config_message([] {
              Scene::from(Params::parse("[output]\naccelerations = true\n", "q.toml"));
            }).find("gravity.enabled"),
            std::string::npos);
  EXPECT_NE(config_message([] {
              Scene::from(Params::parse("[run]\ndt = 5000.0\n", "o.toml"));
            }).find("1/20"),
            std::string::npos);
}

TEST(Params, ResolvedSetReadsBackToTheSameValues) {
  const Params p =
      Params::parse("[patch]\nlx = 123.25\n[initial]\nradius_min = 0.8\nradius_max = 1.2\n", "p");
  const Params q = Params::parse(p.resolved_toml(), "resolved");
  const auto original = p.values(), reread = q.values();
  ASSERT_EQ(original.size(), reread.size());
  for (std::size_t i = 0; i < original.size(); ++i) {
    EXPECT_EQ(original[i].first, reread[i].first);
    EXPECT_EQ(to_toml(original[i].second), to_toml(reread[i].second)) << original[i].first;
  }
  EXPECT_DOUBLE_EQ(q.settings().patch.lx, 123.25);
  EXPECT_EQ(q.settings().initial.radius_max, 1.2);
}

TEST(Schema, MarkdownListsEveryKey) {
  const std::string md = markdown_reference();
  for (const auto& spec : schema())
    EXPECT_NE(md.find("| `" + spec.key + "` |"), std::string::npos) << spec.name();
}

}  // namespace
}  // namespace ringpatch::config
